// The stored form of camera images (docs/dataset.md, format 2): depth as uint16 millimetres, every
// image one HDF5 chunk, shuffled and deflated. DatasetWriter encodes raw frames with it, and a
// recorder can encode while recording so that only compressed bytes are kept in memory; both give
// the same file bytes.
#pragma once

#include <decobench/dataset/episode.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace decobench::dataset {

// Metres per stored depth unit (format 2).
inline constexpr double kDepthScale = 0.001;
// Stored depth value of pixels that show no surface within the far plane.
inline constexpr std::uint16_t kNoDepth = 0;

// Metric depth to its stored value: kNoDepth when `depth` >= float(`far`) (or NaN), else
// round(depth / kDepthScale) clamped to [1, 65535] (depths beyond 65.535 m saturate).
std::uint16_t EncodeDepth(float depth, double far);
// Stored value to metres: `far` for kNoDepth, value * kDepthScale otherwise.
float DecodeDepth(std::uint16_t value, double far);
// The depth a reader gets back for `depth` (EncodeDepth then DecodeDepth).
inline float QuantizeDepth(float depth, double far) { return DecodeDepth(EncodeDepth(depth, far), far); }

// Turns images into stored chunks, reusing its buffers between calls. Not thread-safe; use one per
// thread.
class ImageEncoder {
 public:
  // `compression_level` 0-9 (0: stored unfiltered); std::invalid_argument otherwise.
  explicit ImageEncoder(int compression_level);
  ImageEncoder(const ImageEncoder&) = delete;
  ImageEncoder& operator=(const ImageEncoder&) = delete;
  ~ImageEncoder();

  int compression_level() const { return level_; }
  // Encodes one camera's images (rgb: H*W*3 bytes, depth: H*W metres, mask: H*W geom ids).
  EncodedImages Encode(const CameraSpec& camera, const std::uint8_t* rgb, const float* depth,
                       const std::int32_t* mask);
  // The stored chunks of each image, valid until the next call (no allocation once warm).
  struct Chunks {
    const std::vector<std::uint8_t>* rgb;
    const std::vector<std::uint8_t>* depth;
    const std::vector<std::uint8_t>* mask;
  };
  Chunks EncodeInPlace(const CameraSpec& camera, const std::uint8_t* rgb, const float* depth,
                       const std::int32_t* mask);

 private:
  // Shuffles `bytes` bytes of elements of `element_size` bytes, then deflates them into `out`.
  void EncodeChunk(const void* data, std::size_t bytes, std::size_t element_size,
                   std::vector<std::uint8_t>& out);

  struct Deflater;
  int level_;
  std::unique_ptr<Deflater> deflater_;
  std::vector<std::uint16_t> depth_;
  std::vector<std::uint8_t> shuffled_;
  std::vector<std::uint8_t> rgb_out_, depth_out_, mask_out_;
};

// `frame`'s images encoded for `camera` (result: rgb/depth/mask empty, `encoded` set; extrinsics
// copied). Throws std::invalid_argument when the image sizes do not match the camera.
CameraFrame EncodeCameraFrame(const CameraSpec& camera, const CameraFrame& frame,
                              int compression_level);
// The raw images of an encoded frame (depth quantized to millimetres); a raw frame is returned
// as it is. Throws std::runtime_error for corrupt chunks.
CameraFrame DecodeCameraFrame(const CameraSpec& camera, const CameraFrame& frame);

}  // namespace decobench::dataset
