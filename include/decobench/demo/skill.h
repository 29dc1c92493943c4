// Scripted atomic skills: short programs of object-relative keyframes computed from the current
// simulation state and executed one by one with the keyframe executor.
#pragma once

#include <decobench/motion/keyframe_executor.h>
#include <decobench/sim/simulation.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace decobench::demo {

// Everything a skill may use: the simulation (read-only by convention), the executor that moves
// the robot, the step observer (recording) and the skill's bound fields ({o}, object, ...).
struct SkillContext {
  sim::Simulation& sim;
  motion::KeyframeExecutor& executor;
  std::map<std::string, std::string> fields;
  robot::StepObserver observer;
  // Called after each keyframe finished executing (e.g. to record the keyframe action).
  std::function<void(const motion::KeyframeAction&, const std::string& label)> on_keyframe;
  // Executes a keyframe somewhere else instead of on `executor` (the oracle policy hands its
  // keyframes to the evaluator's robot this way); null: `executor` executes them.
  std::function<motion::ExecutionResult(const motion::KeyframeAction&)> execute;

  // The field's value; throws std::invalid_argument naming the skill field when it is absent.
  const std::string& Field(const std::string& name) const;
};

struct SkillResult {
  bool ok = false;
  std::string failed_keyframe;  // label of the keyframe that failed ("" on success)
  motion::ExecutionResult last;  // the executor's outcome of the last keyframe
  int keyframes = 0;             // keyframes executed
  // One line: "ok (5 keyframes)" or "failed at 'pull': did_not_settle: ...".
  std::string Describe() const;
};

// A scripted skill: computes and executes its keyframes.
using SkillFn = std::function<SkillResult(SkillContext&)>;

// The scripted skills by id (open_drawer, close_drawer, put_in_opened_drawer, ...).
class SkillRegistry {
 public:
  // The registry with every built-in skill.
  static const SkillRegistry& BuiltIn();
  // The skill with this id; throws std::invalid_argument listing the known ids.
  const SkillFn& Get(const std::string& id) const;
  // Ids of every registered skill, sorted.
  std::vector<std::string> Ids() const;
  // Adds a skill; throws std::invalid_argument for a duplicate id.
  void Register(const std::string& id, SkillFn fn);

 private:
  std::map<std::string, SkillFn> skills_;
};

}  // namespace decobench::demo
