// The learned reference policy's model: per atomic skill (an instruction cluster of the training
// set), a sequence of keyframe steps; each step predicts the next TCP pose relative to a reference
// segment of the observation (or the world, or the current TCP), the gripper state, the
// collision flag, and where the skill will end (its goal pose). docs/learned_policy.md describes
// the method and the JSON file format.
#pragma once

#include <decobench/learn/features.h>
#include <decobench/sim/pose.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::learn {

// "format" of a model file.
inline constexpr const char* kModelFormat = "decobench-learned-policy";
// "version" of the model files this build writes and reads.
inline constexpr int kModelVersion = 3;

// A model file that cannot be used: the message names the file and the field.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How a position is predicted.
enum class PositionMode {
  kWorld,       // a fixed world position
  kTcp,         // the current TCP position plus a world-axis offset
  kSegment,     // the reference segment's centroid plus a world-axis offset
  kSegmentYaw,  // the centroid plus an offset turned with the segment's yaw
};
// How an orientation is predicted.
enum class RotationMode {
  kWorld,       // a fixed world orientation
  kTcp,         // the current TCP orientation times a relative rotation
  kSegmentYaw,  // a rotation about world z by the segment's yaw, then a fixed rotation
};
// "world", "tcp", "segment", "segment_yaw".
const char* PositionModeName(PositionMode mode);
const char* RotationModeName(RotationMode mode);

// Recognises a reference segment by its features: a diagonal Gaussian; the best candidate wins.
struct SegmentMatcher {
  FeatureVector mean = FeatureVector::Zero();
  FeatureVector stddev = FeatureVector::Ones();
  int training_geom = -1;   // most frequent geom id of the reference in training (report only)
  double hit_rate = 0.0;    // fraction of training samples where the best candidate was it
  double max_distance = 0;  // largest mean squared z-score of a training pick (reports)

  // Mean squared z-score of a segment's features (0 = the mean itself).
  double Distance(const Segment& segment) const;
  // Index of the best candidate in `segments`, or -1 when there is none.
  int Best(const std::vector<Segment>& segments, double* distance = nullptr) const;
};

// One training sample of a pose target, kept for nearest-neighbour prediction: where its key
// reference segment was, and the target in the target's position and rotation frames.
struct Exemplar {
  Eigen::Vector3d key = Eigen::Vector3d::Zero();     // the key reference's centroid, world
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // as `PoseTarget::offset`
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // as `PoseTarget::rotation`
};

// How a pose target's offset and rotation are chosen.
enum class Predictor { kSingle, kNearest, kLinear };
// "single", "nearest", "linear".
const char* PredictorName(Predictor predictor);

// `PredictPose`'s `candidate` for the target's ridge regression.
inline constexpr int kLinearCandidate = -2;

// How one pose (a keyframe target, or the skill's goal) is predicted from an observation.
struct PoseTarget {
  PositionMode position_mode = PositionMode::kWorld;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // meaning per mode
  std::optional<SegmentMatcher> position_reference;  // for the segment modes
  double position_yaw_center = 0.0;  // the segment yaw's equivalent nearest this is used
  double position_error = 0.0;       // mean training error, metres
  // The height every demonstration went to (a shelf, the table, a handle at a fixed height):
  // when set, it replaces the predicted z (a partly hidden reference shifts its centroid, the
  // world does not).
  std::optional<double> fixed_height;

  RotationMode rotation_mode = RotationMode::kWorld;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // meaning per mode
  std::optional<SegmentMatcher> rotation_reference;
  double rotation_yaw_center = 0.0;
  // Mean training orientation: of the gripper's two equivalent orientations (it is symmetric
  // about its approach axis) the prediction uses the one nearer this.
  Eigen::Quaterniond world_mean = Eigen::Quaterniond::Identity();
  double rotation_error = 0.0;  // mean training error, radians

  // How the offset and rotation are chosen (training picks the one with the lowest
  // leave-one-out error): one value for all observations, the training sample whose key
  // reference (the position reference, else the rotation reference) lay nearest the observed
  // one, or a ridge regression on the key's position. The demonstrator chose e.g. the approach
  // height and tilt per episode: a farther block gets the approach of a demonstration with a far
  // block, or a regression that extrapolates the trend.
  Predictor predictor = Predictor::kSingle;
  // Every training sample with a key (also the fallbacks of the reach check); empty without a
  // key reference.
  std::vector<Exemplar> exemplars;
  Eigen::Vector3d key_mean = Eigen::Vector3d::Zero();
  // Rows: offset x y z, rotation vector x y z (relative to `rotation`); columns: key - key_mean
  // (3), 1. Zero unless fitted.
  Eigen::Matrix<double, 6, 4> linear = Eigen::Matrix<double, 6, 4>::Zero();
  bool has_linear = false;
  const SegmentMatcher* KeyReference() const;
};

// One keyframe step of a skill.
struct StepModel {
  PoseTarget action;  // the next keyframe's TCP pose
  PoseTarget goal;    // the skill's last keyframe, predicted from the same observation
  bool gripper_open = true;
  bool ignore_collisions = false;
  double gripper_open_vote = 1.0;       // fraction of training samples with the gripper open
  double ignore_collisions_vote = 0.0;  // fraction that ignored collisions
};

// One atomic skill: every demonstration of one (dataset, variation) of the training set.
struct SkillModel {
  std::string dataset;  // atomic dataset (task id) it was learned from
  int variation = 0;
  std::string variation_name;
  std::vector<std::string> instructions;  // the instructions of its demonstrations
  int episodes = 0;                       // demonstrations used
  int dropped = 0;                        // left out (gripper structure unlike the others)
  std::vector<StepModel> steps;
};

struct LearnedModel {
  int version = kModelVersion;
  std::string created_by;
  std::vector<SkillModel> skills;
};

// Writes `model` as JSON to `path` atomically (temporary file in the same folder + rename).
void SaveModel(const LearnedModel& model, const std::filesystem::path& path);
// Reads a model file; throws ModelError naming the file and the field that is wrong.
LearnedModel LoadModel(const std::filesystem::path& path);
// Parses model JSON text; `label` names the source in errors.
LearnedModel ParseModel(const std::string& text, const std::string& label);
// The model as JSON text.
std::string ModelToJson(const LearnedModel& model);

// The prediction of a pose target on an observation's segments, or nullopt with `why` set when
// a segment mode finds no candidate. `exemplar` >= 0 uses that exemplar's offset and rotation
// instead of the target's own prediction (-1: the target's predictor; kLinearCandidate: its
// regression).
std::optional<Pose> PredictPose(const PoseTarget& target, const std::vector<Segment>& segments,
                                const Pose& tcp, std::string* why, int exemplar = -1);
// Indices of the target's exemplars by increasing distance of their key to the observed key
// reference (at most `k`; empty without exemplars or when no segment is seen).
std::vector<int> NearestExemplars(const PoseTarget& target, const std::vector<Segment>& segments,
                                  int k);

// Rotation about world z by `yaw`.
Eigen::Quaterniond YawRotation(double yaw);
// The equivalent of `yaw` (modulo `period`) nearest `center`.
double NearestEquivalent(double yaw, double period, double center);
// `q` turned half a turn about its own z axis (the gripper's symmetry).
Eigen::Quaterniond Flipped(const Eigen::Quaterniond& q);
// Angle between two gripper orientations, taking the symmetry into account.
double GripperAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// Maps instructions to skills: an exact (case- and space-insensitive) match, else in two levels
// learned from the training set: the dataset (what to do) by the highest TF-IDF cosine
// similarity with the variation words left out, then the variation (which drawer, which
// grocery) among those whose label words the instruction names, by the full TF-IDF similarity.
// Variation words: the words of the training set's variation labels of datasets with several
// variations ("top", "strawberry jello"). An unseen paraphrase of one variation ("open the top
// drawer" when only "open the bottom drawer" was trained with that wording) thus maps to the
// right dataset and variation.
class InstructionIndex {
 public:
  explicit InstructionIndex(const LearnedModel& model);
  struct Match {
    int skill = -1;      // -1: no instruction shares a word
    double score = 0.0;  // 1 for exact matches
    bool exact = false;
    std::string nearest;  // the training instruction matched
  };
  Match Find(const std::string& instruction) const;

 private:
  std::vector<std::string> texts_;
  std::vector<int> skills_;
  std::vector<std::vector<std::pair<int, double>>> vectors_;  // sparse, unit length

  // TF-IDF over token lists: of the full instructions, and of the stripped ones (the dataset
  // level).
  struct TfIdf {
    std::vector<std::string> vocabulary;  // sorted
    std::vector<double> idf;
    void Fit(const std::vector<std::vector<std::string>>& docs);
    std::vector<std::pair<int, double>> Vector(const std::vector<std::string>& tokens) const;
  };
  std::vector<std::string> Strip(const std::vector<std::string>& tokens) const;
  std::vector<std::string> variation_words_;              // sorted, of every dataset
  std::vector<std::vector<std::string>> skill_specific_;  // per skill, sorted
  std::vector<std::string> skill_dataset_;                // per skill
  TfIdf full_;
  TfIdf stripped_;
  std::vector<std::vector<std::pair<int, double>>> stripped_vectors_;  // per training text
  // Per skill: a label word of it occurs in another variation's training instructions.
  std::vector<bool> label_ambiguous_;
};

}  // namespace decobench::learn
