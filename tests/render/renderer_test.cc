// Renderer: depth accuracy, segmentation labels, orientation, errors, determinism and the use of
// several renderers from one thread or several threads.
#include <decobench/config.h>
#include <decobench/render/render_error.h>
#include <decobench/render/renderer.h>
#include <decobench/sim/simulation.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>

namespace decobench::render {
namespace {

using ::testing::HasSubstr;

constexpr double kDepthTolerance = 0.002;  // 2 mm

std::string DataPath(const std::string& name) {
  return std::string(DECOBENCH_TEST_DATA_DIR) + "/render/" + name;
}

class RendererTest : public ::testing::Test {
 protected:
  RendererTest()
      : model_(sim::Model::FromFile(DataPath("box_scene.xml"))), sim_(model_), renderer_(model_) {}

  int Geom(const char* name) const { return model_->GeomId(name); }

  sim::ModelPtr model_;
  sim::Simulation sim_;
  Renderer renderer_;
};

// Expects `call` to throw RenderError whose message contains every string of `parts`.
template <typename Call>
void ExpectRenderError(Call call, const std::vector<std::string>& parts) {
  try {
    call();
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    for (const std::string& part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

TEST_F(RendererTest, FrameHasRequestedSizeAndChannels) {
  CameraFrame frame = renderer_.Render(sim_.d(), "top", 128, 96);
  EXPECT_EQ(frame.name, "top");
  EXPECT_EQ(frame.width, 128);
  EXPECT_EQ(frame.height, 96);
  EXPECT_EQ(frame.rgb.size(), 128u * 96u * 3u);
  EXPECT_EQ(frame.depth.size(), 128u * 96u);
  EXPECT_EQ(frame.segmentation.size(), 128u * 96u);
  EXPECT_NEAR(frame.near, 0.01 * 2.0, 1e-6);  // vis.map.znear * <statistic extent="2">
  EXPECT_NEAR(frame.far, 50.0 * 2.0, 1e-4);
  EXPECT_DOUBLE_EQ(renderer_.near(), frame.near);
  EXPECT_DOUBLE_EQ(renderer_.far(), frame.far);
}

TEST_F(RendererTest, RendersOnlyRequestedChannels) {
  CameraFrame depth_only = renderer_.Render(sim_.d(), "top", 64, 64, {false, true, false});
  EXPECT_TRUE(depth_only.rgb.empty());
  EXPECT_TRUE(depth_only.segmentation.empty());
  EXPECT_EQ(depth_only.depth.size(), 64u * 64u);

  CameraFrame seg_only = renderer_.Render(sim_.d(), "top", 64, 64, {false, false, true});
  EXPECT_TRUE(seg_only.rgb.empty());
  EXPECT_TRUE(seg_only.depth.empty());
  EXPECT_EQ(seg_only.segmentation.size(), 64u * 64u);

  CameraFrame all = renderer_.Render(sim_.d(), "top", 64, 64);
  EXPECT_EQ(depth_only.depth, all.depth);
  EXPECT_EQ(seg_only.segmentation, all.segmentation);
}

TEST_F(RendererTest, DepthOfKnownPlaneAndBoxFace) {
  // "top" looks straight down from z = 1: the floor (z = 0) is 1 m away along the optical axis,
  // the cube's top face (z = 0.2) 0.8 m. The cube spans |x|, |y| <= 0.1, i.e. +-19.3 px around
  // the centre at 128 px with fovy 45.
  CameraFrame frame = renderer_.Render(sim_.d(), "top", 128, 128);
  EXPECT_NEAR(frame.DepthAt(64, 64), 0.8, kDepthTolerance);
  for (int row = 50; row < 78; ++row) {
    for (int col = 50; col < 78; ++col) {
      ASSERT_NEAR(frame.DepthAt(row, col), 0.8, kDepthTolerance) << row << "," << col;
    }
  }
  // Corners and edge midpoints see bare floor.
  for (auto [row, col] : {std::pair{0, 0}, {0, 127}, {127, 0}, {127, 127}, {64, 2}, {125, 64}}) {
    EXPECT_NEAR(frame.DepthAt(row, col), 1.0, kDepthTolerance) << row << "," << col;
  }
}

TEST_F(RendererTest, SegmentationLabelsKnownPixels) {
  CameraFrame frame = renderer_.Render(sim_.d(), "top", 128, 128);
  EXPECT_EQ(frame.GeomAt(64, 64), Geom("target_box"));
  EXPECT_EQ(frame.GeomAt(0, 0), Geom("floor"));
  EXPECT_EQ(frame.GeomAt(127, 127), Geom("floor"));
  // Every label is a model geom of the scene (no blended or stray ids).
  for (int32_t id : frame.segmentation) {
    ASSERT_TRUE(id >= 0 && id < model_->get()->ngeom) << id;
  }
  // The oblique camera looks above the 4 m floor's far edge: background there.
  CameraFrame oblique = renderer_.Render(sim_.d(), "oblique", 128, 128);
  EXPECT_EQ(oblique.GeomAt(0, 0), kBackgroundId);
  EXPECT_FLOAT_EQ(oblique.DepthAt(0, 0), static_cast<float>(oblique.far));
  EXPECT_EQ(oblique.GeomAt(127, 64), Geom("floor"));
}

TEST_F(RendererTest, ImageIsNotFlipped) {
  // Seen from "top", image right is world +x and image up is world +y: the red marker (+x) is in
  // the right half, the green one (+y) in the top half, and row 0 is the top row.
  CameraFrame frame = renderer_.Render(sim_.d(), "top", 128, 128);
  const int red = Geom("marker_x");
  const int green = Geom("marker_y");
  double red_col = 0, green_row = 0;
  int red_n = 0, green_n = 0;
  for (int row = 0; row < 128; ++row) {
    for (int col = 0; col < 128; ++col) {
      if (frame.GeomAt(row, col) == red) red_col += col, ++red_n;
      if (frame.GeomAt(row, col) == green) green_row += row, ++green_n;
    }
  }
  ASSERT_GT(red_n, 20);
  ASSERT_GT(green_n, 20);
  EXPECT_GT(red_col / red_n, 100.0);
  EXPECT_LT(green_row / green_n, 28.0);
  // The colour image agrees: the green marker's pixels are green, the red ones red.
  const int row = static_cast<int>(green_row / green_n);
  int green_col = 0;
  for (int col = 0; col < 128; ++col) {
    if (frame.GeomAt(row, col) == green) green_col = col;
  }
  const uint8_t* px = frame.RgbAt(row, green_col - 2);
  EXPECT_GT(px[1], px[0] + 40);
  EXPECT_GT(px[1], px[2] + 40);
}

TEST_F(RendererTest, DepthMatchesRayCastsEverywhere) {
  // Independent check of depth, intrinsics, extrinsics and segmentation together: cast a MuJoCo
  // ray through every pixel centre and compare hit geom and z-depth.
  for (const char* camera : {"top", "oblique"}) {
    CameraFrame frame = renderer_.Render(sim_.d(), camera, 160, 120);
    const Eigen::Matrix3d& k = frame.intrinsics;
    const Eigen::Matrix3d r = frame.extrinsics.block<3, 3>(0, 0);
    const Eigen::Vector3d origin = frame.extrinsics.block<3, 1>(0, 3);
    const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
    int agree = 0, hits = 0;
    for (int row = 0; row < frame.height; ++row) {
      for (int col = 0; col < frame.width; ++col) {
        const Eigen::Vector3d ray_cam((col - k(0, 2)) / k(0, 0), (row - k(1, 2)) / k(1, 1), 1.0);
        const Eigen::Vector3d ray = r * ray_cam;  // z-depth 1 along this vector
        int geom = -1;
        const double t =
            mj_ray(model_->get(), sim_.d(), origin.data(), ray.data(), groups, 1, -1, &geom);
        if (geom < 0) continue;
        ++hits;
        if (geom != frame.GeomAt(row, col)) continue;  // silhouette pixel
        ++agree;
        // Boxes and planes render exactly; spheres are tessellated (16 x 8 facets), which near
        // their silhouette shifts depth by centimetres, so only their labels are compared.
        if (model_->get()->geom_type[geom] == mjGEOM_SPHERE) continue;
        ASSERT_NEAR(frame.DepthAt(row, col), t, kDepthTolerance)
            << camera << " pixel " << row << "," << col << " geom "
            << model_->Name(mjOBJ_GEOM, geom);
      }
    }
    EXPECT_GT(hits, frame.pixel_count() / 2) << camera;
    EXPECT_GT(agree, 0.98 * hits) << camera;
  }
}

TEST_F(RendererTest, SitesAreHiddenUnlessRequested) {
  // debug_site is a sphere of radius 0.03 at z = 0.25, right above the cube's top face.
  EXPECT_NEAR(renderer_.Render(sim_.d(), "top", 64, 64).DepthAt(32, 32), 0.8, kDepthTolerance);
  RendererOptions options;
  options.show_sites = true;
  options.geom_groups = {true, true, true, false, false, false};
  Renderer with_sites(model_, options);
  CameraFrame frame = with_sites.Render(sim_.d(), "top", 64, 64);
  EXPECT_NEAR(frame.DepthAt(32, 32), 1.0 - 0.28, kDepthTolerance);
  EXPECT_EQ(frame.GeomAt(32, 32), kBackgroundId);  // Sites are not geoms.
}

TEST_F(RendererTest, UnknownCameraNamesItAndListsCameras) {
  ExpectRenderError([&] { renderer_.Render(sim_.d(), "no_such_camera", 64, 64); },
                    {"no_such_camera", "top", "oblique"});
  ExpectRenderError([&] { renderer_.RenderAll(sim_.d(), RlbenchCameras()); },
                    {"'front'", "top, oblique"});
  ExpectRenderError([&] { renderer_.Render(sim_.d(), 7, 64, 64); }, {"camera id 7"});
}

TEST_F(RendererTest, SizeBeyondOffscreenBufferIsAClearError) {
  EXPECT_EQ(renderer_.max_width(), 640);
  EXPECT_EQ(renderer_.max_height(), 480);
  ExpectRenderError([&] { renderer_.Render(sim_.d(), "top", 641, 100); },
                    {"'top'", "641x100", "640x480", "offwidth"});
  ExpectRenderError([&] { renderer_.Render(sim_.d(), "top", 100, 481); }, {"100x481"});
  ExpectRenderError([&] { renderer_.Render(sim_.d(), "top", 0, 10); }, {"invalid image size"});
  // The full buffer is fine.
  EXPECT_EQ(renderer_.Render(sim_.d(), "top", 640, 480).depth.size(), 640u * 480u);
}

TEST_F(RendererTest, RepeatedRendersAreIdentical) {
  CameraFrame first = renderer_.Render(sim_.d(), "oblique", 128, 128);
  renderer_.Render(sim_.d(), "top", 200, 100);  // Different camera and size in between.
  CameraFrame second = renderer_.Render(sim_.d(), "oblique", 128, 128);
  EXPECT_EQ(first.rgb, second.rgb);
  EXPECT_EQ(first.depth, second.depth);
  EXPECT_EQ(first.segmentation, second.segmentation);
  EXPECT_EQ(first.extrinsics, second.extrinsics);
}

TEST_F(RendererTest, RenderAllMatchesSingleRenders) {
  std::vector<CameraSpec> specs = {{"top", 96, 64}, {"oblique", 128, 128}};
  std::vector<CameraFrame> frames = renderer_.RenderAll(sim_.d(), specs);
  ASSERT_EQ(frames.size(), 2u);
  for (size_t i = 0; i < specs.size(); ++i) {
    CameraFrame single = renderer_.Render(sim_.d(), specs[i].name, specs[i].width, specs[i].height);
    EXPECT_EQ(frames[i].name, specs[i].name);
    EXPECT_EQ(frames[i].rgb, single.rgb);
    EXPECT_EQ(frames[i].depth, single.depth);
    EXPECT_EQ(frames[i].segmentation, single.segmentation);
  }
}

TEST_F(RendererTest, FollowsTheSimulationState) {
  CameraFrame before = renderer_.Render(sim_.d(), "top", 64, 64);
  // The renderer draws the geom poses of mjData: raise the cube by 0.1 m there.
  const int box = Geom("target_box");
  sim_.d()->geom_xpos[3 * box + 2] += 0.1;
  CameraFrame after = renderer_.Render(sim_.d(), "top", 64, 64);
  EXPECT_NEAR(before.DepthAt(32, 32), 0.8, kDepthTolerance);
  EXPECT_NEAR(after.DepthAt(32, 32), 0.7, kDepthTolerance);
}

TEST(RendererMultiTest, TwoRenderersInOneThread) {
  auto box_model = sim::Model::FromFile(DataPath("box_scene.xml"));
  auto clutter_model = sim::Model::FromFile(DataPath("clutter_scene.xml"));
  sim::Simulation box_sim(box_model);
  sim::Simulation clutter_sim(clutter_model);

  CameraFrame box_ref, clutter_ref;
  {
    Renderer alone(box_model);
    box_ref = alone.Render(box_sim.d(), "oblique", 96, 96);
  }
  {
    Renderer alone(clutter_model);
    clutter_ref = alone.Render(clutter_sim.d(), "front", 96, 96);
  }
  auto a = std::make_unique<Renderer>(box_model);
  auto b = std::make_unique<Renderer>(clutter_model);
  for (int i = 0; i < 2; ++i) {
    CameraFrame fa = a->Render(box_sim.d(), "oblique", 96, 96);
    CameraFrame fb = b->Render(clutter_sim.d(), "front", 96, 96);
    EXPECT_EQ(fa.rgb, box_ref.rgb);
    EXPECT_EQ(fa.depth, box_ref.depth);
    EXPECT_EQ(fa.segmentation, box_ref.segmentation);
    EXPECT_EQ(fb.rgb, clutter_ref.rgb);
    EXPECT_EQ(fb.depth, clutter_ref.depth);
    EXPECT_EQ(fb.segmentation, clutter_ref.segmentation);
  }
  // Destroying one renderer leaves the other usable.
  b.reset();
  EXPECT_EQ(a->Render(box_sim.d(), "oblique", 96, 96).rgb, box_ref.rgb);
}

TEST(RendererMultiTest, RenderersOnSeveralThreads) {
  auto model = sim::Model::FromFile(DataPath("clutter_scene.xml"));
  sim::Simulation reference_sim(model);
  Renderer reference(model);
  const std::vector<CameraFrame> expected =
      reference.RenderAll(reference_sim.d(), RlbenchCameras(64, 64));

  constexpr int kThreads = 3;
  std::vector<std::vector<CameraFrame>> results(kThreads);
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      try {
        sim::Simulation sim(model);
        Renderer renderer(model);
        for (int i = 0; i < 3; ++i)
          results[t] = renderer.RenderAll(sim.d(), RlbenchCameras(64, 64));
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(errors[t], "") << "thread " << t;
    ASSERT_EQ(results[t].size(), expected.size());
    for (size_t c = 0; c < expected.size(); ++c) {
      EXPECT_EQ(results[t][c].rgb, expected[c].rgb) << "thread " << t << " " << expected[c].name;
      EXPECT_EQ(results[t][c].depth, expected[c].depth);
      EXPECT_EQ(results[t][c].segmentation, expected[c].segmentation);
    }
  }
}

TEST(RendererMultiTest, RlbenchCameraSet) {
  std::vector<CameraSpec> cameras = RlbenchCameras();
  ASSERT_EQ(cameras.size(), 4u);
  EXPECT_EQ(cameras[0].name, "front");
  EXPECT_EQ(cameras[1].name, "left_shoulder");
  EXPECT_EQ(cameras[2].name, "right_shoulder");
  EXPECT_EQ(cameras[3].name, "wrist");
  for (const CameraSpec& c : cameras) {
    EXPECT_EQ(c.width, 128);
    EXPECT_EQ(c.height, 128);
  }
  auto model = sim::Model::FromFile(DataPath("clutter_scene.xml"));
  sim::Simulation sim(model);
  Renderer renderer(model);
  std::vector<CameraFrame> frames = renderer.RenderAll(sim.d(), RlbenchCameras(80, 60));
  ASSERT_EQ(frames.size(), 4u);
  for (const CameraFrame& frame : frames) {
    EXPECT_EQ(frame.width, 80);
    EXPECT_EQ(frame.height, 60);
    // Every camera sees the table or objects at its centre.
    EXPECT_NE(frame.GeomAt(30, 40), kBackgroundId) << frame.name;
    EXPECT_LT(frame.DepthAt(30, 40), 2.0) << frame.name;
  }
}

}  // namespace
// The speed-ups (frustum culling, planes drawn last, the untessellated segmentation geometry)
// against a renderer without them.
RendererOptions Unoptimized() {
  RendererOptions o;
  o.frustum_culling = false;
  o.planes_last = false;
  o.simple_segmentation_geometry = false;
  return o;
}

TEST(RendererOptimizationTest, CullingAndPlanesLastKeepEveryPixel) {
  auto model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/drawer.xml");
  sim::Simulation sim(model);
  sim.Reset(model->Id(mjOBJ_KEY, "home"));
  RendererOptions fast = Unoptimized();
  fast.frustum_culling = true;
  fast.planes_last = true;
  Renderer reference(model, Unoptimized()), renderer(model, fast);
  // Two arm poses: home, and the wrist swung so that its camera sees other geoms.
  for (int pose = 0; pose < 2; ++pose) {
    if (pose == 1) {
      for (int j = 0; j < 7; ++j) sim.d()->qpos[j] += 0.3 * (j % 2 ? -1 : 1);
      mj_forward(sim.m(), sim.d());
    }
    const auto expected = reference.RenderAll(sim.d(), RlbenchCameras(96, 96));
    const auto frames = renderer.RenderAll(sim.d(), RlbenchCameras(96, 96));
    for (size_t c = 0; c < frames.size(); ++c) {
      EXPECT_EQ(frames[c].rgb, expected[c].rgb) << frames[c].name << " pose " << pose;
      EXPECT_EQ(frames[c].depth, expected[c].depth) << frames[c].name << " pose " << pose;
      EXPECT_EQ(frames[c].segmentation, expected[c].segmentation) << frames[c].name;
    }
  }
}

// Counts mask pixels that differ between `frames` and `expected`: `same_body` where both name
// geoms of one body (boxes of one fixture with coinciding faces), `other` elsewhere.
void CountMaskDifferences(const sim::Model& model, const std::vector<CameraFrame>& frames,
                          const std::vector<CameraFrame>& expected, long& same_body, long& other,
                          long& pixels) {
  ASSERT_EQ(frames.size(), expected.size());
  const auto body = [&](int32_t geom) { return geom < 0 ? -1 : model.get()->geom_bodyid[geom]; };
  for (size_t c = 0; c < frames.size(); ++c) {
    EXPECT_EQ(frames[c].rgb, expected[c].rgb) << frames[c].name;  // the lit pass is unchanged
    EXPECT_EQ(frames[c].depth, expected[c].depth) << frames[c].name;
    for (int i = 0; i < frames[c].pixel_count(); ++i) {
      const int32_t a = frames[c].segmentation[i], b = expected[c].segmentation[i];
      if (a != b) ++(body(a) == body(b) ? same_body : other);
    }
    pixels += frames[c].pixel_count();
  }
}

TEST(RendererOptimizationTest, SimpleSegmentationGeometryKeepsSilhouettes) {
  // The drawer scene: the chest is built of overlapping boxes whose coinciding faces z-fight;
  // there the two geometries may pick different boxes of the chest. Elsewhere only a rare
  // silhouette pixel may flip (the tessellated edges are not exactly straight in float).
  auto model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/drawer.xml");
  sim::Simulation sim(model);
  sim.Reset(model->Id(mjOBJ_KEY, "home"));
  Renderer reference(model, Unoptimized()), renderer(model);  // defaults: every speed-up
  long same_body = 0, other = 0, pixels = 0;
  CountMaskDifferences(*model, renderer.RenderAll(sim.d(), RlbenchCameras()),
                       reference.RenderAll(sim.d(), RlbenchCameras()), same_body, other, pixels);
  EXPECT_LT(same_body, pixels / 100) << "more than 1 % of the mask pixels changed";
  EXPECT_LT(other, pixels / 2000) << "more than 0.05 % of the mask pixels changed across bodies";

  auto box_model = sim::Model::FromFile(DataPath("box_scene.xml"));
  sim::Simulation box_sim(box_model);
  Renderer box_reference(box_model, Unoptimized()), box_renderer(box_model);
  same_body = other = pixels = 0;
  const std::vector<CameraSpec> cameras = {{"top", 160, 120}, {"oblique", 160, 120}};
  CountMaskDifferences(*box_model, box_renderer.RenderAll(box_sim.d(), cameras),
                       box_reference.RenderAll(box_sim.d(), cameras), same_body, other, pixels);
  EXPECT_EQ(same_body, 0);
  EXPECT_LT(other, pixels / 2000);
}

TEST(RendererOptimizationTest, RenderAllIntoReusesBuffersAndCountsPasses) {
  auto model = sim::Model::FromFile(DataPath("clutter_scene.xml"));
  sim::Simulation sim(model);
  Renderer renderer(model);
  const std::vector<CameraFrame> expected = renderer.RenderAll(sim.d(), RlbenchCameras(64, 48));
  renderer.ResetStats();
  std::vector<CameraFrame> frames;
  for (int i = 0; i < 2; ++i) {
    renderer.RenderAllInto(sim.d(), RlbenchCameras(64, 48), {}, frames);
    const uint8_t* rgb = frames[0].rgb.data();
    renderer.RenderAllInto(sim.d(), RlbenchCameras(64, 48), {}, frames);
    EXPECT_EQ(frames[0].rgb.data(), rgb) << "the buffers are reused";
  }
  ASSERT_EQ(frames.size(), expected.size());
  for (size_t c = 0; c < frames.size(); ++c) {
    EXPECT_EQ(frames[c].rgb, expected[c].rgb);
    EXPECT_EQ(frames[c].depth, expected[c].depth);
    EXPECT_EQ(frames[c].segmentation, expected[c].segmentation);
  }
  EXPECT_EQ(renderer.stats().color_passes, 4 * 4);
  EXPECT_EQ(renderer.stats().segmentation_passes, 4 * 4);
  EXPECT_GT(renderer.stats().color_seconds, 0.0);
  // A request without segmentation drops the old mask instead of leaving it stale.
  renderer.RenderAllInto(sim.d(), RlbenchCameras(64, 48), {true, true, false}, frames);
  EXPECT_TRUE(frames[0].segmentation.empty());
  // llvmpipe was told to rasterize in the calling thread (unless the environment said otherwise).
  EXPECT_NE(std::getenv("LP_NUM_THREADS"), nullptr);
}

}  // namespace decobench::render
