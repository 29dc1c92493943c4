// The analysis next to each success table: where the failures went (failure taxonomy), how far
// DeCo's plans got (partial progress), Wilson and bootstrap intervals with the number of
// episodes, and the paired comparison of the policy alone and with DeCo on the same initial
// states. Written as <stem>_analysis.{md,tex} and <stem>_{failures,progress,intervals,paired}.csv
// (docs/evaluation.md, "Failures, progress and intervals"). The success tables are unchanged.
#pragma once

#include <decobench/eval/failure_taxonomy.h>
#include <decobench/eval/results.h>
#include <decobench/eval/statistics.h>

#include <filesystem>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace decobench::eval {

// One task of one configuration, over the last result of each of its episodes.
struct TaskAnalysis {
  int episodes = 0;  // episodes with a result
  int successes = 0;
  int infrastructure = 0;                   // episodes without a result (not in any count above)
  std::vector<bool> outcomes;               // success of each episode, by seed then episode
  std::map<FailureCategory, int> failures;  // failed episodes per category
  std::map<FailureCategory, std::map<std::string, int>> kinds;  // ... per FailureClass::detail
  int plan_steps = 0;  // sum over episodes of their plan's length (DeCo)
  int completed = 0;   // sum over episodes of their completed skills (Progress)
  // at_least[k] = episodes that completed at least k + 1 skills of their plan.
  std::vector<int> at_least;
  int longest_plan = 0;
};

// A configuration (as Aggregate groups them) and its tasks.
struct ConfigAnalysis {
  ConfigSummary summary;  // Aggregate's: label, mean ± std per task and seeds
  std::map<std::string, TaskAnalysis> tasks;
  // Bootstrap intervals of averages already computed, by (tasks averaged, resamples, seed, level):
  // the Markdown, LaTeX and CSV writers state the same intervals and draw them once.
  mutable std::map<std::tuple<std::vector<std::string>, int, std::uint64_t, double>, Interval>
      bootstrap_cache;
};

// Outcomes of matched episode pairs (first = the policy alone, second = with DeCo).
struct PairCounts {
  int pairs = 0;
  int both = 0;         // both succeeded
  int only_first = 0;   // only the policy alone succeeded
  int only_second = 0;  // only the policy with DeCo succeeded
  int neither = 0;      // both failed
  // Counts one pair: whether the first and the second episode succeeded.
  void Add(bool first, bool second);
  // Adds another set of counts (a task's to the total).
  void Add(const PairCounts& other);
};

// The policy alone against one of its DeCo configurations (same policy and variant), episodes
// matched by task, variation, eval seed, episode index and initial-state seed.
struct PairedComparison {
  size_t alone = 0;  // index into Analysis::configs
  size_t deco = 0;
  std::map<std::string, PairCounts> tasks;
  int unpaired_alone = 0;  // episodes with a result and no counterpart
  int unpaired_deco = 0;
};

struct Analysis {
  std::vector<ConfigAnalysis> configs;  // in Aggregate's order
  std::vector<PairedComparison> paired;
};

// Analyses `records` (a duplicate episode counts once, its last result winning, as in Aggregate).
Analysis Analyse(const std::vector<EpisodeRecord>& records);

// The Markdown page: failure breakdown, partial progress, intervals, paired comparison, over the
// rows of `options` (as the success table shows them).
std::string AnalysisMarkdown(const Analysis& analysis, const TableOptions& options,
                             const BootstrapOptions& bootstrap = {});
// The same four sections as LaTeX tabulars (booktabs).
std::string AnalysisLatex(const Analysis& analysis, const TableOptions& options,
                          const BootstrapOptions& bootstrap = {});
// CSV: one row per task and configuration, then "All tasks"; counts per failure category.
std::string FailuresCsv(const Analysis& analysis, const TableOptions& options);
// CSV: mean plan length, mean completed skills and % completing at least 1, 2, ... skills.
std::string ProgressCsv(const Analysis& analysis, const TableOptions& options);
// CSV: episodes, successes, mean and std over seeds, pooled %, Wilson / bootstrap bounds.
std::string IntervalsCsv(const Analysis& analysis, const TableOptions& options,
                         const BootstrapOptions& bootstrap = {});
// CSV: pair counts and the exact McNemar p per task and over all tasks.
std::string PairedCsv(const Analysis& analysis, const TableOptions& options);

// Writes <stem>_analysis.md, <stem>_analysis.tex, <stem>_failures.csv, <stem>_progress.csv,
// <stem>_intervals.csv and <stem>_paired.csv (each whole or not at all); returns their paths.
std::vector<std::filesystem::path> WriteAnalysis(const Analysis& analysis,
                                                 const TableOptions& options,
                                                 const std::filesystem::path& stem,
                                                 const BootstrapOptions& bootstrap = {});

}  // namespace decobench::eval
