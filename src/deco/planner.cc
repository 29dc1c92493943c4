#include <decobench/deco/planner.h>
#include <decobench/task/task_spec.h>

namespace decobench::deco {

std::vector<const AtomicInstruction*> InstructionLibrary::Find(const std::string& task,
                                                               const task::Fields& fields) const {
  std::vector<const AtomicInstruction*> found;
  for (const AtomicInstruction& entry : entries) {
    if (entry.task != task) continue;
    bool matches = true;
    for (const auto& [key, value] : fields) {
      auto it = entry.fields.find(key);
      if (it == entry.fields.end() || it->second != value) {
        matches = false;
        break;
      }
    }
    if (matches) found.push_back(&entry);
  }
  return found;
}

InstructionLibrary LibraryFromRegistry(const task::TaskRegistry& registry) {
  InstructionLibrary library;
  for (const task::TaskSpec& spec : registry.tasks()) {
    if (spec.kind != task::TaskKind::kAtomic) continue;
    for (int v = 0; v < spec.num_variations(); ++v) {
      const task::Fields fields = spec.FieldsOf(v);
      for (const std::string& text : spec.Instructions(v)) {
        library.entries.push_back({spec.id, fields, text});
      }
    }
  }
  return library;
}

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kAlreadySatisfied: return "already_satisfied";
    case PlanStatus::kUnparsable: return "unparsable";
    case PlanStatus::kUnknownObject: return "unknown_object";
    case PlanStatus::kNoPlan: return "no_plan";
    case PlanStatus::kRefused: return "refused";
    case PlanStatus::kMalformedOutput: return "malformed_output";
    case PlanStatus::kUnknownSkill: return "unknown_skill";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kTransportError: return "transport_error";
    case PlanStatus::kUnknownWord: return "unknown_word";
    case PlanStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

}  // namespace decobench::deco
