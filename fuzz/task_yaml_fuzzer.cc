// Fuzzes the task YAML loader (src/task/task_spec.cc, strict_yaml.cc) with arbitrary text: it
// must load or throw a TaskSpecError (or another std::exception), never crash. A task that loads
// is bound to its scene (models cached per scene) and every variation's initial state is applied,
// so that the numbers it accepted are used.
#include <decobench/config.h>
#include <decobench/sim/simulation.h>
#include <decobench/task/task_spec.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <string>

namespace {

namespace task = decobench::task;

decobench::sim::ModelPtr SceneModel(const task::TaskSpec& spec) {
  static std::map<std::string, decobench::sim::ModelPtr> models;
  auto it = models.find(spec.scene);
  if (it == models.end()) {
    it = models.emplace(spec.scene, task::LoadSceneModel(spec, decobench::kAssetDir)).first;
  }
  return it->second;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // No ".yaml" label: the id need not match a file name.
    const task::TaskSpec spec = task::TaskRegistry::LoadText(text, "fuzz_input");
    task::BoundTask bound(spec, SceneModel(spec));
    decobench::sim::Simulation sim(bound.model());
    for (int v = 0; v < spec.num_variations() && v < 4; ++v) bound.ApplyInitialState(sim, v, 1);
  } catch (const std::exception&) {
    // A clear error is the expected outcome for most inputs.
  }
  return 0;
}
