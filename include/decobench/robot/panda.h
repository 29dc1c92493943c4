// Franka Panda constants and the name -> id handles of the Panda inside any scene model.
#pragma once

#include <decobench/sim/model.h>
#include <decobench/sim/pose.h>

#include <Eigen/Core>
#include <array>
#include <filesystem>

namespace decobench::robot {

inline constexpr int kArmDof = 7;
using ArmConfig = Eigen::Matrix<double, kArmDof, 1>;

// Datasheet values (facts sheet §6).
struct PandaLimits {
  static ArmConfig Lower();
  static ArmConfig Upper();
  // Joint velocity limits in rad/s.
  static ArmConfig Velocity();
  // Joint acceleration limits in rad/s^2.
  static ArmConfig Acceleration();
  // The RLBench-style start pose.
  static ArmConfig Home();
};

inline constexpr double kFingerOpen = 0.04;     // metres per finger, fully open
inline constexpr double kFingerSqueeze = -0.03; // set-point when closing: the force limit caps the grip
// RLBench's binary gripper state: open when the opening exceeds this fraction of full.
inline constexpr double kGripperOpenFraction = 0.9;
// The binary gripper state of a finger opening (metres per finger): the one rule every part uses.
inline constexpr bool GripperOpenAt(double finger_opening) {
  return finger_opening > kGripperOpenFraction * kFingerOpen;
}

// Path of the robot-only MJCF (used for IK and by every scene through <include>).
std::filesystem::path PandaModelPath();

// Ids of the Panda's joints, actuators, bodies and TCP site inside one compiled model.
struct PandaHandles {
  std::array<int, kArmDof> arm_qpos{}, arm_dof{}, arm_actuator{};
  std::array<int, 2> finger_qpos{}, finger_dof{}, finger_actuator{};
  int base_body = -1, hand_body = -1, left_finger_body = -1, right_finger_body = -1;
  int tcp_site = -1;

  // Resolves every name once; throws MujocoError naming the first missing element.
  static PandaHandles Resolve(const sim::Model& model);

  // Arm joint positions from mjData.
  ArmConfig ArmQpos(const mjData* d) const;
  // Arm joint velocities from mjData.
  ArmConfig ArmQvel(const mjData* d) const;
  // Writes arm joint positions (does not run forward kinematics).
  void SetArmQpos(mjData* d, const ArmConfig& q) const;
  // Mean opening of the two fingers in metres (0 closed .. 0.04 open).
  double FingerOpening(const mjData* d) const;
  // TCP pose in the world frame from the current kinematics of `d`.
  Pose TcpPose(const mjData* d) const;
  // Robot base pose in the world frame.
  Pose BasePose(const mjData* d) const;
};

}  // namespace decobench::robot
