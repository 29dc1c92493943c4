// Writes results/perf.md: the foundation's performance figures on this machine.
//   build/bench/perf_report --out results/perf.md
// (--episodes N: demonstrations per source task, default 3; --throughput-episodes N: per
// `decobench generate` throughput run, default two per core; --companions-only: only re-quote
// the companion benchmarks (perf_eval.md, ...) in an existing report.)
// Every figure is measured here, in this process; ratios compare runs of the same process.
#include <decobench/config.h>
#include <decobench/motion/collision_world.h>
#include <decobench/motion/joint_planner.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/controller.h>
#include <decobench/robot/kinematics.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/demo/generator.h>
#include <decobench/task/task_spec.h>
#include <decobench/sim/simulation.h>

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#include "machine.h"

namespace {

using namespace decobench;
using bench::ChildrenCpuSeconds;
using bench::LoadAverage;
using bench::MachineDescription;
using bench::ProcessCpuSeconds;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Cores this process can get right now: `threads` threads spin for `seconds`; returns their total
// CPU time over the wall time (other processes' load shows as less than `threads`).
double AvailableCores(int threads, double seconds = 0.5) {
  std::vector<double> cpu(threads, 0.0);
  std::vector<std::thread> pool;
  const auto t0 = Clock::now();
  for (int i = 0; i < threads; ++i) {
    pool.emplace_back([&, i] {
      timespec a{}, b{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
      volatile double x = 0;
      while (Since(t0) < seconds) {
        for (int k = 0; k < 10000; ++k) x = x + k * 1e-9;
      }
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
      cpu[i] = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
    });
  }
  for (auto& t : pool) t.join();
  double total = 0;
  for (double c : cpu) total += c;
  return total / Since(t0);
}

// The decobench program next to this one (build/bench/perf_report -> build/decobench).
std::filesystem::path DecobenchPath() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "decobench";
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

struct Row {
  std::string what, value, target, verdict;
};

robot::ArmConfig RandomConfig(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  robot::ArmConfig q;
  const auto lo = robot::PandaLimits::Lower(), hi = robot::PandaLimits::Upper();
  for (int i = 0; i < 7; ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
  return q;
}

}  // namespace

// The other bench programs write their own files next to `out`; their verdicts are quoted in it
// so that every target of the project is visible in one place.
std::string CompanionSection(const std::filesystem::path& out) {
  std::string md = "\n## Companion benchmarks\n\n";
  const std::filesystem::path dir = out.parent_path().empty() ? "." : out.parent_path();
  for (const char* name : {"perf_eval.md", "perf_full_protocol.md", "perf_chaining.md",
                           "perf_decompose.md", "perf_learned.md"}) {
    std::ifstream in(dir / name);
    if (!in) {
      md += fmt::format("- `{}`: not produced yet (scripts/run.sh runs its bench program).\n", name);
      continue;
    }
    std::string line;
    int quoted = 0;
    while (std::getline(in, line)) {
      if (line.rfind("Target", 0) == 0 || line.rfind("Produced by", 0) == 0 ||
          line.rfind("Summary", 0) == 0) {
        md += fmt::format("- `{}`: {}\n", name, line);
        ++quoted;
      }
    }
    if (quoted == 0) md += fmt::format("- `{}`: (no target line)\n", name);
  }
  return md;
}

// --companions-only: re-quotes the companion benchmarks in an existing report, keeping its own
// measurements (for after a companion bench ran again).
int RefreshCompanions(const std::filesystem::path& out) {
  std::ifstream in(out);
  if (!in) {
    std::cerr << fmt::format("perf_report: {} does not exist; run perf_report without "
                             "--companions-only first\n", out.string());
    return 1;
  }
  std::stringstream text;
  text << in.rdbuf();
  std::string md = text.str();
  const size_t cut = md.find("\n## Companion benchmarks\n");
  if (cut != std::string::npos) md.resize(cut);
  md += CompanionSection(out);
  std::filesystem::path tmp = out;
  tmp += ".tmp";
  std::ofstream(tmp) << md;
  std::filesystem::rename(tmp, out);
  std::cout << md;
  return 0;
}

int main(int argc, char** argv) {
  const std::string start_load = LoadAverage();
  std::filesystem::path out = "results/perf.md";
  int demo_episodes = 3;         // per source task
  int throughput_episodes = 0;   // per throughput run; 0 = two per core
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) != "--companions-only") continue;
    for (int j = 1; j + 1 < argc; ++j) {
      if (std::string(argv[j]) == "--out") out = argv[j + 1];
    }
    return RefreshCompanions(out);
  }
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--out") out = argv[i + 1];
    if (std::string(argv[i]) == "--episodes") demo_episodes = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--throughput-episodes") throughput_episodes = std::atoi(argv[i + 1]);
  }
  const std::string scene = std::string(kAssetDir) + "/scenes/workspace.xml";
  auto model = sim::Model::FromFile(scene);
  std::vector<Row> rows;

  // 1. Raw mj_step versus the controller's step (gravity compensation, set-points) in one loop.
  const int kSteps = 20000;
  double raw_us, ctl_us;
  {
    sim::Simulation s(model);
    s.Reset(model->Id(mjOBJ_KEY, "home"));
    robot::Controller warm(s);
    for (int i = 0; i < 500; ++i) warm.Step();
    sim::State start = s.SaveState();
    std::vector<double> raw, ctl;
    for (int rep = 0; rep < 5; ++rep) {  // interleaved repetitions, median of each
      s.RestoreState(start);
      auto t0 = Clock::now();
      for (int i = 0; i < kSteps; ++i) mj_step(s.m(), s.d());
      raw.push_back(Since(t0) / kSteps * 1e6);
      s.RestoreState(start);
      robot::Controller c(s);
      t0 = Clock::now();
      for (int i = 0; i < kSteps; ++i) c.Step();
      ctl.push_back(Since(t0) / kSteps * 1e6);
    }
    raw_us = Median(raw);
    ctl_us = Median(ctl);
  }
  rows.push_back({"mj_step, Panda + table, 2 ms implicit", fmt::format("{:.1f} µs", raw_us), "", ""});
  double ratio = ctl_us / raw_us;
  rows.push_back({"controller step (servos + gravity compensation)",
                  fmt::format("{:.1f} µs ({:.2f} × mj_step)", ctl_us, ratio), "≤ 1.3 × mj_step",
                  ratio <= 1.3 ? "met" : "NOT met"});

  // 2. Four-camera observation: RGB + depth + segmentation at 128 x 128.
  {
    auto grasp_model = sim::Model::FromFile(std::string(kAssetDir) + "/../tests/data/robot/grasp_objects.xml");
    sim::Simulation s(grasp_model);
    s.Reset(0);
    render::Renderer renderer(grasp_model);
    auto cams = render::RlbenchCameras(128, 128);
    for (int i = 0; i < 5; ++i) renderer.RenderAll(s.d(), cams);
    std::vector<double> ms;
    for (int i = 0; i < 60; ++i) {
      auto t0 = Clock::now();
      renderer.RenderAll(s.d(), cams);
      ms.push_back(Since(t0) * 1e3);
    }
    double med = Median(ms);
    rows.push_back({"observation: 4 cameras × (RGB + depth + segmentation), 128 × 128",
                    fmt::format("{:.1f} ms (p90 {:.1f})", med, Percentile(ms, 0.9)), "≤ 25 ms",
                    med <= 25 ? "met" : "NOT met"});
  }
  {
    // The drawer domain's scene (54 geoms) in a task's initial state, with the pass split.
    auto registry = task::TaskRegistry::Load(kTaskDir);
    const task::TaskSpec& spec = registry.Get("take_item_out_of_drawer");
    auto drawer = task::LoadSceneModel(spec, kAssetDir);
    task::BoundTask bound(spec, drawer);
    sim::Simulation s(drawer);
    bound.ApplyInitialState(s, 0, 1);
    render::Renderer renderer(drawer);
    auto cams = render::RlbenchCameras(128, 128);
    std::vector<render::CameraFrame> frames;
    for (int i = 0; i < 5; ++i) renderer.RenderAllInto(s.d(), cams, {}, frames);
    renderer.ResetStats();
    std::vector<double> ms;
    const double cpu0 = ProcessCpuSeconds();
    const int kRenders = 60;
    for (int i = 0; i < kRenders; ++i) {
      auto t0 = Clock::now();
      renderer.RenderAllInto(s.d(), cams, {}, frames);
      ms.push_back(Since(t0) * 1e3);
    }
    const double cpu_ms = (ProcessCpuSeconds() - cpu0) / kRenders * 1e3;
    const render::RenderStats& st = renderer.stats();
    rows.push_back({"observation, drawer scene (54 geoms), same channels",
                    fmt::format("{:.1f} ms median, {:.1f} CPU ms (RGB + depth passes {:.1f} ms, "
                                "segmentation passes {:.1f} ms)",
                                Median(ms), cpu_ms, st.color_seconds / kRenders * 1e3,
                                st.segmentation_seconds / kRenders * 1e3),
                    "", ""});
  }

  // 3. IK: local targets (the executor's case) and global targets from the home seed.
  {
    robot::Kinematics kin;
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0, 1);
    std::vector<double> local, global;
    int local_ok = 0, global_ok = 0;
    for (int k = 0; k < 1000; ++k) {
      robot::ArmConfig q = RandomConfig(rng);
      Pose p = kin.ForwardTcp(q);
      Pose near = p;
      near.position += 0.03 * Eigen::Vector3d(n(rng), n(rng), n(rng));
      near.orientation = (p.orientation * Eigen::AngleAxisd(0.1 * n(rng), Eigen::Vector3d::UnitX())).normalized();
      // local: from the configuration that reaches a nearby pose
      robot::ArmConfig seed = kin.Solve(near, q).q;
      auto t0 = Clock::now();
      auto r = kin.Solve(p, seed);
      local.push_back(Since(t0) * 1e6);
      local_ok += r.ok();
      t0 = Clock::now();
      auto g = kin.Solve(p, robot::PandaLimits::Home());
      global.push_back(Since(t0) * 1e6);
      global_ok += g.ok();
    }
    double med = Median(local);
    rows.push_back({"IK solve, target ≤ ~5 cm from the seed (executor use)",
                    fmt::format("{:.0f} µs median, p90 {:.0f} µs; {}/1000 solved", med,
                                Percentile(local, 0.9), local_ok),
                    "median ≤ 100 µs", med <= 100 ? "met" : "NOT met"});
    rows.push_back({"IK solve, random reachable target from the home seed",
                    fmt::format("{:.0f} µs median, p90 {:.0f} µs; {}/1000 solved", Median(global),
                                Percentile(global, 0.9), global_ok),
                    "", ""});
  }

  // 4. Collision checks and RRT-Connect plans between random collision-free configurations.
  {
    motion::CollisionWorld world(model);
    sim::Simulation s(model);
    s.Reset(model->Id(mjOBJ_KEY, "home"));
    world.SyncScene(s.d());
    motion::JointPlanner planner(world);
    std::mt19937 rng(2);
    std::vector<robot::ArmConfig> free;
    std::vector<double> check_us;
    while (free.size() < 101) {
      robot::ArmConfig q = RandomConfig(rng);
      auto t0 = Clock::now();
      bool hit = world.InCollision(q);
      check_us.push_back(Since(t0) * 1e6);
      if (!hit) free.push_back(q);
    }
    std::vector<double> plan_ms;
    int solved = 0;
    for (int i = 0; i < 50; ++i) {
      motion::PlanRequest req;
      req.seed = i + 1;
      auto r = planner.Plan(free[2 * i], free[2 * i + 1], req);
      plan_ms.push_back(r.planning_time_s * 1e3);
      solved += r.status == motion::PlanStatus::kSolved;
    }
    rows.push_back({"FCL collision check, one Panda configuration",
                    fmt::format("{:.1f} µs median", Median(check_us)), "", ""});
    double med = Median(plan_ms);
    rows.push_back({"RRT-Connect plan + shortcutting, random collision-free pair",
                    fmt::format("{:.1f} ms median, p90 {:.1f} ms; {}/50 solved", med,
                                Percentile(plan_ms, 0.9), solved),
                    "median ≤ 20 ms", med <= 20 ? "met" : "NOT met"});
  }

  // 5. Plans that really search: pairs whose straight joint segment collides, in the drawer scene.
  {
    auto drawer = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/drawer.xml");
    motion::CollisionWorld world(drawer);
    sim::Simulation s(drawer);
    s.Reset(drawer->Id(mjOBJ_KEY, "home"));
    world.SyncScene(s.d());
    motion::JointPlanner planner(world);
    std::mt19937 rng(4);
    std::vector<double> plan_ms;
    int solved = 0, attempts = 0;
    while (plan_ms.size() < 30 && attempts < 5000) {
      ++attempts;
      robot::ArmConfig a = RandomConfig(rng), b = RandomConfig(rng);
      if (world.InCollision(a) || world.InCollision(b) || planner.SegmentValid(a, b)) continue;
      motion::PlanRequest req;
      req.seed = plan_ms.size() + 1;
      auto r = planner.Plan(a, b, req);
      plan_ms.push_back(r.planning_time_s * 1e3);
      solved += r.status == motion::PlanStatus::kSolved;
    }
    rows.push_back({"RRT-Connect plan + shortcutting, drawer scene, straight segment blocked",
                    fmt::format("{:.1f} ms median, p90 {:.1f} ms; {}/{} solved", Median(plan_ms),
                                Percentile(plan_ms, 0.9), solved, plan_ms.size()),
                    "(context)", ""});
  }

  // 6. Scripted demonstrations of the source tasks: with and without four-camera recording.
  struct DemoRow {
    std::string task;
    double wall_rec = 0, cpu_rec = 0, floor = 0, wall_plain = 0, sim = 0, bytes = 0;
    // Where the recorded runs' wall time goes.
    double step = 0, plan = 0, render_color = 0, render_seg = 0, encode = 0, record_other = 0,
           write = 0;
    int cycles = 0, n = 0, frames = 0;
  };
  std::vector<DemoRow> demo_rows;
  const int kEpisodes = demo_episodes;
  {
    auto registry = task::TaskRegistry::Load(kTaskDir);
    auto out_dir = std::filesystem::temp_directory_path() / "decobench_perf_demos";
    std::filesystem::remove_all(out_dir);
    for (const auto& spec : registry.tasks()) {
      if (spec.kind != task::TaskKind::kSource) continue;
      DemoRow row;
      row.task = spec.id;
      row.cycles = 2 * static_cast<int>(demo::DemoSteps(registry, spec, 0).size());
      // Four cameras, 128 x 128, RGB + depth + mask at 20 Hz, compressed while recording, as
      // `decobench generate` does.
      demo::GeneratorOptions rec;
      rec.recorder.compression_level = dataset::kDefaultCompressionLevel;
      demo::DemoGenerator with_images(registry, spec, rec);
      dataset::DatasetWriter writer(out_dir, with_images.Info("perf_report"));
      demo::GeneratorOptions plain;
      plain.record = false;
      demo::DemoGenerator without(registry, spec, plain);
      for (int k = 0; k < kEpisodes; ++k) {
        dataset::Episode ep;
        const double cpu0 = ProcessCpuSeconds();
        auto t0 = Clock::now();
        demo::EpisodeOutcome o = with_images.Run(k, 0, &ep);
        auto t1 = Clock::now();
        writer.WriteEpisode(ep);
        row.write += Since(t1);
        row.wall_rec += Since(t0);
        row.cpu_rec += ProcessCpuSeconds() - cpu0;
        row.floor += o.step_seconds + o.render_seconds;  // mj_step (controller steps) + rendering
        row.step += o.step_seconds;
        row.plan += o.plan_seconds;
        row.render_color += o.render_color_seconds;
        row.render_seg += o.render_segmentation_seconds;
        row.encode += o.encode_seconds;
        row.record_other += o.record_seconds - o.render_seconds - o.encode_seconds;
        row.sim += o.sim_seconds;
        row.frames += o.frames;
        row.bytes += std::filesystem::file_size(writer.EpisodePath(k));
        row.wall_plain += without.Run(k, 0, nullptr).wall_seconds;
        ++row.n;
      }
      demo_rows.push_back(row);
    }
    std::filesystem::remove_all(out_dir);
  }

  // 7. Demonstrations per minute: `decobench generate` with one worker and with one per core.
  struct Throughput {
    int workers = 0, episodes = 0, exit_code = 0;
    double wall = 0, cpu = 0, available = 0;
    std::string load;
  };
  std::vector<Throughput> throughput;
  const std::string kThroughputTask = "take_item_out_of_drawer";
  const int cores = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  if (throughput_episodes <= 0) throughput_episodes = 2 * cores;
  for (int workers : {1, cores}) {
    auto dir = std::filesystem::temp_directory_path() / fmt::format("decobench_perf_w{}", workers);
    std::filesystem::remove_all(dir);
    Throughput t;
    t.workers = workers;
    t.episodes = throughput_episodes;
    t.load = LoadAverage();
    t.available = AvailableCores(cores);
    const std::string command = fmt::format(
        "{} generate --task {} --episodes {} --seed 0 --out {} --workers {} > /dev/null 2>&1",
        DecobenchPath().string(), kThroughputTask, throughput_episodes, dir.string(), workers);
    const double cpu0 = ChildrenCpuSeconds();
    const auto t0 = Clock::now();
    const int status = std::system(command.c_str());
    t.wall = Since(t0);
    t.cpu = ChildrenCpuSeconds() - cpu0;
    t.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throughput.push_back(t);
    std::filesystem::remove_all(dir);
    if (cores == 1) break;
  }

  std::ostringstream md;
  md << "# DeCoBench performance\n\n";
  md << "Produced by `build/bench/perf_report --out results/perf.md` (see README, \"Benchmarks\"). "
        "Do not edit by hand; re-run after changing the code it measures.\n\n";
  md << "## Machine\n\n" << MachineDescription(start_load) << "\n";
  md << "## Foundation: simulation, rendering, kinematics, planning\n\n";
  md << "| measurement | value | target | verdict |\n|---|---|---|---|\n";
  for (const auto& r : rows) md << "| " << r.what << " | " << r.value << " | " << r.target << " | " << r.verdict << " |\n";
  md << "\nScene: `assets/scenes/workspace.xml` (Panda + table) for stepping, IK and planning; "
        "`tests/data/robot/grasp_objects.xml` (two objects) and the drawer scene for rendering. Medians over "
        "repeated runs; the controller ratio compares interleaved runs of the same loop.\n";

  md << fmt::format(
      "\n## Scripted demonstrations (source tasks)\n\n"
      "One core (rendering in the calling thread); {} episodes each; four cameras (RGB + depth + "
      "mask, 128 × 128) at 20 Hz, compressed while recording (deflate level {}) and written to "
      "HDF5, versus the same episodes without recording. Seconds are wall time per demonstration "
      "(run + write), CPU the process's CPU time for the same. The floor is the time spent inside "
      "physics stepping plus rendering the recorded frames; target: generation ≤ 1.5 × floor, and "
      "a 6-cycle source task ≤ 4 s of one core.\n\n"
      "| source task | cycles | sim s / demo | frames / demo | recorded: s / demo | CPU s / demo | "
      "floor s | ratio to floor | without recording: s / demo | MB / demo |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n",
      kEpisodes, dataset::kDefaultCompressionLevel);
  for (const auto& r : demo_rows) {
    md << fmt::format("| {} | {} | {:.1f} | {:.0f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.1f} |\n",
                      r.task, r.cycles, r.sim / r.n, 1.0 * r.frames / r.n, r.wall_rec / r.n,
                      r.cpu_rec / r.n, r.floor / r.n, r.wall_rec / r.floor, r.wall_plain / r.n,
                      r.bytes / r.n / 1e6);
  }
  for (const auto& r : demo_rows) {
    if (r.cycles != 6) continue;
    const double cpu = r.cpu_rec / r.n;
    md << fmt::format(
        "\n**6-cycle source task ({}): {:.2f} CPU s and {:.2f} wall s per demonstration "
        "(target ≤ 4 CPU s of one core: {}).**\n",
        r.task, cpu, r.wall_rec / r.n, cpu <= 4.0 ? "met" : "NOT met");
  }
  md << "\nWhere the recorded runs' wall time goes, seconds per demonstration (physics = the "
        "controller steps; planning = skill logic, IK and RRT-Connect between keyframes; low-dim "
        "= per-frame state, poses and the simulator state; other = episode set-up and judging):\n\n"
        "| source task | physics | planning | RGB + depth passes | segmentation passes | "
        "compression | low-dim | HDF5 write | other | total |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : demo_rows) {
    const double n = r.n;
    const double other = r.wall_rec - r.step - r.plan - r.render_color - r.render_seg - r.encode -
                         r.record_other - r.write;
    md << fmt::format(
        "| {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n",
        r.task, r.step / n, r.plan / n, r.render_color / n, r.render_seg / n, r.encode / n,
        r.record_other / n, r.write / n, other / n, r.wall_rec / n);
  }

  md << fmt::format(
      "\n## Demonstrations per minute\n\n"
      "`decobench generate --task {} --episodes {} --workers N` (four cameras, 20 Hz; process "
      "start, writing and the final merge included), one worker versus one per core ({} cores), in "
      "this run. CPU is the user + system time of the worker processes; cores used = CPU s / wall "
      "s. The speed-up is bounded by the cores other processes leave free: \"cores free\" is "
      "what {} spinning threads of this program got just before the run (CPU s over wall s; {} "
      "on an idle machine).\n\n"
      "| workers | demos | wall s | demos / min | CPU s / demo | cores used | cores free before | "
      "load average before | exit |\n|---|---|---|---|---|---|---|---|---|\n",
      kThroughputTask, throughput_episodes, cores, cores, cores);
  for (const auto& t : throughput) {
    md << fmt::format("| {} | {} | {:.1f} | {:.1f} | {:.2f} | {:.2f} | {:.2f} | {} | {} |\n",
                      t.workers, t.episodes, t.wall, 60.0 * t.episodes / t.wall,
                      t.cpu / t.episodes, t.cpu / t.wall, t.available, t.load, t.exit_code);
  }
  if (throughput.size() == 2) {
    md << fmt::format("\nSpeed-up with {} workers: {:.2f}×.\n", cores,
                      throughput[0].wall / throughput[1].wall);
  }
  md << "\nLoad average when the run ended: " << LoadAverage() << ".\n";

  md << CompanionSection(out);

  std::filesystem::create_directories(out.parent_path().empty() ? "." : out.parent_path());
  std::filesystem::path tmp = out;
  tmp += ".tmp";
  {
    std::ofstream f(tmp);
    f << md.str();
  }
  std::filesystem::rename(tmp, out);
  std::cout << md.str();
  return 0;
}
