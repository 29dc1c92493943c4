// Interaction segmentation: splits a demonstration at the changes of its binary gripper state.
// A cycle is one change; a full interaction is open → closed → open (two cycles), a half
// interaction one change. docs/decomposition.md states where segments begin and end.
#pragma once

#include <string>
#include <vector>

namespace decobench::decompose {

enum class Granularity { kFull, kHalf };

// "full" or "half".
const char* GranularityName(Granularity granularity);
// Parses "full" or "half"; throws std::invalid_argument naming the accepted values.
Granularity ParseGranularity(const std::string& text);

// One change of the binary gripper state.
struct GripperChange {
  int frame = 0;        // first frame with the new state
  bool closes = false;  // open → closed (else closed → open)
};

// The changes of a binary gripper signal (1 = open), in frame order.
std::vector<GripperChange> GripperChanges(const std::vector<int>& gripper_open);

// One segment of a demonstration: frames [first_frame, last_frame] (inclusive, indices into the
// source episode). Consecutive segments share their boundary frame: a segment ends on the
// keyframe of the gripper change that completes it and the next one starts from that state.
struct Segment {
  int index = 0;  // position among the episode's segments
  int first_frame = 0;
  int last_frame = 0;
  // Discovered keyframes k with first_frame < k <= last_frame (source frame indices); the last
  // one is always last_frame.
  std::vector<int> keyframes;
  int cycles = 0;  // 2 for a full interaction, 1 for a half
  int half = -1;   // -1 full; 0 = the closing half (open → closed), 1 = the opening half
  // Frame of the open → closed change of the interaction (an opening half starts at it; -1 if
  // the demonstration starts closed) and of the closed → open change (-1 for a closing half).
  int close_frame = -1;
  int open_frame = -1;
};

struct Segmentation {
  std::vector<Segment> segments;
  int cycles = 0;  // gripper changes in the whole demonstration
  // Parts of the signal that form no segment at this granularity, e.g. "the gripper never
  // closes", "ends closed: the interaction that closes at frame 120 is incomplete".
  std::vector<std::string> problems;
};

// Splits a demonstration with `num_frames` frames, its (debounced) gripper signal and its
// discovered keyframes (increasing) into segments of the given granularity.
//
// full: every open → closed change followed by a closed → open change is one segment; the first
//   segment starts at frame 0, each later one at the previous segment's reopening frame, and the
//   last complete one runs to the last frame (its retreat) unless an incomplete interaction
//   follows it. A leading closed → open change (the demonstration starts closed) and a trailing
//   open → closed change without reopening (it ends closed) are reported as problems.
// half: every change ends one segment; the first starts at frame 0, each later one at the
//   previous change, and the last runs to the last frame.
// Throws std::invalid_argument when the signal length differs from num_frames or the keyframes
// are out of range.
Segmentation SegmentInteractions(const std::vector<int>& gripper_open, const std::vector<int>& keyframes,
                                 Granularity granularity);

}  // namespace decobench::decompose
