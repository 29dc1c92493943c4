#include <decobench/task/template.h>

namespace decobench::task {

std::vector<std::string> Placeholders(const std::string& text) {
  std::vector<std::string> names;
  size_t at = 0;
  while ((at = text.find('{', at)) != std::string::npos) {
    size_t end = text.find('}', at + 1);
    if (end == std::string::npos) {
      names.push_back(text.substr(at + 1));
      break;
    }
    names.push_back(text.substr(at + 1, end - at - 1));
    at = end + 1;
  }
  return names;
}

std::optional<std::string> TrySubstitute(const std::string& text, const Fields& fields,
                                         std::string* missing) {
  std::string out;
  size_t at = 0;
  while (true) {
    size_t open = text.find('{', at);
    if (open == std::string::npos) break;
    size_t close = text.find('}', open + 1);
    std::string name = close == std::string::npos ? text.substr(open + 1)
                                                   : text.substr(open + 1, close - open - 1);
    auto it = fields.find(name);
    if (close == std::string::npos || it == fields.end()) {
      if (missing) *missing = name;
      return std::nullopt;
    }
    out.append(text, at, open - at);
    out += it->second;
    at = close + 1;
  }
  out.append(text, at, std::string::npos);
  return out;
}

bool IsIdentifier(const std::string& name) {
  if (name.empty() || !(name[0] == '_' || (name[0] >= 'a' && name[0] <= 'z'))) return false;
  for (char c : name) {
    if (!(c == '_' || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) return false;
  }
  return true;
}

}  // namespace decobench::task
