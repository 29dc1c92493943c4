// The learned reference policy (policy::Policy): maps the instruction to the nearest trained
// skill, counts the keyframes since ResetSkill, and predicts each next keyframe from the current
// observation's segments with that step's model. It sees only the Observation (cameras and
// proprioception), never the simulator.
#pragma once

#include <decobench/learn/features.h>
#include <decobench/learn/model.h>
#include <decobench/policy/policy.h>

#include <array>
#include <memory>
#include <string>

namespace decobench::robot {
class Kinematics;
}

namespace decobench::learn {

struct LearnedPolicyOptions {
  SegmentOptions segments;
  // A prediction whose reference segment resembles the training references less than this
  // (mean squared z-score of its features) is refused as an error reply: the object is not there.
  double max_match_distance = 400.0;
  // A nearest-neighbour action the arm cannot reach (the robot's own IK, from the observed
  // joints) is replaced by the next nearest training sample's, trying this many in all.
  int reachability_candidates = 64;
  // A contact move the arm cannot follow as a Cartesian line from the observed joints is sent
  // as a joint-space move (kAuto) instead.
  bool check_lines = false;  // measured: turns line breaks into joint moves that collide
};

// Not thread-safe; one per simulation. The model may be shared between policies.
class LearnedPolicy : public policy::Policy {
 public:
  explicit LearnedPolicy(std::shared_ptr<const LearnedModel> model,
                         LearnedPolicyOptions options = {});
  ~LearnedPolicy() override;

  void ResetEpisode() override;
  void ResetSkill(const std::string& instruction) override;
  // The next keyframe of the current skill; after its last step, holds the current pose with the
  // last step's gripper state. kError (never an exception) when no skill matches, the
  // observation has no usable cameras, or a reference segment is not found.
  policy::PolicyReply Act(const policy::Observation& observation) override;
  std::string Name() const override { return "learned"; }

  // The matched skill (index into the model's skills, -1 none) and the match.
  const InstructionIndex::Match& match() const { return match_; }
  // Keyframes returned since the last ResetSkill.
  int step() const { return step_; }

 private:
  std::shared_ptr<const LearnedModel> model_;
  LearnedPolicyOptions options_;
  InstructionIndex index_;
  RobotMask mask_;
  InstructionIndex::Match match_;
  std::string instruction_;
  int step_ = 0;
  std::optional<Pose> last_goal_;
  std::unique_ptr<robot::Kinematics> kinematics_;  // proprioception-side reach checks
  int last_exemplar_rank_ = 0;  // which nearest sample the last action used (0 = the nearest)
};

// True when the executor's Cartesian line from `from` to `to` has IK solutions all along from
// the joints `joints` (same steps and jump limit as motion::KeyframeExecutor; no collisions).
bool CartesianLineFeasible(robot::Kinematics& kinematics, const Pose& from, const Pose& to,
                           const std::array<double, 7>& joints);

// The prediction of a nearest-neighbour `target` from the nearest of its first `candidates`
// exemplars whose pose `kinematics` reaches from the joints `seed`, else from the nearest one
// (`rank`, if given, gets the exemplar's rank, 0 = nearest). Other targets: PredictPose.
std::optional<Pose> ReachablePrediction(const PoseTarget& target,
                                        const std::vector<Segment>& segments, const Pose& tcp,
                                        const std::array<double, 7>& seed,
                                        robot::Kinematics& kinematics, int candidates,
                                        std::string* why, int* rank = nullptr);

}  // namespace decobench::learn
