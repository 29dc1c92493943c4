// A small blocking WebSocket client (RFC 6455) over POSIX TCP sockets for the remote-policy
// protocol: ws:// only, no extensions, client frames masked, fragmented messages reassembled,
// pings answered. Every call is bounded by a deadline, so a silent or slow peer can never hang
// the caller. Not thread-safe.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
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
  WebSocketClient() = default;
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
  // kProtocol when a message would exceed `max_bytes`. The connection is closed on any failure
  // except kTimeout (the caller decides whether a late reply is still wanted).
  NetResult Receive(WsMessage& message, std::size_t max_bytes, Clock::time_point deadline);
  // Sends a close frame (best effort, within `grace`) and closes the socket. Idempotent.
  void Close(std::uint16_t code = 1000,
             std::chrono::milliseconds grace = std::chrono::milliseconds(200));
  bool is_open() const { return fd_ >= 0; }

 private:
  NetResult SendFrame(std::uint8_t opcode, std::string_view payload, Clock::time_point deadline);
  // Appends at least one byte from the socket to buffer_.
  NetResult Fill(Clock::time_point deadline);
  // Makes buffer_ hold at least `n` unconsumed bytes.
  NetResult Need(std::size_t n, Clock::time_point deadline);
  void Drop();  // closes the socket without a close frame

  int fd_ = -1;
  std::string buffer_;  // bytes received and not yet consumed, from buffer_pos_ on
  std::size_t buffer_pos_ = 0;
};

// Opens a TCP connection to host:port with a deadline (non-blocking connect); `fd` is a
// non-blocking socket with TCP_NODELAY on success.
NetResult TcpConnect(const std::string& host, int port, Clock::time_point deadline, int& fd);

// GET `path` over HTTP/1.1 (e.g. "/healthz"); `status` gets the response's status code and
// `body` (when non-null) its body.
NetResult HttpGet(const std::string& host, int port, const std::string& path,
                  Clock::time_point deadline, int& status, std::string* body = nullptr);

// SHA-1 digest (the opening handshake's accept key needs it).
std::array<std::uint8_t, 20> Sha1(std::string_view data);
// Standard base64 with padding.
std::string Base64Encode(std::string_view data);
// The Sec-WebSocket-Accept value a server must answer for Sec-WebSocket-Key `key`.
std::string WebSocketAccept(std::string_view key);

}  // namespace decobench::policy::remote
