// The analysis beside the success tables on hand-built records: failure breakdown, partial
// progress, intervals and the paired comparison, in Markdown, CSV and LaTeX, and written by
// WriteEvalTables next to the unchanged success tables.
#include <decobench/eval/analysis.h>
#include <decobench/eval/evaluator.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "../support/shipped.h"

namespace decobench::eval {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

SkillOutcome Skill(const std::string& status) {
  SkillOutcome s;
  s.status = status;
  return s;
}

// One episode of the oracle; with DeCo a 3-step plan of which `completed` skills completed.
EpisodeRecord Episode(const std::string& task, bool deco, int episode, bool success,
                      const std::string& reason, int completed = 0, bool planned = true) {
  EpisodeRecord r;
  r.task = task;
  r.kind = "long_horizon";
  r.variation = episode % 2;
  r.eval_seed = 1;
  r.episode = episode;
  r.init_seed = 100 + episode;
  r.policy = "oracle";
  r.deco = deco;
  r.facts = deco ? "perceived" : "";
  r.success = success;
  r.status = success ? kStatusSuccess : kStatusFailure;
  r.failure_reason = reason;
  if (deco && planned) {
    r.plan = {"a", "b", "c"};
    for (int i = 0; i < completed; ++i) r.skills.push_back(Skill("completed"));
    if (completed < 3) r.skills.push_back(Skill("budget_exhausted"));
  } else if (!deco) {
    r.skills = {Skill("ended")};
  }
  return r;
}

const char* kGoal =
    "skill 1 (b): budget_exhausted: 20 keyframes; TCP 9.0 cm / 0 deg from the goal pose";

std::vector<EpisodeRecord> Records() {
  const std::string a = "put_in_and_close", b = "take_out_and_close";
  EpisodeRecord infrastructure = Episode(b, false, 1, false, "policy_error: timeout: no answer");
  infrastructure.status = kStatusInfrastructure;
  return {
      Episode(a, false, 0, true, ""),
      Episode(a, false, 1, false, "predicate_false: block_a on the table"),
      Episode(a, false, 2, false, "execution_failed: collision: every IK solution collides"),
      Episode(a, false, 3, true, ""),
      Episode(a, true, 0, true, "", 3),
      Episode(a, true, 1, true, "", 3),
      Episode(a, true, 2, false, kGoal, 1),
      Episode(a, true, 3, false, "plan_failed: no_plan: nothing reaches it", 0, false),
      Episode(b, false, 0, true, ""),
      infrastructure,
      Episode(b, true, 0, false, "worker_crashed: signal 9", 2),
      Episode(b, true, 1, true, "", 3),
  };
}

TableOptions Options() {
  TableOptions o;
  o.title = "Table II";
  o.created_by = "analysis_test";
  o.tasks = {"put_in_and_close", "take_out_and_close"};
  return o;
}

TEST(AnalysisTest, EveryEpisodeIsASuccessOrInExactlyOneCategory) {
  const Analysis a = Analyse(Records());
  ASSERT_EQ(a.configs.size(), 2u);
  for (const ConfigAnalysis& c : a.configs) {
    for (const auto& [task, t] : c.tasks) {
      SCOPED_TRACE(c.summary.Label() + " " + task);
      int failed = 0;
      for (const auto& [category, n] : t.failures) failed += n;
      EXPECT_EQ(t.successes + failed, t.episodes);
      EXPECT_EQ(static_cast<int>(t.outcomes.size()), t.episodes);
    }
  }
  const TaskAnalysis& alone_b = a.configs[0].tasks.at("take_out_and_close");
  EXPECT_EQ(alone_b.episodes, 1);
  EXPECT_EQ(alone_b.infrastructure, 1);
  const TaskAnalysis& deco_a = a.configs[1].tasks.at("put_in_and_close");
  EXPECT_EQ(deco_a.failures.at(FailureCategory::kGoalPoseNotReached), 1);
  EXPECT_EQ(deco_a.failures.at(FailureCategory::kPlanFailed), 1);
  // Plans of 3, 3, 3 and none (the plan failed); 3, 3, 1 and 0 skills completed.
  EXPECT_EQ(deco_a.plan_steps, 9);
  EXPECT_EQ(deco_a.completed, 7);
  EXPECT_EQ(deco_a.at_least, (std::vector<int>{3, 2, 2}));
}

TEST(AnalysisTest, PairsEpisodesOfTheSameInitialState) {
  const Analysis a = Analyse(Records());
  ASSERT_EQ(a.paired.size(), 1u);
  const PairedComparison& pc = a.paired[0];
  EXPECT_FALSE(a.configs[pc.alone].summary.deco);
  EXPECT_TRUE(a.configs[pc.deco].summary.deco);
  const PairCounts& p = pc.tasks.at("put_in_and_close");
  EXPECT_EQ(p.pairs, 4);
  EXPECT_EQ(p.both, 1);         // episode 0
  EXPECT_EQ(p.only_second, 1);  // episode 1: only with DeCo
  EXPECT_EQ(p.neither, 1);      // episode 2
  EXPECT_EQ(p.only_first, 1);   // episode 3: only alone
  // take_out_and_close episode 1 alone has no result: its DeCo episode has no counterpart.
  EXPECT_EQ(pc.tasks.at("take_out_and_close").pairs, 1);
  EXPECT_EQ(pc.unpaired_deco, 1);
  EXPECT_EQ(pc.unpaired_alone, 0);
  // Another initial state is not a pair.
  std::vector<EpisodeRecord> moved = Records();
  moved[4].init_seed = 999;
  EXPECT_EQ(Analyse(moved).paired[0].tasks.at("put_in_and_close").pairs, 3);
}

TEST(AnalysisTest, MarkdownHasTheFourSections) {
  const std::string md = AnalysisMarkdown(Analyse(Records()), Options());
  SCOPED_TRACE(md);
  EXPECT_NE(md.find("Produced by `analysis_test`"), std::string::npos);
  // Failure breakdown: only the categories that occur, named.
  EXPECT_NE(md.find("| task | episodes | success | plan failed | execution | goal pose not "
                    "reached | success predicate false | other |"),
            std::string::npos);
  EXPECT_NE(md.find("| put_in_and_close | 4 | 2 (50.00 %) | 1 (25.00 %) | 0 | 1 (25.00 %) | 0 "
                    "| 0 |"),
            std::string::npos);
  EXPECT_NE(md.find("| **All tasks** | 6 | 3 (50.00 %) | 1 (16.67 %) | 0 | 1 (16.67 %) | 0 | 1 "
                    "(16.67 %) |"),
            std::string::npos);
  EXPECT_NE(md.find("other: worker_crashed 1"), std::string::npos);
  EXPECT_NE(md.find("No episode failed as: perception, policy error, skill budget exhausted, "
                    "closed loop out of re-plans."),
            std::string::npos);
  // Progress: (3 + 3 + 3 + 0) / 4 plan steps, (3 + 3 + 1 + 0) / 4 completed.
  EXPECT_NE(md.find("| put_in_and_close | 4 | 2.25 | 1.75 | 75.00 | 50.00 | 50.00 | 50.00 |"),
            std::string::npos);
  EXPECT_NE(md.find("oracle: no plan (DeCo off)"), std::string::npos);
  // Intervals: Wilson 2 of 4 is [15.00, 85.00] %.
  EXPECT_NE(md.find("| put_in_and_close | 4 | 2 | 50.00 ± 0.00 | 50.00 | [15.00, 85.00] Wilson |"),
            std::string::npos);
  EXPECT_NE(md.find("10000 resamples"), std::string::npos);
  EXPECT_NE(md.find("] bootstrap |"), std::string::npos);
  // Paired: 5 pairs, 2 only alone, 1 only DeCo: p = 2 * (1 + 3) / 8, capped at 1.
  EXPECT_NE(md.find("### oracle vs oracle + DeCo"), std::string::npos);
  EXPECT_NE(md.find("| **All tasks** | 5 | 1 | 2 | 1 | 1 | 1 |"), std::string::npos);
  EXPECT_NE(md.find("Without a counterpart: 0 episodes alone, 1 with DeCo."), std::string::npos);
}

TEST(AnalysisTest, CsvFilesHaveOneRowPerTaskAndConfiguration) {
  const Analysis a = Analyse(Records());
  const std::string failures = FailuresCsv(a, Options());
  EXPECT_NE(failures.find("task,configuration,episodes,successes,plan_failed,perception,"
                          "policy_error,execution,skill_budget_exhausted,goal_pose_not_reached,"
                          "closed_loop_out_of_replans,predicate_false,other,other_reasons\n"),
            std::string::npos)
      << failures;
  EXPECT_NE(failures.find("\ntake_out_and_close,oracle + DeCo,2,1,0,0,0,0,0,0,0,0,1,"
                          "worker_crashed 1\n"),
            std::string::npos)
      << failures;
  const std::string progress = ProgressCsv(a, Options());
  EXPECT_NE(progress.find("\nput_in_and_close,oracle + DeCo,4,2.25,1.75,75.00,50.00,50.00,50.00\n"),
            std::string::npos)
      << progress;
  EXPECT_EQ(progress.find(",oracle,"), std::string::npos) << "no progress without a plan";
  const std::string intervals = IntervalsCsv(a, Options());
  EXPECT_NE(intervals.find("\nput_in_and_close,oracle,4,2,50.00,0.00,50.00,15.00,85.00,wilson\n"),
            std::string::npos)
      << intervals;
  const std::string paired = PairedCsv(a, Options());
  EXPECT_NE(paired.find("\nAll tasks,oracle,oracle + DeCo,5,1,2,1,1,1\n"), std::string::npos)
      << paired;
  const std::string tex = AnalysisLatex(a, Options());
  EXPECT_NE(tex.find("\\begin{tabular}"), std::string::npos);
  EXPECT_NE(tex.find("put\\_in\\_and\\_close & 4 & 2 & 1 & 0 & 1 & 0 & 0 \\\\"), std::string::npos)
      << tex;
}

TEST(AnalysisTest, WriteEvalTablesAddsTheAnalysisAndKeepsTheSuccessTable) {
  const fs::path dir = fs::path(testing::TempDir()) / "decobench_analysis_tables";
  fs::remove_all(dir);
  const std::vector<EpisodeRecord> records = Records();
  const auto written = WriteEvalTables(test::ShippedRegistry(), records, dir / "t", "fallback");
  for (const char* suffix : {".md", ".csv", ".tex", ".svg", "_analysis.md", "_analysis.tex",
                             "_failures.csv", "_progress.csv", "_intervals.csv", "_paired.csv"}) {
    const fs::path file = dir / (std::string("t_long_horizon") + suffix);
    EXPECT_TRUE(fs::exists(file)) << file;
    EXPECT_NE(std::find(written.begin(), written.end(), file), written.end()) << file;
  }
  // The success table is what it was without the analysis.
  TableOptions o;
  o.title = "Table II: long-horizon tasks (success %, mean ± std over seeds)";
  o.tasks = {"put_in_and_close", "take_out_and_close"};
  o.created_by = "fallback";
  const std::string table = Slurp(dir / "t_long_horizon.md");
  EXPECT_EQ(table, MarkdownTable(Aggregate(records), o));
  EXPECT_EQ(Slurp(dir / "t_long_horizon_failures.csv"), FailuresCsv(Analyse(records), o));
}

}  // namespace
}  // namespace decobench::eval
