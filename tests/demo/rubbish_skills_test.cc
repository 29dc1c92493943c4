// Rubbish domain: the scene is stable, and the scripted skills sweep_to_dustpan and
// rubbish_in_dustpan succeed for seeded random placements, judged purely from the simulation.
//
// The success-rate sweep over many seeds is a disabled test (RUBBISH_SEEDS, default 50, from
// RUBBISH_FIRST_SEED, default 1000; RUBBISH_VERBOSE prints every episode, RUBBISH_TRACE every
// keyframe; RUBBISH_SKILL selects one skill; for experiments RUBBISH_DIRT_PATCH, RUBBISH_SPEED_SCALE
// and RUBBISH_XML_INSERT change the dirt patch, the executor speed and the scene):
//   demo_rubbish_skills_test --gtest_also_run_disabled_tests --gtest_filter='*SuccessRate*'
// DISABLED_RenderEpisode writes close-up frames of one episode (see there).
#include <decobench/config.h>
#include <decobench/demo/primitives.h>
#include <decobench/demo/skill.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/render/png_io.h>
#include <decobench/render/renderer.h>
#include <decobench/sim/simulation.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace decobench::demo {
namespace {

constexpr double kTable = 0.752;
const char* const kDirt[] = {"dirt_0", "dirt_1", "dirt_2", "dirt_3", "dirt_4"};

std::string ScenePath() { return std::string(kAssetDir) + "/scenes/rubbish.xml"; }

Eigen::Quaterniond YawQuat(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

void SetMocap(sim::Simulation& sim, const std::string& body, const Eigen::Vector3d& pos, double yaw) {
  const int id = sim.m()->body_mocapid[sim.model().BodyId(body)];
  ASSERT_GE(id, 0) << body << " is not a mocap body";
  const Eigen::Quaterniond q = YawQuat(yaw);
  for (int i = 0; i < 3; ++i) sim.d()->mocap_pos[3 * id + i] = pos[i];
  sim.d()->mocap_quat[4 * id + 0] = q.w();
  sim.d()->mocap_quat[4 * id + 1] = q.x();
  sim.d()->mocap_quat[4 * id + 2] = q.y();
  sim.d()->mocap_quat[4 * id + 3] = q.z();
}

void SetFree(sim::Simulation& sim, const std::string& body, const Eigen::Vector3d& pos,
             const Eigen::Quaterniond& q) {
  const mjModel* m = sim.m();
  const int b = sim.model().BodyId(body);
  const int j = m->body_jntadr[b];
  ASSERT_EQ(m->jnt_type[j], mjJNT_FREE) << body;
  double* qpos = sim.d()->qpos + m->jnt_qposadr[j];
  for (int i = 0; i < 3; ++i) qpos[i] = pos[i];
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  for (int i = 0; i < 6; ++i) sim.d()->qvel[m->jnt_dofadr[j] + i] = 0.0;
}

// A seeded random layout in the spirit of DeCoBench's placements: holder and dustpan anywhere in
// their areas with random yaws, the dirt scattered in a 10 x 7 cm patch in front of the dustpan
// mouth, the rubbish on the far side of the sweep, away from everything else.
struct Layout {
  Eigen::Vector3d holder, dustpan, rubbish;
  double holder_yaw = 0, dustpan_yaw = 0;
  std::vector<Eigen::Vector2d> dirt_local;  // dustpan frame
};

// The dirt patch in the dustpan frame (x along the sweep, y across): 10 x 7 cm, 17-27 cm in front
// of the region centre. RUBBISH_DIRT_PATCH="x0,x1,y0,y1" overrides it for experiments.
const std::array<double, 4> kDirtPatch = [] {
  std::array<double, 4> patch = {-0.27, -0.17, -0.035, 0.035};
  if (const char* env = std::getenv("RUBBISH_DIRT_PATCH")) {
    std::sscanf(env, "%lf,%lf,%lf,%lf", &patch[0], &patch[1], &patch[2], &patch[3]);
  }
  return patch;
}();

Layout RandomLayout(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  for (;;) {  // rejection sampling of whole layouts
    Layout l;
    l.dustpan = {u(0.14, 0.26), u(-0.34, -0.26), kTable};
    l.dustpan_yaw = -M_PI / 2 + u(-0.3, 0.3);
    const Eigen::Rotation2Dd to_world(l.dustpan_yaw);
    auto local = [&](const Eigen::Vector3d& p) {
      return Eigen::Vector2d(to_world.inverse() * (p.head<2>() - l.dustpan.head<2>()));
    };
    // The dustpan and the area the broom head sweeps (dustpan frame), grown by `radius`.
    auto in_corridor = [&](const Eigen::Vector3d& p, double radius) {
      const Eigen::Vector2d q = local(p);
      return q.x() > -0.36 - radius && q.x() < 0.2 + radius && std::abs(q.y()) < 0.14 + radius;
    };
    l.holder = {u(0.30, 0.40), u(0.20, 0.28), kTable};
    l.holder_yaw = u(-0.3, 0.3);
    if (in_corridor(l.holder, 0.12)) continue;
    while (l.dirt_local.size() < 5) {
      Eigen::Vector2d p(u(kDirtPatch[0], kDirtPatch[1]), u(kDirtPatch[2], kDirtPatch[3]));
      bool clear = true;
      for (const auto& q : l.dirt_local) clear = clear && (p - q).norm() >= 0.018;
      if (clear) l.dirt_local.push_back(p);
    }
    // The rubbish stays 7 cm clear of the dustpan's walls and the swept area (its own
    // half-diagonal plus the fingers), where a top-down grasp at table height is in reach.
    l.rubbish = {u(0.36, 0.45), u(-0.2, 0.1), kTable};
    if (in_corridor(l.rubbish, 0.07) || (l.rubbish - l.holder).norm() < 0.16) continue;
    return l;
  }
}

void ApplyLayout(sim::Simulation& sim, const Layout& l, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x5eedULL);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  SetMocap(sim, "broom_holder", l.holder, l.holder_yaw);
  SetMocap(sim, "dustpan", l.dustpan, l.dustpan_yaw);
  // The broom stands in the holder pocket, on the 1.2 cm base: anywhere in the pocket's 3 mm
  // clearance, turned by up to 1.5 degrees.
  std::uniform_real_distribution<double> jitter(-1, 1);
  const Eigen::Quaterniond hq = YawQuat(l.holder_yaw);
  SetFree(sim, "broom", l.holder + hq * Eigen::Vector3d(0.002 * jitter(rng), 0.002 * jitter(rng), 0.0125),
          YawQuat(l.holder_yaw + 0.026 * jitter(rng)));
  const Eigen::Rotation2Dd to_world(l.dustpan_yaw);
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector2d xy = l.dustpan.head<2>() + to_world * l.dirt_local[i];
    SetFree(sim, kDirt[i], {xy.x(), xy.y(), kTable + 0.0052}, YawQuat(yaw(rng)));
  }
  SetFree(sim, "rubbish", l.rubbish + Eigen::Vector3d(0, 0, 0.0192), YawQuat(yaw(rng)));
  sim.Forward();
}

// Whether body `body`'s position lies inside box site `site`.
bool Inside(const sim::Simulation& sim, const std::string& body, const std::string& site) {
  const Pose region = SitePose(sim, site);
  const int id = sim.model().SiteId(site);
  const Eigen::Vector3d local = region.Inverse() * BodyPose(sim, body).position;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(local[i]) > sim.m()->site_size[3 * id + i]) return false;
  }
  return true;
}

// Watches every physics step of an episode: how high and fast the dirt moves, how much the held
// broom slips in the grasp, and how hard the broom head presses on the table or dustpan.
struct Monitor {
  double dirt_max_height = 0.0;  // centre height above the table (m)
  double dirt_max_speed = 0.0;   // m/s
  double broom_slip = 0.0;       // m, broom origin drift in the TCP frame while held
  double broom_slip_angle = 0.0; // rad
  double head_max_force = 0.0;   // N, normal force between the head and the table or dustpan
  int held_steps = 0;
  std::optional<Pose> first_hold;

  void Observe(const sim::Simulation& sim, const motion::KeyframeExecutor& exec) {
    const mjModel* m = sim.m();
    const mjData* d = sim.d();
    for (const char* name : kDirt) {
      const int b = sim.model().BodyId(name);
      dirt_max_height = std::max(dirt_max_height, d->xpos[3 * b + 2] - kTable);
      const int dof = m->jnt_dofadr[m->body_jntadr[b]];
      dirt_max_speed = std::max(dirt_max_speed, Eigen::Map<const Eigen::Vector3d>(d->qvel + dof).norm());
    }
    const int head = sim.model().GeomId("broom_head");
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.geom1 != head && c.geom2 != head) continue;
      const int other = c.geom1 == head ? c.geom2 : c.geom1;
      const std::string name = sim.model().Name(mjOBJ_GEOM, other);
      if (name == "table_top" || name.rfind("dustpan_", 0) == 0) {
        mjtNum f[6];
        mj_contactForce(m, d, i, f);
        head_max_force = std::max(head_max_force, std::abs(f[0]));
      }
    }
    const int broom = sim.model().BodyId("broom");
    const auto grasped = exec.GraspedBodies();
    if (!exec.GripperOpen() && std::find(grasped.begin(), grasped.end(), broom) != grasped.end()) {
      const Pose rel = exec.TcpPose().Inverse() * BodyPose(sim, "broom");
      // The first 0.2 s of a hold is the grasp settling.
      if (++held_steps == 100) first_hold = rel;
      if (first_hold) {
        broom_slip = std::max(broom_slip, (rel.position - first_hold->position).norm());
        broom_slip_angle = std::max(broom_slip_angle, AngleBetween(rel.orientation, first_hold->orientation));
      }
    }
  }
};

struct Outcome {
  SkillResult skill;
  Monitor monitor;
  int dirt_inside = 0;
  bool rubbish_inside = false;
  bool broom_in_holder = false;
  bool released = false;
  double sim_s = 0.0, wall_s = 0.0;
  std::string warning;
};

// The shipped scene with `insert` (MJCF elements) added before its keyframes.
sim::ModelPtr SceneWith(const std::string& insert, const std::string& label) {
  std::ifstream in(ScenePath());
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  xml.insert(xml.find("  <keyframe>"), insert + "\n");
  return sim::Model::FromXmlString(xml, std::filesystem::path(kAssetDir) / "scenes", label);
}

// The scene plus close-up cameras of the sweep (for looking at episodes only).
sim::ModelPtr SceneWithCloseups() {
  return SceneWith(
      "  <worldbody>\n"
      "    <camera name=\"closeup_side\" pos=\"0.95 -0.1 1.05\" xyaxes=\"0 1 0 -0.3 0 1\" fovy=\"40\"/>\n"
      "    <camera name=\"closeup_top\" pos=\"0.3 -0.1 1.75\" xyaxes=\"0 1 0 -1 0 0\" fovy=\"45\"/>\n"
      "  </worldbody>",
      "rubbish+closeups");
}

class RubbishScene {
 public:
  explicit RubbishScene(sim::ModelPtr model = sim::Model::FromFile(ScenePath()))
      : model_(std::move(model)), sim_(model_) {}

  // Resets to `home`, applies the seed's layout (none: the keyframe's own layout) and lets
  // everything settle.
  void Reset(std::optional<std::uint64_t> seed) {
    sim_.Reset(model_->Id(mjOBJ_KEY, "home"));
    if (seed) {
      const Layout l = RandomLayout(*seed);
      if (std::getenv("RUBBISH_TRACE")) {
        std::printf("  layout %llu: holder (%.3f %.3f) yaw %.2f, dustpan (%.3f %.3f) yaw %.2f, rubbish (%.3f %.3f)\n",
                    static_cast<unsigned long long>(*seed), l.holder.x(), l.holder.y(), l.holder_yaw,
                    l.dustpan.x(), l.dustpan.y(), l.dustpan_yaw, l.rubbish.x(), l.rubbish.y());
      }
      ApplyLayout(sim_, l, *seed);
    }
    motion::ExecutorOptions options;
    if (const char* speed = std::getenv("RUBBISH_SPEED_SCALE")) {  // experiments only
      options.speed_scale *= std::atof(speed);
      options.linear_speed *= std::atof(speed);
    }
    exec_ = std::make_unique<motion::KeyframeExecutor>(sim_, options);
    exec_->Idle(150);
  }

  Outcome Run(const std::string& skill_id, robot::StepObserver observer = nullptr) {
    Outcome o;
    SkillContext ctx{sim_, *exec_, {}, [&](const sim::Simulation& sim) {
                       o.monitor.Observe(sim, *exec_);
                       if (observer) observer(sim);
                     }, nullptr, nullptr};
    if (std::getenv("RUBBISH_TRACE")) {
      ctx.on_keyframe = [&](const motion::KeyframeAction& a, const std::string& label) {
        const Pose head = BodyPose(sim_, "broom");
        std::printf("    t=%6.2f %-26s slip %.1f mm %.1f deg, head force %.1f N, broom z %.4f, tcp err %.1f mm\n",
                    sim_.time(), label.c_str(), o.monitor.broom_slip * 1e3,
                    o.monitor.broom_slip_angle * 180 / M_PI, o.monitor.head_max_force,
                    head.position.z() - kTable, (exec_->TcpPose().position - a.tcp_pose.position).norm() * 1e3);
      };
    }
    const double t0 = sim_.time();
    const auto w0 = std::chrono::steady_clock::now();
    try {
      o.skill = SkillRegistry::BuiltIn().Get(skill_id)(ctx);
      exec_->Idle(250);  // let released objects come to rest before judging
      sim_.CheckWarnings();
    } catch (const sim::MujocoError& e) {
      o.warning = e.what();
    }
    o.sim_s = sim_.time() - t0;
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    for (const char* d : kDirt) o.dirt_inside += Inside(sim_, d, "dustpan_region");
    o.rubbish_inside = Inside(sim_, "rubbish", "dustpan_region");
    o.broom_in_holder = Inside(sim_, "broom", "broom_holder_region");
    o.released = exec_->GraspedBodies().empty() && exec_->GripperOpen();
    return o;
  }

  sim::Simulation& sim() { return sim_; }
  motion::KeyframeExecutor& executor() { return *exec_; }

 private:
  sim::ModelPtr model_;
  sim::Simulation sim_;
  std::unique_ptr<motion::KeyframeExecutor> exec_;
};

std::string Describe(const Outcome& o) {
  const Monitor& mo = o.monitor;
  return fmt::format("{}; dirt inside {}/5, rubbish inside {}, broom in holder {}, released {}, "
                     "sim {:.1f} s, wall {:.2f} s; dirt max height {:.1f} mm, max speed {:.2f} m/s; "
                     "broom slip {:.1f} mm / {:.1f} deg; head force max {:.1f} N{}",
                     o.skill.Describe(), o.dirt_inside, o.rubbish_inside, o.broom_in_holder,
                     o.released, o.sim_s, o.wall_s, mo.dirt_max_height * 1e3, mo.dirt_max_speed,
                     mo.broom_slip * 1e3, mo.broom_slip_angle * 180 / M_PI, mo.head_max_force,
                     o.warning.empty() ? "" : "; " + o.warning);
}

TEST(RubbishScene, LoadsAndStepsTwoSecondsWithoutWarnings) {
  auto model = sim::Model::FromFile(ScenePath());
  for (const char* body : {"broom", "broom_holder", "dustpan", "dirt_0", "dirt_1", "dirt_2",
                           "dirt_3", "dirt_4", "rubbish"}) {
    EXPECT_GE(model->FindId(mjOBJ_BODY, body), 0) << body;
  }
  for (const char* site : {"dustpan_region", "broom_grasp_site", "broom_holder_region"}) {
    EXPECT_GE(model->FindId(mjOBJ_SITE, site), 0) << site;
  }
  // The region is DeCoBench's 0.25 x 0.15 x 0.05 m box; the masses are DeCoBench's.
  const int region = model->SiteId("dustpan_region");
  EXPECT_NEAR(2 * model->get()->site_size[3 * region + 0], 0.15, 1e-9);
  EXPECT_NEAR(2 * model->get()->site_size[3 * region + 1], 0.25, 1e-9);
  EXPECT_NEAR(2 * model->get()->site_size[3 * region + 2], 0.05, 1e-9);
  EXPECT_NEAR(model->get()->body_mass[model->BodyId("broom")], 0.12, 1e-9);
  EXPECT_NEAR(model->get()->body_mass[model->BodyId("rubbish")], 0.42, 1e-9);
  for (const char* dirt : kDirt) {
    const int g = model->get()->body_geomadr[model->BodyId(dirt)];
    EXPECT_NEAR(2 * model->get()->geom_size[3 * g], 0.01, 1e-9) << dirt;
  }
  // The test's dirt patch is the scene's dirt_spawn_region.
  const int spawn = model->SiteId("dirt_spawn_region");
  EXPECT_NEAR(model->get()->site_pos[3 * spawn] - model->get()->site_size[3 * spawn], kDirtPatch[0], 1e-9);
  EXPECT_NEAR(model->get()->site_pos[3 * spawn] + model->get()->site_size[3 * spawn], kDirtPatch[1], 1e-9);
  EXPECT_NEAR(-model->get()->site_size[3 * spawn + 1], kDirtPatch[2], 1e-9);
  // The broom stands on its own: its centre of mass lies over the head (x within +-2 cm).
  const int broom = model->BodyId("broom");
  EXPECT_LT(std::abs(model->get()->body_ipos[3 * broom]), 0.012)
      << "broom centre of mass x = " << model->get()->body_ipos[3 * broom];

  for (std::uint64_t seed : {0, 1}) {
    sim::Simulation sim(model);
    sim.Reset(model->Id(mjOBJ_KEY, "home"));
    if (seed) ApplyLayout(sim, RandomLayout(seed), seed);
    motion::KeyframeExecutor exec(sim);  // holds the arm with gravity compensation
    std::vector<Eigen::Vector3d> start;
    const char* const bodies[] = {"broom", "dirt_0", "dirt_1", "dirt_2", "dirt_3", "dirt_4", "rubbish"};
    exec.Idle(50);
    for (const char* b : bodies) start.push_back(BodyPose(sim, b).position);
    ASSERT_NO_THROW({
      exec.Idle(950);  // 2 s in total
      sim.CheckWarnings();
    });
    // Everything rests: nothing drifted, nothing jitters.
    for (size_t i = 0; i < start.size(); ++i) {
      EXPECT_LT((BodyPose(sim, bodies[i]).position - start[i]).norm(), 1e-3)
          << "seed " << seed << ": " << bodies[i] << " drifted";
      const int b = model->BodyId(bodies[i]);
      const int dof = model->get()->jnt_dofadr[model->get()->body_jntadr[b]];
      for (int k = 0; k < 6; ++k) {
        EXPECT_LT(std::abs(sim.d()->qvel[dof + k]), 1e-2) << "seed " << seed << ": " << bodies[i];
      }
    }
    EXPECT_TRUE(Inside(sim, "broom", "broom_holder_region")) << "seed " << seed;
    // The fixtures (mocap) never collide with the table they stand in: no contact is wasted.
    for (int i = 0; i < sim.d()->ncon; ++i) {
      const int b1 = model->get()->geom_bodyid[sim.d()->contact[i].geom1];
      const int b2 = model->get()->geom_bodyid[sim.d()->contact[i].geom2];
      const bool fixture1 = model->get()->body_mocapid[b1] >= 0, fixture2 = model->get()->body_mocapid[b2] >= 0;
      EXPECT_FALSE((fixture1 || fixture2) && (b1 == 0 || b2 == 0 || model->Name(mjOBJ_BODY, b1) == "table" ||
                                              model->Name(mjOBJ_BODY, b2) == "table"))
          << model->Name(mjOBJ_GEOM, sim.d()->contact[i].geom1) << " - "
          << model->Name(mjOBJ_GEOM, sim.d()->contact[i].geom2);
    }
  }
}

TEST(RubbishSkills, AreRegistered) {
  const auto ids = SkillRegistry::BuiltIn().Ids();
  EXPECT_NE(std::find(ids.begin(), ids.end(), "sweep_to_dustpan"), ids.end());
  EXPECT_NE(std::find(ids.begin(), ids.end(), "rubbish_in_dustpan"), ids.end());
}

// Physically plausible episodes: nothing is thrown or teleported, the broom is held by friction
// without slipping noticeably, and the head pushes the dirt rather than grinding into the table.
void ExpectPlausible(const Outcome& o, std::uint64_t seed) {
  EXPECT_LT(o.monitor.dirt_max_height, 0.02) << "seed " << seed << ": " << Describe(o);
  EXPECT_LT(o.monitor.dirt_max_speed, 1.0) << "seed " << seed << ": " << Describe(o);
  EXPECT_LT(o.monitor.broom_slip_angle, 4.0 * M_PI / 180) << "seed " << seed << ": " << Describe(o);
  EXPECT_LT(o.monitor.head_max_force, 20.0) << "seed " << seed << ": " << Describe(o);
}

TEST(RubbishSkills, SweepToDustpanSucceedsForSeededPlacements) {
  RubbishScene scene;
  int ok = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    scene.Reset(seed);
    const Outcome o = scene.Run("sweep_to_dustpan");
    const bool success = o.skill.ok && o.dirt_inside == 5 && o.warning.empty();
    ok += success;
    if (!success) std::printf("sweep_to_dustpan seed %llu failed: %s\n", static_cast<unsigned long long>(seed), Describe(o).c_str());
    if (o.skill.ok) {
      EXPECT_TRUE(o.released && o.broom_in_holder) << "seed " << seed << ": " << Describe(o);
    }
    EXPECT_FALSE(o.rubbish_inside) << "seed " << seed << ": the sweep moved the rubbish";
    ExpectPlausible(o, seed);
  }
  EXPECT_GE(ok, 9) << "sweep_to_dustpan succeeded in " << ok << " of 10 seeds";
}

TEST(RubbishSkills, RubbishInDustpanSucceedsForSeededPlacements) {
  RubbishScene scene;
  int ok = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    scene.Reset(seed);
    const Outcome o = scene.Run("rubbish_in_dustpan");
    const bool success = o.skill.ok && o.rubbish_inside && o.released && o.warning.empty();
    ok += success;
    if (!success) std::printf("rubbish_in_dustpan seed %llu failed: %s\n", static_cast<unsigned long long>(seed), Describe(o).c_str());
    EXPECT_EQ(o.dirt_inside, 0) << "seed " << seed << ": the drop moved dirt into the dustpan";
    ExpectPlausible(o, seed);
  }
  EXPECT_GE(ok, 9) << "rubbish_in_dustpan succeeded in " << ok << " of 10 seeds";
}

// sweep_and_drop's chain: the rubbish first, then the sweep, in one episode; from the scene's
// `home` layout and from seeded ones.
TEST(RubbishSkills, RubbishThenSweepLeavesEverythingInTheDustpan) {
  RubbishScene scene;
  for (std::optional<std::uint64_t> seed : {std::optional<std::uint64_t>{}, {100}, {101}}) {
    const std::string name = seed ? fmt::format("seed {}", *seed) : "home";
    scene.Reset(seed);
    const Outcome drop = scene.Run("rubbish_in_dustpan");
    ASSERT_TRUE(drop.skill.ok) << name << ": " << Describe(drop);
    const Outcome sweep = scene.Run("sweep_to_dustpan");
    EXPECT_TRUE(sweep.skill.ok && sweep.dirt_inside == 5 && sweep.rubbish_inside && sweep.released)
        << name << ": " << Describe(sweep);
  }
}

// Success rate and timing over many seeds (slow; run explicitly, see the top of the file).
TEST(RubbishSkills, DISABLED_SuccessRate) {
  const char* env = std::getenv("RUBBISH_SEEDS");
  const int n = env ? std::atoi(env) : 50;
  const char* first_env = std::getenv("RUBBISH_FIRST_SEED");
  const std::uint64_t first = first_env ? std::strtoull(first_env, nullptr, 10) : 1000;
  // Experiments only: RUBBISH_XML_INSERT (e.g. '<option noslip_iterations="5"/>') is added to
  // the scene.
  const char* insert = std::getenv("RUBBISH_XML_INSERT");
  RubbishScene scene(insert ? SceneWith(insert, "rubbish+insert") : sim::Model::FromFile(ScenePath()));
  const char* only = std::getenv("RUBBISH_SKILL");
  // rubbish_then_sweep is sweep_and_drop's chain: both skills in one episode.
  for (const std::string skill : {"sweep_to_dustpan", "rubbish_in_dustpan", "rubbish_then_sweep"}) {
    if (only && skill != only) continue;
    int ok = 0;
    double sim_s = 0, wall_s = 0;
    for (int k = 0; k < n; ++k) {
      scene.Reset(first + k);
      Outcome o;
      if (skill == "rubbish_then_sweep") {
        const Outcome drop = scene.Run("rubbish_in_dustpan");
        o = drop.skill.ok ? scene.Run("sweep_to_dustpan") : drop;
        o.sim_s += drop.skill.ok ? drop.sim_s : 0.0;
        o.wall_s += drop.skill.ok ? drop.wall_s : 0.0;
      } else {
        o = scene.Run(skill);
      }
      const bool success = o.skill.ok && o.warning.empty() &&
                           (skill == "sweep_to_dustpan" ? o.dirt_inside == 5
                            : skill == "rubbish_in_dustpan" ? o.rubbish_inside
                                                            : o.dirt_inside == 5 && o.rubbish_inside);
      ok += success;
      sim_s += o.sim_s;
      wall_s += o.wall_s;
      if (!success || std::getenv("RUBBISH_VERBOSE")) std::printf("  %s seed %llu: %s\n", skill.c_str(),
                                static_cast<unsigned long long>(first + k), Describe(o).c_str());
    }
    std::printf("%s: %d/%d succeeded (%.1f%%), mean sim %.2f s, mean wall %.3f s per episode\n",
                skill.c_str(), ok, n, 100.0 * ok / n, sim_s / n, wall_s / n);
  }
}

// Writes close-up frames of one episode every 0.1 s of simulated time to $RUBBISH_FRAMES_DIR
// (RUBBISH_SKILL, RUBBISH_SEED select the episode).
TEST(RubbishSkills, DISABLED_RenderEpisode) {
  const char* dir = std::getenv("RUBBISH_FRAMES_DIR");
  ASSERT_NE(dir, nullptr) << "set RUBBISH_FRAMES_DIR";
  const std::string skill = std::getenv("RUBBISH_SKILL") ? std::getenv("RUBBISH_SKILL") : "sweep_to_dustpan";
  const std::uint64_t seed = std::getenv("RUBBISH_SEED") ? std::strtoull(std::getenv("RUBBISH_SEED"), nullptr, 10) : 0;
  std::filesystem::create_directories(dir);
  RubbishScene scene(SceneWithCloseups());
  render::Renderer renderer(scene.sim().model_ptr());
  scene.Reset(seed);
  int step = 0, frame = 0;
  auto shoot = [&](const sim::Simulation& sim) {
    for (const char* cam : {"closeup_side", "closeup_top"}) {
      render::CameraFrame f = renderer.Render(sim.d(), cam, 320, 240, {true, false, false});
      render::WriteRgbPng(fmt::format("{}/{}_{:03d}.png", dir, cam, frame), f.rgb, f.width, f.height);
    }
    ++frame;
  };
  shoot(scene.sim());
  const Outcome o = scene.Run(skill, [&](const sim::Simulation& sim) {
    if (++step % 50 == 0) shoot(sim);
  });
  shoot(scene.sim());
  std::printf("%s seed %llu: %s; %d frames\n", skill.c_str(), static_cast<unsigned long long>(seed),
              Describe(o).c_str(), frame);
}

}  // namespace
}  // namespace decobench::demo
