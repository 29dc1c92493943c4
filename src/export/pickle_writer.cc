#include <decobench/export/pickle_writer.h>
#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <stdexcept>

namespace decobench::exporter {
namespace {

// Pickle opcodes (CPython's Lib/pickletools.py documents each; protocol <= 3 only).
constexpr char kProto = '\x80';
constexpr char kStop = '.';
constexpr char kNone = 'N';
constexpr char kNewTrue = '\x88';
constexpr char kNewFalse = '\x89';
constexpr char kBinInt1 = 'K';
constexpr char kBinInt2 = 'M';
constexpr char kBinInt = 'J';
constexpr char kLong1 = '\x8a';
constexpr char kBinFloat = 'G';
constexpr char kBinUnicode = 'X';
constexpr char kShortBinBytes = 'C';
constexpr char kBinBytes = 'B';
constexpr char kGlobal = 'c';
constexpr char kMark = '(';
constexpr char kEmptyTuple = ')';
constexpr char kTuple = 't';
constexpr char kEmptyList = ']';
constexpr char kAppends = 'e';
constexpr char kEmptyDict = '}';
constexpr char kSetItems = 'u';
constexpr char kReduce = 'R';
constexpr char kNewObj = '\x81';
constexpr char kBuild = 'b';
constexpr char kBinPut = 'q';
constexpr char kLongBinPut = 'r';
constexpr char kBinGet = 'h';
constexpr char kLongBinGet = 'j';

struct TypeInfo {
  const char* code;  // numpy dtype string without byte order
  const char* order;
  std::int64_t size;
};

TypeInfo Info(NumpyType type) {
  switch (type) {
    case NumpyType::kFloat64:
      return {"f8", "<", 8};
    case NumpyType::kFloat32:
      return {"f4", "<", 4};
    case NumpyType::kInt32:
      return {"i4", "<", 4};
    case NumpyType::kInt64:
      return {"i8", "<", 8};
    case NumpyType::kUint8:
      return {"u1", "|", 1};
  }
  throw std::invalid_argument("PickleWriter: unknown numpy type");
}

}  // namespace

static_assert(std::endian::native == std::endian::little,
              "the pickle writer assumes little-endian");

PickleWriter::PickleWriter() {
  Op(kProto);
  out_.push_back('\x03');
}

void PickleWriter::Op(char opcode) {
  if (finished_) throw std::logic_error("PickleWriter: used after Finish()");
  out_.push_back(opcode);
}

void PickleWriter::Raw(std::string_view bytes) { out_.append(bytes); }

void PickleWriter::Uint32(std::uint32_t value) {
  char b[4];
  std::memcpy(b, &value, 4);
  out_.append(b, 4);
}

void PickleWriter::None() { Op(kNone); }

void PickleWriter::Bool(bool value) { Op(value ? kNewTrue : kNewFalse); }

void PickleWriter::Int(std::int64_t value) {
  if (value >= 0 && value < 256) {
    Op(kBinInt1);
    out_.push_back(static_cast<char>(value));
  } else if (value >= 0 && value < 65536) {
    Op(kBinInt2);
    out_.push_back(static_cast<char>(value & 0xff));
    out_.push_back(static_cast<char>(value >> 8));
  } else if (value >= INT32_MIN && value <= INT32_MAX) {
    Op(kBinInt);
    Uint32(static_cast<std::uint32_t>(static_cast<std::int32_t>(value)));
  } else {
    // LONG1: n little-endian two's-complement bytes; 8 always suffice for an int64.
    Op(kLong1);
    out_.push_back('\x08');
    std::uint64_t u = static_cast<std::uint64_t>(value);
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
  }
}

void PickleWriter::Float(double value) {
  Op(kBinFloat);
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(value);
  for (int i = 7; i >= 0; --i) out_.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
}

void PickleWriter::String(std::string_view utf8) {
  Op(kBinUnicode);
  Uint32(static_cast<std::uint32_t>(utf8.size()));
  Raw(utf8);
}

void PickleWriter::Bytes(std::string_view bytes) {
  if (bytes.size() < 256) {
    Op(kShortBinBytes);
    out_.push_back(static_cast<char>(bytes.size()));
  } else {
    if (bytes.size() > UINT32_MAX) throw std::invalid_argument("PickleWriter: bytes over 4 GiB");
    Op(kBinBytes);
    Uint32(static_cast<std::uint32_t>(bytes.size()));
  }
  Raw(bytes);
}

void PickleWriter::Memoise(const std::string& key) {
  const std::uint32_t index = static_cast<std::uint32_t>(memo_.size());
  memo_.emplace(key, index);
  if (index < 256) {
    Op(kBinPut);
    out_.push_back(static_cast<char>(index));
  } else {
    Op(kLongBinPut);
    Uint32(index);
  }
}

void PickleWriter::Global(std::string_view module, std::string_view name) {
  if (module.find('\n') != std::string_view::npos || name.find('\n') != std::string_view::npos) {
    throw std::invalid_argument("PickleWriter: a global's module or name contains a newline");
  }
  const std::string key = std::string(module) + "\n" + std::string(name);
  if (auto it = memo_.find(key); it != memo_.end()) {
    if (it->second < 256) {
      Op(kBinGet);
      out_.push_back(static_cast<char>(it->second));
    } else {
      Op(kLongBinGet);
      Uint32(it->second);
    }
    return;
  }
  Op(kGlobal);
  Raw(key);
  out_.push_back('\n');
  Memoise(key);
}

void PickleWriter::Mark() { Op(kMark); }
void PickleWriter::EmptyTuple() { Op(kEmptyTuple); }
void PickleWriter::TupleFromMark() { Op(kTuple); }
void PickleWriter::EmptyList() { Op(kEmptyList); }
void PickleWriter::AppendsFromMark() { Op(kAppends); }
void PickleWriter::EmptyDict() { Op(kEmptyDict); }
void PickleWriter::SetItemsFromMark() { Op(kSetItems); }
void PickleWriter::Reduce() { Op(kReduce); }
void PickleWriter::NewObj() { Op(kNewObj); }
void PickleWriter::Build() { Op(kBuild); }

void PickleWriter::BeginObject(std::string_view module, std::string_view name) {
  Global(module, name);
  EmptyTuple();
  NewObj();
}

void PickleWriter::EndObject() { Build(); }

void PickleWriter::NdArray(NumpyType type, const std::vector<std::int64_t>& shape,
                           std::string_view data) {
  const TypeInfo info = Info(type);
  std::int64_t count = 1;
  for (std::int64_t d : shape) {
    if (d < 0) throw std::invalid_argument("PickleWriter: negative array dimension");
    count *= d;
  }
  if (static_cast<std::int64_t>(data.size()) != count * info.size) {
    throw std::invalid_argument(
        fmt::format("PickleWriter: array data has {} bytes, the shape needs {}", data.size(),
                    count * info.size));
  }
  // numpy's own reduction of an ndarray: _reconstruct(ndarray, (0,), b'b'), then
  // __setstate__((1, shape, dtype, is_fortran, raw bytes)).
  Global("numpy.core.multiarray", "_reconstruct");
  Mark();
  Global("numpy", "ndarray");
  Mark();
  Int(0);
  TupleFromMark();
  Bytes("b");
  TupleFromMark();
  Reduce();
  Mark();
  Int(1);
  Mark();
  for (std::int64_t d : shape) Int(d);
  TupleFromMark();
  // numpy.dtype(code, False, True) with state (3, byte order, None, None, None, -1, -1, 0).
  Global("numpy", "dtype");
  Mark();
  String(info.code);
  Bool(false);
  Bool(true);
  TupleFromMark();
  Reduce();
  Mark();
  Int(3);
  String(info.order);
  None();
  None();
  None();
  Int(-1);
  Int(-1);
  Int(0);
  TupleFromMark();
  Build();
  Bool(false);  // C order
  Bytes(data);
  TupleFromMark();
  Build();
}

void PickleWriter::Float64Array(const std::vector<std::int64_t>& shape,
                                const std::vector<double>& values) {
  NdArray(NumpyType::kFloat64, shape,
          std::string_view(reinterpret_cast<const char*>(values.data()),
                           values.size() * sizeof(double)));
}

std::string PickleWriter::Finish() {
  Op(kStop);
  finished_ = true;
  return std::move(out_);
}

}  // namespace decobench::exporter
