#include <decobench/render/depth_codec.h>
#include <decobench/render/render_error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace decobench::render {
namespace {

void CheckRange(const char* function, double near, double far) {
  if (!(near < far)) {
    throw RenderError(fmt::format("{}: near ({}) must be less than far ({})", function, near, far));
  }
}

}  // namespace

std::vector<uint8_t> EncodeRlbenchDepth(const std::vector<float>& depth, double near, double far) {
  CheckRange("EncodeRlbenchDepth", near, far);
  std::vector<uint8_t> rgb(3 * depth.size());
  const double scale = 1.0 / (far - near);
  for (size_t i = 0; i < depth.size(); ++i) {
    double d = std::clamp((static_cast<double>(depth[i]) - near) * scale, 0.0, 1.0);
    if (std::isnan(d)) d = 1.0;
    const uint32_t code = static_cast<uint32_t>(std::floor(d * kRlbenchDepthScale + 0.5));
    rgb[3 * i] = static_cast<uint8_t>(code >> 16);
    rgb[3 * i + 1] = static_cast<uint8_t>((code >> 8) & 0xff);
    rgb[3 * i + 2] = static_cast<uint8_t>(code & 0xff);
  }
  return rgb;
}

std::vector<float> DecodeRlbenchDepth(const std::vector<uint8_t>& rgb, double near, double far) {
  CheckRange("DecodeRlbenchDepth", near, far);
  if (rgb.size() % 3 != 0) {
    throw RenderError(fmt::format(
        "DecodeRlbenchDepth: {} bytes is not a whole number of RGB pixels", rgb.size()));
  }
  std::vector<float> depth(rgb.size() / 3);
  const double step = (far - near) / kRlbenchDepthScale;
  for (size_t i = 0; i < depth.size(); ++i) {
    const uint32_t code = (static_cast<uint32_t>(rgb[3 * i]) << 16) |
                          (static_cast<uint32_t>(rgb[3 * i + 1]) << 8) | rgb[3 * i + 2];
    depth[i] = static_cast<float>(near + code * step);
  }
  return depth;
}

}  // namespace decobench::render
