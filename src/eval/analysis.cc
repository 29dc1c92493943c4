#include <decobench/eval/analysis.h>
#include <decobench/eval/table_format.h>
#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <tuple>

namespace decobench::eval {
namespace {

using ConfigKey = std::tuple<std::string, std::string, bool, std::string, bool>;

ConfigKey KeyOf(const EpisodeRecord& r) {
  return {r.policy, r.variant, r.deco, r.deco ? r.facts : "", r.deco && r.closed_loop};
}

ConfigKey KeyOf(const ConfigSummary& c) {
  return {c.policy, c.variant, c.deco, c.facts, c.closed_loop};
}

// The initial state an episode started from: what pairs an episode alone with one with DeCo.
using PairKey = std::tuple<std::string, int, std::uint64_t, int, std::uint64_t>;

PairKey PairKeyOf(const EpisodeRecord& r) {
  return {r.task, r.variation, r.eval_seed, r.episode, r.init_seed};
}

std::string Number(double x) { return fmt::format("{:.2f}", x); }

std::string Percent(int part, int whole) { return whole == 0 ? "–" : Number(100.0 * part / whole); }

std::string PValue(double p) { return fmt::format("{:.4g}", p); }

std::vector<std::string> Rows(const Analysis& analysis, const TableOptions& options) {
  if (!options.tasks.empty()) return options.tasks;
  std::set<std::string> ids;
  for (const ConfigAnalysis& c : analysis.configs) {
    for (const auto& [id, t] : c.tasks) ids.insert(id);
  }
  return {ids.begin(), ids.end()};
}

std::string RowLabel(const TableOptions& options, const std::string& task) {
  auto it = options.task_labels.find(task);
  return it == options.task_labels.end() ? task : it->second;
}

// The task's analysis when it has results.
const TaskAnalysis* Find(const ConfigAnalysis& c, const std::string& task) {
  auto it = c.tasks.find(task);
  return it == c.tasks.end() || it->second.episodes == 0 ? nullptr : &it->second;
}

// Configurations with a result in one of `rows`.
std::vector<const ConfigAnalysis*> Shown(const Analysis& analysis,
                                         const std::vector<std::string>& rows) {
  std::vector<const ConfigAnalysis*> shown;
  for (const ConfigAnalysis& c : analysis.configs) {
    if (std::any_of(rows.begin(), rows.end(),
                    [&](const std::string& task) { return Find(c, task) != nullptr; })) {
      shown.push_back(&c);
    }
  }
  return shown;
}

// The sum of the tasks of `rows` (for the "All tasks" rows).
TaskAnalysis Total(const ConfigAnalysis& c, const std::vector<std::string>& rows) {
  TaskAnalysis total;
  for (const std::string& task : rows) {
    const TaskAnalysis* t = Find(c, task);
    if (t == nullptr) continue;
    total.episodes += t->episodes;
    total.successes += t->successes;
    total.infrastructure += t->infrastructure;
    for (const auto& [category, n] : t->failures) total.failures[category] += n;
    for (const auto& [category, kinds] : t->kinds) {
      for (const auto& [kind, n] : kinds) total.kinds[category][kind] += n;
    }
    total.plan_steps += t->plan_steps;
    total.completed += t->completed;
    total.longest_plan = std::max(total.longest_plan, t->longest_plan);
    if (total.at_least.size() < t->at_least.size()) total.at_least.resize(t->at_least.size());
    for (size_t k = 0; k < t->at_least.size(); ++k) total.at_least[k] += t->at_least[k];
  }
  return total;
}

// The categories some shown task has a failure of, in table order.
std::vector<FailureCategory> UsedCategories(const std::vector<const ConfigAnalysis*>& configs,
                                            const std::vector<std::string>& rows) {
  std::set<FailureCategory> used;
  for (const ConfigAnalysis* c : configs) {
    for (const auto& [category, n] : Total(*c, rows).failures) {
      if (n > 0) used.insert(category);
    }
  }
  std::vector<FailureCategory> out;
  for (FailureCategory category : kFailureCategories) {
    if (used.count(category)) out.push_back(category);
  }
  return out;
}

// "execution: did_not_settle 12, ik_failure 3; other: foo 1" (kinds most frequent first).
std::string KindsText(const TaskAnalysis& t) {
  std::string out;
  for (FailureCategory category : kFailureCategories) {
    auto it = t.kinds.find(category);
    if (it == t.kinds.end()) continue;
    std::vector<std::pair<std::string, int>> kinds(it->second.begin(), it->second.end());
    std::stable_sort(kinds.begin(), kinds.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    std::string list;
    for (const auto& [kind, n] : kinds) {
      list += fmt::format("{}{} {}", list.empty() ? "" : ", ", kind.empty() ? "-" : kind, n);
    }
    out += fmt::format("{}{}: {}", out.empty() ? "" : "; ", FailureCategoryLabel(category), list);
  }
  return out;
}

// "other" kinds of a task: "foo 2; bar 1" (named, never dropped).
std::string OtherText(const TaskAnalysis& t) {
  auto it = t.kinds.find(FailureCategory::kOther);
  if (it == t.kinds.end()) return "";
  std::string out;
  for (const auto& [kind, n] : it->second)
    out += fmt::format("{}{} {}", out.empty() ? "" : "; ", kind, n);
  return out;
}

double PooledRate(const TaskAnalysis& t) {
  return t.episodes == 0 ? 0.0 : static_cast<double>(t.successes) / t.episodes;
}

// The average row of the intervals: tasks with a result, their pooled mean and bootstrap.
struct PooledAverage {
  int tasks = 0, episodes = 0, successes = 0;
  double mean = 0.0;  // proportion
  Interval interval;
};

PooledAverage PooledOver(const ConfigAnalysis& c, const std::vector<std::string>& rows,
                         const BootstrapOptions& bootstrap) {
  PooledAverage a;
  std::vector<std::vector<bool>> groups;
  for (const std::string& task : rows) {
    const TaskAnalysis* t = Find(c, task);
    if (t == nullptr) continue;
    ++a.tasks;
    a.episodes += t->episodes;
    a.successes += t->successes;
    a.mean += PooledRate(*t);
    groups.push_back(t->outcomes);
  }
  if (a.tasks > 0) a.mean /= a.tasks;
  auto key = std::make_tuple(rows, bootstrap.resamples, bootstrap.seed, bootstrap.level);
  auto cached = c.bootstrap_cache.find(key);
  if (cached == c.bootstrap_cache.end()) {
    cached = c.bootstrap_cache.emplace(std::move(key), BootstrapMeanOfRates(groups, bootstrap)).first;
  }
  a.interval = cached->second;
  return a;
}

// The rows' averages of the intervals section: over every row, then over the paper's.
std::vector<std::pair<std::string, std::vector<std::string>>> AverageRows(
    const std::vector<std::string>& rows, const TableOptions& options) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out = {{"Average", rows}};
  const std::vector<std::string> paper = PaperRows(rows, options);
  if (!paper.empty()) out.push_back({PaperAverageLabel(paper), paper});
  return out;
}

std::string BootstrapText(const BootstrapOptions& b) {
  return fmt::format(
      "percentile bootstrap {:g} % interval ({} resamples, each drawing every task's episodes "
      "with replacement from that task alone; std::mt19937_64 seeded {})",
      100 * b.level, b.resamples, b.seed);
}

// Longest plan of the shown tasks of a DeCo configuration (the progress columns).
int LongestPlan(const ConfigAnalysis& c, const std::vector<std::string>& rows) {
  return Total(c, rows).longest_plan;
}

std::string AtLeastCell(const TaskAnalysis& t, int k) {
  if (k > t.longest_plan) return "–";
  const int n = k - 1 < static_cast<int>(t.at_least.size()) ? t.at_least[k - 1] : 0;
  return Percent(n, t.episodes);
}

}  // namespace

void PairCounts::Add(const PairCounts& other) {
  pairs += other.pairs;
  both += other.both;
  only_first += other.only_first;
  only_second += other.only_second;
  neither += other.neither;
}

void PairCounts::Add(bool first, bool second) {
  ++pairs;
  if (first && second) {
    ++both;
  } else if (first) {
    ++only_first;
  } else if (second) {
    ++only_second;
  } else {
    ++neither;
  }
}

Analysis Analyse(const std::vector<EpisodeRecord>& records) {
  Analysis analysis;
  std::map<ConfigKey, size_t> index;
  for (ConfigSummary& c : Aggregate(records).configs) {
    index[KeyOf(c)] = analysis.configs.size();
    analysis.configs.push_back({std::move(c), {}});
  }
  // The last result of every episode, else its last record (as Aggregate counts them).
  std::map<std::string, size_t> last;
  for (size_t i = 0; i < records.size(); ++i) {
    auto [it, added] = last.emplace(EpisodeKey(records[i]), i);
    if (!added && (!records[i].infrastructure() || records[it->second].infrastructure())) {
      it->second = i;
    }
  }
  std::vector<size_t> chosen;
  for (const auto& [key, i] : last) chosen.push_back(i);
  // Seed and episode order, not log order: the bootstrap then draws the same outcomes whatever
  // order workers or merged shards wrote the records in.
  std::sort(chosen.begin(), chosen.end(), [&](size_t a, size_t b) {
    return std::tie(records[a].eval_seed, records[a].episode, a) <
           std::tie(records[b].eval_seed, records[b].episode, b);
  });
  std::vector<std::vector<const EpisodeRecord*>> members(analysis.configs.size());
  for (size_t i : chosen) {
    const EpisodeRecord& r = records[i];
    const size_t c = index.at(KeyOf(r));
    TaskAnalysis& t = analysis.configs[c].tasks[r.task];
    if (r.infrastructure()) {
      ++t.infrastructure;
      continue;
    }
    members[c].push_back(&r);
    ++t.episodes;
    t.successes += r.success ? 1 : 0;
    t.outcomes.push_back(r.success);
    if (!r.success) {
      const FailureClass f = ClassifyFailure(r);
      ++t.failures[f.category];
      ++t.kinds[f.category][f.detail];
    }
    if (r.deco) {
      const PlanProgress p = Progress(r);
      t.plan_steps += p.plan_length;
      t.completed += p.completed;
      t.longest_plan = std::max(t.longest_plan, p.plan_length);
      if (static_cast<int>(t.at_least.size()) < p.plan_length) t.at_least.resize(p.plan_length);
      for (int k = 0; k < p.completed; ++k) ++t.at_least[k];
    }
  }
  for (size_t d = 0; d < analysis.configs.size(); ++d) {
    const ConfigSummary& deco = analysis.configs[d].summary;
    if (!deco.deco) continue;
    auto alone = index.find(ConfigKey{deco.policy, deco.variant, false, "", false});
    if (alone == index.end()) continue;
    PairedComparison pc;
    pc.alone = alone->second;
    pc.deco = d;
    std::map<PairKey, bool> alone_success;
    for (const EpisodeRecord* r : members[pc.alone]) alone_success[PairKeyOf(*r)] = r->success;
    std::set<PairKey> matched;
    for (const EpisodeRecord* r : members[d]) {
      auto it = alone_success.find(PairKeyOf(*r));
      if (it == alone_success.end()) {
        ++pc.unpaired_deco;
        continue;
      }
      pc.tasks[r->task].Add(it->second, r->success);
      matched.insert(it->first);
    }
    pc.unpaired_alone = static_cast<int>(alone_success.size() - matched.size());
    analysis.paired.push_back(std::move(pc));
  }
  return analysis;
}

// ---- Markdown --------------------------------------------------------------------------------

std::string AnalysisMarkdown(const Analysis& analysis, const TableOptions& options,
                             const BootstrapOptions& bootstrap) {
  const std::vector<std::string> rows = Rows(analysis, options);
  const std::vector<const ConfigAnalysis*> shown = Shown(analysis, rows);
  std::string out;
  if (!options.title.empty()) {
    out += fmt::format("# {}: failures, partial progress, intervals\n\n", OneLine(options.title));
  }
  out += fmt::format(
      "Produced by `{}`. The episodes of the success table of the same name without `_analysis` "
      "(the last result of every episode; episodes without a result, infrastructure failures, "
      "left out). Definitions: docs/evaluation.md, \"Failures, progress and intervals\".\n",
      OneLine(options.created_by));
  if (shown.empty()) return out + "\nNo episode records.\n";

  // Failure breakdown.
  const std::vector<FailureCategory> used = UsedCategories(shown, rows);
  out +=
      "\n## Failure breakdown\n\nEvery episode that did not succeed counts once, in the category "
      "of the reason that ended it. Cells: episodes (% of the task's episodes with a result); "
      "success and the categories add up to the episodes.";
  std::string unused;
  for (FailureCategory category : kFailureCategories) {
    if (std::find(used.begin(), used.end(), category) == used.end()) {
      unused += fmt::format("{}{}", unused.empty() ? "" : ", ", FailureCategoryLabel(category));
    }
  }
  if (!unused.empty()) out += fmt::format(" No episode failed as: {}.", unused);
  out += "\n";
  for (const ConfigAnalysis* c : shown) {
    out += fmt::format("\n### {}\n\n| task | episodes | success |",
                       MarkdownEscape(c->summary.Label()));
    for (FailureCategory category : used)
      out += fmt::format(" {} |", FailureCategoryLabel(category));
    out += "\n|---|---|---|";
    for (size_t i = 0; i < used.size(); ++i) out += "---|";
    out += "\n";
    auto row = [&](const std::string& label, const TaskAnalysis& t) {
      out += fmt::format("| {} | {} | {} ({} %) |", label, t.episodes, t.successes,
                         Percent(t.successes, t.episodes));
      for (FailureCategory category : used) {
        auto it = t.failures.find(category);
        const int n = it == t.failures.end() ? 0 : it->second;
        out += n == 0 ? " 0 |" : fmt::format(" {} ({} %) |", n, Percent(n, t.episodes));
      }
      out += "\n";
    };
    for (const std::string& task : rows) {
      if (const TaskAnalysis* t = Find(*c, task)) row(MarkdownEscape(RowLabel(options, task)), *t);
    }
    const TaskAnalysis total = Total(*c, rows);
    row("**All tasks**", total);
    if (const std::string kinds = KindsText(total); !kinds.empty()) {
      out += fmt::format("\nKinds: {}.\n", MarkdownEscape(kinds));
    }
  }

  // Partial progress.
  out +=
      "\n## Partial progress along DeCo's plan\n\nAs CALVIN's average chain length: a skill "
      "counts as completed when DeCo's skill monitor ended it `completed` (its gripper "
      "interaction finished and the TCP reached the goal pose); skills completed in re-plans "
      "count too, at most the length of the episode's first plan. *plan*: the plan's length on "
      "average; *completed*: skills completed on average; *≥ k*: % of the episodes that "
      "completed at least k skills; *success*: the task's success predicate at the end.\n";
  bool any_plan = false;
  for (const ConfigAnalysis* c : shown) {
    if (!c->summary.deco) {
      out += fmt::format("\n{}: no plan (DeCo off), so no partial progress.\n",
                         MarkdownEscape(c->summary.Label()));
      continue;
    }
    any_plan = true;
    const int longest = LongestPlan(*c, rows);
    out += fmt::format("\n### {}\n\n| task | episodes | plan | completed |",
                       MarkdownEscape(c->summary.Label()));
    for (int k = 1; k <= longest; ++k) out += fmt::format(" ≥ {} |", k);
    out += " success |\n|---|---|---|---|";
    for (int k = 0; k <= longest; ++k) out += "---|";
    out += "\n";
    auto row = [&](const std::string& label, const TaskAnalysis& t) {
      out += fmt::format("| {} | {} | {} | {} |", label, t.episodes,
                         Number(static_cast<double>(t.plan_steps) / t.episodes),
                         Number(static_cast<double>(t.completed) / t.episodes));
      for (int k = 1; k <= longest; ++k) out += fmt::format(" {} |", AtLeastCell(t, k));
      out += fmt::format(" {} |\n", Percent(t.successes, t.episodes));
    };
    for (const std::string& task : rows) {
      if (const TaskAnalysis* t = Find(*c, task)) row(MarkdownEscape(RowLabel(options, task)), *t);
    }
    row("**All tasks**", Total(*c, rows));
  }
  (void)any_plan;

  // Intervals.
  out += fmt::format(
      "\n## Intervals\n\nPer task: the 95 % Wilson score interval of the success rate over all "
      "its episodes (seeds pooled), next to the paper's mean ± std over seeds. Average: the mean "
      "over tasks of their pooled success rate, with a {}. All in %.\n",
      BootstrapText(bootstrap));
  for (const ConfigAnalysis* c : shown) {
    out += fmt::format(
        "\n### {}\n\n| task | episodes | successes | mean ± std over seeds | pooled | 95 % "
        "interval |\n|---|---|---|---|---|---|\n",
        MarkdownEscape(c->summary.Label()));
    for (const std::string& task : rows) {
      const TaskAnalysis* t = Find(*c, task);
      if (t == nullptr) continue;
      const TaskSummary& s = c->summary.tasks.at(task);
      const Interval w = WilsonInterval(t->successes, t->episodes);
      out += fmt::format("| {} | {} | {} | {} ± {} | {} | [{}, {}] Wilson |\n",
                         MarkdownEscape(RowLabel(options, task)), t->episodes, t->successes,
                         Number(s.mean), Number(s.std), Number(100 * PooledRate(*t)),
                         Number(100 * w.low), Number(100 * w.high));
    }
    for (const auto& [label, over] : AverageRows(rows, options)) {
      const PooledAverage p = PooledOver(*c, over, bootstrap);
      const Average a = AverageOver(c->summary, over);
      out +=
          fmt::format("| **{}** | {} | {} | {} ± {} | {} | [{}, {}] bootstrap |\n", label,
                      p.episodes, p.successes, Number(a.mean), Number(a.std), Number(100 * p.mean),
                      Number(100 * p.interval.low), Number(100 * p.interval.high));
    }
  }

  // Paired comparison.
  out +=
      "\n## Paired comparison: policy alone vs + DeCo\n\nEpisodes of the policy alone and with "
      "DeCo matched by task, variation, eval seed, episode and initial-state seed (the same "
      "initial state). p: two-sided exact McNemar test (binomial test of the discordant pairs, "
      "p = 1/2).\n";
  bool any_pair = false;
  for (const PairedComparison& pc : analysis.paired) {
    const ConfigAnalysis& alone = analysis.configs[pc.alone];
    const ConfigAnalysis& deco = analysis.configs[pc.deco];
    PairCounts total;
    std::string body;
    for (const std::string& task : rows) {
      auto it = pc.tasks.find(task);
      if (it == pc.tasks.end()) continue;
      const PairCounts& n = it->second;
      body +=
          fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n",
                      MarkdownEscape(RowLabel(options, task)), n.pairs, n.both, n.only_first,
                      n.only_second, n.neither, PValue(McNemarExactP(n.only_first, n.only_second)));
      total.Add(n);
    }
    if (total.pairs == 0) continue;
    any_pair = true;
    out += fmt::format(
        "\n### {} vs {}\n\n| task | pairs | both succeed | only alone | only DeCo | both fail | "
        "McNemar exact p |\n|---|---|---|---|---|---|---|\n",
        MarkdownEscape(alone.summary.Label()), MarkdownEscape(deco.summary.Label()));
    out += body;
    out += fmt::format("| **All tasks** | {} | {} | {} | {} | {} | {} |\n", total.pairs, total.both,
                       total.only_first, total.only_second, total.neither,
                       PValue(McNemarExactP(total.only_first, total.only_second)));
    if (pc.unpaired_alone + pc.unpaired_deco > 0) {
      out += fmt::format("\nWithout a counterpart: {} episodes alone, {} with DeCo.\n",
                         pc.unpaired_alone, pc.unpaired_deco);
    }
  }
  if (!any_pair) {
    out +=
        "\nNo pairs: the records of these tasks have no episodes of the same policy and variant "
        "both alone and with DeCo.\n";
  }
  return out;
}

// ---- CSV -------------------------------------------------------------------------------------

namespace {

std::string CsvHead(const TableOptions& options, const std::string& what) {
  std::string out = fmt::format("# produced by: {}\n", OneLine(options.created_by));
  if (!options.title.empty()) out += fmt::format("# {}: {}\n", OneLine(options.title), what);
  return out;
}

}  // namespace

std::string FailuresCsv(const Analysis& analysis, const TableOptions& options) {
  const std::vector<std::string> rows = Rows(analysis, options);
  std::string out = CsvHead(options, "failed episodes per category (docs/evaluation.md)");
  out += "task,configuration,episodes,successes";
  for (FailureCategory category : kFailureCategories)
    out += fmt::format(",{}", FailureCategoryName(category));
  out += ",other_reasons\n";
  for (const ConfigAnalysis* c : Shown(analysis, rows)) {
    auto row = [&](const std::string& label, const TaskAnalysis& t) {
      out += fmt::format("{},{},{},{}", CsvField(label), CsvField(c->summary.Label()), t.episodes,
                         t.successes);
      for (FailureCategory category : kFailureCategories) {
        auto it = t.failures.find(category);
        out += fmt::format(",{}", it == t.failures.end() ? 0 : it->second);
      }
      out += "," + CsvField(OtherText(t)) + "\n";
    };
    for (const std::string& task : rows) {
      if (const TaskAnalysis* t = Find(*c, task)) row(RowLabel(options, task), *t);
    }
    row("All tasks", Total(*c, rows));
  }
  return out;
}

std::string ProgressCsv(const Analysis& analysis, const TableOptions& options) {
  const std::vector<std::string> rows = Rows(analysis, options);
  const std::vector<const ConfigAnalysis*> shown = Shown(analysis, rows);
  int longest = 0;
  for (const ConfigAnalysis* c : shown) {
    if (c->summary.deco) longest = std::max(longest, LongestPlan(*c, rows));
  }
  std::string out = CsvHead(options, "partial progress along DeCo's plan (% of episodes)");
  out += "task,configuration,episodes,mean_plan_length,mean_completed_skills";
  for (int k = 1; k <= longest; ++k) out += fmt::format(",at_least_{}", k);
  out += ",success\n";
  for (const ConfigAnalysis* c : shown) {
    if (!c->summary.deco) continue;  // no plan
    auto row = [&](const std::string& label, const TaskAnalysis& t) {
      out += fmt::format("{},{},{},{},{}", CsvField(label), CsvField(c->summary.Label()),
                         t.episodes, Number(static_cast<double>(t.plan_steps) / t.episodes),
                         Number(static_cast<double>(t.completed) / t.episodes));
      for (int k = 1; k <= longest; ++k) {
        const std::string cell = AtLeastCell(t, k);
        out += "," + (cell == "–" ? std::string() : cell);
      }
      out += fmt::format(",{}\n", Percent(t.successes, t.episodes));
    };
    for (const std::string& task : rows) {
      if (const TaskAnalysis* t = Find(*c, task)) row(RowLabel(options, task), *t);
    }
    row("All tasks", Total(*c, rows));
  }
  return out;
}

std::string IntervalsCsv(const Analysis& analysis, const TableOptions& options,
                         const BootstrapOptions& bootstrap) {
  const std::vector<std::string> rows = Rows(analysis, options);
  std::string out = CsvHead(options, "success % with 95 % intervals");
  out += "# " + BootstrapText(bootstrap) + "\n";
  out += "task,configuration,episodes,successes,mean,std,pooled,low,high,interval\n";
  for (const ConfigAnalysis* c : Shown(analysis, rows)) {
    const std::string label = CsvField(c->summary.Label());
    for (const std::string& task : rows) {
      const TaskAnalysis* t = Find(*c, task);
      if (t == nullptr) continue;
      const TaskSummary& s = c->summary.tasks.at(task);
      const Interval w = WilsonInterval(t->successes, t->episodes);
      out += fmt::format("{},{},{},{},{},{},{},{},{},wilson\n", CsvField(RowLabel(options, task)),
                         label, t->episodes, t->successes, Number(s.mean), Number(s.std),
                         Number(100 * PooledRate(*t)), Number(100 * w.low), Number(100 * w.high));
    }
    for (const auto& [name, over] : AverageRows(rows, options)) {
      const PooledAverage p = PooledOver(*c, over, bootstrap);
      const Average a = AverageOver(c->summary, over);
      out +=
          fmt::format("{},{},{},{},{},{},{},{},{},bootstrap\n", CsvField(name), label, p.episodes,
                      p.successes, Number(a.mean), Number(a.std), Number(100 * p.mean),
                      Number(100 * p.interval.low), Number(100 * p.interval.high));
    }
  }
  return out;
}

std::string PairedCsv(const Analysis& analysis, const TableOptions& options) {
  const std::vector<std::string> rows = Rows(analysis, options);
  std::string out =
      CsvHead(options, "paired episodes, policy alone vs + DeCo (same initial state)");
  out += "task,alone,deco,pairs,both_succeed,only_alone,only_deco,both_fail,mcnemar_exact_p\n";
  for (const PairedComparison& pc : analysis.paired) {
    const std::string alone = CsvField(analysis.configs[pc.alone].summary.Label());
    const std::string deco = CsvField(analysis.configs[pc.deco].summary.Label());
    PairCounts total;
    std::string body;
    auto row = [&](const std::string& label, const PairCounts& n) {
      return fmt::format("{},{},{},{},{},{},{},{},{}\n", CsvField(label), alone, deco, n.pairs,
                         n.both, n.only_first, n.only_second, n.neither,
                         PValue(McNemarExactP(n.only_first, n.only_second)));
    };
    for (const std::string& task : rows) {
      auto it = pc.tasks.find(task);
      if (it == pc.tasks.end()) continue;
      body += row(RowLabel(options, task), it->second);
      total.Add(it->second);
    }
    if (total.pairs == 0) continue;
    out += body + row("All tasks", total);
  }
  return out;
}

// ---- LaTeX -----------------------------------------------------------------------------------

std::string AnalysisLatex(const Analysis& analysis, const TableOptions& options,
                          const BootstrapOptions& bootstrap) {
  const std::vector<std::string> rows = Rows(analysis, options);
  const std::vector<const ConfigAnalysis*> shown = Shown(analysis, rows);
  std::string out = fmt::format("% Produced by: {}\n", OneLine(options.created_by));
  if (!options.title.empty())
    out += fmt::format("% {}: failures, progress, intervals\n", OneLine(options.title));
  if (shown.empty()) return out + "% No episode records.\n";
  auto config_header = [&](const ConfigAnalysis& c, size_t columns) {
    return fmt::format("\\multicolumn{{{}}}{{l}}{{\\textit{{{}}}}} \\\\\n", columns,
                       LatexEscape(c.summary.Label()));
  };

  // Failure breakdown: failed episodes per category.
  const std::vector<FailureCategory> used = UsedCategories(shown, rows);
  out += "% Failure breakdown: failed episodes per category (episodes, successes first).\n";
  out += fmt::format("\\begin{{tabular}}{{l{}}}\n\\toprule\nTask & Episodes & Success",
                     std::string(2 + used.size(), 'c'));
  for (FailureCategory category : used) out += fmt::format(" & {}", FailureCategoryLabel(category));
  out += " \\\\\n";
  for (const ConfigAnalysis* c : shown) {
    out += "\\midrule\n" + config_header(*c, 3 + used.size());
    auto row = [&](const std::string& label, const TaskAnalysis& t) {
      out += fmt::format("{} & {} & {}", label, t.episodes, t.successes);
      for (FailureCategory category : used) {
        auto it = t.failures.find(category);
        out += fmt::format(" & {}", it == t.failures.end() ? 0 : it->second);
      }
      out += " \\\\\n";
    };
    for (const std::string& task : rows) {
      if (const TaskAnalysis* t = Find(*c, task)) row(LatexEscape(RowLabel(options, task)), *t);
    }
    row("All tasks", Total(*c, rows));
  }
  out += "\\bottomrule\n\\end{tabular}\n\n";

  // Partial progress.
  int longest = 0;
  for (const ConfigAnalysis* c : shown) {
    if (c->summary.deco) longest = std::max(longest, LongestPlan(*c, rows));
  }
  if (std::any_of(shown.begin(), shown.end(),
                  [](const ConfigAnalysis* c) { return c->summary.deco; })) {
    out +=
        "% Partial progress along DeCo's plan: mean plan length, mean completed skills, % of "
        "episodes completing at least k skills, success %.\n";
    out += fmt::format("\\begin{{tabular}}{{l{}}}\n\\toprule\nTask & Plan & Completed",
                       std::string(3 + longest, 'c'));
    for (int k = 1; k <= longest; ++k) out += fmt::format(" & $\\geq {}$", k);
    out += " & Success \\\\\n";
    for (const ConfigAnalysis* c : shown) {
      if (!c->summary.deco) continue;
      out += "\\midrule\n" + config_header(*c, 4 + longest);
      auto row = [&](const std::string& label, const TaskAnalysis& t) {
        out += fmt::format("{} & {} & {}", label,
                           Number(static_cast<double>(t.plan_steps) / t.episodes),
                           Number(static_cast<double>(t.completed) / t.episodes));
        for (int k = 1; k <= longest; ++k) {
          const std::string cell = AtLeastCell(t, k);
          out += " & " + (cell == "–" ? std::string("--") : cell);
        }
        out += fmt::format(" & {} \\\\\n", Percent(t.successes, t.episodes));
      };
      for (const std::string& task : rows) {
        if (const TaskAnalysis* t = Find(*c, task)) row(LatexEscape(RowLabel(options, task)), *t);
      }
      row("All tasks", Total(*c, rows));
    }
    out += "\\bottomrule\n\\end{tabular}\n\n";
  }

  // Intervals.
  out += fmt::format("% Intervals (%): Wilson 95 % per task; average: {}.\n",
                     BootstrapText(bootstrap));
  out +=
      "\\begin{tabular}{lcccc}\n\\toprule\nTask & $n$ & Mean $\\pm$ std & Pooled & 95\\% "
      "interval \\\\\n";
  for (const ConfigAnalysis* c : shown) {
    out += "\\midrule\n" + config_header(*c, 5);
    for (const std::string& task : rows) {
      const TaskAnalysis* t = Find(*c, task);
      if (t == nullptr) continue;
      const TaskSummary& s = c->summary.tasks.at(task);
      const Interval w = WilsonInterval(t->successes, t->episodes);
      out += fmt::format("{} & {} & {} {{$_{{\\pm {}}}$}} & {} & [{}, {}] \\\\\n",
                         LatexEscape(RowLabel(options, task)), t->episodes, Number(s.mean),
                         Number(s.std), Number(100 * PooledRate(*t)), Number(100 * w.low),
                         Number(100 * w.high));
    }
    for (const auto& [label, over] : AverageRows(rows, options)) {
      const PooledAverage p = PooledOver(*c, over, bootstrap);
      const Average a = AverageOver(c->summary, over);
      out +=
          fmt::format("{} & {} & {} {{$_{{\\pm {}}}$}} & {} & [{}, {}] \\\\\n", LatexEscape(label),
                      p.episodes, Number(a.mean), Number(a.std), Number(100 * p.mean),
                      Number(100 * p.interval.low), Number(100 * p.interval.high));
    }
  }
  out += "\\bottomrule\n\\end{tabular}\n";

  // Paired comparison.
  std::string paired;
  for (const PairedComparison& pc : analysis.paired) {
    PairCounts total;
    std::string body;
    for (const std::string& task : rows) {
      auto it = pc.tasks.find(task);
      if (it == pc.tasks.end()) continue;
      const PairCounts& n = it->second;
      body +=
          fmt::format("{} & {} & {} & {} & {} & {} & {} \\\\\n",
                      LatexEscape(RowLabel(options, task)), n.pairs, n.both, n.only_first,
                      n.only_second, n.neither, PValue(McNemarExactP(n.only_first, n.only_second)));
      total.Add(n);
    }
    if (total.pairs == 0) continue;
    paired += fmt::format("\\midrule\n\\multicolumn{{7}}{{l}}{{\\textit{{{} vs {}}}}} \\\\\n",
                          LatexEscape(analysis.configs[pc.alone].summary.Label()),
                          LatexEscape(analysis.configs[pc.deco].summary.Label()));
    paired += body;
    paired += fmt::format("All tasks & {} & {} & {} & {} & {} & {} \\\\\n", total.pairs, total.both,
                          total.only_first, total.only_second, total.neither,
                          PValue(McNemarExactP(total.only_first, total.only_second)));
  }
  if (!paired.empty()) {
    out += "\n% Paired comparison, same initial states; p: two-sided exact McNemar test.\n";
    out +=
        "\\begin{tabular}{lcccccc}\n\\toprule\nTask & Pairs & Both & Only alone & Only DeCo & "
        "Neither & $p$ \\\\\n";
    out += paired + "\\bottomrule\n\\end{tabular}\n";
  }
  return out;
}

std::vector<std::filesystem::path> WriteAnalysis(const Analysis& analysis,
                                                 const TableOptions& options,
                                                 const std::filesystem::path& stem,
                                                 const BootstrapOptions& bootstrap) {
  const std::pair<const char*, std::string> files[] = {
      {"_analysis.md", AnalysisMarkdown(analysis, options, bootstrap)},
      {"_analysis.tex", AnalysisLatex(analysis, options, bootstrap)},
      {"_failures.csv", FailuresCsv(analysis, options)},
      {"_progress.csv", ProgressCsv(analysis, options)},
      {"_intervals.csv", IntervalsCsv(analysis, options, bootstrap)},
      {"_paired.csv", PairedCsv(analysis, options)}};
  std::vector<std::filesystem::path> written;
  for (const auto& [suffix, text] : files) {
    std::filesystem::path path = stem;
    path += suffix;
    WriteFileAtomically(path, text);
    written.push_back(path);
  }
  return written;
}

}  // namespace decobench::eval
