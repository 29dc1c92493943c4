#include <decobench/motion/joint_planner.h>

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <stdexcept>

namespace decobench::motion {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

// A random shortcut is kept only when it shortens the path by at least this fraction.
constexpr double kMinShortcutGain = 0.01;
// Simplification stops after this many unsuccessful shortcut attempts in a row.
constexpr int kMaxShortcutFailuresInARow = 10;

JointVector ToEigen(const ob::State* state) {
  const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const JointVector>(values);
}

void FromEigen(const JointVector& q, ob::State* state) {
  double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  Eigen::Map<JointVector> map(values);
  map = q;
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Checks straight joint-space segments so that no point of the robot moves more than max_step_m
// between two checked states (bound from CollisionWorld::SweepBound()).
class SegmentChecker {
 public:
  SegmentChecker(const CollisionWorld& world, double max_step_m)
      : world_(world), max_step_m_(max_step_m) {}

  int Steps(const JointVector& a, const JointVector& b) const {
    double sweep = world_.SweepBound(a, b);
    double steps = std::ceil(sweep / max_step_m_);
    if (!(steps >= 1.0)) return 1;
    return steps > 1e7 ? 10000000 : static_cast<int>(steps);
  }

  bool Free(const JointVector& q) const {
    ++checks_;
    return !world_.InCollision(q);
  }

  // Checks b and the interior states of a -> b (a is assumed valid), coarse to fine so that
  // invalid segments are usually rejected after a few checks.
  bool CheckAfterStart(const JointVector& a, const JointVector& b) const {
    if (!Free(b)) return false;
    int n = Steps(a, b);
    if (n <= 1) return true;
    int top = 1;
    while (top * 2 <= n - 1) top *= 2;
    const JointVector delta = b - a;
    for (int s = top; s >= 1; s /= 2) {
      for (int k = s; k < n; k += 2 * s) {
        if (!Free(a + delta * (static_cast<double>(k) / n))) return false;
      }
    }
    return true;
  }

  // Checks a -> b in order; on failure returns false and the fraction of the last valid state.
  bool CheckLinear(const JointVector& a, const JointVector& b, double* last_valid) const {
    int n = Steps(a, b);
    const JointVector delta = b - a;
    for (int k = 1; k <= n; ++k) {
      JointVector q = k == n ? b : JointVector(a + delta * (static_cast<double>(k) / n));
      if (!Free(q)) {
        *last_valid = static_cast<double>(k - 1) / n;
        return false;
      }
    }
    return true;
  }

  // Both endpoints and the interior.
  bool CheckSegment(const JointVector& a, const JointVector& b) const {
    return Free(a) && CheckAfterStart(a, b);
  }

  long checks() const { return checks_; }

 private:
  const CollisionWorld& world_;
  double max_step_m_;
  mutable long checks_ = 0;
};

class ArmMotionValidator : public ob::MotionValidator {
 public:
  ArmMotionValidator(const ob::SpaceInformationPtr& si, const SegmentChecker* checker)
      : ob::MotionValidator(si), checker_(checker) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    bool ok = checker_->CheckAfterStart(ToEigen(s1), ToEigen(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    double fraction = 1.0;
    bool ok = checker_->CheckLinear(ToEigen(s1), ToEigen(s2), &fraction);
    if (!ok) {
      last_valid.second = fraction;
      if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
    }
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

 private:
  const SegmentChecker* checker_;
};

// Uniform sampling from our own seeded generator (OMPL's RNG cannot be seeded per planner).
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed, const JointVector& lower,
                const JointVector& upper)
      : ob::StateSampler(space), generator_(seed), lower_(lower), upper_(upper) {}

  void sampleUniform(ob::State* state) override {
    JointVector q;
    for (int i = 0; i < 7; ++i) q[i] = Uniform(lower_[i], upper_[i]);
    FromEigen(q, state);
  }

  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    JointVector c = ToEigen(near), q;
    for (int i = 0; i < 7; ++i) {
      q[i] = Uniform(std::max(lower_[i], c[i] - distance), std::min(upper_[i], c[i] + distance));
    }
    FromEigen(q, state);
  }

  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    JointVector c = ToEigen(mean), q;
    for (int i = 0; i < 7; ++i) {
      std::normal_distribution<double> normal(c[i], stddev);
      q[i] = std::clamp(normal(generator_), lower_[i], upper_[i]);
    }
    FromEigen(q, state);
  }

 private:
  double Uniform(double lo, double hi) {
    if (!(hi > lo)) return lo;
    return std::uniform_real_distribution<double>(lo, hi)(generator_);
  }
  std::mt19937_64 generator_;
  JointVector lower_, upper_;
};

double PathLength(const std::vector<JointVector>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

// Point at arc length `s` of `path`; `segment` receives the index of the segment containing it.
JointVector PointAt(const std::vector<JointVector>& path, double s, size_t* segment) {
  for (size_t i = 1; i < path.size(); ++i) {
    double l = (path[i] - path[i - 1]).norm();
    if (s <= l || i + 1 == path.size()) {
      *segment = i - 1;
      double t = l > 0.0 ? std::clamp(s / l, 0.0, 1.0) : 0.0;
      return path[i - 1] + t * (path[i] - path[i - 1]);
    }
    s -= l;
  }
  *segment = 0;
  return path.front();
}

// Deterministic simplification: greedy vertex reduction, then seeded random shortcuts between
// points anywhere on the path (as OMPL's shortcutPath), bounded by `iterations` and `deadline`.
std::vector<JointVector> Simplify(std::vector<JointVector> path, const SegmentChecker& checker,
                                  std::uint64_t seed, int iterations, Clock::time_point deadline) {
  if (path.size() <= 2) return path;
  // Greedy: from each kept vertex jump to the farthest directly reachable one.
  std::vector<JointVector> reduced = {path.front()};
  size_t i = 0;
  while (i + 1 < path.size()) {
    size_t next = i + 1;
    for (size_t j = path.size() - 1; j > i + 1; --j) {
      if (Clock::now() >= deadline) break;
      if (checker.CheckAfterStart(path[i], path[j])) {
        next = j;
        break;
      }
    }
    reduced.push_back(path[next]);
    i = next;
  }
  path = std::move(reduced);

  std::mt19937_64 generator(seed ^ 0x9e3779b97f4a7c15ULL);
  int failures_in_a_row = 0;
  for (int it = 0; it < iterations && path.size() > 2; ++it) {
    if (Clock::now() >= deadline) break;
    if (failures_in_a_row >= kMaxShortcutFailuresInARow) break;
    double length = PathLength(path);
    if (length <= 0.0) break;
    std::uniform_real_distribution<double> uniform(0.0, length);
    double s1 = uniform(generator), s2 = uniform(generator);
    if (s1 > s2) std::swap(s1, s2);
    size_t seg1 = 0, seg2 = 0;
    JointVector p1 = PointAt(path, s1, &seg1);
    JointVector p2 = PointAt(path, s2, &seg2);
    if (seg1 == seg2) {
      ++failures_in_a_row;
      continue;
    }
    if (!checker.CheckAfterStart(p1, p2)) {
      ++failures_in_a_row;
      continue;
    }
    // path[0..seg1], p1, p2, path[seg2+1..]
    std::vector<JointVector> shortcut(path.begin(), path.begin() + seg1 + 1);
    if ((p1 - shortcut.back()).norm() > 1e-9) shortcut.push_back(p1);
    if ((p2 - path[seg2 + 1]).norm() > 1e-9) shortcut.push_back(p2);
    shortcut.insert(shortcut.end(), path.begin() + seg2 + 1, path.end());
    // Only shortcuts that shorten the path noticeably (keeps the waypoint count down).
    if (PathLength(shortcut) < (1.0 - kMinShortcutGain) * length) {
      path = std::move(shortcut);
      failures_in_a_row = 0;
    } else {
      ++failures_in_a_row;
    }
  }
  return path;
}

// Every segment of `path` (endpoints included), ignoring joint limits.
bool CollisionFreePath(const std::vector<JointVector>& path, const SegmentChecker& checker) {
  if (path.empty()) return false;
  if (!checker.Free(path.front())) return false;
  for (size_t i = 1; i < path.size(); ++i) {
    if (!checker.CheckAfterStart(path[i - 1], path[i])) return false;
  }
  return true;
}

void QuietOmplOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (ompl::msg::getLogLevel() < ompl::msg::LOG_WARN) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  });
}

}  // namespace

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "kSolved";
    case PlanStatus::kInvalidStart:
      return "kInvalidStart";
    case PlanStatus::kInvalidGoal:
      return "kInvalidGoal";
    case PlanStatus::kOutOfBounds:
      return "kOutOfBounds";
    case PlanStatus::kTimeout:
      return "kTimeout";
    case PlanStatus::kFailed:
      return "kFailed";
  }
  return "unknown";
}

JointPlanner::JointPlanner(const CollisionWorld& world, JointPlannerOptions options)
    : world_(world), options_(options) {
  if (!(options_.max_step_m > 0.0)) {
    throw std::invalid_argument(
        fmt::format("JointPlanner: max_step_m must be > 0, got {}", options_.max_step_m));
  }
  if (!(options_.bounds_tolerance >= 0.0)) {
    throw std::invalid_argument(fmt::format("JointPlanner: bounds_tolerance must be >= 0, got {}",
                                            options_.bounds_tolerance));
  }
  QuietOmplOnce();
}

JointPlanner::~JointPlanner() = default;

int JointPlanner::SegmentSteps(const JointVector& a, const JointVector& b) const {
  return SegmentChecker(world_, options_.max_step_m).Steps(a, b);
}

bool JointPlanner::StateValid(const JointVector& q) const {
  for (int i = 0; i < 7; ++i) {
    if (!(q[i] >= world_.lower_limits()[i] && q[i] <= world_.upper_limits()[i])) return false;
  }
  return !world_.InCollision(q);
}

bool JointPlanner::SegmentValid(const JointVector& a, const JointVector& b) const {
  for (int i = 0; i < 7; ++i) {
    const double lo = world_.lower_limits()[i], hi = world_.upper_limits()[i];
    if (!(a[i] >= lo && a[i] <= hi && b[i] >= lo && b[i] <= hi)) return false;
  }
  return SegmentChecker(world_, options_.max_step_m).CheckSegment(a, b);
}

bool JointPlanner::PathValid(const std::vector<JointVector>& path) const {
  if (path.empty()) return false;
  if (path.size() == 1) return StateValid(path.front());
  SegmentChecker checker(world_, options_.max_step_m);
  for (const JointVector& q : path) {
    for (int i = 0; i < 7; ++i) {
      if (!(q[i] >= world_.lower_limits()[i] && q[i] <= world_.upper_limits()[i])) return false;
    }
  }
  return CollisionFreePath(path, checker);
}

PlanResult JointPlanner::Plan(const JointVector& start, const JointVector& goal,
                              const PlanRequest& request) const {
  const Clock::time_point t0 = Clock::now();
  if (!(request.timeout_s >= 0.0) || !std::isfinite(request.timeout_s)) {
    throw std::invalid_argument(
        fmt::format("JointPlanner::Plan: timeout_s must be finite and >= 0, got {}",
                    request.timeout_s));
  }
  const Clock::time_point deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(
               std::chrono::duration<double>(request.timeout_s));
  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    if (status != PlanStatus::kSolved) result.waypoints.clear();
    result.planning_time_s = Seconds(Clock::now() - t0);
    return result;
  };

  // Joint limits, with a small tolerance for simulator limit penetration.
  const JointVector& lower = world_.lower_limits();
  const JointVector& upper = world_.upper_limits();
  const auto& names = world_.arm_joint_names();
  JointVector start_c = start, goal_c = goal;
  for (int which = 0; which < 2; ++which) {
    const JointVector& q = which == 0 ? start : goal;
    JointVector& clamped = which == 0 ? start_c : goal_c;
    const char* label = which == 0 ? "start" : "goal";
    for (int i = 0; i < 7; ++i) {
      if (!std::isfinite(q[i])) {
        return finish(PlanStatus::kOutOfBounds,
                      fmt::format("{} joint {} is not finite ({})", label, names[i], q[i]));
      }
      if (q[i] < lower[i] - options_.bounds_tolerance ||
          q[i] > upper[i] + options_.bounds_tolerance) {
        return finish(PlanStatus::kOutOfBounds,
                      fmt::format("{} joint {} = {:.6f} is outside its limits [{:.4f}, {:.4f}]",
                                  label, names[i], q[i], lower[i], upper[i]));
      }
      clamped[i] = std::clamp(q[i], lower[i], upper[i]);
    }
  }

  SegmentChecker checker(world_, options_.max_step_m);
  for (int which = 0; which < 2; ++which) {
    const JointVector& q = which == 0 ? start : goal;
    const JointVector& clamped = which == 0 ? start_c : goal_c;
    const PlanStatus invalid = which == 0 ? PlanStatus::kInvalidStart : PlanStatus::kInvalidGoal;
    const char* label = which == 0 ? "start" : "goal";
    CollisionReport report = world_.CheckCollision(clamped);
    if (!report.in_collision() && q != clamped) report = world_.CheckCollision(q);
    if (report.in_collision()) {
      return finish(invalid,
                    fmt::format("{} configuration is in collision: {}", label, report.Describe()));
    }
    if (q != clamped && !checker.CheckAfterStart(clamped, q)) {
      return finish(invalid, fmt::format("{} configuration: the step back inside the joint limits "
                                         "collides",
                                         label));
    }
  }

  // Adds the exact (possibly slightly out-of-bounds) start and goal around a clamped path.
  auto assemble = [&](const std::vector<JointVector>& inner) {
    std::vector<JointVector> path;
    if (start != start_c) path.push_back(start);
    path.insert(path.end(), inner.begin(), inner.end());
    if (goal != goal_c) path.push_back(goal);
    path.front() = start;
    path.back() = goal;
    return path;
  };

  // A straight line is the best possible answer and the cheapest to find.
  if (checker.CheckAfterStart(start_c, goal_c)) {
    result.waypoints = assemble({start_c, goal_c});
    return finish(PlanStatus::kSolved, "solved: straight segment");
  }

  // OMPL problem.
  auto space = std::make_shared<ob::RealVectorStateSpace>(7);
  ob::RealVectorBounds bounds(7);
  for (int i = 0; i < 7; ++i) {
    bounds.setLow(i, lower[i]);
    bounds.setHigh(i, upper[i]);
  }
  space->setBounds(bounds);
  auto sampler_count = std::make_shared<std::uint64_t>(0);
  const std::uint64_t seed = request.seed;
  space->setStateSamplerAllocator([seed, sampler_count, lower, upper](const ob::StateSpace* s) {
    // Distinct, deterministic streams if OMPL ever allocates more than one sampler.
    std::uint64_t stream = seed + 0x632be59bd9b4e019ULL * (*sampler_count)++;
    return std::make_shared<SeededSampler>(s, stream, lower, upper);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&checker, &si](const ob::State* state) {
    return si->satisfiesBounds(state) && checker.Free(ToEigen(state));
  });
  si->setMotionValidator(std::make_shared<ArmMotionValidator>(si, &checker));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start_state(space), goal_state(space);
  FromEigen(start_c, start_state.get());
  FromEigen(goal_c, goal_state.get());
  pdef->setStartAndGoalStates(start_state, goal_state);

  auto planner = std::make_shared<og::RRTConnect>(si);
  if (options_.range > 0.0) planner->setRange(options_.range);
  planner->setProblemDefinition(pdef);
  // Exact, RNG-free nearest neighbours (the trees stay small); this also runs setup().
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();

  const long max_checks = request.max_checks;
  ob::PlannerTerminationCondition ptc([deadline, max_checks, &checker] {
    return (max_checks > 0 && checker.checks() >= max_checks) || Clock::now() >= deadline;
  });
  const Clock::time_point search_start = Clock::now();
  ob::PlannerStatus status = planner->solve(ptc);
  const double search_s = Seconds(Clock::now() - search_start);
  auto path_ptr = pdef->getSolutionPath();
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !path_ptr) {
    const bool by_checks = max_checks > 0 && checker.checks() >= max_checks;
    return finish(PlanStatus::kTimeout,
                  by_checks ? fmt::format("no path found within {} state checks (OMPL status: {})",
                                          max_checks, status.asString())
                            : fmt::format("no path found within {:.3f} s ({} state checks, OMPL "
                                          "status: {})",
                                          request.timeout_s, checker.checks(), status.asString()));
  }
  std::vector<JointVector> raw;
  for (const ob::State* state : path_ptr->as<og::PathGeometric>()->getStates()) {
    raw.push_back(ToEigen(state));
  }
  raw.front() = start_c;
  raw.back() = goal_c;

  const long search_checks = checker.checks();
  const Clock::time_point simplify_start = Clock::now();
  std::vector<JointVector> path = raw;
  if (request.simplify) {
    path = Simplify(raw, checker, request.seed, options_.shortcut_iterations, deadline);
  }
  const double simplify_s = Seconds(Clock::now() - simplify_start);
  const long simplify_checks = checker.checks() - search_checks;

  // Re-validation of the final path at the planner's resolution.
  result.waypoints = assemble(path);
  if (!CollisionFreePath(result.waypoints, checker)) {
    result.waypoints = assemble(raw);
    if (path == raw || !CollisionFreePath(result.waypoints, checker)) {
      return finish(PlanStatus::kFailed, "planned path failed re-validation");
    }
  }
  return finish(PlanStatus::kSolved,
                fmt::format("solved: {} waypoints ({} before simplification); search {:.2f} ms "
                            "({} state checks), simplification {:.2f} ms ({} checks), "
                            "re-validation {} checks",
                            result.waypoints.size(), raw.size(), 1e3 * search_s, search_checks,
                            1e3 * simplify_s, simplify_checks,
                            checker.checks() - search_checks - simplify_checks));
}

}  // namespace decobench::motion
