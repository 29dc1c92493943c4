#include <decobench/deco/symbolic_planner.h>
#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <unordered_map>

namespace decobench::deco {
namespace {

// A goal with its variables replaced by objects, and which literals must hold at the end.
struct BoundGoal {
  struct Literal {
    GoalLiteral::Kind kind = GoalLiteral::Kind::kObjectIn;
    int object = -1;
    int other = -1;  // kObjectApart, kObjectWith
    std::vector<int> places;
    int drawer = -1;
    DrawerState drawer_state = DrawerState::kClosed;
  };
  std::vector<std::vector<Literal>> clauses;
  std::vector<Literal> final_literals;
};

// Drawer d and object o are different fluents; dirt is its own.
int FluentOf(const BoundGoal::Literal& l) {
  switch (l.kind) {
    case GoalLiteral::Kind::kDrawerIs:
      return -2 - l.drawer;
    case GoalLiteral::Kind::kAllDirtInDustpan:
      return -1;
    default:
      return l.object;
  }
}

BoundGoal Bind(const Goal& goal, const std::vector<int>& assignment) {
  BoundGoal out;
  for (const GoalClause& clause : goal.clauses) {
    std::vector<BoundGoal::Literal> lits;
    for (const GoalLiteral& l : clause.literals) {
      BoundGoal::Literal b;
      b.kind = l.kind;
      b.object = l.term.variable >= 0 ? assignment[l.term.variable] : l.term.object;
      b.other = l.other.variable >= 0 ? assignment[l.other.variable] : l.other.object;
      b.places = l.places;
      b.drawer = l.drawer;
      b.drawer_state = l.drawer_state;
      lits.push_back(std::move(b));
    }
    out.clauses.push_back(std::move(lits));
  }
  // A later clause about the same drawer or object overrides an earlier one at the end.
  for (size_t i = 0; i < out.clauses.size(); ++i) {
    for (const BoundGoal::Literal& l : out.clauses[i]) {
      bool overridden = false;
      for (size_t j = i + 1; j < out.clauses.size() && !overridden; ++j) {
        for (const BoundGoal::Literal& later : out.clauses[j]) {
          if (FluentOf(later) == FluentOf(l)) overridden = true;
        }
      }
      if (!overridden) out.final_literals.push_back(l);
    }
  }
  return out;
}

bool Holds(const BoundGoal::Literal& l, const SymbolicState& s) {
  switch (l.kind) {
    case GoalLiteral::Kind::kObjectIn:
      return std::find(l.places.begin(), l.places.end(), s.places[l.object]) != l.places.end();
    case GoalLiteral::Kind::kObjectNotIn:
      return std::find(l.places.begin(), l.places.end(), s.places[l.object]) == l.places.end();
    case GoalLiteral::Kind::kDrawerIs:
      return s.drawers[l.drawer] == l.drawer_state;
    case GoalLiteral::Kind::kAllDirtInDustpan:
      return s.all_dirt_in_dustpan;
    case GoalLiteral::Kind::kHeld:
      return s.held == l.object;
    case GoalLiteral::Kind::kObjectApart:
      return s.places[l.object] != s.places[l.other];
    case GoalLiteral::Kind::kObjectWith:
      return s.places[l.object] == s.places[l.other];
  }
  return false;
}

bool AllHold(const std::vector<BoundGoal::Literal>& lits, const SymbolicState& s) {
  for (const auto& l : lits) {
    if (!Holds(l, s)) return false;
  }
  return true;
}

int Advance(const BoundGoal& goal, const SymbolicState& s, int progress) {
  while (progress < static_cast<int>(goal.clauses.size()) && AllHold(goal.clauses[progress], s))
    ++progress;
  return progress;
}

bool Reached(const BoundGoal& goal, const SymbolicState& s, int progress) {
  return progress == static_cast<int>(goal.clauses.size()) && AllHold(goal.final_literals, s);
}

struct Node {
  SymbolicState state;
  int progress = 0;
  int parent = -1;
  int action = -1;
};

// "drawer top open", "block_a in drawer:top", for messages.
std::string DescribeLiteral(const BoundGoal::Literal& l, const World& world) {
  std::string places;
  for (size_t i = 0; i < l.places.size(); ++i)
    places += (i ? "|" : "") + world.places()[l.places[i]];
  switch (l.kind) {
    case GoalLiteral::Kind::kObjectIn:
      return world.objects()[l.object] + " in " + places;
    case GoalLiteral::Kind::kObjectNotIn:
      return world.objects()[l.object] + " not in " + places;
    case GoalLiteral::Kind::kDrawerIs:
      return fmt::format("drawer {} {}", world.drawers()[l.drawer],
                         DrawerStateName(l.drawer_state));
    case GoalLiteral::Kind::kAllDirtInDustpan:
      return "all dirt in the dustpan";
    case GoalLiteral::Kind::kHeld:
      return world.objects()[l.object] + " held";
    case GoalLiteral::Kind::kObjectApart:
      return world.objects()[l.object] + " not where " + world.objects()[l.other] + " is";
    case GoalLiteral::Kind::kObjectWith:
      return world.objects()[l.object] + " where " + world.objects()[l.other] + " is";
  }
  return "?";
}

// Why no plan exists, in the skills' words: the first set of facts the goal asks for together
// (a milestone, or the end state) that no reachable state has, and, when each fact alone is
// reachable, the skill whose precondition keeps them apart ("open_drawer needs every other
// drawer closed"). Empty when the reason is not that simple.
std::string ExplainNoPlan(const World& world, const SymbolicState& start, const Goal& goal,
                          const std::vector<int>& assignment,
                          const std::vector<GroundedAction>& actions,
                          const std::vector<SkillSchema>& skills) {
  constexpr size_t kMaxStates = 20000;
  std::vector<SymbolicState> reachable = {start};
  std::unordered_map<std::uint64_t, std::vector<size_t>> seen;
  seen[HashState(start)].push_back(0);
  for (size_t i = 0; i < reachable.size() && reachable.size() < kMaxStates; ++i) {
    for (const GroundedAction& action : actions) {
      const SkillSchema& skill = skills[action.skill];
      if (!skill.applicable(world, reachable[i], action.args)) continue;
      SymbolicState next = reachable[i];
      skill.apply(world, next, action.args);
      auto& bucket = seen[HashState(next)];
      if (std::any_of(bucket.begin(), bucket.end(), [&](size_t k) { return reachable[k] == next; }))
        continue;
      bucket.push_back(reachable.size());
      reachable.push_back(std::move(next));
    }
  }
  const BoundGoal bound = Bind(goal, assignment);
  std::vector<std::pair<std::vector<BoundGoal::Literal>, std::string>> sets;
  for (size_t c = 0; c < bound.clauses.size(); ++c)
    sets.push_back({bound.clauses[c], "'" + goal.clauses[c].text + "'"});
  sets.push_back({bound.final_literals, "the end state"});
  for (const auto& [literals, what] : sets) {
    if (literals.empty()) continue;
    if (std::any_of(reachable.begin(), reachable.end(),
                    [&](const SymbolicState& s) { return AllHold(literals, s); }))
      continue;
    std::string facts;
    for (size_t i = 0; i < literals.size(); ++i)
      facts += (i ? (i + 1 == literals.size() ? " and " : ", ") : "") +
               DescribeLiteral(literals[i], world);
    for (size_t i = 0; i < literals.size(); ++i) {
      if (!std::any_of(reachable.begin(), reachable.end(),
                       [&](const SymbolicState& s) { return Holds(literals[i], s); })) {
        return fmt::format("{} asks for {}, and no atomic skill makes {} true from this scene",
                           what, facts, DescribeLiteral(literals[i], world));
      }
    }
    // Each fact alone is reachable: find a skill that would make fact i true from a state where
    // the others hold, but whose precondition forbids it there.
    for (size_t i = 0; i < literals.size(); ++i) {
      std::vector<BoundGoal::Literal> others = literals;
      others.erase(others.begin() + i);
      for (const SymbolicState& s : reachable) {
        if (!AllHold(others, s)) continue;
        for (const GroundedAction& action : actions) {
          const SkillSchema& skill = skills[action.skill];
          SymbolicState next = s;
          skill.apply(world, next, action.args);
          if (!Holds(literals[i], next) || skill.applicable(world, s, action.args)) continue;
          std::string held;
          for (const BoundGoal::Literal& o : others) {
            held += (held.empty() ? "" : " and ") + DescribeLiteral(o, world);
          }
          return fmt::format(
              "{} asks for {} at once, which no sequence of the atomic skills reaches: with {}, "
              "{} cannot run (its precondition: {}){}",
              what, facts, held, action.Describe(), skill.summary,
              skill.rationale.empty() ? "" : "; " + skill.rationale);
        }
      }
    }
    return fmt::format("{} asks for {}, which no sequence of the atomic skills reaches", what,
                       facts);
  }
  return "";
}

}  // namespace

std::vector<std::vector<int>> GoalAssignments(const Goal& goal) {
  std::vector<std::vector<int>> out;
  std::vector<int> current(goal.variables.size(), -1);
  std::function<void(size_t)> extend = [&](size_t v) {
    if (v == goal.variables.size()) {
      out.push_back(current);
      return;
    }
    const GoalVariable& var = goal.variables[v];
    for (int o : var.domain) {
      if (std::find(var.excluded.begin(), var.excluded.end(), o) != var.excluded.end()) continue;
      bool clash = false;
      for (int other : var.distinct_from)
        clash = clash || (other < static_cast<int>(v) && current[other] == o);
      if (clash) continue;
      current[v] = o;
      extend(v + 1);
    }
    current[v] = -1;
  };
  extend(0);
  return out;
}

SearchOutcome SearchPlan(const World& world, const SymbolicState& start, const Goal& goal,
                         const std::vector<int>& assignment,
                         const std::vector<GroundedAction>& actions,
                         const std::vector<SkillSchema>& skills, bool library_only,
                         int max_states) {
  SearchOutcome outcome;
  const BoundGoal bound = Bind(goal, assignment);

  // Expansion order: actions on what the instruction mentions first come first.
  std::vector<int> object_rank = goal.object_rank;
  for (size_t v = 0; v < assignment.size(); ++v) {
    object_rank[assignment[v]] = std::min(object_rank[assignment[v]], goal.variable_rank[v]);
  }
  struct Ordered {
    int action;
    std::vector<int> key;
  };
  std::vector<Ordered> order;
  for (size_t a = 0; a < actions.size(); ++a) {
    const GroundedAction& action = actions[a];
    if (library_only && !action.in_library) continue;
    const SkillSchema& skill = skills[action.skill];
    std::vector<int> ranks;
    for (size_t i = 0; i < action.args.size(); ++i) {
      ranks.push_back(skill.args[i].kind == SkillArg::Kind::kDrawer
                          ? goal.drawer_rank[action.args[i]]
                          : object_rank[action.args[i]]);
    }
    if (skill.acts_on_dirt) ranks.push_back(goal.dirt_rank);
    if (skill.implicit_object) {
      for (size_t o = 0; o < world.objects().size(); ++o) {
        if (skill.implicit_object(world.objects()[o])) ranks.push_back(object_rank[o]);
      }
    }
    std::vector<int> key;
    key.push_back(ranks.empty() ? 1 << 20 : *std::min_element(ranks.begin(), ranks.end()));
    key.push_back(action.skill);
    key.insert(key.end(), ranks.begin(), ranks.end());
    order.push_back({static_cast<int>(a), std::move(key)});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const Ordered& x, const Ordered& y) { return x.key < y.key; });

  std::vector<Node> nodes;
  std::unordered_map<std::uint64_t, std::vector<int>> seen;
  auto visit = [&](const SymbolicState& s, int progress) {
    const std::uint64_t h = HashState(s) * 31 + static_cast<std::uint64_t>(progress);
    auto& bucket = seen[h];
    for (int n : bucket) {
      if (nodes[n].progress == progress && nodes[n].state == s) return false;
    }
    bucket.push_back(static_cast<int>(nodes.size()));
    return true;
  };
  auto finish = [&](int n) {
    outcome.found = true;
    for (; nodes[n].parent >= 0; n = nodes[n].parent) outcome.actions.push_back(nodes[n].action);
    std::reverse(outcome.actions.begin(), outcome.actions.end());
  };

  const int start_progress = Advance(bound, start, 0);
  visit(start, start_progress);
  nodes.push_back({start, start_progress, -1, -1});
  if (Reached(bound, start, start_progress)) {
    outcome.found = true;
    outcome.states = 1;
    return outcome;
  }
  // Breadth-first by layers; each layer is expanded from its most advanced nodes first, so that
  // among shortest plans the one reaching the instruction's milestones in their order wins
  // ("take the jello out, close the drawer, and put the jello in the cupboard").
  std::vector<int> layer = {0};
  while (!layer.empty()) {
    std::vector<int> next_layer;
    for (int head : layer) {
      for (const Ordered& o : order) {
        const GroundedAction& action = actions[o.action];
        const SkillSchema& skill = skills[action.skill];
        if (!skill.applicable(world, nodes[head].state, action.args)) continue;
        SymbolicState next = nodes[head].state;
        skill.apply(world, next, action.args);
        const int progress = Advance(bound, next, nodes[head].progress);
        if (!visit(next, progress)) continue;
        nodes.push_back({std::move(next), progress, head, o.action});
        const int n = static_cast<int>(nodes.size()) - 1;
        if (Reached(bound, nodes[n].state, progress)) {
          outcome.states = static_cast<int>(nodes.size());
          finish(n);
          return outcome;
        }
        if (static_cast<int>(nodes.size()) >= max_states) {
          outcome.limit_reached = true;
          outcome.states = static_cast<int>(nodes.size());
          return outcome;
        }
        next_layer.push_back(n);
      }
    }
    std::stable_sort(next_layer.begin(), next_layer.end(),
                     [&](int a, int b) { return nodes[a].progress > nodes[b].progress; });
    layer = std::move(next_layer);
  }
  outcome.states = static_cast<int>(nodes.size());
  return outcome;
}

SymbolicPlanner::SymbolicPlanner(SymbolicPlannerOptions options, std::vector<SkillSchema> skills)
    : options_(std::move(options)),
      lexicon_(Lexicon::Shared(options_.lexicon)),
      skills_(std::move(skills)) {}

PlanResult SymbolicPlanner::Plan(const std::string& instruction,
                                 const PlannerObservation& observation,
                                 const InstructionLibrary& library) {
  last_states_ = 0;
  PlanResult result;
  auto fail = [&](PlanStatus status, std::string detail) {
    result.status = status;
    result.steps.clear();
    result.detail = std::move(detail);
    return result;
  };
  const SceneFacts& facts = observation.facts;
  const World world = World::FromFacts(facts);
  const SymbolicState start = StateFromFacts(world, facts);

  const InstructionParse parse = ParseInstruction(instruction, *lexicon_);
  if (!parse.ok) return fail(parse.status, parse.error);
  GroundedGoal grounded = GroundInstruction(parse, world, start);
  if (grounded.status != PlanStatus::kOk) return fail(grounded.status, grounded.detail);
  const Goal& goal = grounded.goal;
  const std::string goal_text = DescribeGoal(goal, world);

  for (const GoalClause& clause : goal.clauses) {
    for (const GoalLiteral& l : clause.literals) {
      if (l.kind == GoalLiteral::Kind::kHeld) {
        return fail(PlanStatus::kNoPlan,
                    fmt::format("'{}': no atomic skill ends holding an object; say where to put it",
                                clause.text));
      }
    }
  }
  if (!facts.held_object.empty()) {
    return fail(PlanStatus::kNoPlan,
                fmt::format("the gripper holds {}; every atomic skill starts with an empty gripper",
                            facts.held_object));
  }
  const std::vector<std::vector<int>> assignments = GoalAssignments(goal);
  if (assignments.empty()) {
    return fail(PlanStatus::kUnknownObject,
                "the scene has too few objects for the instruction: " + goal_text);
  }
  const std::vector<GroundedAction> actions = GroundActions(world, library, skills_);

  std::optional<SearchOutcome> best;
  bool limit = false;
  for (const std::vector<int>& assignment : assignments) {
    SearchOutcome s =
        SearchPlan(world, start, goal, assignment, actions, skills_, true, options_.max_states);
    last_states_ += s.states;
    limit = limit || s.limit_reached;
    if (s.found && (!best || s.actions.size() < best->actions.size())) best = std::move(s);
    if (best && best->actions.empty()) break;
  }
  if (best) {
    if (best->actions.empty()) {
      result.status = PlanStatus::kAlreadySatisfied;
      result.detail = "the goal holds already: " + goal_text;
      return result;
    }
    for (int a : best->actions) {
      const GroundedAction& action = actions[a];
      result.steps.push_back({action.task, action.fields, action.instruction});
    }
    result.status = PlanStatus::kOk;
    result.detail = "goal: " + goal_text;
    return result;
  }
  // Would skills outside the library reach it? Then name the missing step.
  for (const std::vector<int>& assignment : assignments) {
    SearchOutcome s =
        SearchPlan(world, start, goal, assignment, actions, skills_, false, options_.max_states);
    last_states_ += s.states;
    if (!s.found) continue;
    for (int a : s.actions) {
      if (!actions[a].in_library) {
        return fail(
            PlanStatus::kNoPlan,
            fmt::format("the plan needs {}, which is not in the instruction library (goal: {})",
                        actions[a].Describe(), goal_text));
      }
    }
  }
  if (limit) {
    return fail(PlanStatus::kNoPlan,
                fmt::format("search stopped after {} states without reaching {}",
                            options_.max_states, goal_text));
  }
  const std::string why = ExplainNoPlan(world, start, goal, assignments.front(), actions, skills_);
  return fail(
      PlanStatus::kNoPlan,
      why.empty()
          ? fmt::format("no sequence of the atomic skills reaches {} from this scene", goal_text)
          : fmt::format("{} (goal: {})", why, goal_text));
}

}  // namespace decobench::deco
