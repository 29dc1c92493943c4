// PNG round trips, error messages naming paths, and the depth/mask visualisations.
#include <decobench/render/png_io.h>
#include <decobench/render/render_error.h>
#include <decobench/render/renderer.h>
#include <decobench/sim/simulation.h>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <algorithm>
#include <set>
#include <string>

namespace decobench::render {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string DataPath(const std::string& name) {
  return std::string(DECOBENCH_TEST_DATA_DIR) + "/render/" + name;
}

// A fresh, empty directory under the system temp dir, removed at the end of the test.
class PngTest : public ::testing::Test {
 protected:
  PngTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "decobench_png_test_";
    name += info->name();
    name += '_';
    name += std::to_string(getpid());
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~PngTest() override { fs::remove_all(dir_); }
  fs::path dir_;
};

Image Pattern(int width, int height, int channels) {
  Image image{width, height, channels, {}};
  for (int i = 0; i < width * height * channels; ++i) {
    image.data.push_back(static_cast<uint8_t>((i * 37 + i / 7) & 0xff));
  }
  return image;
}

TEST_F(PngTest, RoundTripsEveryChannelCount) {
  for (int channels = 1; channels <= 4; ++channels) {
    const Image image = Pattern(17, 9, channels);
    const fs::path path = dir_ / fmt::format("c{}.png", channels);
    WritePng(path, image);
    const Image read = ReadPng(path);
    EXPECT_EQ(read.width, 17);
    EXPECT_EQ(read.height, 9);
    EXPECT_EQ(read.channels, channels);
    EXPECT_EQ(read.data, image.data) << channels << " channels";
  }
}

TEST_F(PngTest, RowZeroIsTheFirstRowOfTheFile) {
  // A 2x2 RGB image with a red top row: libpng writes row 0 first, which viewers show on top.
  std::vector<uint8_t> rgb = {255, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 255};
  WriteRgbPng(dir_ / "rows.png", rgb, 2, 2);
  EXPECT_EQ(ReadPng(dir_ / "rows.png").data, rgb);
}

TEST_F(PngTest, ErrorsNameThePath) {
  const fs::path missing_dir = dir_ / "no" / "such" / "dir" / "x.png";
  try {
    WritePng(missing_dir, Pattern(4, 4, 3));
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing_dir.string()));
  }
  try {
    ReadPng(dir_ / "absent.png");
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.png"));
  }
  { std::ofstream(dir_ / "garbage.png") << "not a png"; }
  try {
    ReadPng(dir_ / "garbage.png");
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("garbage.png"));
  }
  EXPECT_THROW(WritePng(dir_ / "bad.png", Image{4, 4, 3, std::vector<uint8_t>(5)}), RenderError);
  EXPECT_THROW(WritePng(dir_ / "bad.png", Pattern(4, 4, 5)), RenderError);
  EXPECT_THROW(WritePng(dir_ / "bad.png", Image{0, 4, 3, {}}), RenderError);
}

TEST(VisualisationTest, DepthToGrayNearIsBrightBackgroundBlack) {
  const double far = 10.0;
  std::vector<float> depth = {1.0f, 2.0f, 4.0f, 10.0f, 1.5f};
  std::vector<uint8_t> gray = DepthToGray(depth, far);
  ASSERT_EQ(gray.size(), depth.size());
  EXPECT_EQ(gray[0], 255);  // nearest
  EXPECT_EQ(gray[2], 48);   // farthest valid: dark but not black
  EXPECT_EQ(gray[3], 0);    // background
  EXPECT_GT(gray[4], gray[1]);
  EXPECT_GT(gray[1], gray[2]);
  // A constant image is all white; an all-background one all black.
  EXPECT_EQ(DepthToGray({3.0f, 3.0f}, far), (std::vector<uint8_t>{255, 255}));
  EXPECT_EQ(DepthToGray({10.0f}, far), (std::vector<uint8_t>{0}));
}

TEST(VisualisationTest, IdColorsAreDeterministicDistinctAndBright) {
  EXPECT_EQ(IdColor(kBackgroundId), (std::array<uint8_t, 3>{0, 0, 0}));
  std::set<std::array<uint8_t, 3>> colors;
  for (int id = 0; id < 200; ++id) {
    const std::array<uint8_t, 3> c = IdColor(id);
    EXPECT_EQ(c, IdColor(id));
    EXPECT_GE(*std::max_element(c.begin(), c.end()), 190) << id;  // far from black
    colors.insert(c);
  }
  EXPECT_EQ(colors.size(), 200u);
  // Neighbouring ids differ clearly (sum of channel differences).
  for (int id = 0; id < 50; ++id) {
    const auto a = IdColor(id), b = IdColor(id + 1);
    EXPECT_GT(std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]), 40) << id;
  }
  const std::vector<uint8_t> rgb = SegmentationToRgb({kBackgroundId, 3});
  EXPECT_EQ(rgb, (std::vector<uint8_t>{0, 0, 0, IdColor(3)[0], IdColor(3)[1], IdColor(3)[2]}));
}

TEST_F(PngTest, WritesTheThreeImagesOfARenderedFrame) {
  auto model = sim::Model::FromFile(DataPath("box_scene.xml"));
  sim::Simulation sim(model);
  Renderer renderer(model);
  CameraFrame frame = renderer.Render(sim.d(), "oblique", 96, 64);
  const fs::path out = dir_ / "frames";  // created by WriteFramePngs
  FramePngPaths paths = WriteFramePngs(frame, out);
  EXPECT_EQ(paths.rgb, out / "oblique_rgb.png");
  EXPECT_EQ(paths.depth, out / "oblique_depth.png");
  EXPECT_EQ(paths.mask, out / "oblique_mask.png");

  const Image rgb = ReadPng(paths.rgb);
  EXPECT_EQ(rgb.channels, 3);
  EXPECT_EQ(rgb.data, frame.rgb);
  const Image depth = ReadPng(paths.depth);
  const Image mask = ReadPng(paths.mask);
  ASSERT_EQ(depth.width, 96);
  ASSERT_EQ(depth.height, 64);
  ASSERT_EQ(depth.channels, 1);
  ASSERT_EQ(mask.channels, 3);
  for (int i = 0; i < frame.pixel_count(); ++i) {
    const bool background = frame.segmentation[i] == kBackgroundId;
    EXPECT_EQ(depth.data[i] == 0, background) << i;
    EXPECT_EQ(mask.data[3 * i] == 0 && mask.data[3 * i + 1] == 0 && mask.data[3 * i + 2] == 0,
              background)
        << i;
  }

  // Only the channels a frame has are written.
  CameraFrame rgb_only = renderer.Render(sim.d(), "top", 32, 32, {true, false, false});
  FramePngPaths partial = WriteFramePngs(rgb_only, out);
  EXPECT_TRUE(fs::exists(partial.rgb));
  EXPECT_TRUE(partial.depth.empty());
  EXPECT_TRUE(partial.mask.empty());
  EXPECT_FALSE(fs::exists(out / "top_depth.png"));
}

}  // namespace
}  // namespace decobench::render
