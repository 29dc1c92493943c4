#include <decobench/policy/remote_websocket.h>
#include <fmt/format.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/http.hpp>
#include <optional>

#include "websocket_session.h"

namespace decobench::policy::remote {
namespace {

namespace net = boost::asio;
namespace http = boost::beast::http;
using tcp = net::ip::tcp;
using internal::beast::error_code;
namespace websocket = internal::websocket;

NetResult Fail(NetStatus status, std::string detail) { return {status, std::move(detail)}; }

std::string HostHeader(const std::string& host, int port) {
  const bool ipv6 = host.find(':') != std::string::npos;
  return fmt::format("{}{}{}:{}", ipv6 ? "[" : "", host, ipv6 ? "]" : "", port);
}

// Runs `ioc` until `done` or until the deadline; on the deadline calls `abort` (which closes the
// socket, so that every pending operation completes with an error), drains the handlers and
// returns false.
template <class Abort>
bool RunUntil(net::io_context& ioc, const bool& done, Clock::time_point deadline, Abort abort) {
  ioc.restart();
  while (!done) {
    if (Clock::now() >= deadline || ioc.run_one_until(deadline) == 0) break;
  }
  if (done) return true;
  abort();
  ioc.restart();
  ioc.run();
  return false;
}

NetResult Timeout(const char* what) {
  return Fail(NetStatus::kTimeout, fmt::format("{}: timed out", what));
}

// Resolves and connects `socket` to host:port within the deadline (TCP_NODELAY on success).
NetResult ConnectTcp(net::io_context& ioc, tcp::socket& socket, const std::string& host, int port,
                     Clock::time_point deadline) {
  tcp::resolver resolver(ioc);
  bool done = false;
  error_code ec;
  tcp::resolver::results_type endpoints;
  resolver.async_resolve(host, std::to_string(port),
                         [&](const error_code& e, tcp::resolver::results_type r) {
                           ec = e;
                           endpoints = std::move(r);
                           done = true;
                         });
  if (!RunUntil(ioc, done, deadline, [&] { resolver.cancel(); })) return Timeout("resolve");
  if (ec) {
    return Fail(NetStatus::kError, fmt::format("cannot resolve host '{}': {}", host, ec.message()));
  }
  done = false;
  net::async_connect(socket, endpoints, [&](const error_code& e, const tcp::endpoint&) {
    ec = e;
    done = true;
  });
  if (!RunUntil(ioc, done, deadline, [&] { socket.close(); })) return Timeout("connect");
  if (ec) {
    NetResult r = internal::TransportError(ec, "connect");
    r.detail = fmt::format("connect to {}: {}", HostHeader(host, port), ec.message());
    return r;
  }
  socket.set_option(tcp::no_delay(true), ec);
  return {};
}

}  // namespace

namespace internal {

NetResult TransportError(const error_code& ec, const char* what) {
  if (ec == net::error::eof || ec == net::error::connection_reset ||
      ec == net::error::broken_pipe || ec == net::error::connection_refused ||
      ec == net::error::connection_aborted || ec == net::error::not_connected ||
      ec == net::error::host_unreachable || ec == net::error::network_unreachable ||
      ec == net::error::timed_out || ec == websocket::error::closed) {
    if (ec == net::error::eof) {
      return Fail(NetStatus::kClosed, fmt::format("{}: the server closed the connection", what));
    }
    return Fail(NetStatus::kClosed, fmt::format("{}: {}", what, ec.message()));
  }
  // Beast's WebSocket and HTTP errors are what the peer sent that breaks RFC 6455 or HTTP.
  if (ec.category() == websocket::make_error_code(websocket::error::bad_opcode).category() ||
      ec.category() == http::make_error_code(http::error::bad_version).category()) {
    return Fail(NetStatus::kProtocol, fmt::format("{}: {}", what, ec.message()));
  }
  return Fail(NetStatus::kError, fmt::format("{}: {}", what, ec.message()));
}

NetResult ReadOutcome(const error_code& ec, const websocket::close_reason& reason, bool text,
                      std::size_t max_bytes, beast::flat_buffer& buffer, WsMessage& message) {
  message = {};
  if (!ec) {
    message.text = text;
    message.payload = beast::buffers_to_string(buffer.data());
    buffer.consume(buffer.size());
    return {};
  }
  buffer.consume(buffer.size());
  if (ec == websocket::error::closed) {
    std::string detail = "the server closed the connection";
    if (reason.code != websocket::close_code::none) {
      detail += fmt::format(" (code {}{}{})", static_cast<int>(reason.code),
                            reason.reason.empty() ? "" : ": ", reason.reason.c_str());
    }
    return Fail(NetStatus::kClosed, detail);
  }
  if (ec == websocket::error::message_too_big || ec == websocket::error::buffer_overflow) {
    return Fail(NetStatus::kProtocol,
                fmt::format("a message larger than the limit of {} bytes", max_bytes));
  }
  if (ec == net::error::eof) return Fail(NetStatus::kClosed, "the server closed the connection");
  return TransportError(ec, "receive");
}

}  // namespace internal

struct WebSocketClient::Impl {
  net::io_context ioc;
  std::optional<websocket::stream<tcp::socket>> ws;
  internal::beast::flat_buffer buffer;
  bool open = false;

  // Closes the socket without a close frame; pending operations complete with an error.
  void Abort() {
    error_code ignored;
    if (ws) ws->next_layer().close(ignored);
  }
};

WebSocketClient::WebSocketClient() : impl_(std::make_unique<Impl>()) {}

WebSocketClient::~WebSocketClient() { Close(1001, std::chrono::milliseconds(50)); }

bool WebSocketClient::is_open() const { return impl_->open; }

void WebSocketClient::Drop() {
  impl_->Abort();
  impl_->ioc.restart();
  impl_->ioc.run();  // lets aborted operations finish before the stream goes
  impl_->ws.reset();
  impl_->buffer.consume(impl_->buffer.size());
  impl_->open = false;
}

void WebSocketClient::Close(std::uint16_t code, std::chrono::milliseconds grace) {
  if (!impl_->open) {
    if (impl_->ws) Drop();
    return;
  }
  // Best effort: send the close frame and wait (within `grace`) for the server's echo.
  bool done = false;
  impl_->ws->async_close(websocket::close_reason(code), [&](const error_code&) { done = true; });
  RunUntil(impl_->ioc, done, Clock::now() + grace, [&] { impl_->Abort(); });
  Drop();
}

NetResult WebSocketClient::Connect(const std::string& host, int port, const std::string& path,
                                   Clock::time_point deadline) {
  Drop();
  impl_->ws.emplace(impl_->ioc);
  if (NetResult r = ConnectTcp(impl_->ioc, impl_->ws->next_layer(), host, port, deadline);
      !r.ok()) {
    Drop();
    return r;
  }
  internal::ConfigureClient(*impl_->ws);
  websocket::response_type response;
  bool done = false;
  error_code ec;
  impl_->ws->async_handshake(response, HostHeader(host, port), path, [&](const error_code& e) {
    ec = e;
    done = true;
  });
  if (!RunUntil(impl_->ioc, done, deadline, [&] { impl_->Abort(); })) {
    Drop();
    return Timeout("handshake");
  }
  if (ec) {
    Drop();
    if (ec == websocket::error::upgrade_declined ||
        (ec == websocket::condition::handshake_failed && response.result_int() != 101 &&
         response.result_int() != 0)) {
      return Fail(NetStatus::kProtocol,
                  fmt::format("handshake: HTTP {} {} instead of 101 Switching Protocols (is a "
                              "WebSocket server listening at path '{}'?)",
                              response.result_int(), std::string(response.reason()), path));
    }
    return internal::TransportError(ec, "handshake");
  }
  impl_->open = true;
  return {};
}

NetResult WebSocketClient::Send(std::string_view payload, bool text, Clock::time_point deadline) {
  if (!impl_->open) return Fail(NetStatus::kClosed, "send: not connected");
  impl_->ws->text(text);
  bool done = false;
  error_code ec;
  impl_->ws->async_write(net::buffer(payload.data(), payload.size()),
                         [&](const error_code& e, std::size_t) {
                           ec = e;
                           done = true;
                         });
  // A partly sent frame cannot be resumed: on a timeout the stream would be out of step.
  if (!RunUntil(impl_->ioc, done, deadline, [&] { impl_->Abort(); })) {
    Drop();
    return Timeout("send");
  }
  if (ec) {
    Drop();
    return internal::TransportError(ec, "send");
  }
  return {};
}

NetResult WebSocketClient::Receive(WsMessage& message, std::size_t max_bytes,
                                   Clock::time_point deadline) {
  message = {};
  if (!impl_->open) return Fail(NetStatus::kClosed, "receive: not connected");
  impl_->ws->read_message_max(max_bytes);
  bool done = false;
  error_code ec;
  impl_->ws->async_read(impl_->buffer, [&](const error_code& e, std::size_t) {
    ec = e;
    done = true;
  });
  if (!RunUntil(impl_->ioc, done, deadline, [&] { impl_->Abort(); })) {
    Drop();
    return Timeout("receive");
  }
  NetResult r = internal::ReadOutcome(ec, impl_->ws->reason(), impl_->ws->got_text(), max_bytes,
                                      impl_->buffer, message);
  if (!r.ok()) Drop();  // Beast has already answered a close frame or failed the connection
  return r;
}

NetResult HttpGet(const std::string& host, int port, const std::string& path,
                  Clock::time_point deadline, int& status, std::string* body) {
  status = 0;
  net::io_context ioc;
  tcp::socket socket(ioc);
  if (NetResult r = ConnectTcp(ioc, socket, host, port, deadline); !r.ok()) return r;
  http::request<http::empty_body> request(http::verb::get, path, 11);
  request.set(http::field::host, HostHeader(host, port));
  request.set(http::field::user_agent, internal::kUserAgent);
  request.set(http::field::connection, "close");
  internal::beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(1u << 20);
  bool done = false;
  error_code ec;
  http::async_write(socket, request, [&](const error_code& e, std::size_t) {
    ec = e;
    if (ec) {
      done = true;
      return;
    }
    http::async_read(socket, buffer, parser, [&](const error_code& e2, std::size_t) {
      ec = e2;
      done = true;
    });
  });
  const bool in_time = RunUntil(ioc, done, deadline, [&] {
    error_code ignored;
    socket.close(ignored);
  });
  if (!in_time) return Timeout("HTTP request");
  if (ec == http::error::body_limit) {
    return Fail(NetStatus::kProtocol, "HTTP response larger than 1 MiB");
  }
  if (ec) {
    NetResult r = internal::TransportError(ec, "HTTP response");
    if (r.status == NetStatus::kProtocol) r.detail = "not an HTTP response: " + ec.message();
    return r;
  }
  status = parser.get().result_int();
  if (body) *body = parser.get().body();
  return {};
}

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

}  // namespace decobench::policy::remote
