// Internal to the dataset room: RAII handles and typed helpers over the HDF5 C API.
// Not part of the public API; include dataset_reader.h / dataset_writer.h instead.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace decobench::dataset::h5 {

// Owns one HDF5 identifier (file, group, dataset, dataspace, datatype, property list,
// attribute) and releases it with H5Idec_ref.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept;
  ~Handle() { Reset(); }

  // The raw identifier (H5I_INVALID_HID when empty).
  hid_t get() const { return id_; }
  // True when the handle holds a valid identifier.
  bool valid() const { return id_ >= 0; }
  // Releases the identifier now.
  void Reset();
  // Gives up ownership without releasing.
  hid_t Release() { return std::exchange(id_, H5I_INVALID_HID); }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Disables HDF5's automatic error printing on this thread for its lifetime (restores it after).
class QuietErrors {
 public:
  QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors();

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Keeps HDF5 from closing itself at process exit; call first thing in main(), before any other
// HDF5 call. Every file is closed by its owner before exit anyway; but after reading a corrupt
// file HDF5 1.10.8 keeps internal objects it cannot release, and its exit-time close prints
// "HDF5: infinite loop closing library" and a line of names, which reads like a crash.
void SkipLibraryCloseAtExit();

// The innermost messages of the current HDF5 error stack ("" when empty), then clears it.
std::string TakeErrorStack();

// Checks what HDF5 1.10.8 would decode without checking, before it opens `file` (scans the file
// once through a read-only mapping, no copy; fuzz/dataset_reader_fuzzer.cc found both). Throws
// Error when
//  * the superblock is older than version 2: then no metadata is checksummed, and a corrupt
//    attribute name makes HDF5 read past a heap buffer ("HDF5 superblock version N: ...");
//  * a global heap collection (the storage of variable-length strings, never checksummed) has an
//    object walk that does not end exactly at the collection's end: HDF5 loops forever on a
//    free-space entry of size 0 ("corrupt file: global heap collection at byte N: ...").
void CheckBeforeOpen(const std::string& file);

// A dataset error: "<file>: <hdf5 path>: <what>" (std::runtime_error).
class Error : public std::runtime_error {
 public:
  Error(const std::string& file, const std::string& path, const std::string& what);
};

// Throws Error(file, path, what + HDF5's own explanation) when `status` < 0; returns status.
herr_t Check(herr_t status, const std::string& file, const std::string& path,
             const std::string& what);
// Wraps a freshly returned identifier; throws Error as Check does when it is invalid.
Handle CheckId(hid_t id, const std::string& file, const std::string& path, const std::string& what);

// Location context for the helpers below: a file/group handle plus names for error messages.
struct Loc {
  hid_t id;
  std::string file;  // file name used in messages
  std::string path;  // HDF5 path of `id`, e.g. "/data/demo_0"

  // The HDF5 path of a child, e.g. Child("obs") -> "/data/demo_0/obs".
  std::string Child(const std::string& name) const;
};

// Sets what every object's creation properties share (`plist` is a file, group or dataset
// creation list): no timestamps, so that the same content gives the same bytes, and attributes
// always in the object header (HDF5 1.10.8's H5Ocopy crashes copying "dense" attribute storage,
// which the latest format otherwise uses from 9 attributes on).
void SetObjectCreationProps(hid_t plist, const std::string& file, const std::string& path);
// Group creation properties as SetObjectCreationProps sets them.
Handle GroupCreationProps(const Loc& loc);

// Creates a child group.
Handle CreateGroup(const Loc& loc, const std::string& name);
// Opens a child group or throws "<file>: <path>/<name>: missing".
Handle OpenGroup(const Loc& loc, const std::string& name);
// True when a link `name` exists directly under loc.
bool Exists(const Loc& loc, const std::string& name);
// Names of the direct children of loc, sorted by name.
std::vector<std::string> ListChildren(const Loc& loc);

// --- Attributes -----------------------------------------------------------------------------
// A variable-length UTF-8 string type (what h5py reads as str).
Handle VarStringType();
// A boolean enum type {FALSE = 0, TRUE = 1} over int8, which h5py reads as numpy.bool_.
Handle BoolType();

// Writes a scalar string attribute (variable-length UTF-8).
void WriteAttr(const Loc& loc, const std::string& name, const std::string& value);
// Writes a 1-D string array attribute (variable-length UTF-8).
void WriteAttr(const Loc& loc, const std::string& name, const std::vector<std::string>& value);
// Writes a scalar numeric attribute of the given HDF5 file type.
void WriteNumericAttr(const Loc& loc, const std::string& name, hid_t file_type, hid_t mem_type,
                      const void* value);
// Writes a boolean attribute (enum, see BoolType()).
void WriteBoolAttr(const Loc& loc, const std::string& name, bool value);
// Writes a float64 array attribute of the given shape (row-major data).
void WriteDoubleArrayAttr(const Loc& loc, const std::string& name, const std::vector<hsize_t>& dims,
                          const double* data);

// True when loc has an attribute `name`.
bool HasAttr(const Loc& loc, const std::string& name);
// Names of all attributes of loc, sorted by name.
std::vector<std::string> ListAttrs(const Loc& loc);
// True when attribute `name` holds a (fixed or variable length) string.
bool AttrIsString(const Loc& loc, const std::string& name);
// Reads a scalar string attribute (fixed or variable length); throws Error if missing/not a string.
std::string ReadStringAttr(const Loc& loc, const std::string& name);
// Reads a 1-D string array attribute.
std::vector<std::string> ReadStringArrayAttr(const Loc& loc, const std::string& name);
// Reads a scalar integer attribute (any integer or boolean-enum type) as int64.
std::int64_t ReadIntAttr(const Loc& loc, const std::string& name);
// Reads a scalar unsigned integer attribute as uint64.
std::uint64_t ReadUintAttr(const Loc& loc, const std::string& name);
// Reads a scalar floating-point attribute as double.
double ReadDoubleAttr(const Loc& loc, const std::string& name);
// Reads a boolean attribute stored as a boolean enum or as an integer.
bool ReadBoolAttr(const Loc& loc, const std::string& name);
// Reads a float64 array attribute whose shape must equal `dims`.
std::vector<double> ReadDoubleArrayAttr(const Loc& loc, const std::string& name,
                                        const std::vector<hsize_t>& dims);

// --- Datasets -------------------------------------------------------------------------------
// How a dataset is laid out on disk.
struct Layout {
  bool chunk_rows = false;  // chunked with one row (first dimension) per chunk
  int deflate_level = 0;    // 0 = no compression; > 0 = shuffle + deflate(level); chunked only
  // A Fletcher-32 checksum per chunk, verified on read; a dataset that is not chunked by rows is
  // then chunked in blocks of rows up to 256 KiB (contiguous storage carries no checksum).
  bool fletcher32 = true;
};

// Creates a dataset of shape `dims` and writes all of `data` (may be null for zero elements).
void WriteDataset(const Loc& loc, const std::string& name, hid_t file_type, hid_t mem_type,
                  const std::vector<hsize_t>& dims, const void* data, const Layout& layout = {});

// A dataset written one row (index along the first dimension) at a time.
class RowWriter {
 public:
  // Creates the dataset of shape `dims` (dims[0] = number of rows).
  RowWriter(const Loc& loc, const std::string& name, hid_t file_type, hid_t mem_type,
            const std::vector<hsize_t>& dims, const Layout& layout);
  // Writes row `row` from `data` (product of dims[1..] elements of mem_type).
  void Write(hsize_t row, const void* data);

 private:
  std::string file_, path_;
  hid_t mem_type_;
  std::vector<hsize_t> dims_;
  Handle dataset_, file_space_, mem_space_;
};

// A chunked dataset (one row per chunk) whose chunks are written already filtered, bypassing
// HDF5's filter pipeline (H5Dwrite_chunk): the bytes must be what the dataset's filters produce.
class ChunkWriter {
 public:
  // Creates the dataset of shape `dims` (dims[0] = number of rows) with `layout`
  // (layout.chunk_rows must be true).
  ChunkWriter(const Loc& loc, const std::string& name, hid_t file_type,
              const std::vector<hsize_t>& dims, const Layout& layout);
  // Writes row `row`'s chunk (`size` bytes, every filter applied).
  void Write(hsize_t row, const void* chunk, size_t size);
  // The dataset as a location for attributes.
  Loc loc() const { return Loc{dataset_.get(), file_, path_}; }

 private:
  std::string file_, path_;
  std::vector<hsize_t> dims_;
  Handle dataset_;
};

// An open dataset for reading, with its shape.
class DatasetIn {
 public:
  // Opens `loc/name` or throws "<file>: <path>: missing".
  DatasetIn(const Loc& loc, const std::string& name);
  // The dataset's shape.
  const std::vector<hsize_t>& dims() const { return dims_; }
  // The HDF5 path (for messages).
  const std::string& path() const { return path_; }
  // Throws Error "expected shape [..], got [..]" unless the shape equals `expected`.
  void ExpectShape(const std::vector<hsize_t>& expected) const;
  // Throws Error unless the stored type class is `type_class` (e.g. H5T_INTEGER).
  void ExpectClass(H5T_class_t type_class, const std::string& description) const;
  // Reads everything, converting to mem_type; `out` must hold the number of elements.
  void ReadAll(hid_t mem_type, void* out) const;
  // Reads row `row` (index along dimension 0), converting to mem_type.
  void ReadRow(hsize_t row, hid_t mem_type, void* out) const;
  // Total number of elements.
  hsize_t NumElements() const;
  // The filters of the dataset's pipeline (H5Z_FILTER_* ids).
  std::vector<H5Z_filter_t> Filters() const;

  // Largest element (datatype) size a DeCoBench dataset stores, in bytes.
  static constexpr std::size_t kMaxElementBytes = 16;

 private:
  // Throws Error "corrupt file: ..." when the element size or a stored chunk that the selection
  // [start, start + count) touches has a size no valid file has (checked before HDF5 allocates).
  void CheckStorage(const std::vector<hsize_t>& start, const std::vector<hsize_t>& count) const;
  std::string file_, path_;
  std::vector<hsize_t> dims_;
  Handle dataset_;
};

// "[a, b, c]" for messages.
std::string ShapeString(const std::vector<hsize_t>& dims);

}  // namespace decobench::dataset::h5

namespace decobench::dataset::h5 {

// "demo_<index>", the name of an episode's group under /data.
std::string DemoGroupName(int index);
// The index of a "demo_<i>" group name (canonical decimal, no sign or leading zeros), or nullopt.
std::optional<int> ParseDemoGroupName(const std::string& name);

}  // namespace decobench::dataset::h5
