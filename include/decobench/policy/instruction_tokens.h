// The words of an instruction as the instruction matchers (oracle, learned model) see them.
#pragma once

#include <string>
#include <vector>

namespace decobench::policy {

// Words of an instruction as the matcher sees them: lower case, split at every character that is
// not a letter or digit, without the stop words "a", "an", "the", "please" and "s" (of "drawer's").
std::vector<std::string> InstructionTokens(const std::string& text);

}  // namespace decobench::policy
