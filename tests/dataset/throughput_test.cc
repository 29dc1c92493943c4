// Storage cost and write/read throughput of the format for a 4-camera 128x128 episode; the figures
// are printed (RecordProperty + stdout) and only loosely bounded.
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/synthetic.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

TEST(DatasetThroughputTest, FourCameras128x128) {
  const fs::path dir =
      fs::temp_directory_path() / ("decobench_dataset_tp_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const DatasetInfo info = SyntheticInfo("throughput", 4, 128, 128);
  constexpr int kFrames = 50, kEpisodes = 4;
  std::vector<Episode> episodes;
  for (int i = 0; i < kEpisodes; ++i) episodes.push_back(SyntheticEpisode(info, i, kFrames, 5, 60));
  const double raw_per_frame =
      4 * 128 * 128 * (3 + 4 + 4) + (7 + 1 + 1 + 7 + 7 + 2 + 1 + 1 + 60 + 8) * 8.0 + 4 * 128;

  for (int level : {0, 1, 4, 6}) {
    fs::remove_all(dir);
    WriterOptions options;
    options.compression_level = level;
    DatasetWriter writer(dir / fmt::format("level{}", level), info, options);
    auto start = Clock::now();
    for (const Episode& ep : episodes) writer.WriteEpisode(ep);
    const double write_s = Seconds(start);
    start = Clock::now();
    const fs::path merged = writer.Finalize();
    const double merge_s = Seconds(start);
    const double bytes_per_frame =
        static_cast<double>(fs::file_size(merged)) / (kFrames * kEpisodes);
    start = Clock::now();
    DatasetReader reader(merged);
    for (int i : reader.EpisodeIndices()) {
      Episode ep = reader.ReadEpisode(i);
      ASSERT_EQ(ep.frames.size(), static_cast<size_t>(kFrames));
    }
    const double read_s = Seconds(start);
    start = Clock::now();
    for (int i : reader.EpisodeIndices()) reader.ReadEpisode(i, /*with_images=*/false);
    const double read_lowdim_s = Seconds(start);
    const int frames = kFrames * kEpisodes;
    const std::string line = fmt::format(
        "deflate level {}: {:.0f} bytes/frame ({:.1f}% of {:.0f} raw); write {:.0f} frames/s "
        "({:.1f} MB/s raw, fsync on), merge {:.0f} frames/s, read {:.0f} frames/s "
        "({:.1f} MB/s raw), low-dim read {:.0f} frames/s",
        level, bytes_per_frame, 100.0 * bytes_per_frame / raw_per_frame, raw_per_frame,
        frames / write_s, frames * raw_per_frame / write_s / 1e6, frames / merge_s, frames / read_s,
        frames * raw_per_frame / read_s / 1e6, frames / read_lowdim_s);
    std::cout << line << std::endl;
    ::testing::Test::RecordProperty(fmt::format("level{}", level), line);
    if (level == 4) {
      EXPECT_LT(bytes_per_frame, raw_per_frame * 0.5) << "compression is not effective";
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace decobench::dataset
