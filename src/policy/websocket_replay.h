// Replays arbitrary server bytes into the client's read path: a Beast client stream with the
// client's options completes a real opening handshake with an in-memory server, which then sends
// `bytes` (frames, or anything) and closes. For the fuzz target fuzz/websocket_fuzzer.cc and the
// tests of tests/policy/remote_websocket_test.cc; header-only so the library does not carry it.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/_experimental/test/stream.hpp>
#include <string_view>
#include <utility>
#include <vector>

#include "websocket_session.h"

namespace decobench::policy::remote::internal {

// One read of the replay: its result and, when ok, the message.
struct ReplayedRead {
  NetResult result;
  WsMessage message;
};

// The reads of a client (with `max_bytes` per message) of everything the server sent after the
// handshake, in order, up to the first failure or `max_reads` messages.
inline std::vector<ReplayedRead> ReplayServerBytes(std::string_view bytes, std::size_t max_bytes,
                                                   int max_reads = 16) {
  boost::asio::io_context ioc;
  websocket::stream<beast::test::stream> client(ioc);
  beast::test::stream server_end(ioc);
  client.next_layer().connect(server_end);
  websocket::stream<beast::test::stream&> server(server_end);
  ConfigureClient(client);
  beast::error_code client_ec, server_ec;
  server.async_accept([&](const beast::error_code& e) { server_ec = e; });
  client.async_handshake("127.0.0.1:1", "/", [&](const beast::error_code& e) { client_ec = e; });
  ioc.run();
  std::vector<ReplayedRead> reads;
  if (client_ec || server_ec) {  // the in-memory handshake cannot fail: a broken harness
    reads.push_back({{NetStatus::kError,
                      "replay handshake: " + client_ec.message() + " / " + server_ec.message()},
                     {}});
    return reads;
  }
  beast::error_code ec;
  boost::asio::write(server_end, boost::asio::buffer(bytes.data(), bytes.size()), ec);
  server_end.close();  // the client reads the bytes, then end of stream
  beast::flat_buffer buffer;
  for (int i = 0; i < max_reads; ++i) {
    client.read_message_max(max_bytes);
    beast::error_code read_ec;
    client.async_read(buffer, [&](const beast::error_code& e, std::size_t) { read_ec = e; });
    ioc.restart();
    ioc.run();
    ReplayedRead read;
    read.result =
        ReadOutcome(read_ec, client.reason(), client.got_text(), max_bytes, buffer, read.message);
    const bool ok = read.result.ok();
    reads.push_back(std::move(read));
    if (!ok) break;
  }
  return reads;
}

}  // namespace decobench::policy::remote::internal
