#include <decobench/render/video_writer.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace decobench::render {
namespace {

// libx264's fastest preset: the frames are small and encoding competes with the episode for CPU.
constexpr const char* kPreset = "ultrafast";

// Writes all of `data` to `fd` with SIGPIPE blocked on this thread, so that an ffmpeg that died
// gives EPIPE here instead of killing the process; a SIGPIPE raised meanwhile is consumed.
bool WriteAll(int fd, const std::uint8_t* data, size_t size) {
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  bool ok = true;
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  if (!ok) {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE)) {
      const timespec zero{0, 0};
      sigtimedwait(&pipe_set, nullptr, &zero);
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return ok;
}

}  // namespace

std::filesystem::path FindProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) {
      return candidate;
    }
  }
  return {};
}

void RequireFfmpeg() {
  if (FindProgram("ffmpeg").empty()) {
    throw RenderError(
        "videos need the ffmpeg program, which is not on PATH: install Debian's 'ffmpeg' package "
        "(apt-get install ffmpeg, or bash scripts/setup.sh)");
  }
}

VideoWriter::VideoWriter(std::filesystem::path path, int width, int height, double fps)
    : path_(std::move(path)), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw RenderError(fmt::format("video {}: frame size {} x {} must be positive and even",
                                  path_.string(), width, height));
  }
  if (!(fps > 0.0)) throw RenderError(fmt::format("video {}: fps must be > 0", path_.string()));
  const std::filesystem::path ffmpeg = FindProgram("ffmpeg");
  if (ffmpeg.empty()) RequireFfmpeg();
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  temp_path_ = path_.string() + ".partial";
  log_path_ = path_.string() + ".ffmpeg.log";

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw RenderError(
        fmt::format("video {}: pipe failed: {}", path_.string(), std::strerror(errno)));
  }
  const std::string size = fmt::format("{}x{}", width, height);
  const std::string rate = fmt::format("{}", fps);
  // One encoder thread: evaluation and generation already use every core through processes.
  // clang-format off
  std::vector<std::string> args = {
      "ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
      "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "-",
      "-an", "-c:v", "libx264", "-preset", kPreset, "-threads", "1", "-pix_fmt", "yuv420p",
      "-movflags", "+faststart", "-f", "mp4", temp_path_.string()};
  // clang-format on
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_path_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw RenderError(fmt::format("video {}: could not start {}: {}", path_.string(),
                                  ffmpeg.string(), std::strerror(rc)));
  }
  pipe_fd_ = fds[1];
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) {
    Finish();
    std::error_code ignored;
    std::filesystem::remove(temp_path_, ignored);
    std::filesystem::remove(log_path_, ignored);
  }
}

void VideoWriter::Write(const std::vector<std::uint8_t>& rgb) {
  const size_t expected = static_cast<size_t>(width_) * height_ * 3;
  if (rgb.size() != expected) {
    throw RenderError(fmt::format("video {}: frame of {} bytes, expected {} ({} x {} x 3)",
                                  path_.string(), rgb.size(), expected, width_, height_));
  }
  if (pipe_fd_ < 0) throw RenderError(fmt::format("video {}: already closed", path_.string()));
  if (!WriteAll(pipe_fd_, rgb.data(), rgb.size())) {
    const int status = Finish();
    throw RenderError(fmt::format("video {}: ffmpeg stopped reading frames (exit status {}): {}",
                                  path_.string(), status, FfmpegMessages()));
  }
  ++frames_;
}

int VideoWriter::Finish() {
  if (pipe_fd_ >= 0) {
    ::close(pipe_fd_);
    pipe_fd_ = -1;
  }
  int status = 0;
  if (pid_ > 0) {
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string VideoWriter::FfmpegMessages() const {
  std::ifstream in(log_path_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.size() > 2000) text = "..." + text.substr(text.size() - 2000);
  return text.empty() ? "(no messages)" : text;
}

void VideoWriter::Close() {
  if (pid_ <= 0) throw RenderError(fmt::format("video {}: already closed", path_.string()));
  const int status = Finish();
  std::error_code ignored;
  if (status != 0 || frames_ == 0) {
    const std::string messages = FfmpegMessages();
    std::filesystem::remove(temp_path_, ignored);
    std::filesystem::remove(log_path_, ignored);
    throw RenderError(fmt::format("video {}: ffmpeg failed (exit status {}, {} frames): {}",
                                  path_.string(), status, frames_, messages));
  }
  std::filesystem::rename(temp_path_, path_);
  std::filesystem::remove(log_path_, ignored);
}

}  // namespace decobench::render
