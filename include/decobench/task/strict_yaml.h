// Strict reading of task YAML: every value is checked for type, every map for unknown, duplicate
// and missing keys, and every problem is raised as a TaskSpecError naming file, line, column and
// the field path (e.g. "success[0].joint").
#pragma once

#include <decobench/task/task_error.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace decobench::task {

// A 1-based position in a task file (0 when unknown).
struct SourceMark {
  int line = 0;
  int column = 0;
};

// A string read from a task file with where it came from (a template until bound).
struct LocatedString {
  std::string value;
  SourceMark mark;
  std::string path;  // field path, e.g. "initial_state.joints[0].joint"
};

// A closed interval [min, max] (min == max for an exact value) read from a task file.
struct RangeSpec {
  double min = 0.0;
  double max = 0.0;
  SourceMark mark;
  std::string path;
};

// The 1-based mark of a YAML node (0:0 for an undefined node).
SourceMark MarkOf(const YAML::Node& node);

// The closest candidate to `word` by edit distance, or "" when none is plausibly a typo.
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

// Joins names with ", " (at most `limit` of them, then "...").
std::string JoinNames(const std::vector<std::string>& names, size_t limit = 40);

// The allowed values of a number in a task file, with what it measures.
struct NumberBounds {
  double min = -10.0;
  double max = 10.0;
  const char* what = "the practical bound of any number in a task file: lengths in metres, "
                     "angles in radians, speeds in m/s";
};

// Limits of a task file (docs/tasks.md, "Limits"): larger or deeper files are refused before
// they are parsed, so that loading stays fast and linear in the file's size.
inline constexpr std::size_t kMaxTaskFileBytes = 1 << 20;  // 1 MiB
inline constexpr int kMaxTaskNesting = 8;                   // maps and lists inside each other
inline constexpr std::size_t kMaxTaskNodes = 100000;        // scalars, maps and lists

// Reads values out of one parsed file; every failure throws TaskSpecError located in `file`.
class YamlReader {
 public:
  explicit YamlReader(std::filesystem::path file) : file_(std::move(file)) {}

  // The file errors are located in.
  const std::filesystem::path& file() const { return file_; }
  // Throws TaskSpecError "<file>:<line>:<col>: <path>: <problem>".
  [[noreturn]] void Fail(const SourceMark& mark, const std::string& path,
                         const std::string& problem) const;
  // Throws TaskSpecError located at `node`.
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& path,
                         const std::string& problem) const;

  // A scalar as a string; maps, sequences and nulls are rejected.
  LocatedString String(const YAML::Node& node, const std::string& path) const;
  // A finite number; quoted strings and non-numbers are rejected.
  double Number(const YAML::Node& node, const std::string& path) const;
  // A finite number within `bounds`; outside it is refused naming the range.
  double Number(const YAML::Node& node, const std::string& path, const NumberBounds& bounds) const;
  // true or false (unquoted); anything else is rejected.
  bool Bool(const YAML::Node& node, const std::string& path) const;
  // A number (exact value) or a [min, max] pair with min <= max.
  RangeSpec Range(const YAML::Node& node, const std::string& path) const;
  // A range whose ends are within `bounds`.
  RangeSpec Range(const YAML::Node& node, const std::string& path, const NumberBounds& bounds) const;
  // A sequence (possibly empty); anything else is rejected.
  const YAML::Node& Sequence(const YAML::Node& node, const std::string& path) const;
  // A sequence of scalars as strings.
  std::vector<LocatedString> StringList(const YAML::Node& node, const std::string& path) const;

 private:
  // A finite number (no range check).
  double FiniteNumber(const YAML::Node& node, const std::string& path) const;

  std::filesystem::path file_;
};

// One YAML map read strictly: duplicate keys and keys outside `allowed` are rejected on
// construction; Required() rejects a missing key. Keys keep their file order.
class YamlMap {
 public:
  // Checks that `node` is a map with unique keys; an empty `allowed` accepts any key.
  YamlMap(const YamlReader& reader, const YAML::Node& node, std::string path,
          const std::vector<std::string>& allowed);

  // The value of `key`, or nullopt when absent.
  std::optional<YAML::Node> Find(const std::string& key) const;
  // The value of `key`; throws TaskSpecError naming the missing key when absent.
  YAML::Node Required(const std::string& key) const;
  // True when `key` is present.
  bool Has(const std::string& key) const { return Find(key).has_value(); }
  // The field path of `key` inside this map, e.g. "success[0].joint".
  std::string Path(const std::string& key) const;
  // The mark of `key` itself (not its value); the map's mark when absent.
  SourceMark KeyMark(const std::string& key) const;
  // Keys in file order.
  const std::vector<std::string>& keys() const { return keys_; }
  // The map's own field path.
  const std::string& path() const { return path_; }
  // Where the map starts.
  SourceMark mark() const { return mark_; }

 private:
  const YamlReader& reader_;
  std::string path_;
  SourceMark mark_;
  std::vector<std::string> keys_;
  std::map<std::string, std::pair<YAML::Node, YAML::Node>> entries_;  // key -> (key, value)
};

// Parses a whole file (or text labelled `file`); syntax errors become TaskSpecError.
YAML::Node ParseYamlFile(const std::filesystem::path& file);
// Parses YAML text; `label` names it in errors.
YAML::Node ParseYamlText(const std::string& text, const std::filesystem::path& label);

}  // namespace decobench::task
