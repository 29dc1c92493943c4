// Reads a DeCoBench demonstration file (docs/dataset.md): the finalized <task_id>.hdf5 or one
// per-episode file of a writer's staging folder.
#pragma once

#include <decobench/dataset/episode.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

namespace decobench::dataset {

// Read-only access to one dataset file. Errors are std::runtime_error (h5::Error) whose message
// starts with the file name and the HDF5 path, e.g. "x.hdf5: /data/demo_3/obs/front_rgb: missing".
// Not safe for concurrent use of one reader from several threads.
class DatasetReader {
 public:
  // Opens `path` and reads the file attributes and camera list; throws if it is not a dataset.
  explicit DatasetReader(const std::filesystem::path& path);
  DatasetReader(DatasetReader&&) noexcept;
  DatasetReader& operator=(DatasetReader&&) noexcept;
  ~DatasetReader();

  // The file this reader has open.
  const std::filesystem::path& path() const;
  // The dataset-wide metadata (task, scene, cameras, rate, ...).
  const DatasetInfo& info() const;
  // The number of episodes (demo_<i> groups under /data).
  int NumEpisodes() const;
  // The episode indices present, in increasing order (they need not be contiguous).
  const std::vector<int>& EpisodeIndices() const;
  // True when episode `index` is present.
  bool HasEpisode(int index) const;
  // The number of frames of episode `index` (its num_samples attribute) without reading data.
  std::int64_t NumFrames(int index) const;
  // The `total` attribute of /data (sum of num_samples).
  std::int64_t TotalFrames() const;
  // Reads episode `index`; with_images = false leaves every Frame::cameras empty (fast).
  // Throws std::out_of_range naming the file when the episode does not exist.
  Episode ReadEpisode(int index, bool with_images = true) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace decobench::dataset
