// Interaction segmentation on synthetic gripper signals: never closes, ends closed, flicker
// shorter than the stop buffer, two cycles back to back, a single half interaction.
#include <decobench/decompose/keyframes.h>
#include <decobench/decompose/segmentation.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::decompose {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::vector<int> G(const std::string& s) {
  std::vector<int> g;
  for (char c : s) g.push_back(c == '1' ? 1 : 0);
  return g;
}

// Keyframes of a signal on an arm that always moves: its changes and the last frame.
std::vector<int> Moving(const std::vector<int>& g) {
  return DiscoverKeyframes(g, std::vector<std::array<double, 7>>(g.size(), {1, 0, 0, 0, 0, 0, 0}));
}

Segmentation Split(const std::string& s, Granularity granularity, int min_run = 4) {
  const std::vector<int> g = DebounceGripper(G(s), min_run);
  return SegmentInteractions(g, Moving(g), granularity);
}

TEST(GranularityTest, ParsesAndNames) {
  EXPECT_EQ(ParseGranularity("full"), Granularity::kFull);
  EXPECT_EQ(ParseGranularity("half"), Granularity::kHalf);
  EXPECT_STREQ(GranularityName(Granularity::kHalf), "half");
  try {
    ParseGranularity("quarter");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("quarter"));
    EXPECT_THAT(e.what(), HasSubstr("full or half"));
  }
}

TEST(GripperChangesTest, ListsEachChangeWithItsDirection) {
  const auto c = GripperChanges(G("1100111"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].frame, 2);
  EXPECT_TRUE(c[0].closes);
  EXPECT_EQ(c[1].frame, 4);
  EXPECT_FALSE(c[1].closes);
}

TEST(SegmentationTest, NeverClosesGivesNoSegmentAndSaysSo) {
  for (Granularity g : {Granularity::kFull, Granularity::kHalf}) {
    const Segmentation s = Split("1111111111", g);
    EXPECT_THAT(s.segments, IsEmpty());
    EXPECT_EQ(s.cycles, 0);
    ASSERT_EQ(s.problems.size(), 1u);
    EXPECT_THAT(s.problems[0], HasSubstr("never closes"));
  }
}

TEST(SegmentationTest, OneFullInteraction) {
  //          0123456789012345
  const auto s = Split("1111000000111111", Granularity::kFull);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_THAT(s.problems, IsEmpty());
  EXPECT_EQ(s.cycles, 2);
  const Segment& seg = s.segments[0];
  EXPECT_EQ(seg.first_frame, 0);
  EXPECT_EQ(seg.last_frame, 15);  // the retreat after the release belongs to it
  EXPECT_EQ(seg.close_frame, 4);
  EXPECT_EQ(seg.open_frame, 10);
  EXPECT_EQ(seg.cycles, 2);
  EXPECT_EQ(seg.half, -1);
  EXPECT_THAT(seg.keyframes, ElementsAre(4, 10, 15));
}

TEST(SegmentationTest, EndsClosedLeavesTheLastInteractionOut) {
  //                    0         1         2
  //                    012345678901234567890123
  const auto full = Split("111100000011111100000000", Granularity::kFull);
  ASSERT_EQ(full.segments.size(), 1u);
  EXPECT_EQ(full.segments[0].first_frame, 0);
  EXPECT_EQ(full.segments[0].last_frame, 10);  // ends at its reopening: what follows is incomplete
  EXPECT_THAT(full.segments[0].keyframes, ElementsAre(4, 10));
  ASSERT_EQ(full.problems.size(), 1u);
  EXPECT_THAT(full.problems[0], HasSubstr("ends closed"));
  EXPECT_THAT(full.problems[0], HasSubstr("frame 16"));

  // At half granularity the trailing closing is a complete half interaction.
  const auto half = Split("111100000011111100000000", Granularity::kHalf);
  ASSERT_EQ(half.segments.size(), 3u);
  EXPECT_THAT(half.problems, IsEmpty());
  EXPECT_EQ(half.segments[2].half, 0);
  EXPECT_EQ(half.segments[2].first_frame, 10);
  EXPECT_EQ(half.segments[2].last_frame, 23);
  EXPECT_EQ(half.segments[2].close_frame, 16);
}

TEST(SegmentationTest, FlickerShorterThanTheStopBufferIsNotAnInteraction) {
  // A 2-frame closing at 5-6 (shorter than the 4-frame stop buffer), then a real interaction.
  //                       0         1         2
  //                       0123456789012345678901234
  const std::string signal = "1111100111110000000011111";
  const auto s = Split(signal, Granularity::kFull);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.segments[0].close_frame, 12);
  EXPECT_EQ(s.segments[0].open_frame, 20);
  EXPECT_THAT(s.segments[0].keyframes, ElementsAre(12, 20, 24));
  // Without debouncing the flicker counts as an interaction of its own.
  const auto raw = Split(signal, Granularity::kFull, 0);
  ASSERT_EQ(raw.segments.size(), 2u);
  EXPECT_EQ(raw.segments[0].close_frame, 5);
  EXPECT_EQ(raw.segments[0].open_frame, 7);
}

TEST(SegmentationTest, TwoCyclesBackToBack) {
  // Two full interactions with no free motion between them: the second starts where the first
  // reopens.
  //                    0         1         2
  //                    0123456789012345678901
  const std::string signal = "1100001111000011111111";
  const auto full = Split(signal, Granularity::kFull);
  ASSERT_EQ(full.segments.size(), 2u);
  EXPECT_EQ(full.cycles, 4);
  EXPECT_EQ(full.segments[0].first_frame, 0);
  EXPECT_EQ(full.segments[0].last_frame, 6);
  EXPECT_THAT(full.segments[0].keyframes, ElementsAre(2, 6));
  EXPECT_EQ(full.segments[1].first_frame, 6);
  EXPECT_EQ(full.segments[1].last_frame, 21);
  EXPECT_THAT(full.segments[1].keyframes, ElementsAre(10, 14, 21));

  const auto half = Split(signal, Granularity::kHalf);
  ASSERT_EQ(half.segments.size(), 4u);
  const int bounds[4][2] = {{0, 2}, {2, 6}, {6, 10}, {10, 21}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(half.segments[i].first_frame, bounds[i][0]) << i;
    EXPECT_EQ(half.segments[i].last_frame, bounds[i][1]) << i;
    EXPECT_EQ(half.segments[i].half, i % 2) << i;
    EXPECT_EQ(half.segments[i].cycles, 1) << i;
    EXPECT_EQ(half.segments[i].index, i);
  }
  EXPECT_EQ(half.segments[1].close_frame, 2);  // an opening half knows the closing it follows
  EXPECT_EQ(half.segments[1].open_frame, 6);
}

TEST(SegmentationTest, SingleHalfInteraction) {
  // Open, then closed until the end: one closing half, no full interaction.
  const auto full = Split("1111100000", Granularity::kFull);
  EXPECT_THAT(full.segments, IsEmpty());
  ASSERT_EQ(full.problems.size(), 1u);
  EXPECT_THAT(full.problems[0], HasSubstr("ends closed"));
  const auto half = Split("1111100000", Granularity::kHalf);
  ASSERT_EQ(half.segments.size(), 1u);
  EXPECT_EQ(half.segments[0].half, 0);
  EXPECT_EQ(half.segments[0].first_frame, 0);
  EXPECT_EQ(half.segments[0].last_frame, 9);
  EXPECT_THAT(half.segments[0].keyframes, ElementsAre(5, 9));

  // Closed, then open: one opening half; at full granularity it starts closed.
  const auto opening = Split("0000011111", Granularity::kHalf);
  ASSERT_EQ(opening.segments.size(), 1u);
  EXPECT_EQ(opening.segments[0].half, 1);
  EXPECT_EQ(opening.segments[0].close_frame, -1);
  const auto opening_full = Split("0000011111", Granularity::kFull);
  EXPECT_THAT(opening_full.segments, IsEmpty());
  ASSERT_EQ(opening_full.problems.size(), 1u);
  EXPECT_THAT(opening_full.problems[0], HasSubstr("starts closed"));
}

TEST(SegmentationTest, StartsClosedThenAFullInteraction) {
  //                    0123456789012345
  const auto s = Split("0000111100001111", Granularity::kFull);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.segments[0].first_frame, 4);  // from the leading opening
  EXPECT_EQ(s.segments[0].close_frame, 8);
  EXPECT_EQ(s.segments[0].open_frame, 12);
  EXPECT_EQ(s.segments[0].last_frame, 15);
  ASSERT_EQ(s.problems.size(), 1u);
  EXPECT_THAT(s.problems[0], HasSubstr("starts closed"));
}

TEST(SegmentationTest, BadInputIsAnError) {
  EXPECT_THROW(SegmentInteractions({}, {}, Granularity::kFull), std::invalid_argument);
  EXPECT_THROW(SegmentInteractions(G("1100"), {3, 2}, Granularity::kFull), std::invalid_argument);
  EXPECT_THROW(SegmentInteractions(G("1100"), {4}, Granularity::kFull), std::invalid_argument);
}

}  // namespace
}  // namespace decobench::decompose
