// The frame of a rollout video: the four cameras as a 2 x 2 mosaic above the text band.
#include <decobench/render/episode_video.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::render {
namespace {

CameraFrame Solid(const std::string& name, int size, std::uint8_t r, std::uint8_t g,
                  std::uint8_t b) {
  CameraFrame f;
  f.name = name;
  f.width = f.height = size;
  f.rgb.resize(static_cast<size_t>(size) * size * 3);
  for (size_t i = 0; i < f.rgb.size(); i += 3) {
    f.rgb[i] = r;
    f.rgb[i + 1] = g;
    f.rgb[i + 2] = b;
  }
  return f;
}

TEST(EpisodeVideoTest, FrameIsAMosaicOfTheFourCamerasAboveTheTextBand) {
  const std::vector<CameraFrame> cameras = {
      Solid("front", 128, 200, 0, 0), Solid("left_shoulder", 128, 0, 200, 0),
      Solid("right_shoulder", 128, 0, 0, 200), Solid("wrist", 128, 200, 200, 0)};
  VideoOverlay overlay;
  overlay.title = "task";
  overlay.verdict = "SUCCESS";
  overlay.success = true;
  int width = 0, height = 0;
  const std::vector<std::uint8_t> frame = ComposeVideoFrame(cameras, overlay, width, height);
  EXPECT_EQ(width, 256);
  EXPECT_EQ(height % 2, 0);
  EXPECT_GT(height, 256 + 7 * 9);  // room for the band's lines
  ASSERT_EQ(frame.size(), static_cast<size_t>(width) * height * 3);
  auto pixel = [&](int x, int y) {
    const std::uint8_t* p = &frame[(static_cast<size_t>(y) * width + x) * 3];
    return std::vector<int>{p[0], p[1], p[2]};
  };
  // Each tile shows its camera (away from the name label in its top-left corner).
  EXPECT_EQ(pixel(100, 100), (std::vector<int>{200, 0, 0}));
  EXPECT_EQ(pixel(228, 100), (std::vector<int>{0, 200, 0}));
  EXPECT_EQ(pixel(100, 228), (std::vector<int>{0, 0, 200}));
  EXPECT_EQ(pixel(228, 228), (std::vector<int>{200, 200, 0}));
  // The camera name is written into its tile: the label box is not the camera's colour.
  EXPECT_NE(pixel(1, 1), (std::vector<int>{200, 0, 0}));
  // The verdict is drawn in green in the band's last lines.
  int green = 0;
  for (int y = 256 + 6 * 9; y < height; ++y) {
    for (int x = 0; x < width; ++x) green += pixel(x, y) == std::vector<int>{90, 220, 110};
  }
  EXPECT_GT(green, 20);
  EXPECT_THROW(ComposeVideoFrame({cameras[0]}, overlay, width, height), std::invalid_argument);
}

}  // namespace
}  // namespace decobench::render
