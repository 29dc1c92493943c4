#include <decobench/robot/controller.h>

#include <algorithm>

namespace decobench::robot {

Controller::Controller(sim::Simulation& sim, ControllerOptions options)
    : sim_(sim), options_(options), handles_(PandaHandles::Resolve(sim.model())) {
  ResetToSimulation();
  const mjModel* m = sim_.m();
  for (int i = 0; i < kArmDof; ++i) {
    const int a = handles_.arm_actuator[i];
    kv_over_kp_[i] = -m->actuator_biasprm[a * mjNBIAS + 2] / m->actuator_gainprm[a * mjNGAIN];
  }
}

void Controller::SetArmTarget(const ArmConfig& q, const ArmConfig& velocity) {
  arm_target_ = q.cwiseMax(PandaLimits::Lower()).cwiseMin(PandaLimits::Upper());
  arm_velocity_ = velocity;
}

void Controller::HoldCurrent() {
  arm_target_ = handles_.ArmQpos(sim_.d());
  arm_velocity_.setZero();
}

void Controller::ResetToSimulation() {
  HoldCurrent();
  finger_setpoint_ = handles_.FingerOpening(sim_.d());
  gripper_open_ = GripperOpenAt(finger_setpoint_);
}

void Controller::SetGripperOpen(bool open) { gripper_open_ = open; }

void Controller::Step(const StepObserver& observer) {
  const double goal = gripper_open_ ? kFingerOpen : kFingerSqueeze;
  const double max_move = options_.finger_speed * sim_.timestep();
  finger_setpoint_ += std::clamp(goal - finger_setpoint_, -max_move, max_move);

  mjData* d = sim_.d();
  for (int i = 0; i < kArmDof; ++i) {
    d->ctrl[handles_.arm_actuator[i]] = arm_target_[i] + kv_over_kp_[i] * arm_velocity_[i];
  }
  for (int i = 0; i < 2; ++i) d->ctrl[handles_.finger_actuator[i]] = finger_setpoint_;

  // Gravity and Coriolis compensation: qfrc_bias is current between mj_step1 and mj_step2.
  sim_.Step([this](sim::Simulation& s) {
    mjData* dd = s.d();
    for (int i = 0; i < kArmDof; ++i) {
      dd->qfrc_applied[handles_.arm_dof[i]] = dd->qfrc_bias[handles_.arm_dof[i]];
    }
    for (int i = 0; i < 2; ++i) {
      dd->qfrc_applied[handles_.finger_dof[i]] = dd->qfrc_bias[handles_.finger_dof[i]];
    }
  });
  if (observer) observer(sim_);
}

}  // namespace decobench::robot
