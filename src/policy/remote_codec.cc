#include <decobench/policy/remote_codec.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <msgpack.hpp>
#include <set>

namespace decobench::policy::remote {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the protocol's arrays are little-endian; this client copies host memory");

// A msgpack output stream appending to a string (no intermediate buffer).
struct StringStream {
  std::string& out;
  void write(const char* data, std::size_t size) { out.append(data, size); }
};
using Packer = msgpack::packer<StringStream>;

void PackStr(Packer& pk, std::string_view s) {
  pk.pack_str(static_cast<std::uint32_t>(s.size()));
  pk.pack_str_body(s.data(), static_cast<std::uint32_t>(s.size()));
}

void PackBinKey(Packer& pk, std::string_view s) {
  pk.pack_bin(static_cast<std::uint32_t>(s.size()));
  pk.pack_bin_body(s.data(), static_cast<std::uint32_t>(s.size()));
}

void PackNdArray(Packer& pk, const char* dtype, const std::vector<std::size_t>& shape,
                 const void* data, std::size_t bytes) {
  pk.pack_map(4);
  PackBinKey(pk, "__ndarray__");
  pk.pack_true();
  PackBinKey(pk, "data");
  pk.pack_bin(static_cast<std::uint32_t>(bytes));
  pk.pack_bin_body(static_cast<const char*>(data), static_cast<std::uint32_t>(bytes));
  PackBinKey(pk, "dtype");
  PackStr(pk, dtype);
  PackBinKey(pk, "shape");
  pk.pack_array(static_cast<std::uint32_t>(shape.size()));
  for (std::size_t s : shape) pk.pack_uint64(s);
}

void PackPose(Packer& pk, const Pose& pose) {
  const std::array<double, 7> v = pose.ToXyzXyzw();
  PackNdArray(pk, "<f8", {7}, v.data(), sizeof(v));
}

// Row-major copy of a column-major Eigen matrix.
template <typename M>
std::vector<double> RowMajor(const M& m) {
  std::vector<double> out;
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
  }
  return out;
}

// One observation key and how to write its value.
struct Field {
  std::string key;
  std::function<void(Packer&)> pack;
};

std::vector<Field> ObservationFields(const Observation& obs) {
  std::vector<Field> fields;
  fields.push_back({"cameras", [&obs](Packer& pk) {
                      pk.pack_array(static_cast<std::uint32_t>(obs.cameras.size()));
                      for (const render::CameraFrame& f : obs.cameras) PackStr(pk, f.name);
                    }});
  for (const render::CameraFrame& f : obs.cameras) {
    const std::size_t h = f.height, w = f.width, n = h * w;
    if (f.rgb.size() == 3 * n) {
      fields.push_back({f.name + "_rgb", [&f, h, w](Packer& pk) {
                          PackNdArray(pk, "|u1", {h, w, 3}, f.rgb.data(), f.rgb.size());
                        }});
    }
    if (f.depth.size() == n) {
      fields.push_back({f.name + "_depth", [&f, h, w](Packer& pk) {
                          PackNdArray(pk, "<f4", {h, w}, f.depth.data(), 4 * f.depth.size());
                        }});
    }
    if (f.segmentation.size() == n) {
      fields.push_back(
          {f.name + "_mask", [&f, h, w](Packer& pk) {
             PackNdArray(pk, "<i4", {h, w}, f.segmentation.data(), 4 * f.segmentation.size());
           }});
    }
    if (f.depth.size() == n) {
      fields.push_back({f.name + "_point_cloud", [&f, h, w, n](Packer& pk) {
                          // Dense H x W x 3 in the world frame, NaN where nothing was seen.
                          std::vector<float> dense(3 * n, std::numeric_limits<float>::quiet_NaN());
                          const render::PointCloud cloud = render::WorldPointCloud(f, false);
                          for (int j = 0; j < cloud.size(); ++j) {
                            for (int k = 0; k < 3; ++k) {
                              dense[3 * cloud.pixels[j] + k] = cloud.points(k, j);
                            }
                          }
                          PackNdArray(pk, "<f4", {h, w, 3}, dense.data(), 4 * dense.size());
                        }});
    }
    fields.push_back({f.name + "_intrinsics", [&f](Packer& pk) {
                        const std::vector<double> k = RowMajor(f.intrinsics);
                        PackNdArray(pk, "<f8", {3, 3}, k.data(), 8 * k.size());
                      }});
    fields.push_back({f.name + "_extrinsics", [&f](Packer& pk) {
                        const std::vector<double> e = RowMajor(f.extrinsics);
                        PackNdArray(pk, "<f8", {4, 4}, e.data(), 8 * e.size());
                      }});
    fields.push_back({f.name + "_near", [&f](Packer& pk) { pk.pack_double(f.near); }});
    fields.push_back({f.name + "_far", [&f](Packer& pk) { pk.pack_double(f.far); }});
  }
  fields.push_back({"tcp_pose", [&obs](Packer& pk) { PackPose(pk, obs.tcp_pose); }});
  fields.push_back({"gripper_open", [&obs](Packer& pk) { pk.pack(obs.gripper_open); }});
  fields.push_back(
      {"gripper_open_amount", [&obs](Packer& pk) { pk.pack_double(obs.gripper_open_amount); }});
  fields.push_back({"joint_positions", [&obs](Packer& pk) {
                      PackNdArray(pk, "<f8", {obs.joint_positions.size()},
                                  obs.joint_positions.data(), sizeof(obs.joint_positions));
                    }});
  fields.push_back({"joint_velocities", [&obs](Packer& pk) {
                      PackNdArray(pk, "<f8", {obs.joint_velocities.size()},
                                  obs.joint_velocities.data(), sizeof(obs.joint_velocities));
                    }});
  fields.push_back({"time", [&obs](Packer& pk) { pk.pack_double(obs.time); }});
  return fields;
}

// ---- decoding --------------------------------------------------------------------------------

using Object = msgpack::object;

const char* TypeName(const Object& o) {
  switch (o.type) {
    case msgpack::type::NIL:
      return "nil";
    case msgpack::type::BOOLEAN:
      return "bool";
    case msgpack::type::POSITIVE_INTEGER:
    case msgpack::type::NEGATIVE_INTEGER:
      return "int";
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64:
      return "float";
    case msgpack::type::STR:
      return "str";
    case msgpack::type::BIN:
      return "bin";
    case msgpack::type::ARRAY:
      return "array";
    case msgpack::type::MAP:
      return "map";
    case msgpack::type::EXT:
      return "ext";
  }
  return "?";
}

// Unpacks exactly one msgpack value filling all of `bytes`.
std::string Unpack(std::string_view bytes, msgpack::object_handle& handle) {
  if (bytes.empty()) return "an empty message (expected msgpack)";
  std::size_t offset = 0;
  try {
    // Limits keep a hostile message from allocating without bound.
    const msgpack::unpack_limit limit(1u << 20, 1u << 16, 1u << 30, 1u << 30, 1u << 20, 32);
    handle = msgpack::unpack(bytes.data(), bytes.size(), offset, nullptr, nullptr, limit);
  } catch (const std::exception& e) {
    return fmt::format("not msgpack ({})", e.what());
  }
  if (offset != bytes.size()) {
    return fmt::format("{} trailing bytes after the msgpack value", bytes.size() - offset);
  }
  return "";
}

bool IsStrOrBin(const Object& o) {
  return o.type == msgpack::type::STR || o.type == msgpack::type::BIN;
}

std::string AsString(const Object& o) {
  if (o.type == msgpack::type::STR) return std::string(o.via.str.ptr, o.via.str.size);
  return std::string(o.via.bin.ptr, o.via.bin.size);
}

// The entries of a map whose keys are all str (or, with `bin_keys`, bin too), checked for
// duplicates.
std::string MapEntries(const Object& o, const std::string& where, bool bin_keys,
                       std::vector<std::pair<std::string, const Object*>>& out) {
  out.clear();
  if (o.type != msgpack::type::MAP)
    return fmt::format("{}: a {}, expected a map", where, TypeName(o));
  std::set<std::string> seen;
  for (std::uint32_t i = 0; i < o.via.map.size; ++i) {
    const Object& k = o.via.map.ptr[i].key;
    if (!(k.type == msgpack::type::STR || (bin_keys && k.type == msgpack::type::BIN))) {
      return fmt::format("{}: a key of type {}, expected str", where, TypeName(k));
    }
    std::string key = AsString(k);
    if (!seen.insert(key).second) return fmt::format("{}: key '{}' appears twice", where, key);
    out.emplace_back(std::move(key), &o.via.map.ptr[i].val);
  }
  return "";
}

const Object* Find(const std::vector<std::pair<std::string, const Object*>>& entries,
                   const std::string& key) {
  for (const auto& [k, v] : entries) {
    if (k == key) return v;
  }
  return nullptr;
}

bool AsNumber(const Object& o, double& out) {
  switch (o.type) {
    case msgpack::type::POSITIVE_INTEGER:
      out = static_cast<double>(o.via.u64);
      return true;
    case msgpack::type::NEGATIVE_INTEGER:
      out = static_cast<double>(o.via.i64);
      return true;
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64:
      out = o.via.f64;
      return true;
    default:
      return false;
  }
}

struct NdArray {
  std::string dtype;
  std::vector<std::size_t> shape;
  std::string_view data;
  std::size_t count() const {
    std::size_t n = 1;
    for (std::size_t s : shape) n *= s;
    return n;
  }
};

std::string ShapeText(const std::vector<std::size_t>& shape) {
  return fmt::format("[{}]", fmt::join(shape, ", "));
}

std::size_t ItemSize(const std::string& dtype) {
  static const std::map<std::string, std::size_t> sizes = {
      {"|u1", 1}, {"|b1", 1}, {"|i1", 1}, {"<i2", 2}, {"<u2", 2}, {"<i4", 4},
      {"<u4", 4}, {"<i8", 8}, {"<u8", 8}, {"<f4", 4}, {"<f8", 8}};
  auto it = sizes.find(dtype);
  return it == sizes.end() ? 0 : it->second;
}

bool IsNdArray(const Object& o) {
  if (o.type != msgpack::type::MAP) return false;
  for (std::uint32_t i = 0; i < o.via.map.size; ++i) {
    const Object& k = o.via.map.ptr[i].key;
    if (IsStrOrBin(k) && AsString(k) == "__ndarray__") return true;
  }
  return false;
}

// An openpi ndarray map (keys bin, as msgpack-numpy writes them; str keys are accepted too).
std::string ParseNdArray(const Object& o, const std::string& where, NdArray& out) {
  std::vector<std::pair<std::string, const Object*>> e;
  if (std::string err = MapEntries(o, where, true, e); !err.empty()) return err;
  for (const auto& [k, v] : e) {
    if (k != "__ndarray__" && k != "data" && k != "dtype" && k != "shape") {
      return fmt::format(
          "{}: ndarray map has unknown key '{}' (expected __ndarray__, data, "
          "dtype, shape)",
          where, k);
    }
  }
  const Object* flag = Find(e, "__ndarray__");
  const Object* data = Find(e, "data");
  const Object* dtype = Find(e, "dtype");
  const Object* shape = Find(e, "shape");
  if (!flag || flag->type != msgpack::type::BOOLEAN || !flag->via.boolean) {
    return fmt::format("{}: ndarray map needs \"__ndarray__\": true", where);
  }
  if (!data || data->type != msgpack::type::BIN) {
    return fmt::format("{}: ndarray map needs \"data\" as bin", where);
  }
  if (!dtype || !IsStrOrBin(*dtype)) {
    return fmt::format("{}: ndarray map needs \"dtype\" as str (e.g. \"<f4\")", where);
  }
  if (!shape || shape->type != msgpack::type::ARRAY) {
    return fmt::format("{}: ndarray map needs \"shape\" as an array of ints", where);
  }
  out.dtype = AsString(*dtype);
  out.shape.clear();
  for (std::uint32_t i = 0; i < shape->via.array.size; ++i) {
    const Object& s = shape->via.array.ptr[i];
    if (s.type != msgpack::type::POSITIVE_INTEGER) {
      return fmt::format("{}: shape[{}] is a {}, expected a non-negative int", where, i,
                         TypeName(s));
    }
    out.shape.push_back(static_cast<std::size_t>(s.via.u64));
  }
  const std::size_t item = ItemSize(out.dtype);
  if (item == 0) {
    return fmt::format(
        "{}: unsupported dtype '{}' (little-endian numeric: <f4, <f8, <i4, |u1, "
        "|b1, ...)",
        where, out.dtype);
  }
  out.data = std::string_view(data->via.bin.ptr, data->via.bin.size);
  if (out.data.size() != out.count() * item) {
    return fmt::format("{}: {} data bytes, but shape {} of dtype {} needs {}", where,
                       out.data.size(), ShapeText(out.shape), out.dtype, out.count() * item);
  }
  return "";
}

// A vector of `n` numbers: an ndarray of float32/float64 with shape [n], or an array of numbers.
std::string ParseVector(const Object& o, const std::string& where, std::size_t n,
                        const char* meaning, std::vector<double>& out) {
  out.clear();
  if (IsNdArray(o)) {
    NdArray a;
    if (std::string err = ParseNdArray(o, where, a); !err.empty()) return err;
    if (a.dtype != "<f8" && a.dtype != "<f4") {
      return fmt::format("{}: dtype {}, expected <f8 or <f4", where, a.dtype);
    }
    if (a.shape != std::vector<std::size_t>{n}) {
      return fmt::format("{}: shape {}, expected [{}] ({})", where, ShapeText(a.shape), n, meaning);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (a.dtype == "<f8") {
        double v;
        std::memcpy(&v, a.data.data() + 8 * i, 8);
        out.push_back(v);
      } else {
        float v;
        std::memcpy(&v, a.data.data() + 4 * i, 4);
        out.push_back(v);
      }
    }
  } else if (o.type == msgpack::type::ARRAY) {
    if (o.via.array.size != n) {
      return fmt::format("{}: {} numbers, expected {} ({})", where, o.via.array.size, n, meaning);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      double v;
      if (!AsNumber(o.via.array.ptr[i], v)) {
        return fmt::format("{}[{}]: a {}, expected a number", where, i,
                           TypeName(o.via.array.ptr[i]));
      }
      out.push_back(v);
    }
  } else {
    return fmt::format("{}: a {}, expected an ndarray or array of {} numbers ({})", where,
                       TypeName(o), n, meaning);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(out[i])) return fmt::format("{}[{}]: not finite", where, i);
  }
  return "";
}

std::string ParsePose(const Object& o, const std::string& where, Pose& out) {
  std::vector<double> v;
  if (std::string err = ParseVector(o, where, 7, "x y z qx qy qz qw", v); !err.empty()) return err;
  try {
    out = Pose::FromXyzXyzw({v[0], v[1], v[2], v[3], v[4], v[5], v[6]});
  } catch (const std::exception& e) {
    return fmt::format("{}: {} (send a unit quaternion qx qy qz qw)", where, e.what());
  }
  return "";
}

std::string ParseBool(const Object& o, const std::string& where, bool& out) {
  if (o.type != msgpack::type::BOOLEAN) {
    return fmt::format("{}: a {}, expected a bool (true/false)", where, TypeName(o));
  }
  out = o.via.boolean;
  return "";
}

std::string Join(const std::vector<std::string>& v) {
  return fmt::format("{}", fmt::join(v, ", "));
}

// ---- request decoding (server side, tests) ---------------------------------------------------

template <typename T>
std::string ParseTyped(const Object& o, const std::string& where, const char* dtype,
                       const std::vector<std::size_t>& shape, std::vector<T>& out) {
  NdArray a;
  if (std::string err = ParseNdArray(o, where, a); !err.empty()) return err;
  if (a.dtype != dtype) return fmt::format("{}: dtype {}, expected {}", where, a.dtype, dtype);
  if (a.shape != shape) {
    return fmt::format("{}: shape {}, expected {}", where, ShapeText(a.shape), ShapeText(shape));
  }
  out.resize(a.count());
  std::memcpy(out.data(), a.data.data(), a.data.size());
  return "";
}

std::string ParseObservation(const Object& o, Observation& obs) {
  std::vector<std::pair<std::string, const Object*>> e;
  if (std::string err = MapEntries(o, "observation", false, e); !err.empty()) return err;
  if (const Object* cams = Find(e, "cameras")) {
    if (cams->type != msgpack::type::ARRAY) return "observation.cameras: expected an array of str";
    for (std::uint32_t i = 0; i < cams->via.array.size; ++i) {
      if (cams->via.array.ptr[i].type != msgpack::type::STR) {
        return "observation.cameras: expected an array of str";
      }
      render::CameraFrame frame;
      frame.name = AsString(cams->via.array.ptr[i]);
      obs.cameras.push_back(frame);
    }
  }
  // Image sizes come from the first image of each camera; the others must agree.
  auto image = [](render::CameraFrame& f, const Object& v, const std::string& where,
                  const char* dtype, std::size_t channels, auto& pixels) -> std::string {
    NdArray a;
    if (std::string err = ParseNdArray(v, where, a); !err.empty()) return err;
    if (f.width == 0 && a.shape.size() >= 2) {
      f.height = static_cast<int>(a.shape[0]);
      f.width = static_cast<int>(a.shape[1]);
    }
    std::vector<std::size_t> want = {static_cast<std::size_t>(f.height),
                                     static_cast<std::size_t>(f.width)};
    if (channels > 1) want.push_back(channels);
    return ParseTyped(v, where, dtype, want, pixels);
  };
  for (const auto& [key, v] : e) {
    const std::string where = "observation." + key;
    if (key == "cameras") continue;
    render::CameraFrame* cam = nullptr;
    std::string channel;
    for (render::CameraFrame& f : obs.cameras) {
      // The longest matching camera name wins ("wrist" vs "wrist_left").
      if (key.size() > f.name.size() + 1 && key.rfind(f.name + "_", 0) == 0 &&
          (!cam || f.name.size() > cam->name.size())) {
        cam = &f;
        channel = key.substr(f.name.size() + 1);
      }
    }
    std::string err;
    if (cam) {
      if (channel == "rgb") {
        err = image(*cam, *v, where, "|u1", 3, cam->rgb);
      } else if (channel == "depth") {
        err = image(*cam, *v, where, "<f4", 1, cam->depth);
      } else if (channel == "mask") {
        err = image(*cam, *v, where, "<i4", 1, cam->segmentation);
      } else if (channel == "point_cloud") {
        std::vector<float> cloud;
        err = image(*cam, *v, where, "<f4", 3, cloud);
      } else if (channel == "intrinsics" || channel == "extrinsics") {
        const std::size_t n = channel == "intrinsics" ? 3 : 4;
        std::vector<double> m;
        if (err = ParseTyped(*v, where, "<f8", {n, n}, m); err.empty()) {
          for (std::size_t r = 0; r < n; ++r) {
            for (std::size_t c = 0; c < n; ++c) {
              if (n == 3)
                cam->intrinsics(r, c) = m[r * n + c];
              else
                cam->extrinsics(r, c) = m[r * n + c];
            }
          }
        }
      } else if (channel == "near" || channel == "far") {
        double x = 0;
        if (!AsNumber(*v, x)) err = fmt::format("{}: a {}, expected a number", where, TypeName(*v));
        (channel == "near" ? cam->near : cam->far) = x;
      } else {
        err = fmt::format("{}: unknown camera channel '{}'", where, channel);
      }
    } else if (key == "tcp_pose") {
      err = ParsePose(*v, where, obs.tcp_pose);
    } else if (key == "gripper_open") {
      err = ParseBool(*v, where, obs.gripper_open);
    } else if (key == "gripper_open_amount" || key == "time") {
      double x = 0;
      if (!AsNumber(*v, x)) err = fmt::format("{}: a {}, expected a number", where, TypeName(*v));
      (key == "time" ? obs.time : obs.gripper_open_amount) = x;
    } else if (key == "joint_positions" || key == "joint_velocities") {
      std::vector<double> q;
      if (err = ParseTyped(*v, where, "<f8", {robot::kArmDof}, q); err.empty()) {
        auto& dst = key == "joint_positions" ? obs.joint_positions : obs.joint_velocities;
        std::copy(q.begin(), q.end(), dst.begin());
      }
    } else {
      err = fmt::format("{}: unknown observation key", where);
    }
    if (!err.empty()) return err;
  }
  return "";
}

}  // namespace

const char* MotionModeName(motion::MotionMode mode) {
  switch (mode) {
    case motion::MotionMode::kAuto:
      return "auto";
    case motion::MotionMode::kLinear:
      return "linear";
    case motion::MotionMode::kPlanned:
      return "planned";
  }
  return "?";
}

std::vector<std::string> ObservationKeys(const Observation& observation) {
  std::vector<std::string> keys;
  for (const Field& f : ObservationFields(observation)) keys.push_back(f.key);
  return keys;
}

std::string EncodeResetEpisode() {
  std::string out;
  StringStream stream{out};
  Packer pk(stream);
  pk.pack_map(1);
  PackStr(pk, "type");
  PackStr(pk, "reset_episode");
  return out;
}

std::string EncodeResetSkill(const std::string& instruction) {
  std::string out;
  StringStream stream{out};
  Packer pk(stream);
  pk.pack_map(2);
  PackStr(pk, "type");
  PackStr(pk, "reset_skill");
  PackStr(pk, "instruction");
  PackStr(pk, instruction);
  return out;
}

std::string EncodeAct(const std::string& instruction, const Observation& observation,
                      const std::vector<std::string>* keys, std::string& out) {
  const std::vector<Field> fields = ObservationFields(observation);
  std::vector<const Field*> chosen;
  if (keys == nullptr) {
    for (const Field& f : fields) chosen.push_back(&f);
  } else {
    for (const std::string& key : *keys) {
      auto it =
          std::find_if(fields.begin(), fields.end(), [&](const Field& f) { return f.key == key; });
      if (it == fields.end()) {
        std::vector<std::string> have;
        for (const Field& f : fields) have.push_back(f.key);
        return fmt::format(
            "the server wants observation key '{}', which this observation lacks "
            "(it has: {})",
            key, Join(have));
      }
      chosen.push_back(&*it);
    }
  }
  out.clear();
  StringStream stream{out};
  Packer pk(stream);
  pk.pack_map(3);
  PackStr(pk, "type");
  PackStr(pk, "act");
  PackStr(pk, "instruction");
  PackStr(pk, instruction);
  PackStr(pk, "observation");
  pk.pack_map(static_cast<std::uint32_t>(chosen.size()));
  for (const Field* f : chosen) {
    PackStr(pk, f->key);
    f->pack(pk);
  }
  return "";
}

std::string DecodeMetadata(std::string_view bytes, Metadata& out) {
  out = {};
  msgpack::object_handle handle;
  if (std::string err = Unpack(bytes, handle); !err.empty()) return "metadata: " + err;
  std::vector<std::pair<std::string, const Object*>> e;
  if (std::string err = MapEntries(handle.get(), "metadata", false, e); !err.empty()) return err;
  for (const auto& [k, v] : e) out.keys.push_back(k);
  const Object* version = Find(e, "protocol_version");
  if (!version) {
    return fmt::format(
        "metadata: no \"protocol_version\" (keys: {}); a DeCoBench policy server "
        "sends {{\"protocol\": \"{}\", \"protocol_version\": {}}} on connect "
        "(docs/remote_policy.md)",
        Join(out.keys), kProtocolName, kProtocolVersion);
  }
  if (version->type != msgpack::type::POSITIVE_INTEGER) {
    return fmt::format("metadata.protocol_version: a {}, expected an int", TypeName(*version));
  }
  if (version->via.u64 != static_cast<std::uint64_t>(kProtocolVersion)) {
    return fmt::format("metadata.protocol_version: the server speaks version {}, this client {}",
                       version->via.u64, kProtocolVersion);
  }
  out.protocol_version = kProtocolVersion;
  if (const Object* p = Find(e, "protocol")) {
    if (p->type != msgpack::type::STR || AsString(*p) != kProtocolName) {
      return fmt::format("metadata.protocol: expected \"{}\"", kProtocolName);
    }
  }
  if (const Object* p = Find(e, "policy")) {
    if (p->type != msgpack::type::STR) {
      return fmt::format("metadata.policy: a {}, expected str", TypeName(*p));
    }
    out.policy = AsString(*p);
  }
  if (const Object* k = Find(e, "observation_keys")) {
    if (k->type != msgpack::type::ARRAY) {
      return fmt::format("metadata.observation_keys: a {}, expected an array of str", TypeName(*k));
    }
    std::vector<std::string> keys;
    std::set<std::string> seen;
    for (std::uint32_t i = 0; i < k->via.array.size; ++i) {
      const Object& key = k->via.array.ptr[i];
      if (key.type != msgpack::type::STR) {
        return fmt::format("metadata.observation_keys[{}]: a {}, expected str", i, TypeName(key));
      }
      keys.push_back(AsString(key));
      if (!seen.insert(keys.back()).second) {
        return fmt::format("metadata.observation_keys: '{}' appears twice", keys.back());
      }
    }
    out.observation_keys = std::move(keys);
  }
  return "";
}

std::string DecodeResetReply(std::string_view bytes) {
  msgpack::object_handle handle;
  if (std::string err = Unpack(bytes, handle); !err.empty()) return "reset reply: " + err;
  std::vector<std::pair<std::string, const Object*>> e;
  if (std::string err = MapEntries(handle.get(), "reset reply", false, e); !err.empty()) return err;
  const Object* ok = Find(e, "ok");
  if (e.size() != 1 || !ok || ok->type != msgpack::type::BOOLEAN || !ok->via.boolean) {
    return "reset reply: expected exactly {\"ok\": true}";
  }
  return "";
}

std::string DecodeActionReply(std::string_view bytes, PolicyAction& out) {
  out = {};
  msgpack::object_handle handle;
  if (std::string err = Unpack(bytes, handle); !err.empty()) return "reply: " + err;
  std::vector<std::pair<std::string, const Object*>> e;
  if (std::string err = MapEntries(handle.get(), "reply", false, e); !err.empty()) return err;
  static const std::vector<std::string> kKnown = {"tcp_pose", "gripper_open", "ignore_collisions",
                                                  "motion",   "goal_pose",    "server_timing",
                                                  "info"};
  for (const auto& [k, v] : e) {
    if (std::find(kKnown.begin(), kKnown.end(), k) == kKnown.end()) {
      return fmt::format("reply: unknown key '{}' (allowed: {})", k, Join(kKnown));
    }
  }
  const Object* pose = Find(e, "tcp_pose");
  if (!pose) return "reply: missing key 'tcp_pose' (target TCP pose [7]: x y z qx qy qz qw)";
  if (std::string err = ParsePose(*pose, "reply.tcp_pose", out.tcp_pose); !err.empty()) return err;
  const Object* open = Find(e, "gripper_open");
  if (!open) return "reply: missing key 'gripper_open' (bool)";
  if (std::string err = ParseBool(*open, "reply.gripper_open", out.gripper_open); !err.empty()) {
    return err;
  }
  if (const Object* ic = Find(e, "ignore_collisions")) {
    if (std::string err = ParseBool(*ic, "reply.ignore_collisions", out.ignore_collisions);
        !err.empty()) {
      return err;
    }
  }
  if (const Object* m = Find(e, "motion")) {
    const std::string mode = m->type == msgpack::type::STR ? AsString(*m) : "";
    if (mode == "auto")
      out.mode = motion::MotionMode::kAuto;
    else if (mode == "linear")
      out.mode = motion::MotionMode::kLinear;
    else if (mode == "planned")
      out.mode = motion::MotionMode::kPlanned;
    else
      return "reply.motion: expected \"auto\", \"linear\" or \"planned\"";
  }
  if (const Object* g = Find(e, "goal_pose"); g && g->type != msgpack::type::NIL) {
    Pose goal;
    if (std::string err = ParsePose(*g, "reply.goal_pose", goal); !err.empty()) return err;
    out.goal_pose = goal;
  }
  return "";
}

std::string EncodeMetadata(const Metadata& metadata) {
  std::string out;
  StringStream stream{out};
  Packer pk(stream);
  pk.pack_map(3 + (metadata.observation_keys ? 1 : 0));
  PackStr(pk, "protocol");
  PackStr(pk, kProtocolName);
  PackStr(pk, "protocol_version");
  pk.pack_int(metadata.protocol_version);
  PackStr(pk, "policy");
  PackStr(pk, metadata.policy);
  if (metadata.observation_keys) {
    PackStr(pk, "observation_keys");
    pk.pack_array(static_cast<std::uint32_t>(metadata.observation_keys->size()));
    for (const std::string& k : *metadata.observation_keys) PackStr(pk, k);
  }
  return out;
}

std::string EncodeResetReply() {
  std::string out;
  StringStream stream{out};
  Packer pk(stream);
  pk.pack_map(1);
  PackStr(pk, "ok");
  pk.pack_true();
  return out;
}

std::string EncodeActionReply(const PolicyAction& action) {
  std::string out;
  StringStream stream{out};
  Packer pk(stream);
  pk.pack_map(4 + (action.goal_pose ? 1 : 0));
  PackStr(pk, "tcp_pose");
  PackPose(pk, action.tcp_pose);
  PackStr(pk, "gripper_open");
  pk.pack(action.gripper_open);
  PackStr(pk, "ignore_collisions");
  pk.pack(action.ignore_collisions);
  PackStr(pk, "motion");
  PackStr(pk, MotionModeName(action.mode));
  if (action.goal_pose) {
    PackStr(pk, "goal_pose");
    PackPose(pk, *action.goal_pose);
  }
  return out;
}

std::string DecodeRequest(std::string_view bytes, Request& out) {
  out = {};
  msgpack::object_handle handle;
  if (std::string err = Unpack(bytes, handle); !err.empty()) return "request: " + err;
  std::vector<std::pair<std::string, const Object*>> e;
  if (std::string err = MapEntries(handle.get(), "request", false, e); !err.empty()) return err;
  const Object* type = Find(e, "type");
  if (!type || type->type != msgpack::type::STR) return "request: missing str key 'type'";
  out.type = AsString(*type);
  std::vector<std::string> allowed = {"type"};
  if (out.type == "reset_skill" || out.type == "act") allowed.push_back("instruction");
  if (out.type == "act") allowed.push_back("observation");
  if (out.type != "reset_episode" && out.type != "reset_skill" && out.type != "act") {
    return fmt::format("request.type: unknown type '{}'", out.type);
  }
  for (const std::string& key : allowed) {
    if (!Find(e, key)) return fmt::format("request ({}): missing key '{}'", out.type, key);
  }
  if (e.size() != allowed.size()) {
    return fmt::format("request ({}): expected exactly the keys {}", out.type, Join(allowed));
  }
  if (const Object* i = Find(e, "instruction")) {
    if (i->type != msgpack::type::STR) return "request.instruction: expected str";
    out.instruction = AsString(*i);
  }
  if (const Object* o = Find(e, "observation")) return ParseObservation(*o, out.observation);
  return "";
}

}  // namespace decobench::policy::remote
