#include <decobench/render/camera_frame.h>
#include <decobench/render/render_error.h>

#include <Eigen/Geometry>
#include <cmath>

namespace decobench::render {

Eigen::Matrix3d IntrinsicsFromFovy(double fovy_deg, int width, int height) {
  // MuJoCo's frustum spans the image edges, so pixel centres sit at integer coordinates and the
  // principal point is the image centre ((size - 1) / 2). The horizontal field of view follows
  // from the aspect ratio: pixels are square.
  const double f = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 0) = f;
  k(1, 1) = f;
  k(0, 2) = 0.5 * (width - 1);
  k(1, 2) = 0.5 * (height - 1);
  return k;
}

Eigen::Matrix4d ExtrinsicsFromMujocoPose(const mjtNum xpos[3], const mjtNum xmat[9]) {
  // Columns of xmat are the MuJoCo camera axes (x right, y up, z backward) in world coordinates;
  // OpenCV's camera frame flips y and z.
  Eigen::Matrix3d r_mujoco;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r_mujoco(i, j) = xmat[3 * i + j];
  }
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 3>(0, 0) = r_mujoco * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  t.block<3, 1>(0, 3) = Eigen::Vector3d(xpos[0], xpos[1], xpos[2]);
  return t;
}

std::optional<Eigen::Vector2d> ProjectToPixel(const CameraFrame& frame,
                                              const Eigen::Vector3d& world_point) {
  const Eigen::Matrix3d r = frame.extrinsics.block<3, 3>(0, 0);
  const Eigen::Vector3d t = frame.extrinsics.block<3, 1>(0, 3);
  const Eigen::Vector3d p = r.transpose() * (world_point - t);
  if (p.z() <= 0.0) return std::nullopt;
  const Eigen::Vector3d uv = frame.intrinsics * (p / p.z());
  return Eigen::Vector2d(uv.x(), uv.y());
}

Eigen::Vector3d PixelToWorld(const CameraFrame& frame, double row, double col, double depth_m) {
  const Eigen::Matrix3d& k = frame.intrinsics;
  const Eigen::Vector3d p((col - k(0, 2)) / k(0, 0) * depth_m, (row - k(1, 2)) / k(1, 1) * depth_m,
                          depth_m);
  return frame.extrinsics.block<3, 3>(0, 0) * p + frame.extrinsics.block<3, 1>(0, 3);
}

PointCloud WorldPointCloud(const CameraFrame& frame, bool with_geom_ids) {
  const int n = frame.pixel_count();
  if (static_cast<int>(frame.depth.size()) != n) {
    throw RenderError("WorldPointCloud: camera '" + frame.name + "' frame has no depth channel");
  }
  const bool ids = with_geom_ids && static_cast<int>(frame.segmentation.size()) == n;
  const float near = static_cast<float>(frame.near);
  const float far = static_cast<float>(frame.far);

  PointCloud cloud;
  cloud.pixels.reserve(n);
  for (int i = 0; i < n; ++i) {
    const float d = frame.depth[i];
    if (d < far && d >= near) cloud.pixels.push_back(i);
  }
  const int count = static_cast<int>(cloud.pixels.size());
  cloud.points.resize(3, count);
  if (ids) cloud.geom_ids.resize(count);

  const Eigen::Matrix3d& k = frame.intrinsics;
  const Eigen::Matrix3d r = frame.extrinsics.block<3, 3>(0, 0);
  const Eigen::Vector3d t = frame.extrinsics.block<3, 1>(0, 3);
  for (int j = 0; j < count; ++j) {
    const int i = cloud.pixels[j];
    const int row = i / frame.width;
    const int col = i % frame.width;
    const double d = frame.depth[i];
    const Eigen::Vector3d p((col - k(0, 2)) / k(0, 0) * d, (row - k(1, 2)) / k(1, 1) * d, d);
    cloud.points.col(j) = (r * p + t).cast<float>();
    if (ids) cloud.geom_ids[j] = frame.segmentation[i];
  }
  return cloud;
}

std::vector<int32_t> SegmentationToBodies(const mjModel* model,
                                          const std::vector<int32_t>& geom_segmentation,
                                          bool root_bodies) {
  std::vector<int32_t> bodies(geom_segmentation.size(), kBackgroundId);
  for (size_t i = 0; i < geom_segmentation.size(); ++i) {
    const int32_t geom = geom_segmentation[i];
    if (geom < 0 || geom >= model->ngeom) continue;
    const int body = model->geom_bodyid[geom];
    bodies[i] = root_bodies ? model->body_rootid[body] : body;
  }
  return bodies;
}

std::string BodyNameOfGeom(const mjModel* model, int32_t geom_id) {
  if (geom_id < 0 || geom_id >= model->ngeom) return "";
  const char* name = mj_id2name(model, mjOBJ_BODY, model->geom_bodyid[geom_id]);
  return name ? name : "";
}

}  // namespace decobench::render
