#include <arpa/inet.h>
#include <decobench/policy/remote_websocket.h>
#include <fmt/format.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <random>

namespace decobench::policy::remote {
namespace {

constexpr std::size_t kMaxHeaderBytes = 16 * 1024;
constexpr std::uint8_t kOpContinuation = 0x0, kOpText = 0x1, kOpBinary = 0x2, kOpClose = 0x8,
                       kOpPing = 0x9, kOpPong = 0xA;

NetResult Fail(NetStatus status, std::string detail) { return {status, std::move(detail)}; }

int MillisUntil(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  // Round up so that a deadline a fraction of a millisecond away still gets one poll.
  return static_cast<int>(std::clamp<long long>(left.count() + 1, 0, 1 << 30));
}

// Waits until `fd` is ready for `events`; kTimeout when the deadline passes first.
NetResult Wait(int fd, short events, Clock::time_point deadline, const char* what) {
  for (;;) {
    if (Clock::now() >= deadline)
      return Fail(NetStatus::kTimeout, fmt::format("{}: timed out", what));
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, MillisUntil(deadline));
    if (r > 0) return {};
    if (r < 0 && errno != EINTR) {
      return Fail(NetStatus::kError, fmt::format("{}: poll: {}", what, std::strerror(errno)));
    }
  }
}

bool IsDisconnect(int err) {
  return err == ECONNRESET || err == EPIPE || err == ECONNREFUSED || err == ENOTCONN ||
         err == ECONNABORTED || err == ETIMEDOUT || err == EHOSTUNREACH || err == ENETUNREACH;
}

NetResult SendAll(int fd, std::string_view data, Clock::time_point deadline, const char* what) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (NetResult w = Wait(fd, POLLOUT, deadline, what); !w.ok()) return w;
      continue;
    }
    const int err = errno;
    return Fail(IsDisconnect(err) ? NetStatus::kClosed : NetStatus::kError,
                fmt::format("{}: {}", what, std::strerror(err)));
  }
  return {};
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// Status code and lower-cased header fields of an HTTP response head (up to the blank line).
struct HttpHead {
  int status = 0;
  std::string reason;
  std::vector<std::pair<std::string, std::string>> fields;
  std::string Field(const std::string& name) const {
    for (const auto& [k, v] : fields) {
      if (k == name) return v;
    }
    return "";
  }
  bool Has(const std::string& name) const {
    return std::any_of(fields.begin(), fields.end(),
                       [&](const auto& f) { return f.first == name; });
  }
};

bool ParseHead(const std::string& head, HttpHead& out) {
  std::size_t pos = head.find("\r\n");
  const std::string line = head.substr(0, pos);
  if (line.rfind("HTTP/1.", 0) != 0 || line.size() < 12) return false;
  try {
    out.status = std::stoi(line.substr(9, 3));
  } catch (const std::exception&) {
    return false;
  }
  out.reason = line.size() > 13 ? line.substr(13) : "";
  while (pos != std::string::npos && pos + 2 < head.size()) {
    const std::size_t next = head.find("\r\n", pos + 2);
    const std::string field =
        head.substr(pos + 2, next == std::string::npos ? std::string::npos : next - pos - 2);
    pos = next;
    if (field.empty()) break;
    const std::size_t colon = field.find(':');
    if (colon == std::string::npos) return false;
    out.fields.emplace_back(Lower(Trim(field.substr(0, colon))), Trim(field.substr(colon + 1)));
  }
  return true;
}

std::string HostHeader(const std::string& host, int port) {
  const bool ipv6 = host.find(':') != std::string::npos;
  return fmt::format("{}{}{}:{}", ipv6 ? "[" : "", host, ipv6 ? "]" : "", port);
}

std::mt19937_64& Rng() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  return rng;
}

}  // namespace

const char* NetStatusName(NetStatus status) {
  switch (status) {
    case NetStatus::kOk:
      return "ok";
    case NetStatus::kTimeout:
      return "timeout";
    case NetStatus::kClosed:
      return "closed";
    case NetStatus::kProtocol:
      return "protocol";
    case NetStatus::kError:
      return "error";
  }
  return "?";
}

NetResult TcpConnect(const std::string& host, int port, Clock::time_point deadline, int& fd) {
  fd = -1;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    return Fail(NetStatus::kError,
                fmt::format("cannot resolve host '{}': {}", host, ::gai_strerror(rc)));
  }
  NetResult last = Fail(NetStatus::kError, fmt::format("no address for host '{}'", host));
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int s =
        ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (s < 0) {
      last = Fail(NetStatus::kError, fmt::format("socket: {}", std::strerror(errno)));
      continue;
    }
    int err = ::connect(s, a->ai_addr, a->ai_addrlen) == 0 ? 0 : errno;
    if (err == EINPROGRESS) {
      if (NetResult w = Wait(s, POLLOUT, deadline, "connect"); !w.ok()) {
        ::close(s);
        last = w;
        if (w.status == NetStatus::kTimeout) break;
        continue;
      }
      socklen_t len = sizeof(err);
      if (::getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
    }
    if (err == 0) {
      const int one = 1;
      ::setsockopt(s, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      ::freeaddrinfo(found);
      fd = s;
      return {};
    }
    ::close(s);
    last = Fail(IsDisconnect(err) ? NetStatus::kClosed : NetStatus::kError,
                fmt::format("connect to {}: {}", HostHeader(host, port), std::strerror(err)));
  }
  ::freeaddrinfo(found);
  return last;
}

NetResult HttpGet(const std::string& host, int port, const std::string& path,
                  Clock::time_point deadline, int& status, std::string* body) {
  status = 0;
  int fd = -1;
  if (NetResult r = TcpConnect(host, port, deadline, fd); !r.ok()) return r;
  const std::string request = fmt::format(
      "GET {} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nUser-Agent: decobench\r\n\r\n", path,
      HostHeader(host, port));
  NetResult r = SendAll(fd, request, deadline, "HTTP request");
  std::string response;
  while (r.ok()) {
    if (r = Wait(fd, POLLIN, deadline, "HTTP response"); !r.ok()) break;
    char chunk[4096];
    const ssize_t n = ::recv(fd, chunk, sizeof(chunk), 0);
    if (n > 0) {
      response.append(chunk, static_cast<std::size_t>(n));
      if (response.size() > (1u << 20)) {
        r = Fail(NetStatus::kProtocol, "HTTP response larger than 1 MiB");
      }
      continue;
    }
    if (n == 0) break;
    if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
    r = Fail(NetStatus::kClosed, fmt::format("HTTP response: {}", std::strerror(errno)));
  }
  ::close(fd);
  if (!r.ok()) return r;
  const std::size_t end = response.find("\r\n\r\n");
  HttpHead head;
  if (end == std::string::npos || !ParseHead(response.substr(0, end + 2), head)) {
    return Fail(NetStatus::kProtocol, "not an HTTP response");
  }
  status = head.status;
  if (body) *body = response.substr(end + 4);
  return {};
}

// ---- WebSocketClient -------------------------------------------------------------------------

WebSocketClient::~WebSocketClient() { Close(1001, std::chrono::milliseconds(50)); }

void WebSocketClient::Drop() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffer_.clear();
  buffer_pos_ = 0;
}

void WebSocketClient::Close(std::uint16_t code, std::chrono::milliseconds grace) {
  if (fd_ < 0) return;
  const char payload[2] = {static_cast<char>(code >> 8), static_cast<char>(code & 0xff)};
  SendFrame(kOpClose, std::string_view(payload, 2), Clock::now() + grace);  // best effort
  Drop();
}

NetResult WebSocketClient::Connect(const std::string& host, int port, const std::string& path,
                                   Clock::time_point deadline) {
  Drop();
  if (NetResult r = TcpConnect(host, port, deadline, fd_); !r.ok()) return r;
  std::string nonce(16, '\0');
  for (char& c : nonce) c = static_cast<char>(Rng()() & 0xff);
  const std::string key = Base64Encode(nonce);
  const std::string request = fmt::format(
      "GET {} HTTP/1.1\r\nHost: {}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: {}\r\nSec-WebSocket-Version: 13\r\nUser-Agent: decobench\r\n\r\n",
      path, HostHeader(host, port), key);
  if (NetResult r = SendAll(fd_, request, deadline, "handshake"); !r.ok()) {
    Drop();
    return r;
  }
  std::size_t end = std::string::npos;
  while ((end = buffer_.find("\r\n\r\n")) == std::string::npos) {
    if (buffer_.size() > kMaxHeaderBytes) {
      Drop();
      return Fail(NetStatus::kProtocol, "handshake: response head larger than 16 KiB");
    }
    if (NetResult r = Fill(deadline); !r.ok()) {
      Drop();
      if (r.status == NetStatus::kClosed) r.detail = "handshake: " + r.detail;
      return r;
    }
  }
  HttpHead head;
  if (!ParseHead(buffer_.substr(0, end + 2), head)) {
    Drop();
    return Fail(NetStatus::kProtocol, "handshake: the server's answer is not an HTTP response");
  }
  auto refuse = [&](std::string why) {
    Drop();
    return Fail(NetStatus::kProtocol, "handshake: " + why);
  };
  if (head.status != 101) {
    return refuse(
        fmt::format("HTTP {} {} instead of 101 Switching Protocols (is a WebSocket "
                    "server listening at path '{}'?)",
                    head.status, head.reason, path));
  }
  if (Lower(head.Field("upgrade")) != "websocket" ||
      Lower(head.Field("connection")).find("upgrade") == std::string::npos) {
    return refuse("the 101 response lacks 'Upgrade: websocket' / 'Connection: Upgrade'");
  }
  if (head.Field("sec-websocket-accept") != WebSocketAccept(key)) {
    return refuse("wrong Sec-WebSocket-Accept");
  }
  if (head.Has("sec-websocket-extensions")) {
    return refuse("the server negotiated an extension the client did not offer");
  }
  buffer_pos_ = end + 4;  // what follows the head is already WebSocket data
  return {};
}

NetResult WebSocketClient::Fill(Clock::time_point deadline) {
  if (fd_ < 0) return Fail(NetStatus::kClosed, "not connected");
  if (buffer_pos_ > 0 && (buffer_pos_ == buffer_.size() || buffer_pos_ > (1u << 20))) {
    buffer_.erase(0, buffer_pos_);
    buffer_pos_ = 0;
  }
  for (;;) {
    char chunk[64 * 1024];
    const ssize_t n = ::recv(fd_, chunk, sizeof(chunk), 0);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      return {};
    }
    if (n == 0) return Fail(NetStatus::kClosed, "the server closed the connection");
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      if (NetResult w = Wait(fd_, POLLIN, deadline, "receive"); !w.ok()) return w;
      continue;
    }
    const int err = errno;
    return Fail(IsDisconnect(err) ? NetStatus::kClosed : NetStatus::kError,
                fmt::format("receive: {}", std::strerror(err)));
  }
}

NetResult WebSocketClient::Need(std::size_t n, Clock::time_point deadline) {
  while (buffer_.size() - buffer_pos_ < n) {
    if (NetResult r = Fill(deadline); !r.ok()) return r;
  }
  return {};
}

NetResult WebSocketClient::SendFrame(std::uint8_t opcode, std::string_view payload,
                                     Clock::time_point deadline) {
  if (fd_ < 0) return Fail(NetStatus::kClosed, "not connected");
  std::string frame;
  frame.reserve(payload.size() + 14);
  frame.push_back(static_cast<char>(0x80 | opcode));  // FIN: never fragmented
  const std::uint64_t n = payload.size();
  if (n < 126) {
    frame.push_back(static_cast<char>(0x80 | n));
  } else if (n <= 0xffff) {
    frame.push_back(static_cast<char>(0x80 | 126));
    frame.push_back(static_cast<char>(n >> 8));
    frame.push_back(static_cast<char>(n & 0xff));
  } else {
    frame.push_back(static_cast<char>(0x80 | 127));
    for (int shift = 56; shift >= 0; shift -= 8) frame.push_back(static_cast<char>(n >> shift));
  }
  // Clients must mask every frame (RFC 6455 §5.3).
  std::uint8_t mask[4];
  const std::uint64_t bits = Rng()();
  for (int i = 0; i < 4; ++i) mask[i] = static_cast<std::uint8_t>(bits >> (8 * i));
  frame.append(reinterpret_cast<const char*>(mask), 4);
  const std::size_t head = frame.size();
  frame.append(payload);
  for (std::size_t i = 0; i < payload.size(); ++i)
    frame[head + i] ^= static_cast<char>(mask[i & 3]);
  NetResult r = SendAll(fd_, frame, deadline, "send");
  if (!r.ok() && r.status != NetStatus::kTimeout) Drop();
  return r;
}

NetResult WebSocketClient::Send(std::string_view payload, bool text, Clock::time_point deadline) {
  NetResult r = SendFrame(text ? kOpText : kOpBinary, payload, deadline);
  // A partly sent frame cannot be resumed: the stream would be out of step.
  if (r.status == NetStatus::kTimeout) Drop();
  return r;
}

NetResult WebSocketClient::Receive(WsMessage& message, std::size_t max_bytes,
                                   Clock::time_point deadline) {
  message = {};
  bool in_message = false;
  auto fail = [&](NetStatus status, std::string detail) {
    if (status == NetStatus::kProtocol) {
      Close(1002, std::chrono::milliseconds(50));
    } else if (status != NetStatus::kTimeout) {
      Drop();
    }
    return Fail(status, std::move(detail));
  };
  for (;;) {
    if (NetResult r = Need(2, deadline); !r.ok()) return fail(r.status, r.detail);
    const auto* p = reinterpret_cast<const std::uint8_t*>(buffer_.data() + buffer_pos_);
    const bool fin = (p[0] & 0x80) != 0;
    const std::uint8_t opcode = p[0] & 0x0f;
    if ((p[0] & 0x70) != 0) return fail(NetStatus::kProtocol, "frame with reserved bits set");
    if ((p[1] & 0x80) != 0) return fail(NetStatus::kProtocol, "the server masked a frame");
    std::uint64_t length = p[1] & 0x7f;
    std::size_t head = 2;
    if (length == 126) head = 4;
    if (length == 127) head = 10;
    if (NetResult r = Need(head, deadline); !r.ok()) return fail(r.status, r.detail);
    p = reinterpret_cast<const std::uint8_t*>(buffer_.data() + buffer_pos_);
    if (head == 4) length = (std::uint64_t{p[2]} << 8) | p[3];
    if (head == 10) {
      length = 0;
      for (int i = 0; i < 8; ++i) length = (length << 8) | p[2 + i];
      if (length >> 63) return fail(NetStatus::kProtocol, "frame length with the top bit set");
    }
    const bool control = (opcode & 0x8) != 0;
    if (control && (!fin || length > 125)) {
      return fail(NetStatus::kProtocol, "fragmented or oversized control frame");
    }
    if (!control && message.payload.size() + length > max_bytes) {
      return fail(NetStatus::kProtocol,
                  fmt::format("a message of more than {} bytes (limit {} bytes)",
                              message.payload.size() + length, max_bytes));
    }
    if (NetResult r = Need(head + length, deadline); !r.ok()) return fail(r.status, r.detail);
    const std::string_view payload(buffer_.data() + buffer_pos_ + head, length);
    buffer_pos_ += head + length;
    switch (opcode) {
      case kOpPing: {
        const std::string copy(payload);
        if (NetResult r = SendFrame(kOpPong, copy, deadline); !r.ok())
          return fail(r.status, r.detail);
        break;
      }
      case kOpPong:
        break;
      case kOpClose: {
        std::string detail = "the server closed the connection";
        if (payload.size() >= 2) {
          const int code =
              (static_cast<std::uint8_t>(payload[0]) << 8) | static_cast<std::uint8_t>(payload[1]);
          detail += fmt::format(" (code {}{}{})", code, payload.size() > 2 ? ": " : "",
                                payload.substr(2));
        }
        const std::string echo(payload.substr(0, std::min<std::size_t>(payload.size(), 2)));
        SendFrame(kOpClose, echo, std::min(deadline, Clock::now() + std::chrono::milliseconds(50)));
        return fail(NetStatus::kClosed, detail);
      }
      case kOpText:
      case kOpBinary:
        if (in_message) return fail(NetStatus::kProtocol, "a new message inside a fragmented one");
        in_message = true;
        message.text = opcode == kOpText;
        message.payload.append(payload);
        if (fin) return {};
        break;
      case kOpContinuation:
        if (!in_message)
          return fail(NetStatus::kProtocol, "a continuation frame outside a message");
        message.payload.append(payload);
        if (fin) return {};
        break;
      default:
        return fail(NetStatus::kProtocol, fmt::format("unknown opcode {}", opcode));
    }
  }
}

// ---- SHA-1, base64 ---------------------------------------------------------------------------

std::array<std::uint8_t, 20> Sha1(std::string_view data) {
  std::uint32_t h[5] = {0x67452301, 0xEFCDAB89, 0x98BADCFE, 0x10325476, 0xC3D2E1F0};
  std::string msg(data);
  const std::uint64_t bits = static_cast<std::uint64_t>(data.size()) * 8;
  msg.push_back(static_cast<char>(0x80));
  while (msg.size() % 64 != 56) msg.push_back('\0');
  for (int shift = 56; shift >= 0; shift -= 8) msg.push_back(static_cast<char>(bits >> shift));
  auto rotl = [](std::uint32_t x, int n) { return (x << n) | (x >> (32 - n)); };
  for (std::size_t block = 0; block < msg.size(); block += 64) {
    std::uint32_t w[80];
    for (int i = 0; i < 16; ++i) {
      const auto* b = reinterpret_cast<const std::uint8_t*>(msg.data() + block + 4 * i);
      w[i] = (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) |
             (std::uint32_t{b[2]} << 8) | b[3];
    }
    for (int i = 16; i < 80; ++i) w[i] = rotl(w[i - 3] ^ w[i - 8] ^ w[i - 14] ^ w[i - 16], 1);
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4];
    for (int i = 0; i < 80; ++i) {
      std::uint32_t f, k;
      if (i < 20) {
        f = (b & c) | (~b & d), k = 0x5A827999;
      } else if (i < 40) {
        f = b ^ c ^ d, k = 0x6ED9EBA1;
      } else if (i < 60) {
        f = (b & c) | (b & d) | (c & d), k = 0x8F1BBCDC;
      } else {
        f = b ^ c ^ d, k = 0xCA62C1D6;
      }
      const std::uint32_t t = rotl(a, 5) + f + e + k + w[i];
      e = d, d = c, c = rotl(b, 30), b = a, a = t;
    }
    h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e;
  }
  std::array<std::uint8_t, 20> out;
  for (int i = 0; i < 20; ++i) out[i] = static_cast<std::uint8_t>(h[i / 4] >> (24 - 8 * (i % 4)));
  return out;
}

std::string Base64Encode(std::string_view data) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const std::uint32_t v = (static_cast<std::uint8_t>(data[i]) << 16) |
                            (static_cast<std::uint8_t>(data[i + 1]) << 8) |
                            static_cast<std::uint8_t>(data[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
  }
  if (i < data.size()) {
    std::uint32_t v = static_cast<std::uint8_t>(data[i]) << 16;
    if (i + 1 < data.size()) v |= static_cast<std::uint8_t>(data[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string WebSocketAccept(std::string_view key) {
  const auto digest = Sha1(std::string(key) + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11");
  return Base64Encode(
      std::string_view(reinterpret_cast<const char*>(digest.data()), digest.size()));
}

}  // namespace decobench::policy::remote
