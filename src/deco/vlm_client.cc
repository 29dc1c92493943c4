#include <curl/curl.h>
#include <decobench/deco/vlm_client.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace decobench::deco {
namespace {

constexpr std::size_t kMaxResponseBytes = 16u << 20;  // a chat answer is kilobytes; stop runaways

void GlobalInit() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (curl_global_init(CURL_GLOBAL_DEFAULT) != CURLE_OK) {
      throw std::runtime_error("VlmPostJson: curl_global_init failed");
    }
  });
}

std::size_t AppendBody(char* data, std::size_t size, std::size_t count, void* user) {
  auto* body = static_cast<std::string*>(user);
  const std::size_t n = size * count;
  if (body->size() + n > kMaxResponseBytes) return 0;  // makes curl fail with CURLE_WRITE_ERROR
  body->append(data, n);
  return n;
}

// The user's no_proxy list plus loopback, so that a local server is reached directly even when an
// http_proxy is configured for the outside world.
std::string NoProxyList() {
  std::string list = "localhost,127.0.0.1,::1";
  for (const char* name : {"no_proxy", "NO_PROXY"}) {
    if (const char* value = std::getenv(name); value != nullptr && *value != '\0') {
      list = std::string(value) + "," + list;
      break;
    }
  }
  return list;
}

struct CurlDeleter {
  void operator()(CURL* curl) const { curl_easy_cleanup(curl); }
};
struct SlistDeleter {
  void operator()(curl_slist* list) const { curl_slist_free_all(list); }
};

}  // namespace

VlmHttpResponse VlmPostJson(const std::string& url, const std::string& body,
                            const std::vector<std::string>& headers, double timeout_seconds) {
  GlobalInit();
  std::unique_ptr<CURL, CurlDeleter> curl(curl_easy_init());
  if (!curl) throw std::runtime_error("VlmPostJson: curl_easy_init failed");

  std::unique_ptr<curl_slist, SlistDeleter> header_list;
  auto add_header = [&](const std::string& header) {
    curl_slist* next = curl_slist_append(header_list.get(), header.c_str());
    if (next == nullptr) throw std::runtime_error("VlmPostJson: curl_slist_append failed");
    header_list.release();
    header_list.reset(next);
  };
  add_header("Content-Type: application/json");
  add_header("Accept: application/json");
  add_header("Expect:");  // no 100-continue round trip for large bodies
  for (const std::string& header : headers) add_header(header);

  const long timeout_ms = std::max(1L, static_cast<long>(timeout_seconds * 1000.0));
  const std::string no_proxy = NoProxyList();
  std::string response;
  char error_buffer[CURL_ERROR_SIZE] = {0};
  CURL* c = curl.get();
  curl_easy_setopt(c, CURLOPT_URL, url.c_str());
  curl_easy_setopt(c, CURLOPT_POST, 1L);
  curl_easy_setopt(c, CURLOPT_POSTFIELDS, body.data());
  curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, header_list.get());
  curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, timeout_ms);
  curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS, timeout_ms);
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);  // timeouts without SIGALRM: safe in threads
  curl_easy_setopt(c, CURLOPT_NOPROXY, no_proxy.c_str());
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, AppendBody);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &response);
  curl_easy_setopt(c, CURLOPT_ERRORBUFFER, error_buffer);
  curl_easy_setopt(c, CURLOPT_USERAGENT, "decobench-vlm-planner/0.1");

  const CURLcode code = curl_easy_perform(c);
  VlmHttpResponse result;
  if (code == CURLE_OK) {
    result.outcome = VlmHttpResponse::Outcome::kResponse;
    curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &result.status);
    result.body = std::move(response);
    return result;
  }
  result.error = error_buffer[0] != '\0' ? std::string(error_buffer) : curl_easy_strerror(code);
  switch (code) {
    case CURLE_OPERATION_TIMEDOUT:
      result.outcome = VlmHttpResponse::Outcome::kTimeout;
      break;
    case CURLE_UNSUPPORTED_PROTOCOL:
    case CURLE_URL_MALFORMAT:
    case CURLE_COULDNT_RESOLVE_PROXY:
    case CURLE_COULDNT_RESOLVE_HOST:
    case CURLE_COULDNT_CONNECT:
    case CURLE_SSL_CONNECT_ERROR:
    case CURLE_PEER_FAILED_VERIFICATION:
    case CURLE_SSL_CERTPROBLEM:
    case CURLE_SSL_CACERT_BADFILE:
      result.outcome = VlmHttpResponse::Outcome::kConnectFailed;
      break;
    case CURLE_WRITE_ERROR:
      result.outcome = VlmHttpResponse::Outcome::kIoError;
      result.error = "response larger than " + std::to_string(kMaxResponseBytes >> 20) + " MiB";
      break;
    default:
      result.outcome = VlmHttpResponse::Outcome::kIoError;
      break;
  }
  return result;
}

}  // namespace decobench::deco
