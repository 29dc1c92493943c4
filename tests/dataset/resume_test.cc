// Atomic commits and resumption of DatasetWriter after interruptions (including SIGKILL).
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/synthetic.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace decobench::dataset {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class DatasetResumeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("decobench_dataset_resume_" + std::string(test->name()) +
                                        "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    info_ = SyntheticInfo("open_drawer", 2, 24, 16);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Episode Make(int index, int frames = 8) const {
    return SyntheticEpisode(info_, index, frames, 2);
  }

  // Checks that `path` holds exactly episodes `indices`, each equal to Make(i, frames).
  void ExpectDataset(const fs::path& path, const std::set<int>& indices, int frames = 8) {
    DatasetReader reader(path);
    EXPECT_EQ(std::set<int>(reader.EpisodeIndices().begin(), reader.EpisodeIndices().end()),
              indices);
    std::int64_t total = 0;
    for (int i : indices) {
      EXPECT_TRUE(reader.ReadEpisode(i) == Make(i, frames)) << "episode " << i;
      total += frames;
    }
    EXPECT_EQ(reader.TotalFrames(), total);
  }

  std::vector<std::string> Listing(const fs::path& dir) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

  std::vector<std::string> TempFiles(const fs::path& dir) const {
    std::vector<std::string> names;
    for (const auto& name : Listing(dir)) {
      if (fs::path(name).extension() == ".tmp") names.push_back(name);
    }
    return names;
  }

  fs::path dir_;
  DatasetInfo info_;
};

TEST_F(DatasetResumeTest, RerunSkipsFinishedEpisodesAfterAnInterruption) {
  {
    DatasetWriter writer(dir_, info_);
    for (int i = 0; i < 5; ++i) writer.WriteEpisode(Make(i));
    EXPECT_EQ(writer.FinishedEpisodes(), (std::set<int>{0, 1, 2, 3, 4}));
  }  // "interrupted" before Finalize
  // Debris of a crash: half-written temporary files, and a truncated file under a final name
  // (impossible for this writer with durable = true, but it must not be trusted).
  const fs::path staging = dir_ / "open_drawer";
  std::ofstream(staging / "demo_5.hdf5.tmp") << "half an episode";
  std::ofstream(dir_ / "open_drawer.hdf5.4242-0.tmp") << "half a merged file";
  std::ofstream(dir_ / "open_drawer.hdf5.extra.tmp") << "not ours";
  {
    std::ifstream in(staging / "demo_2.hdf5", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(staging / "demo_6.hdf5", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }

  DatasetWriter writer(dir_, info_);
  EXPECT_EQ(writer.FinishedEpisodes(), (std::set<int>{0, 1, 2, 3, 4}));
  EXPECT_FALSE(fs::exists(staging / "demo_5.hdf5.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "open_drawer.hdf5.4242-0.tmp"));
  EXPECT_TRUE(fs::exists(dir_ / "open_drawer.hdf5.extra.tmp"));
  fs::remove(dir_ / "open_drawer.hdf5.extra.tmp");
  EXPECT_TRUE(fs::exists(staging / "demo_6.hdf5.corrupt"));  // set aside, not deleted
  std::vector<int> written;
  for (int i = 0; i < 8; ++i) {
    if (writer.IsFinished(i)) continue;
    writer.WriteEpisode(Make(i));
    written.push_back(i);
  }
  EXPECT_EQ(written, (std::vector<int>{5, 6, 7}));
  const fs::path merged = writer.Finalize();
  ExpectDataset(merged, {0, 1, 2, 3, 4, 5, 6, 7});
  EXPECT_EQ(Listing(dir_), (std::vector<std::string>{"open_drawer", "open_drawer.hdf5"}));
}

TEST_F(DatasetResumeTest, FileIsNeverVisibleUnderItsFinalNameBeforeItIsComplete) {
  int commits = 0;
  WriterOptions options;
  options.before_commit = [&](const fs::path& tmp, const fs::path& final_path) {
    ++commits;
    // The complete file exists only under the temporary name.
    EXPECT_TRUE(fs::exists(tmp));
    EXPECT_EQ(tmp.string().rfind(final_path.string() + ".", 0), 0u) << tmp;
    EXPECT_EQ(tmp.extension(), ".tmp");
    if (final_path.filename() == "demo_1.hdf5") {
      EXPECT_FALSE(fs::exists(final_path));
      EXPECT_NO_THROW(DatasetReader(tmp).ReadEpisode(1));
    }
    if (final_path.filename() == "open_drawer.hdf5" && commits == 3) {
      EXPECT_FALSE(fs::exists(final_path));
    }
    if (final_path.filename() == "open_drawer.hdf5" && commits == 5) {
      // Rebuilding the merged file: the previous version stays intact and readable meanwhile.
      ExpectDataset(final_path, {0, 1});
      ExpectDataset(tmp, {0, 1, 2});
    }
  };
  DatasetWriter writer(dir_, info_, options);
  writer.WriteEpisode(Make(0));
  writer.WriteEpisode(Make(1));
  writer.Finalize();
  writer.WriteEpisode(Make(2));
  writer.Finalize();
  EXPECT_EQ(commits, 5);
  ExpectDataset(writer.path(), {0, 1, 2});
}

TEST_F(DatasetResumeTest, ExceptionBeforeTheRenameLeavesNoEpisode) {
  {
    WriterOptions options;
    options.before_commit = [](const fs::path&, const fs::path& final_path) {
      if (final_path.filename() == "demo_3.hdf5") throw std::runtime_error("simulated crash");
    };
    DatasetWriter writer(dir_, info_, options);
    for (int i = 0; i < 3; ++i) writer.WriteEpisode(Make(i));
    EXPECT_THROW(writer.WriteEpisode(Make(3)), std::runtime_error);
    EXPECT_FALSE(writer.IsFinished(3));
    EXPECT_FALSE(fs::exists(writer.EpisodePath(3)));
    EXPECT_EQ(TempFiles(writer.staging_dir()).size(), 1u);
  }
  DatasetWriter writer(dir_, info_);
  EXPECT_EQ(writer.FinishedEpisodes(), (std::set<int>{0, 1, 2}));
  EXPECT_TRUE(TempFiles(writer.staging_dir()).empty());
}

TEST_F(DatasetResumeTest, SurvivesSigkillAtRandomMoments) {
  // Larger images so that an episode takes a while to write.
  info_ = SyntheticInfo("open_drawer", 4, 128, 128);
  constexpr int kEpisodes = 12;
  std::vector<Episode> episodes;
  for (int i = 0; i < kEpisodes; ++i) episodes.push_back(SyntheticEpisode(info_, i, 3, 2));
  size_t finished_before = 0;
  // Six kills, more (with longer delays) on a slow machine until some episode got through.
  for (int round = 0; round < 6 || (finished_before == 0 && round < 12); ++round) {
    pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        DatasetWriter writer(dir_, info_);
        for (const Episode& ep : episodes) {
          if (!writer.IsFinished(ep.index)) writer.WriteEpisode(ep);
        }
        writer.Finalize();
      } catch (...) {
        _exit(2);
      }
      _exit(0);
    }
    // An episode takes ~20-50 ms to write: the kills land at many different moments.
    std::this_thread::sleep_for(std::chrono::milliseconds(15 + 45 * round));
    kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0))
        << "the child failed on its own, status " << status;

    // Whatever was finished is complete and correct; nothing is half-visible.
    DatasetWriter writer(dir_, info_);
    for (int i : writer.FinishedEpisodes()) {
      DatasetReader reader(writer.EpisodePath(i));
      EXPECT_TRUE(reader.ReadEpisode(i) == episodes[i]) << "round " << round << " episode " << i;
    }
    for (const auto& name : Listing(writer.staging_dir())) {
      EXPECT_THAT(name, ::testing::Not(HasSubstr(".corrupt"))) << "round " << round;
    }
    if (fs::exists(writer.path())) {
      EXPECT_NO_THROW(DatasetReader(writer.path()).NumEpisodes());
    }
    // Each run resumes where the previous one was killed.
    EXPECT_GE(writer.FinishedEpisodes().size(), finished_before) << "round " << round;
    finished_before = writer.FinishedEpisodes().size();
    std::cout << "after kill " << round << ": " << finished_before << " episodes finished"
              << (fs::exists(writer.path()) ? ", merged file present" : "") << std::endl;
  }
  EXPECT_GT(finished_before, 0u);
  DatasetWriter writer(dir_, info_);
  int written = 0;
  for (const Episode& ep : episodes) {
    if (!writer.IsFinished(ep.index)) {
      writer.WriteEpisode(ep);
      ++written;
    }
  }
  EXPECT_EQ(written, kEpisodes - static_cast<int>(finished_before));
  DatasetReader reader(writer.Finalize());
  ASSERT_EQ(reader.NumEpisodes(), kEpisodes);
  for (const Episode& ep : episodes) EXPECT_TRUE(reader.ReadEpisode(ep.index) == ep);
}

TEST_F(DatasetResumeTest, MergedFileRemembersEpisodesAfterStagingFilesAreRemoved) {
  {
    DatasetWriter writer(dir_, info_);
    for (int i = 0; i < 3; ++i) writer.WriteEpisode(Make(i));
    writer.Finalize(/*remove_episode_files=*/true);
    EXPECT_FALSE(fs::exists(writer.EpisodePath(0)));
    EXPECT_EQ(writer.FinishedEpisodes(), (std::set<int>{0, 1, 2}));
  }
  DatasetWriter writer(dir_, info_);
  EXPECT_EQ(writer.FinishedEpisodes(), (std::set<int>{0, 1, 2}));
  writer.WriteEpisode(Make(4));
  writer.WriteEpisode(Make(1));  // a re-recorded episode replaces the merged one
  writer.Finalize();
  ExpectDataset(writer.path(), {0, 1, 2, 4});
}

TEST_F(DatasetResumeTest, ResumingWithADifferentLayoutIsRefused) {
  {
    DatasetWriter writer(dir_, info_);
    writer.WriteEpisode(Make(0));
  }
  DatasetInfo other = info_;
  other.cameras[1].width = 32;
  std::string msg;
  try {
    DatasetWriter writer(dir_, other);
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  EXPECT_THAT(msg, HasSubstr("demo_0.hdf5: was written with a different layout"));
  EXPECT_THAT(msg, HasSubstr("left_shoulder"));
  // created_by (the command line) may differ between runs.
  DatasetInfo rerun = info_;
  rerun.created_by += " --resume";
  EXPECT_NO_THROW(DatasetWriter(dir_, rerun));
}

TEST_F(DatasetResumeTest, ConcurrentWritersShareATaskAndFinalizeWaitsForThem) {
  DatasetWriter first(dir_, info_);
  first.WriteEpisode(Make(0));
  {
    // A second writer (another worker) while the first is alive: it must not delete the first
    // writer's temporary files, and both commit episodes of their own.
    std::ofstream(first.staging_dir() / "demo_9.hdf5.123-0.tmp") << "in progress elsewhere";
    DatasetWriter second(dir_, info_);
    EXPECT_TRUE(fs::exists(first.staging_dir() / "demo_9.hdf5.123-0.tmp"));
    EXPECT_EQ(second.FinishedEpisodes(), std::set<int>{0});
    second.WriteEpisode(Make(1));
    first.WriteEpisode(Make(2));
    std::string msg;
    try {
      first.Finalize();
    } catch (const std::runtime_error& e) {
      msg = e.what();
    }
    EXPECT_THAT(msg, HasSubstr("another writer of task 'open_drawer' is still running"));
    EXPECT_FALSE(fs::exists(first.path()));
    EXPECT_EQ(first.FinishedEpisodes(), (std::set<int>{0, 2}));
    first.Refresh();
    EXPECT_EQ(first.FinishedEpisodes(), (std::set<int>{0, 1, 2}));
  }
  // The first writer still works after the failed Finalize, and now it is alone.
  first.WriteEpisode(Make(3));
  first.Finalize();
  ExpectDataset(first.path(), {0, 1, 2, 3});
  // A writer of another task in the same folder is independent.
  DatasetWriter other_task(dir_, SyntheticInfo("close_drawer", 1, 8, 8));
  DatasetReader empty(other_task.Finalize());
  EXPECT_EQ(empty.NumEpisodes(), 0);
  EXPECT_EQ(empty.TotalFrames(), 0);
}

}  // namespace
}  // namespace decobench::dataset
