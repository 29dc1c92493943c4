// The symbolic planner's instruction parser: the types shared by its two stages.
//  1. ParseInstruction (instruction_grammar.cc): words → clauses (verb, object phrases, location
//     phrases). Content words come from the lexicon (lexicon.h: a data file plus WordNet); the
//     grammar owns the function words. No scene knowledge; unknown words are reported with the
//     nearest known words.
//  2. GroundInstruction (instruction_grounding.cc): clauses → a Goal over one scene (World +
//     current state): names become objects, drawers and places of the scene, pronouns ("it",
//     "them", bare "in") are resolved by the kind of thing the verb needs, "one/the other/two/
//     both" become objects or variables.
// The grammar is described in docs/planner.md.
#pragma once

#include <decobench/deco/lexicon.h>
#include <decobench/deco/planner.h>
#include <decobench/deco/skill_model.h>

#include <optional>
#include <string>
#include <vector>

namespace decobench::deco {

// A lowercase word list: letters/digits runs (UTF-8 letters kept), "'s" split off, ",", ".",
// ";", ":", "?" and "!" kept as ",".
std::vector<std::string> TokenizeInstruction(const std::string& text);

// Why `text` is not an instruction at all: empty, longer than kMaxInstructionChars characters,
// invalid UTF-8 or a control character (naming its position); nullopt when it is text.
std::optional<std::string> InvalidInstructionText(const std::string& text);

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
  kEmpty,     // a drawer or the cupboard: everything out of it; an object: take
  kReplace,   // "replace X with Y": Y where X is, X out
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
  std::string noun;                           // the lexicon's object concept, e.g. "block"
  std::string noun_class;                     // its body class (lexicon.yaml `class`)
  std::string default_destination;            // where "throw away" puts it ("" when nowhere)
  std::string attribute;                      // "red" in "the red block" ("" when none)
  std::vector<std::string> attribute_bodies;  // the bodies the attribute fits
  std::vector<std::string> drawers;
  std::string place;
  Quantity quantity = Quantity::kDefinite;
  int count = 0;  // kCount, and kAll with "both"/"the two" (0: any number)
  bool plural = false;
  bool distributive = false;           // "each block": "it" afterwards means every one of them
  std::string words;                   // the phrase as written
  std::vector<int> tokens;             // its word positions in InstructionParse::tokens
  std::vector<EntityPhrase> excluded;  // "every box except the sugar": the sugar
  // A drawer phrase that leaves the choice to the planner: "different/separate drawers" (each
  // object its own drawer), "the same drawer" (one drawer for all).
  bool different = false;
  bool same = false;
  // "the red and the blue block": the phrases after the first that share its noun (the grammar
  // expands them into separate object phrases; only set inside the grammar).
  std::vector<EntityPhrase> coordinated;
};

// A location phrase: a preposition and what it points at.
struct RelationPhrase {
  enum class Role {
    kSource,       // from, out of, off
    kDestination,  // into, onto, to, back into
    kAmbiguous,    // in, inside, on, on top of, at, next to: destination or a description of the
                   // object
  };
  Role role = Role::kAmbiguous;
  std::string preposition;  // as written, e.g. "out of", "on top of"
  EntityPhrase location;
  int after_object = 0;     // how many object phrases precede it in the clause
  std::vector<int> tokens;  // the preposition's word positions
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
  bool elided = false;      // "... and the other block into the top drawer": verb carried over
  bool after_next = false;  // "A after B" / "A once B": this clause (B) is reached before A
  bool one_by_one = false;  // "one after the other": each object or drawer its own milestone
  bool shares_next_objects = false;   // "open and close the drawer": the next clause's objects
  std::string text;                   // the clause's words
  std::vector<EntityPhrase> leading;  // "..., starting with the sugar": handled first
  bool stay = false;                  // "leave the dirt where it is": nothing moves
  std::vector<int> stay_tokens;       // the words of "where it is"
  // "with the drawer open": drawers whose state the clause also asks for, and that state.
  std::vector<EntityPhrase> with_drawers;
  std::optional<DrawerState> with_state;
  // "... in the top and bottom drawers respectively": the i-th object goes to (or comes out of)
  // the i-th place named.
  bool respectively = false;
  std::vector<int> respectively_tokens;
  // "twice", "three times", "once more": how often the clause (with the clauses before it that
  // it needs to be repeatable, e.g. "open and close ... twice") is done in all.
  int repeat = 1;
  std::vector<int> repeat_tokens;
  // "do it again", "repeat that": a clause without a verb of its own that repeats what came
  // before (`repeat` = times in all).
  bool repeat_previous = false;
  // "..., not the top drawer": drawers or places the clause's destination must not be.
  std::vector<EntityPhrase> excluded_places;
  std::vector<int> verb_tokens;   // word positions of the verb (none when elided)
  std::vector<int> state_tokens;  // word positions of the state word
};

struct InstructionParse {
  bool ok = false;
  // On failure: kUnknownWord (a word the lexicon cannot place), kInvalidInput (not text, empty,
  // too long) or kUnparsable (known words in an order the grammar does not take).
  PlanStatus status = PlanStatus::kOk;
  std::vector<ClauseParse> clauses;
  // The words, as TokenizeInstruction gives them. Every word a phrase, verb or state of
  // `clauses` spans must be used by the grounding (else kUnparsable naming it), so that no
  // part of an instruction is dropped silently.
  std::vector<std::string> tokens;
  std::string word;                  // the word that stopped parsing (on failure)
  std::vector<std::string> nearest;  // kUnknownWord: the nearest words the lexicon knows
  std::string error;                 // why, naming the word and its position
};

// Parses an instruction into clauses with `lexicon`; fails on unknown or misplaced words.
InstructionParse ParseInstruction(const std::string& text, const Lexicon& lexicon);
// The same with the shared default lexicon (Lexicon::Shared()).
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
