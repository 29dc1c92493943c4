// The keyframe rule (facts sheet §3) against keyframes computed by hand on small synthetic
// trajectories, and the gripper debouncing in front of it.
#include <decobench/decompose/keyframes.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::decompose {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

// Gripper states from a string of '1' (open) and '0' (closed).
std::vector<int> G(const std::string& s) {
  std::vector<int> g;
  for (char c : s) g.push_back(c == '1' ? 1 : 0);
  return g;
}

// Joint velocities: 1 rad/s on joint 0 where `moving` has 'm', zero where it has '.'.
std::vector<std::array<double, 7>> V(const std::string& moving) {
  std::vector<std::array<double, 7>> v;
  for (char c : moving) {
    std::array<double, 7> row{};
    row[0] = c == 'm' ? 1.0 : 0.0;
    v.push_back(row);
  }
  return v;
}

KeyframeOptions NoDebounce() {
  KeyframeOptions o;
  o.min_gripper_run = 0;
  return o;
}

TEST(KeyframeRuleTest, MovingArmOnlyTheLastFrame) {
  EXPECT_THAT(DiscoverKeyframes(G("111111"), V("mmmmmm")), ElementsAre(5));
}

TEST(KeyframeRuleTest, ArmAtRestStopsEveryFiveFrames) {
  // Frame 0 is stopped (buffer 0) but never a keyframe; the buffer (4) then blocks frames 1-4,
  // frame 5 stops again, frame 10 again; 11 (second to last) and 12 (last) are not stops but 12
  // is the last frame.
  EXPECT_THAT(DiscoverKeyframes(G("1111111111111"), V(".............")), ElementsAre(5, 10, 12));
}

TEST(KeyframeRuleTest, StopAfterAMove) {
  // Moving over 0-5, at rest from 6: stop at 6 (buffer 4 blocks 7-10), stop at 11; 12 is the
  // second to last frame, 13 the last.
  EXPECT_THAT(DiscoverKeyframes(G("11111111111111"), V("mmmmmm........")), ElementsAre(6, 11, 13));
}

TEST(KeyframeRuleTest, VelocityThresholdIsInclusiveAndConfigurable) {
  std::vector<std::array<double, 7>> v(10, std::array<double, 7>{});
  for (int i = 0; i < 5; ++i) v[i][3] = 0.5;
  for (int i = 5; i < 10; ++i) v[i][6] = -0.1;  // exactly at the default threshold
  EXPECT_THAT(DiscoverKeyframes(G("1111111111"), v), ElementsAre(5, 9));
  KeyframeOptions strict;
  strict.stop_velocity = 0.05;
  EXPECT_THAT(DiscoverKeyframes(G("1111111111"), v, strict), ElementsAre(9));
  KeyframeOptions loose;
  loose.stop_velocity = 0.6;
  loose.stop_buffer = 2;  // stops at 0, 3, 6; 8 is second to last, 9 last
  EXPECT_THAT(DiscoverKeyframes(G("1111111111"), v, loose), ElementsAre(3, 6, 9));
}

TEST(KeyframeRuleTest, GripperChangeIsAKeyframeAndSuppressesStopsAroundIt) {
  // Arm moving until 3, at rest after. Frame 4 would stop, but the gripper closes at 5: frames
  // 4..6 see a change within i-2..i+1, so the first stop after it is 7; then 12; 13 is second
  // to last and 14 the last.
  EXPECT_THAT(DiscoverKeyframes(G("111110000000000"), V("mmmm...........")), ElementsAre(5, 7, 12, 14));
}

TEST(KeyframeRuleTest, AdjacentLastKeyframesKeepOnlyTheLast) {
  // The gripper opens at the second to last frame 5 and the last frame 6 is a keyframe: 5 goes.
  EXPECT_THAT(DiscoverKeyframes(G("0000011"), V("mmmmmmm")), ElementsAre(6));
  // Not adjacent: both stay.
  EXPECT_THAT(DiscoverKeyframes(G("0000111"), V("mmmmmmm")), ElementsAre(4, 6));
}

TEST(KeyframeRuleTest, FullInteractionOnAMovingArm) {
  // open until 3, closed 4-9, open from 10; the arm always moves: the two changes and the end.
  EXPECT_THAT(DiscoverKeyframes(G("1111000000111111"), V("mmmmmmmmmmmmmmmm")), ElementsAre(4, 10, 15));
}

TEST(KeyframeRuleTest, LengthMismatchIsAnError) {
  EXPECT_THROW(DiscoverKeyframes(G("111"), V("mm")), std::invalid_argument);
}

TEST(KeyframeRuleTest, EmptyAndSingleFrameTrajectories) {
  EXPECT_THAT(DiscoverKeyframes(G(""), V("")), IsEmpty());
  EXPECT_THAT(DiscoverKeyframes(G("1"), V(".")), IsEmpty());  // frame 0 is never a keyframe
  EXPECT_THAT(DiscoverKeyframes(G("11"), V("..")), ElementsAre(1));
}

TEST(DebounceGripperTest, RemovesInteriorRunsShorterThanTheMinimum) {
  EXPECT_EQ(DebounceGripper(G("1111001111"), 4), G("1111111111"));
  EXPECT_EQ(DebounceGripper(G("0000110000"), 4), G("0000000000"));
  // A run as long as the minimum is real.
  EXPECT_EQ(DebounceGripper(G("1111000011"), 4), G("1111000011"));
  // Runs at the start and the end are kept, however short: they are real changes.
  EXPECT_EQ(DebounceGripper(G("0111111100"), 4), G("0111111100"));
  // Disabled.
  EXPECT_EQ(DebounceGripper(G("1101"), 0), G("1101"));
}

TEST(DebounceGripperTest, FlickerInsideAClosedPhaseKeepsThePhase) {
  // Closed 4-13 with a one-frame opening at 8: one closed phase remains.
  EXPECT_EQ(DebounceGripper(G("11110000100000111"), 4), G("11110000000000111"));
}

TEST(DebounceGripperTest, FlickerLeavesNoKeyframesWhenDebounced) {
  const auto g = G("111111011111111");
  const auto v = V("mmmmmmmmmmmmmmm");
  // The raw rule makes a keyframe at each change of the one-frame flicker ...
  EXPECT_THAT(DiscoverKeyframes(g, v, NoDebounce()), ElementsAre(6, 7, 14));
  // ... the debounced signal has none.
  EXPECT_THAT(DiscoverKeyframes(DebounceGripper(g, 4), v), ElementsAre(14));
}

TEST(DiscoverKeyframesTest, EpisodeOverloadUsesTheDebouncedSignal) {
  dataset::Episode episode;
  const auto g = G("1111110111110000000011111");
  for (size_t i = 0; i < g.size(); ++i) {
    dataset::Frame f;
    f.gripper_open = g[i];
    f.joint_velocities[2] = 0.5;  // moving throughout
    episode.frames.push_back(f);
  }
  EXPECT_EQ(GripperSignal(episode), G("1111111111110000000011111"));
  EXPECT_THAT(DiscoverKeyframes(episode), ElementsAre(12, 20, 24));
}

}  // namespace
}  // namespace decobench::decompose
