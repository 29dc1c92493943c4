#include <decobench/demo/recorder.h>

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

namespace decobench::demo {

ImageMode ParseImageMode(const std::string& text) {
  if (text == "all") return ImageMode::kEveryFrame;
  if (text == "keyframes") return ImageMode::kKeyframes;
  if (text == "none") return ImageMode::kNone;
  throw std::invalid_argument(
      fmt::format("image mode '{}': expected one of all, keyframes, none", text));
}

namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

std::vector<dataset::CameraSpec> DescribeCameras(const sim::Model& model,
                                                 const std::vector<render::CameraSpec>& cameras) {
  const mjModel* m = model.get();
  // The renderer's conventions: pinhole from the vertical field of view, clipping planes
  // vis.map.znear/zfar times the model extent.
  const double near = m->vis.map.znear * m->stat.extent;
  const double far = m->vis.map.zfar * m->stat.extent;
  std::vector<dataset::CameraSpec> specs;
  for (const auto& c : cameras) {
    const int id = model.FindId(mjOBJ_CAMERA, c.name);
    if (id < 0) {
      std::string names;
      for (int i = 0; i < m->ncam; ++i) names += (i ? ", " : "") + model.Name(mjOBJ_CAMERA, i);
      throw render::RenderError(fmt::format("{}: no camera named '{}'; the model has cameras: {}",
                                            model.source(), c.name, names));
    }
    specs.push_back({c.name, c.width, c.height,
                     render::IntrinsicsFromFovy(m->cam_fovy[id], c.width, c.height), near, far});
  }
  return specs;
}

Recorder::Recorder(sim::Simulation& sim, render::Renderer* renderer, RecorderOptions options)
    : sim_(sim),
      renderer_(renderer),
      options_(std::move(options)),
      handles_(robot::PandaHandles::Resolve(sim.model())) {
  if (options_.images != ImageMode::kNone && renderer_ == nullptr) {
    throw std::invalid_argument("Recorder: images requested but no renderer given");
  }
  if (options_.rate_hz <= 0) {
    throw std::invalid_argument(fmt::format("recording rate {} Hz must be positive", options_.rate_hz));
  }
  if (options_.images != ImageMode::kNone) {
    camera_specs_ = DescribeCameras(sim.model(), options_.cameras);
    if (options_.compression_level >= 0) {
      encoder_ = std::make_unique<dataset::ImageEncoder>(options_.compression_level);
    }
  }
}

void Recorder::Start() {
  episode_ = {};
  skill_index_ = 0;
  record_seconds_ = 0.0;
  render_seconds_ = 0.0;
  encode_seconds_ = 0.0;
  RecordFrame(options_.images != ImageMode::kNone);
  next_sample_time_ = sim_.time() + 1.0 / options_.rate_hz;
}

void Recorder::OnStep(const sim::Simulation& sim) {
  // Sample on a fixed time grid; half a step of slack absorbs floating-point drift.
  if (sim.time() + 0.5 * sim.timestep() < next_sample_time_) return;
  RecordFrame(options_.images == ImageMode::kEveryFrame);
  next_sample_time_ += 1.0 / options_.rate_hz;
}

void Recorder::OnKeyframe(const motion::KeyframeAction& action, int skill_index) {
  // The keyframe's frame is the state right now; reuse the last frame if it is this instant.
  const bool need_images = options_.images != ImageMode::kNone;
  if (episode_.frames.empty() || episode_.frames.back().time != sim_.time()) {
    RecordFrame(need_images);
  } else if (need_images && episode_.frames.back().cameras.empty()) {
    episode_.frames.pop_back();
    RecordFrame(true);
  }
  dataset::KeyframeAction k;
  k.frame_index = static_cast<int>(episode_.frames.size()) - 1;
  k.tcp_pose = action.tcp_pose.ToXyzXyzw();
  k.gripper_open = action.gripper_open ? 1 : 0;
  k.ignore_collisions = action.ignore_collisions ? 1 : 0;
  k.skill_index = skill_index;
  episode_.keyframes.push_back(k);
}

void Recorder::EndSkill() {
  episode_.subtask_end_frames.push_back(static_cast<int>(episode_.frames.size()) - 1);
}

dataset::Episode Recorder::TakeEpisode() { return std::move(episode_); }

void Recorder::RecordFrame(bool with_images) {
  const auto start = Clock::now();
  const mjData* d = sim_.d();
  dataset::Frame f;
  f.time = d->time;
  f.tcp_pose = handles_.TcpPose(d).ToXyzXyzw();
  f.gripper_open_amount = handles_.FingerOpening(d);
  f.gripper_open = robot::GripperOpenAt(f.gripper_open_amount) ? 1 : 0;
  const robot::ArmConfig q = handles_.ArmQpos(d), v = handles_.ArmQvel(d);
  for (int i = 0; i < robot::kArmDof; ++i) {
    f.joint_positions[i] = q[i];
    f.joint_velocities[i] = v[i];
  }
  for (int i = 0; i < 2; ++i) f.finger_positions[i] = d->qpos[handles_.finger_qpos[i]];
  f.sim_state = sim_.SaveState().Flatten();
  f.skill_index = skill_index_;
  if (with_images) {
    const auto t0 = Clock::now();
    renderer_->RenderAllInto(d, options_.cameras, {}, rendered_);
    render_seconds_ += Since(t0);
    f.cameras.resize(rendered_.size());
    if (encoder_) {
      // Only the compressed chunks are kept; the render buffers are reused for the next frame.
      const auto t1 = Clock::now();
      for (size_t c = 0; c < rendered_.size(); ++c) {
        const render::CameraFrame& r = rendered_[c];
        f.cameras[c].extrinsics = r.extrinsics;
        f.cameras[c].encoded = encoder_->Encode(camera_specs_[c], r.rgb.data(), r.depth.data(),
                                                r.segmentation.data());
      }
      encode_seconds_ += Since(t1);
    } else {
      for (size_t c = 0; c < rendered_.size(); ++c) {
        render::CameraFrame& r = rendered_[c];
        f.cameras[c].rgb = std::move(r.rgb);
        f.cameras[c].depth = std::move(r.depth);
        f.cameras[c].mask = std::move(r.segmentation);
        f.cameras[c].extrinsics = r.extrinsics;
      }
    }
  }
  episode_.frames.push_back(std::move(f));
  record_seconds_ += Since(start);
}

}  // namespace decobench::demo
