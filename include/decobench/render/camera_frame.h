// One rendered camera image (RGB, metric depth, geom segmentation) with its calibration, and the
// geometry helpers built on it: pixel projection, world point clouds, segmentation by body.
#pragma once

#include <decobench/render/render_error.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace decobench::render {

// Segmentation value of pixels that show no model geom (background, sites, decorations).
inline constexpr int32_t kBackgroundId = -1;

// A rendered camera image. Every image is row-major with row 0 at the top of the image and
// column 0 at its left; channels that were not requested are left empty.
struct CameraFrame {
  // Name of the model camera that produced the frame.
  std::string name;
  int width = 0;
  int height = 0;
  // 8-bit RGB, height x width x 3.
  std::vector<uint8_t> rgb;
  // Depth along the optical axis (z in the camera frame) in metres, height x width. Pixels that
  // show nothing closer than the far plane hold `far`.
  std::vector<float> depth;
  // Id of the model geom seen at each pixel, height x width; kBackgroundId where none is.
  std::vector<int32_t> segmentation;
  // Pinhole intrinsics [fx 0 cx; 0 fy cy; 0 0 1] in pixels, with pixel (col, row) centred at
  // integer coordinates (so cx = (width - 1) / 2, cy = (height - 1) / 2).
  Eigen::Matrix3d intrinsics = Eigen::Matrix3d::Identity();
  // Camera-to-world transform in the OpenCV convention: camera x right, y down, z forward.
  Eigen::Matrix4d extrinsics = Eigen::Matrix4d::Identity();
  // Clipping planes in metres (depth is only meaningful in [near, far)).
  double near = 0.0;
  double far = 0.0;

  // Number of pixels (width * height).
  int pixel_count() const { return width * height; }
  // Row-major index of pixel (row, col).
  int Index(int row, int col) const { return row * width + col; }
  // Depth in metres at (row, col); requires the depth channel.
  float DepthAt(int row, int col) const { return depth[Index(row, col)]; }
  // Geom id at (row, col); requires the segmentation channel.
  int32_t GeomAt(int row, int col) const { return segmentation[Index(row, col)]; }
  // Pointer to the 3 RGB bytes of (row, col); requires the RGB channel.
  const uint8_t* RgbAt(int row, int col) const { return &rgb[3 * Index(row, col)]; }
};

// A world-frame point cloud with one point per pixel of valid depth.
struct PointCloud {
  // World-frame positions, 3 x N, metres.
  Eigen::Matrix3Xf points;
  // Row-major index (row * width + col) of the pixel each point came from.
  std::vector<int32_t> pixels;
  // Geom id of each point's pixel; empty unless requested and the frame has segmentation.
  std::vector<int32_t> geom_ids;

  // Number of points.
  int size() const { return static_cast<int>(points.cols()); }
};

// Pinhole intrinsics for an image of width x height with vertical field of view `fovy_deg`
// (square pixels, as MuJoCo renders them).
Eigen::Matrix3d IntrinsicsFromFovy(double fovy_deg, int width, int height);

// OpenCV-convention camera-to-world transform of a MuJoCo camera pose (`xpos`, row-major
// `xmat` as in mjData::cam_xpos/cam_xmat; MuJoCo cameras look along -z with +y up).
Eigen::Matrix4d ExtrinsicsFromMujocoPose(const mjtNum xpos[3], const mjtNum xmat[9]);

// Pixel coordinates (x = column, y = row, fractional) of a world point, or nullopt when the point
// is not in front of the camera. The result may lie outside the image.
std::optional<Eigen::Vector2d> ProjectToPixel(const CameraFrame& frame,
                                              const Eigen::Vector3d& world_point);

// World position of pixel (row, col) at depth `depth_m` along the optical axis.
Eigen::Vector3d PixelToWorld(const CameraFrame& frame, double row, double col, double depth_m);

// The world-frame point cloud of a frame: one point per pixel whose depth is below `far` (and
// above `near`). With `with_geom_ids` and a segmentation channel, also each point's geom id.
// Throws RenderError when the frame has no depth channel.
PointCloud WorldPointCloud(const CameraFrame& frame, bool with_geom_ids = true);

// Maps a per-pixel geom-id image to body ids (kBackgroundId stays). With `root_bodies`, maps to
// the root body below the world (the whole free object or robot) instead of the geom's own body.
std::vector<int32_t> SegmentationToBodies(const mjModel* model,
                                          const std::vector<int32_t>& geom_segmentation,
                                          bool root_bodies = false);

// Name of the body owning geom `geom_id` ("" for kBackgroundId, out-of-range ids and unnamed
// bodies).
std::string BodyNameOfGeom(const mjModel* model, int32_t geom_id);

}  // namespace decobench::render
