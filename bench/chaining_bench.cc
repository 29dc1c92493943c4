// Timing of DeCo's spatially-aware chaining on one drawer-scene transition (from above the opened
// middle drawer's tab to above the chest top): building the cost map from the four cameras'
// clouds and finding the path, medians over repetitions, printed as Markdown.
//   build/bench/chaining_bench [--reps 50] [--exec-reps 5]
// The camera frames are rendered once (rendering belongs to the observation, not to chaining).
#include <decobench/config.h>
#include <decobench/deco/chaining.h>
#include <decobench/demo/primitives.h>
#include <decobench/render/renderer.h>

#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace decobench;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of this thread (s): on a shared machine it excludes the time other processes run.
double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

template <typename Samples>
std::string Ms(const Samples& s) {
  return fmt::format("{:.2f} ms | {:.2f} ms | {:.2f} ms | {:.2f} ms", 1e3 * Quantile(s.cpu, 0.5),
                     1e3 * Quantile(s.cpu, 0.9), 1e3 * Quantile(s.wall, 0.5),
                     1e3 * Quantile(s.wall, 0.9));
}

// Drawer-domain transitions: from the open_drawer goal pose (8 cm above the opened drawer's tab)
// to three kinds of next start pose, for each drawer; each planned from that drawer's rendered
// scene and executed through the keyframe executor. One line per transition.
// Plans and executes one transition from `from` (moved to first) to `to` in `sim`, printing one
// table row; true when the target was reached without robot contact.
bool RunTransition(sim::Simulation& sim, render::Renderer& renderer, deco::SkillChainer& chainer,
                   const std::string& scene, const std::string& what, const Pose& from,
                   const Pose& to) {
  const sim::Model& model = sim.model();
  motion::KeyframeExecutor executor(sim);
  executor.Idle(50);
  if (!executor.Execute({from, true, false, motion::MotionMode::kPlanned}).ok()) {
    std::cout << "| " << scene << " | " << what << " | start pose unreachable | | | | | |\n";
    return false;
  }
  const std::vector<render::CameraFrame> frames =
      renderer.RenderAll(sim.d(), render::RlbenchCameras());
  const double c0 = CpuNow();
  chainer.Plan(frames, deco::RobotAndHeldGeoms(model.get(), {}), from, to);
  const double plan_cpu = CpuNow() - c0;
  const int robot_root = model.BodyId("panda_link0");
  int contacts = 0;
  auto watch = [&](const sim::Simulation& s) {
    for (int i = 0; i < s.d()->ncon; ++i) {
      const mjContact& c = s.d()->contact[i];
      const bool r1 = s.m()->body_rootid[s.m()->geom_bodyid[c.geom1]] == robot_root;
      const bool r2 = s.m()->body_rootid[s.m()->geom_bodyid[c.geom2]] == robot_root;
      if (r1 != r2) ++contacts;
    }
  };
  const deco::ChainingResult r = chainer.Chain(executor, frames, from, to, watch);
  const int executed = static_cast<int>(r.plan.poses.size()) - r.skipped;
  std::cout << fmt::format(
      "| {} | {} | {}{} | {:.2f} ({:.2f}) | {:.1f} | {} / {} | {} | {} |\n", scene, what,
      r.plan.search, r.plan.straight_finish ? " + straight finish" : "",
      deco::PathLength(r.plan.path), (to.position - from.position).norm(), 1e3 * plan_cpu, executed,
      r.skipped, r.ok() ? "reached" : motion::ExecutionStatusName(r.status), contacts);
  if (!r.ok())
    std::cerr << "chaining_bench: " << scene << " / " << what << ": " << r.message << "\n";
  return r.ok() && contacts == 0;
}

// Transitions of the drawer and cupboard domains, each planned from its rendered scene and
// executed through the keyframe executor (K = 6, then on to the target). Drawer: from the
// open_drawer goal pose (8 cm above the opened drawer's tab) to three next start poses.
// Cupboard: from 20 cm above each grocery on the table (top-down) to the horizontal pose 7 cm
// before the cupboard opening.
void Sweep(const sim::ModelPtr& drawer_model) {
  std::cout << "\n### Transitions of the drawer and cupboard domains (K = 6, executed)\n\n"
            << "Cost map + path: thread CPU time of one build. Contacts: robot-scene contacts "
               "during the transition.\n\n"
            << "| scene | transition | search | path m (straight m) | cost map + path CPU ms | "
               "poses executed / skipped | status | contacts |\n"
            << "|---|---|---|---|---|---|---|---|\n";
  deco::ChainingExecutionOptions execution;
  execution.move_to_target = true;
  deco::SkillChainer chainer({}, {}, execution);
  int ok = 0, total = 0;
  {
    render::Renderer renderer(drawer_model);
    for (const std::string o : {"bottom", "middle", "top"}) {
      struct Target {
        std::string name;
        std::function<Pose(const sim::Simulation&)> pose;
      };
      const std::vector<Target> targets = {
          {"above the chest top",
           [](const sim::Simulation& s) {
             const Pose top = demo::SitePose(s, "chest_top_front");
             return Pose{Eigen::Vector3d(top.position.x() - 0.05, top.position.y(), 1.233),
                         demo::TopDown(demo::Yaw(demo::BodyPose(s, "chest")))};
           }},
          {"above block_a on the table",
           [](const sim::Simulation& s) {
             return Pose{demo::BodyPose(s, "block_a").position + Eigen::Vector3d(0, 0, 0.12),
                         demo::TopDown(0.0)};
           }},
          {"above the opened drawer's front area",
           [o](const sim::Simulation& s) {
             const Pose area = demo::SitePose(s, "drawer_" + o + "_front");
             return Pose{area.position + Eigen::Vector3d(0, 0, 0.08),
                         demo::TopDown(demo::Yaw(demo::BodyPose(s, "chest")) + M_PI / 2)};
           }},
      };
      for (const Target& target : targets) {
        sim::Simulation sim(drawer_model);
        sim.Reset(drawer_model->Id(mjOBJ_KEY, "home"));
        sim.d()->qpos[drawer_model->get()
                          ->jnt_qposadr[drawer_model->JointId("drawer_" + o + "_joint")]] = 0.24;
        sim.Forward();
        const Pose tab = demo::SitePose(sim, "drawer_" + o + "_handle_site");
        const Pose from{tab.position + Eigen::Vector3d(0, 0, 0.08),
                        demo::TopDown(demo::Yaw(demo::BodyPose(sim, "chest")) + M_PI / 2)};
        ++total;
        ok += RunTransition(sim, renderer, chainer, "drawer",
                            o + " drawer opened -> " + target.name, from, target.pose(sim));
      }
    }
  }
  {
    sim::ModelPtr model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/cupboard.xml");
    render::Renderer renderer(model);
    // Tool z into the cupboard (world +x), fingers horizontal.
    Eigen::Matrix3d r;
    r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    const Eigen::Quaterniond horizontal(r);
    for (const std::string g : {"spam", "sugar", "strawberry_jello"}) {
      sim::Simulation sim(model);
      sim.Reset(model->Id(mjOBJ_KEY, "home"));
      const Pose from{demo::BodyPose(sim, g).position + Eigen::Vector3d(0, 0, 0.2),
                      demo::TopDown(M_PI / 2)};
      const Pose to{
          demo::SitePose(sim, "cupboard_opening").position + Eigen::Vector3d(-0.07, 0, 0.04),
          horizontal};
      ++total;
      ok +=
          RunTransition(sim, renderer, chainer, "cupboard",
                        "above " + g + " (top-down) -> before the opening (horizontal)", from, to);
    }
  }
  std::cout << fmt::format("\n{} of {} transitions reached their target without robot contact.\n",
                           ok, total);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 50, exec_reps = 5;
  bool sweep = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-sweep")) {
      sweep = false;
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "usage: chaining_bench [--reps N] [--exec-reps N] [--no-sweep]\n";
      return 2;
    }
    if (!std::strcmp(argv[i], "--reps")) {
      reps = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--exec-reps")) {
      exec_reps = std::atoi(argv[i + 1]);
    } else {
      std::cerr << "usage: chaining_bench [--reps N] [--exec-reps N] [--no-sweep]\n";
      return 2;
    }
    ++i;
  }
  if (reps < 1 || exec_reps < 0) {
    std::cerr << "chaining_bench: --reps must be >= 1 and --exec-reps >= 0\n";
    return 2;
  }

  std::string load = "unknown";
  if (std::ifstream in("/proc/loadavg"); in) in >> load;
  sim::ModelPtr model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/drawer.xml");
  sim::Simulation sim(model);
  sim.Reset(model->Id(mjOBJ_KEY, "home"));
  sim.d()->qpos[model->get()->jnt_qposadr[model->JointId("drawer_middle_joint")]] = 0.24;
  sim.Forward();
  motion::KeyframeExecutor executor(sim);
  executor.Idle(50);
  const Pose chest = demo::BodyPose(sim, "chest");
  const Pose tab = demo::SitePose(sim, "drawer_middle_handle_site");
  const Pose from{tab.position + Eigen::Vector3d(0, 0, 0.08),
                  demo::TopDown(demo::Yaw(chest) + M_PI / 2)};
  const Pose top = demo::SitePose(sim, "chest_top_front");
  const Pose to{Eigen::Vector3d(top.position.x() - 0.05, top.position.y(), 1.233),
                demo::TopDown(demo::Yaw(chest))};
  if (!executor.Execute({from, true, false, motion::MotionMode::kPlanned}).ok()) {
    std::cerr << "chaining_bench: could not move to the start pose\n";
    return 1;
  }
  render::Renderer renderer(model);
  const std::vector<render::CameraFrame> frames =
      renderer.RenderAll(sim.d(), render::RlbenchCameras());
  const std::vector<int32_t> excluded = deco::RobotAndHeldGeoms(model->get(), {});

  deco::CostMap map;
  const deco::ChainingOptions options;
  // Per step: wall-clock and thread CPU seconds.
  struct Samples {
    std::vector<double> wall, cpu;
  };
  Samples fuse, obstacles, target, search, transition;
  auto timed = [](Samples& samples, const auto& work) {
    const auto w0 = Clock::now();
    const double c0 = CpuNow();
    work();
    samples.cpu.push_back(CpuNow() - c0);
    samples.wall.push_back(Since(w0));
  };
  deco::ChainingPlan plan;
  Eigen::Matrix3Xf cloud;
  for (int r = 0; r < reps; ++r) {
    timed(fuse, [&] { cloud = deco::FuseObstaclePoints(frames, excluded); });
    timed(obstacles, [&] { map.SetObstacles(cloud); });
    timed(target, [&] { map.SetTargets({to.position}); });
    // PlanChaining sets the target again (cheap for one target) and searches.
    timed(search, [&] { plan = deco::PlanChaining(map, from, to, options); });
    for (auto* part : {&transition.wall, &transition.cpu}) part->push_back(0.0);
    for (const Samples* step : {&fuse, &obstacles, &search}) {
      transition.wall.back() += step->wall.back();
      transition.cpu.back() += step->cpu.back();
    }
  }
  if (!plan.ok()) {
    std::cerr << "chaining_bench: no path: " << plan.message << "\n";
    return 1;
  }
  const int points = static_cast<int>(cloud.cols());

  // Executing the chaining moves (IK + RRT-Connect + FCL + simulated tracking), from a restored
  // state each time.
  std::vector<double> execute;
  std::vector<double> sim_seconds;
  const sim::State start = sim.SaveState();
  for (int r = 0; r < exec_reps; ++r) {
    sim.RestoreState(start);
    executor.ResetToSimulation();
    const double sim_t0 = sim.time();
    const auto t0 = Clock::now();
    deco::ChainingResult result = deco::ExecuteChaining(executor, plan);
    execute.push_back(Since(t0));
    sim_seconds.push_back(sim.time() - sim_t0);
    if (!result.ok() || result.skipped) {
      std::cerr << "chaining_bench: execution: " << result.message << "\n";
    }
  }

  std::cout << "## Spatially-aware chaining\n\n"
            << fmt::format(
                   "`build/bench/chaining_bench --reps {} --exec-reps {}`. Drawer scene, one "
                   "transition: from above the opened middle drawer's tab to above the chest top "
                   "({:.2f} m apart). Cost map {} x {} x {} voxels of {:.0f} mm, blur sigma {} "
                   "voxels (kernel {} taps), weights {} target + {} obstacle; four 128 x 128 "
                   "cameras, {} obstacle points after removing the robot's, {} occupied voxels; "
                   "path: {} search, {} voxels, {:.3f} m, K = {}. One core; medians over {} "
                   "repetitions.\n\n",
                   reps, exec_reps, (to.position - from.position).norm(), map.grid().size().x(),
                   map.grid().size().y(), map.grid().size().z(), 1e3 * map.grid().voxel_size().x(),
                   map.options().obstacle_sigma_voxels,
                   2 * static_cast<int>(std::ceil(map.options().kernel_radius_sigmas *
                                                  map.options().obstacle_sigma_voxels)) +
                       1,
                   map.options().target_weight, map.options().obstacle_weight, points,
                   map.occupied_count(), plan.search, plan.voxel_path.size(),
                   deco::PathLength(plan.path), options.num_poses, reps)
            << "| step | CPU median | CPU p90 | wall median | wall p90 |\n|---|---|---|---|---|\n"
            << "| fuse the 4 point clouds (minus robot geoms) | " << Ms(fuse) << " |\n"
            << "| obstacle map: voxelise + separable Gaussian blur + normalise | " << Ms(obstacles)
            << " |\n"
            << "| target map (one target: exact per-axis distance) + normalise | " << Ms(target)
            << " |\n"
            << "| path: target + greedy descent (+ A* fallback) + smoothing + K poses | "
            << Ms(search) << " |\n"
            << "| **cost map + path, per transition** | " << Ms(transition) << " |\n";
  if (exec_reps > 0) {
    std::cout << "| executing the " << plan.poses.size()
              << " chaining moves (IK + RRT-Connect + FCL + simulated tracking; "
              << fmt::format("{:.2f}", Quantile(sim_seconds, 0.5)) << " s simulated) | | | "
              << fmt::format("{:.0f} ms | {:.0f} ms", 1e3 * Quantile(execute, 0.5),
                             1e3 * Quantile(execute, 0.9))
              << " |\n";
  }
  std::cout << fmt::format(
      "\nTarget (issue 5): chaining median <= 10 ms per transition: {} (CPU {:.2f} ms, wall "
      "{:.2f} ms; load average at the start: {}).\n",
      Quantile(transition.cpu, 0.5) <= 0.010 ? "met" : "not met",
      1e3 * Quantile(transition.cpu, 0.5), 1e3 * Quantile(transition.wall, 0.5), load);
  if (sweep) Sweep(model);
  return 0;
}
