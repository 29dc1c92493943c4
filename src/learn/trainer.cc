#include <decobench/dataset/dataset_reader.h>
#include <decobench/debug_switches.h>
#include <decobench/learn/trainer.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>

namespace decobench::learn {
namespace {

// A training sample of one pose target: the observation it is predicted from and the truth.
struct Sample {
  const DemoObservation* obs = nullptr;
  Pose target;
};

constexpr double kErrorCap = 0.15;  // metres: one wrong pick must not dominate a mean
constexpr double kAngleCap = 1.0;   // radians
constexpr int kYawCenters = 24;     // grid over [0, pi) for the yaw window's centre
// Score added per unit of a reference's miss rate (training samples where the matcher picks
// another segment than the role's).
constexpr double kMissPenaltyM = 0.05;
constexpr double kMissPenaltyRad = 0.5;
constexpr double kFixedHeightShare = 0.9;  // of the demonstrations at the median height
// Metres from the TCP: a segment this near a closed hand is held.
constexpr double kHeldDistance = 0.1;
// Preference for the simpler explanation when two fit about equally well.
constexpr double kPositionComplexity[] = {0.0, 0.0005, 0.001, 0.0015};  // world tcp seg seg_yaw
constexpr double kRotationComplexity[] = {0.0, 0.005, 0.01};            // world tcp seg_yaw

FeatureVector FeatureFloor() {
  FeatureVector f;
  f << 0.01, 0.01, 0.01, 0.005, 0.005, 0.005, 0.03, 0.03, 0.03, 0.25;
  return f;
}

Pose PoseFrom(const std::array<double, 7>& t) {
  Pose p;
  p.position = Eigen::Vector3d(t[0], t[1], t[2]);
  p.orientation = Eigen::Quaterniond(t[6], t[3], t[4], t[5]).normalized();
  return p;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t k = (v.size() - 1) / 2;
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Mean of the best 80 % (a few misaligned demonstrations must not hide a good fit).
double TrimmedMean(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::sort(v.begin(), v.end());
  const size_t n = std::max<size_t>(1, (v.size() * 4 + 4) / 5);
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) sum += v[i];
  return sum / n;
}

Eigen::Vector3d MedianVector(const std::vector<Eigen::Vector3d>& v) {
  Eigen::Vector3d m;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c;
    for (const auto& x : v) c.push_back(x[a]);
    m[a] = Median(c);
  }
  return m;
}

// The gripper orientation mean (sign- and symmetry-aligned to a running reference).
Eigen::Quaterniond MeanRotation(const std::vector<Eigen::Quaterniond>& qs) {
  Eigen::Quaterniond ref = qs.front();
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (Eigen::Quaterniond q : qs) {
      if (Flipped(q).angularDistance(ref) < q.angularDistance(ref)) q = Flipped(q);
      Eigen::Vector4d c = q.coeffs();
      if (c.dot(ref.coeffs()) < 0) c = -c;
      sum += c;
    }
    if (sum.norm() < 1e-9) break;
    ref = Eigen::Quaterniond(sum.normalized());
  }
  return ref.normalized();
}

struct PositionFit {
  PositionMode mode = PositionMode::kWorld;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double yaw_center = 0.0;
  double error = std::numeric_limits<double>::infinity();
  double score = std::numeric_limits<double>::infinity();
  std::vector<std::optional<Eigen::Vector3d>> per;  // each sample's offset in this mode
};

struct RotationFit {
  RotationMode mode = RotationMode::kWorld;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double yaw_center = 0.0;
  double error = std::numeric_limits<double>::infinity();
  double score = std::numeric_limits<double>::infinity();
  std::vector<std::optional<Eigen::Quaterniond>> per;  // each sample's rotation in this mode
};

// Offsets of every sample in `mode` (nullopt when the sample has no pick), fitted, evaluated.
PositionFit FitPosition(const std::vector<Sample>& samples,
                        const std::vector<const Segment*>& picks, PositionMode mode,
                        double yaw_center) {
  auto offset_of = [&](size_t i) -> std::optional<Eigen::Vector3d> {
    const Eigen::Vector3d& t = samples[i].target.position;
    switch (mode) {
      case PositionMode::kWorld:
        return t;
      case PositionMode::kTcp:
        return t - samples[i].obs->tcp.position;
      case PositionMode::kSegment:
        if (!picks[i]) return std::nullopt;
        return t - picks[i]->centroid;
      case PositionMode::kSegmentYaw: {
        if (!picks[i]) return std::nullopt;
        const double yaw = NearestEquivalent(picks[i]->yaw, picks[i]->yaw_period, yaw_center);
        return YawRotation(-yaw) * (t - picks[i]->centroid);
      }
    }
    return std::nullopt;
  };
  std::vector<Eigen::Vector3d> offsets;
  std::vector<std::optional<Eigen::Vector3d>> per(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    per[i] = offset_of(i);
    if (per[i]) offsets.push_back(*per[i]);
  }
  PositionFit fit;
  fit.mode = mode;
  fit.yaw_center = yaw_center;
  if (offsets.empty()) return fit;
  fit.offset = MedianVector(offsets);
  fit.per = per;
  std::vector<double> errors;
  for (const auto& o : per)
    errors.push_back(o ? std::min((*o - fit.offset).norm(), kErrorCap) : kErrorCap);
  fit.error = TrimmedMean(errors);
  fit.score = fit.error + kPositionComplexity[static_cast<int>(mode)];
  // Among references that fit about equally, the nearest one (the handle rather than a chest
  // leg) transfers best to scenes laid out differently.
  if (mode == PositionMode::kSegment || mode == PositionMode::kSegmentYaw) {
    fit.score += 0.01 * fit.offset.norm();
  }
  return fit;
}

RotationFit FitRotation(const std::vector<Sample>& samples,
                        const std::vector<const Segment*>& picks, RotationMode mode,
                        double yaw_center) {
  std::vector<std::optional<Eigen::Quaterniond>> per(samples.size());
  std::vector<Eigen::Quaterniond> rels;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Quaterniond& t = samples[i].target.orientation;
    switch (mode) {
      case RotationMode::kWorld:
        per[i] = t;
        break;
      case RotationMode::kTcp:
        per[i] = samples[i].obs->tcp.orientation.conjugate() * t;
        break;
      case RotationMode::kSegmentYaw:
        if (picks[i]) {
          const double yaw = NearestEquivalent(picks[i]->yaw, picks[i]->yaw_period, yaw_center);
          per[i] = YawRotation(-yaw) * t;
        }
        break;
    }
    if (per[i]) rels.push_back(per[i]->normalized());
  }
  RotationFit fit;
  fit.mode = mode;
  fit.yaw_center = yaw_center;
  if (rels.empty()) return fit;
  fit.rotation = MeanRotation(rels);
  fit.per = per;
  std::vector<double> errors;
  for (const auto& q : per) {
    errors.push_back(q ? std::min(GripperAngle(*q, fit.rotation), kAngleCap) : kAngleCap);
  }
  fit.error = TrimmedMean(errors);
  fit.score = fit.error + kRotationComplexity[static_cast<int>(mode)];
  return fit;
}

// A reference role: which segment of each sample it is, and the matcher that finds it.
struct Role {
  SegmentMatcher matcher;
  std::vector<const Segment*> picks;  // the matcher's choice per sample (as at test time)
};

SegmentMatcher FitMatcher(const std::vector<const Segment*>& assigned) {
  SegmentMatcher m;
  std::vector<FeatureVector> f;
  std::map<int, int> ids;
  for (const Segment* s : assigned) {
    if (!s) continue;
    f.push_back(s->Features());
    ++ids[s->geom_id];
  }
  if (f.empty()) return m;
  FeatureVector mean = FeatureVector::Zero();
  for (const auto& x : f) mean += x;
  mean /= f.size();
  FeatureVector var = FeatureVector::Zero();
  for (const auto& x : f) var += (x - mean).cwiseAbs2();
  var /= f.size();
  m.mean = mean;
  m.stddev = var.cwiseSqrt().cwiseMax(FeatureFloor());
  int best = -1, best_n = 0;
  for (const auto& [id, n] : ids) {
    if (n > best_n) best = id, best_n = n;
  }
  m.training_geom = best;
  return m;
}

// Builds the role seeded by geom id `seed`: assigns, per sample, the segment that looks like the
// role and sits where the role's offset to the target says; refits; finally lets the matcher
// choose as it would at test time.
Role BuildRole(const std::vector<Sample>& samples, int seed, int iterations) {
  std::vector<const Segment*> assigned(samples.size(), nullptr);
  for (size_t i = 0; i < samples.size(); ++i) {
    for (const Segment& s : samples[i].obs->segments) {
      if (s.geom_id == seed) assigned[i] = &s;
    }
  }
  for (int it = 0; it < iterations; ++it) {
    const SegmentMatcher m = FitMatcher(assigned);
    std::vector<Eigen::Vector3d> offsets;
    for (size_t i = 0; i < samples.size(); ++i) {
      if (assigned[i]) offsets.push_back(samples[i].target.position - assigned[i]->centroid);
    }
    if (offsets.empty()) break;
    const Eigen::Vector3d offset = MedianVector(offsets);
    std::vector<double> dev;
    for (const auto& o : offsets) dev.push_back((o - offset).norm());
    const double sigma = std::max(0.01, 1.5 * Median(dev));
    for (size_t i = 0; i < samples.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      const Segment* pick = nullptr;
      for (const Segment& s : samples[i].obs->segments) {
        const Eigen::Vector3d r = samples[i].target.position - s.centroid - offset;
        const double cost = m.Distance(s) + r.squaredNorm() / (sigma * sigma) / 3.0;
        if (cost < best) best = cost, pick = &s;
      }
      assigned[i] = pick;
    }
  }
  Role role;
  role.matcher = FitMatcher(assigned);
  role.picks.assign(samples.size(), nullptr);
  int hits = 0;
  double worst = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    double d = 0.0;
    const int k = role.matcher.Best(samples[i].obs->segments, &d);
    if (k < 0) continue;
    role.picks[i] = &samples[i].obs->segments[k];
    if (role.picks[i] == assigned[i]) ++hits;
    worst = std::max(worst, d);
  }
  role.matcher.hit_rate = samples.empty() ? 0.0 : static_cast<double>(hits) / samples.size();
  role.matcher.max_distance = worst;
  return role;
}

// The rotation vector of `q` relative to `base` (of q's two equivalent grasps, the nearer).
Eigen::Vector3d RelativeRotationVector(const Eigen::Quaterniond& base, Eigen::Quaterniond q) {
  if (Flipped(q).angularDistance(base) < q.angularDistance(base)) q = Flipped(q);
  Eigen::Quaterniond rel = base.conjugate() * q;
  if (rel.w() < 0) rel.coeffs() = -rel.coeffs();
  const Eigen::AngleAxisd aa(rel.normalized());
  return aa.angle() * aa.axis();
}

// Ridge regression of [offset, rotation vector] on [key - mean, 1] (the intercept unpenalised).
Eigen::Matrix<double, 6, 4> FitLinear(const std::vector<Eigen::Vector4d>& x,
                                      const std::vector<Eigen::Matrix<double, 6, 1>>& y,
                                      double ridge) {
  Eigen::Matrix4d xtx = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 6> xty = Eigen::Matrix<double, 4, 6>::Zero();
  for (size_t i = 0; i < x.size(); ++i) {
    xtx += x[i] * x[i].transpose();
    xty += x[i] * y[i].transpose();
  }
  for (int k = 0; k < 3; ++k) xtx(k, k) += ridge * x.size();
  return xtx.ldlt().solve(xty).transpose();
}

// Alternatives to the single offset: every sample with a key pick becomes an exemplar (kept
// also as fallbacks for the reach check); the nearest neighbour or the ridge regression on the
// key's position is chosen when its leave-one-out error (each sample predicted from the others)
// is clearly below the single offset's on the same samples.
void FitPredictor(const std::vector<const Segment*>& keys,
                  const std::vector<std::optional<Eigen::Vector3d>>& offsets,
                  const std::vector<std::optional<Eigen::Quaterniond>>& rotations,
                  const TrainOptions& options, PoseTarget& t) {
  std::vector<Exemplar> ex;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (!keys[i] || !offsets[i] || !rotations[i]) continue;
    ex.push_back({keys[i]->centroid, *offsets[i], rotations[i]->normalized()});
  }
  if (static_cast<int>(ex.size()) < options.min_exemplars) return;
  t.exemplars = ex;
  const size_t n = ex.size();
  t.key_mean = Eigen::Vector3d::Zero();
  for (const Exemplar& e : ex) t.key_mean += e.key;
  t.key_mean /= n;
  std::vector<Eigen::Vector4d> x(n);
  std::vector<Eigen::Matrix<double, 6, 1>> y(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] << ex[i].key - t.key_mean, 1.0;
    y[i] << ex[i].offset, RelativeRotationVector(t.rotation, ex[i].rotation);
  }
  auto rotation_of = [&](const Eigen::Vector3d& w) {
    return w.norm() < 1e-12
               ? t.rotation
               : (t.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())))
                     .normalized();
  };
  std::vector<double> knn_p, knn_r, lin_p, lin_r, single_p, single_r;
  for (size_t i = 0; i < n; ++i) {
    int nearest = -1;
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < n; ++j) {
      const double d = (ex[i].key - ex[j].key).squaredNorm();
      if (j != i && d < best) best = d, nearest = static_cast<int>(j);
    }
    knn_p.push_back(std::min((ex[i].offset - ex[nearest].offset).norm(), kErrorCap));
    knn_r.push_back(std::min(GripperAngle(ex[i].rotation, ex[nearest].rotation), kAngleCap));
    std::vector<Eigen::Vector4d> xo;
    std::vector<Eigen::Matrix<double, 6, 1>> yo;
    for (size_t j = 0; j < n; ++j) {
      if (j != i) xo.push_back(x[j]), yo.push_back(y[j]);
    }
    const Eigen::Matrix<double, 6, 1> v = FitLinear(xo, yo, options.ridge) * x[i];
    lin_p.push_back(std::min((ex[i].offset - v.head<3>()).norm(), kErrorCap));
    lin_r.push_back(std::min(GripperAngle(ex[i].rotation, rotation_of(v.tail<3>())), kAngleCap));
    single_p.push_back(std::min((ex[i].offset - t.offset).norm(), kErrorCap));
    single_r.push_back(std::min(GripperAngle(ex[i].rotation, t.rotation), kAngleCap));
  }
  t.linear = FitLinear(x, y, options.ridge);
  t.has_linear = true;
  auto score = [&](const std::vector<double>& p, const std::vector<double>& r) {
    return TrimmedMean(p) / options.max_step_position_error +
           TrimmedMean(r) / options.max_step_rotation_error;
  };
  const double single_score = score(single_p, single_r);
  const double knn_score = score(knn_p, knn_r);
  const double lin_score = score(lin_p, lin_r);
  const double bar = options.predictor_gain * single_score;
  if (std::min(knn_score, lin_score) >= bar) return;
  if (lin_score <= knn_score) {
    t.predictor = Predictor::kLinear;
    t.position_error = TrimmedMean(lin_p);
    t.rotation_error = TrimmedMean(lin_r);
  } else {
    t.predictor = Predictor::kNearest;
    t.position_error = TrimmedMean(knn_p);
    t.rotation_error = TrimmedMean(knn_r);
  }
}

// The grid's yaw centre moved to the middle of the training yaws (each taken as its equivalent
// nearest `center`, as the fit took them), when that keeps every one's equivalent: equally good
// on the training set, it leaves the most room before a test scene's yaw (a chest turned a
// little farther than any demonstration's) flips to the other equivalent, which would mirror
// the offset.
double CenteredYaw(const std::vector<const Segment*>& picks, double center) {
  double sum = 0.0;
  int n = 0;
  for (const Segment* s : picks) {
    if (!s) continue;
    sum += NearestEquivalent(s->yaw, s->yaw_period, center);
    ++n;
  }
  if (n == 0) return center;
  const double middle = sum / n;
  for (const Segment* s : picks) {
    if (s && std::abs(NearestEquivalent(s->yaw, s->yaw_period, middle) -
                      NearestEquivalent(s->yaw, s->yaw_period, center)) > 1e-9) {
      return center;
    }
  }
  return middle;
}

// True when the role is the object in the hand: in most samples the gripper is closed and the
// role's segment lies next to the TCP. It moves with the hand, so a pose relative to it is
// relative to the TCP, with the noise of how much of it the fingers hide; it is not a reference.
bool HeldInHand(const std::vector<Sample>& samples, const Role& role) {
  int held = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const DemoObservation& obs = *samples[i].obs;
    if (!obs.gripper_open && role.picks[i] &&
        (role.picks[i]->centroid - obs.tcp.position).norm() < kHeldDistance) {
      ++held;
    }
  }
  return 2 * held > static_cast<int>(samples.size());
}

// `held_references`: whether the object in the hand may be the reference (for contact moves:
// a lift, an insertion, are moves of the hand with what it holds).
PoseTarget FitTarget(const std::vector<Sample>& samples, const TrainOptions& options,
                     bool held_references) {
  // Seeds: geom ids seen in enough samples (ids are consistent within one training dataset).
  std::map<int, int> presence;
  for (const Sample& s : samples) {
    std::set<int> ids;
    for (const Segment& seg : s.obs->segments) ids.insert(seg.geom_id);
    for (int id : ids) ++presence[id];
  }
  std::vector<Role> roles;
  for (const auto& [id, n] : presence) {
    if (n >= options.min_presence * samples.size()) {
      roles.push_back(BuildRole(samples, id, options.refine_iterations));
    }
  }
  const std::vector<const Segment*> none(samples.size(), nullptr);
  PositionFit best_p = FitPosition(samples, none, PositionMode::kWorld, 0.0);
  int best_p_role = -1;
  auto consider_p = [&](const PositionFit& f, int role) {
    if (f.score < best_p.score) best_p = f, best_p_role = role;
  };
  consider_p(FitPosition(samples, none, PositionMode::kTcp, 0.0), -1);
  RotationFit best_r = FitRotation(samples, none, RotationMode::kWorld, 0.0);
  int best_r_role = -1;
  auto consider_r = [&](const RotationFit& f, int role) {
    if (f.score < best_r.score) best_r = f, best_r_role = role;
  };
  consider_r(FitRotation(samples, none, RotationMode::kTcp, 0.0), -1);
  for (size_t r = 0; r < roles.size(); ++r) {
    const int ri = static_cast<int>(r);
    if (!held_references && HeldInHand(samples, roles[r])) continue;
    // The trimmed mean hides a matcher that picks another object (the next drawer's side) in a
    // few samples; at test time such a pick sends the hand elsewhere.
    const double miss = 1.0 - roles[r].matcher.hit_rate;
    auto penalised_p = [&](PositionFit f) {
      f.score += kMissPenaltyM * miss;
      return f;
    };
    auto penalised_r = [&](RotationFit f) {
      f.score += kMissPenaltyRad * miss;
      return f;
    };
    consider_p(penalised_p(FitPosition(samples, roles[r].picks, PositionMode::kSegment, 0.0)), ri);
    for (int c = 0; c < kYawCenters; ++c) {
      const double center = M_PI * c / kYawCenters;
      consider_p(
          penalised_p(FitPosition(samples, roles[r].picks, PositionMode::kSegmentYaw, center)), ri);
      consider_r(
          penalised_r(FitRotation(samples, roles[r].picks, RotationMode::kSegmentYaw, center)), ri);
    }
  }
  PoseTarget t;
  t.position_mode = best_p.mode;
  t.offset = best_p.offset;
  t.position_yaw_center = best_p.mode == PositionMode::kSegmentYaw
                              ? CenteredYaw(roles[best_p_role].picks, best_p.yaw_center)
                              : best_p.yaw_center;
  t.position_error = best_p.error;
  if (best_p_role >= 0) t.position_reference = roles[best_p_role].matcher;
  t.rotation_mode = best_r.mode;
  t.rotation = best_r.rotation;
  t.rotation_yaw_center = best_r.mode == RotationMode::kSegmentYaw
                              ? CenteredYaw(roles[best_r_role].picks, best_r.yaw_center)
                              : best_r.yaw_center;
  t.rotation_error = best_r.error;
  if (best_r_role >= 0) t.rotation_reference = roles[best_r_role].matcher;
  std::vector<Eigen::Quaterniond> world;
  for (const Sample& s : samples) world.push_back(s.target.orientation);
  t.world_mean = MeanRotation(world);
  const int key_role = best_p_role >= 0 ? best_p_role : best_r_role;
  if (key_role >= 0) {
    FitPredictor(roles[key_role].picks, best_p.per, best_r.per, options, t);
  }
  if (t.position_mode != PositionMode::kWorld) {
    std::vector<double> z;
    for (const Sample& s : samples) z.push_back(s.target.position.z());
    const double height = Median(z);
    int near = 0;  // a stray demonstration (a different approach once) does not count
    for (double v : z) near += std::abs(v - height) <= options.max_fixed_height_spread;
    if (near >= kFixedHeightShare * z.size()) t.fixed_height = height;
  }
  return t;
}

// Keyframe indices of one demonstration per aligned step.
using Alignment = std::vector<int>;

// Splits at gripper changes; every phase is cut (or padded at its start) to the median length
// over the demos.
std::vector<Alignment> Align(const std::vector<const Demo*>& demos, std::vector<int>& kept) {
  // A keyframe the next one repeats (a pause, or arriving at a grasp pose and closing there as
  // two keyframes) is merged into the next, unless the gripper changes at it: some demos record
  // "arrive" and "close" as one keyframe, others as two, and the phases must line up.
  std::vector<std::vector<int>> used(demos.size());
  for (size_t d = 0; d < demos.size(); ++d) {
    const auto& kf = demos[d]->keyframes;
    bool prev = demos[d]->start.gripper_open;
    for (size_t k = 0; k < kf.size(); ++k) {
      const bool change = kf[k].gripper_open != prev;
      prev = kf[k].gripper_open;
      if (!change && k + 1 < kf.size() &&
          (kf[k].pose.position - kf[k + 1].pose.position).norm() < 0.008 &&
          kf[k].pose.orientation.angularDistance(kf[k + 1].pose.orientation) < 0.1) {
        continue;
      }
      used[d].push_back(static_cast<int>(k));
    }
  }
  std::vector<std::vector<int>> changes(demos.size());  // positions in used[d]
  std::map<int, int> count_votes;
  for (size_t d = 0; d < demos.size(); ++d) {
    bool prev = demos[d]->start.gripper_open;
    for (size_t u = 0; u < used[d].size(); ++u) {
      const bool open = demos[d]->keyframes[used[d][u]].gripper_open;
      if (open != prev) changes[d].push_back(static_cast<int>(u));
      prev = open;
    }
    ++count_votes[static_cast<int>(changes[d].size())];
  }
  int mode = 0, mode_n = -1;
  for (const auto& [c, n] : count_votes) {
    if (n > mode_n) mode = c, mode_n = n;
  }
  kept.clear();
  std::vector<std::vector<std::pair<int, int>>> phases;  // [begin, end) per phase per demo
  for (size_t d = 0; d < demos.size(); ++d) {
    if (static_cast<int>(changes[d].size()) != mode || used[d].empty()) continue;
    kept.push_back(static_cast<int>(d));
    std::vector<std::pair<int, int>> p;
    int begin = 0;
    for (int c : changes[d]) {
      p.emplace_back(begin, c + 1);
      begin = c + 1;
    }
    p.emplace_back(begin, static_cast<int>(used[d].size()));
    phases.push_back(p);
  }
  // Within a phase, the keyframes come in runs of one collision flag: contact moves (grasp,
  // lift, pull, sweep) and collision-checked moves. How many stops a checked run has depends on
  // the path the demonstrator's planner found, so every run is aligned at its own end (its last
  // keyframes: the planned move's target, the pre-grasp before an approach) to the median run
  // length, and the runs before it keep their place. A demo whose runs in a phase differ from
  // the most common pattern is aligned at the phase's end instead.
  struct Run {
    int begin = 0, end = 0;  // [begin, end) in used[d]
  };
  auto runs_of = [&](int i, int p) {
    const auto& kf = demos[kept[i]]->keyframes;
    const std::vector<int>& u = used[kept[i]];
    std::vector<Run> runs;
    for (int k = phases[i][p].first; k < phases[i][p].second; ++k) {
      if (runs.empty() ||
          kf[u[k]].ignore_collisions != kf[u[runs.back().end - 1]].ignore_collisions) {
        runs.push_back({k, k});
      }
      runs.back().end = k + 1;
    }
    return runs;
  };
  auto pattern_of = [&](int i, const std::vector<Run>& runs) {
    std::vector<bool> flags;
    for (const Run& r : runs)
      flags.push_back(demos[kept[i]]->keyframes[used[kept[i]][r.begin]].ignore_collisions);
    return flags;
  };
  const int n_kept = static_cast<int>(phases.size());
  std::vector<Alignment> out(n_kept);
  for (int p = 0; p <= mode; ++p) {
    std::vector<std::vector<Run>> runs(n_kept);
    std::vector<std::vector<bool>> patterns(n_kept);
    std::map<std::vector<bool>, int> pattern_votes;
    for (int i = 0; i < n_kept; ++i) {
      runs[i] = runs_of(i, p);
      patterns[i] = pattern_of(i, runs[i]);
      ++pattern_votes[patterns[i]];
    }
    std::vector<bool> pattern;
    int pattern_n = -1;
    for (const auto& [flags, n] : pattern_votes) {
      if (n > pattern_n) pattern = flags, pattern_n = n;
    }
    std::vector<int> run_lengths(pattern.size());
    for (size_t r = 0; r < pattern.size(); ++r) {
      std::vector<double> n;
      for (int i = 0; i < n_kept; ++i) {
        if (patterns[i] == pattern) n.push_back(runs[i][r].end - runs[i][r].begin);
      }
      run_lengths[r] = static_cast<int>(std::lround(Median(n)));
    }
    int total = 0;
    for (int l : run_lengths) total += l;
    for (int i = 0; i < n_kept; ++i) {
      const std::vector<int>& u = used[kept[i]];
      Alignment& a = out[i];
      const auto [first, last] = phases[i][p];
      if (first == last) {
        for (int j = 0; j < total; ++j) a.push_back(a.empty() ? 0 : a.back());  // hold
      } else if (patterns[i] == pattern) {
        for (size_t r = 0; r < pattern.size(); ++r) {
          for (int j = 0; j < run_lengths[r]; ++j) {
            a.push_back(u[std::max(runs[i][r].begin, runs[i][r].end - (run_lengths[r] - j))]);
          }
        }
      } else {
        for (int j = 0; j < total; ++j) a.push_back(u[std::max(first, last - (total - j))]);
      }
    }
  }
  return out;
}

SkillModel FitSkill(const std::vector<const Demo*>& demos, const TrainOptions& options) {
  SkillModel skill;
  skill.dataset = demos.front()->dataset;
  skill.variation = demos.front()->variation;
  skill.variation_name = demos.front()->variation_name;
  std::set<std::string> seen;
  for (const Demo* d : demos) {
    if (seen.insert(d->instruction).second) skill.instructions.push_back(d->instruction);
  }
  std::vector<int> kept;
  const std::vector<Alignment> alignment = Align(demos, kept);
  skill.episodes = static_cast<int>(kept.size());
  skill.dropped = static_cast<int>(demos.size() - kept.size());
  if (kept.empty()) return skill;
  const size_t steps = alignment.front().size();
  // Fits the kept steps; each is predicted from the observation after the previous kept one.
  auto fit = [&](const std::vector<bool>& keep) {
    std::vector<StepModel> out;
    std::vector<int> prev(kept.size(), -1);
    for (size_t j = 0; j < steps; ++j) {
      if (!keep[j]) continue;
      std::vector<Sample> action, goal;
      int open = 0, ignore = 0;
      for (size_t a = 0; a < kept.size(); ++a) {
        const Demo& d = *demos[kept[a]];
        const DemoObservation* obs = prev[a] < 0 ? &d.start : &d.keyframes[prev[a]].after;
        const DemoKeyframe& kf = d.keyframes[alignment[a][j]];
        action.push_back({obs, kf.pose});
        goal.push_back({obs, d.keyframes.back().pose});
        open += kf.gripper_open;
        ignore += kf.ignore_collisions;
        prev[a] = alignment[a][j];
      }
      StepModel step;
      const bool contact = 2 * ignore > static_cast<int>(kept.size());
      // A collision-checked move goes to a place in the scene (a carry, a placement), and so
      // does the skill's end: not relative to the object in the hand.
      step.action = FitTarget(action, options, /*held_references=*/contact);
      step.goal = FitTarget(goal, options, /*held_references=*/false);
      step.gripper_open_vote = static_cast<double>(open) / kept.size();
      step.ignore_collisions_vote = static_cast<double>(ignore) / kept.size();
      step.gripper_open = 2 * open >= static_cast<int>(kept.size());
      step.ignore_collisions = contact;
      out.push_back(std::move(step));
    }
    return out;
  };
  // Stops in the middle of a move (waypoints of a planned path, pauses) are keyframes by the
  // PerAct rule but vary from demo to demo: steps that no reference predicts well are dropped
  // (the executor then goes straight to the next one), except gripper changes and the last step.
  std::vector<bool> keep(steps, true);
  int start_open = 0;
  for (int a : kept) start_open += demos[a]->start.gripper_open;
  const bool start_state = 2 * start_open >= static_cast<int>(kept.size());
  for (;;) {
    std::vector<StepModel> fitted = fit(keep);
    int worst = -1;
    double worst_score = 1.0;
    bool prev_open = start_state;
    bool referenced = false;  // a kept step before this one is placed relative to an object
    // A kept step before this one checks collisions (a planned approach) or changes the
    // gripper: contact moves before it are the previous skill's retreat.
    bool approached = false;
    for (size_t j = 0, f = 0; j < steps; ++j) {
      if (!keep[j]) continue;
      const StepModel& st = fitted[f++];
      const bool change = st.gripper_open != prev_open;
      prev_open = st.gripper_open;
      const bool leading = (!referenced && st.action.position_mode == PositionMode::kTcp) ||
                           (!approached && st.ignore_collisions && !change);
      referenced = referenced || st.action.position_reference.has_value() || change;
      approached = approached || !st.ignore_collisions || change;
      if (change || j + 1 == steps) continue;
      // The step before a gripper change is the pre-grasp (or pre-release) pose: worth keeping
      // even when it is predicted less precisely.
      const bool before_change = f < fitted.size() && fitted[f].gripper_open != st.gripper_open;
      const double slack = before_change ? 2.5 : 1.0;
      double score = std::max(st.action.position_error / options.max_step_position_error,
                              st.action.rotation_error / options.max_step_rotation_error) /
                     slack;
      // A pause (stay where the last step ended) does nothing but spend the keyframe budget.
      const bool pause = st.action.position_mode == PositionMode::kTcp &&
                         st.action.offset.norm() < 0.004 &&
                         st.action.rotation_mode == RotationMode::kTcp &&
                         st.action.rotation.angularDistance(Eigen::Quaterniond::Identity()) < 0.05;
      // Contact moves (the demonstrator ignored collisions: lowering, sweeping, pushing) are
      // what the skill does, not waypoints of a path: kept even when they vary between
      // demonstrations (a sweep's lane follows the dirt), predicted as well as the data allow.
      if (st.ignore_collisions && options.keep_contact_moves) score = std::min(score, 0.999);
      if (pause) score = std::max(score, 1.0 + 1e-6);
      // Moves relative to wherever the robot was before any object is referenced, and contact
      // moves before the first approach, are the tail of the previous skill in the source
      // demonstration (its retreat), not part of this skill.
      if (leading) score = std::max(score, 1.0 + 2e-6);
      if (score > worst_score) worst_score = score, worst = static_cast<int>(j);
    }
    if (debug::LearnDebug()) {
      std::string line = fmt::format("{}/{}:", skill.dataset, skill.variation_name);
      for (size_t j = 0, f = 0; j < steps; ++j) {
        if (!keep[j]) continue;
        line += fmt::format(
            " {}:{}{:.1f}mm/{:.2f}", j, PositionModeName(fitted[f].action.position_mode),
            1000 * fitted[f].action.position_error, fitted[f].action.rotation_error);
        ++f;
      }
      fmt::print(stderr, "{} -> drop {}\n", line, worst);
    }
    if (worst < 0) {
      skill.steps = std::move(fitted);
      break;
    }
    keep[worst] = false;
  }
  return skill;
}

std::string DescribeMatcher(const std::optional<SegmentMatcher>& m) {
  if (!m) return "";
  return fmt::format(
      " ref[geom {} rgb {:.2f},{:.2f},{:.2f} size {:.0f}x{:.0f}x{:.0f} mm "
      "hit {:.0f}%]",
      m->training_geom, m->mean[6], m->mean[7], m->mean[8], 1000 * m->mean[3], 1000 * m->mean[4],
      1000 * m->mean[5], 100 * m->hit_rate);
}

}  // namespace

Demo DemoFromEpisode(const dataset::DatasetInfo& info, const dataset::Episode& episode,
                     RobotMask& mask, const SegmentOptions& options) {
  auto observe = [&](int frame_index, const std::string& what) {
    const dataset::Frame& frame = episode.frames.at(frame_index);
    if (frame.cameras.empty()) {
      throw std::invalid_argument(fmt::format(
          "{} episode {}: {} (frame {}) has no images; the learned policy trains on atomic "
          "datasets with images at the first frame and every keyframe (decobench decompose "
          "renders them)",
          info.task_id, episode.index, what, frame_index));
    }
    const policy::Observation obs = ObservationFromFrame(info, frame);
    DemoObservation out;
    out.segments = ExtractSegments(obs, mask, options);
    out.tcp = obs.tcp_pose;
    out.gripper_open = obs.gripper_open;
    return out;
  };
  Demo demo;
  demo.dataset = info.task_id;
  demo.variation = episode.variation;
  demo.variation_name = episode.variation_name;
  demo.instruction = episode.instruction;
  demo.episode = episode.index;
  if (episode.frames.empty()) {
    throw std::invalid_argument(
        fmt::format("{} episode {}: has no frames", info.task_id, episode.index));
  }
  demo.start = observe(0, "the first frame");
  for (size_t k = 0; k < episode.keyframes.size(); ++k) {
    const dataset::KeyframeAction& a = episode.keyframes[k];
    DemoKeyframe kf;
    kf.pose = PoseFrom(a.tcp_pose);
    kf.gripper_open = a.gripper_open != 0;
    kf.ignore_collisions = a.ignore_collisions != 0;
    kf.after = observe(a.frame_index, fmt::format("keyframe {}", k));
    demo.keyframes.push_back(std::move(kf));
  }
  return demo;
}

LearnedModel TrainFromDemos(const std::vector<Demo>& demos, const TrainOptions& options,
                            const TrainProgress& progress) {
  std::map<std::pair<std::string, int>, std::vector<const Demo*>> groups;
  for (const Demo& d : demos) groups[{d.dataset, d.variation}].push_back(&d);
  LearnedModel model;
  model.created_by = options.created_by;
  for (const auto& [key, group] : groups) {
    SkillModel skill = FitSkill(group, options);
    if (progress) {
      progress(fmt::format("fitted {}/{} ({}): {} episodes, {} steps{}", key.first,
                           skill.variation_name, key.second, skill.episodes, skill.steps.size(),
                           skill.dropped ? fmt::format(", {} left out (gripper changes unlike "
                                                       "the others)",
                                                       skill.dropped)
                                         : ""));
    }
    if (skill.steps.empty()) continue;
    model.skills.push_back(std::move(skill));
  }
  if (model.skills.empty()) {
    throw std::invalid_argument("training: no demonstration with keyframes to learn from");
  }
  return model;
}

std::vector<Demo> ReadDemos(const std::filesystem::path& data_dir, const TrainOptions& options,
                            const TrainProgress& progress) {
  if (!std::filesystem::is_directory(data_dir)) {
    throw std::invalid_argument(fmt::format(
        "--data {}: no such folder (make one with decobench decompose)", data_dir.string()));
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(data_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".hdf5") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::filesystem::path> chosen;
  if (options.tasks.empty()) {
    chosen = files;
  } else {
    for (const std::string& t : options.tasks) {
      const auto f = data_dir / (t + ".hdf5");
      if (std::find(files.begin(), files.end(), f) == files.end()) {
        throw std::invalid_argument(fmt::format("--tasks: {} has no dataset {}", t, f.string()));
      }
      chosen.push_back(f);
    }
  }
  if (chosen.empty()) {
    throw std::invalid_argument(
        fmt::format("--data {}: no *.hdf5 datasets in it", data_dir.string()));
  }
  RobotMask mask;
  std::vector<Demo> demos;
  for (const auto& f : chosen) {
    dataset::DatasetReader reader(f);
    int n = 0;
    for (int i : reader.EpisodeIndices()) {
      if (options.max_episodes > 0 && n >= options.max_episodes) break;
      const dataset::Episode ep = reader.ReadEpisode(i, true);
      if (!ep.success) continue;
      demos.push_back(DemoFromEpisode(reader.info(), ep, mask, options.segments));
      ++n;
    }
    if (progress) progress(fmt::format("read {}: {} episodes", f.filename().string(), n));
  }
  return demos;
}

LearnedModel Train(const std::filesystem::path& data_dir, const TrainOptions& options,
                   const TrainProgress& progress) {
  return TrainFromDemos(ReadDemos(data_dir, options, progress), options, progress);
}

std::string DescribeModel(const LearnedModel& model) {
  std::string out;
  for (const SkillModel& s : model.skills) {
    out += fmt::format("{}/{} ({} instructions, {} episodes, {} steps): \"{}\"\n", s.dataset,
                       s.variation_name, s.instructions.size(), s.episodes, s.steps.size(),
                       s.instructions.front());
    for (size_t j = 0; j < s.steps.size(); ++j) {
      const StepModel& st = s.steps[j];
      out += fmt::format(
          "  step {}: {} position {}{} ({:.1f} mm), rotation {}{} ({:.1f} deg), gripper {}, "
          "{}collision-checked\n",
          j, PredictorName(st.action.predictor), PositionModeName(st.action.position_mode),
          DescribeMatcher(st.action.position_reference), 1000 * st.action.position_error,
          RotationModeName(st.action.rotation_mode),
          st.action.rotation_mode == RotationMode::kSegmentYaw && st.action.rotation_reference &&
                  st.action.position_reference &&
                  st.action.rotation_reference->training_geom ==
                      st.action.position_reference->training_geom
              ? std::string(" (same ref)")
              : DescribeMatcher(st.action.rotation_reference),
          st.action.rotation_error * 180 / M_PI, st.gripper_open ? "open" : "closed",
          st.ignore_collisions ? "not " : "");
    }
  }
  return out;
}

}  // namespace decobench::learn
