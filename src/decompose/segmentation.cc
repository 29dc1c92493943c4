#include <decobench/decompose/segmentation.h>

#include <fmt/format.h>

#include <stdexcept>

namespace decobench::decompose {

const char* GranularityName(Granularity granularity) {
  return granularity == Granularity::kFull ? "full" : "half";
}

Granularity ParseGranularity(const std::string& text) {
  if (text == "full") return Granularity::kFull;
  if (text == "half") return Granularity::kHalf;
  throw std::invalid_argument(fmt::format("granularity '{}': expected full or half", text));
}

std::vector<GripperChange> GripperChanges(const std::vector<int>& gripper_open) {
  std::vector<GripperChange> changes;
  for (size_t i = 1; i < gripper_open.size(); ++i) {
    if ((gripper_open[i] != 0) != (gripper_open[i - 1] != 0)) {
      changes.push_back({static_cast<int>(i), gripper_open[i] == 0});
    }
  }
  return changes;
}

namespace {

Segment MakeSegment(int first, int last, const std::vector<int>& keyframes) {
  Segment s;
  s.first_frame = first;
  s.last_frame = last;
  for (int k : keyframes) {
    if (k > first && k <= last) s.keyframes.push_back(k);
  }
  // The boundary is always a keyframe (a gripper change or the last frame); keep it even if a
  // caller passed keyframes without it.
  if (s.keyframes.empty() || s.keyframes.back() != last) s.keyframes.push_back(last);
  return s;
}

}  // namespace

Segmentation SegmentInteractions(const std::vector<int>& gripper_open, const std::vector<int>& keyframes,
                                 Granularity granularity) {
  const int n = static_cast<int>(gripper_open.size());
  if (n == 0) throw std::invalid_argument("segmentation: the demonstration has no frames");
  for (size_t i = 0; i < keyframes.size(); ++i) {
    if (keyframes[i] <= 0 || keyframes[i] >= n || (i > 0 && keyframes[i] <= keyframes[i - 1])) {
      throw std::invalid_argument(fmt::format(
          "segmentation: keyframe {} (frame {}) is not increasing within (0, {})", i, keyframes[i], n));
    }
  }
  Segmentation out;
  const std::vector<GripperChange> changes = GripperChanges(gripper_open);
  out.cycles = static_cast<int>(changes.size());
  if (changes.empty()) {
    out.problems.push_back(gripper_open[0] ? "the gripper never closes: no interaction"
                                           : "the gripper never opens: no interaction");
    return out;
  }

  if (granularity == Granularity::kHalf) {
    int first = 0;
    for (size_t c = 0; c < changes.size(); ++c) {
      const int last = c + 1 == changes.size() ? n - 1 : changes[c].frame;
      Segment s = MakeSegment(first, last, keyframes);
      s.cycles = 1;
      s.half = changes[c].closes ? 0 : 1;
      if (changes[c].closes) {
        s.close_frame = changes[c].frame;
      } else {
        s.open_frame = changes[c].frame;
        // The closing this opening completes starts the segment (none when it starts closed).
        s.close_frame = c > 0 ? changes[c - 1].frame : -1;
      }
      s.index = static_cast<int>(out.segments.size());
      out.segments.push_back(std::move(s));
      first = changes[c].frame;
    }
    return out;
  }

  // Full: pair each closing with the reopening after it.
  size_t c = 0;
  int first = 0;
  if (!changes[0].closes) {
    out.problems.push_back(
        fmt::format("starts closed: the opening at frame {} completes no interaction", changes[0].frame));
    first = changes[0].frame;
    c = 1;
  }
  for (; c + 1 < changes.size(); c += 2) {
    const bool last_pair = c + 2 == changes.size();
    const int last = last_pair ? n - 1 : changes[c + 1].frame;
    Segment s = MakeSegment(first, last, keyframes);
    s.cycles = 2;
    s.close_frame = changes[c].frame;
    s.open_frame = changes[c + 1].frame;
    s.index = static_cast<int>(out.segments.size());
    out.segments.push_back(std::move(s));
    first = changes[c + 1].frame;
  }
  if (c < changes.size()) {
    out.problems.push_back(
        fmt::format("ends closed: the interaction that closes at frame {} is incomplete", changes[c].frame));
  }
  return out;
}

}  // namespace decobench::decompose
