// Seeded initial states: for every shipped task, variation and seeds 0..2 the success predicates
// are false at the start, placements respect regions, margins and min_distance, parked bodies are
// away, the state settles, and the same (task, variation, seed) gives a bit-identical state.
#include <decobench/config.h>
#include <decobench/task/task_spec.h>

#include "../support/shipped.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <map>
#include <numbers>

namespace decobench::task {
namespace {

const TaskRegistry& Registry() { return test::ShippedRegistry(); }

sim::ModelPtr SceneOf(const TaskSpec& spec) {
  static std::map<std::string, sim::ModelPtr> cache;
  auto& model = cache[spec.scene];
  if (!model) model = LoadSceneModel(spec, kAssetDir);
  return model;
}

Eigen::Vector3d LocalInSite(const sim::Simulation& sim, int body, int site) {
  const mjData* d = sim.d();
  Eigen::Vector3d delta;
  for (int i = 0; i < 3; ++i) delta[i] = d->xpos[3 * body + i] - d->site_xpos[3 * site + i];
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d->site_xmat + 9 * site);
  return r.transpose() * delta;
}

double Yaw(const double* quat_wxyz) {
  const double w = quat_wxyz[0], x = quat_wxyz[1], y = quat_wxyz[2], z = quat_wxyz[3];
  return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

// Checks the state ApplyInitialState produced against the bound initial state.
void ExpectPlacementRespected(const sim::Simulation& sim, const BoundInitialState& init) {
  const mjModel* m = sim.m();
  const mjData* d = sim.d();
  for (const auto& fixture : init.fixtures) {
    const double* pos = d->mocap_pos + 3 * fixture.mocap;
    if (fixture.x) {
      EXPECT_GE(pos[0], fixture.x->min);
      EXPECT_LE(pos[0], fixture.x->max);
    }
    if (fixture.y) {
      EXPECT_GE(pos[1], fixture.y->min);
      EXPECT_LE(pos[1], fixture.y->max);
    }
    if (fixture.yaw) {
      double yaw = Yaw(d->mocap_quat + 4 * fixture.mocap);
      if (yaw < fixture.yaw->min - 1e-9) yaw += 2 * std::numbers::pi;
      EXPECT_GE(yaw, fixture.yaw->min - 1e-9);
      EXPECT_LE(yaw, fixture.yaw->max + 1e-9);
    }
    EXPECT_DOUBLE_EQ(pos[2], m->body_pos[3 * fixture.body + 2]);  // z from the model
  }
  for (const auto& joint : init.joints) {
    double q = d->qpos[m->jnt_qposadr[joint.joint]];
    EXPECT_GE(q, joint.value.min);
    EXPECT_LE(q, joint.value.max);
  }
  for (size_t i = 0; i < init.objects.size(); ++i) {
    const auto& object = init.objects[i];
    const std::string name = sim.model().Name(mjOBJ_BODY, object.body);
    SCOPED_TRACE(name);
    Eigen::Vector3d local = LocalInSite(sim, object.body, object.region);
    const double* size = m->site_size + 3 * object.region;
    EXPECT_LE(std::abs(local.x()), size[0] - object.margin + 1e-9);
    EXPECT_LE(std::abs(local.y()), size[1] - object.margin + 1e-9);
    // Resting on the region's bottom face.
    EXPECT_NEAR(local.z(), -size[2] + object.bottom_offset + kDropClearance, 1e-9);
    for (size_t j = 0; j < i; ++j) {
      int other = init.objects[j].body;
      Eigen::Vector3d delta(d->xpos[3 * object.body] - d->xpos[3 * other],
                            d->xpos[3 * object.body + 1] - d->xpos[3 * other + 1],
                            d->xpos[3 * object.body + 2] - d->xpos[3 * other + 2]);
      EXPECT_GE(delta.norm(), object.min_distance - 1e-12);
    }
  }
  for (int body : init.park) {
    EXPECT_GT(d->xpos[3 * body + 1], 2.0);  // far to the side, on the floor
    EXPECT_NEAR(d->xpos[3 * body + 2], BottomOffset(m, body) + kDropClearance, 1e-12);
  }
}

TEST(InitialStateTest, EveryTaskStartsUnsolvedWithPlacementsRespected) {
  for (const TaskSpec& spec : Registry().tasks()) {
    BoundTask task(spec, SceneOf(spec));
    sim::Simulation sim(task.model());
    for (int v = 0; v < spec.num_variations(); ++v) {
      for (std::uint64_t seed = 0; seed < 3; ++seed) {
        SCOPED_TRACE(spec.id + "/" + spec.variations[v].name + "/seed " + std::to_string(seed));
        task.ApplyInitialState(sim, v, seed);
        EXPECT_FALSE(task.Succeeded(sim, v)) << task.ExplainSuccess(sim, v);
        ExpectPlacementRespected(sim, task.InitialState(v));
      }
    }
  }
}

TEST(InitialStateTest, InitialStatesSettleWithoutSolvingTheTask) {
  for (const TaskSpec& spec : Registry().tasks()) {
    BoundTask task(spec, SceneOf(spec));
    sim::Simulation sim(task.model());
    const mjModel* m = sim.m();
    for (int v = 0; v < spec.num_variations(); ++v) {
      for (std::uint64_t seed = 0; seed < 3; ++seed) {
        SCOPED_TRACE(spec.id + "/" + spec.variations[v].name + "/seed " + std::to_string(seed));
        task.ApplyInitialState(sim, v, seed);
        // Hold every joint-driven actuator at its current position.
        for (int a = 0; a < m->nu; ++a) {
          if (m->actuator_trntype[a] == mjTRN_JOINT) {
            sim.d()->ctrl[a] = sim.d()->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]];
          }
        }
        std::vector<Eigen::Vector3d> placed_at;
        for (const auto& object : task.InitialState(v).objects) {
          placed_at.emplace_back(sim.d()->xpos[3 * object.body], sim.d()->xpos[3 * object.body + 1],
                                 sim.d()->xpos[3 * object.body + 2]);
        }
        for (int i = 0; i < 250; ++i) sim.Step();  // 0.5 s
        EXPECT_NO_THROW(sim.CheckWarnings());
        EXPECT_FALSE(task.Succeeded(sim, v)) << task.ExplainSuccess(sim, v);
        int k = 0;
        for (const auto& object : task.InitialState(v).objects) {
          const std::string name = sim.model().Name(mjOBJ_BODY, object.body);
          // Settling moves a placed object by millimetres at most (placement "spots" such as
          // cupboard_spot_<g> are smaller than that, so the test is on the motion, not the site).
          const Eigen::Vector3d now(sim.d()->xpos[3 * object.body], sim.d()->xpos[3 * object.body + 1],
                                    sim.d()->xpos[3 * object.body + 2]);
          EXPECT_LT((now - placed_at[k++]).norm(), 0.01) << name << " moved while settling";
          const double* qvel = sim.d()->qvel + m->jnt_dofadr[m->body_jntadr[object.body]];
          EXPECT_LT(std::sqrt(qvel[0] * qvel[0] + qvel[1] * qvel[1] + qvel[2] * qvel[2]), 0.01)
              << name << " is still moving";
        }
      }
    }
  }
}

TEST(InitialStateTest, SameSeedIsBitIdenticalAndSeedsDiffer) {
  for (const TaskSpec& spec : Registry().tasks()) {
    SCOPED_TRACE(spec.id);
    BoundTask task(spec, SceneOf(spec));
    sim::Simulation a(task.model()), b(task.model());
    const int v = spec.num_variations() - 1;
    task.ApplyInitialState(a, v, 11);
    task.ApplyInitialState(b, 0, 3);  // disturb b first: nothing may leak between episodes
    task.ApplyInitialState(b, v, 11);
    EXPECT_EQ(a.SaveState(), b.SaveState());
    task.ApplyInitialState(b, v, 12);
    EXPECT_NE(a.SaveState(), b.SaveState());
  }
}

TEST(InitialStateTest, EpisodeSeedIsAStableHash) {
  // FNV-1a 64 of "open_drawer\0bottom\0" + 8 little-endian seed bytes; must never change, or
  // every published seed would give a different episode.
  EXPECT_EQ(EpisodeSeed("open_drawer", "bottom", 0), 0x50c4c2c7937d7c4aull);
  EXPECT_NE(EpisodeSeed("open_drawer", "bottom", 1), EpisodeSeed("open_drawer", "bottom", 0));
  EXPECT_NE(EpisodeSeed("open_drawer", "middle", 0), EpisodeSeed("open_drawer", "bottom", 0));
  EXPECT_NE(EpisodeSeed("open_drawerb", "ottom", 0), EpisodeSeed("open_drawer", "bottom", 0));
}

TEST(InitialStateTest, GoldenEpisodeIsReproducedExactly) {
  // The sampler uses only std::mt19937_64 (fully specified by the standard) and its own
  // integer-to-double mapping, so these values hold on every platform and build. Changing them
  // changes every published episode: do it only deliberately.
  const TaskSpec& spec = Registry().Get("put_in_opened_drawer");
  BoundTask task(spec, SceneOf(spec));
  sim::Simulation sim(task.model());
  task.ApplyInitialState(sim, 0, 0);
  const double* chest = sim.d()->mocap_pos;
  EXPECT_DOUBLE_EQ(chest[0], 0.46457073711446856);
  EXPECT_DOUBLE_EQ(chest[1], -0.046254143290925608);
  EXPECT_DOUBLE_EQ(sim.d()->mocap_quat[3], 0.99014998364471907);
  const double* block = sim.d()->xpos + 3 * sim.model().BodyId("block_a");
  EXPECT_DOUBLE_EQ(block[0], 0.374076352019727);
  EXPECT_DOUBLE_EQ(block[1], 0.013627502356486312);
}

TEST(InitialStateTest, ChestPoseIsSampledInItsRanges) {
  const TaskSpec& spec = Registry().Get("open_drawer");
  BoundTask task(spec, SceneOf(spec));
  sim::Simulation sim(task.model());
  int mocap = sim.m()->body_mocapid[sim.model().BodyId("chest")];
  double min_yaw = 10, max_yaw = -10;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task.ApplyInitialState(sim, 0, seed);
    double yaw = Yaw(sim.d()->mocap_quat + 4 * mocap);
    if (yaw < 0) yaw += 2 * std::numbers::pi;
    min_yaw = std::min(min_yaw, yaw);
    max_yaw = std::max(max_yaw, yaw);
  }
  // pi +- pi/8, well covered by 200 seeds.
  EXPECT_LT(min_yaw, std::numbers::pi - 0.3);
  EXPECT_GT(max_yaw, std::numbers::pi + 0.3);
  EXPECT_GE(min_yaw, 2.7489 - 1e-9);
  EXPECT_LE(max_yaw, 3.5343 + 1e-9);
}

TEST(InitialStateTest, ImpossiblePlacementNamesTaskVariationSeedAndObject) {
  const std::string yaml = R"(
id: crowded
kind: atomic
domain: drawer
scene: drawer
skill: put_in_opened_drawer
variations: [{name: top, o: top}]
instructions: ["crowd the {o} drawer"]
initial_state:
  objects:
    - {body: block_a, region: "drawer_{o}_region", margin: 0.05}
    - {body: block_b, region: "drawer_{o}_region", margin: 0.05}
  min_distance: 0.5
  park: [jello]
success:
  - {predicate: inside_region, body: block_a, region: chest_top_region}
)";
  TaskSpec spec = TaskRegistry::LoadText(yaml, "crowded.yaml");
  BoundTask task(spec, SceneOf(spec));
  sim::Simulation sim(task.model());
  try {
    task.ApplyInitialState(sim, 0, 5);
    FAIL() << "expected a placement failure";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("task crowded, variation top, seed 5"));
    EXPECT_THAT(e.what(), testing::HasSubstr("could not place block_b"));
    EXPECT_THAT(e.what(), testing::HasSubstr("drawer_top_region"));
  }
}

TEST(InitialStateTest, RejectsASimulationOfAnotherModel) {
  const TaskSpec& spec = Registry().Get("open_drawer");
  BoundTask task(spec, SceneOf(spec));
  sim::Simulation other(sim::Model::FromFile(std::filesystem::path(kAssetDir) / "scenes" /
                                             "drawer.xml"));
  EXPECT_THROW(task.ApplyInitialState(other, 0, 0), std::invalid_argument);
  sim::Simulation sim(task.model());
  EXPECT_THROW(task.ApplyInitialState(sim, 3, 0), std::out_of_range);
}

TEST(BottomOffsetTest, SupportsPrimitiveShapes) {
  const std::string xml = R"(
<mujoco>
  <worldbody>
    <body name="box"><freejoint/><geom type="box" size="0.01 0.02 0.03" pos="0 0 0.01"/></body>
    <body name="sphere"><freejoint/><geom type="sphere" size="0.02"/></body>
    <body name="standing_capsule"><freejoint/><geom type="capsule" size="0.01 0.03"/></body>
    <body name="lying_capsule"><freejoint/>
      <geom type="capsule" size="0.01 0.03" quat="0.70710678 0.70710678 0 0"/></body>
    <body name="lying_cylinder"><freejoint/>
      <geom type="cylinder" size="0.02 0.05" quat="0.70710678 0 0.70710678 0"/></body>
    <body name="tilted_box"><freejoint/>
      <geom type="box" size="0.01 0.01 0.01" quat="0.92387953 0.38268343 0 0"/></body>
    <body name="two_geoms"><freejoint/>
      <geom type="sphere" size="0.01" pos="0 0 -0.05"/>
      <geom type="box" size="0.02 0.02 0.02" contype="0" conaffinity="0" pos="0 0 -0.2"/></body>
  </worldbody>
</mujoco>)";
  sim::ModelPtr model = sim::Model::FromXmlString(xml, ".", "shapes");
  const mjModel* m = model->get();
  EXPECT_NEAR(BottomOffset(m, model->BodyId("box")), 0.02, 1e-12);
  EXPECT_NEAR(BottomOffset(m, model->BodyId("sphere")), 0.02, 1e-12);
  EXPECT_NEAR(BottomOffset(m, model->BodyId("standing_capsule")), 0.04, 1e-12);
  EXPECT_NEAR(BottomOffset(m, model->BodyId("lying_capsule")), 0.01, 1e-9);
  EXPECT_NEAR(BottomOffset(m, model->BodyId("lying_cylinder")), 0.02, 1e-9);
  EXPECT_NEAR(BottomOffset(m, model->BodyId("tilted_box")), 0.01 * std::sqrt(2.0), 1e-9);
  // Visual-only geoms (no contacts) do not hold the body up.
  EXPECT_NEAR(BottomOffset(m, model->BodyId("two_geoms")), 0.06, 1e-12);
}

}  // namespace
}  // namespace decobench::task
