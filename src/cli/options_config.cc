#include <decobench/cli/options_config.h>

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace decobench::cli {
namespace {

// The value as JSON: an integer or a number when the whole text is one, else the text.
nlohmann::ordered_json Value(const std::string& text) {
  long long i = 0;
  const char* end = text.data() + text.size();
  if (auto [p, ec] = std::from_chars(text.data(), end, i); ec == std::errc() && p == end) return i;
  char* stop = nullptr;
  const double d = std::strtod(text.c_str(), &stop);
  if (!text.empty() && *stop == '\0' && text.find_first_of("nNiI") == std::string::npos) {
    // "20" and "20.000000" (CLI11's text of a default double) are the same value and id.
    if (d == std::floor(d) && std::abs(d) < 9e15) return static_cast<long long>(d);
    return d;
  }
  return text;
}

std::string Joined(const std::vector<std::string>& values) {
  std::string joined;
  for (const std::string& v : values) joined += (joined.empty() ? "" : ",") + v;
  return joined;
}

std::string Bare(const std::string& name) {
  return name.rfind("--", 0) == 0 ? name.substr(2) : name;
}

}  // namespace

provenance::Config OptionsConfig(const CLI::App& sub, const std::set<std::string>& not_results) {
  provenance::Config config = provenance::Config::object();
  for (const CLI::Option* o : sub.get_options()) {
    const std::string name = o->get_name();
    if (name == "--help" || name == "--help-all" || not_results.count(name)) continue;
    std::string text;
    if (o->count() > 0) {
      text = o->get_expected_max() > 0 ? Joined(o->results()) : "true";
    } else {
      text = o->get_expected_max() > 0 ? o->get_default_str() : "false";
    }
    config[Bare(name)] = Value(text);
  }
  return config;
}

std::string GivenCommandLine(const std::string& name, const CLI::App& sub,
                             const std::set<std::string>& left_out) {
  std::string line = "decobench " + name;
  for (const CLI::Option* o : sub.get_options()) {
    if (o->count() == 0 || o->get_name() == "--help" || left_out.count(o->get_name())) continue;
    line += " " + o->get_name();
    if (o->get_expected_max() > 0) line += " " + Joined(o->results());
  }
  return line;
}

void AddTaskFileHashes(provenance::Config& config, const task::TaskRegistry& registry) {
  provenance::Config files = provenance::Config::object();
  for (const task::TaskSpec& spec : registry.tasks()) {
    files[spec.id] = provenance::FileSha256(spec.file);
  }
  config["task-files"] = files;
}

void AddCodeVersion(provenance::Config& config) { config["code"] = provenance::CodeVersion(); }

}  // namespace decobench::cli
