#include <decobench/demo/primitives.h>
#include <decobench/task/task_spec.h>
#include <decobench/robot/kinematics.h>

#include <fmt/format.h>

#include <cmath>
#include <functional>

namespace decobench::demo {
namespace {

// Finger-axis yaw of the home pose's top-down hand: grasps choose the equivalent yaw nearest it.
constexpr double kHomeFingerYaw = -M_PI / 2;

double WrapToPi(double a) { return std::remainder(a, 2.0 * M_PI); }

Eigen::Quaterniond FromFingerYaw(double yaw, double tilt) {
  Eigen::Matrix3d r;
  r.col(2) = Eigen::Vector3d(0, 0, -1);
  r.col(1) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  r.col(0) = r.col(1).cross(r.col(2));
  return Eigen::Quaterniond(r * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()));
}

// Tilts tried in order when a vertical grasp is out of reach.
constexpr double kTilts[] = {0.0, 0.2, 0.35, 0.5};

}  // namespace

Eigen::Quaterniond TopDown(double yaw, double tilt) {
  // The gripper is symmetric: yaw and yaw + pi give the same grasp.
  double a = WrapToPi(yaw - kHomeFingerYaw);
  if (a > M_PI / 2) a -= M_PI;
  if (a < -M_PI / 2) a += M_PI;
  return FromFingerYaw(kHomeFingerYaw + a, tilt);
}

Pose BodyPose(const sim::Simulation& sim, const std::string& body) {
  int id = sim.model().BodyId(body);
  return Pose::FromMujoco(sim.d()->xpos + 3 * id, sim.d()->xquat + 4 * id);
}

Pose SitePose(const sim::Simulation& sim, const std::string& site) {
  int id = sim.model().SiteId(site);
  return Pose::FromMujocoMat(sim.d()->site_xpos + 3 * id, sim.d()->site_xmat + 9 * id);
}

double Yaw(const Pose& pose) {
  Eigen::Vector3d x = pose.orientation * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

double HalfHeight(const sim::Simulation& sim, const std::string& body) {
  const mjModel* m = sim.m();
  int geom = m->body_geomadr[sim.model().BodyId(body)];
  const double* size = m->geom_size + 3 * geom;
  switch (m->geom_type[geom]) {
    case mjGEOM_BOX: return size[2];
    case mjGEOM_SPHERE: return size[0];
    case mjGEOM_CAPSULE: return size[0];  // lying capsules are grasped across their radius
    case mjGEOM_CYLINDER: return size[1];
    default: throw std::invalid_argument(fmt::format("body '{}': unsupported geom type for grasping", body));
  }
}

double RestHeight(const sim::Simulation& sim, const std::string& body) {
  return task::BottomOffset(sim.m(), sim.model().BodyId(body));
}

bool ClearOfFreeBodies(const sim::Simulation& sim, const Eigen::Vector3d& point, double radius,
                       const std::string& except) {
  const mjModel* m = sim.m();
  const int skip = sim.model().FindId(mjOBJ_BODY, except);
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_FREE || m->jnt_bodyid[j] == skip) continue;
    const double* p = sim.d()->xpos + 3 * m->jnt_bodyid[j];
    if (std::hypot(p[0] - point.x(), p[1] - point.y()) < radius && std::abs(p[2] - point.z()) < 0.05) {
      return false;
    }
  }
  return true;
}

bool KeyframeRunner::Run(const std::string& label, const motion::KeyframeAction& action) {
  if (!result_.ok) return false;
  motion::ExecutionResult r =
      ctx_.execute ? ctx_.execute(action) : ctx_.executor.Execute(action, ctx_.observer);
  ++result_.keyframes;
  result_.last = r;
  // Only executed keyframes are demonstration keyframes; a refused one moved nothing.
  if (ctx_.on_keyframe && r.ok()) ctx_.on_keyframe(action, label);
  if (!r.ok()) {
    result_.ok = false;
    result_.failed_keyframe = label;
  }
  return r.ok();
}

namespace {

// A grasp (or release) orientation and approach height the arm can reach: the first tilt, and for
// it the highest approach offset (along the approach axis), whose two poses both have IK solutions.
struct Approach {
  Eigen::Quaterniond q;
  double tilt = 0.0;
  double height = 0.0;
};

Approach Reachable(SkillContext& ctx, double yaw, double preferred,
                   const std::function<Eigen::Vector3d(double tilt)>& at) {
  const robot::ArmConfig seed = ctx.executor.controller().handles().ArmQpos(ctx.sim.d());
  auto& kin = ctx.executor.kinematics();
  for (double tilt : kTilts) {
    const Eigen::Quaterniond q = TopDown(yaw, tilt);
    const Eigen::Vector3d p = at(tilt);
    if (!kin.Solve({p, q}, seed).ok()) continue;
    // 1.5 cm beyond the approach pose must be reachable too: poses at the very edge of the
    // workspace solve from one seed and not from another.
    const Eigen::Vector3d axis = q * Eigen::Vector3d::UnitZ();
    for (double h : {preferred, 0.75 * preferred, 0.5 * preferred, 0.04}) {
      if (kin.Solve({p - h * axis, q}, seed).ok() && kin.Solve({p - (h + 0.015) * axis, q}, seed).ok()) {
        return {q, tilt, h};
      }
    }
  }
  return {TopDown(yaw), 0.0, preferred};  // let the executor report why it is unreachable
}

// TCP depth below a tall object's top face: the pads hold its upper part, the palm stays clear.
constexpr double kTopGraspDepth = 0.035;

// Height of the TCP above an object's centre: low objects are held with the tilted pads 2 mm
// above their support, tall ones kTopGraspDepth below their top face.
double GraspLift(double half_height, double tilt) {
  return std::max({0.0, 0.002 + 0.0175 * std::cos(tilt) + 0.011 * std::sin(tilt) - half_height,
                   half_height - kTopGraspDepth});
}

}  // namespace

bool Pick(KeyframeRunner& run, SkillContext& ctx, const std::string& body, double lift,
          std::optional<double> preferred_yaw) {
  const int geom = ctx.sim.m()->body_geomadr[ctx.sim.model().BodyId(body)];
  // The grasp is centred on the body's (first) geom, which need not sit at the body origin.
  Pose object = BodyPose(ctx.sim, body);
  object.position = Eigen::Map<const Eigen::Vector3d>(ctx.sim.d()->geom_xpos + 3 * geom);
  const double h = HalfHeight(ctx.sim, body);
  // Grasp across the body's narrow horizontal side (its y axis for boxes longer in x).
  const double* size = ctx.sim.m()->geom_size + 3 * geom;
  double yaw = Yaw(object) + (size[0] > size[1] + 1e-6 ? M_PI / 2 : 0.0);
  // The gripper is symmetric (period pi); a square footprint also allows the other face pair.
  const double period = std::abs(size[0] - size[1]) < 1e-6 ? M_PI / 2 : M_PI;
  const double reference = preferred_yaw.value_or(kHomeFingerYaw);
  const double offset = WrapToPi(yaw - reference);
  yaw = reference + offset - period * std::round(offset / period);
  // A concrete Vector3d, not an Eigen expression: the expression would refer to the temporary
  // offset vector after the lambda returned (stack-use-after-scope under AddressSanitizer).
  const Approach a = Reachable(ctx, yaw, lift, [&](double tilt) -> Eigen::Vector3d {
    return object.position + Eigen::Vector3d(0, 0, GraspLift(h, tilt));
  });
  const Eigen::Vector3d grasp = object.position + Eigen::Vector3d(0, 0, GraspLift(h, a.tilt));
  // Approach and lift along the (possibly tilted) approach axis: that is the pose checked above.
  const Eigen::Vector3d back = -a.height * (a.q * Eigen::Vector3d::UnitZ());
  return run.Run("approach " + body, {{grasp + back, a.q}, true, false, motion::MotionMode::kAuto}) &&
         run.Run("grasp " + body, {{grasp, a.q}, false, false, motion::MotionMode::kAuto}) &&
         run.Run("lift " + body, {{grasp + back, a.q}, false, true, motion::MotionMode::kLinear});
}

bool PlaceAt(KeyframeRunner& run, SkillContext& ctx, const std::string& body,
             const Eigen::Vector3d& target, double yaw, double approach_height) {
  // Keep the grasp offset (object centre in the TCP frame) and rotate it with the new yaw.
  const Pose tcp = ctx.executor.TcpPose();
  const Eigen::Vector3d offset = tcp.orientation.conjugate() * (BodyPose(ctx.sim, body).position - tcp.position);
  auto release_at = [&](double tilt) {
    return Eigen::Vector3d(target - TopDown(yaw, tilt) * offset + Eigen::Vector3d(0, 0, 0.004));
  };
  const Approach a = Reachable(ctx, yaw, approach_height, release_at);
  const Eigen::Vector3d release = release_at(a.tilt);
  const Eigen::Vector3d back = -a.height * (a.q * Eigen::Vector3d::UnitZ());
  return run.Run("carry " + body, {{release + back, a.q}, false, false, motion::MotionMode::kPlanned}) &&
         run.Run("lower " + body, {{release, a.q}, false, true, motion::MotionMode::kLinear}) &&
         run.Run("release " + body, {{release, a.q}, true, true, motion::MotionMode::kLinear}) &&
         run.Run("retreat", {{release + back, a.q}, true, true, motion::MotionMode::kLinear});
}

}  // namespace decobench::demo
