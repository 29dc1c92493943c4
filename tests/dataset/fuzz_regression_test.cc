// Inputs the dataset-reader fuzz target (fuzz/dataset_reader_fuzzer.cc) found, and the defences
// they led to: every file the writer makes is checksummed (metadata by HDF5's latest format, data
// chunks by Fletcher-32 or zlib's Adler-32), files without metadata checksums are refused before
// HDF5 parses them, and global heaps (never checksummed) are walked first. Each corrupt input
// must end in a clear error naming the file, never in a crash, a hang or a silent read.
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/hdf5_util.h>
#include <decobench/dataset/synthetic.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kCorpus =
    fs::path(DECOBENCH_TEST_DATA_DIR).parent_path().parent_path() / "fuzz/corpus/dataset_reader";

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The message of the error that opening `file` and reading every episode (with images) throws;
// "" when everything reads.
std::string ReadError(const fs::path& file) {
  try {
    const DatasetReader reader(file);
    for (int index : reader.EpisodeIndices()) (void)reader.ReadEpisode(index, true);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

class DatasetFuzzRegressionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("decobench_dataset_fuzz_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A two-episode dataset with images, as the writer makes it.
  fs::path WriteDataset() {
    const DatasetInfo info = SyntheticInfo("stack_blocks", 2, 16, 12);
    DatasetWriter writer(dir_ / "out", info);
    for (int i = 0; i < 2; ++i) writer.WriteEpisode(SyntheticEpisode(info, i, 9, 3));
    return writer.Finalize();
  }

  fs::path dir_;
};

TEST_F(DatasetFuzzRegressionTest, EarliestFormatFilesAreRefusedBeforeHdf5ParsesThem) {
  // Three fuzz findings, all in HDF5's earliest format (superblock 0, no metadata checksums):
  //  * a corrupt attribute name: HDF5 1.10.8 read past a heap buffer (H5MM_xstrdup from
  //    H5Aexists, an AddressSanitizer heap-buffer-overflow inside libhdf5);
  //  * a chunk index claiming 4294967295 bytes for a 128-byte chunk: HDF5 allocated 4 GiB;
  //  * a global heap free-space entry of size 0: HDF5 looped forever.
  for (const char* name : {"regression_attribute_name_heap_overflow.hdf5.seed",
                           "regression_chunk_of_4294967295_bytes.hdf5.seed",
                           "regression_global_heap_free_space_of_size_0.hdf5.seed"}) {
    const fs::path file = kCorpus / name;
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::string error = ReadError(file);
    EXPECT_THAT(error, HasSubstr(file.string()));
    EXPECT_THAT(error, HasSubstr("HDF5 superblock version 0"));
    EXPECT_THAT(error, HasSubstr("h5repack --latest"));
  }
}

TEST_F(DatasetFuzzRegressionTest, WrittenFilesUseTheChecksummedFormatAndReadBack) {
  const fs::path file = WriteDataset();
  EXPECT_EQ(ReadError(file), "");
  const std::string bytes = ReadBytes(file);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_GE(static_cast<std::uint8_t>(bytes[8]), 2) << "superblock version";
  // Every numeric dataset carries Fletcher-32; image chunks (written whole) carry zlib's Adler-32.
  h5::Handle h(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  for (const char* path : {"/data/demo_0/states", "/data/demo_0/obs/tcp_pose",
                           "/data/demo_1/keyframes/action", "/data/demo_0/obs/front_rgb"}) {
    h5::Handle dataset(H5Dopen2(h.get(), path, H5P_DEFAULT));
    ASSERT_TRUE(dataset.valid()) << path;
    h5::Handle dcpl(H5Dget_create_plist(dataset.get()));
    unsigned flags = 0;
    size_t n = 0;
    const bool fletcher = H5Pget_filter_by_id2(dcpl.get(), H5Z_FILTER_FLETCHER32, &flags, &n,
                                               nullptr, 0, nullptr, nullptr) >= 0;
    H5Eclear2(H5E_DEFAULT);
    EXPECT_EQ(fletcher, std::string(path).find("_rgb") == std::string::npos) << path;
  }
}

TEST_F(DatasetFuzzRegressionTest, ACorruptMetadataByteIsAChecksumError) {
  const fs::path file = WriteDataset();
  const std::string bytes = ReadBytes(file);
  // Object headers of format 2 start with "OHDR"; corrupt one byte in each one in turn.
  int headers = 0;
  for (std::size_t at = bytes.find("OHDR"); at != std::string::npos;
       at = bytes.find("OHDR", at + 4)) {
    std::string corrupt = bytes;
    corrupt[at + 8] = static_cast<char>(corrupt[at + 8] ^ 0x5a);
    const fs::path bad = dir_ / fmt::format("ohdr_{}.hdf5", at);
    WriteBytes(bad, corrupt);
    const std::string error = ReadError(bad);
    EXPECT_THAT(error, HasSubstr(bad.string())) << "object header at byte " << at;
    EXPECT_THAT(error, HasSubstr("checksum")) << "object header at byte " << at;
    ++headers;
  }
  EXPECT_GE(headers, 10);
}

TEST_F(DatasetFuzzRegressionTest, ACorruptDataByteIsAFletcher32Error) {
  const fs::path file = WriteDataset();
  haddr_t address = 0;
  {
    h5::Handle h(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    h5::Handle dataset(H5Dopen2(h.get(), "/data/demo_1/obs/tcp_pose", H5P_DEFAULT));
    ASSERT_TRUE(dataset.valid());
    const hsize_t origin[2] = {0, 0};
    unsigned mask = 0;
    hsize_t size = 0;
    ASSERT_GE(H5Dget_chunk_info_by_coord(dataset.get(), origin, &mask, &address, &size), 0);
    ASSERT_GT(size, 8u);
  }
  std::string bytes = ReadBytes(file);
  ASSERT_LT(address + 4, bytes.size());
  bytes[address + 3] = static_cast<char>(bytes[address + 3] ^ 0x01);  // one bit of a pose
  WriteBytes(file, bytes);
  const DatasetReader reader(file);
  EXPECT_NO_THROW((void)reader.ReadEpisode(0, false));  // the other episode is intact
  try {
    (void)reader.ReadEpisode(1, false);
    FAIL() << "the corrupt pose was read";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
    EXPECT_THAT(e.what(), HasSubstr("/data/demo_1/obs/tcp_pose"));
    EXPECT_THAT(e.what(), HasSubstr("Fletcher32"));
  }
}

TEST_F(DatasetFuzzRegressionTest, GlobalHeapWithAnEmptyFreeSpaceEntryIsRefusedBeforeHdf5Loops) {
  // The global heap (where variable-length string attributes live) has no checksum in any HDF5
  // format. A free-space entry of size 0 made HDF5 1.10.8 loop forever reading the first string
  // attribute (`decompose` on such a file did not end in 5 minutes).
  const fs::path file = WriteDataset();
  std::string bytes = ReadBytes(file);
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<std::uint8_t>(bytes[at + i]);
    return v;
  };
  const std::size_t heap = bytes.find("GCOL");
  ASSERT_NE(heap, std::string::npos);
  const std::size_t end = heap + u64(heap + 8);
  std::size_t object = heap + 16;  // objects: 2-byte index, 6 bytes, 8-byte size, data to 8 bytes
  while (object + 16 <= end && (bytes[object] != 0 || bytes[object + 1] != 0)) {
    object += 16 + (u64(object + 8) + 7) / 8 * 8;
  }
  ASSERT_LT(object + 16, end) << "no free-space entry in the collection";
  for (int i = 0; i < 8; ++i) bytes[object + 8 + i] = 0;
  WriteBytes(file, bytes);
  EXPECT_THAT(ReadError(file),
              HasSubstr(fmt::format("{}: corrupt file: global heap collection at byte {}: object "
                                    "0 at byte {} has size 0",
                                    file.string(), heap, object)));
}

}  // namespace
}  // namespace decobench::dataset
