// What a policy sees at a keyframe: the four RLBench cameras (RGB, depth, segmentation,
// calibration) and the robot's proprioception (TCP pose, gripper, joints), captured from one
// simulation.
#pragma once

#include <decobench/render/camera_frame.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/panda.h>
#include <decobench/sim/pose.h>
#include <decobench/sim/simulation.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace decobench::policy {

// One observation (facts sheet §4). Cameras are empty when it was captured without images.
struct Observation {
  // Rendered cameras in the source's camera order (front, left_shoulder, right_shoulder, wrist by
  // default): RGB, metric depth, geom segmentation, intrinsics, camera-to-world extrinsics.
  std::vector<render::CameraFrame> cameras;
  Pose tcp_pose;                     // world frame
  double gripper_open_amount = 0.0;  // mean finger opening in metres (0 closed .. 0.04 open)
  bool gripper_open = true;          // RLBench rule: amount > 0.9 of fully open
  std::array<double, robot::kArmDof> joint_positions{};   // rad
  std::array<double, robot::kArmDof> joint_velocities{};  // rad/s
  double time = 0.0;                                      // simulated seconds

  // The frame of camera `name`, or nullptr when the observation has no such camera.
  const render::CameraFrame* Camera(const std::string& name) const;
  // Names of the cameras in order.
  std::vector<std::string> CameraNames() const;
};

// RLBench's binary gripper state for a finger opening in metres (> 0.9 of fully open).
bool GripperOpenFromAmount(double open_amount);

// Captures observations of one simulation. Not thread-safe; one per simulation.
class ObservationSource {
 public:
  // Binds to `sim` and `renderer` (both must outlive the source; `renderer` may be null for
  // observations without images). Throws sim::MujocoError when the scene has no Panda.
  ObservationSource(const sim::Simulation& sim, render::Renderer* renderer,
                    std::vector<render::CameraSpec> cameras = render::RlbenchCameras(),
                    render::Channels channels = {});

  // Proprioception and, with a renderer and `with_cameras`, every camera of the current state.
  // Reads the simulation only: positions are those MuJoCo computed in the last step (as the
  // recorder stores them).
  Observation Capture(bool with_cameras = true);

  const std::vector<render::CameraSpec>& cameras() const { return cameras_; }
  bool renders() const { return renderer_ != nullptr; }

 private:
  const sim::Simulation& sim_;
  render::Renderer* renderer_;
  std::vector<render::CameraSpec> cameras_;
  render::Channels channels_;
  robot::PandaHandles handles_;
};

// Which points FusedPointCloud keeps.
struct PointCloudFilter {
  std::vector<int> exclude_geoms;           // geom ids dropped
  std::vector<int> exclude_bodies;          // body ids dropped with every body below them (e.g. the
                                            // Panda base drops the whole arm and hand)
  bool drop_unsegmented = false;            // drop points whose pixel shows no geom
  std::optional<Eigen::AlignedBox3f> crop;  // keep only points inside this world box
};

// Points of every camera of an observation in the world frame.
struct FusedPointCloud {
  Eigen::Matrix3Xf points;            // 3 x N, metres
  std::vector<int32_t> geom_ids;      // geom of each point's pixel (render::kBackgroundId: none)
  std::vector<std::int16_t> cameras;  // index into Observation::cameras of each point
  int size() const { return static_cast<int>(points.cols()); }
};

// Fuses the world-frame point clouds of every camera of `observation` (which must carry depth;
// segmentation is needed to exclude geoms or bodies). `model` maps geoms to bodies and may be
// null when no bodies are excluded. Throws std::invalid_argument when a camera lacks the channel
// the filter needs.
FusedPointCloud FusePointClouds(const Observation& observation, const mjModel* model,
                                const PointCloudFilter& filter = {});

}  // namespace decobench::policy
