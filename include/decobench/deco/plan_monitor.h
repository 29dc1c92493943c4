// Execution monitoring for closed-loop DeCo: the skill model predicts what the scene looks like
// after each step of a plan, starting from the facts the plan was made from; after a step, the
// freshly perceived facts are compared with that prediction. A difference (a skill that
// "completed" without its effect, or a scene someone else changed) is the scheduler's cue to
// re-plan. Planner-independent: the steps are matched to the skill model by task and fields.
#pragma once

#include <decobench/deco/planner.h>
#include <decobench/deco/skill_model.h>

#include <string>
#include <vector>

namespace decobench::deco {

class PlanMonitor {
 public:
  // Predicts the state after every step of `steps` from `start`. A step the skill model does not
  // know (its task and fields match no grounded skill of the scene) ends the prediction: later
  // steps are not checked.
  PlanMonitor(const SceneFacts& start, const std::vector<PlannedStep>& steps,
              const InstructionLibrary& library,
              const std::vector<SkillSchema>& skills = BuiltInSkills());

  // Number of leading steps whose effect is predicted.
  int predicted_steps() const { return static_cast<int>(expected_.size()); }

  // "" when `perceived` (after step `i`, 0-based) agrees with the predicted state on every
  // drawer, object place, the held object and the dirt; else the differences in words, e.g.
  // "drawer bottom: expected open, perceived closed; block_a: expected drawer:bottom, perceived
  // chest_top". Steps beyond predicted_steps() always give "".
  std::string Mismatch(int i, const SceneFacts& perceived) const;

 private:
  World world_;
  std::vector<SymbolicState> expected_;
};

}  // namespace decobench::deco
