#include <decobench/parallel/worker_pool.h>

#include <fmt/format.h>
#include <poll.h>
#include <sys/wait.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>

namespace decobench::parallel {
namespace {

// Pipe protocol, one message per finished job: "R <job> <bytes>\n" followed by the bytes; a
// worker that fails sends "E <bytes>\n" and the exception text before it exits.
void WriteAll(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone; nothing left to tell
    done += static_cast<size_t>(n);
  }
}

int WorkerMain(const std::vector<int>& jobs, const WorkerBody& body, int fd) {
  try {
    if (body.setup) body.setup();
    for (int job : jobs) {
      const std::string result = body.run ? body.run(job) : std::string();
      WriteAll(fd, fmt::format("R {} {}\n", job, result.size()) + result);
      if (body.after_report) body.after_report(job);
    }
    if (body.finish) body.finish();
  } catch (const std::exception& e) {
    const std::string what = e.what();
    WriteAll(fd, fmt::format("E {}\n", what.size()) + what);
    return 1;
  }
  return 0;
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  std::vector<int> jobs;
  std::set<int> done;
  std::string pending, error;
};

// Takes every complete message off the front of `w.pending`.
void Drain(Worker& w, const std::function<void(int, const std::string&)>& on_result) {
  for (;;) {
    const size_t eol = w.pending.find('\n');
    if (eol == std::string::npos) return;
    char tag = 0;
    int job = 0;
    size_t size = 0;
    const std::string header = w.pending.substr(0, eol);
    if (std::sscanf(header.c_str(), "R %d %zu", &job, &size) == 2) {
      tag = 'R';
    } else if (std::sscanf(header.c_str(), "E %zu", &size) == 1) {
      tag = 'E';
    } else {
      throw std::runtime_error("a worker wrote an unreadable message: " + header.substr(0, 80));
    }
    if (w.pending.size() < eol + 1 + size) return;  // the rest is still on its way
    const std::string payload = w.pending.substr(eol + 1, size);
    w.pending.erase(0, eol + 1 + size);
    if (tag == 'E') {
      w.error = payload;
    } else {
      w.done.insert(job);
      on_result(job, payload);
    }
  }
}

void StopAll(std::vector<Worker>& workers) {
  for (Worker& w : workers) {
    if (w.pid > 0) ::kill(w.pid, SIGTERM);
  }
  for (Worker& w : workers) {
    if (w.pid > 0) ::waitpid(w.pid, nullptr, 0);
    if (w.fd >= 0) ::close(w.fd);
    w.pid = -1;
    w.fd = -1;
  }
}

std::optional<WorkerFailure> Reap(Worker& w, int index, int n) {
  int status = 0;
  while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && w.done.size() == w.jobs.size()) {
    return std::nullopt;
  }
  std::string why;
  if (WIFSIGNALED(status)) {
    why = fmt::format("was killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    why = fmt::format("exited with code {}", WEXITSTATUS(status));
  } else {
    why = "exited without finishing its jobs";
  }
  if (!w.error.empty()) why += ": " + w.error;
  WorkerFailure f;
  f.description = fmt::format("worker {} of {} (pid {}) {}", index, n, w.pid, why);
  for (int job : w.jobs) {
    if (!w.done.count(job)) f.unfinished.push_back(job);
  }
  return f;
}

}  // namespace

int ResolveWorkers(int requested, int jobs) {
  if (requested < 0) {
    throw std::invalid_argument(
        fmt::format("--workers {}: must be >= 0 (0 = one per core)", requested));
  }
  int n = requested;
  if (n == 0) n = static_cast<int>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
  return std::max(1, std::min(n, jobs));
}

std::vector<WorkerFailure> RunInWorkers(
    const std::vector<int>& jobs, int n, const WorkerBody& body,
    const std::function<void(int, const std::string&)>& on_result) {
  if (jobs.empty()) return {};
  if (n <= 1) {  // in this process: exceptions propagate to the caller
    if (body.setup) body.setup();
    for (int job : jobs) {
      on_result(job, body.run ? body.run(job) : std::string());
      if (body.after_report) body.after_report(job);
    }
    if (body.finish) body.finish();
    return {};
  }
  std::vector<Worker> workers(n);
  for (size_t j = 0; j < jobs.size(); ++j) workers[j % n].jobs.push_back(jobs[j]);
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);  // a child must not inherit (and later repeat) buffered output

  const pid_t parent = ::getpid();
  for (int i = 0; i < n; ++i) {
    int fds[2];
    if (::pipe(fds) != 0) {
      const int err = errno;
      StopAll(workers);
      throw std::system_error(err, std::generic_category(), "cannot create a pipe for a worker");
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int err = errno;
      ::close(fds[0]);
      ::close(fds[1]);
      StopAll(workers);
      throw std::system_error(err, std::generic_category(), "cannot fork a worker process");
    }
    if (pid == 0) {  // the worker: report through fds[1] only, then leave without cleanup
      // A worker dies with its parent (e.g. kill -9 of the run): no orphan keeps computing
      // episodes that nobody will record.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(1);  // the parent died before prctl
      ::close(fds[0]);
      for (int j = 0; j < i; ++j) ::close(workers[j].fd);
      ::_exit(WorkerMain(workers[i].jobs, body, fds[1]));
    }
    ::close(fds[1]);
    workers[i].pid = pid;
    workers[i].fd = fds[0];
  }

  try {
    for (;;) {  // until every worker has closed its pipe (exited)
      std::vector<pollfd> polls;
      std::vector<int> owners;
      for (int i = 0; i < n; ++i) {
        if (workers[i].fd >= 0) {
          polls.push_back({workers[i].fd, POLLIN, 0});
          owners.push_back(i);
        }
      }
      if (polls.empty()) break;
      if (::poll(polls.data(), polls.size(), -1) < 0) {
        if (errno == EINTR) continue;
        throw std::system_error(errno, std::generic_category(), "poll on the worker pipes");
      }
      for (size_t p = 0; p < polls.size(); ++p) {
        if (polls[p].revents == 0) continue;
        Worker& w = workers[owners[p]];
        char buffer[65536];
        const ssize_t got = ::read(w.fd, buffer, sizeof(buffer));
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) {
          ::close(w.fd);
          w.fd = -1;
          continue;
        }
        w.pending.append(buffer, static_cast<size_t>(got));
        Drain(w, on_result);
      }
    }
  } catch (...) {
    StopAll(workers);
    throw;
  }

  std::vector<WorkerFailure> failures;
  for (int i = 0; i < n; ++i) {
    if (auto f = Reap(workers[i], i, n)) failures.push_back(std::move(*f));
  }
  return failures;
}

}  // namespace decobench::parallel
