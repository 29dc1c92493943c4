// Debug switches: the environment variables DeCoBench reads for diagnosis and for fault
// injection in tests, all read here and nowhere else (docs/debugging.md lists them). Each is read
// once, at first use. Configuration that changes results is never an environment variable: it is
// an option, recorded in the provenance.
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace decobench::debug {

// DECOBENCH_LEARN_DEBUG (any value): the learned policy prints every action and reach check, and
// training every step-dropping round.
inline bool LearnDebug() {
  static const bool on = std::getenv("DECOBENCH_LEARN_DEBUG") != nullptr;
  return on;
}

// DECOBENCH_LEARN_FRAMES=DIR: the learned policy writes the first camera's image before every
// action to DIR ("" when unset).
inline const std::string& LearnFramesDir() {
  static const std::string dir = [] {
    const char* v = std::getenv("DECOBENCH_LEARN_FRAMES");
    return std::string(v != nullptr ? v : "");
  }();
  return dir;
}

// DECOBENCH_GENERATE_CRASH_AFTER=N: fault injection for the tests of interrupted generation; a
// generate worker aborts after N episodes. Unset (or not a number): never.
inline std::optional<int> GenerateCrashAfter() {
  static const std::optional<int> n = []() -> std::optional<int> {
    const char* v = std::getenv("DECOBENCH_GENERATE_CRASH_AFTER");
    if (v == nullptr || *v == '\0') return std::nullopt;
    char* end = nullptr;
    const long value = std::strtol(v, &end, 10);
    if (*end != '\0' || value < 0) return std::nullopt;
    return static_cast<int>(value);
  }();
  return n;
}

}  // namespace decobench::debug
