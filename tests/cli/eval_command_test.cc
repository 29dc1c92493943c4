// The `decobench eval` command end to end, run as a separate process: every record remembers the
// command that wrote it, and the tables and figure state those commands.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.h"

namespace {

namespace fs = std::filesystem;
using decobench::test::CliRun;
using decobench::test::Decobench;
using decobench::test::ReadFile;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(EvalCommandTest, TablesStateEveryCommandThatWroteTheLog) {
  const fs::path dir = fs::path(testing::TempDir()) / "eval_cli_commands";
  fs::remove_all(dir);
  const std::string common = "eval --policy oracle --deco on --tasks open_drawer --episodes 1 "
                             "--seeds 1 --workers 1 --out " + dir.string() +
                             " --tables " + (dir / "t").string();
  const CliRun k0 = Decobench(common + " --chaining-poses 0 --variant K=0");
  ASSERT_EQ(k0.exit_code, 0) << k0.output;
  const CliRun k6 = Decobench(common + " --chaining-poses 6 --variant K=6");
  ASSERT_EQ(k6.exit_code, 0) << k6.output;
  // Running a command again (a resume) does not list it twice.
  ASSERT_EQ(Decobench(common + " --chaining-poses 0 --variant K=0").exit_code, 0);

  // The tables state the commands of their records, each once.
  const std::string md = ReadFile(dir / "t_atomic.md");
  const std::string produced = md.substr(0, md.find("`. "));
  EXPECT_EQ(produced.find("--variant K=0"), produced.rfind("--variant K=0")) << produced;
  EXPECT_THAT(md, HasSubstr("--variant K=0 && decobench eval"));
  EXPECT_THAT(md, HasSubstr("--variant K=6`"));
  EXPECT_THAT(md, HasSubstr("oracle + DeCo (K=0)"));
  EXPECT_THAT(md, HasSubstr("oracle + DeCo (K=6)"));
  const std::string svg = ReadFile(dir / "t_atomic.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("oracle + DeCo (K=6)"));
  EXPECT_THAT(k6.output, HasSubstr("t_atomic.svg"));

  // Rebuilding the tables states the log's commands, not the rebuilding one.
  fs::remove(dir / "t_atomic.md");
  const CliRun rebuilt =
      Decobench("eval --tables-only --out " + dir.string() + " --tables " + (dir / "t").string());
  ASSERT_EQ(rebuilt.exit_code, 0) << rebuilt.output;
  const std::string again = ReadFile(dir / "t_atomic.md");
  EXPECT_THAT(again, HasSubstr("--variant K=0 && decobench eval"));
  EXPECT_THAT(again, Not(HasSubstr("--deco both")));
}

// --facts: perceived by default, ground-truth on request; each episode records its facts, the two
// are separate columns (and separate episodes of the log), and the tables name them.
TEST(EvalCommandTest, FactsOptionIsRecordedPerEpisodeAndNamedInTheTables) {
  const fs::path dir = fs::path(testing::TempDir()) / "eval_cli_facts";
  fs::remove_all(dir);
  const std::string common = "eval --policy oracle --deco on --tasks open_drawer --episodes 1 "
                             "--seeds 1 --workers 1 --chaining-poses 0 --out " + dir.string() +
                             " --tables " + (dir / "t").string();
  const CliRun perceived = Decobench(common);
  ASSERT_EQ(perceived.exit_code, 0) << perceived.output;
  const CliRun truth = Decobench(common + " --facts ground-truth");
  ASSERT_EQ(truth.exit_code, 0) << truth.output;
  const std::string log = ReadFile(dir / "episodes.jsonl");
  EXPECT_THAT(log, HasSubstr("\"facts\":\"perceived\""));
  EXPECT_THAT(log, HasSubstr("\"facts\":\"ground-truth\""));
  const std::string md = ReadFile(dir / "t_atomic.md");
  EXPECT_THAT(md, HasSubstr("DeCo's scene facts: "));
  EXPECT_THAT(md, HasSubstr("perceived from the observation"));
  EXPECT_THAT(md, HasSubstr("ground truth read from the simulator"));
  EXPECT_THAT(md, HasSubstr("oracle + DeCo [ground-truth facts]"));
  EXPECT_THAT(md, HasSubstr("--facts ground-truth"));
  const CliRun bad = Decobench(common + " --facts oracle");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.output, HasSubstr("--facts"));
}

TEST(EvalCommandTest, AnUnknownTaskIsAClearErrorAndWritesNothing) {
  const fs::path dir = fs::path(testing::TempDir()) / "eval_cli_unknown";
  fs::remove_all(dir);
  const CliRun r = Decobench("eval --tasks open_the_pod_bay_doors --episodes 1 --seeds 1 --out " +
                             dir.string() + " --tables " + (dir / "t").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("open_the_pod_bay_doors"));
  EXPECT_THAT(r.output, HasSubstr("decobench tasks"));
  EXPECT_FALSE(fs::exists(dir / "episodes.jsonl"));
  EXPECT_FALSE(fs::exists(dir / "commands.txt")) << "a failed command is not one that wrote the log";
}

}  // namespace
