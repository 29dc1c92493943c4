// A demonstration's video: written for the chosen episode, decoded back to the expected frames,
// and the episode (its outcome and recorded frames) the same as without a video.
#include <decobench/demo/generator.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../support/shipped.h"
#include "../support/video_decode.h"

namespace decobench::demo {
namespace {

TEST(GeneratorVideoTest, VideoOfADemonstrationChangesNoEpisode) {
  const auto path = std::filesystem::path(testing::TempDir()) / "generator_video" / "ep0.mp4";
  std::filesystem::remove_all(path.parent_path());
  const task::TaskSpec& spec = test::ShippedRegistry().Get("open_drawer");
  GeneratorOptions options;
  options.recorder.images = ImageMode::kNone;
  DemoGenerator generator(test::ShippedRegistry(), spec, options);
  dataset::Episode plain_episode, filmed_episode;
  const EpisodeOutcome plain = generator.Run(0, 0, &plain_episode);
  generator.SetVideo(path);
  const EpisodeOutcome filmed = generator.Run(0, 0, &filmed_episode);
  generator.SetVideo({});
  ASSERT_TRUE(plain.success) << plain.failure;
  EXPECT_EQ(filmed.success, plain.success);
  EXPECT_EQ(filmed.sim_seconds, plain.sim_seconds);
  EXPECT_EQ(filmed.keyframes, plain.keyframes);
  ASSERT_EQ(filmed_episode.frames.size(), plain_episode.frames.size());
  for (size_t i = 0; i < plain_episode.frames.size(); ++i) {
    EXPECT_EQ(filmed_episode.frames[i].joint_positions, plain_episode.frames[i].joint_positions)
        << i;
  }
  const render::VideoOptions video;
  const test::ProbedVideo probed = test::ProbeVideo(path);
  EXPECT_EQ(probed.codec, "h264");
  EXPECT_EQ(probed.width, 256);
  EXPECT_EQ(probed.frames,
            test::ExpectedVideoFrames(filmed.sim_seconds, video.rate_hz, video.verdict_seconds));
}

}  // namespace
}  // namespace decobench::demo
