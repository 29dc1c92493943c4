#include <decobench/demo/recorder.h>

#include <fmt/format.h>

#include <stdexcept>

namespace decobench::demo {

ImageMode ParseImageMode(const std::string& text) {
  if (text == "all") return ImageMode::kEveryFrame;
  if (text == "keyframes") return ImageMode::kKeyframes;
  if (text == "none") return ImageMode::kNone;
  throw std::invalid_argument(
      fmt::format("image mode '{}': expected one of all, keyframes, none", text));
}

std::vector<dataset::CameraSpec> DescribeCameras(render::Renderer& renderer, const mjData* data,
                                                 const std::vector<render::CameraSpec>& cameras) {
  std::vector<dataset::CameraSpec> specs;
  for (const auto& c : cameras) {
    render::CameraFrame f = renderer.Render(data, c.name, c.width, c.height, {false, false, false});
    specs.push_back({c.name, c.width, c.height, f.intrinsics, f.near, f.far});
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
}

void Recorder::Start() {
  episode_ = {};
  skill_index_ = 0;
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
  const mjData* d = sim_.d();
  dataset::Frame f;
  f.time = d->time;
  f.tcp_pose = handles_.TcpPose(d).ToXyzXyzw();
  f.gripper_open_amount = handles_.FingerOpening(d);
  f.gripper_open = f.gripper_open_amount > robot::kGripperOpenFraction * robot::kFingerOpen ? 1 : 0;
  const robot::ArmConfig q = handles_.ArmQpos(d), v = handles_.ArmQvel(d);
  for (int i = 0; i < robot::kArmDof; ++i) {
    f.joint_positions[i] = q[i];
    f.joint_velocities[i] = v[i];
  }
  for (int i = 0; i < 2; ++i) f.finger_positions[i] = d->qpos[handles_.finger_qpos[i]];
  f.sim_state = sim_.SaveState().Flatten();
  f.skill_index = skill_index_;
  if (with_images) {
    for (render::CameraFrame& c : renderer_->RenderAll(d, options_.cameras)) {
      f.cameras.push_back({std::move(c.rgb), std::move(c.depth), std::move(c.segmentation), c.extrinsics});
    }
  }
  episode_.frames.push_back(std::move(f));
}

}  // namespace decobench::demo
