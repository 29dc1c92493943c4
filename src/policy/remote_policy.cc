#include <decobench/policy/remote_policy.h>
#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace decobench::policy {
namespace {

using remote::Clock;
using remote::NetResult;
using remote::NetStatus;

constexpr const char* kSpecForm =
    "remote:ws://HOST[:PORT][/PATH][?timeout=S&connect_timeout=S&retries=N&retry_delay=S&"
    "max_message_mb=M]";

Clock::time_point After(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

[[noreturn]] void BadSpec(const std::string& spec, const std::string& why) {
  throw std::invalid_argument(
      fmt::format("--policy '{}': {}; expected {} (docs/remote_policy.md)", spec, why, kSpecForm));
}

double ParseNumber(const std::string& spec, const std::string& key, const std::string& text,
                   double min, double max) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < min ||
      v > max) {
    BadSpec(spec, fmt::format("{}='{}' is not a number in [{}, {}]", key, text, min, max));
  }
  return v;
}

// A server's text-frame error on one line: its last line (a traceback's exception) first, then
// the whole text, capped.
std::string ServerError(const std::string& text) {
  std::string flat, last;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, end - start);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) {
      flat += (flat.empty() ? "" : " | ") + line;
      last = line;
    }
    start = end + 1;
  }
  if (flat.size() > 4000) flat = flat.substr(0, 4000) + " ...";
  if (last == flat) return "server error: " + last;
  return fmt::format("server error: {} (full message: {})", last.substr(0, 500), flat);
}

PolicyStatus StatusOf(NetStatus status) {
  switch (status) {
    case NetStatus::kTimeout:
      return PolicyStatus::kTimeout;
    case NetStatus::kClosed:
      return PolicyStatus::kDisconnected;
    case NetStatus::kProtocol:
      return PolicyStatus::kMalformed;
    default:
      return PolicyStatus::kError;
  }
}

}  // namespace

std::string RemotePolicyConfig::Url() const {
  const bool ipv6 = host.find(':') != std::string::npos;
  return fmt::format("ws://{}{}{}:{}{}", ipv6 ? "[" : "", host, ipv6 ? "]" : "", port, path);
}

bool IsRemoteSpec(const std::string& spec) { return spec.rfind("remote:", 0) == 0; }

RemotePolicyConfig ParseRemoteSpec(const std::string& spec) {
  if (!IsRemoteSpec(spec)) BadSpec(spec, "does not start with 'remote:'");
  RemotePolicyConfig c;
  c.spec = spec;
  std::string rest = spec.substr(7);
  if (rest.rfind("wss://", 0) == 0) BadSpec(spec, "wss:// (TLS) is not supported; use ws://");
  if (rest.rfind("ws://", 0) != 0) BadSpec(spec, "the URL must start with ws://");
  rest = rest.substr(5);
  std::string query;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  std::string authority = rest;
  if (const auto slash = rest.find('/'); slash != std::string::npos) {
    authority = rest.substr(0, slash);
    c.path = rest.substr(slash);
  }
  std::string port;
  if (!authority.empty() && authority[0] == '[') {  // [IPv6]:port
    const auto close = authority.find(']');
    if (close == std::string::npos) BadSpec(spec, "unterminated [IPv6] host");
    c.host = authority.substr(1, close - 1);
    const std::string after = authority.substr(close + 1);
    if (!after.empty()) {
      if (after[0] != ':') BadSpec(spec, "expected ':PORT' after the [IPv6] host");
      port = after.substr(1);
      if (port.empty()) BadSpec(spec, "empty port");
    }
  } else if (const auto colon = authority.find(':'); colon != std::string::npos) {
    c.host = authority.substr(0, colon);
    port = authority.substr(colon + 1);
    if (port.empty()) BadSpec(spec, "empty port");
  } else {
    c.host = authority;
  }
  if (c.host.empty()) BadSpec(spec, "no host");
  if (!port.empty()) {
    c.port = static_cast<int>(ParseNumber(spec, "port", port, 1, 65535));
    if (port.find_first_not_of("0123456789") != std::string::npos) {
      BadSpec(spec, fmt::format("port '{}' is not an integer", port));
    }
  }
  std::size_t pos = 0;
  while (!query.empty() && pos <= query.size()) {
    const auto amp = query.find('&', pos);
    const std::string item =
        query.substr(pos, amp == std::string::npos ? std::string::npos : amp - pos);
    pos = amp == std::string::npos ? query.size() + 1 : amp + 1;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      BadSpec(spec, fmt::format("query item '{}' is not key=value", item));
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "timeout") {
      c.timeout = ParseNumber(spec, key, value, 0.001, 86400);
    } else if (key == "connect_timeout") {
      c.connect_timeout = ParseNumber(spec, key, value, 0.001, 86400);
    } else if (key == "retries") {
      c.retries = static_cast<int>(ParseNumber(spec, key, value, 0, 100));
      if (value.find_first_not_of("0123456789") != std::string::npos) {
        BadSpec(spec, fmt::format("retries='{}' is not an integer", value));
      }
    } else if (key == "retry_delay") {
      c.retry_delay = ParseNumber(spec, key, value, 0, 3600);
    } else if (key == "max_message_mb") {
      c.max_message_mb = ParseNumber(spec, key, value, 0.001, 4096);
    } else {
      BadSpec(spec, fmt::format("unknown query key '{}' (known: timeout, connect_timeout, "
                                "retries, retry_delay, max_message_mb)",
                                key));
    }
  }
  return c;
}

RemotePolicy::RemotePolicy(RemotePolicyConfig config) : config_(std::move(config)) {}

RemotePolicy::~RemotePolicy() = default;

void RemotePolicy::Fail(PolicyStatus status, std::string detail) {
  if (socket_) socket_->Close(1000, std::chrono::milliseconds(50));
  PolicyReply reply;
  reply.status = status;
  reply.detail = fmt::format("{}: {}", config_.Url(), detail);
  failure_ = std::move(reply);
}

bool RemotePolicy::EnsureConnected() {
  if (connected()) return true;
  if (!socket_) socket_ = std::make_unique<remote::WebSocketClient>();
  const int attempts = 1 + config_.retries;
  NetResult last;
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    if (attempt > 1 && config_.retry_delay > 0) {
      // Bounded back-off between attempts: the server may still be starting.
      std::this_thread::sleep_for(std::chrono::duration<double>(config_.retry_delay));
    }
    ++stats_.connection_attempts;
    const Clock::time_point deadline = After(config_.connect_timeout);
    last = socket_->Connect(config_.host, config_.port, config_.path, deadline);
    if (!last.ok()) continue;
    remote::WsMessage hello;
    last = socket_->Receive(hello, static_cast<std::size_t>(config_.max_message_mb * 1048576),
                            deadline);
    if (!last.ok()) {
      if (last.status == NetStatus::kTimeout) {
        last.detail =
            fmt::format("no metadata within connect_timeout={} s", config_.connect_timeout);
      }
      socket_->Close();
      continue;
    }
    if (hello.text) {
      socket_->Close();
      Fail(PolicyStatus::kError, "on connect: " + ServerError(hello.payload));
      return false;
    }
    if (std::string err = remote::DecodeMetadata(hello.payload, metadata_); !err.empty()) {
      // A server that speaks something else will not change its mind: no retry.
      Fail(PolicyStatus::kMalformed, err);
      return false;
    }
    ++stats_.connections;
    return true;
  }
  Fail(last.status == NetStatus::kTimeout ? PolicyStatus::kTimeout : PolicyStatus::kDisconnected,
       fmt::format("cannot connect ({} attempt{}, connect_timeout={} s): {}", attempts,
                   attempts == 1 ? "" : "s", config_.connect_timeout, last.detail));
  return false;
}

bool RemotePolicy::RoundTrip(const std::string& request, const char* what, std::string& reply) {
  const Clock::time_point deadline = After(config_.timeout);
  NetResult r = socket_->Send(request, false, deadline);
  if (!r.ok()) {
    Fail(StatusOf(r.status), fmt::format("{}: sending the request: {}", what, r.detail));
    return false;
  }
  remote::WsMessage message;
  r = socket_->Receive(message, static_cast<std::size_t>(config_.max_message_mb * 1048576),
                       deadline);
  if (r.status == NetStatus::kTimeout) {
    // A late reply would be taken for the answer to the next request: drop the connection.
    Fail(PolicyStatus::kTimeout,
         fmt::format("{}: no reply within timeout={} s (raise it with ?timeout=S)", what,
                     config_.timeout));
    return false;
  }
  if (!r.ok()) {
    Fail(StatusOf(r.status), fmt::format("{}: {}", what, r.detail));
    return false;
  }
  if (message.text) {
    Fail(PolicyStatus::kError, fmt::format("{}: {}", what, ServerError(message.payload)));
    return false;
  }
  reply = std::move(message.payload);
  return true;
}

void RemotePolicy::ResetEpisode() {
  failure_.reset();
  episode_acts_ = 0;
  instruction_.clear();
  try {
    if (!EnsureConnected()) return;
    std::string reply;
    if (!RoundTrip(remote::EncodeResetEpisode(), "reset_episode", reply)) return;
    if (std::string err = remote::DecodeResetReply(reply); !err.empty()) {
      Fail(PolicyStatus::kMalformed, "reset_episode: " + err);
    }
  } catch (const std::exception& e) {
    Fail(PolicyStatus::kError, fmt::format("reset_episode: {}", e.what()));
  }
}

void RemotePolicy::ResetSkill(const std::string& instruction) {
  instruction_ = instruction;
  if (failure_) return;
  try {
    if (!connected()) {
      Fail(PolicyStatus::kDisconnected, "reset_skill: not connected (call ResetEpisode first)");
      return;
    }
    std::string reply;
    if (!RoundTrip(remote::EncodeResetSkill(instruction), "reset_skill", reply)) return;
    if (std::string err = remote::DecodeResetReply(reply); !err.empty()) {
      Fail(PolicyStatus::kMalformed, "reset_skill: " + err);
    }
  } catch (const std::exception& e) {
    Fail(PolicyStatus::kError, fmt::format("reset_skill: {}", e.what()));
  }
}

PolicyReply RemotePolicy::Act(const Observation& observation) {
  if (failure_) return *failure_;
  try {
    if (!connected()) {
      Fail(PolicyStatus::kDisconnected, "act: not connected (call ResetEpisode first)");
      return *failure_;
    }
    const Clock::time_point t0 = Clock::now();
    const std::string what = fmt::format("act #{}", episode_acts_ + 1);
    std::string request;
    const std::vector<std::string>* keys =
        metadata_.observation_keys ? &*metadata_.observation_keys : nullptr;
    if (std::string err = remote::EncodeAct(instruction_, observation, keys, request);
        !err.empty()) {
      Fail(PolicyStatus::kError, fmt::format("{}: {}", what, err));
      return *failure_;
    }
    stats_.encode_seconds += Seconds(t0);
    stats_.last_request_bytes = request.size();
    std::string bytes;
    if (!RoundTrip(request, what.c_str(), bytes)) return *failure_;
    PolicyReply reply;
    if (std::string err = remote::DecodeActionReply(bytes, reply.action); !err.empty()) {
      Fail(PolicyStatus::kMalformed, fmt::format("{}: {}", what, err));
      return *failure_;
    }
    ++episode_acts_;
    ++stats_.acts;
    stats_.act_seconds += Seconds(t0);
    return reply;
  } catch (const std::exception& e) {
    Fail(PolicyStatus::kError, fmt::format("act: {}", e.what()));
    return *failure_;
  }
}

}  // namespace decobench::policy
