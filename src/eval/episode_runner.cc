#include <decobench/config.h>
#include <decobench/deco/plan_monitor.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/scene_perception.h>
#include <decobench/decompose/atomic_checks.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/render/episode_video.h>
#include <decobench/eval/perturbation.h>
#include <decobench/policy/observation.h>
#include <decobench/render/png_io.h>
#include <decobench/render/renderer.h>

#include <fmt/format.h>

#include <algorithm>

#include <chrono>
#include <stdexcept>

namespace decobench::eval {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A remote policy that could not be used (unreachable, connection lost, no answer in time): the
// episode says nothing about the policy (docs/evaluation.md, "Infrastructure failures").
bool IsInfrastructure(policy::PolicyStatus status) {
  return status == policy::PolicyStatus::kTimeout || status == policy::PolicyStatus::kDisconnected;
}

// A planner server that could not be used: unreachable, I/O error, HTTP error, no answer in time.
bool IsInfrastructure(deco::PlanStatus status) {
  return status == deco::PlanStatus::kTimeout || status == deco::PlanStatus::kTransportError;
}

// The library's goal statistics for an atomic task with `fields`: the variation labelled with
// the same fields, else the task's statistics over every variation; null when it has none.
const decompose::PoseStats* LibraryGoal(const decompose::InstructionLibraryFile& library,
                                        const std::string& task, const task::Fields& fields) {
  auto it = library.tasks.find(task);
  if (it == library.tasks.end() || it->second.goal_in_frame.count == 0) return nullptr;
  for (const decompose::LibraryVariation& v : it->second.variations) {
    bool same = v.goal_in_frame.count > 0;
    for (const auto& [key, value] : v.fields) {
      auto f = fields.find(key);
      same = same && f != fields.end() && f->second == value;
    }
    if (same) return &v.goal_in_frame;
  }
  return &it->second.goal_in_frame;
}

// Tiles equally sized RGB images into rows of at most `columns`.
std::vector<std::uint8_t> ContactSheet(const std::vector<std::vector<std::uint8_t>>& images,
                                       int width, int height, int columns, int& sheet_width,
                                       int& sheet_height) {
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n);
  const int rows = (n + cols - 1) / cols;
  sheet_width = cols * width;
  sheet_height = rows * height;
  std::vector<std::uint8_t> sheet(static_cast<size_t>(sheet_width) * sheet_height * 3, 255);
  for (int i = 0; i < n; ++i) {
    const int x0 = (i % cols) * width, y0 = (i / cols) * height;
    for (int y = 0; y < height; ++y) {
      std::copy_n(&images[i][static_cast<size_t>(y) * width * 3], width * 3,
                  &sheet[(static_cast<size_t>(y0 + y) * sheet_width + x0) * 3]);
    }
  }
  return sheet;
}

}  // namespace

const char* FactsModeName(FactsMode mode) {
  return mode == FactsMode::kGroundTruth ? "ground-truth" : "perceived";
}

std::optional<FactsMode> ParseFactsMode(const std::string& name) {
  if (name == "perceived") return FactsMode::kPerceived;
  if (name == "ground-truth") return FactsMode::kGroundTruth;
  return std::nullopt;
}

struct EpisodeRunner::Impl {
  const task::TaskRegistry& registry;
  const task::TaskSpec& spec;
  const deco::InstructionLibrary& library;
  deco::Planner* planner;
  RunnerOptions options;
  sim::ModelPtr model;
  task::BoundTask bound;
  sim::Simulation sim;
  motion::KeyframeExecutor executor;
  render::Renderer renderer;
  policy::ObservationSource source;
  std::unique_ptr<policy::Policy> policy;
  deco::SkillChainer chainer;
  deco::ScenePerception perception;  // the episode's perceived facts (FactsMode::kPerceived)
  std::unique_ptr<decompose::AtomicChecks> goal_frames;  // made when a library goal is needed
  std::filesystem::path frames_dir;                     // "" = no pictures
  std::filesystem::path video_path;                     // "" = no video
  render::VideoOptions video_options;
  std::unique_ptr<render::EpisodeVideo> video;  // this episode's video, while it runs
  robot::StepObserver step_observer;    // the video's per-step hook; null without a video
  bool infrastructure = false;  // the episode ended because a server could not be used
  std::vector<std::vector<std::uint8_t>> frames;        // front camera at each keyframe
  int frame_width = 0, frame_height = 0;
  bool perceiving = false;  // this episode's DeCo reads perceived facts
  SkillObserver skill_observer;
  // This episode's perturbations: which fired, and the clock and skill count they watch.
  std::vector<bool> fired;
  double episode_start = 0.0;
  int skills_completed = 0;
  std::uint64_t episode_seed = 0;
  int episode_variation = 0;

  Impl(const task::TaskRegistry& registry_in, const task::TaskSpec& spec_in,
       const deco::InstructionLibrary& library_in, const PolicyFactory& make_policy,
       deco::Planner* planner_in, RunnerOptions options_in, sim::ModelPtr model_in)
      : registry(registry_in),
        spec(spec_in),
        library(library_in),
        planner(planner_in),
        options(std::move(options_in)),
        model(model_in),
        bound(spec_in, model_in),
        sim(model_in),
        executor(sim, options.executor),
        renderer(model_in),
        source(sim, &renderer,
               [&] {
                 auto cameras = render::RlbenchCameras();
                 for (auto& c : cameras) c.width = c.height = options.image_size;
                 return cameras;
               }()),
        chainer({}, options.chaining),
        perception(deco::SegmentationLabels::FromModel(model_in->get())) {
    policy = make_policy(sim);
    if (!policy) throw std::invalid_argument("EpisodeRunner: the policy factory returned null");
    if (options.deco && planner == nullptr) {
      throw std::invalid_argument("EpisodeRunner: DeCo needs a planner");
    }
  }

  // The current observation; its front camera is kept when pictures are asked for. The cameras
  // are rendered only when someone looks at them: the policy, the pictures, or the caller
  // (`cameras_needed`: the planner's images, chaining's cost map).
  policy::Observation Capture(bool cameras_needed = false) {
    const bool cameras = cameras_needed || policy->UsesImages() || !frames_dir.empty();
    policy::Observation obs = source.Capture(cameras);
    if (perceiving && cameras) perception.Update(obs);
    if (!frames_dir.empty() && !obs.cameras.empty() && !obs.cameras[0].rgb.empty()) {
      frames.push_back(obs.cameras[0].rgb);
      frame_width = obs.cameras[0].width;
      frame_height = obs.cameras[0].height;
    }
    return obs;
  }

  // Writes the kept pictures of the episode: frame_000.png, ... and sheet.png.
  void WriteFrames() {
    if (frames_dir.empty() || frames.empty()) return;
    std::filesystem::create_directories(frames_dir);
    for (size_t i = 0; i < frames.size(); ++i) {
      render::WriteRgbPng(frames_dir / fmt::format("frame_{:03d}.png", i), frames[i], frame_width,
                          frame_height);
    }
    int w = 0, h = 0;
    const std::vector<std::uint8_t> sheet = ContactSheet(frames, frame_width, frame_height, 8, w, h);
    render::WriteRgbPng(frames_dir / "sheet.png", sheet, w, h);
    frames.clear();
  }

  // Opens this episode's video when one is asked for (SetVideo) and records its first frame; the
  // video's hook then sees every physics step of the episode's moves.
  void StartVideo(int variation, const std::string& instruction) {
    video.reset();
    step_observer = nullptr;
    if (video_path.empty()) return;
    render::VideoOptions o = video_options;
    o.image_size = options.image_size;
    video = std::make_unique<render::EpisodeVideo>(video_path, model, o);
    render::VideoOverlay& overlay = video->overlay();
    overlay.title = fmt::format("{} v{}  {}{}", spec.id, variation, policy->Name(),
                                options.deco ? " + DeCo" : " alone");
    overlay.instruction = instruction;
    overlay.skill = options.deco ? "planning" : instruction;
    video->Start(sim);
    step_observer = [this](const sim::Simulation& s) { video->Observe(s); };
  }

  // The monitor's goal from the decomposition library for `step`, in the current state; nullopt
  // when there is no library or it has no goal for the step's task (or this scene lacks the frame).
  std::optional<Pose> LibraryGoalPose(const deco::PlannedStep& step, MonitorOptions& tolerances) {
    if (!options.goal_library) return std::nullopt;
    const decompose::PoseStats* stats = LibraryGoal(*options.goal_library, step.task, step.fields);
    if (stats == nullptr) return std::nullopt;
    if (!goal_frames) goal_frames = std::make_unique<decompose::AtomicChecks>(registry, model);
    Pose frame;
    try {
      frame = goal_frames->GoalFrame(sim, step.task, step.fields);
    } catch (const std::exception&) {
      return std::nullopt;  // the frame's object is not in this scene: the cycle alone counts
    }
    tolerances.position_tolerance =
        std::max(options.monitor.position_tolerance, 2.0 * stats->position_std.norm());
    tolerances.rotation_tolerance = std::max(options.monitor.rotation_tolerance,
                                             2.0 * stats->orientation_std_deg * M_PI / 180.0);
    return frame * Pose{stats->position_mean, stats->orientation_mean};
  }

  // The policy's reply; an exception thrown by an in-process policy ends only this episode.
  policy::PolicyReply Act(const policy::Observation& obs) {
    try {
      return policy->Act(obs);
    } catch (const std::exception& e) {
      return {policy::PolicyStatus::kError, {}, fmt::format("the policy threw: {}", e.what())};
    }
  }

  // Calls a policy reset; "" or why it threw.
  template <typename F>
  std::string Reset(F&& reset) {
    try {
      reset();
      return "";
    } catch (const std::exception& e) {
      return fmt::format("policy_error: error: the policy threw on reset: {}", e.what());
    }
  }

  // Executes one policy action; false (with `why`) when the executor refused or failed it.
  bool Execute(const policy::PolicyAction& action, std::string& why) {
    const motion::ExecutionResult r =
        executor.Execute(policy::ToKeyframeAction(action), step_observer);
    if (r.ok()) return true;
    why = fmt::format("execution_failed: {}: {}", motion::ExecutionStatusName(r.status), r.message);
    return false;
  }

  // The plan's steps as half skills: each atomic step's closing then opening half, named
  // <task>_half1 / _half2 like the decomposition's datasets. "" or why a step has no halves.
  std::string HalfSteps(const std::vector<deco::PlannedStep>& steps,
                        std::vector<deco::PlannedStep>& halves) const {
    for (const deco::PlannedStep& step : steps) {
      const std::vector<std::string> texts = registry.Get(step.task).HalfInstructionsFor(step.fields);
      if (texts.size() != 2) {
        return fmt::format("atomic task '{}' has {} half instructions (half_instructions in its "
                           "YAML must list the closing and the opening half)",
                           step.task, texts.size());
      }
      for (int k = 0; k < 2; ++k) {
        halves.push_back({fmt::format("{}_half{}", step.task, k + 1), step.fields, texts[k]});
      }
    }
    return "";
  }

  std::string deco_facts_name() const { return FactsModeName(options.facts); }

  // The body the perception last saw in the gripper, for chaining's cost map.
  std::vector<int> PerceivedHeldBodies() const {
    const std::string& held = perception.facts().held_object;
    if (held.empty()) return {};
    const int body = mj_name2id(model->get(), mjOBJ_BODY, held.c_str());
    return body >= 0 ? std::vector<int>{body} : std::vector<int>{};
  }

  // Applies the perturbations that are due: at_time ones whose time has come, after_skill ones
  // once their count of completed skills is reached. Each fires once per episode.
  void FirePerturbations(EpisodeRecord& record) {
    const auto& list = bound.Perturbations(episode_variation);
    for (size_t k = 0; k < list.size(); ++k) {
      const task::BoundPerturbation& p = list[k];
      const bool due = p.trigger == task::PerturbationSpec::Trigger::kAtTime
                           ? sim.time() - episode_start >= p.at_time
                           : skills_completed >= p.after_skill;
      if (fired[k] || !due) continue;
      fired[k] = true;
      PerturbationEvent event;
      event.index = static_cast<int>(k);
      event.sim_seconds = sim.time() - episode_start;
      event.skills_completed = skills_completed;
      event.description = p.description;
      std::mt19937_64 rng(PerturbationSeed(episode_seed, static_cast<int>(k)));
      event.error = ApplyPerturbation(p, sim, executor, rng);
      record.perturbations.push_back(event);
      if (!frames_dir.empty()) Capture();  // a picture of the disturbed scene
    }
  }

  // The scene facts DeCo plans from now: perceived from a fresh observation, or read from the
  // simulator (--facts ground-truth).
  deco::SceneFacts FactsNow() {
    if (!perceiving) return deco::SceneFactsFromSimulation(sim);
    perception.Update(source.Capture(true));
    return perception.facts();
  }

  // How a plan's execution ended.
  enum class PlanEnd { kCompleted, kFailed, kDiverged };

  // DeCo's scheduler: every planned skill in order, each until the monitor says it is complete.
  // Closed-loop (`expected` non-null), the scene is perceived after every skill and a difference
  // from the expected facts ends the plan with kDiverged, `diverged` saying what differs.
  PlanEnd RunPlan(const std::vector<deco::PlannedStep>& steps, EpisodeRecord& record,
                  const deco::PlanMonitor* expected, std::string& diverged) {
    for (size_t i = 0; i < steps.size(); ++i) {
      const auto t0 = Clock::now();
      const double sim0 = sim.time();
      SkillOutcome outcome;
      outcome.instruction = steps[i].instruction;
      outcome.task = steps[i].task;
      std::string why = Reset([&] { policy->ResetSkill(steps[i].instruction); });
      MonitorOptions tolerances = options.monitor;
      if (options.half_interactions) tolerances.required_gripper_changes = 1;
      std::optional<Pose> library_goal = LibraryGoalPose(steps[i], tolerances);
      SkillMonitor monitor(tolerances, executor.GripperOpen());
      if (video) {
        video->overlay().skill = steps[i].instruction;
        video->overlay().skill_index = static_cast<int>(i);
        video->overlay().skills = static_cast<int>(steps.size());
      }
      while (outcome.keyframes < options.skill_keyframe_budget && why.empty()) {
        // Chained from the previous skill's end: also the first skill of a re-plan.
        const bool chaining = (i > 0 || skills_completed > 0) && outcome.keyframes == 0 &&
                              options.chaining.num_poses > 0;
        FirePerturbations(record);
        const policy::Observation obs = Capture(chaining);
        const policy::PolicyReply reply = Act(obs);
        if (!reply.ok()) {
          why = fmt::format("policy_error: {}: {}", policy::PolicyStatusName(reply.status),
                            reply.detail);
          infrastructure = infrastructure || IsInfrastructure(reply.status);
          break;
        }
        // Spatially-aware chaining: from the previous skill's goal pose to this skill's first
        // keyframe (its start pose), through K collision-free poses of the cost map's path.
        if (chaining) {
          const deco::ChainingResult chained =
              perceiving ? chainer.ChainHolding(executor, obs.cameras, PerceivedHeldBodies(),
                                                executor.TcpPose(), reply.action.tcp_pose,
                                                step_observer)
                         : chainer.Chain(executor, obs.cameras, executor.TcpPose(),
                                         reply.action.tcp_pose, step_observer);
          if (!chained.ok()) {
            why = fmt::format("chaining_failed: {}", chained.message);
            break;
          }
        }
        if (reply.action.goal_pose) {
          monitor.SetGoal(*reply.action.goal_pose);
          outcome.goal_source = "policy";
        }
        ++outcome.keyframes;
        if (video) video->overlay().keyframe = record.keyframes + outcome.keyframes;
        if (!Execute(reply.action, why)) break;
        if (library_goal && outcome.goal_source != "policy") {
          // Relative to the object as it is now (a drawer handle moves with the drawer).
          library_goal = LibraryGoalPose(steps[i], tolerances);
          if (library_goal) {
            monitor.SetGoal(*library_goal);
            outcome.goal_source = "library";
          }
        }
        monitor.Observe(executor.GripperOpen(), executor.TcpPose());
        if (monitor.Complete()) break;
      }
      if (why.empty() && !monitor.Complete()) {
        why = fmt::format("budget_exhausted: {} keyframes; {}", outcome.keyframes,
                          monitor.Pending());
      }
      outcome.status = why.empty() ? "completed" : why.substr(0, why.find(':'));
      outcome.reason = why;
      outcome.sim_seconds = sim.time() - sim0;
      outcome.wall_seconds = Since(t0);
      record.keyframes += outcome.keyframes;
      record.skills.push_back(outcome);
      if (!why.empty()) {
        record.failure_reason = fmt::format("skill {} ({}): {}", i, steps[i].task, why);
        return PlanEnd::kFailed;
      }
      ++skills_completed;
      FirePerturbations(record);
      if (skill_observer) {
        perception.Update(source.Capture(true));
        skill_observer(static_cast<int>(i), steps[i].task, perception.facts(),
                       deco::SceneFactsFromSimulation(sim));
      }
      if (expected != nullptr) {
        const std::string mismatch = expected->Mismatch(static_cast<int>(i), FactsNow());
        if (!mismatch.empty()) {
          diverged = fmt::format("after skill {} ({}): {}", i, steps[i].task, mismatch);
          return PlanEnd::kDiverged;
        }
      }
    }
    return PlanEnd::kCompleted;
  }

  // The policy alone: conditioned on the task's instruction until it succeeds or its budget ends.
  void RunAlone(int variation, const std::string& instruction, EpisodeRecord& record) {
    const auto t0 = Clock::now();
    const double sim0 = sim.time();
    SkillOutcome outcome;
    outcome.instruction = instruction;
    const int chain = std::max<size_t>(1, registry.Steps(spec, variation).size());
    const int budget = chain * options.keyframes_per_chain_step;
    std::string why = Reset([&] { policy->ResetSkill(instruction); });
    if (video) video->overlay().skill = instruction;
    while (why.empty() && outcome.keyframes < budget && !bound.Succeeded(sim, variation)) {
      FirePerturbations(record);  // at_time ones (no skills are counted without DeCo)
      const policy::PolicyReply reply = Act(Capture());
      if (!reply.ok()) {
        why = fmt::format("policy_error: {}: {}", policy::PolicyStatusName(reply.status),
                          reply.detail);
        infrastructure = infrastructure || IsInfrastructure(reply.status);
        break;
      }
      ++outcome.keyframes;
      if (video) video->overlay().keyframe = outcome.keyframes;
      if (!Execute(reply.action, why)) break;
    }
    outcome.status = why.empty() ? "ended" : why.substr(0, why.find(':'));
    outcome.reason = why;
    outcome.sim_seconds = sim.time() - sim0;
    outcome.wall_seconds = Since(t0);
    record.keyframes = outcome.keyframes;
    record.skills.push_back(outcome);
    if (!why.empty()) record.failure_reason = why;
  }

  EpisodeRecord Run(int variation, std::uint64_t init_seed, const std::string& instruction) {
    const auto t0 = Clock::now();
    infrastructure = false;
    EpisodeRecord record;
    record.task = spec.id;
    record.kind = task::TaskKindName(spec.kind);
    record.variation = variation;
    record.variation_name = spec.variations.at(variation).name;
    record.init_seed = init_seed;
    record.instruction = instruction;
    record.policy = policy->Name();
    record.deco = options.deco;
    record.facts = options.deco ? deco_facts_name() : "";
    record.closed_loop = options.deco && options.closed_loop;
    perceiving = options.deco && options.facts == FactsMode::kPerceived;
    perception.Reset(instruction);

    bound.ApplyInitialState(sim, variation, init_seed);
    executor.ResetToSimulation();
    executor.Idle(options.settle_steps);
    const double sim_start = sim.time();
    fired.assign(bound.Perturbations(variation).size(), false);
    episode_start = sim_start;
    skills_completed = 0;
    episode_seed = init_seed;
    episode_variation = variation;
    const std::string reset_error = Reset([&] { policy->ResetEpisode(); });
    StartVideo(variation, instruction);

    if (!reset_error.empty()) {
      record.failure_reason = reset_error;
    } else if (options.deco) {
      record.planner = planner->Name();
      for (int attempt = 0; attempt <= options.max_replans; ++attempt) {
        deco::PlannerObservation observation;
        FirePerturbations(record);
        const policy::Observation obs = Capture(/*cameras_needed=*/true);  // perceives it
        observation.facts =
            perceiving ? perception.facts() : deco::SceneFactsFromSimulation(sim);
        for (const render::CameraFrame& frame : obs.cameras) {
          observation.images.push_back({frame.name, frame.width, frame.height, frame.rgb});
        }
        deco::PlanResult plan = planner->Plan(instruction, observation, library);
        std::string half_error;
        if (options.half_interactions && plan.ok()) {
          std::vector<deco::PlannedStep> halves;
          half_error = HalfSteps(plan.steps, halves);
          plan.steps = std::move(halves);
        }
        if (attempt == 0) {
          for (const deco::PlannedStep& step : plan.steps) record.plan.push_back(step.instruction);
        } else {
          record.replans = attempt;
          // A re-plan that finds the goal already reached ends the episode (judged below).
          if (plan.status == deco::PlanStatus::kAlreadySatisfied) break;
        }
        if (!half_error.empty()) {
          record.failure_reason = "plan_failed: no_half_instructions: " + half_error;
          break;
        }
        if (!plan.ok()) {
          infrastructure = infrastructure || IsInfrastructure(plan.status);
          record.failure_reason =
              fmt::format("plan_failed: {}: {} (scene: {})", deco::PlanStatusName(plan.status),
                          plan.detail, deco::DescribeFacts(observation.facts));
          break;
        }
        record.failure_reason.clear();
        std::optional<deco::PlanMonitor> expected;
        if (options.closed_loop) expected.emplace(observation.facts, plan.steps, library);
        std::string diverged;
        const PlanEnd end =
            RunPlan(plan.steps, record, expected ? &*expected : nullptr, diverged);
        if (end == PlanEnd::kCompleted) break;
        const std::string& cause = end == PlanEnd::kDiverged ? diverged : record.failure_reason;
        if (attempt < options.max_replans) {
          record.replan_reasons.push_back(cause);
        } else if (end == PlanEnd::kDiverged) {
          // Out of re-plans: the episode is judged as it stands.
          record.failure_reason = "closed_loop: out of re-plans; last difference " + cause;
        }
      }
    } else {
      RunAlone(variation, instruction, record);
    }

    if (!frames_dir.empty()) Capture();  // the final state
    WriteFrames();
    record.success = bound.Succeeded(sim, variation);
    if (record.success) {
      record.failure_reason.clear();
    } else if (record.failure_reason.empty()) {
      record.failure_reason = "predicate_false: " + bound.ExplainSuccess(sim, variation);
    }
    record.status = record.success   ? kStatusSuccess
                    : infrastructure ? kStatusInfrastructure
                                     : kStatusFailure;
    if (video) {
      video->Finish(sim, record.success, record.failure_reason);
      video.reset();
      step_observer = nullptr;
    }
    record.sim_seconds = sim.time() - sim_start;
    record.wall_seconds = Since(t0);
    return record;
  }
};

EpisodeRunner::EpisodeRunner(const task::TaskRegistry& registry, const task::TaskSpec& spec,
                             const deco::InstructionLibrary& library,
                             const PolicyFactory& make_policy, deco::Planner* planner,
                             RunnerOptions options)
    : impl_(std::make_unique<Impl>(registry, spec, library, make_policy, planner,
                                   std::move(options), task::LoadSceneModel(spec, kAssetDir))) {}

EpisodeRunner::~EpisodeRunner() = default;

EpisodeRecord EpisodeRunner::Run(int variation, std::uint64_t init_seed,
                                 const std::string& instruction) {
  return impl_->Run(variation, init_seed, instruction);
}

const sim::Simulation& EpisodeRunner::simulation() const { return impl_->sim; }

void EpisodeRunner::SetSkillObserver(SkillObserver observer) {
  impl_->skill_observer = std::move(observer);
}

void EpisodeRunner::SetVideo(const std::filesystem::path& path,
                             const render::VideoOptions& options) {
  impl_->video_path = path;
  impl_->video_options = options;
}

void EpisodeRunner::SetFramesDirectory(const std::filesystem::path& directory) {
  impl_->frames_dir = directory;
  impl_->frames.clear();
}

}  // namespace decobench::eval
