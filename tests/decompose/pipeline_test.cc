// The decomposition on real scripted demonstrations: one episode of each source task (and of the
// two atomic tasks no source task covers) is generated once, split at both granularities,
// labelled, checked, written, and replayed.
#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/decompose/decomposer.h>
#include <decobench/decompose/instruction_library.h>
#include <decobench/decompose/replay.h>
#include <decobench/demo/generator.h>

#include "../support/shipped.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace decobench::decompose {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

// Which episode of each task is generated (its variation is k modulo the variations) and the
// atomic chain it must split into.
struct Source {
  std::string task;
  int episode;
  std::vector<std::string> chain;
};
const std::vector<Source>& Sources() {
  static const std::vector<Source> sources = {
      {"put_item_in_drawer", 1, {"open_drawer", "put_in_opened_drawer"}},
      {"take_item_out_of_drawer", 2, {"open_drawer", "take_out_of_opened_drawer", "close_drawer"}},
      {"exchange_boxes", 0, {"box_out_of_cupboard", "box_in_cupboard"}},
      {"sweep_and_drop_rubbish", 0, {"rubbish_in_dustpan", "sweep_to_dustpan"}},
      {"box_out_of_opened_drawer", 0, {"box_out_of_opened_drawer"}},
      {"broom_out_of_cupboard", 0, {"broom_out_of_cupboard"}},
  };
  return sources;
}

fs::path Root() { return fs::path(testing::TempDir()) / "decompose_pipeline"; }
fs::path DemoDir() { return Root() / "demos"; }

DecomposeOptions Options(Granularity g) {
  DecomposeOptions o;
  o.granularity = g;
  o.durable = false;
  o.created_by = "pipeline_test";
  return o;
}

// The decompositions of one demonstration of every task in Sources(), at both granularities.
struct Decompositions {
  DecomposeReport full, half;
};

// Generates the demonstrations and decomposes them; throws when a scripted demonstration fails.
Decompositions Prepare() {
  fs::remove_all(Root());
  demo::GeneratorOptions o;
  o.recorder.images = demo::ImageMode::kNone;
  for (const Source& s : Sources()) {
    const task::TaskSpec& spec = Registry().Get(s.task);
    demo::DemoGenerator generator(Registry(), spec, o);
    dataset::WriterOptions w;
    w.durable = false;
    dataset::DatasetWriter writer(DemoDir(), generator.Info("pipeline_test"), w);
    dataset::Episode episode;
    const demo::EpisodeOutcome out = generator.Run(s.episode, 0, &episode);
    if (!out.success)
      throw std::runtime_error(s.task + ": the scripted demonstration failed: " + out.failure);
    writer.WriteEpisode(episode);
    writer.Finalize(true);
  }
  Decompositions run;
  run.full = Decompose(ListInputs({DemoDir()}), Root() / "full", Registry(), Options(Granularity::kFull));
  run.half = Decompose(ListInputs({DemoDir()}), Root() / "half", Registry(), Options(Granularity::kHalf));
  return run;
}

const EpisodeDecomposition& Find(const DecomposeReport& r, const std::string& task) {
  for (const auto& e : r.episodes) {
    if (e.task_id == task) return e;
  }
  throw std::out_of_range("no episode of " + task);
}

void FullGranularitySplitsEachDemonstrationIntoItsDeclaredChain(const Decompositions& run) {
  for (const Source& s : Sources()) {
    const EpisodeDecomposition& e = Find(run.full, s.task);
    EXPECT_EQ(e.rejected, "") << s.task;
    std::vector<std::string> labels;
    for (const auto& seg : e.segments) {
      EXPECT_TRUE(seg.valid) << s.task << " segment " << seg.segment.index << ": " << seg.reason;
      EXPECT_EQ(seg.segment.cycles, 2);
      labels.push_back(seg.dataset_task);
    }
    EXPECT_THAT(labels, ElementsAreArray(s.chain)) << s.task;
    // Consecutive segments share their boundary; together they cover the demonstration.
    for (size_t i = 1; i < e.segments.size(); ++i) {
      EXPECT_EQ(e.segments[i].segment.first_frame, e.segments[i - 1].segment.last_frame);
    }
    ASSERT_FALSE(e.segments.empty());
    EXPECT_EQ(e.segments.front().segment.first_frame, 0);
  }
  EXPECT_EQ(run.full.NumValidSegments(), run.full.NumSegments());
  EXPECT_EQ(run.full.NumSegments(), 11);
}

void HalfGranularityGivesTwoCheckedHalvesPerStep(const Decompositions& run) {
  for (const Source& s : Sources()) {
    const EpisodeDecomposition& e = Find(run.half, s.task);
    EXPECT_EQ(e.rejected, "") << s.task;
    std::vector<std::string> expected, labels;
    for (const auto& atomic : s.chain) {
      expected.push_back(atomic + "_half1");
      expected.push_back(atomic + "_half2");
    }
    for (const auto& seg : e.segments) {
      EXPECT_TRUE(seg.valid) << s.task << " segment " << seg.segment.index << ": " << seg.reason;
      labels.push_back(seg.dataset_task);
    }
    EXPECT_THAT(labels, ElementsAreArray(expected)) << s.task;
  }
  EXPECT_EQ(run.half.NumValidSegments(), 22);
  // A full segment is exactly its two halves.
  const auto& full = Find(run.full, "take_item_out_of_drawer").segments;
  const auto& half = Find(run.half, "take_item_out_of_drawer").segments;
  ASSERT_EQ(half.size(), 2 * full.size());
  for (size_t i = 0; i < full.size(); ++i) {
    EXPECT_EQ(half[2 * i].segment.first_frame, full[i].segment.first_frame);
    EXPECT_EQ(half[2 * i].segment.last_frame, full[i].segment.close_frame);
    EXPECT_EQ(half[2 * i + 1].segment.last_frame, full[i].segment.last_frame);
  }
}

void DiscoveredKeyframesAgreeWithTheDemonstrator(const Decompositions& run) {
  for (const Source& s : Sources()) {
    dataset::DatasetReader reader(DemoDir() / (s.task + ".hdf5"));
    const dataset::Episode episode = reader.ReadEpisode(s.episode, false);
    const std::vector<int> found = DiscoverKeyframes(episode);
    ASSERT_FALSE(found.empty());
    EXPECT_EQ(found.back(), static_cast<int>(episode.frames.size()) - 1);
    // Every keyframe the demonstrator executed (the arm at rest after a move or a gripper
    // actuation) is found within 5 frames (0.25 s); the rule also finds more (corners of
    // planned paths, stops during gripper motion).
    for (const auto& k : episode.keyframes) {
      int nearest = 1 << 30;
      for (int f : found) nearest = std::min(nearest, std::abs(f - k.frame_index));
      EXPECT_LE(nearest, 5) << s.task << " demonstrator keyframe at frame " << k.frame_index;
    }
    EXPECT_GE(found.size(), episode.keyframes.size());
    // Each gripper change the rule finds lies inside the demonstrator's actuation: before the
    // keyframe that commanded it, within 1 s.
    for (const GripperChange& c : GripperChanges(GripperSignal(episode))) {
      auto it = std::find_if(episode.keyframes.begin(), episode.keyframes.end(),
                             [&](const auto& k) { return k.frame_index >= c.frame; });
      ASSERT_NE(it, episode.keyframes.end()) << s.task;
      EXPECT_EQ(it->gripper_open, c.closes ? 0 : 1) << s.task << " change at " << c.frame;
      EXPECT_LE(it->frame_index - c.frame, 20) << s.task;
      EXPECT_TRUE(std::find(found.begin(), found.end(), c.frame) != found.end());
    }
  }
}

void AtomicEpisodesStartFromTheRecordedStateAndNameTheirSource(const Decompositions& run) {
  dataset::DatasetReader source_reader(DemoDir() / "take_item_out_of_drawer.hdf5");
  const dataset::Episode source = source_reader.ReadEpisode(2, false);
  const EpisodeDecomposition& e = Find(run.full, "take_item_out_of_drawer");
  const LabelledSegment& close = e.segments[2];

  dataset::DatasetReader reader(Root() / "full" / "close_drawer.hdf5");
  EXPECT_EQ(reader.info().task_id, "close_drawer");
  EXPECT_EQ(reader.info().scene_xml, source_reader.info().scene_xml);
  ASSERT_EQ(reader.NumEpisodes(), 1);
  const dataset::Episode ep = reader.ReadEpisode(0, false);
  EXPECT_EQ(ep.task_id, "close_drawer");
  EXPECT_EQ(ep.variation, 2);
  EXPECT_EQ(ep.variation_name, "top");
  EXPECT_TRUE(ep.success);
  EXPECT_EQ(ep.skill_chain, std::vector<std::string>{"close_drawer"});
  const auto instructions = Registry().Get("close_drawer").Instructions(2);
  EXPECT_NE(std::find(instructions.begin(), instructions.end(), ep.instruction), instructions.end())
      << ep.instruction;
  EXPECT_EQ(ep.skill_instructions, std::vector<std::string>{ep.instruction});
  ASSERT_EQ(static_cast<int>(ep.frames.size()), close.segment.last_frame - close.segment.first_frame + 1);
  EXPECT_EQ(ep.frames.front().sim_state, source.frames[close.segment.first_frame].sim_state);
  EXPECT_EQ(ep.frames.back().sim_state, source.frames.back().sim_state);
  ASSERT_EQ(ep.keyframes.size(), close.segment.keyframes.size());
  for (size_t i = 0; i < ep.keyframes.size(); ++i) {
    const int f = close.segment.keyframes[i];
    EXPECT_EQ(ep.keyframes[i].frame_index, f - close.segment.first_frame);
    EXPECT_EQ(ep.keyframes[i].tcp_pose, source.frames[f].tcp_pose);
  }
  EXPECT_EQ(ep.keyframes.back().frame_index, static_cast<int>(ep.frames.size()) - 1);
  EXPECT_EQ(ep.subtask_end_frames, std::vector<int>{static_cast<int>(ep.frames.size()) - 1});

  const auto& x = ep.extra_attributes;
  EXPECT_EQ(x.at("source_task"), "take_item_out_of_drawer");
  EXPECT_EQ(x.at("source_episode"), "2");
  EXPECT_EQ(x.at("source_segment"), "2");
  EXPECT_EQ(x.at("atomic_task"), "close_drawer");
  EXPECT_EQ(x.at("goal_frame"), "drawer_top_handle_site");
  EXPECT_EQ(nlohmann::json::parse(x.at("fields")).get<task::Fields>(), (task::Fields{{"o", "top"}}));
  // Goal pose: the TCP at the last keyframe in the robot base frame (base at (-0.3, 0, 0.752),
  // unrotated).
  const auto goal = nlohmann::json::parse(x.at("goal_pose")).get<std::vector<double>>();
  const auto tcp = ep.frames.back().tcp_pose;
  ASSERT_EQ(goal.size(), 7u);
  EXPECT_NEAR(goal[0], tcp[0] + 0.3, 1e-9);
  EXPECT_NEAR(goal[1], tcp[1], 1e-9);
  EXPECT_NEAR(goal[2], tcp[2] - 0.752, 1e-9);
  const auto start = nlohmann::json::parse(x.at("start_pose")).get<std::vector<double>>();
  EXPECT_NEAR(start[2], ep.frames.front().tcp_pose[2] - 0.752, 1e-9);
}

void InstructionLibraryCoversTheTenAtomicTasks(const Decompositions& run) {
  const InstructionLibraryFile lib = ReadInstructionLibrary(Root() / "full" / "instruction_library.json");
  EXPECT_EQ(lib.granularity, "full");
  ASSERT_EQ(lib.tasks.size(), 10u);
  for (const auto& [id, e] : lib.tasks) {
    EXPECT_EQ(e.atomic_task, id);
    EXPECT_EQ(e.cycles, 2);
    EXPECT_EQ(e.half, -1);
    EXPECT_EQ(e.episodes, run.full.episodes_written.at(id));
    EXPECT_EQ(e.goal_in_frame.count, e.episodes);
    EXPECT_TRUE(fs::exists(Root() / "full" / e.dataset)) << e.dataset;
    ASSERT_FALSE(e.variations.empty());
    for (const auto& v : e.variations) {
      EXPECT_EQ(v.instructions, v.full_instructions);
      EXPECT_EQ(v.half_instructions.size(), 2u) << id;
      EXPECT_FALSE(v.goal_frame.empty());
    }
  }
  const LibraryEntry& open = lib.tasks.at("open_drawer");
  EXPECT_EQ(open.episodes, 2);  // one from each drawer source task
  EXPECT_EQ(open.sources.at("put_item_in_drawer"), 1);
  EXPECT_EQ(open.goal_frame, "drawer_{o}_handle_site");
  // The drawer is released at its handle: the goal pose sits on the handle site.
  EXPECT_LT(open.goal_in_frame.position_mean.norm(), 0.02);

  const InstructionLibraryFile half = ReadInstructionLibrary(Root() / "half" / "instruction_library.json");
  ASSERT_EQ(half.tasks.size(), 20u);
  const LibraryEntry& grasp = half.tasks.at("open_drawer_half1");
  EXPECT_EQ(grasp.cycles, 1);
  EXPECT_EQ(grasp.half, 0);
  ASSERT_EQ(grasp.variations.size(), 2u);  // the middle and the top drawer
  EXPECT_EQ(grasp.variations[0].instructions, std::vector<std::string>{"grasp the middle drawer handle"});
  EXPECT_EQ(half.tasks.at("close_drawer_half2").variations[0].instructions,
            std::vector<std::string>{"push the top drawer shut"});
  // Round trip.
  EXPECT_EQ(ToJson(FromJson(ToJson(half), "x")), ToJson(half));
}

// A copy of the shipped tasks with one file's text changed.
fs::path TasksWith(const std::string& name, const std::string& file, const std::string& from,
                   const std::string& to) {
  const fs::path dir = Root() / name;
  fs::remove_all(dir);
  fs::copy(kTaskDir, dir, fs::copy_options::recursive);
  const fs::path path = dir / "source" / file;
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::runtime_error("text not found in " + file);
  s.replace(at, from.size(), to);
  std::ofstream(path) << s;
  return dir;
}

void MislabelledChainIsDetectedAndReported(const Decompositions& run) {
  // The declared steps in the wrong order: put first, then open.
  const task::TaskRegistry swapped = task::TaskRegistry::Load(TasksWith(
      "tasks_swapped", "put_item_in_drawer.yaml",
      "  - {task: open_drawer, o: \"{o}\"}\n  - {task: put_in_opened_drawer, o: \"{o}\", object: \"{item}\"}\n",
      "  - {task: put_in_opened_drawer, o: \"{o}\", object: \"{item}\"}\n  - {task: open_drawer, o: "
      "\"{o}\"}\n"));
  const DecomposeReport r = Decompose({DemoDir() / "put_item_in_drawer.hdf5"}, Root() / "swapped", swapped,
                                      Options(Granularity::kFull));
  ASSERT_EQ(r.episodes.size(), 1u);
  const EpisodeDecomposition& e = r.episodes[0];
  ASSERT_EQ(e.segments.size(), 2u);
  EXPECT_FALSE(e.segments[0].valid);
  EXPECT_EQ(e.segments[0].dataset_task, "put_in_opened_drawer");
  EXPECT_THAT(e.segments[0].reason, HasSubstr("do not hold block_a"));
  EXPECT_FALSE(e.segments[1].valid);
  EXPECT_EQ(e.segments[1].dataset_task, "open_drawer");
  EXPECT_THAT(e.segments[1].reason, HasSubstr("already hold at the segment's first frame"));
  ASSERT_EQ(e.notes.size(), 1u);
  EXPECT_THAT(e.notes[0], HasSubstr("differs from the chain"));
  EXPECT_TRUE(r.episodes_written.empty());
  const std::string md = r.ToMarkdown();
  EXPECT_THAT(md, HasSubstr("put_item_in_drawer.hdf5#1 segment 0 (put_in_opened_drawer)"));
  EXPECT_THAT(md, HasSubstr("0 validated (0.0 %)"));
}

void ChainOfTheWrongLengthRejectsTheEpisode(const Decompositions& run) {
  const task::TaskRegistry longer =
      task::TaskRegistry::Load(TasksWith("tasks_longer", "put_item_in_drawer.yaml",
                                         "  - {task: put_in_opened_drawer, o: \"{o}\", object: \"{item}\"}\n",
                                         "  - {task: put_in_opened_drawer, o: \"{o}\", object: \"{item}\"}\n  - "
                                         "{task: close_drawer, o: \"{o}\"}\n"));
  const DecomposeReport r = Decompose({DemoDir() / "put_item_in_drawer.hdf5"}, Root() / "longer", longer,
                                      Options(Granularity::kFull));
  ASSERT_EQ(r.episodes.size(), 1u);
  EXPECT_THAT(r.episodes[0].rejected, HasSubstr("chain mismatch"));
  EXPECT_THAT(r.episodes[0].rejected, HasSubstr("declares 3 atomic steps"));
  EXPECT_THAT(r.episodes[0].rejected, HasSubstr("has 2"));
  EXPECT_EQ(r.NumRejectedEpisodes(), 1);
  EXPECT_THAT(r.ToMarkdown(), HasSubstr("put_item_in_drawer.hdf5#1 (whole episode): chain mismatch"));
}

void UnknownTaskAndCorruptFileAreErrorsNamingTheFile(const Decompositions& run) {
  const fs::path dir = Root() / "tasks_without_rubbish";
  fs::remove_all(dir);
  fs::copy(kTaskDir, dir, fs::copy_options::recursive);
  fs::remove(dir / "source" / "sweep_and_drop_rubbish.yaml");
  const task::TaskRegistry without = task::TaskRegistry::Load(dir);
  const fs::path file = DemoDir() / "sweep_and_drop_rubbish.hdf5";
  try {
    Decompose({file}, Root() / "unknown", without, Options(Granularity::kFull));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
    EXPECT_THAT(e.what(), HasSubstr("'sweep_and_drop_rubbish' is not in the task registry"));
  }
  const fs::path corrupt = Root() / "corrupt.hdf5";
  std::ofstream(corrupt) << "not a dataset";
  try {
    Decompose({corrupt}, Root() / "corrupt_out", Registry(), Options(Granularity::kFull));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(corrupt.string()));
  }
  EXPECT_THROW(ListInputs({Root() / "no_such_dir"}), std::invalid_argument);
  try {
    Decompose(ListInputs({DemoDir()}), DemoDir(), Registry(), Options(Granularity::kFull));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("another folder"));
  }
  EXPECT_TRUE(fs::exists(DemoDir() / "box_out_of_opened_drawer.hdf5"));
}

void ReplayOfOneSegmentPerAtomicTaskReachesItsPredicate(const Decompositions& run) {
  ReplayOptions options;
  options.max_episodes = 1;
  const ReplayReport r = ReplayDatasets(ListAtomicDatasets(Root() / "full"), Registry(), options);
  const auto per = r.PerTask();
  EXPECT_EQ(per.size(), 10u);
  for (const auto& o : r.outcomes) EXPECT_TRUE(o.success) << o.task << ": " << o.failure;
  EXPECT_THAT(r.ToMarkdown("test"), HasSubstr("Overall: 10/10"));
}

void ReplayOfHalvesJudgesTheGraspAndThePredicate(const Decompositions& run) {
  // The pushing half (closed hand near the handle) and the grasping half of the drawer tasks.
  std::vector<fs::path> files;
  for (const char* t : {"close_drawer_half1", "close_drawer_half2", "open_drawer_half1"}) {
    files.push_back(ListAtomicDatasets(Root() / "half", t).at(0));
  }
  ReplayOptions options;
  options.max_episodes = 1;
  const ReplayReport r = ReplayDatasets(files, Registry(), options);
  ASSERT_EQ(r.outcomes.size(), 3u);
  for (const auto& o : r.outcomes) EXPECT_TRUE(o.success) << o.task << ": " << o.failure;
}

// One test for everything that needs the generated demonstrations: ctest runs every test in a
// process of its own, so a shared fixture would generate them once per test.
TEST(PipelineTest, RealDemonstrationsOfEveryTaskDecomposeCheckAndReplay) {
  const Decompositions run = Prepare();
  {
    SCOPED_TRACE("FullGranularitySplitsEachDemonstrationIntoItsDeclaredChain");
    FullGranularitySplitsEachDemonstrationIntoItsDeclaredChain(run);
  }
  {
    SCOPED_TRACE("HalfGranularityGivesTwoCheckedHalvesPerStep");
    HalfGranularityGivesTwoCheckedHalvesPerStep(run);
  }
  {
    SCOPED_TRACE("DiscoveredKeyframesAgreeWithTheDemonstrator");
    DiscoveredKeyframesAgreeWithTheDemonstrator(run);
  }
  {
    SCOPED_TRACE("AtomicEpisodesStartFromTheRecordedStateAndNameTheirSource");
    AtomicEpisodesStartFromTheRecordedStateAndNameTheirSource(run);
  }
  {
    SCOPED_TRACE("InstructionLibraryCoversTheTenAtomicTasks");
    InstructionLibraryCoversTheTenAtomicTasks(run);
  }
  {
    SCOPED_TRACE("MislabelledChainIsDetectedAndReported");
    MislabelledChainIsDetectedAndReported(run);
  }
  {
    SCOPED_TRACE("ChainOfTheWrongLengthRejectsTheEpisode");
    ChainOfTheWrongLengthRejectsTheEpisode(run);
  }
  {
    SCOPED_TRACE("UnknownTaskAndCorruptFileAreErrorsNamingTheFile");
    UnknownTaskAndCorruptFileAreErrorsNamingTheFile(run);
  }
  {
    SCOPED_TRACE("ReplayOfOneSegmentPerAtomicTaskReachesItsPredicate");
    ReplayOfOneSegmentPerAtomicTaskReachesItsPredicate(run);
  }
  {
    SCOPED_TRACE("ReplayOfHalvesJudgesTheGraspAndThePredicate");
    ReplayOfHalvesJudgesTheGraspAndThePredicate(run);
  }
}

TEST(PipelineTest, KeyframesOnlyImagesAreRenderedAtEveryDiscoveredKeyframe) {
  demo::GeneratorOptions o;
  o.recorder.images = demo::ImageMode::kKeyframes;
  o.recorder.cameras = render::RlbenchCameras(32, 32);
  const fs::path root = fs::path(testing::TempDir()) / "decompose_images";
  fs::remove_all(root);
  const fs::path demos = root / "demos";
  fs::remove_all(demos);
  demo::DemoGenerator generator(Registry(), Registry().Get("open_drawer"), o);
  dataset::WriterOptions w;
  w.durable = false;
  dataset::DatasetWriter writer(demos, generator.Info("pipeline_test"), w);
  dataset::Episode episode;
  ASSERT_TRUE(generator.Run(0, 0, &episode).success);
  writer.WriteEpisode(episode);
  writer.Finalize(true);

  const DecomposeReport r =
      Decompose({demos / "open_drawer.hdf5"}, root / "images", Registry(), Options(Granularity::kFull));
  ASSERT_EQ(r.NumValidSegments(), 1);
  EXPECT_GT(r.images_rendered, 0);
  dataset::DatasetReader reader(root / "images" / "open_drawer.hdf5");
  EXPECT_TRUE(reader.info().images_at_keyframes_only);
  const dataset::Episode atomic = reader.ReadEpisode(0, true);
  EXPECT_EQ(atomic.frames.front().cameras.size(), 4u);
  for (const auto& k : atomic.keyframes) {
    EXPECT_EQ(atomic.frames[k.frame_index].cameras.size(), 4u) << "keyframe at frame " << k.frame_index;
  }

  // Rendering from the recorded state reproduces the recorded observation: re-render a frame
  // that has images and compare.
  const int f = episode.keyframes[1].frame_index;
  dataset::Episode copy;
  copy.task_id = "copy";
  copy.frames = {episode.frames[f]};
  copy.frames[0].cameras.clear();
  EpisodeDecomposer decomposer(
      Registry(), sim::Model::FromXmlString(reader.info().scene_xml, fs::path(kAssetDir) / "scenes"));
  decomposer.RenderMissingImages(copy, {0}, reader.info().cameras);
  ASSERT_EQ(copy.frames[0].cameras.size(), 4u);
  for (size_t c = 0; c < 4; ++c) {
    const auto& a = copy.frames[0].cameras[c].rgb;
    const auto& b = episode.frames[f].cameras[c].rgb;
    ASSERT_EQ(a.size(), b.size());
    int differ = 0;
    for (size_t i = 0; i < a.size(); ++i) differ += std::abs(int(a[i]) - int(b[i])) > 8;
    EXPECT_LT(differ, static_cast<int>(a.size() / 20)) << "camera " << c;
  }
}

}  // namespace
}  // namespace decobench::decompose
