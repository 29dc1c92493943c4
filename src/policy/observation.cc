#include <decobench/policy/observation.h>
#include <fmt/format.h>

#include <stdexcept>

namespace decobench::policy {

const render::CameraFrame* Observation::Camera(const std::string& name) const {
  for (const render::CameraFrame& frame : cameras) {
    if (frame.name == name) return &frame;
  }
  return nullptr;
}

std::vector<std::string> Observation::CameraNames() const {
  std::vector<std::string> names;
  for (const render::CameraFrame& frame : cameras) names.push_back(frame.name);
  return names;
}

bool GripperOpenFromAmount(double open_amount) {
  return robot::GripperOpenAt(open_amount);
}

ObservationSource::ObservationSource(const sim::Simulation& sim, render::Renderer* renderer,
                                     std::vector<render::CameraSpec> cameras,
                                     render::Channels channels)
    : sim_(sim),
      renderer_(renderer),
      cameras_(std::move(cameras)),
      channels_(channels),
      handles_(robot::PandaHandles::Resolve(sim.model())) {}

Observation ObservationSource::Capture(bool with_cameras) {
  // No mj_forward: the kinematics are those of the last physics step, exactly what the recorder
  // stores in datasets and what the executor reads, and observing changes nothing.
  const mjData* d = sim_.d();
  Observation obs;
  obs.time = d->time;
  obs.tcp_pose = handles_.TcpPose(d);
  obs.gripper_open_amount = handles_.FingerOpening(d);
  obs.gripper_open = GripperOpenFromAmount(obs.gripper_open_amount);
  const robot::ArmConfig q = handles_.ArmQpos(d), v = handles_.ArmQvel(d);
  for (int i = 0; i < robot::kArmDof; ++i) {
    obs.joint_positions[i] = q[i];
    obs.joint_velocities[i] = v[i];
  }
  if (with_cameras && renderer_ != nullptr && !cameras_.empty()) {
    obs.cameras = renderer_->RenderAll(d, cameras_, channels_);
  }
  return obs;
}

namespace {

// Per geom: true when its points are dropped.
std::vector<bool> ExcludedGeoms(const mjModel* model, const PointCloudFilter& filter) {
  if (filter.exclude_bodies.empty() && filter.exclude_geoms.empty()) return {};
  if (model == nullptr) {
    throw std::invalid_argument("FusePointClouds: excluding geoms or bodies needs the model");
  }
  std::vector<bool> body_excluded(model->nbody, false);
  for (int b : filter.exclude_bodies) {
    if (b < 0 || b >= model->nbody) {
      throw std::invalid_argument(
          fmt::format("FusePointClouds: body id {} out of range [0, {})", b, model->nbody));
    }
    body_excluded[b] = true;
  }
  // Bodies are stored parents first, so one pass propagates exclusion down each subtree.
  for (int b = 1; b < model->nbody; ++b) {
    if (body_excluded[model->body_parentid[b]]) body_excluded[b] = true;
  }
  std::vector<bool> excluded(model->ngeom, false);
  for (int g = 0; g < model->ngeom; ++g) excluded[g] = body_excluded[model->geom_bodyid[g]];
  for (int g : filter.exclude_geoms) {
    if (g < 0 || g >= model->ngeom) {
      throw std::invalid_argument(
          fmt::format("FusePointClouds: geom id {} out of range [0, {})", g, model->ngeom));
    }
    excluded[g] = true;
  }
  return excluded;
}

}  // namespace

FusedPointCloud FusePointClouds(const Observation& observation, const mjModel* model,
                                const PointCloudFilter& filter) {
  const std::vector<bool> excluded = ExcludedGeoms(model, filter);
  const bool need_ids = !excluded.empty() || filter.drop_unsegmented;
  std::vector<render::PointCloud> clouds;
  int total = 0;
  for (const render::CameraFrame& frame : observation.cameras) {
    if (frame.depth.empty()) {
      throw std::invalid_argument(fmt::format(
          "FusePointClouds: camera '{}' has no depth channel; capture with depth enabled",
          frame.name));
    }
    if (need_ids && frame.segmentation.empty()) {
      throw std::invalid_argument(fmt::format(
          "FusePointClouds: camera '{}' has no segmentation channel, which excluding geoms or "
          "bodies needs",
          frame.name));
    }
    clouds.push_back(render::WorldPointCloud(frame, /*with_geom_ids=*/!frame.segmentation.empty()));
    total += clouds.back().size();
  }
  FusedPointCloud fused;
  fused.points.resize(3, total);
  fused.geom_ids.reserve(total);
  fused.cameras.reserve(total);
  int n = 0;
  for (size_t c = 0; c < clouds.size(); ++c) {
    const render::PointCloud& cloud = clouds[c];
    for (int i = 0; i < cloud.size(); ++i) {
      const int32_t geom = cloud.geom_ids.empty() ? render::kBackgroundId : cloud.geom_ids[i];
      if (filter.drop_unsegmented && geom == render::kBackgroundId) continue;
      if (geom >= 0 && geom < static_cast<int32_t>(excluded.size()) && excluded[geom]) continue;
      const Eigen::Vector3f p = cloud.points.col(i);
      if (filter.crop && !filter.crop->contains(p)) continue;
      fused.points.col(n++) = p;
      fused.geom_ids.push_back(geom);
      fused.cameras.push_back(static_cast<std::int16_t>(c));
    }
  }
  fused.points.conservativeResize(3, n);
  return fused;
}

}  // namespace decobench::policy
