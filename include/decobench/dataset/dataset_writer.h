// Writes a DeCoBench demonstration dataset atomically and resumably (docs/dataset.md).
//
// Layout under `out_dir`:
//   <task_id>/demo_<i>.hdf5   one self-contained dataset file per finished episode (staging)
//   <task_id>/.lock           flock()ed by every live writer of the task (shared; exclusive for
//                             clean-up and Finalize)
//   <task_id>.hdf5            the single merged file, built by Finalize()
// Every file is written under a temporary name ("<name>.<pid>-<n>.tmp"), closed, fsync'ed and
// renamed, so a file under a final name is always complete. A re-run skips episodes found in the
// staging folder or in a previous <task_id>.hdf5. Several processes may write episodes of the
// same task concurrently (e.g. one worker per episode range); only Finalize needs to be alone.
#pragma once

#include <decobench/dataset/episode.h>

#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace decobench::dataset {

// Default deflate level of image chunks: level 1 is 1.5-2x faster to write than 4 for ~10 % more
// bytes on rendered images (docs/dataset.md, "Performance").
inline constexpr int kDefaultCompressionLevel = 1;

struct WriterOptions {
  // Deflate level (0-9) for image datasets, always with the shuffle filter; 0 = uncompressed.
  int compression_level = kDefaultCompressionLevel;
  // fsync every file before renaming it (and its folder after): survives power loss.
  bool durable = true;
  // Called after a temporary file is complete and closed, just before it is renamed to its final
  // name (tests use it to observe or simulate an interruption; if it throws, the temporary file
  // stays behind as after a crash and the exception propagates).
  std::function<void(const std::filesystem::path& tmp, const std::filesystem::path& final_path)>
      before_commit;
};

// Writes the episodes of one task. One object is not thread-safe; several writers (threads or
// processes) may work on the same task and folder at once.
class DatasetWriter {
 public:
  // Prepares `out_dir` for task info.task_id: takes the shared lock, deletes leftover temporary
  // files when no other writer is alive, and indexes the finished episodes. Throws
  // std::invalid_argument for a bad `info`, and std::runtime_error naming the file when existing
  // episodes were written with a different layout (cameras, scene, rate, ...).
  DatasetWriter(const std::filesystem::path& out_dir, DatasetInfo info, WriterOptions options = {});
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;
  ~DatasetWriter();

  // The dataset's metadata.
  const DatasetInfo& info() const { return info_; }
  // The merged file that Finalize() writes: <out_dir>/<task_id>.hdf5.
  const std::filesystem::path& path() const { return final_path_; }
  // The folder of per-episode files: <out_dir>/<task_id>/.
  const std::filesystem::path& staging_dir() const { return staging_dir_; }
  // The per-episode file of episode `index`: <out_dir>/<task_id>/demo_<index>.hdf5.
  std::filesystem::path EpisodePath(int index) const;

  // Indices of the complete episodes (staging files plus episodes of an earlier merged file), as
  // of construction or the last Refresh(), plus the episodes this writer wrote since.
  std::set<int> FinishedEpisodes() const;
  // True when episode `index` is in FinishedEpisodes().
  bool IsFinished(int index) const;
  // Rescans the staging folder for episodes committed by other writers.
  void Refresh();

  // Validates the episode (std::invalid_argument naming the field) and commits it atomically to
  // its per-episode file, replacing an earlier version of the same index.
  void WriteEpisode(const Episode& episode);

  // Atomically (re)builds <out_dir>/<task_id>.hdf5 from all finished episodes in index order
  // (rescanning first). Throws std::runtime_error if another writer of the task is alive. With
  // remove_episode_files the per-episode files are deleted afterwards (the merged file then
  // serves as the record of finished episodes). Returns the merged file's path.
  std::filesystem::path Finalize(bool remove_episode_files = false);

 private:
  // Writes `build(tmp)` to a temporary file, then fsyncs and renames it to `final_path`.
  void Commit(const std::filesystem::path& final_path,
              const std::function<void(const std::filesystem::path&)>& build);
  // Tries to turn the shared lock into an exclusive one; on failure keeps (re-takes) the shared
  // lock and returns false.
  bool TryLockExclusive();
  // Turns the exclusive lock back into a shared one.
  void LockShared();
  // Deletes temporary files of dead writers (requires the exclusive lock).
  void RemoveLeftovers();
  // Indexes the merged file and the staging folder; `exclusive` allows setting corrupt files
  // aside.
  void Scan(bool exclusive);

  DatasetInfo info_;
  WriterOptions options_;
  std::filesystem::path out_dir_, staging_dir_, final_path_, lock_path_;
  int lock_fd_ = -1;
  std::string tmp_tag_;   // "<pid>-<n>", unique per writer object
  std::set<int> staged_;  // episodes with a valid staging file
  std::set<int> merged_;  // episodes of the existing merged file
};

// One episode of a merged file: demo_<index> of the dataset file `file`.
struct EpisodeSource {
  int index = 0;
  std::filesystem::path file;
};

// Writes a dataset file at `path` (not atomic) with `info`'s header and the episodes of
// `sources`, in the given order, copied as they are stored (no re-encoding); throws
// std::runtime_error naming the source file and group that cannot be read.
void WriteMergedFile(const std::filesystem::path& path, const DatasetInfo& info,
                     const std::vector<EpisodeSource>& sources);

// Joins dataset files of one task made by the shards of one run into `out_file` (atomically:
// written under a temporary name, fsynced, renamed), episodes in index order. Throws
// std::runtime_error naming the file when the inputs differ in layout, configuration or command,
// or share an episode index.
void MergeDatasetFiles(const std::vector<std::filesystem::path>& inputs,
                       const std::filesystem::path& out_file);

// Writes one self-contained dataset file holding only `episode` to `path` (not atomic; the
// writer uses it on temporary files). Validates like DatasetWriter::WriteEpisode.
void WriteEpisodeFile(const std::filesystem::path& path, const DatasetInfo& info,
                      const Episode& episode, int compression_level = kDefaultCompressionLevel);

}  // namespace decobench::dataset
