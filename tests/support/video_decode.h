// Test helpers: decode a video file back into RGB frames with Debian's ffmpeg/ffprobe, and
// compare frames of a lossy codec.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::test {

// What ffprobe says about a video's first stream, after decoding every frame.
struct ProbedVideo {
  int width = 0, height = 0, frames = 0;
  std::string codec;
};

// Everything a shell command prints on stdout; throws when it fails.
inline std::string CommandOutput(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed: " + command);
  std::string out;
  char buffer[65536];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  if (::pclose(pipe) != 0) throw std::runtime_error("command failed: " + command);
  return out;
}

// The frames a video of `sim_seconds` should have, computed independently of the writer: one
// per 1/rate of simulated time from the start (both ends), plus the verdict's hold.
inline int ExpectedVideoFrames(double sim_seconds, double rate_hz, double verdict_seconds) {
  return static_cast<int>(std::floor(sim_seconds * rate_hz + 1e-9)) + 1 +
         static_cast<int>(std::lround(verdict_seconds * rate_hz));
}

inline ProbedVideo ProbeVideo(const std::filesystem::path& path) {
  const std::string out =
      CommandOutput(fmt::format("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '{}'",
                                path.string()));
  ProbedVideo v;
  char codec[64] = {0};
  if (std::sscanf(out.c_str(), "%63[^,],%d,%d,%d", codec, &v.width, &v.height, &v.frames) != 4) {
    throw std::runtime_error("unexpected ffprobe output: " + out);
  }
  v.codec = codec;
  return v;
}

// Every frame of the video as RGB (width x height x 3 bytes each).
inline std::vector<std::vector<std::uint8_t>> DecodeVideo(const std::filesystem::path& path,
                                                          int width, int height) {
  const std::string raw = CommandOutput(
      fmt::format("ffmpeg -v error -i '{}' -f rawvideo -pix_fmt rgb24 -", path.string()));
  const size_t size = static_cast<size_t>(width) * height * 3;
  std::vector<std::vector<std::uint8_t>> frames;
  for (size_t at = 0; at + size <= raw.size(); at += size) {
    frames.emplace_back(raw.begin() + at, raw.begin() + at + size);
  }
  return frames;
}

// Mean absolute difference of two equally sized 8-bit images, per byte.
inline double MeanAbsoluteDifference(const std::vector<std::uint8_t>& a,
                                     const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("images differ in size");
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / a.size();
}

// Peak signal-to-noise ratio in dB (infinite for identical images).
inline double Psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("images differ in size");
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::pow(double(a[i]) - double(b[i]), 2);
  const double mse = sum / a.size();
  return mse == 0.0 ? INFINITY : 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace decobench::test
