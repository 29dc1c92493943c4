// Rollout videos of episodes: every frame is a 2 x 2 mosaic of the four cameras (front,
// left_shoulder, right_shoulder, wrist) at a fixed rate of simulated time, above a text band
// with the instruction, the current atomic skill, the keyframe index and, at the end, the
// verdict, held for about a second. Encoded to H.264 MP4 by VideoWriter (ffmpeg).
#pragma once

#include <decobench/render/camera_frame.h>
#include <decobench/render/renderer.h>
#include <decobench/render/video_writer.h>
#include <decobench/sim/simulation.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace decobench::render {

struct VideoOptions {
  double rate_hz = 10.0;         // frames per second of simulated time (and of the video)
  double verdict_seconds = 1.0;  // how long the last frame with the verdict is held
  int image_size = 128;          // side of each camera's tile in pixels
};

// What the text band of a frame says.
struct VideoOverlay {
  std::string title;        // e.g. "put_two_in_same v0  oracle + DeCo"
  std::string instruction;  // the episode's instruction
  std::string skill;        // DeCo: the planned step being run; alone: the instruction
  int skill_index = -1;     // DeCo: 0-based index of the step in the plan (-1: no plan)
  int skills = 0;           // DeCo: steps in the plan
  int keyframe = 0;         // keyframes executed or under way in the episode (0: none yet)
  double time = 0.0;        // simulated seconds since the episode's start
  std::string verdict;      // "" while the episode runs; at the end "success" or the reason
  bool success = false;
};

// The cameras of a video frame, in mosaic order (row-major): front, left_shoulder,
// right_shoulder, wrist, each `size` x `size`.
std::vector<CameraSpec> VideoCameras(int size);

// One video frame: `cameras` (4 RGB frames of one size, row-major 2 x 2) above the band with
// `overlay`. Sets `width` and `height` (both even). Throws std::invalid_argument unless there
// are 4 RGB frames of equal size.
std::vector<std::uint8_t> ComposeVideoFrame(const std::vector<CameraFrame>& cameras,
                                            const VideoOverlay& overlay, int& width, int& height);

// Records one episode's video. Frames are made only when Observe() sees simulated time pass the
// next frame time, so an episode without an EpisodeVideo costs nothing. The episode's thread
// only copies the simulation's state (mj_copyData into one of a few buffers); a thread of the
// video's own renders the four cameras with a Renderer of its own, composes the frame and
// pipes it to ffmpeg (a process of its own), so on a machine with free cores the episode hardly
// waits. When every buffer is in use, Observe() waits for one: the video never drops a frame.
class EpisodeVideo {
 public:
  // Starts the video's thread and renderer for `model` (the episode's) and, on the first frame,
  // ffmpeg writing `path`. Throws RenderError when ffmpeg is missing.
  EpisodeVideo(const std::filesystem::path& path, sim::ModelPtr model, VideoOptions options = {});
  // Stops the thread; a video not finished is dropped.
  ~EpisodeVideo();
  EpisodeVideo(const EpisodeVideo&) = delete;
  EpisodeVideo& operator=(const EpisodeVideo&) = delete;

  // Sets time zero of the video at the simulation's current time and records the first frame.
  void Start(const sim::Simulation& sim);
  // The text of the following frames (change it before the steps it describes).
  VideoOverlay& overlay() { return overlay_; }
  // The per-physics-step hook: when the simulation's time has passed the next frame time, hands
  // the state to the video's thread, which writes its frame for every frame time passed (steps
  // this hook did not see show the last picture until the next one). Throws RenderError
  // when the video's thread failed (ffmpeg stopped, the renderer could not start).
  void Observe(const sim::Simulation& sim);
  // Records the final state with the verdict ("SUCCESS", or "FAILED: <reason>"), holds it for
  // verdict_seconds, waits for the thread and closes the file. Throws RenderError when
  // rendering or encoding failed.
  void Finish(const sim::Simulation& sim, bool success, const std::string& reason);

  // Frames written so far (all of them after Finish()).
  int frames() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Job {
    int slot = 0;
    VideoOverlay overlay;
    int copies = 1;
    bool last = false;
  };
  // Copies the state into a free buffer (waiting for one) and queues its frame `copies` times.
  void Submit(const sim::Simulation& sim, int copies, bool last);
  // The video's thread: renders, composes and writes the queued frames.
  void Work();
  // Rethrows the thread's error, if any (called with mutex_ held).
  void ThrowIfFailed();

  std::filesystem::path path_;
  sim::ModelPtr model_;
  VideoOptions options_;
  VideoOverlay overlay_;
  double start_time_ = 0.0;
  long next_frame_ = 0;  // index of the next frame time: start + next_frame_ / rate

  std::vector<mjData*> slots_;  // state buffers, owned
  std::vector<int> free_slots_;
  std::deque<Job> jobs_;
  std::exception_ptr error_;
  bool stop_ = false;
  bool done_ = false;  // the thread wrote the last frame and closed the file
  int frames_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

}  // namespace decobench::render
