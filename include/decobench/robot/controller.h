// Joint-space PD control of the Panda with gravity compensation and a rate-limited gripper.
#pragma once

#include <decobench/robot/panda.h>
#include <decobench/sim/simulation.h>

#include <functional>

namespace decobench::robot {

// Called after every physics step (e.g. by a recorder that subsamples to 20 Hz).
using StepObserver = std::function<void(const sim::Simulation&)>;

struct ControllerOptions {
  double finger_speed = 0.25;  // m/s at which the finger set-point moves
};

// Drives the arm's position servos and the two finger servos of one Simulation.
class Controller {
 public:
  // Resolves the Panda in `sim`'s model and holds the current configuration.
  explicit Controller(sim::Simulation& sim, ControllerOptions options = {});

  // Sets the arm joint set-point (clamped to the joint limits) and the desired joint velocity,
  // which is fed forward so that the servos track a moving set-point without lag.
  void SetArmTarget(const ArmConfig& q, const ArmConfig& velocity = ArmConfig::Zero());
  // Sets the arm set-point to the current configuration.
  void HoldCurrent();
  // Re-reads the whole controller state (arm set-point, gripper command and finger set-point)
  // from the simulation, e.g. after a state was restored: the next step depends on nothing else.
  void ResetToSimulation();
  // Commands the gripper open (fingers to 0.04 m) or closed (squeezing at the force limit).
  void SetGripperOpen(bool open);
  // Advances one physics step: gravity compensation, servo set-points, optional observer.
  void Step(const StepObserver& observer = nullptr);

  const ArmConfig& arm_target() const { return arm_target_; }
  bool gripper_commanded_open() const { return gripper_open_; }
  // Current finger set-point in metres (rate-limited toward the commanded goal).
  double finger_setpoint() const { return finger_setpoint_; }
  const PandaHandles& handles() const { return handles_; }
  sim::Simulation& sim() { return sim_; }

 private:
  sim::Simulation& sim_;
  ControllerOptions options_;
  PandaHandles handles_;
  ArmConfig arm_target_;
  ArmConfig arm_velocity_ = ArmConfig::Zero();
  ArmConfig kv_over_kp_;  // from the actuators' gains: ctrl = q + (kv/kp) * qdot_desired
  bool gripper_open_ = true;
  double finger_setpoint_ = kFingerOpen;
};

}  // namespace decobench::robot
