// Deterministic synthetic datasets for tests and I/O benchmarks (no simulator needed).
#pragma once

#include <decobench/dataset/episode.h>

#include <cstdint>
#include <string>

namespace decobench::dataset {

// A DatasetInfo with `num_cameras` cameras ("front", "left_shoulder", "right_shoulder", "wrist",
// then "cam<i>") of width x height pixels, 20 Hz control.
DatasetInfo SyntheticInfo(const std::string& task_id, int num_cameras, int width, int height,
                          bool images_at_keyframes_only = false);

// A valid episode for `info`: `num_frames` frames, `num_keyframes` evenly spaced keyframes (the
// last at the final frame), two skills, a state of `state_size` values. Images look like renders
// (smooth gradients, a few moving boxes, mild noise, depth at the stored millimetre precision with
// some pixels at `far`) so compression figures are meaningful and round trips exact; with
// info.images_at_keyframes_only they are present at frame 0 and at every keyframe only. The
// same arguments always give the same episode.
Episode SyntheticEpisode(const DatasetInfo& info, int index, int num_frames = 20,
                         int num_keyframes = 4, int state_size = 40);

}  // namespace decobench::dataset
