// The `decobench render` command end to end, run as a separate process like a user would.
#include <gtest/gtest.h>

#include "cli_run.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

using decobench::test::CliRun;
using decobench::test::Decobench;

using decobench::test::FreshDir;

TEST(RenderCommandTest, WritesEveryCameraChannel) {
  auto dir = FreshDir("render_ok");
  CliRun r = Decobench("render --scene workspace --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* cam : {"front", "left_shoulder", "right_shoulder", "wrist"}) {
    for (const char* kind : {"rgb", "depth", "mask"}) {
      auto file = dir / (std::string(cam) + "_" + kind + ".png");
      EXPECT_TRUE(std::filesystem::exists(file)) << file;
      EXPECT_GT(std::filesystem::file_size(file), 100u) << file;
    }
  }
}

TEST(RenderCommandTest, UnknownSceneFailsListingShippedScenes) {
  CliRun r = Decobench("render --scene no_such_scene --out " + FreshDir("render_bad_scene").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no_such_scene"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("workspace"), std::string::npos) << r.output;
}

TEST(RenderCommandTest, MalformedSceneFileNamesFileAndProblem) {
  auto file = std::filesystem::path(testing::TempDir()) / "broken_scene.xml";
  std::ofstream(file) << "<mujoco><worldbody><geom type='box' size='1 1 1'></worldbody></mujoco>";
  CliRun r = Decobench("render --scene " + file.string() + " --out " + FreshDir("render_broken").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Segmentation fault"), std::string::npos);
}

TEST(RenderCommandTest, UnknownCameraFailsBeforeWritingAnything) {
  auto dir = FreshDir("render_bad_camera");
  CliRun r = Decobench("render --scene workspace --cameras front,bogus --out " + dir.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("bogus"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("left_shoulder"), std::string::npos) << "should list the cameras: " << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "front_rgb.png"));
}

TEST(RenderCommandTest, MissingRequiredOptionIsAUsageError) {
  CliRun r = Decobench("render --scene workspace");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RenderCommandTest, TaskInitialStateDependsOnSeedOnly) {
  auto render = [](const std::string& name, const std::string& args) {
    auto dir = FreshDir(name);
    CliRun r = Decobench("render --task open_drawer " + args + " --cameras front --out " + dir.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return ReadFile(dir / "front_rgb.png");
  };
  const std::string a = render("task_a", "--variation 1 --seed 3");
  const std::string again = render("task_a_again", "--variation 1 --seed 3");
  const std::string b = render("task_b", "--variation 1 --seed 4");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, again) << "the same seed must render the same initial state";
  EXPECT_NE(a, b) << "another seed must move the chest";
}

TEST(RenderCommandTest, TaskErrorsNameTheProblem) {
  CliRun bad_variation = Decobench("render --task open_drawer --variation 7 --out " +
                                   FreshDir("task_bad_variation").string());
  EXPECT_NE(bad_variation.exit_code, 0);
  EXPECT_NE(bad_variation.output.find("variations 0..2"), std::string::npos) << bad_variation.output;
  CliRun unknown = Decobench("render --task no_such_task --out " + FreshDir("task_unknown").string());
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.output.find("no_such_task"), std::string::npos) << unknown.output;
  CliRun both = Decobench("render --task open_drawer --scene drawer --out " + FreshDir("task_both").string());
  EXPECT_NE(both.exit_code, 0);
  CliRun neither = Decobench("render --out " + FreshDir("task_neither").string());
  EXPECT_NE(neither.exit_code, 0);
  EXPECT_NE(neither.output.find("--scene"), std::string::npos) << neither.output;
}

}  // namespace
