// A policy served by another process (e.g. a PyTorch model) over the remote-policy protocol:
// WebSocket + msgpack in the openpi convention (docs/remote_policy.md). The evaluator selects it
// with `--policy remote:ws://host:port[?timeout=S&connect_timeout=S&retries=N&retry_delay=S]`.
// Every failure — no server, a dropped connection, a late, malformed or wrongly shaped reply, a
// server-side error — becomes a PolicyReply status with a detail; nothing throws or hangs.
#pragma once

#include <decobench/policy/policy.h>
#include <decobench/policy/remote_codec.h>
#include <decobench/policy/remote_websocket.h>

#include <memory>
#include <string>

namespace decobench::policy {

// Where the server is and how long to wait for it.
struct RemotePolicyConfig {
  std::string spec;  // the text it was parsed from; the policy's Name()
  std::string host = "127.0.0.1";
  int port = 8000;  // the openpi default
  std::string path = "/";
  double timeout = 60.0;          // seconds to wait for each reply (reset or act)
  double connect_timeout = 10.0;  // seconds per connection attempt (TCP, handshake, metadata)
  int retries = 2;                // further connection attempts after a failed one
  double retry_delay = 1.0;       // seconds between connection attempts
  double max_message_mb = 64.0;   // largest reply accepted, MiB
  // ws://host:port/path.
  std::string Url() const;
};

// True when `spec` selects a remote policy (starts with "remote:").
bool IsRemoteSpec(const std::string& spec);
// Parses "remote:ws://host[:port][/path][?key=value&...]" with the keys timeout,
// connect_timeout, retries, retry_delay and max_message_mb; throws std::invalid_argument naming
// the part that is wrong and the accepted form.
RemotePolicyConfig ParseRemoteSpec(const std::string& spec);

// Counters of one remote policy (for benchmarks and tests).
struct RemoteStats {
  int connections = 0;  // successful connections (handshake + metadata)
  int connection_attempts = 0;
  int acts = 0;                        // act replies received
  double act_seconds = 0.0;            // total wall time of Act() calls that got a reply
  double encode_seconds = 0.0;         // ... of which encoding the observation
  std::size_t last_request_bytes = 0;  // size of the last act message
};

// Not thread-safe. Connects lazily (at the first ResetEpisode) and keeps the connection across
// episodes; after any failure the connection is closed, every further Act() of that episode
// returns the failure, and the next ResetEpisode() connects again.
class RemotePolicy : public Policy {
 public:
  explicit RemotePolicy(RemotePolicyConfig config);
  ~RemotePolicy() override;

  // Connects if needed (bounded retry) and sends reset_episode.
  void ResetEpisode() override;
  // Sends reset_skill; a failure is reported by the next Act().
  void ResetSkill(const std::string& instruction) override;
  // Sends the observation, waits for the keyframe action and validates it strictly.
  PolicyReply Act(const Observation& observation) override;
  // The spec it was made from (so that evaluation logs resume under the same name).
  std::string Name() const override { return config_.spec; }

  const RemotePolicyConfig& config() const { return config_; }
  // The metadata of the current connection (meaningful once connected).
  const remote::Metadata& metadata() const { return metadata_; }
  const RemoteStats& stats() const { return stats_; }
  bool connected() const { return socket_ && socket_->is_open(); }

 private:
  // Connects with retries; false (and failure_ set) when every attempt failed.
  bool EnsureConnected();
  // Sends `request` and receives one binary reply into `reply`; false (failure_ set) otherwise.
  bool RoundTrip(const std::string& request, const char* what, std::string& reply);
  // Records a failure: closes the connection, keeps the reply for the rest of the episode.
  void Fail(PolicyStatus status, std::string detail);

  RemotePolicyConfig config_;
  std::unique_ptr<remote::WebSocketClient> socket_;
  remote::Metadata metadata_;
  std::string instruction_;
  std::optional<PolicyReply> failure_;  // set until the next ResetEpisode
  int episode_acts_ = 0;
  RemoteStats stats_;
};

}  // namespace decobench::policy
