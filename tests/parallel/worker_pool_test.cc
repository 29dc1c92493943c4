#include <decobench/parallel/worker_pool.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <map>
#include <stdexcept>
#include <string>

namespace decobench::parallel {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<int> Range(int n) {
  std::vector<int> jobs;
  for (int j = 0; j < n; ++j) jobs.push_back(j);
  return jobs;
}

// Each job's result names the job and the process that ran it.
WorkerBody EchoBody() {
  WorkerBody body;
  body.run = [](int job) { return std::to_string(job) + "@" + std::to_string(::getpid()); };
  return body;
}

TEST(WorkerPoolTest, WorkerCountFollowsCoresAndJobs) {
  const int cores = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  EXPECT_EQ(ResolveWorkers(0, 1000), cores);
  EXPECT_EQ(ResolveWorkers(0, 1), 1);
  EXPECT_EQ(ResolveWorkers(4, 3), 3);
  EXPECT_EQ(ResolveWorkers(1, 0), 1);
  EXPECT_THROW(ResolveWorkers(-1, 5), std::invalid_argument);
}

TEST(WorkerPoolTest, EveryJobRunsOnceAndJobsAreDealtRoundRobin) {
  std::map<int, std::string> results;
  const auto failures = RunInWorkers(Range(7), 3, EchoBody(), [&](int job, const std::string& r) {
    EXPECT_TRUE(results.emplace(job, r).second) << "job " << job << " reported twice";
  });
  EXPECT_TRUE(failures.empty());
  ASSERT_EQ(results.size(), 7u);
  std::map<int, std::string> pid_of_worker;  // worker j % 3 ran job j
  for (const auto& [job, r] : results) {
    EXPECT_EQ(r.substr(0, r.find('@')), std::to_string(job));
    const std::string pid = r.substr(r.find('@') + 1);
    EXPECT_NE(pid, std::to_string(::getpid())) << "ran in the parent";
    auto [it, fresh] = pid_of_worker.emplace(job % 3, pid);
    EXPECT_EQ(it->second, pid) << "job " << job;
  }
  EXPECT_EQ(pid_of_worker.size(), 3u);
}

TEST(WorkerPoolTest, OneWorkerRunsInThisProcess) {
  std::vector<int> order;
  WorkerBody body = EchoBody();
  int setups = 0, finishes = 0;
  body.setup = [&] { ++setups; };
  body.finish = [&] { ++finishes; };
  RunInWorkers({4, 2, 9}, 1, body, [&](int job, const std::string& r) {
    order.push_back(job);
    EXPECT_EQ(r, std::to_string(job) + "@" + std::to_string(::getpid()));
  });
  EXPECT_THAT(order, ElementsAre(4, 2, 9));
  EXPECT_EQ(setups, 1);
  EXPECT_EQ(finishes, 1);
}

TEST(WorkerPoolTest, LargeAndBinaryResultsArriveIntact) {
  WorkerBody body;
  body.run = [](int job) {
    std::string r(300000 + job, '\0');  // larger than a pipe's buffer, with newlines and NULs
    for (size_t i = 0; i < r.size(); ++i) r[i] = static_cast<char>((i * 31 + job) % 256);
    return r;
  };
  int seen = 0;
  RunInWorkers(Range(4), 2, body, [&](int job, const std::string& r) {
    ++seen;
    ASSERT_EQ(r.size(), 300000u + job);
    for (size_t i = 0; i < r.size(); i += 997) {
      ASSERT_EQ(r[i], static_cast<char>((i * 31 + job) % 256)) << "job " << job << " byte " << i;
    }
  });
  EXPECT_EQ(seen, 4);
}

TEST(WorkerPoolTest, AFailingWorkerIsNamedWithItsUnfinishedJobsAndTheOthersFinish) {
  WorkerBody body = EchoBody();
  body.run = [](int job) -> std::string {
    if (job == 3) throw std::runtime_error("no scene for job 3");
    return std::to_string(job);
  };
  std::vector<int> done;
  const auto failures =
      RunInWorkers(Range(6), 2, body, [&](int job, const std::string&) { done.push_back(job); });
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_THAT(failures[0].description, HasSubstr("worker 1 of 2"));
  EXPECT_THAT(failures[0].description, HasSubstr("no scene for job 3"));
  EXPECT_THAT(failures[0].unfinished, ElementsAre(3, 5));
  std::sort(done.begin(), done.end());
  EXPECT_THAT(done, ElementsAre(0, 1, 2, 4));
}

TEST(WorkerPoolTest, AKilledWorkerKeepsWhatItReported) {
  WorkerBody body = EchoBody();
  body.after_report = [](int job) {
    if (job == 2) ::raise(SIGKILL);
  };
  std::vector<int> done;
  const auto failures =
      RunInWorkers(Range(6), 2, body, [&](int job, const std::string&) { done.push_back(job); });
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_THAT(failures[0].description, HasSubstr("killed by signal 9"));
  EXPECT_THAT(failures[0].unfinished, ElementsAre(4));
  std::sort(done.begin(), done.end());
  EXPECT_THAT(done, ElementsAre(0, 1, 2, 3, 5));
}

TEST(WorkerPoolTest, AnExceptionInTheParentStopsTheWorkersAndPropagates) {
  EXPECT_THROW(RunInWorkers(Range(10), 2, EchoBody(),
                            [](int, const std::string&) { throw std::runtime_error("disk full"); }),
               std::runtime_error);
}

}  // namespace
}  // namespace decobench::parallel
