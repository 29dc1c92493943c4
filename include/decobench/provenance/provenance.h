// Provenance of results (docs/provenance.md): content hashes, the code version baked into the
// binary, and configurations compared field by field, so that a resumed dataset or episode log
// continues only the configuration that produced it.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace decobench::provenance {

// A configuration: field name -> value, in the order the fields were added.
using Config = nlohmann::ordered_json;

// The SHA-256 of `bytes` as 64 lowercase hex digits.
std::string Sha256Hex(const std::string& bytes);
// "sha256:<64 hex>" of a file's content; throws std::runtime_error naming an unreadable file.
std::string FileSha256(const std::filesystem::path& file);

// The version of the code this binary was built from: the SHA-256 (first 16 hex digits) of every
// source file that goes into the binary (src/, include/, assets/, CMakeLists.txt, cmake/),
// computed at build time, plus the build type and compiler. Compared on resume.
std::string CodeVersion();
// `git describe --always --dirty` of the source tree when the code version was last computed
// ("" without git); informational only (not compared).
std::string GitDescribe();

// The first field (in `expected`'s order, then fields only `actual` has) whose values differ.
struct Difference {
  std::string field;
  std::string expected;  // the value in the existing data ("(absent)" when missing)
  std::string actual;    // the value of this run ("(absent)" when missing)
};
std::optional<Difference> FirstDifference(const Config& existing, const Config& current);
// "field 'X' differs: the existing data has A, this run has B".
std::string DescribeDifference(const Difference& d);

// A short identifier of a configuration: the first 16 hex digits of the SHA-256 of its JSON.
std::string ConfigId(const Config& config);

}  // namespace decobench::provenance
