#include <decobench/eval/statistics.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace decobench::eval {
namespace {

// Quantile q of sorted values, interpolating linearly between order statistics (numpy's default).
double Quantile(const std::vector<double>& sorted, double q) {
  const double h = q * (sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(h));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (h - below) * (sorted[above] - sorted[below]);
}

}  // namespace

Interval WilsonInterval(int successes, int trials, double z) {
  if (trials < 0 || successes < 0 || successes > trials) {
    throw std::invalid_argument(fmt::format(
        "WilsonInterval: {} successes in {} trials is not a count of outcomes", successes, trials));
  }
  if (trials == 0) return {0.0, 1.0};
  const double n = trials;
  const double p = successes / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  // At p = 0 or 1 the bound is exactly 0 or 1; rounding must not put it outside.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t n) {
  if (n == 0) throw std::invalid_argument("UniformIndex: n must be positive");
  // 2^64 mod n draws at the top are rejected so that the rest map evenly onto [0, n).
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t excess = (max % n + 1) % n;
  for (;;) {
    const std::uint64_t x = rng();
    if (excess == 0 || x <= max - excess) return x % n;
  }
}

Interval BootstrapMeanOfRates(const std::vector<std::vector<bool>>& groups,
                              const BootstrapOptions& options) {
  if (options.resamples < 1) {
    throw std::invalid_argument(fmt::format(
        "BootstrapMeanOfRates: resamples must be at least 1 (got {})", options.resamples));
  }
  if (!(options.level > 0.0 && options.level < 1.0)) {
    throw std::invalid_argument(
        fmt::format("BootstrapMeanOfRates: level must lie in (0, 1) (got {})", options.level));
  }
  std::vector<const std::vector<bool>*> used;
  for (const auto& g : groups) {
    if (!g.empty()) used.push_back(&g);
  }
  if (used.empty()) return {0.0, 1.0};
  std::mt19937_64 rng(options.seed);
  std::vector<double> averages(options.resamples);
  for (double& average : averages) {
    double sum = 0.0;
    for (const std::vector<bool>* g : used) {
      int successes = 0;
      for (size_t i = 0; i < g->size(); ++i) successes += (*g)[UniformIndex(rng, g->size())];
      sum += static_cast<double>(successes) / g->size();
    }
    average = sum / used.size();
  }
  std::sort(averages.begin(), averages.end());
  const double tail = (1.0 - options.level) / 2.0;
  return {Quantile(averages, tail), Quantile(averages, 1.0 - tail)};
}

double McNemarExactP(int only_first, int only_second) {
  if (only_first < 0 || only_second < 0) {
    throw std::invalid_argument(
        fmt::format("McNemarExactP: discordant counts must not be negative (got {} and {})",
                    only_first, only_second));
  }
  const int n = only_first + only_second;
  if (n == 0) return 1.0;
  const int k = std::min(only_first, only_second);
  // P(X <= k) summed in log space: 2^-n underflows a double beyond n = 1074.
  const double log_half_n = -n * std::log(2.0);
  double tail = 0.0;
  for (int i = 0; i <= k; ++i) {
    const double log_choose =
        std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0);
    tail += std::exp(log_choose + log_half_n);
  }
  return std::min(1.0, 2.0 * tail);
}

PlanProgress Progress(const EpisodeRecord& record) {
  PlanProgress p;
  p.plan_length = static_cast<int>(record.plan.size());
  for (const SkillOutcome& s : record.skills) p.completed += s.status == "completed" ? 1 : 0;
  p.completed = std::min(p.completed, p.plan_length);
  return p;
}

}  // namespace decobench::eval
