// Every registered predicate, with a true and a false case built in the drawer scene. The loop
// runs over the registry: a predicate registered without a case here fails the test.
#include <decobench/config.h>
#include <decobench/task/predicate.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>

namespace decobench::task {
namespace {

sim::ModelPtr DrawerModel() {
  static sim::ModelPtr model =
      sim::Model::FromFile(std::filesystem::path(kAssetDir) / "scenes" / "drawer.xml");
  return model;
}

void Home(sim::Simulation& sim) { sim.Reset(sim.model().FindId(mjOBJ_KEY, "home")); }

void SetJoint(sim::Simulation& sim, const std::string& joint, double value) {
  sim.d()->qpos[sim.m()->jnt_qposadr[sim.model().JointId(joint)]] = value;
}

// Puts a free body's origin at `pos` (world) with orientation `quat` (wxyz).
void PlaceBody(sim::Simulation& sim, const std::string& body, const double pos[3],
               const double quat[4] = nullptr) {
  const mjModel* m = sim.m();
  int joint = m->body_jntadr[sim.model().BodyId(body)];
  double* qpos = sim.d()->qpos + m->jnt_qposadr[joint];
  std::copy(pos, pos + 3, qpos);
  const double identity[4] = {1, 0, 0, 0};
  std::copy(quat ? quat : identity, (quat ? quat : identity) + 4, qpos + 3);
}

// Puts a free body at the centre of a site (after a forward pass, so the site pose is current).
void PlaceAtSite(sim::Simulation& sim, const std::string& body, const std::string& site) {
  sim.Forward();
  const double* p = sim.d()->site_xpos + 3 * sim.model().SiteId(site);
  PlaceBody(sim, body, p);
}

// Puts block_a between the fingers, closed to 14 mm each so both pads press its 32 mm faces.
void PinchBlock(sim::Simulation& sim) {
  SetJoint(sim, "panda_finger_joint1", 0.014);
  SetJoint(sim, "panda_finger_joint2", 0.014);
  sim.Forward();
  int tcp = sim.model().SiteId("tcp");
  double quat[4];
  mju_mat2Quat(quat, sim.d()->site_xmat + 9 * tcp);
  PlaceBody(sim, "block_a", sim.d()->site_xpos + 3 * tcp, quat);
}

struct Case {
  std::string yaml;  // the predicate use
  std::function<void(sim::Simulation&)> make_true;
  std::function<void(sim::Simulation&)> make_false;
};

const std::map<std::string, Case>& Cases() {
  static const std::map<std::string, Case> cases = {
      {"joint_above",
       {"{predicate: joint_above, joint: drawer_top_joint, value: 0.15}",
        [](sim::Simulation& s) { SetJoint(s, "drawer_top_joint", 0.2); },
        [](sim::Simulation& s) { SetJoint(s, "drawer_top_joint", 0.1); }}},
      {"joint_below",
       {"{predicate: joint_below, joint: \"drawer_{o}_joint\", value: 0.03}",
        [](sim::Simulation& s) { SetJoint(s, "drawer_middle_joint", 0.01); },
        [](sim::Simulation& s) { SetJoint(s, "drawer_middle_joint", 0.24); }}},
      {"inside_region",
       {"{predicate: inside_region, body: block_a, region: \"drawer_{o}_region\"}",
        [](sim::Simulation& s) {
          // The region moves with the drawer: open it first, then drop the block in.
          SetJoint(s, "drawer_middle_joint", 0.2);
          PlaceAtSite(s, "block_a", "drawer_middle_region");
        },
        [](sim::Simulation& s) {
          PlaceAtSite(s, "block_a", "drawer_middle_region");  // inside the closed drawer...
          SetJoint(s, "drawer_middle_joint", 0.2);  // ...which then slides out without it
        }}},
      {"all_inside_region",
       {"{predicate: all_inside_region, bodies: [block_a, block_b], region: chest_top_region}",
        [](sim::Simulation& s) {
          PlaceAtSite(s, "block_a", "chest_top_region");
          s.Forward();
          double p[3];
          mju_copy3(p, s.d()->site_xpos + 3 * s.model().SiteId("chest_top_region"));
          p[1] += 0.08;
          PlaceBody(s, "block_b", p);
        },
        [](sim::Simulation& s) { PlaceAtSite(s, "block_a", "chest_top_region"); }}},
      {"one_in_each_region",
       {"{predicate: one_in_each_region, bodies: [block_a, block_b], regions: "
        "[drawer_bottom_region, drawer_top_region]}",
        [](sim::Simulation& s) {  // the reverse assignment of the chain's is fine too
          PlaceAtSite(s, "block_b", "drawer_bottom_region");
          PlaceAtSite(s, "block_a", "drawer_top_region");
        },
        [](sim::Simulation& s) {  // both in one drawer leaves the other empty
          PlaceAtSite(s, "block_a", "drawer_bottom_region");
          s.Forward();
          double p[3];
          mju_copy3(p, s.d()->site_xpos + 3 * s.model().SiteId("drawer_bottom_region"));
          p[1] += 0.06;
          PlaceBody(s, "block_b", p);
        }}},
      {"not_grasped",
       {"{predicate: not_grasped, body: block_a}",
        [](sim::Simulation& s) { PlaceAtSite(s, "block_a", "chest_top_region"); },
        [](sim::Simulation& s) { PinchBlock(s); }}},
      {"resting",
       {"{predicate: resting, body: block_a}",
        [](sim::Simulation& s) { s.d()->qvel[s.m()->jnt_dofadr[s.model().JointId("block_a_joint")]] = 0.01; },
        [](sim::Simulation& s) {
          s.d()->qvel[s.m()->jnt_dofadr[s.model().JointId("block_a_joint")] + 2] = -0.3;
        }}},
  };
  return cases;
}

TEST(PredicateRegistryTest, EveryRegisteredPredicateHasATrueAndAFalseCase) {
  sim::ModelPtr model = DrawerModel();
  const Fields fields = {{"o", "middle"}};
  const auto& registry = PredicateRegistry::Instance();
  ASSERT_GE(registry.entries().size(), 7u);
  for (const PredicateInfo& info : registry.entries()) {
    SCOPED_TRACE(info.name);
    auto it = Cases().find(info.name);
    ASSERT_NE(it, Cases().end()) << "registered predicate '" << info.name
                                 << "' has no test case in predicate_test.cc";
    EXPECT_FALSE(info.doc.empty());
    std::unique_ptr<Predicate> predicate = MakePredicate(it->second.yaml, *model, fields);
    sim::Simulation sim(model);
    Home(sim);
    it->second.make_true(sim);
    sim.Forward();
    EXPECT_TRUE(predicate->Holds(sim)) << predicate->Explain(sim);
    Home(sim);
    it->second.make_false(sim);
    sim.Forward();
    EXPECT_FALSE(predicate->Holds(sim)) << predicate->Explain(sim);
    EXPECT_THAT(predicate->Explain(sim), testing::HasSubstr("false"));
  }
  EXPECT_EQ(Cases().size(), registry.entries().size()) << "a case names no registered predicate";
}

TEST(PredicateRegistryTest, EveryPredicateRejectsUnknownArgumentsAndMissingOnes) {
  sim::ModelPtr model = DrawerModel();
  for (const PredicateInfo& info : PredicateRegistry::Instance().entries()) {
    SCOPED_TRACE(info.name);
    EXPECT_THROW(MakePredicate("{predicate: " + info.name + ", colour: red}", *model),
                 TaskSpecError);
    bool any_required = std::any_of(info.args.begin(), info.args.end(),
                                    [](const ArgSpec& a) { return a.required; });
    if (any_required) {
      EXPECT_THROW(MakePredicate("{predicate: " + info.name + "}", *model), TaskSpecError);
    }
  }
}

TEST(PredicateTest, ExplainReportsTheMeasuredValue) {
  sim::ModelPtr model = DrawerModel();
  sim::Simulation sim(model);
  Home(sim);
  SetJoint(sim, "drawer_top_joint", 0.031);
  sim.Forward();
  auto below = MakePredicate("{predicate: joint_below, joint: drawer_top_joint, value: 0.03}",
                             *model);
  EXPECT_EQ(below->Explain(sim), "joint drawer_top_joint = 0.0310 < 0.03: false");
}

TEST(PredicateTest, BindingErrorsNameTheProblem) {
  sim::ModelPtr model = DrawerModel();
  auto message = [&](const std::string& yaml) -> std::string {
    try {
      MakePredicate(yaml, *model, {{"o", "top"}});
    } catch (const TaskSpecError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_THAT(message("{predicate: inside_region, body: blok_a, region: chest_top_region}"),
              testing::HasSubstr("did you mean 'block_a'"));
  EXPECT_THAT(message("{predicate: inside_region, body: block_a, region: tcp}"),
              testing::HasSubstr("not a box"));
  EXPECT_THAT(message("{predicate: joint_above, joint: block_a_joint, value: 0}"),
              testing::HasSubstr("free or ball joint"));
  EXPECT_THAT(message("{predicate: all_inside_region, bodies: [block_a, block_a], region: "
                      "chest_top_region}"),
              testing::HasSubstr("listed twice"));
  EXPECT_THAT(message("{predicate: all_inside_region, bodies: [], region: chest_top_region}"),
              testing::HasSubstr("cannot be empty"));
  EXPECT_THAT(message("{predicate: resting, body: block_a, max_speed: 0}"),
              testing::HasSubstr("must be > 0"));
  EXPECT_THAT(message("{predicate: inside_region, body: \"{object}\", region: chest_top_region}"),
              testing::HasSubstr("{object}"));
  EXPECT_THAT(message("{predicate: one_in_each_region, bodies: [block_a], regions: "
                      "[drawer_top_region, drawer_bottom_region]}"),
              testing::HasSubstr("at least as many bodies"));
}

TEST(PredicateTest, NotGraspedNeedsBothFingers) {
  sim::ModelPtr model = DrawerModel();
  sim::Simulation sim(model);
  Home(sim);
  PinchBlock(sim);
  sim.Forward();
  const mjModel* m = sim.m();
  int block = sim.model().BodyId("block_a");
  int left = sim.model().BodyId("panda_left_finger");
  int right = sim.model().BodyId("panda_right_finger");
  EXPECT_TRUE(TouchesBoth(m, sim.d(), block, left, right));
  // One finger opened wide: the block touches only the other one, so it is not grasped.
  SetJoint(sim, "panda_finger_joint1", 0.04);
  sim.Forward();
  EXPECT_FALSE(TouchesBoth(m, sim.d(), block, left, right));
  auto predicate = MakePredicate("{predicate: not_grasped, body: block_a}", *model);
  EXPECT_TRUE(predicate->Holds(sim)) << predicate->Explain(sim);
}

}  // namespace
}  // namespace decobench::task
