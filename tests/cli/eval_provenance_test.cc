// `decobench eval` and `decobench generate` as a user runs them: resume continues only the
// configuration that produced the records, infrastructure failures are not results, two runs
// never share an output folder, and a run killed with SIGKILL resumes without duplicates or
// losses (docs/provenance.md).
#include <decobench/dataset/dataset_reader.h>
#include <decobench/eval/results.h>
#include <decobench/provenance/output_lock.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "cli_run.h"

namespace {

namespace fs = std::filesystem;
using decobench::test::CliRun;
using decobench::test::Decobench;
using decobench::test::ReadFile;
using ::testing::HasSubstr;
using ::testing::Not;

using decobench::test::FreshDir;

int Lines(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

TEST(EvalProvenanceTest, ResumeContinuesOnlyTheSameConfiguration) {
  const fs::path dir = FreshDir("resume");
  const fs::path log = dir / "episodes.jsonl";
  const std::string base0 =
      "eval --policy oracle --tasks open_drawer --episodes 1 --seeds 1 --out " + dir.string() +
      " --tables " + (dir / "t").string();
  const std::string base = base0 + " --workers 1";
  const CliRun first = Decobench(base + " --deco on --chaining-poses 6");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_EQ(Lines(log), 1);

  // Every option that changes a DeCo episode: the resume stops, naming it and both values.
  struct Case {
    std::string option, field, existing, current;
  };
  const Case cases[] = {
      {"--chaining-poses 3", "chaining-poses", "6", "3"},
      {"--chaining-poses 6 --skill-budget 7", "skill-budget", "20", "7"},
      {"--chaining-poses 6 --replan 1", "replan", "0", "1"},
      {"--chaining-poses 6 --granularity half", "granularity", "'full'", "'half'"}};
  for (const Case& c : cases) {
    const CliRun r = Decobench(base + " --deco on " + c.option);
    EXPECT_EQ(r.exit_code, 1) << c.option << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("'" + c.field + "' differs: the existing data has " +
                                    c.existing + ", this run has " + c.current))
        << r.output;
    EXPECT_THAT(r.output, HasSubstr("another --out folder")) << r.output;
    EXPECT_EQ(Lines(log), 1) << c.option;  // nothing run, nothing relabelled
  }

  // The same configuration resumes; how many workers is not part of it.
  const CliRun same = Decobench(base0 + " --deco on --chaining-poses 6 --workers 2");
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_THAT(same.output, HasSubstr("ran 0 episodes, 1 already"));

  // DeCo-only options do not belong to the policy alone's records.
  ASSERT_EQ(Decobench(base + " --deco off --chaining-poses 3").exit_code, 0);
  const CliRun alone = Decobench(base + " --deco off --chaining-poses 6");
  EXPECT_EQ(alone.exit_code, 0) << alone.output;
  EXPECT_THAT(alone.output, HasSubstr("ran 0 episodes, 1 already"));

  // A label keeps another configuration in the same log.
  const CliRun labelled = Decobench(base + " --deco on --chaining-poses 3 --variant K=3");
  EXPECT_EQ(labelled.exit_code, 0) << labelled.output;
  EXPECT_THAT(labelled.output, HasSubstr("ran 1 episodes"));

  // Every record names its configuration, which configs.jsonl holds in full.
  const decobench::eval::LoadedLog loaded = decobench::eval::LoadJsonl(log);
  const decobench::eval::ConfigStore store = decobench::eval::LoadConfigs(dir);
  ASSERT_EQ(loaded.records.size(), 3u);
  for (const auto& r : loaded.records) {
    ASSERT_TRUE(store.configs.count(r.config)) << r.config;
    const auto& config = store.configs.at(r.config);
    EXPECT_TRUE(config.contains("code"));
    EXPECT_TRUE(config.contains("task-files"));
    EXPECT_EQ(config.contains("chaining-poses"), r.deco);
    EXPECT_FALSE(config.contains("workers"));
    EXPECT_THAT(r.command, HasSubstr("decobench eval --policy oracle"));
  }
}

TEST(EvalProvenanceTest, AnOlderLogWithoutProvenanceIsNotResumed) {
  const fs::path dir = FreshDir("old_log");
  fs::create_directories(dir);
  decobench::eval::EpisodeRecord old;
  old.task = "open_drawer";
  old.kind = "atomic";
  old.policy = "oracle";
  old.eval_seed = 1;
  old.deco = false;
  old.success = true;
  nlohmann::json line = old;
  line["version"] = 1;  // as written before provenance
  for (const char* key : {"status", "config", "command"}) line.erase(key);
  std::ofstream(dir / "episodes.jsonl") << line.dump() << "\n";
  const CliRun r = Decobench(
      "eval --policy oracle --deco off --tasks open_drawer --episodes 1 "
      "--seeds 1 --workers 1 --out " +
      dir.string() + " --tables " + (dir / "t").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("recorded without provenance"));
  EXPECT_THAT(r.output, HasSubstr("another --out folder"));
  // Its tables can still be rebuilt.
  const CliRun tables =
      Decobench("eval --tables-only --out " + dir.string() + " --tables " + (dir / "t").string());
  EXPECT_EQ(tables.exit_code, 0) << tables.output;
  EXPECT_THAT(ReadFile(dir / "t_atomic.md"), HasSubstr("100.00"));
}

TEST(EvalProvenanceTest, TablesListOnlyTheCommandsOfTheirOwnRecords) {
  const fs::path dir = FreshDir("commands");
  fs::create_directories(dir);
  {
    decobench::eval::JsonlLog log(dir / "episodes.jsonl");
    decobench::eval::EpisodeRecord a;
    a.task = "open_drawer";
    a.kind = "atomic";
    a.policy = "oracle";
    a.eval_seed = 1;
    a.success = true;
    a.status = decobench::eval::kStatusSuccess;
    a.command = "decobench eval --tasks open_drawer (command A)";
    log.Append(a);
    decobench::eval::EpisodeRecord b = a;
    b.task = "put_in_and_close";
    b.kind = "long_horizon";
    b.command = "decobench eval --tasks put_in_and_close (command B)";
    log.Append(b);
  }
  const CliRun r =
      Decobench("eval --tables-only --out " + dir.string() + " --tables " + (dir / "t").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string atomic = ReadFile(dir / "t_atomic.md");
  const std::string long_horizon = ReadFile(dir / "t_long_horizon.md");
  EXPECT_THAT(atomic, HasSubstr("command A"));
  EXPECT_THAT(atomic, Not(HasSubstr("command B")));
  EXPECT_THAT(long_horizon, HasSubstr("command B"));
  EXPECT_THAT(long_horizon, Not(HasSubstr("command A")));
}

// A TCP port on loopback where nothing listens (bound, then closed).
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  socklen_t size = sizeof(address);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size);
  ::close(fd);
  return ntohs(address.sin_port);
}

TEST(EvalProvenanceTest, AnUnreachablePolicyServerIsAnInfrastructureFailureNotAResult) {
  const fs::path dir = FreshDir("infrastructure");
  const fs::path log = dir / "episodes.jsonl";
  const std::string command =
      "eval --policy 'remote:ws://127.0.0.1:" + std::to_string(FreePort()) +
      "?connect_timeout=1&retries=0' --deco off --tasks open_drawer --episodes 1 --seeds 1 "
      "--workers 1 --out " +
      dir.string() + " --tables " + (dir / "t").string();
  for (int attempt = 1; attempt <= decobench::eval::kMaxInfrastructureAttempts; ++attempt) {
    const CliRun r = Decobench(command);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("1 episode could not be run"));
    EXPECT_THAT(r.output, HasSubstr("re-run the same command"));
    EXPECT_EQ(Lines(log), attempt) << r.output;  // retried on every resume
  }
  const decobench::eval::LoadedLog loaded = decobench::eval::LoadJsonl(log);
  for (const auto& record : loaded.records) {
    EXPECT_EQ(record.status, decobench::eval::kStatusInfrastructure);
    EXPECT_THAT(record.failure_reason, HasSubstr("policy_error: disconnected"));
  }
  // Excluded from the rates (no 0 % cell), counted in the table.
  const std::string md = ReadFile(dir / "t_atomic.md");
  EXPECT_THAT(md, Not(HasSubstr("0.00 ±")));
  EXPECT_THAT(md, HasSubstr("1 episode without a result"));
  EXPECT_THAT(ReadFile(dir / "t_atomic.csv"), HasSubstr("1 episodes without a result"));

  // The attempts are bounded; --retry-infrastructure tries again.
  const CliRun bounded = Decobench(command);
  EXPECT_EQ(bounded.exit_code, 1);
  EXPECT_THAT(bounded.output, HasSubstr("already ended 3 times"));
  EXPECT_THAT(bounded.output, HasSubstr("--retry-infrastructure"));
  EXPECT_EQ(Lines(log), 3);
  EXPECT_EQ(Decobench(command + " --retry-infrastructure").exit_code, 1);
  EXPECT_EQ(Lines(log), 4);
}

TEST(EvalProvenanceTest, AnUnreachablePlannerServerIsAnInfrastructureFailureNotAResult) {
  const fs::path dir = FreshDir("planner_down");
  const std::string env = "DECOBENCH_VLM_BASE_URL=http://127.0.0.1:" + std::to_string(FreePort()) +
                          "/v1 DECOBENCH_VLM_MODEL=test-model DECOBENCH_VLM_MAX_ATTEMPTS=1 "
                          "DECOBENCH_VLM_API_KEY=";
  const CliRun r = Decobench(
      "eval --policy oracle --deco on --planner vlm --tasks put_in_and_close --episodes 1 "
      "--seeds 1 --workers 1 --out " +
          dir.string() + " --tables " + (dir / "t").string(),
      env);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1 episode could not be run"));
  const decobench::eval::LoadedLog loaded = decobench::eval::LoadJsonl(dir / "episodes.jsonl");
  ASSERT_EQ(loaded.records.size(), 1u);
  EXPECT_EQ(loaded.records[0].status, decobench::eval::kStatusInfrastructure);
  EXPECT_THAT(loaded.records[0].failure_reason, HasSubstr("plan_failed: transport_error"));
  // The planner's settings are part of the configuration (the API key is not).
  const auto store = decobench::eval::LoadConfigs(dir);
  const auto& config = store.configs.at(loaded.records[0].config);
  EXPECT_EQ(config.at("vlm").at("DECOBENCH_VLM_MODEL"), "test-model");
}

TEST(EvalProvenanceTest, ASecondRunIntoTheSameFolderIsRefused) {
  const fs::path dir = FreshDir("lock");
  decobench::provenance::OutputLock held(dir, "decobench eval");
  const CliRun eval = Decobench(
      "eval --policy oracle --deco off --tasks open_drawer --episodes 1 "
      "--seeds 1 --workers 1 --out " +
      dir.string() + " --tables " + (dir / "t").string());
  EXPECT_EQ(eval.exit_code, 1) << eval.output;
  EXPECT_THAT(eval.output, HasSubstr("another run is writing into " + dir.string()));
  EXPECT_FALSE(fs::exists(dir / "episodes.jsonl"));
  const CliRun generate =
      Decobench("generate --task open_drawer --episodes 1 --images none --out " + dir.string());
  EXPECT_EQ(generate.exit_code, 1) << generate.output;
  EXPECT_THAT(generate.output, HasSubstr("another run is writing into " + dir.string()));
}

// Starts `decobench <args>` with its stdout on a pipe; returns the pid and the read end.
std::pair<pid_t, FILE*> Start(const std::vector<std::string>& args) {
  int out[2];
  if (::pipe(out) != 0) return {-1, nullptr};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[0]);
    ::close(out[1]);
    std::vector<char*> argv{const_cast<char*>(DECOBENCH_CLI_PATH)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(DECOBENCH_CLI_PATH, argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  return {pid, ::fdopen(out[0], "r")};
}

TEST(EvalProvenanceTest, AnEvalWithWorkersKilledMidRunResumesWithoutDuplicatesOrLosses) {
  const fs::path dir = FreshDir("kill");
  const fs::path log = dir / "episodes.jsonl";
  const std::vector<std::string> args = {
      "eval",     "--policy",          "oracle",     "--deco", "off",
      "--tasks",  "open_drawer",       "--episodes", "4",      "--seeds",
      "1",        "--workers",         "2",          "--out",  dir.string(),
      "--tables", (dir / "t").string()};
  auto [pid, out] = Start(args);
  ASSERT_GT(pid, 0);
  ASSERT_NE(out, nullptr);
  // The progress line of an episode is printed after its record is durable in the log.
  char line[4096];
  bool recorded = false;
  while (!recorded && std::fgets(line, sizeof(line), out)) recorded = line[0] == '[';
  ASSERT_TRUE(recorded) << "the evaluation ended before its first record";
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  std::fclose(out);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::vector<decobench::eval::EpisodeRecord> before =
      decobench::eval::LoadJsonl(log).records;
  ASSERT_GE(before.size(), 1u);

  std::string resume = "";
  for (const std::string& a : args) resume += " " + a;
  const CliRun r = Decobench(resume);  // the lock ended with the killed run
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(std::to_string(before.size()) + " already"));
  const std::vector<decobench::eval::EpisodeRecord> after = decobench::eval::LoadJsonl(log).records;
  std::set<int> episodes;
  for (const auto& rec : after) {
    EXPECT_TRUE(episodes.insert(rec.episode).second) << "episode " << rec.episode << " twice";
  }
  EXPECT_EQ(episodes, (std::set<int>{0, 1, 2, 3}));
  ASSERT_GE(after.size(), before.size());
  for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(after[i], before[i]);  // nothing lost
}

TEST(GenerateProvenanceTest, AnotherSeedIntoTheSameFolderIsRefusedNotRelabelled) {
  const fs::path dir = FreshDir("generate_seed");
  const std::string base =
      "generate --task open_drawer --episodes 1 --images none --out " + dir.string();
  const CliRun first = Decobench(base + " --seed 0");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const CliRun other = Decobench(base + " --seed 1");
  EXPECT_EQ(other.exit_code, 1) << other.output;
  EXPECT_THAT(other.output, HasSubstr("'seed' differs: the existing data has 0, this run has 1"));
  const CliRun rate = Decobench(base + " --seed 0 --rate 10");
  EXPECT_EQ(rate.exit_code, 1) << rate.output;
  const decobench::dataset::DatasetReader reader(dir / "open_drawer.hdf5");
  EXPECT_THAT(reader.info().created_by, HasSubstr("--seed 0"));
  EXPECT_THAT(reader.info().created_by, Not(HasSubstr("--seed 1")));
  const auto config = nlohmann::json::parse(reader.info().provenance);
  EXPECT_EQ(config.at("seed"), 0);
  EXPECT_TRUE(config.contains("task-files"));
  EXPECT_TRUE(config.contains("code"));
  EXPECT_FALSE(config.contains("workers"));
  // The same configuration resumes, with any number of workers.
  const CliRun same = Decobench(base + " --seed 0 --workers 2");
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_THAT(same.output, HasSubstr("0 generated now, 1 resumed"));
}

}  // namespace
