// The ffmpeg pipe: a written MP4 decodes back to its frames (count, size, content within the
// codec's loss), and a missing ffmpeg is a clear error naming the package.
#include <decobench/render/video_writer.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/video_decode.h"

namespace decobench::render {
namespace {

// A smooth test picture that differs from frame to frame (a moving diagonal gradient).
std::vector<std::uint8_t> Picture(int width, int height, int k) {
  std::vector<std::uint8_t> rgb(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
      p[0] = static_cast<std::uint8_t>((x + 8 * k) % 256);
      p[1] = static_cast<std::uint8_t>((y * 2) % 256);
      p[2] = static_cast<std::uint8_t>(k * 40 % 256);
    }
  }
  return rgb;
}

// Sets PATH for the scope, then restores it.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& value)
      : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", value.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

TEST(VideoWriterTest, WrittenVideoDecodesToItsFrames) {
  const auto path = std::filesystem::path(testing::TempDir()) / "video_writer" / "gradient.mp4";
  std::filesystem::remove_all(path.parent_path());
  const int width = 96, height = 64, count = 12;
  {
    VideoWriter writer(path, width, height, 10.0);
    for (int k = 0; k < count; ++k) writer.Write(Picture(width, height, k));
    EXPECT_FALSE(std::filesystem::exists(path));  // only a temporary name until Close()
    writer.Close();
    EXPECT_EQ(writer.frames(), count);
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".ffmpeg.log"));
  const test::ProbedVideo probed = test::ProbeVideo(path);
  EXPECT_EQ(probed.codec, "h264");
  EXPECT_EQ(probed.width, width);
  EXPECT_EQ(probed.height, height);
  EXPECT_EQ(probed.frames, count);
  const auto frames = test::DecodeVideo(path, width, height);
  ASSERT_EQ(frames.size(), static_cast<size_t>(count));
  for (int k : {0, count - 1}) {
    EXPECT_GT(test::Psnr(frames[k], Picture(width, height, k)), 30.0) << k;
    EXPECT_LT(test::MeanAbsoluteDifference(frames[k], Picture(width, height, k)), 4.0) << k;
  }
  // A wrong frame clearly fails the same bound.
  EXPECT_GT(test::MeanAbsoluteDifference(frames[0], Picture(width, height, count - 1)), 20.0);
}

TEST(VideoWriterTest, BadSizesAndFramesAreErrors) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "video_writer_bad";
  EXPECT_THROW(VideoWriter(dir / "odd.mp4", 15, 16, 10.0), RenderError);
  VideoWriter writer(dir / "x.mp4", 16, 16, 10.0);
  EXPECT_THROW(writer.Write(std::vector<std::uint8_t>(10)), RenderError);
  // Never closed: the video is dropped, no file is left behind.
}

TEST(VideoWriterTest, MissingFfmpegNamesThePackage) {
  const auto empty = std::filesystem::path(testing::TempDir()) / "no_programs";
  std::filesystem::create_directories(empty);
  ScopedPath path(empty.string());
  EXPECT_TRUE(FindProgram("ffmpeg").empty());
  try {
    VideoWriter writer(empty / "x.mp4", 16, 16, 10.0);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ffmpeg program, which is not on PATH"), std::string::npos) << what;
    EXPECT_NE(what.find("Debian's 'ffmpeg' package"), std::string::npos) << what;
  }
  EXPECT_THROW(RequireFfmpeg(), RenderError);
}

}  // namespace
}  // namespace decobench::render
