// Training of the learned reference policy from atomic datasets (observations, keyframe actions,
// instructions; never the recorded simulator state): demonstrations are grouped by (dataset,
// variation), their keyframes aligned by the gripper-change structure, and every aligned step
// fitted by choosing the reference (a segment recognised by its features, the world or the
// current TCP) and representation that predict the training actions best.
#pragma once

#include <decobench/dataset/episode.h>
#include <decobench/learn/features.h>
#include <decobench/learn/model.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace decobench::learn {

// What a demonstration contributes to training: the observation before every keyframe.
struct DemoObservation {
  std::vector<Segment> segments;
  Pose tcp;
  bool gripper_open = true;
};

struct DemoKeyframe {
  Pose pose;  // TCP target, world frame
  bool gripper_open = true;
  bool ignore_collisions = false;
  DemoObservation after;  // the observation once this keyframe is reached
};

struct Demo {
  std::string dataset;  // atomic dataset task id
  int variation = 0;
  std::string variation_name;
  std::string instruction;
  int episode = 0;
  DemoObservation start;  // at the first frame
  std::vector<DemoKeyframe> keyframes;
};

struct TrainOptions {
  std::vector<std::string> tasks;  // datasets to use (empty: every *.hdf5 in the folder)
  int max_episodes = 0;            // per dataset (0: all)
  SegmentOptions segments;
  double min_presence = 0.3;  // a geom id seeds a reference role when this many samples show it
  int refine_iterations = 3;
  // Steps (other than gripper changes and the last) predicted worse than this are dropped.
  double max_step_position_error = 0.012;  // metres
  double max_step_rotation_error = 0.15;   // radians
  // A target is predicted from its nearest training sample, or a ridge regression on its key
  // reference's position, instead of one offset when that has at most this fraction of the
  // offset's leave-one-out error, over at least `min_exemplars` samples.
  double predictor_gain = 0.8;
  int min_exemplars = 5;
  // Steps that ignore collisions (contact moves) are never dropped for their error.
  bool keep_contact_moves = true;
  // A target whose height differs by at most this from the median in 90 % of the
  // demonstrations keeps that height whatever its reference (PoseTarget::fixed_height).
  double max_fixed_height_spread = 0.002;  // metres
  double ridge = 1e-4;  // m^2 per sample: the regression's shrinkage toward the mean offset
  std::string created_by;
};

// The observation features of one recorded atomic episode (which needs images at its first
// frame and at every keyframe, as decomposed atomic datasets have).
Demo DemoFromEpisode(const dataset::DatasetInfo& info, const dataset::Episode& episode,
                     RobotMask& mask, const SegmentOptions& options = {});

// Progress lines of Train (one per dataset read and per skill fitted).
using TrainProgress = std::function<void(const std::string& line)>;

// Fits the model on demonstrations (deterministic: same demos, same model).
LearnedModel TrainFromDemos(const std::vector<Demo>& demos, const TrainOptions& options,
                            const TrainProgress& progress = nullptr);

// Reads the successful episodes of the atomic datasets of `data_dir` (<task>.hdf5 files; only
// `options.tasks` when given) as demos. Throws std::invalid_argument for a missing folder or a
// requested task without a dataset.
std::vector<Demo> ReadDemos(const std::filesystem::path& data_dir, const TrainOptions& options,
                            const TrainProgress& progress = nullptr);

// ReadDemos, then TrainFromDemos.
LearnedModel Train(const std::filesystem::path& data_dir, const TrainOptions& options,
                   const TrainProgress& progress = nullptr);

// A human-readable summary of a model (skills, steps, chosen references).
std::string DescribeModel(const LearnedModel& model);

}  // namespace decobench::learn
