// Binding task specs to a scene model and sampling seeded initial states.
#include <decobench/task/task_spec.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace decobench::task {
namespace {

// Rejection sampling: per object within a round, then whole rounds (an early object placed
// where it leaves no room for a later one is re-drawn with the rest).
constexpr int kPlacementAttempts = 50;
constexpr int kPlacementRounds = 40;

double Uniform(std::mt19937_64& rng, const BoundInitialState::Range& range) {
  return UniformDraw(rng, range.min, range.max);
}

BoundInitialState::Range ToRange(const RangeSpec& r) { return {r.min, r.max}; }

// Fails at `spec` when `value` leaves the limited joint's range.
void CheckJointRange(const BindContext& ctx, const sim::Model& model, int joint,
                     const BoundInitialState::Range& value, const RangeSpec& spec) {
  const mjModel* m = model.get();
  if (!m->jnt_limited[joint]) return;
  const double lo = m->jnt_range[2 * joint], hi = m->jnt_range[2 * joint + 1];
  if (value.min < lo - 1e-12 || value.max > hi + 1e-12) {
    ctx.Fail(spec.mark, spec.path,
             fmt::format("[{}, {}] lies outside joint {}'s range [{}, {}]", value.min, value.max,
                         model.Name(mjOBJ_JOINT, joint), lo, hi));
  }
}

}  // namespace

double UniformDraw(std::mt19937_64& rng, double lo, double hi) {
  if (lo == hi) return lo;
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
}

bool IsFreeBody(const mjModel* m, int body) {
  return body > 0 && m->body_jntnum[body] == 1 && m->jnt_type[m->body_jntadr[body]] == mjJNT_FREE;
}

void SetFreePose(const mjModel* m, mjData* d, int body, const double pos[3], const double quat[4]) {
  int joint = m->body_jntadr[body];
  double* qpos = d->qpos + m->jnt_qposadr[joint];
  std::copy(pos, pos + 3, qpos);
  std::copy(quat, quat + 4, qpos + 3);
  std::fill(d->qvel + m->jnt_dofadr[joint], d->qvel + m->jnt_dofadr[joint] + 6, 0.0);
}

Eigen::Vector3d RegionPoint(const mjData* d, const mjModel* m, int site, double u, double v,
                            double height) {
  const double* size = m->site_size + 3 * site;
  const double* site_pos = d->site_xpos + 3 * site;
  const double* site_mat = d->site_xmat + 9 * site;
  const double local[3] = {u, v, -size[2] + height};
  Eigen::Vector3d pos;
  for (int r = 0; r < 3; ++r) {
    pos[r] = site_pos[r] + site_mat[3 * r] * local[0] + site_mat[3 * r + 1] * local[1] +
             site_mat[3 * r + 2] * local[2];
  }
  return pos;
}

struct BoundTask::Impl {
  sim::ModelPtr model;
  struct Bound {
    BoundInitialState init;
    std::vector<std::unique_ptr<Predicate>> success;
    std::vector<BoundPerturbation> perturbations;
  };
  std::vector<Bound> variations;

  std::vector<std::unique_ptr<Predicate>> BindPredicates(const TaskSpec& spec,
                                                         const BindContext& context) const {
    std::vector<std::unique_ptr<Predicate>> out;
    for (const PredicateSpec& predicate : spec.detail->success) {
      out.push_back(BindPredicate(predicate, context));
    }
    return out;
  }

  std::vector<BoundPerturbation> BindPerturbations(const TaskSpec& spec,
                                                   const BindContext& ctx) const {
    const mjModel* m = model->get();
    std::vector<BoundPerturbation> out;
    for (const PerturbationSpec& p : spec.detail->perturbations) {
      BoundPerturbation b;
      b.trigger = p.trigger;
      b.after_skill = p.after_skill;
      b.at_time = p.at_time;
      b.effect = p.effect;
      std::string what;
      switch (p.effect) {
        case PerturbationSpec::Effect::kSetJoint: {
          b.joint = ctx.ScalarJoint(p.joint);
          b.value = ToRange(p.value);
          const std::string name = model->Name(mjOBJ_JOINT, b.joint);
          CheckJointRange(ctx, *model, b.joint, b.value, p.value);
          what = b.value.min == b.value.max
                     ? fmt::format("set {} to {}", name, b.value.min)
                     : fmt::format("set {} to [{}, {}]", name, b.value.min, b.value.max);
          break;
        }
        case PerturbationSpec::Effect::kMoveBody:
          b.body = ctx.Body(p.body);
          if (!IsFreeBody(m, b.body)) {
            ctx.Fail(p.body.mark, p.body.path,
                     fmt::format("body '{}' is not a free body (a body with one <freejoint/>); "
                                 "move_body moves free bodies (set_joint moves jointed parts)",
                                 model->Name(mjOBJ_BODY, b.body)));
          }
          b.region = ctx.BoxSite(p.region);
          b.bottom_offset = BottomOffset(m, b.body);
          what = fmt::format("move {} into {}", model->Name(mjOBJ_BODY, b.body),
                             model->Name(mjOBJ_SITE, b.region));
          break;
        case PerturbationSpec::Effect::kOpenGripper:
          what = "open the gripper";
          break;
      }
      const std::string when = p.trigger == PerturbationSpec::Trigger::kAfterSkill
                                   ? fmt::format("after skill {}", p.after_skill)
                                   : fmt::format("at t = {} s", p.at_time);
      b.description = fmt::format("{}: {}{}", when, what,
                                  p.description.empty() ? "" : " (" + p.description + ")");
      out.push_back(std::move(b));
    }
    return out;
  }

  BoundInitialState BindInitialState(const TaskSpec& spec, const BindContext& ctx,
                                     int home_key) const {
    const mjModel* m = model->get();
    const InitialStateSpec& init = spec.detail->initial_state;
    BoundInitialState out;
    out.home_key = home_key;
    out.min_distance = init.min_distance;
    for (const InitialStateSpec::Fixture& f : init.fixtures) {
      BoundInitialState::Fixture fixture;
      fixture.body = ctx.Body(f.body);
      fixture.mocap = m->body_mocapid[fixture.body];
      if (fixture.mocap < 0) {
        ctx.Fail(f.body.mark, f.body.path,
                 fmt::format("body '{}' is not a mocap body; fixtures are placed through "
                             "mjData.mocap_pos/mocap_quat (give the body mocap=\"true\"), free "
                             "bodies go under objects",
                             model->Name(mjOBJ_BODY, fixture.body)));
      }
      for (const auto& other : out.fixtures) {
        if (other.body == fixture.body) {
          ctx.Fail(f.body.mark, f.body.path,
                   fmt::format("fixture '{}' is listed twice", model->Name(mjOBJ_BODY, fixture.body)));
        }
      }
      if (f.x) fixture.x = ToRange(*f.x);
      if (f.y) fixture.y = ToRange(*f.y);
      if (f.yaw) fixture.yaw = ToRange(*f.yaw);
      out.fixtures.push_back(fixture);
    }
    for (const InitialStateSpec::Joint& j : init.joints) {
      BoundInitialState::Joint joint;
      joint.joint = ctx.ScalarJoint(j.joint);
      joint.value = ToRange(j.value);
      const std::string name = model->Name(mjOBJ_JOINT, joint.joint);
      for (const auto& other : out.joints) {
        if (other.joint == joint.joint) {
          ctx.Fail(j.joint.mark, j.joint.path, fmt::format("joint '{}' is set twice", name));
        }
      }
      CheckJointRange(ctx, *model, joint.joint, joint.value, j.value);
      out.joints.push_back(joint);
    }
    auto check_free = [&](const LocatedString& s, int body, const char* what) {
      if (!IsFreeBody(m, body)) {
        ctx.Fail(s.mark, s.path,
                 fmt::format("body '{}' is not a free body (a body with one <freejoint/>); {} "
                             "must be free bodies{}",
                             model->Name(mjOBJ_BODY, body), what,
                             m->body_mocapid[body] >= 0 ? " — place mocap bodies under fixtures"
                                                        : ""));
      }
      auto placed = [&](const auto& list) {
        return std::any_of(list.begin(), list.end(), [&](const auto& o) { return o.body == body; });
      };
      if (placed(out.objects) ||
          std::count(out.park.begin(), out.park.end(), body)) {
        ctx.Fail(s.mark, s.path,
                 fmt::format("body '{}' is already placed or parked; list each body once",
                             model->Name(mjOBJ_BODY, body)));
      }
    };
    for (const InitialStateSpec::Object& o : init.objects) {
      BoundInitialState::Object object;
      object.body = ctx.Body(o.body);
      check_free(o.body, object.body, "objects");
      object.region = ctx.BoxSite(o.region);
      object.margin = o.margin;
      object.min_distance = o.min_distance.value_or(init.min_distance);
      object.yaw = ToRange(o.yaw);
      object.bottom_offset = BottomOffset(m, object.body);
      const double* size = m->site_size + 3 * object.region;
      if (o.margin > std::min(size[0], size[1])) {
        ctx.Fail(o.mark, o.path + ".margin",
                 fmt::format("margin {} leaves no room in region '{}' (half sizes {}, {}); use a "
                             "margin below {}",
                             o.margin, model->Name(mjOBJ_SITE, object.region), size[0], size[1],
                             std::min(size[0], size[1])));
      }
      out.objects.push_back(object);
    }
    for (const LocatedString& s : init.park) {
      int body = ctx.Body(s);
      check_free(s, body, "parked bodies");
      out.park.push_back(body);
    }
    for (int body = 1; body < m->nbody; ++body) {
      if (!IsFreeBody(m, body)) continue;
      bool placed = std::any_of(out.objects.begin(), out.objects.end(),
                                [&](const auto& o) { return o.body == body; }) ||
                    std::count(out.park.begin(), out.park.end(), body);
      if (!placed) {
        ctx.Fail(init.mark, "initial_state",
                 fmt::format("free body '{}' of scene {} is neither placed (objects) nor parked "
                             "(park); add it to one of them so that every episode starts from a "
                             "defined state",
                             model->Name(mjOBJ_BODY, body), spec.scene));
      }
    }
    return out;
  }
};

Eigen::Vector2d ParkingSpot(int k) {
  return {-1.0 - 0.25 * (k % 8), 2.5 + 0.25 * (k / 8)};
}

std::uint64_t EpisodeSeed(const std::string& task_id, const std::string& variation,
                          std::uint64_t seed) {
  std::uint64_t hash = 14695981039346656037ull;
  auto mix = [&hash](unsigned char byte) {
    hash ^= byte;
    hash *= 1099511628211ull;
  };
  for (char c : task_id) mix(static_cast<unsigned char>(c));
  mix(0);
  for (char c : variation) mix(static_cast<unsigned char>(c));
  mix(0);
  for (int i = 0; i < 8; ++i) mix(static_cast<unsigned char>(seed >> (8 * i)));
  return hash;
}

double BottomOffset(const mjModel* m, int body) {
  bool any_collidable = false;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == body && (m->geom_contype[g] || m->geom_conaffinity[g])) {
      any_collidable = true;
    }
  }
  double lowest = 0.0;
  bool found = false;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != body) continue;
    if (any_collidable && !(m->geom_contype[g] || m->geom_conaffinity[g])) continue;
    mjtNum mat[9];
    mju_quat2Mat(mat, m->geom_quat + 4 * g);
    // The body's z axis expressed in the geom frame.
    const double d0 = mat[6], d1 = mat[7], d2 = mat[8];
    const double* s = m->geom_size + 3 * g;
    double extent = 0.0;
    switch (m->geom_type[g]) {
      case mjGEOM_BOX:
        extent = std::abs(d0) * s[0] + std::abs(d1) * s[1] + std::abs(d2) * s[2];
        break;
      case mjGEOM_SPHERE:
        extent = s[0];
        break;
      case mjGEOM_CAPSULE:
        extent = s[0] + s[1] * std::abs(d2);
        break;
      case mjGEOM_CYLINDER:
        extent = s[0] * std::sqrt(std::max(0.0, 1.0 - d2 * d2)) + s[1] * std::abs(d2);
        break;
      case mjGEOM_ELLIPSOID:
        extent = std::sqrt(s[0] * s[0] * d0 * d0 + s[1] * s[1] * d1 * d1 + s[2] * s[2] * d2 * d2);
        break;
      default:
        extent = m->geom_rbound[g];
        break;
    }
    double bottom = m->geom_pos[3 * g + 2] - extent;
    lowest = found ? std::min(lowest, bottom) : bottom;
    found = true;
  }
  return found ? -lowest : 0.0;
}

BoundTask::BoundTask(const TaskSpec& spec, sim::ModelPtr model)
    : spec_(spec), impl_(std::make_unique<Impl>()) {
  if (!spec_.detail) throw std::invalid_argument("BoundTask needs a TaskSpec loaded from YAML");
  if (!model) throw std::invalid_argument("BoundTask needs a model");
  impl_->model = std::move(model);
  const sim::Model& m = *impl_->model;
  int home_key = m.FindId(mjOBJ_KEY, "home");
  if (home_key < 0) {
    throw TaskSpecError(spec_.file, spec_.detail->scene_mark.line,
                        spec_.detail->scene_mark.column, "scene",
                        fmt::format("scene model {} has no keyframe named 'home'; initial states "
                                    "start from it (add <keyframe><key name=\"home\" .../>)",
                                    m.source()));
  }
  for (int v = 0; v < spec_.num_variations(); ++v) {
    BindContext context(m, spec_.file, spec_.FieldsOf(v), spec_.variations[v].name);
    Impl::Bound bound;
    bound.init = impl_->BindInitialState(spec_, context, home_key);
    bound.success = impl_->BindPredicates(spec_, context);
    bound.perturbations = impl_->BindPerturbations(spec_, context);
    impl_->variations.push_back(std::move(bound));
  }
}

BoundTask::~BoundTask() = default;
BoundTask::BoundTask(BoundTask&&) noexcept = default;
BoundTask& BoundTask::operator=(BoundTask&&) noexcept = default;

const sim::ModelPtr& BoundTask::model() const { return impl_->model; }

const BoundInitialState& BoundTask::InitialState(int v) const {
  spec_.FieldsOf(v);  // range check
  return impl_->variations[v].init;
}

const std::vector<std::unique_ptr<Predicate>>& BoundTask::Success(int v) const {
  spec_.FieldsOf(v);
  return impl_->variations[v].success;
}

const std::vector<BoundPerturbation>& BoundTask::Perturbations(int v) const {
  spec_.FieldsOf(v);
  return impl_->variations[v].perturbations;
}

std::vector<std::unique_ptr<Predicate>> BoundTask::BindSuccess(const Fields& fields) const {
  return BindSuccessIn(spec_, *impl_->model, fields);
}

std::vector<std::unique_ptr<Predicate>> BindSuccessIn(const TaskSpec& spec, const sim::Model& model,
                                                      const Fields& fields) {
  if (!spec.detail) throw std::invalid_argument("BindSuccessIn needs a TaskSpec loaded from YAML");
  Fields merged = spec.params;
  for (const auto& [key, value] : fields) merged[key] = value;
  BindContext context(model, spec.file, merged, "");
  std::vector<std::unique_ptr<Predicate>> out;
  for (const PredicateSpec& predicate : spec.detail->success) {
    out.push_back(BindPredicate(predicate, context));
  }
  return out;
}

bool BoundTask::Succeeded(const sim::Simulation& sim, int v) const {
  const auto& predicates = Success(v);
  return std::all_of(predicates.begin(), predicates.end(),
                     [&](const auto& p) { return p->Holds(sim); });
}

std::string BoundTask::ExplainSuccess(const sim::Simulation& sim, int v) const {
  std::string out;
  for (const auto& predicate : Success(v)) {
    if (!out.empty()) out += "\n";
    out += predicate->Explain(sim);
  }
  return out;
}

void BoundTask::ApplyInitialState(sim::Simulation& sim, int v, std::uint64_t seed) const {
  const BoundInitialState& init = InitialState(v);
  if (sim.m() != impl_->model->get()) {
    throw std::invalid_argument(fmt::format(
        "task {}: the simulation runs model {}, the task is bound to {}", spec_.id,
        sim.model().source(), impl_->model->source()));
  }
  const mjModel* m = sim.m();
  mjData* d = sim.d();
  const std::string& variation = spec_.variations[v].name;
  std::mt19937_64 rng(EpisodeSeed(spec_.id, variation, seed));

  sim.Reset(init.home_key);
  for (const auto& fixture : init.fixtures) {
    double* pos = d->mocap_pos + 3 * fixture.mocap;
    if (fixture.x) pos[0] = Uniform(rng, *fixture.x);
    if (fixture.y) pos[1] = Uniform(rng, *fixture.y);
    if (fixture.yaw) {
      double yaw = Uniform(rng, *fixture.yaw);
      double* quat = d->mocap_quat + 4 * fixture.mocap;
      quat[0] = std::cos(yaw / 2);
      quat[1] = 0.0;
      quat[2] = 0.0;
      quat[3] = std::sin(yaw / 2);
    }
  }
  for (const auto& joint : init.joints) {
    d->qpos[m->jnt_qposadr[joint.joint]] = Uniform(rng, joint.value);
    d->qvel[m->jnt_dofadr[joint.joint]] = 0.0;
  }
  sim.Forward();

  // Distances are 3-D: objects in drawers stacked above each other share their xy position.
  std::vector<Eigen::Vector3d> placed;
  size_t failed_object = 0;
  bool all_placed = init.objects.empty();
  for (int round = 0; round < kPlacementRounds && !all_placed; ++round) {
    placed.clear();
    all_placed = true;
    for (size_t i = 0; i < init.objects.size() && all_placed; ++i) {
      const auto& object = init.objects[i];
      const int site = object.region;
      const double* size = m->site_size + 3 * site;
      const double* site_mat = d->site_xmat + 9 * site;
      const BoundInitialState::Range u_range{-(size[0] - object.margin), size[0] - object.margin};
      const BoundInitialState::Range v_range{-(size[1] - object.margin), size[1] - object.margin};
      bool done = false;
      for (int attempt = 0; attempt < kPlacementAttempts && !done; ++attempt) {
        const double u = Uniform(rng, u_range);
        const Eigen::Vector3d xyz = RegionPoint(d, m, site, u, Uniform(rng, v_range),
                                                object.bottom_offset + kDropClearance);
        bool clear = std::all_of(placed.begin(), placed.end(), [&](const Eigen::Vector3d& other) {
          return (other - xyz).norm() >= object.min_distance;
        });
        if (!clear) continue;
        double yaw = Uniform(rng, object.yaw);
        double site_quat[4], yaw_quat[4] = {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}, quat[4];
        mju_mat2Quat(site_quat, site_mat);
        mju_mulQuat(quat, site_quat, yaw_quat);
        mju_normalize4(quat);
        SetFreePose(m, d, object.body, xyz.data(), quat);
        placed.push_back(xyz);
        done = true;
      }
      if (!done) {
        all_placed = false;
        failed_object = i;
      }
    }
  }
  if (!all_placed) {
    const auto& object = init.objects[failed_object];
    throw std::runtime_error(fmt::format(
        "task {}, variation {}, seed {}: could not place {} in region {} at least {} m from the "
        "objects placed before it ({} rounds of {} attempts); enlarge the region or reduce "
        "margin or min_distance in {}",
        spec_.id, variation, seed, sim.model().Name(mjOBJ_BODY, object.body),
        sim.model().Name(mjOBJ_SITE, object.region), object.min_distance, kPlacementRounds,
        kPlacementAttempts, spec_.file.string()));
  }
  for (size_t k = 0; k < init.park.size(); ++k) {
    Eigen::Vector2d spot = ParkingSpot(static_cast<int>(k));
    const double pos[3] = {spot.x(), spot.y(), BottomOffset(m, init.park[k]) + kDropClearance};
    const double quat[4] = {1, 0, 0, 0};
    SetFreePose(m, d, init.park[k], pos, quat);
  }
  sim.Forward();
}

}  // namespace decobench::task
