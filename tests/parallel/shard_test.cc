// Sharding's partition rule and its command-line spelling.
#include <decobench/parallel/shard.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace decobench::parallel {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(ShardTest, EveryItemBelongsToExactlyOneShard) {
  for (int count : {1, 2, 3, 7}) {
    for (long long item = 0; item < 50; ++item) {
      int owners = 0;
      for (int index = 0; index < count; ++index) owners += Shard{index, count}.Owns(item);
      EXPECT_EQ(owners, 1) << "item " << item << " of " << count << " shards";
    }
  }
  EXPECT_FALSE(Shard{}.active());
  EXPECT_TRUE(Shard{}.Owns(12345));  // not sharded: everything
}

TEST(ShardTest, ParsesAndSpellsIOfN) {
  EXPECT_EQ(ParseShard("0/2"), (Shard{0, 2}));
  EXPECT_EQ(ParseShard("3/4"), (Shard{3, 4}));
  EXPECT_EQ(ParseShard("0/1"), (Shard{0, 1}));
  EXPECT_EQ((Shard{1, 3}).Spec(), "1/3");
  EXPECT_EQ((Shard{1, 3}).FolderName(), "shard-1-of-3");
}

// Each bad spelling is refused with the reason and the form to use.
TEST(ShardTest, BadSpecsNameTheProblemAndTheFix) {
  const std::pair<const char*, const char*> cases[] = {{"3/2", "below the number of shards"},
                                                       {"2/2", "below the number of shards"},
                                                       {"0/0", "between 1 and"},
                                                       {"1", "not of the form I/N"},
                                                       {"a/b", "whole numbers"},
                                                       {"-1/2", "whole numbers"},
                                                       {"1/", "whole numbers"},
                                                       {"/2", "whole numbers"},
                                                       {"0/2/3", "whole numbers"},
                                                       {"0/1000001", "between 1 and"},
                                                       {" 0/2", "whole numbers"},
                                                       {"0x1/2", "whole numbers"}};
  for (const auto& [spec, why] : cases) {
    try {
      ParseShard(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(why)) << spec;
      EXPECT_THAT(e.what(), HasSubstr("--shard")) << spec;
      EXPECT_THAT(e.what(), HasSubstr("SLURM_ARRAY_TASK_ID")) << spec;
    }
  }
}

TEST(ShardTest, FolderNamesParseOnlyInTheirOwnSpelling) {
  Shard s;
  EXPECT_TRUE(ParseShardFolderName("shard-1-of-3", s));
  EXPECT_EQ(s, (Shard{1, 3}));
  for (const char* name : {"shard-3-of-3", "shard-01-of-3", "shard-1-of-", "shards-1-of-3",
                           "shard-1-of-3x", "shard--1-of-3"}) {
    EXPECT_FALSE(ParseShardFolderName(name, s)) << name;
  }
}

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / (name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ShardTest, ShardFoldersAreACompleteSetOfOnePartition) {
  const fs::path dir = Fresh("shard_folders");
  EXPECT_THROW(
      {
        try {
          ShardFolders(dir);
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("holds no shard folders"));
          throw;
        }
      },
      std::runtime_error);
  fs::create_directories(dir / "shard-0-of-3");
  fs::create_directories(dir / "shard-2-of-3");
  fs::create_directories(dir / "unrelated");
  try {
    ShardFolders(dir);
    ADD_FAILURE() << "a missing shard was not reported";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shards missing: shard-1-of-3"));
  }
  fs::create_directories(dir / "shard-1-of-3");
  const std::vector<fs::path> folders = ShardFolders(dir);
  ASSERT_EQ(folders.size(), 3u);
  EXPECT_EQ(folders[1].filename(), "shard-1-of-3");
  fs::create_directories(dir / "shard-0-of-2");
  try {
    ShardFolders(dir);
    ADD_FAILURE() << "two partitions were mixed";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("different partitions"));
  }
  EXPECT_THROW(ShardFolders(dir / "absent"), std::runtime_error);
}

}  // namespace
}  // namespace decobench::parallel
