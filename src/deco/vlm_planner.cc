#include <decobench/deco/vlm_client.h>
#include <decobench/deco/vlm_encoding.h>
#include <decobench/deco/vlm_planner.h>
#include <decobench/task/strict_yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

namespace decobench::deco {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kExcerptChars = 300;  // of raw answers quoted in failure details
// An attempt needs at least this much of the budget left to be worth starting.
constexpr double kMinAttemptSeconds = 0.01;

std::string Trim(std::string_view text) {
  const auto is_space = [](unsigned char c) { return std::isspace(c) != 0; };
  std::size_t begin = 0, end = text.size();
  while (begin < end && is_space(text[begin])) ++begin;
  while (end > begin && is_space(text[end - 1])) --end;
  return std::string(text.substr(begin, end - begin));
}

// Trimmed and ASCII-lower-cased: the only normalisation applied before matching a step.
std::string Fold(std::string_view text) {
  std::string folded = Trim(text);
  for (char& c : folded) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return folded;
}

std::string Excerpt(const std::string& text) {
  if (text.size() <= kExcerptChars) return text;
  return text.substr(0, kExcerptChars) + "... (" + std::to_string(text.size()) + " chars)";
}

std::string Quote(const std::string& text) { return json(text).dump(); }

std::string Seconds(double seconds) {
  std::ostringstream out;
  out << seconds << " s";
  return out.str();
}

// ---------------------------------------------------------------------------------------------
// Configuration

// Parsers from text (environment values) that throw std::invalid_argument saying what is wrong.
double ParseDouble(const std::string& text) {
  const std::string trimmed = Trim(text);
  double value = 0;
  const auto [end, error] = std::from_chars(trimmed.data(), trimmed.data() + trimmed.size(), value);
  if (trimmed.empty() || error != std::errc() || end != trimmed.data() + trimmed.size() ||
      !std::isfinite(value)) {
    throw std::invalid_argument("must be a number, got " + Quote(text));
  }
  return value;
}

int ParseInt(const std::string& text) {
  const std::string trimmed = Trim(text);
  int value = 0;
  const auto [end, error] = std::from_chars(trimmed.data(), trimmed.data() + trimmed.size(), value);
  if (trimmed.empty() || error != std::errc() || end != trimmed.data() + trimmed.size()) {
    throw std::invalid_argument("must be an integer, got " + Quote(text));
  }
  return value;
}

std::vector<std::string> ParseCameraList(const std::string& text) {
  std::vector<std::string> cameras;
  if (Trim(text).empty()) return cameras;  // empty: every image of the observation
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    item = Trim(item);
    if (item.empty()) throw std::invalid_argument("has an empty camera name in " + Quote(text));
    cameras.push_back(item);
  }
  return cameras;
}

// The scalar fields, by the names used in files and (upper-cased, DECOBENCH_VLM_-prefixed) in the
// environment.
struct ScalarField {
  const char* name;
  bool integer;  // for files: the value must be an integral number
  bool text;     // for files: the value is a string
  std::function<void(VlmPlannerConfig&, const std::string&)> set;
};

const std::vector<ScalarField>& ScalarFields() {
  static const std::vector<ScalarField> fields = {
      {"base_url", false, true, [](VlmPlannerConfig& c, const std::string& v) { c.base_url = v; }},
      {"model", false, true, [](VlmPlannerConfig& c, const std::string& v) { c.model = v; }},
      {"timeout_seconds", false, false,
       [](VlmPlannerConfig& c, const std::string& v) { c.timeout_seconds = ParseDouble(v); }},
      {"max_attempts", true, false,
       [](VlmPlannerConfig& c, const std::string& v) { c.max_attempts = ParseInt(v); }},
      {"total_budget_seconds", false, false,
       [](VlmPlannerConfig& c, const std::string& v) { c.total_budget_seconds = ParseDouble(v); }},
      {"retry_backoff_seconds", false, false,
       [](VlmPlannerConfig& c, const std::string& v) { c.retry_backoff_seconds = ParseDouble(v); }},
      {"malformed_retries", true, false,
       [](VlmPlannerConfig& c, const std::string& v) { c.malformed_retries = ParseInt(v); }},
      {"temperature", false, false,
       [](VlmPlannerConfig& c, const std::string& v) { c.temperature = ParseDouble(v); }},
      {"max_tokens", true, false,
       [](VlmPlannerConfig& c, const std::string& v) { c.max_tokens = ParseInt(v); }},
  };
  return fields;
}

std::string EnvName(const std::string& field) {
  std::string name = "DECOBENCH_VLM_" + field;
  for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

std::optional<std::string> GetEnv(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

// The first invalid field of `config` and what is wrong with it.
std::optional<std::pair<std::string, std::string>> FirstProblem(const VlmPlannerConfig& c) {
  const auto starts_with = [](const std::string& s, const char* prefix) {
    return s.rfind(prefix, 0) == 0;
  };
  if (c.base_url.empty()) {
    return std::pair{"base_url", "is empty: give the API root, e.g. http://127.0.0.1:8080/v1"};
  }
  if (!starts_with(c.base_url, "http://") && !starts_with(c.base_url, "https://")) {
    return std::pair{"base_url", Quote(c.base_url) + " must start with http:// or https://"};
  }
  if (Trim(c.model).empty()) return std::pair{"model", "is empty: give the served model's name"};
  if (!(c.timeout_seconds > 0) || !std::isfinite(c.timeout_seconds)) {
    return std::pair{"timeout_seconds", "must be > 0, got " + std::to_string(c.timeout_seconds)};
  }
  if (c.max_attempts < 1) {
    return std::pair{"max_attempts", "must be >= 1, got " + std::to_string(c.max_attempts)};
  }
  if (!(c.total_budget_seconds > 0) || !std::isfinite(c.total_budget_seconds)) {
    return std::pair{"total_budget_seconds",
                     "must be > 0, got " + std::to_string(c.total_budget_seconds)};
  }
  if (!(c.retry_backoff_seconds >= 0) || !std::isfinite(c.retry_backoff_seconds)) {
    return std::pair{"retry_backoff_seconds",
                     "must be >= 0, got " + std::to_string(c.retry_backoff_seconds)};
  }
  if (c.malformed_retries < 0) {
    return std::pair{"malformed_retries",
                     "must be >= 0, got " + std::to_string(c.malformed_retries)};
  }
  if (!(c.temperature >= 0 && c.temperature <= 2)) {
    return std::pair{"temperature", "must be in [0, 2], got " + std::to_string(c.temperature)};
  }
  if (c.max_tokens < 1) {
    return std::pair{"max_tokens", "must be >= 1, got " + std::to_string(c.max_tokens)};
  }
  std::set<std::string> seen;
  for (const std::string& camera : c.cameras) {
    if (Trim(camera).empty()) return std::pair{"cameras", "has an empty camera name"};
    if (!seen.insert(camera).second) {
      return std::pair{"cameras", "names " + Quote(camera) + " twice"};
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// The request

constexpr char kSystemPrompt[] =
    R"(You are the task planner of a robot arm. The arm's policy can only execute the atomic instructions of a fixed, numbered library. You receive a manipulation instruction, the library and camera images of the current scene. Decompose the instruction into the ordered list of atomic instructions that, executed one after another from the scene shown, accomplish it.

Rules:
1. Choose every step ONLY from the library and copy its text exactly, without the number.
2. Use the images to see what already holds (which drawers are open, where the objects are, what the gripper holds) and plan only the steps still needed, in execution order. A library instruction may be used more than once.
3. If the instruction is already accomplished in the scene, answer with an empty list of steps.
4. If the instruction cannot be accomplished with library instructions, refuse.

Answer with one JSON object and nothing else, either
{"steps": ["<exact library instruction>", "..."]}
or
{"refusal": "<one sentence why>"})";

// The library's distinct instruction texts in library order, each with its first entry.
std::vector<const AtomicInstruction*> DistinctEntries(const InstructionLibrary& library) {
  std::vector<const AtomicInstruction*> distinct;
  std::set<std::string> seen;
  for (const AtomicInstruction& entry : library.entries) {
    if (seen.insert(Fold(entry.text)).second) distinct.push_back(&entry);
  }
  return distinct;
}

std::vector<const PlannerImage*> SelectImages(const PlannerObservation& observation,
                                              const std::vector<std::string>& cameras) {
  std::vector<const PlannerImage*> selected;
  if (cameras.empty()) {
    for (const PlannerImage& image : observation.images) selected.push_back(&image);
  } else {
    for (const std::string& camera : cameras) {
      auto it = std::find_if(observation.images.begin(), observation.images.end(),
                             [&](const PlannerImage& image) { return image.camera == camera; });
      if (it == observation.images.end()) {
        std::string given;
        for (const PlannerImage& image : observation.images) {
          given += (given.empty() ? "" : ", ") + image.camera;
        }
        throw std::invalid_argument("VlmPlanner: camera " + Quote(camera) +
                                    " (VlmPlannerConfig::cameras) is not in the observation, "
                                    "which has: " +
                                    (given.empty() ? std::string("no images") : given));
      }
      selected.push_back(&*it);
    }
  }
  for (const PlannerImage* image : selected) {
    if (image->width <= 0 || image->height <= 0 ||
        image->rgb.size() != static_cast<std::size_t>(image->width) * image->height * 3) {
      throw std::invalid_argument("VlmPlanner: image of camera " + Quote(image->camera) + " has " +
                                  std::to_string(image->rgb.size()) + " bytes, not " +
                                  std::to_string(image->width) + "x" +
                                  std::to_string(image->height) + "x3");
    }
  }
  return selected;
}

json BuildMessages(const std::string& instruction, const std::vector<const PlannerImage*>& images,
                   const InstructionLibrary& library) {
  const std::vector<const AtomicInstruction*> entries = DistinctEntries(library);
  std::string text = "Instruction: " + Trim(instruction) + "\n\nAtomic instruction library (" +
                     std::to_string(entries.size()) + " entries):\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    text += std::to_string(i + 1) + ". " + entries[i]->text + "\n";
  }
  if (images.empty()) {
    text += "\nNo camera images are attached.";
  } else {
    text += "\nCamera images (" + std::to_string(images.size()) + "):";
    for (std::size_t i = 0; i < images.size(); ++i) {
      text += (i == 0 ? " " : ", ") + images[i]->camera;
    }
    text += ".";
  }
  json content = json::array();
  content.push_back({{"type", "text"}, {"text", text}});
  for (const PlannerImage* image : images) {
    content.push_back(
        {{"type", "text"},
         {"text", "Camera " + Quote(image->camera) + " (" + std::to_string(image->width) + "x" +
                      std::to_string(image->height) + " RGB):"}});
    content.push_back(
        {{"type", "image_url"},
         {"image_url", {{"url", RgbToPngDataUrl(image->rgb, image->width, image->height)}}}});
  }
  json messages = json::array();
  messages.push_back({{"role", "system"}, {"content", kSystemPrompt}});
  messages.push_back({{"role", "user"}, {"content", content}});
  return messages;
}

json RequestBody(const VlmPlannerConfig& config, const json& messages) {
  return {{"model", config.model},
          {"messages", messages},
          {"response_format", {{"type", "json_object"}}},
          {"temperature", config.temperature},
          {"max_tokens", config.max_tokens},
          {"stream", false}};
}

std::string Endpoint(const std::string& base_url) {
  std::string url = base_url;
  while (!url.empty() && url.back() == '/') url.pop_back();
  return url + "/chat/completions";
}

// ---------------------------------------------------------------------------------------------
// The answer

PlanResult Failure(PlanStatus status, std::string detail) {
  PlanResult result;
  result.status = status;
  result.detail = std::move(detail);
  return result;
}

// Strips one surrounding Markdown code fence (```json ... ```), which chat models add even in JSON
// mode; anything else is left for the JSON parser to judge.
std::string StripCodeFence(const std::string& text) {
  if (text.rfind("```", 0) != 0) return text;
  const std::size_t first_newline = text.find('\n');
  const std::size_t closing = text.rfind("```");
  if (first_newline == std::string::npos || closing <= first_newline) return text;
  return Trim(std::string_view(text).substr(first_newline + 1, closing - first_newline - 1));
}

// What one chat-completions response body says: the message content, or a final result.
struct ChatAnswer {
  std::optional<std::string> content;  // the assistant's text
  std::optional<PlanResult> result;    // set when the body already decides (refusal, garbage)
  std::string finish_reason;
};

ChatAnswer ReadChatCompletion(const std::string& body) {
  ChatAnswer answer;
  const json parsed = json::parse(body, nullptr, /*allow_exceptions=*/false);
  const auto not_completion = [&](const std::string& why) {
    answer.result =
        Failure(PlanStatus::kMalformedOutput,
                "the server's response is not a chat completion (" + why + "): " + Excerpt(body));
    return answer;
  };
  if (parsed.is_discarded() || !parsed.is_object()) return not_completion("not a JSON object");
  const auto choices = parsed.find("choices");
  if (choices == parsed.end() || !choices->is_array() || choices->empty()) {
    return not_completion("no choices");
  }
  const json& choice = (*choices)[0];
  if (!choice.is_object() || !choice.contains("message") || !choice["message"].is_object()) {
    return not_completion("choices[0] has no message");
  }
  if (auto reason = choice.find("finish_reason"); reason != choice.end() && reason->is_string()) {
    answer.finish_reason = reason->get<std::string>();
  }
  const json& message = choice["message"];
  if (auto refusal = message.find("refusal"); refusal != message.end() && !refusal->is_null()) {
    const std::string text = refusal->is_string() ? refusal->get<std::string>() : refusal->dump();
    if (!Trim(text).empty()) {
      answer.result = Failure(PlanStatus::kRefused, "the model refused: " + text);
      return answer;
    }
  }
  if (answer.finish_reason == "content_filter") {
    answer.result =
        Failure(PlanStatus::kRefused, "the service's content filter stopped the answer");
    return answer;
  }
  const auto content = message.find("content");
  if (content != message.end() && content->is_string()) {
    answer.content = content->get<std::string>();
  } else if (content != message.end() && content->is_array()) {  // content parts
    std::string joined;
    for (const json& part : *content) {
      if (part.is_object() && part.value("type", "") == "text" && part.contains("text") &&
          part["text"].is_string()) {
        joined += part["text"].get<std::string>();
      }
    }
    answer.content = joined;
  } else {
    return not_completion("the message has no text content");
  }
  return answer;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void VlmPlannerConfig::Validate() const {
  if (auto problem = FirstProblem(*this)) {
    throw VlmConfigError("VLM planner config: " + problem->first + " " + problem->second);
  }
}

VlmPlannerConfig VlmPlannerConfig::FromEnvironment() {
  VlmPlannerConfig config;
  for (const ScalarField& field : ScalarFields()) {
    const std::string name = EnvName(field.name);
    const std::optional<std::string> value = GetEnv(name);
    const bool required =
        std::string(field.name) == "base_url" || std::string(field.name) == "model";
    if (!value) {
      if (!required) continue;
      throw VlmConfigError(
          name + " is not set: export it to " +
          (std::string(field.name) == "base_url"
               ? "the API root of an OpenAI-compatible server, e.g. http://127.0.0.1:8080/v1"
               : "the model name the server serves, e.g. qwen2.5-vl-7b-instruct"));
    }
    try {
      field.set(config, *value);
    } catch (const std::invalid_argument& error) {
      throw VlmConfigError(name + " " + error.what());
    }
  }
  if (std::optional<std::string> cameras = GetEnv("DECOBENCH_VLM_CAMERAS")) {
    try {
      config.cameras = ParseCameraList(*cameras);
    } catch (const std::invalid_argument& error) {
      throw VlmConfigError(std::string("DECOBENCH_VLM_CAMERAS ") + error.what());
    }
  }
  if (std::optional<std::string> key = GetEnv("DECOBENCH_VLM_API_KEY")) {
    config.api_key = Trim(*key);
  } else if (std::optional<std::string> openai_key = GetEnv("OPENAI_API_KEY")) {
    config.api_key = Trim(*openai_key);
  } else {
    throw VlmConfigError(
        "DECOBENCH_VLM_API_KEY is not set (nor OPENAI_API_KEY): export the key, or "
        "DECOBENCH_VLM_API_KEY= (empty) for a server without authentication");
  }
  if (auto problem = FirstProblem(config)) {
    throw VlmConfigError(EnvName(problem->first) + " " + problem->second);
  }
  return config;
}

VlmPlannerConfig VlmPlannerConfig::FromFile(const std::filesystem::path& path) {
  VlmPlannerConfig config;
  if (!std::filesystem::is_regular_file(path)) {
    throw VlmConfigError(path.string() + ": cannot open the VLM planner config file");
  }
  try {
    const YAML::Node root = task::ParseYamlFile(path);
    const task::YamlReader reader(path);
    std::vector<std::string> allowed = {"api_key", "api_key_env", "cameras"};
    for (const ScalarField& field : ScalarFields()) allowed.push_back(field.name);
    const task::YamlMap map(reader, root, "", allowed);
    for (const ScalarField& field : ScalarFields()) {
      const std::optional<YAML::Node> node = map.Find(field.name);
      if (!node) {
        if (std::string(field.name) == "base_url" || std::string(field.name) == "model") {
          map.Required(field.name);  // throws naming the missing key
        }
        continue;
      }
      const std::string key = map.Path(field.name);
      if (field.text) {
        field.set(config, reader.String(*node, key).value);
        continue;
      }
      // Not a task file's -10..10 bound: each setting's own range is checked when the text is
      // parsed below.
      const double number =
          reader.Number(*node, key, {-1e9, 1e9, "the bound of any VLM planner setting"});
      if (field.integer && (number != std::floor(number) || std::abs(number) > 1e9)) {
        reader.Fail(*node, key, "must be an integer");
      }
      // The reader has checked the number; hand it on in a form the text parser reads exactly.
      char buffer[64];
      const auto written = field.integer
                               ? std::to_chars(buffer, buffer + sizeof buffer, std::llround(number))
                               : std::to_chars(buffer, buffer + sizeof buffer, number);
      field.set(config, std::string(buffer, written.ptr));
    }
    if (std::optional<YAML::Node> cameras = map.Find("cameras")) {
      config.cameras.clear();
      for (const task::LocatedString& camera : reader.StringList(*cameras, map.Path("cameras"))) {
        config.cameras.push_back(camera.value);
      }
    }
    const std::optional<YAML::Node> key = map.Find("api_key");
    const std::optional<YAML::Node> key_env = map.Find("api_key_env");
    if (key && key_env) {
      reader.Fail(*key_env, map.Path("api_key_env"),
                  "give either api_key or api_key_env, not both");
    }
    if (key) config.api_key = Trim(reader.String(*key, map.Path("api_key")).value);
    if (key_env) {
      const std::string name = reader.String(*key_env, map.Path("api_key_env")).value;
      const std::optional<std::string> value = GetEnv(name);
      if (!value) {
        reader.Fail(*key_env, map.Path("api_key_env"),
                    "names the environment variable " + name + ", which is not set");
      }
      config.api_key = Trim(*value);
    }
  } catch (const task::TaskSpecError& error) {
    throw VlmConfigError(error.what());
  }
  if (auto problem = FirstProblem(config)) {
    throw VlmConfigError(path.string() + ": " + problem->first + " " + problem->second);
  }
  return config;
}

VlmPlanner::VlmPlanner(VlmPlannerConfig config) : config_(std::move(config)) { config_.Validate(); }

const std::string& VlmPlanner::SystemPrompt() {
  static const std::string prompt = kSystemPrompt;
  return prompt;
}

std::string VlmPlanner::BuildRequestBody(const std::string& instruction,
                                         const PlannerObservation& observation,
                                         const InstructionLibrary& library) const {
  return RequestBody(config_, BuildMessages(instruction, SelectImages(observation, config_.cameras),
                                            library))
      .dump();
}

PlanResult VlmPlanner::InterpretContent(const std::string& content,
                                        const InstructionLibrary& library) {
  const std::string text = StripCodeFence(Trim(content));
  const json answer = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (answer.is_discarded()) {
    return Failure(PlanStatus::kMalformedOutput, "the answer is not JSON: " + Excerpt(content));
  }
  if (!answer.is_object()) {
    return Failure(PlanStatus::kMalformedOutput,
                   "the answer is JSON but not an object: " + Excerpt(content));
  }
  if (auto refusal = answer.find("refusal"); refusal != answer.end() && !refusal->is_null()) {
    const std::string why = refusal->is_string() ? refusal->get<std::string>() : refusal->dump();
    if (!Trim(why).empty()) return Failure(PlanStatus::kRefused, "the model refused: " + why);
  }
  const auto steps = answer.find("steps");
  if (steps == answer.end()) {
    return Failure(PlanStatus::kMalformedOutput,
                   "the answer has neither \"steps\" nor \"refusal\": " + Excerpt(content));
  }
  if (!steps->is_array()) {
    return Failure(PlanStatus::kMalformedOutput, "\"steps\" is not a list: " + Excerpt(content));
  }
  std::map<std::string, const AtomicInstruction*> by_text;
  for (const AtomicInstruction* entry : DistinctEntries(library))
    by_text[Fold(entry->text)] = entry;

  PlanResult result;
  std::vector<std::string> unknown;
  for (std::size_t i = 0; i < steps->size(); ++i) {
    const json& step = (*steps)[i];
    if (!step.is_string()) {
      return Failure(PlanStatus::kMalformedOutput,
                     "step " + std::to_string(i + 1) + " is not a string: " + step.dump());
    }
    const std::string said = step.get<std::string>();
    auto it = by_text.find(Fold(said));
    if (it == by_text.end()) {
      unknown.push_back(Quote(said) + " (step " + std::to_string(i + 1) + ")");
      continue;
    }
    result.steps.push_back({it->second->task, it->second->fields, it->second->text});
  }
  if (!unknown.empty()) {
    std::string detail = "not in the instruction library: ";
    for (std::size_t i = 0; i < unknown.size(); ++i) detail += (i ? ", " : "") + unknown[i];
    return Failure(PlanStatus::kUnknownSkill, detail);
  }
  result.status = result.steps.empty() ? PlanStatus::kAlreadySatisfied : PlanStatus::kOk;
  result.detail = result.steps.empty() ? "the model answered an empty plan (already accomplished)"
                                       : Excerpt(Trim(content));
  return result;
}

PlanResult VlmPlanner::Plan(const std::string& instruction, const PlannerObservation& observation,
                            const InstructionLibrary& library) {
  const Clock::time_point start = Clock::now();
  stats_ = VlmPlanStats{};
  if (library.entries.empty()) {
    throw std::invalid_argument("VlmPlanner::Plan: the instruction library is empty");
  }
  json messages = BuildMessages(instruction, SelectImages(observation, config_.cameras), library);
  const std::string url = Endpoint(config_.base_url);
  std::vector<std::string> headers;
  if (!config_.api_key.empty()) headers.push_back("Authorization: Bearer " + config_.api_key);

  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const auto finish = [&](PlanResult result) {
    stats_.elapsed_seconds = elapsed();
    return result;
  };

  PlanResult last;
  bool budget_exhausted = false;
  int repairs_left = config_.malformed_retries;
  double backoff = config_.retry_backoff_seconds;
  while (stats_.attempts < config_.max_attempts) {
    const double remaining = config_.total_budget_seconds - elapsed();
    if (remaining < kMinAttemptSeconds) {
      budget_exhausted = true;
      break;
    }
    const double attempt_timeout = std::min(config_.timeout_seconds, remaining);
    ++stats_.attempts;
    const VlmHttpResponse response =
        VlmPostJson(url, RequestBody(config_, messages).dump(), headers, attempt_timeout);

    switch (response.outcome) {
      case VlmHttpResponse::Outcome::kTimeout:
        stats_.outcomes.push_back("timeout");
        last = Failure(PlanStatus::kTimeout,
                       "no answer from " + url + " within " + Seconds(attempt_timeout));
        continue;
      case VlmHttpResponse::Outcome::kConnectFailed:  // nobody there: retrying will not help
        stats_.outcomes.push_back("connect_failed");
        return finish(
            Failure(PlanStatus::kTransportError, "cannot reach " + url + ": " + response.error));
      case VlmHttpResponse::Outcome::kIoError:
        stats_.outcomes.push_back("io_error");
        last = Failure(PlanStatus::kTransportError,
                       "connection to " + url + " failed: " + response.error);
        continue;
      case VlmHttpResponse::Outcome::kResponse:
        break;
    }

    if (response.status != 200) {
      stats_.outcomes.push_back("http_" + std::to_string(response.status));
      PlanResult failure =
          Failure(PlanStatus::kTransportError, "HTTP " + std::to_string(response.status) +
                                                   " from " + url + ": " + Excerpt(response.body));
      // Overload and server errors are transient (as OpenAI's clients treat them); the rest is
      // a request the server will keep rejecting (bad model name, bad key, ...).
      if (response.status != 429 && response.status < 500) return finish(failure);
      last = std::move(failure);
      if (stats_.attempts < config_.max_attempts && backoff > 0) {
        const double wait = std::min(backoff, config_.total_budget_seconds - elapsed());
        if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
        backoff *= 2;
      }
      continue;
    }

    ChatAnswer answer = ReadChatCompletion(response.body);
    PlanResult result =
        answer.result ? std::move(*answer.result) : InterpretContent(*answer.content, library);
    stats_.outcomes.push_back(PlanStatusName(result.status));
    if (result.status != PlanStatus::kMalformedOutput) return finish(std::move(result));

    if (answer.finish_reason == "length") {
      result.detail += " (cut off at max_tokens = " + std::to_string(config_.max_tokens) + ")";
    }
    last = result;
    if (repairs_left == 0) return finish(std::move(result));
    --repairs_left;
    if (answer.content) {  // show the model its answer and what is wrong with it
      messages.push_back({{"role", "assistant"}, {"content", *answer.content}});
      messages.push_back(
          {{"role", "user"},
           {"content", "Your answer is not a valid plan: " + result.detail +
                           "\nAnswer again with only one JSON object: {\"steps\": [...]} with "
                           "every step copied exactly from the library, or {\"refusal\": "
                           "\"...\"}."}});
    }
  }
  if (budget_exhausted || config_.total_budget_seconds - elapsed() < kMinAttemptSeconds) {
    last.detail += "; total budget of " + Seconds(config_.total_budget_seconds) +
                   " exhausted after " + std::to_string(stats_.attempts) + " attempt(s)";
  } else {
    last.detail += "; gave up after " + std::to_string(stats_.attempts) +
                   " attempt(s) (max_attempts = " + std::to_string(config_.max_attempts) + ")";
  }
  return finish(std::move(last));
}

}  // namespace decobench::deco
