// The oracle atomic-skill policy: the upper bound of what DeCo can compose. Like an imitation
// model trained on the atomic tasks it knows only the instruction library; for an instruction it
// picks the nearest library entry and, with privileged access to the simulator, runs that atomic
// task's scripted skill from the current state. The skill program runs in step with the real
// robot: each Act() returns its next keyframe, computed from the state the previous one left.
// Once the skill's gripper cycle is about to complete, the rest of the skill runs on a private
// copy of the state, so that every remaining keyframe carries the skill's goal pose (its last
// keyframe) before the evaluator's monitor judges the skill.
#pragma once

#include <decobench/task/atomic_instructions.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/policy/instruction_tokens.h>
#include <decobench/policy/policy.h>
#include <decobench/sim/simulation.h>
#include <decobench/task/task_spec.h>

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace decobench::policy {

// The library entry an instruction maps to.
struct InstructionMatch {
  int index = -1;      // into InstructionLibrary::entries; -1 when nothing matches
  double score = 0.0;  // 1 for an exact match, else the Jaccard similarity of the token sets
  bool exact = false;
};

// The best library entry for `instruction`: an entry whose text equals it (ignoring case and
// runs of white space) if there is one; otherwise the entry with the highest Jaccard similarity
// |A ∩ B| / |A ∪ B| of the InstructionTokens sets; ties go to the earlier entry. No match
// (index -1) when the library is empty or no entry shares a token with the instruction.
InstructionMatch MatchInstruction(const task::InstructionLibrary& library,
                                  const std::string& instruction);

struct OracleOptions {
  // Options of the private executor the skills run with. Keep them equal to the evaluator's
  // executor so that the replayed keyframes behave as they did in the private run.
  motion::ExecutorOptions executor;
  // Keyframes run in step with the real robot until the one that makes this many gripper
  // changes in the skill; it and the rest run privately first, so their goal pose is known.
  // Set it to the monitor's required gripper changes (2: full interaction, 1: half). 0 runs the
  // whole skill privately before returning its first keyframe (every keyframe is simulated
  // twice: the slower original scheme, kept as the benchmarks' baseline).
  int in_step_gripper_changes = 2;
  // While replaying, an observation whose TCP is farther than this from the last returned
  // action's pose (or whose gripper state differs from it) means the real robot did not follow
  // the private run: the oracle re-plans from the current state.
  double divergence_position = 0.02;  // metres
  double divergence_rotation = 0.2;   // radians
};

// Not thread-safe. Binds to one simulation (the evaluator's), which it only reads. The skill
// program runs on a thread of its own, strictly in turn with the caller of Act().
class OraclePolicy : public Policy {
 public:
  // `library`: the atomic instructions it knows; `registry`: the atomic tasks' scripted skill ids
  // and initial-state regions; `sim`: the simulation the evaluator acts in (must outlive this).
  OraclePolicy(task::InstructionLibrary library, const task::TaskRegistry& registry,
               const sim::Simulation& sim, OracleOptions options = {});
  ~OraclePolicy() override;

  void ResetEpisode() override;
  // Matches `instruction` to a library entry (MatchInstruction); the plan is made at the next Act.
  void ResetSkill(const std::string& instruction) override;
  // The next keyframe of the matched skill. Starts the skill from the current state when none
  // is running or when the real robot diverged from the last keyframe; after the whole skill
  // has been returned and the robot is at its goal, it holds the last keyframe.
  PolicyReply Act(const Observation& observation) override;
  std::string Name() const override { return "oracle"; }
  // It reads the simulator, not the cameras.
  bool UsesImages() const override { return false; }

  // The matched library entry of the current skill, or nullptr (no skill, or no match).
  const task::AtomicInstruction* matched() const;
  // The fields the last plan ran the skill with: the entry's fields with scene-resolved params.
  const task::Fields& resolved_fields() const { return resolved_fields_; }
  // True when the last plan ran the skill to completion and all its keyframes were returned.
  bool Exhausted() const;
  // Number of times the skill was started since the last ResetSkill().
  int plans() const { return plans_; }

 private:
  struct AtomicTask;
  class SkillThread;
  // Starts the matched skill from the real state and runs it to its first keyframe (or its
  // end). Returns "" on success or the reason it could not start.
  std::string Plan();
  // Runs the started skill to its next in-step keyframe (held in `handed_`) or to its end
  // (its private keyframes then fill the queue).
  void Advance();
  // The skill program; runs on the skill thread.
  void RunSkill(SkillThread& thread, const AtomicTask& task);
  // The skill's executor hook: hands an in-step keyframe to the real robot and waits for it, or
  // executes a private one on the twin.
  motion::ExecutionResult ExecuteKeyframe(SkillThread& thread, const motion::KeyframeAction& a);
  // The entry's fields with every object param the instruction text does not name resolved to
  // the look-alike body nearest to where the atomic task's demonstrations start it.
  task::Fields ResolveFields(const AtomicTask& task, const task::AtomicInstruction& entry) const;
  const AtomicTask* TaskFor(const std::string& id);
  bool Diverged(const Observation& observation, const PolicyAction& expected) const;

  task::InstructionLibrary library_;
  const task::TaskRegistry& registry_;
  const sim::Simulation& sim_;
  OracleOptions options_;
  std::unique_ptr<sim::Simulation> twin_;
  std::unique_ptr<motion::KeyframeExecutor> twin_executor_;
  std::map<std::string, std::unique_ptr<AtomicTask>> tasks_;

  std::string instruction_;
  InstructionMatch match_;
  task::Fields resolved_fields_;
  std::deque<PolicyAction> queue_;
  std::optional<PolicyAction> last_action_;
  bool plan_complete_ = false;  // the last plan ran the whole skill
  std::string plan_failure_;    // why the last plan stopped early
  int plans_ = 0;

  // The running skill (declared last: it is stopped before the twin it uses goes away).
  std::optional<PolicyAction> handed_;  // the in-step keyframe the skill waits on
  std::vector<PolicyAction> private_;   // keyframes of the private part, run on the twin
  int in_step_ = 0;                     // in-step keyframes the skill has handed out
  int gripper_changes_ = 0;             // in the skill's keyframes so far
  bool gripper_open_ = true;            // the gripper state of its last keyframe
  bool skill_ok_ = false;               // the skill program returned success
  std::unique_ptr<SkillThread> thread_;
};

}  // namespace decobench::policy
