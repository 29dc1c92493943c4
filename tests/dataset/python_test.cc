// The files are readable by plain h5py: scripts/python/read_dataset.py --check and value checks.
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/image_codec.h>
#include <decobench/dataset/synthetic.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";

fs::path RepoDir() { return fs::path(DECOBENCH_TEST_DATA_DIR).parent_path().parent_path(); }

// Runs a shell command; returns its exit status and appends its output to `output`.
int RunCommand(const std::string& command, std::string* output) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) output->append(buffer, n);
  int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class DatasetPythonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string out;
    if (!fs::exists(kPython) ||
        RunCommand(fmt::format("{} -c 'import h5py, numpy'", kPython), &out) != 0) {
      GTEST_SKIP() << kPython << " cannot import h5py/numpy (apt-get install python3-h5py "
                   << "python3-numpy): " << out;
    }
    dir_ = fs::temp_directory_path() / ("decobench_dataset_py_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    script_ = RepoDir() / "scripts" / "python" / "read_dataset.py";
    ASSERT_TRUE(fs::exists(script_)) << script_;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_, script_;
};

TEST_F(DatasetPythonTest, ReadDatasetScriptAcceptsWrittenFiles) {
  for (bool keyframes_only : {false, true}) {
    const DatasetInfo info =
        SyntheticInfo(keyframes_only ? "kf_task" : "full_task", 2, 16, 12, keyframes_only);
    DatasetWriter writer(dir_, info);
    for (int i = 0; i < 3; ++i) writer.WriteEpisode(SyntheticEpisode(info, i, 10, 3));
    const fs::path merged = writer.Finalize();
    std::string out;
    std::string cmd = fmt::format("{} {} --check --expect-demos 3 {}", kPython, script_.string(),
                                  merged.string());
    EXPECT_EQ(RunCommand(cmd, &out), 0) << cmd << "\n" << out;
    EXPECT_NE(out.find("OK " + merged.string() + ": 3 demos, 30 frames"), std::string::npos) << out;
    out.clear();
    // A per-episode staging file is a valid dataset of its own.
    cmd = fmt::format("{} {} --check --expect-demos 1 {}", kPython, script_.string(),
                      writer.EpisodePath(1).string());
    EXPECT_EQ(RunCommand(cmd, &out), 0) << cmd << "\n" << out;
    out.clear();
    // The inspector (no --check) runs too.
    EXPECT_EQ(
        RunCommand(fmt::format("{} {} {} --demo 1", kPython, script_.string(), merged.string()),
                   &out),
        0)
        << out;
  }
}

TEST_F(DatasetPythonTest, CheckRejectsABrokenFile) {
  fs::create_directories(dir_);
  const fs::path garbage = dir_ / "garbage.hdf5";
  std::ofstream(garbage) << "not hdf5";
  std::string out;
  EXPECT_EQ(RunCommand(fmt::format("{} {} --check {}", kPython, script_.string(), garbage.string()),
                       &out),
            1)
      << out;
  EXPECT_NE(out.find("ERROR " + garbage.string()), std::string::npos) << out;
}

TEST_F(DatasetPythonTest, ValuesTypesAndFiltersAsH5pySeesThem) {
  const DatasetInfo info = SyntheticInfo("values", 2, 16, 12, /*keyframes_only=*/true);
  const Episode ep = SyntheticEpisode(info, 2, 10, 3);
  DatasetWriter writer(dir_, info);
  writer.WriteEpisode(ep);
  const fs::path merged = writer.Finalize();
  const std::vector<int> rows = ImageFrameIndices(ep);
  const CameraFrame& cam = ep.frames[rows[2]].cameras[1];  // left_shoulder at its 3rd image
  const int px = 5 * 16 + 7;                               // row 5, column 7
  const std::string code = fmt::format(
      R"(
import h5py, json, numpy as np, sys
f = h5py.File("{path}", "r")
assert f.attrs["task_id"] == "values" and isinstance(f.attrs["task_id"], str)
kf_only = f.attrs["images_at_keyframes_only"]
assert kf_only == True and isinstance(kf_only, np.bool_), type(kf_only)
assert list(f.attrs["camera_names"]) == ["front", "left_shoulder"], f.attrs["camera_names"]
assert f["cameras/left_shoulder"].attrs["intrinsics"].shape == (3, 3)
assert json.loads(f["data"].attrs["env_args"])["env_name"] == "values"
d = f["data/demo_2"]
assert d.attrs["num_samples"] == 10 and d.attrs["seed"] == np.uint64({seed})
assert d.attrs["success"] == {success} and isinstance(d.attrs["success"], np.bool_)
assert json.loads(d.attrs["skill_chain"]) == ["pick_block", "place_in_bowl"]
assert d.attrs["note"] == "ünïcödé ok"
o = d["obs"]
assert list(o["image_frame_index"][()]) == {rows}
rgb = o["left_shoulder_rgb"]
assert rgb.shape == (4, 12, 16, 3) and rgb.dtype == np.uint8
assert rgb.compression == "gzip" and rgb.compression_opts == {level} and rgb.shuffle
assert rgb.chunks == (1, 12, 16, 3)
assert list(rgb[2, 5, 7]) == [{r}, {g}, {b}], rgb[2, 5, 7]
depth = o["left_shoulder_depth"]
assert depth.dtype == np.uint16 and depth[2, 5, 7] == {depth_mm}, depth[2, 5, 7]
assert depth.attrs["scale"] == 0.001 and depth.shuffle and depth.compression == "gzip"
assert (depth[2] == 0).any(), "pixels without a surface are stored as 0"
assert o["left_shoulder_mask"][2, 5, 7] == {mask}
assert np.array_equal(o["left_shoulder_extrinsics"][2], np.array({extr}))
assert np.array_equal(o["tcp_pose"][4], np.array({tcp}))
assert np.array_equal(d["keyframes/frame_index"][()], np.array({kf}))
assert d["actions"].shape == (10, 8) and d["states"].shape == (10, 40)
print("values ok")
)",
      fmt::arg("path", merged.string()), fmt::arg("seed", ep.seed),
      fmt::arg("success", ep.success ? "True" : "False"),
      fmt::arg("rows", fmt::format("[{}]", fmt::join(rows, ", "))), fmt::arg("r", cam.rgb[3 * px]),
      fmt::arg("g", cam.rgb[3 * px + 1]), fmt::arg("b", cam.rgb[3 * px + 2]),
      fmt::arg("depth_mm", EncodeDepth(cam.depth[px], info.cameras[1].far)),
      fmt::arg("level", WriterOptions{}.compression_level), fmt::arg("mask", cam.mask[px]),
      fmt::arg("extr",
               [&] {
                 std::string s = "[";
                 for (int r = 0; r < 4; ++r) {
                   s += fmt::format("[{}, {}, {}, {}],", cam.extrinsics(r, 0), cam.extrinsics(r, 1),
                                    cam.extrinsics(r, 2), cam.extrinsics(r, 3));
                 }
                 return s + "]";
               }()),
      fmt::arg("tcp",
               [&] {
                 std::string s = "[";
                 for (double v : ep.frames[4].tcp_pose) s += fmt::format("{},", v);
                 return s + "]";
               }()),
      fmt::arg("kf", fmt::format("[{}, {}, {}]", ep.keyframes[0].frame_index,
                                 ep.keyframes[1].frame_index, ep.keyframes[2].frame_index)));
  const fs::path script = dir_ / "check_values.py";
  std::ofstream(script) << code;
  std::string out;
  EXPECT_EQ(RunCommand(fmt::format("{} {}", kPython, script.string()), &out), 0) << out;
  EXPECT_NE(out.find("values ok"), std::string::npos) << out;
}

}  // namespace
}  // namespace decobench::dataset
