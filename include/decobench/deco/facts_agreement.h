// Compares perceived scene facts with the simulator's (ground truth), fact by fact: every
// drawer's state (open/ajar/closed), every object's place, the held object, the dirt counts.
#pragma once

#include <decobench/deco/planner.h>

#include <set>
#include <string>
#include <vector>

namespace decobench::deco {

struct FactDisagreement {
  std::string category;  // e.g. "place drawer:top -> unknown", "drawer closed -> ajar"
  std::string detail;    // the fact with both values, e.g. "block_a: drawer:top vs unknown"
  bool determinable = true;  // false: the place of an object whose identity is undetermined
};

struct FactsComparison {
  int facts = 0;               // facts compared
  int undetermined_facts = 0;  // of which places of undetermined objects (agreeing or not)
  std::vector<FactDisagreement> disagreements;
  int agreed() const { return facts - static_cast<int>(disagreements.size()); }
  // Facts an observation-only perception can determine, and how many of them agree.
  int determinable_facts() const { return facts - undetermined_facts; }
  int determinable_agreed() const;
};

// Compares `perceived` with `truth`: one fact per drawer of either, per object of either, the
// held object, and (when either has dirt) the dirt in the dustpan and the dirt total. The places
// of `undetermined` objects (ScenePerception::undetermined(): never seen, identity left open by
// the instruction) are compared too, and counted apart as not determinable.
FactsComparison CompareFacts(const SceneFacts& perceived, const SceneFacts& truth,
                             const std::set<std::string>& undetermined = {});

}  // namespace decobench::deco
