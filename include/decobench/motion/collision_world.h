// Collision checking of the Panda arm against itself, the scene and an optional point cloud, using
// FCL on geometry taken one-to-one from the MuJoCo model (one FCL object per MuJoCo geom) and
// MuJoCo's own forward kinematics, so that the planner sees exactly what the simulator simulates.
#pragma once

#include <decobench/sim/model.h>

#include <Eigen/Core>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace decobench::motion {

// A configuration of the 7 arm joints (panda_joint1..7), in radians.
using JointVector = Eigen::Matrix<double, 7, 1>;

// Raised for invalid models (unsupported geom types, missing bodies or joints) and invalid calls.
class CollisionWorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CollisionWorldOptions {
  // Root of the robot's kinematic subtree: every geom below it (inclusive) is a robot geom, every
  // other geom is scene. The root body's own geoms (the static base) are never checked against
  // the scene, since the base stands on the table.
  std::string root_body = "panda_link0";
  // The 7 planned joints, in configuration order. Each must be a hinge or slide joint.
  std::vector<std::string> arm_joints = {"panda_joint1", "panda_joint2", "panda_joint3",
                                         "panda_joint4", "panda_joint5", "panda_joint6",
                                         "panda_joint7"};
  // Finger joints set together by SetFingerPosition(); may be empty.
  std::vector<std::string> finger_joints = {"panda_finger_joint1", "panda_finger_joint2"};
  // Body that grasped objects are attached to by AttachBody(). Attached geoms are not checked
  // against this body's subtree (hand and fingers).
  std::string hand_body = "panda_hand";
  // Safety margin in metres added to every robot and attached geom for checks against the scene
  // and the point cloud (spheres/capsules/cylinders grow their radius, boxes their half-sizes).
  // Self-collision checks use the unpadded geometry.
  double padding = 0.0;
  // Attached geoms are shrunk by this much (m) for their checks against the scene and the point
  // cloud, so that an object still resting on the table when grasped (MuJoCo contacts penetrate
  // ~1 mm) does not make the grasp configuration invalid. Plans may thus press an attached object
  // up to this deep into an obstacle.
  double attached_contact_tolerance = 0.002;
  // Additional robot body pairs (by body name) never checked against each other.
  std::vector<std::pair<std::string, std::string>> excluded_body_pairs;
  // When false (default), geoms with contype == conaffinity == 0 (visual only) are ignored.
  bool include_visual_geoms = false;
  // When true, colliding mesh/hfield geoms are skipped (listed by SkippedGeoms()) instead of
  // raising CollisionWorldError. DeCoBench scenes are built from primitives only.
  bool skip_unsupported_geoms = false;
};

// What a collision check found: the first colliding pair, named from the model.
struct CollisionReport {
  enum class Kind {
    kNone,           // no collision
    kRobotScene,     // a robot geom against a scene geom
    kSelf,           // two robot geoms
    kAttachedScene,  // an attached (grasped) geom against a scene geom
    kAttachedRobot,  // an attached geom against a robot geom
    kPointCloud,     // a robot or attached geom against the point-cloud obstacle
  };
  Kind kind = Kind::kNone;
  // Geom ids and names; id -1 and name "point_cloud" stand for the point-cloud obstacle.
  int geom_a = -1;
  int geom_b = -1;
  std::string geom_a_name;
  std::string geom_b_name;
  // Names of the bodies owning geom_a and geom_b.
  std::string body_a_name;
  std::string body_b_name;

  // True when a collision was found.
  bool in_collision() const { return kind != Kind::kNone; }
  // A one-line description, e.g. "robot-scene collision: panda_left_pad (panda_left_finger) vs
  // table_top (table)" or "collision-free".
  std::string Describe() const;
};

// FCL collision world for one robot in one scene.
//
// Built once per model; SyncScene() refreshes object poses from a running simulation between
// plans. InCollision() sets the 7 arm joints on a private scratch mjData (all other qpos as last
// synced), runs mj_kinematics and queries FCL: robot-vs-scene through a dynamic AABB tree,
// robot-vs-robot through a precomputed pair list, early exit on the first hit.
//
// Self-collision pairs: all robot geom pairs except those of bodies at kinematic-tree distance
// <= 2 (same body, parent/child, grandparent/grandchild, siblings such as the two fingers) and
// the configured excluded pairs.
//
// Thread safety: NOT thread-safe, including the const methods (they write the scratch mjData and
// the FCL object poses). Use one CollisionWorld per thread; construction takes about 1 ms.
// The world keeps its Model alive. A JointPlanner refers to its world by reference: do not move
// or destroy a world while a planner uses it.
class CollisionWorld {
 public:
  // Builds the world from `model` at its reference configuration (qpos0); throws
  // CollisionWorldError naming the missing body/joint or the unsupported geom.
  explicit CollisionWorld(sim::ModelPtr model, CollisionWorldOptions options = {});
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  ~CollisionWorld();

  // Copies qpos (all joints: arm, fingers, object joints) and mocap poses from `data` and moves the
  // scene objects to their current poses. Attached bodies keep their attach-time hand offset.
  void SyncScene(const mjData* data);
  // Sets both finger joints to `finger_qpos` metres (0 = closed, 0.04 = fully open per finger).
  void SetFingerPosition(double finger_qpos);

  // Attaches the geoms of body `body_id` and its subtree to the hand, keeping their pose relative
  // to the hand in the last synced state (SyncScene, or qpos0). Attached geoms are checked against
  // the scene, the point cloud and the arm outside the hand subtree, but not against the hand and
  // fingers. Call SyncScene() with the grasp state first. Throws CollisionWorldError for the world
  // body, a robot body or an unknown id.
  void AttachBody(int body_id);
  // Attaches the body named `body_name` (see AttachBody(int)).
  void AttachBody(const std::string& body_name);
  // Detaches every attached body; their geoms rejoin the scene at the last synced pose.
  void DetachAll();
  // Ids of the currently attached bodies (in attach order).
  const std::vector<int>& attached_bodies() const { return attached_bodies_; }

  // Replaces the point-cloud obstacle by an octree (fcl::OcTree over octomap) of the given points
  // (world frame) with voxels of `resolution` metres; every voxel containing a point is occupied.
  // Robot geoms (except the static base) and attached geoms are checked against it; points on the
  // robot itself or on a grasped object must be removed by the caller. Throws CollisionWorldError
  // for resolution <= 0 or non-finite points. An empty cloud clears the obstacle.
  void SetPointCloudObstacle(const std::vector<Eigen::Vector3d>& points, double resolution);
  // Removes the point-cloud obstacle.
  void ClearPointCloudObstacle();
  // True when a non-empty point-cloud obstacle is set.
  bool has_point_cloud() const;

  // True when the arm at `q` collides with the scene, itself, attached bodies or the point cloud.
  bool InCollision(const JointVector& q) const;
  // Like InCollision() but names the first colliding pair found.
  CollisionReport CheckCollision(const JointVector& q) const;

  // Configuration-independent bound, per arm joint, on how fast that joint moves any point of the
  // geometry it carries (robot geoms distal to it plus attached geoms, padding included): for a
  // hinge, the largest possible distance to its anchor (m/rad); for a slide, 1. A joint step dq
  // moves no point more than sum_i SweepRadii()[i] * |dq_i|.
  JointVector SweepRadii() const;
  // Upper bound on the distance (m) any point of the robot or attached geometry travels along the
  // straight joint-space segment a -> b; tighter than SweepRadii() because it uses the actual
  // distances to the joint axes at `a`. Used to choose the number of checks per segment.
  double SweepBound(const JointVector& a, const JointVector& b) const;

  // Lower and upper joint limits of the arm joints (from jnt_range; +-pi for unlimited hinges).
  const JointVector& lower_limits() const { return lower_; }
  const JointVector& upper_limits() const { return upper_; }
  // Names of the arm joints, in configuration order.
  const std::vector<std::string>& arm_joint_names() const;
  // The arm joints' current values in the last synced state.
  JointVector SyncedArmConfiguration() const;
  // Names of geoms skipped because their type is unsupported (see skip_unsupported_geoms).
  const std::vector<std::string>& SkippedGeoms() const { return skipped_geoms_; }
  // Number of robot-robot geom pairs checked for self-collision.
  int num_self_collision_pairs() const;
  // The model this world was built from.
  const sim::Model& model() const { return *model_; }

 private:
  struct Impl;
  sim::ModelPtr model_;
  std::unique_ptr<Impl> impl_;
  JointVector lower_;
  JointVector upper_;
  std::vector<int> attached_bodies_;
  std::vector<std::string> skipped_geoms_;
};

}  // namespace decobench::motion
