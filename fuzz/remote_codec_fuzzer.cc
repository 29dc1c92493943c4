// Fuzzes the remote-policy decoders (src/policy/remote_codec.cc) with arbitrary server bytes:
// every reply a server can send (metadata, reset acknowledgement, act reply) and the requests a
// C++ server would decode. Each must return an error message or succeed, never crash.
#include <decobench/policy/remote_codec.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  namespace remote = decobench::policy::remote;
  remote::Metadata metadata;
  (void)remote::DecodeMetadata(bytes, metadata);
  (void)remote::DecodeResetReply(bytes);
  decobench::policy::PolicyAction action;
  if (remote::DecodeActionReply(bytes, action).empty()) {
    // A decoded action is what the executor gets: it must be re-encodable.
    (void)remote::EncodeActionReply(action);
  }
  remote::Request request;
  (void)remote::DecodeRequest(bytes, request);
  return 0;
}
