#include <decobench/deco/facts_agreement.h>
#include <decobench/deco/skill_model.h>
#include <fmt/format.h>

#include <set>

namespace decobench::deco {

int FactsComparison::determinable_agreed() const {
  int disagreed = 0;
  for (const FactDisagreement& d : disagreements) disagreed += d.determinable ? 1 : 0;
  return determinable_facts() - disagreed;
}

FactsComparison CompareFacts(const SceneFacts& perceived, const SceneFacts& truth,
                             const std::set<std::string>& undetermined) {
  FactsComparison out;
  auto disagree = [&out](std::string category, std::string detail, bool determinable = true) {
    out.disagreements.push_back({std::move(category), std::move(detail), determinable});
  };
  std::set<std::string> drawers;
  for (const auto& [d, q] : truth.drawer_opening) drawers.insert(d);
  for (const auto& [d, q] : perceived.drawer_opening) drawers.insert(d);
  for (const std::string& d : drawers) {
    ++out.facts;
    auto t = truth.drawer_opening.find(d);
    auto p = perceived.drawer_opening.find(d);
    const std::string ts =
        t == truth.drawer_opening.end() ? "absent" : DrawerStateName(DrawerStateOf(t->second));
    const std::string ps =
        p == perceived.drawer_opening.end() ? "unseen" : DrawerStateName(DrawerStateOf(p->second));
    if (ts != ps) {
      disagree(fmt::format("drawer {} -> {}", ts, ps),
               fmt::format("drawer {}: {} ({:.3f} m) vs {} ({:.3f} m)", d, ts,
                           t == truth.drawer_opening.end() ? 0.0 : t->second, ps,
                           p == perceived.drawer_opening.end() ? 0.0 : p->second));
    }
  }
  std::set<std::string> objects;
  for (const auto& [o, place] : truth.object_place) objects.insert(o);
  for (const auto& [o, place] : perceived.object_place) objects.insert(o);
  for (const std::string& o : objects) {
    ++out.facts;
    auto t = truth.object_place.find(o);
    auto p = perceived.object_place.find(o);
    const std::string tp = t == truth.object_place.end() ? "absent" : t->second;
    const std::string pp = p == perceived.object_place.end() ? "not perceived" : p->second;
    const bool determinable = undetermined.count(o) == 0;
    if (!determinable) ++out.undetermined_facts;
    if (tp != pp) {
      disagree(fmt::format("place {} -> {}{}", tp, pp, determinable ? "" : " (undetermined)"),
               fmt::format("{}: {} vs {}", o, tp, pp), determinable);
    }
  }
  ++out.facts;
  if (truth.held_object != perceived.held_object) {
    const std::string th = truth.held_object.empty() ? "-" : truth.held_object;
    const std::string ph = perceived.held_object.empty() ? "-" : perceived.held_object;
    disagree(fmt::format("held {} -> {}", truth.held_object.empty() ? "nothing" : "object",
                         perceived.held_object.empty() ? "nothing" : "object"),
             fmt::format("held: {} vs {}", th, ph));
  }
  if (truth.dirt_total > 0 || perceived.dirt_total > 0) {
    out.facts += 2;
    if (truth.dirt_in_dustpan != perceived.dirt_in_dustpan) {
      disagree("dirt in dustpan", fmt::format("dirt in dustpan: {} vs {}", truth.dirt_in_dustpan,
                                              perceived.dirt_in_dustpan));
    }
    if (truth.dirt_total != perceived.dirt_total) {
      disagree("dirt total",
               fmt::format("dirt total: {} vs {}", truth.dirt_total, perceived.dirt_total));
    }
  }
  return out;
}

}  // namespace decobench::deco
