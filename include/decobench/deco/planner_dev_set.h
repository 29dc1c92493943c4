// The planner's development set (tests/data/deco/planner_dev_set.yaml): instructions written as
// a person would, each with its scene and the exact atomic-skill sequence expected. Loading reads
// scenes from task initial states in simulation or from explicit facts; running plans every item
// and scores the exact sequence (or the typed status when no plan is expected).
#pragma once

#include <decobench/deco/planner.h>
#include <decobench/task/task_spec.h>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::deco {

// A malformed development-set file: the message names file, line and field.
class DevSetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DevSetItem {
  std::string category;             // a task id or a composition name
  std::string text;                 // the instruction
  std::string scene;                // scene name (a task's own scene is named "<task>/<variation>")
  std::vector<std::string> expect;  // compact steps, e.g. "put_in_opened_drawer top block_a"
  PlanStatus expect_status = PlanStatus::kOk;
  int line = 0;  // in the file, for messages
};

struct DevSet {
  std::filesystem::path path;
  std::map<std::string, SceneFacts> scenes;
  std::vector<DevSetItem> items;
};

// Loads a development set. Scenes `from_task` are read from the task's seeded initial state
// (tasks from `registry`, scene models from `asset_dir`). Throws DevSetError on bad input.
DevSet LoadDevSet(const std::filesystem::path& path, const task::TaskRegistry& registry,
                  const std::filesystem::path& asset_dir);

// "<task> <arg values in the skill's argument order>", e.g. "box_in_cupboard spam".
std::string CompactStep(const PlannedStep& step);

struct DevSetOutcome {
  const DevSetItem* item = nullptr;
  bool correct = false;
  PlanStatus status = PlanStatus::kOk;
  std::vector<std::string> steps;  // compact
  std::string detail;
};

struct DevSetReport {
  std::vector<DevSetOutcome> outcomes;
  int correct = 0;
  // Category → (correct, total).
  std::map<std::string, std::pair<int, int>> per_category;
  double Accuracy() const {
    return outcomes.empty() ? 0.0 : static_cast<double>(correct) / outcomes.size();
  }
};

// Plans every item of `set` with `planner` and scores it.
DevSetReport RunDevSet(const DevSet& set, Planner& planner, const InstructionLibrary& library);

// A Markdown report: overall and per-category accuracy and every failure; `command` is the
// command line that produced it.
std::string DevSetReportMarkdown(const DevSet& set, const DevSetReport& report,
                                 const std::string& command);

}  // namespace decobench::deco
