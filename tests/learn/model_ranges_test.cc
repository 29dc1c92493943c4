// A learned-model file whose numbers are outside their physical range is refused when it is
// loaded, naming the field and the range (docs/learned_policy.md, "Model file ranges").
#include <decobench/learn/model.h>
#include <decobench/learn/trainer.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace decobench::learn {
namespace {

using ::testing::HasSubstr;

Segment Box(int id, const Eigen::Vector3d& c, const Eigen::Vector3d& rgb,
            const Eigen::Vector3d& extent) {
  Segment s;
  s.geom_id = id;
  s.centroid = c;
  s.rgb = rgb;
  s.extent = extent;
  s.yaw_period = M_PI / 2;
  s.count = 200;
  return s;
}

// A valid model: a few demonstrations of picking a block, trained.
nlohmann::json ValidModel() {
  std::vector<Demo> demos;
  for (int i = 0; i < 4; ++i) {
    Demo d;
    d.dataset = "pick_block";
    d.variation_name = "only";
    d.instruction = "pick up the block";
    d.episode = i;
    const Eigen::Vector3d block(0.38 + 0.02 * i, -0.03 + 0.02 * i, 0.77);
    d.start.segments = {Box(1, {0.4, 0, 0.75}, {0.5, 0.5, 0.5}, {1.0, 0.8, 0.01}),
                        Box(7, block, {0.85, 0.15, 0.15}, {0.032, 0.032, 0.032})};
    Pose start;
    start.position = {0.3, 0, 1.2};
    start.orientation = Eigen::Quaterniond(0, 1, 0, 0);
    d.start.tcp = start;
    const Eigen::Vector3d poses[] = {block + Eigen::Vector3d(0, 0, 0.08), block,
                                     block + Eigen::Vector3d(0, 0, 0.15)};
    const bool open[] = {true, false, false};
    for (int k = 0; k < 3; ++k) {
      DemoKeyframe kf;
      kf.pose = start;
      kf.pose.position = poses[k];
      kf.gripper_open = open[k];
      kf.after.segments = d.start.segments;
      kf.after.tcp = kf.pose;
      kf.after.gripper_open = open[k];
      d.keyframes.push_back(kf);
    }
    demos.push_back(d);
  }
  return nlohmann::json::parse(ModelToJson(TrainFromDemos(demos, {})));
}

TEST(ModelRangesTest, EveryOutOfRangeNumberIsRefusedNamingItsField) {
  const nlohmann::json valid = ValidModel();
  ASSERT_NO_THROW(ParseModel(valid.dump(), "model.json"));
  const nlohmann::json::json_pointer step("/skills/0/steps/0");
  struct Case {
    std::string pointer;  // below the first step
    double value;
    std::string field, range;
  };
  const Case cases[] = {
      {"/action/position/offset/0", 1e308, "action.position.offset", "-5 to 5 m"},
      {"/action/position/offset/2", -7.0, "action.position.offset", "-5 to 5 m"},
      {"/goal/position/error_m", -1.0, "goal.position.error_m", "0 to 5 m"},
      {"/action/position/yaw_center", 100.0, "action.position.yaw_center", "rad"},
      {"/action/rotation/error_rad", 1e9, "action.rotation.error_rad", "rad"},
      {"/gripper_open_vote", 2.0, "gripper_open_vote", "0 to 1"},
      {"/ignore_collisions_vote", -0.5, "ignore_collisions_vote", "0 to 1"},
      {"/action/key_mean/1", 1e12, "action.key_mean", "-5 to 5 m"},
  };
  for (const Case& c : cases) {
    nlohmann::json bad = valid;
    const nlohmann::json::json_pointer where(step.to_string() + c.pointer);
    ASSERT_TRUE(bad.contains(where)) << c.pointer;
    bad[where] = c.value;
    try {
      ParseModel(bad.dump(), "model.json");
      FAIL() << c.pointer << " = " << c.value << " was accepted";
    } catch (const ModelError& e) {
      EXPECT_THAT(e.what(), HasSubstr("model.json: skills[0].steps[0]." + c.field)) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("outside the allowed range")) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(c.range)) << e.what();
    }
  }
}

}  // namespace
}  // namespace decobench::learn
