// Scene facts from what a policy receives: the cameras' RGB-D with instance masks, and the
// robot's proprioception. The instance masks are a perfect detector: every segmentation id stands
// for an object name, from a table built once from the model's names (SegmentationLabels, the
// only model knowledge used); the fixed scene's geometry comes from the robot's map (SceneMap).
// No joint position, body pose, contact or region site of the scene is read at run time.
// docs/perception.md describes the method and its limits.
#pragma once

#include <decobench/deco/planner.h>
#include <decobench/deco/presupposition.h>
#include <decobench/deco/scene_map.h>
#include <decobench/policy/observation.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace decobench::deco {

// What one segmentation id stands for.
struct SegmentLabel {
  std::string instance;  // the detected instance: "chest", "block_a", "dirt_3", "robot", ...
  std::string part;      // the part of it (the geom's name, e.g. "drawer_top_front")
  bool object = false;   // a movable object (its body moves freely), not a fixture
  bool robot = false;    // the Panda itself
};

// The detector's id → name table.
class SegmentationLabels {
 public:
  // Built from the model's names only: each geom's name, the name of the body below the world
  // that owns it (the instance) and whether that body has a free joint (a movable object).
  static SegmentationLabels FromModel(const mjModel* model);
  // The label of segmentation id `id`, or null for the background and unknown ids.
  const SegmentLabel* Of(std::int32_t id) const;
  // Every movable object instance, sorted by name.
  const std::vector<std::string>& objects() const { return objects_; }
  // Number of ids (geoms) the table covers.
  int size() const { return static_cast<int>(labels_.size()); }

 private:
  std::vector<SegmentLabel> labels_;
  std::vector<std::string> objects_;
};

// A fixture's perceived pose on the table: world (x, y) of its origin and yaw about z.
struct PlanarPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

struct PerceptionOptions {
  // A closed gripper holds something when its fingers stay more than this apart (metres of mean
  // finger opening; an empty closed gripper measures 0).
  double held_opening_above = 0.003;
  // An object counts as held when at least this many of its points lie between the fingers.
  int held_min_points = 1;
  // Fewest points a fixture (a drawer) needs to be localised (its opening measured).
  int min_fixture_points = 30;
  int min_drawer_points = 8;
  // At most this many points of a fixture enter its pose fit (evenly subsampled).
  int max_fit_points = 300;
  // Where an object rests: this far above its lowest perceived point (capped at the middle of
  // its points), matching the place regions, which start at their support surface.
  double rest_height = 0.01;
  // Its horizontal position: the middle of its points up to this height above its lowest one.
  double foot_height = 0.025;
  // The lowest point is taken above this fraction of an object's points (depth outliers at its
  // silhouette); 0.01 changes nothing for objects with fewer than 100 points.
  double low_outlier_fraction = 0.01;
  // Objects whose resting point is this far below the fixtures' table height are not on the
  // workspace (parked or fallen to the floor).
  double absent_below_table = 0.1;
};

// Why a fact is what it is, for logs and the agreement report.
enum class FactSource {
  kSeen,         // perceived in this observation
  kRemembered,   // perceived earlier in the episode, not visible now
  kPresupposed,  // never seen; taken from the instruction's presupposition
};
const char* FactSourceName(FactSource source);

// One episode's perception: keeps fixtures, drawer openings and object places perceived earlier,
// so that an object hidden later (a block in a drawer that was closed) stays known.
class ScenePerception {
 public:
  // `map` must outlive the perception.
  explicit ScenePerception(SegmentationLabels labels, const SceneMap& map = SceneMap::Shipped(),
                           PerceptionOptions options = {});

  // Starts an episode: forgets everything. Objects the instruction presupposes somewhere (e.g.
  // "take the block out of the top drawer") and that the first observation does not show are
  // taken to be there; "" presupposes nothing.
  void Reset(const std::string& instruction = "");
  // Perceives `observation` (which must carry depth and segmentation for every camera) and
  // returns the facts of the scene as now known. Throws std::invalid_argument otherwise.
  SceneFacts Update(const policy::Observation& observation);

  // The facts of the last Update.
  const SceneFacts& facts() const { return facts_; }
  // How each object's place of the last Update was obtained.
  const std::map<std::string, FactSource>& sources() const { return sources_; }
  // Objects whose identity the episode has not settled: never seen, and presupposed by a phrase
  // that fits several of them ("the item" with a red and a blue block out of view), so which of
  // them is where is a guess. An object leaves the set when a camera sees it.
  const std::set<std::string>& undetermined() const { return undetermined_; }
  // The fixtures localised so far (e.g. "chest" → its pose).
  const std::map<std::string, PlanarPose>& fixtures() const { return fixtures_; }
  const SegmentationLabels& labels() const { return labels_; }

 private:
  struct Track {
    Eigen::Vector3d rest = Eigen::Vector3d::Zero();  // resting point, world
    std::string place;
    FactSource source = FactSource::kSeen;
  };
  struct Roles;  // what each segmentation id shows, for the map
  std::string PlaceOf(const Eigen::Vector3d& rest) const;

  SegmentationLabels labels_;
  const SceneMap& map_;
  PerceptionOptions options_;
  std::shared_ptr<const Roles> roles_;
  std::string instruction_;
  bool first_ = true;
  std::map<std::string, PlanarPose> fixtures_;
  std::map<std::string, double> openings_;
  std::map<std::string, Track> tracks_;
  std::string held_;
  Eigen::Vector3d held_offset_ = Eigen::Vector3d::Zero();  // resting point in the TCP frame
  SceneFacts facts_;
  std::map<std::string, FactSource> sources_;
  std::set<std::string> undetermined_;
};

// The facts of one observation alone (no memory, no presupposition): objects it does not show
// are left out.
SceneFacts SceneFactsFromObservation(const policy::Observation& observation,
                                     const SegmentationLabels& labels,
                                     const SceneMap& map = SceneMap::Shipped());

}  // namespace decobench::deco
