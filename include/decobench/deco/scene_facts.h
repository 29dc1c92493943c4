// Scene facts read from a simulation: drawer openings, where every object is (by the region sites
// of the scene), how much dirt is in the dustpan and what the gripper holds. Independent of any
// one task: it works from names that the shipped assets share (drawer_<o>_joint, *_region sites).
#pragma once

#include <decobench/deco/planner.h>
#include <decobench/sim/simulation.h>

#include <string>
#include <vector>

namespace decobench::deco {

// A drawer counts as open above this opening (the open_drawer success threshold), in metres.
inline constexpr double kDrawerOpenAbove = 0.15;
// A drawer counts as closed below this opening (the close_drawer success threshold), in metres.
inline constexpr double kDrawerClosedBelow = 0.03;

// Place names used in SceneFacts::object_place.
inline constexpr const char* kPlaceChestTop = "chest_top";
inline constexpr const char* kPlaceTable = "table";
inline constexpr const char* kPlaceCupboard = "cupboard";
inline constexpr const char* kPlaceDustpan = "dustpan";
inline constexpr const char* kPlaceHolder = "holder";
inline constexpr const char* kPlaceUnknown = "unknown";
// "drawer:<o>" for drawer o.
std::string DrawerPlace(const std::string& drawer);
// The drawer of a "drawer:<o>" place, or "" for other places.
std::string DrawerOfPlace(const std::string& place);

struct SceneFactsOptions {
  // Free bodies whose origin is below this world height are not in the scene: parked bodies lie
  // on the floor out of view (task::ParkingSpot) and so does anything that fell off the table.
  double absent_below_z = 0.5;
};

// One region site a place is read from; earlier entries win where regions overlap (a block in a
// drawer is not "on the table", the broom in its holder is in the holder).
struct PlaceRegion {
  std::string site;   // e.g. "drawer_top_region"
  std::string place;  // e.g. "drawer:top"
};

// The region sites of `model` that define places, in priority order: drawer_<o>_region for every
// drawer, chest_top_region, cupboard_region, dustpan_region, broom_holder_region, table_region
// (those the model has).
std::vector<PlaceRegion> PlaceRegionsOf(const sim::Model& model);

// Reads the facts of the current state of `sim` (derived quantities must be current, i.e. after
// Simulation::Forward or Step): every slide joint drawer_<o>_joint as a drawer opening; every free
// body as an object with its place (dirt_* bodies only counted); the body touching both fingers
// as the held object.
SceneFacts SceneFactsFromSimulation(const sim::Simulation& sim,
                                    const SceneFactsOptions& options = {});

// One line per fact, sorted, for logs and test messages, e.g.
// "drawer top 0.240 (open); block_a: chest_top; held: -; dirt 0/5".
std::string DescribeFacts(const SceneFacts& facts);

}  // namespace decobench::deco
