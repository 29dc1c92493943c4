// Task files are bounded: every number within its documented range, at most 1 MiB, nested at
// most kMaxTaskNesting deep, no anchors or aliases, and loading time linear in the size
// (docs/tasks.md, "Limits").
#include <decobench/task/strict_yaml.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace decobench::task {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A valid atomic task; `fixture` and `success` replace its lines 14 and 17 when given.
std::string Task(const std::string& fixture = "", const std::string& success = "",
                 const std::string& extra = "") {
  return fmt::format(
      "# A task for the limits tests.\n"
      "id: minimal_task\n"
      "kind: atomic\n"
      "domain: drawer\n"
      "scene: drawer\n"
      "skill: open_drawer\n"
      "variations:\n"
      "  - {{name: bottom, o: bottom}}\n"
      "  - {{name: top, o: top}}\n"
      "instructions:\n"
      "  - \"open the {{o}} drawer\"\n"
      "initial_state:\n"
      "  fixtures:\n"
      "{}\n"
      "  park: [block_a, block_b, jello]\n"
      "success:\n"
      "{}\n{}",
      fixture.empty() ? "    - {body: chest, x: [0.42, 0.48], y: [-0.08, 0.08], yaw: [2.7, 3.5]}"
                      : fixture,
      success.empty() ? "  - {predicate: joint_above, joint: \"drawer_{o}_joint\", value: 0.15}"
                      : success,
      extra);
}

TEST(TaskLimitsTest, TheBaseTaskLoads) {
  EXPECT_NO_THROW(TaskRegistry::LoadText(Task(), "minimal_task.yaml"));
}

TEST(TaskLimitsTest, EveryOutOfRangeNumberNamesFileLineFieldAndRange) {
  struct Case {
    std::string fixture, success;
    int line;
    std::string field, range;
  };
  const std::string joint = "  - {predicate: joint_above, joint: \"drawer_{o}_joint\", value: ";
  const Case cases[] = {
      {"    - {body: chest, x: [0.46, 1e308], y: 0}", "", 14, "initial_state.fixtures[0].x[1]",
       "-2 to 2"},
      {"    - {body: chest, x: -1e9, y: 0}", "", 14, "initial_state.fixtures[0].x", "-2 to 2"},
      {"    - {body: chest, x: 0.45, y: [3, 4]}", "", 14, "initial_state.fixtures[0].y[0]",
       "-2 to 2"},
      {"    - {body: chest, x: 0.45, y: 0, yaw: [0, 100]}", "", 14,
       "initial_state.fixtures[0].yaw[1]", "radians"},
      {"", joint + "1e308}", 17, "success[0].value", "-10 to 10"},
      {"", joint + "-1e9}", 17, "success[0].value", "-10 to 10"},
      {"", joint + ".inf}", 17, "success[0].value", "finite"},
      {"", joint + ".nan}", 17, "success[0].value", "finite"},
  };
  for (const Case& c : cases) {
    try {
      TaskRegistry::LoadText(Task(c.fixture, c.success), "minimal_task.yaml");
      FAIL() << c.fixture << c.success << " was accepted";
    } catch (const TaskSpecError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("minimal_task.yaml:" + std::to_string(c.line) + ":"));
      EXPECT_THAT(e.what(), HasSubstr(c.range)) << e.what();
    }
  }
}

TEST(TaskLimitsTest, AliasesDeepNestingAndHugeFilesAreRefusedBeforeParsing) {
  struct Case {
    std::string text, problem;
  };
  const Case cases[] = {
      {Task("", "", "description: &d text\nnotes: *d\n"), "anchors (&name) are not allowed"},
      {Task("", "", "description: " + std::string(20, '[') + "1" + std::string(20, ']') + "\n"),
       fmt::format("nested more than {} deep", kMaxTaskNesting)},
      {Task("", "", "# " + std::string(kMaxTaskFileBytes, 'x') + "\n"),
       fmt::format("a task file is at most {} bytes", kMaxTaskFileBytes)},
  };
  for (const Case& c : cases) {
    try {
      TaskRegistry::LoadText(c.text, "minimal_task.yaml");
      FAIL() << c.problem;
    } catch (const TaskSpecError& e) {
      EXPECT_THAT(e.what(), HasSubstr("minimal_task.yaml")) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(c.problem)) << e.what();
    }
  }
  // A file too large is refused from its size, before it is read.
  const fs::path dir = fs::temp_directory_path() / "decobench_task_limits";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path big = dir / "minimal_task.yaml";
  std::ofstream(big) << std::string(100 * kMaxTaskFileBytes, '#');
  try {
    TaskRegistry::LoadFile(big);
    FAIL() << "a 100 MiB task file was accepted";
  } catch (const TaskSpecError& e) {
    EXPECT_THAT(e.what(), HasSubstr(fmt::format("has {} bytes", 100 * kMaxTaskFileBytes)));
  }
}

// A valid task whose text grows with `variations`.
std::string Grown(int variations) {
  std::string list;
  for (int v = 0; v < variations; ++v) {
    list += fmt::format("  - {{name: v{}, o: {}, k: \"{}\"}}\n", v, v % 2 ? "top" : "bottom", v);
  }
  std::string text = Task();
  const std::string first = "  - {name: bottom, o: bottom}\n  - {name: top, o: top}\n";
  text.replace(text.find(first), first.size(), list);
  return text;
}

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// The least CPU time of a few loads: the work itself, without the machine's noise.
double LoadSeconds(const std::string& text) {
  double best = 1e9;
  for (int i = 0; i < 5; ++i) {
    const double t0 = CpuSeconds();
    const TaskSpec spec = TaskRegistry::LoadText(text, "minimal_task.yaml");
    best = std::min(best, CpuSeconds() - t0);
    EXPECT_GT(spec.num_variations(), 0);
  }
  return best;
}

TEST(TaskLimitsTest, LoadingTimeIsLinearInTheFileSize) {
  const std::string small = Grown(2500), large = Grown(10000);
  ASSERT_LT(large.size(), kMaxTaskFileBytes);
  ASSERT_GT(large.size(), 3.8 * small.size());
  const double ratio = LoadSeconds(large) / LoadSeconds(small);
  std::cout << "CPU time of 4x the text: " << ratio << "x\n";
  // Linear work gives about 4; quadratic work would give about 16.
  EXPECT_LT(ratio, 8.0) << "4x the text took " << ratio << "x the CPU time";
}

}  // namespace
}  // namespace decobench::task
