// `decobench decompose` and `decobench replay` end to end, run as separate processes like a user
// would: a generated demonstration is decomposed, replayed and reported; bad inputs fail with
// messages that name the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_run.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using decobench::test::CliRun;
using decobench::test::Decobench;
using decobench::test::ReadFile;

fs::path Dir(const std::string& name) { return fs::path(testing::TempDir()) / "decompose_cli" / name; }

// Each test process (ctest runs tests in parallel) works in its own folder.
fs::path Fresh(const std::string& name) {
  fs::remove_all(Dir(name));
  fs::create_directories(Dir(name));
  return Dir(name);
}

TEST(DecomposeCommandTest, DecomposesReplaysAndReportsAtBothGranularities) {
  const fs::path root = Fresh("run");
  auto In = [&](const std::string& name) { return root / name; };
  const CliRun g = Decobench("generate --task put_item_in_drawer --episodes 1 --images none --out " +
                             In("demos").string());
  ASSERT_EQ(g.exit_code, 0) << g.output;
  const CliRun d = Decobench("decompose --in " + In("demos").string() + " --out " + In("atomic").string() +
                             " --report " + In("decompose.md").string() + " --strict");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_THAT(d.output, HasSubstr("| put_item_in_drawer | 1 | 0 | 2 | 2 | 100.0 |"));
  EXPECT_THAT(d.output, HasSubstr("| open_drawer | 1 | open_drawer.hdf5 |"));
  EXPECT_THAT(d.output, HasSubstr("| put_in_opened_drawer | 1 | put_in_opened_drawer.hdf5 |"));
  EXPECT_TRUE(fs::exists(In("atomic") / "instruction_library.json"));
  EXPECT_FALSE(fs::exists(In("atomic") / "open_drawer")) << "the staging folder is cleaned up";
  EXPECT_THAT(ReadFile(In("decompose.md")), HasSubstr("2 validated (100.0 %)"));
  EXPECT_THAT(ReadFile(In("atomic") / "instruction_library.json"), HasSubstr("\"open the bottom drawer\""));

  const CliRun r =
      Decobench("replay --in " + In("atomic").string() + " --report " + In("replay.md").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("| open_drawer | 1 | 1 | 100.0 % |"));
  EXPECT_THAT(r.output, HasSubstr("| put_in_opened_drawer | 1 | 1 | 100.0 % |"));
  EXPECT_THAT(ReadFile(In("replay.md")), HasSubstr("Overall: 2/2"));

  const CliRun one = Decobench("replay --in " + In("atomic").string() + " --task open_drawer --episodes 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_THAT(one.output, HasSubstr("Overall: 1/1"));
  EXPECT_THAT(one.output, Not(HasSubstr("put_in_opened_drawer")));

  const CliRun h = Decobench("decompose --granularity half --in " + In("demos").string() + " --out " +
                             In("half").string());
  ASSERT_EQ(h.exit_code, 0) << h.output;
  for (const char* t : {"open_drawer_half1", "open_drawer_half2", "put_in_opened_drawer_half1",
                        "put_in_opened_drawer_half2"}) {
    EXPECT_TRUE(fs::exists(In("half") / (std::string(t) + ".hdf5"))) << t;
  }
  EXPECT_THAT(ReadFile(In("half") / "instruction_library.json"), HasSubstr("\"grasp the bottom drawer handle\""));
}

TEST(DecomposeCommandTest, MissingInputFailsNamingIt) {
  Fresh("missing");
  const CliRun d =
      Decobench("decompose --in " + Dir("nowhere").string() + " --out " + Dir("missing").string());
  EXPECT_NE(d.exit_code, 0);
  EXPECT_THAT(d.output, HasSubstr(Dir("nowhere").string()));
  EXPECT_THAT(d.output, HasSubstr("no such file or directory"));
}

TEST(DecomposeCommandTest, CorruptInputFailsNamingTheFile) {
  Fresh("corrupt");
  std::ofstream(Dir("corrupt") / "put_item_in_drawer.hdf5") << "this is not HDF5";
  const CliRun d =
      Decobench("decompose --in " + Dir("corrupt").string() + " --out " + Dir("corrupt_out").string());
  EXPECT_NE(d.exit_code, 0);
  EXPECT_THAT(d.output, HasSubstr((Dir("corrupt") / "put_item_in_drawer.hdf5").string()));
  EXPECT_THAT(d.output, Not(HasSubstr("Segmentation fault")));
}

TEST(DecomposeCommandTest, BadGranularityAndUnknownReplayTaskAreRefused) {
  Fresh("refused");
  std::ofstream(Dir("refused") / "put_item_in_drawer.hdf5") << "a dataset name is enough here";
  const CliRun g = Decobench("decompose --granularity third --in " + Dir("refused").string() + " --out " +
                             Dir("refused_out").string());
  EXPECT_NE(g.exit_code, 0);
  EXPECT_THAT(g.output, HasSubstr("third"));
  const CliRun r = Decobench("replay --in " + Dir("refused").string() + " --task no_such_task");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("no_such_task"));
  EXPECT_THAT(r.output, HasSubstr("put_item_in_drawer"));  // lists what is there
}

}  // namespace
