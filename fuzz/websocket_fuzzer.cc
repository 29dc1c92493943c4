// Fuzzes the WebSocket client's read path (Boost.Beast framing and the client's message
// handling, src/policy/remote_websocket.cc) with arbitrary bytes from the server after a real
// opening handshake. The first byte picks the message limit, so that the limit is exercised.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "../src/policy/websocket_replay.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr std::size_t kLimits[] = {0, 1, 16, 125, 126, 4096, 65536, 1 << 20};
  const std::size_t limit = kLimits[data[0] % 8];
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  for (const auto& read : decobench::policy::remote::internal::ReplayServerBytes(bytes, limit)) {
    // A message the client accepts respects the limit.
    if (read.result.ok() && read.message.payload.size() > limit && limit != 0) __builtin_trap();
  }
  return 0;
}
