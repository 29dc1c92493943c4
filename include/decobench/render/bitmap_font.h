// A small 5 x 7 bitmap font compiled into the code (printable ASCII), for text drawn into RGB
// images such as the overlays of rollout videos: no font files, no FreeType.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace decobench::render {

inline constexpr int kGlyphWidth = 5;  // pixels of a glyph's bitmap, before scaling
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6;  // horizontal distance between characters (1 px gap)
inline constexpr int kLineHeight = 9;    // vertical distance between lines of text

// An RGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

// The bitmap of `c`: one byte per row, top row first, bit 4 = leftmost pixel. Characters outside
// printable ASCII (32-126) get the glyph of '?'.
const std::array<std::uint8_t, kGlyphHeight>& Glyph(char c);

// Width in pixels of `text` drawn at `scale` (each font pixel a scale x scale block).
int TextWidth(std::string_view text, int scale = 1);

// Draws `text` into the RGB image `rgb` (width x height x 3, row 0 at the top) with its top-left
// corner at (x, y); pixels outside the image are clipped. Returns the x after the last character.
int DrawText(std::vector<std::uint8_t>& rgb, int width, int height, int x, int y,
             std::string_view text, Rgb color, int scale = 1);

// Fills the rectangle [x, x + w) x [y, y + h) of an RGB image with `color` (clipped).
void FillRect(std::vector<std::uint8_t>& rgb, int width, int height, int x, int y, int w, int h,
              Rgb color);

// Breaks `text` at spaces into lines of at most `max_chars` characters (a longer word is cut),
// at most `max_lines` of them; when text is left over the last line ends with "...".
std::vector<std::string> WrapText(std::string_view text, int max_chars, int max_lines);

}  // namespace decobench::render
