#include <decobench/task/atomic_instructions.h>
#include <decobench/task/task_spec.h>

namespace decobench::task {

std::vector<const AtomicInstruction*> InstructionLibrary::Find(const std::string& task,
                                                               const Fields& fields) const {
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

InstructionLibrary LibraryFromRegistry(const TaskRegistry& registry) {
  InstructionLibrary library;
  for (const TaskSpec& spec : registry.tasks()) {
    if (spec.kind != TaskKind::kAtomic) continue;
    for (int v = 0; v < spec.num_variations(); ++v) {
      const Fields fields = spec.FieldsOf(v);
      for (const std::string& text : spec.Instructions(v)) {
        library.entries.push_back({spec.id, fields, text});
      }
    }
  }
  return library;
}

}  // namespace decobench::task
