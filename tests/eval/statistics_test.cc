// Wilson intervals against published values, the bootstrap's determinism, the exact McNemar
// test on cases computed by hand, and partial progress of hand-built records.
#include <decobench/eval/statistics.h>
#include <gtest/gtest.h>

#include <cmath>

namespace decobench::eval {
namespace {

// Newcombe (1998), "Two-sided confidence intervals for the single proportion", Table I, method
// 3 (Wilson score interval without continuity correction), to the four decimals printed there.
TEST(WilsonIntervalTest, MatchesPublishedValues) {
  struct Known {
    int successes, trials;
    double low, high;
  };
  for (const Known& k : {Known{81, 263, 0.2553, 0.3662}, Known{15, 148, 0.0624, 0.1605},
                         Known{0, 20, 0.0, 0.1611}, Known{1, 29, 0.0061, 0.1718}}) {
    SCOPED_TRACE(std::to_string(k.successes) + "/" + std::to_string(k.trials));
    const Interval w = WilsonInterval(k.successes, k.trials);
    EXPECT_NEAR(w.low, k.low, 5e-5);
    EXPECT_NEAR(w.high, k.high, 5e-5);
  }
}

TEST(WilsonIntervalTest, EdgesAndBadCounts) {
  const Interval all = WilsonInterval(29, 29);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 0.8830, 5e-5);
  EXPECT_EQ(WilsonInterval(0, 20).low, 0.0);
  const Interval none = WilsonInterval(0, 0);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_EQ(none.high, 1.0);
  EXPECT_THROW(WilsonInterval(3, 2), std::invalid_argument);
  EXPECT_THROW(WilsonInterval(-1, 2), std::invalid_argument);
}

TEST(McNemarExactTest, MatchesHandComputedBinomialTails) {
  // 2 * (C(12,0) + C(12,1) + C(12,2)) / 2^12 = 158 / 4096 (to rounding of the log-space sum).
  EXPECT_NEAR(McNemarExactP(2, 10), 158.0 / 4096.0, 1e-12);
  EXPECT_NEAR(McNemarExactP(10, 2), 158.0 / 4096.0, 1e-12);
  // 2 * (1 + 7) / 128.
  EXPECT_NEAR(McNemarExactP(1, 6), 0.125, 1e-12);
  EXPECT_NEAR(McNemarExactP(0, 5), 2.0 / 32.0, 1e-12);
  EXPECT_EQ(McNemarExactP(0, 0), 1.0);
  EXPECT_EQ(McNemarExactP(5, 5), 1.0);
  // Beyond 1074 discordant pairs 2^-n underflows; the log-space sum does not.
  const double p = McNemarExactP(600, 700);
  EXPECT_GT(p, 0.0);
  EXPECT_LT(p, 0.01);
  EXPECT_DOUBLE_EQ(p, McNemarExactP(700, 600));
  EXPECT_THROW(McNemarExactP(-1, 3), std::invalid_argument);
}

TEST(UniformIndexTest, StaysInRangeAndIsEven) {
  std::mt19937_64 rng(7);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 6000; ++i) ++counts[UniformIndex(rng, 3)];
  for (int c : counts) EXPECT_NEAR(c, 2000, 150);
  EXPECT_EQ(UniformIndex(rng, 1), 0u);
  EXPECT_THROW(UniformIndex(rng, 0), std::invalid_argument);
}

std::vector<bool> Outcomes(int successes, int episodes) {
  std::vector<bool> v(episodes, false);
  for (int i = 0; i < successes; ++i) v[i * episodes / successes] = true;
  return v;
}

TEST(BootstrapTest, IsDeterministicForItsSeedAndCoversTheEstimate) {
  const std::vector<std::vector<bool>> tasks = {Outcomes(14, 20), Outcomes(5, 20),
                                                Outcomes(19, 20)};
  const Interval a = BootstrapMeanOfRates(tasks);
  const Interval b = BootstrapMeanOfRates(tasks);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const double mean = (14 + 5 + 19) / 60.0;
  EXPECT_LT(a.low, mean);
  EXPECT_GT(a.high, mean);
  // The std of the mean of the three rates (0.7, 0.25, 0.95 of 20 each) is
  // sqrt(0.0105 + 0.0094 + 0.0024) / 3 = 0.050: the 95 % interval is about 2 * 1.96 * 0.050 wide.
  EXPECT_NEAR(a.high - a.low, 2 * 1.96 * 0.050, 0.02);
  // The averages lie on a grid of 1/60, so 10000 resamples land the quantiles on the same grid
  // points whatever the seed; with few resamples the seed shows.
  BootstrapOptions few;
  few.resamples = 20;
  const Interval c = BootstrapMeanOfRates(tasks, few);
  few.seed = 7;
  const Interval d = BootstrapMeanOfRates(tasks, few);
  EXPECT_TRUE(c.low != d.low || c.high != d.high);
  EXPECT_EQ(BootstrapMeanOfRates(tasks, few).low, d.low);
}

TEST(BootstrapTest, ResamplesWithinEachTask) {
  // A task that always succeeds and one that never does: every resample averages to 1/2.
  const Interval i =
      BootstrapMeanOfRates({std::vector<bool>(10, true), std::vector<bool>(7, false)});
  EXPECT_DOUBLE_EQ(i.low, 0.5);
  EXPECT_DOUBLE_EQ(i.high, 0.5);
  const Interval empty = BootstrapMeanOfRates({{}, {}});
  EXPECT_EQ(empty.low, 0.0);
  EXPECT_EQ(empty.high, 1.0);
  BootstrapOptions bad;
  bad.resamples = 0;
  EXPECT_THROW(BootstrapMeanOfRates({{true}}, bad), std::invalid_argument);
}

SkillOutcome Skill(const std::string& status) {
  SkillOutcome s;
  s.status = status;
  return s;
}

TEST(ProgressTest, CountsCompletedSkillsUpToThePlansLength) {
  EpisodeRecord r;
  r.deco = true;
  r.plan = {"open", "put", "close"};
  r.skills = {Skill("completed"), Skill("completed"), Skill("budget_exhausted")};
  EXPECT_EQ(Progress(r).plan_length, 3);
  EXPECT_EQ(Progress(r).completed, 2);
  // A re-plan after a failure: its completed skills count too, at most the plan's length.
  r.skills = {Skill("completed"), Skill("execution_failed"), Skill("completed"), Skill("completed"),
              Skill("completed")};
  EXPECT_EQ(Progress(r).completed, 3);
  r.skills = {Skill("policy_error")};
  EXPECT_EQ(Progress(r).completed, 0);
  EpisodeRecord alone;
  alone.skills = {Skill("ended")};
  EXPECT_EQ(Progress(alone).plan_length, 0);
  EXPECT_EQ(Progress(alone).completed, 0);
}

}  // namespace
}  // namespace decobench::eval
