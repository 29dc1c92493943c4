// Evaluation results: one record per episode in a JSON-lines log (durable, resumable), the
// aggregation of success rates per seed (mean ± population std over seeds, as the paper reports
// them) and the paper-shaped tables (Table I: atomic tasks, Table II: long-horizon tasks) in
// Markdown, CSV and LaTeX. The format is documented in docs/evaluation.md.
#pragma once

#include <decobench/eval/chart.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace decobench::eval {

// Version of the record layout written to every JSONL line ("version"). Version 2 added
// "status", "config" and "command" (docs/evaluation.md); version 1 lines are still read (they
// have no provenance: an evaluation does not resume onto them).
inline constexpr int kRecordVersion = 2;

// How an episode ended: a result ("success", "failure") or no result because the policy or
// planner server could not be used ("infrastructure": unreachable, disconnected, timed out or
// HTTP 5xx). Infrastructure episodes are excluded from success rates and retried on resume.
inline constexpr const char* kStatusSuccess = "success";
inline constexpr const char* kStatusFailure = "failure";
inline constexpr const char* kStatusInfrastructure = "infrastructure";
// Times an episode is tried while it keeps ending on infrastructure before a resume stops
// retrying it (eval --retry-infrastructure tries again).
inline constexpr int kMaxInfrastructureAttempts = 3;

// How one skill of an episode went.
struct SkillOutcome {
  std::string instruction;    // what the policy was conditioned on
  std::string task;           // atomic task of the plan step ("" when DeCo is off)
  std::string status;         // e.g. "completed", "budget_exhausted", "policy_error", ...
  int keyframes = 0;          // keyframes executed for this skill
  std::string reason;         // why it ended, for anything but success
  double sim_seconds = 0.0;   // simulated time spent in the skill
  double wall_seconds = 0.0;  // wall-clock time spent in the skill
  // Where the monitor's goal pose came from: "policy" (its prediction), "library" (the
  // decomposition library's goal relative to the skill's object) or "" (none: cycle only).
  std::string goal_source;
  bool operator==(const SkillOutcome& other) const = default;
};

// A perturbation the evaluator applied during an episode (the task file's `perturbations`).
struct PerturbationEvent {
  int index = 0;              // position in the task file's list
  double sim_seconds = 0.0;   // simulated time since the episode's start when it fired
  int skills_completed = 0;   // DeCo skills completed before it fired
  std::string description;    // e.g. "after skill 1: set drawer_bottom_joint to 0 (pushed shut)"
  std::string error;          // "" when applied, else why it could not be
  bool operator==(const PerturbationEvent& other) const = default;
};

// One evaluated episode.
struct EpisodeRecord {
  std::string task;  // task id
  std::string kind;  // "atomic", "source" or "long_horizon"
  int variation = 0;
  std::string variation_name;
  std::uint64_t eval_seed = 0;    // the evaluation seed (one of --seeds)
  int episode = 0;                // episode index within (task, eval_seed)
  std::uint64_t init_seed = 0;    // seed of the initial state actually applied
  std::string instruction;        // the task instruction of the episode
  std::string policy;             // Policy::Name()
  std::string variant;            // free label of the configuration (e.g. "K=0"); "" by default
  bool deco = false;              // DeCo on (planner + scheduler + chaining) or off
  std::string planner;            // planner backend name ("" when DeCo is off)
  // DeCo's scene facts: "perceived" or "ground-truth" ("" when DeCo is off; logs written before
  // the field existed read as "ground-truth", which they used).
  std::string facts = "perceived";
  std::vector<std::string> plan;  // the planned atomic instructions (empty when DeCo is off)
  int replans = 0;                // times DeCo re-planned (after a failed skill, or closed loop)
  // Closed-loop DeCo (--closed-loop): the scene was perceived again after every skill and the
  // plan re-made when the facts differed from the skill model's prediction.
  bool closed_loop = false;
  std::vector<std::string> replan_reasons;  // why each re-plan happened, in order
  std::vector<PerturbationEvent> perturbations;  // in the order they fired
  std::vector<SkillOutcome> skills;
  bool success = false;
  std::string failure_reason;  // "" on success
  int keyframes = 0;           // keyframes executed in the whole episode
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
  // kStatusSuccess, kStatusFailure or kStatusInfrastructure (derived from `success` when a
  // version-1 line lacks it).
  std::string status;
  // The id of the configuration that produced the record (provenance::ConfigId; the
  // configuration itself is in configs.jsonl next to the log); "" in version-1 lines.
  std::string config;
  // The command that produced the record (what the tables state); "" in version-1 lines.
  std::string command;
  // True when the episode has no result because of infrastructure.
  bool infrastructure() const { return status == kStatusInfrastructure; }
  bool operator==(const EpisodeRecord& other) const = default;
};

void to_json(nlohmann::json& j, const PerturbationEvent& e);
void from_json(const nlohmann::json& j, PerturbationEvent& e);
void to_json(nlohmann::json& j, const SkillOutcome& s);
void from_json(const nlohmann::json& j, SkillOutcome& s);
void to_json(nlohmann::json& j, const EpisodeRecord& r);
// Strict: every field must be present with its type (unknown fields are ignored); throws
// std::invalid_argument naming the field.
void from_json(const nlohmann::json& j, EpisodeRecord& r);

// The identity of an episode in an evaluation: policy, variant, deco, task, eval seed, episode
// and, with DeCo, its scene facts and whether it ran closed-loop.
std::string EpisodeKey(const EpisodeRecord& record);
std::string EpisodeKey(const std::string& policy, const std::string& variant, bool deco,
                       const std::string& task, std::uint64_t eval_seed, int episode,
                       const std::string& facts = "perceived", bool closed_loop = false);

// A record as one line of the JSON-lines log, with its newline (what JsonlLog::Append writes).
std::string RecordLine(const EpisodeRecord& record);

// Appends records to a JSON-lines file, one line per record, each written with a single write()
// and made durable with fsync before Append returns. At open, an unterminated last line left by
// an interrupted writer is completed (if it is a whole record) or cut off. Not for two writers
// at once; not copyable.
class JsonlLog {
 public:
  // Opens (creating parent folders and the file when absent) for appending; throws
  // std::runtime_error naming the file and the system error.
  explicit JsonlLog(const std::filesystem::path& path);
  ~JsonlLog();
  JsonlLog(const JsonlLog&) = delete;
  JsonlLog& operator=(const JsonlLog&) = delete;

  // Appends one record durably; throws std::runtime_error on a write or sync failure.
  void Append(const EpisodeRecord& record);
  // What the open repaired ("" when the file ended cleanly).
  const std::string& repair() const { return repair_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::string repair_;
};

struct LoadedLog {
  std::vector<EpisodeRecord> records;
  std::vector<std::string> warnings;  // e.g. a dropped truncated last line, with file:line
};

// Reads a JSON-lines log. An unterminated last line that is not a whole record (an interrupted
// append) is dropped with a warning; any other bad line throws std::runtime_error naming
// file:line and the problem. A missing file yields no records.
LoadedLog LoadJsonl(const std::filesystem::path& path);

// Keys (EpisodeKey) of the records with a result (success or failure): the episodes an
// interrupted evaluation need not run again.
std::set<std::string> CompletedKeys(const std::vector<EpisodeRecord>& records);

// "Produced by" of a table: the distinct commands of `records` in the order they first appear,
// joined by " && "; records without a command (version 1) add `fallback` once.
std::string ProducedBy(const std::vector<EpisodeRecord>& records, const std::string& fallback);

// The configurations of a log folder (<folder>/configs.jsonl): one JSON line per configuration
// {"id", "config", "git"}, appended before the first record that uses it.
struct ConfigStore {
  std::filesystem::path path;
  std::map<std::string, nlohmann::ordered_json> configs;  // id -> configuration
};
// Reads <folder>/configs.jsonl (none: empty); throws std::runtime_error naming file:line.
ConfigStore LoadConfigs(const std::filesystem::path& folder);
// Appends `config` under `id` durably unless the store has it already.
void SaveConfig(ConfigStore& store, const std::string& id, const nlohmann::ordered_json& config,
                const std::string& git);

// Success of one (configuration, task) for one seed.
struct SeedRate {
  int successes = 0;
  int episodes = 0;
  double percent() const { return episodes == 0 ? 0.0 : 100.0 * successes / episodes; }
};

// One task of one configuration: success % per seed, mean and population std over seeds.
struct TaskSummary {
  std::string task;
  std::string kind;
  std::map<std::uint64_t, SeedRate> seeds;
  double mean = 0.0;  // mean over seeds of the per-seed success %
  double std = 0.0;   // population standard deviation (divide by the number of seeds)
  int episodes = 0;   // episodes with a result
  int infrastructure = 0;  // episodes without a result (infrastructure failures), not in `seeds`
};

// A configuration: policy, variant label and DeCo on/off.
struct ConfigSummary {
  std::string policy;
  std::string variant;
  bool deco = false;
  std::string facts;  // DeCo's scene facts ("" when DeCo is off)
  bool closed_loop = false;  // DeCo re-perceived and re-planned after every skill
  std::map<std::string, TaskSummary> tasks;  // by task id
  double average = 0.0;  // mean over its tasks of their mean (the paper's "Avg.")
  // Population std over seeds of the per-seed average over tasks; seeds that some task lacks
  // are left out (0 when no seed is shared by every task).
  double average_std = 0.0;
  // "oracle", "oracle + DeCo", "oracle + DeCo (K=0)", "oracle + DeCo [ground-truth facts]",
  // "oracle + DeCo closed-loop".
  std::string Label() const;
};

struct Aggregation {
  std::vector<ConfigSummary> configs;  // sorted by policy, variant, then DeCo off before on
};

// Groups records by (policy, variant, deco, task) and by eval seed. A duplicate episode key
// counts once: its last result wins; an episode with only infrastructure records counts in
// TaskSummary::infrastructure and not in the rates.
Aggregation Aggregate(const std::vector<EpisodeRecord>& records);

// The average row of a configuration over some tasks.
struct Average {
  double mean = 0.0, std = 0.0;
  int tasks = 0;  // tasks of `rows` the configuration has
};
// Mean of the task means over `rows` (tasks without a result left out), and the population std
// over the seeds every one of them has of the per-seed average.
Average AverageOver(const ConfigSummary& config, const std::vector<std::string>& rows);

struct TableOptions {
  std::string title;       // e.g. "Table II: long-horizon tasks"
  std::string created_by;  // the command that produced the table, stated in every file
  // Rows in this order; tasks not listed are left out. Empty: every task, sorted by id.
  std::vector<std::string> tasks;
  std::map<std::string, std::string> task_labels;  // display names; default: the task id
  // Tasks that are not the paper's (our own compositions): when rows include some, a second
  // average row over the paper's tasks alone follows the average (comparable with the paper).
  std::set<std::string> non_paper_tasks;
};

// The rows that are the paper's tasks (for a second average row); empty when every row is.
std::vector<std::string> PaperRows(const std::vector<std::string>& rows,
                                   const TableOptions& options);
// "Average (the paper's N tasks)".
std::string PaperAverageLabel(const std::vector<std::string>& paper_rows);

// The tables: rows = tasks plus an "Average" row, columns = configurations (policy alone,
// policy + DeCo). Cells "mean ± std" with two decimals; "–" where a configuration lacks a task.
std::string MarkdownTable(const Aggregation& aggregation, const TableOptions& options);
// CSV: a "# produced by: ..." comment line, then a header and one row per task.
std::string CsvTable(const Aggregation& aggregation, const TableOptions& options);
// A LaTeX tabular in the paper's style (booktabs, "98.33 {$_{\pm 2.36}$}").
std::string LatexTable(const Aggregation& aggregation, const TableOptions& options);
// The tables' figure: one group of bars per row (and the average), one bar per configuration.
BarChart Chart(const Aggregation& aggregation, const TableOptions& options);
// Writes <stem>.md, <stem>.csv, <stem>.tex and the figure <stem>.svg (each to a temporary name,
// then renamed); throws std::runtime_error naming the file on failure.
void WriteTables(const Aggregation& aggregation, const TableOptions& options,
                 const std::filesystem::path& stem);

}  // namespace decobench::eval
