#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/decompose/replay.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace decobench::decompose {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

ReplayTarget TargetOfEpisode(const task::TaskRegistry& registry, const dataset::Episode& episode) {
  const std::string where = fmt::format("episode {} of '{}'", episode.index, episode.task_id);
  const auto& x = episode.extra_attributes;
  ReplayTarget t;
  auto atomic = x.find("atomic_task");
  if (atomic == x.end()) {
    // A demonstration of an atomic task itself.
    const task::TaskSpec* spec = registry.Find(episode.task_id);
    if (!spec || spec->kind != task::TaskKind::kAtomic) {
      throw std::invalid_argument(fmt::format(
          "{}: neither a decomposed episode (no 'atomic_task' attribute) nor one of an atomic task", where));
    }
    t.atomic_task = spec->id;
    t.fields = spec->FieldsOf(episode.variation);
    return t;
  }
  t.atomic_task = atomic->second;
  if (!registry.Find(t.atomic_task)) {
    throw std::invalid_argument(
        fmt::format("{}: atomic_task '{}' is not in the task registry", where, t.atomic_task));
  }
  auto fields = x.find("fields");
  auto half = x.find("half");
  if (fields == x.end() || half == x.end()) {
    throw std::invalid_argument(fmt::format("{}: the attributes 'fields' and 'half' are required", where));
  }
  try {
    t.fields = nlohmann::json::parse(fields->second).get<task::Fields>();
    t.half = std::stoi(half->second) - 1;
  } catch (const std::exception& e) {
    throw std::invalid_argument(
        fmt::format("{}: malformed 'fields' or 'half' attribute: {}", where, e.what()));
  }
  if (t.half < -1 || t.half > 1) {
    throw std::invalid_argument(fmt::format("{}: attribute 'half' must be 0, 1 or 2", where));
  }
  return t;
}

struct Replayer::Impl {
  sim::ModelPtr model;
  sim::Simulation sim;
  motion::KeyframeExecutor executor;
  AtomicChecks checks;
  Impl(const task::TaskRegistry& registry, sim::ModelPtr m, const motion::ExecutorOptions& options)
      : model(m), sim(m), executor(sim, options), checks(registry, m) {}
};

Replayer::Replayer(const task::TaskRegistry& registry, sim::ModelPtr model, ReplayOptions options)
    : registry_(registry),
      options_(std::move(options)),
      impl_(std::make_unique<Impl>(registry, std::move(model), options_.executor)) {}

Replayer::~Replayer() = default;

ReplayOutcome Replayer::Replay(const dataset::Episode& episode) {
  const auto t0 = Clock::now();
  ReplayOutcome out;
  out.task = episode.task_id;
  out.episode = episode.index;
  if (auto it = episode.extra_attributes.find("source"); it != episode.extra_attributes.end()) {
    out.source = it->second;
  }
  std::unique_ptr<render::EpisodeVideo> video;  // SetVideo's, from the restored start state
  robot::StepObserver observer;
  auto finish = [&](std::string failure) {
    out.failure = std::move(failure);
    out.success = out.failure.empty();
    if (video) video->Finish(impl_->sim, out.success, out.failure);
    out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  };
  try {
    const ReplayTarget target = TargetOfEpisode(registry_, episode);
    if (episode.frames.empty()) return finish("the episode has no frames");
    sim::Simulation& sim = impl_->sim;
    sim.RestoreState(sim::State::Unflatten(sim.m(), episode.frames.front().sim_state));
    sim.Forward();
    impl_->executor.ResetToSimulation();
    const double start = sim.time();
    if (!video_path_.empty()) {
      video = std::make_unique<render::EpisodeVideo>(video_path_, impl_->model);
      video->overlay().title = fmt::format("{} ep{}  replay", episode.task_id, episode.index);
      video->overlay().instruction = episode.instruction;
      video->overlay().skill =
          target.atomic_task +
          (target.half < 0 ? std::string() : fmt::format(" (half {})", target.half + 1));
      video->Start(sim);
      observer = [&](const sim::Simulation& s) { video->Observe(s); };
    }
    for (size_t i = 0; i < episode.keyframes.size(); ++i) {
      const dataset::KeyframeAction& k = episode.keyframes[i];
      motion::KeyframeAction action;
      action.tcp_pose = Pose::FromXyzXyzw(k.tcp_pose);
      action.gripper_open = k.gripper_open != 0;
      action.ignore_collisions = k.ignore_collisions != 0;
      // Contact moves (collisions ignored) are the demonstrator's Cartesian lines.
      action.mode = action.ignore_collisions ? motion::MotionMode::kLinear : motion::MotionMode::kAuto;
      if (video) video->overlay().keyframe = static_cast<int>(i) + 1;
      const motion::ExecutionResult r = impl_->executor.Execute(action, observer);
      ++out.keyframes;
      if (!r.ok()) {
        out.sim_seconds = sim.time() - start;
        return finish(fmt::format("keyframe {}/{} (frame {}): {}: {}", i + 1, episode.keyframes.size(),
                                  k.frame_index, motion::ExecutionStatusName(r.status), r.message));
      }
    }
    impl_->executor.Idle(options_.settle_steps, observer);
    out.sim_seconds = sim.time() - start;
    std::string explain;
    const bool done = impl_->checks.Succeeded(sim, target.atomic_task, target.fields, &explain);
    if (target.half == 0) {
      const CheckResult engaged = impl_->checks.Engaged(sim, target.atomic_task, target.fields);
      if (!engaged.ok) return finish("closing half: " + engaged.reason);
      if (done) return finish("closing half: the task is already done: " + explain);
      return finish("");
    }
    if (!done) return finish("predicates false: " + explain);
    return finish("");
  } catch (const std::exception& e) {
    video.reset();  // an unfinished video is dropped
    return finish(fmt::format("cannot replay: {}", e.what()));
  }
}

void Replayer::SetVideo(const std::filesystem::path& path) { video_path_ = path; }

std::map<std::string, std::pair<int, int>> ReplayReport::PerTask() const {
  std::map<std::string, std::pair<int, int>> per;
  for (const auto& o : outcomes) {
    auto& [ok, total] = per[o.task];
    ok += o.success;
    ++total;
  }
  return per;
}

std::string ReplayReport::ToMarkdown(const std::string& command) const {
  std::string md = "## Replay of atomic datasets\n\n";
  md += fmt::format(
      "Produced by `{}` in {:.1f} s: each episode's recorded start state is restored, its "
      "keyframes are re-executed with the keyframe executor and the atomic task is judged "
      "on the final state.\n\n",
      command, seconds);
  md +=
      "| atomic dataset | replayed | success | rate | mean sim s | mean wall s "
      "|\n|---|---|---|---|---|---|\n";
  std::map<std::string, std::pair<double, double>> time;
  for (const auto& o : outcomes) {
    time[o.task].first += o.sim_seconds;
    time[o.task].second += o.wall_seconds;
  }
  int all_ok = 0, all = 0;
  for (const auto& [task, r] : PerTask()) {
    md += fmt::format("| {} | {} | {} | {:.1f} % | {:.1f} | {:.2f} |\n", task, r.second, r.first,
                      100.0 * r.first / r.second, time[task].first / r.second, time[task].second / r.second);
    all_ok += r.first;
    all += r.second;
  }
  md += fmt::format("\nOverall: {}/{} ({:.1f} %).\n", all_ok, all, all ? 100.0 * all_ok / all : 0.0);
  std::string failures;
  for (const auto& o : outcomes) {
    if (!o.success) {
      failures += fmt::format("- {} episode {}{}: {}\n", o.task, o.episode,
                              o.source.empty() ? "" : " (" + o.source + ")", o.failure);
    }
  }
  if (!failures.empty()) md += "\nFailures:\n\n" + failures;
  return md;
}

std::vector<fs::path> ListAtomicDatasets(const fs::path& dir, const std::string& task) {
  if (!fs::is_directory(dir)) {
    throw std::invalid_argument(fmt::format("--in {}: not a directory", dir.string()));
  }
  std::vector<fs::path> all;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".hdf5") all.push_back(e.path());
  }
  std::sort(all.begin(), all.end());
  if (all.empty()) throw std::invalid_argument(fmt::format("--in {}: no *.hdf5 datasets", dir.string()));
  if (task.empty()) return all;
  for (const auto& p : all) {
    if (p.stem() == task) return {p};
  }
  std::string known;
  for (const auto& p : all) known += " " + p.stem().string();
  throw std::invalid_argument(
      fmt::format("--task {}: no {}.hdf5 in {} (datasets:{})", task, task, dir.string(), known));
}

ReplayReport ReplayDatasets(const std::vector<fs::path>& files, const task::TaskRegistry& registry,
                            const ReplayOptions& options,
                            const std::function<void(const ReplayOutcome&)>& progress) {
  const auto t0 = Clock::now();
  ReplayReport report;
  for (const fs::path& file : files) {
    std::unique_ptr<dataset::DatasetReader> reader;
    try {
      reader = std::make_unique<dataset::DatasetReader>(file);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("cannot read atomic dataset: {}", e.what()));
    }
    sim::ModelPtr model;
    try {
      model =
          sim::Model::FromXmlString(reader->info().scene_xml, fs::path(kAssetDir) / "scenes", file.string());
    } catch (const std::exception& e) {
      throw std::runtime_error(
          fmt::format("{}: the stored scene_xml does not compile: {}", file.string(), e.what()));
    }
    Replayer replayer(registry, model, options);
    int done = 0;
    for (int index : reader->EpisodeIndices()) {
      if (options.max_episodes >= 0 && done >= options.max_episodes) break;
      dataset::Episode episode;
      try {
        episode = reader->ReadEpisode(index, /*with_images=*/false);
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("{}: episode {}: {}", file.string(), index, e.what()));
      }
      replayer.SetVideo(!options.video_dir.empty() && done < options.video_episodes
                            ? options.video_dir / file.stem() / fmt::format("ep{}.mp4", index)
                            : fs::path());
      report.outcomes.push_back(replayer.Replay(episode));
      if (progress) progress(report.outcomes.back());
      ++done;
    }
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return report;
}

}  // namespace decobench::decompose
