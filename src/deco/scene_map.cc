#include <decobench/config.h>
#include <decobench/deco/scene_map.h>
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace decobench::deco {
namespace {

using nlohmann::json;

// Reads field `key` of `j`, which must exist, naming `where` in the error.
const json& Field(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::invalid_argument(fmt::format("{}: missing field '{}'", where, key));
  }
  return j.at(key);
}

Eigen::Vector3d Vector3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 ||
      !std::all_of(j.begin(), j.end(), [](const json& x) { return x.is_number(); })) {
    throw std::invalid_argument(fmt::format("{}: expected an array of 3 numbers", where));
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

MapBox Box(const json& j, const std::string& where) {
  MapBox box;
  box.center = Vector3(Field(j, "center", where), where + ".center");
  box.half = Vector3(Field(j, "half", where), where + ".half");
  if ((box.half.array() <= 0).any()) {
    throw std::invalid_argument(fmt::format("{}.half: every half size must be positive", where));
  }
  return box;
}

std::map<std::string, MapBox> Parts(const json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected an object of parts");
  std::map<std::string, MapBox> parts;
  for (const auto& [name, box] : j.items()) parts[name] = Box(box, where + "." + name);
  return parts;
}

std::vector<MapRegion> Regions(const json& j, const std::string& where) {
  if (!j.is_array()) throw std::invalid_argument(where + ": expected an array of regions");
  std::vector<MapRegion> regions;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string at = fmt::format("{}[{}]", where, i);
    const json& place = Field(j[i], "place", at);
    if (!place.is_string()) throw std::invalid_argument(at + ".place: expected a string");
    regions.push_back({place.get<std::string>(), Box(Field(j[i], "box", at), at + ".box")});
  }
  return regions;
}

}  // namespace

bool MapBox::Contains(const Eigen::Vector3d& point) const {
  return ((point - center).cwiseAbs() - half).maxCoeff() <= 0.0;
}

double MapBox::SignedDistance(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d d = (point - center).cwiseAbs() - half;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

SceneMap SceneMap::Load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::invalid_argument(
        fmt::format("{}: cannot open the scene map (see docs/perception.md)", path.string()));
  }
  json root;
  try {
    root = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  const std::string file = path.string();
  SceneMap map;
  const json& height = Field(root, "fixture_height", file);
  if (!height.is_number())
    throw std::invalid_argument(file + ": fixture_height: expected a number");
  map.fixture_height = height.get<double>();
  const json& fixtures = Field(root, "fixtures", file);
  if (!fixtures.is_object()) throw std::invalid_argument(file + ": fixtures: expected an object");
  for (const auto& [name, f] : fixtures.items()) {
    const std::string where = file + ": fixtures." + name;
    MapFixture fixture;
    fixture.name = name;
    fixture.parts = Parts(Field(f, "parts", where), where + ".parts");
    fixture.regions = Regions(Field(f, "regions", where), where + ".regions");
    if (f.contains("drawers")) {
      const json& drawers = f.at("drawers");
      if (!drawers.is_array()) throw std::invalid_argument(where + ".drawers: expected an array");
      for (size_t i = 0; i < drawers.size(); ++i) {
        const std::string at = fmt::format("{}.drawers[{}]", where, i);
        const json& d = drawers[i];
        MapDrawer drawer;
        const json& drawer_name = Field(d, "name", at);
        if (!drawer_name.is_string()) throw std::invalid_argument(at + ".name: expected a string");
        drawer.name = drawer_name.get<std::string>();
        drawer.origin = Vector3(Field(d, "origin", at), at + ".origin");
        drawer.axis = Vector3(Field(d, "axis", at), at + ".axis").normalized();
        const json& range = Field(d, "range", at);
        if (!range.is_array() || range.size() != 2 || !range[0].is_number() ||
            !range[1].is_number() || range[0].get<double>() >= range[1].get<double>()) {
          throw std::invalid_argument(at + ".range: expected [min, max] with min < max");
        }
        drawer.min_opening = range[0].get<double>();
        drawer.max_opening = range[1].get<double>();
        drawer.parts = Parts(Field(d, "parts", at), at + ".parts");
        drawer.region = Box(Field(d, "region", at), at + ".region");
        fixture.drawers.push_back(std::move(drawer));
      }
    }
    map.fixtures[name] = std::move(fixture);
  }
  map.world_regions = Regions(Field(root, "world_regions", file), file + ": world_regions");
  if (root.contains("occluded_places")) {
    const json& occluded = root.at("occluded_places");
    if (!occluded.is_array())
      throw std::invalid_argument(file + ": occluded_places: expected an array");
    for (const json& place : occluded) {
      if (!place.is_string())
        throw std::invalid_argument(file + ": occluded_places: expected strings");
      map.occluded_places.push_back(place.get<std::string>());
    }
  }
  const json& order = Field(root, "place_order", file);
  if (!order.is_array()) throw std::invalid_argument(file + ": place_order: expected an array");
  for (const json& place : order) {
    if (!place.is_string()) throw std::invalid_argument(file + ": place_order: expected strings");
    map.place_order.push_back(place.get<std::string>());
  }
  return map;
}

const SceneMap& SceneMap::Shipped() {
  static const SceneMap map =
      Load(std::filesystem::path(kAssetDir) / "perception" / "scene_map.json");
  return map;
}

}  // namespace decobench::deco
