// The shipped tasks and their instruction library, loaded once per test program; shared by the
// tests that run the benchmark's own tasks.
#pragma once

#include <decobench/config.h>
#include <decobench/deco/planner.h>
#include <decobench/task/task_spec.h>

namespace decobench::test {

// Every task under tasks/ (kTaskDir).
inline const task::TaskRegistry& ShippedRegistry() {
  static const task::TaskRegistry registry = task::TaskRegistry::Load(kTaskDir);
  return registry;
}

// Every variation × instruction of the shipped atomic tasks.
inline const deco::InstructionLibrary& ShippedLibrary() {
  static const deco::InstructionLibrary library = deco::LibraryFromRegistry(ShippedRegistry());
  return library;
}

}  // namespace decobench::test
