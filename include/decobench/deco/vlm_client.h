// A minimal blocking HTTP POST client (libcurl) for the VLM planner: one request per call, a hard
// per-request deadline, and errors classified so that the planner can decide what to retry.
#pragma once

#include <string>
#include <vector>

namespace decobench::deco {

struct VlmHttpResponse {
  enum class Outcome {
    kResponse,       // the server answered (any HTTP status; see `status`)
    kTimeout,        // no complete answer before the deadline
    kConnectFailed,  // nothing to talk to: refused, unresolvable host, TLS handshake failure
    kIoError,        // the connection broke or the server sent something that is not HTTP
  };
  Outcome outcome = Outcome::kIoError;
  long status = 0;    // HTTP status when outcome == kResponse
  std::string body;   // response body when outcome == kResponse
  std::string error;  // libcurl's description otherwise
};

// POSTs `body` as application/json to `url` with the extra `headers` ("Name: value"), waiting at
// most `timeout_seconds` for the whole exchange. Loopback hosts are never sent through a proxy.
VlmHttpResponse VlmPostJson(const std::string& url, const std::string& body,
                            const std::vector<std::string>& headers, double timeout_seconds);

}  // namespace decobench::deco
