// The VLM planner backend against a chat-completions server the test runs on loopback: good plans,
// malformed answers, unknown skills, refusals, slow answers (retries and the total budget), HTTP
// errors and a server that is not there; plus the request it sends and its configuration.
#include <arpa/inet.h>
#include <decobench/config.h>
#include <decobench/deco/vlm_encoding.h>
#include <decobench/deco/vlm_planner.h>
#include <decobench/render/png_io.h>
#include <decobench/task/task_spec.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace decobench::deco {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ::testing::HasSubstr;

// ---------------------------------------------------------------------------------------------
// A chat-completions server on 127.0.0.1 (an ephemeral port), one connection at a time. Each
// request is answered by the next scripted reply (the last one repeats). A "hang" reply never
// answers: the server waits until the client gives up and closes the connection.

struct Reply {
  int status = 200;
  std::string body;
  bool hang = false;
};

struct Request {
  std::string method;
  std::string path;
  std::string authorization;
  std::string body;
};

class FakeChatServer {
 public:
  explicit FakeChatServer(std::vector<Reply> replies) : replies_(std::move(replies)) {
    listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
    if (listen_fd_ < 0) throw std::runtime_error("socket failed");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;  // the kernel picks a free port
    if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        listen(listen_fd_, 8) != 0) {
      throw std::runtime_error("bind/listen on loopback failed");
    }
    socklen_t length = sizeof address;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    if (pipe(wake_) != 0) throw std::runtime_error("pipe failed");
    thread_ = std::thread([this] { Run(); });
  }

  ~FakeChatServer() {
    const char byte = 'x';
    (void)!write(wake_[1], &byte, 1);  // wakes every poll() of the server thread
    thread_.join();
    close(listen_fd_);
    close(wake_[0]);
    close(wake_[1]);
  }

  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

  // Blocks until the server has read `count` requests (bounded, so a bug fails instead of hanging).
  std::vector<Request> WaitForRequests(std::size_t count) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(30), [&] { return requests_.size() >= count; });
    return requests_;
  }

 private:
  // Waits until `fd` is readable; false when the server is being stopped.
  bool WaitReadable(int fd) {
    pollfd fds[2] = {{fd, POLLIN, 0}, {wake_[0], POLLIN, 0}};
    while (poll(fds, 2, -1) < 0) {
      if (errno != EINTR) return false;
    }
    return (fds[1].revents & POLLIN) == 0;
  }

  void Run() {
    while (WaitReadable(listen_fd_)) {
      const int client = accept(listen_fd_, nullptr, nullptr);
      if (client < 0) continue;
      Serve(client);
      close(client);
    }
  }

  // Reads one request; nullopt when the client went away before sending all of it.
  std::optional<Request> ReadRequest(int client) {
    std::string data;
    std::size_t header_end = std::string::npos;
    std::size_t content_length = 0;
    char buffer[65536];
    while (true) {
      if (header_end != std::string::npos && data.size() >= header_end + 4 + content_length) break;
      if (!WaitReadable(client)) return std::nullopt;
      const ssize_t n = recv(client, buffer, sizeof buffer, 0);
      if (n <= 0) return std::nullopt;
      data.append(buffer, n);
      if (header_end == std::string::npos) {
        header_end = data.find("\r\n\r\n");
        if (header_end != std::string::npos) {
          content_length = ContentLength(data.substr(0, header_end));
        }
      }
    }
    Request request;
    const std::string head = data.substr(0, header_end);
    const std::string request_line = head.substr(0, head.find("\r\n"));
    request.method = request_line.substr(0, request_line.find(' '));
    const std::size_t path_start = request_line.find(' ') + 1;
    request.path = request_line.substr(path_start, request_line.find(' ', path_start) - path_start);
    request.authorization = Header(head, "authorization");
    request.body = data.substr(header_end + 4, content_length);
    return request;
  }

  static std::string Lower(std::string text) {
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return text;
  }

  static std::string Header(const std::string& head, const std::string& name) {
    const std::string lower = Lower(head);
    const std::size_t at = lower.find("\r\n" + name + ":");
    if (at == std::string::npos) return "";
    const std::size_t value = at + name.size() + 3;
    std::string text = head.substr(value, head.find("\r\n", value) - value);
    while (!text.empty() && text.front() == ' ') text.erase(0, 1);
    return text;
  }

  static std::size_t ContentLength(const std::string& head) {
    const std::string value = Header(head, "content-length");
    return value.empty() ? 0 : std::stoul(value);
  }

  void Serve(int client) {
    std::optional<Request> request = ReadRequest(client);
    if (!request) return;
    Reply reply;
    {
      std::lock_guard lock(mutex_);
      reply = replies_[std::min(requests_.size(), replies_.size() - 1)];
      requests_.push_back(*request);
    }
    changed_.notify_all();
    if (reply.hang) {
      char buffer[256];
      while (WaitReadable(client) && recv(client, buffer, sizeof buffer, 0) > 0) {
      }
      return;
    }
    const std::string response =
        "HTTP/1.1 " + std::to_string(reply.status) + (reply.status == 200 ? " OK" : " Error") +
        "\r\nContent-Type: application/json\r\nContent-Length: " +
        std::to_string(reply.body.size()) + "\r\nConnection: close\r\n\r\n" + reply.body;
    std::size_t sent = 0;
    while (sent < response.size()) {
      const ssize_t n = send(client, response.data() + sent, response.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return;
      sent += n;
    }
    shutdown(client, SHUT_WR);
  }

  std::vector<Reply> replies_;
  int listen_fd_ = -1;
  int wake_[2] = {-1, -1};
  int port_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Request> requests_;
};

// ---------------------------------------------------------------------------------------------
// Answers as a chat-completions service words them.

std::string Completion(const json& message, const std::string& finish_reason = "stop") {
  return json{{"id", "chatcmpl-test"},
              {"object", "chat.completion"},
              {"created", 0},
              {"model", "test-vlm"},
              {"choices", {{{"index", 0}, {"message", message}, {"finish_reason", finish_reason}}}},
              {"usage", {{"prompt_tokens", 100}, {"completion_tokens", 20}, {"total_tokens", 120}}}}
      .dump();
}

Reply Content(const std::string& content) {
  return {200, Completion({{"role", "assistant"}, {"content", content}}), false};
}

Reply Steps(const std::vector<std::string>& steps) {
  return Content(json{{"steps", steps}}.dump());
}

const Reply kHang{200, "", true};

const InstructionLibrary& Library() {
  static const InstructionLibrary library =
      LibraryFromRegistry(task::TaskRegistry::Load(fs::path(kTaskDir)));
  return library;
}

// A deterministic test pattern so that decoded pixels can be compared.
PlannerImage Pattern(const std::string& camera, int width, int height, int seed) {
  PlannerImage image{camera, width, height, {}};
  image.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < image.rgb.size(); ++i) {
    image.rgb[i] = static_cast<std::uint8_t>((i * 7 + seed * 31 + (i / (3 * width)) * 13) % 256);
  }
  return image;
}

PlannerObservation Observation() {
  PlannerObservation observation;
  observation.images.push_back(Pattern("front", 128, 128, 1));
  observation.images.push_back(Pattern("left_shoulder", 128, 128, 2));
  observation.images.push_back(Pattern("right_shoulder", 128, 128, 3));
  observation.images.push_back(Pattern("wrist", 64, 48, 4));  // sizes may differ per camera
  return observation;
}

// For the slow-server tests: a request small enough to sit in the socket buffers at once, so
// that it reaches the server even when the server thread is scheduled late on a busy machine.
PlannerObservation SmallObservation() {
  PlannerObservation observation;
  observation.images.push_back(Pattern("front", 16, 16, 1));
  return observation;
}

VlmPlannerConfig ConfigFor(const FakeChatServer& server) {
  VlmPlannerConfig config;
  config.base_url = server.base_url();
  config.model = "test-vlm";
  config.api_key = "test-key";
  config.timeout_seconds = 10;
  config.max_attempts = 3;
  config.total_budget_seconds = 30;
  config.retry_backoff_seconds = 0;  // no waiting between retries in tests
  return config;
}

const std::string kInstruction = "put the block in the bottom drawer and close it";

PlanResult PlanWith(VlmPlanner& planner) {
  return planner.Plan(kInstruction, Observation(), Library());
}

// ---------------------------------------------------------------------------------------------

TEST(VlmPlannerTest, GoodPlanBecomesLibrarySteps) {
  // Case and surrounding space differ from the library; that is all the normalisation allowed.
  FakeChatServer server({Steps({"open the bottom drawer", "  Put the block in the BOTTOM drawer\n",
                                "close the bottom drawer"})});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.detail;
  ASSERT_EQ(result.steps.size(), 3u);
  EXPECT_EQ(result.steps[0].task, "open_drawer");
  EXPECT_EQ(result.steps[0].fields.at("o"), "bottom");
  EXPECT_EQ(result.steps[1].task, "put_in_opened_drawer");
  EXPECT_EQ(result.steps[1].instruction, "put the block in the bottom drawer");  // library text
  EXPECT_EQ(result.steps[2].task, "close_drawer");
  for (const PlannedStep& step : result.steps) {
    bool in_library = false;
    for (const AtomicInstruction& entry : Library().entries) {
      in_library |=
          entry.task == step.task && entry.fields == step.fields && entry.text == step.instruction;
    }
    EXPECT_TRUE(in_library) << step.instruction;
  }
  EXPECT_EQ(planner.last_stats().attempts, 1);
  EXPECT_EQ(planner.Name(), "vlm");
}

TEST(VlmPlannerTest, RequestCarriesModelPromptLibraryAndPngImages) {
  FakeChatServer server({Steps({"open the bottom drawer"})});
  VlmPlannerConfig config = ConfigFor(server);
  config.max_tokens = 321;
  VlmPlanner planner(config);
  const PlannerObservation observation = Observation();
  ASSERT_TRUE(planner.Plan(kInstruction, observation, Library()).ok());

  const std::vector<Request> requests = server.WaitForRequests(1);
  ASSERT_EQ(requests.size(), 1u);
  const Request& request = requests[0];
  EXPECT_EQ(request.method, "POST");
  EXPECT_EQ(request.path, "/v1/chat/completions");
  EXPECT_EQ(request.authorization, "Bearer test-key");
  const json body = json::parse(request.body);
  EXPECT_EQ(body.at("model"), "test-vlm");
  EXPECT_EQ(body.at("response_format"), json({{"type", "json_object"}}));
  EXPECT_EQ(body.at("temperature"), 0.0);
  EXPECT_EQ(body.at("max_tokens"), 321);
  EXPECT_EQ(body, json::parse(planner.BuildRequestBody(kInstruction, observation, Library())));

  const json& messages = body.at("messages");
  ASSERT_EQ(messages.size(), 2u);
  EXPECT_EQ(messages[0].at("role"), "system");
  EXPECT_EQ(messages[0].at("content"), VlmPlanner::SystemPrompt());
  EXPECT_THAT(VlmPlanner::SystemPrompt(), HasSubstr("{\"steps\""));
  EXPECT_THAT(VlmPlanner::SystemPrompt(), HasSubstr("{\"refusal\""));
  EXPECT_EQ(messages[1].at("role"), "user");
  const json& parts = messages[1].at("content");
  ASSERT_TRUE(parts.is_array());
  const std::string text = parts[0].at("text");
  EXPECT_THAT(text, HasSubstr("Instruction: " + kInstruction));
  // Every library instruction is in the prompt, numbered.
  ASSERT_FALSE(Library().entries.empty());
  EXPECT_THAT(text, HasSubstr("1. " + Library().entries[0].text + "\n"));
  for (const AtomicInstruction& entry : Library().entries) {
    EXPECT_THAT(text, HasSubstr(". " + entry.text + "\n"));
  }

  // Every camera's image is a data URL of a PNG that decodes to the pixels that were given.
  std::vector<const json*> images;
  for (const json& part : parts) {
    if (part.at("type") == "image_url") images.push_back(&part);
  }
  ASSERT_EQ(images.size(), observation.images.size());
  const fs::path png_path = fs::path(::testing::TempDir()) / "vlm_planner_test_image.png";
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string url = images[i]->at("image_url").at("url");
    const std::string prefix = "data:image/png;base64,";
    ASSERT_EQ(url.rfind(prefix, 0), 0u) << url.substr(0, 40);
    const std::optional<std::vector<std::uint8_t>> png = Base64Decode(url.substr(prefix.size()));
    ASSERT_TRUE(png.has_value());
    {
      std::ofstream out(png_path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(png->data()), png->size());
    }
    const render::Image decoded = render::ReadPng(png_path);
    const PlannerImage& given = observation.images[i];
    EXPECT_EQ(decoded.width, given.width) << given.camera;
    EXPECT_EQ(decoded.height, given.height) << given.camera;
    EXPECT_EQ(decoded.channels, 3) << given.camera;
    EXPECT_EQ(decoded.data, given.rgb) << given.camera;
    EXPECT_THAT(text, HasSubstr(given.camera));
  }
  fs::remove(png_path);
}

TEST(VlmPlannerTest, SendsOnlyTheConfiguredCameras) {
  FakeChatServer server({Steps({"open the top drawer"})});
  VlmPlannerConfig config = ConfigFor(server);
  config.cameras = {"wrist"};
  config.api_key = "";
  VlmPlanner planner(config);
  ASSERT_TRUE(PlanWith(planner).ok());
  const Request request = server.WaitForRequests(1).at(0);
  EXPECT_EQ(request.authorization, "");  // no key, no Authorization header
  const json parts = json::parse(request.body).at("messages")[1].at("content");
  int images = 0;
  for (const json& part : parts) images += part.at("type") == "image_url";
  EXPECT_EQ(images, 1);
  EXPECT_THAT(parts[0].at("text").get<std::string>(), HasSubstr("Camera images (1): wrist."));

  config.cameras = {"overhead"};
  VlmPlanner missing_camera(config);
  try {
    PlanWith(missing_camera);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(), HasSubstr("\"overhead\""));
    EXPECT_THAT(error.what(), HasSubstr("front, left_shoulder, right_shoulder, wrist"));
  }
}

TEST(VlmPlannerTest, MalformedJsonIsRetriedOnceWithARepairRequestThenReported) {
  FakeChatServer server({Content("Sure! First open the bottom drawer, then put the block in.")});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kMalformedOutput);
  EXPECT_THAT(result.detail, HasSubstr("not JSON"));
  EXPECT_THAT(result.detail, HasSubstr("Sure! First open"));
  EXPECT_TRUE(result.steps.empty());
  EXPECT_EQ(planner.last_stats().attempts, 2);  // malformed_retries = 1

  // The repair request shows the model its answer and what was wrong with it.
  const std::vector<Request> requests = server.WaitForRequests(2);
  const json messages = json::parse(requests[1].body).at("messages");
  ASSERT_EQ(messages.size(), 4u);
  EXPECT_EQ(messages[2].at("role"), "assistant");
  EXPECT_THAT(messages[2].at("content").get<std::string>(), HasSubstr("Sure! First open"));
  EXPECT_EQ(messages[3].at("role"), "user");
  EXPECT_THAT(messages[3].at("content").get<std::string>(), HasSubstr("not a valid plan"));
}

TEST(VlmPlannerTest, MalformedThenGoodAnswerPlans) {
  FakeChatServer server({Content("{\"steps\": [\"open the bottom drawer\""),  // cut off
                         Steps({"open the bottom drawer"})});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.detail;
  ASSERT_EQ(result.steps.size(), 1u);
  EXPECT_EQ(planner.last_stats().outcomes, (std::vector<std::string>{"malformed_output", "ok"}));
}

TEST(VlmPlannerTest, JsonWithoutStepsIsMalformedAndNotRetriedWhenRetriesAreOff) {
  FakeChatServer server({Content(R"({"plan": ["open the bottom drawer"]})")});
  VlmPlannerConfig config = ConfigFor(server);
  config.malformed_retries = 0;
  VlmPlanner planner(config);
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kMalformedOutput);
  EXPECT_THAT(result.detail, HasSubstr("neither \"steps\" nor \"refusal\""));
  EXPECT_EQ(planner.last_stats().attempts, 1);
}

TEST(VlmPlannerTest, ResponseThatIsNotAChatCompletionIsMalformed) {
  FakeChatServer server({Reply{200, "<html>gateway</html>", false}});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kMalformedOutput);
  EXPECT_THAT(result.detail, HasSubstr("not a chat completion"));
}

TEST(VlmPlannerTest, UnknownSkillIsNamedAndNotRetried) {
  FakeChatServer server({Steps({"open the bottom drawer", "wiggle the chest",
                                "put the block in the bottom drawer."})});  // no fuzzy matching
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kUnknownSkill);
  EXPECT_THAT(result.detail, HasSubstr("\"wiggle the chest\" (step 2)"));
  EXPECT_THAT(result.detail, HasSubstr("\"put the block in the bottom drawer.\" (step 3)"));
  EXPECT_TRUE(result.steps.empty());
  EXPECT_EQ(planner.last_stats().attempts, 1);
}

TEST(VlmPlannerTest, RefusalFieldOfTheMessageIsARefusal) {
  FakeChatServer server({Reply{
      200, Completion({{"role", "assistant"}, {"content", nullptr}, {"refusal", "I can't help."}}),
      false}});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kRefused);
  EXPECT_THAT(result.detail, HasSubstr("I can't help."));
  EXPECT_EQ(planner.last_stats().attempts, 1);
}

TEST(VlmPlannerTest, JsonRefusalIsARefusal) {
  FakeChatServer server({Content(R"({"refusal": "No library instruction moves the table."})")});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = planner.Plan("move the table", Observation(), Library());
  EXPECT_EQ(result.status, PlanStatus::kRefused);
  EXPECT_THAT(result.detail, HasSubstr("moves the table"));
}

TEST(VlmPlannerTest, EmptyPlanMeansAlreadySatisfied) {
  FakeChatServer server({Content(R"({"steps": []})")});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kAlreadySatisfied);
  EXPECT_TRUE(result.ok());
  EXPECT_TRUE(result.steps.empty());
}

TEST(VlmPlannerTest, SlowAnswersTimeOutAndAreRetriedUpToMaxAttempts) {
  FakeChatServer server({kHang});
  VlmPlannerConfig config = ConfigFor(server);
  config.timeout_seconds = 0.2;
  config.max_attempts = 3;
  VlmPlanner planner(config);
  const PlanResult result = planner.Plan(kInstruction, SmallObservation(), Library());
  EXPECT_EQ(result.status, PlanStatus::kTimeout);
  EXPECT_THAT(result.detail, HasSubstr("no answer"));
  EXPECT_THAT(result.detail, HasSubstr("gave up after 3 attempt(s)"));
  EXPECT_EQ(planner.last_stats().outcomes,
            (std::vector<std::string>{"timeout", "timeout", "timeout"}));
  EXPECT_EQ(server.WaitForRequests(3).size(), 3u);  // each attempt reached the server
}

TEST(VlmPlannerTest, SlowFirstAnswerIsRetriedAndThenPlans) {
  FakeChatServer server({kHang, Steps({"open the middle drawer"})});
  VlmPlannerConfig config = ConfigFor(server);
  config.timeout_seconds = 0.3;
  config.max_attempts = 10;  // slack in case a busy machine delays a good answer past 0.3 s too
  VlmPlanner planner(config);
  const PlanResult result = planner.Plan(kInstruction, SmallObservation(), Library());
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.detail;
  EXPECT_EQ(result.steps.at(0).fields.at("o"), "middle");
  const std::vector<std::string>& outcomes = planner.last_stats().outcomes;
  ASSERT_GE(outcomes.size(), 2u);
  EXPECT_EQ(outcomes.front(), "timeout");
  EXPECT_EQ(outcomes.back(), "ok");
}

TEST(VlmPlannerTest, TotalBudgetStopsRetriesBeforeMaxAttempts) {
  FakeChatServer server({kHang});
  VlmPlannerConfig config = ConfigFor(server);
  config.timeout_seconds = 0.25;
  config.max_attempts = 20;
  config.total_budget_seconds = 0.6;
  VlmPlanner planner(config);
  const PlanResult result = planner.Plan(kInstruction, SmallObservation(), Library());
  EXPECT_EQ(result.status, PlanStatus::kTimeout);
  EXPECT_THAT(result.detail, HasSubstr("total budget of 0.6 s exhausted"));
  // Attempts last at least their timeouts (0.25 + 0.25 + the 0.1 s left): never more than three.
  EXPECT_GE(planner.last_stats().attempts, 1);
  EXPECT_LE(planner.last_stats().attempts, 3);
}

TEST(VlmPlannerTest, Http500IsATransportErrorAfterRetries) {
  FakeChatServer server({Reply{500, R"({"error": {"message": "model crashed"}})", false}});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kTransportError);
  EXPECT_THAT(result.detail, HasSubstr("HTTP 500"));
  EXPECT_THAT(result.detail, HasSubstr("model crashed"));
  EXPECT_EQ(planner.last_stats().outcomes,
            (std::vector<std::string>{"http_500", "http_500", "http_500"}));
}

TEST(VlmPlannerTest, ClientErrorIsATransportErrorWithoutRetry) {
  FakeChatServer server({Reply{404, R"({"error": {"message": "model 'x' not found"}})", false}});
  VlmPlanner planner(ConfigFor(server));
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kTransportError);
  EXPECT_THAT(result.detail, HasSubstr("HTTP 404"));
  EXPECT_THAT(result.detail, HasSubstr("not found"));
  EXPECT_EQ(planner.last_stats().attempts, 1);
}

TEST(VlmPlannerTest, ServerNotRunningIsATransportError) {
  std::string base_url;
  {
    FakeChatServer server({Content("{}")});
    base_url = server.base_url();
  }  // stopped: nothing listens on the port any more
  VlmPlannerConfig config;
  config.base_url = base_url;
  config.model = "test-vlm";
  VlmPlanner planner(config);
  const PlanResult result = PlanWith(planner);
  EXPECT_EQ(result.status, PlanStatus::kTransportError);
  EXPECT_THAT(result.detail, HasSubstr("cannot reach " + base_url + "/chat/completions"));
  EXPECT_EQ(planner.last_stats().attempts, 1);
}

TEST(VlmPlannerTest, EmptyLibraryIsRejected) {
  VlmPlannerConfig config;
  config.base_url = "http://127.0.0.1:9/v1";
  config.model = "m";
  VlmPlanner planner(config);
  EXPECT_THROW(planner.Plan(kInstruction, Observation(), InstructionLibrary{}),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Interpreting answers without a server.

TEST(VlmPlannerInterpretTest, AcceptsAFencedJsonObject) {
  const PlanResult result = VlmPlanner::InterpretContent(
      "```json\n{\"steps\": [\"open the top drawer\"]}\n```", Library());
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.detail;
  EXPECT_EQ(result.steps.at(0).fields.at("o"), "top");
}

TEST(VlmPlannerInterpretTest, RejectsNonStringStepsAndNonObjects) {
  EXPECT_EQ(VlmPlanner::InterpretContent(R"({"steps": [3]})", Library()).status,
            PlanStatus::kMalformedOutput);
  EXPECT_EQ(VlmPlanner::InterpretContent(R"({"steps": "open the top drawer"})", Library()).status,
            PlanStatus::kMalformedOutput);
  EXPECT_EQ(VlmPlanner::InterpretContent(R"(["open the top drawer"])", Library()).status,
            PlanStatus::kMalformedOutput);
  // A null refusal next to steps is how some servers spell "no refusal".
  EXPECT_EQ(VlmPlanner::InterpretContent(R"({"refusal": null, "steps": ["open the top drawer"]})",
                                         Library())
                .status,
            PlanStatus::kOk);
}

// ---------------------------------------------------------------------------------------------
// Encoding helpers.

TEST(VlmEncodingTest, Base64MatchesRfc4648Vectors) {
  const std::vector<std::pair<std::string, std::string>> vectors = {{"", ""},
                                                                    {"f", "Zg=="},
                                                                    {"fo", "Zm8="},
                                                                    {"foo", "Zm9v"},
                                                                    {"foob", "Zm9vYg=="},
                                                                    {"fooba", "Zm9vYmE="},
                                                                    {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    const std::vector<std::uint8_t> bytes(plain.begin(), plain.end());
    EXPECT_EQ(Base64Encode(bytes), encoded);
    EXPECT_EQ(Base64Decode(encoded), bytes);
  }
  EXPECT_FALSE(Base64Decode("Zm9").has_value());
  EXPECT_FALSE(Base64Decode("Zm=v").has_value());
  EXPECT_FALSE(Base64Decode("Zm9v!A==").has_value());
}

TEST(VlmEncodingTest, DataUrlRejectsABufferOfTheWrongSize) {
  EXPECT_THROW(RgbToPngDataUrl(std::vector<std::uint8_t>(10), 2, 2), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Configuration.

using EnvValues = std::vector<std::pair<std::string, std::string>>;

// Sets the given variables for one test and restores every variable the planner reads.
class ScopedEnvironment {
 public:
  explicit ScopedEnvironment(const EnvValues& values) {
    for (const char* name :
         {"DECOBENCH_VLM_BASE_URL", "DECOBENCH_VLM_MODEL", "DECOBENCH_VLM_API_KEY",
          "OPENAI_API_KEY", "DECOBENCH_VLM_TIMEOUT_SECONDS", "DECOBENCH_VLM_MAX_ATTEMPTS",
          "DECOBENCH_VLM_TOTAL_BUDGET_SECONDS", "DECOBENCH_VLM_RETRY_BACKOFF_SECONDS",
          "DECOBENCH_VLM_MALFORMED_RETRIES", "DECOBENCH_VLM_TEMPERATURE",
          "DECOBENCH_VLM_MAX_TOKENS", "DECOBENCH_VLM_CAMERAS", "DECOBENCH_TEST_VLM_KEY"}) {
      const char* value = std::getenv(name);
      saved_.emplace_back(name, value ? std::optional<std::string>(value) : std::nullopt);
      unsetenv(name);
    }
    for (const auto& [name, value] : values) setenv(name.c_str(), value.c_str(), 1);
  }
  ~ScopedEnvironment() {
    for (const auto& [name, value] : saved_) {
      if (value) {
        setenv(name.c_str(), value->c_str(), 1);
      } else {
        unsetenv(name.c_str());
      }
    }
  }

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

std::string ConfigErrorOf(const std::function<void()>& load) {
  try {
    load();
  } catch (const VlmConfigError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(VlmPlannerConfigTest, FromEnvironmentReadsEveryVariable) {
  ScopedEnvironment env({{"DECOBENCH_VLM_BASE_URL", "http://127.0.0.1:8000/v1"},
                         {"DECOBENCH_VLM_MODEL", "Qwen/Qwen2.5-VL-7B-Instruct"},
                         {"DECOBENCH_VLM_API_KEY", "sk-local"},
                         {"OPENAI_API_KEY", "sk-ignored"},
                         {"DECOBENCH_VLM_TIMEOUT_SECONDS", "12.5"},
                         {"DECOBENCH_VLM_MAX_ATTEMPTS", "4"},
                         {"DECOBENCH_VLM_TOTAL_BUDGET_SECONDS", "40"},
                         {"DECOBENCH_VLM_MAX_TOKENS", "200"},
                         {"DECOBENCH_VLM_CAMERAS", "front, wrist"}});
  const VlmPlannerConfig config = VlmPlannerConfig::FromEnvironment();
  EXPECT_EQ(config.base_url, "http://127.0.0.1:8000/v1");
  EXPECT_EQ(config.model, "Qwen/Qwen2.5-VL-7B-Instruct");
  EXPECT_EQ(config.api_key, "sk-local");
  EXPECT_EQ(config.timeout_seconds, 12.5);
  EXPECT_EQ(config.max_attempts, 4);
  EXPECT_EQ(config.total_budget_seconds, 40);
  EXPECT_EQ(config.max_tokens, 200);
  EXPECT_EQ(config.temperature, 0.0);
  EXPECT_EQ(config.cameras, (std::vector<std::string>{"front", "wrist"}));
}

TEST(VlmPlannerConfigTest, FromEnvironmentFallsBackToOpenAiKeyAndAcceptsAnEmptyKey) {
  {
    ScopedEnvironment env({{"DECOBENCH_VLM_BASE_URL", "https://api.openai.com/v1"},
                           {"DECOBENCH_VLM_MODEL", "gpt-4o"},
                           {"OPENAI_API_KEY", "sk-openai"}});
    EXPECT_EQ(VlmPlannerConfig::FromEnvironment().api_key, "sk-openai");
  }
  ScopedEnvironment env({{"DECOBENCH_VLM_BASE_URL", "http://localhost:11434/v1"},
                         {"DECOBENCH_VLM_MODEL", "llava"},
                         {"DECOBENCH_VLM_API_KEY", ""}});
  EXPECT_EQ(VlmPlannerConfig::FromEnvironment().api_key, "");
}

TEST(VlmPlannerConfigTest, FromEnvironmentNamesTheMissingOrBadVariable) {
  {
    ScopedEnvironment env({{"DECOBENCH_VLM_MODEL", "m"}, {"DECOBENCH_VLM_API_KEY", "k"}});
    EXPECT_THAT(ConfigErrorOf([] { VlmPlannerConfig::FromEnvironment(); }),
                HasSubstr("DECOBENCH_VLM_BASE_URL is not set"));
  }
  {
    ScopedEnvironment env(
        {{"DECOBENCH_VLM_BASE_URL", "http://h/v1"}, {"DECOBENCH_VLM_API_KEY", "k"}});
    EXPECT_THAT(ConfigErrorOf([] { VlmPlannerConfig::FromEnvironment(); }),
                HasSubstr("DECOBENCH_VLM_MODEL is not set"));
  }
  {
    ScopedEnvironment env(
        {{"DECOBENCH_VLM_BASE_URL", "http://h/v1"}, {"DECOBENCH_VLM_MODEL", "m"}});
    const std::string error = ConfigErrorOf([] { VlmPlannerConfig::FromEnvironment(); });
    EXPECT_THAT(error, HasSubstr("DECOBENCH_VLM_API_KEY is not set"));
    EXPECT_THAT(error, HasSubstr("OPENAI_API_KEY"));
  }
  {
    ScopedEnvironment env({{"DECOBENCH_VLM_BASE_URL", "http://h/v1"},
                           {"DECOBENCH_VLM_MODEL", "m"},
                           {"DECOBENCH_VLM_API_KEY", "k"},
                           {"DECOBENCH_VLM_MAX_ATTEMPTS", "three"}});
    EXPECT_THAT(ConfigErrorOf([] { VlmPlannerConfig::FromEnvironment(); }),
                HasSubstr("DECOBENCH_VLM_MAX_ATTEMPTS must be an integer"));
  }
  {
    ScopedEnvironment env({{"DECOBENCH_VLM_BASE_URL", "http://h/v1"},
                           {"DECOBENCH_VLM_MODEL", "m"},
                           {"DECOBENCH_VLM_API_KEY", "k"},
                           {"DECOBENCH_VLM_TIMEOUT_SECONDS", "-1"}});
    EXPECT_THAT(ConfigErrorOf([] { VlmPlannerConfig::FromEnvironment(); }),
                HasSubstr("DECOBENCH_VLM_TIMEOUT_SECONDS must be > 0"));
  }
  {
    ScopedEnvironment env({{"DECOBENCH_VLM_BASE_URL", "localhost:8080"},
                           {"DECOBENCH_VLM_MODEL", "m"},
                           {"DECOBENCH_VLM_API_KEY", "k"}});
    EXPECT_THAT(ConfigErrorOf([] { VlmPlannerConfig::FromEnvironment(); }),
                HasSubstr("DECOBENCH_VLM_BASE_URL \"localhost:8080\" must start with http://"));
  }
}

const fs::path kDataDir = fs::path(DECOBENCH_TEST_DATA_DIR) / "deco";

TEST(VlmPlannerConfigTest, FromFileReadsYamlAndJson) {
  ScopedEnvironment env(EnvValues{{"DECOBENCH_TEST_VLM_KEY", "sk-from-env"}});
  const VlmPlannerConfig yaml = VlmPlannerConfig::FromFile(kDataDir / "vlm_planner.yaml");
  EXPECT_EQ(yaml.base_url, "http://127.0.0.1:8080/v1");
  EXPECT_EQ(yaml.model, "qwen2.5-vl-7b-instruct");
  EXPECT_EQ(yaml.api_key, "sk-from-env");
  EXPECT_EQ(yaml.timeout_seconds, 20);
  EXPECT_EQ(yaml.max_attempts, 2);
  EXPECT_EQ(yaml.total_budget_seconds, 45.5);
  EXPECT_EQ(yaml.malformed_retries, 0);
  EXPECT_EQ(yaml.max_tokens, 256);
  EXPECT_EQ(yaml.cameras, (std::vector<std::string>{"front", "wrist"}));

  const VlmPlannerConfig json_config = VlmPlannerConfig::FromFile(kDataDir / "vlm_planner.json");
  EXPECT_EQ(json_config.base_url, "http://localhost:11434/v1/");
  EXPECT_EQ(json_config.model, "llava:13b");
  EXPECT_EQ(json_config.api_key, "");
  EXPECT_EQ(json_config.timeout_seconds, 30);
  EXPECT_EQ(json_config.max_attempts, 3);  // default
  EXPECT_EQ(json_config.cameras, (std::vector<std::string>{"front"}));
}

TEST(VlmPlannerConfigTest, FromFileIsStrict) {
  ScopedEnvironment env(EnvValues{});
  const fs::path dir = fs::path(::testing::TempDir()) / "vlm_planner_config_test";
  fs::create_directories(dir);
  const auto error_of = [&](const std::string& name, const std::string& text) {
    const fs::path path = dir / name;
    std::ofstream(path) << text;
    return ConfigErrorOf([&] { VlmPlannerConfig::FromFile(path); });
  };
  const std::string base = "base_url: http://127.0.0.1:8080/v1\nmodel: m\n";

  std::string error = error_of("unknown.yaml", base + "timeout: 5\n");
  EXPECT_THAT(error, HasSubstr("unknown.yaml"));
  EXPECT_THAT(error, HasSubstr("timeout"));

  error = error_of("missing.yaml", "base_url: http://127.0.0.1:8080/v1\n");
  EXPECT_THAT(error, HasSubstr("missing.yaml"));
  EXPECT_THAT(error, HasSubstr("model"));

  error = error_of("type.yaml", base + "max_attempts: three\n");
  EXPECT_THAT(error, HasSubstr("max_attempts"));

  error = error_of("fraction.yaml", base + "max_tokens: 2.5\n");
  EXPECT_THAT(error, HasSubstr("max_tokens"));
  EXPECT_THAT(error, HasSubstr("integer"));

  error = error_of("range.yaml", base + "max_attempts: 0\n");
  EXPECT_THAT(error, HasSubstr("range.yaml: max_attempts must be >= 1"));

  error = error_of("both_keys.yaml", base + "api_key: a\napi_key_env: B\n");
  EXPECT_THAT(error, HasSubstr("either api_key or api_key_env"));

  error = error_of("unset_env.yaml", base + "api_key_env: DECOBENCH_TEST_VLM_KEY\n");
  EXPECT_THAT(error, HasSubstr("DECOBENCH_TEST_VLM_KEY, which is not set"));

  error = error_of("cameras.yaml", base + "cameras: front\n");
  EXPECT_THAT(error, HasSubstr("cameras"));

  EXPECT_THAT(ConfigErrorOf([&] { VlmPlannerConfig::FromFile(dir / "absent.yaml"); }),
              HasSubstr("absent.yaml"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace decobench::deco
