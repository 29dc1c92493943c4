// Records a demonstration while skills run: low-dimensional state at a fixed rate, camera images
// at that rate or only at keyframes, and the keyframe actions.
#pragma once

#include <decobench/dataset/episode.h>
#include <decobench/dataset/image_codec.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/render/renderer.h>
#include <decobench/sim/simulation.h>

#include <memory>
#include <string>
#include <vector>

namespace decobench::demo {

enum class ImageMode {
  kEveryFrame,  // images at every recorded frame
  kKeyframes,   // images only at the first frame and at keyframes (keyframe-based learners)
  kNone,        // low-dimensional data only
};

// Parses "all", "keyframes" or "none"; throws std::invalid_argument naming the accepted values.
ImageMode ParseImageMode(const std::string& text);

struct RecorderOptions {
  double rate_hz = 20.0;  // as RLBench
  ImageMode images = ImageMode::kEveryFrame;
  std::vector<render::CameraSpec> cameras = render::RlbenchCameras();
  // >= 0: compress the images while recording (dataset::ImageEncoder, this deflate level) and
  // keep only the compressed chunks (dataset::CameraFrame::encoded): ~10x less memory, and the
  // bytes are written as they are, so the dataset writer must use the same compression level.
  // -1: keep raw images.
  int compression_level = -1;
};

// Dataset camera descriptions (intrinsics, near/far) of `cameras` in `model`, computed as the
// renderer does, without a GL context. Throws render::RenderError for an unknown camera.
std::vector<dataset::CameraSpec> DescribeCameras(const sim::Model& model,
                                                 const std::vector<render::CameraSpec>& cameras);

// Not thread-safe; one per simulation. `renderer` may be null when images are kNone.
class Recorder {
 public:
  Recorder(sim::Simulation& sim, render::Renderer* renderer, RecorderOptions options);

  // Starts a new episode and records its first frame.
  void Start();
  // Physics-step observer: records a frame whenever the next sample time is reached.
  void OnStep(const sim::Simulation& sim);
  // Records the frame at which a keyframe finished and the keyframe's action.
  void OnKeyframe(const motion::KeyframeAction& action, int skill_index);
  // Marks the end of the current skill (MimicGen-style subtask boundary) at the latest frame.
  void EndSkill();
  // Which skill of the chain is active (stored per frame).
  void SetSkillIndex(int index) { skill_index_ = index; }
  // The recorded frames and keyframes (moved out).
  dataset::Episode TakeEpisode();

  const RecorderOptions& options() const { return options_; }
  // Wall time spent recording frames since Start() (everything), and the parts of it spent
  // rendering and encoding images.
  double record_seconds() const { return record_seconds_; }
  double render_seconds() const { return render_seconds_; }
  double encode_seconds() const { return encode_seconds_; }

 private:
  void RecordFrame(bool with_images);

  sim::Simulation& sim_;
  render::Renderer* renderer_;
  RecorderOptions options_;
  robot::PandaHandles handles_;
  std::vector<dataset::CameraSpec> camera_specs_;   // for the encoder (sizes, far)
  std::unique_ptr<dataset::ImageEncoder> encoder_;  // when compression_level >= 0
  std::vector<render::CameraFrame> rendered_;       // reused render buffers
  dataset::Episode episode_;
  double next_sample_time_ = 0.0;
  int skill_index_ = 0;
  double record_seconds_ = 0.0;
  double render_seconds_ = 0.0;
  double encode_seconds_ = 0.0;
};

}  // namespace decobench::demo
