// The configuration a command ran with, for provenance (docs/provenance.md): every option of the
// subcommand with its value as given or its default, except the options listed as not changing
// results (e.g. --workers, --out). Options added to a subcommand later are included without
// further work.
#pragma once

#include <decobench/provenance/provenance.h>
#include <decobench/task/task_spec.h>

#include <CLI/CLI.hpp>
#include <set>
#include <string>

namespace decobench::cli {

// Option name (without "--") -> value (a number when the text is one, else the text; several
// values are joined with ","), in the subcommand's order. The subcommand must have been made
// with defaults captured (sub->option_defaults()->always_capture_default()).
provenance::Config OptionsConfig(const CLI::App& sub, const std::set<std::string>& not_results);

// The command line as given ("decobench <name> --opt value ..."), leaving out `left_out`.
std::string GivenCommandLine(const std::string& name, const CLI::App& sub,
                             const std::set<std::string>& left_out);

// Adds "task-files": every task of the registry (by id) -> the content hash of its file.
void AddTaskFileHashes(provenance::Config& config, const task::TaskRegistry& registry);

// Adds "code": the version of the code this binary was built from.
void AddCodeVersion(provenance::Config& config);

}  // namespace decobench::cli
