// Scripted skills of the rubbish domain (assets/scenes/rubbish.xml).
//
// sweep_to_dustpan: grasps the broom by its grip in the holder, sweeps every dirt piece that is
// not yet in the dustpan into it by pushing with the broom head (one straight pass per lane of
// dirt, along the dustpan's +x axis), and puts the broom back into its holder.
// rubbish_in_dustpan: picks the rubbish top-down and drops it into the back half of the dustpan.
//
// Every keyframe is computed from the current simulation state: the broom, holder and dustpan
// poses, the dirt positions and, once the broom is held, the measured grasp (broom pose in the
// TCP frame), so that a grasp that slipped or settled off-centre is compensated.
#include <decobench/demo/primitives.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace decobench::demo {
namespace {

constexpr int kDirtCount = 5;

// Height of the head's bottom above the table while sweeping: below a dirt cube's 1 cm, 3 mm above
// the dustpan's floor.
constexpr double kSweepGapAboveFloor = 0.003;
constexpr double kDirtHalfDiagonal = 0.0071;
// Room left between the head and the rearmost dirt piece when the head comes down.
constexpr double kStartClearance = 0.015;
// Where the head's front face stops, along the dustpan x axis from the region centre: 5.5 cm past
// the region's front edge, so that even a short chain of dirt pushed ahead stays inside.
constexpr double kSweepEndFront = -0.02;
// Height of the broom above its working pose when moving between keyframes.
constexpr double kHover = 0.08;
// Height above the holder's base from which the head is lowered into the pocket, and at which it
// is released.
constexpr double kHolderHover = 0.05;
constexpr double kHolderRelease = 0.004;
// Distance the hand backs off along the handle before grasping and after releasing.
constexpr double kGraspRetreat = 0.1;
// After release the hand slides back along the handle (fingertips 1.5 cm past the grip's end),
// then rises.
constexpr double kSlideOff = 0.065;
constexpr double kRetreatUp = 0.08;
// Lateral room kept between the head's ends and the dirt of a lane.
constexpr double kLaneMargin = 0.015;

const Eigen::Vector3d kUp(0, 0, 1);

Eigen::Quaterniond YawQuat(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

// The horizontal frame of a fixture: its position and yaw only.
Pose FlatFrame(const Pose& p) { return {p.position, YawQuat(Yaw(p))}; }

// Broom pose (head bottom centre, x = sweep direction) standing upright in the frame `frame` at
// local position (x, y, z).
Pose BroomAt(const Pose& frame, double x, double y, double z) {
  return {frame * Eigen::Vector3d(x, y, z), frame.orientation};
}

// Top face of a box geom in its body's frame (z), for axis-aligned boxes.
double BoxTop(const SkillContext& ctx, const std::string& geom) {
  const int g = ctx.sim.model().GeomId(geom);
  return ctx.sim.m()->geom_pos[3 * g + 2] + ctx.sim.m()->geom_size[3 * g + 2];
}

// The broom head's half-sizes (box geom `broom_head`: x along the sweep, y across).
Eigen::Vector3d HeadHalfSize(const SkillContext& ctx) {
  const int g = ctx.sim.model().GeomId("broom_head");
  return Eigen::Map<const Eigen::Vector3d>(ctx.sim.m()->geom_size + 3 * g);
}

struct Lane {
  double y = 0.0;       // lateral offset of the head centre from the dustpan's centre line
  double start = 0.0;   // head centre (dustpan x) where the head comes down
};

// Groups the dirt (dustpan frame) into lanes the head covers in one pass.
std::vector<Lane> PlanLanes(const std::vector<Eigen::Vector3d>& dirt, const Eigen::Vector3d& head,
                            double mouth_half_width) {
  std::vector<Eigen::Vector3d> sorted = dirt;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.y() < b.y(); });
  const double coverage = 2.0 * (head.y() - kLaneMargin);
  const double max_offset = std::max(0.0, mouth_half_width - head.y() - 0.005);
  std::vector<Lane> lanes;
  size_t i = 0;
  while (i < sorted.size()) {
    size_t j = i;
    double min_x = sorted[i].x();
    while (j + 1 < sorted.size() && sorted[j + 1].y() - sorted[i].y() <= coverage) {
      ++j;
      min_x = std::min(min_x, sorted[j].x());
    }
    Lane lane;
    lane.y = std::clamp(0.5 * (sorted[i].y() + sorted[j].y()), -max_offset, max_offset);
    lane.start = min_x - kDirtHalfDiagonal - head.x() - kStartClearance;
    lanes.push_back(lane);
    i = j + 1;
  }
  return lanes;
}

// The two TCP orientations that hold the grip (fingers on either side): the grasp site's frame
// and the same frame turned half a turn about the approach axis.
std::array<Pose, 2> GraspInBroom(const SkillContext& ctx) {
  const Pose broom = BodyPose(ctx.sim, "broom");
  const Pose site = SitePose(ctx.sim, "broom_grasp_site");
  const Pose local = broom.Inverse() * site;
  Pose flipped = local;
  flipped.orientation = local.orientation * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  return {local, flipped};
}

// True when every pose has an IK solution, solving them in order from the current arm config.
bool AllReachable(SkillContext& ctx, const std::vector<Pose>& poses) {
  robot::ArmConfig seed = ctx.executor.controller().handles().ArmQpos(ctx.sim.d());
  for (const Pose& p : poses) {
    robot::IkResult r = ctx.executor.kinematics().Solve(p, seed);
    if (!r.ok()) return false;
    seed = r.q;
  }
  return true;
}

// World positions of the dirt pieces that are not inside the region yet.
std::vector<Eigen::Vector3d> DirtOutside(const SkillContext& ctx, const Pose& region,
                                         const Eigen::Vector3d& half) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < kDirtCount; ++i) {
    const std::string name = fmt::format("dirt_{}", i);
    if (ctx.sim.model().FindId(mjOBJ_BODY, name) < 0) continue;
    const Eigen::Vector3d p = BodyPose(ctx.sim, name).position;
    const Eigen::Vector3d in_region = region.Inverse() * p;
    if (!(in_region.cwiseAbs().array() <= half.array()).all()) out.push_back(p);
  }
  return out;
}

SkillResult SweepToDustpan(SkillContext& ctx) {
  KeyframeRunner run(ctx);
  const mjModel* m = ctx.sim.m();
  const int region_id = ctx.sim.model().SiteId("dustpan_region");
  const Eigen::Vector3d half(m->site_size[3 * region_id], m->site_size[3 * region_id + 1],
                             m->site_size[3 * region_id + 2]);
  const Pose region = SitePose(ctx.sim, "dustpan_region");
  // Sweeping frame: the dustpan's yaw, origin at the region centre on the table surface.
  const Pose dustpan = FlatFrame(BodyPose(ctx.sim, "dustpan"));
  Eigen::Vector3d origin = region.position;
  origin.z() = dustpan.position.z();
  const Pose frame{origin, dustpan.orientation};
  const Pose holder = FlatFrame(BodyPose(ctx.sim, "broom_holder"));

  std::vector<Eigen::Vector3d> dirt;
  for (const Eigen::Vector3d& p : DirtOutside(ctx, region, half)) dirt.push_back(frame.Inverse() * p);
  const Eigen::Vector3d head = HeadHalfSize(ctx);
  std::vector<Lane> lanes = PlanLanes(dirt, head, half.y());
  if (lanes.empty()) lanes.push_back({0.0, -half.x() - 0.1});  // nothing left: one nominal pass
  const double end = kSweepEndFront - head.x();
  const double gap = BoxTop(ctx, "dustpan_floor") + kSweepGapAboveFloor;

  // Broom poses of the whole skill (holder frame for the grasp and the return).
  const Pose rest = BodyPose(ctx.sim, "broom");
  const Pose lifted{rest.position + 0.06 * kUp, rest.orientation};
  const double base_top = BoxTop(ctx, "broom_holder_base");
  const Pose above_holder = BroomAt(holder, 0, 0, base_top + kHolderHover);
  const Pose in_holder = BroomAt(holder, 0, 0, base_top + kHolderRelease);
  auto sweep_poses = [&](const Lane& lane) {
    return std::vector<Pose>{BroomAt(frame, lane.start, lane.y, gap + kHover),
                             BroomAt(frame, lane.start, lane.y, gap),
                             BroomAt(frame, end, lane.y, gap),
                             BroomAt(frame, end - 0.015, lane.y, gap),
                             BroomAt(frame, end - 0.015, lane.y, gap + kHover)};
  };

  // Choose the hand orientation (fingers on one side of the grip or the other) for which the
  // grasp, every sweep keyframe and the return have IK solutions.
  const std::array<Pose, 2> grasps = GraspInBroom(ctx);
  std::optional<Pose> grasp;  // TCP pose in the broom frame
  for (const Pose& g : grasps) {
    const Pose tcp_in_broom = g;
    const Pose approach = tcp_in_broom * Pose{Eigen::Vector3d(0, 0, -kGraspRetreat), Eigen::Quaterniond::Identity()};
    std::vector<Pose> poses = {rest * approach, rest * tcp_in_broom, lifted * tcp_in_broom};
    for (const Lane& lane : lanes) {
      for (const Pose& b : sweep_poses(lane)) poses.push_back(b * tcp_in_broom);
    }
    poses.push_back(above_holder * tcp_in_broom);
    poses.push_back(in_holder * tcp_in_broom);
    poses.push_back(in_holder * tcp_in_broom * Pose{Eigen::Vector3d(0, 0, -kSlideOff), Eigen::Quaterniond::Identity()});
    if (AllReachable(ctx, poses)) {
      grasp = g;
      break;
    }
  }
  if (!grasp) grasp = grasps[0];  // let the executor report what is out of reach
  const Pose back_off{Eigen::Vector3d(0, 0, -kGraspRetreat), Eigen::Quaterniond::Identity()};
  // After releasing: back along the handle until the fingertips clear the grip's top end.
  const Pose slide_off{Eigen::Vector3d(0, 0, -kSlideOff), Eigen::Quaterniond::Identity()};

  // 1. Grasp the broom by its grip and lift it out of the holder.
  if (!(run.Run("approach broom", {rest * *grasp * back_off, true, false, motion::MotionMode::kAuto}) &&
        run.Run("grasp broom", {rest * *grasp, false, true, motion::MotionMode::kLinear}) &&
        run.Run("lift broom", {lifted * *grasp, false, true, motion::MotionMode::kLinear}))) {
    return run.Result();
  }
  // The broom as it is actually held (TCP pose in the broom frame). Measured again before every
  // contact phase, so that a grasp that crept during a fast transfer is compensated.
  Pose held = *grasp;
  auto measure = [&] { held = BodyPose(ctx.sim, "broom").Inverse() * ctx.executor.TcpPose(); };
  auto tcp_for = [&](const Pose& broom) { return broom * held; };
  measure();

  // 2. One pass per lane: hover behind the dirt, lower the head, push it into the dustpan,
  //    back off and lift.
  for (size_t k = 0; k < lanes.size(); ++k) {
    const std::vector<Pose> b = sweep_poses(lanes[k]);
    const std::string n = lanes.size() > 1 ? fmt::format(" {}", k + 1) : "";
    if (!run.Run("move broom behind dirt" + n, {tcp_for(b[0]), false, false, motion::MotionMode::kPlanned})) {
      return run.Result();
    }
    measure();
    if (!(run.Run("lower broom" + n, {tcp_for(b[1]), false, true, motion::MotionMode::kLinear}) &&
          run.Run("sweep dirt to dustpan" + n, {tcp_for(b[2]), false, true, motion::MotionMode::kLinear}) &&
          run.Run("back off" + n, {tcp_for(b[3]), false, true, motion::MotionMode::kLinear}) &&
          run.Run("raise broom" + n, {tcp_for(b[4]), false, true, motion::MotionMode::kLinear}))) {
      return run.Result();
    }
  }

  // 3. Put the broom back into its holder and let go.
  if (!run.Run("carry broom to holder", {tcp_for(above_holder), false, false, motion::MotionMode::kPlanned})) {
    return run.Result();
  }
  measure();
  run.Run("lower broom into holder", {tcp_for(in_holder), false, true, motion::MotionMode::kLinear}) &&
      run.Run("release broom", {tcp_for(in_holder), true, true, motion::MotionMode::kLinear}) &&
      run.Run("slide off grip", {tcp_for(in_holder) * slide_off, true, true, motion::MotionMode::kLinear}) &&
      run.Run("retreat", {{(tcp_for(in_holder) * slide_off).position + kRetreatUp * kUp,
                           (tcp_for(in_holder) * slide_off).orientation},
                          true, false, motion::MotionMode::kAuto});
  return run.Result();
}

SkillResult RubbishInDustpan(SkillContext& ctx) {
  KeyframeRunner run(ctx);
  const std::string object = "rubbish";
  const int region_id = ctx.sim.model().SiteId("dustpan_region");
  const double half_z = ctx.sim.m()->site_size[3 * region_id + 2];
  const Pose region = SitePose(ctx.sim, "dustpan_region");
  const Pose dustpan = FlatFrame(BodyPose(ctx.sim, "dustpan"));
  const Eigen::Vector3d into = dustpan.orientation * Eigen::Vector3d::UnitX();
  // Drop point: the back half of the region (the front half is where swept dirt ends), released
  // 1 cm above the floor, fingers across the dustpan's mouth so that they clear the back wall.
  const double h = HalfHeight(ctx.sim, object);
  const double floor = dustpan.position.z() + BoxTop(ctx, "dustpan_floor");
  Eigen::Vector3d target = region.position + 0.035 * into;
  target.z() = std::max(floor + h + 0.01, region.position.z() - half_z + h);
  Pick(run, ctx, object) && PlaceAt(run, ctx, object, target, Yaw(dustpan) + M_PI / 2);
  return run.Result();
}

}  // namespace

void RegisterRubbishSkills(SkillRegistry& registry) {
  registry.Register("sweep_to_dustpan", SweepToDustpan);
  registry.Register("rubbish_in_dustpan", RubbishInDustpan);
}

}  // namespace decobench::demo
