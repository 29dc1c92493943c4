// Scripted skills of the drawer domain. Drawers are grasped top-down by their pull tabs; the
// pull direction is the chest's +x axis (out of the drawer faces).
#include <decobench/demo/primitives.h>

#include <fmt/format.h>

namespace decobench::demo {
namespace {

constexpr double kDrawerTravel = 0.24;
constexpr double kAbove = 0.08;            // pre-grasp height above a tab
constexpr double kTabToPadContact = 0.029;  // TCP offset from the tab site where the pads touch its end

struct Drawer {
  Pose tab;                     // handle site (grasp point)
  Eigen::Vector3d pull;         // unit pull direction (world)
  double opening = 0.0;         // current joint value
  Eigen::Quaterniond grasp;     // top-down, fingers across the tab
};

Drawer Locate(const SkillContext& ctx) {
  const std::string& o = ctx.Field("o");
  Drawer d;
  d.tab = SitePose(ctx.sim, fmt::format("drawer_{}_handle_site", o));
  const Pose chest = BodyPose(ctx.sim, "chest");
  d.pull = chest.orientation * Eigen::Vector3d::UnitX();
  d.pull.z() = 0;
  d.pull.normalize();
  const int joint = ctx.sim.model().JointId(fmt::format("drawer_{}_joint", o));
  d.opening = ctx.sim.d()->qpos[ctx.sim.m()->jnt_qposadr[joint]];
  d.grasp = TopDown(Yaw(chest) + M_PI / 2);
  return d;
}

const Eigen::Vector3d kUp(0, 0, 1);

SkillResult OpenDrawer(SkillContext& ctx) {
  KeyframeRunner run(ctx);
  Drawer d = Locate(ctx);
  const Eigen::Vector3d tab = d.tab.position;
  const Eigen::Vector3d open = tab + (kDrawerTravel - d.opening) * d.pull;
  run.Run("approach handle", {{tab + kAbove * kUp, d.grasp}, true}) &&
      run.Run("grasp handle", {{tab, d.grasp}, false, false, motion::MotionMode::kAuto}) &&
      run.Run("pull open", {{open, d.grasp}, true, true, motion::MotionMode::kLinear}) &&
      run.Run("retreat", {{open + kAbove * kUp, d.grasp}, true, true, motion::MotionMode::kLinear});
  return run.Result();
}

SkillResult CloseDrawer(SkillContext& ctx) {
  KeyframeRunner run(ctx);
  Drawer d = Locate(ctx);
  const Eigen::Vector3d front = d.tab.position + 0.036 * d.pull;
  const Eigen::Vector3d closed = d.tab.position - d.opening * d.pull + (kTabToPadContact - 0.002) * d.pull;
  run.Run("approach handle", {{front + kAbove * kUp, d.grasp}, true}) &&
      run.Run("move close to handle", {{front, d.grasp}, false, false, motion::MotionMode::kAuto}) &&
      run.Run("push shut", {{closed, d.grasp}, false, true, motion::MotionMode::kLinear}) &&
      run.Run("back off", {{closed + 0.01 * d.pull, d.grasp}, true, true, motion::MotionMode::kLinear}) &&
      run.Run("retreat", {{closed + 0.01 * d.pull + kAbove * kUp, d.grasp}, true, true, motion::MotionMode::kLinear});
  return run.Result();
}

// Centre of a region site's bottom face, raised so that a body whose origin is h above its lowest
// point rests on it.
Eigen::Vector3d RestingIn(const SkillContext& ctx, const std::string& region, double h,
                          const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  const int id = ctx.sim.model().SiteId(region);
  const Pose site = SitePose(ctx.sim, region);
  const double half_z = ctx.sim.m()->site_size[3 * id + 2];
  return site.position + shift + Eigen::Vector3d(0, 0, -half_z + h + 0.003);
}

// Lateral offsets (along the chest's width) tried for a place target, centre first: a second
// object goes beside the first instead of onto it.
constexpr double kSideSlots[] = {0.0, 0.08, -0.08, 0.1, -0.1};

Eigen::Vector3d FreeSlot(const SkillContext& ctx, const Eigen::Vector3d& centre,
                         const std::string& held) {
  const Eigen::Vector3d side = BodyPose(ctx.sim, "chest").orientation * Eigen::Vector3d::UnitY();
  for (double s : kSideSlots) {
    const Eigen::Vector3d candidate = centre + s * side;
    if (ClearOfFreeBodies(ctx.sim, candidate, 0.075, held)) return candidate;
  }
  return centre;
}

SkillResult PutInOpenedDrawer(SkillContext& ctx, const std::string& object) {
  KeyframeRunner run(ctx);
  Drawer d = Locate(ctx);
  const double h = RestHeight(ctx.sim, object);
  // Beyond the region centre, so that the wrist clears the tab of the drawer above.
  const Eigen::Vector3d target = FreeSlot(
      ctx, RestingIn(ctx, fmt::format("drawer_{}_region", ctx.Field("o")), h, 0.045 * d.pull), object);
  Pick(run, ctx, object) && PlaceAt(run, ctx, object, target, Yaw(BodyPose(ctx.sim, "chest")) + M_PI / 2);
  return run.Result();
}

SkillResult TakeOutOfOpenedDrawer(SkillContext& ctx, const std::string& object) {
  KeyframeRunner run(ctx);
  const double h = RestHeight(ctx.sim, object);
  const Eigen::Vector3d target = FreeSlot(ctx, RestingIn(ctx, "chest_top_front", h), object);
  // Inside the drawer the hand has room only along the drawer's width: fingers across it.
  const double along_drawer = Yaw(BodyPose(ctx.sim, "chest")) + M_PI / 2;
  Pick(run, ctx, object, 0.12, along_drawer) && PlaceAt(run, ctx, object, target, along_drawer);
  return run.Result();
}

std::string ObjectOr(const SkillContext& ctx, const std::string& fallback) {
  auto it = ctx.fields.find("object");
  return it == ctx.fields.end() ? fallback : it->second;
}

}  // namespace

void RegisterDrawerSkills(SkillRegistry& r) {
  r.Register("open_drawer", OpenDrawer);
  r.Register("close_drawer", CloseDrawer);
  r.Register("put_in_opened_drawer",
             [](SkillContext& c) { return PutInOpenedDrawer(c, ObjectOr(c, "block_a")); });
  r.Register("take_out_of_opened_drawer",
             [](SkillContext& c) { return TakeOutOfOpenedDrawer(c, ObjectOr(c, "block_a")); });
  r.Register("box_out_of_opened_drawer",
             [](SkillContext& c) { return TakeOutOfOpenedDrawer(c, ObjectOr(c, "jello")); });
}

}  // namespace decobench::demo
