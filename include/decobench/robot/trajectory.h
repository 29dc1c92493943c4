// Time-parameterised joint paths: one minimum-jerk time scaling along a piecewise-linear path.
#pragma once

#include <decobench/robot/panda.h>

#include <vector>

namespace decobench::robot {

struct TrajectoryLimits {
  double speed_scale = 1.0;  // fraction of the Panda's joint velocity and acceleration limits
  double min_duration = 0.1; // seconds, so tiny moves still settle smoothly
};

// q(t) along the waypoints, starting and ending at rest. The duration is the shortest for which
// the minimum-jerk peak velocity and acceleration stay within the scaled joint limits.
class JointTrajectory {
 public:
  // Builds the trajectory; throws std::invalid_argument for fewer than one waypoint.
  JointTrajectory(std::vector<ArmConfig> waypoints, const TrajectoryLimits& limits = {});

  // Configuration at time t (clamped to [0, duration]); `velocity` (optional) receives dq/dt.
  ArmConfig Sample(double t, ArmConfig* velocity = nullptr) const;
  // Total duration in seconds.
  double duration() const { return duration_; }
  const std::vector<ArmConfig>& waypoints() const { return waypoints_; }

 private:
  std::vector<ArmConfig> waypoints_;
  std::vector<double> cumulative_;  // normalised path parameter at each waypoint, 0..1
  double duration_ = 0.0;
};

}  // namespace decobench::robot
