// The atomic instructions a policy is trained on: each atomic task's variations with their
// instruction texts. The task room owns them (they are the task files' own instructions), so that
// policies (which match an instruction to a skill) and DeCo's planner (which plans in these steps)
// both build on them without knowing each other.
#pragma once

#include <decobench/task/template.h>

#include <string>
#include <vector>

namespace decobench::task {

class TaskRegistry;

// One atomic instruction the policy knows: an atomic task, the fields of one of its variations
// (e.g. {o: bottom} or {g: spam}) and the instruction text a policy is conditioned on.
struct AtomicInstruction {
  std::string task;     // atomic task id, e.g. "open_drawer"
  Fields fields;        // variation fields plus params, e.g. {o: bottom, object: block_a}
  std::string text;     // e.g. "open the bottom drawer"
  bool operator==(const AtomicInstruction& other) const = default;
};

// The atomic instructions a policy was trained on (one entry per task variation and paraphrase).
struct InstructionLibrary {
  std::vector<AtomicInstruction> entries;
  // The entries of atomic task `task` whose fields include all of `fields`; empty if none.
  std::vector<const AtomicInstruction*> Find(const std::string& task,
                                             const Fields& fields) const;
};

// Every variation × instruction of every atomic task in `registry`.
InstructionLibrary LibraryFromRegistry(const TaskRegistry& registry);

}  // namespace decobench::task
