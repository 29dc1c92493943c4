// The symbolic planner's instruction parser. Two stages:
//  1. ParseInstruction: words → clauses (verb, object phrases, location phrases) with a lexicon of
//     objects, drawers, places, verbs and their synonyms, relations and connectives. No scene
//     knowledge; unknown words are reported.
//  2. GroundInstruction: clauses → a Goal over one scene (World + current state): names become
//     objects, drawers and places of the scene, pronouns ("it", "them", bare "in") are resolved by
//     the kind of thing the verb needs, "one/the other/two/both" become objects or variables.
// The grammar is described in docs/planner.md.
#pragma once

#include <decobench/deco/planner.h>
#include <decobench/deco/skill_model.h>

#include <optional>
#include <string>
#include <vector>

namespace decobench::deco {

// A lowercase word list: letters/digits runs, "'s" split off, ",", "." and ";" kept as ",".
std::vector<std::string> TokenizeInstruction(const std::string& text);

// What a verb asks for, after synonyms ("shut" → kClose, "swap" → kExchange, "clean" → kSweep).
enum class VerbClass {
  kMove,      // put, place, move, drop, store, set, stand, transfer, ...
  kTake,      // take, remove, get, lift, pick (up), grab, retrieve, ...
  kOpen,      // open
  kClose,     // close, shut
  kExchange,  // exchange, swap, switch
  kSweep,     // sweep, clean, brush
  kLeave,     // leave, keep ("leave the drawer open")
  kPull,      // a drawer: open; an object: take
  kPush,      // a drawer: close; an object: move
  kSlide,     // a drawer: open with "out", close with "in"/"back"; an object: move
};
const char* VerbClassName(VerbClass verb);

// A noun phrase as written.
struct EntityPhrase {
  enum class Kind {
    kObject,    // noun: "block", "strawberry jello", "spam", "sugar", "broom", "rubbish", "dirt",
                // "box"
    kDrawer,    // drawers: names ("bottom", ...), empty for "the drawer"
    kPlace,     // place: "chest_top", "table", "cupboard", "dustpan", "holder", "chest"
    kIt,        // "it"
    kThem,      // "them", "they"
    kImplicit,  // a bare particle: "put the spam in", "take the block out"
  };
  enum class Quantity {
    kDefinite,    // "the block"
    kIndefinite,  // "a block", "one block"
    kOther,       // "the other block", "another block", "the second block"
    kAll,         // "the blocks", "both blocks", "all the dirt"
    kCount,       // "two blocks"
  };
  Kind kind = Kind::kObject;
  std::string noun;
  std::vector<std::string> drawers;
  std::string place;
  Quantity quantity = Quantity::kDefinite;
  int count = 0;  // kCount, and kAll with "both"/"the two" (0: any number)
  bool plural = false;
  std::string words;  // the phrase as written
};

// A location phrase: a preposition and what it points at.
struct RelationPhrase {
  enum class Role {
    kSource,       // from, out of, off
    kDestination,  // into, onto, to, back into
    kAmbiguous,    // in, inside, on, on top of, at: destination or a description of the object
  };
  Role role = Role::kAmbiguous;
  std::string preposition;  // as written, e.g. "out of", "on top of"
  EntityPhrase location;
  int after_object = 0;  // how many object phrases precede it in the clause
};

// One clause: a verb with its objects, location phrases and state words.
struct ClauseParse {
  VerbClass verb = VerbClass::kMove;
  std::string verb_word;  // as written, e.g. "shut", "pick up"
  std::vector<EntityPhrase> objects;
  std::vector<RelationPhrase> relations;
  std::optional<DrawerState> state;  // "open", "closed", "shut" after the object
  bool direction_out = false;        // a bare "out" (slide/pull a drawer out)
  bool direction_in = false;         // "in", "back" without a location (slide/push a drawer in)
  bool elided = false;  // "... and the other block into the top drawer": verb carried over
  std::string text;     // the clause's words
};

struct InstructionParse {
  bool ok = false;
  std::vector<ClauseParse> clauses;
  std::string word;   // the word that stopped parsing (on failure)
  std::string error;  // why, naming the word and its position
};

// Parses an instruction into clauses; fails on unknown or misplaced words.
InstructionParse ParseInstruction(const std::string& text);

struct GroundedGoal {
  PlanStatus status = PlanStatus::kOk;  // kOk, kUnparsable, kUnknownObject or kNoPlan
  Goal goal;
  std::string detail;  // why, on failure
};

// Grounds parsed clauses in a scene: `state` is the scene's current state (selectors such as "the
// block in the top drawer" and "exchange" read it).
GroundedGoal GroundInstruction(const InstructionParse& parse, const World& world,
                               const SymbolicState& state);

// One line describing a goal with the scene's names, e.g.
// "[block_a in drawer:top] then [drawer top closed]".
std::string DescribeGoal(const Goal& goal, const World& world);

}  // namespace decobench::deco
