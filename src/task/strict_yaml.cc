#include <decobench/task/strict_yaml.h>

#include <fmt/format.h>
#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace decobench::task {
namespace {

const char* TypeName(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "a scalar";
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

TaskSpecError::TaskSpecError(const std::filesystem::path& file, int line, int column,
                             const std::string& field, const std::string& problem)
    : std::runtime_error(fmt::format("{}:{}:{}: {}{}{}", file.string(), line, column, field,
                                     field.empty() ? "" : ": ", problem)),
      file_(file.string()),
      line_(line),
      column_(column),
      field_(field),
      problem_(problem) {}

SourceMark MarkOf(const YAML::Node& node) {
  try {
    YAML::Mark mark = node.Mark();
    if (mark.line < 0) return {};
    return {mark.line + 1, mark.column + 1};
  } catch (const YAML::Exception&) {
    return {};
  }
}

std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(1, word.size() / 3) + 1;
  for (const std::string& candidate : candidates) {
    size_t distance = EditDistance(word, candidate);
    if (distance < best_distance && distance < std::max(word.size(), candidate.size())) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

std::string JoinNames(const std::vector<std::string>& names, size_t limit) {
  std::string out;
  for (size_t i = 0; i < names.size() && i < limit; ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  if (names.size() > limit) out += ", ...";
  return out;
}

void YamlReader::Fail(const SourceMark& mark, const std::string& path,
                      const std::string& problem) const {
  throw TaskSpecError(file_, mark.line, mark.column, path, problem);
}

void YamlReader::Fail(const YAML::Node& node, const std::string& path,
                      const std::string& problem) const {
  Fail(MarkOf(node), path, problem);
}

LocatedString YamlReader::String(const YAML::Node& node, const std::string& path) const {
  if (!node.IsDefined() || node.IsNull()) {
    Fail(node, path, "missing value; write a string");
  }
  if (node.IsMap()) {
    Fail(node, path,
         "expected a string, got a map (a template such as {o} must be quoted: \"{o}\")");
  }
  if (!node.IsScalar()) Fail(node, path, fmt::format("expected a string, got {}", TypeName(node)));
  return {node.Scalar(), MarkOf(node), path};
}

double YamlReader::Number(const YAML::Node& node, const std::string& path) const {
  return Number(node, path, NumberBounds{});
}

double YamlReader::Number(const YAML::Node& node, const std::string& path,
                          const NumberBounds& bounds) const {
  const double value = FiniteNumber(node, path);
  if (value < bounds.min || value > bounds.max) {
    Fail(node, path,
         fmt::format("{} is outside the allowed range {} to {} ({})", node.Scalar(), bounds.min,
                     bounds.max, bounds.what));
  }
  return value;
}

double YamlReader::FiniteNumber(const YAML::Node& node, const std::string& path) const {
  if (!node.IsDefined() || node.IsNull()) Fail(node, path, "missing value; write a number");
  if (!node.IsScalar()) Fail(node, path, fmt::format("expected a number, got {}", TypeName(node)));
  if (node.Tag() == "!") {
    Fail(node, path,
         fmt::format("expected a number, got the quoted string '{}'; remove the quotes",
                     node.Scalar()));
  }
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    Fail(node, path, fmt::format("expected a finite number, got '{}'", node.Scalar()));
  }
  return value;
}

bool YamlReader::Bool(const YAML::Node& node, const std::string& path) const {
  if (!node.IsDefined() || node.IsNull()) Fail(node, path, "missing value; write true or false");
  if (!node.IsScalar() || node.Tag() == "!" ||
      (node.Scalar() != "true" && node.Scalar() != "false")) {
    Fail(node, path, fmt::format("expected true or false, got '{}'",
                                 node.IsScalar() ? node.Scalar() : TypeName(node)));
  }
  return node.Scalar() == "true";
}

RangeSpec YamlReader::Range(const YAML::Node& node, const std::string& path) const {
  return Range(node, path, NumberBounds{});
}

RangeSpec YamlReader::Range(const YAML::Node& node, const std::string& path,
                            const NumberBounds& bounds) const {
  if (node.IsDefined() && node.IsSequence()) {
    if (node.size() != 2) {
      Fail(node, path,
           fmt::format("a range is two numbers [min, max], got a list of {}", node.size()));
    }
    double lo = Number(node[0], path + "[0]", bounds);
    double hi = Number(node[1], path + "[1]", bounds);
    if (lo > hi) {
      Fail(node, path,
           fmt::format("range [{}, {}] has min > max; write it as [{}, {}]", lo, hi, hi, lo));
    }
    return {lo, hi, MarkOf(node), path};
  }
  if (node.IsDefined() && node.IsScalar()) {
    double value = Number(node, path, bounds);
    return {value, value, MarkOf(node), path};
  }
  Fail(node, path,
       fmt::format("expected a number or a [min, max] pair, got {}", TypeName(node)));
}

const YAML::Node& YamlReader::Sequence(const YAML::Node& node, const std::string& path) const {
  if (!node.IsDefined() || !node.IsSequence()) {
    Fail(node, path, fmt::format("expected a list, got {}", TypeName(node)));
  }
  return node;
}

std::vector<LocatedString> YamlReader::StringList(const YAML::Node& node,
                                                  const std::string& path) const {
  std::vector<LocatedString> out;
  const YAML::Node& list = Sequence(node, path);
  for (size_t i = 0; i < list.size(); ++i) {
    out.push_back(String(list[i], fmt::format("{}[{}]", path, i)));
  }
  return out;
}

YamlMap::YamlMap(const YamlReader& reader, const YAML::Node& node, std::string path,
                 const std::vector<std::string>& allowed)
    : reader_(reader), path_(std::move(path)), mark_(MarkOf(node)) {
  const std::string where = path_.empty() ? "the file" : path_;
  if (!node.IsDefined() || !node.IsMap()) {
    reader.Fail(node, path_,
                fmt::format("expected a map of keys, got {}", TypeName(node)));
  }
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) reader.Fail(key, path_, "map keys must be plain names");
    const std::string& name = key.Scalar();
    std::string key_path = Path(name);
    if (auto it = entries_.find(name); it != entries_.end()) {
      reader.Fail(key, key_path,
                  fmt::format("duplicate key '{}' (first written at line {}); keep one",
                              name, MarkOf(it->second.first).line));
    }
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string hint = ClosestMatch(name, allowed);
      reader.Fail(key, key_path,
                  fmt::format("unknown key '{}' in {}{}; allowed keys: {}", name, where,
                              hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                              JoinNames(allowed)));
    }
    entries_.emplace(name, std::make_pair(key, entry.second));
    keys_.push_back(name);
  }
}

std::optional<YAML::Node> YamlMap::Find(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) return std::nullopt;
  return it->second.second;
}

YAML::Node YamlMap::Required(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    reader_.Fail(mark_, Path(key),
                 fmt::format("missing required field '{}'; add `{}: ...` to {}", key, key,
                             path_.empty() ? "the file" : path_));
  }
  return it->second.second;
}

std::string YamlMap::Path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

SourceMark YamlMap::KeyMark(const std::string& key) const {
  auto it = entries_.find(key);
  return it == entries_.end() ? mark_ : MarkOf(it->second.first);
}

namespace {

// A first pass over the parser's events, before any node is built: refuses aliases (they can
// make a small file expand without bound), nesting deeper than kMaxTaskNesting and more than
// kMaxTaskNodes nodes. Linear in the text.
class LimitChecker : public YAML::EventHandler {
 public:
  explicit LimitChecker(const std::filesystem::path& label) : label_(label) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Node(mark, anchor); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Fail(mark, "aliases (*name) are not allowed in task files; write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    Node(mark, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { --depth_; }

 private:
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& problem) const {
    throw TaskSpecError(label_, mark.line + 1, mark.column + 1, "yaml", problem);
  }
  void Node(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) {
      Fail(mark, "anchors (&name) are not allowed in task files; write the value out");
    }
    if (++nodes_ > kMaxTaskNodes) {
      Fail(mark, fmt::format("more than {} values: a task file is at most that large",
                             kMaxTaskNodes));
    }
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Node(mark, anchor);
    if (++depth_ > kMaxTaskNesting) {
      Fail(mark, fmt::format("maps and lists nested more than {} deep; a task file needs at "
                             "most that",
                             kMaxTaskNesting));
    }
  }

  const std::filesystem::path& label_;
  int depth_ = 0;
  std::size_t nodes_ = 0;
};

}  // namespace

YAML::Node ParseYamlText(const std::string& text, const std::filesystem::path& label) {
  if (text.size() > kMaxTaskFileBytes) {
    throw TaskSpecError(label, 0, 0, "",
                        fmt::format("the file has {} bytes; a task file is at most {} bytes "
                                    "(1 MiB)",
                                    text.size(), kMaxTaskFileBytes));
  }
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    LimitChecker limits(label);
    while (parser.HandleNextDocument(limits)) {
    }
  } catch (const YAML::ParserException& e) {
    throw TaskSpecError(label, e.mark.line + 1, e.mark.column + 1, "yaml",
                        fmt::format("YAML syntax error: {}", e.msg));
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw TaskSpecError(label, e.mark.line + 1, e.mark.column + 1, "yaml",
                        fmt::format("YAML syntax error: {}", e.msg));
  }
}

YAML::Node ParseYamlFile(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxTaskFileBytes) {  // refused before reading it
    throw TaskSpecError(file, 0, 0, "",
                        fmt::format("the file has {} bytes; a task file is at most {} bytes "
                                    "(1 MiB)",
                                    size, kMaxTaskFileBytes));
  }
  std::ifstream in(file);
  if (!in) throw TaskSpecError(file, 0, 0, "", "cannot open the task file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseYamlText(buffer.str(), file);
}

}  // namespace decobench::task
