// Every numeric option of every subcommand has a documented range, checked when parsed, with a
// message naming the option and the range (docs/cli_ranges.md).
#include <decobench/cli/bounded_option.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_run.h"

namespace decobench::cli {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::Decobench;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(CheckBoundedTest, RefusesWhatIsOutsideOrNotANumber) {
  const Bounds seeds{0, 1e12, true, ""};
  const Bounds rate{0.1, 500, false, "Hz"};
  struct Case {
    std::string text;
    const Bounds* bounds;
    bool ok;
  };
  const Case cases[] = {
      {"0", &seeds, true},    {"1000000000000", &seeds, true},
      {"-5", &seeds, false},  {"18446744073709551615", &seeds, false},
      {"1e3", &seeds, false}, {"3.5", &seeds, false},
      {"", &seeds, false},    {"12abc", &seeds, false},
      {"20", &rate, true},    {"500", &rate, true},
      {"1e9", &rate, false},  {"0", &rate, false},
      {"nan", &rate, false},  {"inf", &rate, false},
      {"-inf", &rate, false}, {"1e400", &rate, false},
      {"20Hz", &rate, false},
  };
  for (const Case& c : cases) {
    const std::string why = CheckBounded(c.text, *c.bounds);
    EXPECT_EQ(why.empty(), c.ok) << "'" << c.text << "': " << why;
    if (!c.ok) EXPECT_THAT(why, HasSubstr(DescribeBounds(*c.bounds))) << c.text;
  }
  EXPECT_EQ(DescribeBounds(rate), "a number from 0.1 to 500 Hz");
  EXPECT_EQ(DescribeBounds(seeds), "an integer from 0 to 1000000000000");
}

// Each bad value is refused before any work, naming the option, the value and the range.
TEST(BoundedOptionsTest, EveryBadNumberOfEverySubcommandIsAClearError) {
  const fs::path dir = fs::temp_directory_path() / "decobench_bounded_options";
  fs::remove_all(dir);
  const std::string out = " --out " + (dir / "out").string();
  const std::string eval1 =
      "eval --tasks open_drawer --episodes 1 --tables " + (dir / "t").string() + out;
  const std::string eval = eval1 + " --seeds 1";
  struct Case {
    std::string args;
    std::string option;
    std::string range;  // part of the message stating the allowed values
  };
  const Case cases[] = {
      {eval + " --chaining-poses 1000000000", "--chaining-poses", "from 0 to 32"},
      {eval + " --replan 1000000", "--replan", "from 0 to 10"},
      {eval1 + " --first-seed 18446744073709551615 --seeds 2", "--first-seed", "from 0 to"},
      {eval + " --first-seed -1", "--first-seed", "from 0 to"},
      {eval + " --episodes 0", "--episodes", "from 1 to 10000"},
      {eval1 + " --seeds 100000", "--seeds", "from 1 to 1000"},
      {eval + " --skill-budget 0", "--skill-budget", "from 1 to 200"},
      {eval + " --workers -2", "--workers", "from 0 to 256"},
      {eval + " --frames-episodes nan", "--frames-episodes", "an integer"},
      {eval + " --planner gpt9 --deco off", "--planner", "symbolic"},
      {"generate --task open_drawer --seed -5" + out, "--seed", "from 0 to"},
      {"generate --task open_drawer --rate 1e9" + out, "--rate", "from 0.1 to 500 Hz"},
      {"generate --task open_drawer --rate nan" + out, "--rate", "from 0.1 to 500 Hz"},
      {"generate --task open_drawer --width 0" + out, "--width", "from 16 to 2048"},
      {"generate --task open_drawer --height 100000" + out, "--height", "from 16 to 2048"},
      {"generate --task open_drawer --episodes -1" + out, "--episodes", "from 1 to"},
      {"generate --task open_drawer --compression 10" + out, "--compression", "from 0 to 9"},
      {"generate --task open_drawer --workers 100000" + out, "--workers", "from 0 to 256"},
      {"generate --task open_drawer --images some" + out, "--images", "keyframes"},
      {"decompose --in " + dir.string() + " --stop-velocity 0" + out, "--stop-velocity", "rad/s"},
      {"decompose --in " + dir.string() + " --stop-buffer -4" + out, "--stop-buffer",
       "from 0 to 1000"},
      {"decompose --in " + dir.string() + " --min-gripper-run 1e9" + out, "--min-gripper-run",
       "from 0 to 1000"},
      {"replay --in " + dir.string() + " --episodes 0", "--episodes", "from 1 to"},
      {"train --data " + dir.string() + " --out " + (dir / "m.json").string() +
           " --max-episodes -3",
       "--max-episodes", "from 0 to"},
      {"render --task open_drawer --seed -1" + out, "--seed", "from 0 to"},
      {"render --task open_drawer --variation -1" + out, "--variation", "from 0 to"},
      {"render --scene drawer --width 1e9" + out, "--width", "from 16 to 4096"},
      {"render --scene drawer --settle-steps 1000000000" + out, "--settle-steps",
       "from 0 to 100000"},
  };
  for (const Case& c : cases) {
    const CliRun r = Decobench(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.option)) << c.args;
    EXPECT_THAT(r.output, HasSubstr(c.range)) << c.args;
    EXPECT_THAT(r.output, Not(HasSubstr("1.79769"))) << c.args;  // CLI11's own range text
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "episodes.jsonl"));  // nothing was run
}

TEST(BoundedOptionsTest, HelpStatesTheRanges) {
  const CliRun r = Decobench("eval --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("an integer from 0 to 32 poses"));
  EXPECT_THAT(Decobench("generate --help").output, HasSubstr("a number from 0.1 to 500 Hz"));
}

TEST(BoundedOptionsTest, TablesOnlyWithoutALogIsAnError) {
  const fs::path dir = fs::temp_directory_path() / "decobench_tables_only_nothing";
  fs::remove_all(dir);
  const CliRun r =
      Decobench("eval --tables-only --out " + dir.string() + " --tables " + (dir / "t").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no episode log " + (dir / "episodes.jsonl").string()));
  EXPECT_FALSE(fs::exists(dir / "t_atomic.md"));
}

}  // namespace
}  // namespace decobench::cli
