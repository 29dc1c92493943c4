#include <decobench/deco/scene_facts.h>
#include <decobench/task/predicate.h>
#include <fmt/format.h>

#include <cmath>

#include <algorithm>
#include <string_view>

namespace decobench::deco {
namespace {

constexpr std::string_view kDrawerPrefix = "drawer_";
constexpr std::string_view kJointSuffix = "_joint";
constexpr std::string_view kDrawerPlacePrefix = "drawer:";

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.substr(0, prefix.size()) == prefix;
}
bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// The drawer name of a slide joint "drawer_<o>_joint", or "".
std::string DrawerOfJoint(const mjModel* m, const std::string& name, int joint) {
  if (m->jnt_type[joint] != mjJNT_SLIDE) return "";
  if (!StartsWith(name, kDrawerPrefix) || !EndsWith(name, kJointSuffix)) return "";
  const size_t length = name.size() - kDrawerPrefix.size() - kJointSuffix.size();
  if (length == 0) return "";
  return name.substr(kDrawerPrefix.size(), length);
}

// Drawers in the order bottom, middle, top, then any others by name.
int DrawerOrder(const std::string& drawer) {
  if (drawer == "bottom") return 0;
  if (drawer == "middle") return 1;
  if (drawer == "top") return 2;
  return 3;
}

const char* DrawerStateWord(double opening) {
  if (opening > kDrawerOpenAbove) return "open";
  if (opening < kDrawerClosedBelow) return "closed";
  return "ajar";
}

}  // namespace

std::string DrawerPlace(const std::string& drawer) {
  return std::string(kDrawerPlacePrefix) + drawer;
}

std::string DrawerOfPlace(const std::string& place) {
  if (!StartsWith(place, kDrawerPlacePrefix)) return "";
  return place.substr(kDrawerPlacePrefix.size());
}

std::vector<PlaceRegion> PlaceRegionsOf(const sim::Model& model) {
  const mjModel* m = model.get();
  std::vector<std::string> drawers;
  for (int j = 0; j < m->njnt; ++j) {
    std::string drawer = DrawerOfJoint(m, model.Name(mjOBJ_JOINT, j), j);
    if (!drawer.empty()) drawers.push_back(drawer);
  }
  std::stable_sort(drawers.begin(), drawers.end(), [](const std::string& a, const std::string& b) {
    return DrawerOrder(a) != DrawerOrder(b) ? DrawerOrder(a) < DrawerOrder(b) : a < b;
  });
  std::vector<PlaceRegion> candidates;
  for (const std::string& drawer : drawers) {
    candidates.push_back({fmt::format("drawer_{}_region", drawer), DrawerPlace(drawer)});
  }
  candidates.push_back({"chest_top_region", kPlaceChestTop});
  candidates.push_back({"cupboard_region", kPlaceCupboard});
  candidates.push_back({"dustpan_region", kPlaceDustpan});
  candidates.push_back({"broom_holder_region", kPlaceHolder});
  candidates.push_back({"table_region", kPlaceTable});
  std::vector<PlaceRegion> regions;
  for (PlaceRegion& region : candidates) {
    const int site = model.FindId(mjOBJ_SITE, region.site);
    if (site >= 0 && m->site_type[site] == mjGEOM_BOX) regions.push_back(std::move(region));
  }
  return regions;
}

namespace {

// True when `point` (world) lies inside box site `site`.
bool InsideBox(const mjModel* m, const mjData* d, const double* point, int site) {
  const double* c = d->site_xpos + 3 * site;
  const double* r = d->site_xmat + 9 * site;  // row-major: column k is the site's axis k
  const double* half = m->site_size + 3 * site;
  for (int k = 0; k < 3; ++k) {
    double local = 0;
    for (int i = 0; i < 3; ++i) local += (point[i] - c[i]) * r[3 * i + k];
    if (std::abs(local) > half[k]) return false;
  }
  return true;
}

}  // namespace

SceneFacts SceneFactsFromSimulation(const sim::Simulation& sim, const SceneFactsOptions& options) {
  const sim::Model& model = sim.model();
  const mjModel* m = sim.m();
  const mjData* d = sim.d();
  SceneFacts facts;
  for (int j = 0; j < m->njnt; ++j) {
    const std::string drawer = DrawerOfJoint(m, model.Name(mjOBJ_JOINT, j), j);
    if (!drawer.empty()) facts.drawer_opening[drawer] = d->qpos[m->jnt_qposadr[j]];
  }

  struct Region {
    int site;
    std::string place;
  };
  std::vector<Region> regions;
  int dustpan_site = -1;
  for (const PlaceRegion& region : PlaceRegionsOf(model)) {
    regions.push_back({model.SiteId(region.site), region.place});
    if (region.place == kPlaceDustpan) dustpan_site = regions.back().site;
  }
  const int left_finger = model.FindId(mjOBJ_BODY, "panda_left_finger");
  const int right_finger = model.FindId(mjOBJ_BODY, "panda_right_finger");

  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_FREE) continue;
    const int body = m->jnt_bodyid[j];
    const std::string name = model.Name(mjOBJ_BODY, body);
    if (name.empty()) continue;
    if (d->xpos[3 * body + 2] < options.absent_below_z) continue;
    if (StartsWith(name, "dirt_")) {
      ++facts.dirt_total;
      if (dustpan_site >= 0 && task::InsideBoxSite(m, d, body, dustpan_site))
        ++facts.dirt_in_dustpan;
      continue;
    }
    std::string place = kPlaceUnknown;
    for (const Region& region : regions) {
      if (task::InsideBoxSite(m, d, body, region.site)) {
        place = region.place;
        break;
      }
    }
    // A body whose origin rests exactly on a region's bottom face (the broom standing on its
    // head on the shelf) may sink a fraction of a millimetre below it: its centre of mass
    // then tells where it is.
    for (size_t r = 0; place == kPlaceUnknown && r < regions.size(); ++r) {
      if (InsideBox(m, d, d->xipos + 3 * body, regions[r].site)) place = regions[r].place;
    }
    facts.object_place[name] = place;
    if (left_finger >= 0 && right_finger >= 0 && facts.held_object.empty() &&
        task::TouchesBoth(m, d, body, left_finger, right_finger)) {
      facts.held_object = name;
    }
  }
  return facts;
}

std::string DescribeFacts(const SceneFacts& facts) {
  std::string out;
  auto add = [&out](const std::string& item) {
    if (!out.empty()) out += "; ";
    out += item;
  };
  for (const auto& [drawer, opening] : facts.drawer_opening) {
    add(fmt::format("drawer {} {:.3f} ({})", drawer, opening, DrawerStateWord(opening)));
  }
  for (const auto& [body, place] : facts.object_place) add(body + ": " + place);
  add("held: " + (facts.held_object.empty() ? std::string("-") : facts.held_object));
  if (facts.dirt_total > 0)
    add(fmt::format("dirt {}/{} in dustpan", facts.dirt_in_dustpan, facts.dirt_total));
  return out;
}

}  // namespace decobench::deco
