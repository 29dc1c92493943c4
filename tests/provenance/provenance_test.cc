// Content hashes, configuration differences and the output-folder lock.
#include <decobench/provenance/output_lock.h>
#include <decobench/provenance/provenance.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

namespace decobench::provenance {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("decobench_provenance_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ProvenanceTest, Sha256MatchesTheStandardVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const fs::path file = FreshDir("sha") / "f.txt";
  std::ofstream(file) << "abc";
  EXPECT_EQ(FileSha256(file),
            "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_THROW(FileSha256(file.parent_path() / "missing"), std::runtime_error);
}

TEST(ProvenanceTest, CodeVersionIsBakedIn) {
  EXPECT_THAT(CodeVersion(), HasSubstr("sources "));
  EXPECT_GT(CodeVersion().size(), std::string("sources ").size() + 16);
}

TEST(ProvenanceTest, FirstDifferenceNamesTheFieldAndBothValues) {
  const Config base = Config::parse(
      R"({"policy": "oracle", "chaining-poses": 6, "task-files": {"a": "h1", "b": "h2"}})");
  struct Case {
    const char* current;
    const char* field;
    const char* expected;
    const char* actual;
  };
  const Case cases[] = {
      {R"({"policy": "oracle", "chaining-poses": 3, "task-files": {"a": "h1", "b": "h2"}})",
       "chaining-poses", "6", "3"},
      {R"({"policy": "learned:m.json", "chaining-poses": 6, "task-files": {"a": "h1", "b": "h2"}})",
       "policy", "'oracle'", "'learned:m.json'"},
      {R"({"policy": "oracle", "chaining-poses": 6, "task-files": {"a": "h1", "b": "h9"}})",
       "task-files.b", "'h2'", "'h9'"},
      {R"({"policy": "oracle", "task-files": {"a": "h1", "b": "h2"}})", "chaining-poses", "6",
       "(absent)"},
      {R"({"policy": "oracle", "chaining-poses": 6, "task-files": {"a": "h1", "b": "h2"},
           "facts": "perceived"})",
       "facts", "(absent)", "'perceived'"},
  };
  for (const Case& c : cases) {
    const std::optional<Difference> d = FirstDifference(base, Config::parse(c.current));
    ASSERT_TRUE(d.has_value()) << c.current;
    EXPECT_EQ(d->field, c.field) << c.current;
    EXPECT_EQ(d->expected, c.expected) << c.current;
    EXPECT_EQ(d->actual, c.actual) << c.current;
    EXPECT_THAT(DescribeDifference(*d), HasSubstr(c.field));
  }
  EXPECT_FALSE(FirstDifference(base, base).has_value());
  EXPECT_EQ(ConfigId(base), ConfigId(Config::parse(base.dump())));
  EXPECT_NE(ConfigId(base), ConfigId(Config::parse(cases[0].current)));
}

TEST(OutputLockTest, ASecondRunIsRefusedUntilTheFirstEnds) {
  const fs::path dir = FreshDir("lock");
  {
    OutputLock first(dir, "decobench eval");
    try {
      OutputLock second(dir, "decobench eval");
      FAIL() << "the second lock was granted";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("another run is writing into " + dir.string()));
      EXPECT_THAT(e.what(), HasSubstr("pid " + std::to_string(::getpid())));
      EXPECT_THAT(e.what(), HasSubstr("--out"));
    }
  }
  EXPECT_NO_THROW(OutputLock again(dir, "decobench eval"));  // released by the destructor
}

TEST(OutputLockTest, AKilledHolderReleasesTheLock) {
  const fs::path dir = FreshDir("lock_kill");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    OutputLock lock(dir, "child");
    const char byte = 1;
    if (::write(ready[1], &byte, 1) != 1) ::_exit(2);
    ::pause();  // killed below
    ::_exit(0);
  }
  ::close(ready[1]);
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);  // the child holds the lock now
  ::close(ready[0]);
  EXPECT_THROW(OutputLock refused(dir, "parent"), std::runtime_error);
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_NO_THROW(OutputLock granted(dir, "parent"));
}

TEST(OutputLockTest, AForkedWorkerThatClosesItsCopyDoesNotHoldTheLock) {
  const fs::path dir = FreshDir("lock_worker");
  int go[2], closed[2];
  ASSERT_EQ(::pipe(go), 0);
  ASSERT_EQ(::pipe(closed), 0);
  pid_t worker = -1;
  {
    OutputLock lock(dir, "parent");
    worker = ::fork();
    ASSERT_GE(worker, 0);
    if (worker == 0) {
      lock.CloseInChild();
      ::close(go[1]);
      const char done = 1;
      if (::write(closed[1], &done, 1) != 1) ::_exit(2);
      char byte = 0;
      [[maybe_unused]] const ssize_t n = ::read(go[0], &byte, 1);  // outlives the parent's lock
      ::_exit(0);
    }
    ::close(go[0]);
    ::close(closed[1]);
    char byte = 0;
    ASSERT_EQ(::read(closed[0], &byte, 1), 1);  // the worker has closed its copy
    ::close(closed[0]);
  }
  // The parent's lock ended with its scope although the worker still runs.
  EXPECT_NO_THROW(OutputLock granted(dir, "next run"));
  ::close(go[1]);
  int status = 0;
  ASSERT_EQ(::waitpid(worker, &status, 0), worker);
}

}  // namespace
}  // namespace decobench::provenance
