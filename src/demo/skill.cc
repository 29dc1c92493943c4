#include <decobench/demo/skill.h>

#include <fmt/format.h>

#include <stdexcept>

namespace decobench::demo {

// Each domain registers its skills from its own file.
void RegisterDrawerSkills(SkillRegistry& registry);    // drawer_skills.cc
void RegisterCupboardSkills(SkillRegistry& registry);  // cupboard_skills.cc
void RegisterRubbishSkills(SkillRegistry& registry);   // rubbish_skills.cc

const std::string& SkillContext::Field(const std::string& name) const {
  auto it = fields.find(name);
  if (it == fields.end()) {
    std::string known;
    for (const auto& [k, v] : fields) known += " " + k;
    throw std::invalid_argument(
        fmt::format("skill field '{}' is not bound (bound fields:{})", name, known));
  }
  return it->second;
}

std::string SkillResult::Describe() const {
  if (ok) return fmt::format("ok ({} keyframes)", keyframes);
  return fmt::format("failed at '{}': {}: {}", failed_keyframe,
                     motion::ExecutionStatusName(last.status), last.message);
}

const SkillRegistry& SkillRegistry::BuiltIn() {
  static const SkillRegistry registry = [] {
    SkillRegistry r;
    RegisterDrawerSkills(r);
    RegisterCupboardSkills(r);
    RegisterRubbishSkills(r);
    return r;
  }();
  return registry;
}

const SkillFn& SkillRegistry::Get(const std::string& id) const {
  auto it = skills_.find(id);
  if (it == skills_.end()) {
    std::string known;
    for (const auto& [k, v] : skills_) known += " " + k;
    throw std::invalid_argument(fmt::format("unknown skill '{}' (known:{})", id, known));
  }
  return it->second;
}

std::vector<std::string> SkillRegistry::Ids() const {
  std::vector<std::string> ids;
  for (const auto& [k, v] : skills_) ids.push_back(k);
  return ids;
}

void SkillRegistry::Register(const std::string& id, SkillFn fn) {
  if (!skills_.emplace(id, std::move(fn)).second) {
    throw std::invalid_argument(fmt::format("skill '{}' registered twice", id));
  }
}

}  // namespace decobench::demo
