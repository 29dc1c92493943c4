#include <decobench/deco/scene_facts.h>
#include <decobench/deco/scene_perception.h>
#include <decobench/deco/skill_model.h>
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace decobench::deco {
namespace {

constexpr std::string_view kDirtPrefix = "dirt_";
constexpr const char* kRobotRoot = "panda_link0";

bool IsDirt(const std::string& name) { return name.rfind(kDirtPrefix, 0) == 0; }

// World point → fixture frame (origin at table height `z0`).
Eigen::Vector3d ToFixture(const PlanarPose& pose, double z0, const Eigen::Vector3d& world) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double dx = world.x() - pose.x, dy = world.y() - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy, world.z() - z0};
}

double WrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

// A point of a fixture with the map box of the part it shows.
struct FitPoint {
  Eigen::Vector3d world;
  const MapBox* box;
};

double FitCost(const std::vector<FitPoint>& points, const PlanarPose& pose, double z0) {
  double cost = 0.0;
  for (const FitPoint& p : points) {
    const double r = p.box->SignedDistance(ToFixture(pose, z0, p.world));
    cost += r * r;
  }
  return cost;
}

// Levenberg-Marquardt on (x, y, yaw): every point on the surface of its part's box.
PlanarPose RefinePose(const std::vector<FitPoint>& points, PlanarPose pose, double z0,
                      int iterations) {
  const int n = static_cast<int>(points.size());
  Eigen::VectorXd r(n), r_step(n);
  Eigen::MatrixXd jacobian(n, 3);
  auto residuals = [&](const PlanarPose& p, Eigen::VectorXd& out) {
    for (int i = 0; i < n; ++i)
      out[i] = points[i].box->SignedDistance(ToFixture(p, z0, points[i].world));
  };
  residuals(pose, r);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  constexpr double kStep = 1e-6;
  for (int it = 0; it < iterations; ++it) {
    for (int k = 0; k < 3; ++k) {
      PlanarPose q = pose;
      (k == 0 ? q.x : k == 1 ? q.y : q.yaw) += kStep;
      residuals(q, r_step);
      jacobian.col(k) = (r_step - r) / kStep;
    }
    const Eigen::Matrix3d h = jacobian.transpose() * jacobian;
    const Eigen::Vector3d g = jacobian.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Eigen::Matrix3d damped = h;
      damped.diagonal() += lambda * (h.diagonal().array() + 1e-9).matrix();
      const Eigen::Vector3d delta = damped.ldlt().solve(-g);
      const PlanarPose q{pose.x + delta[0], pose.y + delta[1], pose.yaw + delta[2]};
      residuals(q, r_step);
      const double c = r_step.squaredNorm();
      if (c < cost) {
        pose = q;
        r = r_step;
        const bool converged = cost - c < 1e-12;
        cost = c;
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
        if (converged) it = iterations;
      } else {
        lambda *= 8.0;
      }
    }
    if (!improved) break;
  }
  pose.yaw = WrapAngle(pose.yaw);
  return pose;
}

// The translation that puts the points' centroid over their parts' centroid at `yaw`.
PlanarPose CentredAt(const std::vector<FitPoint>& points, double yaw) {
  Eigen::Vector2d world = Eigen::Vector2d::Zero(), local = Eigen::Vector2d::Zero();
  for (const FitPoint& p : points) {
    world += p.world.head<2>();
    local += p.box->center.head<2>();
  }
  world /= static_cast<double>(points.size());
  local /= static_cast<double>(points.size());
  const Eigen::Vector2d offset = Eigen::Rotation2Dd(yaw) * local;
  return {world.x() - offset.x(), world.y() - offset.y(), yaw};
}

// Every `step`-th point, at most `max` of them.
std::vector<FitPoint> Subsample(const std::vector<FitPoint>& points, int max) {
  if (static_cast<int>(points.size()) <= max) return points;
  std::vector<FitPoint> out;
  const double step = static_cast<double>(points.size()) / max;
  for (int i = 0; i < max; ++i) out.push_back(points[static_cast<size_t>(i * step)]);
  return out;
}

// The fixture pose that best explains its points: from `previous` when known, else from eight
// headings; ties of a symmetric frame are broken by `prefer` (higher is better).
template <typename Prefer>
PlanarPose FitFixture(const std::vector<FitPoint>& all, double z0, int max_points,
                      const std::optional<PlanarPose>& previous, Prefer&& prefer) {
  const std::vector<FitPoint> points = Subsample(all, max_points);
  if (previous) return RefinePose(points, *previous, z0, 20);
  // Eight headings on a quarter of the points, then the best ones refined on all of them.
  const std::vector<FitPoint> coarse = Subsample(points, std::max(40, max_points / 4));
  std::vector<std::pair<double, PlanarPose>> fits;
  for (int k = 0; k < 8; ++k) {
    const PlanarPose pose = RefinePose(coarse, CentredAt(coarse, k * M_PI / 4.0), z0, 12);
    fits.push_back({FitCost(coarse, pose, z0), pose});
  }
  std::sort(fits.begin(), fits.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // Refine every candidate on every point: a coarse fit can rank the right basin low.
  for (auto& [cost, pose] : fits) {
    pose = RefinePose(points, pose, z0, 20);
    cost = FitCost(points, pose, z0);
  }
  std::sort(fits.begin(), fits.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  PlanarPose best = fits.front().second;
  // A frame symmetric under a half turn fits as well turned round: keep the preferred one.
  const double tolerance = 1.5 * fits.front().first + 1e-6 * points.size();
  for (const auto& [cost, pose] : fits) {
    if (cost > tolerance) break;
    if (std::abs(WrapAngle(pose.yaw - best.yaw)) > M_PI / 2 && prefer(pose) > prefer(best)) {
      best = pose;
    }
  }
  return best;
}

// The opening of a drawer whose points (fixture frame, relative to the drawer origin) best fit
// its parts: a coarse scan over the slide range, then a fine one around the best.
double FitOpening(const std::vector<std::pair<Eigen::Vector3d, const MapBox*>>& points,
                  const MapDrawer& drawer) {
  auto cost = [&](double q) {
    double c = 0.0;
    for (const auto& [local, box] : points) {
      const double r = box->SignedDistance(local - q * drawer.axis);
      c += r * r;
    }
    return c;
  };
  double best_q = drawer.min_opening, best_c = std::numeric_limits<double>::infinity();
  const double lo = drawer.min_opening - 0.02, hi = drawer.max_opening + 0.02;
  for (double q = lo; q <= hi + 1e-9; q += 0.005) {
    const double c = cost(q);
    if (c < best_c) best_c = c, best_q = q;
  }
  // Golden-section search on the bracket around the best scan point.
  constexpr double kRatio = 0.6180339887498949;
  double a = best_q - 0.005, b = best_q + 0.005;
  double m1 = b - kRatio * (b - a), m2 = a + kRatio * (b - a);
  double c1 = cost(m1), c2 = cost(m2);
  for (int i = 0; i < 16; ++i) {
    if (c1 < c2) {
      b = m2, m2 = m1, c2 = c1;
      m1 = b - kRatio * (b - a), c1 = cost(m1);
    } else {
      a = m1, m1 = m2, c1 = c2;
      m2 = a + kRatio * (b - a), c2 = cost(m2);
    }
  }
  return 0.5 * (a + b);
}

// Points of one observation, grouped by what they show.
struct Grouped {
  std::map<std::string, std::vector<FitPoint>> fixture;  // fixture → points of its own parts
  // fixture → drawer → (world point, drawer part box)
  std::map<std::string, std::map<std::string, std::vector<FitPoint>>> drawer;
  std::map<std::string, std::vector<Eigen::Vector3d>> object;  // object → points
};

// Role of one segmentation id.
struct Role {
  enum class Kind { kIgnore, kFixturePart, kDrawerPart, kObject } kind = Kind::kIgnore;
  std::string fixture, drawer, object;
  const MapBox* box = nullptr;
};

std::vector<Role> RolesOf(const SegmentationLabels& labels, const SceneMap& map, int max_id) {
  std::vector<Role> roles(max_id);
  for (int id = 0; id < max_id; ++id) {
    const SegmentLabel* label = labels.Of(id);
    if (label == nullptr || label->robot) continue;
    Role& role = roles[id];
    if (label->object) {
      role.kind = Role::Kind::kObject;
      role.object = label->instance;
      continue;
    }
    auto f = map.fixtures.find(label->instance);
    if (f == map.fixtures.end()) continue;
    role.fixture = f->first;
    if (auto p = f->second.parts.find(label->part); p != f->second.parts.end()) {
      role.kind = Role::Kind::kFixturePart;
      role.box = &p->second;
      continue;
    }
    for (const MapDrawer& drawer : f->second.drawers) {
      if (auto p = drawer.parts.find(label->part); p != drawer.parts.end()) {
        role.kind = Role::Kind::kDrawerPart;
        role.drawer = drawer.name;
        role.box = &p->second;
      }
    }
  }
  return roles;
}

Grouped GroupPoints(const policy::Observation& observation, const std::vector<Role>& roles) {
  Grouped grouped;
  for (const render::CameraFrame& frame : observation.cameras) {
    const int n = frame.pixel_count();
    if (static_cast<int>(frame.depth.size()) != n ||
        static_cast<int>(frame.segmentation.size()) != n) {
      throw std::invalid_argument(fmt::format(
          "scene perception: camera '{}' lacks depth or segmentation; capture both", frame.name));
    }
    const Eigen::Matrix3d& k = frame.intrinsics;
    const Eigen::Matrix3d rotation = frame.extrinsics.block<3, 3>(0, 0);
    const Eigen::Vector3d translation = frame.extrinsics.block<3, 1>(0, 3);
    for (int row = 0; row < frame.height; ++row) {
      for (int col = 0; col < frame.width; ++col) {
        const int i = row * frame.width + col;
        const int32_t id = frame.segmentation[i];
        if (id < 0 || id >= static_cast<int32_t>(roles.size())) continue;
        const Role& role = roles[id];
        if (role.kind == Role::Kind::kIgnore) continue;
        const double d = frame.depth[i];
        if (!(d > frame.near) || !(d < frame.far)) continue;
        const Eigen::Vector3d camera((col - k(0, 2)) / k(0, 0) * d, (row - k(1, 2)) / k(1, 1) * d,
                                     d);
        const Eigen::Vector3d world = rotation * camera + translation;
        switch (role.kind) {
          case Role::Kind::kFixturePart:
            grouped.fixture[role.fixture].push_back({world, role.box});
            break;
          case Role::Kind::kDrawerPart:
            grouped.drawer[role.fixture][role.drawer].push_back({world, role.box});
            break;
          case Role::Kind::kObject:
            grouped.object[role.object].push_back(world);
            break;
          case Role::Kind::kIgnore:
            break;
        }
      }
    }
  }
  return grouped;
}

}  // namespace

struct ScenePerception::Roles {
  std::vector<Role> roles;
};

const char* FactSourceName(FactSource source) {
  switch (source) {
    case FactSource::kSeen:
      return "seen";
    case FactSource::kRemembered:
      return "remembered";
    case FactSource::kPresupposed:
      return "presupposed";
  }
  return "?";
}

SegmentationLabels SegmentationLabels::FromModel(const mjModel* model) {
  if (model == nullptr) throw std::invalid_argument("SegmentationLabels: null model");
  SegmentationLabels table;
  table.labels_.resize(model->ngeom);
  std::set<std::string> objects;
  for (int g = 0; g < model->ngeom; ++g) {
    int body = model->geom_bodyid[g];
    if (body == 0) continue;  // the world's own geoms (the floor) are background
    while (model->body_parentid[body] != 0) body = model->body_parentid[body];
    SegmentLabel& label = table.labels_[g];
    const char* body_name = mj_id2name(model, mjOBJ_BODY, body);
    const char* geom_name = mj_id2name(model, mjOBJ_GEOM, g);
    label.instance = body_name ? body_name : "";
    label.part = geom_name ? geom_name : "";
    label.robot = label.instance == kRobotRoot;
    if (label.robot) label.instance = "robot";
    const int joint = model->body_jntadr[body];
    label.object = joint >= 0 && model->jnt_type[joint] == mjJNT_FREE;
    if (label.object && !label.instance.empty()) objects.insert(label.instance);
  }
  table.objects_.assign(objects.begin(), objects.end());
  return table;
}

const SegmentLabel* SegmentationLabels::Of(std::int32_t id) const {
  if (id < 0 || id >= static_cast<std::int32_t>(labels_.size())) return nullptr;
  const SegmentLabel& label = labels_[id];
  return label.instance.empty() ? nullptr : &label;
}

ScenePerception::ScenePerception(SegmentationLabels labels, const SceneMap& map,
                                 PerceptionOptions options)
    : labels_(std::move(labels)),
      map_(map),
      options_(options),
      roles_(std::make_shared<Roles>(Roles{RolesOf(labels_, map_, labels_.size())})) {}

void ScenePerception::Reset(const std::string& instruction) {
  instruction_ = instruction;
  first_ = true;
  fixtures_.clear();
  openings_.clear();
  tracks_.clear();
  held_.clear();
  facts_ = {};
  sources_.clear();
  undetermined_.clear();
}

std::string ScenePerception::PlaceOf(const Eigen::Vector3d& rest) const {
  for (const std::string& place : map_.place_order) {
    for (const MapRegion& region : map_.world_regions) {
      if (region.place == place && region.box.Contains(rest)) return place;
    }
    for (const auto& [name, fixture] : map_.fixtures) {
      auto pose = fixtures_.find(name);
      if (pose == fixtures_.end()) continue;
      const Eigen::Vector3d local = ToFixture(pose->second, map_.fixture_height, rest);
      for (const MapRegion& region : fixture.regions) {
        if (region.place == place && region.box.Contains(local)) return place;
      }
      for (const MapDrawer& drawer : fixture.drawers) {
        if (DrawerPlace(drawer.name) != place) continue;
        auto opening = openings_.find(drawer.name);
        if (opening == openings_.end()) continue;
        if (drawer.region.Contains(local - drawer.origin - opening->second * drawer.axis))
          return place;
      }
    }
  }
  return kPlaceUnknown;
}

SceneFacts ScenePerception::Update(const policy::Observation& observation) {
  const Grouped grouped = GroupPoints(observation, roles_->roles);
  const double z0 = map_.fixture_height;

  // Fixtures (they do not move: a later view refines the earlier pose).
  for (const auto& [name, fixture] : map_.fixtures) {
    auto it = grouped.fixture.find(name);
    if (it == grouped.fixture.end() ||
        static_cast<int>(it->second.size()) < options_.min_fixture_points)
      continue;
    std::optional<PlanarPose> previous;
    if (auto p = fixtures_.find(name); p != fixtures_.end()) previous = p->second;
    // Drawer fronts face out of the fixture (+x): prefer the heading that puts them there.
    std::vector<Eigen::Vector3d> drawer_points;
    if (auto d = grouped.drawer.find(name); d != grouped.drawer.end()) {
      for (const auto& [drawer, points] : d->second)
        for (const FitPoint& p : points) drawer_points.push_back(p.world);
    }
    auto prefer = [&](const PlanarPose& pose) {
      double sum = 0.0;
      for (const Eigen::Vector3d& p : drawer_points) sum += ToFixture(pose, z0, p).x();
      return sum;
    };
    fixtures_[name] = FitFixture(it->second, z0, options_.max_fit_points, previous, prefer);
  }

  // Drawer openings against the perceived chest.
  for (const auto& [name, fixture] : map_.fixtures) {
    auto pose = fixtures_.find(name);
    auto seen = grouped.drawer.find(name);
    if (pose == fixtures_.end() || seen == grouped.drawer.end()) continue;
    for (const MapDrawer& drawer : fixture.drawers) {
      auto points = seen->second.find(drawer.name);
      if (points == seen->second.end() ||
          static_cast<int>(points->second.size()) < options_.min_drawer_points)
        continue;
      std::vector<std::pair<Eigen::Vector3d, const MapBox*>> local;
      for (const FitPoint& p : Subsample(points->second, options_.max_fit_points)) {
        local.push_back({ToFixture(pose->second, z0, p.world) - drawer.origin, p.box});
      }
      openings_[drawer.name] = FitOpening(local, drawer);
    }
  }

  // Objects seen now: where each rests.
  const Pose& tcp = observation.tcp_pose;
  const Eigen::Matrix3d tcp_rotation = tcp.orientation.toRotationMatrix();
  const double opening = observation.gripper_open_amount;
  const bool closed_on_something =
      !observation.gripper_open && opening > options_.held_opening_above;
  std::string held;
  int held_points = 0;
  for (const auto& [object, points] : grouped.object) {
    Eigen::Vector3d lo = points.front(), hi = points.front();
    int between = 0;
    for (const Eigen::Vector3d& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // Its lowest height, ignoring the lowest `low_outlier_fraction` of its points: a pixel at an
    // object's silhouette can carry the depth of the surface behind it (a broom standing in its
    // holder had one point 2 cm below the holder's base).
    std::vector<double> heights;
    heights.reserve(points.size());
    for (const Eigen::Vector3d& p : points) heights.push_back(p.z());
    const size_t k = static_cast<size_t>(options_.low_outlier_fraction * heights.size());
    std::nth_element(heights.begin(), heights.begin() + k, heights.end());
    const double low = heights[k];
    // Where it stands: the middle of its lowest part (a broom's head, not its leaning handle).
    Eigen::Vector2d foot_lo(hi.x(), hi.y()), foot_hi(lo.x(), lo.y());
    for (const Eigen::Vector3d& p : points) {
      if (p.z() >= low && p.z() <= low + options_.foot_height) {
        foot_lo = foot_lo.cwiseMin(p.head<2>());
        foot_hi = foot_hi.cwiseMax(p.head<2>());
      }
      const Eigen::Vector3d f = tcp_rotation.transpose() * (p - tcp.position);
      // Between the fingers: across them within the opening plus the pads, along the pads.
      if (std::abs(f.x()) < 0.03 && std::abs(f.y()) < opening + 0.012 && std::abs(f.z()) < 0.03)
        ++between;
    }
    Track& track = tracks_[object];
    const Eigen::Vector2d foot = 0.5 * (foot_lo + foot_hi);
    track.rest = {foot.x(), foot.y(), std::min(0.5 * (low + hi.z()), low + options_.rest_height)};
    track.source = FactSource::kSeen;
    track.place = PlaceOf(track.rest);
    if (closed_on_something && !IsDirt(object) && between >= options_.held_min_points &&
        between > held_points) {
      held = object;
      held_points = between;
    }
  }
  // A held object hidden by the hand moves with it.
  if (held.empty() && closed_on_something && !held_.empty() && !grouped.object.count(held_)) {
    held = held_;
    Track& track = tracks_[held];
    track.rest = tcp.position + tcp_rotation * held_offset_;
    track.place = PlaceOf(track.rest);
    track.source = FactSource::kRemembered;
  }
  held_ = held;
  if (!held_.empty())
    held_offset_ = tcp_rotation.transpose() * (tracks_[held_].rest - tcp.position);

  // Objects not seen now keep their place; at the first view, the instruction's presupposition
  // places the ones never seen.
  if (first_) {
    std::vector<std::string> seen, unseen;
    for (const std::string& object : labels_.objects()) {
      if (IsDirt(object)) continue;
      auto track = tracks_.find(object);
      if (track == tracks_.end()) {
        unseen.push_back(object);
      } else if (track->second.rest.z() >= z0 - options_.absent_below_table) {
        seen.push_back(object);
      }
    }
    // Where an unseen object could hide: a closed drawer, or an occluded place of a fixture in
    // view (the cupboard's inside).
    std::vector<std::string> hiding;
    for (const auto& [drawer, q] : openings_) {
      if (DrawerStateOf(q) == DrawerState::kClosed) hiding.push_back(DrawerPlace(drawer));
    }
    for (const std::string& place : map_.occluded_places) {
      for (const auto& [name, fixture] : map_.fixtures) {
        const bool has = std::any_of(fixture.regions.begin(), fixture.regions.end(),
                                     [&](const MapRegion& r) { return r.place == place; });
        if (has && fixtures_.count(name)) hiding.push_back(place);
      }
    }
    for (const auto& [object, place] :
         PresupposedPlaces(instruction_, seen, unseen, hiding, &undetermined_)) {
      Track& track = tracks_[object];
      track.place = place;
      track.rest = Eigen::Vector3d(0, 0, z0);  // unknown point; only the place is presupposed
      track.source = FactSource::kPresupposed;
    }
    first_ = false;
  }
  for (auto& [object, track] : tracks_) {
    if (!grouped.object.count(object) && object != held_ && track.source == FactSource::kSeen)
      track.source = FactSource::kRemembered;
  }
  for (const auto& [object, points] : grouped.object) undetermined_.erase(object);

  SceneFacts facts;
  facts.drawer_opening = openings_;
  sources_.clear();
  for (const auto& [object, track] : tracks_) {
    if (track.source != FactSource::kPresupposed &&
        track.rest.z() < z0 - options_.absent_below_table)
      continue;  // parked or fallen to the floor: not in the scene
    if (IsDirt(object)) {
      ++facts.dirt_total;
      if (track.place == kPlaceDustpan) ++facts.dirt_in_dustpan;
      continue;
    }
    facts.object_place[object] = track.place;
    sources_[object] = track.source;
  }
  facts.held_object = held_;
  facts_ = facts;
  return facts;
}

SceneFacts SceneFactsFromObservation(const policy::Observation& observation,
                                     const SegmentationLabels& labels, const SceneMap& map) {
  ScenePerception perception(labels, map);
  perception.Reset();
  return perception.Update(observation);
}

}  // namespace decobench::deco
