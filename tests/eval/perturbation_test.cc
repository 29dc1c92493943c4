// The effects of perturbations, applied through the physics of a shipped scene.
#include <decobench/config.h>
#include <decobench/eval/perturbation.h>
#include <decobench/motion/keyframe_executor.h>
#include <gtest/gtest.h>

#include <set>

#include "../support/shipped.h"

namespace decobench::eval {
namespace {

struct Scene {
  explicit Scene(const std::string& task, int variation = 0)
      : spec(test::ShippedRegistry().Get(task)),
        bound(spec, task::LoadSceneModel(spec, kAssetDir)),
        sim(bound.model()),
        executor(sim) {
    bound.ApplyInitialState(sim, variation, 3);
    executor.ResetToSimulation();
    executor.Idle(150);
  }
  double Joint(const char* name) const {
    return sim.d()->qpos[sim.m()->jnt_qposadr[sim.model().FindId(mjOBJ_JOINT, name)]];
  }
  const task::TaskSpec& spec;
  task::BoundTask bound;
  sim::Simulation sim;
  motion::KeyframeExecutor executor;
};

task::BoundPerturbation Push(const sim::Model& model, const char* joint, double value) {
  task::BoundPerturbation p;
  p.effect = task::PerturbationSpec::Effect::kSetJoint;
  p.joint = model.FindId(mjOBJ_JOINT, joint);
  p.value = {value, value};
  return p;
}

TEST(PerturbationTest, APushOpensAndClosesADrawerAndAnObstacleStopsIt) {
  Scene scene("put_in_and_close");
  std::mt19937_64 rng(1);
  EXPECT_EQ(ApplyPerturbation(Push(scene.sim.model(), "drawer_top_joint", 0.2), scene.sim,
                              scene.executor, rng),
            "");
  EXPECT_NEAR(scene.Joint("drawer_top_joint"), 0.2, 0.01);
  EXPECT_EQ(ApplyPerturbation(Push(scene.sim.model(), "drawer_top_joint", 0.0), scene.sim,
                              scene.executor, rng),
            "");
  EXPECT_NEAR(scene.Joint("drawer_top_joint"), 0.0, 0.01);
  // Past the end stop the push is held back, and says so.
  const std::string blocked = ApplyPerturbation(Push(scene.sim.model(), "drawer_top_joint", -0.05),
                                                scene.sim, scene.executor, rng);
  EXPECT_NE(blocked.find("stopped at"), std::string::npos) << blocked;
}

TEST(PerturbationTest, AMovedBodyRestsInsideItsRegion) {
  Scene scene("put_in_and_close");
  const sim::Model& model = scene.sim.model();
  task::BoundPerturbation p;
  p.effect = task::PerturbationSpec::Effect::kMoveBody;
  p.body = model.FindId(mjOBJ_BODY, "block_a");
  p.region = model.FindId(mjOBJ_SITE, "chest_top_region");
  p.bottom_offset = task::BottomOffset(scene.sim.m(), p.body);
  std::set<double> xs;
  for (int k = 0; k < 3; ++k) {
    std::mt19937_64 rng(PerturbationSeed(5, k));
    ASSERT_EQ(ApplyPerturbation(p, scene.sim, scene.executor, rng), "");
    const mjData* d = scene.sim.d();
    const double* site = d->site_xpos + 3 * p.region;
    const double* size = scene.sim.m()->site_size + 3 * p.region;
    const double* pos = d->xpos + 3 * p.body;
    // Inside the region's footprint, resting on the chest top, not falling.
    EXPECT_LT(std::abs(pos[0] - site[0]), size[0] + size[1]);
    EXPECT_LT(std::abs(pos[1] - site[1]), size[0] + size[1]);
    EXPECT_NEAR(pos[2], site[2] - size[2] + p.bottom_offset, 0.01);
    xs.insert(pos[0]);
  }
  EXPECT_EQ(xs.size(), 3u);  // each seed draws its own spot
}

TEST(PerturbationTest, OpenGripperOpensClosedFingers) {
  Scene scene("open_drawer");
  motion::KeyframeAction close;
  close.tcp_pose = scene.executor.TcpPose();
  close.gripper_open = false;
  close.ignore_collisions = true;
  scene.executor.Execute(close);
  ASSERT_FALSE(scene.executor.GripperOpen());
  task::BoundPerturbation p;
  p.effect = task::PerturbationSpec::Effect::kOpenGripper;
  std::mt19937_64 rng(1);
  EXPECT_EQ(ApplyPerturbation(p, scene.sim, scene.executor, rng), "");
  EXPECT_TRUE(scene.executor.GripperOpen());
}

TEST(PerturbationTest, SeedsAreIndependentPerEpisodeAndEvent) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t s = 0; s < 20; ++s) {
    for (int k = 0; k < 5; ++k) seeds.insert(PerturbationSeed(s, k));
  }
  EXPECT_EQ(seeds.size(), 100u);
  EXPECT_EQ(PerturbationSeed(7, 2), PerturbationSeed(7, 2));
}

}  // namespace
}  // namespace decobench::eval
