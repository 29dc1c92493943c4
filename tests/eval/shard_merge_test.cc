// Merging the logs of a sharded evaluation (eval/shard_merge.h) on hand-made shard folders: what
// a merge keeps, and each way of mixing shards up that it refuses.
#include <decobench/eval/shard_merge.h>
#include <decobench/provenance/provenance.h>
#include <decobench/provenance/shard_manifest.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace decobench::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kCommand = "decobench eval --policy oracle --deco off --tasks t --episodes 4";

EpisodeRecord Record(int episode, const std::string& config) {
  EpisodeRecord r;
  r.task = "t";
  r.kind = "atomic";
  r.eval_seed = 1;
  r.episode = episode;
  r.policy = "oracle";
  r.success = episode % 2 == 0;
  r.status = r.success ? kStatusSuccess : kStatusFailure;
  r.config = config;
  r.command = kCommand;
  return r;
}

nlohmann::ordered_json Config(int chaining_poses) {
  return {{"policy", "oracle"}, {"chaining-poses", chaining_poses}, {"code", "abc"}};
}

class ShardMergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("shard_merge_" + std::to_string(getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  // Shard `index` of 2 owning the episodes of `episodes`, recorded under `config`.
  fs::path Shard(int index, const std::vector<int>& episodes, const nlohmann::ordered_json& config,
                 long long items = 2, const std::string& command = kCommand) {
    const fs::path folder = dir_ / ("shard-" + std::to_string(index) + "-of-2");
    fs::create_directories(folder);
    provenance::WriteShardManifest(folder, {"eval", index, 2, items, command, ""});
    ConfigStore store = LoadConfigs(folder);
    const std::string id = provenance::ConfigId(config);
    SaveConfig(store, id, config, "git");
    JsonlLog log(folder / "episodes.jsonl");
    for (int e : episodes) log.Append(Record(e, id));
    return folder;
  }
  fs::path dir_;
};

TEST_F(ShardMergeTest, JoinsTheShardsRecordsAndConfigurations) {
  Shard(0, {0, 2}, Config(6));
  Shard(1, {1, 3}, Config(6));
  const EvalMergeSummary s = MergeEvalShards(dir_, dir_);
  EXPECT_EQ(s.shards, 2);
  EXPECT_EQ(s.expected, 4);
  EXPECT_EQ(s.results, 4);
  EXPECT_EQ(s.command, kCommand);
  const LoadedLog merged = LoadJsonl(dir_ / "episodes.jsonl");
  ASSERT_EQ(merged.records.size(), 4u);
  EXPECT_EQ(merged.records, s.records);
  const ConfigStore configs = LoadConfigs(dir_);
  EXPECT_EQ(configs.configs.size(), 1u);
  EXPECT_TRUE(fs::exists(dir_ / kMergeManifestName));
  // A second merge replaces the first one's output.
  EXPECT_NO_THROW(MergeEvalShards(dir_, dir_));
  EXPECT_EQ(LoadJsonl(dir_ / "episodes.jsonl").records.size(), 4u);
}

TEST_F(ShardMergeTest, DifferentConfigurationsAreRefusedNamingTheField) {
  Shard(0, {0, 2}, Config(6));
  Shard(1, {1, 3}, Config(4));
  try {
    MergeEvalShards(dir_, dir_);
    FAIL() << "merged shards of different configurations";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("another configuration"));
    EXPECT_THAT(e.what(), HasSubstr("chaining-poses"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "episodes.jsonl"));
}

TEST_F(ShardMergeTest, DifferentCommandsAreRefused) {
  Shard(0, {0, 2}, Config(6));
  Shard(1, {1, 3}, Config(6), 2, kCommand + " --variant x");
  EXPECT_THROW(
      {
        try {
          MergeEvalShards(dir_, dir_);
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("run the same command"));
          throw;
        }
      },
      std::runtime_error);
}

TEST_F(ShardMergeTest, AnEpisodeInTwoShardsIsRefused) {
  Shard(0, {0, 2}, Config(6));
  Shard(1, {1, 2}, Config(6));
  try {
    MergeEvalShards(dir_, dir_);
    FAIL() << "merged a duplicated episode";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("episode 2 of task t"));
    EXPECT_THAT(e.what(), HasSubstr("also has a result in shard-0-of-2"));
  }
}

TEST_F(ShardMergeTest, IncompleteShardsAreRefusedUnlessAllowed) {
  Shard(0, {0, 2}, Config(6));
  Shard(1, {1}, Config(6));
  try {
    MergeEvalShards(dir_, dir_);
    FAIL() << "merged an incomplete shard";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shard-1-of-2 (1 of 2 episodes)"));
  }
  const EvalMergeSummary s = MergeEvalShards(dir_, dir_, /*allow_incomplete=*/true);
  EXPECT_EQ(s.results, 3);
  EXPECT_EQ(s.expected, 4);
}

TEST_F(ShardMergeTest, ATruncatedLastLineIsDroppedWithAWarning) {
  Shard(0, {0, 2}, Config(6));
  const fs::path one = Shard(1, {1, 3}, Config(6));
  std::ofstream(one / "episodes.jsonl", std::ios::app) << "{\"task\": \"t\", \"epis";
  const EvalMergeSummary s = MergeEvalShards(dir_, dir_);
  EXPECT_EQ(s.records.size(), 4u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_THAT(s.warnings[0], HasSubstr("truncated last line"));
}

TEST_F(ShardMergeTest, ABadManifestIsNamed) {
  Shard(0, {0, 2}, Config(6));
  const fs::path one = Shard(1, {1, 3}, Config(6));
  std::ofstream(one / provenance::kShardManifestName, std::ios::trunc) << "{\"format\": 3}";
  try {
    MergeEvalShards(dir_, dir_);
    FAIL() << "read a bad manifest";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shard-1-of-2/shard.json"));
  }
}

}  // namespace
}  // namespace decobench::eval
