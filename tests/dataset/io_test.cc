// Round trips, layout, determinism and error reporting of the HDF5 demonstration format.
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/hdf5_util.h>
#include <decobench/dataset/synthetic.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class DatasetIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("decobench_dataset_io_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Non-square images catch width/height mix-ups.
  static DatasetInfo Info(bool keyframes_only = false, int cameras = 2) {
    return SyntheticInfo("stack_blocks", cameras, 16, 12, keyframes_only);
  }

  fs::path dir_;
};

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Message of the exception `fn` throws (of type E), or "" when it does not throw.
template <typename E, typename F>
std::string ErrorOf(F&& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

void ExpectEpisodesEqual(const Episode& a, const Episode& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t t = 0; t < a.frames.size(); ++t) {
    ASSERT_EQ(a.frames[t].cameras.size(), b.frames[t].cameras.size()) << "frame " << t;
    for (size_t c = 0; c < a.frames[t].cameras.size(); ++c) {
      const CameraFrame &x = a.frames[t].cameras[c], &y = b.frames[t].cameras[c];
      EXPECT_EQ(x.rgb, y.rgb) << "frame " << t << " camera " << c;
      EXPECT_EQ(x.depth, y.depth) << "frame " << t << " camera " << c;
      EXPECT_EQ(x.mask, y.mask) << "frame " << t << " camera " << c;
      EXPECT_EQ(x.extrinsics, y.extrinsics) << "frame " << t << " camera " << c;
    }
    EXPECT_EQ(a.frames[t], b.frames[t]) << "frame " << t;
  }
  EXPECT_EQ(a.keyframes, b.keyframes);
  EXPECT_EQ(a.subtask_end_frames, b.subtask_end_frames);
  EXPECT_EQ(a.extra_attributes, b.extra_attributes);
  EXPECT_EQ(a.skill_chain, b.skill_chain);
  EXPECT_EQ(a.skill_instructions, b.skill_instructions);
  EXPECT_TRUE(a == b) << "episode " << a.index << " differs in a scalar field";
}

Episode WithoutImages(Episode ep) {
  for (auto& f : ep.frames) f.cameras.clear();
  return ep;
}

TEST_F(DatasetIoTest, RoundTripEveryFieldWithImages) {
  const DatasetInfo info = Info();
  std::vector<Episode> episodes;
  {
    DatasetWriter writer(dir_, info);
    for (int i = 0; i < 3; ++i) {
      episodes.push_back(SyntheticEpisode(info, i, 9 + i, 3));
      writer.WriteEpisode(episodes.back());
    }
    EXPECT_EQ(writer.Finalize(), dir_ / "stack_blocks.hdf5");
  }
  DatasetReader reader(dir_ / "stack_blocks.hdf5");
  EXPECT_EQ(reader.info(), info);
  EXPECT_EQ(reader.NumEpisodes(), 3);
  EXPECT_EQ(reader.EpisodeIndices(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(reader.TotalFrames(), 9 + 10 + 11);
  EXPECT_EQ(reader.NumFrames(2), 11);
  for (const Episode& ep : episodes) ExpectEpisodesEqual(reader.ReadEpisode(ep.index), ep);
  // The wrist camera moves: extrinsics really are per frame.
  const Episode ep = reader.ReadEpisode(1);
  EXPECT_NE(ep.frames[0].cameras[1].extrinsics, ep.frames[5].cameras[1].extrinsics);
  // Without images: everything else identical, no camera data.
  ExpectEpisodesEqual(reader.ReadEpisode(1, /*with_images=*/false), WithoutImages(episodes[1]));
  EXPECT_THROW(reader.ReadEpisode(7), std::out_of_range);
}

TEST_F(DatasetIoTest, PerEpisodeFilesAreStandaloneDatasets) {
  const DatasetInfo info = Info();
  DatasetWriter writer(dir_, info);
  const Episode ep = SyntheticEpisode(info, 4, 6, 2);
  writer.WriteEpisode(ep);
  DatasetReader reader(writer.EpisodePath(4));
  EXPECT_EQ(reader.info(), info);
  EXPECT_EQ(reader.EpisodeIndices(), std::vector<int>{4});
  EXPECT_EQ(reader.TotalFrames(), 6);
  ExpectEpisodesEqual(reader.ReadEpisode(4), ep);
}

TEST_F(DatasetIoTest, RoundTripWithoutCameras) {
  const DatasetInfo info = Info(false, /*cameras=*/0);
  const Episode ep = SyntheticEpisode(info, 0, 7, 2);
  ASSERT_TRUE(ep.frames[0].cameras.empty());
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(ep);
  DatasetReader reader(writer.Finalize());
  EXPECT_EQ(reader.info(), info);
  ExpectEpisodesEqual(reader.ReadEpisode(0), ep);
}

TEST_F(DatasetIoTest, RoundTripImagesAtKeyframesOnly) {
  const DatasetInfo info = Info(/*keyframes_only=*/true);
  const Episode ep = SyntheticEpisode(info, 0, 15, 3);
  const std::vector<int> image_frames = ImageFrameIndices(ep);
  ASSERT_EQ(image_frames.size(), 4u);  // frame 0 + 3 keyframes
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(ep);
  const fs::path path = writer.Finalize();
  DatasetReader reader(path);
  EXPECT_TRUE(reader.info().images_at_keyframes_only);
  ExpectEpisodesEqual(reader.ReadEpisode(0), ep);

  // On disk: K image rows and the frame index that maps them.
  h5::QuietErrors quiet;
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  h5::Loc root{file.get(), path.string(), "/"};
  h5::DatasetIn rgb(root, "data/demo_0/obs/front_rgb");
  EXPECT_EQ(rgb.dims(), (std::vector<hsize_t>{4, 12, 16, 3}));
  EXPECT_EQ(h5::DatasetIn(root, "data/demo_0/obs/left_shoulder_mask").dims(),
            (std::vector<hsize_t>{4, 12, 16}));
  EXPECT_EQ(h5::DatasetIn(root, "data/demo_0/obs/left_shoulder_extrinsics").dims(),
            (std::vector<hsize_t>{4, 4, 4}));
  EXPECT_EQ(h5::DatasetIn(root, "data/demo_0/obs/tcp_pose").dims(), (std::vector<hsize_t>{15, 7}));
  h5::DatasetIn index(root, "data/demo_0/obs/image_frame_index");
  std::vector<int> stored(index.NumElements());
  index.ReadAll(H5T_NATIVE_INT, stored.data());
  EXPECT_EQ(stored, image_frames);
}

TEST_F(DatasetIoTest, KeyframesOnlyEpisodeWithoutAnyImage) {
  const DatasetInfo info = Info(/*keyframes_only=*/true);
  const Episode ep = WithoutImages(SyntheticEpisode(info, 5, 6, 2));
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(ep);
  DatasetReader reader(writer.Finalize());
  ExpectEpisodesEqual(reader.ReadEpisode(5), ep);
}

TEST_F(DatasetIoTest, OnDiskLayoutMatchesTheDocumentedSchema) {
  const DatasetInfo info = Info();
  const Episode ep = SyntheticEpisode(info, 0, 10, 3, 33);
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(ep);
  const fs::path path = writer.Finalize();
  h5::QuietErrors quiet;
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  h5::Loc root{file.get(), path.string(), "/"};
  auto shape = [&](const std::string& name) { return h5::DatasetIn(root, name).dims(); };
  using Dims = std::vector<hsize_t>;
  EXPECT_EQ(shape("data/demo_0/obs/front_rgb"), (Dims{10, 12, 16, 3}));
  EXPECT_EQ(shape("data/demo_0/obs/front_depth"), (Dims{10, 12, 16}));
  EXPECT_EQ(shape("data/demo_0/obs/front_mask"), (Dims{10, 12, 16}));
  EXPECT_EQ(shape("data/demo_0/obs/front_extrinsics"), (Dims{10, 4, 4}));
  EXPECT_EQ(shape("data/demo_0/obs/tcp_pose"), (Dims{10, 7}));
  EXPECT_EQ(shape("data/demo_0/obs/gripper_open"), (Dims{10}));
  EXPECT_EQ(shape("data/demo_0/states"), (Dims{10, 33}));
  EXPECT_EQ(shape("data/demo_0/actions"), (Dims{10, 8}));
  EXPECT_EQ(shape("data/demo_0/keyframes/action"), (Dims{3, 8}));
  EXPECT_EQ(shape("data/demo_0/subtask_end_frames"), (Dims{2}));
  // Image datasets: shuffle + deflate, one frame per chunk.
  h5::DatasetIn rgb(root, "data/demo_0/obs/front_rgb");
  EXPECT_EQ(rgb.Filters(), (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE}));
  h5::Handle ds(H5Dopen2(file.get(), "/data/demo_0/obs/front_depth", H5P_DEFAULT));
  h5::Handle dcpl(H5Dget_create_plist(ds.get()));
  hsize_t chunk[3] = {};
  ASSERT_EQ(H5Pget_chunk(dcpl.get(), 3, chunk), 3);
  EXPECT_EQ(chunk[0], 1u);
  EXPECT_EQ(chunk[1], 12u);
  EXPECT_EQ(chunk[2], 16u);
  // Per-frame actions: the next keyframe's [pose, gripper_open].
  std::vector<double> actions(10 * 8);
  h5::DatasetIn(root, "data/demo_0/actions").ReadAll(H5T_NATIVE_DOUBLE, actions.data());
  const auto expected = PerFrameActions(ep);
  for (int t = 0; t < 10; ++t) {
    for (int j = 0; j < 8; ++j) EXPECT_EQ(actions[t * 8 + j], expected[t][j]);
  }
  // Attributes.
  h5::Handle data(H5Gopen2(file.get(), "/data", H5P_DEFAULT));
  h5::Loc data_loc{data.get(), path.string(), "/data"};
  EXPECT_EQ(h5::ReadIntAttr(data_loc, "total"), 10);
  EXPECT_THAT(h5::ReadStringAttr(data_loc, "env_args"), HasSubstr("\"env_name\":\"stack_blocks\""));
  EXPECT_EQ(h5::ReadIntAttr(root, "format_version"), kFormatVersion);
  EXPECT_EQ(h5::ReadStringArrayAttr(root, "camera_names"),
            (std::vector<std::string>{"front", "left_shoulder"}));
}

TEST(PerFrameActionsTest, EachFrameGetsTheNextKeyframe) {
  Episode ep;
  ep.frames.resize(6);
  ep.keyframes = {{.frame_index = 1, .tcp_pose = {1, 0, 0, 0, 0, 0, 1}, .gripper_open = 1},
                  {.frame_index = 4, .tcp_pose = {2, 0, 0, 0, 0, 0, 1}, .gripper_open = 0}};
  const auto actions = PerFrameActions(ep);
  ASSERT_EQ(actions.size(), 6u);
  const std::vector<double> x = {1, 2, 2, 2, 2, 2};  // frames 0 | 1-3 | 4-5 (after the last)
  for (int t = 0; t < 6; ++t) EXPECT_EQ(actions[t][0], x[t]) << "frame " << t;
  EXPECT_EQ(actions[0][7], 1);
  EXPECT_EQ(actions[1][7], 0);
}

TEST_F(DatasetIoTest, SameEpisodeGivesIdenticalBytes) {
  const DatasetInfo info = Info();
  const fs::path a = dir_ / "a", b = dir_ / "b";
  {
    DatasetWriter wa(a, info), wb(b, info);
    for (int i = 0; i < 3; ++i) wa.WriteEpisode(SyntheticEpisode(info, i, 8, 2));
    for (int i = 2; i >= 0; --i) wb.WriteEpisode(SyntheticEpisode(info, i, 8, 2));  // any order
    const std::string first = ReadBytes(wa.EpisodePath(1));
    wa.WriteEpisode(SyntheticEpisode(info, 1, 8, 2));  // rewrite in place
    EXPECT_EQ(ReadBytes(wa.EpisodePath(1)), first);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(ReadBytes(wa.EpisodePath(i)), ReadBytes(wb.EpisodePath(i))) << "episode " << i;
    }
    wa.Finalize();
    wb.Finalize();
  }
  EXPECT_EQ(ReadBytes(a / "stack_blocks.hdf5"), ReadBytes(b / "stack_blocks.hdf5"));
}

TEST_F(DatasetIoTest, CorruptFileErrorNamesTheFile) {
  const fs::path garbage = dir_ / "garbage.hdf5";
  std::ofstream(garbage) << "this is not an HDF5 file";
  std::string msg = ErrorOf<std::runtime_error>([&] { DatasetReader r(garbage); });
  EXPECT_THAT(msg, HasSubstr(garbage.string()));
  EXPECT_THAT(msg, HasSubstr("not an HDF5 file"));

  // A truncated real file (e.g. copied while half-written).
  const DatasetInfo info = Info();
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(SyntheticEpisode(info, 0, 8, 2));
  const std::string bytes = ReadBytes(writer.EpisodePath(0));
  const fs::path truncated = dir_ / "truncated.hdf5";
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  msg = ErrorOf<std::runtime_error>([&] {
    DatasetReader r(truncated);
    r.ReadEpisode(0);
  });
  EXPECT_THAT(msg, HasSubstr(truncated.string()));

  msg = ErrorOf<std::runtime_error>([&] { DatasetReader r(dir_ / "absent.hdf5"); });
  EXPECT_THAT(msg, HasSubstr("absent.hdf5: no such file"));
}

TEST_F(DatasetIoTest, MissingDatasetErrorNamesThePath) {
  const DatasetInfo info = Info();
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(SyntheticEpisode(info, 3, 8, 2));
  const fs::path path = writer.Finalize();
  {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_GE(H5Ldelete(file.get(), "/data/demo_3/obs/left_shoulder_rgb", H5P_DEFAULT), 0);
    ASSERT_GE(H5Ldelete(file.get(), "/data/demo_3/keyframes", H5P_DEFAULT), 0);
  }
  {
    DatasetReader reader(path);
    // Without images the keyframes group is the first missing thing.
    EXPECT_EQ(ErrorOf<std::runtime_error>([&] { reader.ReadEpisode(3, false); }),
              path.string() + ": /data/demo_3/keyframes: missing");
  }
  {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    h5::Handle src(H5Fopen(writer.EpisodePath(3).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    ASSERT_GE(H5Ocopy(src.get(), "/data/demo_3/keyframes", file.get(), "/data/demo_3/keyframes",
                      H5P_DEFAULT, H5P_DEFAULT),
              0);
  }
  DatasetReader repaired(path);
  EXPECT_NO_THROW(repaired.ReadEpisode(3, false));
  EXPECT_EQ(ErrorOf<std::runtime_error>([&] { repaired.ReadEpisode(3); }),
            path.string() + ": /data/demo_3/obs/left_shoulder_rgb: missing");
}

TEST_F(DatasetIoTest, WrongShapeErrorNamesPathAndShapes) {
  const DatasetInfo info = Info();
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(SyntheticEpisode(info, 0, 8, 2));
  const fs::path path = writer.Finalize();
  {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_GE(H5Ldelete(file.get(), "/data/demo_0/obs/tcp_pose", H5P_DEFAULT), 0);
    hsize_t dims[2] = {8, 6};
    h5::Handle space(H5Screate_simple(2, dims, nullptr));
    h5::Handle ds(H5Dcreate2(file.get(), "/data/demo_0/obs/tcp_pose", H5T_IEEE_F64LE, space.get(),
                             H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  }
  DatasetReader reader(path);
  EXPECT_EQ(ErrorOf<std::runtime_error>([&] { reader.ReadEpisode(0); }),
            path.string() + ": /data/demo_0/obs/tcp_pose: expected shape [8, 7], got [8, 6]");
}

TEST_F(DatasetIoTest, InconsistentEpisodesAreRejectedNamingTheField) {
  const DatasetInfo info = Info();
  DatasetWriter writer(dir_, info);
  const Episode good = SyntheticEpisode(info, 0, 8, 2);
  auto reject = [&](const std::function<void(Episode&)>& edit) {
    Episode ep = good;
    edit(ep);
    return ErrorOf<std::invalid_argument>([&] { writer.WriteEpisode(ep); });
  };
  EXPECT_THAT(reject([](Episode& e) { e.frames[3].cameras[1].rgb.pop_back(); }),
              HasSubstr("episode.frames[3].cameras[1] (left_shoulder).rgb"));
  EXPECT_THAT(reject([](Episode& e) { e.frames[2].cameras[0].depth.resize(5); }),
              HasSubstr("episode.frames[2].cameras[0] (front).depth"));
  EXPECT_THAT(reject([](Episode& e) { e.frames[1].cameras[0].mask.clear(); }),
              HasSubstr("episode.frames[1].cameras[0] (front).mask"));
  EXPECT_THAT(reject([](Episode& e) { e.frames[4].cameras.pop_back(); }),
              HasSubstr("episode.frames[4].cameras"));
  EXPECT_THAT(reject([](Episode& e) { e.frames[5].cameras.clear(); }),
              HasSubstr("episode.frames[5].cameras: is empty"));
  EXPECT_THAT(reject([](Episode& e) { e.frames[6].sim_state.push_back(0); }),
              HasSubstr("episode.frames[6].sim_state"));
  EXPECT_THAT(reject([](Episode& e) { e.keyframes[1].frame_index = 8; }),
              HasSubstr("episode.keyframes[1].frame_index: is 8, the episode has 8 frames"));
  EXPECT_THAT(reject([](Episode& e) { e.keyframes[1].frame_index = e.keyframes[0].frame_index; }),
              HasSubstr("episode.keyframes[1].frame_index"));
  EXPECT_THAT(reject([](Episode& e) { e.subtask_end_frames[0] = -1; }),
              HasSubstr("episode.subtask_end_frames[0]"));
  EXPECT_THAT(reject([](Episode& e) { e.frames[2].skill_index = 2; }),
              HasSubstr("episode.frames[2].skill_index"));
  EXPECT_THAT(reject([](Episode& e) { e.task_id = "other"; }), HasSubstr("episode.task_id"));
  EXPECT_THAT(reject([](Episode& e) { e.frames.clear(); }), HasSubstr("episode.frames"));
  EXPECT_THAT(reject([](Episode& e) { e.extra_attributes["seed"] = "1"; }),
              HasSubstr("episode.extra_attributes['seed']"));
  EXPECT_THAT(reject([](Episode& e) { e.skill_instructions.pop_back(); }),
              HasSubstr("episode.skill_instructions"));
  EXPECT_THAT(reject([](Episode& e) { e.frames[1].tcp_pose[3] = std::nan(""); }),
              HasSubstr("episode.frames[1].tcp_pose"));
  // Nothing was committed by the rejected writes.
  EXPECT_TRUE(writer.FinishedEpisodes().empty());
  EXPECT_FALSE(fs::exists(writer.EpisodePath(0)));

  DatasetInfo bad = info;
  bad.cameras[1].name = "front";
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { DatasetWriter w(dir_ / "x", bad); }),
              HasSubstr("info.cameras[1].name: duplicate camera 'front'"));
  bad = info;
  bad.task_id = "a/b";
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { DatasetWriter w(dir_ / "x", bad); }),
              HasSubstr("info.task_id"));
}

TEST_F(DatasetIoTest, LongStringsAndUnicodeSurvive) {
  DatasetInfo info = Info();
  info.scene_xml = std::string(300000, 'x') + "<ünïcödé/>";  // beyond the 64 KiB header limit
  info.created_by = "decobench generate --task 'stack blocks' ✓";
  Episode ep = SyntheticEpisode(info, 0, 4, 1);
  ep.instruction = "stack the 红 block on the 青 block";
  ep.extra_attributes["long"] = std::string(100000, 'y');
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(ep);
  DatasetReader reader(writer.Finalize());
  EXPECT_EQ(reader.info(), info);
  ExpectEpisodesEqual(reader.ReadEpisode(0), ep);
}

}  // namespace
}  // namespace decobench::dataset
