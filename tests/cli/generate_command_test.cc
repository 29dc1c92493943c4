// `decobench generate` with worker processes: the same episodes whatever the number of workers,
// a crashed worker reported (its finished episodes kept), and compression while recording giving
// the same dataset as compression in the writer.
#include <decobench/cli/generate_command.h>
#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/demo/generator.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_run.h"
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace decobench::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using decobench::test::CliRun;
using decobench::test::Decobench;

using decobench::test::FreshDir;

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Low-dimensional episodes are enough to see the simulation, and fast.
const char* kArgs = "generate --task open_drawer --images none --seed 5 ";

TEST(GenerateWorkersTest, EpisodesAreIdenticalWhateverTheNumberOfWorkers) {
  const fs::path one = FreshDir("one"), two = FreshDir("two");
  CliRun a = Decobench(std::string(kArgs) + "--episodes 3 --workers 1 --out " + one.string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  CliRun b = Decobench(std::string(kArgs) + "--episodes 3 --workers 2 --out " + two.string());
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_THAT(b.output, HasSubstr("2 workers"));

  dataset::DatasetReader ra(one / "open_drawer.hdf5"), rb(two / "open_drawer.hdf5");
  ASSERT_EQ(ra.EpisodeIndices(), (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(rb.EpisodeIndices(), ra.EpisodeIndices());
  EXPECT_EQ(dataset::LayoutDifference(ra.info(), rb.info()), "");
  for (int k : ra.EpisodeIndices()) {
    const dataset::Episode ea = ra.ReadEpisode(k), eb = rb.ReadEpisode(k);
    ASSERT_FALSE(ea.frames.empty());
    EXPECT_TRUE(ea == eb) << "episode " << k << " differs between 1 and 2 workers";
  }
  // The recorded command line leaves --workers out (the output folders differ here).
  EXPECT_THAT(rb.info().created_by, Not(HasSubstr("workers")));
  EXPECT_THAT(rb.info().created_by, HasSubstr("--episodes 3"));
}

TEST(GenerateWorkersTest, CrashedWorkerIsNamedAndItsFinishedEpisodesKept) {
  const fs::path dir = FreshDir("crash");
  // Worker 0 makes episodes 0 and 2 and dies right after committing 0; worker 1 makes 1 and 3.
  CliRun r = Decobench(std::string(kArgs) + "--episodes 4 --workers 2 --out " + dir.string(),
                       "DECOBENCH_GENERATE_CRASH_AFTER=0");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("worker 0 of 2"));
  EXPECT_THAT(r.output, HasSubstr("killed by signal 9"));
  EXPECT_THAT(r.output, HasSubstr("episodes not made: 2"));
  {
    dataset::DatasetReader reader(dir / "open_drawer.hdf5");
    EXPECT_EQ(reader.EpisodeIndices(), (std::vector<int>{0, 1, 3}));
  }
  // Re-running the same command makes only the missing episode.
  CliRun again = Decobench(std::string(kArgs) + "--episodes 4 --workers 2 --out " + dir.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("(1 generated now, 3 resumed, 0 failed)"));
  EXPECT_EQ(dataset::DatasetReader(dir / "open_drawer.hdf5").EpisodeIndices(),
            (std::vector<int>{0, 1, 2, 3}));
}

TEST(GenerateWorkersTest, NegativeWorkerCountIsRefused) {
  CliRun r = Decobench(std::string(kArgs) + "--workers -2 --out " + FreshDir("neg").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--workers"));
}

TEST(GenerateEncodingTest, CompressingWhileRecordingWritesTheSameDataset) {
  auto registry = task::TaskRegistry::Load(kTaskDir);
  const task::TaskSpec& spec = registry.Get("open_drawer");
  demo::GeneratorOptions raw;
  raw.recorder.cameras = render::RlbenchCameras(32, 24);
  raw.recorder.images = demo::ImageMode::kKeyframes;
  demo::GeneratorOptions encoded = raw;
  encoded.recorder.compression_level = dataset::kDefaultCompressionLevel;
  dataset::Episode a, b;
  demo::DemoGenerator ga(registry, spec, raw), gb(registry, spec, encoded);
  ASSERT_TRUE(ga.Run(1, 3, &a).success);
  ASSERT_TRUE(gb.Run(1, 3, &b).success);
  ASSERT_FALSE(b.frames.front().cameras.empty());
  EXPECT_TRUE(b.frames.front().cameras[0].encoded.has_value());
  EXPECT_TRUE(b.frames.front().cameras[0].rgb.empty());
  EXPECT_EQ(ga.Info("test"), demo::DescribeDataset(spec, raw, "test"));

  const fs::path dir = FreshDir("encoding");
  fs::create_directories(dir);
  dataset::WriteEpisodeFile(dir / "raw.hdf5", ga.Info("test"), a);
  dataset::WriteEpisodeFile(dir / "encoded.hdf5", gb.Info("test"), b);
  EXPECT_TRUE(ReadBytes(dir / "raw.hdf5") == ReadBytes(dir / "encoded.hdf5"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace decobench::cli
