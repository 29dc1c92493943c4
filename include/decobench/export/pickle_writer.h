// A small writer of Python pickles (protocol 3), enough for RLBench's low_dim_obs.pkl: None,
// booleans, integers, floats, str, bytes, tuples, lists, dicts, class instances by name and numpy
// arrays that unpickle as numpy.ndarray (docs/export.md).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace decobench::exporter {

// The numpy element types PickleWriter can write, with their numpy type codes.
enum class NumpyType { kFloat64, kFloat32, kInt32, kInt64, kUint8 };

// Builds a pickle opcode by opcode on Python's unpickling stack. The caller nests values as
// Python would build them: Mark(), the items, then TupleFromMark() / AppendsFromMark() / ...
// Globals (module + name) are memoised, so repeated class names cost a few bytes.
class PickleWriter {
 public:
  // Starts the stream with the PROTO 3 header.
  PickleWriter();

  // Pushes None.
  void None();
  // Pushes True or False.
  void Bool(bool value);
  // Pushes a Python int.
  void Int(std::int64_t value);
  // Pushes a Python float (IEEE double, exact).
  void Float(double value);
  // Pushes a Python str from UTF-8 text.
  void String(std::string_view utf8);
  // Pushes a Python bytes object.
  void Bytes(std::string_view bytes);
  // Pushes the object `module.name` (a class or function), looked up when unpickled.
  void Global(std::string_view module, std::string_view name);

  // Pushes the mark that the *FromMark calls below collect items up to.
  void Mark();
  // Pushes the empty tuple.
  void EmptyTuple();
  // Replaces the items since the last Mark() by one tuple of them.
  void TupleFromMark();
  // Pushes an empty list.
  void EmptyList();
  // Appends the items since the last Mark() to the list below the mark.
  void AppendsFromMark();
  // Pushes an empty dict.
  void EmptyDict();
  // Sets key/value pairs (items since the last Mark(), alternating) in the dict below the mark.
  void SetItemsFromMark();
  // Pops args (a tuple) and a callable, pushes callable(*args).
  void Reduce();
  // Pops args and a class, pushes cls.__new__(cls, *args) (how pickle restores plain instances).
  void NewObj();
  // Pops a state and applies it to the object below (__setstate__ or __dict__.update).
  void Build();

  // Pushes an instance of `module.name` made without calling __init__ (cls.__new__(cls)); follow
  // it with the state dict (EmptyDict, Mark, key/values, SetItemsFromMark) and EndObject().
  void BeginObject(std::string_view module, std::string_view name);
  // Applies the state pushed since BeginObject (Build).
  void EndObject();

  // Pushes a C-ordered numpy.ndarray of `shape` whose little-endian element bytes are `data`
  // (size must be the product of shape times the element size; throws std::invalid_argument).
  void NdArray(NumpyType type, const std::vector<std::int64_t>& shape, std::string_view data);
  // Convenience: a float64 array of `shape` from `values` (row-major).
  void Float64Array(const std::vector<std::int64_t>& shape, const std::vector<double>& values);

  // Appends STOP and returns the finished pickle; the writer must not be used afterwards.
  std::string Finish();

 private:
  void Op(char opcode);
  void Raw(std::string_view bytes);
  void Uint32(std::uint32_t value);
  void Memoise(const std::string& key);

  std::string out_;
  std::map<std::string, std::uint32_t> memo_;
  bool finished_ = false;
};

}  // namespace decobench::exporter
