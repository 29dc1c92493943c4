// Instruction parsing: a hand-written recursive-descent parser over a small lexicon (see
// docs/planner.md for the grammar), then grounding against one scene.
#include <decobench/deco/instruction_parser.h>
#include <decobench/deco/scene_facts.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

namespace decobench::deco {
namespace {

// ------------------------------------------------------------------------------------------------
// Lexicon
// ------------------------------------------------------------------------------------------------

const std::map<std::string, VerbClass>& Verbs() {
  static const std::map<std::string, VerbClass> verbs = {
      {"put", VerbClass::kMove},          {"place", VerbClass::kMove},
      {"move", VerbClass::kMove},         {"drop", VerbClass::kMove},
      {"store", VerbClass::kMove},        {"set", VerbClass::kMove},
      {"stand", VerbClass::kMove},        {"transfer", VerbClass::kMove},
      {"insert", VerbClass::kMove},       {"lay", VerbClass::kMove},
      {"bring", VerbClass::kMove},        {"deposit", VerbClass::kMove},
      {"throw", VerbClass::kMove},        {"toss", VerbClass::kMove},
      {"dump", VerbClass::kMove},         {"carry", VerbClass::kMove},
      {"relocate", VerbClass::kMove},     {"return", VerbClass::kMove},
      {"take", VerbClass::kTake},         {"remove", VerbClass::kTake},
      {"get", VerbClass::kTake},          {"lift", VerbClass::kTake},
      {"pick", VerbClass::kTake},         {"grab", VerbClass::kTake},
      {"retrieve", VerbClass::kTake},     {"fetch", VerbClass::kTake},
      {"extract", VerbClass::kTake},      {"open", VerbClass::kOpen},
      {"close", VerbClass::kClose},       {"shut", VerbClass::kClose},
      {"exchange", VerbClass::kExchange}, {"swap", VerbClass::kExchange},
      {"switch", VerbClass::kExchange},   {"interchange", VerbClass::kExchange},
      {"sweep", VerbClass::kSweep},       {"clean", VerbClass::kSweep},
      {"brush", VerbClass::kSweep},       {"leave", VerbClass::kLeave},
      {"keep", VerbClass::kLeave},        {"pull", VerbClass::kPull},
      {"push", VerbClass::kPush},         {"slide", VerbClass::kSlide},
  };
  return verbs;
}

// Drawer names and their synonyms.
const std::map<std::string, std::string>& DrawerNames() {
  static const std::map<std::string, std::string> names = {
      {"bottom", "bottom"}, {"lowest", "bottom"},  {"middle", "middle"}, {"center", "middle"},
      {"centre", "middle"}, {"central", "middle"}, {"top", "top"},       {"highest", "top"},
      {"topmost", "top"},   {"uppermost", "top"},
  };
  return names;
}

// Words between clauses.
const std::set<std::string>& Connectives() {
  static const std::set<std::string> words = {
      ",",      "and",   "then",   "also", "next",   "finally",  "afterwards",
      "lastly", "first", "please", "now",  "before", "afterward"};
  return words;
}

// Words inside a clause that add nothing the planner uses.
const std::set<std::string>& Fillers() {
  static const std::set<std::string> words = {
      "up",  "down", "again", "too",  "please", "carefully",  "gently", "slowly", "quickly",
      "now", "just", "also",  "away", "there",  "completely", "fully",  "all"};
  return words;
}

const std::set<std::string>& Determiners() {
  static const std::set<std::string> words = {
      "the",   "a",     "an",      "one",    "both",  "all",  "two",  "three",
      "each",  "every", "another", "its",    "their", "this", "that", "these",
      "those", "some",  "other",   "second", "first", "2",    "3"};
  return words;
}

// Nouns of movable objects → canonical noun; plural forms mark plurality.
struct NounInfo {
  std::string noun;
  bool plural = false;
};
const std::map<std::string, NounInfo>& ObjectNouns() {
  static const std::map<std::string, NounInfo> nouns = {
      {"block", {"block"}},
      {"blocks", {"block", true}},
      {"cube", {"block"}},
      {"cubes", {"block", true}},
      {"jello", {"strawberry jello"}},
      {"spam", {"spam"}},
      {"sugar", {"sugar"}},
      {"box", {"box"}},
      {"boxes", {"box", true}},
      {"broom", {"broom"}},
      {"rubbish", {"rubbish"}},
      {"trash", {"rubbish"}},
      {"garbage", {"rubbish"}},
      {"litter", {"rubbish"}},
      {"dirt", {"dirt"}},
      {"dust", {"dirt"}},
      {"debris", {"dirt"}},
      {"crumbs", {"dirt", true}},
  };
  return nouns;
}

// Words that may follow an object noun and add nothing ("the strawberry jello box").
const std::set<std::string>& NounTails() {
  static const std::set<std::string> words = {"box",    "boxes", "can",    "tin",       "bag",
                                              "packet", "piece", "pieces", "particles", "cube"};
  return words;
}

// Place nouns → place name.
const std::map<std::string, std::string>& PlaceNouns() {
  static const std::map<std::string, std::string> nouns = {
      {"table", "table"},       {"tabletop", "table"}, {"cupboard", "cupboard"},
      {"cabinet", "cupboard"},  {"shelf", "cupboard"}, {"dustpan", "dustpan"},
      {"pan", "dustpan"},       {"holder", "holder"},  {"chest", "chest"},
      {"surface", "chest_top"},
  };
  return nouns;
}

bool Contains(const std::set<std::string>& set, const std::string& word) {
  return set.count(word) > 0;
}

std::string Join(const std::vector<std::string>& words, size_t begin, size_t end) {
  std::string out;
  for (size_t i = begin; i < end && i < words.size(); ++i) {
    if (!out.empty() && words[i] != ",") out += ' ';
    out += words[i];
  }
  return out;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// ------------------------------------------------------------------------------------------------
// Parser
// ------------------------------------------------------------------------------------------------

struct ParseFailure {
  std::string word;
  std::string message;
};

class Parser {
 public:
  explicit Parser(std::vector<std::string> tokens) : tokens_(std::move(tokens)) {}

  std::vector<ClauseParse> Run() {
    std::vector<ClauseParse> clauses;
    while (true) {
      SkipConnectives();
      if (AtEnd()) break;
      const size_t start = pos_;
      if (At("use") || At("using")) {  // "use the broom to sweep ..."
        Advance();
        ParseNp();
        if (!At("to")) Fail("expected 'to' after 'use ...'");
        Advance();
        if (!IsVerb(Peek())) Fail("expected a verb after 'use ... to'");
      }
      ClauseParse clause;
      if (IsVerb(Peek())) {
        clause.verb = Verbs().at(Peek());
        clause.verb_word = Peek();
        Advance();
      } else if (!clauses.empty() && StartsNp(pos_)) {
        clause.verb = clauses.back().verb;
        clause.verb_word = clauses.back().verb_word;
        clause.elided = true;
      } else {
        FailUnexpected(clauses.empty() ? "an instruction starts with a verb" : "expected a verb");
      }
      ParseClauseBody(clause);
      clause.text = Join(tokens_, start, pos_);
      clauses.push_back(std::move(clause));
    }
    if (clauses.empty()) throw ParseFailure{"", "the instruction has no verb"};
    return clauses;
  }

 private:
  const std::string& Peek(size_t k = 0) const {
    static const std::string kNone;
    return pos_ + k < tokens_.size() ? tokens_[pos_ + k] : kNone;
  }
  bool At(const char* word, size_t k = 0) const { return Peek(k) == word; }
  bool AtEnd() const { return pos_ >= tokens_.size(); }
  void Advance(size_t n = 1) { pos_ += n; }
  static bool IsVerb(const std::string& word) { return Verbs().count(word) > 0; }
  static bool IsDrawerName(const std::string& word) { return DrawerNames().count(word) > 0; }

  [[noreturn]] void Fail(const std::string& message) const {
    const std::string word = AtEnd() ? "" : Peek();
    throw ParseFailure{word, AtEnd() ? message + " at the end of the instruction"
                                     : fmt::format("{} at word {} '{}'", message, pos_ + 1, word)};
  }
  [[noreturn]] void FailUnexpected(const std::string& context) const {
    if (AtEnd()) Fail(context);
    const std::string& w = Peek();
    const bool known = IsVerb(w) || IsDrawerName(w) || ObjectNouns().count(w) ||
                       PlaceNouns().count(w) || Contains(Determiners(), w) ||
                       Contains(Connectives(), w) || Contains(Fillers(), w);
    if (known) Fail(fmt::format("unexpected word ({})", context));
    throw ParseFailure{w, fmt::format("unknown word '{}' (word {})", w, pos_ + 1)};
  }

  void SkipConnectives() {
    while (!AtEnd()) {
      if (Contains(Connectives(), Peek())) {
        Advance();
      } else if (At("after") && At("that", 1)) {
        Advance(2);
      } else {
        break;
      }
    }
  }

  // True when the tokens at `at` start a noun phrase.
  bool StartsNp(size_t at) const {
    const std::string& w = at < tokens_.size() ? tokens_[at] : "";
    if (w.empty()) return false;
    return Contains(Determiners(), w) || w == "it" || w == "them" || w == "they" ||
           ObjectNouns().count(w) || PlaceNouns().count(w) || IsDrawerName(w) ||
           w == "strawberry" || w == "drawer" || w == "drawers" || w == "pieces";
  }

  // Skips "of the chest" / "of the chest of drawers" after a drawer.
  void SkipOfTheChest() {
    if (At("of") && (At("chest", 1) || (At("the", 1) && At("chest", 2)))) {
      Advance(At("the", 1) ? 3 : 2);
      if (At("of") && At("drawers", 1)) Advance(2);
    }
  }

  // At "of": consumes "of [the] chest/drawer(s)" ("the top of the chest", "the surface of the
  // drawer"); false (nothing consumed) otherwise.
  bool TryOfChest() {
    if (!At("of")) return false;
    size_t k = 1;
    if (Peek(k) == "the") ++k;
    const std::string& w = Peek(k);
    if (w == "chest" || w == "drawer" || w == "drawers") {
      Advance(k + 1);
      if (At("of") && At("drawers", 1)) Advance(2);
      return true;
    }
    return false;
  }

  EntityPhrase ParseNp() {
    const size_t start = pos_;
    EntityPhrase np = ParseNpInner();
    np.words = Join(tokens_, start, pos_);
    return np;
  }

  EntityPhrase ParseNpInner() {
    EntityPhrase np;
    if (At("it")) {
      Advance();
      np.kind = EntityPhrase::Kind::kIt;
      return np;
    }
    if (At("them") || At("they")) {
      Advance();
      np.kind = EntityPhrase::Kind::kThem;
      np.plural = true;
      return np;
    }
    // Determiners.
    bool definite = false;
    bool saw_one = false;  // "another one": the noun is the one mentioned before
    while (Contains(Determiners(), Peek())) {
      const std::string w = Peek();
      if (w == "the" || w == "its" || w == "their" || w == "this" || w == "that") {
        definite = true;
      } else if (w == "a" || w == "an" || w == "some") {
        if (np.quantity == EntityPhrase::Quantity::kDefinite && !definite) {
          np.quantity = EntityPhrase::Quantity::kIndefinite;
        }
      } else if (w == "one" || w == "first") {
        saw_one = saw_one || w == "one";
        if (np.quantity == EntityPhrase::Quantity::kDefinite)
          np.quantity = EntityPhrase::Quantity::kIndefinite;
      } else if (w == "other" || w == "another" || w == "second") {
        np.quantity = EntityPhrase::Quantity::kOther;
      } else if (w == "both") {
        np.quantity = EntityPhrase::Quantity::kAll;
        np.count = 2;
        if (At("of", 1)) Advance();
      } else if (w == "all" || w == "each" || w == "every" || w == "these" || w == "those") {
        np.quantity = EntityPhrase::Quantity::kAll;
        if (At("of", 1)) Advance();
      } else if (w == "two" || w == "three" || w == "2" || w == "3") {
        const int n = (w == "two" || w == "2") ? 2 : 3;
        np.quantity = definite ? EntityPhrase::Quantity::kAll : EntityPhrase::Quantity::kCount;
        np.count = n;
      }
      Advance();
    }
    // "the positions of the spam and the sugar": the phrase is the objects themselves.
    if ((At("positions") || At("position") || At("places") || At("locations")) && At("of", 1)) {
      Advance(2);
      return ParseNpInner();
    }
    // Adjectives that describe the current state of a drawer.
    while (At("open") || At("opened") || At("closed") || At("empty")) Advance();

    // Drawers, or "top of the chest".
    if (IsDrawerName(Peek())) {
      if (At("top") && At("of", 1)) {
        Advance();
        if (!TryOfChest()) Fail("expected 'the chest' after 'top of'");
        np.kind = EntityPhrase::Kind::kPlace;
        np.place = "chest_top";
        return np;
      }
      np.kind = EntityPhrase::Kind::kDrawer;
      np.drawers.push_back(DrawerNames().at(Peek()));
      Advance();
      while ((At("and") || At("or") || At(",")) &&
             (IsDrawerName(Peek(1)) || (At("the", 1) && IsDrawerName(Peek(2))))) {
        Advance(At("the", 1) ? 2 : 1);
        np.drawers.push_back(DrawerNames().at(Peek()));
        Advance();
      }
      if (At("drawer") || At("drawers")) {
        np.plural = At("drawers") || np.drawers.size() > 1;
        Advance();
      } else {
        Fail("expected 'drawer' after the drawer's name");
      }
      if (At("handle")) Advance();
      SkipOfTheChest();
      return np;
    }
    if (At("drawer") || At("drawers")) {
      const bool plural = At("drawers");
      Advance();
      if (At("'s") && (At("surface", 1) || At("top", 1))) {
        Advance(2);
        np.kind = EntityPhrase::Kind::kPlace;
        np.place = "chest_top";
        return np;
      }
      np.kind = EntityPhrase::Kind::kDrawer;
      np.plural = plural;
      if (At("handle")) Advance();
      SkipOfTheChest();
      return np;
    }
    if (At("chest")) {
      Advance();
      np.kind = EntityPhrase::Kind::kPlace;
      if ((At("'s") && (At("surface", 1) || At("top", 1)))) {
        Advance(2);
        np.place = "chest_top";
      } else if (At("top") || At("surface")) {
        Advance();
        np.place = "chest_top";
      } else {
        if (At("of") && At("drawers", 1)) Advance(2);
        np.place = "chest";
      }
      return np;
    }
    if (At("surface")) {
      Advance();
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "chest_top";
      TryOfChest();
      return np;
    }
    if (At("dust") && At("pan", 1)) {
      Advance(2);
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "dustpan";
      return np;
    }
    if (At("broom") && (At("holder", 1) || At("stand", 1))) {
      Advance(2);
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "holder";
      return np;
    }
    if (At("table") && At("top", 1)) {
      Advance(2);
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "table";
      return np;
    }
    if (auto it = PlaceNouns().find(Peek()); it != PlaceNouns().end()) {
      Advance();
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = it->second;
      return np;
    }
    if (At("pieces") && At("of", 1)) {  // "the pieces of dirt"
      Advance(2);
      EntityPhrase inner = ParseNpInner();
      inner.quantity = EntityPhrase::Quantity::kAll;
      return inner;
    }
    if (At("strawberry")) {
      Advance();
      if (!At("jello")) Fail("expected 'jello' after 'strawberry'");
    }
    if (auto it = ObjectNouns().find(Peek()); it != ObjectNouns().end()) {
      np.kind = EntityPhrase::Kind::kObject;
      np.noun = it->second.noun;
      np.plural = it->second.plural;
      Advance();
      while (Contains(NounTails(), Peek())) {
        if (Peek() == "boxes" || Peek() == "pieces" || Peek() == "particles") np.plural = true;
        Advance();
      }
      if (np.noun == "dirt") np.quantity = EntityPhrase::Quantity::kAll;
      if (np.plural && np.quantity == EntityPhrase::Quantity::kDefinite) {
        np.quantity = EntityPhrase::Quantity::kAll;
      }
      return np;
    }
    if (saw_one) {  // the grounder takes the noun of the object mentioned last
      np.kind = EntityPhrase::Kind::kObject;
      return np;
    }
    FailUnexpected("expected an object, a drawer or a place");
  }

  void AddRelation(ClauseParse& clause, RelationPhrase::Role role, std::string preposition) {
    RelationPhrase r;
    r.role = role;
    r.preposition = std::move(preposition);
    r.after_object = static_cast<int>(clause.objects.size());
    if (StartsNp(pos_)) {
      r.location = ParseNp();
    } else {
      r.location.kind = EntityPhrase::Kind::kImplicit;
    }
    clause.relations.push_back(std::move(r));
  }

  bool AtClauseEnd() const {
    return AtEnd() || At(",") || At("and") || At("then") || At("before") ||
           (At("after") && At("that", 1));
  }

  void ParseClauseBody(ClauseParse& clause) {
    // Particles before the object: "pick up the rubbish", "pull out the drawer".
    while (At("up") || At("down") || At("out") || At("back")) {
      if (At("out")) clause.direction_out = true;
      if (At("back")) clause.direction_in = true;
      Advance();
    }
    if (StartsNp(pos_)) {
      clause.objects.push_back(ParseNp());
      while ((At("and") || At(",")) && StartsNp(pos_ + 1) && !IsVerb(Peek(1))) {
        Advance();
        clause.objects.push_back(ParseNp());
      }
    }
    while (!AtClauseEnd()) {
      const std::string w = Peek();
      if (w == "as" && At("well", 1)) {
        Advance(2);
      } else if ((w == "that" || w == "which") && (At("is", 1) || At("are", 1) || At("lies", 1) ||
                                                   At("sits", 1) || At("stands", 1))) {
        Advance(2);  // "the block that is in the top drawer": a description follows
      } else if (w == "open" || w == "opened") {
        clause.state = DrawerState::kOpen;
        Advance();
      } else if (w == "closed" || w == "shut") {
        clause.state = DrawerState::kClosed;
        Advance();
      } else if (w == "out") {
        if (At("of", 1) || At("from", 1)) {
          const std::string prep = "out " + Peek(1);
          Advance(2);
          AddRelation(clause, RelationPhrase::Role::kSource, prep);
        } else {
          Advance();
          clause.direction_out = true;
        }
      } else if (w == "from" || w == "off") {
        Advance();
        if (w == "off" && At("of")) Advance();
        AddRelation(clause, RelationPhrase::Role::kSource, w);
      } else if (w == "into" || w == "onto" || w == "to" || w == "towards" || w == "toward") {
        Advance();
        AddRelation(clause, RelationPhrase::Role::kDestination, w);
      } else if (w == "back") {
        Advance();
        clause.direction_in = true;
        if (At("into") || At("in") || At("to") || At("onto") || At("inside")) {
          const std::string prep = "back " + Peek();
          Advance();
          if (At("to")) Advance();  // "back in to"
          AddRelation(clause, RelationPhrase::Role::kDestination, prep);
        }
      } else if (w == "in" || w == "inside" || w == "within") {
        Advance();
        if (At("to")) {  // "in to the drawer"
          Advance();
          AddRelation(clause, RelationPhrase::Role::kDestination, "into");
          continue;
        }
        if (At("of")) Advance();
        if (!StartsNp(pos_)) clause.direction_in = true;
        AddRelation(clause, RelationPhrase::Role::kAmbiguous, w);
      } else if (w == "on" || w == "upon" || w == "at") {
        Advance();
        if (At("top") && At("of", 1)) {
          Advance(2);
          RelationPhrase r;
          r.role = RelationPhrase::Role::kAmbiguous;
          r.preposition = "on top of";
          r.after_object = static_cast<int>(clause.objects.size());
          r.location = ParseNp();
          if (r.location.kind == EntityPhrase::Kind::kPlace && r.location.place == "chest") {
            r.location.place = "chest_top";
          } else if (r.location.kind == EntityPhrase::Kind::kDrawer ||
                     r.location.kind == EntityPhrase::Kind::kIt) {
            r.location = EntityPhrase{};
            r.location.kind = EntityPhrase::Kind::kPlace;
            r.location.place = "chest_top";
          }
          clause.relations.push_back(std::move(r));
          continue;
        }
        if (!StartsNp(pos_)) Fail(fmt::format("expected a place after '{}'", w));
        AddRelation(clause, RelationPhrase::Role::kAmbiguous, w);
      } else if (w == "with" || w == "using") {
        Advance();
        if (clause.verb == VerbClass::kExchange && w == "with") {
          clause.objects.push_back(ParseNp());
        } else {
          EntityPhrase tool = ParseNp();
          if (!(tool.kind == EntityPhrase::Kind::kObject && tool.noun == "broom")) {
            throw ParseFailure{tool.words,
                               fmt::format("'{} {}': only the broom is a tool", w, tool.words)};
          }
        }
      } else if (Contains(Fillers(), w)) {
        Advance();
      } else if (StartsNp(pos_) && clause.objects.empty()) {
        clause.objects.push_back(ParseNp());
      } else {
        FailUnexpected(IsVerb(w) ? "a new verb needs 'and', 'then' or ','" : "unexpected word");
      }
    }
  }

  std::vector<std::string> tokens_;
  size_t pos_ = 0;
};

// ------------------------------------------------------------------------------------------------
// Grounding
// ------------------------------------------------------------------------------------------------

struct GroundFailure {
  PlanStatus status;
  std::string detail;
};

[[noreturn]] void Unparsable(const std::string& detail) {
  throw GroundFailure{PlanStatus::kUnparsable, detail};
}
[[noreturn]] void UnknownObject(const std::string& detail) {
  throw GroundFailure{PlanStatus::kUnknownObject, detail};
}
[[noreturn]] void NoPlan(const std::string& detail) {
  throw GroundFailure{PlanStatus::kNoPlan, detail};
}

bool NounMatches(const std::string& noun, const std::string& body) {
  if (noun == "block") return IsBlock(body);
  if (noun == "strawberry jello") return IsJelloBox(body);
  if (noun == "box") return IsJelloBox(body) || IsGrocery(body);
  if (noun == "broom") return IsBroom(body);
  if (noun == "rubbish") return IsRubbish(body);
  return noun == body;  // spam, sugar
}

// A resolved location phrase.
struct Location {
  std::vector<int> places;   // place indices
  std::vector<int> drawers;  // drawer indices when it names drawers
  bool chest = false;        // "the chest" itself
  bool current = false;      // a bare "out" with nothing to refer to: wherever the object is
};

struct Mention {
  enum class Kind { kObject, kDrawer, kPlace };
  Kind kind = Kind::kObject;
  std::vector<ObjectTerm> terms;
  bool dirt = false;
  bool plural = false;
  std::string noun;
  Location location;  // kDrawer, kPlace
};

// A resolved object phrase.
struct Objects {
  std::vector<ObjectTerm> terms;
  bool dirt = false;
  std::vector<int> drawers;  // when the phrase names drawers (open/close/slide)
  bool is_drawer = false;
};

class Grounder {
 public:
  Grounder(const World& world, const SymbolicState& state) : world_(world), state_(state) {
    for (size_t d = 0; d < world.drawers().size(); ++d)
      goal_.drawer_rank.push_back(kUnmentioned + d);
    for (size_t o = 0; o < world.objects().size(); ++o)
      goal_.object_rank.push_back(kUnmentioned + o);
  }

  Goal Run(const std::vector<ClauseParse>& clauses) {
    for (const ClauseParse& clause : clauses) {
      GoalClause out;
      out.text = clause.text;
      Ground(clause, out.literals);
      clauses_.push_back(std::move(out));
    }
    // "pick up the rubbish and drop it in the dustpan": a take without a place is only a step.
    for (size_t i = 0; i < clauses_.size(); ++i) {
      auto& lits = clauses_[i].literals;
      lits.erase(std::remove_if(lits.begin(), lits.end(),
                                [&](const GoalLiteral& l) {
                                  return l.kind == GoalLiteral::Kind::kHeld &&
                                         MentionedAfter(i, l.term);
                                }),
                 lits.end());
    }
    for (GoalClause& c : clauses_) {
      if (!c.literals.empty()) goal_.clauses.push_back(std::move(c));
    }
    if (goal_.clauses.empty()) Unparsable("the instruction asks for nothing the skills change");
    return std::move(goal_);
  }

 private:
  static constexpr int kUnmentioned = 1000;

  bool MentionedAfter(size_t clause, const ObjectTerm& term) const {
    for (size_t j = clause + 1; j < clauses_.size(); ++j) {
      for (const GoalLiteral& l : clauses_[j].literals) {
        if (l.kind != GoalLiteral::Kind::kDrawerIs &&
            l.kind != GoalLiteral::Kind::kAllDirtInDustpan && l.term == term) {
          return true;
        }
      }
    }
    return false;
  }

  void Rank(int& rank) {
    if (rank >= kUnmentioned) rank = next_rank_++;
  }
  void RankTerm(const ObjectTerm& t) {
    if (t.object >= 0) Rank(goal_.object_rank[t.object]);
    if (t.variable >= 0) Rank(goal_.variable_rank[t.variable]);
  }

  std::vector<int> PlacesOf(const std::string& place) const {
    if (place == "table") return {kPlaceIdTable, kPlaceIdHolder};  // the holder stands on the table
    if (place == "chest_top" || place == "chest") return {kPlaceIdChestTop};
    if (place == "cupboard") return {kPlaceIdCupboard};
    if (place == "dustpan") return {kPlaceIdDustpan};
    if (place == "holder") return {kPlaceIdHolder};
    Unparsable(fmt::format("unknown place '{}'", place));
  }

  const Mention* LastMention(std::initializer_list<Mention::Kind> kinds,
                             bool singular = false) const {
    for (auto it = mentions_.rbegin(); it != mentions_.rend(); ++it) {
      if (std::find(kinds.begin(), kinds.end(), it->kind) == kinds.end()) continue;
      if (singular && it->kind == Mention::Kind::kObject && !it->dirt && it->terms.size() != 1)
        continue;
      return &*it;
    }
    return nullptr;
  }

  int DrawerIndexOrFail(const std::string& name) const {
    const int d = world_.DrawerIndex(name);
    if (d >= 0) return d;
    if (world_.drawers().empty())
      UnknownObject(fmt::format("the scene has no drawers (no {} drawer)", name));
    UnknownObject(
        fmt::format("the scene has no {} drawer (drawers: {})", name, JoinNames(world_.drawers())));
  }

  Location DrawerLocation(const std::vector<int>& drawers) const {
    Location loc;
    loc.drawers = drawers;
    for (int d : drawers) loc.places.push_back(world_.DrawerPlaceIndex(d));
    return loc;
  }

  // "the drawer": the one last mentioned, else the only drawer that is not closed.
  Location TheDrawer(const std::string& words) const {
    if (const Mention* m = LastMention({Mention::Kind::kDrawer})) return m->location;
    std::vector<int> not_closed;
    for (size_t d = 0; d < world_.drawers().size(); ++d) {
      if (state_.drawers[d] != DrawerState::kClosed) not_closed.push_back(static_cast<int>(d));
    }
    if (not_closed.size() == 1) return DrawerLocation(not_closed);
    if (world_.drawers().size() == 1) return DrawerLocation({0});
    if (world_.drawers().empty()) UnknownObject("the scene has no drawers");
    Unparsable(fmt::format("'{}' does not say which drawer (bottom, middle or top)", words));
  }

  Location ResolveLocation(const RelationPhrase& r) const {
    const EntityPhrase& p = r.location;
    switch (p.kind) {
      case EntityPhrase::Kind::kDrawer: {
        if (p.drawers.empty()) return TheDrawer(p.words);
        std::vector<int> ds;
        for (const std::string& name : p.drawers) ds.push_back(DrawerIndexOrFail(name));
        return DrawerLocation(ds);
      }
      case EntityPhrase::Kind::kPlace: {
        Location loc;
        loc.places = PlacesOf(p.place);
        loc.chest = p.place == "chest";
        return loc;
      }
      case EntityPhrase::Kind::kIt:
      case EntityPhrase::Kind::kImplicit: {
        if (const Mention* m = LastMention({Mention::Kind::kDrawer, Mention::Kind::kPlace})) {
          return m->location;
        }
        if (p.kind == EntityPhrase::Kind::kImplicit && r.role == RelationPhrase::Role::kSource) {
          Location loc;
          loc.current = true;
          return loc;
        }
        Unparsable(fmt::format("'{}{}' does not say where: no place was named before",
                               r.preposition, p.kind == EntityPhrase::Kind::kIt ? " it" : ""));
      }
      case EntityPhrase::Kind::kObject:
      case EntityPhrase::Kind::kThem:
        break;
    }
    Unparsable(fmt::format("'{} {}' is not a place", r.preposition, p.words));
  }

  void MentionLocation(const Location& loc) {
    Mention m;
    m.kind = loc.drawers.empty() ? Mention::Kind::kPlace : Mention::Kind::kDrawer;
    m.location = loc;
    for (int d : loc.drawers) Rank(goal_.drawer_rank[d]);
    if (!loc.current) mentions_.push_back(std::move(m));
  }

  bool ObjectAt(int object, const Location& loc) const {
    return std::find(loc.places.begin(), loc.places.end(), state_.places[object]) !=
           loc.places.end();
  }

  // The objects a phrase could be before any description narrows it.
  std::vector<int> RawCandidates(const EntityPhrase& p) const {
    std::vector<int> out;
    if (p.kind == EntityPhrase::Kind::kObject) {
      for (size_t o = 0; o < world_.objects().size(); ++o) {
        if (NounMatches(p.noun, world_.objects()[o])) out.push_back(static_cast<int>(o));
      }
    } else if (p.kind == EntityPhrase::Kind::kIt || p.kind == EntityPhrase::Kind::kThem) {
      if (const Mention* m = LastMention({Mention::Kind::kObject})) {
        for (const ObjectTerm& t : m->terms) {
          if (t.object >= 0) out.push_back(t.object);
          if (t.variable >= 0) {
            for (int o : goal_.variables[t.variable].domain) out.push_back(o);
          }
        }
      }
    }
    return out;
  }

  int NewVariable(const std::string& noun, std::vector<int> domain, std::vector<int> distinct,
                  std::vector<int> excluded) {
    goal_.variables.push_back({noun, std::move(domain), std::move(distinct), std::move(excluded)});
    goal_.variable_rank.push_back(kUnmentioned + static_cast<int>(goal_.variables.size()));
    return static_cast<int>(goal_.variables.size()) - 1;
  }

  // Earlier references to objects of `noun`: fixed objects and variables.
  void EarlierOfNoun(const std::string& noun, std::vector<int>& objects,
                     std::vector<int>& variables) const {
    for (const Mention& m : mentions_) {
      if (m.kind != Mention::Kind::kObject || m.noun != noun) continue;
      for (const ObjectTerm& t : m.terms) {
        if (t.object >= 0 && std::find(objects.begin(), objects.end(), t.object) == objects.end()) {
          objects.push_back(t.object);
        }
        if (t.variable >= 0 &&
            std::find(variables.begin(), variables.end(), t.variable) == variables.end()) {
          variables.push_back(t.variable);
        }
      }
    }
  }

  std::string Candidates(const std::string& noun) const {
    std::vector<std::string> names;
    for (const std::string& o : world_.objects()) names.push_back(o);
    return fmt::format(
        "the scene has no {} (objects: {}{})", noun, JoinNames(names),
        world_.dirt_total() > 0 ? fmt::format(", {} dirt pieces", world_.dirt_total()) : "");
  }

  // "another one": an object phrase without a noun takes the noun mentioned last.
  EntityPhrase WithNoun(const EntityPhrase& p) const {
    if (p.kind != EntityPhrase::Kind::kObject || !p.noun.empty()) return p;
    for (auto it = mentions_.rbegin(); it != mentions_.rend(); ++it) {
      if (it->kind == Mention::Kind::kObject && !it->noun.empty()) {
        EntityPhrase q = p;
        q.noun = it->noun;
        return q;
      }
    }
    Unparsable(fmt::format("'{}': one what?", p.words));
  }

  Objects ResolveObject(const EntityPhrase& phrase, VerbClass verb,
                        const std::vector<Location>& selectors) {
    const EntityPhrase p = WithNoun(phrase);
    Objects out;
    switch (p.kind) {
      case EntityPhrase::Kind::kDrawer: {
        out.is_drawer = true;
        Location loc = p.drawers.empty() ? TheDrawer(p.words) : Location{};
        if (!p.drawers.empty()) {
          for (const std::string& name : p.drawers) loc.drawers.push_back(DrawerIndexOrFail(name));
          loc = DrawerLocation(loc.drawers);
        }
        out.drawers = loc.drawers;
        MentionLocation(loc);
        return out;
      }
      case EntityPhrase::Kind::kPlace: {
        if (verb == VerbClass::kSweep) {  // "sweep the table": the dirt on it
          if (world_.dirt_total() == 0) UnknownObject("the scene has no dirt to sweep");
          Rank(goal_.dirt_rank);
          out.dirt = true;
          return out;
        }
        Unparsable(
            fmt::format("'{}' is a place, not something to {}", p.words, VerbClassName(verb)));
      }
      case EntityPhrase::Kind::kIt: {
        const bool drawer_slot = verb == VerbClass::kOpen || verb == VerbClass::kClose;
        const bool either = verb == VerbClass::kPull || verb == VerbClass::kPush ||
                            verb == VerbClass::kSlide || verb == VerbClass::kLeave;
        const Mention* m = drawer_slot ? LastMention({Mention::Kind::kDrawer})
                           : either
                               ? LastMention({Mention::Kind::kDrawer, Mention::Kind::kObject}, true)
                               : LastMention({Mention::Kind::kObject}, true);
        if (!m) Unparsable(fmt::format("'it' refers to nothing ({} what?)", VerbClassName(verb)));
        if (m->kind == Mention::Kind::kDrawer) {
          out.is_drawer = true;
          out.drawers = m->location.drawers;
          return out;
        }
        out.terms = m->terms;
        out.dirt = m->dirt;
        Mention copy = *m;
        mentions_.push_back(copy);
        return out;
      }
      case EntityPhrase::Kind::kThem: {
        const Mention* last = LastMention({Mention::Kind::kObject});
        if (last && last->plural) {
          out.terms = last->terms;
          out.dirt = last->dirt;
        } else {
          for (const Mention& m : mentions_) {
            if (m.kind != Mention::Kind::kObject) continue;
            out.dirt = out.dirt || m.dirt;
            for (const ObjectTerm& t : m.terms) {
              if (std::find(out.terms.begin(), out.terms.end(), t) == out.terms.end())
                out.terms.push_back(t);
            }
          }
          if (out.terms.size() + (out.dirt ? 1 : 0) < 2)
            Unparsable("'them' refers to fewer than two things");
        }
        Mention m;
        m.kind = Mention::Kind::kObject;
        m.terms = out.terms;
        m.dirt = out.dirt;
        m.plural = true;
        mentions_.push_back(m);
        return out;
      }
      case EntityPhrase::Kind::kImplicit:
        Unparsable("expected an object");
      case EntityPhrase::Kind::kObject:
        break;
    }
    if (p.noun == "dirt") {
      if (world_.dirt_total() == 0) UnknownObject(Candidates("dirt"));
      Rank(goal_.dirt_rank);
      out.dirt = true;
      Mention m;
      m.kind = Mention::Kind::kObject;
      m.dirt = true;
      m.noun = "dirt";
      mentions_.push_back(m);
      return out;
    }
    const std::vector<int> candidates = RawCandidates(p);
    if (candidates.empty())
      UnknownObject(Candidates(p.noun == "strawberry jello" ? "strawberry jello" : p.noun));
    // Descriptions ("the block in the top drawer") narrow the candidates; when none fits, the
    // description may be stale (the goal may hold already), so it is dropped.
    std::vector<int> fitting;
    for (int o : candidates) {
      bool ok = true;
      for (const Location& s : selectors) ok = ok && (s.current || ObjectAt(o, s));
      if (ok) fitting.push_back(o);
    }
    if (fitting.empty()) fitting = candidates;

    using Q = EntityPhrase::Quantity;
    std::vector<ObjectTerm> terms;
    auto need = [&](int n) {
      if (static_cast<int>(candidates.size()) < n) {
        UnknownObject(fmt::format("the instruction names {} {}s; the scene has {}", n, p.noun,
                                  candidates.size()));
      }
      if (static_cast<int>(fitting.size()) < n) fitting = candidates;
    };
    std::vector<int> earlier_objects, earlier_variables;
    EarlierOfNoun(p.noun, earlier_objects, earlier_variables);
    switch (p.quantity) {
      case Q::kDefinite: {
        if (fitting.size() == 1) {
          terms.push_back({fitting[0], -1});
          break;
        }
        // "the block" again: the block mentioned before.
        const Mention* before = nullptr;
        for (auto it = mentions_.rbegin(); it != mentions_.rend(); ++it) {
          if (it->kind == Mention::Kind::kObject && it->noun == p.noun && it->terms.size() == 1) {
            before = &*it;
            break;
          }
        }
        if (before) {
          terms.push_back(before->terms[0]);
          break;
        }
        terms.push_back({-1, NewVariable(p.noun, fitting, {}, {})});
        break;
      }
      case Q::kIndefinite: {
        if (fitting.size() == 1) {
          terms.push_back({fitting[0], -1});
          break;
        }
        std::vector<int> distinct;
        for (int v : earlier_variables) distinct.push_back(v);
        terms.push_back({-1, NewVariable(p.noun, fitting, distinct, {})});
        break;
      }
      case Q::kOther: {
        std::vector<int> remaining;
        for (int o : fitting) {
          if (std::find(earlier_objects.begin(), earlier_objects.end(), o) ==
              earlier_objects.end()) {
            remaining.push_back(o);
          }
        }
        if (remaining.empty()) {
          for (int o : candidates) {
            if (std::find(earlier_objects.begin(), earlier_objects.end(), o) ==
                earlier_objects.end()) {
              remaining.push_back(o);
            }
          }
        }
        if (remaining.empty() ||
            (earlier_objects.empty() && earlier_variables.empty() && candidates.size() < 2)) {
          UnknownObject(fmt::format("'{}': the scene has no other {}", p.words, p.noun));
        }
        if (remaining.size() == 1 && earlier_variables.empty()) {
          terms.push_back({remaining[0], -1});
        } else {
          terms.push_back({-1, NewVariable(p.noun, remaining, earlier_variables, earlier_objects)});
        }
        break;
      }
      case Q::kAll:
      case Q::kCount: {
        const int n = p.count > 0 ? p.count : static_cast<int>(fitting.size());
        need(n);
        if (static_cast<int>(fitting.size()) == n) {
          for (int o : fitting) terms.push_back({o, -1});
        } else {
          std::vector<int> distinct;
          for (int k = 0; k < n; ++k) {
            const int v = NewVariable(p.noun, fitting, distinct, {});
            distinct.push_back(v);
            terms.push_back({-1, v});
          }
        }
        break;
      }
    }
    for (const ObjectTerm& t : terms) RankTerm(t);
    Mention m;
    m.kind = Mention::Kind::kObject;
    m.terms = terms;
    m.noun = p.noun;
    m.plural = p.plural || terms.size() > 1;
    mentions_.push_back(m);
    out.terms = std::move(terms);
    return out;
  }

  static std::vector<int> Intersect(std::vector<int> a, const std::vector<int>& b) {
    a.erase(std::remove_if(a.begin(), a.end(),
                           [&](int x) { return std::find(b.begin(), b.end(), x) == b.end(); }),
            a.end());
    return a;
  }

  GoalLiteral InLiteral(const ObjectTerm& t, std::vector<int> places) const {
    GoalLiteral l;
    l.kind = GoalLiteral::Kind::kObjectIn;
    l.term = t;
    l.places = std::move(places);
    return l;
  }

  void Ground(const ClauseParse& c, std::vector<GoalLiteral>& literals) {
    // Locations are resolved before objects ("from it" refers to what came before), but are
    // mentioned after them, in the order they are written.
    // Which verb the clause really has: pull/push/slide/leave depend on what they act on.
    bool acts_on_drawer = false;
    if (!c.objects.empty()) {
      const EntityPhrase& first = c.objects.front();
      if (first.kind == EntityPhrase::Kind::kDrawer) {
        acts_on_drawer = true;
      } else if (first.kind == EntityPhrase::Kind::kIt) {
        if (c.verb == VerbClass::kOpen || c.verb == VerbClass::kClose) {
          acts_on_drawer = true;
        } else if (c.verb == VerbClass::kPull || c.verb == VerbClass::kPush ||
                   c.verb == VerbClass::kSlide || c.verb == VerbClass::kLeave) {
          const Mention* m = LastMention({Mention::Kind::kDrawer, Mention::Kind::kObject}, true);
          acts_on_drawer = m && m->kind == Mention::Kind::kDrawer;
        }
      }
    }
    VerbClass verb = c.verb;
    if (!acts_on_drawer) {
      if (verb == VerbClass::kPull) verb = VerbClass::kTake;
      if (verb == VerbClass::kPush || verb == VerbClass::kSlide) verb = VerbClass::kMove;
    }

    if (acts_on_drawer || verb == VerbClass::kOpen || verb == VerbClass::kClose) {
      // Only "the chest" matters here ("slide the drawer back into the chest").
      std::vector<Location> locations;
      for (const RelationPhrase& r : c.relations) {
        Location loc;
        loc.chest = r.location.kind == EntityPhrase::Kind::kPlace && r.location.place == "chest";
        locations.push_back(loc);
      }
      GroundDrawerClause(c, verb, locations, literals);
      return;
    }
    std::vector<Location> locations;
    for (const RelationPhrase& r : c.relations) locations.push_back(ResolveLocation(r));

    // Roles of the location phrases: descriptions of the object (selectors), sources, destinations.
    enum class Role { kSelector, kSource, kDestination };
    std::vector<Role> roles(c.relations.size(), Role::kSelector);
    int first_strong = -1;
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (c.relations[i].role == RelationPhrase::Role::kDestination && first_strong < 0) {
        first_strong = static_cast<int>(i);
      }
    }
    std::vector<int> raw;
    for (const EntityPhrase& p : c.objects) {
      for (int o : RawCandidates(WithNoun(p))) raw.push_back(o);
    }
    auto holds_for_some = [&](const Location& loc) {
      for (int o : raw) {
        if (ObjectAt(o, loc)) return true;
      }
      return false;
    };
    int last_ambiguous = -1;
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (c.relations[i].role == RelationPhrase::Role::kAmbiguous)
        last_ambiguous = static_cast<int>(i);
    }
    bool seen_source = false;
    for (size_t i = 0; i < c.relations.size(); ++i) {
      const auto role = c.relations[i].role;
      if (role == RelationPhrase::Role::kSource) {
        roles[i] = Role::kSource;
        seen_source = true;
      } else if (role == RelationPhrase::Role::kDestination) {
        roles[i] = Role::kDestination;
      } else if (verb == VerbClass::kExchange) {
        roles[i] = Role::kSelector;
      } else if (verb == VerbClass::kTake) {
        roles[i] = (seen_source || (first_strong >= 0 && static_cast<int>(i) > first_strong))
                       ? Role::kDestination
                       : Role::kSelector;
      } else if (first_strong >= 0) {
        roles[i] = static_cast<int>(i) > first_strong ? Role::kDestination : Role::kSelector;
      } else if (static_cast<int>(i) == last_ambiguous) {
        roles[i] = Role::kDestination;
      } else {
        roles[i] = holds_for_some(locations[i]) ? Role::kSelector : Role::kDestination;
      }
    }

    // Objects, each with the descriptions that apply to it.
    std::vector<Objects> objects;
    for (size_t k = 0; k < c.objects.size(); ++k) {
      std::vector<Location> selectors;
      for (size_t i = 0; i < c.relations.size(); ++i) {
        if (roles[i] == Role::kDestination) continue;
        if (verb == VerbClass::kExchange && c.relations[i].after_object != static_cast<int>(k) + 1)
          continue;
        selectors.push_back(locations[i]);
      }
      objects.push_back(ResolveObject(c.objects[k], verb, selectors));
      if (objects.back().is_drawer) {
        Unparsable(fmt::format("'{}': a drawer can only be opened or closed", c.text));
      }
    }
    for (size_t i = 0; i < c.relations.size(); ++i) MentionLocation(locations[i]);

    // Destination: the intersection of the destination phrases.
    std::optional<std::vector<int>> destination;
    bool into_chest = false;
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (roles[i] != Role::kDestination) continue;
      const std::string& prep = c.relations[i].preposition;
      if (locations[i].chest && prep != "on" && prep != "onto" && prep != "upon" &&
          prep != "on top of") {
        into_chest = true;
      }
      destination =
          destination ? Intersect(*destination, locations[i].places) : locations[i].places;
    }
    if (into_chest)
      Unparsable(fmt::format("'{}': name the drawer (bottom, middle or top)", c.text));
    if (destination && destination->empty()) {
      Unparsable(fmt::format("'{}': the places named do not overlap", c.text));
    }

    if (verb == VerbClass::kSweep) {
      if (objects.empty()) {
        if (world_.dirt_total() == 0) UnknownObject("the scene has no dirt to sweep");
        Rank(goal_.dirt_rank);
        Objects dirt;
        dirt.dirt = true;
        objects.push_back(dirt);
      }
      if (!destination) destination = PlacesOf("dustpan");
    }

    switch (verb) {
      case VerbClass::kMove:
      case VerbClass::kSweep:
      case VerbClass::kLeave: {
        if (objects.empty()) Unparsable(fmt::format("'{}': {} what?", c.text, c.verb_word));
        if (!destination) Unparsable(fmt::format("'{}' does not say where to", c.text));
        for (const Objects& o : objects) AddPlaceGoal(o, *destination, literals);
        return;
      }
      case VerbClass::kTake: {
        if (objects.empty()) Unparsable(fmt::format("'{}': {} what?", c.text, c.verb_word));
        if (destination) {
          for (const Objects& o : objects) AddPlaceGoal(o, *destination, literals);
          return;
        }
        std::vector<int> sources;
        bool current = false;
        for (size_t i = 0; i < c.relations.size(); ++i) {
          if (roles[i] != Role::kSource) continue;
          current = current || locations[i].current;
          for (int p : locations[i].places) sources.push_back(p);
        }
        if (sources.empty() && !current && c.direction_out) {  // "take the block out"
          if (const Mention* m = LastMention({Mention::Kind::kDrawer, Mention::Kind::kPlace})) {
            sources = m->location.places;
          } else {
            current = true;
          }
        }
        for (const Objects& o : objects) {
          if (o.dirt) Unparsable(fmt::format("'{}': dirt is swept, not taken", c.text));
          for (const ObjectTerm& t : o.terms) {
            GoalLiteral l;
            l.term = t;
            if (!sources.empty() || current) {
              l.kind = GoalLiteral::Kind::kObjectNotIn;
              l.places = sources;
              if (current) {
                if (t.object < 0) Unparsable(fmt::format("'{}': out of where?", c.text));
                l.places.push_back(state_.places[t.object]);
              }
            } else {
              l.kind = GoalLiteral::Kind::kHeld;
            }
            literals.push_back(std::move(l));
          }
        }
        return;
      }
      case VerbClass::kExchange: {
        std::vector<ObjectTerm> terms;
        for (const Objects& o : objects) {
          if (o.dirt) Unparsable(fmt::format("'{}': dirt cannot be exchanged", c.text));
          for (const ObjectTerm& t : o.terms) terms.push_back(t);
        }
        if (terms.size() != 2) {
          Unparsable(fmt::format("'{}': exchange needs exactly two objects, got {}", c.text,
                                 terms.size()));
        }
        for (const ObjectTerm& t : terms) {
          if (t.object < 0) Unparsable(fmt::format("'{}': say which objects to exchange", c.text));
          if (state_.places[t.object] == kPlaceIdUnknown) {
            NoPlan(fmt::format("'{}': where {} is now is not known", c.text,
                               world_.objects()[t.object]));
          }
        }
        literals.push_back(InLiteral(terms[0], {state_.places[terms[1].object]}));
        literals.push_back(InLiteral(terms[1], {state_.places[terms[0].object]}));
        return;
      }
      default:
        break;
    }
    Unparsable(fmt::format("'{}': cannot {} that", c.text, c.verb_word));
  }

  void AddPlaceGoal(const Objects& o, const std::vector<int>& destination,
                    std::vector<GoalLiteral>& literals) {
    if (o.dirt) {
      if (std::find(destination.begin(), destination.end(), kPlaceIdDustpan) == destination.end()) {
        NoPlan("dirt can only be swept into the dustpan");
      }
      GoalLiteral l;
      l.kind = GoalLiteral::Kind::kAllDirtInDustpan;
      literals.push_back(l);
    }
    for (const ObjectTerm& t : o.terms) literals.push_back(InLiteral(t, destination));
  }

  void GroundDrawerClause(const ClauseParse& c, VerbClass verb,
                          const std::vector<Location>& locations,
                          std::vector<GoalLiteral>& literals) {
    if (c.objects.empty()) Unparsable(fmt::format("'{}': {} which drawer?", c.text, c.verb_word));
    std::vector<int> drawers;
    for (const EntityPhrase& p : c.objects) {
      Objects o = ResolveObject(p, verb, {});
      if (!o.is_drawer) Unparsable(fmt::format("'{}': only drawers open and close", c.text));
      for (int d : o.drawers) drawers.push_back(d);
    }
    std::optional<DrawerState> target = c.state;
    if (!target) {
      bool into = false;
      for (size_t i = 0; i < c.relations.size(); ++i) {
        if (c.relations[i].role != RelationPhrase::Role::kSource &&
            (locations[i].chest || c.direction_in))
          into = true;
      }
      switch (verb) {
        case VerbClass::kOpen:
          target = DrawerState::kOpen;
          break;
        case VerbClass::kClose:
          target = DrawerState::kClosed;
          break;
        case VerbClass::kPull:
          target = DrawerState::kOpen;
          break;
        case VerbClass::kPush:
          target = DrawerState::kClosed;
          break;
        case VerbClass::kSlide:
          if (c.direction_out) target = DrawerState::kOpen;
          if (c.direction_in || into) target = DrawerState::kClosed;
          break;
        default:
          break;
      }
      if (!target) {
        Unparsable(
            fmt::format("'{}': say whether the drawer goes out (open) or in (closed)", c.text));
      }
    }
    if ((verb == VerbClass::kOpen && target != DrawerState::kOpen) ||
        (verb == VerbClass::kClose && target != DrawerState::kClosed)) {
      Unparsable(fmt::format("'{}' contradicts itself", c.text));
    }
    for (int d : drawers) {
      GoalLiteral l;
      l.kind = GoalLiteral::Kind::kDrawerIs;
      l.drawer = d;
      l.drawer_state = *target;
      literals.push_back(l);
    }
  }

  const World& world_;
  const SymbolicState& state_;
  Goal goal_;
  std::vector<GoalClause> clauses_;
  std::vector<Mention> mentions_;
  int next_rank_ = 0;
};

}  // namespace

std::vector<std::string> TokenizeInstruction(const std::string& text) {
  std::vector<std::string> tokens;
  std::string word;
  auto flush = [&] {
    if (!word.empty()) tokens.push_back(word);
    word.clear();
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    bool apostrophe = c == '\'';
    size_t width = 1;
    if (c == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
        static_cast<unsigned char>(text[i + 2]) == 0x99) {
      apostrophe = true;  // U+2019
      width = 3;
    }
    if (std::isalnum(c)) {
      word += static_cast<char>(std::tolower(c));
    } else if (apostrophe) {
      const size_t next = i + width;
      const bool possessive =
          !word.empty() && next < text.size() && (text[next] == 's' || text[next] == 'S') &&
          (next + 1 >= text.size() || !std::isalnum(static_cast<unsigned char>(text[next + 1])));
      if (possessive) {
        flush();
        tokens.push_back("'s");
        i = next;  // skip the s
        continue;
      }
      i += width - 1;  // "don't" → "dont"
    } else {
      flush();
      if (c == ',' || c == ';' || c == ':' || c == '.') tokens.push_back(",");
    }
  }
  flush();
  return tokens;
}

const char* VerbClassName(VerbClass verb) {
  switch (verb) {
    case VerbClass::kMove:
      return "move";
    case VerbClass::kTake:
      return "take";
    case VerbClass::kOpen:
      return "open";
    case VerbClass::kClose:
      return "close";
    case VerbClass::kExchange:
      return "exchange";
    case VerbClass::kSweep:
      return "sweep";
    case VerbClass::kLeave:
      return "leave";
    case VerbClass::kPull:
      return "pull";
    case VerbClass::kPush:
      return "push";
    case VerbClass::kSlide:
      return "slide";
  }
  return "?";
}

InstructionParse ParseInstruction(const std::string& text) {
  InstructionParse out;
  try {
    out.clauses = Parser(TokenizeInstruction(text)).Run();
    out.ok = true;
  } catch (const ParseFailure& f) {
    out.word = f.word;
    out.error = f.message;
  }
  return out;
}

GroundedGoal GroundInstruction(const InstructionParse& parse, const World& world,
                               const SymbolicState& state) {
  GroundedGoal out;
  if (!parse.ok) {
    out.status = PlanStatus::kUnparsable;
    out.detail = parse.error;
    return out;
  }
  try {
    out.goal = Grounder(world, state).Run(parse.clauses);
  } catch (const GroundFailure& f) {
    out.status = f.status;
    out.detail = f.detail;
  }
  return out;
}

std::string DescribeGoal(const Goal& goal, const World& world) {
  auto term = [&](const ObjectTerm& t) {
    return t.object >= 0 ? world.objects()[t.object]
                         : fmt::format("?{}{}", goal.variables[t.variable].noun, t.variable);
  };
  auto places = [&](const std::vector<int>& ps) {
    std::vector<std::string> names;
    for (int p : ps) names.push_back(world.places()[p]);
    std::string out;
    for (size_t i = 0; i < names.size(); ++i) out += (i ? "|" : "") + names[i];
    return out;
  };
  std::string out;
  for (size_t i = 0; i < goal.clauses.size(); ++i) {
    if (i) out += " then ";
    out += "[";
    const auto& lits = goal.clauses[i].literals;
    for (size_t k = 0; k < lits.size(); ++k) {
      if (k) out += ", ";
      const GoalLiteral& l = lits[k];
      switch (l.kind) {
        case GoalLiteral::Kind::kObjectIn:
          out += term(l.term) + " in " + places(l.places);
          break;
        case GoalLiteral::Kind::kObjectNotIn:
          out += term(l.term) + " not in " + places(l.places);
          break;
        case GoalLiteral::Kind::kDrawerIs:
          out += fmt::format("drawer {} {}", world.drawers()[l.drawer],
                             DrawerStateName(l.drawer_state));
          break;
        case GoalLiteral::Kind::kAllDirtInDustpan:
          out += "all dirt in dustpan";
          break;
        case GoalLiteral::Kind::kHeld:
          out += term(l.term) + " held";
          break;
      }
    }
    out += "]";
  }
  return out;
}

}  // namespace decobench::deco
