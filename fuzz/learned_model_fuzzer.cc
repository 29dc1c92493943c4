// Fuzzes the learned-model loader (src/learn/model.cc: ParseModel) with arbitrary text: a model
// file either loads or throws an error naming the field, never crashes. A model that loads is
// written back (ModelToJson), as `train` and the evaluator's provenance do.
#include <decobench/learn/model.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const decobench::learn::LearnedModel model = decobench::learn::ParseModel(text, "fuzz_input");
    (void)decobench::learn::ModelToJson(model);
  } catch (const std::exception&) {
  }
  return 0;
}
