// Object-centric features of the learned reference policy: the fused four-camera point cloud of an
// observation split into segments (one per geom id of the segmentation), with the robot's own
// points removed using only proprioception, and a small descriptor per segment (where it is, how
// big, which colour, how it is turned) that a matcher can recognise the same object by in a new
// scene, whatever its geom id there.
#pragma once

#include <decobench/dataset/episode.h>
#include <decobench/policy/observation.h>
#include <decobench/sim/model.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

namespace decobench::learn {

// Number of entries of a segment's feature vector (Segment::Features).
inline constexpr int kFeatureDim = 10;
using FeatureVector = Eigen::Matrix<double, kFeatureDim, 1>;
// Names of the feature entries, in order (for model files and reports).
const std::array<const char*, kFeatureDim>& FeatureNames();

// One object part seen in an observation.
struct Segment {
  int geom_id = -1;  // id in this scene's segmentation (scene-specific; never used to match)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mean of the points, world frame
  // Footprint: long and short side of the minimum-area rectangle around the xy points; height:
  // the z range (5th..95th percentile).
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  double yaw = 0.0;         // direction of the footprint's long side, in [0, yaw_period)
  double yaw_period = 0.0;  // M_PI for elongated footprints, M_PI / 2 for near-square ones
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();  // mean colour, 0..1
  int count = 0;                                  // points

  // centroid (3), extent (3), rgb (3), log(count).
  FeatureVector Features() const;
};

// Options of ExtractSegments.
struct SegmentOptions {
  int min_points = 6;            // smaller segments are noise (a few pixels at an edge)
  double robot_margin = 0.012;   // metres around the robot's geoms that count as robot
  double robot_fraction = 0.5;   // a segment with more of its points on the robot is the robot
  double max_distance = 1.6;     // metres from the robot base: farther points are the room
};

// Marks points that lie on the robot (within a margin of its geoms) at a configuration given by
// proprioception, using the robot-only model (assets/robot/panda.xml), never the scene. Holds
// scratch data: one per thread.
class RobotMask {
 public:
  // Loads the robot-only model; throws sim::MujocoError if it is missing.
  RobotMask();
  ~RobotMask();
  RobotMask(const RobotMask&) = delete;
  RobotMask& operator=(const RobotMask&) = delete;

  // Poses the robot at the observed joints and finger opening.
  void SetConfiguration(const std::array<double, 7>& joints, double finger_opening);
  // True when `p` (world) is within `margin` of a robot geom at the current configuration.
  bool Contains(const Eigen::Vector3d& p, double margin) const;
  // World position of the robot base.
  Eigen::Vector3d BasePosition() const;

 private:
  sim::ModelPtr model_;
  mjData* data_ = nullptr;
  std::vector<int> geoms_;
  int base_body_ = 0;
};

// The segments of an observation (needs depth and segmentation on every camera; an observation
// without cameras has no segments). Sorted by geom id. Throws std::invalid_argument when a
// camera lacks depth or segmentation.
std::vector<Segment> ExtractSegments(const policy::Observation& observation, RobotMask& mask,
                                     const SegmentOptions& options = {});

// The observation a policy would have seen at a recorded frame (cameras from the dataset's
// images: needs a frame with images).
policy::Observation ObservationFromFrame(const dataset::DatasetInfo& info,
                                         const dataset::Frame& frame);

// Angle wrapped to [0, period).
double WrapPositive(double angle, double period);

}  // namespace decobench::learn
