// RLBench 24-bit RGB depth encoding: layout, round trip, clamping and errors.
#include <decobench/render/depth_codec.h>
#include <decobench/render/png_io.h>
#include <decobench/render/render_error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <unistd.h>

namespace decobench::render {
namespace {

constexpr double kNear = 0.01;
constexpr double kFar = 4.5;

TEST(RlbenchDepthTest, EncodesBigEndian24BitCodes) {
  // near -> 0, far -> 2^24 - 1, and a value whose code is known exactly.
  const double step = (kFar - kNear) / kRlbenchDepthScale;
  const float known = static_cast<float>(kNear + 0x123456 * step);
  std::vector<uint8_t> rgb =
      EncodeRlbenchDepth({static_cast<float>(kNear), static_cast<float>(kFar), known}, kNear, kFar);
  EXPECT_EQ(rgb, (std::vector<uint8_t>{0, 0, 0, 255, 255, 255, 0x12, 0x34, 0x56}));
}

TEST(RlbenchDepthTest, RoundTripsWithinOneStep) {
  std::vector<float> depth;
  for (int i = 0; i <= 1000; ++i)
    depth.push_back(static_cast<float>(kNear + (kFar - kNear) * i / 1000.0));
  depth.push_back(0.8f);
  depth.push_back(1.23456f);
  const std::vector<float> decoded =
      DecodeRlbenchDepth(EncodeRlbenchDepth(depth, kNear, kFar), kNear, kFar);
  ASSERT_EQ(decoded.size(), depth.size());
  // Half a code step plus float rounding of metres.
  const double tolerance = 0.5 * (kFar - kNear) / kRlbenchDepthScale + 1e-6;
  for (size_t i = 0; i < depth.size(); ++i) EXPECT_NEAR(decoded[i], depth[i], tolerance) << i;
}

TEST(RlbenchDepthTest, ClampsOutOfRangeAndNan) {
  const std::vector<float> depth = {-1.0f, 0.0f, 100.0f, std::numeric_limits<float>::infinity(),
                                    std::numeric_limits<float>::quiet_NaN()};
  const std::vector<float> decoded =
      DecodeRlbenchDepth(EncodeRlbenchDepth(depth, kNear, kFar), kNear, kFar);
  EXPECT_FLOAT_EQ(decoded[0], kNear);
  EXPECT_FLOAT_EQ(decoded[1], kNear);
  EXPECT_FLOAT_EQ(decoded[2], kFar);
  EXPECT_FLOAT_EQ(decoded[3], kFar);
  EXPECT_FLOAT_EQ(decoded[4], kFar);
}

TEST(RlbenchDepthTest, SurvivesAPngRoundTrip) {
  const int w = 8, h = 5;
  std::vector<float> depth(w * h);
  for (int i = 0; i < w * h; ++i) depth[i] = static_cast<float>(0.3 + 0.037 * i);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("decobench_rlbench_depth_" + std::to_string(getpid()) + ".png");
  WriteRgbPng(path, EncodeRlbenchDepth(depth, kNear, kFar), w, h);
  const Image image = ReadPng(path);
  std::filesystem::remove(path);
  ASSERT_EQ(image.channels, 3);
  const std::vector<float> decoded = DecodeRlbenchDepth(image.data, kNear, kFar);
  for (int i = 0; i < w * h; ++i) EXPECT_NEAR(decoded[i], depth[i], 1e-6) << i;
}

TEST(RlbenchDepthTest, RejectsBadArguments) {
  EXPECT_THROW(EncodeRlbenchDepth({1.0f}, 2.0, 1.0), RenderError);
  EXPECT_THROW(EncodeRlbenchDepth({1.0f}, 1.0, 1.0), RenderError);
  EXPECT_THROW(DecodeRlbenchDepth({0, 0, 0}, 1.0, 1.0), RenderError);
  EXPECT_THROW(DecodeRlbenchDepth({0, 0, 0, 0}, kNear, kFar), RenderError);
  EXPECT_TRUE(DecodeRlbenchDepth({}, kNear, kFar).empty());
}

}  // namespace
}  // namespace decobench::render
