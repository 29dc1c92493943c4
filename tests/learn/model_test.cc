// The learned policy's training and model on synthetic demonstrations (no rendering): training is
// deterministic, learns what the data shows (retraining on other data changes the predictions),
// picks the reference object by its looks, maps unseen wording to the nearest instruction, and
// reads only well-formed model files.
#include <decobench/learn/learned_policy.h>
#include <decobench/learn/model.h>
#include <decobench/learn/trainer.h>
#include <decobench/robot/kinematics.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

namespace decobench::learn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

Segment MakeSegment(int id, const Eigen::Vector3d& c, const Eigen::Vector3d& rgb,
                    const Eigen::Vector3d& extent, double yaw) {
  Segment s;
  s.geom_id = id;
  s.centroid = c;
  s.rgb = rgb;
  s.extent = extent;
  s.yaw_period = extent.x() > 1.25 * extent.y() ? M_PI : M_PI / 2;
  s.yaw = WrapPositive(yaw, s.yaw_period);
  s.count = 200;
  return s;
}

// A block just beyond the straight-down reach of the arm.
constexpr double kFarBlockX = 0.52;
const Eigen::Vector3d kRed(0.85, 0.15, 0.15), kBlue(0.15, 0.35, 0.85), kGrey(0.5, 0.5, 0.5);

// A scene: a table, a 'target' block (red or blue) and a distractor crate, randomly placed.
std::vector<Segment> Scene(std::mt19937& rng, bool blue_target, Eigen::Vector3d* block) {
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  *block = Eigen::Vector3d(0.4 + u(rng), u(rng), 0.77);
  const Eigen::Vector3d crate(0.5 + u(rng), 0.25 + u(rng), 0.8);
  return {MakeSegment(1, {0.4, 0, 0.75}, kGrey, {1.0, 0.8, 0.01}, 0.0),
          // Geom ids as in the drawer scene: each block keeps its id, whichever is the item.
          MakeSegment(blue_target ? 8 : 7, *block, blue_target ? kBlue : kRed,
                      {0.032, 0.032, 0.032}, u(rng)),
          MakeSegment(9, crate, {0.2, 0.7, 0.2}, {0.2, 0.1, 0.1}, u(rng))};
}

Pose TopDown(const Eigen::Vector3d& p) {
  Pose pose;
  pose.position = p;
  pose.orientation = Eigen::Quaterniond(0, 1, 0, 0);
  return pose;
}

// Pick the block and lift it by `lift` metres: approach, grasp (close), lift, release (open).
// `approach_slope` > 0: the approach height grows with the block's distance along x, as a
// demonstrator that picks the approach per episode.
std::vector<Demo> MakeDemos(int n, unsigned seed, double lift, const std::string& instruction,
                            double approach_slope = 0.0) {
  std::mt19937 rng(seed);
  std::vector<Demo> demos;
  for (int i = 0; i < n; ++i) {
    Demo d;
    d.dataset = "pick_block";
    d.variation = 0;
    d.variation_name = "only";
    d.instruction = instruction;
    d.episode = i;
    Eigen::Vector3d block;
    const std::vector<Segment> scene = Scene(rng, i % 2 == 1, &block);
    d.start.segments = scene;
    d.start.tcp = TopDown({0.3, 0, 1.2});
    const double approach = 0.08 + approach_slope * (block.x() - 0.3);
    const Eigen::Vector3d poses[] = {block + Eigen::Vector3d(0, 0, approach), block,
                                     block + Eigen::Vector3d(0, 0, lift),
                                     block + Eigen::Vector3d(0, 0, lift)};
    const bool open[] = {true, false, false, true};
    for (int k = 0; k < 4; ++k) {
      DemoKeyframe kf;
      kf.pose = TopDown(poses[k]);
      kf.gripper_open = open[k];
      kf.after.segments = scene;
      kf.after.tcp = kf.pose;
      kf.after.gripper_open = open[k];
      d.keyframes.push_back(kf);
    }
    demos.push_back(d);
  }
  return demos;
}

TEST(LearnedModelTest, TrainingIsDeterministic) {
  const auto demos = MakeDemos(12, 1, 0.15, "pick up the block");
  EXPECT_EQ(ModelToJson(TrainFromDemos(demos, {})), ModelToJson(TrainFromDemos(demos, {})));
}

TEST(LearnedModelTest, LearnsTheBlockRelativeApproachWhateverTheBlocksColour) {
  const LearnedModel model = TrainFromDemos(MakeDemos(12, 1, 0.15, "pick up the block"), {});
  ASSERT_EQ(model.skills.size(), 1u);
  const SkillModel& skill = model.skills[0];
  // The lift and the release at the same pose merge into one step (the release).
  ASSERT_EQ(skill.steps.size(), 3u);
  EXPECT_TRUE(skill.steps[0].gripper_open);
  EXPECT_FALSE(skill.steps[1].gripper_open);
  EXPECT_TRUE(skill.steps[2].gripper_open);
  // The approach above the block is predicted from the start observation, relative to the block.
  const PoseTarget& grasp = skill.steps[0].action;
  ASSERT_TRUE(grasp.position_reference.has_value());
  EXPECT_LT(grasp.position_error, 0.002);
  // Red and blue blocks were both "the block": colour is a weak cue (wide), size a strong one.
  EXPECT_GT(grasp.position_reference->stddev[6], 0.2);
  EXPECT_LT(grasp.position_reference->stddev[3], 0.01);

  // A new scene with a blue block the model never saw at this place.
  std::mt19937 rng(99);
  Eigen::Vector3d block;
  const std::vector<Segment> scene = Scene(rng, true, &block);
  std::string why;
  const auto pose = PredictPose(grasp, scene, TopDown({0, 0, 1}), &why);
  ASSERT_TRUE(pose) << why;
  EXPECT_LT((pose->position - block - Eigen::Vector3d(0, 0, 0.08)).norm(), 0.005);
  EXPECT_LT(GripperAngle(pose->orientation, Eigen::Quaterniond(0, 1, 0, 0)), 0.05);
}

TEST(LearnedModelTest, ConstantOffsetsStaySingleOffsets) {
  const LearnedModel model = TrainFromDemos(MakeDemos(12, 1, 0.15, "pick up the block"), {});
  EXPECT_EQ(model.skills[0].steps[0].action.predictor, Predictor::kSingle);
}

TEST(LearnedModelTest, ApproachChosenPerEpisodeFollowsTheDemonstrationsTrend) {
  // Approach 8 cm above a block at x = 0.3, 16 cm above one at x = 0.5.
  const LearnedModel model = TrainFromDemos(MakeDemos(40, 3, 0.15, "pick up the block", 0.4), {});
  const PoseTarget& approach = model.skills[0].steps[0].action;
  // A linear trend: the regression explains it better than the nearest neighbour.
  ASSERT_EQ(approach.predictor, Predictor::kLinear);
  EXPECT_GE(approach.exemplars.size(), 30u);
  for (double x : {0.32, 0.48, 0.62}) {  // 0.62: beyond every demonstration
    std::mt19937 rng(5);
    Eigen::Vector3d block;
    std::vector<Segment> scene = Scene(rng, false, &block);
    block.x() = x;
    scene[1].centroid = block;
    std::string why;
    const auto pose = PredictPose(approach, scene, TopDown({0, 0, 1}), &why);
    ASSERT_TRUE(pose) << why;
    // A single average offset would be 12 cm for both.
    EXPECT_NEAR(pose->position.z() - block.z(), 0.08 + 0.4 * (x - 0.3), 0.003) << "x " << x;
    // The nearest demonstration is within the demonstrations' spacing of the true height.
    if (x > 0.5) continue;  // the nearest neighbour does not extrapolate
    const auto nearest = PredictPose(approach, scene, TopDown({0, 0, 1}), &why,
                                     NearestExemplars(approach, scene, 1).front());
    ASSERT_TRUE(nearest) << why;
    EXPECT_NEAR(nearest->position.z() - block.z(), 0.08 + 0.4 * (x - 0.3), 0.012) << "x " << x;
  }
  // Saved and loaded, the exemplars predict the same.
  const LearnedModel loaded = ParseModel(ModelToJson(model), "mem");
  EXPECT_EQ(ModelToJson(loaded), ModelToJson(model));
}

TEST(LearnedPolicyTest, UnreachableNearestDemonstrationFallsBackToTheNextReachableOne) {
  PoseTarget t;
  t.position_mode = PositionMode::kSegment;
  t.rotation_mode = RotationMode::kWorld;
  t.rotation = Eigen::Quaterniond(0, 1, 0, 0);
  t.world_mean = t.rotation;
  SegmentMatcher m;
  m.mean = MakeSegment(7, {0.4, 0, 0.77}, kRed, {0.032, 0.032, 0.032}, 0).Features();
  m.stddev = FeatureVector::Ones();
  t.position_reference = m;
  t.predictor = Predictor::kNearest;
  // Nearest: 2 m above the block (out of reach); next: 10 cm above it.
  t.exemplars = {{{0.4, 0, 0.77}, {0, 0, 2.0}, t.rotation},
                 {{0.45, 0, 0.77}, {0, 0, 0.10}, t.rotation}};
  const std::vector<Segment> scene = {
      MakeSegment(7, {0.4, 0, 0.77}, kRed, {0.032, 0.032, 0.032}, 0)};
  robot::Kinematics kinematics;
  const std::array<double, 7> home = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
  std::string why;
  int rank = -1;
  const auto pose =
      ReachablePrediction(t, scene, TopDown({0.3, 0, 1.2}), home, kinematics, 6, &why, &rank);
  ASSERT_TRUE(pose) << why;
  // Candidates: the target's prediction (the nearest, unreachable), then the nearest samples
  // (the same one, then the reachable one).
  EXPECT_EQ(rank, 2);
  EXPECT_NEAR(pose->position.z(), 0.87, 1e-9);
  // Plain prediction uses the nearest.
  EXPECT_NEAR(PredictPose(t, scene, TopDown({0.3, 0, 1.2}), &why)->position.z(), 2.77, 1e-9);
}

TEST(LearnedPolicyTest, OutOfReachVerticalApproachFallsBackToOneLeaningTowardTheRobot) {
  // Every sample approaches a far block straight down, which the arm cannot reach; as the
  // demonstrator did, the hand then leans toward the robot (the approach axis points away).
  PoseTarget t;
  t.position_mode = PositionMode::kSegment;
  t.offset = {0, 0, 0.02};
  t.rotation_mode = RotationMode::kWorld;
  t.rotation = Eigen::Quaterniond(0, 1, 0, 0);
  t.world_mean = t.rotation;
  const Eigen::Vector3d block(kFarBlockX, 0, 1.15);  // on top of a chest
  SegmentMatcher m;
  m.mean = MakeSegment(7, block, kRed, {0.032, 0.032, 0.032}, 0).Features();
  t.position_reference = m;
  const std::vector<Segment> scene = {MakeSegment(7, block, kRed, {0.032, 0.032, 0.032}, 0)};
  robot::Kinematics kinematics;
  const std::array<double, 7> home = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
  robot::ArmConfig q0;
  for (int i = 0; i < 7; ++i) q0[i] = home[i];
  robot::IkOptions strict;
  strict.position_tolerance = 1e-3;
  strict.rotation_tolerance = 1e-2;
  std::string why;
  const auto plain = PredictPose(t, scene, TopDown({0.3, 0, 1.2}), &why);
  ASSERT_TRUE(plain) << why;
  ASSERT_FALSE(kinematics.Solve(*plain, q0, strict).ok());
  int rank = -1;
  const auto pose =
      ReachablePrediction(t, scene, TopDown({0.3, 0, 1.2}), home, kinematics, 6, &why, &rank);
  ASSERT_TRUE(pose) << why;
  EXPECT_GT(rank, 0);
  EXPECT_TRUE(kinematics.Solve(*pose, q0, strict).ok());
  EXPECT_NEAR((pose->position - plain->position).norm(), 0.0, 1e-9);
  const Eigen::Vector3d approach = pose->orientation * Eigen::Vector3d::UnitZ();
  EXPECT_GT(approach.x(), 0.1);  // tilted, away from the robot (which stands at x < block)
  EXPECT_LT(approach.z(), 0.0);  // still from above
}

// Inserts keyframe `kf` at `index` of every demo (its observation: the demo's scene).
std::vector<Demo> WithKeyframe(std::vector<Demo> demos, size_t index,
                               const std::function<DemoKeyframe(const Demo&, std::mt19937&)>& kf) {
  std::mt19937 rng(11);
  for (Demo& d : demos) {
    DemoKeyframe k = kf(d, rng);
    k.after.segments = d.start.segments;
    k.after.tcp = k.pose;
    k.after.gripper_open = k.gripper_open;
    d.keyframes.insert(d.keyframes.begin() + index, k);
  }
  return demos;
}

TEST(LearnedModelTest, LeadingContactMovesAreThePreviousSkillsRetreatAndDropped) {
  // Before the approach, a retreat 20 cm above the crate that ignores collisions (the tail of
  // the skill before this one in the source demonstration).
  const auto demos = WithKeyframe(
      MakeDemos(12, 1, 0.15, "pick up the block"), 0, [](const Demo& d, std::mt19937&) {
        DemoKeyframe k;
        k.pose = TopDown(d.start.segments[2].centroid + Eigen::Vector3d(0, 0, 0.2));
        k.gripper_open = true;
        k.ignore_collisions = true;
        return k;
      });
  const LearnedModel model = TrainFromDemos(demos, {});
  ASSERT_EQ(model.skills[0].steps.size(), 3u);
  EXPECT_FALSE(model.skills[0].steps[0].ignore_collisions);
  EXPECT_LT((model.skills[0].steps[0].action.offset - Eigen::Vector3d(0, 0, 0.08)).norm(), 0.01);
}

TEST(LearnedModelTest, ContactMovesAreKeptEvenWhenTheyVaryBetweenDemonstrations) {
  // After the grasp, a push along x that the demonstrator made 0..12 cm long.
  const auto demos = WithKeyframe(MakeDemos(12, 1, 0.15, "pick up the block"), 2,
                                  [](const Demo& d, std::mt19937& rng) {
                                    std::uniform_real_distribution<double> u(0.0, 0.12);
                                    DemoKeyframe k;
                                    k.pose = d.keyframes[1].pose;
                                    k.pose.position.x() += u(rng);
                                    k.gripper_open = false;
                                    k.ignore_collisions = true;
                                    return k;
                                  });
  // The models are named: a range-for over a member of a temporary would read freed memory.
  const LearnedModel kept = TrainFromDemos(demos, {});
  int contact = 0;
  for (const StepModel& st : kept.skills[0].steps) contact += st.ignore_collisions;
  EXPECT_EQ(contact, 1);
  TrainOptions drop;
  drop.keep_contact_moves = false;
  const LearnedModel dropped = TrainFromDemos(demos, drop);
  contact = 0;
  for (const StepModel& st : dropped.skills[0].steps) contact += st.ignore_collisions;
  EXPECT_EQ(contact, 0);
}

TEST(LearnedModelTest, PlannedPathStopsDoNotShiftTheContactMovesBeforeThem) {
  // After the lift (a contact move), a collision-checked carry to 20 cm above the crate that
  // the demonstrator's planner made with 0..3 stops on the way, then the release there.
  std::vector<Demo> demos = MakeDemos(16, 1, 0.15, "pick up the block");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (size_t i = 0; i < demos.size(); ++i) {
    Demo& d = demos[i];
    d.keyframes[2].ignore_collisions = true;  // the lift
    const Pose carry = TopDown(d.start.segments[2].centroid + Eigen::Vector3d(0, 0, 0.2));
    std::vector<DemoKeyframe> inserted;
    for (size_t s = 0; s < i % 4; ++s) {
      DemoKeyframe stop;
      stop.pose = TopDown(Eigen::Vector3d(0.45 + u(rng), u(rng), 1.0 + 0.5 * u(rng)));
      stop.gripper_open = false;
      inserted.push_back(stop);
    }
    DemoKeyframe target;
    target.pose = carry;
    target.gripper_open = false;
    inserted.push_back(target);
    for (DemoKeyframe& k : inserted) {
      k.after.segments = d.start.segments;
      k.after.tcp = k.pose;
      k.after.gripper_open = false;
    }
    d.keyframes.insert(d.keyframes.begin() + 3, inserted.begin(), inserted.end());
    d.keyframes.back().pose = carry;  // the release, where the carry ended
    d.keyframes.back().after.tcp = carry;
  }
  const LearnedModel model = TrainFromDemos(demos, {});
  const SkillModel& skill = model.skills.at(0);
  ASSERT_EQ(skill.episodes, 16);
  // approach, grasp, lift, release at the carry's end (the carry target merges into it, as a
  // keyframe the next one repeats): every demonstration's lift is the lift step.
  ASSERT_EQ(skill.steps.size(), 4u);
  const StepModel& lift = skill.steps[2];
  EXPECT_TRUE(lift.ignore_collisions);
  EXPECT_FALSE(lift.gripper_open);
  EXPECT_LT(lift.action.position_error, 0.002);
  const StepModel& release = skill.steps[3];
  EXPECT_TRUE(release.gripper_open);
  EXPECT_LT(release.action.position_error, 0.002);
}

TEST(LearnedModelTest, PlacementsAreRelativeToTheSceneNotToTheObjectInTheHand) {
  // After the lift, the block is in the closed hand (its centroid a few mm off the TCP, a
  // different grasp each time) and the release goes 20 cm above the crate. The demonstrations
  // happen to lift so that the release is also a constant offset from the held block, which
  // is nearer: the crate must still be the reference (the held block moves with the hand and
  // the fingers hide part of it at test time).
  std::vector<Demo> demos = MakeDemos(12, 3, 0.15, "pick up the block");
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  for (Demo& d : demos) {
    const Eigen::Vector3d crate = d.start.segments[2].centroid;
    const Eigen::Vector3d grasp_offset(u(rng), u(rng), u(rng));
    const Eigen::Vector3d held = crate + Eigen::Vector3d(0, 0, 0.15);
    DemoKeyframe& lift = d.keyframes[2];
    lift.pose = TopDown(held - grasp_offset);
    lift.ignore_collisions = true;
    lift.after.tcp = lift.pose;
    lift.after.gripper_open = false;
    lift.after.segments[1].centroid = held;
    DemoKeyframe& release = d.keyframes[3];
    release.pose = TopDown(crate + Eigen::Vector3d(0, 0, 0.2));
    release.after.tcp = release.pose;
  }
  const LearnedModel model = TrainFromDemos(demos, {});
  const SkillModel& skill = model.skills.at(0);
  ASSERT_EQ(skill.steps.size(), 4u);
  const PoseTarget& release = skill.steps[3].action;
  ASSERT_TRUE(release.position_reference.has_value());
  EXPECT_EQ(release.position_reference->training_geom, 9);  // the crate, not the block (7, 8)
  EXPECT_LT(release.position_error, 0.002);
}

TEST(LearnedModelTest, AHeightEveryDemonstrationWentToStaysFixed) {
  // Every approach is 8 cm above the blocks, which all stand on the same table: the learned
  // approach keeps that height when the block's visible part (its centroid) is lower.
  const LearnedModel model = TrainFromDemos(MakeDemos(12, 1, 0.15, "pick up the block"), {});
  const PoseTarget& approach = model.skills.at(0).steps.at(0).action;
  ASSERT_TRUE(approach.fixed_height.has_value());
  EXPECT_NEAR(*approach.fixed_height, 0.85, 1e-9);
  std::mt19937 rng(4);
  Eigen::Vector3d block;
  std::vector<Segment> scene = Scene(rng, false, &block);
  scene[1].centroid.z() -= 0.01;  // the top of the block hidden
  std::string why;
  const auto pose = PredictPose(approach, scene, TopDown({0.3, 0, 1.2}), &why);
  ASSERT_TRUE(pose) << why;
  EXPECT_NEAR(pose->position.z(), 0.85, 1e-9);
  EXPECT_NEAR(pose->position.x(), block.x(), 0.005);
  // A height chosen per episode (higher for farther blocks) is not fixed.
  const LearnedModel sloped = TrainFromDemos(MakeDemos(12, 1, 0.15, "pick up the block", 0.4), {});
  EXPECT_FALSE(sloped.skills.at(0).steps.at(0).action.fixed_height.has_value());
}

TEST(LearnedPolicyTest, CartesianLineCheckFollowsTheArmsReach) {
  robot::Kinematics kinematics;
  const std::array<double, 7> home = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
  robot::ArmConfig q;
  for (int i = 0; i < 7; ++i) q[i] = home[i];
  const Pose start = kinematics.ForwardTcp(q);
  Pose down = start;
  down.position.z() -= 0.1;
  EXPECT_TRUE(CartesianLineFeasible(kinematics, start, down, home));
  Pose far = start;
  far.position.x() += 1.5;  // beyond the arm's reach
  EXPECT_FALSE(CartesianLineFeasible(kinematics, start, far, home));
}

TEST(LearnedModelTest, RetrainingOnDifferentDataChangesThePredictions) {
  const LearnedModel low = TrainFromDemos(MakeDemos(10, 2, 0.10, "pick up the block"), {});
  const LearnedModel high = TrainFromDemos(MakeDemos(10, 2, 0.25, "pick up the block"), {});
  std::mt19937 rng(7);
  Eigen::Vector3d block;
  const std::vector<Segment> scene = Scene(rng, false, &block);
  const Pose tcp = TopDown(block);
  std::string why;
  const auto a = PredictPose(low.skills[0].steps[2].action, scene, tcp, &why);
  const auto b = PredictPose(high.skills[0].steps[2].action, scene, tcp, &why);
  ASSERT_TRUE(a && b) << why;
  EXPECT_NEAR(a->position.z(), block.z() + 0.10, 0.005);
  EXPECT_NEAR(b->position.z(), block.z() + 0.25, 0.005);
}

TEST(LearnedModelTest, UnknownWordingMapsToTheNearestTrainedInstruction) {
  auto demos = MakeDemos(4, 3, 0.1, "pick up the red block");
  auto other = MakeDemos(4, 4, 0.1, "open the bottom drawer");
  for (Demo& d : other) d.dataset = "open_drawer";
  demos.insert(demos.end(), other.begin(), other.end());
  const LearnedModel model = TrainFromDemos(demos, {});
  ASSERT_EQ(model.skills.size(), 2u);
  const InstructionIndex index(model);
  const auto exact = index.Find("Open the  bottom drawer");
  EXPECT_TRUE(exact.exact);
  EXPECT_EQ(model.skills[exact.skill].dataset, "open_drawer");
  const auto near = index.Find("please slide out the bottom drawer");
  EXPECT_FALSE(near.exact);
  EXPECT_EQ(model.skills[near.skill].dataset, "open_drawer");
  EXPECT_EQ(near.nearest, "open the bottom drawer");
  EXPECT_EQ(model.skills[index.Find("grab the block").skill].dataset, "pick_block");
  EXPECT_EQ(index.Find("xyzzy").skill, -1);
}

TEST(LearnedModelTest, UnseenParaphraseOfOneVariationMapsToItsDatasetAndVariation) {
  // As in the decomposed drawer datasets: each variation carries only some of the paraphrases.
  struct Group {
    const char* dataset;
    int variation;
    const char* name;
    std::vector<const char*> instructions;
  };
  const std::vector<Group> groups = {
      {"open_drawer",
       0,
       "bottom",
       {"open the bottom drawer", "pull out the bottom drawer of the chest"}},
      {"open_drawer",
       2,
       "top",
       {"pull out the top drawer of the chest", "slide the top drawer out"}},
      {"put_in_opened_drawer",
       0,
       "bottom",
       {"put the block in the bottom drawer",
        "move the block from the top of the chest into the bottom drawer"}},
      {"put_in_opened_drawer", 2, "top", {"place the block into the open top drawer"}},
  };
  std::vector<Demo> demos;
  unsigned seed = 20;
  for (const Group& g : groups) {
    for (const char* text : g.instructions) {
      for (Demo& d : MakeDemos(2, seed++, 0.1, text)) {
        d.dataset = g.dataset;
        d.variation = g.variation;
        d.variation_name = g.name;
        demos.push_back(d);
      }
    }
  }
  const LearnedModel model = TrainFromDemos(demos, {});
  const InstructionIndex index(model);
  auto skill = [&](const std::string& text) {
    const auto m = index.Find(text);
    if (m.skill < 0) return std::string("none");
    return model.skills[m.skill].dataset + "/" + model.skills[m.skill].variation_name;
  };
  // Nearest by plain TF-IDF would be "place the block into the open top drawer".
  EXPECT_EQ(skill("open the top drawer"), "open_drawer/top");
  EXPECT_EQ(skill("slide the bottom drawer out"), "open_drawer/bottom");
  EXPECT_EQ(skill("put the block in the top drawer"), "put_in_opened_drawer/top");
  // Naming two drawers ("from the top of the chest into the bottom drawer"): the nearest wording.
  EXPECT_EQ(skill("move the block from the top of the chest into the bottom drawer"),
            "put_in_opened_drawer/bottom");
  EXPECT_EQ(skill("place the block into the open bottom drawer"), "put_in_opened_drawer/bottom");
  // "top" in another sense ("on top of the chest", which the bottom drawer's instructions use
  // too) does not name the top drawer; "bottom" does.
  EXPECT_EQ(skill("place the block on top into the open bottom drawer"),
            "put_in_opened_drawer/bottom");
}

TEST(LearnedModelTest, SavesAndLoadsTheSameModel) {
  const LearnedModel model = TrainFromDemos(MakeDemos(6, 5, 0.15, "pick up the block"), {});
  const fs::path file = fs::path(testing::TempDir()) / "learned_model_roundtrip.json";
  SaveModel(model, file);
  EXPECT_EQ(ModelToJson(LoadModel(file)), ModelToJson(model));
}

TEST(LearnedModelTest, BadModelFilesErrorNamingFileAndField) {
  const fs::path file = fs::path(testing::TempDir()) / "learned_model_bad.json";
  auto load_error = [&](const std::string& text) {
    std::ofstream(file) << text;
    try {
      LoadModel(file);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(load_error("{not json"), HasSubstr("not JSON"));
  EXPECT_THAT(load_error("{\"format\": \"x\"}"), HasSubstr("format: is 'x'"));
  const std::string good = ModelToJson(TrainFromDemos(MakeDemos(4, 6, 0.1, "pick it"), {}));
  std::string wrong_version = good;
  wrong_version.replace(wrong_version.find(fmt::format("\"version\": {}", kModelVersion)), 12,
                        "\"version\": 7");
  const std::string e = load_error(wrong_version);
  EXPECT_THAT(e, HasSubstr(file.string()));
  EXPECT_THAT(e,
              HasSubstr(fmt::format("version: is 7, this build reads version {}", kModelVersion)));
  std::string bad_mode = good;
  bad_mode.replace(bad_mode.find("\"mode\": \""), 9, "\"mode\": \"sideways");
  EXPECT_THAT(load_error(bad_mode), HasSubstr("skills[0].steps[0].action.position.mode: unknown"));
  EXPECT_THAT(load_error(""), HasSubstr("not JSON"));
  EXPECT_THROW(LoadModel(fs::path(testing::TempDir()) / "no_such_model.json"), ModelError);
}

TEST(LearnedPolicyTest, RepliesWithTypedErrorsInsteadOfThrowing) {
  auto model = std::make_shared<const LearnedModel>(
      TrainFromDemos(MakeDemos(4, 8, 0.1, "pick up the block"), {}));
  LearnedPolicy policy(model);
  policy.ResetEpisode();
  policy.ResetSkill("xyzzy");
  policy::Observation obs;
  EXPECT_EQ(policy.Act(obs).status, policy::PolicyStatus::kError);
  policy.ResetSkill("pick up the block");
  const policy::PolicyReply r = policy.Act(obs);  // no cameras
  EXPECT_EQ(r.status, policy::PolicyStatus::kError);
  EXPECT_THAT(r.detail, HasSubstr("no cameras"));
}

}  // namespace
}  // namespace decobench::learn
