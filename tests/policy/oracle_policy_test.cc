// The oracle atomic-skill policy: instruction matching, and its actions executed on the real
// simulation with the keyframe executor reach every atomic task's success predicates.
#include <decobench/config.h>
#include <decobench/demo/generator.h>
#include <decobench/policy/oracle_policy.h>
#include <gtest/gtest.h>

#include "../support/shipped.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <set>

namespace decobench::policy {
namespace {

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

const task::InstructionLibrary& Library() { return test::ShippedLibrary(); }

const task::AtomicInstruction& Matched(const std::string& instruction) {
  const InstructionMatch m = MatchInstruction(Library(), instruction);
  EXPECT_GE(m.index, 0) << instruction;
  return Library().entries.at(m.index);
}

TEST(InstructionTokensTest, LowerCaseWordsWithoutStopWords) {
  EXPECT_EQ(InstructionTokens("Put the block on the drawer's surface, please!"),
            (std::vector<std::string>{"put", "block", "on", "drawer", "surface"}));
  EXPECT_TRUE(InstructionTokens("  the a  ").empty());
}

TEST(MatchInstructionTest, EveryLibraryTextMatchesExactly) {
  for (const task::AtomicInstruction& entry : Library().entries) {
    const InstructionMatch m = MatchInstruction(Library(), entry.text);
    ASSERT_GE(m.index, 0);
    EXPECT_TRUE(m.exact) << entry.text;
    EXPECT_EQ(Library().entries[m.index].text, entry.text);
  }
  // Case and spacing do not matter for an exact match.
  const InstructionMatch m = MatchInstruction(Library(), "  Open THE   top drawer ");
  EXPECT_TRUE(m.exact);
  EXPECT_EQ(Library().entries[m.index].task, "open_drawer");
  EXPECT_EQ(Library().entries[m.index].fields.at("o"), "top");
}

TEST(MatchInstructionTest, ParaphrasesMapToTheirAtomicInstruction) {
  struct Case {
    std::string text, task, field, value;
  };
  const std::vector<Case> cases = {
      {"please pull the middle drawer out", "open_drawer", "o", "middle"},
      {"push the bottom drawer shut", "close_drawer", "o", "bottom"},
      {"slide the top drawer back in", "close_drawer", "o", "top"},
      {"drop the block into the middle drawer", "put_in_opened_drawer", "o", "middle"},
      {"take the block from the top drawer and put it on the chest", "take_out_of_opened_drawer",
       "o", "top"},
      {"store the spam inside the cupboard", "box_in_cupboard", "g", "spam"},
      {"take the sugar out of the cupboard", "box_out_of_cupboard", "g", "sugar"},
      {"sweep the dirt into the dustpan with the broom", "sweep_to_dustpan", "", ""},
      {"throw the rubbish in the dustpan", "rubbish_in_dustpan", "", ""},
      {"take the broom out of the cupboard", "broom_out_of_cupboard", "", ""},
  };
  for (const Case& c : cases) {
    const task::AtomicInstruction& entry = Matched(c.text);
    EXPECT_EQ(entry.task, c.task) << c.text << " -> " << entry.text;
    if (!c.field.empty()) EXPECT_EQ(entry.fields.at(c.field), c.value) << c.text;
  }
}

TEST(MatchInstructionTest, LongHorizonInstructionMapsToOneAtomicInstruction) {
  std::set<std::string> atomic;
  for (const auto& spec : Registry().tasks()) {
    if (spec.kind == task::TaskKind::kAtomic) atomic.insert(spec.id);
  }
  int checked = 0;
  for (const auto& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kLongHorizon) continue;
    for (int v = 0; v < spec.num_variations(); ++v) {
      for (const std::string& text : spec.Instructions(v)) {
        const InstructionMatch m = MatchInstruction(Library(), text);
        ASSERT_GE(m.index, 0) << text;
        EXPECT_TRUE(atomic.count(Library().entries[m.index].task)) << text;
        EXPECT_EQ(MatchInstruction(Library(), text).index, m.index);  // deterministic
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 30);
  // A concrete one: the nearest atomic instruction of "put the block in the top drawer and
  // close it" is putting the block in (5 of 8 words shared).
  EXPECT_EQ(Matched("put the block in the top drawer and close it").text,
            "put the block in the top drawer");
}

TEST(MatchInstructionTest, TiesGoToTheEarlierEntryAndNoSharedWordIsNoMatch) {
  task::InstructionLibrary library;
  library.entries = {{"a", {}, "open the red box"}, {"b", {}, "open the blue box"}};
  EXPECT_EQ(MatchInstruction(library, "open the box").index, 0);
  EXPECT_EQ(MatchInstruction(library, "open the blue box now").index, 1);
  EXPECT_EQ(MatchInstruction(library, "dance a jig").index, -1);
  EXPECT_EQ(MatchInstruction({}, "open the box").index, -1);
}

// One task's scene with the real executor the oracle's actions run on.
struct Scene {
  explicit Scene(const task::TaskSpec& spec)
      : model(task::LoadSceneModel(spec, kAssetDir)),
        bound(spec, model),
        sim(model),
        executor(sim),
        source(sim, nullptr) {}

  void Start(int v, std::uint64_t seed) {
    bound.ApplyInitialState(sim, v, seed);
    executor.ResetToSimulation();
    executor.Idle(150);  // as the demo generator settles placed objects
  }

  // Runs the oracle on `instruction` until it has replayed a complete plan. Returns the number
  // of actions executed; fails the test on a policy error or too many actions.
  int RunSkill(OraclePolicy& oracle, const std::string& instruction) {
    oracle.ResetSkill(instruction);
    int actions = 0;
    while (!oracle.Exhausted() && actions < 40) {
      auto t0 = std::chrono::steady_clock::now();
      const PolicyReply reply = oracle.Act(source.Capture());
      auto t1 = std::chrono::steady_clock::now();
      act_seconds += std::chrono::duration<double>(t1 - t0).count();
      EXPECT_TRUE(reply.ok()) << instruction << ": " << reply.detail;
      if (!reply.ok()) return actions;
      EXPECT_TRUE(reply.action.goal_pose.has_value() || !oracle.Exhausted());
      last = reply.action;
      const motion::ExecutionResult r = executor.Execute(ToKeyframeAction(reply.action));
      execute_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      EXPECT_TRUE(r.ok()) << instruction << ": keyframe " << actions << ": " << r.message;
      ++actions;
    }
    EXPECT_TRUE(oracle.Exhausted()) << instruction;
    executor.Idle(100);  // released objects come to rest before judging
    return actions;
  }

  sim::ModelPtr model;
  task::BoundTask bound;
  sim::Simulation sim;
  motion::KeyframeExecutor executor;
  ObservationSource source;
  PolicyAction last;
  double act_seconds = 0.0;      // wall time inside Act() (the oracle's private runs)
  double execute_seconds = 0.0;  // wall time executing its actions on the real simulation
};

class EveryAtomicTaskTest : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAtomicTaskTest, OracleActionsReachTheSuccessPredicates) {
  const task::TaskSpec& spec = Registry().Get(GetParam());
  Scene scene(spec);
  const demo::EpisodePlan plan = demo::PlanEpisode(spec, 0, 0);
  ASSERT_EQ(plan.variation, 0);
  scene.Start(0, plan.init_seed);
  ASSERT_FALSE(scene.bound.Succeeded(scene.sim, 0));

  OraclePolicy oracle(Library(), Registry(), scene.sim);
  const std::string instruction = spec.Instructions(0).at(0);
  const int actions = scene.RunSkill(oracle, instruction);
  EXPECT_GE(actions, 2);
  ASSERT_NE(oracle.matched(), nullptr);
  EXPECT_EQ(oracle.matched()->task, spec.id);
  EXPECT_EQ(oracle.plans(), 1) << "the real robot diverged from the private run";
  EXPECT_TRUE(scene.bound.Succeeded(scene.sim, 0))
      << spec.id << ": " << scene.bound.ExplainSuccess(scene.sim, 0);
  // The goal pose is where the skill ends.
  ASSERT_TRUE(scene.last.goal_pose.has_value());
  EXPECT_LT((scene.executor.TcpPose().position - scene.last.goal_pose->position).norm(), 0.01);

  // Asked again at its goal, it holds the last keyframe instead of starting over.
  const PolicyReply hold = oracle.Act(scene.source.Capture());
  ASSERT_TRUE(hold.ok()) << hold.detail;
  EXPECT_EQ(oracle.plans(), 1);
  EXPECT_TRUE(hold.action.tcp_pose.position.isApprox(scene.last.tcp_pose.position));
}

std::vector<std::string> AtomicTaskIds() {
  std::vector<std::string> ids;
  for (const auto& spec : Registry().tasks()) {
    if (spec.kind == task::TaskKind::kAtomic) ids.push_back(spec.id);
  }
  return ids;
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryAtomicTaskTest, ::testing::ValuesIn(AtomicTaskIds()),
                         [](const auto& info) { return info.param; });

TEST(OraclePolicyTest, ComposesPutTwoInSameFromAtomicInstructions) {
  // "the block" is whichever block lies where the atomic demonstrations start it: the second
  // put acts on block_b because block_a is already in the drawer.
  const task::TaskSpec& spec = Registry().Get("put_two_in_same");
  Scene scene(spec);
  scene.Start(0, 7);
  OraclePolicy oracle(Library(), Registry(), scene.sim);
  const std::string o = spec.variations[0].fields.at("o");
  scene.RunSkill(oracle, "open the " + o + " drawer");
  scene.RunSkill(oracle, "put the block in the " + o + " drawer");
  EXPECT_EQ(oracle.resolved_fields().at("object"), "block_a");
  scene.RunSkill(oracle, "put the block in the " + o + " drawer");
  EXPECT_EQ(oracle.resolved_fields().at("object"), "block_b");
  EXPECT_TRUE(scene.bound.Succeeded(scene.sim, 0)) << scene.bound.ExplainSuccess(scene.sim, 0);
}

TEST(OraclePolicyTest, ReplansWhenTheRobotDidNotFollow) {
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  Scene scene(spec);
  scene.Start(1, 3);
  OraclePolicy oracle(Library(), Registry(), scene.sim);
  oracle.ResetSkill("open the middle drawer");
  const PolicyReply first = oracle.Act(scene.source.Capture());
  ASSERT_TRUE(first.ok()) << first.detail;
  EXPECT_EQ(oracle.plans(), 1);
  // The first keyframe was not executed: the robot is still at its start pose.
  const PolicyReply second = oracle.Act(scene.source.Capture());
  ASSERT_TRUE(second.ok()) << second.detail;
  EXPECT_EQ(oracle.plans(), 2);
  EXPECT_NE(second.detail.find("re-planned"), std::string::npos) << second.detail;
  EXPECT_TRUE(second.action.tcp_pose.position.isApprox(first.action.tcp_pose.position, 1e-6));
}

// Every action of one skill run to completion, as the evaluator would execute them.
std::vector<PolicyAction> SkillActions(Scene& scene, OraclePolicy& oracle,
                                       const std::string& instruction) {
  std::vector<PolicyAction> actions;
  oracle.ResetSkill(instruction);
  while (!oracle.Exhausted() && actions.size() < 40) {
    const PolicyReply reply = oracle.Act(scene.source.Capture());
    EXPECT_TRUE(reply.ok()) << reply.detail;
    if (!reply.ok()) break;
    actions.push_back(reply.action);
    EXPECT_TRUE(scene.executor.Execute(ToKeyframeAction(reply.action)).ok());
  }
  return actions;
}

TEST(OraclePolicyTest, InStepKeyframesAreThoseOfTheWholePrivateRun) {
  // Running the skill in step with the real robot (the default) must give the keyframes that
  // running all of it privately first gives, with the goal pose known from the keyframe that
  // completes the gripper cycle on.
  const task::TaskSpec& spec = Registry().Get("put_in_opened_drawer");
  const std::string instruction = spec.Instructions(1).at(0);
  std::vector<PolicyAction> by_mode[3];
  for (int changes : {0, 1, 2}) {
    Scene scene(spec);
    scene.Start(1, 5);
    OracleOptions options;
    options.in_step_gripper_changes = changes;
    OraclePolicy oracle(Library(), Registry(), scene.sim, options);
    by_mode[changes] = SkillActions(scene, oracle, instruction);
    EXPECT_EQ(oracle.plans(), 1) << "in step until change " << changes;
    EXPECT_TRUE(scene.bound.Succeeded(scene.sim, 1)) << scene.bound.ExplainSuccess(scene.sim, 1);
  }
  const std::vector<PolicyAction>& whole = by_mode[0];
  ASSERT_GE(whole.size(), 4u);
  for (int changes : {1, 2}) {
    const std::vector<PolicyAction>& in_step = by_mode[changes];
    ASSERT_EQ(in_step.size(), whole.size()) << "in step until change " << changes;
    int seen = 0;
    bool open = true;
    for (size_t k = 0; k < whole.size(); ++k) {
      EXPECT_LT((in_step[k].tcp_pose.position - whole[k].tcp_pose.position).norm(), 1e-3) << k;
      EXPECT_EQ(in_step[k].gripper_open, whole[k].gripper_open) << k;
      if (in_step[k].gripper_open != open) ++seen;
      open = in_step[k].gripper_open;
      // No goal while the monitor cannot yet judge the skill; the skill's last pose after.
      EXPECT_EQ(in_step[k].goal_pose.has_value(), seen >= changes) << "keyframe " << k;
      if (in_step[k].goal_pose) {
        EXPECT_TRUE(in_step[k].goal_pose->position.isApprox(in_step.back().tcp_pose.position));
      }
    }
    EXPECT_EQ(seen, 2) << "put_in_opened_drawer is a full interaction";
  }
}

TEST(OraclePolicyTest, ErrorsNameTheReason) {
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  Scene scene(spec);
  scene.Start(0, 0);
  OraclePolicy oracle(Library(), Registry(), scene.sim);
  PolicyReply reply = oracle.Act(scene.source.Capture());
  EXPECT_EQ(reply.status, PolicyStatus::kError);
  EXPECT_NE(reply.detail.find("ResetSkill"), std::string::npos) << reply.detail;

  oracle.ResetSkill("dance a jig");
  reply = oracle.Act(scene.source.Capture());
  EXPECT_EQ(reply.status, PolicyStatus::kError);
  EXPECT_NE(reply.detail.find("dance a jig"), std::string::npos) << reply.detail;
  EXPECT_EQ(oracle.matched(), nullptr);

  // A library entry whose task the registry does not know.
  task::InstructionLibrary bogus;
  bogus.entries = {{"juggle", {}, "juggle three balls"}};
  OraclePolicy confused(bogus, Registry(), scene.sim);
  confused.ResetSkill("juggle three balls");
  reply = confused.Act(scene.source.Capture());
  EXPECT_EQ(reply.status, PolicyStatus::kError);
  EXPECT_NE(reply.detail.find("juggle"), std::string::npos) << reply.detail;
  EXPECT_EQ(std::string(PolicyStatusName(reply.status)), "error");
}

}  // namespace
}  // namespace decobench::policy

namespace decobench::policy {
namespace {

// The composition upper bound: every long-horizon task (variation 0, episode 0 of seed 0) run as
// its chain of atomic instructions through the oracle. Slow (about a minute); run with
// --gtest_also_run_disabled_tests.
TEST(OracleCompositionTest, DISABLED_EveryLongHorizonChainSucceeds) {
  for (const auto& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kLongHorizon) continue;
    Scene scene(spec);
    scene.Start(0, demo::PlanEpisode(spec, 0, 0).init_seed);
    OraclePolicy oracle(Library(), Registry(), scene.sim);
    for (const demo::DemoStep& step : demo::DemoSteps(Registry(), spec, 0)) {
      scene.RunSkill(oracle, step.instruction);
      // The scene-resolved object is the one the demonstration's chain names.
      auto object = step.fields.find("object");
      if (object != step.fields.end()) {
        EXPECT_EQ(oracle.resolved_fields().at("object"), object->second)
            << spec.id << ": " << step.instruction;
      }
    }
    EXPECT_TRUE(scene.bound.Succeeded(scene.sim, 0))
        << spec.id << ": " << scene.bound.ExplainSuccess(scene.sim, 0);
    std::printf("%-28s oracle Act %.2f s, real execution %.2f s, simulated %.1f s\n",
                spec.id.c_str(), scene.act_seconds, scene.execute_seconds, scene.sim.time());
  }
}

}  // namespace
}  // namespace decobench::policy

namespace decobench::policy {
namespace {

// Without DeCo: the long-horizon instruction given directly, 25 actions at most (GemBench's
// budget). Diagnostic (prints what happens); run with --gtest_also_run_disabled_tests.
TEST(OracleCompositionTest, DISABLED_LongHorizonInstructionDirectly) {
  int successes = 0, tasks = 0;
  for (const auto& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kLongHorizon) continue;
    Scene scene(spec);
    scene.Start(0, demo::PlanEpisode(spec, 0, 0).init_seed);
    OraclePolicy oracle(Library(), Registry(), scene.sim);
    const std::string instruction = spec.Instructions(0).at(0);
    oracle.ResetSkill(instruction);
    int actions = 0, errors = 0;
    for (; actions < 25; ++actions) {
      const PolicyReply reply = oracle.Act(scene.source.Capture());
      if (!reply.ok()) {
        ++errors;
        break;
      }
      scene.executor.Execute(ToKeyframeAction(reply.action));
      if (oracle.Exhausted()) {
        ++actions;
        break;
      }
    }
    scene.executor.Idle(100);
    const bool success = scene.bound.Succeeded(scene.sim, 0);
    successes += success;
    ++tasks;
    std::printf("%-28s -> %-26s plans %d actions %d errors %d success %d\n", spec.id.c_str(),
                oracle.matched() ? oracle.matched()->task.c_str() : "-", oracle.plans(), actions,
                errors, success);
  }
  std::printf("%d of %d long-horizon tasks succeed without DeCo\n", successes, tasks);
}

}  // namespace
}  // namespace decobench::policy
