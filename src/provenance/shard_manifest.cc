#include <decobench/provenance/atomic_file.h>
#include <decobench/provenance/shard_manifest.h>
#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace decobench::provenance {
namespace {

constexpr const char* kFormat = "decobench-shard";
constexpr int kVersion = 1;

}  // namespace

void WriteShardManifest(const std::filesystem::path& folder, const ShardManifest& m) {
  const nlohmann::ordered_json j = {
      {"format", kFormat}, {"version", kVersion}, {"kind", m.kind},       {"index", m.index},
      {"count", m.count},  {"items", m.items},    {"command", m.command}, {"config", m.config}};
  WriteFileAtomically(folder / kShardManifestName, j.dump(2) + "\n");
}

ShardManifest ReadShardManifest(const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / kShardManifestName;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(fmt::format(
        "{}: missing; a shard folder is made by a run with --shard I/N (re-run that shard)",
        path.string()));
  }
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not JSON ({})", path.string(), e.what()));
  }
  auto field = [&](const char* name) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(name)) {
      throw std::runtime_error(fmt::format("{}: field '{}' missing", path.string(), name));
    }
    return j[name];
  };
  ShardManifest m;
  try {
    if (field("format").get<std::string>() != kFormat) {
      throw std::runtime_error(fmt::format("is not '{}'", kFormat));
    }
    if (field("version").get<int>() != kVersion) {
      throw std::runtime_error(fmt::format("field 'version' is {}, this program reads {}",
                                           j["version"].dump(), kVersion));
    }
    m.kind = field("kind").get<std::string>();
    m.index = field("index").get<int>();
    m.count = field("count").get<int>();
    m.items = field("items").get<long long>();
    m.command = field("command").get<std::string>();
    m.config = field("config").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(
        fmt::format("{}: a field has the wrong type ({})", path.string(), e.what()));
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind(path.string(), 0) == 0) throw;
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
  if (m.count < 1 || m.index < 0 || m.index >= m.count || m.items < 0) {
    throw std::runtime_error(fmt::format("{}: index {} of {} shards, {} items is not a valid shard",
                                         path.string(), m.index, m.count, m.items));
  }
  return m;
}

std::vector<ShardManifest> ReadShardSet(const std::vector<std::filesystem::path>& folders,
                                        const std::string& kind) {
  std::vector<ShardManifest> manifests;
  for (const std::filesystem::path& folder : folders) {
    const std::string name = folder.filename().string();
    const std::filesystem::path file = folder / kShardManifestName;
    manifests.push_back(ReadShardManifest(folder));
    const ShardManifest& m = manifests.back();
    if (m.kind != kind) {
      throw std::runtime_error(fmt::format(
          "{}: holds a '{}' shard, not a '{}' one; merge the shards of one command at a time",
          file.string(), m.kind, kind));
    }
    if (fmt::format("shard-{}-of-{}", m.index, m.count) != name) {
      throw std::runtime_error(fmt::format(
          "{}: says shard {}/{}, but the folder is {}; shard folders must not be renamed or moved "
          "between runs",
          file.string(), m.index, m.count, name));
    }
    const ShardManifest& first = manifests.front();
    if (m.command != first.command) {
      throw std::runtime_error(fmt::format(
          "{} ran `{}` but {} ran `{}`: the shards of one merge run the same command (only "
          "--shard differs); re-run the odd shard with the others' command, or merge it apart",
          name, m.command, folders.front().filename().string(), first.command));
    }
  }
  return manifests;
}

}  // namespace decobench::provenance
