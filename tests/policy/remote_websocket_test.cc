// The Beast WebSocket client's read path on server bytes made by hand (through an in-memory
// handshake, src/policy/websocket_replay.h): messages, fragments, pings, close frames, the
// message limit and frames that break RFC 6455; and the client on loopback sockets against a
// server that answers plain HTTP or nothing.
#include <arpa/inet.h>
#include <decobench/policy/remote_websocket.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <thread>

#include "../../src/policy/websocket_replay.h"

namespace decobench::policy::remote {
namespace {

using internal::ReplayServerBytes;
using testing::HasSubstr;

// An unmasked server frame.
std::string Frame(int opcode, const std::string& payload, bool fin = true, int rsv = 0) {
  std::string f;
  f.push_back(static_cast<char>((fin ? 0x80 : 0) | (rsv << 4) | opcode));
  if (payload.size() < 126) {
    f.push_back(static_cast<char>(payload.size()));
  } else {
    f.push_back(126);
    f.push_back(static_cast<char>(payload.size() >> 8));
    f.push_back(static_cast<char>(payload.size() & 0xff));
  }
  return f + payload;
}

TEST(WebSocketReadTest, BinaryAndTextMessagesInOrder) {
  const auto reads = ReplayServerBytes(Frame(2, "abc") + Frame(1, "error text"), 1024);
  ASSERT_EQ(reads.size(), 3u);
  ASSERT_TRUE(reads[0].result.ok()) << reads[0].result.detail;
  EXPECT_EQ(reads[0].message.payload, "abc");
  EXPECT_FALSE(reads[0].message.text);
  ASSERT_TRUE(reads[1].result.ok()) << reads[1].result.detail;
  EXPECT_EQ(reads[1].message.payload, "error text");
  EXPECT_TRUE(reads[1].message.text);
  EXPECT_EQ(reads[2].result.status, NetStatus::kClosed);  // then the server went away
  EXPECT_EQ(reads[2].result.detail, "the server closed the connection");
}

TEST(WebSocketReadTest, FragmentsAreReassembledAndPingsAnswered) {
  const std::string bytes = Frame(2, "ab", false) + Frame(9, "ping") + Frame(0, "cd", false) +
                            Frame(10, "unsolicited pong") + Frame(0, "ef");
  const auto reads = ReplayServerBytes(bytes, 1024);
  ASSERT_FALSE(reads.empty());
  ASSERT_TRUE(reads[0].result.ok()) << reads[0].result.detail;
  EXPECT_EQ(reads[0].message.payload, "abcdef");
}

TEST(WebSocketReadTest, CloseFrameGivesItsCodeAndReason) {
  const std::string close = std::string("\x03\xf3", 2) + "fault injection: close";  // 1011
  const auto reads = ReplayServerBytes(Frame(8, close), 1024);
  ASSERT_EQ(reads.size(), 1u);
  EXPECT_EQ(reads[0].result.status, NetStatus::kClosed);
  EXPECT_EQ(reads[0].result.detail,
            "the server closed the connection (code 1011: fault injection: close)");
}

TEST(WebSocketReadTest, MessageOverTheLimitIsAProtocolError) {
  const auto fits = ReplayServerBytes(Frame(2, std::string(16, 'x')), 16);
  ASSERT_TRUE(fits[0].result.ok()) << fits[0].result.detail;
  // Over the limit in one frame, and over it only once the fragments add up.
  for (const std::string& bytes :
       {Frame(2, std::string(17, 'x')),
        Frame(2, std::string(10, 'x'), false) + Frame(0, std::string(10, 'x'))}) {
    const auto reads = ReplayServerBytes(bytes, 16);
    ASSERT_EQ(reads.size(), 1u);
    EXPECT_EQ(reads[0].result.status, NetStatus::kProtocol);
    EXPECT_EQ(reads[0].result.detail, "a message larger than the limit of 16 bytes");
  }
}

TEST(WebSocketReadTest, FramesThatBreakTheProtocolAreProtocolErrors) {
  const std::string masked = std::string("\x82\x83\x01\x02\x03\x04", 6) + "abc";
  for (const std::string& bytes :
       {masked, Frame(2, "abc", true, 4), Frame(3, "reserved opcode"), Frame(0, "orphan"),
        Frame(2, "a", false) + Frame(2, "new message inside"), Frame(9, "ping", false),
        Frame(9, std::string(126, 'p'))}) {
    const auto reads = ReplayServerBytes(bytes, 1024);
    ASSERT_EQ(reads.size(), 1u);
    EXPECT_EQ(reads[0].result.status, NetStatus::kProtocol) << reads[0].result.detail;
    EXPECT_THAT(reads[0].result.detail, HasSubstr("receive: "));
  }
}

TEST(WebSocketReadTest, TruncatedFrameIsADisconnect) {
  const auto reads = ReplayServerBytes(Frame(2, "abcdef").substr(0, 5), 1024);
  ASSERT_EQ(reads.size(), 1u);
  EXPECT_EQ(reads[0].result.status, NetStatus::kClosed);
}

// A loopback listener on a free port.
struct Listener {
  Listener() {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd, 4) != 0)
      throw std::runtime_error("listen");
    socklen_t len = sizeof(addr);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    port = ntohs(addr.sin_port);
  }
  ~Listener() { ::close(fd); }
  int fd = -1;
  int port = 0;
};

TEST(WebSocketClientTest, PlainHttpServerIsAProtocolErrorNamingTheStatus) {
  Listener listener;
  std::thread server([&] {
    const int c = ::accept(listener.fd, nullptr, nullptr);
    char request[4096];
    std::string head;
    while (head.find("\r\n\r\n") == std::string::npos) {
      const ssize_t n = ::recv(c, request, sizeof(request), 0);
      if (n <= 0) break;
      head.append(request, static_cast<size_t>(n));
    }
    const std::string answer = "HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\n\r\n";
    ::send(c, answer.data(), answer.size(), MSG_NOSIGNAL);
    ::close(c);
  });
  WebSocketClient client;
  const NetResult r = client.Connect("127.0.0.1", listener.port, "/policy",
                                     Clock::now() + std::chrono::seconds(10));
  server.join();
  EXPECT_EQ(r.status, NetStatus::kProtocol);
  EXPECT_THAT(r.detail, HasSubstr("handshake: HTTP 404 Not Found instead of 101"));
  EXPECT_THAT(r.detail, HasSubstr("'/policy'"));
  EXPECT_FALSE(client.is_open());
}

TEST(WebSocketClientTest, SilentServerTimesOutAndUnusedClientReportsNotConnected) {
  Listener listener;  // the kernel completes the TCP handshake; nobody answers the upgrade
  WebSocketClient client;
  const auto t0 = Clock::now();
  const NetResult r = client.Connect("127.0.0.1", listener.port, "/",
                                     Clock::now() + std::chrono::milliseconds(300));
  EXPECT_EQ(r.status, NetStatus::kTimeout);
  EXPECT_EQ(r.detail, "handshake: timed out");
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(5));
  WsMessage m;
  EXPECT_EQ(client.Receive(m, 16, Clock::now()).status, NetStatus::kClosed);
  EXPECT_EQ(client.Send("x", false, Clock::now()).status, NetStatus::kClosed);
  client.Close();  // idempotent
}

}  // namespace
}  // namespace decobench::policy::remote
