#include <decobench/parallel/shard.h>
#include <fmt/format.h>

#include <charconv>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

namespace decobench::parallel {
namespace {

constexpr int kMaxShards = 100000;

// A whole non-negative decimal number, or -1.
long long ParseCount(const std::string& text) {
  long long value = -1;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || value < 0) return -1;
  return value;
}

}  // namespace

std::string Shard::Spec() const { return fmt::format("{}/{}", index, count); }

std::string Shard::FolderName() const { return fmt::format("shard-{}-of-{}", index, count); }

Shard ParseShard(const std::string& spec, const std::string& option) {
  const std::string usage = fmt::format(
      "write {} I/N with N the number of shards and I the 0-based index of this one (e.g. "
      "{} 0/4 .. {} 3/4; in a Slurm array: {} $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)",
      option, option, option, option);
  const size_t slash = spec.find('/');
  if (slash == std::string::npos) {
    throw std::invalid_argument(
        fmt::format("{} '{}': not of the form I/N; {}", option, spec, usage));
  }
  const long long index = ParseCount(spec.substr(0, slash));
  const long long count = ParseCount(spec.substr(slash + 1));
  if (index < 0 || count < 0) {
    throw std::invalid_argument(
        fmt::format("{} '{}': I and N must be whole numbers; {}", option, spec, usage));
  }
  if (count < 1 || count > kMaxShards) {
    throw std::invalid_argument(
        fmt::format("{} '{}': the number of shards must be between 1 and "
                    "{}; {}",
                    option, spec, kMaxShards, usage));
  }
  if (index >= count) {
    throw std::invalid_argument(
        fmt::format("{} '{}': the index must be below the number of shards ({}/{} .. {}/{}); {}",
                    option, spec, 0, count, count - 1, count, usage));
  }
  return {static_cast<int>(index), static_cast<int>(count)};
}

bool ParseShardFolderName(const std::string& name, Shard& shard) {
  const std::string prefix = "shard-", middle = "-of-";
  if (name.rfind(prefix, 0) != 0) return false;
  const size_t of = name.find(middle, prefix.size());
  if (of == std::string::npos) return false;
  const long long index = ParseCount(name.substr(prefix.size(), of - prefix.size()));
  const long long count = ParseCount(name.substr(of + middle.size()));
  if (index < 0 || count < 1 || count > kMaxShards || index >= count) return false;
  shard = {static_cast<int>(index), static_cast<int>(count)};
  return shard.FolderName() == name;  // no leading zeros or other spellings
}

std::vector<std::filesystem::path> ShardFolders(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) {
    throw std::runtime_error(
        fmt::format("{}: not a folder (give the --out folder the shards "
                    "wrote into: it holds shard-I-of-N folders)",
                    dir.string()));
  }
  std::map<int, std::map<int, std::filesystem::path>> by_count;  // count -> index -> folder
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    Shard shard;
    if (entry.is_directory() && ParseShardFolderName(entry.path().filename().string(), shard)) {
      by_count[shard.count][shard.index] = entry.path();
    }
  }
  if (by_count.empty()) {
    throw std::runtime_error(fmt::format(
        "{}: holds no shard folders (shard-I-of-N); run the command with --shard I/N --out {} "
        "first",
        dir.string(), dir.string()));
  }
  if (by_count.size() > 1) {
    std::string counts;
    for (const auto& [count, folders] : by_count) {
      counts += fmt::format("{}{} of {}", counts.empty() ? "" : ", ", folders.size(), count);
    }
    throw std::runtime_error(fmt::format(
        "{}: holds shards of different partitions ({}); a merge takes the shards of one run: "
        "move the others away",
        dir.string(), counts));
  }
  const auto& [count, folders] = *by_count.begin();
  std::vector<std::filesystem::path> result;
  std::string missing;
  for (int i = 0; i < count; ++i) {
    auto it = folders.find(i);
    if (it == folders.end()) {
      missing += fmt::format("{}{}", missing.empty() ? "" : ", ", Shard{i, count}.FolderName());
    } else {
      result.push_back(it->second);
    }
  }
  if (!missing.empty()) {
    throw std::runtime_error(
        fmt::format("{}: shards missing: {} (run them with --shard I/{}, then merge again)",
                    dir.string(), missing, count));
  }
  return result;
}

}  // namespace decobench::parallel
