#include <decobench/eval/perturbation.h>
#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace decobench::eval {
namespace {

// Attempts at a free spot for move_body, and the clearance kept from every other free body.
constexpr int kSpotAttempts = 200;
constexpr double kSpotClearance = 0.10;  // the tasks' own min_distance between objects
constexpr double kSpotMargin = 0.02;     // from the region's sides
// The pushing hand of set_joint: a PD pull towards the reference, bounded like a person's push.
constexpr double kPushStiffness = 2000.0;  // N/m for a slide; a hinge gets a tenth, in N·m/rad
constexpr double kPushDamping = 100.0;
constexpr double kPushForceNewtons = 40.0;
constexpr double kPushTorqueNewtonMetres = 4.0;
constexpr double kPushTolerance = 0.01;  // metres or radians from the target: reached

int Steps(const sim::Simulation& sim, double seconds) {
  return std::max(1, static_cast<int>(std::lround(seconds / sim.timestep())));
}

std::string SetJoint(const task::BoundPerturbation& p, sim::Simulation& sim,
                     motion::KeyframeExecutor& executor, std::mt19937_64& rng) {
  const mjModel* m = sim.m();
  mjData* d = sim.d();
  const int qadr = m->jnt_qposadr[p.joint], vadr = m->jnt_dofadr[p.joint];
  const double start = d->qpos[qadr], target = task::UniformDraw(rng, p.value.min, p.value.max);
  const int n = Steps(sim, kPerturbationDriveSeconds);
  const bool slide = m->jnt_type[p.joint] == mjJNT_SLIDE;
  const double limit = slide ? kPushForceNewtons : kPushTorqueNewtonMetres;
  for (int i = 1; i <= n; ++i) {
    // A hand pushing the part along a smooth (cosine) reference with a bounded force: what is
    // free to move follows it, and what is blocked (a block caught under the frame, the arm in
    // the way) stops it, as it would stop a person.
    const double phase = M_PI * std::min(1.0, 1.25 * i / n);
    const double reference = start + (target - start) * 0.5 * (1.0 - std::cos(phase));
    const double push = kPushStiffness * (reference - d->qpos[qadr]) - kPushDamping * d->qvel[vadr];
    d->qfrc_applied[vadr] = std::clamp(push * (slide ? 1.0 : 0.1), -limit, limit);
    executor.Idle(1);
  }
  d->qfrc_applied[vadr] = 0.0;
  executor.Idle(Steps(sim, kPerturbationSettleSeconds));
  const double reached = d->qpos[qadr];
  if (std::abs(reached - target) > kPushTolerance) {
    return fmt::format("{} stopped at {:.3f}, {:.3f} from its target {:.3f} (something blocks it)",
                       sim.model().Name(mjOBJ_JOINT, p.joint), reached, std::abs(reached - target),
                       target);
  }
  return "";
}

std::string MoveBody(const task::BoundPerturbation& p, sim::Simulation& sim,
                     motion::KeyframeExecutor& executor, std::mt19937_64& rng) {
  const mjModel* m = sim.m();
  mjData* d = sim.d();
  const double* size = m->site_size + 3 * p.region;
  std::vector<Eigen::Vector3d> others;
  for (int b = 1; b < m->nbody; ++b) {
    if (b != p.body && task::IsFreeBody(m, b)) {
      others.emplace_back(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
    }
  }
  const double u = std::max(0.0, size[0] - kSpotMargin), v = std::max(0.0, size[1] - kSpotMargin);
  for (int attempt = 0; attempt < kSpotAttempts; ++attempt) {
    const double x = task::UniformDraw(rng, -u, u);
    const Eigen::Vector3d pos = task::RegionPoint(d, m, p.region, x, task::UniformDraw(rng, -v, v),
                                                  p.bottom_offset + task::kDropClearance);
    const bool clear = std::all_of(others.begin(), others.end(), [&](const Eigen::Vector3d& o) {
      return (o - pos).norm() >= kSpotClearance;
    });
    if (!clear) continue;
    // Upright in the region's frame, as the initial states place objects.
    double quat[4];
    mju_mat2Quat(quat, d->site_xmat + 9 * p.region);
    task::SetFreePose(m, d, p.body, pos.data(), quat);
    sim.Forward();
    executor.Idle(Steps(sim, kPerturbationSettleSeconds));
    return "";
  }
  return fmt::format("no spot of {} is {} m from every other object ({} attempts)",
                     sim.model().Name(mjOBJ_SITE, p.region), kSpotClearance, kSpotAttempts);
}

std::string OpenGripper(sim::Simulation& sim, motion::KeyframeExecutor& executor) {
  motion::KeyframeAction action;
  action.tcp_pose = executor.TcpPose();
  action.gripper_open = true;
  action.ignore_collisions = true;  // the arm stays where it is; only the fingers move
  const motion::ExecutionResult r = executor.Execute(action);
  executor.Idle(Steps(sim, kPerturbationSettleSeconds));
  if (r.ok() || executor.GripperOpen()) return "";
  return fmt::format("the gripper did not open: {}", r.message);
}

}  // namespace

std::string ApplyPerturbation(const task::BoundPerturbation& perturbation, sim::Simulation& sim,
                              motion::KeyframeExecutor& executor, std::mt19937_64& rng) {
  switch (perturbation.effect) {
    case task::PerturbationSpec::Effect::kSetJoint:
      return SetJoint(perturbation, sim, executor, rng);
    case task::PerturbationSpec::Effect::kMoveBody:
      return MoveBody(perturbation, sim, executor, rng);
    case task::PerturbationSpec::Effect::kOpenGripper:
      return OpenGripper(sim, executor);
  }
  return "unknown effect";
}

std::uint64_t PerturbationSeed(std::uint64_t init_seed, int index) {
  // SplitMix64 of the pair: independent streams for neighbouring seeds and indices.
  std::uint64_t z = init_seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace decobench::eval
