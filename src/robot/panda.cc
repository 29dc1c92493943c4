#include <decobench/config.h>
#include <decobench/robot/panda.h>

#include <fmt/format.h>

namespace decobench::robot {

ArmConfig PandaLimits::Lower() {
  return (ArmConfig() << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973).finished();
}
ArmConfig PandaLimits::Upper() {
  return (ArmConfig() << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973).finished();
}
ArmConfig PandaLimits::Velocity() {
  return (ArmConfig() << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61).finished();
}
ArmConfig PandaLimits::Acceleration() {
  return (ArmConfig() << 15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0).finished();
}
ArmConfig PandaLimits::Home() {
  return (ArmConfig() << 0.0, 0.1745, 0.0, -0.8727, 0.0, 1.2217, 0.7854).finished();
}

std::filesystem::path PandaModelPath() {
  return std::filesystem::path(kAssetDir) / "robot" / "panda.xml";
}

PandaHandles PandaHandles::Resolve(const sim::Model& model) {
  const mjModel* m = model.get();
  PandaHandles h;
  for (int i = 0; i < kArmDof; ++i) {
    int joint = model.JointId(fmt::format("panda_joint{}", i + 1));
    h.arm_qpos[i] = m->jnt_qposadr[joint];
    h.arm_dof[i] = m->jnt_dofadr[joint];
    h.arm_actuator[i] = model.ActuatorId(fmt::format("panda_act{}", i + 1));
  }
  for (int i = 0; i < 2; ++i) {
    int joint = model.JointId(fmt::format("panda_finger_joint{}", i + 1));
    h.finger_qpos[i] = m->jnt_qposadr[joint];
    h.finger_dof[i] = m->jnt_dofadr[joint];
    h.finger_actuator[i] = model.ActuatorId(fmt::format("panda_finger_act{}", i + 1));
  }
  h.base_body = model.BodyId("panda_link0");
  h.hand_body = model.BodyId("panda_hand");
  h.left_finger_body = model.BodyId("panda_left_finger");
  h.right_finger_body = model.BodyId("panda_right_finger");
  h.tcp_site = model.SiteId("tcp");
  return h;
}

ArmConfig PandaHandles::ArmQpos(const mjData* d) const {
  ArmConfig q;
  for (int i = 0; i < kArmDof; ++i) q[i] = d->qpos[arm_qpos[i]];
  return q;
}

ArmConfig PandaHandles::ArmQvel(const mjData* d) const {
  ArmConfig v;
  for (int i = 0; i < kArmDof; ++i) v[i] = d->qvel[arm_dof[i]];
  return v;
}

void PandaHandles::SetArmQpos(mjData* d, const ArmConfig& q) const {
  for (int i = 0; i < kArmDof; ++i) d->qpos[arm_qpos[i]] = q[i];
}

double PandaHandles::FingerOpening(const mjData* d) const {
  return 0.5 * (d->qpos[finger_qpos[0]] + d->qpos[finger_qpos[1]]);
}

Pose PandaHandles::TcpPose(const mjData* d) const {
  return Pose::FromMujocoMat(d->site_xpos + 3 * tcp_site, d->site_xmat + 9 * tcp_site);
}

Pose PandaHandles::BasePose(const mjData* d) const {
  return Pose::FromMujoco(d->xpos + 3 * base_body, d->xquat + 4 * base_body);
}

}  // namespace decobench::robot
