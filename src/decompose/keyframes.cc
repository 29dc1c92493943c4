#include <decobench/decompose/keyframes.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace decobench::decompose {

std::vector<int> DebounceGripper(const std::vector<int>& gripper_open, int min_run) {
  std::vector<int> out = gripper_open;
  if (min_run <= 1) return out;
  // Repeatedly flip the shortest interior run below min_run: flipping merges it with both
  // neighbours, so shortest-first never lets a flicker split a real phase.
  while (true) {
    struct Run {
      int begin, end;
    };
    std::vector<Run> runs;
    for (int i = 0, n = static_cast<int>(out.size()); i < n;) {
      int j = i;
      while (j < n && out[j] == out[i]) ++j;
      runs.push_back({i, j});
      i = j;
    }
    int shortest = -1;
    for (int r = 1; r + 1 < static_cast<int>(runs.size()); ++r) {
      const int len = runs[r].end - runs[r].begin;
      if (len < min_run && (shortest < 0 || len < runs[shortest].end - runs[shortest].begin)) {
        shortest = r;
      }
    }
    if (shortest < 0) return out;
    for (int i = runs[shortest].begin; i < runs[shortest].end; ++i) out[i] = 1 - out[i];
  }
}

std::vector<int> DiscoverKeyframes(const std::vector<int>& gripper_open,
                                   const std::vector<std::array<double, 7>>& joint_velocities,
                                   const KeyframeOptions& options) {
  const int n = static_cast<int>(gripper_open.size());
  if (joint_velocities.size() != gripper_open.size()) {
    throw std::invalid_argument(fmt::format(
        "keyframe discovery: {} gripper states but {} joint-velocity rows", n, joint_velocities.size()));
  }
  // Frames before the first are clamped to frame 0 (the rule looks back two frames).
  auto g = [&](int i) { return gripper_open[std::max(0, i)]; };
  auto stopped_at = [&](int i, int buffer) {
    if (buffer > 0) return false;
    if (i >= n - 2) return false;  // neither the last nor the second-to-last frame
    const bool steady = g(i) == g(i + 1) && g(i) == g(i - 1) && g(i - 2) == g(i - 1);
    if (!steady) return false;
    return std::all_of(joint_velocities[i].begin(), joint_velocities[i].end(),
                       [&](double v) { return std::abs(v) <= options.stop_velocity; });
  };
  std::vector<int> keyframes;
  int buffer = 0;
  for (int i = 0; i < n; ++i) {
    const bool stopped = stopped_at(i, buffer);
    buffer = stopped ? options.stop_buffer : buffer - 1;
    const bool changed = i > 0 && gripper_open[i] != gripper_open[i - 1];
    if (i > 0 && (changed || i == n - 1 || stopped)) keyframes.push_back(i);
  }
  // Two adjacent keyframes at the end: the earlier one is redundant.
  if (keyframes.size() > 1 && keyframes[keyframes.size() - 2] == keyframes.back() - 1) {
    keyframes.erase(keyframes.end() - 2);
  }
  return keyframes;
}

std::vector<int> GripperSignal(const dataset::Episode& episode, const KeyframeOptions& options) {
  std::vector<int> g;
  g.reserve(episode.frames.size());
  for (const dataset::Frame& f : episode.frames) g.push_back(f.gripper_open);
  return DebounceGripper(g, options.min_gripper_run);
}

std::vector<int> DiscoverKeyframes(const dataset::Episode& episode, const KeyframeOptions& options) {
  std::vector<std::array<double, 7>> v;
  v.reserve(episode.frames.size());
  for (const dataset::Frame& f : episode.frames) v.push_back(f.joint_velocities);
  return DiscoverKeyframes(GripperSignal(episode, options), v, options);
}

}  // namespace decobench::decompose
