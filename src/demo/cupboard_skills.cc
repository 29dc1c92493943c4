// Scripted skills of the cupboard domain (assets/objects/cupboard.xml, groceries.xml).
//
// Groceries stand upright on the table and are grasped top-down across their thin side, near the
// top. In the cupboard they lie with their top face towards the opening: the hand, horizontal
// with the fingers horizontal, enters through the opening along the cupboard's inward axis.
// Moving a grocery between the two turns the hand about its finger axis, which turns the box
// with it. Every keyframe is computed from the current simulation state: the cupboard pose
// (mocap), the box pose (its geom) and the box's measured pose in the hand, re-measured after
// each long carry, so that an imperfect grasp or a slip is compensated when the box is set down
// square on the shelf or the table.
//
// Before moving, each skill dry-runs its candidate keyframe chains (DryRun: the executor's IK and
// collision world, no physics) and executes the first feasible one; candidates differ by finger
// sign, target slot, a small pitch or turn of the hand, and optional staging keyframes that
// split a large reorientation (the IK, seeded with the current configuration, otherwise tends to
// land on joint limits for the horizontal hand).
#include <decobench/demo/primitives.h>
#include <decobench/robot/kinematics.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::demo {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using motion::KeyframeAction;
using motion::MotionMode;

const Vector3d kUp(0, 0, 1);

constexpr double kTopGraspDepth = 0.035;  // TCP below a box's top face (palm stays 1 cm clear)
constexpr double kMinPadLift = 0.02;      // lowest TCP height above a box's bottom face
constexpr double kMaxGraspWidth = 0.072;  // widest side the 0.08 m opening grasps with margin
constexpr double kShelfDepth = 0.045;     // in-cupboard: the box's top face this far inside
constexpr double kDrop = 0.004;           // release height of a box above its support
constexpr double kInsertLift = 0.01;      // boxes slide in/out this far above the shelf
constexpr double kPickLift = 0.15;        // lift after a top-down grasp
constexpr double kPreGrasp = 0.12;        // top-down pre-grasp distance
constexpr double kFaceStandoff = 0.07;    // horizontal pre-grasp: TCP this far before the face
constexpr double kOutsideMargin = 0.03;   // boxes leave/enter the opening with this clearance
constexpr double kTableLift = 0.12;       // carry height of a box above its table spot
constexpr double kRetreat = 0.08;         // the open hand backs off this far (outside the opening)
// Table spots keep this far (centre to centre) from other bodies: the hand reaches 0.1 m along
// its finger axis, over the tallest box (the sugar) beside a short one.
constexpr double kTableClearance = 0.15;
// Every keyframe configuration keeps this margin from the joint limits: a goal on a limit leaves
// the settled arm a hair beyond it, and the executor then refuses the next Cartesian line.
constexpr double kLimitMargin = 0.01;
constexpr double kAutoLinear = 0.12;  // ExecutorOptions::auto_linear_distance
// Lateral offsets (m) tried for a box in the cupboard, centre first. A slot is free when no box
// in the cupboard is within 0.1 m laterally; the outer slots at +-0.11 m (the cupboard's spots,
// assets/objects/cupboard.xml) take a second and a third grocery beside one at the centre, as
// assets/objects/container_capacity.yaml counts them.
constexpr double kCupboardSlots[] = {0.0, -0.05, 0.05, -0.09, 0.09, -0.11, 0.11};

// ---- geometry -----------------------------------------------------------------------------

// A box-shaped free body: its (only) box geom in world coordinates.
struct Box {
  int body = -1;
  Vector3d centre;
  Matrix3d rot;   // geom axes (columns) in the world
  Vector3d half;  // half sizes along the geom axes
  // Half-extent of the box along a world direction.
  double Extent(const Vector3d& dir) const {
    double e = 0;
    for (int i = 0; i < 3; ++i) e += std::abs(rot.col(i).dot(dir)) * half[i];
    return e;
  }
  Box Turned(const Matrix3d& r) const {
    Box b = *this;
    b.rot = r;
    return b;
  }
};

Box ReadBox(const sim::Simulation& sim, const std::string& name) {
  const mjModel* m = sim.m();
  Box b;
  b.body = sim.model().BodyId(name);
  if (m->body_geomnum[b.body] < 1 || m->geom_type[m->body_geomadr[b.body]] != mjGEOM_BOX) {
    throw std::invalid_argument(fmt::format("body '{}': cupboard skills handle box geoms only", name));
  }
  const int g = m->body_geomadr[b.body];
  const Pose p = Pose::FromMujocoMat(sim.d()->geom_xpos + 3 * g, sim.d()->geom_xmat + 9 * g);
  b.centre = p.position;
  b.rot = p.orientation.toRotationMatrix();
  b.half = Vector3d(m->geom_size[3 * g], m->geom_size[3 * g + 1], m->geom_size[3 * g + 2]);
  return b;
}

// The cupboard's frame: `out` points out of the opening, `lateral` along it (both horizontal);
// `opening` is the centre of the opening on the shelf.
struct Cupboard {
  Vector3d out, lateral, opening;
  double shelf_z = 0.0;
  // Depth of a point behind the opening plane (positive inside).
  double Depth(const Vector3d& p) const { return (opening - p).dot(out); }
};

Cupboard LocateCupboard(const sim::Simulation& sim) {
  const Pose body = BodyPose(sim, "cupboard");
  Cupboard c;
  c.out = body.orientation * Vector3d::UnitX();
  c.out.z() = 0;
  c.out.normalize();
  c.lateral = kUp.cross(c.out);
  c.opening = SitePose(sim, "cupboard_opening").position;
  c.shelf_z = c.opening.z();
  return c;
}

// Hand orientation from its approach axis and finger axis (made orthogonal to the approach).
Quaterniond HandFrame(const Vector3d& approach, const Vector3d& finger) {
  Matrix3d r;
  r.col(2) = approach.normalized();
  r.col(1) = (finger - finger.dot(r.col(2)) * r.col(2)).normalized();
  r.col(0) = r.col(1).cross(r.col(2));
  return Quaterniond(r);
}

// The box axes snapped onto the nearest of +-a, +-b, +-c (a right-handed orthonormal frame).
Matrix3d SnapToFrame(const Matrix3d& rot, const std::array<Vector3d, 3>& frame) {
  Matrix3d out;
  std::array<bool, 3> used{false, false, false};
  for (int i = 0; i < 3; ++i) {
    int best = -1;
    double best_dot = -1;
    for (int j = 0; j < 3; ++j) {
      const double d = std::abs(rot.col(i).dot(frame[j]));
      if (!used[j] && d > best_dot) best = j, best_dot = d;
    }
    used[best] = true;
    out.col(i) = (rot.col(i).dot(frame[best]) >= 0 ? 1.0 : -1.0) * frame[best];
  }
  return out;
}

// The rotation `rot` turned by the smallest rotation that makes its most vertical axis vertical.
Matrix3d MakeUpright(const Matrix3d& rot) {
  int v = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(rot.col(i).z()) > std::abs(rot.col(v).z())) v = i;
  }
  const Vector3d axis = rot.col(v).z() >= 0 ? Vector3d(rot.col(v)) : Vector3d(-rot.col(v));
  return Quaterniond::FromTwoVectors(axis, kUp).toRotationMatrix() * rot;
}

// The TCP pose that puts a held box at (centre, rot), keeping the box's current pose in the hand.
Pose HandFor(const Box& box, const Pose& tcp, const Matrix3d& rot, const Vector3d& centre) {
  const Matrix3d tcp_in_box = box.rot.transpose() * tcp.orientation.toRotationMatrix();
  const Vector3d tcp_pos_in_box = box.rot.transpose() * (tcp.position - box.centre);
  return {centre + rot * tcp_pos_in_box, Quaterniond(rot * tcp_in_box).normalized()};
}

// The box's rotation after the hand turns from `tcp` to `hand` (box fixed in the hand).
Matrix3d CarriedRotation(const Box& box, const Pose& tcp, const Quaterniond& hand) {
  return hand.toRotationMatrix() * tcp.orientation.toRotationMatrix().transpose() * box.rot;
}

// Rotation by `angle` about world z.
Matrix3d RotZ(double angle) { return Eigen::AngleAxisd(angle, kUp).toRotationMatrix(); }

// Free bodies other than `self` (their origins), e.g. to keep spots clear.
std::vector<Vector3d> OtherFreeBodies(const sim::Simulation& sim, int self) {
  std::vector<Vector3d> out;
  const mjModel* m = sim.m();
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_FREE || m->jnt_bodyid[j] == self) continue;
    const double* p = sim.d()->xpos + 3 * m->jnt_bodyid[j];
    out.emplace_back(p[0], p[1], p[2]);
  }
  return out;
}

// ---- keyframe chains ----------------------------------------------------------------------

// One keyframe of a skill. `dry_check` asks the dry run to check collisions even where the
// executed keyframe ignores them (e.g. a final lowering onto a support).
struct Step {
  std::string label;
  KeyframeAction action;
  bool dry_check = false;
};
using Chain = std::vector<Step>;

Step Planned(std::string label, const Pose& p, bool open) {
  return {std::move(label), {p, open, false, MotionMode::kPlanned}};
}
Step Line(std::string label, const Pose& p, bool open, bool ignore_collisions = false) {
  return {std::move(label), {p, open, ignore_collisions, MotionMode::kLinear}};
}

// Where a chain starts (or ends): arm configuration, TCP pose and gripper state.
struct ArmState {
  robot::ArmConfig q;
  Pose tcp;
  bool open = true;
};

ArmState CurrentState(SkillContext& ctx) {
  return {ctx.executor.controller().handles().ArmQpos(ctx.sim.d()), ctx.executor.TcpPose(),
          ctx.executor.GripperOpen()};
}

// Dry-runs keyframe chains on the executor's kinematics and collision world, without physics:
// planned keyframes solve IK from the previous configuration exactly as the executor does
// (rejecting colliding solutions unless collisions are ignored), Cartesian ones follow the line
// in 5 mm IK steps. Each keyframe's configuration must keep kLimitMargin from the joint limits.
class DryRun {
 public:
  // Syncs the collision world with the simulation; a held body moves with the hand.
  explicit DryRun(SkillContext& ctx, int held_body = -1)
      : ctx_(ctx), world_(ctx.executor.collision_world()), held_(held_body) {
    world_.DetachAll();
    world_.SyncScene(ctx.sim.d());
    if (held_body >= 0) world_.AttachBody(held_body);
  }
  ~DryRun() { world_.DetachAll(); }
  DryRun(const DryRun&) = delete;
  DryRun& operator=(const DryRun&) = delete;

  // Re-syncs the world as if the hand, at configuration `q` with the fingers at `finger` (m per
  // finger), held free body `body` at `body_pose`: to dry-run what follows a grasp before it is
  // made. Undo() returns to the simulation's state.
  void Pretend(int body, const robot::ArmConfig& q, const Pose& body_pose, double finger) {
    const mjModel* m = ctx_.sim.m();
    mjData* d = mj_makeData(m);
    mj_copyData(d, m, ctx_.sim.d());
    const auto& h = ctx_.executor.controller().handles();
    h.SetArmQpos(d, q);
    for (int i = 0; i < 2; ++i) d->qpos[h.finger_qpos[i]] = finger;
    double* qpos = d->qpos + m->jnt_qposadr[m->body_jntadr[body]];
    for (int i = 0; i < 3; ++i) qpos[i] = body_pose.position[i];
    qpos[3] = body_pose.orientation.w(), qpos[4] = body_pose.orientation.x();
    qpos[5] = body_pose.orientation.y(), qpos[6] = body_pose.orientation.z();
    world_.DetachAll();
    world_.SyncScene(d);
    world_.AttachBody(body);
    mj_deleteData(d);
  }
  void Undo() {
    world_.DetachAll();
    world_.SyncScene(ctx_.sim.d());
    if (held_ >= 0) world_.AttachBody(held_);
  }

  // True when configuration `q` is collision-free (scene as synced, held body attached).
  bool Free(const robot::ArmConfig& q) const { return !world_.InCollision(q); }

  // The joint-space distance the chain travels from the current state, or nothing when it is
  // infeasible.
  std::optional<double> Check(const Chain& chain) { return Check(chain, CurrentState(ctx_)); }
  // The same from `start`; `end` (optional) receives the state after the last keyframe.
  std::optional<double> Check(const Chain& chain, const ArmState& start, ArmState* end = nullptr) {
    auto& kin = ctx_.executor.kinematics();
    const robot::ArmConfig lower = robot::PandaLimits::Lower().array() + kLimitMargin;
    const robot::ArmConfig upper = robot::PandaLimits::Upper().array() - kLimitMargin;
    robot::ArmConfig q = start.q;
    Pose from = start.tcp;
    // After a release the held body stays behind where the dry run cannot place it: the
    // keyframes after it (retreats, which ignore collisions) are not checked.
    bool open = start.open, released = false;
    double travel = 0;
    for (const Step& step : chain) {
      const KeyframeAction& a = step.action;
      const bool check = (!a.ignore_collisions || step.dry_check) && !released;
      const bool linear = a.mode == MotionMode::kLinear ||
                          (a.mode == MotionMode::kAuto &&
                           (a.tcp_pose.position - from.position).norm() < kAutoLinear);
      robot::ArmConfig next;
      if (linear) {
        if (!Line(from, a.tcp_pose, q, check, next)) return std::nullopt;
      } else {
        std::function<bool(const robot::ArmConfig&)> accept;
        if (check) accept = [this](const robot::ArmConfig& c) { return !world_.InCollision(c); };
        const motion::ExecutorOptions& o = ctx_.executor.options();
        robot::IkOptions ik;  // as KeyframeExecutor::PlanPath solves goals
        ik.seed = static_cast<unsigned>(o.seed);
        ik.position_tolerance = o.position_tolerance / 5;
        ik.rotation_tolerance = o.rotation_tolerance / 5;
        const robot::IkResult r = kin.Solve(a.tcp_pose, q, ik, accept);
        if (!r.ok()) return std::nullopt;
        next = r.q;
      }
      if ((next.array() < lower.array()).any() || (next.array() > upper.array()).any()) {
        return std::nullopt;
      }
      travel += (next - q).norm();
      q = next;
      from = a.tcp_pose;
      released = released || (!open && a.gripper_open);
      open = a.gripper_open;
    }
    if (end) *end = {q, from, open};
    return travel;
  }

 private:
  bool Line(const Pose& from, const Pose& to, robot::ArmConfig q, bool check, robot::ArmConfig& out) {
    auto& kin = ctx_.executor.kinematics();
    const double distance = (to.position - from.position).norm();
    const double angle = AngleBetween(from.orientation, to.orientation);
    const double step = ctx_.executor.options().cartesian_step;
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(distance / step, angle / 0.05))));
    robot::IkOptions plain;
    plain.null_space_gain = 0.0;
    plain.max_attempts = 1;
    robot::IkOptions retry;
    retry.max_attempts = 1;
    retry.max_iterations = 400;
    for (int i = 1; i <= n; ++i) {
      const Pose p = Interpolate(from, to, static_cast<double>(i) / n);
      robot::IkResult r = kin.Solve(p, q, plain);
      if (!r.ok()) r = kin.Solve(p, q, retry);
      if (!r.ok() || (r.q - q).cwiseAbs().maxCoeff() > 0.3) return false;
      q = r.q;
      if (check && (i % 3 == 0 || i == n) && world_.InCollision(q)) return false;
    }
    out = q;
    return true;
  }

  SkillContext& ctx_;
  motion::CollisionWorld& world_;
  int held_ = -1;
};

// `chain`, or `chain` after one or two staging keyframes, whichever dry-runs first. Staging
// keyframes split the move to the chain's first keyframe: first interpolated in Cartesian space
// (position and orientation); then, when the executor's IK would still land on a joint limit,
// taken from the joint-space path towards a configuration of the first keyframe that keeps clear
// of the limits (found with extra IK restarts), so that each IK solve starts near that solution.
// `start` defaults to the current state; `end` (optional) receives the state after the chain.
std::optional<Chain> Staged(SkillContext& ctx, DryRun& dry, const Chain& chain, const std::string& label,
                            std::optional<ArmState> start = std::nullopt, ArmState* end = nullptr) {
  if (!start) start = CurrentState(ctx);
  if (dry.Check(chain, *start, end)) return chain;
  const Pose from = start->tcp;
  const Pose& to = chain.front().action.tcp_pose;
  const bool open = chain.front().action.gripper_open;
  auto with = [&](const std::vector<Pose>& stages) {
    Chain staged;
    for (const Pose& p : stages) staged.push_back(Planned(label, p, open));
    staged.insert(staged.end(), chain.begin(), chain.end());
    return staged;
  };
  for (const std::vector<double>& fractions : std::vector<std::vector<double>>{{0.5}, {0.35, 0.7}}) {
    std::vector<Pose> stages;
    for (double f : fractions) stages.push_back(Interpolate(from, to, f));
    Chain staged = with(stages);
    if (dry.Check(staged, *start, end)) return staged;
  }
  auto& kin = ctx.executor.kinematics();
  const robot::ArmConfig q0 = start->q;
  constexpr double kClear = 0.1;
  const robot::ArmConfig lower = robot::PandaLimits::Lower().array() + kClear;
  const robot::ArmConfig upper = robot::PandaLimits::Upper().array() - kClear;
  for (unsigned seed = 2; seed <= 9; ++seed) {
    robot::IkOptions o;
    o.seed = seed;
    const robot::IkResult goal = kin.Solve(to, q0, o, [&](const robot::ArmConfig& q) {
      return (q.array() > lower.array()).all() && (q.array() < upper.array()).all() && dry.Free(q);
    });
    if (!goal.ok()) continue;
    for (const std::vector<double>& fractions : std::vector<std::vector<double>>{{0.5}, {0.33, 0.67}, {0.25, 0.5, 0.75}}) {
      std::vector<Pose> stages;
      for (double f : fractions) stages.push_back(kin.ForwardTcp(q0 + f * (goal.q - q0)));
      Chain staged = with(stages);
      if (dry.Check(staged, *start, end)) return staged;
    }
  }
  return std::nullopt;
}

bool RunChain(KeyframeRunner& run, const Chain& chain) {
  for (const Step& s : chain) {
    if (!run.Run(s.label, s.action)) return false;
  }
  return true;
}

// A failed result for a check the skill makes itself (no feasible keyframes, box not held).
SkillResult Fail(KeyframeRunner& run, const std::string& label, const std::string& why) {
  SkillResult r = run.Result();
  if (!r.ok) return r;
  r.ok = false;
  r.failed_keyframe = label;
  r.last.status = motion::ExecutionStatus::kUnreachable;
  r.last.message = why;
  return r;
}

bool Held(const SkillContext& ctx, int body) {
  const std::vector<int> grasped = ctx.executor.GraspedBodies();
  return std::find(grasped.begin(), grasped.end(), body) != grasped.end();
}

// ---- top-down pick from the table ----------------------------------------------------------

// Approach, grasp (fingers across the narrower horizontal side, the TCP kTopGraspDepth below the
// top face) and lift; tilts the hand forward when a vertical grasp is out of reach.
std::optional<Chain> PickChain(SkillContext& ctx, const std::string& g, std::string& why) {
  const Box box = ReadBox(ctx.sim, g);
  int vertical = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(box.rot.col(i).z()) > std::abs(box.rot.col(vertical).z())) vertical = i;
  }
  int finger = -1;
  for (int i = 0; i < 3; ++i) {
    if (i != vertical && (finger < 0 || box.half[i] < box.half[finger])) finger = i;
  }
  if (2 * box.half[finger] > kMaxGraspWidth) {
    why = fmt::format("{} is {:.3f} m wide across its narrowest side", g, 2 * box.half[finger]);
    return std::nullopt;
  }
  const Vector3d axis = box.rot.col(finger);
  const double yaw = std::atan2(axis.y(), axis.x());
  const double half_h = box.Extent(kUp);
  const double z = box.centre.z() + std::max(half_h - kTopGraspDepth, -half_h + kMinPadLift);
  const Vector3d grasp(box.centre.x(), box.centre.y(), z);
  DryRun dry(ctx);
  // A box high up (on the chest top, at the edge of the top-down workspace) may need a shorter
  // approach and lift, and a hand tilted further forward, than one on the table.
  for (double tilt : {0.0, 0.2, 0.35, 0.5, 0.7}) {
    for (double reach : {1.0, 0.6}) {
      const Quaterniond q = TopDown(yaw, tilt);
      const Vector3d back = -reach * kPreGrasp * (q * Vector3d::UnitZ());
      Chain chain = {Step{"approach " + g, {{grasp + back, q}, true, false, MotionMode::kAuto}},
                     Line("grasp " + g, {grasp, q}, false),
                     Line("lift " + g, {grasp + reach * kPickLift * kUp, q}, false, true)};
      if (auto staged = Staged(ctx, dry, chain, "move above " + g)) return staged;
    }
  }
  why = fmt::format("no reachable collision-free top-down grasp of {} at ({:.3f}, {:.3f}, {:.3f})",
                    g, grasp.x(), grasp.y(), grasp.z());
  return std::nullopt;
}

// ---- box_in_cupboard ------------------------------------------------------------------------

// Keyframes that slide the held box into the cupboard so that it ends with rotation `rot` and
// centre `centre` (kDrop above the shelf), release it and back out along `out`.
Chain InsertChain(SkillContext& ctx, const std::string& g, const Cupboard& cup, const Box& box,
                  const Pose& tcp, const Matrix3d& rot, const Vector3d& centre, const Vector3d& out,
                  bool with_carry) {
  const Pose place = HandFor(box, tcp, rot, centre);
  const Pose insert{place.position + kInsertLift * kUp, place.orientation};
  // Before the insertion the whole box is outside the opening.
  const double far_depth = cup.Depth(centre) + box.Turned(rot).Extent(cup.out);
  const Pose pre{insert.position + (far_depth + kOutsideMargin) * out, place.orientation};
  const Pose retreat{place.position + (cup.Depth(place.position) + kRetreat) * out, place.orientation};
  Chain chain;
  if (with_carry) chain.push_back(Planned("carry " + g, pre, false));
  chain.push_back(Line("insert " + g, insert, false));
  chain.push_back(Line("lower " + g, place, false, true));
  chain.back().dry_check = true;
  chain.push_back(Line("release " + g, place, true, true));
  chain.push_back(Line("retreat", retreat, true, true));
  return chain;
}

SkillResult BoxInCupboard(SkillContext& ctx) {
  const std::string& g = ctx.Field("g");
  KeyframeRunner run(ctx);
  std::string why;
  const auto pick = PickChain(ctx, g, why);
  if (!pick) return Fail(run, "approach " + g, why);
  if (!RunChain(run, *pick)) return run.Result();
  Box box = ReadBox(ctx.sim, g);
  if (!Held(ctx, box.body)) return Fail(run, "lift " + g, g + " is not held after the lift");

  const Cupboard cup = LocateCupboard(ctx.sim);
  Pose tcp = ctx.executor.TcpPose();
  const std::vector<Vector3d> others = OtherFreeBodies(ctx.sim, box.body);
  // Candidates: the box square in the middle of the cupboard, else beside it or turned a little
  // about z; either finger sign (the box lies on one long side or the other).
  struct Target {
    Matrix3d rot;
    Vector3d centre, out;
    Chain chain;
  };
  std::optional<Target> target;
  {
    DryRun dry(ctx, box.body);
    for (double turn : {0.0, 0.15, -0.15}) {
      const Vector3d out = RotZ(turn) * cup.out, lateral = RotZ(turn) * cup.lateral;
      for (double offset : kCupboardSlots) {
        for (double sign : {1.0, -1.0}) {
          const Quaterniond hand = HandFrame(-out, sign * lateral);
          const Matrix3d rot = SnapToFrame(CarriedRotation(box, tcp, hand), {out, lateral, kUp});
          const Box placed = box.Turned(rot);
          const Vector3d centre = cup.opening - (kShelfDepth + placed.Extent(cup.out)) * cup.out +
                                  offset * cup.lateral + (placed.Extent(kUp) + kDrop) * kUp;
          // Keep clear of boxes already in the cupboard.
          const bool clear = std::all_of(others.begin(), others.end(), [&](const Vector3d& o) {
            const bool inside = cup.Depth(o) > -0.02 && std::abs(o.z() - cup.shelf_z - 0.14) < 0.16 &&
                                std::abs((o - cup.opening).dot(cup.lateral)) < 0.25;
            return !inside || std::abs((o - centre).dot(cup.lateral)) > 0.1;
          });
          if (!clear) continue;
          const Chain chain = InsertChain(ctx, g, cup, box, tcp, rot, centre, out, true);
          if (auto staged = Staged(ctx, dry, chain, "turn " + g)) {
            target = Target{rot, centre, out, *staged};
            break;
          }
        }
        if (target) break;
      }
      if (target) break;
    }
  }
  if (!target) return Fail(run, "carry " + g, "no reachable spot in the cupboard for " + g);
  // Carry to the opening, then insert with the grasp as it is now.
  for (const Step& s : target->chain) {
    if (!run.Run(s.label, s.action)) return run.Result();
    if (s.label == "carry " + g) break;
  }
  box = ReadBox(ctx.sim, g);
  if (!Held(ctx, box.body)) return Fail(run, "carry " + g, g + " is not held after the carry");
  tcp = ctx.executor.TcpPose();
  const Matrix3d rot = SnapToFrame(box.rot, {target->out, kUp.cross(target->out), kUp});
  Chain rest = InsertChain(ctx, g, cup, box, tcp, rot, target->centre, target->out, false);
  {
    DryRun dry(ctx, box.body);
    if (!dry.Check(rest)) rest.assign(target->chain.end() - 4, target->chain.end());
  }
  RunChain(run, rest);
  return run.Result();
}

// ---- box_out_of_cupboard --------------------------------------------------------------------

// Spots on the table (inside `table_region`, away from other bodies), the preferred one first:
// in front of the cupboard, as the original's target.
std::vector<Vector3d> TableSpots(const SkillContext& ctx, const Cupboard& cup, int self) {
  const int site = ctx.sim.model().SiteId("table_region");
  const Pose region = SitePose(ctx.sim, "table_region");
  const double* size = ctx.sim.m()->site_size + 3 * site;
  const std::vector<Vector3d> others = OtherFreeBodies(ctx.sim, self);
  const Vector3d preferred = cup.opening + 0.26 * cup.out;
  std::vector<Vector3d> spots;
  for (double back : {0.0, -0.06, 0.06, -0.12}) {
    for (double side : {0.0, -0.1, 0.1, -0.2, 0.2, -0.3, 0.3}) {
      Vector3d p = preferred + back * cup.out + side * cup.lateral;
      const Vector3d local = region.orientation.conjugate() * (p - region.position);
      if (std::abs(local.x()) > size[0] - 0.06 || std::abs(local.y()) > size[1] - 0.06) continue;
      const bool clear = std::all_of(others.begin(), others.end(), [&](const Vector3d& o) {
        return (o - p).head<2>().norm() > kTableClearance || o.z() > region.position.z() + 0.3;
      });
      if (!clear) continue;
      p.z() = region.position.z() - size[2];  // the table surface
      spots.push_back(p);
    }
  }
  std::stable_sort(spots.begin(), spots.end(), [&](const Vector3d& a, const Vector3d& b) {
    return (a - preferred).head<2>().norm() < (b - preferred).head<2>().norm();
  });
  return spots;
}

// Keyframes that set the held box down upright with rotation `rot` on the table at `spot`.
Chain PlaceOnTableChain(const std::string& g, const Box& box, const Pose& tcp, const Matrix3d& rot,
                        const Vector3d& spot, bool with_carry) {
  const Vector3d centre = spot + (box.Turned(rot).Extent(kUp) + kDrop) * kUp;
  const Pose place = HandFor(box, tcp, rot, centre);
  Chain chain;
  if (with_carry) chain.push_back(Planned("carry " + g, {place.position + kTableLift * kUp, place.orientation}, false));
  chain.push_back(Line("lower " + g, place, false, true));
  chain.back().dry_check = true;
  chain.push_back(Line("release " + g, place, true, true));
  chain.push_back(Line("retreat", {place.position + 0.1 * kUp, place.orientation}, true, true));
  return chain;
}

SkillResult BoxOutOfCupboard(SkillContext& ctx) {
  const std::string& g = ctx.Field("g");
  KeyframeRunner run(ctx);
  const Cupboard cup = LocateCupboard(ctx.sim);
  Box box = ReadBox(ctx.sim, g);
  // The face towards the opening (the box's top) and the lateral axis the fingers close along.
  int front = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(box.rot.col(i).dot(cup.out)) > std::abs(box.rot.col(front).dot(cup.out))) front = i;
  }
  int side = -1;
  for (int i = 0; i < 3; ++i) {
    if (i == front) continue;
    if (side < 0 || std::abs(box.rot.col(i).dot(cup.lateral)) > std::abs(box.rot.col(side).dot(cup.lateral))) side = i;
  }
  if (2 * box.half[side] > kMaxGraspWidth) {
    return Fail(run, "approach " + g, fmt::format("{} is {:.3f} m wide across its lying side", g, 2 * box.half[side]));
  }
  const Vector3d normal = (box.rot.col(front).dot(cup.out) >= 0 ? 1.0 : -1.0) * box.rot.col(front);
  const Vector3d face = box.centre + box.half[front] * normal;
  const Vector3d grasp = face - kTopGraspDepth * cup.out;
  const Vector3d lifted = grasp + kInsertLift * kUp;
  // Pull out until the far end of the box is outside the opening.
  const double far_depth = cup.Depth(box.centre) + box.Extent(cup.out);
  const Vector3d pulled = lifted + (far_depth + kOutsideMargin) * cup.out;
  // The hand horizontal, fingers along the box's lateral axis (pads parallel to its sides);
  // pitched down a little when that is out of reach.
  std::optional<Chain> take;
  {
    DryRun dry(ctx);
    for (double pitch : {0.0, 0.12, 0.25}) {
      const Vector3d in = std::cos(pitch) * -cup.out - std::sin(pitch) * kUp;
      for (double sign : {1.0, -1.0}) {
        const Quaterniond q = HandFrame(in, sign * box.rot.col(side));
        const Vector3d pre = grasp - (kTopGraspDepth + kFaceStandoff) * in;
        const Chain chain = {Planned("approach " + g, {pre, q}, true),
                             Line("grasp " + g, {grasp, q}, false),
                             Line("lift " + g, {lifted, q}, false, true),
                             Line("pull out " + g, {pulled, q}, false, true)};
        take = Staged(ctx, dry, chain, "move to the cupboard");
        if (take) break;
      }
      if (take) break;
    }
  }
  if (!take) return Fail(run, "approach " + g, "no reachable collision-free horizontal grasp of " + g);
  if (!RunChain(run, *take)) return run.Result();
  box = ReadBox(ctx.sim, g);
  if (!Held(ctx, box.body)) return Fail(run, "pull out " + g, g + " is not held after pulling it out");

  // Set it down upright: the hand pitches down about its finger axis and the box turns with it.
  Pose tcp = ctx.executor.TcpPose();
  const Vector3d finger = tcp.orientation * Vector3d::UnitY();
  std::optional<Chain> place;
  Vector3d spot;
  {
    DryRun dry(ctx, box.body);
    for (const Vector3d& s : TableSpots(ctx, cup, box.body)) {
      for (double sign : {1.0, -1.0}) {
        const Matrix3d rot = MakeUpright(CarriedRotation(box, tcp, HandFrame(-kUp, sign * finger)));
        place = Staged(ctx, dry, PlaceOnTableChain(g, box, tcp, rot, s, true), "turn " + g);
        if (place) break;
      }
      if (place) {
        spot = s;
        break;
      }
    }
  }
  if (!place) return Fail(run, "carry " + g, "no reachable free spot on the table for " + g);
  for (const Step& s : *place) {
    if (!run.Run(s.label, s.action)) return run.Result();
    if (s.label == "carry " + g) break;
  }
  // Lower with the grasp as it is now.
  box = ReadBox(ctx.sim, g);
  if (!Held(ctx, box.body)) return Fail(run, "carry " + g, g + " is not held after the carry");
  tcp = ctx.executor.TcpPose();
  Chain rest = PlaceOnTableChain(g, box, tcp, MakeUpright(box.rot), spot, false);
  {
    DryRun dry(ctx, box.body);
    if (!dry.Check(rest)) rest.assign(place->end() - 3, place->end());
  }
  RunChain(run, rest);
  return run.Result();
}


// ---- broom_out_of_cupboard ------------------------------------------------------------------

// The broom (assets/objects/broom.xml) stands in the cupboard on its head, facing into it, its
// handle leaning towards the opening. The hand enters horizontally (pitched down a little when
// that is out of reach) along the broom's forward axis with the fingers across the grip, lifts
// the broom off the shelf, pulls it out, carries it upright to the holder, lowers its head into
// the holder's pocket (broom forward = holder forward, as the sweeping skill expects it) and
// slides back off the grip.
constexpr double kBroomStandoff = 0.1;     // pre-grasp: TCP this far before the grip centre
constexpr double kBroomLift = 0.015;       // head clearance above the shelf while pulling out
constexpr double kHolderHover = 0.05;      // head bottom above the holder base before lowering
constexpr double kHolderRelease = 0.004;   // ... and when released
constexpr double kBroomSlideOff = 0.1;     // the open hand backs off the grip this far
constexpr double kGripHalfWidth = 0.015;   // the fingers close on the 0.03 m grip

// The pose `tcp_now` takes when the held object moves from `object_now` to `object_target`.
Pose TcpFor(const Pose& object_now, const Pose& tcp_now, const Pose& object_target) {
  return object_target * (object_now.Inverse() * tcp_now);
}

// The broom standing in the holder's pocket, head bottom `height` above the base top.
Pose BroomInHolder(const SkillContext& ctx, double height) {
  const Pose holder = BodyPose(ctx.sim, "broom_holder");
  const int base = ctx.sim.model().GeomId("broom_holder_base");
  const double top = ctx.sim.m()->geom_pos[3 * base + 2] + ctx.sim.m()->geom_size[3 * base + 2];
  const Quaterniond yaw(Eigen::AngleAxisd(Yaw(holder), kUp));
  return {holder.position + (top + height) * kUp, yaw};
}

// Keyframes from above the holder: lower the broom into the pocket, release, slide off the grip.
Chain HolderChain(const Pose& broom, const Pose& tcp, const Pose& above, const Pose& in,
                  bool with_carry) {
  Chain chain;
  if (with_carry) chain.push_back(Planned("carry broom to holder", TcpFor(broom, tcp, above), false));
  const Pose place = TcpFor(broom, tcp, in);
  chain.push_back(Line("lower broom into holder", place, false, true));
  chain.back().dry_check = true;
  chain.push_back(Line("release broom", place, true, true));
  const Vector3d back = -(place.orientation * Vector3d::UnitZ());
  chain.push_back(Line("retreat", {place.position + kBroomSlideOff * back, place.orientation}, true, true));
  return chain;
}

SkillResult BroomOutOfCupboard(SkillContext& ctx) {
  KeyframeRunner run(ctx);
  const Cupboard cup = LocateCupboard(ctx.sim);
  const Pose broom = BodyPose(ctx.sim, "broom");
  const Vector3d grip = SitePose(ctx.sim, "broom_grasp_site").position;
  Vector3d forward = broom.orientation * Vector3d::UnitX();
  forward.z() = 0;
  forward.normalize();
  if (forward.dot(-cup.out) < 0.7) {
    return Fail(run, "approach broom", "the broom must stand in the cupboard facing into it");
  }
  const Vector3d across = broom.orientation * Vector3d::UnitY();
  const Box head = ReadBox(ctx.sim, "broom");
  const int body = ctx.sim.model().BodyId("broom");
  const Vector3d lifted = grip + kBroomLift * kUp;
  const double far_depth = cup.Depth(head.centre) + head.Extent(cup.out);
  const Vector3d pulled = lifted + (far_depth + kOutsideMargin) * cup.out;
  // Choose the grasp (hand pitch, finger side) for which taking the broom out and setting it
  // into the holder are both feasible: the hand keeps its pose on the grip throughout.
  const Pose above = BroomInHolder(ctx, kHolderHover), in = BroomInHolder(ctx, kHolderRelease);
  std::optional<Chain> take, predicted_place;
  bool any_take = false;
  {
    DryRun dry(ctx);
    for (double pitch : {0.0, 0.2, 0.4, 0.6, 0.8}) {
      const Vector3d in_dir = std::cos(pitch) * forward - std::sin(pitch) * kUp;
      for (double sign : {1.0, -1.0}) {
        const Quaterniond q = HandFrame(in_dir, sign * across);
        const Chain chain = {Planned("approach broom", {grip - kBroomStandoff * in_dir, q}, true),
                             Line("grasp broom", {grip, q}, false),
                             Line("lift broom", {lifted, q}, false, true),
                             Line("pull out broom", {pulled, q}, false, true)};
        ArmState out;
        auto candidate = Staged(ctx, dry, chain, "move to the cupboard", std::nullopt, &out);
        if (!candidate) continue;
        any_take = true;
        // The broom as it will hang from the hand after the pull-out.
        const Pose held = out.tcp * (Pose{grip, q}.Inverse() * broom);
        dry.Pretend(body, out.q, held, kGripHalfWidth);
        predicted_place = Staged(ctx, dry, HolderChain(held, out.tcp, above, in, true), "turn broom", out);
        dry.Undo();
        if (!predicted_place) continue;
        take = candidate;
        break;
      }
      if (take) break;
    }
  }
  if (!take) {
    return Fail(run, "approach broom",
                any_take ? "the broom holder is out of reach with every feasible grasp of the grip"
                         : "no reachable collision-free grasp of the broom's grip");
  }
  if (!RunChain(run, *take)) return run.Result();
  if (!Held(ctx, body)) return Fail(run, "pull out broom", "the broom is not held after pulling it out");

  // The carry as planned now, else as predicted before the grasp (the grasp came out within a
  // millimetre of the prediction, but the IK from the current configuration is sensitive).
  std::optional<Chain> place;
  {
    DryRun dry(ctx, body);
    place = Staged(ctx, dry, HolderChain(BodyPose(ctx.sim, "broom"), ctx.executor.TcpPose(), above, in, true),
                   "turn broom");
  }
  if (!place) place = predicted_place;
  if (!place) return Fail(run, "carry broom to holder", "the broom holder is out of reach");
  for (const Step& s : *place) {
    if (!run.Run(s.label, s.action)) return run.Result();
    if (s.label == "carry broom to holder") break;
  }
  if (!Held(ctx, body)) return Fail(run, "carry broom to holder", "the broom is not held after the carry");
  // Lower with the grasp as it is now.
  Chain rest = HolderChain(BodyPose(ctx.sim, "broom"), ctx.executor.TcpPose(), above, in, false);
  {
    DryRun dry(ctx, body);
    if (!dry.Check(rest)) rest.assign(place->end() - 3, place->end());
  }
  RunChain(run, rest);
  return run.Result();
}

}  // namespace

void RegisterCupboardSkills(SkillRegistry& r) {
  r.Register("box_in_cupboard", BoxInCupboard);
  r.Register("box_out_of_cupboard", BoxOutOfCupboard);
  r.Register("broom_out_of_cupboard", BroomOutOfCupboard);
}

}  // namespace decobench::demo
