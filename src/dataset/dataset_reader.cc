#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/hdf5_util.h>
#include <decobench/dataset/image_codec.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace decobench::dataset {

namespace fs = std::filesystem;
using h5::DatasetIn;
using h5::Handle;
using h5::Loc;

struct DatasetReader::Impl {
  fs::path path;
  std::string name;  // file name used in messages
  Handle file;
  DatasetInfo info;
  std::vector<int> indices;
  std::int64_t total = 0;
};

namespace {

std::vector<std::string> ParseJsonList(const Loc& loc, const std::string& attr) {
  const std::string text = h5::ReadStringAttr(loc, attr);
  try {
    return nlohmann::json::parse(text).get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw h5::Error(
        loc.file, loc.path,
        fmt::format("attribute '{}' is not a JSON list of strings ({})", attr, e.what()));
  }
}

DatasetInfo ReadInfo(const Loc& root) {
  DatasetInfo info;
  info.format_version = static_cast<int>(h5::ReadIntAttr(root, "format_version"));
  if (info.format_version < 1 || info.format_version > kFormatVersion) {
    throw h5::Error(root.file, "/",
                    fmt::format("format_version {} is not supported (this reader knows 1..{})",
                                info.format_version, kFormatVersion));
  }
  info.task_id = h5::ReadStringAttr(root, "task_id");
  info.scene_xml = h5::ReadStringAttr(root, "scene_xml");
  info.control_rate_hz = h5::ReadDoubleAttr(root, "control_rate_hz");
  info.images_at_keyframes_only = h5::ReadBoolAttr(root, "images_at_keyframes_only");
  info.created_by = h5::ReadStringAttr(root, "created_by");
  // Absent in files written before provenance was recorded.
  if (h5::HasAttr(root, "provenance")) info.provenance = h5::ReadStringAttr(root, "provenance");
  const std::vector<std::string> names = h5::ReadStringArrayAttr(root, "camera_names");
  if (names.empty()) return info;
  Handle cameras = h5::OpenGroup(root, "cameras");
  Loc cameras_loc{cameras.get(), root.file, "/cameras"};
  for (const auto& name : names) {
    Handle g = h5::OpenGroup(cameras_loc, name);
    Loc loc{g.get(), root.file, cameras_loc.Child(name)};
    CameraSpec cam;
    cam.name = name;
    cam.width = static_cast<int>(h5::ReadIntAttr(loc, "width"));
    cam.height = static_cast<int>(h5::ReadIntAttr(loc, "height"));
    cam.near = h5::ReadDoubleAttr(loc, "near");
    cam.far = h5::ReadDoubleAttr(loc, "far");
    std::vector<double> k = h5::ReadDoubleArrayAttr(loc, "intrinsics", {3, 3});
    cam.intrinsics = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data());
    if (cam.width <= 0 || cam.height <= 0) {
      throw h5::Error(root.file, loc.path,
                      fmt::format("bad image size {}x{}", cam.width, cam.height));
    }
    info.cameras.push_back(std::move(cam));
  }
  return info;
}

// Reads a dataset of exactly `shape` into a vector of T (converted to mem_type).
template <typename T>
std::vector<T> ReadExact(const Loc& loc, const std::string& name, const std::vector<hsize_t>& shape,
                         hid_t mem_type, H5T_class_t type_class) {
  DatasetIn ds(loc, name);
  ds.ExpectShape(shape);
  ds.ExpectClass(type_class, type_class == H5T_FLOAT ? "floating-point" : "integer");
  std::vector<T> out(ds.NumElements());
  ds.ReadAll(mem_type, out.data());
  return out;
}

std::vector<double> ReadDoubles(const Loc& loc, const std::string& name,
                                const std::vector<hsize_t>& shape) {
  return ReadExact<double>(loc, name, shape, H5T_NATIVE_DOUBLE, H5T_FLOAT);
}

std::vector<int> ReadInts(const Loc& loc, const std::string& name,
                          const std::vector<hsize_t>& shape) {
  return ReadExact<int>(loc, name, shape, H5T_NATIVE_INT, H5T_INTEGER);
}

// A 1-D integer dataset of any length.
std::vector<int> ReadIntVector(const Loc& loc, const std::string& name) {
  DatasetIn ds(loc, name);
  if (ds.dims().size() != 1) {
    throw h5::Error(
        loc.file, ds.path(),
        fmt::format("expected a 1-D dataset, got shape {}", h5::ShapeString(ds.dims())));
  }
  ds.ExpectClass(H5T_INTEGER, "integer");
  std::vector<int> out(ds.NumElements());
  ds.ReadAll(H5T_NATIVE_INT, out.data());
  return out;
}

template <size_t N>
void Scatter(const std::vector<double>& flat, std::vector<Frame>& frames,
             std::array<double, N> Frame::*member) {
  for (size_t t = 0; t < frames.size(); ++t) {
    std::copy(flat.begin() + t * N, flat.begin() + (t + 1) * N, (frames[t].*member).begin());
  }
}

// Every number a learner or a replay reads is finite and consistent: states, poses, joints,
// keyframe actions (unit quaternions, gripper 0 or 1) and the per-frame `actions` that
// robomimic-style readers use instead of the keyframes (docs/dataset.md, "Checks on read").
void CheckNumbers(const Loc& d, const Loc& o, const Episode& ep) {
  auto finite = [&](const Loc& loc, const std::string& name, size_t row, const double* v,
                    size_t size) {
    for (size_t i = 0; i < size; ++i) {
      if (!std::isfinite(v[i])) {
        throw h5::Error(d.file, loc.Child(name),
                        fmt::format("row {} entry {} is {}: every value must be finite", row, i,
                                    v[i]));
      }
    }
  };
  for (size_t t = 0; t < ep.frames.size(); ++t) {
    const Frame& f = ep.frames[t];
    finite(o, "time", t, &f.time, 1);
    finite(o, "gripper_open_amount", t, &f.gripper_open_amount, 1);
    finite(o, "tcp_pose", t, f.tcp_pose.data(), f.tcp_pose.size());
    finite(o, "joint_positions", t, f.joint_positions.data(), f.joint_positions.size());
    finite(o, "joint_velocities", t, f.joint_velocities.data(), f.joint_velocities.size());
    finite(o, "finger_positions", t, f.finger_positions.data(), f.finger_positions.size());
    finite(d, "states", t, f.sim_state.data(), f.sim_state.size());
  }
  const Loc kl{d.id, d.file, d.Child("keyframes")};
  for (size_t k = 0; k < ep.keyframes.size(); ++k) {
    const KeyframeAction& kf = ep.keyframes[k];
    finite(kl, "action", k, kf.tcp_pose.data(), kf.tcp_pose.size());
    const double norm = std::sqrt(kf.tcp_pose[3] * kf.tcp_pose[3] + kf.tcp_pose[4] * kf.tcp_pose[4] +
                                  kf.tcp_pose[5] * kf.tcp_pose[5] + kf.tcp_pose[6] * kf.tcp_pose[6]);
    if (std::abs(norm - 1.0) > 1e-3) {
      throw h5::Error(d.file, kl.Child("action"),
                      fmt::format("row {}: the quaternion (entries 3-6) has norm {}, not 1", k,
                                  norm));
    }
  }
  if (!h5::Exists(d, "actions")) return;  // optional: derived from the keyframes
  const auto expected = PerFrameActions(ep);
  const std::vector<double> actions =
      ReadDoubles(d, "actions", {static_cast<hsize_t>(expected.size()), 8});
  for (size_t t = 0; t < expected.size(); ++t) {
    finite(d, "actions", t, actions.data() + 8 * t, 8);
    for (size_t i = 0; i < 8; ++i) {
      if (std::abs(actions[8 * t + i] - expected[t][i]) > 1e-9) {
        throw h5::Error(d.file, d.Child("actions"),
                        fmt::format("row {} entry {} is {}, but the keyframes give {} (frame t "
                                    "holds the action of the next keyframe)",
                                    t, i, actions[8 * t + i], expected[t][i]));
      }
    }
  }
}

Episode ReadEpisodeGroup(const Loc& data, const DatasetInfo& info, int index, bool with_images) {
  const std::string name = h5::DemoGroupName(index);
  Handle demo = h5::OpenGroup(data, name);
  Loc d{demo.get(), data.file, data.Child(name)};
  Episode ep;
  ep.index = index;
  const std::int64_t num_samples = h5::ReadIntAttr(d, "num_samples");
  if (num_samples <= 0) {
    throw h5::Error(d.file, d.path, fmt::format("num_samples is {}", num_samples));
  }
  ep.task_id = h5::ReadStringAttr(d, "task_id");
  ep.variation = static_cast<int>(h5::ReadIntAttr(d, "variation"));
  ep.variation_name = h5::ReadStringAttr(d, "variation_name");
  ep.seed = h5::ReadUintAttr(d, "seed");
  ep.instruction = h5::ReadStringAttr(d, "instruction");
  ep.skill_chain = ParseJsonList(d, "skill_chain");
  ep.skill_instructions = ParseJsonList(d, "skill_instructions");
  ep.success = h5::ReadBoolAttr(d, "success");
  const auto& reserved = ReservedEpisodeAttributes();
  for (const auto& attr : h5::ListAttrs(d)) {
    if (std::find(reserved.begin(), reserved.end(), attr) != reserved.end()) continue;
    if (!h5::AttrIsString(d, attr)) continue;
    ep.extra_attributes[attr] = h5::ReadStringAttr(d, attr);
  }

  const auto n = static_cast<hsize_t>(num_samples);
  ep.frames.resize(n);
  Handle obs = h5::OpenGroup(d, "obs");
  Loc o{obs.get(), d.file, d.Child("obs")};
  {
    auto time = ReadDoubles(o, "time", {n});
    auto opening = ReadDoubles(o, "gripper_open_amount", {n});
    auto gripper_open = ReadInts(o, "gripper_open", {n});
    auto skill = ReadInts(o, "skill_index", {n});
    for (hsize_t t = 0; t < n; ++t) {
      ep.frames[t].time = time[t];
      ep.frames[t].gripper_open_amount = opening[t];
      ep.frames[t].gripper_open = gripper_open[t];
      ep.frames[t].skill_index = skill[t];
    }
    Scatter(ReadDoubles(o, "tcp_pose", {n, 7}), ep.frames, &Frame::tcp_pose);
    Scatter(ReadDoubles(o, "joint_positions", {n, 7}), ep.frames, &Frame::joint_positions);
    Scatter(ReadDoubles(o, "joint_velocities", {n, 7}), ep.frames, &Frame::joint_velocities);
    Scatter(ReadDoubles(o, "finger_positions", {n, 2}), ep.frames, &Frame::finger_positions);
  }
  {
    DatasetIn states(d, "states");
    if (states.dims().size() != 2 || states.dims()[0] != n) {
      throw h5::Error(
          d.file, states.path(),
          fmt::format("expected shape [{}, S], got {}", n, h5::ShapeString(states.dims())));
    }
    states.ExpectClass(H5T_FLOAT, "floating-point");
    const hsize_t s = states.dims()[1];
    std::vector<double> flat(n * s);
    states.ReadAll(H5T_NATIVE_DOUBLE, flat.data());
    for (hsize_t t = 0; t < n; ++t) {
      ep.frames[t].sim_state.assign(flat.begin() + t * s, flat.begin() + (t + 1) * s);
    }
  }
  {
    Handle kg = h5::OpenGroup(d, "keyframes");
    Loc kl{kg.get(), d.file, d.Child("keyframes")};
    std::vector<int> frame_index = ReadIntVector(kl, "frame_index");
    const auto k = static_cast<hsize_t>(frame_index.size());
    auto action = ReadDoubles(kl, "action", {k, 8});
    auto ignore = ReadInts(kl, "ignore_collisions", {k});
    auto skill = ReadInts(kl, "skill_index", {k});
    for (hsize_t i = 0; i < k; ++i) {
      KeyframeAction kf;
      kf.frame_index = frame_index[i];
      std::copy(action.begin() + i * 8, action.begin() + i * 8 + 7, kf.tcp_pose.begin());
      const double gripper = action[i * 8 + 7];
      if (gripper != 0.0 && gripper != 1.0) {
        throw h5::Error(d.file, kl.Child("action"),
                        fmt::format("row {}: gripper (entry 7) is {}, not 0 or 1", i, gripper));
      }
      kf.gripper_open = static_cast<int>(gripper);
      kf.ignore_collisions = ignore[i];
      kf.skill_index = skill[i];
      if (kf.frame_index < 0 || static_cast<hsize_t>(kf.frame_index) >= n) {
        throw h5::Error(d.file, kl.Child("frame_index"),
                        fmt::format("entry {} is {}, outside [0, {})", i, kf.frame_index, n));
      }
      ep.keyframes.push_back(kf);
    }
  }
  ep.subtask_end_frames = ReadIntVector(d, "subtask_end_frames");
  CheckNumbers(d, o, ep);

  if (!with_images || info.cameras.empty()) return ep;
  // Image rows: one per frame, or one per listed frame when image_frame_index is present.
  std::vector<int> image_frames;
  if (h5::Exists(o, "image_frame_index")) {
    image_frames = ReadIntVector(o, "image_frame_index");
    for (size_t r = 0; r < image_frames.size(); ++r) {
      if (image_frames[r] < 0 || static_cast<hsize_t>(image_frames[r]) >= n ||
          (r > 0 && image_frames[r] <= image_frames[r - 1])) {
        throw h5::Error(d.file, o.Child("image_frame_index"),
                        fmt::format("entry {} ({}) is not an increasing frame index below {}", r,
                                    image_frames[r], n));
      }
    }
  } else {
    image_frames.resize(n);
    for (hsize_t t = 0; t < n; ++t) image_frames[t] = static_cast<int>(t);
  }
  const auto r = static_cast<hsize_t>(image_frames.size());
  for (int f : image_frames) ep.frames[f].cameras.resize(info.cameras.size());
  for (size_t c = 0; c < info.cameras.size(); ++c) {
    const CameraSpec& cam = info.cameras[c];
    const auto h = static_cast<hsize_t>(cam.height), w = static_cast<hsize_t>(cam.width);
    DatasetIn rgb(o, cam.name + "_rgb");
    rgb.ExpectShape({r, h, w, 3});
    rgb.ExpectClass(H5T_INTEGER, "integer");
    DatasetIn depth(o, cam.name + "_depth");
    depth.ExpectShape({r, h, w});
    // Format 1 stores metres as float32, format 2 millimetres as uint16 (0 = no surface).
    const bool depth_in_mm = info.format_version >= 2;
    if (depth_in_mm) {
      depth.ExpectClass(H5T_INTEGER, "integer (uint16 millimetres, format 2)");
    } else {
      depth.ExpectClass(H5T_FLOAT, "floating-point (metres, format 1)");
    }
    std::vector<std::uint16_t> depth_mm(depth_in_mm ? h * w : 0);
    DatasetIn mask(o, cam.name + "_mask");
    mask.ExpectShape({r, h, w});
    mask.ExpectClass(H5T_INTEGER, "integer");
    std::vector<double> extrinsics = ReadDoubles(o, cam.name + "_extrinsics", {r, 4, 4});
    for (hsize_t row = 0; row < r; ++row) {
      CameraFrame& cf = ep.frames[image_frames[row]].cameras[c];
      cf.rgb.resize(h * w * 3);
      cf.depth.resize(h * w);
      cf.mask.resize(h * w);
      rgb.ReadRow(row, H5T_NATIVE_UINT8, cf.rgb.data());
      if (depth_in_mm) {
        depth.ReadRow(row, H5T_NATIVE_UINT16, depth_mm.data());
        for (size_t i = 0; i < depth_mm.size(); ++i) cf.depth[i] = DecodeDepth(depth_mm[i], cam.far);
      } else {
        depth.ReadRow(row, H5T_NATIVE_FLOAT, cf.depth.data());
      }
      mask.ReadRow(row, H5T_NATIVE_INT32, cf.mask.data());
      cf.extrinsics = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(
          extrinsics.data() + row * 16);
    }
  }
  return ep;
}

}  // namespace

DatasetReader::DatasetReader(const fs::path& path) : impl_(std::make_unique<Impl>()) {
  h5::QuietErrors quiet;
  impl_->path = path;
  impl_->name = path.string();
  const std::string& name = impl_->name;
  if (!fs::exists(path)) throw h5::Error(path.string(), "", "no such file");
  htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) {
    std::string cause = h5::TakeErrorStack();
    throw h5::Error(path.string(), "",
                    cause.empty()
                        ? "not an HDF5 file (corrupt or truncated)"
                        : fmt::format("not an HDF5 file (corrupt or truncated): {}", cause));
  }
  h5::CheckBeforeOpen(path.string());  // what HDF5 would decode unchecked
  impl_->file = h5::CheckId(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path.string(), "",
                            "cannot open (corrupt or truncated file?)");
  Loc root{impl_->file.get(), name, "/"};
  impl_->info = ReadInfo(root);
  Handle data = h5::OpenGroup(root, "data");
  Loc data_loc{data.get(), name, "/data"};
  impl_->total = h5::ReadIntAttr(data_loc, "total");
  for (const auto& child : h5::ListChildren(data_loc)) {
    if (auto index = h5::ParseDemoGroupName(child)) impl_->indices.push_back(*index);
  }
  std::sort(impl_->indices.begin(), impl_->indices.end());
}

DatasetReader::DatasetReader(DatasetReader&&) noexcept = default;
DatasetReader& DatasetReader::operator=(DatasetReader&&) noexcept = default;
DatasetReader::~DatasetReader() = default;

const fs::path& DatasetReader::path() const { return impl_->path; }
const DatasetInfo& DatasetReader::info() const { return impl_->info; }
int DatasetReader::NumEpisodes() const { return static_cast<int>(impl_->indices.size()); }
const std::vector<int>& DatasetReader::EpisodeIndices() const { return impl_->indices; }
std::int64_t DatasetReader::TotalFrames() const { return impl_->total; }

bool DatasetReader::HasEpisode(int index) const {
  return std::binary_search(impl_->indices.begin(), impl_->indices.end(), index);
}

std::int64_t DatasetReader::NumFrames(int index) const {
  if (!HasEpisode(index)) {
    throw std::out_of_range(
        fmt::format("{}: /data/{}: missing", impl_->name, h5::DemoGroupName(index)));
  }
  h5::QuietErrors quiet;
  Loc root{impl_->file.get(), impl_->name, "/"};
  Handle data = h5::OpenGroup(root, "data");
  Loc data_loc{data.get(), impl_->name, "/data"};
  Handle demo = h5::OpenGroup(data_loc, h5::DemoGroupName(index));
  return h5::ReadIntAttr(Loc{demo.get(), impl_->name, data_loc.Child(h5::DemoGroupName(index))},
                         "num_samples");
}

Episode DatasetReader::ReadEpisode(int index, bool with_images) const {
  if (!HasEpisode(index)) {
    throw std::out_of_range(
        fmt::format("{}: /data/{}: missing", impl_->name, h5::DemoGroupName(index)));
  }
  h5::QuietErrors quiet;
  Loc root{impl_->file.get(), impl_->name, "/"};
  Handle data = h5::OpenGroup(root, "data");
  return ReadEpisodeGroup(Loc{data.get(), impl_->name, "/data"}, impl_->info, index, with_images);
}

}  // namespace decobench::dataset
