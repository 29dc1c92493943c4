// Cost of the composition evaluator: runs the oracle with DeCo over the paper's 12 long-horizon
// tasks in this process (one worker), once as it runs by default (each skill in step with the
// robot) and once as the baseline (each skill run privately first, then replayed), and projects
// the full protocol (12 tasks × 20 episodes × 3 seeds) onto the machine's cores. Writes
// results/perf_eval.md.
//
//   build/bench/eval_bench [--episodes 1] [--out results/perf_eval.md]
#include <decobench/config.h>
#include <decobench/eval/evaluator.h>
#include <decobench/provenance/atomic_file.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "machine.h"

namespace {

using namespace decobench;
using Clock = std::chrono::steady_clock;

// The paper's 12 long-horizon tasks (this port adds move_block_between_drawers).
const std::vector<std::string> kPaperTasks = {
    "put_in_without_close", "put_in_and_close",     "take_out_without_close",
    "take_out_and_close",   "put_two_in_same",      "take_two_out_of_same",
    "put_two_in_different", "take_two_out_of_different", "box_exchange",
    "transfer_box",         "sweep_and_drop",       "retrieve_and_sweep"};

}  // namespace

int main(int argc, char** argv) {
  int episodes = 1;
  std::filesystem::path out = "results/perf_eval.md";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--episodes" && i + 1 < argc) {
      episodes = std::atoi(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::cerr << "usage: eval_bench [--episodes N] [--out FILE]\n";
      return 2;
    }
  }
  if (episodes <= 0) {
    std::cerr << "eval_bench: --episodes must be positive\n";
    return 2;
  }
  const std::string start_load = bench::LoadAverage();
  const task::TaskRegistry registry = task::TaskRegistry::Load(kTaskDir);
  const auto dir = std::filesystem::temp_directory_path() / "decobench_eval_bench";
  std::filesystem::remove_all(dir);

  // CPU seconds per task of one run of the oracle with DeCo.
  struct Run {
    std::map<std::string, double> cpu_of_task;
    std::map<std::string, int> ok_of_task;
    double cpu = 0.0, wall = 0.0;
    int ok = 0;
  };
  auto measure = [&](bool in_step) {
    eval::EvalOptions options;
    options.tasks = kPaperTasks;
    options.deco = {true};
    options.episodes = episodes;
    options.seeds = 1;
    options.workers = 1;  // CPU time per episode, measured in this process
    options.oracle_in_step = in_step;
    options.log = dir / (in_step ? "in_step.jsonl" : "private.jsonl");
    Run run;
    double last_cpu = bench::ProcessCpuSeconds();
    const double cpu0 = last_cpu;
    const auto t0 = Clock::now();
    eval::RunEvaluation(registry, options, [&](int done, int total, const eval::EpisodeRecord& r) {
      const double now = bench::ProcessCpuSeconds();
      run.cpu_of_task[r.task] += now - last_cpu;
      run.ok_of_task[r.task] += r.success;
      run.ok += r.success;
      last_cpu = now;
      std::cerr << fmt::format("\r{} [{}/{}] {}            ", in_step ? "in step" : "baseline",
                               done, total, r.task);
    });
    std::cerr << "\n";
    run.cpu = bench::ProcessCpuSeconds() - cpu0;
    run.wall = std::chrono::duration<double>(Clock::now() - t0).count();
    return run;
  };
  const Run base = measure(false);
  const Run fast = measure(true);
  const int n = static_cast<int>(kPaperTasks.size()) * episodes;
  const double per_episode = fast.cpu / n;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const double full_minutes = per_episode * 12 * 20 * 3 / cores / 60.0;

  std::string md = fmt::format(
      "# Evaluation cost\n\nProduced by `build/bench/eval_bench --episodes {}` (scripts/run.sh). "
      "Do not edit by hand.\n\n## Machine\n\n{}\n## Oracle + DeCo over the paper's 12 long-horizon "
      "tasks\n\nOne worker in this process, {} episode(s) per task of evaluation seed 1; CPU "
      "seconds of the process per episode (planning, chaining with cost map and RRT, the oracle, "
      "physics; the cameras are rendered for the planner and chaining's cost map, since the "
      "oracle does not look at them). *In step* is how the oracle runs by default: each skill's "
      "keyframes are computed from the state the real robot reached, and only the part from the "
      "keyframe that completes the gripper cycle runs privately first (so that its goal pose is "
      "known). *Baseline*: every skill runs privately first and is then replayed, simulating each "
      "keyframe twice. Both runs are in this process, one after the other.\n\n"
      "| task | episodes | success (in step / baseline) | CPU s / episode, in step | baseline | "
      "ratio |\n|---|---|---|---|---|---|\n",
      episodes, bench::MachineDescription(start_load), episodes);
  for (const std::string& t : kPaperTasks) {
    const double a = fast.cpu_of_task.at(t) / episodes, b = base.cpu_of_task.at(t) / episodes;
    md += fmt::format("| {} | {} | {} / {} | {:.2f} | {:.2f} | {:.2f} |\n", t, episodes,
                      fast.ok_of_task.at(t), base.ok_of_task.at(t), a, b, a / b);
  }
  md += fmt::format(
      "| **all** | {} | {} / {} | **{:.2f}** | {:.2f} | **{:.2f}** |\n\nWall time: {:.1f} s for "
      "{:.1f} CPU s in step, {:.1f} s for {:.1f} CPU s baseline.\n\n"
      "Projected full protocol (12 tasks × 20 episodes × 3 seeds = 720 episodes) with one worker "
      "per core on this machine's {} cores, if the cores are free: {:.2f} CPU s × 720 / {} = "
      "**{:.1f} min**.\n\nTarget (issue 5): the full protocol with DeCo in <= 10 minutes on this "
      "2-core machine: {} (projected {:.1f} min; needs <= {:.2f} CPU s per episode on 2 cores). "
      "The measured full run is in perf_full_protocol.md.\n",
      n, fast.ok, base.ok, per_episode, base.cpu / n, fast.cpu / base.cpu, fast.wall, fast.cpu,
      base.wall, base.cpu, cores, per_episode, cores, full_minutes,
      full_minutes <= 10.0 ? "met" : "NOT met", full_minutes, 600.0 * 2 / 720);
  provenance::WriteFileAtomically(out, md);
  std::cout << md;
  std::filesystem::remove_all(dir);
  return 0;
}
