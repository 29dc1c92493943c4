// The instruction library written by `decobench decompose` (instruction_library.json): per
// atomic dataset task its instructions (full and half), variation fields, goal-pose statistics
// in the frame of the object the skill acts on, number of cycles and episode count.
// docs/decomposition.md documents the file format.
#pragma once

#include <decobench/decompose/decomposer.h>
#include <decobench/task/task_spec.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace decobench::decompose {

// The format tag stored in the file's "format" key.
inline constexpr const char* kLibraryFormat = "decobench-instruction-library-v1";

// One variation (distinct set of chain-step fields) of a library task.
struct LibraryVariation {
  std::string name;                            // the atomic task's variation name
  task::Fields fields;                         // fields the segments were labelled with
  std::vector<std::string> instructions;       // what this dataset's episodes are labelled with
  std::vector<std::string> full_instructions;  // the atomic task's instructions
  std::vector<std::string> half_instructions;  // the atomic task's two half instructions
  std::string goal_frame;                      // e.g. "drawer_bottom_handle_site"
  int episodes = 0;
  PoseStats goal_in_frame;  // goal pose in goal_frame
  PoseStats goal_in_base;   // goal pose in the robot base frame
};

// One dataset task of the library (an atomic task, or one half of one).
struct LibraryEntry {
  std::string id;           // dataset task id (file <id>.hdf5)
  std::string atomic_task;  // the atomic task
  int half = -1;            // -1 full, 0 closing half, 1 opening half
  int cycles = 0;           // gripper changes per episode (2 full, 1 half)
  int episodes = 0;
  std::string dataset;          // file name of the atomic dataset, relative to the library
  std::string goal_frame;       // template, e.g. "drawer_{o}_handle_site"
  std::string goal_frame_kind;  // "site" or "body"
  PoseStats goal_in_frame;      // over every variation
  PoseStats goal_in_base;
  std::vector<LibraryVariation> variations;
  std::map<std::string, int> sources;  // source task → episodes contributed
};

struct InstructionLibraryFile {
  std::string granularity;  // "full" or "half"
  std::string created_by;
  std::map<std::string, LibraryEntry> tasks;  // by dataset task id
};

// Builds the library of a decomposition (valid segments only).
InstructionLibraryFile BuildLibrary(const DecomposeReport& report, const task::TaskRegistry& registry);

// JSON form (docs/decomposition.md) and back; FromJson throws std::invalid_argument naming
// `label` and the offending key.
nlohmann::json ToJson(const InstructionLibraryFile& library);
InstructionLibraryFile FromJson(const nlohmann::json& json, const std::string& label);

// Writes the file atomically (temporary name + rename).
void WriteInstructionLibrary(const std::filesystem::path& path, const InstructionLibraryFile& library);
// Reads and validates a library file; throws std::runtime_error naming the file.
InstructionLibraryFile ReadInstructionLibrary(const std::filesystem::path& path);

}  // namespace decobench::decompose
