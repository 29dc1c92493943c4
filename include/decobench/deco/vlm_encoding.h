// Encodings the VLM planner needs for images in chat requests: in-memory PNG and base64 (RFC 4648,
// standard alphabet with padding), combined into data: URLs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace decobench::deco {

// Base64 of `bytes` (standard alphabet, '=' padding, no line breaks).
std::string Base64Encode(const std::vector<std::uint8_t>& bytes);
// The bytes of standard base64 `text` (padding required); nullopt on any invalid character/length.
std::optional<std::vector<std::uint8_t>> Base64Decode(std::string_view text);

// An 8-bit PNG of width x height pixels with `channels` (1-4) interleaved bytes each, row 0 at the
// top. Throws std::invalid_argument on bad sizes and std::runtime_error if libpng fails.
std::vector<std::uint8_t> EncodePng(const std::uint8_t* data, int width, int height, int channels);

// "data:image/png;base64,..." of an RGB (height x width x 3) buffer; throws like EncodePng.
std::string RgbToPngDataUrl(const std::vector<std::uint8_t>& rgb, int width, int height);

}  // namespace decobench::deco
