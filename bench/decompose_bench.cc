// Prints a Markdown section: the time to decompose 50 demonstrations of a source task (the issue's
// target: seconds, not minutes), at both granularities, without images and with keyframe images.
//   build/bench/decompose_bench [--task take_item_out_of_drawer] [--episodes 50] [--distinct 5]
//                               [--out FILE.md]
// Scripted demonstrations take seconds each to simulate, so `distinct` of them are generated and
// written `episodes` times over (cycled, renumbered) into the dataset that is decomposed: the
// decomposer's work per episode does not depend on whether episodes repeat.
#include <decobench/config.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/decompose/decomposer.h>
#include <decobench/demo/generator.h>

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace decobench;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Writes `episodes` episodes (cycling over `distinct` generated ones) of `task` into `dir`.
void MakeDataset(const task::TaskRegistry& registry, const std::string& task, int episodes, int distinct,
                 demo::ImageMode images, const fs::path& dir) {
  demo::GeneratorOptions o;
  o.recorder.images = images;
  demo::DemoGenerator generator(registry, registry.Get(task), o);
  dataset::WriterOptions w;
  w.durable = false;
  dataset::DatasetWriter writer(dir, generator.Info("decompose_bench"), w);
  std::vector<dataset::Episode> made;
  for (int k = 0; static_cast<int>(made.size()) < distinct; ++k) {
    dataset::Episode e;
    if (generator.Run(k, 0, &e).success) made.push_back(std::move(e));
    if (k > 4 * distinct) throw std::runtime_error(task + ": scripted demonstrations keep failing");
  }
  for (int i = 0; i < episodes; ++i) {
    dataset::Episode e = made[i % made.size()];
    e.index = i;
    writer.WriteEpisode(e);
  }
  writer.Finalize(true);
}

}  // namespace

int main(int argc, char** argv) {
  std::string task = "take_item_out_of_drawer";
  int episodes = 50, distinct = 5;
  fs::path out;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--task") {
      task = argv[i + 1];
    } else if (a == "--episodes") {
      episodes = std::stoi(argv[i + 1]);
    } else if (a == "--distinct") {
      distinct = std::stoi(argv[i + 1]);
    } else if (a == "--out") {
      out = argv[i + 1];
    } else {
      std::cerr << "decompose_bench: unknown option " << a << "\n";
      return 2;
    }
  }
  try {
    const task::TaskRegistry registry = task::TaskRegistry::Load(kTaskDir);
    const fs::path root = fs::temp_directory_path() / fmt::format("decompose_bench_{}", ::getpid());
    fs::remove_all(root);
    std::ifstream load("/proc/loadavg");
    std::string load1;
    load >> load1;

    std::string md = fmt::format(
        "## Decomposition\n\nMeasured by `build/bench/decompose_bench --task {} --episodes {} --distinct {}` "
        "({} hardware threads, load average {} at the start). {} episodes of `{}` ({} distinct scripted "
        "demonstrations, repeated) are read from HDF5, keyframes discovered, segmented, labelled, checked on "
        "the recorded states and written as atomic datasets with the instruction library. Wall time of "
        "`decompose::Decompose`, one thread; generation not included.\n\n"
        "| images in the source | granularity | segments | validated | frames rendered | seconds | ms per "
        "episode |\n"
        "|---|---|---|---|---|---|---|\n",
        task, episodes, distinct, std::thread::hardware_concurrency(), load1, episodes, task, distinct);
    for (demo::ImageMode images : {demo::ImageMode::kNone, demo::ImageMode::kKeyframes}) {
      const std::string label = images == demo::ImageMode::kNone ? "none" : "keyframes (128×128, 4 cameras)";
      const fs::path demos = root / (images == demo::ImageMode::kNone ? "demos_none" : "demos_keyframes");
      std::cerr << "generating " << distinct << " demonstrations of " << task << " (images " << label
                << ")\n";
      MakeDataset(registry, task, episodes, distinct, images, demos);
      for (decompose::Granularity g : {decompose::Granularity::kFull, decompose::Granularity::kHalf}) {
        decompose::DecomposeOptions options;
        options.granularity = g;
        const auto t0 = Clock::now();
        const decompose::DecomposeReport r =
            decompose::Decompose(decompose::ListInputs({demos}), root / "atomic", registry, options);
        const double s = Since(t0);
        md += fmt::format("| {} | {} | {} | {} | {} | {:.2f} | {:.1f} |\n", label,
                          decompose::GranularityName(g), r.NumSegments(), r.NumValidSegments(),
                          r.images_rendered, s, 1e3 * s / episodes);
        fs::remove_all(root / "atomic");
      }
    }
    md +=
        "\nWith keyframe images the decomposer renders the four cameras (RGB, depth, mask) at every "
        "discovered "
        "keyframe and segment start the demonstrator recorded no images at (`frames rendered`); that "
        "rendering and the image I/O dominate its time (`--no-render` skips it).\n";
    fs::remove_all(root);
    std::cout << md;
    if (!out.empty()) std::ofstream(out) << md;
  } catch (const std::exception& e) {
    std::cerr << "decompose_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
