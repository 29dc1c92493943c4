#include <decobench/policy/instruction_tokens.h>

#include <cctype>
#include <set>

namespace decobench::policy {
namespace {

const std::set<std::string>& StopWords() {
  static const std::set<std::string> words = {"a", "an", "the", "please", "s"};
  return words;
}

}  // namespace

std::vector<std::string> InstructionTokens(const std::string& text) {
  std::vector<std::string> tokens;
  std::string current;
  auto flush = [&] {
    if (!current.empty() && !StopWords().count(current)) tokens.push_back(current);
    current.clear();
  };
  for (unsigned char c : text) {
    if (std::isalnum(c)) {
      current.push_back(static_cast<char>(std::tolower(c)));
    } else {
      flush();
    }
  }
  flush();
  return tokens;
}

}  // namespace decobench::policy
