// A replay's video: written when asked for, decoded back to the expected frames, and the replay's
// outcome the same as without a video.
#include <decobench/config.h>
#include <decobench/decompose/replay.h>
#include <decobench/demo/generator.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../support/shipped.h"
#include "../support/video_decode.h"

namespace decobench::decompose {
namespace {

TEST(ReplayVideoTest, VideoOfAReplayChangesNoOutcome) {
  const auto path = std::filesystem::path(testing::TempDir()) / "replay_video" / "ep0.mp4";
  std::filesystem::remove_all(path.parent_path());
  const task::TaskSpec& spec = test::ShippedRegistry().Get("open_drawer");
  demo::GeneratorOptions options;
  options.recorder.images = demo::ImageMode::kNone;
  demo::DemoGenerator generator(test::ShippedRegistry(), spec, options);
  dataset::Episode episode;
  ASSERT_TRUE(generator.Run(0, 0, &episode).success);

  Replayer replayer(test::ShippedRegistry(), task::LoadSceneModel(spec, kAssetDir));
  const ReplayOutcome plain = replayer.Replay(episode);
  replayer.SetVideo(path);
  const ReplayOutcome filmed = replayer.Replay(episode);
  replayer.SetVideo({});
  ASSERT_TRUE(plain.success) << plain.failure;
  EXPECT_EQ(filmed.success, plain.success);
  EXPECT_EQ(filmed.failure, plain.failure);
  EXPECT_EQ(filmed.keyframes, plain.keyframes);
  EXPECT_EQ(filmed.sim_seconds, plain.sim_seconds);
  const render::VideoOptions video;
  const test::ProbedVideo probed = test::ProbeVideo(path);
  EXPECT_EQ(probed.codec, "h264");
  EXPECT_EQ(probed.width, 256);
  EXPECT_EQ(probed.frames,
            test::ExpectedVideoFrames(filmed.sim_seconds, video.rate_hz, video.verdict_seconds));
}

}  // namespace
}  // namespace decobench::decompose
