// The exception type raised by the off-screen renderer, PNG I/O and the depth codecs.
#pragma once

#include <stdexcept>

namespace decobench::render {

// Raised for any rendering, image I/O or image-format error; the message names the culprit
// (camera, file path, size).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace decobench::render
