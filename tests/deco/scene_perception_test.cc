// Scene facts from the observation: for every task variation of the registry, the perceived facts
// of the seeded initial state equal the simulator's; an object seen in an open drawer stays known
// inside it after the drawer is closed; a scripted grasp is perceived as held; the map matches the
// assets; the instruction's presupposition places hidden objects.
#include <decobench/config.h>
#include <decobench/deco/facts_agreement.h>
#include <decobench/deco/instruction_parser.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/scene_perception.h>
#include <decobench/deco/skill_model.h>
#include <decobench/demo/primitives.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/policy/observation.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/controller.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "../support/shipped.h"

namespace decobench::deco {
namespace {

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

// A task's scene with a renderer and an observation source at the evaluator's 128 x 128.
struct Scene {
  explicit Scene(const task::TaskSpec& spec)
      : bound(spec, task::LoadSceneModel(spec, kAssetDir)),
        sim(bound.model()),
        renderer(bound.model()),
        source(sim, &renderer, render::RlbenchCameras(128, 128)),
        perception(SegmentationLabels::FromModel(bound.model()->get())) {}
  policy::Observation Observe() {
    sim.Forward();
    return source.Capture(true);
  }
  task::BoundTask bound;
  sim::Simulation sim;
  render::Renderer renderer;
  policy::ObservationSource source;
  ScenePerception perception;
};

std::string Describe(const FactsComparison& c) {
  std::string out;
  for (const FactDisagreement& d : c.disagreements) out += "\n  " + d.detail;
  return out;
}

TEST(ScenePerceptionTest, InitialStateOfEveryTaskVariationIsPerceivedAsTheSimulatorHasIt) {
  int states = 0, facts = 0, instance_swaps = 0;
  for (const task::TaskSpec& spec : Registry().tasks()) {
    Scene scene(spec);
    for (int v = 0; v < spec.num_variations(); ++v) {
      for (std::uint64_t seed : {1000u, 1001u}) {
        SCOPED_TRACE(fmt::format("{}/{} seed {}", spec.id, spec.variations[v].name, seed));
        scene.bound.ApplyInitialState(scene.sim, v, seed);
        const policy::Observation obs = scene.Observe();
        const std::string instruction = spec.Instructions(v).front();
        EXPECT_TRUE(ParseInstruction(instruction).ok) << instruction;
        scene.perception.Reset(instruction);
        const SceneFacts perceived = scene.perception.Update(obs);
        const SceneFacts truth = SceneFactsFromSimulation(scene.sim);
        FactsComparison c = CompareFacts(perceived, truth);
        // The one documented exception: which of two blocks hides in a closed drawer cannot be
        // seen, and an instruction that names no colour cannot tell (the source task's blue
        // variations): the presupposed block is in the right drawer but may be the other one.
        for (const auto& [hidden, place] : truth.object_place) {
          for (const auto& [named, presupposed] : perceived.object_place) {
            if (named == hidden || presupposed != place || !IsBlock(named) || !IsBlock(hidden) ||
                truth.object_place.count(named) || perceived.object_place.count(hidden) ||
                place.rfind("drawer:", 0) != 0)
              continue;
            ++instance_swaps;
            std::erase_if(c.disagreements, [&](const FactDisagreement& d) {
              return d.detail.rfind(named + ":", 0) == 0 || d.detail.rfind(hidden + ":", 0) == 0;
            });
          }
        }
        EXPECT_TRUE(c.disagreements.empty())
            << "perceived: " << DescribeFacts(perceived) << "\ntruth:     " << DescribeFacts(truth)
            << Describe(c);
        ++states;
        facts += c.facts;
      }
    }
  }
  EXPECT_GT(states, 50);
  EXPECT_GT(facts, 300);
  EXPECT_LE(instance_swaps, 6);  // take_item_out_of_drawer's three blue variations x two seeds
}

// A broom standing in its holder is perceived there although one pixel at its silhouette carries
// the depth of the table behind it (rubbish_in_dustpan seed 1006: one point 1 cm below the head;
// the lowest point before the outlier rule said "on the table").
TEST(ScenePerceptionTest, SilhouetteDepthOutliersDoNotMoveAnObject) {
  const task::TaskSpec& spec = Registry().Get("rubbish_in_dustpan");
  Scene scene(spec);
  scene.bound.ApplyInitialState(scene.sim, 0, 1006);
  robot::Controller controller(scene.sim);  // settled as the evaluator does
  for (int k = 0; k < eval::RunnerOptions{}.settle_steps; ++k) controller.Step();
  ASSERT_EQ(SceneFactsFromSimulation(scene.sim).object_place.at("broom"), "holder");
  scene.perception.Reset();
  const SceneFacts perceived = scene.perception.Update(scene.Observe());
  ASSERT_TRUE(perceived.object_place.count("broom"));
  EXPECT_EQ(perceived.object_place.at("broom"), "holder");
}

// The map (given as data) describes the shipped assets: every part and region of every fixture of
// every task's scene, at its place in the fixture's (drawer's) frame, and the fixtures' height.
TEST(SceneMapTest, ShippedMapMatchesTheAssetsOfEveryScene) {
  const SceneMap& map = SceneMap::Shipped();
  auto expect_box = [](const MapBox& box, const double* pos, const double* size,
                       const std::string& what) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(box.center[k], pos[k], 1e-9) << what;
      EXPECT_NEAR(box.half[k], size[k], 1e-9) << what;
    }
  };
  int checked = 0;
  for (const task::TaskSpec& spec : Registry().tasks()) {
    const sim::ModelPtr model = task::LoadSceneModel(spec, kAssetDir);
    const mjModel* m = model->get();
    for (const auto& [name, fixture] : map.fixtures) {
      const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
      if (body < 0) continue;
      SCOPED_TRACE(spec.id + ": " + name);
      EXPECT_NEAR(m->body_pos[3 * body + 2], map.fixture_height, 1e-9);
      for (const auto& [part, box] : fixture.parts) {
        const int g = mj_name2id(m, mjOBJ_GEOM, part.c_str());
        ASSERT_GE(g, 0) << part;
        EXPECT_EQ(m->geom_bodyid[g], body) << part;
        expect_box(box, m->geom_pos + 3 * g, m->geom_size + 3 * g, part);
        ++checked;
      }
      for (const MapRegion& region : fixture.regions) {
        const std::string site_name =
            region.place == kPlaceHolder ? "broom_holder_region" : region.place + "_region";
        const int site = mj_name2id(m, mjOBJ_SITE, site_name.c_str());
        ASSERT_GE(site, 0) << site_name;
        expect_box(region.box, m->site_pos + 3 * site, m->site_size + 3 * site, site_name);
      }
      for (const MapDrawer& drawer : fixture.drawers) {
        const int d = mj_name2id(m, mjOBJ_BODY, ("drawer_" + drawer.name).c_str());
        ASSERT_GE(d, 0) << drawer.name;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(drawer.origin[k], m->body_pos[3 * d + k], 1e-9);
        for (const auto& [part, box] : drawer.parts) {
          const int g = mj_name2id(m, mjOBJ_GEOM, part.c_str());
          ASSERT_GE(g, 0) << part;
          EXPECT_EQ(m->geom_bodyid[g], d) << part;
          expect_box(box, m->geom_pos + 3 * g, m->geom_size + 3 * g, part);
        }
        const int site = mj_name2id(m, mjOBJ_SITE, ("drawer_" + drawer.name + "_region").c_str());
        ASSERT_GE(site, 0);
        expect_box(drawer.region, m->site_pos + 3 * site, m->site_size + 3 * site, drawer.name);
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(SceneMapTest, BadMapFileIsAClearError) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "bad_map.json";
  std::ofstream(path) << R"({"fixture_height": 0.75, "fixtures": {"chest": {"parts": {"a": )"
                         R"({"center": [0, 0], "half": [1, 1, 1]}}, "regions": []}}, )"
                         R"("world_regions": [], "place_order": []})";
  try {
    SceneMap::Load(path);
    FAIL() << "loaded a bad map";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fixtures.chest.parts.a.center"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SceneMap::Load("/nonexistent/map.json"), std::invalid_argument);
}

// A block seen in an open drawer stays known inside it when the drawer is then closed (the
// cameras no longer see it); without the earlier view it would not be known at all.
TEST(ScenePerceptionTest, BlockSeenInAnOpenDrawerIsRememberedAfterTheDrawerCloses) {
  const task::TaskSpec& spec = Registry().Get("take_out_of_opened_drawer");
  Scene scene(spec);
  const int v = spec.VariationIndex("top");
  scene.bound.ApplyInitialState(scene.sim, v, 1000);
  scene.perception.Reset();  // no instruction: nothing presupposed
  SceneFacts facts = scene.perception.Update(scene.Observe());
  ASSERT_EQ(facts.object_place.at("block_a"), "drawer:top") << DescribeFacts(facts);
  EXPECT_EQ(scene.perception.sources().at("block_a"), FactSource::kSeen);
  EXPECT_EQ(DrawerStateOf(facts.drawer_opening.at("top")), DrawerState::kOpen);

  // Close the drawer (the block rides in it) and look again.
  const sim::Model& model = scene.sim.model();
  scene.sim.d()->qpos[scene.sim.m()->jnt_qposadr[model.FindId(mjOBJ_JOINT, "drawer_top_joint")]] =
      0.0;
  const int block_joint = scene.sim.m()->body_jntadr[model.FindId(mjOBJ_BODY, "block_a")];
  // The block's world x moves with the drawer: along the chest's +x axis by -0.24.
  const Pose chest = demo::BodyPose(scene.sim, "chest");
  const Eigen::Vector3d back = chest.orientation * Eigen::Vector3d(-0.24, 0, 0);
  double* block_qpos = scene.sim.d()->qpos + scene.sim.m()->jnt_qposadr[block_joint];
  for (int k = 0; k < 3; ++k) block_qpos[k] += back[k];
  const policy::Observation closed = scene.Observe();
  ASSERT_EQ(SceneFactsFromSimulation(scene.sim).object_place.at("block_a"), "drawer:top");
  // The closed drawer hides the block from every camera.
  EXPECT_FALSE(
      SceneFactsFromObservation(closed, scene.perception.labels()).object_place.count("block_a"));
  facts = scene.perception.Update(closed);
  EXPECT_EQ(DrawerStateOf(facts.drawer_opening.at("top")), DrawerState::kClosed);
  EXPECT_EQ(facts.object_place.at("block_a"), "drawer:top") << DescribeFacts(facts);
  EXPECT_EQ(scene.perception.sources().at("block_a"), FactSource::kRemembered);
  // A new episode forgets it.
  scene.perception.Reset();
  EXPECT_FALSE(scene.perception.Update(closed).object_place.count("block_a"));
}

// A block hidden in a closed drawer from the start is placed by the instruction's presupposition
// and by nothing else.
TEST(ScenePerceptionTest, HiddenBlockIsPlacedByTheInstructionsPresupposition) {
  const task::TaskSpec& spec = Registry().Get("take_out_and_close");
  Scene scene(spec);
  const int v = spec.VariationIndex("middle");
  scene.bound.ApplyInitialState(scene.sim, v, 1003);
  const policy::Observation obs = scene.Observe();
  scene.perception.Reset();
  EXPECT_FALSE(scene.perception.Update(obs).object_place.count("block_a"));
  scene.perception.Reset("get the block out of the middle drawer, put it on top of the chest");
  const SceneFacts facts = scene.perception.Update(obs);
  EXPECT_EQ(facts.object_place.at("block_a"), "drawer:middle");
  EXPECT_EQ(scene.perception.sources().at("block_a"), FactSource::kPresupposed);
  EXPECT_FALSE(facts.object_place.count("block_b"));  // parked and not presupposed
  // "the block" with both blocks out of view: which one is in the drawer is a guess.
  EXPECT_EQ(scene.perception.undetermined(), (std::set<std::string>{"block_a", "block_b"}));
  // Named by its colour, it is determined.
  scene.perception.Reset("get the red block out of the middle drawer");
  EXPECT_EQ(scene.perception.Update(obs).object_place.at("block_a"), "drawer:middle");
  EXPECT_TRUE(scene.perception.undetermined().empty());
}

TEST(CompareFactsTest, PlacesOfUndeterminedObjectsAreCountedApart) {
  SceneFacts truth, perceived;
  truth.drawer_opening = perceived.drawer_opening = {{"top", 0.0}};
  truth.object_place = {{"block_b", "drawer:top"}, {"jello", "table"}};
  perceived.object_place = {{"block_a", "drawer:top"}, {"jello", "table"}};
  // Facts: the drawer, block_a, block_b, jello, the held object.
  const FactsComparison all = CompareFacts(perceived, truth);
  EXPECT_EQ(all.facts, 5);
  EXPECT_EQ(all.agreed(), 3);
  EXPECT_EQ(all.determinable_facts(), 5);
  EXPECT_EQ(all.determinable_agreed(), 3);
  const FactsComparison split = CompareFacts(perceived, truth, {"block_a", "block_b"});
  EXPECT_EQ(split.facts, 5);
  EXPECT_EQ(split.agreed(), 3);
  EXPECT_EQ(split.undetermined_facts, 2);
  EXPECT_EQ(split.determinable_facts(), 3);
  EXPECT_EQ(split.determinable_agreed(), 3);
  ASSERT_EQ(split.disagreements.size(), 2u);
  for (const FactDisagreement& d : split.disagreements) {
    EXPECT_FALSE(d.determinable) << d.detail;
    EXPECT_THAT(d.category, testing::HasSubstr("(undetermined)"));
  }
}

TEST(PresupposedPlacesTest, ObjectPhrasesReferToSeenObjectsFirstThenToHiddenOnes) {
  const std::vector<std::string> none;
  const std::vector<std::string> blocks = {"block_a", "block_b"};
  EXPECT_EQ(
      PresupposedPlaces("take two blocks out of the top drawer", none, blocks),
      (std::map<std::string, std::string>{{"block_a", "drawer:top"}, {"block_b", "drawer:top"}}));
  EXPECT_EQ(PresupposedPlaces("move the blocks from the middle and the bottom drawers onto the "
                              "top of the chest",
                              none, blocks),
            (std::map<std::string, std::string>{{"block_a", "drawer:middle"},
                                                {"block_b", "drawer:bottom"}}));
  EXPECT_EQ(PresupposedPlaces("open the top drawer, take the block out and place the block on "
                              "the drawer's surface",
                              none, blocks),
            (std::map<std::string, std::string>{{"block_a", "drawer:top"}}));
  // "respectively": the k-th object phrase comes from the k-th drawer named.
  EXPECT_EQ(PresupposedPlaces("take the blue and the red block out of the middle and top drawers "
                              "respectively",
                              none, blocks),
            (std::map<std::string, std::string>{{"block_a", "drawer:top"},
                                                {"block_b", "drawer:middle"}}));
  // A block in view is "the block": nothing is presupposed.
  EXPECT_TRUE(
      PresupposedPlaces("open the top drawer and put the block in it", {"block_a"}, {"block_b"})
          .empty());
  EXPECT_TRUE(PresupposedPlaces("xyzzy the block", none, blocks).empty());
  // Sweeping needs a broom; one nobody sees is in the only place that could hide it.
  EXPECT_EQ(PresupposedPlaces("sweep the dirt into the dustpan", none, {"broom"}, {"cupboard"}),
            (std::map<std::string, std::string>{{"broom", "cupboard"}}));
  EXPECT_TRUE(PresupposedPlaces("sweep the dirt into the dustpan", none, {"broom"},
                                {"cupboard", "drawer:top"})
                  .empty());
  EXPECT_TRUE(
      PresupposedPlaces("sweep the dirt into the dustpan", {"broom"}, {}, {"cupboard"}).empty());
  // Generic nouns presuppose any object ("the item" of the source task take_item_out_of_drawer);
  // which of the unseen objects it is, is a guess: both are undetermined.
  std::set<std::string> undetermined;
  EXPECT_EQ(PresupposedPlaces("take the item out of the bottom drawer and close it", none, blocks,
                              {}, &undetermined),
            (std::map<std::string, std::string>{{"block_a", "drawer:bottom"}}));
  EXPECT_EQ(undetermined, (std::set<std::string>{"block_a", "block_b"}));
  // Two blocks of two: no choice, nothing undetermined; the blue block: determined.
  undetermined.clear();
  PresupposedPlaces("take two blocks out of the top drawer", none, blocks, {}, &undetermined);
  PresupposedPlaces("take the blue block out of the top drawer", none, blocks, {}, &undetermined);
  EXPECT_TRUE(undetermined.empty());
  // "empty the drawer" presupposes something in it when no camera sees into it.
  const std::vector<std::string> closed = {"drawer:bottom", "drawer:middle", "drawer:top"};
  EXPECT_EQ(PresupposedPlaces("empty the middle drawer onto the chest and close it", none,
                              {"block_a", "block_b", "jello"}, closed),
            (std::map<std::string, std::string>{{"block_a", "drawer:middle"}}));
  EXPECT_TRUE(PresupposedPlaces("empty the middle drawer", none, blocks, {"drawer:top"}).empty());
  // A block said to come out of a closed drawer is not the one in view on the chest.
  EXPECT_EQ(
      PresupposedPlaces("take the block out of the top drawer", {"block_b"}, {"block_a"}, closed),
      (std::map<std::string, std::string>{{"block_a", "drawer:top"}}));
}

// After a scripted top-down grasp and lift, the rubbish between the closed fingers is held; with
// the gripper open again it is not.
TEST(ScenePerceptionTest, ScriptedGraspIsPerceivedAsHeld) {
  const task::TaskSpec& spec = Registry().Get("rubbish_in_dustpan");
  Scene scene(spec);
  scene.bound.ApplyInitialState(scene.sim, 0, 1000);
  motion::KeyframeExecutor executor(scene.sim);
  executor.ResetToSimulation();
  executor.Idle(150);
  const Pose block = demo::BodyPose(scene.sim, "rubbish");
  const Eigen::Quaterniond down = demo::TopDown(demo::Yaw(block));
  const Eigen::Vector3d above = block.position + Eigen::Vector3d(0, 0, 0.10);
  const motion::ExecutionResult approach = executor.Execute({Pose{above, down}, true});
  ASSERT_TRUE(approach.ok()) << approach.message;
  ASSERT_TRUE(executor.Execute({Pose{block.position, down}, true, true}).ok());
  executor.Execute({Pose{block.position, down}, false, true});
  ASSERT_TRUE(executor.Execute({Pose{above, down}, false, true}).ok());
  ASSERT_EQ(SceneFactsFromSimulation(scene.sim).held_object, "rubbish");
  scene.perception.Reset();
  const policy::Observation holding = scene.source.Capture(true);
  EXPECT_EQ(scene.perception.Update(holding).held_object, "rubbish")
      << "opening " << holding.gripper_open_amount;
  executor.Execute({Pose{above, down}, true, true});
  EXPECT_EQ(scene.perception.Update(scene.source.Capture(true)).held_object, "");
}

}  // namespace
}  // namespace decobench::deco
