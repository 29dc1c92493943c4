#include <decobench/provenance/output_lock.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace decobench::provenance {

OutputLock::OutputLock(const std::filesystem::path& folder, const std::string& what)
    : path_(folder / kLockFileName) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot create the output folder {}: {}", folder.string(), ec.message()));
  }
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(
        fmt::format("cannot open the lock file {}: {}", path_.string(), std::strerror(errno)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char holder[64] = {0};
    const ssize_t n = ::pread(fd_, holder, sizeof(holder) - 1, 0);
    std::string who = n > 0 ? std::string(holder, n) : std::string();
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw std::runtime_error(fmt::format(
          "{}: another run is writing into {} ({}); wait for it to finish, or give this run "
          "another output folder (--out)",
          what, folder.string(), who.empty() ? "lock held" : "held by " + who));
    }
    throw std::runtime_error(fmt::format("cannot lock {}: {}", path_.string(), std::strerror(err)));
  }
  // Who holds it, for the message of a run that finds it taken (the lock itself is the flock).
  const std::string me = fmt::format("{} pid {}\n", what, ::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t ignored = ::pwrite(fd_, me.data(), me.size(), 0);
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void OutputLock::CloseInChild() {
  if (fd_ >= 0) ::close(fd_);  // close only: LOCK_UN would release the parent's lock too
  fd_ = -1;
}

}  // namespace decobench::provenance
