// CameraFrame geometry: intrinsics/extrinsics, projection, world point clouds and segmentation by
// body, checked against the known geometry of tests/data/render/box_scene.xml.
#include <decobench/render/camera_frame.h>
#include <decobench/render/render_error.h>
#include <decobench/render/renderer.h>
#include <decobench/sim/simulation.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace decobench::render {
namespace {

std::string DataPath(const std::string& name) {
  return std::string(DECOBENCH_TEST_DATA_DIR) + "/render/" + name;
}

// Distance from world point `p` to the surface of box geom `geom` (inside or outside).
double DistanceToBoxSurface(const mjModel* m, const mjData* d, int geom, const Eigen::Vector3d& p) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = d->geom_xmat[9 * geom + i];
  const Eigen::Vector3d centre(d->geom_xpos + 3 * geom);
  const Eigen::Vector3d half(m->geom_size + 3 * geom);
  const Eigen::Vector3d local = (r.transpose() * (p - centre)).cwiseAbs();
  const Eigen::Vector3d outside = (local - half).cwiseMax(0.0);
  if (outside.norm() > 0.0) return outside.norm();
  return (half - local).minCoeff();
}

class CameraFrameTest : public ::testing::Test {
 protected:
  CameraFrameTest()
      : model_(sim::Model::FromFile(DataPath("box_scene.xml"))), sim_(model_), renderer_(model_) {}

  const mjModel* m() const { return model_->get(); }
  int Geom(const char* name) const { return model_->GeomId(name); }

  sim::ModelPtr model_;
  sim::Simulation sim_;
  Renderer renderer_;
};

TEST(IntrinsicsTest, FromFovy) {
  const Eigen::Matrix3d k = IntrinsicsFromFovy(90.0, 200, 100);
  EXPECT_NEAR(k(0, 0), 50.0, 1e-9);  // half height / tan(45 deg)
  EXPECT_NEAR(k(1, 1), 50.0, 1e-9);
  EXPECT_NEAR(k(0, 2), 99.5, 1e-12);
  EXPECT_NEAR(k(1, 2), 49.5, 1e-12);
  EXPECT_EQ(k(2, 2), 1.0);
  EXPECT_EQ(k(0, 1), 0.0);
  EXPECT_EQ(k(2, 0), 0.0);
}

TEST(ExtrinsicsTest, MujocoCameraToOpenCv) {
  // A MuJoCo camera with identity orientation looks along world -z with +y up.
  const mjtNum pos[3] = {1, 2, 3};
  const mjtNum identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const Eigen::Matrix4d t = ExtrinsicsFromMujocoPose(pos, identity);
  EXPECT_EQ((t.block<3, 1>(0, 0)), Eigen::Vector3d(1, 0, 0));   // x right = world +x
  EXPECT_EQ((t.block<3, 1>(0, 1)), Eigen::Vector3d(0, -1, 0));  // y down = world -y
  EXPECT_EQ((t.block<3, 1>(0, 2)), Eigen::Vector3d(0, 0, -1));  // z forward = world -z
  EXPECT_EQ((t.block<3, 1>(0, 3)), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(t.row(3), Eigen::RowVector4d(0, 0, 0, 1));
  EXPECT_NEAR((t.block<3, 3>(0, 0).determinant()), 1.0, 1e-12);
}

TEST_F(CameraFrameTest, CalibrationOfTopCamera) {
  CameraFrame frame = renderer_.Render(sim_.d(), "top", 128, 96);
  const double f = 48.0 / std::tan(22.5 * M_PI / 180.0);
  EXPECT_NEAR(frame.intrinsics(0, 0), f, 1e-9);
  EXPECT_NEAR(frame.intrinsics(1, 1), f, 1e-9);
  EXPECT_NEAR(frame.intrinsics(0, 2), 63.5, 1e-12);
  EXPECT_NEAR(frame.intrinsics(1, 2), 47.5, 1e-12);
  EXPECT_TRUE((frame.extrinsics.block<3, 1>(0, 3).isApprox(Eigen::Vector3d(0, 0, 1))));
  EXPECT_TRUE((frame.extrinsics.block<3, 1>(0, 2).isApprox(Eigen::Vector3d(0, 0, -1))));
  EXPECT_TRUE((frame.extrinsics.block<3, 1>(0, 1).isApprox(Eigen::Vector3d(0, -1, 0))));
}

TEST_F(CameraFrameTest, KnownWorldPointProjectsToExpectedPixel) {
  // The top of the red marker sphere, (0.3, -0.05, 0.09), is 0.91 m below "top": with
  // f = 64 / tan(22.5 deg) it lands at column 63.5 + f * 0.3 / 0.91 and row 63.5 + f * 0.05 /
  // 0.91 (image y points to world -y).
  CameraFrame frame = renderer_.Render(sim_.d(), "top", 128, 128);
  const Eigen::Vector3d top_of_marker(0.3, -0.05, 0.09);
  const double f = 64.0 / std::tan(22.5 * M_PI / 180.0);
  std::optional<Eigen::Vector2d> uv = ProjectToPixel(frame, top_of_marker);
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 63.5 + f * 0.3 / 0.91, 1e-9);
  EXPECT_NEAR(uv->y(), 63.5 + f * 0.05 / 0.91, 1e-9);
  const int col = static_cast<int>(std::lround(uv->x()));
  const int row = static_cast<int>(std::lround(uv->y()));
  EXPECT_EQ(frame.GeomAt(row, col), Geom("marker_x"));
  EXPECT_NEAR(frame.DepthAt(row, col), 0.91, 0.002);
  // Points behind the camera do not project.
  EXPECT_FALSE(ProjectToPixel(frame, Eigen::Vector3d(0, 0, 2)).has_value());
}

TEST_F(CameraFrameTest, BoxSilhouetteMatchesProjectionInNonSquareImages) {
  // Project points just inside and just outside the corners of the cube's top face (>= 1.5 px
  // from the edges); the segmentation must agree for wide, tall and oblique views (checks the
  // aspect ratio handling and the principal point).
  const int box = Geom("target_box");
  struct View {
    const char* camera;
    int width, height;
    double margin;  // metres from the corner along both face axes
  };
  for (View view : {View{"top", 160, 120, 0.012}, View{"top", 90, 160, 0.012},
                    View{"oblique", 200, 120, 0.03}}) {
    CameraFrame frame = renderer_.Render(sim_.d(), view.camera, view.width, view.height);
    const bool top = std::string(view.camera) == "top";
    for (int corner = 0; corner < 4; ++corner) {
      const double sx = corner & 1 ? 1.0 : -1.0;
      const double sy = corner & 2 ? 1.0 : -1.0;
      auto label = [&](double offset) {
        const Eigen::Vector3d p(sx * (0.1 + offset), sy * (0.1 + offset), 0.2);
        std::optional<Eigen::Vector2d> px = ProjectToPixel(frame, p);
        EXPECT_TRUE(px.has_value());
        return frame.GeomAt(static_cast<int>(std::lround(px->y())),
                            static_cast<int>(std::lround(px->x())));
      };
      EXPECT_EQ(label(-view.margin), box)
          << view.camera << " " << view.width << "x" << view.height << " corner " << corner;
      // From "oblique" some corners are backed by the cube's own side faces.
      if (top) {
        EXPECT_NE(label(view.margin), box)
            << view.width << "x" << view.height << " corner " << corner;
      }
    }
  }
}

TEST_F(CameraFrameTest, PixelToWorldInvertsProjection) {
  CameraFrame frame = renderer_.Render(sim_.d(), "oblique", 160, 120, {false, false, false});
  const Eigen::Vector3d p = PixelToWorld(frame, 37.25, 101.5, 1.3);
  std::optional<Eigen::Vector2d> uv = ProjectToPixel(frame, p);
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 101.5, 1e-9);
  EXPECT_NEAR(uv->y(), 37.25, 1e-9);
  const Eigen::Vector3d cam =
      frame.extrinsics.block<3, 3>(0, 0).transpose() * (p - frame.extrinsics.block<3, 1>(0, 3));
  EXPECT_NEAR(cam.z(), 1.3, 1e-12);
}

TEST_F(CameraFrameTest, WorldPointCloudOfBoxesLiesOnTheirFaces) {
  // Every point that segmentation assigns to a box lies within 3 mm of that box's surface, and
  // every floor point within 3 mm of z = 0.
  const int floor = Geom("floor");
  for (const char* camera : {"oblique", "top"}) {
    CameraFrame frame = renderer_.Render(sim_.d(), camera, 320, 240);
    PointCloud cloud = WorldPointCloud(frame);
    ASSERT_EQ(cloud.geom_ids.size(), static_cast<size_t>(cloud.size()));
    ASSERT_EQ(cloud.pixels.size(), static_cast<size_t>(cloud.size()));
    int box_points = 0;
    int tilted_points = 0;
    for (int i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d p = cloud.points.col(i).cast<double>();
      const int geom = cloud.geom_ids[i];
      ASSERT_EQ(geom, frame.segmentation[cloud.pixels[i]]);
      if (geom == Geom("target_box") || geom == Geom("tilted_box")) {
        (geom == Geom("target_box") ? box_points : tilted_points)++;
        ASSERT_LT(DistanceToBoxSurface(m(), sim_.d(), geom, p), 0.003)
            << camera << " point " << p.transpose() << " of " << model_->Name(mjOBJ_GEOM, geom);
      } else if (geom == floor) {
        ASSERT_NEAR(p.z(), 0.0, 0.003) << camera << " point " << p.transpose();
      }
    }
    EXPECT_GT(box_points, 2000) << camera;
    EXPECT_GT(tilted_points, 200) << camera;
  }
}

TEST_F(CameraFrameTest, PointCloudSkipsBackgroundAndCanOmitIds) {
  CameraFrame frame = renderer_.Render(sim_.d(), "oblique", 128, 128);
  int background = 0;
  for (float d : frame.depth) background += d >= static_cast<float>(frame.far);
  ASSERT_GT(background, 0);
  PointCloud cloud = WorldPointCloud(frame, /*with_geom_ids=*/false);
  EXPECT_EQ(cloud.size(), frame.pixel_count() - background);
  EXPECT_TRUE(cloud.geom_ids.empty());
  for (int32_t pixel : cloud.pixels) EXPECT_NE(frame.segmentation[pixel], kBackgroundId);

  CameraFrame no_depth = renderer_.Render(sim_.d(), "oblique", 32, 32, {true, false, false});
  EXPECT_THROW(WorldPointCloud(no_depth), RenderError);
}

TEST_F(CameraFrameTest, SegmentationByBody) {
  CameraFrame frame = renderer_.Render(sim_.d(), "top", 128, 128);
  std::vector<int32_t> bodies = SegmentationToBodies(m(), frame.segmentation);
  ASSERT_EQ(bodies.size(), frame.segmentation.size());
  EXPECT_EQ(bodies[frame.Index(64, 64)], model_->BodyId("target"));
  EXPECT_EQ(bodies[frame.Index(0, 0)], 0);  // The floor belongs to the world body.
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (frame.segmentation[i] == Geom("marker_x") || frame.segmentation[i] == Geom("marker_y")) {
      ASSERT_EQ(bodies[i], model_->BodyId("markers"));
    }
  }
  EXPECT_EQ(BodyNameOfGeom(m(), Geom("target_box")), "target");
  EXPECT_EQ(BodyNameOfGeom(m(), Geom("marker_y")), "markers");
  EXPECT_EQ(BodyNameOfGeom(m(), Geom("floor")), "world");
  EXPECT_EQ(BodyNameOfGeom(m(), kBackgroundId), "");
  EXPECT_EQ(BodyNameOfGeom(m(), 999), "");

  std::vector<int32_t> ids = {kBackgroundId, Geom("tilted_box"), 999};
  EXPECT_EQ(SegmentationToBodies(m(), ids),
            (std::vector<int32_t>{kBackgroundId, model_->BodyId("tilted"), kBackgroundId}));
}

TEST(SegmentationRootBodyTest, MapsArticulatedBodiesToTheirRoot) {
  auto model = sim::Model::FromFile(DataPath("clutter_scene.xml"));
  const mjModel* m = model->get();
  const int hand = model->GeomId("arm_hand_geom");
  const int object = model->GeomId("obj07_geom");
  std::vector<int32_t> ids = {hand, object, kBackgroundId};
  EXPECT_EQ(
      SegmentationToBodies(m, ids, /*root_bodies=*/true),
      (std::vector<int32_t>{model->BodyId("arm_base"), model->BodyId("obj07"), kBackgroundId}));
  EXPECT_EQ(SegmentationToBodies(m, ids)[0], model->BodyId("arm_hand"));
}

}  // namespace
}  // namespace decobench::render
