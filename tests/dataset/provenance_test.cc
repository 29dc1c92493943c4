// Datasets carry the configuration that produced them, and a resume continues only that one;
// the reader refuses numbers that no learner or replay should see (docs/dataset.md).
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/synthetic.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("decobench_dataset_provenance_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

DatasetInfo InfoWith(const std::string& provenance) {
  DatasetInfo info = SyntheticInfo("open_drawer", 1, 16, 12);
  info.provenance = provenance;
  return info;
}

TEST(DatasetProvenanceTest, AResumeContinuesOnlyTheSameConfiguration) {
  const fs::path dir = FreshDir("resume");
  const std::string seed0 = R"({"seed": 0, "rate": 20, "code": "sources abc"})";
  {
    DatasetWriter writer(dir, InfoWith(seed0));
    writer.WriteEpisode(SyntheticEpisode(writer.info(), 0, 6, 2));
    writer.Finalize();
  }
  EXPECT_EQ(DatasetReader(dir / "open_drawer.hdf5").info().provenance, seed0);
  struct Case {
    std::string provenance, message;
  };
  const Case cases[] = {
      {R"({"seed": 1, "rate": 20, "code": "sources abc"})",
       "'seed' differs: the existing data has 0, this run has 1"},
      {R"({"seed": 0, "rate": 10, "code": "sources abc"})",
       "'rate' differs: the existing data has 20, this run has 10"},
      {R"({"seed": 0, "rate": 20, "code": "sources def"})",
       "'code' differs: the existing data has 'sources abc', this run has 'sources def'"},
      {"", "carry a provenance, this writer none"},
  };
  for (const Case& c : cases) {
    try {
      DatasetWriter writer(dir, InfoWith(c.provenance));
      FAIL() << "resumed with " << c.provenance;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message)) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("another output folder"));
    }
  }
  DatasetWriter same(dir, InfoWith(seed0));
  EXPECT_TRUE(same.IsFinished(0));
}

TEST(DatasetProvenanceTest, AnOlderDatasetWithoutProvenanceIsNotResumed) {
  const fs::path dir = FreshDir("old");
  {
    DatasetWriter writer(dir, InfoWith(""));
    writer.WriteEpisode(SyntheticEpisode(writer.info(), 0, 6, 2));
  }
  try {
    DatasetWriter writer(dir, InfoWith(R"({"seed": 0})"));
    FAIL() << "resumed an older dataset";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("without provenance"));
  }
}

// Overwrites entry `index` of the float dataset `path` in `file` with `value`.
void Poke(const fs::path& file, const std::string& path, size_t index, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  ASSERT_GE(d, 0) << path;
  const hid_t space = H5Dget_space(d);
  std::vector<double> values(H5Sget_simple_extent_npoints(space));
  ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  values.at(index) = value;
  ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

TEST(DatasetChecksOnReadTest, EveryBadNumberIsRefusedNamingTheDataset) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string dataset;
    size_t index;
    double value;
    std::string message;
  };
  const Case cases[] = {
      {"/data/demo_0/states", 3, nan, "/data/demo_0/states: row 0 entry 3 is nan"},
      {"/data/demo_0/obs/tcp_pose", 9, nan, "/data/demo_0/obs/tcp_pose: row 1 entry 2"},
      {"/data/demo_0/obs/joint_positions", 0, INFINITY, "joint_positions: row 0 entry 0 is inf"},
      {"/data/demo_0/obs/time", 2, nan, "/data/demo_0/obs/time: row 2"},
      {"/data/demo_0/actions", 8, 1e308, "/data/demo_0/actions: row 1 entry 0 is 1e+308, but"},
      {"/data/demo_0/actions", 15, nan, "/data/demo_0/actions: row 1 entry 7 is nan"},
      {"/data/demo_0/keyframes/action", 7, 0.5, "gripper (entry 7) is 0.5, not 0 or 1"},
      {"/data/demo_0/keyframes/action", 7, 3.0, "gripper (entry 7) is 3, not 0 or 1"},
      {"/data/demo_0/keyframes/action", 3, 5.0, "the quaternion (entries 3-6) has norm"},
      {"/data/demo_0/keyframes/action", 0, nan, "/data/demo_0/keyframes/action: row 0"},
  };
  const fs::path dir = FreshDir("checks");
  const DatasetInfo info = SyntheticInfo("open_drawer", 0, 16, 12);
  const Episode episode = SyntheticEpisode(info, 0, 6, 2);
  for (const Case& c : cases) {
    const fs::path file = dir / "demo.hdf5";
    fs::remove(file);
    WriteEpisodeFile(file, info, episode);
    ASSERT_NO_THROW(DatasetReader(file).ReadEpisode(0));
    Poke(file, c.dataset, c.index, c.value);
    try {
      DatasetReader(file).ReadEpisode(0);
      FAIL() << c.dataset << "[" << c.index << "] = " << c.value << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message)) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("demo.hdf5"));
    }
  }
}

}  // namespace
}  // namespace decobench::dataset
