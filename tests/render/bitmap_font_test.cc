// The compiled-in 5 x 7 font: known strings become the expected pixels, clipped at the borders.
#include <decobench/render/bitmap_font.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace decobench::render {
namespace {

// The image as rows of '#' (lit) and '.' (background) for easy comparison.
std::vector<std::string> Rows(const std::vector<std::uint8_t>& rgb, int width, int height) {
  std::vector<std::string> rows;
  for (int y = 0; y < height; ++y) {
    std::string row;
    for (int x = 0; x < width; ++x) row += rgb[(y * width + x) * 3] ? '#' : '.';
    rows.push_back(row);
  }
  return rows;
}

TEST(BitmapFontTest, DrawsAKnownStringPixelForPixel) {
  const int width = TextWidth("Hi1"), height = kGlyphHeight;
  EXPECT_EQ(width, 17);  // three 5-pixel glyphs with two 1-pixel gaps
  std::vector<std::uint8_t> rgb(width * height * 3, 0);
  EXPECT_EQ(DrawText(rgb, width, height, 0, 0, "Hi1", {255, 128, 7}), 18);
  const std::vector<std::string> expected = {
      "#...#...#.....#..",  //
      "#...#........##..",  //
      "#...#..##.....#..",  //
      "#####...#.....#..",  //
      "#...#...#.....#..",  //
      "#...#...#.....#..",  //
      "#...#..###...###.",
  };
  EXPECT_EQ(Rows(rgb, width, height), expected);
  // The colour is the one given, in RGB order.
  EXPECT_EQ(rgb[0], 255);
  EXPECT_EQ(rgb[1], 128);
  EXPECT_EQ(rgb[2], 7);
}

TEST(BitmapFontTest, ScalesClipsAndReplacesUnknownCharacters) {
  // Scale 2: every font pixel is a 2 x 2 block; '-' is the middle row lit across.
  std::vector<std::uint8_t> rgb(10 * 14 * 3, 0);
  DrawText(rgb, 10, 14, 0, 0, "-", {255, 255, 255}, 2);
  const std::vector<std::string> rows = Rows(rgb, 10, 14);
  for (int y = 0; y < 14; ++y) EXPECT_EQ(rows[y], std::string(10, y / 2 == 3 ? '#' : '.')) << y;
  // Drawn partly outside the image: no write outside it, the visible part is drawn.
  std::vector<std::uint8_t> small(3 * 3 * 3, 0);
  DrawText(small, 3, 3, -2, -3, "#", {255, 255, 255});
  EXPECT_EQ(Rows(small, 3, 3), (std::vector<std::string>{".#.", "###", ".#."}));
  // Outside printable ASCII: the glyph of '?'.
  EXPECT_EQ(Glyph('\t'), Glyph('?'));
  EXPECT_EQ(Glyph('\xe9'), Glyph('?'));
  EXPECT_NE(Glyph('a'), Glyph('?'));
}

TEST(BitmapFontTest, WrapsAtSpacesAndMarksCutText) {
  EXPECT_EQ(WrapText("put the block in the top drawer", 12, 3),
            (std::vector<std::string>{"put the", "block in the", "top drawer"}));
  EXPECT_EQ(WrapText("put the block in the top drawer", 12, 2),
            (std::vector<std::string>{"put the", "block in..."}));
  EXPECT_EQ(WrapText("abcdefghij", 4, 5), (std::vector<std::string>{"abcd", "efgh", "ij"}));
  EXPECT_TRUE(WrapText("", 10, 2).empty());
}

}  // namespace
}  // namespace decobench::render
