// Keyframe discovery on a recorded demonstration, with the rule PerAct, RVT and C2F-ARM learners
// share (facts sheet §3): a frame is a keyframe when the binary gripper state changes there, when
// it is the last frame, or when the arm has stopped (every joint velocity near zero, the stop
// buffer run out, the gripper steady around it). docs/decomposition.md states the rule exactly.
#pragma once

#include <decobench/dataset/episode.h>

#include <array>
#include <vector>

namespace decobench::decompose {

struct KeyframeOptions {
  // The arm counts as stopped when every joint velocity is within this of zero (rad/s).
  double stop_velocity = 0.1;
  // Frames after a stop during which no further stop is detected (the buffer is set to this
  // value at a stop and counts down by one per frame).
  int stop_buffer = 4;
  // Runs of the binary gripper state shorter than this many frames, between two runs of the
  // other state, are treated as sensor flicker and removed before discovery and segmentation
  // (see DebounceGripper); 0 or 1 disables it.
  int min_gripper_run = 4;
};

// The binary gripper signal with interior runs shorter than `min_run` frames flipped to the state
// around them (a run at the very start or end is kept: it is a real change or the final state).
std::vector<int> DebounceGripper(const std::vector<int>& gripper_open, int min_run);

// Keyframe indices (increasing, all > 0) of a trajectory given its binary gripper state (1 open)
// and joint velocities, one entry per frame, with the rule exactly as written (no debouncing).
// Throws std::invalid_argument when the two sequences differ in length.
std::vector<int> DiscoverKeyframes(const std::vector<int>& gripper_open,
                                   const std::vector<std::array<double, 7>>& joint_velocities,
                                   const KeyframeOptions& options = {});

// The episode's binary gripper signal, debounced with options.min_gripper_run.
std::vector<int> GripperSignal(const dataset::Episode& episode, const KeyframeOptions& options = {});

// Keyframes of a recorded episode: DiscoverKeyframes on its debounced gripper signal and joint
// velocities.
std::vector<int> DiscoverKeyframes(const dataset::Episode& episode, const KeyframeOptions& options = {});

}  // namespace decobench::decompose
