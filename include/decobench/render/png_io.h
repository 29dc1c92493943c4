// PNG reading/writing (libpng) and human-readable visualisations of depth and segmentation.
#pragma once

#include <decobench/render/camera_frame.h>
#include <decobench/render/render_error.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace decobench::render {

// An 8-bit image, row-major, row 0 at the top, `channels` interleaved bytes per pixel
// (1 gray, 2 gray+alpha, 3 RGB, 4 RGBA).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<uint8_t> data;
};

// Writes an 8-bit PNG of width x height pixels with `channels` (1-4) bytes each from `data`
// (row 0 = top). Throws RenderError naming `path` on invalid arguments or write failure.
void WritePng(const std::filesystem::path& path, const uint8_t* data, int width, int height,
              int channels);
// Writes `image` as an 8-bit PNG; throws RenderError naming `path`.
void WritePng(const std::filesystem::path& path, const Image& image);
// Writes an RGB (height x width x 3) buffer as a PNG; throws RenderError naming `path`.
void WriteRgbPng(const std::filesystem::path& path, const std::vector<uint8_t>& rgb, int width,
                 int height);
// Reads a PNG as 8 bits per channel, keeping gray/colour and alpha as stored (palettes expand to
// RGB/RGBA). 8-bit files are read exactly. Throws RenderError naming `path`.
Image ReadPng(const std::filesystem::path& path);

// Grayscale visualisation (1 channel) of a metric depth image, linear in inverse depth: the
// nearest valid pixel is white, the farthest valid one dark gray, pixels at or beyond `far`
// (background) black.
std::vector<uint8_t> DepthToGray(const std::vector<float>& depth, double far);
// Deterministic, well-separated bright colour of segmentation id `id` (golden-ratio hue steps);
// black for kBackgroundId.
std::array<uint8_t, 3> IdColor(int32_t id);
// RGB visualisation (height x width x 3) of a segmentation image using IdColor.
std::vector<uint8_t> SegmentationToRgb(const std::vector<int32_t>& segmentation);

// Paths written by WriteFramePngs (empty for channels the frame lacks).
struct FramePngPaths {
  std::filesystem::path rgb;
  std::filesystem::path depth;
  std::filesystem::path mask;
};

// Writes <name>_rgb.png, <name>_depth.png (DepthToGray) and <name>_mask.png (SegmentationToRgb)
// for the channels `frame` has into `directory` (created if missing). Throws RenderError naming
// the failing path.
FramePngPaths WriteFramePngs(const CameraFrame& frame, const std::filesystem::path& directory);

}  // namespace decobench::render
