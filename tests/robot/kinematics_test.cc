// FK against an independent modified-DH computation, and IK round trips.
#include <decobench/robot/kinematics.h>
#include <decobench/sim/simulation.h>
#include <decobench/config.h>
#include <gtest/gtest.h>

#include <random>

namespace decobench::robot {
namespace {

// The Franka modified-DH table (a, d, alpha) written out independently of the MJCF.
Eigen::Matrix4d DhTcp(const ArmConfig& q) {
  const double a[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[7] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  auto rot_x = [](double t) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 3>(0, 0) = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
    return m;
  };
  auto rot_z = [](double t) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 3>(0, 0) = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return m;
  };
  auto trans = [](double x, double y, double z) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 1>(0, 3) = Eigen::Vector3d(x, y, z);
    return m;
  };
  Eigen::Matrix4d t = trans(-0.3, 0, 0.752);  // robot base on the table
  for (int i = 0; i < 7; ++i) t = t * rot_x(alpha[i]) * trans(a[i], 0, 0) * rot_z(q[i]) * trans(0, 0, d[i]);
  t = t * trans(0, 0, 0.107) * rot_z(-M_PI / 4) * trans(0, 0, 0.1034);  // flange, hand, TCP
  return t;
}

std::vector<ArmConfig> RandomConfigs(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<ArmConfig> out;
  const ArmConfig lo = PandaLimits::Lower(), hi = PandaLimits::Upper();
  for (int k = 0; k < n; ++k) {
    ArmConfig q;
    for (int i = 0; i < 7; ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
    out.push_back(q);
  }
  return out;
}

TEST(KinematicsTest, ForwardMatchesDhTable) {
  Kinematics kin;
  std::vector<ArmConfig> configs = RandomConfigs(20, 7);
  configs.push_back(ArmConfig::Zero());
  configs.push_back(PandaLimits::Home());
  for (const ArmConfig& q : configs) {
    Eigen::Matrix4d expected = DhTcp(q);
    Pose got = kin.ForwardTcp(q);
    EXPECT_LT((got.position - expected.block<3, 1>(0, 3)).norm(), 1e-3) << q.transpose();
    Eigen::Quaterniond qe(Eigen::Matrix3d(expected.block<3, 3>(0, 0)));
    EXPECT_LT(AngleBetween(got.orientation, qe) * 180 / M_PI, 0.1) << q.transpose();
  }
}

TEST(KinematicsTest, SceneModelAgreesWithRobotOnlyModel) {
  auto model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/workspace.xml");
  sim::Simulation sim(model);
  PandaHandles handles = PandaHandles::Resolve(*model);
  Kinematics kin;
  for (const ArmConfig& q : RandomConfigs(10, 3)) {
    handles.SetArmQpos(sim.d(), q);
    sim.Forward();
    Pose scene = handles.TcpPose(sim.d());
    Pose robot = kin.ForwardTcp(q);
    EXPECT_LT((scene.position - robot.position).norm(), 1e-9);
    EXPECT_LT(AngleBetween(scene.orientation, robot.orientation), 1e-9);
  }
}

TEST(KinematicsTest, JacobianMatchesFiniteDifferences) {
  Kinematics kin;
  ArmConfig q = PandaLimits::Home();
  auto j = kin.Jacobian(q);
  const double h = 1e-6;
  for (int c = 0; c < 7; ++c) {
    ArmConfig qp = q, qm = q;
    qp[c] += h;
    qm[c] -= h;
    Eigen::Vector3d dp = (kin.ForwardTcp(qp).position - kin.ForwardTcp(qm).position) / (2 * h);
    EXPECT_LT((dp - j.block<3, 1>(0, c)).norm(), 1e-5) << "column " << c;
  }
}

TEST(KinematicsTest, InverseRoundTripOnRandomReachablePoses) {
  Kinematics kin;
  int solved = 0;
  const auto configs = RandomConfigs(200, 11);
  for (const ArmConfig& q_true : configs) {
    Pose target = kin.ForwardTcp(q_true);
    IkResult r = kin.Solve(target, PandaLimits::Home());
    ASSERT_TRUE(r.ok()) << "IK failed (" << IkStatusName(r.status) << ") for q=" << q_true.transpose()
                        << " pos err " << r.position_error << " rot err " << r.rotation_error;
    Pose got = kin.ForwardTcp(r.q);
    EXPECT_LT((got.position - target.position).norm(), 1e-3);
    EXPECT_LT(AngleBetween(got.orientation, target.orientation) * 180 / M_PI, 1.0);
    EXPECT_TRUE(((r.q - PandaLimits::Lower()).array() >= 0).all());
    EXPECT_TRUE(((PandaLimits::Upper() - r.q).array() >= 0).all());
    ++solved;
  }
  EXPECT_EQ(solved, 200);
}

TEST(KinematicsTest, UnreachablePosesAreReportedAsSuch) {
  Kinematics kin;
  Pose home = kin.ForwardTcp(PandaLimits::Home());
  for (Eigen::Vector3d offset : {Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(0, -1.4, 0.3),
                                 Eigen::Vector3d(0.3, 0.3, 1.2)}) {
    Pose target{home.position + offset, home.orientation};
    IkResult r = kin.Solve(target, PandaLimits::Home());
    EXPECT_EQ(r.status, IkStatus::kOutOfReach) << offset.transpose();
    EXPECT_FALSE(r.ok());
  }
}

TEST(KinematicsTest, AcceptFilterRejectsEverySolution) {
  Kinematics kin;
  Pose target = kin.ForwardTcp(PandaLimits::Home());
  IkOptions options;
  options.max_attempts = 3;
  IkResult r = kin.Solve(target, PandaLimits::Home(), options, [](const ArmConfig&) { return false; });
  EXPECT_EQ(r.status, IkStatus::kRejected);
}

TEST(KinematicsTest, WithoutNullSpacePullSolutionStaysNearSeed) {
  Kinematics kin;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.03);
  IkOptions options;
  options.null_space_gain = 0.0;
  for (const ArmConfig& q_true : RandomConfigs(30, 21)) {
    ArmConfig seed = q_true;
    for (int i = 0; i < 7; ++i) seed[i] += noise(rng);
    seed = seed.cwiseMax(PandaLimits::Lower()).cwiseMin(PandaLimits::Upper());
    IkResult r = kin.Solve(kin.ForwardTcp(q_true), seed, options);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.attempts, 1) << "needed a restart from a nearby seed";
    EXPECT_LT((r.q - seed).norm(), 0.3) << q_true.transpose();
  }
}

TEST(KinematicsTest, NullSpacePullMovesTowardHome) {
  Kinematics kin;
  const ArmConfig home = PandaLimits::Home();
  ArmConfig away = home;
  away[0] += 0.4;
  away[2] -= 0.4;  // joints 1 and 3 together: a large self-motion component
  Pose target = kin.ForwardTcp(away);
  IkOptions no_pull;
  no_pull.null_space_gain = 0.0;
  IkResult plain = kin.Solve(target, away, no_pull);
  IkResult pulled = kin.Solve(target, away);
  ASSERT_TRUE(plain.ok());
  ASSERT_TRUE(pulled.ok());
  EXPECT_LT((pulled.q - home).norm(), (plain.q - home).norm() - 0.05);
}

}  // namespace
}  // namespace decobench::robot
