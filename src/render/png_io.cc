#include <decobench/render/png_io.h>
#include <decobench/render/render_error.h>

#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace decobench::render {
namespace {

// libpng simplified-API format for 1-4 interleaved 8-bit channels (PNG_FORMAT_GRAY is 0).
png_uint_32 FormatForChannels(int channels) {
  switch (channels) {
    case 2:
      return PNG_FORMAT_GA;
    case 3:
      return PNG_FORMAT_RGB;
    case 4:
      return PNG_FORMAT_RGBA;
    default:
      return PNG_FORMAT_GRAY;
  }
}

}  // namespace

void WritePng(const std::filesystem::path& path, const uint8_t* data, int width, int height,
              int channels) {
  if (channels < 1 || channels > 4) {
    throw RenderError(fmt::format("{}: cannot write a PNG with {} channels (1-4 supported)",
                                  path.string(), channels));
  }
  if (width <= 0 || height <= 0 || !data) {
    throw RenderError(
        fmt::format("{}: cannot write an empty {}x{} PNG", path.string(), width, height));
  }
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = FormatForChannels(channels);
  if (!png_image_write_to_file(&image, path.c_str(), /*convert_to_8bit=*/0, data,
                               /*row_stride=*/0, /*colormap=*/nullptr)) {
    std::string message = image.message;
    png_image_free(&image);
    throw RenderError(fmt::format("{}: cannot write PNG: {}", path.string(), message));
  }
}

void WritePng(const std::filesystem::path& path, const Image& image) {
  const size_t expected = static_cast<size_t>(std::max(image.width, 0)) *
                          std::max(image.height, 0) * std::max(image.channels, 0);
  if (image.data.size() != expected) {
    throw RenderError(fmt::format("{}: image data has {} bytes, {}x{}x{} needs {}", path.string(),
                                  image.data.size(), image.width, image.height, image.channels,
                                  expected));
  }
  WritePng(path, image.data.data(), image.width, image.height, image.channels);
}

void WriteRgbPng(const std::filesystem::path& path, const std::vector<uint8_t>& rgb, int width,
                 int height) {
  WritePng(path, Image{width, height, 3, rgb});
}

Image ReadPng(const std::filesystem::path& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    throw RenderError(fmt::format("{}: cannot read PNG: {}", path.string(), png.message));
  }
  const bool color = png.format & PNG_FORMAT_FLAG_COLOR;
  const bool alpha = png.format & PNG_FORMAT_FLAG_ALPHA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.channels = (color ? 3 : 1) + (alpha ? 1 : 0);
  png.format = FormatForChannels(image.channels);
  image.data.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, /*background=*/nullptr, image.data.data(), /*row_stride=*/0,
                             /*colormap=*/nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    throw RenderError(fmt::format("{}: cannot decode PNG: {}", path.string(), message));
  }
  return image;
}

std::vector<uint8_t> DepthToGray(const std::vector<float>& depth, double far) {
  const float far_f = static_cast<float>(far);
  float lo = far_f;
  float hi = 0.0f;
  for (float d : depth) {
    if (d > 0.0f && d < far_f) {
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  }
  // Linear in inverse depth (disparity), which keeps contrast near the camera: the nearest
  // pixel maps to 255, the farthest to kDarkest so that far surfaces differ from background.
  constexpr float kDarkest = 48.0f;
  const float inv_lo = hi > 0.0f ? 1.0f / hi : 0.0f;
  const float inv_span = hi > lo ? 1.0f / lo - inv_lo : 1.0f;
  std::vector<uint8_t> gray(depth.size(), 0);
  for (size_t i = 0; i < depth.size(); ++i) {
    const float d = depth[i];
    if (!(d > 0.0f && d < far_f)) continue;
    const float t = hi > lo ? (1.0f / d - inv_lo) / inv_span : 1.0f;
    gray[i] = static_cast<uint8_t>(kDarkest + t * (255.0f - kDarkest) + 0.5f);
  }
  return gray;
}

std::array<uint8_t, 3> IdColor(int32_t id) {
  if (id < 0) return {0, 0, 0};
  // Hue steps by the golden ratio, so consecutive ids land far apart on the colour wheel;
  // saturation and brightness cycle with period 3 and 2 to separate ids of similar hue.
  constexpr double kGolden = 0.6180339887498949;
  const double hue = std::fmod(0.1 + kGolden * id, 1.0) * 6.0;
  const double saturation = std::array<double, 3>{0.85, 0.55, 0.7}[id % 3];
  const double value = (id / 3) % 2 == 0 ? 1.0 : 0.78;
  const int sector = static_cast<int>(hue);
  const double frac = hue - sector;
  const double p = value * (1.0 - saturation);
  const double q = value * (1.0 - saturation * frac);
  const double t = value * (1.0 - saturation * (1.0 - frac));
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0:
      r = value, g = t, b = p;
      break;
    case 1:
      r = q, g = value, b = p;
      break;
    case 2:
      r = p, g = value, b = t;
      break;
    case 3:
      r = p, g = q, b = value;
      break;
    case 4:
      r = t, g = p, b = value;
      break;
    default:
      r = value, g = p, b = q;
      break;
  }
  auto byte = [](double c) { return static_cast<uint8_t>(std::lround(255.0 * c)); };
  return {byte(r), byte(g), byte(b)};
}

std::vector<uint8_t> SegmentationToRgb(const std::vector<int32_t>& segmentation) {
  std::vector<uint8_t> rgb(3 * segmentation.size());
  for (size_t i = 0; i < segmentation.size(); ++i) {
    const std::array<uint8_t, 3> c = IdColor(segmentation[i]);
    std::copy(c.begin(), c.end(), rgb.begin() + 3 * i);
  }
  return rgb;
}

FramePngPaths WriteFramePngs(const CameraFrame& frame, const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw RenderError(
        fmt::format("{}: cannot create directory: {}", directory.string(), error.message()));
  }
  const size_t n = static_cast<size_t>(frame.pixel_count());
  FramePngPaths paths;
  if (!frame.rgb.empty()) {
    paths.rgb = directory / (frame.name + "_rgb.png");
    if (frame.rgb.size() != 3 * n) {
      throw RenderError(fmt::format("{}: frame RGB has {} bytes, expected {}", paths.rgb.string(),
                                    frame.rgb.size(), 3 * n));
    }
    WritePng(paths.rgb, frame.rgb.data(), frame.width, frame.height, 3);
  }
  if (!frame.depth.empty()) {
    paths.depth = directory / (frame.name + "_depth.png");
    if (frame.depth.size() != n) {
      throw RenderError(fmt::format("{}: frame depth has {} values, expected {}",
                                    paths.depth.string(), frame.depth.size(), n));
    }
    const std::vector<uint8_t> gray = DepthToGray(frame.depth, frame.far);
    WritePng(paths.depth, gray.data(), frame.width, frame.height, 1);
  }
  if (!frame.segmentation.empty()) {
    paths.mask = directory / (frame.name + "_mask.png");
    if (frame.segmentation.size() != n) {
      throw RenderError(fmt::format("{}: frame segmentation has {} values, expected {}",
                                    paths.mask.string(), frame.segmentation.size(), n));
    }
    const std::vector<uint8_t> rgb = SegmentationToRgb(frame.segmentation);
    WritePng(paths.mask, rgb.data(), frame.width, frame.height, 3);
  }
  return paths;
}

}  // namespace decobench::render
