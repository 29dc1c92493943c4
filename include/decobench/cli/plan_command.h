// `decobench plan`: a task's seeded initial state as DeCo's planner sees it (the perceived scene
// facts, and with --facts ground-truth the simulator's as well) and the plan for an instruction,
// so that a user can check an instruction before a long run.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>

namespace decobench::cli {

struct PlanArgs {
  std::string task;
  int variation = 0;
  std::uint64_t seed = 1000;
  std::string facts = "perceived";  // or "ground-truth"
  std::string planner = "symbolic";
  std::string instruction;
  std::filesystem::path task_dir;  // default: the shipped tasks/
  int image_size = 128;            // camera resolution, as the evaluator's observations
};

// Prints the facts and the plan (or the typed planning failure) to `out`; returns 0 when a plan
// was found (or the goal already holds), 1 otherwise. Throws std::invalid_argument for a bad
// task, variation or option.
int RunPlan(const PlanArgs& args, std::ostream& out);

// Registers the `plan` subcommand on `app`; `exit_code` receives the command's result.
void AddPlanCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
