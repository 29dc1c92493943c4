// Determinism, state save/restore and load errors of the simulation core.
#include <decobench/config.h>
#include <decobench/robot/controller.h>
#include <decobench/sim/simulation.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace decobench::sim {
namespace {

std::string TestScene() { return std::string(DECOBENCH_TEST_DATA_DIR) + "/robot/grasp_objects.xml"; }

// A scripted 2,000-step motion: sinusoidal joint targets and a gripper close/open.
void ScriptedMotion(Simulation& sim, int steps) {
  robot::Controller ctl(sim);
  const robot::ArmConfig home = robot::PandaLimits::Home();
  for (int i = 0; i < steps; ++i) {
    double t = sim.time();
    robot::ArmConfig q = home;
    for (int j = 0; j < 7; ++j) q[j] += 0.3 * std::sin(1.5 * t + j);
    ctl.SetArmTarget(q);
    ctl.SetGripperOpen((i / 500) % 2 == 0);
    ctl.Step();
  }
}

bool BitIdentical(const std::vector<mjtNum>& a, const std::vector<mjtNum>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(mjtNum)) == 0;
}

TEST(SimulationTest, RepeatedRunsAreBitIdentical) {
  auto model = Model::FromFile(TestScene());
  Simulation a(model), b(model);
  a.Reset(0);
  b.Reset(0);
  ScriptedMotion(a, 2000);
  ScriptedMotion(b, 2000);
  State sa = a.SaveState(), sb = b.SaveState();
  EXPECT_TRUE(BitIdentical(sa.qpos, sb.qpos));
  EXPECT_TRUE(BitIdentical(sa.qvel, sb.qvel));
  EXPECT_GT(a.time(), 3.99);
}

TEST(SimulationTest, RestoredStateContinuesBitIdentically) {
  auto model = Model::FromFile(TestScene());
  Simulation sim(model);
  sim.Reset(0);
  ScriptedMotion(sim, 700);
  State saved = sim.SaveState();
  ScriptedMotion(sim, 800);
  State first = sim.SaveState();
  sim.RestoreState(saved);
  ScriptedMotion(sim, 800);
  State second = sim.SaveState();
  EXPECT_TRUE(BitIdentical(first.qpos, second.qpos));
  EXPECT_TRUE(BitIdentical(first.qvel, second.qvel));
  EXPECT_EQ(first.time, second.time);
}

TEST(SimulationTest, FlattenRoundTrip) {
  auto model = Model::FromFile(TestScene());
  Simulation sim(model);
  sim.Reset(0);
  ScriptedMotion(sim, 50);
  State s = sim.SaveState();
  EXPECT_EQ(State::Unflatten(model->get(), s.Flatten()), s);
  std::vector<double> bad = s.Flatten();
  bad.pop_back();
  EXPECT_THROW(State::Unflatten(model->get(), bad), std::invalid_argument);
}

TEST(SimulationTest, RestoreRejectsStateOfAnotherModel) {
  auto scene = Model::FromFile(TestScene());
  auto bare = Model::FromFile(std::string(kAssetDir) + "/scenes/workspace.xml");
  Simulation a(scene), b(bare);
  EXPECT_THROW(b.RestoreState(a.SaveState()), std::invalid_argument);
}

TEST(ModelTest, MissingFileNamesThePath) {
  try {
    Model::FromFile("/nonexistent/scene.xml");
    FAIL() << "no exception";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.xml"), std::string::npos);
  }
}

TEST(ModelTest, MalformedXmlNamesFileAndProblem) {
  std::string path = testing::TempDir() + "/malformed.xml";
  std::ofstream(path) << "<mujoco><worldbody><geom type='box' size='1 1'></worldbody>";
  try {
    Model::FromFile(path);
    FAIL() << "no exception";
  } catch (const MujocoError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("XML"), std::string::npos) << what;
  }
}

TEST(ModelTest, BadAttributeIsReported) {
  std::string path = testing::TempDir() + "/badattr.xml";
  std::ofstream(path) << "<mujoco><worldbody><geom type='box' size='1 1 1' wobble='3'/></worldbody></mujoco>";
  try {
    Model::FromFile(path);
    FAIL() << "no exception";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("wobble"), std::string::npos) << e.what();
  }
}

TEST(ModelTest, UnknownNameIsReported) {
  auto model = Model::FromFile(TestScene());
  try {
    model->BodyId("no_such_body");
    FAIL() << "no exception";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_body"), std::string::npos);
  }
  EXPECT_EQ(model->FindId(mjOBJ_BODY, "no_such_body"), -1);
  EXPECT_GE(model->BodyId("block"), 0);
}

TEST(ModelTest, GeneratedXmlResolvesIncludes) {
  std::string xml = R"(<mujoco><include file="common/physics.xml"/><include file="robot/panda.xml"/></mujoco>)";
  auto model = Model::FromXmlString(xml, kAssetDir, "generated-test");
  EXPECT_EQ(model->source(), "generated-test");
  EXPECT_GE(model->BodyId("panda_hand"), 0);
  EXPECT_FALSE(model->xml().empty());
  EXPECT_THROW(Model::FromXmlString("<mujoco><bogus/></mujoco>", kAssetDir, "broken"), MujocoError);
}

TEST(SimulationTest, NumericalBlowUpIsAnError) {
  auto model = Model::FromFile(TestScene());
  Simulation sim(model);
  sim.Reset(0);
  sim.d()->qvel[0] = NAN;
  sim.Step();
  EXPECT_THROW(sim.CheckWarnings(), MujocoError);
}

}  // namespace
}  // namespace decobench::sim
