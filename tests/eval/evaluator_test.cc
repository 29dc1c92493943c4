// The composition evaluator end to end on one long-horizon task: the oracle alone fails (it only
// knows atomic instructions), with DeCo it succeeds; the log resumes and the tables rebuild.
#include <decobench/config.h>
#include <decobench/eval/evaluator.h>
#include <gtest/gtest.h>

#include "../support/shipped.h"

#include <fstream>
#include <map>
#include <iterator>

namespace decobench::eval {
namespace {

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

std::string Slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(EvaluatorTest, PolicyAloneFailsDecoSucceedsAndTheLogResumes) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "eval_put_in_without_close";
  std::filesystem::remove_all(dir);
  EvalOptions options;
  options.tasks = {"put_in_without_close"};
  options.episodes = 1;
  options.seeds = 1;
  options.log = dir / "episodes.jsonl";
  options.tables_stem = dir / "table";
  options.created_by = "evaluator_test";
  int progress_calls = 0;
  EvalSummary first = RunEvaluation(Registry(), options,
                                    [&](int, int, const EpisodeRecord&) { ++progress_calls; });
  EXPECT_EQ(first.ran, 2);
  EXPECT_EQ(progress_calls, 2);
  const LoadedLog log = LoadJsonl(options.log);
  ASSERT_EQ(log.records.size(), 2u);
  for (const EpisodeRecord& r : log.records) {
    SCOPED_TRACE(r.deco ? "deco" : "alone");
    EXPECT_EQ(r.task, "put_in_without_close");
    EXPECT_EQ(r.eval_seed, 1u);
    if (r.deco) {
      EXPECT_TRUE(r.success) << r.failure_reason;
      ASSERT_EQ(r.plan.size(), 2u) << "open, then put";
      EXPECT_EQ(r.skills.size(), 2u);
      for (const SkillOutcome& s : r.skills) EXPECT_EQ(s.status, "completed") << s.reason;
    } else {
      EXPECT_FALSE(r.success) << "the oracle alone knows no long-horizon instruction";
      EXPECT_FALSE(r.failure_reason.empty());
      EXPECT_TRUE(r.plan.empty());
    }
  }
  const std::string table = Slurp(dir / "table_long_horizon.md");
  EXPECT_NE(table.find("| put_in_without_close | 0.00 ± 0.00 | 100.00 ± 0.00 |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("evaluator_test"), std::string::npos) << "tables say what produced them";

  // Re-running finds every episode in the log and runs nothing.
  EvalSummary again = RunEvaluation(Registry(), options);
  EXPECT_EQ(again.ran, 0);
  EXPECT_EQ(again.skipped, 2);
  EXPECT_EQ(LoadJsonl(options.log).records.size(), 2u);
}

// The cross-domain tasks: the planner must see the broom in the cupboard after the scene settled
// (its origin rests on the shelf), and the oracle must map the drawer domain's `jello` param to
// the cross-domain scene's strawberry_jello.
TEST(EvaluatorTest, CrossDomainTasksComposeWithDeco) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "eval_cross_domain";
  std::filesystem::remove_all(dir);
  EvalOptions options;
  options.tasks = {"transfer_box", "retrieve_and_sweep"};
  options.deco = {true};
  options.episodes = 1;
  options.seeds = 1;
  options.log = dir / "episodes.jsonl";
  const EvalSummary summary = RunEvaluation(Registry(), options);
  EXPECT_EQ(summary.ran, 2);
  for (const EpisodeRecord& r : LoadJsonl(options.log).records) {
    EXPECT_TRUE(r.success) << r.task << ": " << r.failure_reason;
  }
}

// The records of a log by episode key, without the wall-clock times (the only thing that may
// differ between runs).
std::map<std::string, EpisodeRecord> ByKey(const std::filesystem::path& log) {
  std::map<std::string, EpisodeRecord> out;
  for (EpisodeRecord r : LoadJsonl(log).records) {
    r.wall_seconds = 0;
    for (SkillOutcome& s : r.skills) s.wall_seconds = 0;
    out.emplace(EpisodeKey(r), r);
  }
  return out;
}

EvalOptions TwoTasksTwoEpisodes(const std::filesystem::path& dir, int workers) {
  EvalOptions options;
  options.tasks = {"put_in_without_close", "take_out_without_close"};
  options.deco = {true};
  options.episodes = 2;
  options.seeds = 1;
  options.workers = workers;
  options.log = dir / "episodes.jsonl";
  return options;
}

// Two tasks x two episodes with DeCo: the same records with one worker and with two, and an
// evaluation interrupted mid-line resumes to exactly the uninterrupted result.
TEST(EvaluatorTest, WorkersAndResumeGiveTheSameRecords) {
  const auto root = std::filesystem::path(testing::TempDir()) / "eval_workers";
  std::filesystem::remove_all(root);
  const EvalOptions one = TwoTasksTwoEpisodes(root / "one", 1);
  const EvalOptions two = TwoTasksTwoEpisodes(root / "two", 2);
  EXPECT_EQ(RunEvaluation(Registry(), one).ran, 4);
  const EvalSummary parallel = RunEvaluation(Registry(), two);
  EXPECT_EQ(parallel.ran, 4);
  EXPECT_TRUE(parallel.worker_failures.empty());
  const auto expected = ByKey(one.log);
  ASSERT_EQ(expected.size(), 4u);
  for (const auto& [key, r] : expected) EXPECT_TRUE(r.success) << key << ": " << r.failure_reason;
  EXPECT_EQ(ByKey(two.log), expected);

  // Interrupt: keep the first record and half of the second line, as a killed writer leaves it.
  const EvalOptions resumed = TwoTasksTwoEpisodes(root / "resumed", 2);
  std::filesystem::create_directories(root / "resumed");
  {
    std::ifstream in(one.log);
    std::string first, second;
    std::getline(in, first);
    std::getline(in, second);
    std::ofstream(resumed.log) << first << "\n" << second.substr(0, second.size() / 2);
  }
  const EvalSummary rest = RunEvaluation(Registry(), resumed);
  EXPECT_EQ(rest.skipped, 1);
  EXPECT_EQ(rest.ran, 3);
  EXPECT_EQ(ByKey(resumed.log), expected);
}

TEST(EvaluatorTest, UnknownTaskPolicyAndPlannerAreClearErrors) {
  EXPECT_THROW(Registry().Select({"no_such_task"}), std::invalid_argument);
  EXPECT_EQ(Registry().Select({"atomic"}).size(), 10u);
  const deco::InstructionLibrary library = deco::LibraryFromRegistry(Registry());
  EXPECT_THROW(MakePolicyFactory("nope", Registry(), library), std::invalid_argument);
  EXPECT_THROW(MakePlanner("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace decobench::eval
