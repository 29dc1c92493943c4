// Text helpers shared by the table writers (results.cc, analysis.cc): escaping for Markdown,
// CSV and LaTeX, and writing a file whole or not at all.
#pragma once

#include <decobench/provenance/atomic_file.h>

#include <filesystem>
#include <string>

namespace decobench::eval {

// `text` with line breaks replaced by spaces (one table line, one CSV comment line).
std::string OneLine(std::string text);
// `text` with '|' escaped for a Markdown table cell.
std::string MarkdownEscape(const std::string& text);
// `text` as one CSV field (quoted when it holds a comma, quote or line break).
std::string CsvField(const std::string& text);
// `text` with LaTeX's special characters escaped.
std::string LatexEscape(const std::string& text);
// Writing a file whole or not at all (provenance/atomic_file.h).
using provenance::WriteFileAtomically;

}  // namespace decobench::eval
