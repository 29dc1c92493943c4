// Scripted disturbances of an evaluation episode (a task file's `perturbations:`): someone pushes
// a drawer shut, puts a block back, knocks the gripper open. The evaluator applies them at their
// trigger through the physics and logs each one in the episode record.
#pragma once

#include <decobench/motion/keyframe_executor.h>
#include <decobench/sim/simulation.h>
#include <decobench/task/task_spec.h>

#include <cstdint>
#include <random>
#include <string>

namespace decobench::eval {

// Physics time a set_joint perturbation pushes its joint towards the target (a push with a
// bounded force, not a teleport) and the settling time after every effect.
inline constexpr double kPerturbationDriveSeconds = 1.5;
inline constexpr double kPerturbationSettleSeconds = 0.3;

// Applies `perturbation` to the running episode: set_joint pushes the joint towards its
// (sampled) value for kPerturbationDriveSeconds with a bounded force while the arm holds its pose
// (not reaching it within 1 cm is reported); move_body puts the body at a
// free spot of its region (at least 10 cm from every other free body) and lets it settle;
// open_gripper opens the fingers where the arm is. Returns "" when applied, else why not
// (e.g. no free spot in the region). `rng` draws the sampled values.
std::string ApplyPerturbation(const task::BoundPerturbation& perturbation, sim::Simulation& sim,
                              motion::KeyframeExecutor& executor, std::mt19937_64& rng);

// The seed of perturbation `index`'s random draws in an episode with initial-state seed
// `init_seed`: the same event in the same episode whatever the policy did before it.
std::uint64_t PerturbationSeed(std::uint64_t init_seed, int index);

}  // namespace decobench::eval
