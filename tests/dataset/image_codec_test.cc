// The stored image form (format 2): millimetre depth, encoding at record time versus in the
// writer, and reading format-1 files (float32 depth).
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/hdf5_util.h>
#include <decobench/dataset/image_codec.h>
#include <decobench/dataset/synthetic.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ImageCodecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("decobench_image_codec_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Episode Encoded(const DatasetInfo& info, Episode ep, int level) {
  for (Frame& f : ep.frames) {
    for (size_t c = 0; c < f.cameras.size(); ++c) {
      f.cameras[c] = EncodeCameraFrame(info.cameras[c], f.cameras[c], level);
    }
  }
  return ep;
}

TEST(DepthCodecTest, MillimetresWithZeroForNoSurface) {
  const double far = 47.3;
  EXPECT_EQ(EncodeDepth(1.2344f, far), 1234);
  EXPECT_EQ(EncodeDepth(1.2346f, far), 1235);
  EXPECT_EQ(EncodeDepth(static_cast<float>(far), far), kNoDepth);  // the renderer's background
  EXPECT_EQ(EncodeDepth(60.0f, far), kNoDepth);
  EXPECT_EQ(EncodeDepth(std::numeric_limits<float>::quiet_NaN(), far), kNoDepth);
  EXPECT_EQ(EncodeDepth(0.0001f, far), 1);         // a surface is never "no surface"
  EXPECT_EQ(EncodeDepth(70.0f, 100.0), 65535);     // saturates beyond 65.535 m
  EXPECT_EQ(DecodeDepth(kNoDepth, far), static_cast<float>(far));
  EXPECT_EQ(DecodeDepth(1235, far), 1.235f);
  for (float d : {0.0237f, 0.5f, 1.0004f, 3.14159f, 47.0f}) {
    EXPECT_NEAR(QuantizeDepth(d, far), d, 0.5e-3 + 1e-6) << d;
    EXPECT_EQ(QuantizeDepth(QuantizeDepth(d, far), far), QuantizeDepth(d, far)) << d;
  }
}

TEST(ImageEncoderTest, EncodeDecodeRoundTripAtEveryLevel) {
  const DatasetInfo info = SyntheticInfo("codec", 2, 16, 12);
  const Episode ep = SyntheticEpisode(info, 1, 3, 1);
  for (int level : {0, 1, 4, 9}) {
    const CameraFrame& raw = ep.frames[2].cameras[1];
    CameraFrame encoded = EncodeCameraFrame(info.cameras[1], raw, level);
    EXPECT_TRUE(encoded.rgb.empty() && encoded.depth.empty() && encoded.mask.empty());
    ASSERT_TRUE(encoded.encoded.has_value());
    EXPECT_EQ(encoded.encoded->compression_level, level);
    EXPECT_EQ(DecodeCameraFrame(info.cameras[1], encoded), raw) << "level " << level;
    if (level > 0) {
      EXPECT_LT(encoded.encoded->mask.size(), raw.mask.size() * 4) << level;
    }
  }
  CameraFrame bad = ep.frames[0].cameras[0];
  bad.depth.pop_back();
  EXPECT_THROW(EncodeCameraFrame(info.cameras[0], bad, 1), std::invalid_argument);
  EXPECT_THROW(ImageEncoder(10), std::invalid_argument);
}

TEST_F(ImageCodecTest, EncodedEpisodeGivesTheSameFileBytes) {
  for (bool keyframes_only : {false, true}) {
    const DatasetInfo info = SyntheticInfo("codec", 2, 16, 12, keyframes_only);
    const Episode raw = SyntheticEpisode(info, 3, 9, 3);
    for (int level : {0, 1, 4}) {
      const fs::path a = dir_ / "raw.hdf5", b = dir_ / "encoded.hdf5";
      WriteEpisodeFile(a, info, raw, level);
      WriteEpisodeFile(b, info, Encoded(info, raw, level), level);
      EXPECT_EQ(ReadBytes(a), ReadBytes(b)) << "level " << level;
      EXPECT_EQ(DatasetReader(b).ReadEpisode(3), raw) << "level " << level;
    }
  }
}

TEST_F(ImageCodecTest, EncodedAtAnotherLevelIsRejected) {
  const DatasetInfo info = SyntheticInfo("codec", 1, 16, 12);
  WriterOptions options;
  options.compression_level = 4;
  DatasetWriter writer(dir_, info, options);
  std::string message;
  try {
    writer.WriteEpisode(Encoded(info, SyntheticEpisode(info, 0, 4, 1), 1));
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr("episode.frames[0].cameras[0].encoded: compressed at level 1"));
  EXPECT_THAT(message, HasSubstr("written at level 4"));

  Episode both = Encoded(info, SyntheticEpisode(info, 0, 4, 1), 4);
  both.frames[2].cameras[0].rgb.resize(3);
  EXPECT_THROW(writer.WriteEpisode(both), std::invalid_argument);
  Episode wrong_size = SyntheticEpisode(info, 0, 4, 1);
  wrong_size.frames[1].cameras[0] =
      EncodeCameraFrame(SyntheticInfo("codec", 1, 8, 6).cameras[0],
                        SyntheticEpisode(SyntheticInfo("codec", 1, 8, 6), 0, 2, 1).frames[1].cameras[0], 4);
  EXPECT_THROW(writer.WriteEpisode(wrong_size), std::invalid_argument);
}

TEST_F(ImageCodecTest, DepthIsStoredAsMillimetresWithAScaleAttribute) {
  const DatasetInfo info = SyntheticInfo("codec", 1, 16, 12);
  const Episode ep = SyntheticEpisode(info, 0, 3, 1);
  const fs::path path = dir_ / "e.hdf5";
  WriteEpisodeFile(path, info, ep);
  h5::QuietErrors quiet;
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  h5::Handle ds(H5Dopen2(file.get(), "/data/demo_0/obs/front_depth", H5P_DEFAULT));
  h5::Handle type(H5Dget_type(ds.get()));
  EXPECT_TRUE(H5Tequal(type.get(), H5T_STD_U16LE) > 0);
  h5::Loc loc{ds.get(), path.string(), "/data/demo_0/obs/front_depth"};
  EXPECT_EQ(h5::ReadDoubleAttr(loc, "scale"), kDepthScale);
  std::vector<std::uint16_t> row(16 * 12);
  h5::Loc root{file.get(), path.string(), "/"};
  h5::DatasetIn(root, "data/demo_0/obs/front_depth").ReadRow(1, H5T_NATIVE_UINT16, row.data());
  const CameraFrame& cam = ep.frames[1].cameras[0];
  int no_surface = 0;
  for (size_t i = 0; i < row.size(); ++i) {
    EXPECT_EQ(row[i], EncodeDepth(cam.depth[i], info.cameras[0].far)) << i;
    no_surface += row[i] == kNoDepth;
  }
  EXPECT_GT(no_surface, 0);  // the synthetic images have pixels at `far`
}

// Rewrites a format-2 file as format 1 wrote it: float32 metres for depth.
void ConvertToFormat1(const fs::path& path, const DatasetInfo& info, const Episode& ep) {
  h5::QuietErrors quiet;
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  h5::Loc root{file.get(), path.string(), "/"};
  const std::int32_t version = 1;
  h5::WriteNumericAttr(root, "format_version", H5T_STD_I32LE, H5T_NATIVE_INT32, &version);
  const std::string group = "/data/" + h5::DemoGroupName(ep.index) + "/obs";
  h5::Handle obs(H5Gopen2(file.get(), group.c_str(), H5P_DEFAULT));
  h5::Loc o{obs.get(), path.string(), group};
  for (size_t c = 0; c < info.cameras.size(); ++c) {
    const CameraSpec& cam = info.cameras[c];
    const std::string name = cam.name + "_depth";
    ASSERT_GE(H5Ldelete(obs.get(), name.c_str(), H5P_DEFAULT), 0);
    std::vector<float> metres;
    for (const Frame& f : ep.frames) {
      if (!f.cameras.empty()) {
        metres.insert(metres.end(), f.cameras[c].depth.begin(), f.cameras[c].depth.end());
      }
    }
    const auto rows = static_cast<hsize_t>(metres.size() / (cam.width * cam.height));
    h5::WriteDataset(o, name, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
                     {rows, static_cast<hsize_t>(cam.height), static_cast<hsize_t>(cam.width)},
                     metres.data(), {.chunk_rows = true, .deflate_level = 4});
  }
}

TEST_F(ImageCodecTest, ReadsFormat1FilesAndRefusesToExtendThem) {
  const DatasetInfo info = SyntheticInfo("codec", 2, 16, 12);
  Episode ep = SyntheticEpisode(info, 0, 5, 2);
  ep.frames[2].cameras[1].depth[7] = 1.23456f;  // float32 precision survives in format 1
  {
    DatasetWriter writer(dir_, info);
    writer.WriteEpisode(ep);
  }
  const fs::path staged = dir_ / "codec" / "demo_0.hdf5";
  ConvertToFormat1(staged, info, ep);
  DatasetReader reader(staged);
  EXPECT_EQ(reader.info().format_version, 1);
  EXPECT_EQ(reader.ReadEpisode(0), ep);

  // A writer of the current format does not mix its episodes with format-1 ones.
  std::string message;
  try {
    DatasetWriter writer(dir_, info);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr(staged.string()));
  EXPECT_THAT(message, HasSubstr("format_version 2 vs 1"));
}

TEST_F(ImageCodecTest, Format2FileWithFloatDepthIsAnError) {
  const DatasetInfo info = SyntheticInfo("codec", 1, 16, 12);
  const Episode ep = SyntheticEpisode(info, 0, 3, 1);
  const fs::path path = dir_ / "e.hdf5";
  WriteEpisodeFile(path, info, ep);
  ConvertToFormat1(path, info, ep);
  {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    h5::Loc root{file.get(), path.string(), "/"};
    const std::int32_t version = 2;
    h5::WriteNumericAttr(root, "format_version", H5T_STD_I32LE, H5T_NATIVE_INT32, &version);
  }
  std::string message;
  try {
    DatasetReader(path).ReadEpisode(0);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr("/data/demo_0/obs/front_depth: expected integer (uint16 millimetres"));
}

}  // namespace
}  // namespace decobench::dataset
