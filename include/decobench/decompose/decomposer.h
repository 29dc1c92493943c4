// Physical-interaction task decomposition (DeCo §III-B): source demonstrations → keyframes →
// interaction segments → labels from the declared atomic chain, checked on the recorded
// simulator state → atomic datasets (same HDF5 schema) and an instruction library.
// docs/decomposition.md is the user's description of every rule and file.
#pragma once

#include <decobench/dataset/episode.h>
#include <decobench/decompose/atomic_checks.h>
#include <decobench/decompose/keyframes.h>
#include <decobench/decompose/segmentation.h>
#include <decobench/sim/pose.h>
#include <decobench/task/task_spec.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace decobench::decompose {

// Dataset task id of a segment: the atomic task id (full), or "<atomic>_half1" (the closing
// half) / "<atomic>_half2" (the opening half).
std::string DatasetTaskId(const std::string& atomic_task, int half);

struct DecomposeOptions {
  Granularity granularity = Granularity::kFull;
  KeyframeOptions keyframes;
  // Frames of a closing after which the fingers count as settled: the opening changed by less
  // than this between consecutive frames (metres).
  double settled_finger_step = 2e-4;
  // Sources recorded with images at keyframes only get images rendered (from the recorded state)
  // at every discovered keyframe and segment start that lacks them, so keyframe learners find an
  // observation at each keyframe they discover.
  bool render_missing_images = true;
  // A keyframe move that starts or ends with the robot this close to the scene (in the executor's
  // collision world, on top of its own padding) is a contact move and ignores collisions: the
  // executor's IK reaches a recorded pose only within a millimetre, and a checked move into
  // contact is refused.
  double contact_padding = 0.002;
  int compression_level = 4;
  bool durable = true;  // fsync the written files (DatasetWriter)
  std::string created_by = "decobench decompose";
};

// One segment of a source episode with its label and the outcome of its check.
struct LabelledSegment {
  Segment segment;
  int step_index = -1;  // chain step the segment is labelled with (-1: none)
  task::AtomicStep step;
  std::string dataset_task;  // DatasetTaskId(step.task, segment.half)
  bool valid = false;
  std::string reason;    // why the segment is left out ("" when valid)
  int grasp_frame = -1;  // source frame at which the closed fingers had settled
  Pose start_pose;       // TCP at the first frame, robot base frame
  Pose goal_pose;        // TCP at the last keyframe, robot base frame
  Pose goal_in_frame;    // the same TCP in the goal frame (AtomicChecks::GoalFrame)
  std::string goal_frame;
};

// The decomposition of one source episode.
struct EpisodeDecomposition {
  std::string source;  // "<file>#<episode>" for messages
  std::string task_id;
  int episode = 0;
  int variation = 0;
  std::vector<int> keyframes;  // discovered, source frame indices
  Segmentation segmentation;
  std::vector<LabelledSegment> segments;
  // Why the whole episode is left out (unknown task or variation, failed demonstration, chain
  // that does not match); empty when its segments were labelled and checked.
  std::string rejected;
  // Remarks that do not reject anything, e.g. a recorded skill_chain that differs from the
  // declared chain the labels come from.
  std::vector<std::string> notes;
};

// Decomposes single episodes of one scene model (no files written). Not thread-safe.
class EpisodeDecomposer {
 public:
  // `model` is the scene the episodes were recorded in (e.g. compiled from the dataset's
  // scene_xml).
  EpisodeDecomposer(const task::TaskRegistry& registry, sim::ModelPtr model, DecomposeOptions options = {});
  ~EpisodeDecomposer();

  // Discovers keyframes, segments, labels each segment from the task's declared chain and checks
  // it on the recorded states. `source` names the episode in messages.
  EpisodeDecomposition Decompose(const dataset::Episode& episode, const std::string& source);

  // The atomic-dataset episode of a valid segment: frames and keyframes re-indexed, atomic
  // instruction (paraphrase `instruction_choice` modulo their number), variation, chain, and
  // extra attributes naming the source, the goal and start poses.
  dataset::Episode AtomicEpisode(const dataset::Episode& source, const EpisodeDecomposition& d,
                                 const LabelledSegment& segment, int index, int instruction_choice);

  // Renders images at `frames` (indices into episode.frames) that have none, from their
  // recorded states, with the given dataset cameras; returns how many frames it rendered.
  int RenderMissingImages(dataset::Episode& episode, const std::vector<int>& frames,
                          const std::vector<dataset::CameraSpec>& cameras);

  // The checks bound to this decomposer's model.
  AtomicChecks& checks();
  const DecomposeOptions& options() const { return options_; }

 private:
  // Restores a recorded frame's simulator state and recomputes positions and contacts.
  void Restore(const dataset::Frame& frame, const std::string& where);
  void Check(const dataset::Episode& episode, const EpisodeDecomposition& d, LabelledSegment& s);
  // True when the robot at the frame's recorded state comes within options.contact_padding of the
  // scene in a collision world like the executor's (held bodies attached).
  bool InContact(const dataset::Frame& frame);

  const task::TaskRegistry& registry_;
  DecomposeOptions options_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Goal-pose statistics of a set of poses (instruction library).
struct PoseStats {
  int count = 0;
  Eigen::Vector3d position_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_std = Eigen::Vector3d::Zero();                // per axis, population std
  Eigen::Quaterniond orientation_mean = Eigen::Quaterniond::Identity();  // sign-aligned average
  double orientation_std_deg = 0.0;                                      // RMS angle to the mean orientation
};
// With symmetric_about_z, an orientation and the same turned half a turn about its own z axis
// count as equal (the parallel gripper about its approach axis: TCP poses from either side of a
// grasp are the same grasp) and the mean is taken over the nearest representatives.
PoseStats ComputePoseStats(const std::vector<Pose>& poses, bool symmetric_about_z = false);

// What one run of Decompose() did.
struct DecomposeReport {
  Granularity granularity = Granularity::kFull;
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path out_dir;
  std::vector<EpisodeDecomposition> episodes;          // every source episode, in input order
  std::map<std::string, int> episodes_written;         // dataset task id → atomic episodes
  std::map<std::string, std::filesystem::path> files;  // dataset task id → written file
  std::filesystem::path library;                       // the instruction library file
  int images_rendered = 0;                             // source frames given images (render_missing_images)
  double seconds = 0.0;                                // wall time of the whole run

  int NumSegments() const;
  int NumValidSegments() const;
  int NumRejectedEpisodes() const;
  // Markdown: per source task the episodes, segments and validated fraction; per atomic task
  // the episodes written; every left-out episode and segment with its reason.
  std::string ToMarkdown() const;
};

// The demonstration files to decompose: every "*.hdf5" directly inside each directory of `in`
// (sorted) and every file given as such. Throws std::invalid_argument naming a path that does
// not exist or a directory without datasets.
std::vector<std::filesystem::path> ListInputs(const std::vector<std::filesystem::path>& in);

// Decomposes every episode of `inputs` and writes <out_dir>/<dataset task>.hdf5 (replacing an
// earlier decomposition of the same task in out_dir) and <out_dir>/instruction_library.json.
// Throws std::invalid_argument when out_dir is the folder of an input, and std::runtime_error
// naming the file for an unreadable or corrupt input, a task missing
// from the registry, or sources of one atomic task with different layouts; episodes and segments
// that fail their checks are reported in the result and left out.
DecomposeReport Decompose(const std::vector<std::filesystem::path>& inputs,
                          const std::filesystem::path& out_dir, const task::TaskRegistry& registry,
                          const DecomposeOptions& options = {});

}  // namespace decobench::decompose
