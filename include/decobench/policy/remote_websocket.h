// A blocking WebSocket client for the remote-policy protocol on Boost.Beast (RFC 6455 framing,
// the opening handshake, masking, fragmented messages reassembled, pings answered, close
// handshake): ws:// only, no extensions. Every call is bounded by a deadline, so a silent or
// slow peer can never hang the caller. Not thread-safe.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace decobench::policy::remote {

using Clock = std::chrono::steady_clock;

enum class NetStatus {
  kOk,
  kTimeout,   // the deadline passed first
  kClosed,    // the peer closed or reset the connection, or it was never accepted
  kProtocol,  // the peer broke HTTP or RFC 6455 (bad handshake, bad frame, oversized message)
  kError,     // a local failure (name resolution, socket creation, ...)
};
// "ok", "timeout", "closed", "protocol", "error".
const char* NetStatusName(NetStatus status);

struct NetResult {
  NetStatus status = NetStatus::kOk;
  std::string detail;  // what happened, for anything but kOk
  bool ok() const { return status == NetStatus::kOk; }
};

// One data message.
struct WsMessage {
  bool text = false;    // a text frame (the protocol's error channel) rather than binary
  std::string payload;  // the reassembled message
};

class WebSocketClient {
 public:
  WebSocketClient();
  ~WebSocketClient();
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  // Opens a TCP connection to host:port and performs the opening handshake for `path`
  // (e.g. "/"). Closes any previous connection first.
  NetResult Connect(const std::string& host, int port, const std::string& path,
                    Clock::time_point deadline);
  // Sends one unfragmented message (binary, or text when `text`).
  NetResult Send(std::string_view payload, bool text, Clock::time_point deadline);
  // Receives the next data message, answering pings and skipping pongs on the way. kClosed when
  // the peer sent a close frame (detail holds its code and reason) or dropped the connection;
  // kProtocol when a message would exceed `max_bytes` or a frame breaks RFC 6455. The
  // connection is closed on any failure, kTimeout included (a late reply would be taken for the
  // answer to the next request).
  NetResult Receive(WsMessage& message, std::size_t max_bytes, Clock::time_point deadline);
  // Sends a close frame (best effort, within `grace`) and closes the socket. Idempotent.
  void Close(std::uint16_t code = 1000,
             std::chrono::milliseconds grace = std::chrono::milliseconds(200));
  // Whether the connection is open (connected and not failed or closed since).
  bool is_open() const;

 private:
  struct Impl;  // the Beast stream and its I/O context (Beast stays out of this header)
  void Drop();  // closes the socket without a close frame
  std::unique_ptr<Impl> impl_;
};

// GET `path` over HTTP/1.1 (e.g. "/healthz"); `status` gets the response's status code and
// `body` (when non-null) its body.
NetResult HttpGet(const std::string& host, int port, const std::string& path,
                  Clock::time_point deadline, int& status, std::string* body = nullptr);

}  // namespace decobench::policy::remote
