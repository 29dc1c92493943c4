// Scene facts read from the simulation: for every task of the registry, every variation, the
// facts of the seeded initial state agree with the task's initial-state specification (drawer
// openings, each placed object's place, parked objects absent, dirt counted); moved objects, an
// ajar drawer and a grasped block are read correctly.
#include <decobench/config.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/skill_model.h>
#include <decobench/robot/panda.h>
#include <decobench/task/task_spec.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/shipped.h"

#include <map>

namespace decobench::deco {
namespace {

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

sim::ModelPtr SceneOf(const task::TaskSpec& spec) {
  static std::map<std::string, sim::ModelPtr> cache;
  auto& model = cache[spec.scene];
  if (!model) model = task::LoadSceneModel(spec, kAssetDir);
  return model;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// Where an object placed in an initial-state spawn region is, as a place name (test knowledge
// of the shipped task files, not used by the code under test).
std::string ExpectedPlace(const std::string& region) {
  if (region == "chest_top_front") return "chest_top";
  if (StartsWith(region, "drawer_") && region.size() > 13 &&
      region.substr(region.size() - 6) == "_front") {
    return "drawer:" + region.substr(7, region.size() - 13);
  }
  if (region == "grocery_table_spawn" || region == "rubbish_spawn_region") return "table";
  if (StartsWith(region, "cupboard_spot_")) return "cupboard";
  if (region == "broom_holder_slot") return "holder";
  return "? (" + region + ")";
}

TEST(SceneFactsTest, InitialStatesOfEveryTaskAgreeWithTheirSpecification) {
  int checked = 0;
  for (const task::TaskSpec& spec : Registry().tasks()) {
    task::BoundTask bound(spec, SceneOf(spec));
    sim::Simulation sim(bound.model());
    const sim::Model& model = sim.model();
    for (int v = 0; v < spec.num_variations(); ++v) {
      SCOPED_TRACE(spec.id + "/" + spec.variations[v].name);
      bound.ApplyInitialState(sim, v, 5);
      const SceneFacts facts = SceneFactsFromSimulation(sim);
      SCOPED_TRACE(DescribeFacts(facts));
      const task::BoundInitialState& init = bound.InitialState(v);
      std::map<std::string, double> expected_opening;
      for (const auto& [drawer, opening] : facts.drawer_opening) expected_opening[drawer] = 0.0;
      for (const auto& joint : init.joints) {
        const std::string name = model.Name(mjOBJ_JOINT, joint.joint);
        ASSERT_TRUE(StartsWith(name, "drawer_")) << name;
        expected_opening[name.substr(7, name.size() - 13)] = joint.value.min;
      }
      for (const auto& [drawer, opening] : expected_opening) {
        EXPECT_NEAR(facts.drawer_opening.at(drawer), opening, 1e-9) << drawer;
      }
      int dirt = 0;
      for (const auto& object : init.objects) {
        const std::string body = model.Name(mjOBJ_BODY, object.body);
        if (StartsWith(body, "dirt_")) {
          ++dirt;
          continue;
        }
        ASSERT_TRUE(facts.object_place.count(body)) << body;
        EXPECT_EQ(facts.object_place.at(body), ExpectedPlace(model.Name(mjOBJ_SITE, object.region)))
            << body;
        ++checked;
      }
      for (int body : init.park)
        EXPECT_FALSE(facts.object_place.count(model.Name(mjOBJ_BODY, body)));
      EXPECT_EQ(facts.dirt_total, dirt);
      EXPECT_EQ(facts.dirt_in_dustpan, 0);
      EXPECT_TRUE(facts.held_object.empty());
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(SceneFactsTest, MovedObjectsAjarDrawersAndAGraspedBlock) {
  const task::TaskSpec& spec = Registry().Get("put_two_in_same");
  task::BoundTask bound(spec, SceneOf(spec));
  sim::Simulation sim(bound.model());
  bound.ApplyInitialState(sim, 0, 0);
  const mjModel* m = sim.m();
  mjData* d = sim.d();
  const int block_a = sim.model().BodyId("block_a");
  const int block_b = sim.model().BodyId("block_b");
  double* qa = d->qpos + m->jnt_qposadr[m->body_jntadr[block_a]];
  double* qb = d->qpos + m->jnt_qposadr[m->body_jntadr[block_b]];

  // The top drawer ajar; block_b on the floor; block_a on the table in front of the chest.
  d->qpos[m->jnt_qposadr[sim.model().JointId("drawer_top_joint")]] = 0.08;
  qb[2] = 0.1;
  qa[0] = 0.15;
  qa[1] = 0.25;
  qa[2] = 0.77;
  sim.Forward();
  SceneFacts facts = SceneFactsFromSimulation(sim);
  EXPECT_EQ(DrawerStateOf(facts.drawer_opening.at("top")), DrawerState::kAjar);
  EXPECT_EQ(DrawerStateOf(facts.drawer_opening.at("bottom")), DrawerState::kClosed);
  EXPECT_EQ(facts.object_place.at("block_a"), "table");
  EXPECT_FALSE(facts.object_place.count("block_b"));
  EXPECT_TRUE(facts.held_object.empty());
  EXPECT_THAT(DescribeFacts(facts), ::testing::HasSubstr("drawer top 0.080 (ajar)"));

  // block_a squeezed between the finger pads.
  const robot::PandaHandles panda = robot::PandaHandles::Resolve(sim.model());
  d->qpos[panda.finger_qpos[0]] = 0.014;
  d->qpos[panda.finger_qpos[1]] = 0.014;
  sim.Forward();
  const int left = sim.model().GeomId("panda_left_pad");
  const int right = sim.model().GeomId("panda_right_pad");
  for (int i = 0; i < 3; ++i)
    qa[i] = 0.5 * (d->geom_xpos[3 * left + i] + d->geom_xpos[3 * right + i]);
  for (int i = 0; i < 4; ++i) qa[3 + i] = d->xquat[4 * panda.hand_body + i];
  sim.Forward();
  facts = SceneFactsFromSimulation(sim);
  EXPECT_EQ(facts.held_object, "block_a");
}

TEST(SceneFactsTest, PlaceRegionsArePrioritisedAndDrawerPlacesRoundTrip) {
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  const std::vector<PlaceRegion> regions = PlaceRegionsOf(*SceneOf(spec));
  std::vector<std::string> places;
  for (const PlaceRegion& r : regions) places.push_back(r.place);
  EXPECT_THAT(places, ::testing::ElementsAre("drawer:bottom", "drawer:middle", "drawer:top",
                                             "chest_top", "table"));
  EXPECT_EQ(DrawerPlace("top"), "drawer:top");
  EXPECT_EQ(DrawerOfPlace("drawer:middle"), "middle");
  EXPECT_EQ(DrawerOfPlace("chest_top"), "");
}

}  // namespace
}  // namespace decobench::deco
