#include <decobench/eval/results.h>
#include <decobench/eval/table_format.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace decobench::eval {
namespace {

using nlohmann::json;

// Reads field `key` of `j` into `out`, naming the field when it is absent or of the wrong type.
template <typename T>
void Field(const json& j, const char* key, T& out) {
  auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument(fmt::format("missing field '{}'", key));
  try {
    out = it->template get<T>();
  } catch (const json::exception& e) {
    throw std::invalid_argument(fmt::format("field '{}': {}", key, e.what()));
  }
}

// A field added after version 1 was released: absent in older logs, then `out` keeps its default.
template <typename T>
void OptionalField(const json& j, const char* key, T& out) {
  if (j.contains(key)) Field(j, key, out);
}

std::string SystemError(const std::string& what, const std::filesystem::path& path) {
  return fmt::format("{} {}: {}", what, path.string(), std::strerror(errno));
}

std::string Dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

EpisodeRecord ParseRecord(const std::string& line) {
  const json j = json::parse(line);  // throws json::parse_error
  if (!j.is_object()) throw std::invalid_argument("the line is not a JSON object");
  return j.get<EpisodeRecord>();
}

bool TryParseRecord(const std::string& line) {
  try {
    ParseRecord(line);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void FsyncDirectory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the file itself is synced
  ::fsync(fd);
  ::close(fd);
}

void WriteAll(int fd, const std::string& data, const std::filesystem::path& path) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(SystemError("cannot write to", path));
    }
    done += static_cast<size_t>(n);
  }
}

}  // namespace

void to_json(json& j, const PerturbationEvent& e) {
  j = json{{"index", e.index},
           {"sim_seconds", e.sim_seconds},
           {"skills_completed", e.skills_completed},
           {"description", e.description},
           {"error", e.error}};
}

void from_json(const json& j, PerturbationEvent& e) {
  Field(j, "index", e.index);
  Field(j, "sim_seconds", e.sim_seconds);
  Field(j, "skills_completed", e.skills_completed);
  Field(j, "description", e.description);
  Field(j, "error", e.error);
}

void to_json(json& j, const SkillOutcome& s) {
  j = json{{"instruction", s.instruction},  {"task", s.task},     {"status", s.status},
           {"keyframes", s.keyframes},      {"reason", s.reason}, {"sim_seconds", s.sim_seconds},
           {"wall_seconds", s.wall_seconds}, {"goal_source", s.goal_source}};
}

void from_json(const json& j, SkillOutcome& s) {
  Field(j, "instruction", s.instruction);
  Field(j, "task", s.task);
  Field(j, "status", s.status);
  Field(j, "keyframes", s.keyframes);
  Field(j, "reason", s.reason);
  Field(j, "sim_seconds", s.sim_seconds);
  Field(j, "wall_seconds", s.wall_seconds);
  OptionalField(j, "goal_source", s.goal_source);
}

void to_json(json& j, const EpisodeRecord& r) {
  j = json{{"version", kRecordVersion},
           {"task", r.task},
           {"kind", r.kind},
           {"variation", r.variation},
           {"variation_name", r.variation_name},
           {"eval_seed", r.eval_seed},
           {"episode", r.episode},
           {"init_seed", r.init_seed},
           {"instruction", r.instruction},
           {"policy", r.policy},
           {"variant", r.variant},
           {"deco", r.deco},
           {"planner", r.planner},
           {"facts", r.facts},
           {"plan", r.plan},
           {"skills", r.skills},
           {"success", r.success},
           {"failure_reason", r.failure_reason},
           {"keyframes", r.keyframes},
           {"replans", r.replans},
           {"closed_loop", r.closed_loop},
           {"replan_reasons", r.replan_reasons},
           {"perturbations", r.perturbations},
           {"sim_seconds", r.sim_seconds},
           {"wall_seconds", r.wall_seconds},
           {"status", r.status.empty() ? (r.success ? kStatusSuccess : kStatusFailure) : r.status},
           {"config", r.config},
           {"command", r.command}};
}

void from_json(const json& j, EpisodeRecord& r) {
  int version = 0;
  Field(j, "version", version);
  if (version != 1 && version != kRecordVersion) {
    throw std::invalid_argument(fmt::format(
        "field 'version': {} is not a supported record version (1 or {})", version,
        kRecordVersion));
  }
  Field(j, "task", r.task);
  Field(j, "kind", r.kind);
  Field(j, "variation", r.variation);
  Field(j, "variation_name", r.variation_name);
  Field(j, "eval_seed", r.eval_seed);
  Field(j, "episode", r.episode);
  Field(j, "init_seed", r.init_seed);
  Field(j, "instruction", r.instruction);
  Field(j, "policy", r.policy);
  Field(j, "variant", r.variant);
  Field(j, "deco", r.deco);
  Field(j, "planner", r.planner);
  Field(j, "plan", r.plan);
  r.facts = r.deco ? "ground-truth" : "";  // what logs without the field used
  OptionalField(j, "facts", r.facts);
  OptionalField(j, "replans", r.replans);
  r.closed_loop = false;  // logs without the fields ran open-loop and unperturbed
  r.replan_reasons.clear();
  r.perturbations.clear();
  OptionalField(j, "closed_loop", r.closed_loop);
  OptionalField(j, "replan_reasons", r.replan_reasons);
  if (auto p = j.find("perturbations"); p != j.end()) {
    if (!p->is_array()) throw std::invalid_argument("field 'perturbations': not an array");
    for (size_t i = 0; i < p->size(); ++i) {
      try {
        r.perturbations.push_back((*p)[i].get<PerturbationEvent>());
      } catch (const std::exception& e) {
        throw std::invalid_argument(fmt::format("perturbations[{}]: {}", i, e.what()));
      }
    }
  }
  auto skills = j.find("skills");
  if (skills == j.end() || !skills->is_array()) {
    throw std::invalid_argument("missing field 'skills' (an array)");
  }
  r.skills.clear();
  for (size_t i = 0; i < skills->size(); ++i) {
    try {
      r.skills.push_back((*skills)[i].get<SkillOutcome>());
    } catch (const std::exception& e) {
      throw std::invalid_argument(fmt::format("skills[{}]: {}", i, e.what()));
    }
  }
  Field(j, "success", r.success);
  Field(j, "failure_reason", r.failure_reason);
  Field(j, "keyframes", r.keyframes);
  Field(j, "sim_seconds", r.sim_seconds);
  Field(j, "wall_seconds", r.wall_seconds);
  r.status.clear();
  r.config.clear();
  r.command.clear();
  if (version >= 2) {
    Field(j, "status", r.status);
    Field(j, "config", r.config);
    Field(j, "command", r.command);
    if (r.status != kStatusSuccess && r.status != kStatusFailure &&
        r.status != kStatusInfrastructure) {
      throw std::invalid_argument(fmt::format(
          "field 'status': '{}' is not one of success, failure, infrastructure", r.status));
    }
    if ((r.status == kStatusSuccess) != r.success) {
      throw std::invalid_argument(
          fmt::format("field 'status': '{}' contradicts 'success': {}", r.status, r.success));
    }
  } else {
    r.status = r.success ? kStatusSuccess : kStatusFailure;
  }
}

std::string EpisodeKey(const std::string& policy, const std::string& variant, bool deco,
                       const std::string& task, std::uint64_t eval_seed, int episode,
                       const std::string& facts, bool closed_loop) {
  // JSON-quoting the strings keeps the key unambiguous whatever characters they hold.
  json key = json::array({policy, variant, deco, task, eval_seed, episode});
  if (deco) key.push_back(facts);
  if (deco && closed_loop) key.push_back("closed-loop");  // open-loop keys stay as they were
  return Dump(key);
}

std::string EpisodeKey(const EpisodeRecord& r) {
  return EpisodeKey(r.policy, r.variant, r.deco, r.task, r.eval_seed, r.episode, r.facts,
                    r.closed_loop);
}

// ---- JsonlLog --------------------------------------------------------------------------------

JsonlLog::JsonlLog(const std::filesystem::path& path) : path_(path) {
  if (path_.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path_.parent_path(), ec);
    if (ec) {
      throw std::runtime_error(
          fmt::format("cannot create folder {}: {}", path_.parent_path().string(), ec.message()));
    }
  }
  const bool existed = std::filesystem::exists(path_);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(SystemError("cannot open", path_));
  if (!existed) FsyncDirectory(path_.parent_path());

  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const std::string error = SystemError("cannot stat", path_);
    ::close(fd_);
    throw std::runtime_error(error);
  }
  const off_t size = st.st_size;
  if (size == 0) return;
  char last = 0;
  if (::pread(fd_, &last, 1, size - 1) != 1) {
    const std::string error = SystemError("cannot read", path_);
    ::close(fd_);
    throw std::runtime_error(error);
  }
  if (last == '\n') return;
  // Find where the unterminated last line starts, reading backwards in chunks.
  off_t start = 0;
  std::vector<char> chunk(4096);
  for (off_t end = size; end > 0 && start == 0;) {
    const off_t begin = std::max<off_t>(0, end - static_cast<off_t>(chunk.size()));
    const ssize_t n = ::pread(fd_, chunk.data(), end - begin, begin);
    if (n != end - begin) {
      const std::string error = SystemError("cannot read", path_);
      ::close(fd_);
      throw std::runtime_error(error);
    }
    for (off_t i = n - 1; i >= 0; --i) {
      if (chunk[i] == '\n') {
        start = begin + i + 1;
        break;
      }
    }
    end = begin;
  }
  std::string tail(size - start, '\0');
  if (::pread(fd_, tail.data(), tail.size(), start) != static_cast<ssize_t>(tail.size())) {
    const std::string error = SystemError("cannot read", path_);
    ::close(fd_);
    throw std::runtime_error(error);
  }
  try {
    if (TryParseRecord(tail)) {
      WriteAll(fd_, "\n", path_);
      repair_ = "completed a last record that lacked its newline";
    } else {
      if (::ftruncate(fd_, start) != 0)
        throw std::runtime_error(SystemError("cannot truncate", path_));
      repair_ = fmt::format("removed an unterminated last line of {} bytes (an interrupted append)",
                            tail.size());
    }
    if (::fsync(fd_) != 0) throw std::runtime_error(SystemError("cannot sync", path_));
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

JsonlLog::~JsonlLog() {
  if (fd_ >= 0) ::close(fd_);
}

std::string RecordLine(const EpisodeRecord& record) { return Dump(json(record)) + "\n"; }

void JsonlLog::Append(const EpisodeRecord& record) {
  const std::string line = RecordLine(record);
  // One write() per record: with O_APPEND a crash leaves at most one unterminated last line.
  WriteAll(fd_, line, path_);
  if (::fsync(fd_) != 0) throw std::runtime_error(SystemError("cannot sync", path_));
}

// ---- loading ---------------------------------------------------------------------------------

LoadedLog LoadJsonl(const std::filesystem::path& path) {
  LoadedLog log;
  if (!std::filesystem::exists(path)) return log;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(SystemError("cannot open", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  size_t pos = 0;
  int line_number = 0;
  while (pos < text.size()) {
    ++line_number;
    const size_t newline = text.find('\n', pos);
    const bool terminated = newline != std::string::npos;
    const std::string line = text.substr(pos, terminated ? newline - pos : std::string::npos);
    pos = terminated ? newline + 1 : text.size();
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      log.records.push_back(ParseRecord(line));
      if (!terminated) {
        log.warnings.push_back(fmt::format("{}:{}: the last record lacks its newline (kept)",
                                           path.string(), line_number));
      }
    } catch (const std::exception& e) {
      if (!terminated) {
        log.warnings.push_back(fmt::format(
            "{}:{}: dropped a truncated last line of {} bytes (an interrupted append): {}",
            path.string(), line_number, line.size(), e.what()));
        continue;
      }
      throw std::runtime_error(fmt::format("{}:{}: not a valid episode record: {}", path.string(),
                                           line_number, e.what()));
    }
  }
  return log;
}

std::set<std::string> CompletedKeys(const std::vector<EpisodeRecord>& records) {
  std::set<std::string> keys;
  for (const EpisodeRecord& r : records) {
    if (!r.infrastructure()) keys.insert(EpisodeKey(r));
  }
  return keys;
}

std::string ProducedBy(const std::vector<EpisodeRecord>& records, const std::string& fallback) {
  std::vector<std::string> commands;
  bool unrecorded = false;
  for (const EpisodeRecord& r : records) {
    if (r.command.empty()) {
      unrecorded = true;
    } else if (std::find(commands.begin(), commands.end(), r.command) == commands.end()) {
      commands.push_back(r.command);
    }
  }
  if (unrecorded && !fallback.empty() &&
      std::find(commands.begin(), commands.end(), fallback) == commands.end()) {
    commands.push_back(fallback);
  }
  std::string line;
  for (const std::string& c : commands) line += (line.empty() ? "" : " && ") + c;
  return line;
}

// ---- configurations --------------------------------------------------------------------------

ConfigStore LoadConfigs(const std::filesystem::path& folder) {
  ConfigStore store;
  store.path = folder / "configs.jsonl";
  if (!std::filesystem::exists(store.path)) return store;
  std::ifstream in(store.path, std::ios::binary);
  if (!in) throw std::runtime_error(SystemError("cannot open", store.path));
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const nlohmann::ordered_json j = nlohmann::ordered_json::parse(line);
      store.configs[j.at("id").get<std::string>()] = j.at("config");
    } catch (const std::exception& e) {
      if (in.peek() == EOF && !line.empty()) continue;  // an interrupted last append
      throw std::runtime_error(fmt::format("{}:{}: not a configuration line: {}",
                                           store.path.string(), number, e.what()));
    }
  }
  return store;
}

void SaveConfig(ConfigStore& store, const std::string& id, const nlohmann::ordered_json& config,
                const std::string& git) {
  if (store.configs.count(id)) return;
  if (store.path.has_parent_path()) std::filesystem::create_directories(store.path.parent_path());
  const int fd = ::open(store.path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(SystemError("cannot open", store.path));
  const nlohmann::ordered_json line = {{"id", id}, {"config", config}, {"git", git}};
  try {
    // A crash may have left an unterminated line: start on a line of our own.
    WriteAll(fd, "\n" + line.dump(-1, ' ', false, json::error_handler_t::replace) + "\n",
             store.path);
    if (::fsync(fd) != 0) throw std::runtime_error(SystemError("cannot sync", store.path));
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  store.configs[id] = config;
}

// ---- aggregation -----------------------------------------------------------------------------

std::string ConfigSummary::Label() const {
  std::string label = deco ? policy + (closed_loop ? " + DeCo closed-loop" : " + DeCo") : policy;
  if (!variant.empty()) label += fmt::format(" ({})", variant);
  if (deco && facts == "ground-truth") label += " [ground-truth facts]";
  return label;
}

namespace {

double Mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / v.size();
}

// Population standard deviation (numpy's default, ddof = 0).
double PopulationStd(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const double m = Mean(v);
  double sum = 0.0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / v.size());
}

}  // namespace

// Mean of the task means over `rows`, and the std over seeds shared by all of them.
Average AverageOver(const ConfigSummary& config, const std::vector<std::string>& rows) {
  Average a;
  std::vector<double> means;
  std::vector<const TaskSummary*> present;
  for (const std::string& task : rows) {
    auto it = config.tasks.find(task);
    if (it == config.tasks.end() || it->second.episodes == 0) continue;  // no result at all
    means.push_back(it->second.mean);
    present.push_back(&it->second);
  }
  a.tasks = static_cast<int>(present.size());
  a.mean = Mean(means);
  if (present.empty()) return a;
  std::vector<double> per_seed;
  for (const auto& [seed, rate] : present.front()->seeds) {
    std::vector<double> values;
    for (const TaskSummary* t : present) {
      auto s = t->seeds.find(seed);
      if (s != t->seeds.end()) values.push_back(s->second.percent());
    }
    if (values.size() == present.size()) per_seed.push_back(Mean(values));
  }
  a.std = PopulationStd(per_seed);
  return a;
}

Aggregation Aggregate(const std::vector<EpisodeRecord>& records) {
  // Episode key -> index of its last result, or of its last record when it has no result.
  std::map<std::string, size_t> last;
  for (size_t i = 0; i < records.size(); ++i) {
    auto [it, added] = last.emplace(EpisodeKey(records[i]), i);
    if (!added && (!records[i].infrastructure() || records[it->second].infrastructure())) {
      it->second = i;
    }
  }
  std::map<std::tuple<std::string, std::string, bool, std::string, bool>, ConfigSummary> configs;
  for (const auto& [key, index] : last) {
    const EpisodeRecord& r = records[index];
    const std::string facts = r.deco ? r.facts : "";
    const bool closed_loop = r.deco && r.closed_loop;
    ConfigSummary& c = configs[{r.policy, r.variant, r.deco, facts, closed_loop}];
    c.policy = r.policy;
    c.variant = r.variant;
    c.deco = r.deco;
    c.facts = facts;
    c.closed_loop = closed_loop;
    TaskSummary& t = c.tasks[r.task];
    t.task = r.task;
    t.kind = r.kind;
    if (r.infrastructure()) {
      ++t.infrastructure;
      continue;
    }
    SeedRate& s = t.seeds[r.eval_seed];
    ++s.episodes;
    s.successes += r.success ? 1 : 0;
    ++t.episodes;
  }
  Aggregation aggregation;
  for (auto& [key, c] : configs) {
    std::vector<std::string> all;
    for (auto& [id, t] : c.tasks) {
      std::vector<double> percents;
      for (const auto& [seed, rate] : t.seeds) percents.push_back(rate.percent());
      t.mean = Mean(percents);
      t.std = PopulationStd(percents);
      all.push_back(id);
    }
    const Average a = AverageOver(c, all);
    c.average = a.mean;
    c.average_std = a.std;
    aggregation.configs.push_back(std::move(c));
  }
  return aggregation;
}

// ---- tables ----------------------------------------------------------------------------------

namespace {

std::vector<std::string> Rows(const Aggregation& aggregation, const TableOptions& options) {
  if (!options.tasks.empty()) return options.tasks;
  std::set<std::string> ids;
  for (const ConfigSummary& c : aggregation.configs) {
    for (const auto& [id, t] : c.tasks) ids.insert(id);
  }
  return {ids.begin(), ids.end()};
}

std::string RowLabel(const TableOptions& options, const std::string& task) {
  auto it = options.task_labels.find(task);
  return it == options.task_labels.end() ? task : it->second;
}

// The task's summary when it has results (a task with only infrastructure failures has none).
const TaskSummary* Find(const ConfigSummary& c, const std::string& task) {
  auto it = c.tasks.find(task);
  return it == c.tasks.end() || it->second.episodes == 0 ? nullptr : &it->second;
}

// Episodes of `rows` without a result (infrastructure failures).
int Infrastructure(const ConfigSummary& c, const std::vector<std::string>& rows) {
  int n = 0;
  for (const std::string& task : rows) {
    auto it = c.tasks.find(task);
    if (it != c.tasks.end()) n += it->second.infrastructure;
  }
  return n;
}

std::string Number(double x) { return fmt::format("{:.2f}", x); }

// "oracle 240 (seeds 0, 1, 2)" for the rows shown.
std::string EpisodeNote(const ConfigSummary& c, const std::vector<std::string>& rows) {
  int episodes = 0;
  std::set<std::uint64_t> seeds;
  for (const std::string& task : rows) {
    if (const TaskSummary* t = Find(c, task)) {
      episodes += t->episodes;
      for (const auto& [seed, rate] : t->seeds) seeds.insert(seed);
    }
  }
  std::string list;
  for (std::uint64_t s : seeds) list += (list.empty() ? "" : ", ") + std::to_string(s);
  const int infrastructure = Infrastructure(c, rows);
  return fmt::format("{} episodes (seeds {}){}", episodes, list.empty() ? "none" : list,
                     infrastructure == 0
                         ? ""
                         : fmt::format(", {} without a result (infrastructure failures)",
                                       infrastructure));
}

std::string AverageSuffix(const Average& a, size_t rows) {
  return a.tasks == static_cast<int>(rows) ? "" : fmt::format(" ({} of {} tasks)", a.tasks, rows);
}

}  // namespace

// The rows that are the paper's tasks, and the label of their average row; empty when every
// row is (no second average then).
std::vector<std::string> PaperRows(const std::vector<std::string>& rows,
                                   const TableOptions& options) {
  std::vector<std::string> paper;
  for (const std::string& task : rows) {
    if (!options.non_paper_tasks.count(task)) paper.push_back(task);
  }
  if (paper.size() == rows.size()) paper.clear();
  return paper;
}

std::string PaperAverageLabel(const std::vector<std::string>& paper_rows) {
  return fmt::format("Average (the paper's {} task{})", paper_rows.size(),
                     paper_rows.size() == 1 ? "" : "s");
}

namespace {

// Which scene facts DeCo's columns planned from, e.g. "DeCo's scene facts: perceived from the
// observation"; "" when no column has DeCo.
std::string FactsNote(const Aggregation& aggregation) {
  std::set<std::string> modes;
  for (const ConfigSummary& c : aggregation.configs) {
    if (c.deco) modes.insert(c.facts);
  }
  std::string note;
  for (const std::string& m : modes) {
    note += note.empty() ? "DeCo's scene facts: " : "; ";
    note += m == "perceived" ? "perceived from the observation (cameras and proprioception)"
            : m == "ground-truth"
                ? "ground truth read from the simulator (privileged; columns marked so)"
                : m;
  }
  return note;
}

}  // namespace

std::string MarkdownTable(const Aggregation& aggregation, const TableOptions& options) {
  const std::vector<std::string> rows = Rows(aggregation, options);
  const std::vector<std::string> paper_rows = PaperRows(rows, options);
  std::string out;
  if (!options.title.empty()) out += fmt::format("# {}\n\n", OneLine(options.title));
  out += fmt::format("Produced by `{}`. ", OneLine(options.created_by));
  out +=
      "Success rate in %: mean ± standard deviation over evaluation seeds (population std, as "
      "the paper reports it); the average is the mean over the tasks shown, its ± the std over "
      "seeds of the per-seed average.\n\n";
  if (const std::string note = FactsNote(aggregation); !note.empty()) out += note + ".\n\n";
  out += "| task |";
  for (const ConfigSummary& c : aggregation.configs)
    out += fmt::format(" {} |", MarkdownEscape(c.Label()));
  out += "\n|---|";
  for (size_t i = 0; i < aggregation.configs.size(); ++i) out += "---|";
  out += "\n";
  for (const std::string& task : rows) {
    out += fmt::format("| {} |", MarkdownEscape(RowLabel(options, task)));
    for (const ConfigSummary& c : aggregation.configs) {
      const TaskSummary* t = Find(c, task);
      out += t ? fmt::format(" {} ± {} |", Number(t->mean), Number(t->std)) : " – |";
    }
    out += "\n";
  }
  auto average_row = [&](const std::string& label, const std::vector<std::string>& over) {
    out += fmt::format("| **{}** |", label);
    for (const ConfigSummary& c : aggregation.configs) {
      const Average a = AverageOver(c, over);
      out += a.tasks == 0 ? " – |"
                          : fmt::format(" **{}** ± {}{} |", Number(a.mean), Number(a.std),
                                        AverageSuffix(a, over.size()));
    }
    out += "\n";
  };
  average_row("Average", rows);
  if (!paper_rows.empty()) average_row(PaperAverageLabel(paper_rows), paper_rows);
  if (aggregation.configs.empty()) out += "\nNo episode records.\n";
  if (!aggregation.configs.empty()) {
    out += "\nEpisodes per configuration:";
    for (const ConfigSummary& c : aggregation.configs) {
      out += fmt::format(" {}: {};", MarkdownEscape(c.Label()), EpisodeNote(c, rows));
    }
    out.back() = '.';
    out += "\n";
  }
  int infrastructure = 0;
  for (const ConfigSummary& c : aggregation.configs) infrastructure += Infrastructure(c, rows);
  if (infrastructure > 0) {
    out += fmt::format(
        "\n**{} episode{} without a result**: the policy or planner server could not be used "
        "(unreachable, disconnected, timed out or HTTP 5xx). They are excluded from the rates; "
        "re-run the command to retry them.\n",
        infrastructure, infrastructure == 1 ? "" : "s");
  }
  return out;
}

std::string CsvTable(const Aggregation& aggregation, const TableOptions& options) {
  const std::vector<std::string> rows = Rows(aggregation, options);
  std::string out = fmt::format("# produced by: {}\n", OneLine(options.created_by));
  if (!options.title.empty()) out += fmt::format("# {}\n", OneLine(options.title));
  if (const std::string note = FactsNote(aggregation); !note.empty()) out += "# " + note + "\n";
  for (const ConfigSummary& c : aggregation.configs) {
    if (const int n = Infrastructure(c, rows); n > 0) {
      out += fmt::format("# {}: {} episodes without a result (infrastructure failures, not in "
                         "the rates)\n", OneLine(c.Label()), n);
    }
  }
  out += "task";
  for (const ConfigSummary& c : aggregation.configs) {
    for (const char* column : {"mean", "std", "episodes"}) {
      out += ',';
      out += CsvField(fmt::format("{} {}", c.Label(), column));
    }
  }
  out += "\n";
  for (const std::string& task : rows) {
    out += CsvField(RowLabel(options, task));
    for (const ConfigSummary& c : aggregation.configs) {
      const TaskSummary* t = Find(c, task);
      out += t ? fmt::format(",{},{},{}", Number(t->mean), Number(t->std), t->episodes) : ",,,";
    }
    out += "\n";
  }
  auto average_row = [&](const std::string& label, const std::vector<std::string>& over) {
    out += CsvField(label);
    for (const ConfigSummary& c : aggregation.configs) {
      const Average a = AverageOver(c, over);
      int episodes = 0;
      for (const std::string& task : over) {
        if (const TaskSummary* t = Find(c, task)) episodes += t->episodes;
      }
      out += a.tasks == 0 ? ",,," : fmt::format(",{},{},{}", Number(a.mean), Number(a.std), episodes);
    }
    out += "\n";
  };
  average_row("Average", rows);
  const std::vector<std::string> paper_rows = PaperRows(rows, options);
  if (!paper_rows.empty()) average_row(PaperAverageLabel(paper_rows), paper_rows);
  return out;
}

std::string LatexTable(const Aggregation& aggregation, const TableOptions& options) {
  const std::vector<std::string> rows = Rows(aggregation, options);
  std::string out = fmt::format("% Produced by: {}\n", OneLine(options.created_by));
  if (!options.title.empty()) out += fmt::format("% {}\n", OneLine(options.title));
  if (const std::string note = FactsNote(aggregation); !note.empty()) out += "% " + note + "\n";
  out += "% Success rate in %: mean and population std over evaluation seeds.\n";
  out += fmt::format("\\begin{{tabular}}{{l{}}}\n\\toprule\n",
                     std::string(aggregation.configs.size(), 'c'));
  out += "Task";
  for (const ConfigSummary& c : aggregation.configs)
    out += fmt::format(" & {}", LatexEscape(c.Label()));
  out += " \\\\\n\\midrule\n";
  for (const std::string& task : rows) {
    out += LatexEscape(RowLabel(options, task));
    for (const ConfigSummary& c : aggregation.configs) {
      const TaskSummary* t = Find(c, task);
      out += t ? fmt::format(" & {} {{$_{{\\pm {}}}$}}", Number(t->mean), Number(t->std)) : " & --";
    }
    out += " \\\\\n";
  }
  auto average_row = [&](const std::string& label, const std::vector<std::string>& over) {
    out += label;
    for (const ConfigSummary& c : aggregation.configs) {
      const Average a = AverageOver(c, over);
      out += a.tasks == 0 ? " & --"
                          : fmt::format(" & {} {{$_{{\\pm {}}}$}}{}", Number(a.mean),
                                        Number(a.std), LatexEscape(AverageSuffix(a, over.size())));
    }
    out += " \\\\\n";
  };
  out += "\\midrule\n";
  average_row("Avg. Success", rows);
  const std::vector<std::string> paper_rows = PaperRows(rows, options);
  if (!paper_rows.empty()) {
    average_row(fmt::format("Avg. (paper's {})", paper_rows.size()), paper_rows);
  }
  out += "\\bottomrule\n\\end{tabular}\n";
  return out;
}

BarChart Chart(const Aggregation& aggregation, const TableOptions& options) {
  BarChart chart;
  chart.title = options.title.empty() ? "Success rate" : options.title;
  chart.caption = options.created_by.empty() ? "" : "Produced by: " + OneLine(options.created_by);
  chart.y_label = "success % (mean ± std over seeds)";
  const std::vector<std::string> rows = Rows(aggregation, options);
  for (const std::string& task : rows) chart.groups.push_back(RowLabel(options, task));
  chart.groups.push_back("Average");
  const std::vector<std::string> paper_rows = PaperRows(rows, options);
  if (!paper_rows.empty()) chart.groups.push_back(PaperAverageLabel(paper_rows));
  for (const ConfigSummary& c : aggregation.configs) {
    chart.series.push_back(c.Label());
    std::vector<std::optional<Bar>> values;
    for (const std::string& task : rows) {
      const TaskSummary* t = Find(c, task);
      values.push_back(t ? std::optional<Bar>(Bar{t->mean, t->std}) : std::nullopt);
    }
    for (const auto* over : {&rows, &paper_rows}) {
      if (over->empty()) continue;
      const Average a = AverageOver(c, *over);
      values.push_back(a.tasks == 0 ? std::nullopt : std::optional<Bar>(Bar{a.mean, a.std}));
    }
    chart.values.push_back(std::move(values));
  }
  return chart;
}

void WriteTables(const Aggregation& aggregation, const TableOptions& options,
                 const std::filesystem::path& stem) {
  auto with = [&](const char* extension) {
    std::filesystem::path p = stem;
    p += extension;
    return p;
  };
  WriteFileAtomically(with(".md"), MarkdownTable(aggregation, options));
  WriteFileAtomically(with(".csv"), CsvTable(aggregation, options));
  WriteFileAtomically(with(".tex"), LatexTable(aggregation, options));
  WriteFileAtomically(with(".svg"), BarChartSvg(Chart(aggregation, options)));
}

}  // namespace decobench::eval
