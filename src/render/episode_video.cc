#include <decobench/render/bitmap_font.h>
#include <decobench/render/episode_video.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace decobench::render {
namespace {

constexpr int kBandLines = 8;  // title, instruction (2), skill (2), keyframe, verdict (2)
constexpr Rgb kBand{24, 24, 24};
constexpr Rgb kWhite{240, 240, 240};
constexpr Rgb kGrey{200, 200, 200};
constexpr Rgb kYellow{250, 215, 80};
constexpr Rgb kCyan{120, 210, 240};
constexpr Rgb kGreen{90, 220, 110};
constexpr Rgb kRed{245, 90, 80};
// A frame time counts as reached a nanosecond early (steps of 2 ms add up with rounding).
constexpr double kTimeSlack = 1e-9;
// States copied for the video's thread and not yet rendered, at most.
constexpr int kStateBuffers = 3;

}  // namespace

std::vector<CameraSpec> VideoCameras(int size) { return RlbenchCameras(size, size); }

std::vector<std::uint8_t> ComposeVideoFrame(const std::vector<CameraFrame>& cameras,
                                            const VideoOverlay& overlay, int& width, int& height) {
  if (cameras.size() != 4) {
    throw std::invalid_argument(
        fmt::format("ComposeVideoFrame: {} camera frames, expected 4", cameras.size()));
  }
  const int tw = cameras[0].width, th = cameras[0].height;
  for (const CameraFrame& c : cameras) {
    if (c.width != tw || c.height != th || c.rgb.size() != static_cast<size_t>(tw) * th * 3) {
      throw std::invalid_argument(fmt::format(
          "ComposeVideoFrame: camera '{}' is {} x {} with {} RGB bytes; every camera must be "
          "{} x {} with RGB",
          c.name, c.width, c.height, c.rgb.size(), tw, th));
    }
  }
  const int scale = std::max(1, std::min(tw, th) / 128);
  width = 2 * tw + (2 * tw) % 2;
  const int band = (kBandLines * kLineHeight + 3) * scale;
  height = 2 * th + band;
  height += height % 2;
  std::vector<std::uint8_t> frame(static_cast<size_t>(width) * height * 3, 0);
  for (int i = 0; i < 4; ++i) {
    const int x0 = (i % 2) * tw, y0 = (i / 2) * th;
    for (int y = 0; y < th; ++y) {
      std::copy_n(&cameras[i].rgb[static_cast<size_t>(y) * tw * 3], tw * 3,
                  &frame[(static_cast<size_t>(y0 + y) * width + x0) * 3]);
    }
    // The camera's name in its tile's corner, on a dark box.
    FillRect(frame, width, height, x0, y0, TextWidth(cameras[i].name, scale) + 2 * scale,
             (kGlyphHeight + 2) * scale, {0, 0, 0});
    DrawText(frame, width, height, x0 + scale, y0 + scale, cameras[i].name, kWhite, scale);
  }
  FillRect(frame, width, height, 0, 2 * th, width, height - 2 * th, kBand);
  const int chars = (width - 2 * scale) / (kGlyphAdvance * scale);
  int line = 0;
  auto put = [&](const std::string& text, Rgb color, int max_lines) {
    for (const std::string& l : WrapText(text, chars, max_lines)) {
      DrawText(frame, width, height, 2 * scale, 2 * th + (2 + line * kLineHeight) * scale, l, color,
               scale);
      ++line;
    }
  };
  auto skip_to = [&](int l) { line = std::max(line, l); };
  put(overlay.title, kWhite, 1);
  skip_to(1);
  put("task: " + overlay.instruction, kGrey, 2);
  skip_to(3);
  const std::string step =
      overlay.skill_index >= 0
          ? fmt::format("skill {}/{}: ", overlay.skill_index + 1, overlay.skills)
          : std::string("skill: ");
  put(step + overlay.skill, kYellow, 2);
  skip_to(5);
  put(fmt::format("keyframe {}   t {:.1f} s", overlay.keyframe, overlay.time), kCyan, 1);
  skip_to(6);
  if (!overlay.verdict.empty()) put(overlay.verdict, overlay.success ? kGreen : kRed, 2);
  return frame;
}

EpisodeVideo::EpisodeVideo(const std::filesystem::path& path, sim::ModelPtr model,
                           VideoOptions options)
    : path_(path), model_(std::move(model)), options_(options) {
  if (!(options_.rate_hz > 0.0)) throw std::invalid_argument("EpisodeVideo: rate_hz must be > 0");
  RequireFfmpeg();
  for (int k = 0; k < kStateBuffers; ++k) {
    slots_.push_back(mj_makeData(model_->get()));
    if (slots_.back() == nullptr) throw std::runtime_error("EpisodeVideo: mj_makeData failed");
    free_slots_.push_back(k);
  }
  thread_ = std::thread([this] { Work(); });
}

EpisodeVideo::~EpisodeVideo() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  for (mjData* d : slots_) mj_deleteData(d);
}

int EpisodeVideo::frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_;
}

void EpisodeVideo::ThrowIfFailed() {
  if (error_) std::rethrow_exception(error_);
}

void EpisodeVideo::Submit(const sim::Simulation& sim, int copies, bool last) {
  Job job;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return error_ || !free_slots_.empty(); });
    ThrowIfFailed();
    job.slot = free_slots_.back();
    free_slots_.pop_back();
  }
  // The buffer is this thread's until the job is queued.
  mj_copyData(slots_[job.slot], model_->get(), sim.d());
  overlay_.time = sim.time() - start_time_;
  job.overlay = overlay_;
  job.copies = copies;
  job.last = last;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  changed_.notify_all();
}

void EpisodeVideo::Work() {
  try {
    // Created, used and destroyed on this thread (Renderer's contract).
    Renderer renderer(model_);
    const std::vector<CameraSpec> cameras = VideoCameras(options_.image_size);
    std::vector<CameraFrame> images;
    std::unique_ptr<VideoWriter> writer;
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
        if (jobs_.empty()) return;  // stopped: an unfinished video is dropped with `writer`
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      renderer.RenderAllInto(slots_[job.slot], cameras, Channels{true, false, false}, images);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        free_slots_.push_back(job.slot);
      }
      changed_.notify_all();
      int width = 0, height = 0;
      const std::vector<std::uint8_t> frame = ComposeVideoFrame(images, job.overlay, width, height);
      if (!writer) {
        writer = std::make_unique<VideoWriter>(path_, width, height, options_.rate_hz);
      }
      for (int i = 0; i < job.copies; ++i) writer->Write(frame);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        frames_ = writer->frames();
      }
      if (job.last) {
        writer->Close();
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = true;
        return;
      }
    }
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    changed_.notify_all();
  }
}

void EpisodeVideo::Start(const sim::Simulation& sim) {
  start_time_ = sim.time();
  next_frame_ = 1;
  Submit(sim, 1, false);
}

void EpisodeVideo::Observe(const sim::Simulation& sim) {
  const double elapsed = sim.time() - start_time_ + kTimeSlack;
  if (elapsed < next_frame_ / options_.rate_hz) return;
  int copies = 0;
  while (elapsed >= next_frame_ / options_.rate_hz) {
    ++next_frame_;
    ++copies;
  }
  Submit(sim, copies, false);
}

void EpisodeVideo::Finish(const sim::Simulation& sim, bool success, const std::string& reason) {
  overlay_.success = success;
  overlay_.verdict = success ? "SUCCESS" : "FAILED: " + reason;
  const int hold =
      std::max(1, static_cast<int>(std::lround(options_.verdict_seconds * options_.rate_hz)));
  Submit(sim, hold, true);
  thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  ThrowIfFailed();
  if (!done_) throw RenderError("video " + path_.string() + ": not completed");
}

}  // namespace decobench::render
