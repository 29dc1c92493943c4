// The DeCo planner interface: a long-horizon instruction → an ordered list of atomic instructions
// drawn from the instruction library. Backends: symbolic (default, offline) and VLM (remote chat
// completions). The scheduler runs the returned steps in order.
#pragma once

#include <decobench/task/atomic_instructions.h>
#include <decobench/task/template.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace decobench::task {
class TaskRegistry;
}

namespace decobench::deco {

// The atomic instructions policies know (task/atomic_instructions.h): the planner's vocabulary of
// steps.
using task::AtomicInstruction;
using task::InstructionLibrary;
using task::LibraryFromRegistry;

// What a scene looks like to a planner. The symbolic backend reads `facts`; the VLM backend sends
// `images`.
struct SceneFacts {
  std::map<std::string, double> drawer_opening;     // drawer name (bottom/middle/top) → metres
  std::map<std::string, std::string> object_place;  // object body → place: "drawer:<o>",
                                                    // "chest_top", "table", "cupboard",
                                                    // "dustpan", "holder", "unknown"
  std::string held_object;                          // body in the gripper, empty when none
  int dirt_in_dustpan = 0;                          // dirt pieces inside the dustpan region
  int dirt_total = 0;
};

struct PlannerImage {
  std::string camera;  // e.g. "front"
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // H*W*3, row 0 at the top
};

struct PlannerObservation {
  SceneFacts facts;
  std::vector<PlannerImage> images;
};

// One step of a plan: an atomic instruction from the library.
struct PlannedStep {
  std::string task;
  task::Fields fields;
  std::string instruction;
  bool operator==(const PlannedStep& other) const = default;
};

enum class PlanStatus {
  kOk,
  kAlreadySatisfied,  // the goal holds already: the plan is empty
  kUnparsable,        // the instruction could not be understood
  kUnknownObject,     // the instruction names something the scene does not have
  kNoPlan,            // no sequence of known skills reaches the goal
  kRefused,           // the backend declined (VLM refusal)
  kMalformedOutput,   // the backend answered something that is not a plan
  kUnknownSkill,      // the backend named a skill that is not in the library
  kTimeout,           // the backend did not answer within its budget
  kTransportError,    // the backend could not be reached
  kUnknownWord,       // a word the planner cannot place; the detail names it and the nearest
                      // words it knows
  kInvalidInput,      // the instruction is empty, longer than kMaxInstructionChars or not text
                      // (invalid UTF-8, control characters)
};
// Instructions longer than this are rejected with kInvalidInput.
inline constexpr std::size_t kMaxInstructionChars = 1000;
// "ok", "already_satisfied", "unparsable", ...
const char* PlanStatusName(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kOk;
  std::vector<PlannedStep> steps;
  std::string detail;  // why, for failures; the backend's reasoning or raw answer when useful
  bool ok() const { return status == PlanStatus::kOk || status == PlanStatus::kAlreadySatisfied; }
};

// A planner backend. Plan() is deterministic for the symbolic backend.
class Planner {
 public:
  virtual ~Planner() = default;
  // Turns `instruction` into atomic steps from `library`, or a typed failure.
  virtual PlanResult Plan(const std::string& instruction, const PlannerObservation& observation,
                          const InstructionLibrary& library) = 0;
  // A short backend name for logs ("symbolic", "vlm").
  virtual std::string Name() const = 0;
};

}  // namespace decobench::deco
