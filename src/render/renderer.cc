#include <decobench/render/render_error.h>
#include <decobench/render/renderer.h>

#include <GL/osmesa.h>
#include <fmt/format.h>
#include <link.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace decobench::render {
namespace {

// Size of the OSMesa default framebuffer. MuJoCo renders into its own offscreen FBO, so the
// default buffer only has to exist.
constexpr int kDefaultBufferSize = 4;

// mjr_makeContext loads MuJoCo's global GL function table; serialise context creation.
std::mutex& ContextMutex() {
  static std::mutex mutex;
  return mutex;
}

// Name of an already-loaded GL platform library other than OSMesa (libGL, libGLX, libEGL), or
// "" when there is none. MuJoCo 2.2.2 resolves its GL functions through a platform library it
// finds loaded in the process (checked: a dlopen'ed libEGL breaks its loader), so one of these
// explains a failing mjr_makeContext.
std::string ForeignGlLibrary() {
  std::string found;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* out) {
        if (!info->dlpi_name) return 0;
        const char* base = std::strrchr(info->dlpi_name, '/');
        base = base ? base + 1 : info->dlpi_name;
        for (const char* prefix : {"libGL.so", "libGLX.so", "libEGL.so"}) {
          if (std::strncmp(base, prefix, std::strlen(prefix)) == 0) {
            *static_cast<std::string*>(out) = info->dlpi_name;
            return 1;
          }
        }
        return 0;
      },
      &found);
  return found;
}

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// llvmpipe reads LP_NUM_THREADS once, when the process creates its first GL context.
void ConfigureRasterizerThreads(int threads) {
  if (threads < 0 || std::getenv("LP_NUM_THREADS") != nullptr) return;
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), /*overwrite=*/0);
}

// Creates `context` for the model `m` with the quality overrides of `options`; `simple` builds
// the untessellated geometry of the segmentation pass (one quad per box face, planes as 2 x 2).
void MakeRenderContext(const mjModel* m, const RendererOptions& options, bool simple,
                       mjrContext* context) {
  // mjr_makeContext reads the offscreen buffer, tessellation and plane grids from the model; a
  // shallow copy of the model struct carries the overrides (arrays are shared and untouched,
  // except geom_size, which the simple geometry replaces by a modified copy).
  mjModel quality = *m;
  if (options.multisamples >= 0) quality.vis.quality.offsamples = options.multisamples;
  if (options.primitive_slices > 0) quality.vis.quality.numslices = options.primitive_slices;
  if (options.primitive_stacks > 0) quality.vis.quality.numstacks = options.primitive_stacks;
  std::vector<mjtNum> sizes;
  if (simple) {
    quality.vis.quality.numquads = 1;
    sizes.assign(m->geom_size, m->geom_size + 3 * m->ngeom);
    for (int i = 0; i < m->ngeom; ++i) {
      // A grid spacing beyond the plane's size leaves MuJoCo's minimum grid (2 x 2 cells).
      if (m->geom_type[i] == mjGEOM_PLANE) {
        sizes[3 * i + 2] = 1.0 + 2.0 * std::max(sizes[3 * i], sizes[3 * i + 1]);
      }
    }
    quality.geom_size = sizes.data();
  }
  mjr_makeContext(&quality, context, mjFONTSCALE_50);
}

}  // namespace

std::vector<CameraSpec> RlbenchCameras(int width, int height) {
  std::vector<CameraSpec> cameras;
  for (const char* name : {"front", "left_shoulder", "right_shoulder", "wrist"}) {
    cameras.push_back({name, width, height});
  }
  return cameras;
}

// The OSMesa context and its (tiny) default colour buffer.
struct Renderer::GlContext {
  OSMesaContext context = nullptr;
  std::vector<uint8_t> buffer = std::vector<uint8_t>(4 * kDefaultBufferSize * kDefaultBufferSize);

  ~GlContext() {
    if (!context) return;
    if (OSMesaGetCurrentContext() == context) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context);
  }
};

Renderer::Renderer(sim::ModelPtr model, const RendererOptions& options)
    : model_(std::move(model)), gl_(std::make_unique<GlContext>()) {
  if (!model_) throw RenderError("Renderer: null model");
  sim::InstallMujocoErrorHandlers();
  const mjModel* m = model_->get();
  const std::string& source = model_->source();

  mjv_defaultOption(&option_);
  for (int i = 0; i < mjNGROUP; ++i) {
    option_.geomgroup[i] = options.geom_groups[i];
    if (!options.show_sites) option_.sitegroup[i] = 0;
  }
  mjv_defaultCamera(&camera_);
  mjv_defaultPerturb(&perturb_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjr_defaultContext(&segmentation_context_);
  for (int i = 0; i < m->ncam; ++i) {
    std::string name = model_->Name(mjOBJ_CAMERA, i);
    camera_names_.push_back(name.empty() ? fmt::format("#{}", i) : name);
  }

  ConfigureRasterizerThreads(options.rasterizer_threads);
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->context) {
    throw RenderError(fmt::format("Renderer for {}: OSMesaCreateContextExt failed", source));
  }
  MakeCurrent();

  try {
    std::lock_guard lock(ContextMutex());
    mjv_makeScene(m, &scene_, options.max_geoms);
    MakeRenderContext(m, options, false, &context_);
    if (options.simple_segmentation_geometry) {
      MakeRenderContext(m, options, true, &segmentation_context_);
      separate_segmentation_context_ = true;
    }
  } catch (const std::exception& e) {
    mjr_freeContext(&segmentation_context_);
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    std::string hint;
    if (std::string foreign = ForeignGlLibrary(); !foreign.empty()) {
      hint = fmt::format(
          " ({} is loaded in this process; MuJoCo 2.2.2 may have bound its GL calls to it "
          "instead of OSMesa)",
          foreign);
    }
    throw RenderError(fmt::format("Renderer for {}: cannot create the MuJoCo render context: {}{}",
                                  source, e.what(), hint));
  }
  for (mjrContext* context : {&segmentation_context_, &context_}) {
    if (context == &segmentation_context_ && !separate_segmentation_context_) continue;
    mjr_setBuffer(mjFB_OFFSCREEN, context);
    if (context->currentBuffer != mjFB_OFFSCREEN || context->offFBO == 0) {
      mjr_freeContext(&segmentation_context_);
      mjr_freeContext(&context_);
      mjv_freeScene(&scene_);
      throw RenderError(
          fmt::format("Renderer for {}: MuJoCo has no offscreen framebuffer", source));
    }
  }
  // Culling is exact only while no geom's appearance depends on others.
  cull_ = options.frustum_culling && !options.shadows && !options.reflections;
  planes_last_ = options.planes_last;

  scene_.flags[mjRND_SHADOW] = options.shadows;
  scene_.flags[mjRND_REFLECTION] = options.reflections;
  scene_.flags[mjRND_SKYBOX] = options.skybox;
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;

  max_width_ = context_.offWidth;
  max_height_ = context_.offHeight;
  near_ = m->vis.map.znear * m->stat.extent;
  far_ = m->vis.map.zfar * m->stat.extent;
}

Renderer::~Renderer() {
  // The GL objects belong to this context; without it current, glDelete* would hit another one.
  // (A failure here cannot be reported from a destructor; MuJoCo's CPU memory is freed anyway.)
  OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, kDefaultBufferSize,
                    kDefaultBufferSize);
  mjr_freeContext(&segmentation_context_);
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void Renderer::MakeCurrent() {
  if (OSMesaGetCurrentContext() == gl_->context) return;
  if (!OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, kDefaultBufferSize,
                         kDefaultBufferSize)) {
    throw RenderError(fmt::format("Renderer for {}: OSMesaMakeCurrent failed", model_->source()));
  }
}

std::vector<std::string> Renderer::CameraNames() const { return camera_names_; }

int Renderer::ResolveCamera(const std::string& camera) const {
  int id = model_->FindId(mjOBJ_CAMERA, camera);
  if (id < 0) {
    std::vector<std::string> names = CameraNames();
    throw RenderError(fmt::format(
        "Renderer for {}: no camera named '{}'; the model has {}", model_->source(), camera,
        names.empty() ? std::string("no cameras")
                      : fmt::format("cameras: {}", fmt::join(names, ", "))));
  }
  return id;
}

void Renderer::CheckRequest(int camera_id, int width, int height) const {
  const mjModel* m = model_->get();
  if (camera_id < 0 || camera_id >= m->ncam) {
    throw RenderError(fmt::format("Renderer for {}: camera id {} out of range (model has {})",
                                  model_->source(), camera_id, m->ncam));
  }
  const std::string& name = camera_names_[camera_id];
  if (width <= 0 || height <= 0) {
    throw RenderError(
        fmt::format("Renderer: camera '{}': invalid image size {}x{}", name, width, height));
  }
  if (width > max_width_ || height > max_height_) {
    throw RenderError(fmt::format(
        "Renderer: camera '{}': image size {}x{} exceeds the offscreen buffer {}x{} of {}; raise "
        "<visual><global offwidth=\"...\" offheight=\"...\"/></visual> in the model",
        name, width, height, max_width_, max_height_, model_->source()));
  }
}

void Renderer::UpdateGeoms(const mjData* data) {
  const mjModel* m = model_->get();
  // mjv_updateScene only reads mjData (it uses the scratch stack, which it restores). It also
  // sets up camera_ (fixed camera 0 here), which RenderFromScene then replaces per camera;
  // skins are updated through it because mjv_updateSkin is deprecated (and warns) in 2.2.2.
  mjData* d = const_cast<mjData*>(data);
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = 0;
  mjv_updateScene(m, d, &option_, &perturb_, &camera_, mjCAT_ALL, &scene_);
  if (scene_.ngeom >= scene_.maxgeom) {
    throw RenderError(fmt::format(
        "Renderer for {}: the scene has more than {} visible geoms (RendererOptions::max_geoms)",
        model_->source(), scene_.maxgeom));
  }
  all_geoms_.assign(scene_.geoms, scene_.geoms + scene_.ngeom);
  // Segmentation colour = segid + 1; map each scene geom's segid to its model geom.
  segid_to_geom_.assign(scene_.ngeom, kBackgroundId);
  for (const mjvGeom& geom : all_geoms_) {
    if (geom.segid >= 0 && geom.segid < scene_.ngeom && geom.objtype == mjOBJ_GEOM) {
      segid_to_geom_[geom.segid] = geom.objid;
    }
  }
}

void Renderer::CullToCamera(const mjData* data, int camera_id, int width, int height) {
  const mjModel* m = model_->get();
  const int n = static_cast<int>(all_geoms_.size());
  if (!cull_ && !planes_last_) {
    std::copy(all_geoms_.begin(), all_geoms_.end(), scene_.geoms);
    scene_.ngeom = n;
    return;
  }
  // MuJoCo's fixed-camera frustum: vertical half-angle fovy / 2, horizontal from the viewport's
  // aspect ratio, [znear, zfar] * extent. A 2 % wider frustum and slightly larger spheres keep
  // the test conservative against float rounding.
  const double tan_y = 1.02 * std::tan(0.5 * m->cam_fovy[camera_id] * M_PI / 180.0);
  const double tan_x = tan_y * width / height;
  const double scale_x = std::sqrt(1.0 + tan_x * tan_x), scale_y = std::sqrt(1.0 + tan_y * tan_y);
  const mjtNum* p = data->cam_xpos + 3 * camera_id;
  const mjtNum* r = data->cam_xmat + 9 * camera_id;  // columns: camera x right, y up, z back
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const mjvGeom& g = all_geoms_[i];
    if (planes_last_ && g.type == mjGEOM_PLANE) continue;  // appended below
    bool visible = true;
    if (cull_ && g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.type != mjGEOM_PLANE) {
      const double radius = 1.01 * m->geom_rbound[g.objid] + 1e-3;
      const double v[3] = {g.pos[0] - p[0], g.pos[1] - p[1], g.pos[2] - p[2]};
      const double x = v[0] * r[0] + v[1] * r[3] + v[2] * r[6];
      const double y = v[0] * r[1] + v[1] * r[4] + v[2] * r[7];
      const double z = -(v[0] * r[2] + v[1] * r[5] + v[2] * r[8]);  // along the view direction
      visible = z + radius >= near_ && z - radius <= far_ &&
                std::abs(x) - tan_x * z <= radius * scale_x &&
                std::abs(y) - tan_y * z <= radius * scale_y;
      // geom_rbound = 0 marks geoms without a bound (e.g. infinite ones): always drawn.
      visible = visible || m->geom_rbound[g.objid] <= 0;
    }
    if (visible) scene_.geoms[kept++] = g;
  }
  if (planes_last_) {
    for (const mjvGeom& g : all_geoms_) {
      if (g.type == mjGEOM_PLANE) scene_.geoms[kept++] = g;
    }
  }
  scene_.ngeom = kept;
}

void Renderer::RenderFromScene(const mjData* data, int camera_id, int width, int height,
                               const Channels& channels, CameraFrame& frame) {
  const mjModel* m = model_->get();
  mjData* d = const_cast<mjData*>(data);
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id;
  mjv_updateCamera(m, d, &camera_, &scene_);
  mjv_makeLights(m, d, &scene_);  // After the camera: the headlight follows it.
  CullToCamera(data, camera_id, width, height);

  frame.name = camera_names_[camera_id];
  frame.width = width;
  frame.height = height;
  frame.intrinsics = IntrinsicsFromFovy(m->cam_fovy[camera_id], width, height);
  frame.extrinsics =
      ExtrinsicsFromMujocoPose(data->cam_xpos + 3 * camera_id, data->cam_xmat + 9 * camera_id);
  frame.near = near_;
  frame.far = far_;

  const size_t pixels = static_cast<size_t>(width) * height;
  const mjrRect viewport = {0, 0, width, height};
  rgb_buffer_.resize(3 * pixels);
  depth_buffer_.resize(pixels);
  const size_t row_bytes = 3 * static_cast<size_t>(width);

  if (!channels.rgb) frame.rgb.clear();
  if (!channels.depth) frame.depth.clear();
  if (!channels.segmentation) frame.segmentation.clear();
  if (channels.rgb || channels.depth) {
    const auto t0 = Clock::now();
    if (separate_segmentation_context_) mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    scene_.flags[mjRND_SEGMENT] = 0;
    scene_.flags[mjRND_IDCOLOR] = 0;
    mjr_render(viewport, &scene_, &context_);
    mjr_readPixels(channels.rgb ? rgb_buffer_.data() : nullptr,
                   channels.depth ? depth_buffer_.data() : nullptr, viewport, &context_);
    if (channels.rgb) {
      frame.rgb.resize(3 * pixels);
      for (int row = 0; row < height; ++row) {
        std::memcpy(&frame.rgb[row * row_bytes], &rgb_buffer_[(height - 1 - row) * row_bytes],
                    row_bytes);
      }
    }
    if (channels.depth) {
      // Linearise OpenGL's [0, 1] depth buffer into metres along the optical axis.
      // Background (cleared to 1) maps to exactly `far`.
      const double ratio = 1.0 - near_ / far_;
      const float far = static_cast<float>(far_);
      frame.depth.resize(pixels);
      for (int row = 0; row < height; ++row) {
        const float* src = &depth_buffer_[static_cast<size_t>(height - 1 - row) * width];
        float* dst = &frame.depth[static_cast<size_t>(row) * width];
        for (int col = 0; col < width; ++col) {
          dst[col] = src[col] >= 1.0f ? far : static_cast<float>(near_ / (1.0 - src[col] * ratio));
        }
      }
    }
    stats_.color_seconds += Since(t0);
    ++stats_.color_passes;
  }

  if (channels.segmentation) {
    const auto t0 = Clock::now();
    mjrContext* context = separate_segmentation_context_ ? &segmentation_context_ : &context_;
    if (separate_segmentation_context_) mjr_setBuffer(mjFB_OFFSCREEN, context);
    scene_.flags[mjRND_SEGMENT] = 1;
    scene_.flags[mjRND_IDCOLOR] = 1;
    mjr_render(viewport, &scene_, context);
    mjr_readPixels(rgb_buffer_.data(), nullptr, viewport, context);
    scene_.flags[mjRND_SEGMENT] = 0;
    scene_.flags[mjRND_IDCOLOR] = 0;
    const int32_t num_ids = static_cast<int32_t>(segid_to_geom_.size());
    frame.segmentation.resize(pixels);
    for (int row = 0; row < height; ++row) {
      const uint8_t* src = &rgb_buffer_[(height - 1 - row) * row_bytes];
      int32_t* dst = &frame.segmentation[static_cast<size_t>(row) * width];
      for (int col = 0; col < width; ++col) {
        const int32_t id = src[3 * col] + 256 * src[3 * col + 1] + 65536 * src[3 * col + 2] - 1;
        dst[col] = (id >= 0 && id < num_ids) ? segid_to_geom_[id] : kBackgroundId;
      }
    }
    stats_.segmentation_seconds += Since(t0);
    ++stats_.segmentation_passes;
  }
}

CameraFrame Renderer::Render(const mjData* data, int camera_id, int width, int height,
                             const Channels& channels) {
  CheckRequest(camera_id, width, height);
  MakeCurrent();
  UpdateGeoms(data);
  CameraFrame frame;
  RenderFromScene(data, camera_id, width, height, channels, frame);
  return frame;
}

CameraFrame Renderer::Render(const mjData* data, const std::string& camera, int width, int height,
                             const Channels& channels) {
  return Render(data, ResolveCamera(camera), width, height, channels);
}

std::vector<CameraFrame> Renderer::RenderAll(const mjData* data,
                                             const std::vector<CameraSpec>& cameras,
                                             const Channels& channels) {
  std::vector<CameraFrame> frames;
  RenderAllInto(data, cameras, channels, frames);
  return frames;
}

void Renderer::RenderAllInto(const mjData* data, const std::vector<CameraSpec>& cameras,
                             const Channels& channels, std::vector<CameraFrame>& frames) {
  std::vector<int> ids;
  ids.reserve(cameras.size());
  for (const CameraSpec& spec : cameras) {
    ids.push_back(ResolveCamera(spec.name));
    CheckRequest(ids.back(), spec.width, spec.height);
  }
  MakeCurrent();
  UpdateGeoms(data);
  frames.resize(cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    RenderFromScene(data, ids[i], cameras[i].width, cameras[i].height, channels, frames[i]);
  }
}

}  // namespace decobench::render
