// Sharded generation and evaluation end to end (`--shard I/N`, `decobench merge`), run as
// separate processes as a cluster would: the shards together make exactly what one process makes,
// and every way of mixing them up is refused with a message that says how to fix it.
#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/eval/results.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "cli_run.h"

namespace {

namespace fs = std::filesystem;
using decobench::test::CliRun;
using decobench::test::Decobench;
using decobench::test::ReadFile;
using ::testing::HasSubstr;
using ::testing::Not;

using decobench::test::FreshDir;

std::set<std::string> Keys(const fs::path& log) {
  std::set<std::string> keys;
  for (const auto& r : decobench::eval::LoadJsonl(log).records)
    keys.insert(decobench::eval::EpisodeKey(r));
  return keys;
}

// Oracle episodes of two atomic tasks, alone and with DeCo: 8 episodes, a few seconds.
const std::string kEval =
    "eval --policy oracle --deco both --tasks open_drawer,close_drawer "
    "--episodes 2 --seeds 1 --first-seed 1000 --workers 1";

TEST(ShardCommandTest, EvalShardsMergeIntoTheTablesOfOneProcess) {
  const fs::path one = FreshDir("eval_one"), sharded = FreshDir("eval_sharded");
  const CliRun single =
      Decobench(kEval + " --out " + one.string() + " --tables " + (one / "t").string());
  ASSERT_EQ(single.exit_code, 0) << single.output;
  for (const char* shard : {"1/2", "0/2"}) {
    const CliRun r = Decobench(kEval + " --shard " + shard + " --out " + sharded.string() +
                               " --tables " + (sharded / "never").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("decobench merge --in " + sharded.string()));
  }
  // A shard writes only its own folder, and no tables (they would be partial).
  EXPECT_FALSE(fs::exists(sharded / "never_atomic.md"));
  EXPECT_FALSE(fs::exists(sharded / "episodes.jsonl"));
  const std::set<std::string> k0 = Keys(sharded / "shard-0-of-2" / "episodes.jsonl");
  const std::set<std::string> k1 = Keys(sharded / "shard-1-of-2" / "episodes.jsonl");
  EXPECT_EQ(k0.size(), 4u);
  EXPECT_EQ(k1.size(), 4u);

  const CliRun merged =
      Decobench("merge --in " + sharded.string() + " --tables " + (sharded / "t").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_THAT(merged.output, HasSubstr("8 records from 2 shards (8 of 8 episodes with a result)"));
  EXPECT_EQ(Keys(sharded / "episodes.jsonl"), Keys(one / "episodes.jsonl"));
  // Every table, figure and analysis file is byte for byte the single process's.
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(one)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("t_", 0) != 0) continue;
    ++compared;
    EXPECT_EQ(ReadFile(sharded / name), ReadFile(entry.path())) << name << " differs";
  }
  EXPECT_GE(compared, 8);
  // The merged log is a log like any other: its tables rebuild the same.
  const CliRun rebuilt = Decobench("eval --tables-only --out " + sharded.string() + " --tables " +
                                   (sharded / "r").string());
  ASSERT_EQ(rebuilt.exit_code, 0) << rebuilt.output;
  EXPECT_EQ(ReadFile(sharded / "r_atomic.md").substr(ReadFile(sharded / "r_atomic.md").find('\n')),
            ReadFile(one / "t_atomic.md").substr(ReadFile(one / "t_atomic.md").find('\n')));
  // Merging again (e.g. after a re-submitted shard) replaces the earlier merge's output.
  EXPECT_EQ(Decobench("merge --in " + sharded.string()).exit_code, 0);
}

TEST(ShardCommandTest, IncompleteMissingAndMixedShardsAreRefused) {
  const fs::path dir = FreshDir("eval_refused");
  const std::string alone =
      "eval --policy oracle --deco off --tasks open_drawer --episodes 2 "
      "--seeds 1 --first-seed 1000 --workers 1 --out " +
      dir.string();
  ASSERT_EQ(Decobench(alone + " --shard 0/2").exit_code, 0);
  CliRun r = Decobench("merge --in " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("shards missing: shard-1-of-2"));

  // Shard 1 run with another configuration (a task file changed between the runs).
  const fs::path tasks = dir.parent_path() / ("shard_tasks_" + std::to_string(getpid()));
  fs::remove_all(tasks);
  fs::copy(decobench::kTaskDir, tasks, fs::copy_options::recursive);
  const std::string with_tasks = alone + " --tasks-dir " + tasks.string();
  const fs::path mixed = FreshDir("eval_mixed");
  const std::string mixed_cmd =
      "eval --policy oracle --deco off --tasks open_drawer --episodes 2 "
      "--seeds 1 --first-seed 1000 --workers 1 --tasks-dir " +
      tasks.string() + " --out " + mixed.string();
  ASSERT_EQ(Decobench(mixed_cmd + " --shard 0/2").exit_code, 0);
  std::ofstream(tasks / "atomic" / "close_drawer.yaml", std::ios::app) << "\n# edited\n";
  ASSERT_EQ(Decobench(mixed_cmd + " --shard 1/2").exit_code, 0);
  r = Decobench("merge --in " + mixed.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("another configuration"));
  EXPECT_THAT(r.output, HasSubstr("task-files"));
  EXPECT_FALSE(fs::exists(mixed / "episodes.jsonl"));

  // Shard 1 of a different command (more episodes).
  const fs::path other = dir.parent_path() / (dir.filename().string() + "_other");
  fs::remove_all(other);
  ASSERT_EQ(Decobench(alone + " --shard 1/2").exit_code, 0);
  const std::string more =
      "eval --policy oracle --deco off --tasks open_drawer --episodes 3 "
      "--seeds 1 --first-seed 1000 --workers 1 --out " +
      other.string();
  ASSERT_EQ(Decobench(more + " --shard 1/2").exit_code, 0);
  fs::remove_all(dir / "shard-1-of-2");
  fs::rename(other / "shard-1-of-2", dir / "shard-1-of-2");
  r = Decobench("merge --in " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("run the same command"));
  EXPECT_THAT(r.output, HasSubstr("--episodes 3"));

  // An incomplete shard (its last record lost) is named; re-running it resumes; then it merges.
  fs::remove_all(dir / "shard-1-of-2");
  ASSERT_EQ(Decobench(alone + " --shard 1/2").exit_code, 0);
  const fs::path log = dir / "shard-1-of-2" / "episodes.jsonl";
  std::string text = ReadFile(log);
  text = text.substr(0, text.rfind('\n', text.size() - 2) + 1);  // drop the last line
  std::ofstream(log, std::ios::trunc) << text;
  r = Decobench("merge --in " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("shard-1-of-2 (0 of 1 episodes)"));
  EXPECT_THAT(r.output, HasSubstr("--allow-incomplete"));
  r = Decobench(alone + " --shard 1/2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ran 1 episodes"));
  r = Decobench("merge --in " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;

  // A folder holding another run's log is never overwritten by a merge.
  const fs::path taken = FreshDir("eval_taken");
  ASSERT_EQ(Decobench("eval --policy oracle --deco off --tasks open_drawer --episodes 1 --seeds 1 "
                      "--workers 1 --out " +
                      taken.string() + " --tables " + (taken / "t").string())
                .exit_code,
            0);
  const std::string before = ReadFile(taken / "episodes.jsonl");
  r = Decobench("merge --in " + dir.string() + " --out " + taken.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("no merge wrote"));
  EXPECT_EQ(ReadFile(taken / "episodes.jsonl"), before);
}

TEST(ShardCommandTest, BadShardSpecsAreRefusedBeforeAnyWork) {
  const fs::path dir = FreshDir("bad_spec");
  for (const char* spec : {"3/2", "0/0", "2/2", "one/two", "1"}) {
    for (const std::string command :
         {"eval --policy oracle --tasks open_drawer --episodes 1 --seeds 1 --out " + dir.string(),
          "generate --task open_drawer --images none --episodes 1 --out " + dir.string()}) {
      const CliRun r = Decobench(command + " --shard " + spec);
      EXPECT_EQ(r.exit_code, 1) << command << " --shard " << spec;
      EXPECT_THAT(r.output, HasSubstr("--shard '" + std::string(spec) + "'"));
    }
  }
  EXPECT_FALSE(fs::exists(dir));
  const CliRun check = Decobench("generate --task open_drawer --check --episodes 1 --shard 0/2");
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_THAT(check.output, HasSubstr("--shard with --check"));
}

const char* kGenerate =
    "generate --task open_drawer,close_drawer --images none --seed 5 --episodes 3 ";

TEST(ShardCommandTest, GenerateShardsMergeIntoTheEpisodesOfOneProcess) {
  const fs::path one = FreshDir("gen_one"), sharded = FreshDir("gen_sharded");
  ASSERT_EQ(Decobench(std::string(kGenerate) + "--out " + one.string()).exit_code, 0);
  // Shard 0 on two workers, killed after its first episode (as a node failure would), then
  // re-submitted: it resumes.
  CliRun r = Decobench(std::string(kGenerate) + "--workers 2 --shard 0/2 --out " + sharded.string(),
                       "DECOBENCH_GENERATE_CRASH_AFTER=0");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  r = Decobench(std::string(kGenerate) + "--shard 0/2 --out " + sharded.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("resumed"));
  r = Decobench("merge --in " + sharded.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("shards missing: shard-1-of-2"));
  ASSERT_EQ(Decobench(std::string(kGenerate) + "--shard 1/2 --out " + sharded.string()).exit_code,
            0);
  r = Decobench("merge --in " + sharded.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* task : {"open_drawer", "close_drawer"}) {
    decobench::dataset::DatasetReader a(one / (std::string(task) + ".hdf5"));
    decobench::dataset::DatasetReader b(sharded / (std::string(task) + ".hdf5"));
    ASSERT_EQ(b.EpisodeIndices(), (std::vector<int>{0, 1, 2})) << task;
    EXPECT_EQ(decobench::dataset::LayoutDifference(a.info(), b.info()), "");
    // The same command but for --out (the folder the user gave, not the shard's) and --shard.
    std::string command = b.info().created_by;
    command.replace(command.find(sharded.string()), sharded.string().size(), one.string());
    EXPECT_EQ(command, a.info().created_by);
    EXPECT_THAT(b.info().created_by, Not(HasSubstr("--shard")));
    for (int k : a.EpisodeIndices()) {
      EXPECT_TRUE(a.ReadEpisode(k) == b.ReadEpisode(k)) << task << " episode " << k << " differs";
    }
  }
  // Each shard made only its own episodes: item i of (task, episode) goes to shard i mod 2.
  decobench::dataset::DatasetReader s1(sharded / "shard-1-of-2" / "open_drawer.hdf5");
  EXPECT_EQ(s1.EpisodeIndices(), (std::vector<int>{1}));
  decobench::dataset::DatasetReader s1c(sharded / "shard-1-of-2" / "close_drawer.hdf5");
  EXPECT_EQ(s1c.EpisodeIndices(), (std::vector<int>{0, 2}));
}

}  // namespace
