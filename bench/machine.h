// Machine description and CPU-time helpers shared by the bench programs, so that every
// results/perf*.md states the machine and the load it was measured under.
#pragma once

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <time.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace decobench::bench {

// CPU time of this process (all threads), seconds.
inline double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// User + system CPU time of the waited-for child processes, seconds.
inline double ChildrenCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

// "1.09 (1 min), 1.58 (5 min)" from /proc/loadavg.
inline std::string LoadAverage() {
  std::ifstream load("/proc/loadavg");
  std::string one, five;
  load >> one >> five;
  return fmt::format("{} (1 min), {} (5 min)", one, five);
}

inline std::string ReadFirstMatch(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      auto pos = line.find(':');
      return pos == std::string::npos ? line : line.substr(pos + 2);
    }
  }
  return "unknown";
}

inline std::string MachineDescription(const std::string& start_load) {
  utsname u{};
  uname(&u);
  std::ostringstream s;
  s << "- CPU: " << ReadFirstMatch("/proc/cpuinfo", "model name") << " ("
    << std::thread::hardware_concurrency() << " hardware threads)\n";
  s << "- Memory: " << ReadFirstMatch("/proc/meminfo", "MemTotal") << "\n";
  s << "- OS: " << u.sysname << " " << u.release << " " << u.machine << "\n";
  s << "- Compiler: GCC " << __VERSION__ << ", C++" << __cplusplus / 100 % 100 << "\n";
  s << "- MuJoCo " << mj_versionString() << "; rendering: OSMesa (llvmpipe, software)\n";
  s << "- Load average when the run started: " << start_load
    << "; figures taken on a busy machine are slower than on an idle one (other processes also "
       "share the cores' caches and hyperthreads, so even CPU seconds grow with the load)\n";
  return s.str();
}

}  // namespace decobench::bench
