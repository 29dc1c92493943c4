// `decobench eval`: the composition evaluator on the command line (policy alone and/or with
// DeCo, over tasks × seeds × episodes; resumable JSONL log; Markdown/CSV/LaTeX tables).
#pragma once

#include <CLI/CLI.hpp>

namespace decobench::cli {

// Registers the `eval` subcommand on `app`; `exit_code` receives the command's result.
void AddEvalCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
