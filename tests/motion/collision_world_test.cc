#include <decobench/config.h>
#include <decobench/motion/collision_world.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace decobench::motion {
namespace {

using Kind = CollisionReport::Kind;

std::filesystem::path SceneDir() { return std::filesystem::path(kAssetDir) / "scenes"; }

sim::ModelPtr Workspace() {
  static const sim::ModelPtr model = sim::Model::FromFile(SceneDir() / "workspace.xml");
  return model;
}

// The workspace (table, floor, Panda) plus `extra` inside <worldbody>.
sim::ModelPtr WorkspaceWith(const std::string& extra) {
  std::string xml = R"(<mujoco model="motion_test">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <worldbody>)" + extra + R"(</worldbody>
</mujoco>)";
  return sim::Model::FromXmlString(xml, SceneDir(), "motion_test_scene");
}

JointVector Home() {
  JointVector q;
  q << 0, 0.1745, 0, -0.8727, 0, 1.2217, 0.7854;
  return q;
}

// Hand pushed 10 cm into the table top.
JointVector HandInTable() {
  JointVector q;
  q << 0, 0.9, 0, -2.0, 0, 2.9, 0.785;
  return q;
}

// Elbow folded fully: the hand comes back onto the shoulder (link1).
JointVector Folded() {
  JointVector q;
  q << 0, 0, 0, -3.0, 0, 0.5, 0.7854;
  return q;
}

// Hand pointing down to the left of the base, well clear of everything.
JointVector Side() {
  JointVector q;
  q << 0.8, -0.3, 0, -2.356, 0, 1.571, 0.785;
  return q;
}

struct Pose {
  Eigen::Vector3d pos;
  Eigen::Quaterniond quat;
  // World position of a point given in this frame.
  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const { return pos + quat * p; }
};

// World pose of body `body` with the arm at `q` (fingers at the model's qpos0) via MuJoCo.
Pose BodyPose(const sim::ModelPtr& model, const JointVector& q, const std::string& body) {
  const mjModel* m = model->get();
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 7; ++i) {
    d->qpos[m->jnt_qposadr[model->JointId("panda_joint" + std::to_string(i + 1))]] = q[i];
  }
  mj_kinematics(m, d);
  int b = model->BodyId(body);
  Pose pose{Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]),
            Eigen::Quaterniond(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2],
                               d->xquat[4 * b + 3])};
  mj_deleteData(d);
  return pose;
}

std::string Vec(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", v.x(), v.y(), v.z()); }
std::string Quat(const Eigen::Quaterniond& q) {
  return fmt::format("{} {} {} {}", q.w(), q.x(), q.y(), q.z());
}

bool IsHandBody(const std::string& body) {
  return body == "panda_hand" || body == "panda_left_finger" || body == "panda_right_finger";
}

JointVector RandomConfig(const CollisionWorld& world, std::mt19937& rng) {
  JointVector q;
  for (int i = 0; i < 7; ++i) {
    q[i] = std::uniform_real_distribution<double>(world.lower_limits()[i],
                                                  world.upper_limits()[i])(rng);
  }
  return q;
}

TEST(CollisionWorldTest, HomeIsCollisionFree) {
  CollisionWorld world(Workspace());
  EXPECT_FALSE(world.InCollision(Home()));
  CollisionReport report = world.CheckCollision(Home());
  EXPECT_EQ(report.kind, Kind::kNone) << report.Describe();
  EXPECT_EQ(report.Describe(), "collision-free");
}

TEST(CollisionWorldTest, JointLimitsComeFromTheModel) {
  CollisionWorld world(Workspace());
  EXPECT_DOUBLE_EQ(world.lower_limits()[3], -3.0718);
  EXPECT_DOUBLE_EQ(world.upper_limits()[3], -0.0698);
  EXPECT_DOUBLE_EQ(world.upper_limits()[5], 3.7525);
  EXPECT_EQ(world.arm_joint_names().front(), "panda_joint1");
}

TEST(CollisionWorldTest, HandInTableCollidesAndReportNamesTableAndHand) {
  CollisionWorld world(Workspace());
  EXPECT_TRUE(world.InCollision(HandInTable()));
  CollisionReport report = world.CheckCollision(HandInTable());
  ASSERT_EQ(report.kind, Kind::kRobotScene) << report.Describe();
  EXPECT_EQ(report.geom_b_name, "table_top") << report.Describe();
  EXPECT_EQ(report.body_b_name, "table");
  EXPECT_TRUE(IsHandBody(report.body_a_name)) << report.Describe();
  EXPECT_NE(report.Describe().find("table_top"), std::string::npos);
}

TEST(CollisionWorldTest, FoldedArmSelfCollides) {
  CollisionWorld world(Workspace());
  CollisionReport report = world.CheckCollision(Folded());
  ASSERT_EQ(report.kind, Kind::kSelf) << report.Describe();
  EXPECT_EQ(report.body_a_name, "panda_hand") << report.Describe();
  EXPECT_EQ(report.body_b_name, "panda_link1") << report.Describe();
  EXPECT_GT(world.num_self_collision_pairs(), 50);
}

TEST(CollisionWorldTest, ExcludedBodyPairIsNotChecked) {
  CollisionWorldOptions options;
  options.excluded_body_pairs = {{"panda_link1", "panda_hand"}};
  CollisionWorld world(Workspace(), options);
  CollisionReport report = world.CheckCollision(Folded());
  EXPECT_FALSE(report.body_a_name == "panda_hand" && report.body_b_name == "panda_link1")
      << report.Describe();
}

// Planner geometry = simulator geometry: FCL's robot-vs-scene verdict matches MuJoCo's contacts.
TEST(CollisionWorldTest, RobotSceneVerdictMatchesMujocoContacts) {
  sim::ModelPtr model = Workspace();
  const mjModel* m = model->get();
  CollisionWorld world(model);
  mjData* d = mj_makeData(m);
  const int root = model->BodyId("panda_link0");
  std::mt19937 rng(11);
  int compared = 0, disagreements = 0, collisions = 0;
  for (int k = 0; k < 3000; ++k) {
    JointVector q = RandomConfig(world, rng);
    CollisionReport report = world.CheckCollision(q);
    if (report.kind == Kind::kSelf) continue;  // MuJoCo does not model self-contacts here
    for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
    mj_kinematics(m, d);
    mj_collision(m, d);
    bool mujoco = false;
    for (int c = 0; c < d->ncon; ++c) {
      int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
      if (b1 != root && b2 != root && d->contact[c].dist < 0) mujoco = true;
    }
    ++compared;
    collisions += mujoco;
    disagreements += mujoco != report.in_collision();
  }
  mj_deleteData(d);
  EXPECT_GT(compared, 2000);
  EXPECT_GT(collisions, 100);
  EXPECT_LE(disagreements, compared / 500) << disagreements << " of " << compared;
}

// The same for self-collision: a Panda whose geoms also collide with each other in MuJoCo.
TEST(CollisionWorldTest, SelfCollisionVerdictMatchesMujocoContacts) {
  std::ifstream in(std::filesystem::path(kAssetDir) / "robot" / "panda.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  size_t at = xml.find(R"(conaffinity="0")");
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, 15, R"(conaffinity="1")");
  sim::ModelPtr model = sim::Model::FromXmlString(
      xml, std::filesystem::path(kAssetDir) / "robot", "panda_self_contacts");
  const mjModel* m = model->get();
  CollisionWorld world(model);
  mjData* d = mj_makeData(m);
  auto depth = [&](int b) {
    int n = 0;
    for (; b > 0; b = m->body_parentid[b]) ++n;
    return n;
  };
  auto tree_distance = [&](int a, int b) {
    int da = depth(a), db = depth(b), n = 0;
    for (; da > db; --da, ++n) a = m->body_parentid[a];
    for (; db > da; --db, ++n) b = m->body_parentid[b];
    for (; a != b; n += 2) a = m->body_parentid[a], b = m->body_parentid[b];
    return n;
  };
  std::mt19937 rng(4);
  int disagreements = 0, collisions = 0;
  const int samples = 3000;
  for (int k = 0; k < samples; ++k) {
    JointVector q = RandomConfig(world, rng);
    for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
    mj_kinematics(m, d);
    mj_collision(m, d);
    bool mujoco = false;
    for (int c = 0; c < d->ncon; ++c) {
      int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
      if (tree_distance(b1, b2) > 2 && d->contact[c].dist < 0) mujoco = true;
    }
    collisions += mujoco;
    disagreements += mujoco != world.InCollision(q);
  }
  mj_deleteData(d);
  EXPECT_GT(collisions, 150);
  EXPECT_LE(disagreements, samples / 500) << disagreements << " of " << samples;
}

TEST(CollisionWorldTest, SweepRadiiBoundGeomDisplacement) {
  sim::ModelPtr model = Workspace();
  const mjModel* m = model->get();
  CollisionWorld world(model);
  JointVector radii = world.SweepRadii();
  for (int i = 0; i < 6; ++i) EXPECT_GE(radii[i], radii[i + 1]);
  EXPECT_GT(radii[0], 0.8);
  mjData* a = mj_makeData(m);
  mjData* b = mj_makeData(m);
  std::mt19937 rng(5);
  for (int k = 0; k < 500; ++k) {
    JointVector q = RandomConfig(world, rng);
    JointVector dq;
    for (int i = 0; i < 7; ++i) dq[i] = std::uniform_real_distribution<double>(-0.05, 0.05)(rng);
    for (int i = 0; i < 7; ++i) a->qpos[i] = q[i], b->qpos[i] = q[i] + dq[i];
    mj_kinematics(m, a);
    mj_kinematics(m, b);
    double bound = (radii.array() * dq.array().abs()).sum();
    for (int g = 0; g < m->ngeom; ++g) {
      Eigen::Map<const Eigen::Vector3d> pa(a->geom_xpos + 3 * g), pb(b->geom_xpos + 3 * g);
      ASSERT_LE((pa - pb).norm(), bound + 1e-12) << "geom " << g;
    }
  }
  mj_deleteData(a);
  mj_deleteData(b);
}

// SweepBound(a, b) bounds the path length of every point of every robot geom's bounding sphere.
TEST(CollisionWorldTest, SweepBoundIsConservative) {
  sim::ModelPtr model = Workspace();
  const mjModel* m = model->get();
  CollisionWorld world(model);
  mjData* d = mj_makeData(m);
  std::mt19937 rng(8);
  const int root = model->BodyId("panda_link0");
  double tightest = 1e9, total_bound = 0.0, total_radii_bound = 0.0;
  for (int k = 0; k < 200; ++k) {
    JointVector a = RandomConfig(world, rng);
    JointVector b = RandomConfig(world, rng);
    double size = std::uniform_real_distribution<double>(0.01, 1.0)(rng);
    b = a + size * (b - a);
    double bound = world.SweepBound(a, b);
    EXPECT_LE(bound, (world.SweepRadii().array() * (b - a).array().abs()).sum() + 1e-12);
    total_bound += bound;
    total_radii_bound += (world.SweepRadii().array() * (b - a).array().abs()).sum();
    // Polyline length over 300 sub-steps of 7 probe points per geom (centre and +-rbound along
    // the geom axes): a lower bound on the true path length.
    std::vector<std::vector<Eigen::Vector3d>> previous;
    std::vector<double> travelled;
    for (int step = 0; step <= 300; ++step) {
      JointVector q = a + (b - a) * (step / 300.0);
      for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
      mj_kinematics(m, d);
      std::vector<std::vector<Eigen::Vector3d>> points;
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] <= root) continue;  // world, table and base do not move
        Eigen::Map<const Eigen::Vector3d> c(d->geom_xpos + 3 * g);
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d->geom_xmat + 9 * g);
        std::vector<Eigen::Vector3d> probe = {c};
        for (int axis = 0; axis < 3; ++axis) {
          probe.push_back(c + m->geom_rbound[g] * r.col(axis));
          probe.push_back(c - m->geom_rbound[g] * r.col(axis));
        }
        points.push_back(probe);
      }
      if (step > 0) {
        for (size_t g = 0; g < points.size(); ++g) {
          for (size_t p = 0; p < points[g].size(); ++p) {
            travelled[g * 7 + p] += (points[g][p] - previous[g][p]).norm();
          }
        }
      } else {
        travelled.assign(points.size() * 7, 0.0);
      }
      previous = points;
    }
    double longest = *std::max_element(travelled.begin(), travelled.end());
    ASSERT_LE(longest, bound + 1e-9) << "segment " << k;
    if (longest > 1e-3) tightest = std::min(tightest, bound / longest);
  }
  mj_deleteData(d);
  // The configuration-dependent bound is tighter than the global radii.
  EXPECT_LT(total_bound, 0.99 * total_radii_bound);
  EXPECT_GE(tightest, 1.0);
}

TEST(CollisionWorldTest, PaddingInflatesRobotAgainstScene) {
  // Hand pointing down, fingertips ~2 cm above the table top.
  JointVector q;
  q << 0, 0.7, 0, -2.0, 0, 2.7, 0.785;
  sim::ModelPtr model = Workspace();
  CollisionWorld plain(model);
  // Raise the hand until it is free, then check that padding makes it collide.
  for (int k = 0; k < 100 && plain.InCollision(q); ++k) q[1] -= 0.005;
  ASSERT_FALSE(plain.InCollision(q));
  CollisionWorldOptions options;
  options.padding = 0.05;
  CollisionWorld padded(model, options);
  CollisionReport report = padded.CheckCollision(q);
  EXPECT_EQ(report.kind, Kind::kRobotScene) << report.Describe();
  // Padding never applies to self-collision: home stays free.
  EXPECT_FALSE(padded.InCollision(Home()));
}

TEST(CollisionWorldTest, SyncSceneMovesObjects) {
  sim::ModelPtr model = WorkspaceWith(R"(
    <body name="block" pos="0.3 0.3 0.8">
      <freejoint name="block_joint"/>
      <geom name="block_geom" type="box" size="0.03 0.03 0.03" mass="0.1"/>
    </body>)");
  const mjModel* m = model->get();
  CollisionWorld world(model);
  EXPECT_FALSE(world.InCollision(Home()));

  // Move the block onto the TCP at home.
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 7; ++i) d->qpos[i] = Home()[i];
  int adr = m->jnt_qposadr[model->JointId("block_joint")];
  Pose hand = BodyPose(model, Home(), "panda_hand");
  Eigen::Vector3d tcp = hand.Apply({0, 0, 0.1034});
  for (int i = 0; i < 3; ++i) d->qpos[adr + i] = tcp[i];
  world.SyncScene(d);
  CollisionReport report = world.CheckCollision(Home());
  EXPECT_EQ(report.kind, Kind::kRobotScene) << report.Describe();
  EXPECT_EQ(report.geom_b_name, "block_geom") << report.Describe();
  EXPECT_TRUE(IsHandBody(report.body_a_name)) << report.Describe();
  EXPECT_TRUE(world.SyncedArmConfiguration().isApprox(Home()));

  // And away again.
  d->qpos[adr + 1] = -0.5;
  world.SyncScene(d);
  EXPECT_FALSE(world.InCollision(Home()));
  mj_deleteData(d);
}

TEST(CollisionWorldTest, AttachedBoxMovesWithTheHandAndHitsTheWall) {
  // A wall 20-24 cm in front of the fingers' base when the arm is at Side().
  Pose side_hand = BodyPose(Workspace(), Side(), "panda_hand");
  sim::ModelPtr model = WorkspaceWith(fmt::format(R"(
    <body name="wall" pos="{}" quat="{}">
      <geom name="wall_geom" type="box" size="0.2 0.2 0.02" pos="0 0 0.22"/>
    </body>
    <body name="grasped" pos="0.3 -0.4 0.8">
      <freejoint name="grasped_joint"/>
      <geom name="grasped_geom" type="box" size="0.02 0.02 0.08" mass="0.1"/>
    </body>)",
                                                  Vec(side_hand.pos), Quat(side_hand.quat)));
  const mjModel* m = model->get();
  CollisionWorld world(model);
  ASSERT_FALSE(world.InCollision(Side())) << world.CheckCollision(Side()).Describe();

  // Put the box between the fingers at home (spanning hand z 0.10 .. 0.26) and grasp it.
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 7; ++i) d->qpos[i] = Home()[i];
  d->qpos[7] = d->qpos[8] = 0.04;
  Pose hand = BodyPose(model, Home(), "panda_hand");
  Eigen::Vector3d center = hand.Apply({0, 0, 0.18});
  int adr = m->jnt_qposadr[model->JointId("grasped_joint")];
  for (int i = 0; i < 3; ++i) d->qpos[adr + i] = center[i];
  d->qpos[adr + 3] = hand.quat.w();
  d->qpos[adr + 4] = hand.quat.x();
  d->qpos[adr + 5] = hand.quat.y();
  d->qpos[adr + 6] = hand.quat.z();
  world.SyncScene(d);
  mj_deleteData(d);
  ASSERT_FALSE(world.InCollision(Home())) << world.CheckCollision(Home()).Describe();
  // Not attached yet: the box stays at home, the hand at Side() is clear of the wall.
  EXPECT_FALSE(world.InCollision(Side())) << world.CheckCollision(Side()).Describe();

  world.AttachBody("grasped");
  ASSERT_EQ(world.attached_bodies().size(), 1u);
  EXPECT_FALSE(world.InCollision(Home())) << world.CheckCollision(Home()).Describe();
  CollisionReport report = world.CheckCollision(Side());
  EXPECT_EQ(report.kind, Kind::kAttachedScene) << report.Describe();
  EXPECT_EQ(report.geom_a_name, "grasped_geom");
  EXPECT_EQ(report.geom_b_name, "wall_geom");
  // The attached geometry extends the wrist's sweep radius.
  CollisionWorld bare(model);
  EXPECT_GT(world.SweepRadii()[6], bare.SweepRadii()[6] + 0.05);

  world.DetachAll();
  EXPECT_TRUE(world.attached_bodies().empty());
  EXPECT_FALSE(world.InCollision(Side())) << world.CheckCollision(Side()).Describe();
}

TEST(CollisionWorldTest, ObjectGraspedOnTheTableIsNotInCollision) {
  // A block resting 1 mm deep in the table top, as MuJoCo contacts settle. (The hand need not be at
  // the block for this check: attaching only records the block's pose relative to the hand.)
  sim::ModelPtr model = WorkspaceWith(R"(
    <body name="block" pos="0.3 0.3 0.776">
      <freejoint name="block_joint"/>
      <geom name="block_geom" type="box" size="0.025 0.025 0.025" mass="0.1"/>
    </body>)");
  for (double tolerance : {0.002, 0.0}) {
    CollisionWorldOptions options;
    options.attached_contact_tolerance = tolerance;
    CollisionWorld world(model, options);
    mjData* d = mj_makeData(model->get());  // block at its resting pose
    for (int i = 0; i < 7; ++i) d->qpos[i] = Home()[i];
    world.SyncScene(d);
    mj_deleteData(d);
    world.AttachBody("block");
    // At the attach configuration the block is exactly where it rests.
    CollisionReport report = world.CheckCollision(Home());
    if (tolerance > 0.0) {
      EXPECT_FALSE(report.in_collision()) << report.Describe();
    } else {
      EXPECT_EQ(report.kind, Kind::kAttachedScene) << report.Describe();
      EXPECT_EQ(report.geom_b_name, "table_top") << report.Describe();
    }
  }
}

TEST(CollisionWorldTest, AttachedBoxIsCheckedAgainstTheArm) {
  sim::ModelPtr model = WorkspaceWith(R"(
    <body name="rod" pos="0.3 -0.4 0.8">
      <freejoint name="rod_joint"/>
      <geom name="rod_geom" type="capsule" size="0.02 0.25" mass="0.1"/>
    </body>)");
  const mjModel* m = model->get();
  CollisionWorld world(model);
  // A 50 cm rod held in the grip, sticking out along the approach axis.
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 7; ++i) d->qpos[i] = Home()[i];
  d->qpos[7] = d->qpos[8] = 0.04;
  Pose hand = BodyPose(model, Home(), "panda_hand");
  Eigen::Vector3d center = hand.Apply({0, 0, 0.35});
  int adr = m->jnt_qposadr[model->JointId("rod_joint")];
  for (int i = 0; i < 3; ++i) d->qpos[adr + i] = center[i];
  for (int i = 0; i < 4; ++i) d->qpos[adr + 3 + i] = hand.quat.coeffs()[(i + 3) % 4];
  world.SyncScene(d);
  mj_deleteData(d);
  world.AttachBody("rod");
  ASSERT_FALSE(world.InCollision(Home())) << world.CheckCollision(Home()).Describe();
  // Elbow bent and wrist straightened: the rod swings into the upper arm, which the arm alone
  // does not touch.
  JointVector q = Home();
  q[3] = -2.0;
  q[5] = 0.2325;
  CollisionReport report = world.CheckCollision(q);
  EXPECT_EQ(report.kind, Kind::kAttachedRobot) << report.Describe();
  EXPECT_EQ(report.body_b_name, "panda_link2") << report.Describe();
  EXPECT_EQ(report.geom_a_name, "rod_geom") << report.Describe();
  CollisionWorld arm_only(Workspace());
  EXPECT_FALSE(arm_only.InCollision(q)) << arm_only.CheckCollision(q).Describe();
}

TEST(CollisionWorldTest, PointCloudObstacle) {
  sim::ModelPtr model = Workspace();
  CollisionWorld world(model);
  // A 10 cm cube of points (1 cm grid) centred on the TCP at Side().
  Pose hand = BodyPose(model, Side(), "panda_hand");
  Eigen::Vector3d tcp = hand.Apply({0, 0, 0.1034});
  std::vector<Eigen::Vector3d> cloud;
  for (int i = -5; i <= 5; ++i) {
    for (int j = -5; j <= 5; ++j) {
      for (int k = -5; k <= 5; ++k) cloud.push_back(tcp + 0.01 * Eigen::Vector3d(i, j, k));
    }
  }
  world.SetPointCloudObstacle(cloud, 0.01);
  ASSERT_TRUE(world.has_point_cloud());
  CollisionReport report = world.CheckCollision(Side());
  EXPECT_EQ(report.kind, Kind::kPointCloud) << report.Describe();
  EXPECT_EQ(report.geom_b_name, "point_cloud");
  EXPECT_TRUE(IsHandBody(report.body_a_name)) << report.Describe();
  EXPECT_FALSE(world.InCollision(Home())) << world.CheckCollision(Home()).Describe();

  // The same cube 40 cm away (still above the table): free.
  for (Eigen::Vector3d& p : cloud) p += Eigen::Vector3d(0.0, -0.4, 0.0);
  world.SetPointCloudObstacle(cloud, 0.01);
  EXPECT_FALSE(world.InCollision(Side())) << world.CheckCollision(Side()).Describe();

  world.ClearPointCloudObstacle();
  EXPECT_FALSE(world.has_point_cloud());
  EXPECT_THROW(world.SetPointCloudObstacle(cloud, 0.0), CollisionWorldError);
}

TEST(CollisionWorldTest, FingerPositionIsApplied) {
  // A post exactly between the pads at Side(): free when the fingers are open, hit when closed.
  Pose hand = BodyPose(Workspace(), Side(), "panda_hand");
  Eigen::Vector3d between_pads = hand.Apply({0, 0, 0.0584 + 0.045});
  sim::ModelPtr placed = WorkspaceWith(fmt::format(R"(
    <body name="post" pos="{}" quat="{}">
      <geom name="post_geom" type="box" size="0.004 0.015 0.01"/>
    </body>)",
                                                   Vec(between_pads), Quat(hand.quat)));
  CollisionWorld world(placed);
  world.SetFingerPosition(0.04);
  EXPECT_FALSE(world.InCollision(Side())) << world.CheckCollision(Side()).Describe();
  world.SetFingerPosition(0.0);
  CollisionReport report = world.CheckCollision(Side());
  EXPECT_EQ(report.geom_b_name, "post_geom") << report.Describe();
}

TEST(CollisionWorldTest, ErrorsNameTheProblem) {
  sim::ModelPtr model = Workspace();
  CollisionWorldOptions bad_root;
  bad_root.root_body = "no_such_body";
  try {
    CollisionWorld world(model, bad_root);
    FAIL() << "expected CollisionWorldError";
  } catch (const CollisionWorldError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_body"), std::string::npos) << e.what();
  }
  CollisionWorldOptions bad_joint;
  bad_joint.arm_joints[2] = "panda_joint33";
  EXPECT_THROW(CollisionWorld(model, bad_joint), CollisionWorldError);

  CollisionWorld world(model);
  EXPECT_THROW(world.AttachBody("panda_hand"), CollisionWorldError);
  EXPECT_THROW(world.AttachBody("nothing"), CollisionWorldError);
  EXPECT_THROW(world.AttachBody(0), CollisionWorldError);
}

TEST(CollisionWorldTest, MeshGeomsAreRejectedOrSkipped) {
  // A tetrahedron mesh obstacle.
  std::string xml = R"(<mujoco model="mesh_test">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <asset>
    <mesh name="tetra" vertex="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1"/>
  </asset>
  <worldbody>
    <geom name="tetra_geom" type="mesh" mesh="tetra" pos="0.4 0 1.0"/>
  </worldbody>
</mujoco>)";
  sim::ModelPtr model = sim::Model::FromXmlString(xml, SceneDir(), "mesh_test");
  try {
    CollisionWorld world(model);
    FAIL() << "expected CollisionWorldError";
  } catch (const CollisionWorldError& e) {
    EXPECT_NE(std::string(e.what()).find("tetra_geom"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mesh"), std::string::npos) << e.what();
  }
  CollisionWorldOptions options;
  options.skip_unsupported_geoms = true;
  CollisionWorld world(model, options);
  ASSERT_EQ(world.SkippedGeoms().size(), 1u);
  EXPECT_EQ(world.SkippedGeoms()[0], "tetra_geom");
  EXPECT_FALSE(world.InCollision(Home()));
}

}  // namespace
}  // namespace decobench::motion
