// H.264 MP4 videos through Debian's FFmpeg: raw RGB frames are piped into the `ffmpeg` program
// (package `ffmpeg`), which encodes them with libx264 (yuv420p, so every player shows them).
#pragma once

#include <decobench/render/render_error.h>
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace decobench::render {

// The executable `name` as found on $PATH (like the shell), or an empty path when there is none.
std::filesystem::path FindProgram(const std::string& name);

// Throws RenderError unless the `ffmpeg` program is on $PATH; the message names Debian's
// `ffmpeg` package and scripts/setup.sh.
void RequireFfmpeg();

// Writes one MP4: the frames given to Write() at `fps` frames per second. The file appears at
// `path` only when Close() succeeds (ffmpeg writes a temporary name that is then renamed).
class VideoWriter {
 public:
  // Starts ffmpeg for width x height RGB frames (both even, as yuv420p needs). Throws
  // RenderError when ffmpeg is missing (RequireFfmpeg's message), the size is odd or not
  // positive, or the process cannot be started.
  VideoWriter(std::filesystem::path path, int width, int height, double fps);
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  // Closes the pipe and waits for ffmpeg if Close() was not called; the video is then dropped.
  ~VideoWriter();

  // Appends one frame (height x width x 3 bytes, row 0 at the top). Throws RenderError for a
  // wrong size or when ffmpeg has stopped reading (its messages are in the error).
  void Write(const std::vector<std::uint8_t>& rgb);
  // Ends the stream, waits for ffmpeg and moves the file into place. Throws RenderError naming
  // the path and ffmpeg's messages when encoding failed.
  void Close();

  int frames() const { return frames_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  // Closes the pipe and reaps ffmpeg; its exit status (-1 when killed by a signal).
  int Finish();
  // The last lines ffmpeg wrote to its log.
  std::string FfmpegMessages() const;

  std::filesystem::path path_, temp_path_, log_path_;
  int width_ = 0, height_ = 0;
  int pipe_fd_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
};

}  // namespace decobench::render
