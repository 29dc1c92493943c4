#include <decobench/cli/merge_command.h>
#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/eval/evaluator.h>
#include <decobench/eval/shard_merge.h>
#include <decobench/parallel/shard.h>
#include <decobench/provenance/atomic_file.h>
#include <decobench/provenance/output_lock.h>
#include <decobench/provenance/provenance.h>
#include <decobench/provenance/shard_manifest.h>
#include <fmt/format.h>

#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

namespace decobench::cli {
namespace {

namespace fs = std::filesystem;

std::string Name(const fs::path& folder) { return folder.filename().string(); }

// The datasets (<task>.hdf5) a generate shard finalized, by task id.
std::map<std::string, fs::path> ShardDatasets(const fs::path& folder) {
  std::map<std::string, fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().extension() == ".hdf5") {
      files[entry.path().stem().string()] = entry.path();
    }
  }
  return files;
}

int MergeGenerateShards(const MergeArgs& args, const std::vector<fs::path>& folders) {
  std::vector<std::unique_ptr<provenance::OutputLock>> locks;  // no shard runs while read
  for (const fs::path& folder : folders) {
    locks.push_back(std::make_unique<provenance::OutputLock>(folder, "decobench merge"));
  }
  const std::vector<provenance::ShardManifest> manifests =
      provenance::ReadShardSet(folders, "generate");
  const provenance::ShardManifest& first = manifests.front();
  for (size_t s = 0; s < folders.size(); ++s) {
    const fs::path& folder = folders[s];
    const provenance::ShardManifest& m = manifests[s];
    if (m.config != first.config) {
      std::string why = "their configurations differ";
      try {
        if (auto d = provenance::FirstDifference(provenance::Config::parse(first.config),
                                                 provenance::Config::parse(m.config))) {
          why = provenance::DescribeDifference(*d);
        }
      } catch (const std::exception&) {
      }
      throw std::runtime_error(fmt::format(
          "{} and {} were made under different configurations ({}); re-run the odd shard with "
          "the same program and task files",
          Name(folders.front()), Name(folder), why));
    }
  }
  // Which shard files make each task's dataset; how many episodes each shard has.
  std::map<std::string, std::vector<fs::path>> inputs;
  std::vector<std::string> incomplete;
  long long episodes = 0;
  for (size_t s = 0; s < folders.size(); ++s) {
    long long have = 0;
    for (const auto& [task, file] : ShardDatasets(folders[s])) {
      have += dataset::DatasetReader(file).NumEpisodes();
      inputs[task].push_back(file);
    }
    episodes += have;
    if (have < manifests[s].items) {
      incomplete.push_back(
          fmt::format("{} ({} of {} episodes)", Name(folders[s]), have, manifests[s].items));
    }
  }
  if (!incomplete.empty() && !args.allow_incomplete) {
    std::string list;
    for (const std::string& i : incomplete) list += (list.empty() ? "" : ", ") + i;
    throw std::runtime_error(fmt::format(
        "{}: shards without every episode: {}. Re-run each with its command and --shard (it "
        "resumes where it stopped), or merge with --allow-incomplete",
        args.in_dir.string(), list));
  }
  const fs::path out = args.out_dir.empty() ? args.in_dir : args.out_dir;
  locks.push_back(std::make_unique<provenance::OutputLock>(out, "decobench merge"));
  if (!fs::exists(out / eval::kMergeManifestName)) {
    for (const auto& [task, files] : inputs) {
      if (fs::exists(out / (task + ".hdf5"))) {
        throw std::runtime_error(fmt::format(
            "{}: exists and no merge wrote it; merge into another --out (nothing was changed)",
            (out / (task + ".hdf5")).string()));
      }
    }
  }
  nlohmann::ordered_json manifest = {{"format", "decobench-merge"},
                                     {"kind", "generate"},
                                     {"command", manifests.front().command},
                                     {"shards", nlohmann::json::array()},
                                     {"episodes", episodes}};
  for (const fs::path& f : folders) manifest["shards"].push_back(fs::absolute(f).string());
  provenance::WriteFileAtomically(out / eval::kMergeManifestName, manifest.dump(2) + "\n");
  for (const auto& [task, files] : inputs) {
    const fs::path file = out / (task + ".hdf5");
    dataset::MergeDatasetFiles(files, file);
    std::cout << fmt::format("{}: {} episodes from {} shards\n", file.string(),
                             dataset::DatasetReader(file).NumEpisodes(), files.size());
  }
  if (!incomplete.empty()) {
    std::cerr << fmt::format("decobench merge: {} shard(s) incomplete (--allow-incomplete)\n",
                             incomplete.size());
  }
  return 0;
}

int MergeEvalShards(const MergeArgs& args) {
  const fs::path out = args.out_dir.empty() ? args.in_dir : args.out_dir;
  const eval::EvalMergeSummary s = eval::MergeEvalShards(args.in_dir, out, args.allow_incomplete);
  for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";
  std::cout << fmt::format("{}: {} records from {} shards ({} of {} episodes with a result)\n",
                           (out / "episodes.jsonl").string(), s.records.size(), s.shards, s.results,
                           s.expected);
  if (!args.tables_stem.empty()) {
    const task::TaskRegistry registry =
        task::TaskRegistry::Load(args.task_dir.empty() ? fs::path(kTaskDir) : args.task_dir);
    for (const fs::path& f :
         eval::WriteEvalTables(registry, s.records, args.tables_stem, s.command)) {
      std::cout << "wrote " << f.string() << "\n";
    }
  }
  return 0;
}

}  // namespace

int RunMerge(const MergeArgs& args) {
  const std::vector<fs::path> folders = parallel::ShardFolders(args.in_dir);
  const provenance::ShardManifest first = provenance::ReadShardManifest(folders.front());
  if (first.kind == "eval") return MergeEvalShards(args);
  if (first.kind == "generate") return MergeGenerateShards(args, folders);
  throw std::runtime_error(fmt::format("{}: field 'kind' is '{}'; known: eval, generate",
                                       (folders.front() / provenance::kShardManifestName).string(),
                                       first.kind));
}

void AddMergeCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Join the shards of a sharded generate or eval (--shard I/N) into one output");
  cmd->add_option("--in", args->in_dir, "The --out folder the shards wrote into (shard-I-of-N/)")
      ->required();
  cmd->add_option("--out", args->out_dir, "Where the merged output goes (default: --in)");
  cmd->add_option("--tables", args->tables_stem,
                  "Eval shards: also write the tables (<stem>_long_horizon.md, ...)");
  cmd->add_option("--tasks-dir", args->task_dir, "Task folder for the tables (default: shipped)");
  cmd->add_flag("--allow-incomplete", args->allow_incomplete,
                "Merge even when a shard lacks some of its episodes (they are counted, not made)");
  cmd->callback([args, &exit_code] { exit_code = RunMerge(*args); });
}

}  // namespace decobench::cli
