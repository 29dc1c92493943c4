#include <decobench/config.h>
#include <decobench/learn/features.h>
#include <decobench/render/camera_frame.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace decobench::learn {
namespace {

constexpr int kArmJoints = 7;

// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// Minimum-area rectangle of the hull: (long side, short side, direction of the long side).
void MinAreaRect(const std::vector<Eigen::Vector2d>& hull, double& long_side, double& short_side,
                 double& yaw) {
  long_side = short_side = yaw = 0.0;
  if (hull.size() < 2) return;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-9) continue;
    const Eigen::Vector2d u = e.normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
    for (const Eigen::Vector2d& q : hull) {
      umin = std::min(umin, q.dot(u));
      umax = std::max(umax, q.dot(u));
      vmin = std::min(vmin, q.dot(v));
      vmax = std::max(vmax, q.dot(v));
    }
    const double area = (umax - umin) * (vmax - vmin);
    if (area < best) {
      best = area;
      const double a = umax - umin, b = vmax - vmin;
      if (a >= b) {
        long_side = a, short_side = b, yaw = std::atan2(u.y(), u.x());
      } else {
        long_side = b, short_side = a, yaw = std::atan2(v.y(), v.x());
      }
    }
  }
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

struct Accumulator {
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d rgb_sum = Eigen::Vector3d::Zero();
  int on_robot = 0;
};

}  // namespace

const std::array<const char*, kFeatureDim>& FeatureNames() {
  static const std::array<const char*, kFeatureDim> names = {
      "centroid_x", "centroid_y", "centroid_z", "long_side", "short_side",
      "height",     "red",        "green",      "blue",      "log_points"};
  return names;
}

double WrapPositive(double angle, double period) {
  double a = std::fmod(angle, period);
  if (a < 0) a += period;
  if (a >= period) a -= period;
  return a;
}

FeatureVector Segment::Features() const {
  FeatureVector f;
  f << centroid, extent, rgb, std::log(static_cast<double>(std::max(count, 1)));
  return f;
}

RobotMask::RobotMask()
    : model_(sim::Model::FromFile(std::filesystem::path(kAssetDir) / "robot" / "panda.xml")) {
  data_ = mj_makeData(model_->get());
  const mjModel* m = model_->get();
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != 0) geoms_.push_back(g);  // the robot's, not a world decoration
  }
  base_body_ = model_->BodyId("panda_link0");
  std::array<double, 7> home{0, 0, 0, -1.5, 0, 1.5, 0.78};
  SetConfiguration(home, 0.04);
}

RobotMask::~RobotMask() {
  if (data_ != nullptr) mj_deleteData(data_);
}

void RobotMask::SetConfiguration(const std::array<double, 7>& joints, double finger_opening) {
  const mjModel* m = model_->get();
  // The robot-only model's joints are the 7 arm hinges followed by the two finger slides.
  int arm = 0;
  for (int j = 0; j < m->njnt; ++j) {
    const int adr = m->jnt_qposadr[j];
    if (m->jnt_type[j] == mjJNT_HINGE && arm < kArmJoints) {
      data_->qpos[adr] = joints[arm++];
    } else if (m->jnt_type[j] == mjJNT_SLIDE) {
      data_->qpos[adr] = finger_opening;
    }
  }
  mj_kinematics(m, data_);
}

bool RobotMask::Contains(const Eigen::Vector3d& p, double margin) const {
  const mjModel* m = model_->get();
  for (int g : geoms_) {
    const Eigen::Map<const Eigen::Vector3d> c(data_->geom_xpos + 3 * g);
    if ((p - c).norm() > m->geom_rbound[g] + margin) continue;
    // Into the geom frame; inside the (inflated) primitive.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(data_->geom_xmat + 9 * g);
    const Eigen::Vector3d local = r.transpose() * (p - c);
    const mjtNum* size = m->geom_size + 3 * g;
    bool inside = false;
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE: inside = local.norm() <= size[0] + margin; break;
      case mjGEOM_CAPSULE: {
        const double z = std::clamp(local.z(), -size[1], size[1]);
        inside = (local - Eigen::Vector3d(0, 0, z)).norm() <= size[0] + margin;
        break;
      }
      case mjGEOM_CYLINDER:
        inside = local.head<2>().norm() <= size[0] + margin && std::abs(local.z()) <= size[1] + margin;
        break;
      case mjGEOM_BOX:
        inside = (local.cwiseAbs() - Eigen::Vector3d(size[0], size[1], size[2])).maxCoeff() <= margin;
        break;
      default: inside = true;  // within the bounding sphere: conservative
    }
    if (inside) return true;
  }
  return false;
}

Eigen::Vector3d RobotMask::BasePosition() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * base_body_);
}

std::vector<Segment> ExtractSegments(const policy::Observation& observation, RobotMask& mask,
                                     const SegmentOptions& options) {
  mask.SetConfiguration(observation.joint_positions, observation.gripper_open_amount);
  const Eigen::Vector3d base = mask.BasePosition();
  std::map<int, Accumulator> by_geom;
  for (const render::CameraFrame& frame : observation.cameras) {
    if (frame.depth.empty() || frame.segmentation.empty() || frame.rgb.empty()) {
      throw std::invalid_argument(fmt::format(
          "ExtractSegments: camera '{}' lacks RGB, depth or segmentation; the learned policy "
          "needs all three",
          frame.name));
    }
    const render::PointCloud cloud = render::WorldPointCloud(frame, true);
    for (int i = 0; i < cloud.size(); ++i) {
      const int geom = cloud.geom_ids[i];
      if (geom == render::kBackgroundId) continue;
      const Eigen::Vector3d p = cloud.points.col(i).cast<double>();
      if ((p - base).norm() > options.max_distance) continue;
      Accumulator& acc = by_geom[geom];
      acc.points.push_back(p);
      const uint8_t* c = &frame.rgb[3 * cloud.pixels[i]];
      acc.rgb_sum += Eigen::Vector3d(c[0], c[1], c[2]) / 255.0;
      if (mask.Contains(p, options.robot_margin)) ++acc.on_robot;
    }
  }
  std::vector<Segment> segments;
  for (auto& [geom, acc] : by_geom) {
    const int n = static_cast<int>(acc.points.size());
    if (n < options.min_points) continue;
    if (acc.on_robot > options.robot_fraction * n) continue;
    Segment s;
    s.geom_id = geom;
    s.count = n;
    s.rgb = acc.rgb_sum / n;
    std::vector<Eigen::Vector2d> xy;
    std::vector<double> z;
    xy.reserve(n);
    z.reserve(n);
    for (const Eigen::Vector3d& p : acc.points) {
      s.centroid += p;
      xy.emplace_back(p.x(), p.y());
      z.push_back(p.z());
    }
    s.centroid /= n;
    double yaw = 0.0;
    MinAreaRect(ConvexHull(std::move(xy)), s.extent.x(), s.extent.y(), yaw);
    s.extent.z() = Percentile(z, 0.95) - Percentile(z, 0.05);
    // A near-square footprint has no long side: its direction is defined only modulo 90°.
    s.yaw_period = s.extent.x() > 1.25 * s.extent.y() ? M_PI : M_PI / 2;
    s.yaw = WrapPositive(yaw, s.yaw_period);
    segments.push_back(s);
  }
  return segments;
}

policy::Observation ObservationFromFrame(const dataset::DatasetInfo& info,
                                         const dataset::Frame& frame) {
  policy::Observation obs;
  if (!frame.cameras.empty() && frame.cameras.size() != info.cameras.size()) {
    throw std::invalid_argument(fmt::format("ObservationFromFrame: frame has {} cameras, the "
                                            "dataset declares {}",
                                            frame.cameras.size(), info.cameras.size()));
  }
  for (size_t c = 0; c < frame.cameras.size(); ++c) {
    const dataset::CameraSpec& spec = info.cameras[c];
    const dataset::CameraFrame& src = frame.cameras[c];
    if (src.encoded) {
      throw std::invalid_argument("ObservationFromFrame: frame holds encoded images");
    }
    render::CameraFrame f;
    f.name = spec.name;
    f.width = spec.width;
    f.height = spec.height;
    f.rgb = src.rgb;
    f.depth = src.depth;
    f.segmentation = src.mask;
    f.intrinsics = spec.intrinsics;
    f.extrinsics = src.extrinsics;
    f.near = spec.near;
    f.far = spec.far;
    obs.cameras.push_back(std::move(f));
  }
  const auto& t = frame.tcp_pose;
  obs.tcp_pose.position = Eigen::Vector3d(t[0], t[1], t[2]);
  obs.tcp_pose.orientation = Eigen::Quaterniond(t[6], t[3], t[4], t[5]).normalized();
  obs.gripper_open_amount = frame.gripper_open_amount;
  obs.gripper_open = frame.gripper_open != 0;
  for (int j = 0; j < 7; ++j) {
    obs.joint_positions[j] = frame.joint_positions[j];
    obs.joint_velocities[j] = frame.joint_velocities[j];
  }
  obs.time = frame.time;
  return obs;
}

}  // namespace decobench::learn
