// Scripted demonstrations over the whole task registry, recording, determinism and resume.
#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/demo/generator.h>
#include <gtest/gtest.h>

#include "../support/shipped.h"

#include <cstdio>
#include <filesystem>
#include <set>

namespace decobench::demo {
namespace {

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

GeneratorOptions NoImages() {
  GeneratorOptions o;
  o.record = false;
  return o;
}

TEST(SkillRegistryTest, EveryAtomicTaskNamesARegisteredSkillAndEverySkillIsUsed) {
  const auto ids = SkillRegistry::BuiltIn().Ids();
  std::set<std::string> used;
  for (const auto& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kAtomic) continue;
    EXPECT_NO_THROW(SkillRegistry::BuiltIn().Get(spec.skill)) << spec.id << " -> " << spec.skill;
    used.insert(spec.skill);
  }
  for (const auto& id : ids) EXPECT_TRUE(used.count(id)) << "skill " << id << " has no atomic task";
  EXPECT_THROW(SkillRegistry::BuiltIn().Get("no_such_skill"), std::invalid_argument);
}

// Every task of the registry: episode k = v (seed 0) of every variation starts unsolved and its
// scripted demonstration ends with the task's own success predicates true.
class EveryTaskTest : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTaskTest, ScriptedDemonstrationSucceedsInEveryVariation) {
  const task::TaskSpec& spec = Registry().Get(GetParam());
  DemoGenerator generator(Registry(), spec, NoImages());
  for (int v = 0; v < spec.num_variations(); ++v) {
    EpisodeOutcome out = generator.Run(v, 0, nullptr);
    EXPECT_EQ(out.variation, v);
    EXPECT_TRUE(out.success) << spec.id << " [" << spec.variations[v].name << "]: " << out.failure;
    EXPECT_GT(out.keyframes, 0);
  }
}

std::vector<std::string> AllTaskIds() {
  std::vector<std::string> ids;
  for (const auto& spec : Registry().tasks()) ids.push_back(spec.id);
  return ids;
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryTaskTest, ::testing::ValuesIn(AllTaskIds()),
                         [](const auto& info) { return info.param; });

TEST(DemoStepsTest, SourceTaskRunsItsDeclaredChain) {
  const task::TaskSpec& spec = Registry().Get("take_item_out_of_drawer");
  std::vector<DemoStep> steps = DemoSteps(Registry(), spec, 1);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0].skill, "open_drawer");
  EXPECT_EQ(steps[1].skill, "take_out_of_opened_drawer");
  EXPECT_EQ(steps[2].skill, "close_drawer");
  EXPECT_EQ(steps[0].fields.at("o"), "middle");
}

TEST(DemoGeneratorTest, EpisodeIsIdenticalWhateverRanBefore) {
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  DemoGenerator a(Registry(), spec, NoImages());
  DemoGenerator b(Registry(), spec, NoImages());
  GeneratorOptions record = NoImages();
  record.record = true;
  record.recorder.images = ImageMode::kNone;
  DemoGenerator c(Registry(), spec, record), d(Registry(), spec, record);
  dataset::Episode first, second;
  c.Run(2, 7, &first);
  d.Run(0, 7, nullptr);  // a different episode first
  d.Run(2, 7, &second);
  ASSERT_FALSE(first.frames.empty());
  ASSERT_EQ(first.frames.size(), second.frames.size());
  EXPECT_EQ(first.frames.back().sim_state, second.frames.back().sim_state);
  EXPECT_EQ(first.keyframes, second.keyframes);
  EXPECT_EQ(first.seed, second.seed);
}

TEST(DemoGeneratorTest, RecordsFramesKeyframesAndImagesIntoADataset) {
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  GeneratorOptions o;
  o.recorder.cameras = render::RlbenchCameras(32, 32);
  o.recorder.images = ImageMode::kKeyframes;
  DemoGenerator generator(Registry(), spec, o);
  dataset::Episode episode;
  EpisodeOutcome out = generator.Run(0, 0, &episode);
  ASSERT_TRUE(out.success) << out.failure;
  EXPECT_EQ(episode.skill_chain, std::vector<std::string>{"open_drawer"});
  EXPECT_EQ(static_cast<int>(episode.keyframes.size()), out.keyframes);
  EXPECT_NEAR(episode.frames[1].time - episode.frames[0].time, 0.05, 1e-9);  // 20 Hz
  for (const auto& k : episode.keyframes) {
    ASSERT_LT(k.frame_index, static_cast<int>(episode.frames.size()));
    EXPECT_EQ(episode.frames[k.frame_index].cameras.size(), 4u) << "keyframe frames carry images";
  }
  // Gripper closes on the handle and opens again: one full interaction.
  int changes = 0;
  for (size_t i = 1; i < episode.frames.size(); ++i) {
    changes += episode.frames[i].gripper_open != episode.frames[i - 1].gripper_open;
  }
  EXPECT_EQ(changes, 2);

  const auto dir = std::filesystem::path(testing::TempDir()) / "demo_dataset";
  std::filesystem::remove_all(dir);
  dataset::DatasetWriter writer(dir, generator.Info("test"));
  episode.index = 0;
  writer.WriteEpisode(episode);
  auto file = writer.Finalize();
  dataset::DatasetReader reader(file);
  EXPECT_EQ(reader.NumEpisodes(), 1);
  dataset::Episode back = reader.ReadEpisode(0);
  EXPECT_EQ(back.frames.size(), episode.frames.size());
  EXPECT_EQ(back.keyframes, episode.keyframes);
  EXPECT_EQ(back.instruction, episode.instruction);
  EXPECT_TRUE(back.success);
}

}  // namespace
}  // namespace decobench::demo
