// Scripted skills of the rubbish domain: being built (see the issue notes).
#include <decobench/demo/skill.h>

namespace decobench::demo {

void RegisterRubbishSkills(SkillRegistry& registry) {}

}  // namespace decobench::demo
