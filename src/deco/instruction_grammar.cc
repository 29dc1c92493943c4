// The instruction grammar: tokenizing, input checks and a recursive-descent parser into clauses
// (docs/planner.md). Content words (verbs, object and place nouns, drawer names, fillers) come
// from the Lexicon; the function words the grammar's rules test for are listed here.
#include <decobench/deco/instruction_parser.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

namespace decobench::deco {
namespace {

// Function words the rules below test for; an instruction word that is none of these and that
// the lexicon cannot place is an unknown word.
const std::set<std::string>& FunctionWords() {
  static const std::set<std::string> words = {
      "the",        "a",       "an",      "one",       "ones",      "both",     "all",
      "two",        "three",   "each",    "every",     "another",   "its",      "their",
      "this",       "that",    "these",   "those",     "some",      "other",    "second",
      "first",      "2",       "3",       "remaining", "rest",      "same",     "it",
      "them",       "they",    "of",      "in",        "into",      "inside",   "within",
      "onto",       "on",      "upon",    "at",        "to",        "towards",  "toward",
      "from",       "off",     "out",     "back",      "with",      "using",    "use",
      "as",         "which",   "is",      "are",       "be",        "lies",     "sits",
      "stands",     "open",    "opened",  "closed",    "shut",      "empty",    "drawer",
      "drawers",    "handle",  "'s",      "pieces",    "positions", "position", "places",
      "locations",  "spots",   "between", "next",      "beside",    "besides",  "alongside",
      "near",       "there",   "here",    "after",     "before",    "once",     "when",
      "by",         "you",     "could",   "can",       "would",     "will",     "mind",
      "i",          "id",      "like",    "want",      "need",      "make",     "sure",
      "no",         "dont",    "do",      "not",       "without",   "should",   "must",
      "needs",      "has",     "have",    "for",       "me",        "way",      "time",
      "stays",      "stay",    "remain",  "remains",   "left",      "done",     "finished",
      "strawberry", "whole",   "entire",  "if",        "possible",  "thanks",   "thank",
      "leaving",    "keeping", "top",     "lets",      "let",       "us",       "go",
      "goes",       "belongs", "belong",  "am",        "were",      "was",      "so",
      "instead",    "except",  "apart",   "third",     "where",     "starting", "beginning",
      "rid"};
  // The constructions' words: "respectively", repetition ("twice", "three times", "repeat"),
  // exclusion ("other than", "excluding"), "its own drawer", "a single drawer".
  static const std::set<std::string> all = [] {
    std::set<std::string> w = words;
    w.insert({"respectively", "own", "twice", "thrice", "times", "repeat", "more", "excluding",
              "than", "single"});
    return w;
  }();
  return all;
}

struct ParseFailure {
  PlanStatus status = PlanStatus::kUnparsable;
  std::string word;
  std::string message;
  std::vector<std::string> nearest;
};

std::string Join(const std::vector<std::string>& words, size_t begin, size_t end) {
  std::string out;
  for (size_t i = begin; i < end && i < words.size(); ++i) {
    if (!out.empty() && words[i] != ",") out += ' ';
    out += words[i];
  }
  return out;
}

std::vector<int> Range(size_t begin, size_t end) {
  std::vector<int> out;
  for (size_t i = begin; i < end; ++i) out.push_back(static_cast<int>(i));
  return out;
}

bool IsModal(const std::string& w) {
  return w == "should" || w == "must" || w == "can" || w == "will" || w == "could" ||
         w == "would" || w == "needs" || w == "need" || w == "has" || w == "have";
}
bool IsCopula(const std::string& w) {
  return w == "is" || w == "are" || w == "be" || w == "stays" || w == "stay" || w == "remain" ||
         w == "remains" || w == "am" || w == "was" || w == "were";
}

class Parser {
 public:
  Parser(std::vector<std::string> tokens, const Lexicon& lexicon)
      : tokens_(std::move(tokens)), lex_(lexicon) {}

  std::vector<ClauseParse> Run() {
    std::vector<ClauseParse> clauses;
    bool after_next = false;
    while (true) {
      after_next = SkipConnectives(clauses) || after_next;
      if (AtEnd()) break;
      const size_t start = pos_;
      SkipPoliteness();
      bool negated = SkipNegation();
      if (At("use") || At("using")) {  // "use the broom to sweep ..."
        Advance();
        ParseNp();
        if (!At("to")) Fail("expected 'to' after 'use ...'");
        Advance();
        if (!IsVerbAt(pos_)) Fail("expected a verb after 'use ... to'");
      }
      ClauseParse clause;
      if (RepeatClause(clause)) {  // "do it again", "repeat that"
        if (negated) Fail("'not' before a repetition");
        clause.text = Join(tokens_, start, pos_);
        clauses.push_back(std::move(clause));
        continue;
      }
      if (IsVerbAt(pos_)) {
        TakeVerb(clause);
      } else if (StartsNp(pos_)) {
        // A subject first: "the block goes in the top drawer", "all drawers are closed", or an
        // elided verb: "..., then the sugar".
        ParseSubjectClause(clause, clauses);
      } else {
        FailUnexpected(clauses.empty() ? "an instruction starts with a verb" : "expected a verb");
      }
      if (negated) Negate(clause);
      if (Apposition(clause, clauses)) continue;
      clause.after_next = after_next && !clauses.empty();
      after_next = false;
      ParseClauseBody(clause);
      clause.text = Join(tokens_, start, pos_);
      clauses.push_back(std::move(clause));
    }
    if (clauses.empty())
      throw ParseFailure{PlanStatus::kUnparsable, "", "the instruction has no verb"};
    ShareLocations(clauses);
    return clauses;
  }

 private:
  const std::string& Peek(size_t k = 0) const {
    static const std::string kNone;
    return pos_ + k < tokens_.size() ? tokens_[pos_ + k] : kNone;
  }
  const std::string& At_(size_t at) const {
    static const std::string kNone;
    return at < tokens_.size() ? tokens_[at] : kNone;
  }
  bool At(const char* word, size_t k = 0) const { return Peek(k) == word; }
  bool AtEnd() const { return pos_ >= tokens_.size(); }
  void Advance(size_t n = 1) { pos_ += n; }

  // ---- word classes -----------------------------------------------------------------------

  // A verb concept → its class.
  static VerbClass ClassOf(const std::string& concept_name) {
    static const std::map<std::string, VerbClass> classes = {
        {"move", VerbClass::kMove},         {"take", VerbClass::kTake},
        {"open", VerbClass::kOpen},         {"close", VerbClass::kClose},
        {"exchange", VerbClass::kExchange}, {"sweep", VerbClass::kSweep},
        {"leave", VerbClass::kLeave},       {"pull", VerbClass::kPull},
        {"push", VerbClass::kPush},         {"slide", VerbClass::kSlide},
        {"empty", VerbClass::kEmpty},       {"replace", VerbClass::kReplace}};
    auto it = classes.find(concept_name);
    if (it == classes.end()) {
      throw ParseFailure{PlanStatus::kUnparsable, concept_name,
                         fmt::format("the lexicon's verb concept '{}' has no verb class in the "
                                     "grammar",
                                     concept_name)};
    }
    return it->second;
  }

  // Words the lexicon lists as nouns, places or drawer names (not verbs through WordNet).
  bool IsListedNonVerb(const std::string& w) const {
    if (lex_.IsApartWord(w)) return true;
    if (lex_.Verb(w) && lex_.Verb(w)->via.rfind("WordNet", 0) != 0) return false;
    return lex_.Object(w) || lex_.Place(w) || lex_.DrawerName(w) || lex_.IsFiller(w) ||
           lex_.IsConnective(w) || FunctionWords().count(w) || lex_.IsNounTail(w) || w == ",";
  }

  // The verb at `at` ("pick", "stores", "end up"), with how many tokens it spans.
  std::optional<std::pair<Placement, int>> VerbAt(size_t at) const {
    const std::string& w = At_(at);
    if (w.empty() || w == ",") return std::nullopt;
    if (at + 1 < tokens_.size()) {
      if (auto two = lex_.Verb(w + " " + At_(at + 1))) return std::make_pair(*two, 2);
    }
    if (w == "open" || w == "empty" || w == "shut") return std::make_pair(*lex_.Verb(w), 1);
    if (FunctionWords().count(w) && !lex_.Verb(w)) return std::nullopt;
    if (auto v = lex_.Verb(w)) {
      if (v->via.rfind("WordNet", 0) == 0 && IsListedNonVerb(w)) return std::nullopt;
      return std::make_pair(*v, 1);
    }
    return std::nullopt;
  }
  bool IsVerbAt(size_t at) const {
    const std::string& w = At_(at);
    if (lex_.IsApartWord(w)) return false;
    // Function words that are also verbs in other uses stay function words here.
    if (w == "leaving" || w == "keeping" || w == "go" || w == "goes" || w == "belong" ||
        w == "belongs" || w == "shut") {
      return VerbAt(at).has_value();
    }
    if (FunctionWords().count(w) && w != "open" && w != "empty") return false;
    if (lex_.Object(w) || lex_.Place(w) || lex_.DrawerName(w)) {
      // A listed verb wins at a verb position ("set", "stand", "brush"), a listed noun otherwise.
      auto v = lex_.Verb(w);
      return v && v->via.rfind("WordNet", 0) != 0;
    }
    return VerbAt(at).has_value();
  }
  void TakeVerb(ClauseParse& clause) {
    auto v = VerbAt(pos_);
    clause.verb = ClassOf(v->first.concept_name);
    clause.verb_word = Join(tokens_, pos_, pos_ + v->second);
    clause.verb_tokens = Range(pos_, pos_ + v->second);
    Advance(v->second);
  }

  std::optional<std::string> DrawerNameAt(size_t at) const {
    const std::string& w = At_(at);
    if (w.empty() || w == "open" || w == "empty") return std::nullopt;
    if (auto d = lex_.DrawerName(w)) return d->concept_name;
    return std::nullopt;
  }
  std::optional<Placement> ObjectAt(size_t at) const {
    const std::string& w = At_(at);
    if (w.empty() || w == "," || FunctionWords().count(w) || lex_.IsFiller(w) ||
        lex_.IsConnective(w) || lex_.DrawerName(w) || lex_.IsApartWord(w))
      return std::nullopt;
    if (auto v = lex_.Verb(w);
        v && v->via.rfind("WordNet", 0) != 0 && !lex_.Object(w) && !lex_.Place(w))
      return std::nullopt;
    auto object = lex_.Object(w);
    auto place = lex_.Place(w);
    if (object && place) {  // both through WordNet: the seed match wins, else the object
      if (place->via == "seed" || place->via.rfind("inflection", 0) == 0) return std::nullopt;
    }
    return object;
  }
  std::optional<std::string> PlaceAt(size_t at) const {
    const std::string& w = At_(at);
    if (w.empty() || w == "," || FunctionWords().count(w) || lex_.IsFiller(w) ||
        lex_.IsApartWord(w))
      return std::nullopt;
    if (auto p = lex_.Place(w)) {
      if (auto o = lex_.Object(w); o && (o->via == "seed" || o->via.rfind("inflection", 0) == 0))
        return std::nullopt;
      return p->concept_name;
    }
    return std::nullopt;
  }

  // ---- failures ---------------------------------------------------------------------------

  [[noreturn]] void Fail(const std::string& message) const {
    const std::string word = AtEnd() ? "" : Peek();
    throw ParseFailure{PlanStatus::kUnparsable, word,
                       AtEnd() ? message + " at the end of the instruction"
                               : fmt::format("{} at word {} '{}'", message, pos_ + 1, word)};
  }
  bool IsKnownWord(const std::string& w) const {
    return IsListedNonVerb(w) || lex_.Verb(w) || lex_.Object(w) || lex_.Place(w) ||
           lex_.DrawerName(w);
  }
  [[noreturn]] void FailUnexpected(const std::string& context) const {
    if (AtEnd()) Fail(context);
    const std::string& w = Peek();
    if (IsKnownWord(w)) Fail(fmt::format("unexpected word ({})", context));
    ParseFailure f;
    f.status = PlanStatus::kUnknownWord;
    f.word = w;
    f.nearest = lex_.Nearest(w, FunctionWords());
    std::string note = lex_.WordNetNote(w);
    f.message = fmt::format("unknown word '{}' (word {}); nearest known words: {}{}", w, pos_ + 1,
                            fmt::join(f.nearest, ", "), note.empty() ? "" : "; " + note);
    throw f;
  }

  // ---- clause boundaries ------------------------------------------------------------------

  // Skips connectives; true when one of them puts the next clause before the previous one
  // ("A after B", "A once B").
  bool SkipConnectives(std::vector<ClauseParse>& clauses) {
    bool after = false;
    while (!AtEnd()) {
      if (At("after") && At("that", 1)) {
        Advance(2);
      } else if ((At("after") || At("once") || At("when")) && IsDonePhrase(1)) {
        SkipDonePhrase();
      } else if (At("after") || At("once") || At("when")) {
        Advance();
        after = true;
      } else if (At("by") || At("before")) {
        Advance();
      } else if ((At("one") && At("after", 1) && At("the", 2) && At("other", 3)) ||
                 (At("one") && At("at", 1) && At("a", 2) && At("time", 3))) {
        Advance(4);  // "..., one after the other, ...": about the clause before
        if (!clauses.empty()) clauses.back().one_by_one = true;
      } else if (At("one") && At("by", 1) && At("one", 2)) {
        Advance(3);
        if (!clauses.empty()) clauses.back().one_by_one = true;
      } else if (At("first") && !clauses.empty() && (Peek(1).empty() || Peek(1) == ",")) {
        Advance();  // "..., but get rid of the rubbish first": before the clause before it
        clauses.back().after_next = clauses.size() > 1;
      } else if (At(",") || lex_.IsConnective(Peek())) {
        Advance();
      } else {
        break;
      }
    }
    return after;
  }
  // "(when) you are done", "(once) finished", "(after) that".
  bool IsDonePhrase(size_t k) const {
    if (Peek(k) == "done" || Peek(k) == "finished") return true;
    return Peek(k) == "you" && (Peek(k + 1) == "are" || Peek(k + 1) == "re") &&
           (Peek(k + 2) == "done" || Peek(k + 2) == "finished");
  }
  void SkipDonePhrase() {
    Advance();
    if (At("done") || At("finished")) {
      Advance();
      return;
    }
    Advance(3);
  }

  // "could you (please)", "please", "i'd like (you) to", "i want you to", "make sure (that)",
  // "let's".
  void SkipPoliteness() {
    while (!AtEnd()) {
      if ((At("could") || At("can") || At("would") || At("will")) && At("you", 1)) {
        Advance(2);
        if (At("mind")) Advance();  // "would you mind putting ..."
      } else if (At("please") || At("kindly") || At("just") || At("now") || At("only") ||
                 At("simply")) {
        Advance();
      } else if ((At("i") || At("id")) &&
                 (At("like", 1) || At("want", 1) || At("need", 1) || At("would", 1))) {
        Advance(2);
        if (At("like")) Advance();
        if (At("you")) Advance();
        if (At("to")) Advance();
        wanted_ = true;
      } else if (At("make") && At("sure", 1)) {
        Advance(2);
        if (At("that") || At("to")) Advance();
        wanted_ = true;
      } else if ((At("lets")) || (At("let") && At("us", 1))) {
        Advance(At("lets") ? 1 : 2);
      } else if (At("try") && At("to", 1)) {
        Advance(2);
      } else {
        break;
      }
    }
  }
  // "don't", "do not", "no need to", "without": true when the clause is negated.
  bool SkipNegation() {
    if (At("dont") || (At("do") && At("not", 1))) {
      Advance(At("dont") ? 1 : 2);
      return true;
    }
    if (At("no") && At("need", 1) && At("to", 2)) {
      Advance(3);
      return true;
    }
    if (At("without") && IsVerbAt(pos_ + 1)) {
      Advance();
      return true;
    }
    return false;
  }
  // "don't close it": leave it open; "don't open it": leave it closed.
  void Negate(ClauseParse& clause) const {
    if (clause.verb == VerbClass::kClose || clause.verb == VerbClass::kPush) {
      clause.verb = VerbClass::kLeave;
      clause.state = DrawerState::kOpen;
    } else if (clause.verb == VerbClass::kOpen || clause.verb == VerbClass::kPull) {
      clause.verb = VerbClass::kLeave;
      clause.state = DrawerState::kClosed;
    } else {
      throw ParseFailure{
          PlanStatus::kUnparsable, clause.verb_word,
          fmt::format("'not {}': only 'do not open/close' can be planned", clause.verb_word)};
    }
  }

  // "twice", "thrice", "two/three times", "once more" at `at`: how often in all (0: none), with
  // how many words it spans. A bare "once" is one time (the default).
  std::pair<int, int> RepetitionAt(size_t at) const {
    const std::string& w = At_(at);
    if (w == "twice") return {2, 1};
    if (w == "thrice") return {3, 1};
    if ((w == "two" || w == "2" || w == "three" || w == "3") && At_(at + 1) == "times")
      return {w == "two" || w == "2" ? 2 : 3, 2};
    if (w == "once" && At_(at + 1) == "more") return {2, 2};
    if (w == "once" && (At_(at + 1).empty() || At_(at + 1) == "," || At_(at + 1) == "and" ||
                        At_(at + 1) == "then"))
      return {1, 1};
    return {0, 0};
  }

  // "do it again", "do that twice", "do the same again", "repeat (that)": a clause that repeats
  // what came before. True (and `clause` filled) when one starts here.
  bool RepeatClause(ClauseParse& clause) {
    const size_t start = pos_;
    size_t k = 0;
    if (auto [n, span] = RepetitionAt(pos_); n > 1) {
      clause.repeat = n;  // "open the drawer and shut it, two times"
      k = span;
    } else if (At("do")) {
      k = 1;
      if (At("it", 1) || At("that", 1) || At("this", 1) || At("so", 1) || At("everything", 1)) {
        k = 2;
      } else if (At("the", 1) && At("same", 2)) {
        k = At("thing", 3) ? 4 : 3;
      } else {
        return false;
      }
      if (At("all", k)) ++k;  // "do it all again"
      if (At("again", k)) {
        clause.repeat = 2;
        ++k;
      } else if (auto [n, span] = RepetitionAt(pos_ + k); n > 0) {
        clause.repeat = n;  // "do that twice": two times in all
        k += span;
      } else {
        return false;
      }
    } else if (At("repeat")) {
      k = 1;
      if (At("it", 1) || At("that", 1) || At("this", 1) || At("everything", 1)) {
        k = 2;
      } else if (At("the", 1) && At("same", 2)) {
        k = 3;
      } else if (At("all", 1) && At("that", 2)) {
        k = 3;
      }
      if (At("again", k)) ++k;
      if (auto [n, span] = RepetitionAt(pos_ + k); n > 1) {
        // "repeat it twice": two more times or two in all? The planner does not guess.
        pos_ += k;
        Fail("'repeat ... " + Join(tokens_, pos_, pos_ + span) +
             "' does not say how often in all; say 'do it again' or '... twice'");
      }
      clause.repeat = 2;
    } else {
      return false;
    }
    Advance(k);
    if (!AtClauseEnd()) Fail("expected the end of the clause after the repetition");
    clause.repeat_previous = true;
    clause.verb_word = Join(tokens_, start, pos_);
    clause.repeat_tokens = Range(start, pos_);
    return true;
  }

  // An exclusion after a clause's objects and places at `at`: ", not the sugar", "but (not) the
  // red one", "and not ...", "except (for)", "apart from", "other than", "excluding". The
  // position of the excluded phrase and of the marker's first word; {0, 0} when none.
  std::pair<size_t, size_t> ExclusionAt(size_t at) const {
    size_t k = at;
    if (At_(k) == ",") ++k;
    const size_t marker = k;
    size_t np = 0;
    if (At_(k) == "except") {
      np = At_(k + 1) == "for" ? k + 2 : k + 1;
    } else if ((At_(k) == "apart" && At_(k + 1) == "from") ||
               (At_(k) == "other" && At_(k + 1) == "than")) {
      np = k + 2;
    } else if (At_(k) == "excluding") {
      np = k + 1;
    } else if ((At_(k) == "but" || At_(k) == "and") && At_(k + 1) == "not") {
      np = k + 2;
    } else if (At_(k) == "not" && k > at) {
      np = k + 1;
    } else if (At_(k) == "but" && NamesObjectAt(k + 1)) {
      np = k + 1;  // "but the sugar": a clause would need its own verb
    }
    if (np == 0 || !StartsNp(np) || IsVerbAt(np)) return {0, 0};
    return {np, marker};
  }
  // Whether the words at `k` are a short object phrase ("the red one", "the sugar") that ends the
  // clause: "but the other one in the bottom drawer" is a clause of its own.
  bool NamesObjectAt(size_t k) const {
    while (At_(k) == "the" || At_(k) == "that" || At_(k) == "those" || At_(k) == "these") ++k;
    bool named = false;
    while (!DrawerNameAt(k) && (ObjectAt(k).has_value() || lex_.Attribute(At_(k)).has_value() ||
                                At_(k) == "one" || At_(k) == "ones" || lex_.IsNounTail(At_(k)))) {
      named = named || ObjectAt(k).has_value() || At_(k) == "one" || At_(k) == "ones";
      ++k;
    }
    const std::string& next = At_(k);
    return named && (next.empty() || next == "," || next == "then" || next == "and");
  }

  // Appends a parsed phrase to `into`, with the phrases coordinated in it ("the red and the blue
  // block": two phrases).
  static void PushPhrase(std::vector<EntityPhrase>& into, EntityPhrase np) {
    std::vector<EntityPhrase> more = std::move(np.coordinated);
    np.coordinated.clear();
    into.push_back(std::move(np));
    for (EntityPhrase& m : more) into.push_back(std::move(m));
  }
  // A phrase that must name one thing (a place, a tool): coordinated objects are refused.
  EntityPhrase Single(EntityPhrase np) const {
    if (!np.coordinated.empty()) {
      throw ParseFailure{PlanStatus::kUnparsable, np.words,
                         fmt::format("'{}' names several objects where one place or tool is "
                                     "expected",
                                     np.words)};
    }
    return np;
  }

  // A clause that starts with a noun phrase: its verb follows the subject ("the block goes in
  // the top drawer", "the drawers should be closed") or is the previous clause's.
  void ParseSubjectClause(ClauseParse& clause, const std::vector<ClauseParse>& before) {
    ClauseParse subject;
    ParseObjectsAndRelations(subject, /*stop_at_verb=*/true);
    SkipPoliteness();
    size_t modal = 0;
    while (IsModal(Peek(modal)) || Peek(modal) == "to") ++modal;
    const bool copula = IsCopula(Peek(modal));
    if (copula || (IsVerbAt(pos_ + modal) && (modal > 0 || !At_(pos_ + modal).empty()))) {
      if (copula || IsVerbAt(pos_ + modal)) {
        Advance(modal);
        if (copula) {
          while (IsCopula(Peek())) Advance();
          clause.verb = VerbClass::kLeave;
          clause.verb_word = "be";
        } else {
          TakeVerb(clause);
          if (At("up") || At("back")) Advance();
        }
        clause.objects = std::move(subject.objects);
        clause.relations = std::move(subject.relations);
        clause.state = subject.state;
        clause.state_tokens = subject.state_tokens;
        return;
      }
    }
    if (before.empty()) {
      // "I want the cube inside the bottom drawer": the state asked for, as with "be".
      if (wanted_ && AtClauseEnd() && !subject.relations.empty()) {
        clause.verb = VerbClass::kLeave;
        clause.verb_word = "be";
        clause.objects = std::move(subject.objects);
        clause.relations = std::move(subject.relations);
        clause.state = subject.state;
        clause.state_tokens = subject.state_tokens;
        return;
      }
      FailUnexpected("an instruction starts with a verb");
    }
    // The verb carried over is the last one that can take what the clause names: "put one block
    // in the bottom drawer, closing it afterwards, and the other one in the middle drawer" puts.
    const ClauseParse* source = &before.back();
    if (NeedsObjectVerb(subject)) {
      for (auto it = before.rbegin(); it != before.rend(); ++it) {
        if (!IsDrawerOnly(*it)) {
          source = &*it;
          break;
        }
      }
    }
    clause.verb = source->verb;
    clause.verb_word = source->verb_word;
    clause.elided = true;
    clause.objects = std::move(subject.objects);
    clause.relations = std::move(subject.relations);
    clause.state = subject.state;
    clause.state_tokens = subject.state_tokens;
    clause.direction_out = subject.direction_out;
    clause.direction_in = subject.direction_in;
  }

  // A clause that only opens or closes drawers ("close it", "shut the top drawer").
  static bool IsDrawerOnly(const ClauseParse& c) {
    if (c.verb == VerbClass::kOpen || c.verb == VerbClass::kClose) return true;
    const bool drawer_objects =
        !c.objects.empty() &&
        std::all_of(c.objects.begin(), c.objects.end(),
                    [](const EntityPhrase& p) { return p.kind == EntityPhrase::Kind::kDrawer; });
    return drawer_objects && c.relations.empty();
  }
  // Whether an elided clause's words need a verb that moves objects: an object noun, or a
  // place to put or take something ("and the other one in the middle drawer").
  static bool NeedsObjectVerb(const ClauseParse& subject) {
    for (const EntityPhrase& p : subject.objects) {
      if (p.kind == EntityPhrase::Kind::kObject && !p.noun.empty()) return true;
    }
    for (const RelationPhrase& r : subject.relations) {
      const bool chest =
          r.location.kind == EntityPhrase::Kind::kPlace && r.location.place == "chest";
      if (!chest && r.location.kind != EntityPhrase::Kind::kImplicit) return true;
    }
    return false;
  }

  // "..., put it in another drawer, the top one": a drawer phrase alone names the drawer the
  // clause before left open; it is merged into that clause. True when merged.
  bool Apposition(ClauseParse& clause, std::vector<ClauseParse>& clauses) {
    if (!clause.elided || clauses.empty() || clause.objects.size() != 1 ||
        !clause.relations.empty() || clause.objects[0].kind != EntityPhrase::Kind::kDrawer ||
        clause.objects[0].drawers.empty() || !AtClauseEnd()) {
      return false;
    }
    for (RelationPhrase& r : clauses.back().relations) {
      if (r.location.kind == EntityPhrase::Kind::kDrawer && r.location.drawers.empty()) {
        r.location.drawers = clause.objects[0].drawers;
        r.location.quantity = EntityPhrase::Quantity::kDefinite;
        for (int t : clause.objects[0].tokens) r.location.tokens.push_back(t);
        return true;
      }
    }
    return false;
  }

  // An elided clause without places takes the previous clause's ("take the sugar out of the
  // cupboard, then the spam"); a clause without places followed by an elided one that has them
  // takes those ("put the spam and then the sugar in the cupboard").
  static void ShareLocations(std::vector<ClauseParse>& clauses) {
    for (size_t i = clauses.size(); i-- > 1;) {
      if (clauses[i - 1].shares_next_objects) clauses[i - 1].objects = clauses[i].objects;
    }
    for (size_t i = 1; i < clauses.size(); ++i) {
      ClauseParse& c = clauses[i];
      ClauseParse& prev = clauses[i - 1];
      if (!c.elided) continue;
      if (c.relations.empty() && !prev.relations.empty()) {
        for (RelationPhrase r : prev.relations) {
          if (r.role == RelationPhrase::Role::kAmbiguous &&
              r.location.kind == EntityPhrase::Kind::kDrawer && prev.verb == VerbClass::kTake)
            continue;  // a description of the earlier object
          r.after_object = static_cast<int>(c.objects.size());
          c.relations.push_back(r);
        }
        c.direction_out = c.direction_out || prev.direction_out;
      } else if (prev.relations.empty() && !c.relations.empty() && !prev.direction_out) {
        for (RelationPhrase r : c.relations) {
          r.after_object = static_cast<int>(prev.objects.size());
          prev.relations.push_back(r);
        }
      }
    }
  }

  // "one after the other", "one at a time", "one by one" at `at`.
  bool OneByOneAt(size_t at) const {
    if (At_(at) != "one") return false;
    return (At_(at + 1) == "after" && At_(at + 2) == "the" && At_(at + 3) == "other") ||
           (At_(at + 1) == "at" && At_(at + 2) == "a" && At_(at + 3) == "time") ||
           (At_(at + 1) == "by" && At_(at + 2) == "one");
  }

  // True when the tokens at `at` start a noun phrase.
  bool StartsNp(size_t at) const {
    const std::string& w = At_(at);
    if (w.empty() || w == ",") return false;
    if (RepetitionAt(at).first > 1) return false;  // "two times" is not two of something
    static const std::set<std::string> starts = {
        "the",   "a",      "an",      "one",        "both",   "all",     "two",    "three",
        "each",  "every",  "another", "its",        "their",  "this",    "that",   "these",
        "those", "some",   "other",   "second",     "first",  "2",       "3",      "remaining",
        "it",    "them",   "they",    "strawberry", "drawer", "drawers", "pieces", "same",
        "whole", "entire", "empty",   "open",       "single"};
    if (lex_.IsApartWord(w)) return true;
    if (starts.count(w)) {
      if ((w == "empty" || w == "open") && !(DrawerNameAt(at + 1) || At_(at + 1) == "drawer"))
        return false;
      return true;
    }
    return ObjectAt(at).has_value() || PlaceAt(at).has_value() || DrawerNameAt(at).has_value() ||
           (lex_.Attribute(w).has_value() && ObjectAt(at + 1).has_value());
  }

  // Skips "of the chest" / "of the chest of drawers" after a drawer.
  void SkipOfTheChest() {
    if (At("of") && (At("chest", 1) || (At("the", 1) && At("chest", 2)))) {
      Advance(At("the", 1) ? 3 : 2);
      if (At("of") && At("drawers", 1)) Advance(2);
    }
  }

  // At "of": consumes "of [the] chest/drawer(s)"; false (nothing consumed) otherwise.
  bool TryOfChest() {
    if (!At("of")) return false;
    size_t k = 1;
    if (Peek(k) == "the") ++k;
    const std::string& w = Peek(k);
    if (w == "chest" || w == "drawer" || w == "drawers" || PlaceAt(pos_ + k) == "chest") {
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
    np.tokens = Range(start, pos_);
    // The words of an exclusion ("except the sugar") are its own phrase's, used on their own.
    for (const EntityPhrase& x : np.excluded) {
      np.tokens.erase(std::remove_if(np.tokens.begin(), np.tokens.end(),
                                     [&](int t) {
                                       return std::find(x.tokens.begin(), x.tokens.end(), t) !=
                                              x.tokens.end();
                                     }),
                      np.tokens.end());
    }
    if (!np.coordinated.empty()) {
      // "the red and the blue block", "the red and blue blocks": one object per colour, each
      // with the shared noun; the later phrases keep their own colour words.
      if (np.kind != EntityPhrase::Kind::kObject) {
        throw ParseFailure{
            PlanStatus::kUnparsable, np.words,
            fmt::format("'{}': colours name objects, not drawers or places", np.words)};
      }
      auto one_each = [](EntityPhrase& q) {
        if (q.quantity == EntityPhrase::Quantity::kAll && q.excluded.empty()) {
          q.quantity = EntityPhrase::Quantity::kDefinite;
          q.count = 0;
        }
        q.plural = false;
      };
      std::vector<EntityPhrase> siblings;
      for (const EntityPhrase& c : np.coordinated) {
        EntityPhrase sibling = np;
        sibling.coordinated.clear();
        sibling.excluded.clear();
        sibling.attribute = c.attribute;
        sibling.attribute_bodies = c.attribute_bodies;
        sibling.tokens = c.tokens;
        sibling.words = c.words + " " + np.noun;
        one_each(sibling);
        for (int t : c.tokens)
          np.tokens.erase(std::remove(np.tokens.begin(), np.tokens.end(), t), np.tokens.end());
        siblings.push_back(std::move(sibling));
      }
      one_each(np);
      np.coordinated = std::move(siblings);
    }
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
      if (At("both") || At("all")) Advance();  // "leave them both open"
      return np;
    }
    // Determiners.
    bool definite = false;
    bool possessive = false;
    bool saw_one = false;  // "another one", "the other": the noun is the one mentioned before
    bool saw_other = false;
    bool saw_all = false;
    int ordinal = 0;  // "the second drawer from the top"
    while (true) {
      const std::string w = Peek();
      if (w == "the" || w == "its" || w == "their" || w == "this" || w == "that" || w == "same") {
        definite = true;
        np.same = np.same || w == "same";
        possessive = possessive || w == "its" || w == "their";
      } else if (w == "a" || w == "an" || w == "some") {
        if (np.quantity == EntityPhrase::Quantity::kDefinite && !definite)
          np.quantity = EntityPhrase::Quantity::kIndefinite;
      } else if (w == "third") {
        ordinal = 3;
      } else if (w == "one" || w == "first") {
        if (w == "first") ordinal = 1;
        saw_one = saw_one || w == "one";
        if (np.quantity == EntityPhrase::Quantity::kDefinite)
          np.quantity = EntityPhrase::Quantity::kIndefinite;
        if (w == "one" && At("of", 1)) Advance();  // "one of the blocks"
      } else if (w == "other" || w == "another" || w == "second" || w == "remaining" ||
                 w == "rest") {
        if (w == "second") ordinal = 2;
        np.quantity = EntityPhrase::Quantity::kOther;
        saw_other = true;
        if (w == "rest" && At("of", 1)) Advance();
      } else if (w == "both") {
        np.quantity = EntityPhrase::Quantity::kAll;
        np.count = 2;
        saw_all = true;
        if (At("of", 1)) Advance();
      } else if (w == "all" || w == "each" || w == "every" || w == "these" || w == "those") {
        np.quantity = EntityPhrase::Quantity::kAll;
        saw_all = true;
        np.distributive = np.distributive || w == "each" || w == "every";
        if (At("of", 1)) Advance();
      } else if (w == "two" || w == "three" || w == "2" || w == "3") {
        const int n = (w == "two" || w == "2") ? 2 : 3;
        np.quantity = definite ? EntityPhrase::Quantity::kAll : EntityPhrase::Quantity::kCount;
        np.count = n;
        saw_all = true;
      } else if (lex_.IsApartWord(w) || (w == "own" && possessive)) {  // "its own drawer"
        np.different = true;  // "different drawers": the planner chooses one per object
      } else if (w == "whole" || w == "entire" || w == "single") {
      } else {
        break;
      }
      Advance();
    }
    // "the positions of the spam and the sugar": the phrase is the objects themselves.
    if ((At("positions") || At("position") || At("places") || At("locations") || At("spots")) &&
        At("of", 1)) {
      Advance(2);
      return ParseNpInner();
    }
    // "its place": where the object mentioned last is now.
    if (possessive && (At("place") || At("spot") || At("position") || At("location"))) {
      Advance();
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "its_place";
      return np;
    }
    // Colours: "the red block".
    while (!At("open") && lex_.Attribute(Peek()) && !ObjectAt(pos_) && !DrawerNameAt(pos_)) {
      const std::string name = lex_.Attribute(Peek())->concept_name;
      np.attribute = name;
      np.attribute_bodies = lex_.BodiesWith(name);
      Advance();
    }
    // "the red and the blue block", "the red or blue one": more colours sharing the noun.
    while (!np.attribute.empty() && (At("and") || At("or") || At(","))) {
      size_t k = 1;
      if (Peek(k) == "and" && Peek(0) == ",") ++k;
      if (Peek(k) == "the") ++k;
      if (!lex_.Attribute(Peek(k)) && ObjectAt(pos_ + k + 1) && !IsKnownWord(Peek(k))) {
        Advance(k);  // "the red and the green block": a colour the lexicon does not have
        FailUnexpected("expected a colour");
      }
      if (!lex_.Attribute(Peek(k)) || ObjectAt(pos_ + k) || DrawerNameAt(pos_ + k)) break;
      EntityPhrase more;
      more.attribute = lex_.Attribute(Peek(k))->concept_name;
      more.attribute_bodies = lex_.BodiesWith(more.attribute);
      more.tokens = Range(pos_, pos_ + k + 1);
      more.words = Peek(k);
      np.coordinated.push_back(std::move(more));
      Advance(k + 1);
    }
    // Adjectives that describe the current state of a drawer.
    while ((At("open") || At("opened") || At("closed") || At("empty") || At("shut")) &&
           (DrawerNameAt(pos_ + 1) || At("drawer", 1) || At("drawers", 1) || ObjectAt(pos_ + 1)))
      Advance();

    // Drawers, or "top of the chest".
    if (auto name = DrawerNameAt(pos_)) {
      if (At("top") && (At("of", 1) || At("surface", 1))) {
        Advance();
        if (At("surface")) Advance();
        if (At("of") && !TryOfChest()) Fail("expected 'the chest' after 'top of'");
        np.kind = EntityPhrase::Kind::kPlace;
        np.place = "chest_top";
        return np;
      }
      np.kind = EntityPhrase::Kind::kDrawer;
      np.drawers.push_back(*name);
      Advance();
      while ((At("and") || At("or") || At(",")) &&
             (DrawerNameAt(pos_ + 1) || (At("the", 1) && DrawerNameAt(pos_ + 2)))) {
        Advance(At("the", 1) ? 2 : 1);
        np.drawers.push_back(*DrawerNameAt(pos_));
        Advance();
      }
      if (At("drawer") || At("drawers") || At("one") || At("ones")) {
        np.plural = At("drawers") || At("ones") || np.drawers.size() > 1;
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
      // "the second drawer from the top", "the first drawer from the bottom".
      if (ordinal > 0 && At("from") && At("the", 1) &&
          (DrawerNameAt(pos_ + 2) == "top" || DrawerNameAt(pos_ + 2) == "bottom")) {
        static const char* kFromTop[] = {"top", "middle", "bottom"};
        const bool from_top = DrawerNameAt(pos_ + 2) == "top";
        Advance(3);
        if (At("one")) Advance();
        np.kind = EntityPhrase::Kind::kDrawer;
        np.quantity = EntityPhrase::Quantity::kDefinite;
        np.drawers.push_back(kFromTop[from_top ? ordinal - 1 : 3 - ordinal]);
        return np;
      }
      if (At("'s") && (At("surface", 1) || At("top", 1))) {
        Advance(2);
        np.kind = EntityPhrase::Kind::kPlace;
        np.place = "chest_top";
        return np;
      }
      // "the drawer at the bottom", "the drawer in the middle", "the drawer on top"
      if ((At("at") || At("in") || At("on")) &&
          ((At("the", 1) && DrawerNameAt(pos_ + 2) && !At("drawer", 3) && !At("of", 3)) ||
           (At("top", 1) && !At("of", 2)))) {
        Advance(At("the", 1) ? 2 : 1);
        np.drawers.push_back(*DrawerNameAt(pos_));
        Advance();
      }
      np.kind = EntityPhrase::Kind::kDrawer;
      np.plural = plural || saw_all;
      if (saw_all && np.quantity == EntityPhrase::Quantity::kDefinite)
        np.quantity = EntityPhrase::Quantity::kAll;
      if (plural && np.quantity == EntityPhrase::Quantity::kDefinite)
        np.quantity = EntityPhrase::Quantity::kAll;
      if (At("handle")) Advance();
      SkipOfTheChest();
      return np;
    }
    if (PlaceAt(pos_) == "chest") {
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
    if (PlaceAt(pos_) == "chest_top") {
      Advance();
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "chest_top";
      TryOfChest();
      return np;
    }
    if (At("dust") && PlaceAt(pos_ + 1) == "dustpan") {
      Advance(2);
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "dustpan";
      return np;
    }
    if (ObjectAt(pos_) && lex_.Object(Peek())->concept_name == "broom" &&
        PlaceAt(pos_ + 1) == "holder") {
      Advance(2);
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "holder";
      return np;
    }
    if (PlaceAt(pos_) == "table" && At("top", 1)) {
      Advance(2);
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = "table";
      return np;
    }
    if (auto place = PlaceAt(pos_)) {
      Advance();
      np.kind = EntityPhrase::Kind::kPlace;
      np.place = *place;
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
      if (!ObjectAt(pos_) || lex_.Object(Peek())->concept_name != "strawberry jello")
        Fail("expected 'jello' after 'strawberry'");
    }
    if (auto object = ObjectAt(pos_)) {
      const ObjectConcept& c = lex_.ObjectNamed(object->concept_name);
      np.kind = EntityPhrase::Kind::kObject;
      np.noun = c.name;
      np.noun_class = c.cls;
      np.default_destination = c.default_destination;
      np.plural = object->plural;
      // Quantified generic nouns: "everything"/"stuff" are all that fit, "something" is any one.
      const std::string word = Peek();
      if (c.generic && (word == "everything" || word == "stuff" || word == "whatever")) {
        np.plural = true;
        if (np.quantity == EntityPhrase::Quantity::kDefinite)
          np.quantity = EntityPhrase::Quantity::kAll;
      }
      if (c.generic && (word == "something" || word == "anything"))
        np.quantity = EntityPhrase::Quantity::kIndefinite;
      Advance();
      if (word == "whatever" && (At("is") || At("are"))) Advance();  // "whatever is in it"
      while (lex_.IsNounTail(Peek()) && !(At("box") && np.noun == "box")) {
        if (Peek() == "boxes" || Peek() == "pieces" || Peek() == "particles" || Peek() == "bits")
          np.plural = true;
        Advance();
      }
      if (c.mass) np.quantity = EntityPhrase::Quantity::kAll;
      if (np.plural && np.quantity == EntityPhrase::Quantity::kDefinite) {
        np.quantity = EntityPhrase::Quantity::kAll;
      }
      // "every grocery except the sugar", "all the boxes apart from the spam".
      // "every block but the red one", "all the groceries other than the sugar", "everything
      // excluding the spam", "both blocks but not the red one".
      const bool set = np.quantity == EntityPhrase::Quantity::kAll || np.plural;
      const size_t but_not = At("but") && At("not", 1) ? 2 : 1;
      const bool but = At("but") && set && StartsNp(pos_ + but_not) && !IsVerbAt(pos_ + but_not);
      if (At("except") || (At("apart") && At("from", 1)) || but ||
          (At("other") && At("than", 1) && StartsNp(pos_ + 2)) ||
          (At("excluding") && StartsNp(pos_ + 1))) {
        const size_t save = pos_;
        const bool via_but = At("but");
        Advance(At("apart") || At("other") ? 2 : via_but ? but_not : 1);
        if (At("for")) Advance();
        EntityPhrase first = ParseNp();
        // "both blocks but the drawer stays open": "but" joins a clause, it excludes nothing.
        if (via_but && first.kind != EntityPhrase::Kind::kObject) {
          pos_ = save;
          return np;
        }
        // An exclusion makes the phrase a set ("the groceries except the spam").
        if (np.quantity == EntityPhrase::Quantity::kDefinite)
          np.quantity = EntityPhrase::Quantity::kAll;
        np.plural = true;
        PushPhrase(np.excluded, std::move(first));
        while ((At("and") || At("or") || At(",")) && StartsNp(pos_ + 1) && !IsVerbAt(pos_ + 1)) {
          Advance();
          PushPhrase(np.excluded, ParseNp());
        }
      }
      return np;
    }
    if (At("one") || At("ones")) {  // "the other one", "the top one" handled above
      saw_one = true;
      Advance();
    }
    if (saw_one || saw_other) {  // the grounder takes the noun of the object mentioned last
      np.kind = EntityPhrase::Kind::kObject;
      return np;
    }
    if (saw_all) {  // "both", "all": everything mentioned
      np.kind = EntityPhrase::Kind::kThem;
      np.plural = true;
      return np;
    }
    FailUnexpected("expected an object, a drawer or a place");
  }

  void AddRelation(ClauseParse& clause, RelationPhrase::Role role, std::string preposition) {
    RelationPhrase r;
    r.role = role;
    r.preposition = std::move(preposition);
    r.after_object = static_cast<int>(clause.objects.size());
    if (role == RelationPhrase::Role::kSource && (At("there") || At("here"))) {
      Advance();  // "out of there": the place meant, as a bare "out"
      r.tokens = Range(relation_start_, pos_);
      r.location.kind = EntityPhrase::Kind::kImplicit;
      clause.relations.push_back(std::move(r));
      return;
    }
    r.tokens = Range(relation_start_, pos_);
    if (StartsNp(pos_)) {
      r.location = Single(ParseNp());
      // "out of the bottom drawer and the middle drawer": one location, two drawers.
      while (r.location.kind == EntityPhrase::Kind::kDrawer && !r.location.drawers.empty() &&
             (At("and") || At("or")) && At("the", 1) && DrawerNameAt(pos_ + 2) &&
             (At("drawer", 3) || At("one", 3))) {
        r.location.drawers.push_back(*DrawerNameAt(pos_ + 2));
        for (int t : Range(pos_, pos_ + 4)) r.location.tokens.push_back(t);
        Advance(4);
        r.location.plural = true;
      }
    } else {
      r.location.kind = EntityPhrase::Kind::kImplicit;
    }
    clause.relations.push_back(std::move(r));
  }

  bool IsPreposition(const std::string& w) const {
    return w == "into" || w == "onto" || w == "to" || w == "in" || w == "on" || w == "out" ||
           w == "from" || w == "inside" || w == "next" || w == "beside";
  }

  // ", which is in the top drawer," / ", that is on the chest": a description, not a new clause.
  bool AtRelativeClause() const {
    if (At(",") && (At("starting", 1) || At("beginning", 1)) && At("with", 2)) return true;
    return At(",") && (At("which", 1) || At("that", 1)) &&
           (At("is", 2) || At("are", 2) || At("lies", 2) || At("sits", 2) || At("stands", 2));
  }

  bool AtClauseEnd() const {
    if (AtRelativeClause()) return false;
    if (ExclusionAt(pos_).first > 0) return false;  // "..., not the sugar": an exclusion
    if (At(",") && At("respectively", 1)) return false;
    if (At("once") && RepetitionAt(pos_).first > 0) return false;  // "... once more"
    if (AtEnd() || At(",") || At("then") || At("before") || At("by") ||
        (At("after") && !At("it", 1)) || ((At("once") || At("when")) && !At("it", 1))) {
      return true;
    }
    if (At("without") && IsVerbAt(pos_ + 1)) return true;  // "..., without closing it"
    // "and" ends a clause unless a place follows ("... and onto the chest").
    if (At("and")) return !IsPreposition(Peek(1));
    if (At("next") && At("to", 1)) return false;
    if (lex_.IsConnective(Peek()) && !lex_.IsFiller(Peek())) {
      return Peek() != "afterwards" && Peek() != "afterward";
    }
    return false;
  }

  void ParseObjectsAndRelations(ClauseParse& clause, bool stop_at_verb) {
    PushPhrase(clause.objects, ParseNp());
    while ((At("and") || At(",")) && StartsNp(pos_ + 1) && !IsVerbAt(pos_ + 1) &&
           !OneByOneAt(pos_ + 1)) {
      const size_t save = pos_;
      Advance();
      EntityPhrase np = ParseNp();
      // "shut it, the other one goes in the bottom drawer": a subject with its own verb starts
      // a new clause.
      if (IsModal(Peek()) || IsCopula(Peek()) || (IsVerbAt(pos_) && !IsPreposition(Peek()))) {
        pos_ = save;
        break;
      }
      PushPhrase(clause.objects, std::move(np));
    }
    ParseTail(clause, stop_at_verb);
  }

  void ParseClauseBody(ClauseParse& clause) {
    // "open and close the middle drawer": the object is the next clause's.
    if (clause.objects.empty() && At("and") && IsVerbAt(pos_ + 1)) {
      clause.shares_next_objects = true;
      return;
    }
    // "open and then close the drawer": the same, with "then" marking the order.
    if (clause.objects.empty() && At("and") && At("then", 1) && IsVerbAt(pos_ + 2)) {
      clause.shares_next_objects = true;
      return;
    }
    // Particles before the object: "pick up the rubbish", "pull out the drawer", "pull open",
    // "dispose of the rubbish".
    if (At("of") && StartsNp(pos_ + 1)) Advance();
    while (At("up") || At("down") || At("out") || At("back") || At("away") ||
           ((At("open") || At("shut") || At("closed")) && StartsNp(pos_ + 1))) {
      if (At("out")) clause.direction_out = true;
      if (At("back")) clause.direction_in = true;
      if (At("open")) clause.state = DrawerState::kOpen;
      if (At("shut") || At("closed")) clause.state = DrawerState::kClosed;
      if (At("open") || At("shut") || At("closed"))
        clause.state_tokens.push_back(static_cast<int>(pos_));
      Advance();
    }
    if (clause.objects.empty() && StartsNp(pos_)) {
      ParseObjectsAndRelations(clause, false);
      return;
    }
    ParseTail(clause, false);
  }

  // Location phrases, states and fillers up to the end of the clause (or, for a subject, up to
  // its verb).
  void ParseTail(ClauseParse& clause, bool stop_at_verb) {
    while (!AtClauseEnd()) {
      const std::string w = Peek();
      relation_start_ = pos_;
      if (stop_at_verb && (IsModal(w) || IsCopula(w) || (IsVerbAt(pos_) && !IsPreposition(w))))
        return;
      if (const auto [np_at, marker] = ExclusionAt(pos_); np_at > 0) {
        // "take the spam out of the cupboard, not the sugar": excluded from the clause's objects;
        // "in different drawers, not the top one": from its destination.
        const std::vector<int> marker_tokens = Range(marker, np_at);
        const std::string marker_words = Join(tokens_, marker, np_at);
        pos_ = np_at;
        std::vector<EntityPhrase> excluded;
        PushPhrase(excluded, ParseNp());
        while ((At("or") || At("nor") || At("and") || At(",")) && StartsNp(pos_ + 1) &&
               !IsVerbAt(pos_ + 1)) {
          Advance();
          PushPhrase(excluded, ParseNp());
        }
        EntityPhrase* target = nullptr;
        for (EntityPhrase& p : clause.objects) {
          if (p.kind == EntityPhrase::Kind::kObject) target = &p;
        }
        for (size_t i = 0; i < excluded.size(); ++i) {
          EntityPhrase& x = excluded[i];
          if (i == 0) x.tokens.insert(x.tokens.begin(), marker_tokens.begin(), marker_tokens.end());
          if (x.kind == EntityPhrase::Kind::kDrawer || x.kind == EntityPhrase::Kind::kPlace) {
            clause.excluded_places.push_back(std::move(x));
            continue;
          }
          if (x.kind != EntityPhrase::Kind::kObject || !target) {
            throw ParseFailure{
                PlanStatus::kUnparsable, x.words,
                fmt::format("'{} {}' (word {}): {}", marker_words, x.words, marker + 1,
                            target ? "only an object, a drawer or a place can be excluded"
                                   : "the clause names no object to exclude it from")};
          }
          target->excluded.push_back(std::move(x));
        }
        continue;
      }
      if (w == "," && At("respectively", 1)) {  // "..., respectively"
        Advance();
        continue;
      }
      if (w == "respectively") {
        clause.respectively = true;
        clause.respectively_tokens.push_back(static_cast<int>(pos_));
        Advance();
        continue;
      }
      if (auto [times, span] = RepetitionAt(pos_); times > 0) {
        // "open and close the top drawer twice", "... three times", "... once more".
        if (times > 1 && clause.repeat > 1) Fail("a second repetition in one clause");
        if (times > 1) {
          clause.repeat = times;
          for (int t : Range(pos_, pos_ + span)) clause.repeat_tokens.push_back(t);
        }
        Advance(span);
        continue;
      }
      if (AtRelativeClause()) {
        Advance();              // the description follows; its closing comma ends the clause
      } else if (w == "and") {  // "... and onto the chest"
        Advance();
      } else if (w == "as" && At("well", 1)) {
        Advance(2);
      } else if ((w == "that" || w == "which") && (At("is", 1) || At("are", 1) || At("lies", 1) ||
                                                   At("sits", 1) || At("stands", 1))) {
        Advance(2);  // "the block that is in the top drawer": a description follows
        // "the drawer that is open": describes the drawer, not the goal
        if (At("open") || At("opened") || At("closed") || At("shut")) Advance();
      } else if (w == "all" && At("the", 1) && At("way", 2)) {
        Advance(3);
      } else if (w == "one" && At("at", 1) && At("a", 2) && At("time", 3)) {
        Advance(4);
        clause.one_by_one = true;
      } else if (w == "one" && At("after", 1) && At("the", 2) && At("other", 3)) {
        Advance(4);
        clause.one_by_one = true;
      } else if (w == "after" && (At("it", 1) || At("that", 1))) {
        Advance(2);
      } else if ((w == "once" || w == "when") && At("it", 1)) {
        return;  // "... once it is on the chest": a clause of its own
      } else if ((w == "for" || w == "behind") && (At("me", 1) || At("you", 1))) {
        Advance(2);
      } else if (w == "if" && At("possible", 1)) {
        Advance(2);
      } else if (w == "thanks" || (w == "thank" && At("you", 1))) {
        Advance(w == "thanks" ? 1 : 2);
      } else if (w == "open" || w == "opened") {
        clause.state = DrawerState::kOpen;
        clause.state_tokens.push_back(static_cast<int>(pos_));
        Advance();
      } else if (w == "closed" || w == "shut") {
        clause.state = DrawerState::kClosed;
        clause.state_tokens.push_back(static_cast<int>(pos_));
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
        if (At("there") || At("here")) Advance();
        if (!StartsNp(pos_)) clause.direction_in = true;
        AddRelation(clause, RelationPhrase::Role::kAmbiguous, w);
      } else if (w == "there" || w == "here") {
        Advance();
        AddRelation(clause, RelationPhrase::Role::kAmbiguous, w);
      } else if ((w == "next" && At("to", 1)) || w == "beside" || w == "besides" ||
                 w == "alongside" || w == "near") {
        Advance(w == "next" ? 2 : 1);
        AddRelation(clause, RelationPhrase::Role::kAmbiguous, "next to");
      } else if (w == "on" || w == "upon" || w == "at") {
        Advance();
        if (At("top") && At("of", 1)) {
          Advance(2);
          RelationPhrase r;
          r.role = RelationPhrase::Role::kAmbiguous;
          r.preposition = "on top of";
          r.after_object = static_cast<int>(clause.objects.size());
          r.tokens = Range(relation_start_, pos_);
          r.location = Single(ParseNp());
          if (r.location.kind == EntityPhrase::Kind::kPlace && r.location.place == "chest") {
            r.location.place = "chest_top";
          } else if (r.location.kind == EntityPhrase::Kind::kDrawer) {
            // "on top of the drawer": the chest's top ("on top of it" is resolved in context)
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
        if ((clause.verb == VerbClass::kExchange || clause.verb == VerbClass::kReplace) &&
            w == "with") {
          PushPhrase(clause.objects, ParseNp());
        } else {
          const size_t at = pos_;
          EntityPhrase tool = Single(ParseNp());
          if (tool.kind == EntityPhrase::Kind::kObject && tool.noun == "broom") continue;
          // "with the drawer open": not a tool, the state a drawer is left in.
          if (w == "with" && tool.kind == EntityPhrase::Kind::kDrawer &&
              (At("open") || At("opened") || At("closed") || At("shut"))) {
            clause.with_state =
                At("open") || At("opened") ? DrawerState::kOpen : DrawerState::kClosed;
            tool.tokens.push_back(static_cast<int>(pos_));
            Advance();
            clause.with_drawers.push_back(std::move(tool));
            continue;
          }
          if (w == "with" && tool.kind == EntityPhrase::Kind::kObject &&
              clause.verb != VerbClass::kSweep) {
            RelationPhrase r;  // "put the block in the drawer with the jello": beside it
            r.role = RelationPhrase::Role::kAmbiguous;
            r.preposition = "next to";
            r.tokens = Range(relation_start_, relation_start_ + 1);
            r.after_object = static_cast<int>(clause.objects.size());
            r.location = tool;
            clause.relations.push_back(std::move(r));
            continue;
          }
          if (tool.kind == EntityPhrase::Kind::kIt) continue;  // "sweep the dirt with it"
          throw ParseFailure{
              PlanStatus::kUnparsable, tool.words,
              fmt::format("'{} {}': only the broom is a tool (word {})", w, tool.words, at + 1)};
        }
      } else if ((w == "places" || w == "positions" || w == "spots") &&
                 (At("between", 1) || At("with", 1))) {
        const bool between = At("between", 1);
        Advance(between ? 2 : 1);  // "trade places between the spam and the sugar"
        if (clause.objects.empty() || between) {
          PushPhrase(clause.objects, ParseNp());
          while ((At("and") || At(",")) && StartsNp(pos_ + 1)) {
            Advance();
            PushPhrase(clause.objects, ParseNp());
          }
        }
      } else if (w == "where" && (At("it", 1) || At("they", 1)) &&
                 (At("is", 2) || At("are", 2) || At("was", 2) || At("were", 2))) {
        clause.stay_tokens = Range(pos_, pos_ + 3);
        Advance(3);  // "leave the dirt where it is"
        clause.stay = true;
      } else if ((w == "starting" || w == "beginning") && At("with", 1)) {
        Advance(2);  // "..., starting with the sugar": that object first
        clause.leading.push_back(Single(ParseNp()));
      } else if (w == "first" || w == "afterwards" || w == "afterward" || w == "instead" ||
                 w == "again") {
        Advance();
      } else if (lex_.IsFiller(w)) {
        Advance();
      } else if (StartsNp(pos_) && clause.objects.empty()) {
        PushPhrase(clause.objects, ParseNp());
      } else if (StartsNp(pos_) && (At("one") || At("the"))) {
        // "..., the one from the bottom drawer first": an appositive object
        PushPhrase(clause.objects, ParseNp());
      } else {
        FailUnexpected(IsVerbAt(pos_) ? "a new verb needs 'and', 'then' or ','"
                                      : "unexpected word");
      }
    }
  }

  std::vector<std::string> tokens_;
  const Lexicon& lex_;
  size_t pos_ = 0;
  size_t relation_start_ = 0;  // where the location phrase being parsed starts (its preposition)
  bool wanted_ = false;        // "I want ...", "make sure ...": a state may stand without a verb
};

// Decodes one UTF-8 sequence at `i`; the code point, or -1 when invalid.
long DecodeUtf8(const std::string& text, size_t i, size_t& width) {
  const unsigned char c = static_cast<unsigned char>(text[i]);
  width = 1;
  if (c < 0x80) return c;
  int n = 0;
  long cp = 0;
  if ((c & 0xE0) == 0xC0) {
    n = 1;
    cp = c & 0x1F;
  } else if ((c & 0xF0) == 0xE0) {
    n = 2;
    cp = c & 0x0F;
  } else if ((c & 0xF8) == 0xF0) {
    n = 3;
    cp = c & 0x07;
  } else {
    return -1;
  }
  if (i + n >= text.size()) return -1;
  for (int k = 1; k <= n; ++k) {
    const unsigned char d = static_cast<unsigned char>(text[i + k]);
    if ((d & 0xC0) != 0x80) return -1;
    cp = (cp << 6) | (d & 0x3F);
  }
  static const long kMin[] = {0, 0x80, 0x800, 0x10000};
  if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return -1;
  width = n + 1;
  return cp;
}

}  // namespace

std::optional<std::string> InvalidInstructionText(const std::string& text) {
  size_t chars = 0;
  bool visible = false;
  for (size_t i = 0; i < text.size();) {
    size_t width = 1;
    const long cp = DecodeUtf8(text, i, width);
    if (cp < 0) {
      return fmt::format("the instruction is not valid UTF-8 text (byte {} is 0x{:02x})", i + 1,
                         static_cast<unsigned char>(text[i]));
    }
    if ((cp < 0x20 && cp != '\t' && cp != '\n' && cp != '\r') || cp == 0x7F ||
        (cp >= 0x80 && cp <= 0x9F)) {
      return fmt::format("the instruction contains control character U+{:04X} at character {}", cp,
                         chars + 1);
    }
    if (!(cp == ' ' || cp == '\t' || cp == '\n' || cp == '\r')) visible = true;
    ++chars;
    i += width;
  }
  if (!visible) return std::string("the instruction is empty");
  if (chars > kMaxInstructionChars) {
    return fmt::format("the instruction has {} characters; at most {} are accepted", chars,
                       kMaxInstructionChars);
  }
  return std::nullopt;
}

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
      // "you're", "we'll", "i'm", "they've": the auxiliary as its own word.
      static const std::map<std::string, std::string> contractions = {
          {"re", "are"}, {"ll", "will"}, {"m", "am"}, {"ve", "have"}};
      std::string tail;
      size_t k = next;
      while (k < text.size() && std::isalpha(static_cast<unsigned char>(text[k])))
        tail += static_cast<char>(std::tolower(static_cast<unsigned char>(text[k++])));
      if (!word.empty() && contractions.count(tail)) {
        flush();
        tokens.push_back(contractions.at(tail));
        i = k - 1;
        continue;
      }
      if (possessive) {
        static const std::set<std::string> pronouns = {"that", "it",   "which", "there",
                                                       "here", "what", "who",   "where"};
        const bool is = pronouns.count(word) > 0;  // "that's in the drawer": that is
        flush();
        tokens.push_back(is ? "is" : "'s");
        i = next;  // skip the s
        continue;
      }
      i += width - 1;  // "don't" → "dont"
    } else if (c >= 0x80) {
      word += static_cast<char>(c);  // a UTF-8 letter stays part of its word
    } else if (c == '-' && !word.empty() && i + 1 < text.size() &&
               std::isalpha(static_cast<unsigned char>(text[i + 1]))) {
      flush();  // "strawberry-jello": two words
    } else {
      flush();
      if (c == ',' || c == ';' || c == ':' || c == '.' || c == '?' || c == '!')
        tokens.push_back(",");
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
    case VerbClass::kEmpty:
      return "empty";
    case VerbClass::kReplace:
      return "replace";
  }
  return "?";
}

InstructionParse ParseInstruction(const std::string& text, const Lexicon& lexicon) {
  InstructionParse out;
  if (auto invalid = InvalidInstructionText(text)) {
    out.status = PlanStatus::kInvalidInput;
    out.error = *invalid;
    return out;
  }
  out.tokens = TokenizeInstruction(text);
  try {
    out.clauses = Parser(out.tokens, lexicon).Run();
    out.ok = true;
  } catch (const ParseFailure& f) {
    out.status = f.status;
    out.word = f.word;
    out.nearest = f.nearest;
    out.error = f.message;
  }
  return out;
}

InstructionParse ParseInstruction(const std::string& text) {
  return ParseInstruction(text, *Lexicon::Shared());
}

}  // namespace decobench::deco
