// Rollout videos of evaluation episodes: a recorded episode decoded back and compared with
// frames rendered the same way, the same episode records with and without a video, and a missing
// ffmpeg named before anything runs.
#include <decobench/config.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/eval/evaluator.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/render/episode_video.h>
#include <decobench/render/renderer.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/shipped.h"
#include "../support/video_decode.h"

namespace decobench::eval {
namespace {

using render::ComposeVideoFrame;
using render::VideoCameras;
using render::VideoOptions;
using render::VideoOverlay;

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }
const deco::InstructionLibrary& Library() { return test::ShippedLibrary(); }

// Renders `sim` the way the video does and composes it with `overlay`.
std::vector<std::uint8_t> RenderLikeTheVideo(const sim::Simulation& sim,
                                             const VideoOverlay& overlay) {
  render::Renderer renderer(sim.model_ptr());
  const std::vector<render::CameraFrame> images =
      renderer.RenderAll(sim.d(), VideoCameras(128), render::Channels{true, false, false});
  int width = 0, height = 0;
  return ComposeVideoFrame(images, overlay, width, height);
}

EpisodeRecord WithoutWallTimes(EpisodeRecord r) {
  r.wall_seconds = 0;
  for (SkillOutcome& s : r.skills) s.wall_seconds = 0;
  return r;
}

TEST(VideoTest, RecordedEpisodeDecodesToTheRenderedFramesAndChangesNoRecord) {
  const auto path = std::filesystem::path(testing::TempDir()) / "episode_video" / "ep.mp4";
  std::filesystem::remove_all(path.parent_path());
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  const std::string instruction = spec.Instructions(0).front();
  deco::SymbolicPlanner planner;
  RunnerOptions options;
  options.deco = true;
  EpisodeRunner runner(Registry(), spec, Library(),
                       MakePolicyFactory("oracle", Registry(), Library()), &planner, options);
  const EpisodeRecord plain = runner.Run(0, 7, instruction);
  ASSERT_TRUE(plain.success) << plain.failure_reason;
  runner.SetVideo(path);
  const EpisodeRecord filmed = runner.Run(0, 7, instruction);
  EXPECT_EQ(WithoutWallTimes(filmed), WithoutWallTimes(plain));
  runner.SetVideo({});

  // 10 Hz of simulated time from the episode's start, plus one second holding the verdict.
  const VideoOptions video;
  const int expected =
      test::ExpectedVideoFrames(filmed.sim_seconds, video.rate_hz, video.verdict_seconds);
  const test::ProbedVideo probed = test::ProbeVideo(path);
  EXPECT_EQ(probed.codec, "h264");
  EXPECT_EQ(probed.width, 256);
  EXPECT_EQ(probed.height % 2, 0);
  EXPECT_EQ(probed.frames, expected);
  const auto frames = test::DecodeVideo(path, probed.width, probed.height);
  ASSERT_EQ(static_cast<int>(frames.size()), expected);

  // The last frame: the final state with the verdict.
  VideoOverlay last;
  last.title = fmt::format("open_drawer v0  {} + DeCo", filmed.policy);
  last.instruction = instruction;
  last.skill = filmed.skills.back().instruction;
  last.skill_index = 0;
  last.skills = static_cast<int>(filmed.plan.size());
  last.keyframe = filmed.keyframes;
  last.time = filmed.sim_seconds;
  last.verdict = "SUCCESS";
  last.success = true;
  const std::vector<std::uint8_t> final_frame = RenderLikeTheVideo(runner.simulation(), last);
  EXPECT_GT(test::Psnr(frames.back(), final_frame), 30.0);
  EXPECT_LT(test::MeanAbsoluteDifference(frames.back(), final_frame), 3.0);

  // The first frame: the initial state after settling, before any plan.
  sim::Simulation sim(task::LoadSceneModel(spec, kAssetDir));
  task::BoundTask bound(spec, sim.model_ptr());
  bound.ApplyInitialState(sim, 0, 7);
  motion::KeyframeExecutor executor(sim, options.executor);
  executor.ResetToSimulation();
  executor.Idle(options.settle_steps);
  VideoOverlay first = last;
  first.skill = "planning";
  first.skill_index = -1;
  first.skills = 0;
  first.keyframe = 0;
  first.time = 0.0;
  first.verdict.clear();
  first.success = false;
  const std::vector<std::uint8_t> first_frame = RenderLikeTheVideo(sim, first);
  EXPECT_GT(test::Psnr(frames.front(), first_frame), 30.0);
  EXPECT_LT(test::MeanAbsoluteDifference(frames.front(), first_frame), 3.0);
  // A wrong frame fails the bound clearly: the first decoded frame is not the final state.
  EXPECT_GT(test::MeanAbsoluteDifference(frames.front(), final_frame), 3 * 3.0);
}

TEST(VideoTest, EvalWithVideoWritesChosenEpisodesAndKeepsTheRecords) {
  const auto root = std::filesystem::path(testing::TempDir()) / "eval_video";
  std::filesystem::remove_all(root);
  auto options = [&](const std::string& name, bool video) {
    EvalOptions o;
    o.tasks = {"open_drawer"};
    o.deco = {true};
    o.episodes = 2;
    o.seeds = 1;
    o.workers = 1;
    o.log = root / name / "episodes.jsonl";
    if (video) o.video_dir = root / name / "video";
    return o;
  };
  RunEvaluation(Registry(), options("plain", false));
  RunEvaluation(Registry(), options("video", true));
  const auto plain = LoadJsonl(root / "plain" / "episodes.jsonl").records;
  const auto filmed = LoadJsonl(root / "video" / "episodes.jsonl").records;
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(filmed.size(), 2u);
  for (size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(WithoutWallTimes(filmed[i]), WithoutWallTimes(plain[i])) << i;
  }
  // --video-episodes 1 (the default): episode 0 of the first seed only.
  EXPECT_TRUE(
      std::filesystem::exists(root / "video" / "video" / "open_drawer" / "deco" / "seed1_ep0.mp4"));
  EXPECT_FALSE(
      std::filesystem::exists(root / "video" / "video" / "open_drawer" / "deco" / "seed1_ep1.mp4"));
}

// Runs a shell command; its exit status.
int Shell(const std::string& command) { return std::system(command.c_str()); }

TEST(VideoTest, VideoOptionsAreNeitherConfigurationNorReproducedCommand) {
  const auto root = std::filesystem::path(testing::TempDir()) / "eval_video_cli";
  std::filesystem::remove_all(root);
  const std::string base = fmt::format(
      "'{}' eval --policy oracle --deco on --tasks open_drawer --episodes 1 --seeds 1 --workers 1",
      DECOBENCH_CLI_PATH);
  ASSERT_EQ(Shell(fmt::format("{} --out '{}' --tables '{}' > /dev/null 2>&1", base,
                              (root / "plain").string(), (root / "plain" / "t").string())),
            0);
  ASSERT_EQ(Shell(fmt::format("{} --out '{}' --tables '{}' --video '{}' --video-episodes 1 > "
                              "/dev/null 2>&1",
                              base, (root / "video").string(), (root / "video" / "t").string(),
                              (root / "mp4").string())),
            0);
  EXPECT_TRUE(std::filesystem::exists(root / "mp4" / "open_drawer" / "deco" / "seed1_ep0.mp4"));
  const auto plain = LoadJsonl(root / "plain" / "episodes.jsonl").records;
  const auto filmed = LoadJsonl(root / "video" / "episodes.jsonl").records;
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(filmed.size(), 1u);
  // The same record, configuration id and stated command included.
  EXPECT_EQ(WithoutWallTimes(filmed[0]), WithoutWallTimes(plain[0]));
  EXPECT_EQ(filmed[0].config, plain[0].config);
  EXPECT_EQ(filmed[0].command, plain[0].command);
  EXPECT_EQ(filmed[0].command.find("--video"), std::string::npos) << filmed[0].command;
  // So a run with --video resumes the log of a run without it.
  ASSERT_EQ(Shell(fmt::format("{} --out '{}' --tables '{}' --video '{}' > /dev/null 2>&1", base,
                              (root / "plain").string(), (root / "plain" / "t").string(),
                              (root / "mp4b").string())),
            0);
  EXPECT_EQ(LoadJsonl(root / "plain" / "episodes.jsonl").records.size(), 1u);
}

TEST(VideoTest, CommandWithoutFfmpegNamesThePackageBeforeRunning) {
  const auto root = std::filesystem::path(testing::TempDir()) / "eval_video_no_ffmpeg";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root / "bin");
  const std::string command = fmt::format(
      "PATH='{}' '{}' eval --policy oracle --deco on --tasks open_drawer --episodes 1 --seeds 1 "
      "--out '{}' --tables '{}' --video '{}' 2>&1",
      (root / "bin").string(), DECOBENCH_CLI_PATH, (root / "out").string(),
      (root / "tables").string(), (root / "video").string());
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("Debian's 'ffmpeg' package"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(root / "out" / "episodes.jsonl")) << out;
}

}  // namespace
}  // namespace decobench::eval
