// Off-screen (OSMesa, no X server) rendering of a model's fixed cameras into CameraFrames.
#pragma once

#include <decobench/render/camera_frame.h>
#include <decobench/render/render_error.h>
#include <decobench/sim/model.h>

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace decobench::render {

// Which images a render produces. The default renders everything.
struct Channels {
  bool rgb = true;
  bool depth = true;
  bool segmentation = true;
};

// One camera of an observation: model camera name and image size.
struct CameraSpec {
  std::string name;
  int width = 128;
  int height = 128;
};

// The RLBench camera set (front, left_shoulder, right_shoulder, wrist) at 128 x 128.
std::vector<CameraSpec> RlbenchCameras(int width = 128, int height = 128);

// What the scene shows and at which quality. The defaults are tuned for software rendering
// (llvmpipe) of small images: MuJoCo's visible geom groups (0, 1, 2), no sites, no
// shadows/reflections/skybox, no multisampling and coarser primitive tessellation. Fields set to
// -1 keep the model's <visual><quality> value.
struct RendererOptions {
  std::array<bool, mjNGROUP> geom_groups = {true, true, true, false, false, false};
  bool show_sites = false;
  bool shadows = false;
  bool reflections = false;
  bool skybox = false;
  // Offscreen multisamples (anti-aliasing), overriding <quality offsamples> (MuJoCo default 4,
  // which roughly doubles llvmpipe time).
  int multisamples = 0;
  // Tessellation of spheres, capsules, cylinders and ellipsoids, overriding <quality numslices>
  // and <quality numstacks> (MuJoCo defaults 28 and 16). 16/8 looks the same at 128 px and
  // renders about twice as fast.
  int primitive_slices = 16;
  int primitive_stacks = 8;
  // Capacity of the abstract scene; models with more visible geoms are rejected at render time.
  int max_geoms = 10000;
  // Skip geoms whose bounding sphere lies outside a camera's view frustum. Exact: such a geom
  // cannot cover a pixel, and without shadows or reflections (where culling is never applied) no
  // geom's shading depends on another geom.
  bool frustum_culling = true;
  // Draw planes (the floor) after the other opaque geoms instead of first, so that the depth
  // test rejects the floor's textured fragments where the table, furniture and robot cover it
  // (the floor otherwise shades the whole image first: a third of the RGB pass). The images are
  // the same: only a fragment of exactly equal depth could resolve differently, and the faces of
  // other geoms that lie in a plane face away from the cameras (bottoms of things standing on
  // the floor, culled as back faces); no pixel differed over 767 recorded frames of the drawer,
  // cupboard and rubbish domains.
  bool planes_last = true;
  // Draw the segmentation pass with boxes as one quad per face and planes as a 2 x 2 grid instead
  // of MuJoCo's tessellation, which only serves per-vertex lighting (segmentation is unlit).
  // Silhouettes are the same up to float rounding of the tessellated edges; where two geoms have
  // coinciding faces (z-fighting, e.g. the overlapping boxes of one fixture) a pixel may name the
  // other of the two. Measured over the recorded frames of source-task episodes: 0.34 % of the
  // mask pixels in the drawer domain (the chest's own boxes), 0.003 % in the cupboard and rubbish
  // domains; across different bodies 0.001-0.003 % (silhouette pixels). About 2.5x cheaper on
  // llvmpipe.
  bool simple_segmentation_geometry = true;
  // llvmpipe rasterizer threads, exported as LP_NUM_THREADS before the process's first GL context
  // unless that variable is already set (it is read once per process). 0 rasterizes in the
  // calling thread: for 128 x 128 images the hand-off to helper threads costs more CPU than it
  // saves, and parallel generation uses processes. -1 keeps llvmpipe's default (one per core).
  int rasterizer_threads = 0;
};

// Wall time spent in the two render passes since construction or ResetStats().
struct RenderStats {
  double color_seconds = 0.0;         // RGB + depth pass: render and read back
  double segmentation_seconds = 0.0;  // segmentation pass: render and read back
  long color_passes = 0;
  long segmentation_passes = 0;
};

// Renders a model's cameras off-screen with OSMesa (llvmpipe). Owns one OSMesa context, one
// mjvScene/mjvOption and one mjrContext (two with simple_segmentation_geometry), reused for every
// frame. Each camera costs two passes: RGB + depth, then segmentation.
//
// Thread-safety: a Renderer is not thread-safe. Create, use and destroy each Renderer on one
// thread; renderers on different threads run concurrently. Every call first makes the
// renderer's OSMesa context current on the calling thread, so several renderers can be used from
// one thread in any order. Rendering reads mjData (MuJoCo only borrows its scratch stack), but
// the same mjData must not be rendered or stepped concurrently from two threads.
//
// GL loading: MuJoCo 2.2.2 binds its GL functions to a GL platform library already loaded in the
// process. Linking libOSMesa (as decobench_render does) is enough; loading libEGL as well breaks
// MuJoCo's loader (the constructor's error then names the library).
class Renderer {
 public:
  // Creates the GL context and the MuJoCo render resources for `model`; throws RenderError when
  // OSMesa or MuJoCo cannot create them.
  explicit Renderer(sim::ModelPtr model, const RendererOptions& options = {});
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // Renders camera `camera` of the model in state `data` (positions must be current, e.g. after
  // mj_forward) at width x height. Throws RenderError for an unknown camera (listing the model's
  // cameras), a non-positive size or one larger than the model's offscreen buffer
  // (<visual><global offwidth offheight/>).
  CameraFrame Render(const mjData* data, const std::string& camera, int width, int height,
                     const Channels& channels = {});
  // Renders camera id `camera_id`; same contract as above.
  CameraFrame Render(const mjData* data, int camera_id, int width, int height,
                     const Channels& channels = {});
  // Renders every camera of `cameras` from one scene update (one observation).
  std::vector<CameraFrame> RenderAll(const mjData* data, const std::vector<CameraSpec>& cameras,
                                     const Channels& channels = {});
  // As RenderAll, into `frames` (resized to cameras.size()), reusing its buffers.
  void RenderAllInto(const mjData* data, const std::vector<CameraSpec>& cameras,
                     const Channels& channels, std::vector<CameraFrame>& frames);

  // Names of the model's cameras in id order (unnamed cameras appear as "#<id>").
  std::vector<std::string> CameraNames() const;
  // Largest renderable image size (the model's offscreen buffer).
  int max_width() const { return max_width_; }
  int max_height() const { return max_height_; }
  // Near and far clipping distances in metres used for depth.
  double near() const { return near_; }
  double far() const { return far_; }

  const sim::Model& model() const { return *model_; }
  // The visualisation options (geom groups, flags), adjustable between renders.
  mjvOption& option() { return option_; }
  // Time spent rendering (for profiling).
  const RenderStats& stats() const { return stats_; }
  void ResetStats() { stats_ = {}; }

 private:
  struct GlContext;

  // Makes this renderer's GL context current on the calling thread.
  void MakeCurrent();
  // Resolves a camera name to its id or throws RenderError listing the model's cameras.
  int ResolveCamera(const std::string& camera) const;
  // Validates a camera id and image size; throws RenderError naming the camera.
  void CheckRequest(int camera_id, int width, int height) const;
  // Fills scene_ with the geoms and lights of `data`; camera-independent.
  void UpdateGeoms(const mjData* data);
  // Restricts scene_ to the geoms that may be visible from camera `camera_id` (in scene order,
  // planes last with planes_last).
  void CullToCamera(const mjData* data, int camera_id, int width, int height);
  // Renders camera `camera_id` from the current scene geoms into `frame`.
  void RenderFromScene(const mjData* data, int camera_id, int width, int height,
                       const Channels& channels, CameraFrame& frame);

  sim::ModelPtr model_;
  std::unique_ptr<GlContext> gl_;
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
  // Second render context for the segmentation pass (simple_segmentation_geometry), else unused.
  mjrContext segmentation_context_;
  bool separate_segmentation_context_ = false;
  bool cull_ = false;
  bool planes_last_ = false;
  mjvCamera camera_;
  mjvPerturb perturb_;
  int max_width_ = 0;
  int max_height_ = 0;
  double near_ = 0.0;
  double far_ = 0.0;
  std::vector<std::string> camera_names_;
  // The scene's geoms after UpdateGeoms (scene_ may hold a per-camera subset), and the model
  // geom of each segmentation id.
  std::vector<mjvGeom> all_geoms_;
  std::vector<int32_t> segid_to_geom_;
  // Reused readback buffers (bottom-up, as OpenGL returns them).
  std::vector<uint8_t> rgb_buffer_;
  std::vector<float> depth_buffer_;
  RenderStats stats_;
};

}  // namespace decobench::render
