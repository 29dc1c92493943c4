// The VLM planner backend: asks an OpenAI-compatible chat-completions service (OpenAI, llama.cpp
// server, vLLM, Ollama) to decompose an instruction into steps of the atomic instruction library,
// sending the camera images as base64 PNG data URLs and requesting a JSON object. Every step the
// model names is validated against the library; refusals, malformed answers, unknown skills,
// timeouts and transport errors come back as typed PlanResult failures. docs/vlm_planner.md.
#pragma once

#include <decobench/deco/planner.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::deco {

// A VLM planner configuration that is missing or invalid; the message names the variable, file or
// field and how to fix it.
class VlmConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VlmPlannerConfig {
  // API root as OpenAI clients take it; requests go to <base_url>/chat/completions
  // (e.g. http://127.0.0.1:8080/v1 for llama.cpp server).
  std::string base_url;
  std::string model;
  std::string api_key;  // sent as "Authorization: Bearer <key>"; empty: no Authorization header
  double timeout_seconds = 60.0;        // per attempt
  int max_attempts = 3;                 // HTTP requests per Plan() call, retries included
  double total_budget_seconds = 180.0;  // wall-clock limit of one Plan() call, retries included
  double retry_backoff_seconds = 1.0;   // wait before retrying HTTP 429/5xx, doubling each time
  int malformed_retries = 1;            // repair requests after an answer that is not a plan
  double temperature = 0.0;
  int max_tokens = 512;
  std::vector<std::string> cameras;  // cameras whose images are sent; empty: all given

  // Reads DECOBENCH_VLM_BASE_URL, DECOBENCH_VLM_MODEL and DECOBENCH_VLM_API_KEY (falling back to
  // OPENAI_API_KEY; set either to "" for a server without authentication), plus the optional
  // DECOBENCH_VLM_TIMEOUT_SECONDS, _MAX_ATTEMPTS, _BUDGET_SECONDS, _MAX_TOKENS and _CAMERAS
  // (comma-separated). Throws VlmConfigError naming the missing or invalid variable.
  static VlmPlannerConfig FromEnvironment();
  // Reads a YAML or JSON mapping with the field names above (plus api_key_env: the name of an
  // environment variable holding the key). Unknown keys, wrong types and missing base_url/model
  // throw VlmConfigError naming the file and the key.
  static VlmPlannerConfig FromFile(const std::filesystem::path& path);
  // Throws VlmConfigError naming the first invalid field.
  void Validate() const;
};

// What the last Plan() call did, for logs and tests.
struct VlmPlanStats {
  int attempts = 0;                   // HTTP requests sent
  double elapsed_seconds = 0.0;       // wall clock of the whole call
  std::vector<std::string> outcomes;  // one per attempt: "ok", "timeout", "http_500", ...
};

// A planner backend that talks to an OpenAI-compatible chat-completions endpoint.
// Not thread-safe: use one instance per thread (Plan() records its stats on the instance).
class VlmPlanner : public Planner {
 public:
  // Validates `config`; throws VlmConfigError when it is invalid.
  explicit VlmPlanner(VlmPlannerConfig config);

  // Sends the instruction, the library and the images; see docs/vlm_planner.md for the retry rules.
  // Throws std::invalid_argument when a configured camera is missing from `observation` or an
  // image's buffer does not match its size.
  PlanResult Plan(const std::string& instruction, const PlannerObservation& observation,
                  const InstructionLibrary& library) override;
  // "vlm".
  std::string Name() const override { return "vlm"; }

  // The JSON body of the first request Plan() would send (model, messages, response_format, ...).
  std::string BuildRequestBody(const std::string& instruction,
                               const PlannerObservation& observation,
                               const InstructionLibrary& library) const;
  // Turns the model's message content into a plan, a refusal, kMalformedOutput or kUnknownSkill.
  static PlanResult InterpretContent(const std::string& content, const InstructionLibrary& library);

  // The system prompt sent with every request.
  static const std::string& SystemPrompt();
  const VlmPlannerConfig& config() const { return config_; }
  // Statistics of the most recent Plan() call.
  const VlmPlanStats& last_stats() const { return stats_; }

 private:
  VlmPlannerConfig config_;
  VlmPlanStats stats_;
};

}  // namespace decobench::deco
