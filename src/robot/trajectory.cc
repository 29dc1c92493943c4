#include <decobench/robot/trajectory.h>

#include <algorithm>
#include <stdexcept>

namespace decobench::robot {
namespace {

// Peak velocity of the minimum-jerk profile relative to its mean velocity.
constexpr double kMinJerkPeak = 1.875;

double MinJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

}  // namespace

JointTrajectory::JointTrajectory(std::vector<ArmConfig> waypoints, const TrajectoryLimits& limits)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("JointTrajectory needs at least one waypoint");
  const ArmConfig vmax = PandaLimits::Velocity() * limits.speed_scale;
  // Path length measured in "seconds at full speed": each segment costs its slowest joint's time.
  cumulative_.assign(waypoints_.size(), 0.0);
  for (size_t i = 1; i < waypoints_.size(); ++i) {
    ArmConfig dq = (waypoints_[i] - waypoints_[i - 1]).cwiseAbs();
    cumulative_[i] = cumulative_[i - 1] + dq.cwiseQuotient(vmax).maxCoeff();
  }
  const double total = cumulative_.back();
  duration_ = std::max(limits.min_duration, kMinJerkPeak * total);
  if (total > 0) {
    for (double& c : cumulative_) c /= total;
  }
}

ArmConfig JointTrajectory::Sample(double t) const {
  if (waypoints_.size() == 1 || cumulative_.back() <= 0.0) return waypoints_.back();
  const double s = MinJerk(t / duration_);
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  if (it == cumulative_.end()) return waypoints_.back();
  size_t i = std::max<size_t>(1, it - cumulative_.begin());
  const double span = cumulative_[i] - cumulative_[i - 1];
  const double alpha = span > 0 ? (s - cumulative_[i - 1]) / span : 1.0;
  return waypoints_[i - 1] + alpha * (waypoints_[i] - waypoints_[i - 1]);
}

}  // namespace decobench::robot
