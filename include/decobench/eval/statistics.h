// Statistics of success rates beyond mean ± std over seeds: Wilson score intervals, a
// percentile bootstrap of the average over tasks, the exact McNemar test of paired outcomes,
// and partial progress along a DeCo plan (docs/evaluation.md, "Intervals and paired comparison").
#pragma once

#include <decobench/eval/results.h>

#include <cstdint>
#include <random>
#include <vector>

namespace decobench::eval {

// z of a two-sided 95 % normal interval (the 0.975 quantile of the standard normal).
inline constexpr double kZ95 = 1.959963984540054;

// A closed interval of proportions in [0, 1].
struct Interval {
  double low = 0.0;
  double high = 1.0;
};

// The Wilson score interval of `successes` in `trials` at normal quantile `z` (95 % by
// default); [0, 1] when trials is 0. Throws std::invalid_argument for counts out of range.
Interval WilsonInterval(int successes, int trials, double z = kZ95);

// A uniform integer in [0, n) from `rng` by rejection (the same draws on every standard library,
// unlike std::uniform_int_distribution); n must be positive.
std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t n);

struct BootstrapOptions {
  int resamples = 10000;          // number of bootstrap resamples
  std::uint64_t seed = 20240101;  // seed of the std::mt19937_64 that draws them
  double level = 0.95;            // coverage of the percentile interval
};

// Percentile bootstrap interval of the mean over groups (tasks) of each group's success rate:
// each resample draws every group's outcomes with replacement from that group alone (as many
// as it has) and averages the groups' rates; the interval is the (1 ± level) / 2 quantiles of
// the resampled averages (linear interpolation between order statistics). Groups without
// outcomes are left out; no group at all gives [0, 1]. Deterministic for a given seed.
Interval BootstrapMeanOfRates(const std::vector<std::vector<bool>>& groups,
                              const BootstrapOptions& options = {});

// Two-sided exact McNemar test: with `only_first` and `only_second` discordant pairs, the
// probability under p = 1/2 of a split at least as uneven, 2 · P(X <= min) for
// X ~ Binomial(only_first + only_second, 1/2), capped at 1 (1 when there is no discordant pair).
double McNemarExactP(int only_first, int only_second);

// Partial progress of one DeCo episode along its plan.
struct PlanProgress {
  int plan_length = 0;  // atomic skills of the episode's first plan (EpisodeRecord::plan)
  // Skills that ended "completed" (the skill monitor saw the gripper interaction finish and the
  // goal pose reached), over every plan of the episode including re-plans, capped at
  // plan_length.
  int completed = 0;
};

// The progress of `record`; only meaningful with DeCo (without a plan both counts are 0).
PlanProgress Progress(const EpisodeRecord& record);

}  // namespace decobench::eval
