// Instruction grounding: parsed clauses → a Goal over one scene (instruction_parser.h). Names
// become the scene's objects, drawers and places; pronouns, "one/the other", "both", "each",
// descriptions and implicit places are resolved against what was mentioned before and the
// scene's current state.
#include <decobench/deco/instruction_parser.h>
#include <decobench/deco/scene_facts.h>
#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

namespace decobench::deco {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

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

// Whether `body` is of the lexicon's object class `cls` (lexicon.yaml `class`).
bool ClassMatches(const std::string& cls, const std::string& body) {
  if (cls == "block") return IsBlock(body);
  if (cls == "jello") return IsJelloBox(body);
  if (cls == "box") return IsJelloBox(body) || IsGrocery(body);
  if (cls == "grocery") return IsGrocery(body);
  if (cls == "broom") return IsBroom(body);
  if (cls == "rubbish") return IsRubbish(body);
  if (cls == "any") return true;  // "the item", "the thing": any movable object
  return cls == body;             // spam, sugar
}

// Whether some skill, applied regardless of its precondition, puts object `o` at one of
// `places`: what a generic noun ("put the item in the cupboard") can mean there.
bool SomeSkillPuts(const World& world, const SymbolicState& state, int o,
                   const std::vector<int>& places) {
  for (const SkillSchema& skill : BuiltInSkills()) {
    // A skill without an object argument acts on its implicit object only (the broom, the
    // rubbish); applying it to a scene without one would be meaningless.
    const bool object_arg =
        std::any_of(skill.args.begin(), skill.args.end(),
                    [](const SkillArg& a) { return a.kind == SkillArg::Kind::kObject; });
    if (!object_arg && !(skill.implicit_object && skill.implicit_object(world.objects()[o])))
      continue;
    std::vector<std::vector<int>> choices;
    for (const SkillArg& arg : skill.args) {
      std::vector<int> values;
      if (arg.kind == SkillArg::Kind::kDrawer) {
        for (size_t d = 0; d < world.drawers().size(); ++d) values.push_back(static_cast<int>(d));
      } else if (!arg.accepts || arg.accepts(world.objects()[o])) {
        values.push_back(o);
      }
      choices.push_back(std::move(values));
    }
    std::vector<int> args(choices.size(), 0);
    std::function<bool(size_t)> any = [&](size_t k) {
      if (k == choices.size()) {
        SymbolicState next = state;
        skill.apply(world, next, args);
        return next.places[o] != state.places[o] &&
               std::find(places.begin(), places.end(), next.places[o]) != places.end();
      }
      for (int v : choices[k]) {
        args[k] = v;
        if (any(k + 1)) return true;
      }
      return false;
    };
    if (any(0)) return true;
  }
  return false;
}

// A resolved location phrase.
struct Location {
  std::vector<int> places;   // place indices
  std::vector<int> drawers;  // drawer indices when it names drawers
  bool chest = false;        // "the chest" itself
  bool current = false;      // a bare "out" with nothing to refer to: wherever the object is
  // Drawers the planner chooses among (`drawers` is the choice): "different drawers" (kDistinct:
  // each object its own), "the same drawer", "a drawer", "another drawer" (kSame: one for all).
  enum class Choice { kNamed, kDistinct, kSame };
  Choice choice = Choice::kNamed;
  bool different = false;  // "a different drawer": with several objects, one each
  int count = 0;           // "two different drawers": how many the phrase says (0: not said)
  std::vector<ObjectTerm> chosen_for;  // the objects put into the chosen drawer(s)
  // "... in a drawer and the blue one in the same drawer": objects the chosen drawer must hold
  // too (anchor_with) or must not hold (anchor_apart, "a different drawer").
  std::vector<ObjectTerm> anchor_with, anchor_apart;
};

struct Mention {
  enum class Kind { kObject, kDrawer, kPlace };
  Kind kind = Kind::kObject;
  std::vector<ObjectTerm> terms;
  bool dirt = false;
  bool plural = false;
  bool distributive = false;  // "each block": a later "it" is every one of them
  std::string noun, noun_class, default_destination;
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

  Goal Run(const std::vector<ClauseParse>& clauses, const std::vector<std::string>& tokens) {
    for (const ClauseParse& clause : clauses) {
      if (clause.repeat_previous) {  // "do it again"
        Consume(clause.repeat_tokens);
        Repeat(clause.repeat, clause.verb_word);
        continue;
      }
      GroundClause(clause);
      if (clause.repeat != 1) {  // "open and close the top drawer twice"
        Consume(clause.repeat_tokens);
        std::string words;
        for (int t : clause.repeat_tokens) words += (words.empty() ? "" : " ") + tokens[t];
        Repeat(clause.repeat, words);
      }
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
    RequireEveryWordUsed(clauses, tokens);
    for (GoalClause& c : clauses_) {
      if (!c.literals.empty()) goal_.clauses.push_back(std::move(c));
    }
    if (goal_.clauses.empty()) Unparsable("the instruction asks for nothing the skills change");
    return std::move(goal_);
  }

  // Whether literal `b`, asked for later, undoes `a`: the same drawer in another state, the same
  // object somewhere else.
  static bool Undoes(const GoalLiteral& a, const GoalLiteral& b) {
    using K = GoalLiteral::Kind;
    if (a.kind == K::kDrawerIs || b.kind == K::kDrawerIs)
      return a.kind == b.kind && a.drawer == b.drawer && a.drawer_state != b.drawer_state;
    if (a.kind == K::kAllDirtInDustpan || b.kind == K::kAllDirtInDustpan || !(a.term == b.term))
      return false;
    auto inside = [](const std::vector<int>& x, const std::vector<int>& y) {
      return std::all_of(x.begin(), x.end(),
                         [&](int p) { return std::find(y.begin(), y.end(), p) != y.end(); });
    };
    auto disjoint = [](const std::vector<int>& x, const std::vector<int>& y) {
      return std::none_of(x.begin(), x.end(),
                          [&](int p) { return std::find(y.begin(), y.end(), p) != y.end(); });
    };
    if (a.kind == K::kObjectIn && b.kind == K::kObjectIn) return disjoint(a.places, b.places);
    if (a.kind == K::kObjectIn && b.kind == K::kObjectNotIn) return inside(a.places, b.places);
    if (a.kind == K::kObjectNotIn && b.kind == K::kObjectIn) return inside(b.places, a.places);
    return false;
  }

  // "twice", "do it again": the milestones of the shortest run of clauses before (ending with the
  // last one) whose later milestones undo its first, so that doing it again changes something,
  // done `times` times in all. "open and close the top drawer twice" repeats both clauses; "put
  // the block in the drawer twice" has nothing to repeat and is refused.
  void Repeat(int times, const std::string& words) {
    if (times <= 1) return;  // "once"
    if (reordered_) {
      Unparsable(
          fmt::format("'{}' after a clause that 'after'/'first' moved: say the order as "
                      "it should happen",
                      words));
    }
    if (clauses_.empty())
      Unparsable(fmt::format("'{}': there is nothing before it to repeat", words));
    for (size_t k = group_start_.size(); k-- > 0;) {
      const size_t begin = group_start_[k];
      bool undone = false;
      for (size_t j = begin + 1; j < clauses_.size() && !undone; ++j) {
        for (const GoalLiteral& a : clauses_[begin].literals) {
          for (const GoalLiteral& b : clauses_[j].literals) undone = undone || Undoes(a, b);
        }
      }
      if (!undone) continue;
      const std::vector<GoalClause> run(clauses_.begin() + begin, clauses_.end());
      for (int n = 1; n < times; ++n) clauses_.insert(clauses_.end(), run.begin(), run.end());
      group_start_.resize(k + 1);  // the repeated run is one step for a later "do it again"
      return;
    }
    Unparsable(fmt::format(
        "'{}': doing '{}' again changes nothing, since what it asks for still holds afterwards; "
        "say what should happen in between (e.g. 'open and close the top drawer twice')",
        words, clauses_.back().text));
  }

  // Grounds one clause into its milestones (appended to clauses_).
  void GroundClause(const ClauseParse& clause) {
    GoalClause out;
    out.text = clause.text;
    Consume(clause.verb_tokens);
    Ground(clause, out.literals);
    // "... and leave it on the chest with the drawer open": the drawer's state too.
    for (const EntityPhrase& p : clause.with_drawers) {
      const Objects d = ResolveObject(p, VerbClass::kClose, {});
      for (int drawer : d.drawers) {
        GoalLiteral l;
        l.kind = GoalLiteral::Kind::kDrawerIs;
        l.drawer = drawer;
        l.drawer_state = *clause.with_state;
        out.literals.push_back(l);
      }
    }
    group_start_.push_back(clauses_.size());
    if (clause.one_by_one && out.literals.size() > 1) {
      // "one after the other": every literal its own milestone, in the order named.
      for (const GoalLiteral& l : out.literals) clauses_.push_back({{l}, clause.text});
      return;
    }
    if (clause.after_next && !clauses_.empty()) {
      // "A after B": B is reached first.
      clauses_.insert(clauses_.end() - 1, std::move(out));
      reordered_ = true;
      return;
    }
    clauses_.push_back(std::move(out));
  }

 private:
  static constexpr int kUnmentioned = 1000;
  // The roles of a clause's location phrases: descriptions of the object (selectors), sources,
  // destinations.
  enum class Role { kSelector, kSource, kDestination };

  void Consume(const std::vector<int>& tokens) { consumed_.insert(tokens.begin(), tokens.end()); }
  void Consume(const RelationPhrase& r) {
    Consume(r.tokens);
    Consume(r.location.tokens);
  }

  // The structural guard: every word of a phrase, verb or state the grammar found must have
  // been used by the grounding; a part of the instruction left over is an error naming it, never
  // a plan that silently ignores it.
  void RequireEveryWordUsed(const std::vector<ClauseParse>& clauses,
                            const std::vector<std::string>& tokens) const {
    std::set<int> content;
    for (const ClauseParse& c : clauses) {
      content.insert(c.verb_tokens.begin(), c.verb_tokens.end());
      content.insert(c.state_tokens.begin(), c.state_tokens.end());
      content.insert(c.stay_tokens.begin(), c.stay_tokens.end());
      for (const EntityPhrase& p : c.leading) content.insert(p.tokens.begin(), p.tokens.end());
      for (const EntityPhrase& p : c.with_drawers) content.insert(p.tokens.begin(), p.tokens.end());
      for (const EntityPhrase& p : c.excluded_places)
        content.insert(p.tokens.begin(), p.tokens.end());
      content.insert(c.respectively_tokens.begin(), c.respectively_tokens.end());
      content.insert(c.repeat_tokens.begin(), c.repeat_tokens.end());
      for (const EntityPhrase& p : c.objects) {
        content.insert(p.tokens.begin(), p.tokens.end());
        for (const EntityPhrase& x : p.excluded) content.insert(x.tokens.begin(), x.tokens.end());
      }
      for (const RelationPhrase& r : c.relations) {
        content.insert(r.tokens.begin(), r.tokens.end());
        content.insert(r.location.tokens.begin(), r.location.tokens.end());
      }
    }
    // Runs of consecutive unused words, each "'words' (word n)".
    std::vector<std::pair<int, std::string>> runs;
    int previous = -2;
    for (int t : content) {
      if (consumed_.count(t) || t < 0 || t >= static_cast<int>(tokens.size())) continue;
      if (t == previous + 1 && !runs.empty()) {
        runs.back().second += " " + tokens[t];
      } else {
        runs.push_back({t, tokens[t]});
      }
      previous = t;
    }
    if (runs.empty()) return;
    std::string list;
    for (size_t i = 0; i < runs.size(); ++i) {
      list += fmt::format("{}'{}' (word {})", i ? ", " : "", runs[i].second, runs[i].first + 1);
    }
    Unparsable(
        fmt::format("the planner could not use {} of the instruction; rephrase that part", list));
  }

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
    // "move the jello from the drawer": the one drawer holding what the clause names.
    std::vector<int> holding;
    for (size_t d = 0; d < world_.drawers().size(); ++d) {
      for (int o : clause_objects_) {
        if (state_.places[o] == world_.DrawerPlaceIndex(static_cast<int>(d)) &&
            std::find(holding.begin(), holding.end(), static_cast<int>(d)) == holding.end())
          holding.push_back(static_cast<int>(d));
      }
    }
    if (holding.size() == 1) return DrawerLocation(holding);
    std::vector<int> not_closed;
    for (size_t d = 0; d < world_.drawers().size(); ++d) {
      if (state_.drawers[d] != DrawerState::kClosed) not_closed.push_back(static_cast<int>(d));
    }
    if (not_closed.size() == 1) return DrawerLocation(not_closed);
    if (world_.drawers().size() == 1) return DrawerLocation({0});
    if (world_.drawers().empty()) UnknownObject("the scene has no drawers");
    Unparsable(fmt::format("'{}' does not say which drawer (bottom, middle or top)", words));
  }

  // A drawer phrase without a name that leaves the drawer to the planner: "different/separate
  // drawers", "two drawers" (one per object), "the same drawer" with no drawer named before, "a
  // drawer", "another/a different/the other drawer" (one not named before); nullopt otherwise.
  std::optional<Location> ChosenDrawers(const EntityPhrase& p) const {
    using Q = EntityPhrase::Quantity;
    if (world_.drawers().empty()) UnknownObject("the scene has no drawers");
    std::vector<int> all;
    for (int d = 0; d < static_cast<int>(world_.drawers().size()); ++d) all.push_back(d);
    const bool several = p.plural || p.count >= 2;
    Location loc;
    if ((p.different && several) || (p.quantity == Q::kCount && p.count >= 2)) {
      loc = DrawerLocation(all);
      loc.choice = Location::Choice::kDistinct;
      loc.count = p.count;
      return loc;
    }
    // "the same drawer" / "a different drawer" after a drawer the planner chose: that drawer's
    // objects decide.
    const Mention* last = LastMention({Mention::Kind::kDrawer});
    if (last && last->location.choice != Location::Choice::kNamed &&
        !last->location.chosen_for.empty() && (p.same || p.different || p.quantity == Q::kOther)) {
      loc = DrawerLocation(all);
      loc.choice = Location::Choice::kSame;
      loc.different = p.different;
      if (p.same) {
        loc.anchor_with = {last->location.chosen_for.front()};
      } else {
        loc.anchor_apart = last->location.chosen_for;
      }
      return loc;
    }
    if (p.different || p.quantity == Q::kOther) {
      std::vector<int> others;
      for (int d : all) {
        const bool named = std::any_of(mentions_.begin(), mentions_.end(), [&](const Mention& m) {
          return m.kind == Mention::Kind::kDrawer &&
                 m.location.choice == Location::Choice::kNamed &&
                 std::find(m.location.drawers.begin(), m.location.drawers.end(), d) !=
                     m.location.drawers.end();
        });
        if (!named) others.push_back(d);
      }
      if (others.empty())
        UnknownObject(fmt::format("'{}': every drawer of the scene was named before", p.words));
      loc = DrawerLocation(others);
      loc.choice = Location::Choice::kSame;
      loc.different = p.different;
      return loc;
    }
    if ((p.same && !LastMention({Mention::Kind::kDrawer})) || p.quantity == Q::kIndefinite) {
      loc = DrawerLocation(all);
      loc.choice = Location::Choice::kSame;
      return loc;
    }
    return std::nullopt;
  }

  Location ResolveLocation(const RelationPhrase& r) const {
    const EntityPhrase& p = r.location;
    switch (p.kind) {
      case EntityPhrase::Kind::kDrawer: {
        if (p.drawers.empty()) {
          if (auto chosen = ChosenDrawers(p)) return *chosen;
          return TheDrawer(p.words);
        }
        std::vector<int> ds;
        for (const std::string& name : p.drawers) ds.push_back(DrawerIndexOrFail(name));
        return DrawerLocation(ds);
      }
      case EntityPhrase::Kind::kPlace: {
        Location loc;
        if (p.place == "its_place") {  // where the object named last is now
          const Mention* m = LastMention({Mention::Kind::kObject}, true);
          if (!m || m->terms.size() != 1 || m->terms[0].object < 0)
            Unparsable(fmt::format("'{} {}': whose place?", r.preposition, p.words));
          loc.places = {state_.places[m->terms[0].object]};
          return loc;
        }
        loc.places = PlacesOf(p.place);
        loc.chest = p.place == "chest";
        return loc;
      }
      case EntityPhrase::Kind::kObject: {
        if (r.preposition != "next to") break;
        // "next to the sugar": where the sugar is, or is to go.
        const std::vector<int> candidates = RawCandidates(WithNoun(p));
        if (candidates.size() != 1)
          Unparsable(fmt::format("'{} {}': which one?", r.preposition, p.words));
        Location loc;
        auto it = destination_of_.find(candidates[0]);
        loc.places = it != destination_of_.end() ? it->second
                                                 : std::vector<int>{state_.places[candidates[0]]};
        return loc;
      }
      case EntityPhrase::Kind::kIt:
      case EntityPhrase::Kind::kImplicit: {
        if (r.preposition == "on top of") {
          // "on top of it": of the chest when only a drawer can be meant; with an object named
          // too, "it" may be that object, and the skills do not stack objects.
          if (LastMention({Mention::Kind::kObject})) {
            Unparsable(fmt::format(
                "'{} it' may mean on top of an object, which the skills cannot do; say 'on top "
                "of the chest' or another place",
                r.preposition));
          }
          Location loc;
          loc.places = {kPlaceIdChestTop};
          return loc;
        }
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
      case EntityPhrase::Kind::kThem:
        break;
    }
    Unparsable(fmt::format("'{} {}' is not a place", r.preposition, p.words));
  }

  void MentionLocation(const Location& loc) {
    Mention m;
    m.kind = loc.drawers.empty() ? Mention::Kind::kPlace : Mention::Kind::kDrawer;
    m.location = loc;
    // A drawer left to the planner is not mentioned: ties among the choices go to drawers the
    // instruction names elsewhere, then to the scene's order.
    if (loc.choice == Location::Choice::kNamed) {
      for (int d : loc.drawers) Rank(goal_.drawer_rank[d]);
    }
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
        const std::string& body = world_.objects()[o];
        const bool colour = p.attribute_bodies.empty() ||
                            std::find(p.attribute_bodies.begin(), p.attribute_bodies.end(), body) !=
                                p.attribute_bodies.end();
        if (ClassMatches(p.noun_class, body) && colour) out.push_back(static_cast<int>(o));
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
                     std::vector<int>& variables, bool partitioned = false) const {
    for (size_t i = 0; i < mentions_.size(); ++i) {
      const Mention& m = mentions_[i];
      if (m.kind != Mention::Kind::kObject || m.noun != noun) continue;
      // "both blocks ..., put one on the chest and the other in the top drawer": once one of a
      // group is picked, "the other" is the rest of the group, not outside it.
      if (partitioned && m.terms.size() > 1 &&
          std::any_of(mentions_.begin() + i + 1, mentions_.end(), [&](const Mention& later) {
            return later.kind == Mention::Kind::kObject && later.noun == noun &&
                   later.terms.size() == 1;
          }))
        continue;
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

  std::string NamesOf(const std::vector<int>& objects, const char* last = " and ") const {
    std::string out;
    for (size_t i = 0; i < objects.size(); ++i) {
      if (i) out += i + 1 == objects.size() ? last : ", ";
      out += world_.objects()[objects[i]];
    }
    return out.empty() ? "none" : out;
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
        q.noun_class = it->noun_class;
        q.default_destination = it->default_destination;
        return q;
      }
    }
    // "the red one" with nothing named before: any object of that colour.
    if (!p.attribute.empty()) {
      EntityPhrase q = p;
      q.noun = "thing";
      q.noun_class = "any";
      return q;
    }
    Unparsable(fmt::format("'{}': one what?", p.words));
  }

  // Drawers a phrase without names means: "the drawers", "both drawers", "each one" are the
  // drawers mentioned (every drawer when fewer than two were); "two drawers" the first two.
  std::vector<int> UnnamedDrawers(const EntityPhrase& p) const {
    std::vector<int> out;
    if (p.quantity == EntityPhrase::Quantity::kCount) {
      for (int d = 0; d < static_cast<int>(world_.drawers().size()) && d < p.count; ++d)
        out.push_back(d);
      if (static_cast<int>(out.size()) < p.count)
        UnknownObject(fmt::format("'{}': the scene has {} drawers", p.words, out.size()));
      return out;
    }
    for (const Mention& m : mentions_) {
      if (m.kind != Mention::Kind::kDrawer) continue;
      for (int d : m.location.drawers) {
        if (std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
      }
    }
    if (out.size() < 2) {
      out.clear();
      for (int d = 0; d < static_cast<int>(world_.drawers().size()); ++d) out.push_back(d);
    }
    if (out.empty()) UnknownObject("the scene has no drawers");
    return out;
  }

  Objects ResolveObject(const EntityPhrase& phrase, VerbClass verb,
                        const std::vector<Location>& selectors, bool objects_only = false) {
    using Q = EntityPhrase::Quantity;
    Consume(phrase.tokens);
    const bool drawer_verb = verb == VerbClass::kOpen || verb == VerbClass::kClose;
    // "shut that one", "closing each one": with a drawer verb a bare "one" is a drawer.
    EntityPhrase bare = phrase;
    if (drawer_verb && phrase.kind == EntityPhrase::Kind::kObject && phrase.noun.empty()) {
      bare.kind = EntityPhrase::Kind::kDrawer;
    }
    const EntityPhrase p = WithNoun(bare);
    Objects out;
    switch (p.kind) {
      case EntityPhrase::Kind::kDrawer: {
        out.is_drawer = true;
        if (p.drawers.empty() && (p.quantity == Q::kAll || p.quantity == Q::kCount)) {
          Location loc = DrawerLocation(UnnamedDrawers(p));
          out.drawers = loc.drawers;
          MentionLocation(loc);
          return out;
        }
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
        // "pick up each block and put it in the drawer": "it" is every one of them.
        if (!drawer_slot) {
          const Mention* last = LastMention({Mention::Kind::kObject});
          if (last && last->distributive) {
            out.terms = last->terms;
            return out;
          }
        }
        const Mention* m = drawer_slot ? LastMention({Mention::Kind::kDrawer})
                           : either && !objects_only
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
    std::vector<int> candidates = RawCandidates(p);
    if (candidates.empty())
      UnknownObject(Candidates((p.attribute.empty() ? "" : p.attribute + " ") + p.noun));
    // "every box except the sugar".
    for (const EntityPhrase& x : p.excluded) {
      Consume(x.tokens);
      EntityPhrase named = x;  // "every block but the red one": a block
      if (named.kind == EntityPhrase::Kind::kObject && named.noun.empty()) {
        named.noun = p.noun;
        named.noun_class = p.noun_class;
      }
      const std::vector<int> out_of = RawCandidates(WithNoun(named));
      if (out_of.empty()) {
        UnknownObject(Candidates((named.attribute.empty() ? "" : named.attribute + " ") +
                                 WithNoun(named).noun));
      }
      candidates.erase(
          std::remove_if(
              candidates.begin(), candidates.end(),
              [&](int o) { return std::find(out_of.begin(), out_of.end(), o) != out_of.end(); }),
          candidates.end());
    }
    if (candidates.empty()) UnknownObject(fmt::format("'{}': nothing is left", p.words));
    // Descriptions ("the block in the top drawer") narrow the candidates; when none fits, the
    // description may be stale (the goal may hold already), so it is dropped.
    std::vector<int> fitting;
    for (int o : candidates) {
      bool ok = true;
      for (const Location& s : selectors) ok = ok && (s.current || ObjectAt(o, s));
      if (ok) fitting.push_back(o);
    }
    const bool generic = p.noun_class == "any";
    if (generic) {
      // A generic noun is only what the context makes it: the descriptions, then what the
      // skills can bring to the destination; never a stale description dropped.
      if (fitting.empty()) {
        UnknownObject(fmt::format("'{}': no object of the scene fits (objects: {})", p.words,
                                  NamesOf(candidates)));
      }
      if (!clause_destination_.empty()) {
        std::vector<int> movable;
        for (int o : fitting) {
          if (SomeSkillPuts(world_, state_, o, clause_destination_)) movable.push_back(o);
        }
        if (movable.empty()) {
          NoPlan(fmt::format("'{}': no skill puts any of {} there", p.words, NamesOf(fitting)));
        }
        // "everything" is every object that fits: one no skill can bring there is an error,
        // not left out.
        if ((p.quantity == Q::kAll || p.quantity == Q::kCount) && movable.size() < fitting.size()) {
          std::vector<int> stuck;
          for (int o : fitting) {
            if (std::find(movable.begin(), movable.end(), o) == movable.end()) stuck.push_back(o);
          }
          NoPlan(fmt::format("'{}': no skill puts {} there", p.words, NamesOf(stuck)));
        }
        fitting = movable;
      }
    }
    if (fitting.empty()) fitting = candidates;

    std::vector<ObjectTerm> terms;
    auto need = [&](int n) {
      if (static_cast<int>(candidates.size()) < n) {
        UnknownObject(fmt::format("the instruction names {} {}s; the scene has {}", n, p.noun,
                                  candidates.size()));
      }
      if (static_cast<int>(fitting.size()) < n) fitting = candidates;
    };
    std::vector<int> earlier_objects, earlier_variables;
    EarlierOfNoun(p.noun, earlier_objects, earlier_variables, p.quantity == Q::kOther);
    switch (p.quantity) {
      case Q::kDefinite: {
        if (fitting.size() == 1) {
          terms.push_back({fitting[0], -1});
          break;
        }
        if (generic && earlier_objects.empty() && earlier_variables.empty()) {
          Unparsable(fmt::format("'{}' is ambiguous: it could be {}; name the object", p.words,
                                 NamesOf(fitting, " or ")));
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
        // "both blocks except the blue one": the count is of the set before the exclusion.
        const int n =
            p.count > 0 && p.excluded.empty() ? p.count : static_cast<int>(fitting.size());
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
    m.noun_class = p.noun_class;
    m.default_destination = p.default_destination;
    m.plural = p.plural || terms.size() > 1;
    m.distributive = p.distributive;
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

  void Ground(const ClauseParse& clause, std::vector<GoalLiteral>& literals) {
    // "leave both open", "close them": with a drawer verb or state, "them" are the drawers named.
    ClauseParse c = clause;
    if (!c.objects.empty() && c.objects[0].kind == EntityPhrase::Kind::kThem &&
        (c.verb == VerbClass::kOpen || c.verb == VerbClass::kClose ||
         (c.verb == VerbClass::kLeave && c.state)) &&
        LastMention({Mention::Kind::kDrawer, Mention::Kind::kObject}) &&
        LastMention({Mention::Kind::kDrawer, Mention::Kind::kObject})->kind ==
            Mention::Kind::kDrawer) {
      c.objects[0].kind = EntityPhrase::Kind::kDrawer;
      c.objects[0].quantity = EntityPhrase::Quantity::kAll;
    }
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
                   c.verb == VerbClass::kSlide || c.verb == VerbClass::kLeave ||
                   c.verb == VerbClass::kEmpty) {
          const Mention* m = LastMention({Mention::Kind::kDrawer, Mention::Kind::kObject}, true);
          // "leave it on the chest": a place, not a drawer state, is said of an object.
          const bool placed = c.verb == VerbClass::kLeave && !c.state && !c.relations.empty();
          acts_on_drawer = m && m->kind == Mention::Kind::kDrawer && !placed;
        }
      } else if (first.kind == EntityPhrase::Kind::kObject && first.noun.empty() &&
                 (c.verb == VerbClass::kOpen || c.verb == VerbClass::kClose)) {
        acts_on_drawer = true;  // "shut that one"
      }
    }
    VerbClass verb = c.verb;
    if (verb == VerbClass::kEmpty) {
      const bool container =
          !c.objects.empty() &&
          (acts_on_drawer || c.objects.front().kind == EntityPhrase::Kind::kPlace);
      if (container) {
        GroundEmpty(c, literals);
        return;
      }
      verb = VerbClass::kTake;  // "unload both blocks from the drawer"
    }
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
    clause_objects_.clear();
    for (const EntityPhrase& p : c.objects) {
      if (p.kind == EntityPhrase::Kind::kObject && !p.noun.empty()) {
        for (int o : RawCandidates(p)) clause_objects_.push_back(o);
      }
    }
    std::vector<Location> locations;
    for (const RelationPhrase& r : c.relations) locations.push_back(ResolveLocation(r));

    // Roles of the location phrases: descriptions of the object (selectors), sources, destinations.
    std::vector<Role> roles(c.relations.size(), Role::kSelector);
    int first_strong = -1;
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (c.relations[i].role == RelationPhrase::Role::kDestination && first_strong < 0) {
        first_strong = static_cast<int>(i);
      }
    }
    std::vector<int> raw;
    const EntityPhrase* named = nullptr;  // "the block ... with the one in the drawer"
    for (const EntityPhrase& p : c.objects) {
      EntityPhrase q = p;
      if (q.kind == EntityPhrase::Kind::kObject && q.noun.empty() && named) {
        q.noun = named->noun;
        q.noun_class = named->noun_class;
      }
      if (q.kind == EntityPhrase::Kind::kObject && !q.noun.empty()) named = &p;
      if (q.kind == EntityPhrase::Kind::kObject && q.noun.empty() &&
          !LastMention({Mention::Kind::kObject}))
        continue;
      for (int o : RawCandidates(WithNoun(q))) raw.push_back(o);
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
      } else if (verb == VerbClass::kExchange || verb == VerbClass::kReplace) {
        roles[i] = Role::kSelector;
      } else if (verb == VerbClass::kSweep) {  // "the dirt on the table": only into the dustpan
        const auto& places = locations[i].places;
        roles[i] = std::find(places.begin(), places.end(), kPlaceIdDustpan) != places.end()
                       ? Role::kDestination
                       : Role::kSelector;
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

    // "take the block out" (after a drawer was named): out of that drawer, so a block in it.
    std::optional<Location> implicit_source;
    if (verb == VerbClass::kTake && c.direction_out &&
        std::none_of(roles.begin(), roles.end(), [](Role r) { return r != Role::kSelector; })) {
      if (const Mention* m = LastMention({Mention::Kind::kDrawer, Mention::Kind::kPlace}))
        implicit_source = m->location;
    }
    // Where the clause puts things, for generic nouns ("put the item in the cupboard").
    clause_destination_.clear();
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (roles[i] != Role::kDestination) continue;
      clause_destination_ = clause_destination_.empty()
                                ? locations[i].places
                                : Intersect(clause_destination_, locations[i].places);
    }
    // Objects, each with the descriptions that apply to it.
    std::vector<Objects> objects;
    for (size_t k = 0; k < c.objects.size(); ++k) {
      std::vector<Location> selectors;
      for (size_t i = 0; i < c.relations.size(); ++i) {
        if (roles[i] == Role::kDestination) continue;
        if ((verb == VerbClass::kExchange || verb == VerbClass::kReplace) &&
            c.relations[i].after_object != static_cast<int>(k) + 1)
          continue;
        selectors.push_back(locations[i]);
        Consume(c.relations[i]);
      }
      if (implicit_source) selectors.push_back(*implicit_source);
      objects.push_back(ResolveObject(c.objects[k], verb, selectors, /*objects_only=*/true));
      if (objects.back().is_drawer) {
        Unparsable(fmt::format("'{}': a drawer can only be opened or closed", c.text));
      }
    }
    for (size_t i = 0; i < c.relations.size(); ++i) MentionLocation(locations[i]);
    // "..., starting with the sugar": that object comes before everything else.
    for (const EntityPhrase& p : c.leading) {
      const std::vector<int> first = RawCandidates(WithNoun(p));
      if (first.size() != 1) Unparsable(fmt::format("'starting with {}': which one?", p.words));
      Consume(p.tokens);
      goal_.object_rank[first[0]] = --leading_rank_;
    }

    if (c.respectively) {
      GroundRespectively(c, verb, objects, roles, locations, literals);
      return;
    }
    // Destination: the intersection of the destination phrases.
    std::optional<std::vector<int>> destination;
    bool into_chest = false;
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (roles[i] != Role::kDestination) continue;
      // An exchange or a replacement puts things where the other one was: a destination
      // beside it has no meaning and stays unused (the guard names it).
      if (verb != VerbClass::kExchange && verb != VerbClass::kReplace) Consume(c.relations[i]);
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
      for (const RelationPhrase& r : c.relations) Consume(r);  // "the dirt on the table"
      if (objects.empty()) {
        if (world_.dirt_total() == 0) UnknownObject("the scene has no dirt to sweep");
        Rank(goal_.dirt_rank);
        Objects dirt;
        dirt.dirt = true;
        objects.push_back(dirt);
      }
      if (!destination) destination = PlacesOf("dustpan");
    }

    // "I need the block out of the bottom drawer": a state with only a source is a take.
    // So is "bring the broom out of the cabinet": a move with a source and no destination.
    if ((verb == VerbClass::kLeave || verb == VerbClass::kMove) && !destination &&
        std::any_of(roles.begin(), roles.end(), [](Role r) { return r == Role::kSource; })) {
      verb = VerbClass::kTake;
    }
    switch (verb) {
      case VerbClass::kMove:
      case VerbClass::kSweep:
      case VerbClass::kLeave: {
        if (objects.empty()) Unparsable(fmt::format("'{}': {} what?", c.text, c.verb_word));
        if (!destination && c.stay && verb == VerbClass::kLeave) {
          // "leave the dirt where it is": each object stays at its place (dirt needs nothing).
          Consume(c.stay_tokens);
          for (const Objects& o : objects) {
            for (const ObjectTerm& t : o.terms) {
              if (t.object < 0) Unparsable(fmt::format("'{}': which one stays?", c.text));
              literals.push_back(InLiteral(t, {state_.places[t.object]}));
            }
          }
          return;
        }
        if (!destination) {
          // "throw away the rubbish": where the lexicon says it goes.
          std::string place;
          for (const EntityPhrase& p : c.objects) {
            const EntityPhrase q = WithNoun(p);
            if (q.kind == EntityPhrase::Kind::kObject && !q.default_destination.empty())
              place = q.default_destination;
          }
          if (const Mention* m = LastMention({Mention::Kind::kObject});
              place.empty() && m && c.objects.size() == 1 &&
              c.objects[0].kind == EntityPhrase::Kind::kIt) {
            place = m->default_destination;
          }
          const bool back = c.direction_in && c.relations.empty() && verb == VerbClass::kMove;
          if (back) {
            // "put the broom back": each object where it is when the instruction is given.
            for (const Objects& o : objects) {
              for (const ObjectTerm& t : o.terms) {
                if (t.object < 0 || o.dirt) Unparsable(fmt::format("'{}': back where?", c.text));
                literals.push_back(InLiteral(t, {state_.places[t.object]}));
              }
            }
            return;
          }
          if (!place.empty() && verb != VerbClass::kLeave) {  // "leave the dirt": not swept
            destination = PlacesOf(place);
          } else if (const Mention* m =
                         LastMention({Mention::Kind::kDrawer, Mention::Kind::kPlace});
                     m && verb != VerbClass::kLeave) {
            destination = m->location.places;  // "open the drawer, insert the block"
          } else {
            Unparsable(fmt::format("'{}' does not say where to", c.text));
          }
        }
        // "put one block in each of the middle and top drawers": one per drawer.
        for (size_t i = 0; i < c.relations.size(); ++i) {
          const Location& loc = locations[i];
          if (roles[i] != Role::kDestination || !c.relations[i].location.distributive ||
              loc.drawers.size() < 2 || objects.size() != 1 || objects[0].terms.size() != 1 ||
              objects[0].terms[0].variable < 0) {
            continue;
          }
          const int first = objects[0].terms[0].variable;
          std::vector<int> distinct = {first};
          for (size_t k = 0; k < loc.drawers.size(); ++k) {
            ObjectTerm t = objects[0].terms[0];
            if (k > 0) {
              const GoalVariable& v = goal_.variables[first];
              t.variable = NewVariable(v.noun, v.domain, distinct, v.excluded);
              distinct.push_back(t.variable);
              RankTerm(t);
            }
            literals.push_back(InLiteral(t, {world_.DrawerPlaceIndex(loc.drawers[k])}));
          }
          return;
        }
        // "..., not the top drawer": the destination without it.
        for (const EntityPhrase& x : c.excluded_places) {
          Consume(x.tokens);
          RelationPhrase r;
          r.preposition = "not";
          r.location = x;
          const Location out = ResolveLocation(r);
          destination->erase(std::remove_if(destination->begin(), destination->end(),
                                            [&](int p) {
                                              return std::find(out.places.begin(), out.places.end(),
                                                               p) != out.places.end();
                                            }),
                             destination->end());
          if (destination->empty()) {
            Unparsable(
                fmt::format("'{}': excluding '{}' leaves nowhere to put it", c.text, x.words));
          }
        }
        // "in different drawers", "in the same drawer", "in the top and bottom drawers" (as many
        // drawers as objects): the planner chooses which object goes where.
        for (size_t i = 0; i < c.relations.size(); ++i) {
          if (roles[i] != Role::kDestination) continue;
          Location loc = locations[i];
          loc.places = *destination;
          loc.drawers.erase(
              std::remove_if(loc.drawers.begin(), loc.drawers.end(),
                             [&](int d) {
                               return std::find(destination->begin(), destination->end(),
                                                world_.DrawerPlaceIndex(d)) == destination->end();
                             }),
              loc.drawers.end());
          if (loc.choice == Location::Choice::kNamed && loc.drawers.size() >= 2 &&
              c.relations[i].location.plural && !c.relations[i].location.distributive &&
              TermCount(objects) == loc.drawers.size()) {
            loc.choice = Location::Choice::kDistinct;
          }
          if (loc.choice != Location::Choice::kNamed) {
            GroundChoice(c, objects, loc, literals);
            return;
          }
        }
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
          if (implicit_source) {
            sources = implicit_source->places;
          } else {
            current = true;
          }
        }
        // "fetch the block in the top drawer": taking something from a container takes it out.
        if (sources.empty() && !current) {
          for (size_t i = 0; i < c.relations.size(); ++i) {
            if (roles[i] != Role::kSelector) continue;
            for (int p : locations[i].places) {
              if (IsContainer(p)) sources.push_back(p);
            }
          }
        }
        for (const Objects& o : objects) {
          if (o.dirt) Unparsable(fmt::format("'{}': dirt is swept, not taken", c.text));
          for (const ObjectTerm& t : o.terms) {
            GoalLiteral l;
            l.term = t;
            const bool in_container = t.object >= 0 && IsContainer(state_.places[t.object]);
            if (sources.empty() && !current && in_container) {
              l.kind = GoalLiteral::Kind::kObjectNotIn;  // "fetch the broom" (in the cupboard)
              l.places = {state_.places[t.object]};
            } else if (!sources.empty() || current) {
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
        if (state_.places[terms[0].object] == state_.places[terms[1].object]) {
          Unparsable(fmt::format("'{}': {} and {} are both at {} now; there is nothing to exchange",
                                 c.text, world_.objects()[terms[0].object],
                                 world_.objects()[terms[1].object],
                                 world_.places()[state_.places[terms[0].object]]));
        }
        // What is inside a container comes out first, making room (mention order breaks ties).
        const bool second_first = IsContainer(state_.places[terms[1].object]) &&
                                  !IsContainer(state_.places[terms[0].object]);
        int& r0 = goal_.object_rank[terms[0].object];
        int& r1 = goal_.object_rank[terms[1].object];
        if (second_first != (r1 < r0)) std::swap(r0, r1);
        literals.push_back(InLiteral(terms[0], {state_.places[terms[1].object]}));
        literals.push_back(InLiteral(terms[1], {state_.places[terms[0].object]}));
        return;
      }
      case VerbClass::kReplace: {
        // "replace the sugar with the spam": the spam goes where the sugar is, the sugar out.
        std::vector<ObjectTerm> terms;
        for (const Objects& o : objects) {
          for (const ObjectTerm& t : o.terms) terms.push_back(t);
        }
        if (terms.size() != 2 || terms[0].object < 0 || terms[1].object < 0) {
          Unparsable(fmt::format("'{}': replace one named object with another", c.text));
        }
        const int place = state_.places[terms[0].object];
        GoalLiteral out;
        out.kind = GoalLiteral::Kind::kObjectNotIn;
        out.term = terms[0];
        out.places = {place};
        literals.push_back(out);
        literals.push_back(InLiteral(terms[1], {place}));
        return;
      }
      default:
        break;
    }
    Unparsable(fmt::format("'{}': cannot {} that", c.text, c.verb_word));
  }

  static size_t TermCount(const std::vector<Objects>& objects) {
    size_t n = 0;
    for (const Objects& o : objects) n += o.terms.size() + (o.dirt ? 1 : 0);
    return n;
  }

  // Every object of the clause into the drawers `loc` leaves to the planner: pairwise apart
  // (kDistinct, or "a different drawer" said of several objects) or all together (kSame).
  void GroundChoice(const ClauseParse& c, const std::vector<Objects>& objects, const Location& loc,
                    std::vector<GoalLiteral>& literals) {
    std::vector<ObjectTerm> terms;
    for (const Objects& o : objects) {
      if (o.dirt) Unparsable(fmt::format("'{}': dirt is swept into the dustpan", c.text));
      for (const ObjectTerm& t : o.terms) terms.push_back(t);
    }
    const bool apart =
        loc.choice == Location::Choice::kDistinct || (loc.different && terms.size() > 1);
    if (apart && terms.size() < 2) {
      Unparsable(
          fmt::format("'{}': different drawers need two or more objects to keep apart, "
                      "and the clause names one",
                      c.text));
    }
    if (apart && loc.count > 0 && static_cast<size_t>(loc.count) != terms.size()) {
      Unparsable(
          fmt::format("'{}': {} drawers for {} objects; each object goes into its own "
                      "drawer, so say as many drawers as objects",
                      c.text, loc.count, terms.size()));
    }
    if (apart && terms.size() > loc.drawers.size()) {
      NoPlan(fmt::format("'{}': {} objects cannot go into {} different drawers", c.text,
                         terms.size(), loc.drawers.size()));
    }
    for (auto it = mentions_.rbegin(); it != mentions_.rend(); ++it) {
      if (it->kind != Mention::Kind::kDrawer) continue;
      if (it->location.choice != Location::Choice::kNamed) it->location.chosen_for = terms;
      break;
    }
    auto relate = [&](const ObjectTerm& t, const ObjectTerm& other, bool together) {
      GoalLiteral l;
      l.kind = together ? GoalLiteral::Kind::kObjectWith : GoalLiteral::Kind::kObjectApart;
      l.term = t;
      l.other = other;
      literals.push_back(l);
    };
    for (size_t j = 0; j < terms.size(); ++j) {
      literals.push_back(InLiteral(terms[j], loc.places));
      for (const ObjectTerm& a : loc.anchor_with) relate(terms[j], a, true);
      for (const ObjectTerm& a : loc.anchor_apart) relate(terms[j], a, false);
      for (size_t i = 0; i < j; ++i) {
        if (!apart && i > 0) break;  // together: each with the first
        GoalLiteral l;
        l.kind = apart ? GoalLiteral::Kind::kObjectApart : GoalLiteral::Kind::kObjectWith;
        l.term = terms[j];
        l.other = terms[i];
        literals.push_back(l);
      }
    }
  }

  // "put the red and the blue block in the top and bottom drawers respectively", "take the
  // blocks out of the middle and top drawers respectively": the k-th object with the k-th place
  // named (a phrase naming several drawers gives one place per drawer). A set of objects ("the
  // blocks") comes out of the sources by where each one is.
  void GroundRespectively(const ClauseParse& c, VerbClass verb, const std::vector<Objects>& objects,
                          const std::vector<Role>& roles, const std::vector<Location>& locations,
                          std::vector<GoalLiteral>& literals) {
    Consume(c.respectively_tokens);
    const bool has_destination =
        std::find(roles.begin(), roles.end(), Role::kDestination) != roles.end();
    const bool out = (verb == VerbClass::kTake || verb == VerbClass::kEmpty) && !has_destination;
    std::vector<ObjectTerm> terms;
    for (const Objects& o : objects) {
      if (o.dirt) Unparsable(fmt::format("'{}': dirt cannot be paired with a place", c.text));
      for (const ObjectTerm& t : o.terms) terms.push_back(t);
    }
    std::vector<std::vector<int>> slots;
    std::vector<std::string> slot_names;
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (roles[i] != (out ? Role::kSource : Role::kDestination)) continue;
      Consume(c.relations[i]);
      if (locations[i].drawers.size() > 1) {
        for (int d : locations[i].drawers) {
          slots.push_back({world_.DrawerPlaceIndex(d)});
          slot_names.push_back(world_.drawers()[d] + " drawer");
        }
      } else {
        slots.push_back(locations[i].places);
        slot_names.push_back(c.relations[i].location.words);
      }
    }
    // One set of objects taken out of several places: each place gives the one that is in it.
    if (out && objects.size() == 1 && terms.size() == slots.size() && slots.size() >= 2) {
      std::vector<ObjectTerm> paired;
      for (size_t k = 0; k < slots.size(); ++k) {
        std::vector<ObjectTerm> inside;
        for (const ObjectTerm& t : terms) {
          if (t.object < 0) Unparsable(fmt::format("'{}': say which objects", c.text));
          if (std::find(slots[k].begin(), slots[k].end(), state_.places[t.object]) !=
              slots[k].end())
            inside.push_back(t);
        }
        if (inside.size() != 1) {
          Unparsable(
              fmt::format("'{}': 'respectively' needs exactly one of them in the {}, "
                          "and {} {} there",
                          c.text, slot_names[k], inside.size(), inside.size() == 1 ? "is" : "are"));
        }
        paired.push_back(inside[0]);
      }
      terms = paired;
    }
    if (terms.size() != slots.size() || terms.size() < 2) {
      std::string names;
      for (const std::string& n : slot_names) names += (names.empty() ? "" : ", ") + n;
      Unparsable(fmt::format(
          "'respectively' pairs each object with one place, in order, but '{}' names {} "
          "object{} (that fit its description) and {} place{} ({}); name as many places as "
          "objects",
          c.text, terms.size(), terms.size() == 1 ? "" : "s", slots.size(),
          slots.size() == 1 ? "" : "s", names.empty() ? "none" : names));
    }
    // The pairs are handled in the order written.
    std::vector<int> ranks;
    for (const ObjectTerm& t : terms) {
      ranks.push_back(t.object >= 0 ? goal_.object_rank[t.object]
                                    : goal_.variable_rank[t.variable]);
    }
    std::sort(ranks.begin(), ranks.end());
    for (size_t k = 0; k < terms.size(); ++k) {
      (terms[k].object >= 0 ? goal_.object_rank[terms[k].object]
                            : goal_.variable_rank[terms[k].variable]) = ranks[k];
      if (out) {
        GoalLiteral l;
        l.kind = GoalLiteral::Kind::kObjectNotIn;
        l.term = terms[k];
        l.places = slots[k];
        literals.push_back(l);
      } else {
        literals.push_back(InLiteral(terms[k], slots[k]));
        if (terms[k].object >= 0) destination_of_[terms[k].object] = slots[k];
      }
    }
  }

  // A place things are taken out of: a drawer or the cupboard.
  bool IsContainer(int place) const {
    if (place == kPlaceIdCupboard) return true;
    for (size_t d = 0; d < world_.drawers().size(); ++d) {
      if (world_.DrawerPlaceIndex(static_cast<int>(d)) == place) return true;
    }
    return false;
  }

  // "empty the top drawer", "empty the cupboard": everything in it comes out.
  void GroundEmpty(const ClauseParse& c, std::vector<GoalLiteral>& literals) {
    std::vector<int> places;
    for (const EntityPhrase& p : c.objects) {
      if (p.kind == EntityPhrase::Kind::kPlace) {
        Consume(p.tokens);
        Location loc;
        loc.places = PlacesOf(p.place);
        MentionLocation(loc);
        for (int q : loc.places) places.push_back(q);
        continue;
      }
      const Objects o = ResolveObject(p, VerbClass::kEmpty, {});
      if (!o.is_drawer) Unparsable(fmt::format("'{}': empty what?", c.text));
      for (int d : o.drawers) places.push_back(world_.DrawerPlaceIndex(d));
    }
    // "empty the middle drawer onto the chest", "... into the cupboard": where the contents go.
    std::optional<std::vector<int>> destination;
    for (const RelationPhrase& r : c.relations) {
      if (r.role == RelationPhrase::Role::kSource) continue;
      const Location loc = ResolveLocation(r);
      if (loc.chest && r.preposition != "on" && r.preposition != "onto" &&
          r.preposition != "upon" && r.preposition != "on top of")
        Unparsable(fmt::format("'{}': name the drawer (bottom, middle or top)", c.text));
      destination = destination ? Intersect(*destination, loc.places) : loc.places;
      Consume(r);
      MentionLocation(loc);
    }
    if (destination && destination->empty())
      Unparsable(fmt::format("'{}': the places named do not overlap", c.text));
    Mention m;
    m.kind = Mention::Kind::kObject;
    m.plural = true;
    for (int place : places) {
      for (size_t o = 0; o < world_.objects().size(); ++o) {
        if (state_.places[o] != place) continue;
        const ObjectTerm t{static_cast<int>(o), -1};
        GoalLiteral l;
        l.kind = destination ? GoalLiteral::Kind::kObjectIn : GoalLiteral::Kind::kObjectNotIn;
        l.term = t;
        l.places = destination ? *destination : std::vector<int>{place};
        literals.push_back(l);
        RankTerm(t);
        m.terms.push_back(t);
      }
    }
    if (literals.empty()) {
      // Nothing inside: the goal holds already (an empty milestone the search skips).
      GoalLiteral l;
      l.kind = GoalLiteral::Kind::kObjectNotIn;
      for (int place : places) {
        for (size_t o = 0; o < world_.objects().size(); ++o) {
          if (state_.places[o] != place) {
            l.term = {static_cast<int>(o), -1};
            l.places = {place};
            literals.push_back(l);
            return;
          }
        }
      }
      Unparsable(fmt::format("'{}': there is nothing to empty", c.text));
    }
    if (!m.terms.empty()) mentions_.push_back(m);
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
    for (const ObjectTerm& t : o.terms) {
      literals.push_back(InLiteral(t, destination));
      if (t.object >= 0) destination_of_[t.object] = destination;
    }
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
    Consume(c.state_tokens);
    // A drawer clause uses "into the chest" and bare particles ("push it in"); any other place
    // ("... and the other one in the middle drawer" carried over to "close") stays unused.
    for (size_t i = 0; i < c.relations.size(); ++i) {
      if (locations[i].chest || c.relations[i].location.kind == EntityPhrase::Kind::kImplicit)
        Consume(c.relations[i]);
    }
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
  std::map<int, std::vector<int>> destination_of_;  // object → where the goal puts it
  std::set<int> consumed_;                          // word positions the grounding used
  int leading_rank_ = 0;                 // ranks below every mention, for "starting with ..."
  std::vector<int> clause_objects_;      // candidates of the clause being grounded (named objects)
  std::vector<int> clause_destination_;  // places the clause's destination phrases name
  int next_rank_ = 0;
  std::vector<size_t> group_start_;  // per clause grounded, where its milestones start in clauses_
  bool reordered_ = false;           // a clause was moved before the one preceding it
};

}  // namespace

GroundedGoal GroundInstruction(const InstructionParse& parse, const World& world,
                               const SymbolicState& state) {
  GroundedGoal out;
  if (!parse.ok) {
    out.status = parse.status == PlanStatus::kOk ? PlanStatus::kUnparsable : parse.status;
    out.detail = parse.error;
    return out;
  }
  try {
    out.goal = Grounder(world, state).Run(parse.clauses, parse.tokens);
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
        case GoalLiteral::Kind::kObjectApart:
          out += term(l.term) + " apart from " + term(l.other);
          break;
        case GoalLiteral::Kind::kObjectWith:
          out += term(l.term) + " with " + term(l.other);
          break;
      }
    }
    out += "]";
  }
  return out;
}

}  // namespace decobench::deco
