// The robot's map of the fixed scene, given as data (assets/perception/scene_map.json): the parts
// of every fixture (chest, cupboard, dustpan, broom holder) as boxes in the fixture's frame, the
// chest's drawers (origin, slide axis, parts, in-drawer region) and the place regions of the facts
// sheet. Scene perception localises fixtures by fitting these parts to their segmented points; it
// is the only scene geometry perception knows (docs/perception.md).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace decobench::deco {

// An axis-aligned box in some frame: centre and half sizes, metres.
struct MapBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  // True when `point` (same frame) lies inside the box, faces included.
  bool Contains(const Eigen::Vector3d& point) const;
  // Distance from `point` to the box's surface: positive outside, negative inside.
  double SignedDistance(const Eigen::Vector3d& point) const;
};

// A place region ("chest_top", "cupboard", ...) as a box in its frame.
struct MapRegion {
  std::string place;
  MapBox box;
};

// A drawer of a fixture: its frame is the fixture's, moved to `origin` and slid by the opening
// along `axis`.
struct MapDrawer {
  std::string name;  // "bottom", "middle", "top"
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double min_opening = 0.0, max_opening = 0.0;  // metres
  std::map<std::string, MapBox> parts;          // part (segmentation name) → box, drawer frame
  MapBox region;                                // the in-drawer region, drawer frame
};

// A fixture standing on the table, placed by (x, y, yaw) in the world.
struct MapFixture {
  std::string name;                     // its segmentation instance name, e.g. "chest"
  std::map<std::string, MapBox> parts;  // part → box, fixture frame
  std::vector<MapRegion> regions;       // fixture frame
  std::vector<MapDrawer> drawers;
};

struct SceneMap {
  double fixture_height = 0.0;  // world z of every fixture's origin (the table top)
  std::map<std::string, MapFixture> fixtures;
  std::vector<MapRegion> world_regions;  // regions fixed in the world (the table)
  std::vector<std::string> place_order;  // earlier places win where regions overlap
  // Places whose inside the fixed cameras do not see (the cupboard's interior); with closed
  // drawers, where an object the instruction needs but nobody sees may be hidden.
  std::vector<std::string> occluded_places;

  // Reads a map file. Throws std::invalid_argument naming the file and the field.
  static SceneMap Load(const std::filesystem::path& path);
  // The shipped map, assets/perception/scene_map.json (loaded once).
  static const SceneMap& Shipped();
};

}  // namespace decobench::deco
