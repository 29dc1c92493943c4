// Writes results/planner_accuracy.md: the symbolic planner's exact skill-sequence accuracy on
// the development set, per category, with every failure listed.
//   build/bench/planner_accuracy [--dev-set tests/data/deco/planner_dev_set.yaml]
//                                [--out results/planner_accuracy.md]
// Exits 2 on bad arguments or a malformed development set.
#include <decobench/config.h>
#include <decobench/deco/planner_dev_set.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using namespace decobench;
  std::filesystem::path dev_set =
      std::filesystem::path(kTaskDir).parent_path() / "tests/data/deco/planner_dev_set.yaml";
  std::filesystem::path out;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--dev-set" || arg == "--out") && i + 1 < argc) {
      (arg == "--out" ? out : dev_set) = argv[++i];
    } else {
      std::cerr << "planner_accuracy: unknown argument '" << arg
                << "' (use --dev-set FILE, --out FILE)\n";
      return 2;
    }
  }
  try {
    const task::TaskRegistry registry = task::TaskRegistry::Load(kTaskDir);
    const deco::InstructionLibrary library = deco::LibraryFromRegistry(registry);
    const deco::DevSet set = deco::LoadDevSet(dev_set, registry, kAssetDir);
    deco::SymbolicPlanner planner;
    const deco::DevSetReport report = deco::RunDevSet(set, planner, library);
    std::string command = "build/bench/planner_accuracy";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    const std::string md = deco::DevSetReportMarkdown(set, report, command);
    if (out.empty()) {
      std::cout << md;
    } else {
      const std::filesystem::path tmp = out.string() + ".tmp";
      {
        std::ofstream file(tmp);
        file << md;
        if (!file) throw std::runtime_error("cannot write " + tmp.string());
      }
      std::filesystem::rename(tmp, out);
    }
    std::cerr << fmt::format("planner_accuracy: {} / {} = {:.1f} %\n", report.correct,
                             report.outcomes.size(), 100.0 * report.Accuracy());
  } catch (const std::exception& e) {
    std::cerr << "planner_accuracy: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
