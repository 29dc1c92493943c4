// Cost of rollout videos: one episode of the oracle with DeCo (default put_two_in_different, a
// 5-skill plan) at 128 x 128 cameras, run in this process without a video and with one,
// alternately, several times; the overhead is the median wall time with the video over the
// median without. Also states the CPU seconds of this process (rendering the four cameras and
// composing the frames) and of the ffmpeg children (encoding). Writes results/perf_video.md.
//
//   build/bench/video_bench [--task put_two_in_different] [--repeats 3] [--rate 10]
//                           [--out results/perf_video.md]
#include <decobench/config.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/evaluator.h>
#include <decobench/provenance/atomic_file.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

#include "machine.h"

namespace {

using namespace decobench;
using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string task = "put_two_in_different";
  int repeats = 3;
  double rate = 10.0;
  std::filesystem::path out = "results/perf_video.md";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--task" && i + 1 < argc) {
      task = argv[++i];
    } else if (a == "--repeats" && i + 1 < argc) {
      repeats = std::atoi(argv[++i]);
    } else if (a == "--rate" && i + 1 < argc) {
      rate = std::atof(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::cerr << "usage: video_bench [--task ID] [--repeats N] [--rate HZ] [--out FILE]\n";
      return 2;
    }
  }
  if (repeats <= 0 || !(rate > 0.0)) {
    std::cerr << "video_bench: --repeats and --rate must be positive\n";
    return 2;
  }
  const std::string start_load = bench::LoadAverage();
  const task::TaskRegistry registry = task::TaskRegistry::Load(kTaskDir);
  const task::TaskSpec& spec = registry.Get(task);
  const deco::InstructionLibrary library = deco::LibraryFromRegistry(registry);
  eval::RunnerOptions runner_options;
  runner_options.deco = true;
  runner_options.image_size = 128;
  policy::OracleOptions oracle;
  oracle.executor = runner_options.executor;
  oracle.in_step_gripper_changes = runner_options.monitor.required_gripper_changes;
  const eval::PolicyFactory factory = eval::MakePolicyFactory("oracle", registry, library, oracle);
  const std::unique_ptr<deco::Planner> planner = eval::MakePlanner("symbolic");
  eval::EpisodeRunner runner(registry, spec, library, factory, planner.get(), runner_options);
  const demo::EpisodePlan plan = demo::PlanEpisode(spec, 0, 1);  // episode 0 of eval seed 1
  const std::string instruction = spec.Instructions(plan.variation).at(plan.instruction_index);
  const auto dir = std::filesystem::temp_directory_path() / "decobench_video_bench";
  std::filesystem::remove_all(dir);

  struct Sample {
    double wall = 0.0, cpu = 0.0, child_cpu = 0.0;
  };
  std::vector<Sample> plain, video;
  eval::EpisodeRecord record_plain, record_video;
  render::VideoOptions video_options;
  video_options.rate_hz = rate;
  auto run = [&](bool with_video, eval::EpisodeRecord& record) {
    runner.SetVideo(with_video ? dir / "episode.mp4" : std::filesystem::path(), video_options);
    Sample s;
    const double cpu0 = bench::ProcessCpuSeconds(), child0 = bench::ChildrenCpuSeconds();
    const auto t0 = Clock::now();
    record = runner.Run(plan.variation, plan.init_seed, instruction);
    s.wall = std::chrono::duration<double>(Clock::now() - t0).count();
    s.cpu = bench::ProcessCpuSeconds() - cpu0;
    s.child_cpu = bench::ChildrenCpuSeconds() - child0;
    return s;
  };
  run(false, record_plain);  // warm-up: first-use costs (GL context, caches) out of the figures
  for (int r = 0; r < repeats; ++r) {
    plain.push_back(run(false, record_plain));
    video.push_back(run(true, record_video));
    std::cerr << fmt::format("\r{} / {}", r + 1, repeats);
  }
  std::cerr << "\n";
  auto median = [](const std::vector<Sample>& v, double Sample::*field) {
    std::vector<double> x;
    for (const Sample& s : v) x.push_back(s.*field);
    return Median(x);
  };
  const double wall0 = median(plain, &Sample::wall), wall1 = median(video, &Sample::wall);
  const double cpu0 = median(plain, &Sample::cpu), cpu1 = median(video, &Sample::cpu);
  const double child1 = median(video, &Sample::child_cpu);
  const double overhead = 100.0 * (wall1 / wall0 - 1.0);
  const bool same = record_plain.success == record_video.success &&
                    record_plain.keyframes == record_video.keyframes &&
                    record_plain.sim_seconds == record_video.sim_seconds &&
                    record_plain.plan == record_video.plan;
  const long frames = std::lround(record_video.sim_seconds * rate) + 1 +
                      std::lround(video_options.verdict_seconds * rate);
  std::string md = fmt::format(
      "# Rollout video cost\n\nProduced by `build/bench/video_bench --task {} --repeats {} "
      "--rate {}`. Do not edit by hand.\n\n## Machine\n\n{}\n## One episode with and without a "
      "video\n\nThe oracle with DeCo on `{}` (episode 0 of evaluation seed 1, variation {}: {} "
      "planned skills, {} keyframes, {:.1f} s simulated, {}), cameras 128 x 128, in this process: "
      "after one warm-up episode, {} runs without a video and {} with one, alternating. The video "
      "is a {} Hz mosaic of the four cameras with the text band (about {} frames, "
      "ffmpeg libx264 `-preset ultrafast`, one encoder thread). Same outcome with and without the "
      "video: {}.\n\n"
      "| | wall s (median) | CPU s of this process | CPU s of ffmpeg |\n|---|---|---|---|\n"
      "| without video | {:.2f} | {:.2f} | - |\n| with video | {:.2f} | {:.2f} | {:.2f} |\n\n"
      "Wall time added by the video: **{:+.1f} %** (each run: without {}; with {}).\n\n"
      "Target (issue 17): a video adds <= 30 % to the episode's wall time at 128 x 128: **{}**. "
      "The video adds {:.2f} CPU s in this process (its thread renders the four cameras at every "
      "frame, {:.1f} ms per frame, and composes the frame; the episode's thread only copies the "
      "state) and {:.2f} CPU s in ffmpeg: {:.0f} % of the episode's own CPU time. The episode's "
      "thread waits for neither while a core is free; on a machine whose cores are busy (see the "
      "load above) the added CPU time shows in the wall time.\n",
      task, repeats, rate, bench::MachineDescription(start_load), task, plan.variation,
      record_video.plan.size(), record_video.keyframes, record_video.sim_seconds,
      record_video.success ? "success" : "failure", repeats, repeats, rate, frames,
      same ? "yes" : "NO", wall0, cpu0, wall1, cpu1, child1, overhead,
      [&] {
        std::string s;
        for (const Sample& x : plain) s += fmt::format("{}{:.2f}", s.empty() ? "" : ", ", x.wall);
        return s;
      }(),
      [&] {
        std::string s;
        for (const Sample& x : video) s += fmt::format("{}{:.2f}", s.empty() ? "" : ", ", x.wall);
        return s;
      }(),
      overhead <= 30.0 ? "met" : "NOT met", cpu1 - cpu0, 1000.0 * (cpu1 - cpu0) / frames, child1,
      100.0 * (cpu1 - cpu0 + child1) / cpu0);
  provenance::WriteFileAtomically(out, md);
  std::cout << md;
  std::filesystem::remove_all(dir);
  return same ? 0 : 1;
}
