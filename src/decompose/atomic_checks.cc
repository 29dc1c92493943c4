#include <decobench/decompose/atomic_checks.h>
#include <decobench/robot/panda.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace decobench::decompose {
namespace {

// The target of every shipped atomic task. Drawers are pulled by grasping the tab and pushed
// with the closed hand in front of it; everything else is grasped. Goal frames: the drawer's
// handle site for drawer motions, the region an object is placed in for pick-and-place, and the
// broom holder for sweeping (the sweep ends by standing the broom back in its holder).
const std::map<std::string, InteractionTarget>& Targets() {
  static const std::map<std::string, InteractionTarget> targets = {
      {"open_drawer", {"drawer_{o}", true, 0.05, true, "drawer_{o}_handle_site"}},
      {"close_drawer", {"drawer_{o}", false, 0.05, true, "drawer_{o}_handle_site"}},
      {"put_in_opened_drawer", {"{object}", true, 0.05, true, "drawer_{o}_region"}},
      {"take_out_of_opened_drawer", {"{object}", true, 0.05, true, "chest_top_region"}},
      {"box_out_of_opened_drawer", {"{object}", true, 0.05, true, "chest_top_region"}},
      {"box_in_cupboard", {"{g}", true, 0.05, true, "cupboard_region"}},
      {"box_out_of_cupboard", {"{g}", true, 0.05, true, "table_region"}},
      {"broom_out_of_cupboard", {"broom", true, 0.05, true, "broom_holder_region"}},
      {"sweep_to_dustpan", {"broom", true, 0.05, false, "broom_holder"}},
      {"rubbish_in_dustpan", {"rubbish", true, 0.05, true, "dustpan_region"}},
  };
  return targets;
}

std::string Expand(const std::string& text, const task::Fields& fields, const std::string& what) {
  std::string missing;
  auto out = task::TrySubstitute(text, fields, &missing);
  if (!out) {
    throw std::invalid_argument(
        fmt::format("{} '{}': field {{{}}} is not bound by the chain step", what, text, missing));
  }
  return *out;
}

std::string Key(const std::string& task, const task::Fields& fields) {
  std::string key = task;
  for (const auto& [k, v] : fields) key += fmt::format("|{}={}", k, v);
  return key;
}

double PointBoxDistance(const Eigen::Vector3d& local, const double* half) {
  double sq = 0;
  for (int i = 0; i < 3; ++i) {
    const double excess = std::abs(local[i]) - half[i];
    if (excess > 0) sq += excess * excess;
  }
  return std::sqrt(sq);
}

}  // namespace

const InteractionTarget& TargetOf(const std::string& atomic_task) {
  auto it = Targets().find(atomic_task);
  if (it == Targets().end()) {
    std::string known;
    for (const auto& [id, t] : Targets()) known += " " + id;
    throw std::invalid_argument(fmt::format(
        "atomic task '{}' has no interaction target (body it acts on, goal frame); declare one in "
        "src/decompose/atomic_checks.cc (known:{})",
        atomic_task, known));
  }
  return it->second;
}

std::vector<std::string> TasksWithTargets() {
  std::vector<std::string> ids;
  for (const auto& [id, t] : Targets()) ids.push_back(id);
  return ids;
}

double DistanceToBody(const mjModel* m, const mjData* d, int body, const Eigen::Vector3d& point) {
  double best = std::numeric_limits<double>::infinity();
  for (int g = m->body_geomadr[body]; g >= 0 && g < m->body_geomadr[body] + m->body_geomnum[body]; ++g) {
    const Eigen::Map<const Eigen::Vector3d> centre(d->geom_xpos + 3 * g);
    // Row-major geom_xmat: its transpose maps world offsets into the geom frame.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->geom_xmat + 9 * g);
    const Eigen::Vector3d local = rot.transpose() * (point - centre);
    const double* size = m->geom_size + 3 * g;
    double dist = 0;
    switch (m->geom_type[g]) {
      case mjGEOM_BOX:
        dist = PointBoxDistance(local, size);
        break;
      case mjGEOM_SPHERE:
        dist = std::max(0.0, local.norm() - size[0]);
        break;
      case mjGEOM_CAPSULE: {
        const double z = std::clamp(local.z(), -size[1], size[1]);
        dist = std::max(0.0, (local - Eigen::Vector3d(0, 0, z)).norm() - size[0]);
        break;
      }
      default:
        dist = std::max(0.0, local.norm() - m->geom_rbound[g]);
        break;
    }
    best = std::min(best, dist);
  }
  return best;
}

struct AtomicChecks::Bound {
  std::string task;
  std::vector<std::unique_ptr<task::Predicate>> predicates;
  const InteractionTarget* target = nullptr;
  int target_body = -1;
  int frame_id = -1;
  std::string frame_name;
};

AtomicChecks::AtomicChecks(const task::TaskRegistry& registry, sim::ModelPtr model)
    : registry_(registry), model_(std::move(model)), handles_(robot::PandaHandles::Resolve(*model_)) {}

AtomicChecks::~AtomicChecks() = default;

AtomicChecks::Bound& AtomicChecks::Get(const std::string& atomic_task, const task::Fields& fields) {
  const std::string key = Key(atomic_task, fields);
  auto it = bound_.find(key);
  if (it != bound_.end()) return *it->second;
  const task::TaskSpec& spec = registry_.Get(atomic_task);
  if (spec.kind != task::TaskKind::kAtomic) {
    throw std::invalid_argument(
        fmt::format("'{}' is a {} task, not an atomic one", atomic_task, task::TaskKindName(spec.kind)));
  }
  auto& bound_task = tasks_[atomic_task];
  if (!bound_task) bound_task = std::make_unique<task::BoundTask>(spec, model_);
  auto b = std::make_unique<Bound>();
  b->task = atomic_task;
  b->predicates = bound_task->BindSuccess(fields);
  b->target = &TargetOf(atomic_task);
  task::Fields all = spec.params;
  for (const auto& [k, v] : fields) all[k] = v;
  const std::string body = Expand(b->target->body, all, atomic_task + " target body");
  b->target_body = model_->FindId(mjOBJ_BODY, body);
  if (b->target_body < 0) {
    throw std::invalid_argument(fmt::format("{}: target body '{}' is not in the scene", atomic_task, body));
  }
  b->frame_name = Expand(b->target->frame, all, atomic_task + " goal frame");
  b->frame_id = model_->FindId(b->target->frame_is_site ? mjOBJ_SITE : mjOBJ_BODY, b->frame_name);
  if (b->frame_id < 0) {
    throw std::invalid_argument(fmt::format("{}: goal frame {} '{}' is not in the scene", atomic_task,
                                            b->target->frame_is_site ? "site" : "body", b->frame_name));
  }
  return *(bound_[key] = std::move(b));
}

bool AtomicChecks::Succeeded(const sim::Simulation& sim, const std::string& atomic_task,
                             const task::Fields& fields, std::string* explain) {
  Bound& b = Get(atomic_task, fields);
  bool all = true;
  if (explain) explain->clear();
  for (const auto& p : b.predicates) {
    const bool holds = p->Holds(sim);
    all = all && holds;
    if (explain) *explain += (explain->empty() ? "" : "; ") + p->Explain(sim);
  }
  return all;
}

CheckResult AtomicChecks::Engaged(const sim::Simulation& sim, const std::string& atomic_task,
                                  const task::Fields& fields) {
  Bound& b = Get(atomic_task, fields);
  if (sim.m() != model_->get())
    throw std::invalid_argument("AtomicChecks: the simulation runs another model");
  const robot::PandaHandles& handles = handles_;
  const double opening = handles.FingerOpening(sim.d());
  const std::string body = sim.model().Name(mjOBJ_BODY, b.target_body);
  if (robot::GripperOpenAt(opening)) {
    return {false, fmt::format("the gripper is open ({:.4f} m)", opening)};
  }
  if (b.target->grasp) {
    if (!task::TouchesBoth(sim.m(), sim.d(), b.target_body, handles.left_finger_body,
                           handles.right_finger_body)) {
      return {false, fmt::format("the closed fingers ({:.4f} m) do not hold {}", opening, body)};
    }
    return {};
  }
  const Eigen::Vector3d tcp = handles.TcpPose(sim.d()).position;
  const double distance = DistanceToBody(sim.m(), sim.d(), b.target_body, tcp);
  if (distance > b.target->near_distance) {
    return {false, fmt::format("the closed hand is {:.3f} m from {} (at most {:.3f})", distance, body,
                               b.target->near_distance)};
  }
  return {};
}

Pose AtomicChecks::GoalFrame(const sim::Simulation& sim, const std::string& atomic_task,
                             const task::Fields& fields, std::string* name) {
  Bound& b = Get(atomic_task, fields);
  if (name) *name = b.frame_name;
  const mjData* d = sim.d();
  if (b.target->frame_is_site) {
    return Pose::FromMujocoMat(d->site_xpos + 3 * b.frame_id, d->site_xmat + 9 * b.frame_id);
  }
  return Pose::FromMujoco(d->xpos + 3 * b.frame_id, d->xquat + 4 * b.frame_id);
}

}  // namespace decobench::decompose
