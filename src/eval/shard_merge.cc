#include <decobench/eval/shard_merge.h>
#include <decobench/parallel/shard.h>
#include <decobench/provenance/atomic_file.h>
#include <decobench/provenance/output_lock.h>
#include <decobench/provenance/provenance.h>
#include <decobench/provenance/shard_manifest.h>
#include <fmt/format.h>

#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

namespace decobench::eval {
namespace {

namespace fs = std::filesystem;

// The records that must share one configuration: one policy setting (all tasks, seeds, episodes).
std::string ConfigGroup(const EpisodeRecord& r) {
  return fmt::format("policy '{}'{}, DeCo {}{}{}", r.policy,
                     r.variant.empty() ? "" : fmt::format(" (variant '{}')", r.variant),
                     r.deco ? "on" : "off", r.deco ? ", facts " + r.facts : "",
                     r.closed_loop ? ", closed-loop" : "");
}

// The configuration lines of a shard folder (configs.jsonl), by id, as written.
std::map<std::string, nlohmann::ordered_json> ConfigLines(const fs::path& folder) {
  std::map<std::string, nlohmann::ordered_json> lines;
  const ConfigStore store = LoadConfigs(folder);  // validates; names file:line
  std::ifstream in(store.path, std::ios::binary);
  for (std::string line; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      nlohmann::ordered_json j = nlohmann::ordered_json::parse(line);
      lines.emplace(j.at("id").get<std::string>(), std::move(j));
    } catch (const std::exception&) {
      // an interrupted last append, which LoadConfigs accepted as such
    }
  }
  return lines;
}

struct ShardLog {
  fs::path folder;
  provenance::ShardManifest manifest;
  std::vector<EpisodeRecord> records;
  std::map<std::string, nlohmann::ordered_json> config_lines;
};

std::string Name(const fs::path& folder) { return folder.filename().string(); }

}  // namespace

EvalMergeSummary MergeEvalShards(const fs::path& dir, const fs::path& out, bool allow_incomplete) {
  const std::vector<fs::path> folders = parallel::ShardFolders(dir);
  EvalMergeSummary summary;
  summary.shards = static_cast<int>(folders.size());
  // Held to the end: no shard may be written (or the output touched) while it is read.
  std::vector<std::unique_ptr<provenance::OutputLock>> locks;
  for (const fs::path& folder : folders) {
    locks.push_back(std::make_unique<provenance::OutputLock>(folder, "decobench merge"));
  }
  // One command for all shards: the same grid, cut the same way.
  const std::vector<provenance::ShardManifest> manifests =
      provenance::ReadShardSet(folders, "eval");
  summary.command = manifests.front().command;
  std::vector<ShardLog> shards;
  for (size_t i = 0; i < folders.size(); ++i) {
    ShardLog shard;
    shard.folder = folders[i];
    shard.manifest = manifests[i];
    LoadedLog loaded = LoadJsonl(folders[i] / "episodes.jsonl");
    for (const std::string& w : loaded.warnings) summary.warnings.push_back(w);
    shard.records = std::move(loaded.records);
    shard.config_lines = ConfigLines(folders[i]);
    shards.push_back(std::move(shard));
  }
  // Every record's configuration is known, and one policy setting has one configuration.
  std::map<std::string, std::pair<std::string, const nlohmann::ordered_json*>> group_config;
  std::map<std::string, std::string> owner;  // episode key -> shard folder name with its result
  std::vector<std::string> incomplete;
  for (const ShardLog& s : shards) {
    std::set<std::string> results;
    for (const EpisodeRecord& r : s.records) {
      const std::string where =
          fmt::format("{}: episode {} of task {}, seed {}", (s.folder / "episodes.jsonl").string(),
                      r.episode, r.task, r.eval_seed);
      auto line = s.config_lines.find(r.config);
      if (r.config.empty() || line == s.config_lines.end()) {
        throw std::runtime_error(fmt::format(
            "{}: its configuration '{}' is not in {}: the shard's folder is incomplete or was "
            "written by an older version; re-run that shard into a new folder",
            where, r.config, (s.folder / "configs.jsonl").string()));
      }
      const nlohmann::ordered_json& config = line->second.at("config");
      const std::string group = ConfigGroup(r);
      auto [it, first] = group_config.emplace(group, std::make_pair(Name(s.folder), &config));
      if (!first) {
        if (auto d = provenance::FirstDifference(*it->second.second, config)) {
          throw std::runtime_error(fmt::format(
              "{}: the records of {} were made under another configuration than those of {}: "
              "{}. The shards of one merge must share their configuration (code version, options, "
              "task files, models); re-run the odd shard",
              Name(s.folder), group, it->second.first, provenance::DescribeDifference(*d)));
        }
      }
      if (r.infrastructure()) continue;
      const std::string key = EpisodeKey(r);
      auto [o, fresh] = owner.emplace(key, Name(s.folder));
      if (!fresh && o->second != Name(s.folder)) {
        throw std::runtime_error(fmt::format(
            "{}: this episode also has a result in {}; a partition gives each episode to one "
            "shard, so one of the folders holds another run's records: move it away",
            where, o->second));
      }
      results.insert(key);
    }
    summary.expected += s.manifest.items;
    summary.results += static_cast<long long>(results.size());
    if (static_cast<long long>(results.size()) < s.manifest.items) {
      incomplete.push_back(
          fmt::format("{} ({} of {} episodes)", Name(s.folder), results.size(), s.manifest.items));
    }
  }
  if (!incomplete.empty() && !allow_incomplete) {
    std::string list;
    for (const std::string& i : incomplete) list += (list.empty() ? "" : ", ") + i;
    throw std::runtime_error(fmt::format(
        "{}: shards without a result for every episode: {}. Re-run each with its command and "
        "--shard (it resumes where it stopped), or merge with --allow-incomplete",
        dir.string(), list));
  }

  // The output: a new folder, or one an earlier merge wrote (never another run's log).
  locks.push_back(std::make_unique<provenance::OutputLock>(out, "decobench merge"));
  if (fs::exists(out / "episodes.jsonl") && !fs::exists(out / kMergeManifestName)) {
    throw std::runtime_error(fmt::format(
        "{}: already holds an evaluation log that no merge wrote; merge into another --out "
        "(nothing was changed)",
        (out / "episodes.jsonl").string()));
  }
  std::string log_text, config_text;
  std::set<std::string> written_configs;
  for (const ShardLog& s : shards) {
    for (const EpisodeRecord& r : s.records) {
      log_text += RecordLine(r);
      summary.records.push_back(r);
      if (written_configs.insert(r.config).second) {
        config_text += s.config_lines.at(r.config).dump(-1, ' ', false,
                                                        nlohmann::json::error_handler_t::replace) +
                       "\n";
      }
    }
  }
  nlohmann::ordered_json manifest = {
      {"format", "decobench-merge"},       {"kind", "eval"},
      {"command", summary.command},        {"shards", nlohmann::json::array()},
      {"records", summary.records.size()}, {"episodes", summary.expected},
      {"with_result", summary.results}};
  for (const ShardLog& s : shards) manifest["shards"].push_back(fs::absolute(s.folder).string());
  // The manifest goes first: a merge interrupted after it is recognised as a merge's output.
  provenance::WriteFileAtomically(out / kMergeManifestName, manifest.dump(2) + "\n");
  provenance::WriteFileAtomically(out / "configs.jsonl", config_text);
  provenance::WriteFileAtomically(out / "episodes.jsonl", log_text);
  return summary;
}

}  // namespace decobench::eval
