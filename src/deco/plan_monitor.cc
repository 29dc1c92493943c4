#include <decobench/deco/plan_monitor.h>
#include <decobench/deco/skill_model.h>
#include <fmt/format.h>

namespace decobench::deco {
namespace {

// The grounded action a planned step stands for: the same task with the same fields, else the
// same task whose fields all agree with the step's (a backend may omit defaulted params);
// nullptr when none.
const GroundedAction* MatchStep(const std::vector<GroundedAction>& actions,
                                const PlannedStep& step) {
  const GroundedAction* best = nullptr;
  size_t best_shared = 0;
  for (const GroundedAction& a : actions) {
    if (a.task != step.task) continue;
    if (a.fields == step.fields) return &a;
    size_t shared = 0;
    bool agree = true;
    for (const auto& [key, value] : a.fields) {
      auto it = step.fields.find(key);
      if (it == step.fields.end()) continue;
      agree = agree && it->second == value;
      ++shared;
    }
    if (agree && shared > best_shared) {
      best = &a;
      best_shared = shared;
    }
  }
  return best;
}

std::string Join(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

}  // namespace

PlanMonitor::PlanMonitor(const SceneFacts& start, const std::vector<PlannedStep>& steps,
                         const InstructionLibrary& library, const std::vector<SkillSchema>& skills)
    : world_(World::FromFacts(start)) {
  const std::vector<GroundedAction> actions = GroundActions(world_, library, skills);
  SymbolicState state = StateFromFacts(world_, start);
  for (const PlannedStep& step : steps) {
    const GroundedAction* action = MatchStep(actions, step);
    if (action == nullptr) break;
    skills[action->skill].apply(world_, state, action->args);
    expected_.push_back(state);
  }
}

std::string PlanMonitor::Mismatch(int i, const SceneFacts& perceived) const {
  if (i < 0 || i >= predicted_steps()) return "";
  const SymbolicState& want = expected_[i];
  std::vector<std::string> differences;
  for (size_t d = 0; d < world_.drawers().size(); ++d) {
    const std::string& name = world_.drawers()[d];
    auto it = perceived.drawer_opening.find(name);
    const char* expected = DrawerStateName(want.drawers[d]);
    if (it == perceived.drawer_opening.end()) {
      differences.push_back(fmt::format("drawer {}: expected {}, not perceived", name, expected));
      continue;
    }
    const DrawerState seen = DrawerStateOf(it->second);
    if (seen != want.drawers[d]) {
      differences.push_back(fmt::format("drawer {}: expected {}, perceived {} ({:.3f} m)", name,
                                        expected, DrawerStateName(seen), it->second));
    }
  }
  for (size_t o = 0; o < world_.objects().size(); ++o) {
    const std::string& name = world_.objects()[o];
    const std::string& expected = world_.places()[want.places[o]];
    auto it = perceived.object_place.find(name);
    const std::string seen = it == perceived.object_place.end() ? "not perceived" : it->second;
    if (seen != expected) {
      differences.push_back(fmt::format("{}: expected {}, perceived {}", name, expected, seen));
    }
  }
  const std::string held_expected = want.held < 0 ? "nothing" : world_.objects()[want.held];
  const std::string held_seen = perceived.held_object.empty() ? "nothing" : perceived.held_object;
  if (held_seen != held_expected) {
    differences.push_back(
        fmt::format("gripper: expected to hold {}, holds {}", held_expected, held_seen));
  }
  const bool dirt_in =
      perceived.dirt_total > 0 && perceived.dirt_in_dustpan >= perceived.dirt_total;
  if (world_.dirt_total() > 0 && dirt_in != want.all_dirt_in_dustpan) {
    differences.push_back(fmt::format("dirt: expected {} in the dustpan, perceived {} of {}",
                                      want.all_dirt_in_dustpan ? "all" : "not all",
                                      perceived.dirt_in_dustpan, perceived.dirt_total));
  }
  return Join(differences);
}

}  // namespace decobench::deco
