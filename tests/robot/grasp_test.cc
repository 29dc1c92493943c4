// A closed grasp must hold a 33 g block and a 0.4 kg box while the arm moves at full speed.
#include <decobench/robot/controller.h>
#include <decobench/robot/kinematics.h>
#include <decobench/robot/trajectory.h>
#include <decobench/sim/simulation.h>
#include <gtest/gtest.h>

namespace decobench::robot {
namespace {

class GraspTest : public ::testing::TestWithParam<const char*> {
 protected:
  GraspTest()
      : model_(sim::Model::FromFile(std::string(DECOBENCH_TEST_DATA_DIR) + "/robot/grasp_objects.xml")),
        sim_(model_) {
    sim_.Reset(model_->Id(mjOBJ_KEY, "home"));
  }

  // Moves the arm to an IK solution of `target` along a joint-space min-jerk trajectory.
  void MoveTo(Controller& ctl, const Pose& target, double speed, const StepObserver& obs = nullptr) {
    IkResult ik = kin_.Solve(target, ctl.handles().ArmQpos(sim_.d()));
    ASSERT_TRUE(ik.ok()) << target.ToString();
    RunTrajectory(ctl, {ctl.handles().ArmQpos(sim_.d()), ik.q}, speed, obs);
  }

  void RunTrajectory(Controller& ctl, std::vector<ArmConfig> path, double speed,
                     const StepObserver& obs = nullptr) {
    JointTrajectory traj(std::move(path), {speed, 0.1});
    const int steps = static_cast<int>(traj.duration() / sim_.timestep()) + 1;
    for (int i = 0; i <= steps; ++i) {
      ctl.SetArmTarget(traj.Sample(i * sim_.timestep()));
      ctl.Step(obs);
    }
    for (int i = 0; i < 250; ++i) ctl.Step(obs);  // settle
  }

  Eigen::Vector3d ObjectPos(int body) const {
    return Eigen::Map<const Eigen::Vector3d>(sim_.d()->xpos + 3 * body);
  }

  sim::ModelPtr model_;
  sim::Simulation sim_;
  Kinematics kin_;
};

TEST_P(GraspTest, HoldsObjectThroughLiftAndFullSpeedMotion) {
  const int body = model_->BodyId(GetParam());
  Controller ctl(sim_);
  for (int i = 0; i < 200; ++i) ctl.Step();  // let objects settle on the table
  const Pose down = kin_.ForwardTcp(PandaLimits::Home());  // top-down hand orientation
  Eigen::Vector3d object = ObjectPos(body);
  // Grasp 2.5 cm below the object's top so that the palm stays clear of it.
  const int geom = model_->get()->body_geomadr[body];
  const double half_height = model_->get()->geom_size[3 * geom + 2];
  const Eigen::Vector3d grasp = object + Eigen::Vector3d(0, 0, std::max(0.0, half_height - 0.025));

  MoveTo(ctl, {grasp + Eigen::Vector3d(0, 0, 0.12), down.orientation}, 0.5);
  MoveTo(ctl, {grasp, down.orientation}, 0.2);
  ctl.SetGripperOpen(false);
  for (int i = 0; i < 400; ++i) ctl.Step();
  const double opening = ctl.handles().FingerOpening(sim_.d());
  EXPECT_GT(opening, 0.01) << "fingers closed on nothing";

  const Pose tcp0 = ctl.handles().TcpPose(sim_.d());
  const Eigen::Vector3d grip_offset = tcp0.Inverse() * ObjectPos(body);
  double worst = 0.0;
  auto track = [&](const sim::Simulation& s) {
    Pose tcp = ctl.handles().TcpPose(s.d());
    worst = std::max(worst, (tcp.Inverse() * ObjectPos(body) - grip_offset).norm());
  };

  // Lift 20 cm.
  MoveTo(ctl, {tcp0.position + Eigen::Vector3d(0, 0, 0.2), tcp0.orientation}, 0.5, track);
  EXPECT_GT(ObjectPos(body).z(), object.z() + 0.18);

  // Full-speed joint motion back and forth for at least 2 s of simulated time.
  const ArmConfig a = ctl.handles().ArmQpos(sim_.d());
  ArmConfig b = a;
  b[0] += 0.9;
  b[3] += 0.3;
  b[6] -= 0.6;
  double start = sim_.time();
  while (sim_.time() - start < 2.0) {
    RunTrajectory(ctl, {ctl.handles().ArmQpos(sim_.d()), b, a}, 1.0, track);
  }
  EXPECT_LT(worst, 0.005) << GetParam() << " slipped by " << worst * 1000 << " mm";
  EXPECT_GT(ObjectPos(body).z(), object.z() + 0.15) << "object dropped";

  // Release: the object falls out of the open hand.
  ctl.SetGripperOpen(true);
  for (int i = 0; i < 500; ++i) ctl.Step();
  EXPECT_LT(ObjectPos(body).z(), object.z() + 0.05);
  sim_.CheckWarnings();
}

INSTANTIATE_TEST_SUITE_P(Objects, GraspTest, ::testing::Values("block", "box"));

}  // namespace
}  // namespace decobench::robot
