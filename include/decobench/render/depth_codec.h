// RLBench's 24-bit RGB depth encoding, for datasets that store depth the way RLBench does.
#pragma once

#include <decobench/render/render_error.h>

#include <cstdint>
#include <vector>

namespace decobench::render {

// Largest 24-bit code: RLBench's depth scale factor 2^24 - 1.
inline constexpr uint32_t kRlbenchDepthScale = (1u << 24) - 1;

// Encodes metric depth as RLBench does: d = (depth - near) / (far - near) clamped to [0, 1],
// code = round(d * (2^24 - 1)), stored big-endian as R = code >> 16, G = (code >> 8) & 255,
// B = code & 255. Returns depth.size() x 3 bytes; throws RenderError unless near < far.
std::vector<uint8_t> EncodeRlbenchDepth(const std::vector<float>& depth, double near, double far);
// Decodes RLBench RGB depth to metres: near + (R * 65536 + G * 256 + B) / (2^24 - 1) *
// (far - near). Throws RenderError when rgb.size() is not a multiple of 3 or near >= far.
std::vector<float> DecodeRlbenchDepth(const std::vector<uint8_t>& rgb, double near, double far);

}  // namespace decobench::render
