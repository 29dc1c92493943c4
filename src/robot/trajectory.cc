#include <decobench/robot/trajectory.h>

#include <algorithm>
#include <stdexcept>

namespace decobench::robot {
namespace {

// Peak velocity and peak acceleration of the minimum-jerk profile over distance D in time T are
// 1.875 D / T and 5.7735 D / T^2.
constexpr double kMinJerkPeak = 1.875;
constexpr double kMinJerkPeakAccel = 5.7735;

double MinJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

// d MinJerk / d tau.
double MinJerkRate(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
}

}  // namespace

JointTrajectory::JointTrajectory(std::vector<ArmConfig> waypoints, const TrajectoryLimits& limits)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("JointTrajectory needs at least one waypoint");
  const ArmConfig vmax = PandaLimits::Velocity() * limits.speed_scale;
  const ArmConfig amax = PandaLimits::Acceleration() * limits.speed_scale;
  ArmConfig joint_travel = ArmConfig::Zero();
  // Path length measured in "seconds at full speed": each segment costs its slowest joint's time.
  cumulative_.assign(waypoints_.size(), 0.0);
  for (size_t i = 1; i < waypoints_.size(); ++i) {
    ArmConfig dq = (waypoints_[i] - waypoints_[i - 1]).cwiseAbs();
    cumulative_[i] = cumulative_[i - 1] + dq.cwiseQuotient(vmax).maxCoeff();
    joint_travel += dq;
  }
  const double total = cumulative_.back();
  // Short moves are bounded by acceleration, long ones by velocity.
  const double accel_time =
      (kMinJerkPeakAccel * joint_travel.cwiseQuotient(amax)).cwiseSqrt().maxCoeff();
  duration_ = std::max({limits.min_duration, kMinJerkPeak * total, accel_time});
  if (total > 0) {
    for (double& c : cumulative_) c /= total;
  }
}

ArmConfig JointTrajectory::Sample(double t, ArmConfig* velocity) const {
  if (velocity) velocity->setZero();
  if (waypoints_.size() == 1 || cumulative_.back() <= 0.0) return waypoints_.back();
  const double tau = t / duration_;
  const double s = MinJerk(tau);
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  if (it == cumulative_.end()) return waypoints_.back();
  size_t i = std::max<size_t>(1, it - cumulative_.begin());
  const double span = cumulative_[i] - cumulative_[i - 1];
  const double alpha = span > 0 ? (s - cumulative_[i - 1]) / span : 1.0;
  const ArmConfig segment = waypoints_[i] - waypoints_[i - 1];
  if (velocity && span > 0) *velocity = segment * (MinJerkRate(tau) / (duration_ * span));
  return waypoints_[i - 1] + alpha * segment;
}

}  // namespace decobench::robot
