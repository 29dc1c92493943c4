// Compares perceived scene facts with the simulator's (ground truth), fact by fact: every
// drawer's state (open/ajar/closed), every object's place, the held object, the dirt counts.
#pragma once

#include <decobench/deco/planner.h>

#include <string>
#include <vector>

namespace decobench::deco {

struct FactDisagreement {
  std::string category;  // e.g. "place drawer:top -> unknown", "drawer closed -> ajar"
  std::string detail;    // the fact with both values, e.g. "block_a: drawer:top vs unknown"
};

struct FactsComparison {
  int facts = 0;  // facts compared
  std::vector<FactDisagreement> disagreements;
  int agreed() const { return facts - static_cast<int>(disagreements.size()); }
};

// Compares `perceived` with `truth`: one fact per drawer of either, per object of either, the
// held object, and (when either has dirt) the dirt in the dustpan and the dirt total.
FactsComparison CompareFacts(const SceneFacts& perceived, const SceneFacts& truth);

}  // namespace decobench::deco
