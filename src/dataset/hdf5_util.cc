#include <decobench/dataset/hdf5_util.h>
#include <fmt/format.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iterator>
#include <numeric>
#include <string_view>

namespace decobench::dataset::h5 {

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Reset();
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
  }
  return *this;
}

void Handle::Reset() {
  if (id_ >= 0) H5Idec_ref(id_);
  id_ = H5I_INVALID_HID;
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

namespace {

herr_t CollectError(unsigned /*n*/, const H5E_error2_t* err, void* client) {
  auto* out = static_cast<std::vector<std::string>*>(client);
  if (err->desc != nullptr && err->desc[0] != '\0') out->emplace_back(err->desc);
  return 0;
}

}  // namespace

void SkipLibraryCloseAtExit() { H5dont_atexit(); }

std::string TakeErrorStack() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, CollectError, &messages);
  H5Eclear2(H5E_DEFAULT);
  // Downward: the API function's message first, the innermost cause last.
  messages.erase(std::unique(messages.begin(), messages.end()), messages.end());
  if (messages.empty()) return "";
  if (messages.size() == 1) return messages.front();
  return messages.front() + ": " + messages.back();
}

namespace {

// Throws unless `bytes` start with an HDF5 superblock of version 2 or later: the versions whose
// metadata (superblock, object headers, B-trees, heaps of links) carry checksums that HDF5
// verifies before it decodes them.
void CheckSuperblock(const std::string& file, std::string_view bytes) {
  static constexpr std::string_view kSignature = "\x89HDF\r\n\x1a\n";
  if (bytes.compare(0, kSignature.size(), kSignature) != 0 || bytes.size() <= kSignature.size()) {
    throw Error(file, "",
                "not an HDF5 file written by DeCoBench (no HDF5 signature at byte 0; corrupt, "
                "truncated, or with a user block)");
  }
  const int version = static_cast<std::uint8_t>(bytes[kSignature.size()]);
  if (version < 2) {
    throw Error(
        file, "",
        fmt::format("HDF5 superblock version {}: the file was written in HDF5's earliest "
                    "format, whose metadata has no checksums (an older DeCoBench or another "
                    "tool); DeCoBench reads only checksummed files (superblock version 2 "
                    "or later): regenerate it with this version of decobench, or convert "
                    "it with `h5repack --latest IN OUT`",
                    version));
  }
}

// Throws when a global heap collection's object walk does not end at the collection's end.
void CheckGlobalHeaps(const std::string& file, std::string_view bytes) {
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<std::uint8_t>(bytes[at + i]);
    return v;
  };
  constexpr std::size_t kHeader = 16;        // "GCOL", version 1, 3 reserved bytes, 8-byte size
  constexpr std::size_t kObjectHeader = 16;  // index, references, reserved, 8-byte size
  for (std::size_t at = bytes.find("GCOL"); at != std::string_view::npos;
       at = bytes.find("GCOL", at + 4)) {
    // A collection header: version 1, reserved zeros, at least 4 KiB inside the file. Image bytes
    // that merely contain "GCOL" do not pass this.
    if (at + kHeader > bytes.size() || bytes[at + 4] != 1 || bytes[at + 5] != 0 ||
        bytes[at + 6] != 0 || bytes[at + 7] != 0) {
      continue;
    }
    const std::uint64_t size = u64(at + 8);
    if (size < 4096 || size > bytes.size() - at) continue;
    const std::size_t end = at + size;
    std::size_t p = at + kHeader;
    while (p < end) {
      if (p + kObjectHeader > end) break;  // a tail too small for an object header
      const int index =
          static_cast<std::uint8_t>(bytes[p]) | (static_cast<std::uint8_t>(bytes[p + 1]) << 8);
      const std::uint64_t object = u64(p + 8);
      // The free-space entry (index 0) counts its own header; objects are padded to 8 bytes.
      const std::uint64_t step = index == 0 ? object : kObjectHeader + (object + 7) / 8 * 8;
      if (step < kObjectHeader || step > end - p) {
        throw Error(file, "",
                    fmt::format("corrupt file: global heap collection at byte {}: object {} at "
                                "byte {} has size {}",
                                at, index, p, object));
      }
      p += step;
    }
  }
}

}  // namespace

namespace {

// A file mapped read-only into memory: the checks read it where it lies (the page cache), without
// a copy the size of the file.
class MappedFile {
 public:
  explicit MappedFile(const std::string& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(file, "", fmt::format("cannot open ({})", std::strerror(errno)));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      const int error = errno;
      ::close(fd);
      throw Error(file, "", fmt::format("cannot stat ({})", std::strerror(error)));
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      data_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (data_ == MAP_FAILED) {
        const int error = errno;
        ::close(fd);
        throw Error(file, "", fmt::format("cannot map ({})", std::strerror(error)));
      }
      ::madvise(data_, size_, MADV_SEQUENTIAL);
    }
    ::close(fd);  // the mapping stays valid
  }
  ~MappedFile() {
    if (size_ > 0) ::munmap(data_, size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view bytes() const {
    return size_ > 0 ? std::string_view(static_cast<const char*>(data_), size_) : std::string_view();
  }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

void CheckBeforeOpen(const std::string& file) {
  const MappedFile mapped(file);
  CheckSuperblock(file, mapped.bytes());
  CheckGlobalHeaps(file, mapped.bytes());
}

Error::Error(const std::string& file, const std::string& path, const std::string& what)
    : std::runtime_error(path.empty() ? fmt::format("{}: {}", file, what)
                                      : fmt::format("{}: {}: {}", file, path, what)) {}

herr_t Check(herr_t status, const std::string& file, const std::string& path,
             const std::string& what) {
  if (status < 0) {
    std::string cause = TakeErrorStack();
    throw Error(file, path, cause.empty() ? what : fmt::format("{} ({})", what, cause));
  }
  return status;
}

Handle CheckId(hid_t id, const std::string& file, const std::string& path,
               const std::string& what) {
  if (id < 0) Check(-1, file, path, what);
  return Handle(id);
}

std::string Loc::Child(const std::string& name) const {
  if (path.empty() || path == "/") return "/" + name;
  return path + "/" + name;
}

void SetObjectCreationProps(hid_t plist, const std::string& file, const std::string& path) {
  Check(H5Pset_obj_track_times(plist, false), file, path, "cannot disable time tracking");
  // Compact up to HDF5's limit (65535 attributes); an object header holds them however many.
  Check(H5Pset_attr_phase_change(plist, 65535, 0), file, path, "cannot keep attributes compact");
}

Handle GroupCreationProps(const Loc& loc) {
  Handle gcpl = CheckId(H5Pcreate(H5P_GROUP_CREATE), loc.file, loc.path, "H5Pcreate failed");
  SetObjectCreationProps(gcpl.get(), loc.file, loc.path);
  return gcpl;
}

Handle CreateGroup(const Loc& loc, const std::string& name) {
  Handle gcpl = GroupCreationProps(loc);
  return CheckId(H5Gcreate2(loc.id, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), loc.file,
                 loc.Child(name), "cannot create group");
}

bool Exists(const Loc& loc, const std::string& name) {
  // A failed lookup (e.g. a group whose header fails its checksum) is an error, not "missing".
  return Check(H5Lexists(loc.id, name.c_str(), H5P_DEFAULT), loc.file, loc.Child(name),
               "cannot look the object up") > 0;
}

Handle OpenGroup(const Loc& loc, const std::string& name) {
  if (!Exists(loc, name)) throw Error(loc.file, loc.Child(name), "missing");
  return CheckId(H5Gopen2(loc.id, name.c_str(), H5P_DEFAULT), loc.file, loc.Child(name),
                 "cannot open group");
}

namespace {

herr_t CollectLink(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}

herr_t CollectAttr(hid_t /*loc*/, const char* name, const H5A_info_t* /*info*/, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}

hsize_t Product(const std::vector<hsize_t>& dims, size_t from = 0) {
  hsize_t n = 1;
  for (size_t i = from; i < dims.size(); ++i) n *= dims[i];
  return n;
}

}  // namespace

std::vector<std::string> ListChildren(const Loc& loc) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  Check(H5Literate(loc.id, H5_INDEX_NAME, H5_ITER_INC, &idx, CollectLink, &names), loc.file,
        loc.path, "cannot list members");
  std::sort(names.begin(), names.end());
  return names;
}

// --- Attributes -----------------------------------------------------------------------------

Handle VarStringType() {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
  return t;
}

Handle BoolType() {
  Handle t(H5Tenum_create(H5T_NATIVE_INT8));
  std::int8_t v = 0;
  H5Tenum_insert(t.get(), "FALSE", &v);
  v = 1;
  H5Tenum_insert(t.get(), "TRUE", &v);
  return t;
}

namespace {

void WriteAttrRaw(const Loc& loc, const std::string& name, hid_t file_type, hid_t mem_type,
                  hid_t space, const void* data) {
  const std::string where = loc.path.empty() ? "/" : loc.path;
  if (H5Aexists(loc.id, name.c_str()) > 0) H5Adelete(loc.id, name.c_str());
  Handle attr =
      CheckId(H5Acreate2(loc.id, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT),
              loc.file, where, fmt::format("cannot create attribute '{}'", name));
  Check(H5Awrite(attr.get(), mem_type, data), loc.file, where,
        fmt::format("cannot write attribute '{}'", name));
}

Handle OpenAttr(const Loc& loc, const std::string& name) {
  const std::string where = loc.path.empty() ? "/" : loc.path;
  if (!HasAttr(loc, name))
    throw Error(loc.file, where, fmt::format("attribute '{}' missing", name));
  return CheckId(H5Aopen(loc.id, name.c_str(), H5P_DEFAULT), loc.file, where,
                 fmt::format("cannot open attribute '{}'", name));
}

hssize_t AttrNumPoints(const Loc& loc, const std::string& name, hid_t attr) {
  Handle space(H5Aget_space(attr));
  hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) Check(-1, loc.file, loc.path, fmt::format("attribute '{}': bad dataspace", name));
  return n;
}

[[noreturn]] void AttrTypeError(const Loc& loc, const std::string& name,
                                const std::string& expected) {
  throw Error(loc.file, loc.path.empty() ? "/" : loc.path,
              fmt::format("attribute '{}' is not {}", name, expected));
}

}  // namespace

void WriteAttr(const Loc& loc, const std::string& name, const std::string& value) {
  Handle type = VarStringType();
  Handle space(H5Screate(H5S_SCALAR));
  const char* ptr = value.c_str();
  WriteAttrRaw(loc, name, type.get(), type.get(), space.get(), &ptr);
}

void WriteAttr(const Loc& loc, const std::string& name, const std::vector<std::string>& value) {
  Handle type = VarStringType();
  hsize_t n = value.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  std::vector<const char*> ptrs;
  for (const auto& s : value) ptrs.push_back(s.c_str());
  const char* none = nullptr;  // H5Awrite refuses a null buffer even for zero elements
  WriteAttrRaw(loc, name, type.get(), type.get(), space.get(),
               ptrs.empty() ? static_cast<const void*>(&none) : ptrs.data());
}

void WriteNumericAttr(const Loc& loc, const std::string& name, hid_t file_type, hid_t mem_type,
                      const void* value) {
  Handle space(H5Screate(H5S_SCALAR));
  WriteAttrRaw(loc, name, file_type, mem_type, space.get(), value);
}

void WriteBoolAttr(const Loc& loc, const std::string& name, bool value) {
  Handle type = BoolType();
  Handle space(H5Screate(H5S_SCALAR));
  std::int8_t v = value ? 1 : 0;
  WriteAttrRaw(loc, name, type.get(), type.get(), space.get(), &v);
}

void WriteDoubleArrayAttr(const Loc& loc, const std::string& name, const std::vector<hsize_t>& dims,
                          const double* data) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  WriteAttrRaw(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(), data);
}

bool HasAttr(const Loc& loc, const std::string& name) {
  // A failed lookup (e.g. an object header that fails its checksum) is an error, not "missing".
  return Check(H5Aexists(loc.id, name.c_str()), loc.file, loc.path.empty() ? "/" : loc.path,
               fmt::format("cannot look attribute '{}' up", name)) > 0;
}

std::vector<std::string> ListAttrs(const Loc& loc) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  Check(H5Aiterate2(loc.id, H5_INDEX_NAME, H5_ITER_INC, &idx, CollectAttr, &names), loc.file,
        loc.path, "cannot list attributes");
  std::sort(names.begin(), names.end());
  return names;
}

bool AttrIsString(const Loc& loc, const std::string& name) {
  Handle attr = OpenAttr(loc, name);
  Handle type(H5Aget_type(attr.get()));
  return H5Tget_class(type.get()) == H5T_STRING;
}

namespace {

// Reads a string attribute with `n` elements (fixed or variable length).
std::vector<std::string> ReadStrings(const Loc& loc, const std::string& name, hid_t attr,
                                     size_t n) {
  const std::string where = loc.path.empty() ? "/" : loc.path;
  Handle type(H5Aget_type(attr));
  if (H5Tget_class(type.get()) != H5T_STRING) AttrTypeError(loc, name, "a string");
  std::vector<std::string> out;
  if (n == 0) return out;
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    std::vector<char*> ptrs(n, nullptr);
    Check(H5Aread(attr, mem.get(), ptrs.data()), loc.file, where,
          fmt::format("cannot read attribute '{}'", name));
    for (char* p : ptrs) {
      out.emplace_back(p != nullptr ? p : "");
      if (p != nullptr) H5free_memory(p);
    }
  } else {
    size_t size = H5Tget_size(type.get());
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), size);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);
    std::vector<char> buffer(size * n + 1, '\0');
    Check(H5Aread(attr, mem.get(), buffer.data()), loc.file, where,
          fmt::format("cannot read attribute '{}'", name));
    for (size_t i = 0; i < n; ++i) {
      const char* begin = buffer.data() + i * size;
      out.emplace_back(begin, strnlen(begin, size));
    }
  }
  return out;
}

// Reads a scalar integer/enum/float attribute converted to `mem_type` (an 8-byte native type).
void ReadNumber(const Loc& loc, const std::string& name, hid_t mem_type, void* out,
                const std::string& expected) {
  const std::string where = loc.path.empty() ? "/" : loc.path;
  Handle attr = OpenAttr(loc, name);
  if (AttrNumPoints(loc, name, attr.get()) != 1) AttrTypeError(loc, name, expected);
  Handle type(H5Aget_type(attr.get()));
  H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_ENUM) {
    // Enums (e.g. h5py booleans) do not convert to integers directly: read the raw base value.
    Handle native(H5Tget_native_type(type.get(), H5T_DIR_ASCEND));
    Handle base(H5Tget_super(native.get()));
    alignas(8) unsigned char buffer[16] = {};
    Check(H5Aread(attr.get(), native.get(), buffer), loc.file, where,
          fmt::format("cannot read attribute '{}'", name));
    Check(H5Tconvert(base.get(), mem_type, 1, buffer, nullptr, H5P_DEFAULT), loc.file, where,
          fmt::format("cannot convert attribute '{}'", name));
    std::memcpy(out, buffer, H5Tget_size(mem_type));
    return;
  }
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) AttrTypeError(loc, name, expected);
  if (cls == H5T_FLOAT && H5Tget_class(mem_type) == H5T_INTEGER) {
    AttrTypeError(loc, name, expected);
  }
  Check(H5Aread(attr.get(), mem_type, out), loc.file, where,
        fmt::format("cannot read attribute '{}'", name));
}

}  // namespace

std::string ReadStringAttr(const Loc& loc, const std::string& name) {
  Handle attr = OpenAttr(loc, name);
  if (AttrNumPoints(loc, name, attr.get()) != 1) AttrTypeError(loc, name, "a scalar string");
  return ReadStrings(loc, name, attr.get(), 1).front();
}

std::vector<std::string> ReadStringArrayAttr(const Loc& loc, const std::string& name) {
  Handle attr = OpenAttr(loc, name);
  hssize_t n = AttrNumPoints(loc, name, attr.get());
  return ReadStrings(loc, name, attr.get(), static_cast<size_t>(n));
}

std::int64_t ReadIntAttr(const Loc& loc, const std::string& name) {
  std::int64_t v = 0;
  ReadNumber(loc, name, H5T_NATIVE_INT64, &v, "an integer");
  return v;
}

std::uint64_t ReadUintAttr(const Loc& loc, const std::string& name) {
  std::uint64_t v = 0;
  ReadNumber(loc, name, H5T_NATIVE_UINT64, &v, "an unsigned integer");
  return v;
}

double ReadDoubleAttr(const Loc& loc, const std::string& name) {
  double v = 0;
  ReadNumber(loc, name, H5T_NATIVE_DOUBLE, &v, "a number");
  return v;
}

bool ReadBoolAttr(const Loc& loc, const std::string& name) { return ReadIntAttr(loc, name) != 0; }

std::vector<double> ReadDoubleArrayAttr(const Loc& loc, const std::string& name,
                                        const std::vector<hsize_t>& dims) {
  const std::string where = loc.path.empty() ? "/" : loc.path;
  Handle attr = OpenAttr(loc, name);
  Handle space(H5Aget_space(attr.get()));
  int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> got(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), got.data(), nullptr);
  if (got != dims) {
    throw Error(loc.file, where,
                fmt::format("attribute '{}': expected shape {}, got {}", name, ShapeString(dims),
                            ShapeString(got)));
  }
  Handle type(H5Aget_type(attr.get()));
  H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) AttrTypeError(loc, name, "numeric");
  std::vector<double> out(Product(dims));
  Check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, out.data()), loc.file, where,
        fmt::format("cannot read attribute '{}'", name));
  return out;
}

// --- Datasets -------------------------------------------------------------------------------

namespace {

// Rows per chunk of a dataset that is chunked only to carry checksums: up to 256 KiB per chunk,
// so that reading a row range touches few chunks and a chunk fits HDF5's 1 MiB chunk cache.
hsize_t ChecksumChunkRows(const std::vector<hsize_t>& dims, hid_t file_type) {
  constexpr hsize_t kChunkBytes = 256 * 1024;
  const hsize_t row_bytes = std::max<hsize_t>(1, Product(dims, 1) * H5Tget_size(file_type));
  return std::clamp<hsize_t>(kChunkBytes / row_bytes, 1, dims[0]);
}

Handle DatasetCreationProps(const Loc& loc, const std::string& name, hid_t file_type,
                            const std::vector<hsize_t>& dims, const Layout& layout) {
  const std::string path = loc.Child(name);
  Handle dcpl = CheckId(H5Pcreate(H5P_DATASET_CREATE), loc.file, path, "H5Pcreate failed");
  SetObjectCreationProps(dcpl.get(), loc.file, path);
  Check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), loc.file, path, "cannot set fill time");
  // Chunking needs a non-empty extent (chunk dims may not exceed fixed dims). Contiguous storage
  // has no checksum, so a checksummed dataset is chunked even when not row by row.
  const bool non_empty = !dims.empty() && Product(dims) > 0;
  if (!non_empty || (!layout.chunk_rows && !layout.fletcher32)) return dcpl;
  std::vector<hsize_t> chunk_dims = dims;
  chunk_dims[0] = layout.chunk_rows ? 1 : ChecksumChunkRows(dims, file_type);
  Check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk_dims.size()), chunk_dims.data()), loc.file,
        path, "cannot set chunking");
  if (layout.deflate_level > 0) {
    Check(H5Pset_shuffle(dcpl.get()), loc.file, path, "cannot set the shuffle filter");
    Check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(layout.deflate_level)), loc.file, path,
          "cannot set the deflate filter");
  }
  if (layout.fletcher32) {
    // Last in the pipeline: every stored chunk carries a Fletcher-32 checksum that HDF5 verifies
    // before it decompresses or returns the chunk.
    Check(H5Pset_fletcher32(dcpl.get()), loc.file, path, "cannot set the Fletcher-32 filter");
  }
  return dcpl;
}

Handle CreateDataset(const Loc& loc, const std::string& name, hid_t file_type,
                     const std::vector<hsize_t>& dims, const Layout& layout) {
  Handle space = CheckId(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                         loc.file, loc.Child(name), "cannot create dataspace");
  Handle dcpl = DatasetCreationProps(loc, name, file_type, dims, layout);
  return CheckId(H5Dcreate2(loc.id, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(),
                            H5P_DEFAULT),
                 loc.file, loc.Child(name), "cannot create dataset");
}

}  // namespace

void WriteDataset(const Loc& loc, const std::string& name, hid_t file_type, hid_t mem_type,
                  const std::vector<hsize_t>& dims, const void* data, const Layout& layout) {
  Handle dataset = CreateDataset(loc, name, file_type, dims, layout);
  if (Product(dims) == 0) return;
  Check(H5Dwrite(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), loc.file,
        loc.Child(name), "cannot write dataset");
}

RowWriter::RowWriter(const Loc& loc, const std::string& name, hid_t file_type, hid_t mem_type,
                     const std::vector<hsize_t>& dims, const Layout& layout)
    : file_(loc.file), path_(loc.Child(name)), mem_type_(mem_type), dims_(dims) {
  dataset_ = CreateDataset(loc, name, file_type, dims, layout);
  file_space_ = CheckId(H5Dget_space(dataset_.get()), file_, path_, "cannot get dataspace");
  // A memory space of the same rank as the row lets HDF5 take its fast same-shape path.
  std::vector<hsize_t> row_dims = dims;
  if (!row_dims.empty()) row_dims[0] = 1;
  mem_space_ =
      CheckId(H5Screate_simple(static_cast<int>(row_dims.size()), row_dims.data(), nullptr), file_,
              path_, "cannot create dataspace");
}

void RowWriter::Write(hsize_t row, const void* data) {
  if (Product(dims_, 1) == 0) return;
  std::vector<hsize_t> start(dims_.size(), 0), count = dims_;
  start[0] = row;
  count[0] = 1;
  Check(H5Sselect_hyperslab(file_space_.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        file_, path_, "cannot select a row");
  Check(H5Dwrite(dataset_.get(), mem_type_, mem_space_.get(), file_space_.get(), H5P_DEFAULT, data),
        file_, path_, fmt::format("cannot write row {}", row));
}

ChunkWriter::ChunkWriter(const Loc& loc, const std::string& name, hid_t file_type,
                         const std::vector<hsize_t>& dims, const Layout& layout)
    : file_(loc.file), path_(loc.Child(name)), dims_(dims) {
  if (!layout.chunk_rows) throw Error(file_, path_, "ChunkWriter needs a row-chunked layout");
  // Chunks written whole bypass HDF5's filters, which would add the Fletcher-32 checksum; they
  // are zlib streams (image_codec), whose Adler-32 inflate verifies instead.
  Layout whole = layout;
  whole.fletcher32 = false;
  dataset_ = CreateDataset(loc, name, file_type, dims, whole);
}

void ChunkWriter::Write(hsize_t row, const void* chunk, size_t size) {
  if (Product(dims_, 1) == 0) return;
  if (dims_.empty() || row >= dims_[0])
    throw Error(file_, path_, fmt::format("row {} out of range", row));
  std::vector<hsize_t> offset(dims_.size(), 0);
  offset[0] = row;
  Check(H5Dwrite_chunk(dataset_.get(), H5P_DEFAULT, /*filters=*/0, offset.data(), size, chunk),
        file_, path_, fmt::format("cannot write the chunk of row {}", row));
}

DatasetIn::DatasetIn(const Loc& loc, const std::string& name)
    : file_(loc.file), path_(loc.Child(name)) {
  // Walk the path so that a missing intermediate group is reported precisely.
  hid_t parent = loc.id;
  Handle group;
  std::string parent_path = loc.path;
  std::string rest = name;
  for (size_t slash; (slash = rest.find('/')) != std::string::npos;) {
    std::string part = rest.substr(0, slash);
    rest = rest.substr(slash + 1);
    group = OpenGroup(Loc{parent, file_, parent_path}, part);
    parent = group.get();
    parent_path = Loc{parent, file_, parent_path}.Child(part);
  }
  Loc parent_loc{parent, file_, parent_path};
  if (!Exists(parent_loc, rest)) throw Error(file_, path_, "missing");
  H5O_info_t info;
  Check(H5Oget_info_by_name(parent, rest.c_str(), &info, H5P_DEFAULT), file_, path_,
        "cannot inspect object");
  if (info.type != H5O_TYPE_DATASET) throw Error(file_, path_, "is not a dataset");
  dataset_ =
      CheckId(H5Dopen2(parent, rest.c_str(), H5P_DEFAULT), file_, path_, "cannot open dataset");
  Handle space = CheckId(H5Dget_space(dataset_.get()), file_, path_, "cannot get dataspace");
  int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Check(-1, file_, path_, "bad dataspace");
  dims_.resize(rank);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims_.data(), nullptr);
}

void DatasetIn::ExpectShape(const std::vector<hsize_t>& expected) const {
  if (dims_ != expected) {
    throw Error(
        file_, path_,
        fmt::format("expected shape {}, got {}", ShapeString(expected), ShapeString(dims_)));
  }
}

void DatasetIn::ExpectClass(H5T_class_t type_class, const std::string& description) const {
  Handle type(H5Dget_type(dataset_.get()));
  H5T_class_t cls = H5Tget_class(type.get());
  bool ok = cls == type_class || (type_class == H5T_INTEGER && cls == H5T_ENUM);
  if (!ok) throw Error(file_, path_, fmt::format("expected {} data", description));
}

hsize_t DatasetIn::NumElements() const { return Product(dims_); }

void DatasetIn::CheckStorage(const std::vector<hsize_t>& start,
                             const std::vector<hsize_t>& count) const {
  // A corrupt file can declare elements or chunks of gigabytes; HDF5 allocates that much before
  // it notices that the bytes lie past the end of the file. Refuse such sizes first.
  Handle type = CheckId(H5Dget_type(dataset_.get()), file_, path_, "cannot get the datatype");
  const std::size_t element = H5Tget_size(type.get());
  if (element == 0 || element > kMaxElementBytes) {
    throw Error(file_, path_,
                fmt::format("corrupt file: element size of {} bytes (at most {})", element,
                            kMaxElementBytes));
  }
  Handle dcpl(H5Dget_create_plist(dataset_.get()));
  if (dcpl.get() < 0 || H5Pget_layout(dcpl.get()) != H5D_CHUNKED) return;
  std::vector<hsize_t> chunk(dims_.size());
  if (H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) !=
          static_cast<int>(chunk.size()) ||
      std::find(chunk.begin(), chunk.end(), 0) != chunk.end()) {
    throw Error(file_, path_, "corrupt file: unreadable chunk layout");
  }
  hsize_t file_bytes = 0;
  Handle file(H5Iget_file_id(dataset_.get()));
  Check(H5Fget_filesize(file.get(), &file_bytes), file_, path_, "cannot get the file size");
  // Deflate expands incompressible data by a few bytes per 16 KiB block; twice the raw size
  // plus a margin can only be a corrupt chunk index.
  const hsize_t raw = Product(chunk) * element;
  const hsize_t limit = std::min<hsize_t>(2 * raw + 4096, file_bytes);
  // Every chunk the selection touches, in row-major order of the chunk grid.
  std::vector<hsize_t> first(dims_.size()), last(dims_.size()), at(dims_.size());
  for (size_t i = 0; i < dims_.size(); ++i) {
    if (count[i] == 0) return;
    first[i] = start[i] / chunk[i];
    last[i] = (start[i] + count[i] - 1) / chunk[i];
    at[i] = first[i];
  }
  for (;;) {
    std::vector<hsize_t> offset(dims_.size());
    for (size_t i = 0; i < dims_.size(); ++i) offset[i] = at[i] * chunk[i];
    hsize_t stored = 0;
    if (H5Dget_chunk_storage_size(dataset_.get(), offset.data(), &stored) >= 0 && stored > limit) {
      throw Error(file_, path_,
                  fmt::format("corrupt file: a chunk at {} claims {} bytes (a {}-byte chunk "
                              "stores at most {} in this {}-byte file)",
                              ShapeString(offset), stored, raw, limit, file_bytes));
    }
    size_t i = dims_.size();
    while (i > 0 && at[i - 1] == last[i - 1]) {
      at[i - 1] = first[i - 1];
      --i;
    }
    if (i == 0) return;
    ++at[i - 1];
  }
}

void DatasetIn::ReadAll(hid_t mem_type, void* out) const {
  if (NumElements() == 0) return;
  CheckStorage(std::vector<hsize_t>(dims_.size(), 0), dims_);
  Check(H5Dread(dataset_.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), file_, path_,
        "cannot read dataset");
}

void DatasetIn::ReadRow(hsize_t row, hid_t mem_type, void* out) const {
  hsize_t row_elements = Product(dims_, 1);
  if (row_elements == 0) return;
  if (dims_.empty() || row >= dims_[0]) {
    throw Error(file_, path_, fmt::format("row {} out of range", row));
  }
  Handle file_space(H5Dget_space(dataset_.get()));
  std::vector<hsize_t> start(dims_.size(), 0), count = dims_;
  start[0] = row;
  count[0] = 1;
  CheckStorage(start, count);
  Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        file_, path_, "cannot select a row");
  std::vector<hsize_t> row_dims = dims_;
  row_dims[0] = 1;
  Handle mem_space(H5Screate_simple(static_cast<int>(row_dims.size()), row_dims.data(), nullptr));
  Check(H5Dread(dataset_.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, out),
        file_, path_, fmt::format("cannot read row {}", row));
}

std::vector<H5Z_filter_t> DatasetIn::Filters() const {
  Handle dcpl(H5Dget_create_plist(dataset_.get()));
  std::vector<H5Z_filter_t> filters;
  int n = H5Pget_nfilters(dcpl.get());
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0;
    size_t nelmts = 0;
    unsigned filter_config = 0;
    char name[64];
    filters.push_back(H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &nelmts, nullptr,
                                     sizeof(name), name, &filter_config));
  }
  return filters;
}

std::string ShapeString(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (size_t i = 0; i < dims.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(dims[i]);
  }
  return s + "]";
}

}  // namespace decobench::dataset::h5

namespace decobench::dataset::h5 {

std::string DemoGroupName(int index) { return "demo_" + std::to_string(index); }

std::optional<int> ParseDemoGroupName(const std::string& name) {
  constexpr std::string_view kPrefix = "demo_";
  if (name.size() <= kPrefix.size() || name.compare(0, kPrefix.size(), kPrefix) != 0) {
    return std::nullopt;
  }
  std::string digits = name.substr(kPrefix.size());
  if (digits.size() > 9 || (digits.size() > 1 && digits[0] == '0')) return std::nullopt;
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return std::stoi(digits);
}

}  // namespace decobench::dataset::h5
