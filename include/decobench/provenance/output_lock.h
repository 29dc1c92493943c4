// An advisory lock on an output folder, so that two runs never write into the same folder at
// once. flock(2) on <folder>/.decobench.lock: the kernel releases it when the holding process
// exits or is killed, so a crashed run never leaves a stale lock behind.
#pragma once

#include <filesystem>
#include <string>

namespace decobench::provenance {

class OutputLock {
 public:
  // Creates `folder` when absent and takes the lock without waiting; throws std::runtime_error
  // naming the folder (and the pid recorded by the holder) when another run holds it. `what`
  // names this run in that message ("decobench eval").
  OutputLock(const std::filesystem::path& folder, const std::string& what);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  // Closes this process's descriptor without unlocking the others: a forked worker calls it so
  // that the lock ends with the process that took it.
  void CloseInChild();
  // The lock file.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// The name of the lock file inside a locked folder.
inline constexpr const char* kLockFileName = ".decobench.lock";

}  // namespace decobench::provenance
