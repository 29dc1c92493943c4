// Export of DeCoBench HDF5 demonstration datasets into RLBench's folder layout, the training
// data format of RVT-2, PerAct, 3D Diffuser Actor and ARP (docs/export.md):
//   <out>/<task>/variation<N>/variation_descriptions.pkl, variation_number.pkl,
//   episodes/episode<K>/low_dim_obs.pkl (+ the two variation pickles, as PerAct's fork writes),
//   episodes/episode<K>/<camera>_{rgb,depth,mask}/<i>.png
// or, with all_variations, PerAct's <out>/<task>/all_variations/episodes/episode<K>/.
#pragma once

#include <decobench/dataset/episode.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace decobench::task {
class TaskRegistry;
}

namespace decobench::exporter {

// RLBench's DEPTH_SCALE: normalised depth is stored as round(d * (2^24 - 1)) in 24-bit RGB.
inline constexpr double kRlbenchDepthScale = 16777215.0;

// RLBench's depth PNG pixels (H*W*3): metric depth normalised to [0, 1] between near and far
// (clipped), scaled by kRlbenchDepthScale, R the high byte, B the low byte. Background (depth
// at or beyond far) becomes 1.0 = (255, 255, 255), as RLBench's cameras give it.
std::vector<std::uint8_t> EncodeDepthRgb(const std::vector<float>& depth_m, double near,
                                         double far);

// RLBench's RGB-coded mask pixels (H*W*3): handle = R + 256 G + 65536 B (rgb_handles_to_mask),
// with handle = MuJoCo geom id + 1, so background (-1) is 0.
std::vector<std::uint8_t> EncodeMaskRgb(const std::vector<std::int32_t>& mask);

// RLBench's (PyRep's) intrinsics from an OpenCV pinhole matrix: negative focal lengths, same
// principal point; with RlbenchExtrinsics they unproject every pixel to the same world point.
Eigen::Matrix3d RlbenchIntrinsics(const Eigen::Matrix3d& opencv);

// RLBench's camera-to-world matrix (camera x left, y up, z forward) from an OpenCV one (x right,
// y down, z forward): the first two axis columns negated.
Eigen::Matrix4d RlbenchExtrinsics(const Eigen::Matrix4d& opencv_camera_to_world);

// The 4x4 pose matrix of x y z qx qy qz qw (RLBench's gripper_matrix).
Eigen::Matrix4d PoseMatrix(const std::array<double, 7>& pose);

// low_dim_obs.pkl: a pickled rlbench.demo.Demo of one rlbench.backend.observation.Observation
// per frame of `episode` (which must have images at every frame), image fields None.
std::string LowDimPickle(const dataset::DatasetInfo& info, const dataset::Episode& episode,
                         int variation_number);

// variation_descriptions.pkl: a pickled list of str.
std::string DescriptionsPickle(const std::vector<std::string>& descriptions);

// variation_number.pkl: a pickled int.
std::string IntPickle(int value);

// Writes an 8-bit PNG (channels 1-4, row 0 = top) with zlib level `level` (0-9); throws
// std::runtime_error naming `path`.
void WritePngFile(const std::filesystem::path& path, const std::uint8_t* pixels, int width,
                  int height, int channels, int level);

struct RlbenchExportOptions {
  // Dataset files (<task>.hdf5) or folders whose *.hdf5 files are all exported.
  std::vector<std::filesystem::path> inputs;
  // The export folder: must not exist or be empty. Written whole or not at all.
  std::filesystem::path out_dir;
  // PerAct's pre-generated layout instead of one folder per variation:
  // <task>/all_variations/episodes/episode<K>/ (K over all variations, in dataset episode order),
  // each episode with its variation_number.pkl and variation_descriptions.pkl.
  bool all_variations = false;
  // zlib level of the PNGs (RLBench saves with PIL's default, 6).
  int png_level = 6;
  // When set and it has the dataset's task: a variation's descriptions are the task's
  // instructions of that variation (every paraphrase, as RLBench lists them), provided every
  // episode's instruction is one of them; otherwise the distinct instructions of its episodes.
  const task::TaskRegistry* registry = nullptr;
};

struct RlbenchExportSummary {
  int tasks = 0;
  int variations = 0;
  int episodes = 0;
  int skipped_unsuccessful = 0;  // RLBench keeps only successful demonstrations
  std::int64_t frames = 0;
  std::int64_t bytes = 0;  // size of every file written
};

// Exports every input dataset into options.out_dir. Everything is written into a temporary
// sibling folder that is renamed to out_dir at the end; on any error it is removed and nothing
// under out_dir changes. Throws std::runtime_error / std::invalid_argument naming the file and
// what to do (a corrupt or unreadable dataset, images only at keyframes or none, out_dir not
// empty, two datasets of one task). `progress` receives one line per exported episode.
RlbenchExportSummary ExportRlbench(const RlbenchExportOptions& options,
                                   const std::function<void(const std::string&)>& progress = {});

}  // namespace decobench::exporter
