// Measures the learned reference policy: training time on a training set (reading the atomic
// datasets and extracting segments, then fitting) and inference time per keyframe (Act() on real
// recorded observations), and writes a Markdown report with the machine description.
//   build/bench/learned_bench --data DIR [--max-episodes N] [--acts 200] [--out FILE.md]
#include <decobench/dataset/dataset_reader.h>
#include <decobench/learn/learned_policy.h>
#include <decobench/learn/trainer.h>

#include <fmt/format.h>

#include <algorithm>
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

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Cpu() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown CPU";
}

std::string Load() {
  std::ifstream in("/proc/loadavg");
  std::string l1, l5, l15;
  in >> l1 >> l5 >> l15;
  return l1 + " " + l5 + " " + l15;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1)))];
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data, out;
  int max_episodes = 0, acts = 200;
  std::string command = "build/bench/learned_bench";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    command += " " + a;
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      command += std::string(" ") + argv[i + 1];
      return argv[++i];
    };
    if (a == "--data") data = value();
    else if (a == "--out") out = value();
    else if (a == "--max-episodes") max_episodes = std::stoi(value());
    else if (a == "--acts") acts = std::stoi(value());
    else {
      std::cerr << "usage: learned_bench --data DIR [--max-episodes N] [--acts N] [--out FILE.md]\n";
      return 2;
    }
  }
  if (data.empty()) {
    std::cerr << "learned_bench: --data DIR (atomic datasets) is required\n";
    return 2;
  }
  const std::string load_before = Load();
  learn::TrainOptions options;
  options.max_episodes = max_episodes;
  options.created_by = command;
  auto t0 = Clock::now();
  const std::vector<learn::Demo> demos = learn::ReadDemos(data, options);
  const double read_s = Since(t0);
  int keyframes = 0;
  for (const auto& d : demos) keyframes += static_cast<int>(d.keyframes.size());
  t0 = Clock::now();
  auto model = std::make_shared<const learn::LearnedModel>(learn::TrainFromDemos(demos, options));
  const double fit_s = Since(t0);
  int steps = 0;
  for (const auto& s : model->skills) steps += static_cast<int>(s.steps.size());

  // Inference on recorded observations: the first keyframe observations of each dataset.
  learn::LearnedPolicy policy(model);
  std::vector<double> act_ms, segment_ms;
  learn::RobotMask mask;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(data)) {
    if (e.path().extension() == ".hdf5") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  const int per_file = std::max<int>(1, acts / std::max<size_t>(1, files.size()));
  for (const auto& f : files) {
    dataset::DatasetReader reader(f);
    int done = 0;
    for (int i : reader.EpisodeIndices()) {
      if (done >= per_file) break;
      const dataset::Episode ep = reader.ReadEpisode(i, true);
      policy.ResetEpisode();
      policy.ResetSkill(ep.instruction);
      for (int fi : dataset::ImageFrameIndices(ep)) {
        if (done >= per_file) break;
        const policy::Observation obs = learn::ObservationFromFrame(reader.info(), ep.frames[fi]);
        auto t = Clock::now();
        const policy::PolicyReply r = policy.Act(obs);
        act_ms.push_back(1000 * Since(t));
        t = Clock::now();
        learn::ExtractSegments(obs, mask);
        segment_ms.push_back(1000 * Since(t));
        (void)r;
        ++done;
      }
    }
  }
  double mean = 0;
  for (double v : act_ms) mean += v;
  mean /= std::max<size_t>(1, act_ms.size());
  std::string md = fmt::format(
      "# Learned reference policy: training and inference time\n\n"
      "Produced by `{}`.\n\n"
      "Machine: {} ({} hardware threads), load average {} at the start, {} at the end (the "
      "machine is shared with other jobs: figures are upper bounds).\n\n"
      "| measure | value |\n|---|---|\n"
      "| training set | {} episodes, {} keyframes, {} datasets |\n"
      "| reading the datasets + segment features | {:.1f} s ({:.0f} ms per episode) |\n"
      "| fitting the model | {:.2f} s ({} skills, {} keyframe steps) |\n"
      "| training total | {:.1f} s |\n"
      "| Act() per keyframe (128x128, 4 cameras), {} observations | mean {:.1f} ms, median "
      "{:.1f} ms, p95 {:.1f} ms |\n"
      "| of which segment extraction | median {:.1f} ms |\n\n"
      "Summary: training {:.0f} s for {} episodes; Act() per keyframe median {:.1f} ms, p95 "
      "{:.1f} ms.\n",
      command, Cpu(), std::thread::hardware_concurrency(), load_before, Load(), demos.size(),
      keyframes, files.size(), read_s, 1000 * read_s / std::max<size_t>(1, demos.size()), fit_s,
      model->skills.size(), steps, read_s + fit_s, act_ms.size(), mean, Percentile(act_ms, 0.5),
      Percentile(act_ms, 0.95), Percentile(segment_ms, 0.5), read_s + fit_s, demos.size(),
      Percentile(act_ms, 0.5), Percentile(act_ms, 0.95));
  std::cout << md;
  if (!out.empty()) {
    if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
    std::ofstream(out) << md;
  }
  return 0;
}
