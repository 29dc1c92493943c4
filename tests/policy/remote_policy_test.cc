// The remote policy against real Python servers (scripts/python/) on loopback: real episodes
// give the same outcome as the equivalent in-process policy, and every fault — no server, a
// connection closed mid-episode, a reply later than the timeout, a malformed or wrongly shaped
// reply, an error inside the server — ends only that episode, with the reason in the log, while
// the evaluation goes on and the records already written stay as they were.
#include <arpa/inet.h>
#include <decobench/config.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/evaluator.h>
#include <decobench/policy/nearest_demo_policy.h>
#include <decobench/policy/remote_policy.h>
#include <decobench/policy/remote_websocket.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../support/shipped.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <iterator>

namespace decobench::policy {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

const std::filesystem::path kScripts =
    std::filesystem::path(DECOBENCH_TEST_DATA_DIR).parent_path().parent_path() / "scripts" /
    "python";

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

std::string Slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A Python policy server child process on a free loopback port (it binds port 0 and prints the
// port); killed and reaped in the destructor.
class ServerProcess {
 public:
  ServerProcess(const std::string& script, const std::vector<std::string>& args) {
    static int count = 0;
    log_ = std::filesystem::path(testing::TempDir()) /
           fmt::format("policy_server_{}_{}.log", ::getpid(), count++);
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    std::vector<std::string> argv = {"/usr/bin/python3", (kScripts / script).string(), "--port",
                                     "0"};
    argv.insert(argv.end(), args.begin(), args.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      const int err = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err >= 0) ::dup2(err, 2);
      std::vector<char*> c;
      for (std::string& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      ::execv(c[0], c.data());
      ::_exit(127);
    }
    ::close(out[1]);
    fd_ = out[0];
    // Bounded wait for "policy_server: listening on ws://127.0.0.1:PORT".
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
    std::string text;
    while (text.find('\n') == std::string::npos) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      pollfd p{fd_, POLLIN, 0};
      if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      char chunk[256];
      const ssize_t n = ::read(fd_, chunk, sizeof(chunk));
      if (n <= 0) break;
      text.append(chunk, static_cast<size_t>(n));
    }
    const auto at = text.find("ws://127.0.0.1:");
    if (at != std::string::npos) port_ = std::atoi(text.c_str() + at + 15);
    if (port_ <= 0) {
      throw std::runtime_error(
          fmt::format("{} did not start: stdout '{}', stderr '{}'", script, text, Slurp(log_)));
    }
  }
  ~ServerProcess() {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    ::close(fd_);
  }
  int port() const { return port_; }
  std::string Spec(const std::string& query = "") const {
    return fmt::format("remote:ws://127.0.0.1:{}{}{}", port_, query.empty() ? "" : "?", query);
  }
  std::string Log() const { return Slurp(log_); }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  int port_ = 0;
  std::filesystem::path log_;
};

TEST(RemotePolicyServerTest, HealthzMetadataAndRoundTripLatency) {
  ServerProcess server("policy_server.py", {});
  int status = 0;
  std::string body;
  const remote::NetResult r =
      remote::HttpGet("127.0.0.1", server.port(), "/healthz",
                      remote::Clock::now() + std::chrono::seconds(10), status, &body);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(status, 200);
  EXPECT_EQ(body, "ok\n");

  // A real four-camera 128 x 128 observation of the drawer scene.
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  sim::ModelPtr model = task::LoadSceneModel(spec, kAssetDir);
  sim::Simulation sim(model);
  task::BoundTask bound(spec, model);
  bound.ApplyInitialState(sim, 0, 7);
  sim.Forward();
  render::Renderer renderer(model);
  ObservationSource source(sim, &renderer);
  const Observation obs = source.Capture();
  ASSERT_EQ(obs.cameras.size(), 4u);
  ASSERT_EQ(obs.cameras[0].width, 128);

  RemotePolicy policy(ParseRemoteSpec(server.Spec("timeout=20")));
  policy.ResetEpisode();
  ASSERT_TRUE(policy.connected());
  EXPECT_EQ(policy.metadata().policy, "template_hold");
  EXPECT_EQ(policy.metadata().protocol_version, remote::kProtocolVersion);
  policy.ResetSkill("open the top drawer");
  const int kActs = 10;
  for (int i = 0; i < kActs; ++i) {
    const PolicyReply reply = policy.Act(obs);
    ASSERT_TRUE(reply.ok()) << reply.detail;
    // The template holds the current pose: every number came back unchanged.
    EXPECT_EQ(reply.action.tcp_pose.ToXyzXyzw(), obs.tcp_pose.ToXyzXyzw());
    EXPECT_EQ(reply.action.gripper_open, obs.gripper_open);
  }
  const RemoteStats& s = policy.stats();
  EXPECT_EQ(s.acts, kActs);
  EXPECT_EQ(s.connections, 1);
  std::cout << fmt::format(
      "[ figures  ] round trip of a 4-camera 128x128 observation (rgb, depth, mask, point "
      "cloud; {:.2f} MB): {:.1f} ms per act (encode {:.1f} ms), mean of {}\n",
      s.last_request_bytes / 1e6, 1e3 * s.act_seconds / s.acts, 1e3 * s.encode_seconds / s.acts,
      kActs);
}

// Two open_drawer demonstrations of the same variation (episodes 0 and 3 of seed 0), written
// once for the whole suite.
class RemoteEpisodesTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = std::filesystem::path(testing::TempDir()) / fmt::format("remote_demos_{}", ::getpid());
    std::filesystem::remove_all(data_);
    const task::TaskSpec& spec = Registry().Get("open_drawer");
    demo::GeneratorOptions options;
    options.recorder.images = demo::ImageMode::kKeyframes;
    demo::DemoGenerator generator(Registry(), spec, options);
    dataset::DatasetWriter writer(data_, generator.Info("remote_policy_test"));
    for (int k : {0, 3}) {
      dataset::Episode episode;
      const demo::EpisodeOutcome outcome = generator.Run(k, 0, &episode);
      ASSERT_TRUE(outcome.success) << outcome.failure;
      writer.WriteEpisode(episode);
    }
    writer.Finalize(true);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(data_); }

  static std::filesystem::path data_;
};
std::filesystem::path RemoteEpisodesTest::data_;

// Everything of a record that the policy's decisions determine (not names or wall times).
std::string Outcome(const eval::EpisodeRecord& r) {
  std::string text =
      fmt::format("success={} keyframes={} sim={:.6f} failure='{}' plan=[{}]", r.success,
                  r.keyframes, r.sim_seconds, r.failure_reason, fmt::join(r.plan, "; "));
  for (const eval::SkillOutcome& s : r.skills) {
    text += fmt::format(" | {} {} {} '{}'", s.task, s.status, s.keyframes, s.reason);
  }
  return text;
}

TEST_F(RemoteEpisodesTest, SameOutcomeThroughThePythonServerAsInProcess) {
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  const task::InstructionLibrary library = task::LibraryFromRegistry(Registry());
  const std::shared_ptr<const DemoIndex> index = DemoIndex::Load(data_);
  ASSERT_EQ(index->demos.size(), 2u);
  ServerProcess server("nearest_demo_policy.py", {"--data", data_.string()});

  // Episodes: the initial states of both demonstrations (each must pick its own), and one of an
  // evaluation seed the data never saw; alone and (the first) with DeCo.
  struct Episode {
    int k;
    std::uint64_t seed;
    bool deco;
  };
  const std::vector<Episode> episodes = {{0, 0, false}, {3, 0, false}, {0, 1, false}, {3, 0, true}};
  deco::SymbolicPlanner planner;
  int local_picks[2] = {0, 0};
  std::vector<std::string> outcomes[2];
  for (int remote = 0; remote < 2; ++remote) {
    std::unique_ptr<eval::EpisodeRunner> runners[2];
    const NearestDemoPolicy* local = nullptr;
    eval::PolicyFactory factory;
    if (remote) {
      factory = eval::MakePolicyFactory(server.Spec("timeout=30"), Registry(), library);
    } else {
      factory = [&](const sim::Simulation&) {
        auto p = std::make_unique<NearestDemoPolicy>(index);
        local = p.get();
        return p;
      };
    }
    for (const Episode& e : episodes) {
      std::unique_ptr<eval::EpisodeRunner>& runner = runners[e.deco];
      if (!runner) {
        eval::RunnerOptions options;
        options.deco = e.deco;
        options.keyframes_per_chain_step = 8;
        options.skill_keyframe_budget = 8;
        runner = std::make_unique<eval::EpisodeRunner>(Registry(), spec, library, factory, &planner,
                                                       options);
      }
      const demo::EpisodePlan plan = demo::PlanEpisode(spec, e.k, e.seed);
      const eval::EpisodeRecord record =
          runner->Run(plan.variation, plan.init_seed, "open the bottom drawer");
      outcomes[remote].push_back(Outcome(record));
      if (!remote && e.seed == 0 && !e.deco) {
        ASSERT_NE(local, nullptr);
        // Its own demonstration is the nearest (demos are indexed 0 and 1 for episodes 0, 3).
        EXPECT_EQ(local->chosen(), e.k == 0 ? 0 : 1);
        EXPECT_TRUE(record.success) << record.failure_reason;
        ++local_picks[local->chosen()];
      }
      if (remote) {
        EXPECT_EQ(record.policy, server.Spec("timeout=30"));
      }
    }
  }
  EXPECT_EQ(local_picks[0], 1);
  EXPECT_EQ(local_picks[1], 1);
  ASSERT_EQ(outcomes[0].size(), outcomes[1].size());
  for (size_t i = 0; i < outcomes[0].size(); ++i) {
    EXPECT_EQ(outcomes[1][i], outcomes[0][i]) << "episode " << i;
    std::cout << "[ outcome  ] episode " << i << ": " << outcomes[0][i] << "\n";
  }
}

// One fault of the server; `expect` is what the failed episode's reason must contain.
struct FaultCase {
  std::string name;
  std::string fault;  // --fault of policy_server.py; "" = no server at all
  std::string query;  // of the remote: URL
  std::string status;
  std::string expect;
};

class RemoteFaultTest : public testing::TestWithParam<FaultCase> {};

TEST_P(RemoteFaultTest, EndsOnlyThatEpisodeAndKeepsTheLog) {
  const FaultCase& c = GetParam();
  const auto dir = std::filesystem::path(testing::TempDir()) / ("remote_fault_" + c.name);
  std::filesystem::remove_all(dir);
  std::unique_ptr<ServerProcess> server;
  int port = 0;
  int closed_fd = -1;
  if (c.fault.empty()) {
    // A bound port nobody listens on: connections are refused at once.
    closed_fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(closed_fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    socklen_t len = sizeof(addr);
    ::getsockname(closed_fd, reinterpret_cast<sockaddr*>(&addr), &len);
    port = ntohs(addr.sin_port);
  } else {
    // The fault hits the first act of the second episode the server sees.
    server = std::make_unique<ServerProcess>(
        "policy_server.py", std::vector<std::string>{"--fault", c.fault, "--fault-episode", "2",
                                                     "--fault-act", "1", "--fault-sleep", "20"});
    port = server->port();
  }
  eval::EvalOptions options;
  options.tasks = {"open_drawer"};
  options.deco = {false};
  options.seeds = 1;
  options.policy = fmt::format("remote:ws://127.0.0.1:{}?{}", port, c.query);
  options.log = dir / "episodes.jsonl";
  options.runner.keyframes_per_chain_step = 1;  // one keyframe per episode keeps this cheap

  // A first evaluation writes episode 0; a second one resumes with episodes 1 (the fault) and 2.
  options.episodes = 1;
  const eval::EvalSummary first = eval::RunEvaluation(Registry(), options);
  EXPECT_EQ(first.ran, 1);
  const std::string written = Slurp(options.log);
  options.episodes = 3;
  eval::EvalSummary second;
  ASSERT_NO_THROW(second = eval::RunEvaluation(Registry(), options));
  // Without a server, episode 0 has no result (infrastructure) and the resume retries it.
  EXPECT_EQ(second.ran, c.fault.empty() ? 3 : 2);
  EXPECT_EQ(second.skipped, c.fault.empty() ? 0 : 1);
  if (closed_fd >= 0) ::close(closed_fd);

  const std::string after = Slurp(options.log);
  EXPECT_THAT(after, StartsWith(written)) << "the records already written are untouched";
  const eval::LoadedLog log = eval::LoadJsonl(options.log);
  EXPECT_TRUE(log.warnings.empty());
  ASSERT_EQ(log.records.size(), c.fault.empty() ? 4u : 3u);
  for (const eval::EpisodeRecord& r : log.records) {
    SCOPED_TRACE(fmt::format("episode {}", r.episode));
    EXPECT_EQ(r.policy, "remote") << "the log names the kind of the --policy spec";
    ASSERT_EQ(r.skills.size(), 1u);
    const bool faulty = c.fault.empty() || r.episode == 1;
    if (faulty) {
      EXPECT_FALSE(r.success);
      EXPECT_EQ(r.skills[0].status, "policy_error");
      EXPECT_EQ(r.skills[0].keyframes, 0);
      EXPECT_THAT(r.failure_reason, StartsWith("policy_error: " + c.status + ": "));
      EXPECT_THAT(r.failure_reason, HasSubstr(c.expect));
      // A server that cannot be used gives no result; a policy's own answer is a failure.
      const bool infrastructure = c.status == "disconnected" || c.status == "timeout";
      EXPECT_EQ(r.status, infrastructure ? eval::kStatusInfrastructure : eval::kStatusFailure);
    } else {
      // The server answered: one keyframe executed, the episode ended on its budget.
      EXPECT_EQ(r.skills[0].status, "ended") << r.failure_reason;
      EXPECT_EQ(r.skills[0].keyframes, 1);
      EXPECT_THAT(r.failure_reason, StartsWith("predicate_false"));
    }
  }
  if (server && !c.fault.empty()) {
    EXPECT_THAT(server->Log(), HasSubstr("fault '" + c.fault + "'"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, RemoteFaultTest,
    testing::Values(
        FaultCase{"no_server", "", "retries=1&retry_delay=0.01", "disconnected",
                  "cannot connect (2 attempts"},
        FaultCase{"close", "close", "", "disconnected",
                  "act #1: the server closed the connection (code 1011: fault injection: close)"},
        FaultCase{"drop", "drop", "", "disconnected", "act #1:"},
        FaultCase{"slow", "sleep", "timeout=1.5", "timeout",
                  "act #1: no reply within timeout=1.5 s"},
        FaultCase{"malformed", "malformed", "", "malformed", "act #1: reply: not msgpack"},
        FaultCase{"wrong_shape", "wrong_shape", "", "malformed",
                  "act #1: reply.tcp_pose: shape [6], expected [7] (x y z qx qy qz qw)"},
        FaultCase{"error", "error", "", "error",
                  "act #1: server error: RuntimeError: fault injection: error inside act (full "
                  "message: Traceback (most recent call last):"}),
    [](const testing::TestParamInfo<FaultCase>& info) { return info.param.name; });

}  // namespace
}  // namespace decobench::policy
