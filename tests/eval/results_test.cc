// Episode records (JSON round trip, durable JSON-lines log, resume keys), aggregation over seeds
// and the paper-shaped tables.
#include <decobench/eval/results.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace decobench::eval {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("decobench_results_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

EpisodeRecord Make(const std::string& policy, bool deco, const std::string& task,
                   std::uint64_t seed, int episode, bool success) {
  EpisodeRecord r;
  r.task = task;
  r.kind = "long_horizon";
  r.variation = episode % 3;
  r.variation_name = "v" + std::to_string(episode % 3);
  r.eval_seed = seed;
  r.episode = episode;
  r.init_seed = 1000 * seed + episode;
  r.instruction = "do " + task;
  r.policy = policy;
  r.deco = deco;
  r.planner = deco ? "symbolic" : "";
  r.success = success;
  r.status = success ? kStatusSuccess : kStatusFailure;
  r.failure_reason = success ? "" : "predicates false";
  return r;
}

EpisodeRecord Full() {
  EpisodeRecord r = Make("oracle", true, "put_in_and_close", 2, 17, false);
  r.variant = "K=6";
  r.init_seed = 0xFFFFFFFFFFFFFFFFULL;
  r.plan = {"open the top drawer", "put the block in the top drawer", "close the top drawer"};
  r.skills = {{"open the top drawer", "open_drawer", "completed", 4, "", 1.25, 0.031},
              {"put the block in the top drawer", "put_in_opened_drawer", "budget_exhausted", 12,
               "keyframe budget of 12 used up: \"quoted\"\nsecond line ü", 3.5, 0.25}};
  r.failure_reason = "skill 1 (put_in_opened_drawer): budget_exhausted";
  r.keyframes = 16;
  r.sim_seconds = 4.75;
  r.wall_seconds = 0.2812345678901234;
  return r;
}

TEST(EpisodeRecordTest, JsonRoundTripKeepsEveryField) {
  const EpisodeRecord r = Full();
  const nlohmann::json j = r;
  EXPECT_EQ(j.at("version"), kRecordVersion);
  const EpisodeRecord back = nlohmann::json::parse(j.dump()).get<EpisodeRecord>();
  EXPECT_EQ(back, r);
}

// DeCo's scene facts: kept through JSON, "ground-truth" for logs written before the field (they
// used it), part of the episode's identity and a column of its own in the tables.
TEST(EpisodeRecordTest, FactsAreRecordedAndSeparateEpisodesAndColumns) {
  EpisodeRecord r = Full();
  r.facts = "ground-truth";
  nlohmann::json j = r;
  EXPECT_EQ(j.at("facts"), "ground-truth");
  EXPECT_EQ(nlohmann::json::parse(j.dump()).get<EpisodeRecord>(), r);
  j.erase("facts");
  EXPECT_EQ(j.get<EpisodeRecord>().facts, "ground-truth");
  EpisodeRecord perceived = r;
  perceived.facts = "perceived";
  EXPECT_NE(EpisodeKey(r), EpisodeKey(perceived));
  const Aggregation a = Aggregate({r, perceived});
  ASSERT_EQ(a.configs.size(), 2u);
  EXPECT_NE((a.configs[0].Label() + a.configs[1].Label()).find("[ground-truth facts]"),
            std::string::npos);
  EXPECT_NE(MarkdownTable(a, {}).find("ground truth read from the simulator"), std::string::npos);
}

TEST(EpisodeRecordTest, MissingOrMistypedFieldIsNamed) {
  nlohmann::json j = Full();
  j.erase("eval_seed");
  try {
    j.get<EpisodeRecord>();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eval_seed"), std::string::npos) << e.what();
  }
  j = Full();
  j["skills"][1]["keyframes"] = "twelve";
  try {
    j.get<EpisodeRecord>();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("skills[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("keyframes"), std::string::npos) << e.what();
  }
}

TEST(JsonlLogTest, AppendsOneLinePerRecordAndLoadsThemBack) {
  const fs::path path = FreshDir("append") / "sub" / "log.jsonl";
  std::vector<EpisodeRecord> written = {Full(),
                                        Make("oracle", false, "sweep_and_drop", 0, 0, true)};
  {
    JsonlLog log(path);
    EXPECT_EQ(log.repair(), "");
    for (const auto& r : written) log.Append(r);
  }
  {
    JsonlLog log(path);  // reopening appends
    written.push_back(Make("oracle", false, "sweep_and_drop", 0, 1, false));
    log.Append(written.back());
  }
  const LoadedLog loaded = LoadJsonl(path);
  EXPECT_TRUE(loaded.warnings.empty());
  EXPECT_EQ(loaded.records, written);
  std::ifstream in(path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 3);
  EXPECT_TRUE(LoadJsonl(path.parent_path() / "absent.jsonl").records.empty());
}

TEST(JsonlLogTest, TruncatedLastLineIsDroppedAndRepairedOnReopen) {
  const fs::path path = FreshDir("truncated") / "log.jsonl";
  {
    JsonlLog log(path);
    for (int e = 0; e < 3; ++e) log.Append(Make("oracle", true, "t", 0, e, true));
  }
  const std::string partial = nlohmann::json(Make("oracle", true, "t", 0, 3, true)).dump();
  {
    std::ofstream out(path, std::ios::app | std::ios::binary);
    out << partial.substr(0, partial.size() / 2);  // an append cut short by a crash
  }
  LoadedLog loaded = LoadJsonl(path);
  ASSERT_EQ(loaded.records.size(), 3u);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("log.jsonl:4"), std::string::npos) << loaded.warnings[0];
  EXPECT_NE(loaded.warnings[0].find("truncated"), std::string::npos) << loaded.warnings[0];
  {
    JsonlLog log(path);
    EXPECT_NE(log.repair().find("removed"), std::string::npos) << log.repair();
    log.Append(Make("oracle", true, "t", 0, 3, true));
  }
  loaded = LoadJsonl(path);
  EXPECT_TRUE(loaded.warnings.empty());
  ASSERT_EQ(loaded.records.size(), 4u);
  EXPECT_EQ(loaded.records[3].episode, 3);
}

TEST(JsonlLogTest, CompleteRecordWithoutNewlineIsKeptAndTerminated) {
  const fs::path path = FreshDir("unterminated") / "log.jsonl";
  {
    std::ofstream out(path, std::ios::binary);
    out << nlohmann::json(Make("oracle", true, "t", 0, 0, true)).dump() << "\n"
        << nlohmann::json(Make("oracle", true, "t", 0, 1, false)).dump();
  }
  LoadedLog loaded = LoadJsonl(path);
  EXPECT_EQ(loaded.records.size(), 2u);
  EXPECT_EQ(loaded.warnings.size(), 1u);
  {
    JsonlLog log(path);
    EXPECT_NE(log.repair().find("completed"), std::string::npos) << log.repair();
    log.Append(Make("oracle", true, "t", 0, 2, true));
  }
  loaded = LoadJsonl(path);
  EXPECT_TRUE(loaded.warnings.empty());
  EXPECT_EQ(loaded.records.size(), 3u);
}

TEST(JsonlLogTest, CorruptMiddleLineThrowsNamingFileAndLine) {
  const fs::path path = FreshDir("corrupt") / "log.jsonl";
  {
    std::ofstream out(path, std::ios::binary);
    out << nlohmann::json(Make("oracle", true, "t", 0, 0, true)).dump() << "\n"
        << "{\"task\": \"t\", \"episode\": \n"
        << nlohmann::json(Make("oracle", true, "t", 0, 1, true)).dump() << "\n";
  }
  try {
    LoadJsonl(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("log.jsonl:2:"), std::string::npos) << e.what();
  }
  // A well-formed JSON line that is not a record is corrupt too, also as the last line.
  {
    std::ofstream out(path, std::ios::binary);
    out << nlohmann::json(Make("oracle", true, "t", 0, 0, true)).dump() << "\n"
        << "{\"task\": \"t\"}\n";
  }
  try {
    LoadJsonl(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("log.jsonl:2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
}

TEST(ResumeTest, CompletedKeysIdentifyFinishedEpisodes) {
  const fs::path path = FreshDir("resume") / "log.jsonl";
  {
    JsonlLog log(path);
    for (int e = 0; e < 3; ++e) log.Append(Make("oracle", true, "put_in_and_close", 1, e, true));
  }
  const std::set<std::string> done = CompletedKeys(LoadJsonl(path).records);
  EXPECT_EQ(done.size(), 3u);
  EXPECT_TRUE(done.count(EpisodeKey("oracle", "", true, "put_in_and_close", 1, 2)));
  EXPECT_FALSE(done.count(EpisodeKey("oracle", "", true, "put_in_and_close", 1, 3)));
  EXPECT_FALSE(done.count(EpisodeKey("oracle", "", false, "put_in_and_close", 1, 0)));
  EXPECT_FALSE(done.count(EpisodeKey("oracle", "K=0", true, "put_in_and_close", 1, 0)));
  EXPECT_FALSE(done.count(EpisodeKey("oracle", "", true, "put_in_and_close", 0, 0)));
  // Keys cannot collide through separators inside names.
  EXPECT_NE(EpisodeKey("a|b", "", true, "c", 0, 0), EpisodeKey("a", "b|", true, "c", 0, 0));
}

// Hand-made records: oracle + DeCo on "put" 20/20, 20/20, 19/20 (the paper's 98.33 ± 2.36) and
// on "sweep" 4/4, 4/4, 3/4 (91.67 ± 11.79); the oracle alone fails everything but one episode.
std::vector<EpisodeRecord> HandMade() {
  std::vector<EpisodeRecord> records;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    for (int e = 0; e < 20; ++e) {
      records.push_back(Make("oracle", true, "put", seed, e, !(seed == 2 && e == 5)));
      records.push_back(Make("oracle", false, "put", seed, e, seed == 1 && e == 0));
    }
    for (int e = 0; e < 4; ++e) {
      records.push_back(Make("oracle", true, "sweep", seed, e, !(seed == 1 && e == 3)));
      records.push_back(Make("oracle", false, "sweep", seed, e, false));
    }
  }
  return records;
}

TEST(AggregateTest, MeanAndPopulationStdOverSeeds) {
  const Aggregation a = Aggregate(HandMade());
  ASSERT_EQ(a.configs.size(), 2u);
  const ConfigSummary& alone = a.configs[0];
  const ConfigSummary& deco = a.configs[1];
  EXPECT_FALSE(alone.deco);
  EXPECT_TRUE(deco.deco);
  EXPECT_EQ(alone.Label(), "oracle");
  EXPECT_EQ(deco.Label(), "oracle + DeCo");

  const TaskSummary& put = deco.tasks.at("put");
  EXPECT_EQ(put.episodes, 60);
  EXPECT_EQ(put.seeds.at(2).successes, 19);
  EXPECT_NEAR(put.mean, 98.3333333, 1e-6);
  EXPECT_NEAR(put.std, 2.3570226, 1e-6);  // population std of {100, 100, 95}
  const TaskSummary& sweep = deco.tasks.at("sweep");
  EXPECT_NEAR(sweep.mean, 91.6666667, 1e-6);
  EXPECT_NEAR(sweep.std, 11.7851130, 1e-6);
  EXPECT_NEAR(deco.average, (98.3333333 + 91.6666667) / 2, 1e-6);
  // Per-seed averages {100, 87.5, 97.5}: mean 95, population std 5.4006.
  EXPECT_NEAR(deco.average_std, std::sqrt((25.0 + 56.25 + 6.25) / 3), 1e-6);

  EXPECT_NEAR(alone.tasks.at("put").mean, 100.0 / 60, 1e-9);
  EXPECT_NEAR(alone.tasks.at("sweep").mean, 0.0, 1e-12);
}

TEST(AggregateTest, DuplicateEpisodeCountsOnceAndTheLastRecordWins) {
  std::vector<EpisodeRecord> records = {Make("p", true, "t", 0, 0, false),
                                        Make("p", true, "t", 0, 1, true),
                                        Make("p", true, "t", 0, 0, true)};
  const Aggregation a = Aggregate(records);
  ASSERT_EQ(a.configs.size(), 1u);
  EXPECT_EQ(a.configs[0].tasks.at("t").episodes, 2);
  EXPECT_NEAR(a.configs[0].tasks.at("t").mean, 100.0, 1e-12);
  EXPECT_TRUE(Aggregate({}).configs.empty());
}

TableOptions Options() {
  TableOptions o;
  o.title = "Table II: long-horizon tasks";
  o.created_by = "decobench eval --policy oracle --deco on";
  o.tasks = {"put", "sweep", "missing_task"};
  o.task_labels = {{"put", "Put in & Close"}};
  return o;
}

TEST(TablesTest, MarkdownSnapshot) {
  EXPECT_EQ(MarkdownTable(Aggregate(HandMade()), Options()),
            "# Table II: long-horizon tasks\n"
            "\n"
            "Produced by `decobench eval --policy oracle --deco on`. Success rate in %: mean ± "
            "standard deviation over evaluation seeds (population std, as the paper reports it); "
            "the average is the mean over the tasks shown, its ± the std over seeds of the "
            "per-seed average.\n"
            "\n"
            "DeCo's scene facts: perceived from the observation (cameras and proprioception).\n"
            "\n"
            "| task | oracle | oracle + DeCo |\n"
            "|---|---|---|\n"
            "| Put in & Close | 1.67 ± 2.36 | 98.33 ± 2.36 |\n"
            "| sweep | 0.00 ± 0.00 | 91.67 ± 11.79 |\n"
            "| missing_task | – | – |\n"
            "| **Average** | **0.83** ± 1.18 (2 of 3 tasks) | **95.00** ± 5.40 (2 of 3 tasks) |\n"
            "\n"
            "Episodes per configuration: oracle: 72 episodes (seeds 0, 1, 2); oracle + DeCo: 72 "
            "episodes (seeds 0, 1, 2).\n");
}

TEST(TablesTest, CsvSnapshot) {
  TableOptions o = Options();
  o.tasks = {"put", "sweep"};
  EXPECT_EQ(CsvTable(Aggregate(HandMade()), o),
            "# produced by: decobench eval --policy oracle --deco on\n"
            "# Table II: long-horizon tasks\n"
            "# DeCo's scene facts: perceived from the observation (cameras and proprioception)\n"
            "task,oracle mean,oracle std,oracle episodes,oracle + DeCo mean,oracle + DeCo std,"
            "oracle + DeCo episodes\n"
            "Put in & Close,1.67,2.36,60,98.33,2.36,60\n"
            "sweep,0.00,0.00,12,91.67,11.79,12\n"
            "Average,0.83,1.18,72,95.00,5.40,72\n");
}

TEST(TablesTest, LatexSnapshot) {
  TableOptions o = Options();
  o.tasks = {"put", "sweep"};
  o.task_labels["sweep"] = "Sweep_and Drop";
  EXPECT_EQ(LatexTable(Aggregate(HandMade()), o),
            "% Produced by: decobench eval --policy oracle --deco on\n"
            "% Table II: long-horizon tasks\n"
            "% DeCo's scene facts: perceived from the observation (cameras and proprioception)\n"
            "% Success rate in %: mean and population std over evaluation seeds.\n"
            "\\begin{tabular}{lcc}\n"
            "\\toprule\n"
            "Task & oracle & oracle + DeCo \\\\\n"
            "\\midrule\n"
            "Put in \\& Close & 1.67 {$_{\\pm 2.36}$} & 98.33 {$_{\\pm 2.36}$} \\\\\n"
            "Sweep\\_and Drop & 0.00 {$_{\\pm 0.00}$} & 91.67 {$_{\\pm 11.79}$} \\\\\n"
            "\\midrule\n"
            "Avg. Success & 0.83 {$_{\\pm 1.18}$} & 95.00 {$_{\\pm 5.40}$} \\\\\n"
            "\\bottomrule\n"
            "\\end{tabular}\n");
}

TEST(TablesTest, AllTasksSortedWhenNoneListedAndFilesWritten) {
  TableOptions o;
  o.created_by = "test";
  const Aggregation a = Aggregate(HandMade());
  const std::string md = MarkdownTable(a, o);
  EXPECT_LT(md.find("| put |"), md.find("| sweep |"));
  const fs::path dir = FreshDir("tables");
  WriteTables(a, o, dir / "results" / "table2");
  for (const char* ext : {".md", ".csv", ".tex"}) {
    const fs::path p = dir / "results" / (std::string("table2") + ext);
    ASSERT_TRUE(fs::exists(p)) << p;
    std::ifstream in(p);
    std::string first;
    std::getline(in, first);
    EXPECT_NE(first.find("test"), std::string::npos) << p << ": " << first;
  }
  EXPECT_FALSE(fs::exists(dir / "results" / "table2.md.tmp"));
  std::ifstream svg(dir / "results" / "table2.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_EQ(text.str().rfind("<svg", 0), 0u) << "the figure is written next to the tables";
}

TEST(TablesTest, TasksOfOurOwnGetAnAverageOverThePapersTasksToo) {
  TableOptions o = Options();
  o.tasks = {"put", "sweep"};
  o.non_paper_tasks = {"sweep"};
  const Aggregation a = Aggregate(HandMade());
  const std::string md = MarkdownTable(a, o);
  EXPECT_NE(md.find("| **Average** | **0.83** ± 1.18 | **95.00** ± 5.40 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| **Average (the paper's 1 task)** | **1.67** ± 2.36 | **98.33** ± 2.36 |"),
            std::string::npos)
      << md;
  EXPECT_NE(CsvTable(a, o).find("\nAverage (the paper's 1 task),1.67,2.36,60,98.33,2.36,60\n"),
            std::string::npos);
  EXPECT_NE(LatexTable(a, o).find("Avg. (paper's 1) & 1.67 {$_{\\pm 2.36}$}"), std::string::npos);
  EXPECT_EQ(Chart(a, o).groups.back(), "Average (the paper's 1 task)");
  // Without tasks of our own among the rows there is one average only.
  o.non_paper_tasks = {"not_shown"};
  EXPECT_EQ(MarkdownTable(a, o).find("the paper's"), std::string::npos);
}

TEST(TablesTest, ChartHasABarPerConfigurationAndRowPlusTheAverage) {
  TableOptions o;
  o.title = "Table II";
  o.tasks = {"put", "sweep"};
  const BarChart chart = Chart(Aggregate(HandMade()), o);
  EXPECT_EQ(chart.groups, (std::vector<std::string>{"put", "sweep", "Average"}));
  EXPECT_EQ(chart.series, (std::vector<std::string>{"oracle", "oracle + DeCo"}));
  ASSERT_EQ(chart.values.size(), 2u);
  ASSERT_TRUE(chart.values[1][0].has_value());
  EXPECT_NEAR(chart.values[1][0]->value, 98.33, 0.01);
  EXPECT_NEAR(chart.values[1][0]->error, 2.36, 0.01);
  EXPECT_NEAR(chart.values[1][2]->value, 95.0, 0.01);
}

}  // namespace
}  // namespace decobench::eval
