// Scripted skills of the cupboard domain: being built (see the issue notes).
#include <decobench/demo/skill.h>

namespace decobench::demo {

void RegisterCupboardSkills(SkillRegistry& registry) {}

}  // namespace decobench::demo
