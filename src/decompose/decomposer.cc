#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/decompose/decomposer.h>
#include <decobench/decompose/instruction_library.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/panda.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

namespace decobench::decompose {
namespace fs = std::filesystem;

std::string DatasetTaskId(const std::string& atomic_task, int half) {
  if (half < 0) return atomic_task;
  return fmt::format("{}_half{}", atomic_task, half + 1);
}

namespace {

std::string PoseJson(const Pose& p) {
  const auto v = p.ToXyzXyzw();
  return nlohmann::json(std::vector<double>(v.begin(), v.end())).dump();
}

std::string ChainText(const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& id : ids) out += (out.empty() ? "" : ", ") + id;
  return "[" + out + "]";
}

// Keyframe moves shorter than this (the executor's default tolerances) leave the arm in place.
constexpr double kStillDistance = 0.005;
constexpr double kStillAngle = 3.0 * M_PI / 180.0;

// The first frame after `from` at which the signal differs from its value at `from`, or n.
int NextChange(const std::vector<int>& gripper, int from) {
  for (int i = from + 1; i < static_cast<int>(gripper.size()); ++i) {
    if (gripper[i] != gripper[from]) return i;
  }
  return static_cast<int>(gripper.size());
}

}  // namespace

struct EpisodeDecomposer::Impl {
  sim::ModelPtr model;
  sim::Simulation sim;
  AtomicChecks checks;
  robot::PandaHandles handles;
  std::unique_ptr<render::Renderer> renderer;
  // Only its grasp detection is used, with a collision world like the executor's but padded.
  std::unique_ptr<motion::KeyframeExecutor> executor;
  std::unique_ptr<motion::CollisionWorld> contact_world;
  std::vector<int> gripper;  // debounced signal of the episode being decomposed

  Impl(const task::TaskRegistry& registry, sim::ModelPtr m)
      : model(m), sim(m), checks(registry, m), handles(robot::PandaHandles::Resolve(*m)) {}
};

EpisodeDecomposer::EpisodeDecomposer(const task::TaskRegistry& registry, sim::ModelPtr model,
                                     DecomposeOptions options)
    : registry_(registry),
      options_(std::move(options)),
      impl_(std::make_unique<Impl>(registry, std::move(model))) {}

EpisodeDecomposer::~EpisodeDecomposer() = default;

AtomicChecks& EpisodeDecomposer::checks() { return impl_->checks; }

void EpisodeDecomposer::Restore(const dataset::Frame& frame, const std::string& where) {
  try {
    impl_->sim.RestoreState(sim::State::Unflatten(impl_->sim.m(), frame.sim_state));
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("{}: the recorded simulator state does not fit the scene: {}", where, e.what()));
  }
  impl_->sim.Forward();
}

EpisodeDecomposition EpisodeDecomposer::Decompose(const dataset::Episode& episode,
                                                  const std::string& source) {
  EpisodeDecomposition d;
  d.source = source;
  d.task_id = episode.task_id;
  d.episode = episode.index;
  d.variation = episode.variation;
  const task::TaskSpec* spec = registry_.Find(episode.task_id);
  if (!spec) {
    d.rejected = fmt::format("task '{}' is not in the task registry", episode.task_id);
    return d;
  }
  if (episode.variation < 0 || episode.variation >= std::max(1, spec->num_variations())) {
    d.rejected = fmt::format("variation {} does not exist (task '{}' has {})", episode.variation, spec->id,
                             spec->num_variations());
    return d;
  }
  if (!spec->variations.empty() && spec->variations[episode.variation].name != episode.variation_name) {
    d.rejected =
        fmt::format("variation {} is named '{}' in the episode but '{}' in {}", episode.variation,
                    episode.variation_name, spec->variations[episode.variation].name, spec->file.string());
    return d;
  }
  if (!episode.success) {
    auto it = episode.extra_attributes.find("failure");
    d.rejected = "the demonstration failed" +
                 (it == episode.extra_attributes.end() ? std::string() : ": " + it->second);
    return d;
  }
  if (episode.frames.empty()) {
    d.rejected = "the episode has no frames";
    return d;
  }
  std::vector<task::AtomicStep> steps;
  if (spec->kind == task::TaskKind::kAtomic) {
    steps.push_back({spec->id, episode.variation, spec->FieldsOf(episode.variation)});
  } else {
    steps = registry_.Steps(*spec, episode.variation);
  }
  std::vector<std::string> declared;
  for (const auto& s : steps) declared.push_back(s.task);
  if (!episode.skill_chain.empty() && episode.skill_chain != declared) {
    d.notes.push_back(
        fmt::format("the recorded skill_chain {} differs from the chain {} declared in {}; "
                    "segments are labelled with the declared one",
                    ChainText(episode.skill_chain), ChainText(declared), spec->file.string()));
  }

  impl_->gripper = GripperSignal(episode, options_.keyframes);
  d.keyframes = DiscoverKeyframes(episode, options_.keyframes);
  d.segmentation = SegmentInteractions(impl_->gripper, d.keyframes, options_.granularity);
  for (const Segment& s : d.segmentation.segments) {
    LabelledSegment labelled;
    labelled.segment = s;
    d.segments.push_back(std::move(labelled));
  }

  const bool half = options_.granularity == Granularity::kHalf;
  const size_t expected = steps.size() * (half ? 2 : 1);
  std::string mismatch;
  if (d.segments.size() != expected) {
    std::string problems;
    for (const auto& p : d.segmentation.problems) problems += "; " + p;
    mismatch = fmt::format(
        "chain mismatch: task '{}' declares {} atomic steps {} ({} {} interactions), but the "
        "demonstration has {} ({} gripper changes{})",
        spec->id, steps.size(), ChainText(declared), expected, GranularityName(options_.granularity),
        d.segments.size(), d.segmentation.cycles, problems);
  } else if (half) {
    for (size_t i = 0; i < d.segments.size() && mismatch.empty(); ++i) {
      if (d.segments[i].segment.half != static_cast<int>(i % 2)) {
        mismatch =
            fmt::format("chain mismatch: half segment {} {} the gripper where the chain expects it to {}", i,
                        d.segments[i].segment.half == 0 ? "closes" : "opens", i % 2 == 0 ? "close" : "open");
      }
    }
  }
  if (!mismatch.empty()) {
    d.rejected = mismatch;
    for (auto& s : d.segments) s.reason = mismatch;
    return d;
  }
  for (size_t i = 0; i < d.segments.size(); ++i) {
    LabelledSegment& s = d.segments[i];
    s.step_index = static_cast<int>(half ? i / 2 : i);
    s.step = steps[s.step_index];
    s.dataset_task = DatasetTaskId(s.step.task, s.segment.half);
    Check(episode, d, s);
  }
  return d;
}

void EpisodeDecomposer::Check(const dataset::Episode& episode, const EpisodeDecomposition& d,
                              LabelledSegment& s) {
  const Segment& seg = s.segment;
  const std::string& task = s.step.task;
  const task::Fields& fields = s.step.fields;
  const std::string where = fmt::format("{} segment {} ({})", d.source, seg.index, s.dataset_task);
  auto fail = [&](std::string reason) {
    s.valid = false;
    s.reason = std::move(reason);
  };
  try {
    const task::TaskSpec& atomic = registry_.Get(task);
    if (seg.half >= 0 && atomic.half_instructions.size() != 2) {
      return fail(
          fmt::format("atomic task '{}' declares {} half_instructions (2 needed for half "
                      "granularity) in {}",
                      task, atomic.half_instructions.size(), atomic.file.string()));
    }
    AtomicChecks& checks = impl_->checks;
    const sim::Simulation& sim = impl_->sim;
    std::string explain;

    Restore(episode.frames[seg.first_frame], where);
    const Pose base = impl_->handles.BasePose(sim.d());
    if (checks.Succeeded(sim, task, fields, &explain)) {
      return fail(
          fmt::format("the success predicates of {} already hold at the segment's first frame "
                      "(source frame {}): {}",
                      task, seg.first_frame, explain));
    }
    s.start_pose = base.Inverse() * Pose::FromXyzXyzw(episode.frames[seg.first_frame].tcp_pose);

    // The closing: judged once the fingers have settled (the binary state flips early in the
    // motion, before the fingers reach the object).
    const int closing = seg.close_frame >= 0 ? seg.close_frame : seg.first_frame;
    const int limit = NextChange(impl_->gripper, closing) - 1;
    int settled = limit;
    for (int f = closing + 1; f <= limit; ++f) {
      if (std::abs(episode.frames[f].gripper_open_amount - episode.frames[f - 1].gripper_open_amount) <
          options_.settled_finger_step) {
        settled = f;
        break;
      }
    }
    s.grasp_frame = settled;
    Restore(episode.frames[settled], where);
    const CheckResult engaged = checks.Engaged(sim, task, fields);
    if (!engaged.ok) {
      return fail(fmt::format("when the fingers have closed (source frame {}): {}", settled, engaged.reason));
    }
    if (seg.half == 0) {
      if (checks.Succeeded(sim, task, fields, &explain)) {
        return fail(
            fmt::format("the success predicates of {} already hold when the gripper closes "
                        "(source frame {}): {}",
                        task, settled, explain));
      }
      Restore(episode.frames[seg.last_frame], where);
    } else {
      Restore(episode.frames[seg.last_frame], where);
      if (!checks.Succeeded(sim, task, fields, &explain)) {
        return fail(
            fmt::format("the success predicates of {} do not hold at the segment's last frame "
                        "(source frame {}): {}",
                        task, seg.last_frame, explain));
      }
    }
    const Pose tcp = Pose::FromXyzXyzw(episode.frames[seg.last_frame].tcp_pose);
    s.goal_pose = base.Inverse() * tcp;
    s.goal_in_frame = checks.GoalFrame(sim, task, fields, &s.goal_frame).Inverse() * tcp;
    s.valid = true;
  } catch (const std::exception& e) {
    fail(fmt::format("cannot be checked: {}", e.what()));
  }
}

dataset::Episode EpisodeDecomposer::AtomicEpisode(const dataset::Episode& source,
                                                  const EpisodeDecomposition& d, const LabelledSegment& s,
                                                  int index, int instruction_choice) {
  if (!s.valid) {
    throw std::invalid_argument(fmt::format("{} segment {}: not a valid segment", d.source, s.segment.index));
  }
  const Segment& seg = s.segment;
  const task::TaskSpec& atomic = registry_.Get(s.step.task);
  const std::vector<int> gripper = GripperSignal(source, options_.keyframes);

  dataset::Episode ep;
  ep.index = index;
  ep.task_id = s.dataset_task;
  ep.variation = s.step.variation;
  ep.variation_name = atomic.variations.empty() ? "" : atomic.variations.at(s.step.variation).name;
  ep.seed = source.seed;
  const std::vector<std::string> instructions =
      seg.half < 0 ? atomic.InstructionsFor(s.step.fields)
                   : std::vector<std::string>{atomic.HalfInstructionsFor(s.step.fields).at(seg.half)};
  if (instructions.empty()) {
    throw std::invalid_argument(
        fmt::format("atomic task '{}' has no instructions ({})", atomic.id, atomic.file.string()));
  }
  ep.instruction = instructions[static_cast<size_t>(instruction_choice) % instructions.size()];
  ep.skill_chain = {s.dataset_task};
  ep.skill_instructions = {ep.instruction};
  ep.success = true;
  ep.frames.assign(source.frames.begin() + seg.first_frame, source.frames.begin() + seg.last_frame + 1);
  for (dataset::Frame& f : ep.frames) f.skill_index = 0;
  int previous = seg.first_frame;
  for (int k : seg.keyframes) {
    dataset::KeyframeAction a;
    a.frame_index = k - seg.first_frame;
    a.tcp_pose = source.frames[k].tcp_pose;
    a.gripper_open = gripper[k];
    // The collision flag of the demonstrator's move that was under way at frame k.
    auto it = std::find_if(source.keyframes.begin(), source.keyframes.end(),
                           [&](const dataset::KeyframeAction& x) { return x.frame_index >= k; });
    if (it == source.keyframes.end() && !source.keyframes.empty()) it = source.keyframes.end() - 1;
    a.ignore_collisions = it == source.keyframes.end() ? 0 : it->ignore_collisions;
    // A keyframe that does not move the arm has no path to check, but its goal may touch what the
    // fingers are closing on (a collision-checked executor would refuse it): it ignores them.
    const Pose here = Pose::FromXyzXyzw(source.frames[k].tcp_pose);
    const Pose before = Pose::FromXyzXyzw(source.frames[previous].tcp_pose);
    if ((here.position - before.position).norm() < kStillDistance &&
        AngleBetween(here.orientation, before.orientation) < kStillAngle) {
      a.ignore_collisions = 1;
    }
    // A move that starts or ends touching the scene (as the executor's collision world sees the
    // recorded configuration, e.g. a tracking overshoot of a few millimetres onto the surface an
    // object is grasped from) is a contact move: checked, it would be refused.
    if (!a.ignore_collisions && (InContact(source.frames[k]) || InContact(source.frames[previous]))) {
      a.ignore_collisions = 1;
    }
    previous = k;
    a.skill_index = 0;
    ep.keyframes.push_back(a);
  }
  ep.subtask_end_frames = {seg.last_frame - seg.first_frame};

  nlohmann::json fields(s.step.fields);
  auto& x = ep.extra_attributes;
  x["source_task"] = d.task_id;
  x["source_episode"] = std::to_string(d.episode);
  x["source"] = d.source;
  x["source_segment"] = std::to_string(seg.index);
  x["source_frames"] = nlohmann::json({seg.first_frame, seg.last_frame}).dump();
  x["atomic_task"] = s.step.task;
  x["granularity"] = seg.half < 0 ? "full" : "half";
  x["half"] = std::to_string(seg.half + 1);  // 0 full, 1 closing half, 2 opening half
  x["cycles"] = std::to_string(seg.cycles);
  x["fields"] = fields.dump();
  x["grasp_frame"] = std::to_string(s.grasp_frame - seg.first_frame);
  x["start_pose"] = PoseJson(s.start_pose);
  x["goal_pose"] = PoseJson(s.goal_pose);
  x["goal_frame"] = s.goal_frame;
  x["goal_pose_in_frame"] = PoseJson(s.goal_in_frame);
  return ep;
}

bool EpisodeDecomposer::InContact(const dataset::Frame& frame) {
  Restore(frame, "contact check");
  if (!impl_->executor) {
    impl_->executor = std::make_unique<motion::KeyframeExecutor>(impl_->sim);
    motion::CollisionWorldOptions o = impl_->executor->options().collision;
    o.padding += options_.contact_padding;
    impl_->contact_world = std::make_unique<motion::CollisionWorld>(impl_->model, o);
  }
  motion::CollisionWorld& world = *impl_->contact_world;
  world.DetachAll();
  world.SyncScene(impl_->sim.d());
  if (!impl_->executor->GripperOpen()) {
    for (int body : impl_->executor->GraspedBodies()) world.AttachBody(body);
  }
  const bool contact = world.InCollision(impl_->handles.ArmQpos(impl_->sim.d()));
  world.DetachAll();
  return contact;
}

int EpisodeDecomposer::RenderMissingImages(dataset::Episode& episode, const std::vector<int>& frames,
                                           const std::vector<dataset::CameraSpec>& cameras) {
  if (cameras.empty()) return 0;
  int rendered = 0;
  std::vector<render::CameraSpec> specs;
  for (const auto& c : cameras) specs.push_back({c.name, c.width, c.height});
  for (int f : frames) {
    dataset::Frame& frame = episode.frames.at(f);
    if (!frame.cameras.empty()) continue;
    if (!impl_->renderer) impl_->renderer = std::make_unique<render::Renderer>(impl_->model);
    Restore(frame, fmt::format("{} frame {}", episode.task_id, f));
    for (render::CameraFrame& c : impl_->renderer->RenderAll(impl_->sim.d(), specs)) {
      frame.cameras.push_back(
          {std::move(c.rgb), std::move(c.depth), std::move(c.segmentation), c.extrinsics});
    }
    ++rendered;
  }
  return rendered;
}

PoseStats ComputePoseStats(const std::vector<Pose>& poses, bool symmetric_about_z) {
  PoseStats s;
  s.count = static_cast<int>(poses.size());
  if (poses.empty()) return s;
  for (const Pose& p : poses) s.position_mean += p.position;
  s.position_mean /= s.count;
  for (const Pose& p : poses) s.position_std += (p.position - s.position_mean).cwiseAbs2();
  s.position_std = (s.position_std / s.count).cwiseSqrt();
  // Each orientation as the equivalent one (q or q turned half a turn about its z axis when
  // symmetric) nearest `ref`.
  const Eigen::Quaterniond half_turn(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  auto nearest = [&](const Eigen::Quaterniond& q, const Eigen::Quaterniond& ref) {
    if (!symmetric_about_z) return q;
    const Eigen::Quaterniond turned = q * half_turn;
    return AngleBetween(turned, ref) < AngleBetween(q, ref) ? turned : q;
  };
  // Quaternion average with signs aligned to the reference (good for clustered orientations),
  // repeated once with the first mean as the reference.
  Eigen::Quaterniond ref = poses.front().orientation;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (const Pose& p : poses) {
      Eigen::Vector4d q = nearest(p.orientation, ref).coeffs();
      if (q.dot(ref.coeffs()) < 0) q = -q;
      sum += q;
    }
    ref = Eigen::Quaterniond(sum.normalized());
  }
  s.orientation_mean = ref;
  double sq = 0;
  for (const Pose& p : poses) {
    const double a = AngleBetween(nearest(p.orientation, ref), ref);
    sq += a * a;
  }
  s.orientation_std_deg = std::sqrt(sq / s.count) * 180.0 / M_PI;
  return s;
}

int DecomposeReport::NumSegments() const {
  int n = 0;
  for (const auto& e : episodes) n += static_cast<int>(e.segments.size());
  return n;
}

int DecomposeReport::NumValidSegments() const {
  int n = 0;
  for (const auto& e : episodes) {
    for (const auto& s : e.segments) n += s.valid;
  }
  return n;
}

int DecomposeReport::NumRejectedEpisodes() const {
  return static_cast<int>(
      std::count_if(episodes.begin(), episodes.end(), [](const auto& e) { return !e.rejected.empty(); }));
}

std::string DecomposeReport::ToMarkdown() const {
  struct Row {
    int episodes = 0, rejected = 0, segments = 0, valid = 0;
  };
  std::map<std::string, Row> rows;
  for (const auto& e : episodes) {
    Row& r = rows[e.task_id];
    ++r.episodes;
    r.rejected += !e.rejected.empty();
    r.segments += static_cast<int>(e.segments.size());
    for (const auto& s : e.segments) r.valid += s.valid;
  }
  std::string md = fmt::format("## Decomposition ({} interactions)\n\n", GranularityName(granularity));
  md += fmt::format("{} source episodes → {} segments, {} validated ({:.1f} %), in {:.2f} s.\n\n",
                    episodes.size(), NumSegments(), NumValidSegments(),
                    NumSegments() ? 100.0 * NumValidSegments() / NumSegments() : 0.0, seconds);
  if (images_rendered > 0) {
    md += fmt::format(
        "Images rendered at {} discovered keyframes and segment starts the source recorded "
        "no images at.\n\n",
        images_rendered);
  }
  md +=
      "| source task | episodes | episodes left out | segments | validated | % "
      "|\n|---|---|---|---|---|---|\n";
  for (const auto& [task, r] : rows) {
    md += fmt::format("| {} | {} | {} | {} | {} | {:.1f} |\n", task, r.episodes, r.rejected, r.segments,
                      r.valid, r.segments ? 100.0 * r.valid / r.segments : 0.0);
  }
  md += "\n| atomic dataset | episodes | file |\n|---|---|---|\n";
  for (const auto& [task, n] : episodes_written) {
    auto it = files.find(task);
    md += fmt::format("| {} | {} | {} |\n", task, n, it == files.end() ? "" : it->second.filename().string());
  }
  std::string left_out;
  for (const auto& e : episodes) {
    for (const auto& n : e.notes) left_out += fmt::format("- {} (note): {}\n", e.source, n);
    if (!e.rejected.empty()) {
      left_out += fmt::format("- {} (whole episode): {}\n", e.source, e.rejected);
      continue;
    }
    for (const auto& s : e.segments) {
      if (!s.valid)
        left_out +=
            fmt::format("- {} segment {} ({}): {}\n", e.source, s.segment.index, s.dataset_task, s.reason);
    }
  }
  if (!left_out.empty()) md += "\nLeft out and notes:\n\n" + left_out;
  return md;
}

std::vector<fs::path> ListInputs(const std::vector<fs::path>& in) {
  std::vector<fs::path> files;
  for (const fs::path& p : in) {
    if (fs::is_directory(p)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::directory_iterator(p)) {
        if (entry.is_regular_file() && entry.path().extension() == ".hdf5") found.push_back(entry.path());
      }
      if (found.empty()) {
        throw std::invalid_argument(
            fmt::format("--in {}: the directory holds no *.hdf5 datasets", p.string()));
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      throw std::invalid_argument(fmt::format("--in {}: no such file or directory", p.string()));
    }
  }
  return files;
}

namespace {

struct Output {
  std::unique_ptr<dataset::DatasetWriter> writer;
  dataset::DatasetInfo info;
  fs::path first_source;
  int next = 0;
};

}  // namespace

DecomposeReport Decompose(const std::vector<fs::path>& inputs, const fs::path& out_dir,
                          const task::TaskRegistry& registry, const DecomposeOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  DecomposeReport report;
  report.granularity = options.granularity;
  report.inputs = inputs;
  report.out_dir = out_dir;
  fs::create_directories(out_dir);
  for (const fs::path& path : inputs) {
    // Atomic datasets replace files of their name in out_dir: an atomic task's own demonstrations
    // (box_out_of_opened_drawer.hdf5) would be overwritten while being read.
    std::error_code ec;
    if (fs::equivalent(fs::absolute(path).parent_path(), out_dir, ec)) {
      throw std::invalid_argument(
          fmt::format("--out {} holds the input {}: write the atomic datasets to another folder",
                      out_dir.string(), path.string()));
    }
  }
  dataset::WriterOptions writer_options;
  writer_options.compression_level = options.compression_level;
  writer_options.durable = options.durable;
  std::map<std::string, Output> outputs;

  for (const fs::path& path : inputs) {
    std::unique_ptr<dataset::DatasetReader> reader;
    try {
      reader = std::make_unique<dataset::DatasetReader>(path);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("cannot read demonstrations: {}", e.what()));
    }
    const dataset::DatasetInfo& info = reader->info();
    if (!registry.Find(info.task_id)) {
      throw std::runtime_error(
          fmt::format("{}: task '{}' is not in the task registry (pass --tasks-dir with its task file)",
                      path.string(), info.task_id));
    }
    sim::ModelPtr model;
    try {
      model = sim::Model::FromXmlString(info.scene_xml, fs::path(kAssetDir) / "scenes", path.string());
    } catch (const std::exception& e) {
      throw std::runtime_error(
          fmt::format("{}: the stored scene_xml does not compile: {}", path.string(), e.what()));
    }
    EpisodeDecomposer decomposer(registry, model, options);
    const bool with_images = !info.cameras.empty();
    for (int index : reader->EpisodeIndices()) {
      dataset::Episode episode;
      try {
        episode = reader->ReadEpisode(index, with_images);
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("{}: episode {}: {}", path.string(), index, e.what()));
      }
      const std::string source = fmt::format("{}#{}", path.filename().string(), index);
      EpisodeDecomposition d;
      if (episode.task_id != info.task_id) {
        d.source = source;
        d.task_id = episode.task_id;
        d.episode = index;
        d.rejected = fmt::format("the episode belongs to task '{}' but the file to '{}'", episode.task_id,
                                 info.task_id);
      } else {
        d = decomposer.Decompose(episode, source);
      }
      if (options.render_missing_images && info.images_at_keyframes_only) {
        // Once per source frame: consecutive segments share their boundary frame.
        std::vector<int> frames;
        for (const LabelledSegment& s : d.segments) {
          if (!s.valid) continue;
          frames.push_back(s.segment.first_frame);
          frames.insert(frames.end(), s.segment.keyframes.begin(), s.segment.keyframes.end());
        }
        std::sort(frames.begin(), frames.end());
        frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
        report.images_rendered += decomposer.RenderMissingImages(episode, frames, info.cameras);
      }
      for (const LabelledSegment& s : d.segments) {
        if (!s.valid) continue;
        Output& out = outputs[s.dataset_task];
        dataset::DatasetInfo atomic_info = info;
        atomic_info.task_id = s.dataset_task;
        atomic_info.created_by = options.created_by;
        if (!out.writer) {
          // A fresh dataset: an earlier decomposition of this task in out_dir is replaced.
          fs::remove(out_dir / (s.dataset_task + ".hdf5"));
          fs::remove_all(out_dir / s.dataset_task);
          out.writer = std::make_unique<dataset::DatasetWriter>(out_dir, atomic_info, writer_options);
          out.info = atomic_info;
          out.first_source = path;
        } else if (const std::string diff = dataset::LayoutDifference(out.info, atomic_info); !diff.empty()) {
          throw std::runtime_error(
              fmt::format("{}: its dataset layout differs from {}, the first source of atomic task {} ({}); "
                          "generate all sources with the same --images/--width/--height/--rate",
                          path.string(), out.first_source.string(), s.dataset_task, diff));
        }
        dataset::Episode atomic = decomposer.AtomicEpisode(episode, d, s, out.next, out.next);
        out.writer->WriteEpisode(atomic);
        ++out.next;
      }
      report.episodes.push_back(std::move(d));
    }
  }
  for (auto& [task, out] : outputs) {
    report.files[task] = out.writer->Finalize(/*remove_episode_files=*/true);
    report.episodes_written[task] = out.next;
    out.writer.reset();
    // Only the lock file is left in the staging folder.
    std::error_code ec;
    fs::remove(out_dir / task / ".lock", ec);
    fs::remove(out_dir / task, ec);
  }
  report.library = out_dir / "instruction_library.json";
  InstructionLibraryFile library = BuildLibrary(report, registry);
  library.created_by = options.created_by;
  WriteInstructionLibrary(report.library, library);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace decobench::decompose
