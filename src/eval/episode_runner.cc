#include <decobench/config.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/policy/observation.h>
#include <decobench/render/renderer.h>

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

namespace decobench::eval {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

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
        chainer({}, options.chaining) {
    policy = make_policy(sim);
    if (!policy) throw std::invalid_argument("EpisodeRunner: the policy factory returned null");
    if (options.deco && planner == nullptr) {
      throw std::invalid_argument("EpisodeRunner: DeCo needs a planner");
    }
  }

  // Executes one policy action; false (with `why`) when the executor refused or failed it.
  bool Execute(const policy::PolicyAction& action, std::string& why) {
    const motion::ExecutionResult r = executor.Execute(policy::ToKeyframeAction(action));
    if (r.ok()) return true;
    why = fmt::format("execution_failed: {}: {}", motion::ExecutionStatusName(r.status), r.message);
    return false;
  }

  // DeCo's scheduler: every planned skill in order, each until the monitor says it is complete.
  void RunPlan(const std::vector<deco::PlannedStep>& steps, EpisodeRecord& record) {
    for (size_t i = 0; i < steps.size(); ++i) {
      const auto t0 = Clock::now();
      const double sim0 = sim.time();
      SkillOutcome outcome;
      outcome.instruction = steps[i].instruction;
      outcome.task = steps[i].task;
      policy->ResetSkill(steps[i].instruction);
      SkillMonitor monitor(options.monitor, executor.GripperOpen());
      std::string why;
      while (outcome.keyframes < options.skill_keyframe_budget && why.empty()) {
        const policy::Observation obs = source.Capture();
        const policy::PolicyReply reply = policy->Act(obs);
        if (!reply.ok()) {
          why = fmt::format("policy_error: {}: {}", policy::PolicyStatusName(reply.status),
                            reply.detail);
          break;
        }
        // Spatially-aware chaining: from the previous skill's goal pose to this skill's first
        // keyframe (its start pose), through K collision-free poses of the cost map's path.
        if (i > 0 && outcome.keyframes == 0 && options.chaining.num_poses > 0) {
          const deco::ChainingResult chained =
              chainer.Chain(executor, obs.cameras, executor.TcpPose(), reply.action.tcp_pose);
          if (!chained.ok()) {
            why = fmt::format("chaining_failed: {}", chained.message);
            break;
          }
        }
        if (reply.action.goal_pose) monitor.SetGoal(*reply.action.goal_pose);
        ++outcome.keyframes;
        if (!Execute(reply.action, why)) break;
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
        return;
      }
    }
  }

  // The policy alone: conditioned on the task's instruction until it succeeds or its budget ends.
  void RunAlone(int variation, const std::string& instruction, EpisodeRecord& record) {
    const auto t0 = Clock::now();
    const double sim0 = sim.time();
    SkillOutcome outcome;
    outcome.instruction = instruction;
    const int chain = std::max<size_t>(1, registry.Steps(spec, variation).size());
    const int budget = chain * options.keyframes_per_chain_step;
    policy->ResetSkill(instruction);
    std::string why;
    while (outcome.keyframes < budget && !bound.Succeeded(sim, variation)) {
      const policy::PolicyReply reply = policy->Act(source.Capture());
      if (!reply.ok()) {
        why = fmt::format("policy_error: {}: {}", policy::PolicyStatusName(reply.status),
                          reply.detail);
        break;
      }
      ++outcome.keyframes;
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
    EpisodeRecord record;
    record.task = spec.id;
    record.kind = task::TaskKindName(spec.kind);
    record.variation = variation;
    record.variation_name = spec.variations.at(variation).name;
    record.init_seed = init_seed;
    record.instruction = instruction;
    record.policy = policy->Name();
    record.deco = options.deco;

    bound.ApplyInitialState(sim, variation, init_seed);
    executor.ResetToSimulation();
    executor.Idle(options.settle_steps);
    const double sim_start = sim.time();
    policy->ResetEpisode();

    if (options.deco) {
      record.planner = planner->Name();
      deco::PlannerObservation observation;
      observation.facts = deco::SceneFactsFromSimulation(sim);
      const policy::Observation obs = source.Capture();
      for (const render::CameraFrame& frame : obs.cameras) {
        observation.images.push_back({frame.name, frame.width, frame.height, frame.rgb});
      }
      const deco::PlanResult plan = planner->Plan(instruction, observation, library);
      for (const deco::PlannedStep& step : plan.steps) record.plan.push_back(step.instruction);
      if (!plan.ok()) {
        record.failure_reason =
            fmt::format("plan_failed: {}: {} (scene: {})", deco::PlanStatusName(plan.status),
                        plan.detail, deco::DescribeFacts(observation.facts));
      } else {
        RunPlan(plan.steps, record);
      }
    } else {
      RunAlone(variation, instruction, record);
    }

    record.success = bound.Succeeded(sim, variation);
    if (record.success) {
      record.failure_reason.clear();
    } else if (record.failure_reason.empty()) {
      record.failure_reason = "predicate_false: " + bound.ExplainSuccess(sim, variation);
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

}  // namespace decobench::eval
