// The learned policy end to end on real data: scripted open_drawer demonstrations (seed 0) with
// keyframe images, decomposed into the atomic dataset, trained on, then evaluated on initial
// states of evaluation seeds it never saw — acting only on rendered observations.
#include <decobench/config.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/deco/planner.h>
#include <decobench/decompose/decomposer.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/learn/learned_policy.h>
#include <decobench/learn/trainer.h>

#include "../support/shipped.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace decobench::learn {
namespace {

namespace fs = std::filesystem;

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

// Episode numbers of `seed` whose variation is `variation`, the first `n` of them.
std::vector<int> EpisodesOf(const task::TaskSpec& spec, std::uint64_t seed, int variation, int n) {
  std::vector<int> out;
  for (int k = 0; static_cast<int>(out.size()) < n && k < 100; ++k) {
    if (demo::PlanEpisode(spec, k, seed).variation == variation) out.push_back(k);
  }
  return out;
}

TEST(LearnedEndToEndTest, TrainsOnDecomposedOpenDrawerDemosAndOpensTheDrawerOnUnseenSeeds) {
  const fs::path root = fs::path(testing::TempDir()) / "learned_end_to_end";
  fs::remove_all(root);
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  demo::GeneratorOptions g;
  g.recorder.images = demo::ImageMode::kKeyframes;
  {
    demo::DemoGenerator generator(Registry(), spec, g);
    dataset::WriterOptions w;
    w.durable = false;
    dataset::DatasetWriter writer(root / "demos", generator.Info("end_to_end_test"), w);
    for (int k : EpisodesOf(spec, 0, 0, 4)) {
      dataset::Episode episode;
      const demo::EpisodeOutcome out = generator.Run(k, 0, &episode);
      ASSERT_TRUE(out.success) << out.failure;
      writer.WriteEpisode(episode);
    }
    writer.Finalize(true);
  }
  decompose::DecomposeOptions d;
  d.durable = false;
  d.created_by = "end_to_end_test";
  decompose::Decompose(decompose::ListInputs({root / "demos"}), root / "atomic", Registry(), d);

  TrainOptions options;
  options.created_by = "end_to_end_test";
  const LearnedModel trained = Train(root / "atomic", options);
  ASSERT_EQ(trained.skills.size(), 1u);
  EXPECT_EQ(trained.skills[0].dataset, "open_drawer");
  EXPECT_EQ(trained.skills[0].episodes, 4);
  SaveModel(trained, root / "model.json");
  auto model = std::make_shared<const LearnedModel>(LoadModel(root / "model.json"));

  eval::RunnerOptions runner_options;
  runner_options.deco = false;
  const deco::InstructionLibrary library = deco::LibraryFromRegistry(Registry());
  eval::EpisodeRunner runner(
      Registry(), spec, library,
      [model](const sim::Simulation&) { return std::make_unique<LearnedPolicy>(model); },
      nullptr, runner_options);
  int successes = 0;
  const std::vector<int> episodes = EpisodesOf(spec, 1, 0, 2);
  for (int k : episodes) {
    const demo::EpisodePlan plan = demo::PlanEpisode(spec, k, 1);
    const eval::EpisodeRecord record =
        runner.Run(plan.variation, plan.init_seed, spec.Instructions(plan.variation).at(1));
    EXPECT_EQ(record.policy, "learned");
    successes += record.success;
    EXPECT_TRUE(record.success) << "eval seed 1 episode " << k << ": " << record.failure_reason;
  }
  EXPECT_EQ(successes, static_cast<int>(episodes.size()));
}

}  // namespace
}  // namespace decobench::learn
