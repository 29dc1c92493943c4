// Runs the decobench CLI as a separate process, as a user would; shared by the CLI tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace decobench::test {

struct CliRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

// `decobench <args>` with `env` (e.g. "VAR=1") before it; waits for it and returns its output.
inline CliRun Decobench(const std::string& args, const std::string& env = "") {
  const std::string command = env + " " + std::string(DECOBENCH_CLI_PATH) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

// An absent folder <TempDir()>/<name>_<pid> (removed if a previous run left it): a test's own
// output folder, never shared with a concurrent test process.
inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// The whole content of `path` ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

}  // namespace decobench::test
