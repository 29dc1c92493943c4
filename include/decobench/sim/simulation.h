// One simulation instance: mjData ownership, fixed-step stepping, state save/restore.
#pragma once

#include <decobench/sim/model.h>

#include <functional>
#include <vector>

namespace decobench::sim {

// The complete dynamic state needed to continue a simulation bit-identically.
struct State {
  double time = 0.0;
  std::vector<mjtNum> qpos, qvel, act, ctrl, qacc_warmstart, qfrc_applied, xfrc_applied,
      mocap_pos, mocap_quat;
  // Flattens the state into one vector (time first), e.g. for datasets.
  std::vector<double> Flatten() const;
  // Rebuilds a state from Flatten() output; throws std::invalid_argument on a size mismatch.
  static State Unflatten(const mjModel* model, const std::vector<double>& flat);
  bool operator==(const State& other) const = default;
};

// Owns an mjData for a shared Model. Not thread-safe; use one Simulation per thread.
class Simulation {
 public:
  explicit Simulation(ModelPtr model);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  const Model& model() const { return *model_; }
  const ModelPtr& model_ptr() const { return model_; }
  const mjModel* m() const { return model_->get(); }
  mjData* d() { return data_; }
  const mjData* d() const { return data_; }

  // Resets to the model's reference configuration (keyframe `key` when >= 0) and runs mj_forward.
  void Reset(int key = -1);
  // Advances one fixed timestep. `before_step2` (optional) runs between mj_step1 and mj_step2,
  // where position/velocity-dependent quantities (qfrc_bias, site poses) are current.
  void Step(const std::function<void(Simulation&)>& before_step2 = nullptr);
  // Recomputes derived quantities (positions, contacts) without advancing time.
  void Forward();
  // Throws MujocoError when MuJoCo has raised any warning (instability, contact overflow, ...).
  void CheckWarnings() const;

  // Captures the full state.
  State SaveState() const;
  // Restores a state captured from the same model; throws std::invalid_argument on mismatch.
  void RestoreState(const State& state);

  double time() const { return data_->time; }
  double timestep() const { return m()->opt.timestep; }

 private:
  ModelPtr model_;
  mjData* data_;
};

}  // namespace decobench::sim
