// Template fields in task files: "{name}" placeholders bound by a variation's fields.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace decobench::task {

// Template field values, e.g. {"o": "bottom", "object": "block_a"}.
using Fields = std::map<std::string, std::string>;

// The placeholder names in `text` in order of appearance ("open the {o} drawer" -> {"o"}).
std::vector<std::string> Placeholders(const std::string& text);

// `text` with every {name} replaced by fields.at(name); returns nullopt when a placeholder is
// unbound (its name is stored in *missing when given).
std::optional<std::string> TrySubstitute(const std::string& text, const Fields& fields,
                                         std::string* missing = nullptr);

// True when `name` is a valid field or id name: [a-z_][a-z0-9_]* (lower case, digits, '_').
bool IsIdentifier(const std::string& name);

}  // namespace decobench::task
