// Forward and inverse kinematics of the Panda TCP on MuJoCo Jacobians.
// Uses a private robot-only model (assets/robot/panda.xml), whose base pose is the same world pose
// that every scene includes, so poses are world-frame poses of the scenes.
#pragma once

#include <decobench/robot/panda.h>
#include <decobench/sim/pose.h>

#include <functional>
#include <memory>
#include <string>

namespace decobench::robot {

enum class IkStatus {
  kSolved,        // within tolerance
  kOutOfReach,    // the position is provably beyond the arm's reach
  kNotConverged,  // no attempt met the tolerance (possibly unreachable orientation or limits)
  kRejected,      // solutions were found but every one was rejected by the caller's filter
};

// Name of an IK status, e.g. "out_of_reach".
const char* IkStatusName(IkStatus status);

struct IkOptions {
  int max_iterations = 200;          // per attempt
  int max_attempts = 24;             // seed, home, then deterministic random restarts
  double position_tolerance = 2e-4;  // metres
  double rotation_tolerance = 2e-3;  // radians
  double damping = 0.02;             // DLS lambda
  double null_space_gain = 0.3;      // pull toward `PandaLimits::Home()` in the null space
  double null_space_tolerance = 2e-3;  // stop the pull once its step is this small (rad)
  double max_step = 0.25;            // max joint change per iteration (rad)
  unsigned seed = 1;                 // restarts are reproducible
};

struct IkResult {
  IkStatus status = IkStatus::kNotConverged;
  ArmConfig q = ArmConfig::Zero();
  double position_error = 0.0;  // metres
  double rotation_error = 0.0;  // radians
  int iterations = 0;           // total over attempts
  int attempts = 0;
  bool ok() const { return status == IkStatus::kSolved; }
};

// Not thread-safe (owns a scratch mjData): use one instance per thread.
class Kinematics {
 public:
  // Loads the robot-only model; throws MujocoError if it is missing or malformed.
  Kinematics();
  // Uses a given robot-only model instead of the shipped one (tests).
  explicit Kinematics(sim::ModelPtr robot_model);
  ~Kinematics();
  Kinematics(const Kinematics&) = delete;
  Kinematics& operator=(const Kinematics&) = delete;

  // World pose of the TCP (centre between the fingertips) at configuration q.
  Pose ForwardTcp(const ArmConfig& q);
  // World pose of an arbitrary body of the robot model at q.
  Pose ForwardBody(const ArmConfig& q, const std::string& body);
  // 6x7 TCP Jacobian (linear rows first) in the world frame at q.
  Eigen::Matrix<double, 6, kArmDof> Jacobian(const ArmConfig& q);

  // Damped-least-squares IK with joint-limit clamping and null-space motion toward home.
  // `accept` (optional) filters solutions, e.g. to reject configurations in collision.
  IkResult Solve(const Pose& target, const ArmConfig& seed, const IkOptions& options = {},
                 const std::function<bool(const ArmConfig&)>& accept = nullptr);

  // Centre of the shoulder (joint 2) in the world frame, for reach checks.
  Eigen::Vector3d ShoulderPosition() const { return shoulder_; }
  // Conservative radius of the TCP's reachable sphere around the shoulder.
  static constexpr double kMaxReach = 1.08;

 private:
  struct Attempt;
  bool Iterate(const Pose& target, ArmConfig& q, const IkOptions& options, double& pos_err,
               double& rot_err, int& iterations);
  void SetQ(const ArmConfig& q);

  sim::ModelPtr model_;
  mjData* data_ = nullptr;
  PandaHandles handles_;
  Eigen::Vector3d shoulder_;
  std::vector<mjtNum> jacp_, jacr_;
};

}  // namespace decobench::robot
