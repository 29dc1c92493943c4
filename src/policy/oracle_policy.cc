#include <decobench/demo/skill.h>
#include <decobench/policy/oracle_policy.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

namespace decobench::policy {
namespace {

// Lower case with every run of white space collapsed to one blank and none at either end.
std::string Normalise(const std::string& text) {
  std::string out;
  bool blank = false;
  for (unsigned char c : text) {
    if (std::isspace(c)) {
      blank = !out.empty();
      continue;
    }
    if (blank) out.push_back(' ');
    blank = false;
    out.push_back(static_cast<char>(std::tolower(c)));
  }
  return out;
}

PolicyReply Error(std::string detail) {
  PolicyReply reply;
  reply.status = PolicyStatus::kError;
  reply.detail = std::move(detail);
  return reply;
}

bool IsFreeBody(const mjModel* m, int body) {
  return body > 0 && m->body_jntnum[body] > 0 && m->jnt_type[m->body_jntadr[body]] == mjJNT_FREE;
}

// Same collision shape: the same number of geoms with equal types and sizes.
bool LooksAlike(const mjModel* m, int a, int b) {
  if (m->body_geomnum[a] != m->body_geomnum[b]) return false;
  for (int i = 0; i < m->body_geomnum[a]; ++i) {
    const int ga = m->body_geomadr[a] + i, gb = m->body_geomadr[b] + i;
    if (m->geom_type[ga] != m->geom_type[gb]) return false;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(m->geom_size[3 * ga + k] - m->geom_size[3 * gb + k]) > 1e-9) return false;
    }
  }
  return true;
}

// Distance from body `body`'s origin to box site `site` (0 inside).
double DistanceToRegion(const sim::Simulation& sim, int body, int site) {
  const mjModel* m = sim.m();
  const mjData* d = sim.d();
  const Pose frame = Pose::FromMujocoMat(d->site_xpos + 3 * site, d->site_xmat + 9 * site);
  const Eigen::Vector3d local = frame.Inverse() * Eigen::Vector3d(d->xpos + 3 * body);
  const Eigen::Vector3d half(m->site_size + 3 * site);
  return (local.cwiseAbs() - half).cwiseMax(0.0).norm();
}

}  // namespace

InstructionMatch MatchInstruction(const task::InstructionLibrary& library,
                                  const std::string& instruction) {
  InstructionMatch best;
  const std::string wanted = Normalise(instruction);
  for (size_t i = 0; i < library.entries.size(); ++i) {
    if (Normalise(library.entries[i].text) == wanted) return {static_cast<int>(i), 1.0, true};
  }
  const std::vector<std::string> query_tokens = InstructionTokens(instruction);
  const std::set<std::string> query(query_tokens.begin(), query_tokens.end());
  for (size_t i = 0; i < library.entries.size(); ++i) {
    const std::vector<std::string> entry_tokens = InstructionTokens(library.entries[i].text);
    const std::set<std::string> entry(entry_tokens.begin(), entry_tokens.end());
    int shared = 0;
    for (const std::string& t : entry) shared += static_cast<int>(query.count(t));
    const int unite = static_cast<int>(query.size() + entry.size()) - shared;
    if (shared == 0 || unite == 0) continue;
    const double score = static_cast<double>(shared) / unite;
    if (score > best.score)
      best = {static_cast<int>(i), score, false};  // strict: ties keep the earlier
  }
  return best;
}

struct OraclePolicy::AtomicTask {
  const task::TaskSpec* spec = nullptr;
  const demo::SkillFn* skill = nullptr;
  std::unique_ptr<task::BoundTask> bound;  // null when the task does not bind to this scene
  std::set<std::string> named_fields;      // placeholders of the task's instructions
  std::string error;                       // why the task cannot run (skill == nullptr)
};

OraclePolicy::OraclePolicy(task::InstructionLibrary library, const task::TaskRegistry& registry,
                           const sim::Simulation& sim, OracleOptions options)
    : library_(std::move(library)), registry_(registry), sim_(sim), options_(std::move(options)) {}

OraclePolicy::~OraclePolicy() = default;

void OraclePolicy::ResetEpisode() {
  thread_.reset();
  handed_.reset();
  private_.clear();
  instruction_.clear();
  match_ = {};
  resolved_fields_.clear();
  queue_.clear();
  last_action_.reset();
  plan_complete_ = false;
  plan_failure_.clear();
  plans_ = 0;
}

void OraclePolicy::ResetSkill(const std::string& instruction) {
  ResetEpisode();
  instruction_ = instruction;
  match_ = MatchInstruction(library_, instruction);
}

const task::AtomicInstruction* OraclePolicy::matched() const {
  return match_.index < 0 ? nullptr : &library_.entries[match_.index];
}

bool OraclePolicy::Exhausted() const { return plan_complete_ && queue_.empty(); }

const OraclePolicy::AtomicTask* OraclePolicy::TaskFor(const std::string& id) {
  auto it = tasks_.find(id);
  if (it != tasks_.end()) return it->second.get();
  auto task = std::make_unique<AtomicTask>();
  task->spec = registry_.Find(id);
  if (task->spec == nullptr || task->spec->kind != task::TaskKind::kAtomic) {
    task->error =
        fmt::format("library entry names '{}', which is not an atomic task of the registry", id);
  } else {
    try {
      task->skill = &demo::SkillRegistry::BuiltIn().Get(task->spec->skill);
    } catch (const std::exception& e) {
      task->error = fmt::format("atomic task '{}': {}", id, e.what());
    }
    for (const std::string& text : task->spec->instructions) {
      for (const std::string& name : task::Placeholders(text)) task->named_fields.insert(name);
    }
    try {
      task->bound = std::make_unique<task::BoundTask>(*task->spec, sim_.model_ptr());
    } catch (const std::exception&) {
      // The atomic task's own scene differs (e.g. a cross-domain scene lacks a parked body):
      // params are then used as the library gives them.
      task->bound.reset();
    }
  }
  return tasks_.emplace(id, std::move(task)).first->second.get();
}

task::Fields OraclePolicy::ResolveFields(const AtomicTask& task,
                                         const task::AtomicInstruction& entry) const {
  task::Fields fields = entry.fields;
  if (!task.bound) {
    // A cross-domain scene: a param body the scene lacks stands for the scene's body of the same
    // kind, named with it as the last word (the drawer domain's `jello` is the cupboard
    // domain's `strawberry_jello`).
    for (const auto& [key, default_value] : task.spec->params) {
      auto field = fields.find(key);
      if (field == fields.end() || twin_->model().FindId(mjOBJ_BODY, field->second) >= 0) continue;
      const std::string suffix = "_" + field->second;
      for (int b = 1; b < twin_->m()->nbody; ++b) {
        const std::string name = twin_->model().Name(mjOBJ_BODY, b);
        if (name.size() > suffix.size() &&
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
          field->second = name;
          break;
        }
      }
    }
    return fields;
  }
  const task::TaskSpec& spec = *task.spec;
  int v = -1;
  for (int i = 0; i < spec.num_variations() && v < 0; ++i) {
    if (spec.FieldsOf(i) == entry.fields) v = i;
  }
  if (v < 0) return fields;
  const mjModel* m = twin_->m();
  for (const auto& [key, default_value] : spec.params) {
    // A param the instruction names (e.g. {item}) is fixed by the text.
    if (task.named_fields.count(key)) continue;
    auto field = fields.find(key);
    if (field == fields.end()) continue;
    const int body = twin_->model().FindId(mjOBJ_BODY, field->second);
    if (!IsFreeBody(m, body)) continue;
    int region = -1;
    for (const auto& object : task.bound->InitialState(v).objects) {
      if (object.body == body) region = object.region;
    }
    if (region < 0) continue;
    // "the block" means whichever block lies where the demonstrations had it: the look-alike
    // body nearest the region, the library's own body on a tie, then the lowest body id.
    int best = body;
    double best_distance = DistanceToRegion(*twin_, body, region);
    for (int b = 1; b < m->nbody; ++b) {
      if (b == body || !IsFreeBody(m, b) || !LooksAlike(m, b, body)) continue;
      const double distance = DistanceToRegion(*twin_, b, region);
      if (distance < best_distance - 1e-9) {
        best = b;
        best_distance = distance;
      }
    }
    field->second = twin_->model().Name(mjOBJ_BODY, best);
  }
  return fields;
}

// Runs a function on a thread of its own strictly in turn with the owner: the function runs only
// while the owner waits in Next(), and Pause() hands the turn back until the next Next().
class OraclePolicy::SkillThread {
 public:
  // Thrown from Pause() when the owner stops the thread; deliberately not a std::exception, so
  // that no skill's error handling swallows it.
  struct Stopped {};

  explicit SkillThread(std::function<void(SkillThread&)> body)
      : thread_([this, body = std::move(body)] {
          {
            std::unique_lock lock(mutex_);
            turn_.wait(lock, [this] { return body_turn_ || stopped_; });
          }
          try {
            if (!stopped_) body(*this);
          } catch (const Stopped&) {
          } catch (...) {
            error_ = std::current_exception();
          }
          std::lock_guard lock(mutex_);
          finished_ = true;
          body_turn_ = false;
          turn_.notify_all();
        }) {}

  // Stops a paused body (Pause() throws Stopped in it) and joins the thread.
  ~SkillThread() {
    {
      std::lock_guard lock(mutex_);
      stopped_ = true;
    }
    turn_.notify_all();
    thread_.join();
  }

  // Runs the body until it pauses (true) or returns (false); rethrows what the body threw.
  bool Next() {
    std::unique_lock lock(mutex_);
    if (!finished_) {
      body_turn_ = true;
      turn_.notify_all();
      turn_.wait(lock, [this] { return !body_turn_; });
    }
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return !finished_;
  }

  // Called by the body: hands the turn back and waits for the next Next().
  void Pause() {
    std::unique_lock lock(mutex_);
    body_turn_ = false;
    turn_.notify_all();
    turn_.wait(lock, [this] { return body_turn_ || stopped_; });
    if (stopped_) throw Stopped{};
  }

 private:
  std::mutex mutex_;
  std::condition_variable turn_;
  bool body_turn_ = false;
  bool finished_ = false;
  bool stopped_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts once the state above exists
};

motion::ExecutionResult OraclePolicy::ExecuteKeyframe(SkillThread& thread,
                                                      const motion::KeyframeAction& a) {
  const bool changes = a.gripper_open != gripper_open_;
  if (private_.empty() &&
      gripper_changes_ + (changes ? 1 : 0) < options_.in_step_gripper_changes) {
    // In step: the caller's Act() returns the keyframe and the real robot executes it; the
    // skill then goes on from the state the real robot reached.
    handed_ = FromKeyframeAction(a);
    thread.Pause();
    ++in_step_;
    if (changes) ++gripper_changes_;
    gripper_open_ = a.gripper_open;
    twin_->RestoreState(sim_.SaveState());
    twin_executor_->ResetToSimulation();
    motion::ExecutionResult r;
    r.path_kind = "in step";
    const Pose tcp = twin_executor_->TcpPose();
    r.position_error = (tcp.position - a.tcp_pose.position).norm();
    r.rotation_error = AngleBetween(tcp.orientation, a.tcp_pose.orientation);
    const motion::ExecutorOptions& o = options_.executor;
    const bool reached = r.position_error <= o.position_tolerance &&
                         r.rotation_error <= o.rotation_tolerance &&
                         twin_executor_->GripperOpen() == a.gripper_open;
    r.status = reached ? motion::ExecutionStatus::kReached : motion::ExecutionStatus::kDidNotSettle;
    if (!reached) r.message = "the real robot did not reach the keyframe";
    return r;
  }
  // Privately on the twin: the goal pose is known before the monitor judges the skill.
  motion::ExecutionResult r = twin_executor_->Execute(a);
  if (r.ok()) {
    private_.push_back(FromKeyframeAction(a));
    if (changes) ++gripper_changes_;
    gripper_open_ = a.gripper_open;
  }
  return r;
}

void OraclePolicy::RunSkill(SkillThread& thread, const AtomicTask& task) {
  demo::SkillContext ctx{*twin_, *twin_executor_, resolved_fields_, nullptr, nullptr,
                         [&](const motion::KeyframeAction& a) { return ExecuteKeyframe(thread, a); }};
  try {
    const demo::SkillResult r = (*task.skill)(ctx);
    skill_ok_ = r.ok;
    if (!r.ok) plan_failure_ = r.Describe();
  } catch (const std::exception& e) {
    plan_failure_ = fmt::format("skill '{}' raised: {}", task.spec->skill, e.what());
  }
}

std::string OraclePolicy::Plan() {
  thread_.reset();
  queue_.clear();
  handed_.reset();
  private_.clear();
  plan_complete_ = false;
  plan_failure_.clear();
  skill_ok_ = false;
  in_step_ = 0;
  gripper_changes_ = 0;
  const task::AtomicInstruction& entry = library_.entries[match_.index];
  const AtomicTask* task = TaskFor(entry.task);
  if (task->skill == nullptr) return task->error;
  if (!twin_) {
    twin_ = std::make_unique<sim::Simulation>(sim_.model_ptr());
    twin_executor_ = std::make_unique<motion::KeyframeExecutor>(*twin_, options_.executor);
  }
  twin_->RestoreState(sim_.SaveState());
  twin_executor_->ResetToSimulation();
  gripper_open_ = twin_executor_->GripperOpen();
  resolved_fields_ = ResolveFields(*task, entry);
  ++plans_;
  thread_ = std::make_unique<SkillThread>([this, task](SkillThread& t) { RunSkill(t, *task); });
  Advance();
  if (handed_ || !queue_.empty()) return "";
  return fmt::format("skill '{}' ({}) produced no keyframe from the current state: {}",
                     task->spec->skill, entry.text,
                     skill_ok_ ? "the skill finished without executing a keyframe" : plan_failure_);
}

void OraclePolicy::Advance() {
  handed_.reset();
  if (thread_->Next()) return;  // paused on its next in-step keyframe
  thread_.reset();
  plan_complete_ = skill_ok_ && (in_step_ > 0 || !private_.empty());
  if (plan_complete_ && !private_.empty()) {
    const Pose goal = private_.back().tcp_pose;
    for (PolicyAction& a : private_) a.goal_pose = goal;
  }
  queue_.assign(private_.begin(), private_.end());
  private_.clear();
}

bool OraclePolicy::Diverged(const Observation& observation, const PolicyAction& expected) const {
  return (observation.tcp_pose.position - expected.tcp_pose.position).norm() >
             options_.divergence_position ||
         AngleBetween(observation.tcp_pose.orientation, expected.tcp_pose.orientation) >
             options_.divergence_rotation ||
         observation.gripper_open != expected.gripper_open;
}

PolicyReply OraclePolicy::Act(const Observation& observation) {
  if (instruction_.empty()) return Error("no instruction: call ResetSkill() before Act()");
  if (match_.index < 0) {
    return Error(fmt::format("no instruction of the library ({} entries) shares a word with '{}'",
                             library_.entries.size(), instruction_));
  }
  std::string note;
  if (last_action_ && Diverged(observation, *last_action_)) {
    if (thread_ || !queue_.empty() || plan_complete_) {
      note = "re-planned: the robot did not follow the plan; ";
    }
    thread_.reset();
    handed_.reset();
    queue_.clear();
    plan_complete_ = false;
  }
  if (queue_.empty()) {
    if (thread_) Advance();  // the robot executed the handed keyframe: the skill goes on
    if (!handed_ && queue_.empty()) {
      if (plan_complete_ && last_action_) {
        PolicyReply hold;
        hold.action = *last_action_;
        if (!hold.action.goal_pose) hold.action.goal_pose = hold.action.tcp_pose;
        hold.detail = "the skill is finished; holding its last keyframe";
        return hold;
      }
      if (last_action_ && note.empty()) note = "re-planned after a partial plan; ";
      const std::string why = Plan();
      if (!handed_ && queue_.empty()) return Error(note + why);
    }
  }
  PolicyReply reply;
  const bool in_step = handed_.has_value();
  if (in_step) {
    reply.action = *std::exchange(handed_, std::nullopt);
  } else {
    reply.action = queue_.front();
    queue_.pop_front();
  }
  last_action_ = reply.action;
  reply.detail = note + fmt::format("{} ({}; {} queued): {}", library_.entries[match_.index].task,
                                    in_step ? "in step" : "private", queue_.size(),
                                    library_.entries[match_.index].text);
  if (!in_step && !plan_complete_) reply.detail += "; partial plan, the private run " + plan_failure_;
  return reply;
}

}  // namespace decobench::policy
