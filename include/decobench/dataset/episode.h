// The in-memory model of a demonstration dataset: plain structs, no simulator dependency.
// docs/dataset.md describes how each field is stored in HDF5.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace decobench::dataset {

// The version of the HDF5 layout written by DatasetWriter (file attribute `format_version`).
// 1: depth stored as float32 metres. 2: depth stored as uint16 millimetres (0 = no surface).
// DatasetReader reads both; DatasetWriter writes only the current one.
inline constexpr int kFormatVersion = 2;

// A camera of the dataset: image size and pinhole parameters (OpenCV convention).
struct CameraSpec {
  std::string name;
  int width = 0;
  int height = 0;
  Eigen::Matrix3d intrinsics = Eigen::Matrix3d::Identity();  // [fx 0 cx; 0 fy cy; 0 0 1]
  double near = 0.0;                                         // clipping planes, metres
  double far = 0.0;

  bool operator==(const CameraSpec& other) const = default;
};

// One camera's images at one frame in their stored form: one HDF5 chunk per image, filtered as
// the dataset declares (shuffle, then deflate at `compression_level`; no filters at level 0),
// with depth already converted to uint16 millimetres. Made by EncodeCameraFrame (image_codec.h)
// so that a recorder can compress while recording; DatasetWriter stores the chunks as they are.
struct EncodedImages {
  int width = 0;
  int height = 0;
  int compression_level = 0;
  std::vector<std::uint8_t> rgb, depth, mask;  // chunk bytes

  bool operator==(const EncodedImages& other) const = default;
};

// One camera's images at one frame.
struct CameraFrame {
  std::vector<std::uint8_t> rgb;   // H*W*3, row-major, row 0 = top of the image
  std::vector<float> depth;        // H*W, metres along the optical axis; `far` = no surface
  std::vector<std::int32_t> mask;  // H*W, MuJoCo geom id, -1 = background
  Eigen::Matrix4d extrinsics = Eigen::Matrix4d::Identity();  // camera-to-world, OpenCV axes
  // Set (and rgb, depth, mask empty) when the images were encoded at record time.
  std::optional<EncodedImages> encoded;

  bool operator==(const CameraFrame& other) const = default;
};

// One recorded control step.
struct Frame {
  double time = 0.0;
  std::array<double, 7> tcp_pose{};  // x y z qx qy qz qw (RLBench order)
  double gripper_open_amount = 0.0;  // metres, mean finger opening
  int gripper_open = 0;              // RLBench binary: 1 if the opening is > 0.9 of full
  std::array<double, 7> joint_positions{};
  std::array<double, 7> joint_velocities{};
  std::array<double, 2> finger_positions{};
  std::vector<double> sim_state;  // flattened full MuJoCo state (sim::State::Flatten())
  int skill_index = 0;            // which scripted skill of the chain is active
  // Aligned with DatasetInfo::cameras, or empty when no images were recorded at this frame.
  std::vector<CameraFrame> cameras;

  bool operator==(const Frame& other) const = default;
};

// A keyframe of the demonstration: the pose reached at `frame_index` and the gripper command.
struct KeyframeAction {
  int frame_index = 0;
  std::array<double, 7> tcp_pose{};  // x y z qx qy qz qw
  int gripper_open = 0;
  int ignore_collisions = 0;
  int skill_index = 0;

  bool operator==(const KeyframeAction& other) const = default;
};

// One demonstration.
struct Episode {
  int index = 0;
  std::string task_id;
  int variation = 0;
  std::string variation_name;
  std::uint64_t seed = 0;
  std::string instruction;
  std::vector<std::string> skill_chain;  // atomic task ids
  std::vector<std::string> skill_instructions;
  bool success = false;
  std::vector<Frame> frames;
  std::vector<KeyframeAction> keyframes;
  std::vector<int> subtask_end_frames;  // MimicGen-style: frame where each skill ended
  // Free-form string attributes stored on the episode group (names must not be reserved ones).
  std::map<std::string, std::string> extra_attributes;

  bool operator==(const Episode& other) const = default;
};

// Everything shared by the episodes of one dataset file (one task).
struct DatasetInfo {
  std::string task_id;
  std::string scene_xml;
  std::vector<CameraSpec> cameras;
  double control_rate_hz = 0.0;
  bool images_at_keyframes_only = false;
  std::string created_by;  // command line that produced the dataset
  // The configuration that produced the episodes (docs/provenance.md): a JSON object of every
  // option that changes them, the task files' hashes and the code version; "" when the writer
  // records none (older files, synthetic data). Resuming requires the same configuration.
  std::string provenance;
  int format_version = kFormatVersion;

  bool operator==(const DatasetInfo& other) const = default;
};

// The 8-D keyframe action [x y z qx qy qz qw gripper_open] of a keyframe.
std::array<double, 8> ActionVector(const KeyframeAction& keyframe);

// Per-frame actions as keyframe learners use them: frame t gets the action of the first keyframe
// with frame_index > t (the last keyframe for frames at or after it); empty without keyframes.
std::vector<std::array<double, 8>> PerFrameActions(const Episode& episode);

// Indices of the frames that carry images (non-empty `cameras`), in increasing order.
std::vector<int> ImageFrameIndices(const Episode& episode);

// Throws std::invalid_argument naming the offending field (e.g. "frames[3].cameras[1].rgb")
// when the episode does not fit `info` or is internally inconsistent.
void ValidateEpisode(const DatasetInfo& info, const Episode& episode);

// Throws std::invalid_argument naming the offending field when `info` is unusable.
void ValidateInfo(const DatasetInfo& info);

// Empty when `a` and `b` describe the same dataset layout and configuration (everything but
// created_by is equal), else a short description of the first difference; for a provenance
// difference the first differing field and both values (`b` is taken as the existing data).
std::string LayoutDifference(const DatasetInfo& a, const DatasetInfo& b);

// Attribute names of an episode group that extra_attributes may not use.
const std::vector<std::string>& ReservedEpisodeAttributes();

}  // namespace decobench::dataset
