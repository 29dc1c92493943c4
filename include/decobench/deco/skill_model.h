// The symbolic world of the planner: a scene's entities (drawers, objects, places), its state
// (drawer open/ajar/closed, object places, dirt, the held object), goals over that state, and the
// atomic skills as grounded actions with preconditions and effects. docs/planner.md describes the
// model and how to add a skill.
#pragma once

#include <decobench/deco/planner.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace decobench::deco {

// A drawer's symbolic state: closed below kDrawerClosedBelow, open above kDrawerOpenAbove, ajar
// in between.
enum class DrawerState : std::uint8_t { kClosed, kAjar, kOpen };
// The state of a drawer with this opening (metres).
DrawerState DrawerStateOf(double opening);
// "closed", "ajar" or "open".
const char* DrawerStateName(DrawerState state);

// Object classes the skills and the lexicon use (by body name, as in assets/objects/*.xml).
bool IsBlock(const std::string& body);     // block_a, block_b, ...
bool IsJelloBox(const std::string& body);  // jello (drawer scene), strawberry_jello (cupboard)
bool IsGrocery(const std::string& body);   // strawberry_jello, spam, sugar
bool IsBroom(const std::string& body);
bool IsRubbish(const std::string& body);

// Place indices every World shares (drawer places and any others follow them).
inline constexpr int kPlaceIdUnknown = 0;
inline constexpr int kPlaceIdChestTop = 1;
inline constexpr int kPlaceIdTable = 2;
inline constexpr int kPlaceIdCupboard = 3;
inline constexpr int kPlaceIdDustpan = 4;
inline constexpr int kPlaceIdHolder = 5;
inline constexpr int kNumStandardPlaces = 6;

// The entities of one scene, indexed: drawers (bottom, middle, top, then others by name), objects
// (bodies of SceneFacts::object_place, by name) and places (every standard place plus any other
// place the facts name).
class World {
 public:
  // The entities of the scene `facts` describe.
  static World FromFacts(const SceneFacts& facts);

  const std::vector<std::string>& drawers() const { return drawers_; }
  const std::vector<std::string>& objects() const { return objects_; }
  const std::vector<std::string>& places() const { return places_; }
  // Index of a drawer, object or place, or -1 when the scene has none of that name.
  int DrawerIndex(const std::string& name) const;
  int ObjectIndex(const std::string& name) const;
  int PlaceIndex(const std::string& name) const;
  // Index of place "drawer:<drawers()[drawer]>".
  int DrawerPlaceIndex(int drawer) const { return drawer_place_[drawer]; }
  // Number of dirt pieces in the scene.
  int dirt_total() const { return dirt_total_; }
  // Object index of the broom and of the rubbish, -1 when the scene has none.
  int broom() const { return broom_; }
  int rubbish() const { return rubbish_; }

 private:
  std::vector<std::string> drawers_, objects_, places_;
  std::vector<int> drawer_place_;
  int dirt_total_ = 0;
  int broom_ = -1, rubbish_ = -1;
};

// The symbolic state the search moves through.
struct SymbolicState {
  std::vector<DrawerState> drawers;  // by drawer index
  std::vector<int> places;           // place index by object index
  bool all_dirt_in_dustpan = false;  // every dirt piece of the scene is in the dustpan
  int held = -1;                     // object index in the gripper, -1 when empty
  bool operator==(const SymbolicState& other) const = default;
};
// The state `facts` describe, indexed by `world` (built from the same facts).
SymbolicState StateFromFacts(const World& world, const SceneFacts& facts);
// A 64-bit hash of a state (FNV-1a over its fields).
std::uint64_t HashState(const SymbolicState& state);

// What a goal literal is about: a fixed object (index) or a variable the search assigns.
struct ObjectTerm {
  int object = -1;
  int variable = -1;
  bool operator==(const ObjectTerm& other) const = default;
};

// One fact a goal asks for.
struct GoalLiteral {
  enum class Kind {
    kObjectIn,          // the object is at one of `places`
    kObjectNotIn,       // the object is at none of `places`
    kDrawerIs,          // drawer `drawer` is in `drawer_state`
    kAllDirtInDustpan,  // every dirt piece is in the dustpan
    kHeld,              // the object is in the gripper (no atomic skill ends like that)
    kObjectApart,       // the object is not at the place of object `other` ("different drawers")
    kObjectWith,        // the object is at the place of object `other` ("the same drawer")
  };
  Kind kind = Kind::kObjectIn;
  ObjectTerm term;
  ObjectTerm other;  // kObjectApart, kObjectWith
  std::vector<int> places;
  int drawer = -1;
  DrawerState drawer_state = DrawerState::kClosed;
};

// The literals of one clause of an instruction ("and close it" is one clause).
struct GoalClause {
  std::vector<GoalLiteral> literals;
  std::string text;  // the clause's words, for messages
};

// An object the instruction leaves open ("one block", "two blocks", "the other block").
struct GoalVariable {
  std::string noun;                // e.g. "block"
  std::vector<int> domain;         // candidate object indices, in preference order
  std::vector<int> distinct_from;  // earlier variables it must differ from
  std::vector<int> excluded;       // objects it must not be
};

// A grounded instruction. Clauses are milestones reached in order; at the end every literal holds
// except those a later clause overrides (same drawer or same object), so "open the top drawer and
// then close it" means open, then closed.
struct Goal {
  std::vector<GoalClause> clauses;
  std::vector<GoalVariable> variables;
  // Tie-breaking among shortest plans: entities in order of mention (lower first), unmentioned
  // ones after them in scene order.
  std::vector<int> drawer_rank;  // by drawer index
  std::vector<int> object_rank;  // by object index
  std::vector<int> variable_rank;
  int dirt_rank = 1 << 20;
};

// One argument of a skill: a drawer or an object, and the task field it binds.
struct SkillArg {
  enum class Kind { kDrawer, kObject };
  Kind kind = Kind::kDrawer;
  std::string field;              // e.g. "o", "g", "object"
  bool selects_variation = true;  // false: a param (the library entry's default is overridden)
  std::function<bool(const std::string& body)> accepts;  // kObject: which bodies it can act on
};

// An atomic skill: the atomic task it runs, its arguments, precondition and effect.
struct SkillSchema {
  std::string task;
  std::vector<SkillArg> args;
  // True when the skill can run in `state` with `args` (drawer or object indices).
  std::function<bool(const World&, const SymbolicState&, const std::vector<int>& args)> applicable;
  // Applies the effect to `state`.
  std::function<void(const World&, SymbolicState& state, const std::vector<int>& args)> apply;
  std::string summary;    // precondition → effect in words (docs, messages)
  std::string rationale;  // why the precondition is what it is, for "no plan" messages
  // What a skill without arguments acts on, for tie-breaking by mention order: a body class
  // (broom, rubbish) or the dirt.
  std::function<bool(const std::string& body)> implicit_object;
  bool acts_on_dirt = false;
};

// How many objects a container holds at once (assets/objects/container_capacity.yaml, measured
// in simulation by tests/deco/container_capacity_test.cc).
struct ContainerCapacity {
  int cupboard = 1;
  int drawer = 1;
};
// Reads a capacity file; throws std::runtime_error naming the file and field.
ContainerCapacity LoadContainerCapacity(const std::filesystem::path& path);
// The shipped capacities (<kAssetDir>/objects/container_capacity.yaml), read once.
const ContainerCapacity& DefaultContainerCapacity();

// The ten atomic skills of DeCoBench, in tie-breaking order, with the shipped capacities.
const std::vector<SkillSchema>& BuiltInSkills();
// The same skills with other capacities (tests, what-if planning).
std::vector<SkillSchema> MakeBuiltInSkills(const ContainerCapacity& capacity);

// A skill bound to arguments of one world, with its library instruction.
struct GroundedAction {
  int skill = -1;         // index into the skill list
  std::vector<int> args;  // drawer or object index per SkillArg
  std::string task;
  task::Fields fields;      // the library entry's fields with params overridden
  std::string instruction;  // the first matching library text; "" when not in the library
  bool in_library = false;
  // e.g. "put_in_opened_drawer {o: top, object: block_b}".
  std::string Describe() const;
};

// "<task> {key: value, ...}".
std::string DescribeStep(const std::string& task, const task::Fields& fields);

// Every grounding of `skills` over `world` (drawers × accepted objects), each looked up in
// `library` (InstructionLibrary::Find with the variation fields and params, then the variation
// fields alone with the params overridden).
std::vector<GroundedAction> GroundActions(const World& world, const InstructionLibrary& library,
                                          const std::vector<SkillSchema>& skills);

}  // namespace decobench::deco
