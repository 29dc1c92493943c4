// Writing a file whole or not at all: what every output of the benchmark (tables, manifests,
// merged logs) uses, so that an interruption never leaves a half-written file under its name.
#pragma once

#include <filesystem>
#include <string>

namespace decobench::provenance {

// Writes `text` to a temporary name next to `path`, flushes it to disk, then renames it over
// `path` (creating parent folders); throws std::runtime_error naming the file on failure.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace decobench::provenance
