#include <decobench/dataset/image_codec.h>
#include <fmt/format.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace decobench::dataset {

namespace {
inline std::uint16_t EncodeDepthInline(float depth, float far) {
  // Renderers store "no surface" as `far` rounded to float; NaN counts as no surface too.
  if (!(depth < far)) return kNoDepth;
  // Round half up (depth >= 0); cheaper than std::round, which is a libm call per pixel.
  const double units = static_cast<double>(depth) * (1.0 / kDepthScale) + 0.5;
  if (units < 2.0) return 1;
  if (units >= 65535.0) return 65535;
  return static_cast<std::uint16_t>(units);
}
}  // namespace

std::uint16_t EncodeDepth(float depth, double far) {
  return EncodeDepthInline(depth, static_cast<float>(far));
}

float DecodeDepth(std::uint16_t value, double far) {
  return value == kNoDepth ? static_cast<float>(far) : static_cast<float>(value * kDepthScale);
}

namespace {

// HDF5's shuffle filter: byte j of element i goes to position j * n + i. One pass over the
// elements (the 2- and 4-byte cases are the depth and mask images).
void Shuffle(const std::uint8_t* in, std::size_t bytes, std::size_t element_size,
             std::uint8_t* out) {
  const std::size_t n = bytes / element_size;
  if (element_size == 2) {
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = in[2 * i];
      out[n + i] = in[2 * i + 1];
    }
    return;
  }
  if (element_size == 4) {
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = in[4 * i];
      out[n + i] = in[4 * i + 1];
      out[2 * n + i] = in[4 * i + 2];
      out[3 * n + i] = in[4 * i + 3];
    }
    return;
  }
  for (std::size_t j = 0; j < element_size; ++j) {
    std::uint8_t* dst = out + j * n;
    const std::uint8_t* src = in + j;
    for (std::size_t i = 0; i < n; ++i) dst[i] = src[i * element_size];
  }
}

void Unshuffle(const std::uint8_t* in, std::size_t bytes, std::size_t element_size,
               std::uint8_t* out) {
  const std::size_t n = bytes / element_size;
  for (std::size_t j = 0; j < element_size; ++j) {
    const std::uint8_t* src = in + j * n;
    std::uint8_t* dst = out + j;
    for (std::size_t i = 0; i < n; ++i) dst[i * element_size] = src[i];
  }
}

void CheckSizes(const CameraSpec& camera, const CameraFrame& frame) {
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  if (frame.rgb.size() != 3 * pixels || frame.depth.size() != pixels ||
      frame.mask.size() != pixels) {
    throw std::invalid_argument(fmt::format(
        "camera '{}' ({}x{}): images have {} rgb bytes, {} depth and {} mask values", camera.name,
        camera.width, camera.height, frame.rgb.size(), frame.depth.size(), frame.mask.size()));
  }
}

// Inflates (level > 0) and unshuffles one chunk into `out` (`bytes` bytes).
void DecodeChunk(const std::vector<std::uint8_t>& chunk, int level, std::size_t element_size,
                 std::size_t bytes, std::uint8_t* out, const std::string& what) {
  std::vector<std::uint8_t> plain;
  const std::uint8_t* shuffled = chunk.data();
  if (level > 0) {
    plain.resize(bytes);
    uLongf size = bytes;
    if (::uncompress(plain.data(), &size, chunk.data(), chunk.size()) != Z_OK || size != bytes) {
      throw std::runtime_error(fmt::format("{}: corrupt compressed chunk", what));
    }
    shuffled = plain.data();
  } else if (chunk.size() != bytes) {
    throw std::runtime_error(fmt::format("{}: chunk has {} bytes, expected {}", what, chunk.size(), bytes));
  }
  if (level > 0 && element_size > 1) {
    Unshuffle(shuffled, bytes, element_size, out);
  } else {
    std::memcpy(out, shuffled, bytes);
  }
}

}  // namespace

// A z_stream kept across chunks: deflateReset instead of compress2's per-call allocation.
// Same parameters as compress2 (zlib format, 32 KiB window, memLevel 8), hence the same bytes
// HDF5's deflate filter writes.
struct ImageEncoder::Deflater {
  z_stream stream{};
  explicit Deflater(int level) {
    if (deflateInit(&stream, level) != Z_OK) {
      throw std::runtime_error("deflateInit failed");
    }
  }
  ~Deflater() { ::deflateEnd(&stream); }
  void Deflate(const std::uint8_t* in, std::size_t bytes, std::vector<std::uint8_t>& out) {
    ::deflateReset(&stream);
    out.resize(::deflateBound(&stream, bytes));
    stream.next_in = const_cast<Bytef*>(in);
    stream.avail_in = static_cast<uInt>(bytes);
    stream.next_out = out.data();
    stream.avail_out = static_cast<uInt>(out.size());
    if (::deflate(&stream, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("deflate failed");
    out.resize(stream.total_out);
  }
};

ImageEncoder::ImageEncoder(int compression_level) : level_(compression_level) {
  if (level_ < 0 || level_ > 9) {
    throw std::invalid_argument(
        fmt::format("image compression level: is {}, must be 0-9", compression_level));
  }
  if (level_ > 0) deflater_ = std::make_unique<Deflater>(level_);
}

ImageEncoder::~ImageEncoder() = default;

void ImageEncoder::EncodeChunk(const void* data, std::size_t bytes, std::size_t element_size,
                               std::vector<std::uint8_t>& out) {
  const auto* in = static_cast<const std::uint8_t*>(data);
  if (level_ == 0) {
    out.assign(in, in + bytes);  // unfiltered: the little-endian bytes themselves
    return;
  }
  if (element_size > 1) {
    shuffled_.resize(bytes);
    Shuffle(in, bytes, element_size, shuffled_.data());
    in = shuffled_.data();
  }
  deflater_->Deflate(in, bytes, out);
}

ImageEncoder::Chunks ImageEncoder::EncodeInPlace(const CameraSpec& camera, const std::uint8_t* rgb,
                                                 const float* depth, const std::int32_t* mask) {
  static_assert(sizeof(std::int32_t) == 4 && sizeof(std::uint16_t) == 2);
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  depth_.resize(pixels);
  const float far = static_cast<float>(camera.far);
  for (std::size_t i = 0; i < pixels; ++i) depth_[i] = EncodeDepthInline(depth[i], far);
  EncodeChunk(rgb, 3 * pixels, 1, rgb_out_);
  EncodeChunk(depth_.data(), 2 * pixels, 2, depth_out_);
  EncodeChunk(mask, 4 * pixels, 4, mask_out_);
  return {&rgb_out_, &depth_out_, &mask_out_};
}

EncodedImages ImageEncoder::Encode(const CameraSpec& camera, const std::uint8_t* rgb,
                                   const float* depth, const std::int32_t* mask) {
  Chunks chunks = EncodeInPlace(camera, rgb, depth, mask);
  EncodedImages e;
  e.width = camera.width;
  e.height = camera.height;
  e.compression_level = level_;
  e.rgb = *chunks.rgb;
  e.depth = *chunks.depth;
  e.mask = *chunks.mask;
  return e;
}

CameraFrame EncodeCameraFrame(const CameraSpec& camera, const CameraFrame& frame,
                              int compression_level) {
  CheckSizes(camera, frame);
  ImageEncoder encoder(compression_level);
  CameraFrame out;
  out.extrinsics = frame.extrinsics;
  out.encoded = encoder.Encode(camera, frame.rgb.data(), frame.depth.data(), frame.mask.data());
  return out;
}

CameraFrame DecodeCameraFrame(const CameraSpec& camera, const CameraFrame& frame) {
  if (!frame.encoded) return frame;
  const EncodedImages& e = *frame.encoded;
  if (e.width != camera.width || e.height != camera.height) {
    throw std::invalid_argument(fmt::format("camera '{}' is {}x{}, the encoded images {}x{}",
                                            camera.name, camera.width, camera.height, e.width,
                                            e.height));
  }
  const std::size_t pixels = static_cast<std::size_t>(e.width) * e.height;
  CameraFrame out;
  out.extrinsics = frame.extrinsics;
  out.rgb.resize(3 * pixels);
  out.mask.resize(pixels);
  std::vector<std::uint16_t> depth(pixels);
  const std::string what = "encoded images of camera '" + camera.name + "'";
  DecodeChunk(e.rgb, e.compression_level, 1, 3 * pixels, out.rgb.data(), what + " (rgb)");
  DecodeChunk(e.depth, e.compression_level, 2, 2 * pixels,
              reinterpret_cast<std::uint8_t*>(depth.data()), what + " (depth)");
  DecodeChunk(e.mask, e.compression_level, 4, 4 * pixels,
              reinterpret_cast<std::uint8_t*>(out.mask.data()), what + " (mask)");
  out.depth.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) out.depth[i] = DecodeDepth(depth[i], camera.far);
  return out;
}

}  // namespace decobench::dataset
