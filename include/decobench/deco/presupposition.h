// What an instruction presupposes about objects a camera cannot see: "take the block out of the
// top drawer" presupposes a block in the top drawer. Scene perception uses it for objects the
// first observation of an episode does not show (a block in a closed drawer).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace decobench::deco {

// Where the instruction presupposes objects to be. An object phrase refers first to the `seen`
// objects of its noun ("the block" with a block in view is that block; "the block" again is the
// same one); what it needs beyond them comes from `unseen` (in order) and is placed at the
// phrase's source ("out of the top drawer", "from it", "the block in the top drawer" with a
// destination), else at the drawer mentioned last ("open the top drawer, take the block out"),
// else, when the scene has exactly one place that could hide it (`hiding`: closed drawers, the
// cupboard's unseen inside), there. Sweeping needs a broom: an unseen one goes to the one hiding
// place too. Returns object → place; empty when the instruction does not parse. When a phrase
// fits more unseen objects than it asks for ("the item" with a red and a blue block out of view),
// the first are chosen and all that fit are added to `undetermined` (when given): which of them
// is where, neither the cameras nor the instruction can tell.
std::map<std::string, std::string> PresupposedPlaces(const std::string& instruction,
                                                     const std::vector<std::string>& seen,
                                                     const std::vector<std::string>& unseen,
                                                     const std::vector<std::string>& hiding = {},
                                                     std::set<std::string>* undetermined = nullptr);

}  // namespace decobench::deco
