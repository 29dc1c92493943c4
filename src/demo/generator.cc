#include <decobench/config.h>
#include <decobench/demo/generator.h>

#include <fmt/format.h>

#include <chrono>
#include <ctime>

namespace decobench::demo {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

dataset::DatasetInfo InfoFor(const sim::Model& model, const task::TaskSpec& spec,
                             const GeneratorOptions& options, const std::string& created_by) {
  dataset::DatasetInfo info;
  info.task_id = spec.id;
  info.scene_xml = model.xml();
  info.control_rate_hz = options.recorder.rate_hz;
  info.images_at_keyframes_only = options.recorder.images == ImageMode::kKeyframes;
  info.created_by = created_by;
  if (options.record && options.recorder.images != ImageMode::kNone) {
    info.cameras = DescribeCameras(model, options.recorder.cameras);
  }
  return info;
}

// SplitMix64: decorrelates (seed, k) into a well-mixed initial-state seed.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::vector<DemoStep> DemoSteps(const task::TaskRegistry& registry, const task::TaskSpec& spec, int v) {
  auto step_of = [](const task::TaskSpec& atomic, const task::Fields& fields) {
    if (atomic.skill.empty()) {
      throw task::TaskSpecError(atomic.file, 0, 0, "skill",
                                fmt::format("atomic task '{}' names no scripted skill; add `skill: <id>`", atomic.id));
    }
    auto instructions = atomic.InstructionsFor(fields);
    return DemoStep{atomic.id, atomic.skill, fields, instructions.empty() ? "" : instructions[0]};
  };
  if (spec.kind == task::TaskKind::kAtomic) return {step_of(spec, spec.FieldsOf(v))};
  std::vector<DemoStep> steps;
  for (const task::AtomicStep& s : registry.Steps(spec, v)) {
    steps.push_back(step_of(registry.Get(s.task), s.fields));
  }
  return steps;
}

EpisodePlan PlanEpisode(const task::TaskSpec& spec, int k, std::uint64_t seed) {
  const int variations = std::max(1, spec.num_variations());
  const int paraphrases = std::max<int>(1, spec.instructions.size());
  EpisodePlan p;
  p.variation = k % variations;
  p.init_seed = Mix(seed ^ Mix(static_cast<std::uint64_t>(k)));
  p.instruction_index = (k / variations) % paraphrases;
  return p;
}

DemoGenerator::DemoGenerator(const task::TaskRegistry& registry, const task::TaskSpec& spec,
                             GeneratorOptions options)
    : registry_(registry), spec_(spec), options_(std::move(options)) {
  sim::ModelPtr model = task::LoadSceneModel(spec_, kAssetDir);
  bound_ = std::make_unique<task::BoundTask>(spec_, model);
  sim_ = std::make_unique<sim::Simulation>(model);
  if (options_.record && options_.recorder.images != ImageMode::kNone) {
    renderer_ = std::make_unique<render::Renderer>(model);
  }
  executor_ = std::make_unique<motion::KeyframeExecutor>(*sim_);
  recorder_ = std::make_unique<Recorder>(*sim_, renderer_.get(),
                                         options_.record ? options_.recorder
                                                         : RecorderOptions{20.0, ImageMode::kNone, {}});
}

DemoGenerator::~DemoGenerator() = default;

dataset::DatasetInfo DescribeDataset(const task::TaskSpec& spec, const GeneratorOptions& options,
                                     const std::string& created_by) {
  return InfoFor(*task::LoadSceneModel(spec, kAssetDir), spec, options, created_by);
}

void DemoGenerator::SetVideo(const std::filesystem::path& path,
                             const render::VideoOptions& options) {
  video_path_ = path;
  video_options_ = options;
}

dataset::DatasetInfo DemoGenerator::Info(const std::string& created_by) {
  return InfoFor(sim_->model(), spec_, options_, created_by);
}

EpisodeOutcome DemoGenerator::Run(int k, std::uint64_t seed, dataset::Episode* episode) {
  const auto t0 = Clock::now();
  const double cpu0 = ThreadCpuSeconds();
  const EpisodePlan plan = PlanEpisode(spec_, k, seed);
  EpisodeOutcome out;
  out.index = k;
  out.variation = plan.variation;

  if (renderer_) renderer_->ResetStats();
  bound_->ApplyInitialState(*sim_, plan.variation, plan.init_seed);
  executor_->ResetToSimulation();
  executor_->Idle(options_.settle_steps);
  if (bound_->Succeeded(*sim_, plan.variation)) {
    out.failure = "success predicates already hold in the initial state: " +
                  bound_->ExplainSuccess(*sim_, plan.variation);
    return out;
  }

  const std::vector<DemoStep> steps = DemoSteps(registry_, spec_, plan.variation);
  const double sim_start = sim_->time();
  double step_seconds = 0.0, plan_seconds = 0.0;
  auto last_step_end = Clock::now();
  // Time is measured between observer calls, so it excludes the recorder's. The interval that
  // follows a skill's start or a finished keyframe holds the skill's logic and the executor's IK
  // and planning for the next keyframe; every other interval is one controller step.
  bool planning = true;
  // The episode's video (SetVideo), fed from the same per-step observer as the recorder.
  std::unique_ptr<render::EpisodeVideo> video;
  if (!video_path_.empty()) {
    render::VideoOptions o = video_options_;
    video = std::make_unique<render::EpisodeVideo>(video_path_, sim_->model_ptr(), o);
    const auto instructions = spec_.Instructions(plan.variation);
    video->overlay().title = fmt::format("{} v{}  demonstration", spec_.id, plan.variation);
    video->overlay().instruction =
        instructions.empty() ? "" : instructions[plan.instruction_index % instructions.size()];
    video->Start(*sim_);
  }
  int video_keyframes = 0;
  auto observer = [&](const sim::Simulation& s) {
    const auto now = Clock::now();
    (planning ? plan_seconds : step_seconds) +=
        std::chrono::duration<double>(now - last_step_end).count();
    planning = false;
    recorder_->OnStep(s);
    if (video) video->Observe(s);
    last_step_end = Clock::now();
  };
  recorder_->Start();
  int skill_index = 0;
  for (const DemoStep& step : steps) {
    recorder_->SetSkillIndex(skill_index);
    if (video) {
      video->overlay().skill = step.instruction;
      video->overlay().skill_index = skill_index;
      video->overlay().skills = static_cast<int>(steps.size());
    }
    SkillContext ctx{*sim_, *executor_, step.fields, observer,
                     [&](const motion::KeyframeAction& a, const std::string&) {
                       recorder_->OnKeyframe(a, skill_index);
                       if (video) video->overlay().keyframe = ++video_keyframes;
                       last_step_end = Clock::now();
                       planning = true;
                     },
                     nullptr};
    last_step_end = Clock::now();
    planning = true;
    SkillResult r = SkillRegistry::BuiltIn().Get(step.skill)(ctx);
    recorder_->EndSkill();
    out.keyframes += r.keyframes;
    if (!r.ok) {
      out.failure = fmt::format("skill {} ({}): {}", skill_index, step.skill, r.Describe());
      break;
    }
    ++skill_index;
  }
  if (out.failure.empty()) {
    executor_->Idle(100, observer);  // let released objects come to rest before judging
    out.success = bound_->Succeeded(*sim_, plan.variation);
    if (!out.success) out.failure = "predicates false: " + bound_->ExplainSuccess(*sim_, plan.variation);
  }
  if (video) video->Finish(*sim_, out.success, out.failure);
  out.sim_seconds = sim_->time() - sim_start;
  out.step_seconds = step_seconds;
  out.plan_seconds = plan_seconds;
  out.record_seconds = recorder_->record_seconds();
  out.render_seconds = recorder_->render_seconds();
  out.encode_seconds = recorder_->encode_seconds();
  if (renderer_) {
    out.render_color_seconds = renderer_->stats().color_seconds;
    out.render_segmentation_seconds = renderer_->stats().segmentation_seconds;
  }

  dataset::Episode ep = recorder_->TakeEpisode();
  out.frames = static_cast<int>(ep.frames.size());
  if (episode) {
    ep.index = k;
    ep.task_id = spec_.id;
    ep.variation = plan.variation;
    ep.variation_name = spec_.variations.empty() ? "" : spec_.variations[plan.variation].name;
    ep.seed = plan.init_seed;
    const auto instructions = spec_.Instructions(plan.variation);
    ep.instruction = instructions.empty() ? "" : instructions[plan.instruction_index % instructions.size()];
    for (const DemoStep& s : steps) {
      ep.skill_chain.push_back(s.atomic_task);
      ep.skill_instructions.push_back(s.instruction);
    }
    ep.success = out.success;
    if (!out.failure.empty()) ep.extra_attributes["failure"] = out.failure;
    *episode = std::move(ep);
  }
  out.wall_seconds = Since(t0);
  out.cpu_seconds = ThreadCpuSeconds() - cpu0;
  return out;
}

}  // namespace decobench::demo
