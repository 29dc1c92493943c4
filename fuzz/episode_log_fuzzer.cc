// Fuzzes the episode-log reader (src/eval/results.cc: LoadJsonl and the record parser) with
// arbitrary bytes as a JSON-lines file, then aggregates what loaded into the tables, as
// `eval --tables-only` does. Errors must be exceptions naming file:line, never a crash.
#include <decobench/eval/results.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace eval = decobench::eval;
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("decobench_fuzz_episodes_" + std::to_string(::getpid()) + ".jsonl");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const eval::LoadedLog log = eval::LoadJsonl(path);
    (void)eval::CompletedKeys(log.records);
    const eval::Aggregation aggregation = eval::Aggregate(log.records);
    eval::TableOptions options;
    options.title = "fuzz";
    (void)eval::MarkdownTable(aggregation, options);
    (void)eval::CsvTable(aggregation, options);
    (void)eval::LatexTable(aggregation, options);
  } catch (const std::exception&) {
  }
  return 0;
}
