// Cupboard domain: the scenes load and rest without warnings, and the scripted skills
// box_in_cupboard / box_out_of_cupboard / broom_out_of_cupboard succeed for seeded random
// placements, judged from the simulation alone (body origin inside cupboard_region /
// table_region / broom_holder_region, not held, at rest).
//
// DECOBENCH_CUPBOARD_SEEDS=<n> runs n seeds per skill and grocery instead of 5 (success rates
// over many seeds are printed; the test then requires >= 90 % instead of 100 %) from seed
// DECOBENCH_CUPBOARD_FIRST_SEED (default 0), e.g.
//   DECOBENCH_CUPBOARD_SEEDS=50 demo_cupboard_skills_test --gtest_filter='*Succeeds*'
// DECOBENCH_CUPBOARD_EPISODE=<skill>:<object>:<seed> runs one episode (OneEpisodeFromEnvironment);
// DECOBENCH_CUPBOARD_RENDER=<dir> writes the four cameras after every keyframe of each episode;
// DECOBENCH_CUPBOARD_TASK_DIR=<dir> runs GeneratorEpisodesSucceed on that task directory's cupboard
// tasks instead of the shipped ones (skipped when there are none).
#include <decobench/config.h>
#include <decobench/demo/generator.h>
#include <decobench/demo/primitives.h>
#include <decobench/demo/skill.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/render/png_io.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/controller.h>
#include <decobench/sim/simulation.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace decobench::demo {
namespace {

const std::vector<std::string> kGroceries = {"strawberry_jello", "spam", "sugar"};

sim::ModelPtr CupboardModel() {
  static sim::ModelPtr model =
      sim::Model::FromFile(std::string(kAssetDir) + "/scenes/cupboard.xml");
  return model;
}

sim::ModelPtr BroomModel() {
  static sim::ModelPtr model =
      sim::Model::FromFile(std::string(kAssetDir) + "/scenes/cupboard_broom.xml");
  return model;
}

int SeedCount() {
  const char* env = std::getenv("DECOBENCH_CUPBOARD_SEEDS");
  return env ? std::max(1, std::atoi(env)) : 5;
}

int FirstSeed() {
  const char* env = std::getenv("DECOBENCH_CUPBOARD_FIRST_SEED");
  return env ? std::atoi(env) : 0;
}

// ---- placement helper: cupboard pose and grocery poses per seed ----------------------------

// Cupboard root sampled in x [0.57, 0.63], y [-0.08, 0.08], yaw pi +- pi/12 (opening towards
// the robot).
struct CupboardPose {
  double x, y, yaw;
};

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Eigen::Quaterniond Yaw(double yaw) { return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())); }

void SetFreePose(sim::Simulation& sim, const std::string& body, const Eigen::Vector3d& pos,
                 const Eigen::Quaterniond& q) {
  const mjModel* m = sim.m();
  const int b = sim.model().BodyId(body);
  const int j = m->body_jntadr[b];
  double* qpos = sim.d()->qpos + m->jnt_qposadr[j];
  qpos[0] = pos.x(), qpos[1] = pos.y(), qpos[2] = pos.z();
  qpos[3] = q.w(), qpos[4] = q.x(), qpos[5] = q.y(), qpos[6] = q.z();
  std::fill_n(sim.d()->qvel + m->jnt_dofadr[j], 6, 0.0);
}

CupboardPose PlaceCupboard(sim::Simulation& sim, std::mt19937_64& rng) {
  CupboardPose c{Uniform(rng, 0.57, 0.63), Uniform(rng, -0.08, 0.08),
                 M_PI + Uniform(rng, -M_PI / 12, M_PI / 12)};
  const int mocap = sim.m()->body_mocapid[sim.model().BodyId("cupboard")];
  double* pos = sim.d()->mocap_pos + 3 * mocap;
  double* quat = sim.d()->mocap_quat + 4 * mocap;
  pos[0] = c.x, pos[1] = c.y;
  const Eigen::Quaterniond q = Yaw(c.yaw);
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
  return c;
}

// Groceries standing upright on the table in x [0.05, 0.35], y [-0.3, 0.3], any yaw, >= 0.15 m
// apart (the hand reaches 0.1 m along its finger axis: closer, it can hit the tall sugar box) (body origins 0.01 m above the centres of their bases; 0.5 mm drop).
void PlaceOnTable(sim::Simulation& sim, std::mt19937_64& rng, const std::vector<std::string>& names) {
  std::vector<Eigen::Vector2d> placed;
  for (const auto& name : names) {
    Eigen::Vector2d xy;
    do {
      xy = {Uniform(rng, 0.05, 0.35), Uniform(rng, -0.3, 0.3)};
    } while (std::any_of(placed.begin(), placed.end(),
                         [&](const Eigen::Vector2d& o) { return (o - xy).norm() < 0.15; }));
    placed.push_back(xy);
    SetFreePose(sim, name, {xy.x(), xy.y(), 0.7625}, Yaw(Uniform(rng, -M_PI, M_PI)));
  }
}

// Groceries lying in the cupboard as the original stores them: top face towards the opening,
// about 0.045 m inside it, long side vertical, in the three lateral slots -0.11 / 0 / +0.11 m
// (random order) with 5 mm of jitter.
void PlaceInCupboard(sim::Simulation& sim, std::mt19937_64& rng, std::vector<std::string> names) {
  sim.Forward();
  const Pose cup = BodyPose(sim, "cupboard");
  const Eigen::Vector3d out = cup.orientation * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d lateral = cup.orientation * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d opening = SitePose(sim, "cupboard_opening").position;
  std::shuffle(names.begin(), names.end(), rng);
  const double depth = 0.045 + Uniform(rng, -0.005, 0.005);
  Eigen::Matrix3d r;
  r.col(0) = up;
  r.col(2) = out;
  r.col(1) = r.col(2).cross(r.col(0));
  const Eigen::Quaterniond q(r);
  for (size_t k = 0; k < names.size(); ++k) {
    const int b = sim.model().BodyId(names[k]);
    const int g = sim.m()->body_geomadr[b];
    const double* half = sim.m()->geom_size + 3 * g;
    const double slot = (static_cast<double>(k) - 1.0) * 0.11 + Uniform(rng, -0.005, 0.005);
    const Eigen::Vector3d centre = opening - (depth + half[2]) * out + slot * lateral +
                                   (half[0] + 0.001) * up;
    // The body origin lies on the box axis, geom_pos below the box centre.
    SetFreePose(sim, names[k], centre - r * Eigen::Vector3d(0, 0, sim.m()->geom_pos[3 * g + 2]), q);
  }
}

// The broom standing on the shelf facing into the cupboard (as site cupboard_spot_broom places
// it), with 5 mm of lateral jitter and up to 1.5 degrees of yaw.
void PlaceBroomInCupboard(sim::Simulation& sim, std::mt19937_64& rng) {
  sim.Forward();
  const Pose spot = SitePose(sim, "cupboard_spot_broom");
  const double* size = sim.m()->site_size + 3 * sim.model().SiteId("cupboard_spot_broom");
  // The broom's origin is the centre of its head's bottom face.
  const Eigen::Vector3d pos = spot * Eigen::Vector3d(0, Uniform(rng, -0.005, 0.005), -size[2] + 0.001);
  SetFreePose(sim, "broom", pos, spot.orientation * Yaw(Uniform(rng, -0.026, 0.026)));
}

// The broom holder on the table in x [0.30, 0.40], y [0.20, 0.28], yaw +-0.3 (as the rubbish
// domain's tests place it).
void PlaceHolder(sim::Simulation& sim, std::mt19937_64& rng) {
  const int mocap = sim.m()->body_mocapid[sim.model().BodyId("broom_holder")];
  double* pos = sim.d()->mocap_pos + 3 * mocap;
  double* quat = sim.d()->mocap_quat + 4 * mocap;
  pos[0] = Uniform(rng, 0.30, 0.40), pos[1] = Uniform(rng, 0.20, 0.28);
  const Eigen::Quaterniond q = Yaw(Uniform(rng, -0.3, 0.3));
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
}

// ---- optional rendering: DECOBENCH_CUPBOARD_RENDER=<dir> writes the four cameras side by side
// (256 x 256 each) at the start and after every keyframe of each episode run ----------------

class EpisodeRenderer {
 public:
  EpisodeRenderer(const sim::Simulation& sim, const std::string& name) : sim_(sim) {
    const char* env = std::getenv("DECOBENCH_CUPBOARD_RENDER");
    if (!env) return;
    dir_ = std::filesystem::path(env) / name;
    std::filesystem::create_directories(dir_);
    renderer_ = std::make_unique<render::Renderer>(sim.model_ptr());
  }
  void Frame(const std::string& label) {
    if (!renderer_) return;
    const int w = 256;
    std::vector<render::CameraFrame> frames =
        renderer_->RenderAll(sim_.d(), render::RlbenchCameras(w, w), {true, false, false});
    std::vector<uint8_t> strip(static_cast<size_t>(w) * w * 3 * frames.size());
    for (size_t c = 0; c < frames.size(); ++c) {
      for (int r = 0; r < w; ++r) {
        std::copy_n(frames[c].rgb.begin() + static_cast<size_t>(r) * w * 3, w * 3,
                    strip.begin() + (static_cast<size_t>(r) * frames.size() + c) * w * 3);
      }
    }
    std::string file = fmt::format("{:02d}_{}.png", index_++, label);
    std::replace(file.begin(), file.end(), ' ', '_');
    render::WriteRgbPng(dir_ / file, strip, w * static_cast<int>(frames.size()), w);
  }

 private:
  const sim::Simulation& sim_;
  std::filesystem::path dir_;
  std::unique_ptr<render::Renderer> renderer_;
  int index_ = 0;
};

// ---- judging --------------------------------------------------------------------------------

bool InsideSite(const sim::Simulation& sim, const std::string& body, const std::string& site) {
  const Pose s = SitePose(sim, site);
  const double* size = sim.m()->site_size + 3 * sim.model().SiteId(site);
  const Eigen::Vector3d local = s.orientation.conjugate() * (BodyPose(sim, body).position - s.position);
  return std::abs(local.x()) <= size[0] && std::abs(local.y()) <= size[1] &&
         std::abs(local.z()) <= size[2];
}

struct Episode {
  bool ok = false;
  std::string why;
};

// Runs `skill` on `object` (a grocery, or the broom for broom_out_of_cupboard) from the seeded
// placement and judges the final state.
Episode RunEpisode(const std::string& skill, const std::string& object, int seed) {
  const bool broom = skill == "broom_out_of_cupboard";
  sim::Simulation sim(broom ? BroomModel() : CupboardModel());
  sim.Reset(sim.model().Id(mjOBJ_KEY, "home"));
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 7919 + std::hash<std::string>{}(object) % 1000);
  PlaceCupboard(sim, rng);
  const bool into = skill == "box_in_cupboard";
  if (broom) {
    PlaceBroomInCupboard(sim, rng);
    PlaceHolder(sim, rng);
  } else if (into) {
    PlaceOnTable(sim, rng, kGroceries);
  } else {
    PlaceInCupboard(sim, rng, kGroceries);
  }
  sim.Forward();
  motion::KeyframeExecutor executor(sim);
  executor.Idle(150);  // let the objects settle
  EpisodeRenderer frames(sim, fmt::format("{}_{}_{}", skill, object, seed));
  frames.Frame("start");
  SkillContext ctx{sim, executor, {}, nullptr,
                   [&](const motion::KeyframeAction&, const std::string& label) { frames.Frame(label); },
                   nullptr};
  if (!broom) ctx.fields["g"] = object;
  SkillResult r = SkillRegistry::BuiltIn().Get(skill)(ctx);
  executor.Idle(250);
  frames.Frame("end");
  sim.CheckWarnings();
  Episode e;
  const std::string region = broom ? "broom_holder_region" : into ? "cupboard_region" : "table_region";
  const bool inside = InsideSite(sim, object, region);
  const auto grasped = executor.GraspedBodies();
  const bool held = std::find(grasped.begin(), grasped.end(), sim.model().BodyId(object)) != grasped.end();
  const int dof = sim.m()->jnt_dofadr[sim.m()->body_jntadr[sim.model().BodyId(object)]];
  const double speed = Eigen::Map<const Eigen::Vector3d>(sim.d()->qvel + dof).norm();
  e.ok = inside && !held && speed < 0.05;
  e.why = fmt::format("{} {} seed {}: skill {}; inside {} {}, held {}, speed {:.3f}, at {}; cupboard {}",
                      skill, object, seed, r.Describe(), region, inside, held, speed,
                      BodyPose(sim, object).ToString(), BodyPose(sim, "cupboard").ToString());
  if (broom) e.why += "; holder " + BodyPose(sim, "broom_holder").ToString();
  return e;
}

// ---- tests ----------------------------------------------------------------------------------

TEST(CupboardScene, LoadsAndRestsTwoSecondsWithoutWarnings) {
  sim::Simulation sim(CupboardModel());
  sim.Reset(sim.model().Id(mjOBJ_KEY, "home"));
  robot::Controller controller(sim);
  const Eigen::Vector3d sugar0 = BodyPose(sim, "sugar").position;
  for (int i = 0; i < static_cast<int>(2.0 / sim.timestep()); ++i) controller.Step();
  EXPECT_NO_THROW(sim.CheckWarnings());
  // Every grocery stands still on the table, and the cupboard's sites exist and move with it.
  for (const auto& g : kGroceries) {
    EXPECT_TRUE(InsideSite(sim, g, "table_region")) << g;
  }
  EXPECT_LT((BodyPose(sim, "sugar").position - sugar0).norm(), 0.003);
  const double* size = sim.m()->site_size + 3 * sim.model().SiteId("cupboard_region");
  EXPECT_NEAR(2 * size[0], 0.24, 1e-9);
  EXPECT_NEAR(2 * size[1], 0.36, 1e-9);
  EXPECT_NEAR(2 * size[2], 0.24, 1e-9);
}

TEST(CupboardScene, GroceriesRestInTheCupboardAndInsideItsRegion) {
  sim::Simulation sim(CupboardModel());
  sim.Reset(sim.model().Id(mjOBJ_KEY, "home"));
  std::mt19937_64 rng(3);
  PlaceCupboard(sim, rng);
  PlaceInCupboard(sim, rng, kGroceries);
  sim.Forward();
  robot::Controller controller(sim);
  for (int i = 0; i < 1000; ++i) controller.Step();
  EXPECT_NO_THROW(sim.CheckWarnings());
  for (const auto& g : kGroceries) EXPECT_TRUE(InsideSite(sim, g, "cupboard_region")) << g;
}

// Placing a body "resting on the bottom face" of a cupboard_spot_* site, as the task system's
// initial-state placement does (site frame, local z = -half height + the body's lowest point
// below its origin + 1 mm, yaw 0), stores it as the skills expect: groceries lying with their top
// face 0.045 m inside the opening, the broom standing facing into the cupboard.
void PlaceAtSpot(sim::Simulation& sim, const std::string& body, const std::string& site) {
  const Pose spot = SitePose(sim, site);
  const double* size = sim.m()->site_size + 3 * sim.model().SiteId(site);
  const int g = sim.m()->body_geomadr[sim.model().BodyId(body)];
  const double below = sim.m()->geom_size[3 * g + 2] - sim.m()->geom_pos[3 * g + 2];  // box bottom
  SetFreePose(sim, body, spot * Eigen::Vector3d(0, 0, -size[2] + below + 0.001), spot.orientation);
}

TEST(CupboardScene, SpotSitesStoreGroceriesAsTheSkillsExpect) {
  sim::Simulation sim(CupboardModel());
  sim.Reset(sim.model().Id(mjOBJ_KEY, "home"));
  std::mt19937_64 rng(11);
  PlaceCupboard(sim, rng);
  sim.Forward();
  for (const auto& g : kGroceries) PlaceAtSpot(sim, g, "cupboard_spot_" + g);
  sim.Forward();
  robot::Controller controller(sim);
  for (int i = 0; i < 1000; ++i) controller.Step();
  EXPECT_NO_THROW(sim.CheckWarnings());
  const Pose cup = BodyPose(sim, "cupboard");
  const Eigen::Vector3d out = cup.orientation * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d opening = SitePose(sim, "cupboard_opening").position;
  for (const auto& g : kGroceries) {
    EXPECT_TRUE(InsideSite(sim, g, "cupboard_region")) << g;
    const Pose p = BodyPose(sim, g);
    EXPECT_GT((p.orientation * Eigen::Vector3d::UnitZ()).dot(out), 0.999) << g << ": top towards the opening";
    const int geom = sim.m()->body_geomadr[sim.model().BodyId(g)];
    const Eigen::Vector3d centre(sim.d()->geom_xpos + 3 * geom);
    const double top_depth = (opening - centre).dot(out) - sim.m()->geom_size[3 * geom + 2];
    EXPECT_NEAR(top_depth, 0.045, 0.003) << g;
  }
}

TEST(CupboardScene, BroomVariantStandsInTheCupboardWithoutWarnings) {
  sim::Simulation sim(BroomModel());
  sim.Reset(sim.model().Id(mjOBJ_KEY, "home"));
  std::mt19937_64 rng(5);
  PlaceCupboard(sim, rng);
  PlaceBroomInCupboard(sim, rng);
  PlaceHolder(sim, rng);
  sim.Forward();
  const Pose before = BodyPose(sim, "broom");
  robot::Controller controller(sim);
  for (int i = 0; i < static_cast<int>(2.0 / sim.timestep()); ++i) controller.Step();
  EXPECT_NO_THROW(sim.CheckWarnings());
  const Pose after = BodyPose(sim, "broom");
  EXPECT_LT((after.position - before.position).norm(), 0.003);
  EXPECT_LT(AngleBetween(after.orientation, before.orientation), 0.02);
}

TEST(CupboardSkills, AreRegistered) {
  const auto ids = SkillRegistry::BuiltIn().Ids();
  for (const char* id : {"box_in_cupboard", "box_out_of_cupboard", "broom_out_of_cupboard"}) {
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << id;
  }
}

// DECOBENCH_CUPBOARD_EPISODE=<skill>:<grocery>:<seed> runs one episode and prints its outcome.
TEST(CupboardSkills, OneEpisodeFromEnvironment) {
  const char* env = std::getenv("DECOBENCH_CUPBOARD_EPISODE");
  if (!env) GTEST_SKIP() << "DECOBENCH_CUPBOARD_EPISODE not set";
  const std::string spec(env);
  const auto a = spec.find(':'), b = spec.rfind(':');
  ASSERT_TRUE(a != std::string::npos && b > a) << "expected <skill>:<grocery>:<seed>";
  Episode e = RunEpisode(spec.substr(0, a), spec.substr(a + 1, b - a - 1), std::stoi(spec.substr(b + 1)));
  std::printf("%s\n", e.why.c_str());
  EXPECT_TRUE(e.ok);
}

class CupboardSkillTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CupboardSkillTest, SucceedsForSeededPlacements) {
  const int seeds = SeedCount();
  std::map<std::string, int> successes;
  std::vector<std::string> failures;
  for (const auto& g : kGroceries) {
    for (int seed = FirstSeed(); seed < FirstSeed() + seeds; ++seed) {
      Episode e = RunEpisode(GetParam(), g, seed);
      if (e.ok) {
        ++successes[g];
      } else {
        failures.push_back(e.why);
      }
    }
  }
  int total = 0;
  for (const auto& g : kGroceries) {
    std::printf("%s %s: %d / %d\n", GetParam().c_str(), g.c_str(), successes[g], seeds);
    total += successes[g];
  }
  for (const auto& f : failures) std::printf("  failed: %s\n", f.c_str());
  const int episodes = seeds * static_cast<int>(kGroceries.size());
  if (seeds <= 5) {
    EXPECT_EQ(total, episodes);
  } else {
    EXPECT_GE(total, 0.9 * episodes);
  }
}

INSTANTIATE_TEST_SUITE_P(Skills, CupboardSkillTest,
                         ::testing::Values("box_in_cupboard", "box_out_of_cupboard"));

TEST(CupboardSkills, BroomOutOfCupboardSucceedsForSeededPlacements) {
  const int seeds = SeedCount();
  int successes = 0;
  std::vector<std::string> failures;
  for (int seed = FirstSeed(); seed < FirstSeed() + seeds; ++seed) {
    Episode e = RunEpisode("broom_out_of_cupboard", "broom", seed);
    if (e.ok) {
      ++successes;
    } else {
      failures.push_back(e.why);
    }
  }
  std::printf("broom_out_of_cupboard broom: %d / %d\n", successes, seeds);
  for (const auto& f : failures) std::printf("  failed: %s\n", f.c_str());
  if (seeds <= 5) {
    EXPECT_EQ(successes, seeds);
  } else {
    EXPECT_GE(successes, 0.9 * seeds);
  }
}

// The cupboard-domain tasks of a task directory (DECOBENCH_CUPBOARD_TASK_DIR, default the shipped
// tasks/) run through the demo generator, i.e. with the task system's own initial states and
// success predicates: DECOBENCH_CUPBOARD_SEEDS episodes per variation. Skipped for tasks the
// directory does not have.
TEST(CupboardTasks, GeneratorEpisodesSucceed) {
  const char* env = std::getenv("DECOBENCH_CUPBOARD_TASK_DIR");
  const task::TaskRegistry registry = task::TaskRegistry::Load(env ? env : kTaskDir);
  const int seeds = SeedCount();
  int run = 0;
  for (const auto& task : registry.tasks()) {
    if (task.domain != "cupboard") continue;
    const task::TaskSpec* spec = &task;
    const char* id = task.id.c_str();
    GeneratorOptions options;
    options.record = false;
    DemoGenerator generator(registry, *spec, options);
    for (int v = 0; v < spec->num_variations(); ++v) {
      int ok = 0;
      for (int seed = FirstSeed(); seed < FirstSeed() + seeds; ++seed) {
        EpisodeOutcome out = generator.Run(v, static_cast<std::uint64_t>(seed), nullptr);
        ++run;
        if (out.success) {
          ++ok;
        } else {
          std::printf("  failed: %s [%s] seed %d: %s\n", id, spec->variations[v].name.c_str(), seed,
                      out.failure.c_str());
        }
      }
      std::printf("task %s [%s]: %d / %d\n", id, spec->variations[v].name.c_str(), ok, seeds);
      EXPECT_GE(ok, seeds <= 5 ? seeds : 0.9 * seeds) << id;
    }
  }
  if (run == 0) GTEST_SKIP() << "no cupboard tasks in the task directory";
}

}  // namespace
}  // namespace decobench::demo
