// The error raised for malformed or inconsistent task files.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace decobench::task {

// A malformed or inconsistent task file. what() is "<file>:<line>:<column>: <field>: <problem>".
class TaskSpecError : public std::runtime_error {
 public:
  // Builds the located message; line and column are 1-based (0 when unknown).
  TaskSpecError(const std::filesystem::path& file, int line, int column, const std::string& field,
                const std::string& problem);

  // The task file (or label) the error is in.
  const std::string& file() const { return file_; }
  // 1-based line, 0 when unknown.
  int line() const { return line_; }
  // 1-based column, 0 when unknown.
  int column() const { return column_; }
  // The field path, e.g. "initial_state.objects[0].body".
  const std::string& field() const { return field_; }
  // The problem and how to fix it, without the location.
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string field_;
  std::string problem_;
};

}  // namespace decobench::task
