// Goal-pose statistics and the instruction-library file: round trip and strict reading.
#include <decobench/decompose/instruction_library.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace decobench::decompose {
namespace {

using ::testing::HasSubstr;

Pose At(double x, double y, double z, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return {Eigen::Vector3d(x, y, z), q};
}

TEST(PoseStatsTest, MeanAndPopulationStd) {
  const PoseStats s = ComputePoseStats({At(0, 0, 1), At(2, 0, 1), At(1, 3, 1), At(1, -3, 1)});
  EXPECT_EQ(s.count, 4);
  EXPECT_NEAR(s.position_mean.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.position_mean.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.position_std.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.position_std.y(), std::sqrt(4.5), 1e-12);
  EXPECT_NEAR(s.position_std.z(), 0.0, 1e-12);
  EXPECT_NEAR(s.orientation_std_deg, 0.0, 1e-9);
}

TEST(PoseStatsTest, MeanOrientationOfASpreadIsTheMiddle) {
  const auto yaw = [](double deg) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
  };
  // The sign of a quaternion does not matter.
  const Eigen::Quaterniond flipped(-yaw(10).coeffs());
  const PoseStats s = ComputePoseStats({At(0, 0, 0, yaw(-10)), At(0, 0, 0, flipped)});
  EXPECT_NEAR(AngleBetween(s.orientation_mean, Eigen::Quaterniond::Identity()), 0.0, 1e-9);
  EXPECT_NEAR(s.orientation_std_deg, 10.0, 1e-6);
}

TEST(PoseStatsTest, GripperSymmetryAboutTheApproachAxis) {
  // A top-down grasp and the same grasp from the other side (half a turn about the TCP's z).
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond other =
      down * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  const PoseStats plain = ComputePoseStats({At(0, 0, 0, down), At(0, 0, 0, other)});
  EXPECT_GT(plain.orientation_std_deg, 80.0);
  const PoseStats symmetric = ComputePoseStats({At(0, 0, 0, down), At(0, 0, 0, other)}, true);
  EXPECT_NEAR(symmetric.orientation_std_deg, 0.0, 1e-6);
  EXPECT_NEAR(AngleBetween(symmetric.orientation_mean, down), 0.0, 1e-6);
}

TEST(PoseStatsTest, EmptyHasCountZero) { EXPECT_EQ(ComputePoseStats({}).count, 0); }

InstructionLibraryFile Sample() {
  InstructionLibraryFile lib;
  lib.granularity = "half";
  lib.created_by = "test";
  LibraryEntry e;
  e.id = "open_drawer_half1";
  e.atomic_task = "open_drawer";
  e.half = 0;
  e.cycles = 1;
  e.episodes = 2;
  e.dataset = "open_drawer_half1.hdf5";
  e.goal_frame = "drawer_{o}_handle_site";
  e.goal_frame_kind = "site";
  e.goal_in_frame = ComputePoseStats({At(0, 0, 0.1), At(0, 0, 0.2)});
  e.goal_in_base = e.goal_in_frame;
  e.sources = {{"put_item_in_drawer", 2}};
  LibraryVariation v;
  v.name = "top";
  v.fields = {{"o", "top"}};
  v.instructions = {"grasp the top drawer handle"};
  v.full_instructions = {"open the top drawer"};
  v.half_instructions = {"grasp the top drawer handle", "pull the top drawer open"};
  v.goal_frame = "drawer_top_handle_site";
  v.episodes = 2;
  v.goal_in_frame = e.goal_in_frame;
  v.goal_in_base = e.goal_in_frame;
  e.variations = {v};
  lib.tasks[e.id] = e;
  return lib;
}

TEST(InstructionLibraryTest, RoundTripsThroughAFile) {
  const auto path = std::filesystem::path(testing::TempDir()) / "library_test" / "instruction_library.json";
  WriteInstructionLibrary(path, Sample());
  const InstructionLibraryFile back = ReadInstructionLibrary(path);
  EXPECT_EQ(ToJson(back), ToJson(Sample()));
  const LibraryEntry& e = back.tasks.at("open_drawer_half1");
  EXPECT_EQ(e.half, 0);
  EXPECT_EQ(e.variations.at(0).fields.at("o"), "top");
  EXPECT_NEAR(e.goal_in_frame.position_mean.z(), 0.15, 1e-12);
  EXPECT_EQ(ToJson(Sample())["tasks"]["open_drawer_half1"]["half"], 1);  // 1 = closing half in the file
}

TEST(InstructionLibraryTest, StrictReadingNamesTheKey) {
  nlohmann::json j = ToJson(Sample());
  j["tasks"]["open_drawer_half1"].erase("cycles");
  try {
    FromJson(j, "lib.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("lib.json.tasks.open_drawer_half1"));
    EXPECT_THAT(e.what(), HasSubstr("cycles"));
  }
  nlohmann::json wrong = ToJson(Sample());
  wrong["format"] = "something-else";
  EXPECT_THROW(FromJson(wrong, "lib.json"), std::invalid_argument);
  nlohmann::json bad_type = ToJson(Sample());
  bad_type["tasks"]["open_drawer_half1"]["episodes"] = "many";
  try {
    FromJson(bad_type, "lib.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("episodes"));
  }
}

TEST(InstructionLibraryTest, UnreadableFilesNameThePath) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "library_test_bad";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "broken.json") << "{ not json";
  try {
    ReadInstructionLibrary(dir / "broken.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.json"));
    EXPECT_THAT(e.what(), HasSubstr("not valid JSON"));
  }
  EXPECT_THROW(ReadInstructionLibrary(dir / "missing.json"), std::runtime_error);
}

}  // namespace
}  // namespace decobench::decompose
