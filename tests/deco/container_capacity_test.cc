// Container capacities (assets/objects/container_capacity.yaml) measured in simulation: the
// slots follow from the scene model (region size, object sizes, the open fingers' reach), and
// every slot holds its object: placed there, physics settles, and every object ends inside the
// container's success region without interpenetrating a neighbour. The planner's box_in_cupboard
// precondition uses the capacity (two groceries in the cupboard plan, a full cupboard does not).
#include <decobench/config.h>
#include <decobench/deco/skill_model.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/sim/simulation.h>
#include <decobench/task/task_spec.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>

#include "../support/shipped.h"

namespace decobench::deco {
namespace {

const std::filesystem::path kCapacityFile =
    std::filesystem::path(kAssetDir) / "objects" / "container_capacity.yaml";

struct ContainerData {
  std::string region;
  std::vector<std::string> objects;
  double finger_reach = 0, slot_spacing = 0;
  std::vector<double> slots;
  int capacity = 0;
};

ContainerData Read(const char* container) {
  const YAML::Node n = YAML::LoadFile(kCapacityFile.string())[container];
  ContainerData c;
  c.region = n["region"].as<std::string>();
  c.objects = n["objects"].as<std::vector<std::string>>();
  c.finger_reach = n["finger_reach"].as<double>();
  c.slot_spacing = n["slot_spacing"].as<double>();
  c.slots = n["lateral_slots"].as<std::vector<double>>();
  c.capacity = n["capacity"].as<int>();
  return c;
}

Eigen::Matrix3d Mat(const double* m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = m[i];
  return r;
}

void SetFreePose(sim::Simulation& sim, int body, const Eigen::Vector3d& pos,
                 const Eigen::Matrix3d& rot) {
  const mjModel* m = sim.m();
  const int adr = m->jnt_qposadr[m->body_jntadr[body]];
  double* q = sim.d()->qpos + adr;
  for (int i = 0; i < 3; ++i) q[i] = pos[i];
  double mat[9];
  for (int i = 0; i < 9; ++i) mat[i] = rot(i / 3, i % 3);
  mju_mat2Quat(q + 3, mat);
  double* v = sim.d()->qvel + m->jnt_dofadr[m->body_jntadr[body]];
  for (int i = 0; i < 6; ++i) v[i] = 0;
}

// The site's half size along its axes, and whether the body's origin is inside it.
bool Inside(const sim::Simulation& sim, int site, int body) {
  const Eigen::Vector3d p(sim.d()->xpos + 3 * body), c(sim.d()->site_xpos + 3 * site);
  const Eigen::Vector3d local = Mat(sim.d()->site_xmat + 9 * site).transpose() * (p - c);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(local[i]) > sim.m()->site_size[3 * site + i]) return false;
  }
  return true;
}

// Deepest penetration between geoms of two different bodies of `bodies`.
double DeepestBetween(const sim::Simulation& sim, const std::vector<int>& bodies) {
  double deepest = 0;
  for (int i = 0; i < sim.d()->ncon; ++i) {
    const mjContact& c = sim.d()->contact[i];
    const int b1 = sim.m()->geom_bodyid[c.geom1], b2 = sim.m()->geom_bodyid[c.geom2];
    const bool both = std::count(bodies.begin(), bodies.end(), b1) &&
                      std::count(bodies.begin(), bodies.end(), b2) && b1 != b2;
    if (both) deepest = std::max(deepest, -c.dist);
  }
  return deepest;
}

// Half-size of a body's box geom along body axis `axis`.
double HalfSize(const mjModel* m, int body, int axis) {
  double out = 0;
  for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; ++g) {
    if (m->geom_type[g] == mjGEOM_BOX) out = std::max(out, m->geom_size[3 * g + axis]);
  }
  return out;
}

// Slots for objects of lateral half-width `half`: centre, then pairs at multiples of the
// spacing (the open fingers, `reach` from the hand's centre, must clear the neighbour), inside
// the region's lateral half-size.
int SlotsThatFit(double region_half, double half, double reach, double spacing) {
  EXPECT_GE(spacing, reach + half) << "slot spacing too small for the open fingers";
  int n = 1;
  for (int k = 1; k * spacing + half <= region_half; ++k) n += 2;
  return n;
}

// Slots at least one spacing apart (the open fingers clear the neighbour).
void ExpectSpaced(const ContainerData& data) {
  for (size_t a = 0; a < data.slots.size(); ++a) {
    for (size_t b = a + 1; b < data.slots.size(); ++b) {
      EXPECT_GE(std::abs(data.slots[a] - data.slots[b]), data.slot_spacing - 1e-9)
          << "slots " << data.slots[a] << " and " << data.slots[b];
    }
  }
}

sim::ModelPtr SceneOf(const std::string& task_id) {
  return task::LoadSceneModel(test::ShippedRegistry().Get(task_id), kAssetDir);
}

TEST(ContainerCapacityTest, CupboardSlotsFollowFromTheSceneAndEachHoldsAGrocery) {
  const ContainerData data = Read("cupboard");
  const task::TaskSpec& spec = test::ShippedRegistry().Get("box_in_cupboard");
  task::BoundTask bound(spec, SceneOf("box_in_cupboard"));
  sim::Simulation sim(bound.model());
  bound.ApplyInitialState(sim, 0, 1000);
  const mjModel* m = sim.m();
  const int region = bound.model()->SiteId(data.region);
  // Groceries lie top face to the opening with their thin side (body y) along the cupboard.
  double half = 0;
  std::vector<int> bodies;
  for (const std::string& g : data.objects) {
    bodies.push_back(bound.model()->BodyId(g));
    half = std::max(half, HalfSize(m, bodies.back(), 1));
  }
  EXPECT_EQ(SlotsThatFit(m->site_size[3 * region + 1], half, data.finger_reach, data.slot_spacing),
            data.capacity);
  ASSERT_EQ(static_cast<int>(data.slots.size()), data.capacity);
  ExpectSpaced(data);
  ASSERT_LE(data.capacity, static_cast<int>(bodies.size()));

  // Fill every slot: grocery k as the cupboard stores it (its cupboard_spot site's frame),
  // moved laterally to slot k.
  const int cupboard = bound.model()->BodyId("cupboard");
  const Eigen::Vector3d lateral = Mat(sim.d()->xmat + 9 * cupboard).col(1);
  for (int k = 0; k < data.capacity; ++k) {
    const int spot = bound.model()->SiteId("cupboard_spot_" + data.objects[k]);
    const Eigen::Matrix3d rot = Mat(sim.d()->site_xmat + 9 * spot);
    const Eigen::Vector3d inner_face =
        Eigen::Vector3d(sim.d()->site_xpos + 3 * spot) - m->site_size[3 * spot + 2] * rot.col(2);
    const Eigen::Vector3d pos = inner_face +
                                (task::BottomOffset(m, bodies[k]) + 0.001) * rot.col(2) +
                                (data.slots[k] - m->site_pos[3 * spot + 1]) * lateral;
    SetFreePose(sim, bodies[k], pos, rot);
  }
  sim.Forward();
  for (int i = 0; i < 1000; ++i) sim.Step();  // 2 s at the scene's time step
  for (int k = 0; k < data.capacity; ++k) {
    EXPECT_TRUE(Inside(sim, region, bodies[k])) << data.objects[k] << " left the cupboard";
  }
  EXPECT_LT(DeepestBetween(sim, bodies), 0.002);
}

TEST(ContainerCapacityTest, DrawerSlotsFollowFromTheSceneAndEachHoldsABlock) {
  const ContainerData data = Read("drawer");
  const task::TaskSpec& spec = test::ShippedRegistry().Get("put_two_in_same");
  task::BoundTask bound(spec, SceneOf("put_two_in_same"));
  sim::Simulation sim(bound.model());
  const mjModel* m = sim.m();
  const int region = bound.model()->SiteId(data.region);
  std::vector<int> bodies;
  double half = 0;
  for (const std::string& b : data.objects) {
    bodies.push_back(bound.model()->BodyId(b));
    half = std::max(half, HalfSize(m, bodies.back(), 1));
  }
  EXPECT_EQ(SlotsThatFit(m->site_size[3 * region + 1], half, data.finger_reach, data.slot_spacing),
            data.capacity);
  ASSERT_EQ(static_cast<int>(data.slots.size()), data.capacity);
  ExpectSpaced(data);
  // The scene has two blocks: every pair of slots is filled in turn, so each slot holds a block
  // beside a neighbour.
  for (size_t a = 0; a < data.slots.size(); ++a) {
    for (size_t b = a + 1; b < data.slots.size(); ++b) {
      SCOPED_TRACE(testing::Message() << "slots " << data.slots[a] << ", " << data.slots[b]);
      bound.ApplyInitialState(sim, 0, 1000);
      const int joint = bound.model()->JointId("drawer_top_joint");
      sim.d()->qpos[m->jnt_qposadr[joint]] = 0.24;  // open
      sim.Forward();
      const Eigen::Matrix3d rot = Mat(sim.d()->site_xmat + 9 * region);
      const Eigen::Vector3d floor = Eigen::Vector3d(sim.d()->site_xpos + 3 * region) -
                                    m->site_size[3 * region + 2] * rot.col(2);
      const double slot[2] = {data.slots[a], data.slots[b]};
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d pos =
            floor + (task::BottomOffset(m, bodies[k]) + 0.002) * rot.col(2) + slot[k] * rot.col(1);
        SetFreePose(sim, bodies[k], pos, rot);
      }
      sim.Forward();
      for (int i = 0; i < 1000; ++i) sim.Step();
      for (int k = 0; k < 2; ++k) {
        EXPECT_TRUE(Inside(sim, region, bodies[k])) << data.objects[k] << " left the drawer";
      }
      EXPECT_LT(DeepestBetween(sim, bodies), 0.002);
    }
  }
}

TEST(ContainerCapacityTest, ThePlannerFillsTheCupboardUpToItsCapacity) {
  EXPECT_EQ(DefaultContainerCapacity().cupboard, Read("cupboard").capacity);
  EXPECT_EQ(DefaultContainerCapacity().drawer, Read("drawer").capacity);
  SymbolicPlanner planner;
  PlannerObservation observation;
  observation.facts.object_place = {
      {"spam", "table"}, {"sugar", "table"}, {"strawberry_jello", "table"}};
  PlanResult r = planner.Plan("put the spam and then the sugar in the cupboard", observation,
                              test::ShippedLibrary());
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.detail;
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[1].fields.at("g"), "sugar");
  // A cupboard of capacity 2 holding two groceries must give one back for a third.
  ContainerCapacity two;
  two.cupboard = 2;
  two.drawer = 3;
  SymbolicPlanner small({}, MakeBuiltInSkills(two));
  observation.facts.object_place = {
      {"spam", "cupboard"}, {"sugar", "cupboard"}, {"strawberry_jello", "table"}};
  r = small.Plan("put the jello in the cupboard and leave the spam and the sugar in it",
                 observation, test::ShippedLibrary());
  EXPECT_EQ(r.status, PlanStatus::kNoPlan) << r.detail;
  r = planner.Plan("put the jello in the cupboard", observation, test::ShippedLibrary());
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.detail;
  EXPECT_EQ(r.steps.size(), 1u);
  // Bad capacity files are named.
  const std::filesystem::path bad = std::filesystem::temp_directory_path() / "capacity_bad.yaml";
  std::ofstream(bad) << "cupboard: {capacity: 0}\ndrawer: {capacity: 2}\n";
  EXPECT_THROW(LoadContainerCapacity(bad), std::runtime_error);
  std::filesystem::remove(bad);
}

}  // namespace
}  // namespace decobench::deco
