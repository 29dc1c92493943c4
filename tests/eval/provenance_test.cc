// The configuration of evaluation records and the place of infrastructure failures in the
// aggregation (docs/evaluation.md, "Provenance" and "Infrastructure failures").
#include <decobench/config.h>
#include <decobench/eval/evaluator.h>
#include <decobench/eval/results.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace decobench::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(RecordConfigTest, HoldsTheModelsAndTaskFilesContentAndTheCodeVersion) {
  const task::TaskRegistry registry = task::TaskRegistry::Load(fs::path(kTaskDir));
  const fs::path dir = fs::temp_directory_path() / "decobench_record_config";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path model = dir / "model.json";
  std::ofstream(model) << "first model";
  EvalOptions options;
  options.policy = "learned:" + model.string();
  options.policy_label = "oracle";  // a learned model under another name is still itself
  options.config = {{"policy", options.policy},
                    {"policy-name", "oracle"},
                    {"chaining-poses", 6},
                    {"facts", "perceived"}};
  options.deco_only_fields = {"chaining-poses"};
  const auto with_deco = RecordConfig(registry, options, true);
  const auto alone = RecordConfig(registry, options, false);
  EXPECT_EQ(with_deco.at("chaining-poses"), 6);
  EXPECT_FALSE(alone.contains("chaining-poses"));
  EXPECT_EQ(alone.at("facts"), "perceived");  // options the evaluator does not know are kept
  EXPECT_THAT(alone.at("policy-model").get<std::string>(), HasSubstr("sha256:"));
  EXPECT_EQ(alone.at("task-files").size(), registry.tasks().size());
  EXPECT_THAT(alone.at("code").get<std::string>(), HasSubstr("sources "));
  std::ofstream(model) << "second model";
  const auto retrained = RecordConfig(registry, options, false);
  EXPECT_NE(retrained.at("policy-model"), alone.at("policy-model"));
  // Without a command line, the evaluator lists the options it knows.
  EvalOptions bare;
  bare.runner.chaining.num_poses = 3;
  EXPECT_EQ(RecordConfig(registry, bare, true).at("chaining-poses"), 3);
}

EpisodeRecord Record(const std::string& task, int episode, const std::string& status) {
  EpisodeRecord r;
  r.task = task;
  r.kind = "atomic";
  r.policy = "remote";
  r.eval_seed = 1;
  r.episode = episode;
  r.status = status;
  r.success = status == kStatusSuccess;
  r.command = "decobench eval --tasks " + task;
  return r;
}

TEST(InfrastructureTest, ExcludedFromTheRatesAndCountedInTheTables) {
  const std::vector<EpisodeRecord> records = {
      Record("open_drawer", 0, kStatusInfrastructure),  // then retried: the result counts
      Record("open_drawer", 0, kStatusSuccess),
      Record("open_drawer", 1, kStatusFailure),
      Record("open_drawer", 2, kStatusInfrastructure),  // never got a result
      Record("close_drawer", 0, kStatusInfrastructure),
      Record("open_drawer", 1, kStatusInfrastructure),  // a later failed retry of a result
  };
  const Aggregation a = Aggregate(records);
  ASSERT_EQ(a.configs.size(), 1u);
  const TaskSummary& open = a.configs[0].tasks.at("open_drawer");
  EXPECT_EQ(open.episodes, 2);
  EXPECT_EQ(open.infrastructure, 1);
  EXPECT_DOUBLE_EQ(open.mean, 50.0);
  const TaskSummary& close = a.configs[0].tasks.at("close_drawer");
  EXPECT_EQ(close.episodes, 0);
  EXPECT_EQ(close.infrastructure, 1);
  EXPECT_DOUBLE_EQ(a.configs[0].average, 50.0);  // close_drawer has no rate, not a 0 %

  TableOptions options;
  options.tasks = {"open_drawer", "close_drawer"};
  const std::string md = MarkdownTable(a, options);
  EXPECT_THAT(md, HasSubstr("| open_drawer | 50.00 ± 0.00 |"));
  EXPECT_THAT(md, HasSubstr("| close_drawer | – |"));
  EXPECT_THAT(md, HasSubstr("2 episodes without a result"));
  EXPECT_THAT(CsvTable(a, options), HasSubstr("remote: 2 episodes without a result"));
  EXPECT_EQ(CompletedKeys(records).size(), 2u);  // the infrastructure-only ones are to run
}

TEST(ProducedByTest, ListsTheRecordsCommandsOnceInOrder) {
  std::vector<EpisodeRecord> records = {Record("b", 0, kStatusSuccess),
                                        Record("a", 0, kStatusSuccess),
                                        Record("b", 1, kStatusSuccess)};
  EXPECT_EQ(ProducedBy(records, "fallback"),
            "decobench eval --tasks b && decobench eval --tasks a");
  records[1].command.clear();  // an older record
  EXPECT_EQ(ProducedBy(records, "fallback"), "decobench eval --tasks b && fallback");
}

TEST(RecordFormatTest, VersionOneLinesAreStillRead) {
  EpisodeRecord r = Record("open_drawer", 0, kStatusSuccess);
  nlohmann::json j = r;
  EXPECT_EQ(j.at("version"), kRecordVersion);
  EXPECT_EQ(j.get<EpisodeRecord>(), r);
  j["version"] = 1;
  for (const char* key : {"status", "config", "command"}) j.erase(key);
  const EpisodeRecord old = j.get<EpisodeRecord>();
  EXPECT_EQ(old.status, kStatusSuccess);
  EXPECT_TRUE(old.config.empty());
  nlohmann::json contradictory = r;
  contradictory["status"] = kStatusFailure;
  EXPECT_THROW(contradictory.get<EpisodeRecord>(), std::invalid_argument);
  contradictory["status"] = "maybe";
  EXPECT_THROW(contradictory.get<EpisodeRecord>(), std::invalid_argument);
}

}  // namespace
}  // namespace decobench::eval
