// Inputs the dataset-reader fuzz target (fuzz/dataset_reader_fuzzer.cc) found, fed to the
// reader: each must end in a clear error naming the file and the HDF5 path.
#include <decobench/dataset/dataset_reader.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus =
    fs::path(DECOBENCH_TEST_DATA_DIR).parent_path().parent_path() / "fuzz/corpus/dataset_reader";

TEST(DatasetFuzzRegressionTest, ChunkClaimingFourGigabytesIsRefusedBeforeHdf5AllocatesIt) {
  // A one-episode keyframe dataset whose chunk index says that a 128-byte depth chunk of
  // left_shoulder_depth holds 4294967295 bytes. HDF5 allocated the 4 GiB before noticing that
  // they lie past the end of the 161 KB file (11 s under AddressSanitizer: a fuzz timeout).
  const fs::path file = kCorpus / "regression_chunk_of_4294967295_bytes.hdf5.seed";
  ASSERT_TRUE(fs::exists(file)) << file;
  const DatasetReader reader(file);
  ASSERT_EQ(reader.NumEpisodes(), 1);
  // The fuzzer's mutation also left a NaN in the recorded states, which the checks on read
  // (docs/dataset.md) refuse first; either refusal is a clean error, never the 4 GiB allocation.
  for (bool images : {true, false}) {
    try {
      (void)reader.ReadEpisode(0, images);
      FAIL() << "the corrupt episode was read (images: " << images << ")";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr(file.string()));
      EXPECT_THAT(e.what(), testing::AnyOf(testing::HasSubstr("corrupt file: a chunk at [6, 0, 0] "
                                                              "claims 4294967295 bytes"),
                                           testing::HasSubstr("every value must be finite")));
    }
  }
}

TEST(DatasetFuzzRegressionTest, GlobalHeapWithAnEmptyFreeSpaceEntryIsRefusedBeforeHdf5Loops) {
  // The same dataset with the size of the global heap's free-space entry (which holds the
  // variable-length string attributes) set to 0: HDF5 1.10.8 looped forever reading the first
  // string attribute (`decompose` on it did not end in 5 minutes).
  const fs::path file = kCorpus / "regression_global_heap_free_space_of_size_0.hdf5.seed";
  ASSERT_TRUE(fs::exists(file)) << file;
  try {
    const DatasetReader reader(file);
    FAIL() << "the corrupt global heap was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr(file.string()));
    EXPECT_THAT(e.what(), testing::HasSubstr("corrupt file: global heap collection at byte 2048: "
                                             "object 0 at byte 18560 has size 0"));
  }
}

}  // namespace
}  // namespace decobench::dataset
