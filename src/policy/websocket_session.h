// The transport-independent parts of the Beast WebSocket client (remote_websocket.cc): the
// stream's options and the mapping of a read's outcome to a NetResult. The fuzz target
// fuzz/websocket_fuzzer.cc and tests/policy/remote_websocket_test.cc run them over Beast's
// in-memory test stream, feeding arbitrary server bytes.
#pragma once

#include <decobench/policy/remote_websocket.h>

#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <cstddef>

namespace decobench::policy::remote::internal {

namespace beast = boost::beast;
namespace websocket = boost::beast::websocket;

// "decobench", the User-Agent of the opening handshake.
inline constexpr const char* kUserAgent = "decobench";

// Client options: no compression offered, whole messages sent as single frames, our user agent,
// and the default message limit until the first Receive sets its own.
template <class NextLayer>
void ConfigureClient(websocket::stream<NextLayer>& ws) {
  websocket::permessage_deflate deflate;
  deflate.client_enable = false;
  ws.set_option(deflate);
  ws.auto_fragment(false);
  ws.set_option(websocket::stream_base::decorator([](websocket::request_type& request) {
    request.set(beast::http::field::user_agent, kUserAgent);
  }));
}

// The outcome of reading one message into `buffer` (whose bytes it moves into `message` on
// success), given async_read's error `ec` (not a timeout: the caller knows its deadline), the
// peer's close frame `reason` (for websocket::error::closed), whether the message was text and
// the message limit `max_bytes` the read had.
NetResult ReadOutcome(const beast::error_code& ec, const websocket::close_reason& reason, bool text,
                      std::size_t max_bytes, beast::flat_buffer& buffer, WsMessage& message);

// The status of a transport error `ec` of a step `what` ("connect", "send", ...): kClosed for a
// peer that went away, kProtocol for what breaks HTTP or RFC 6455, kError otherwise.
NetResult TransportError(const beast::error_code& ec, const char* what);

}  // namespace decobench::policy::remote::internal
