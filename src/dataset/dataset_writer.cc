#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/hdf5_util.h>
#include <decobench/dataset/image_codec.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <system_error>

namespace decobench::dataset {

namespace fs = std::filesystem;
using h5::Handle;
using h5::Loc;

namespace {

constexpr const char* kTmpSuffix = ".tmp";
constexpr const char* kLockName = ".lock";

std::string Name(const fs::path& p) { return p.string(); }

// File access properties: H5F_CLOSE_SEMI makes H5Fclose fail (instead of silently deferring the
// close and the final flush) if any object of the file were still open. The latest file format
// (superblock 3, object headers 2) checksums all metadata, which the reader requires
// (h5::CheckBeforeOpen): a corrupt byte there is then an error, not something HDF5 decodes.
Handle FileAccessProps(const std::string& file) {
  Handle fapl = h5::CheckId(H5Pcreate(H5P_FILE_ACCESS), file, "", "H5Pcreate failed");
  h5::Check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI), file, "", "H5Pset_fclose_degree");
  h5::Check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), file, "",
            "H5Pset_libver_bounds");
  return fapl;
}

Handle CreateFile(const fs::path& path) {
  const std::string file = path.string();
  Handle fcpl = h5::CheckId(H5Pcreate(H5P_FILE_CREATE), file, "", "H5Pcreate failed");
  // The root group is created from the file creation properties: no timestamps there either.
  h5::SetObjectCreationProps(fcpl.get(), file, "/");
  Handle fapl = FileAccessProps(file);
  return h5::CheckId(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), file, "",
                     "cannot create file");
}

void CloseFile(Handle& file, const std::string& name) {
  hid_t id = file.Release();
  h5::Check(H5Fclose(id), name, "", "cannot close file (flush failed or objects left open)");
}

nlohmann::json CameraJson(const CameraSpec& cam) {
  nlohmann::json k = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    k.push_back({cam.intrinsics(r, 0), cam.intrinsics(r, 1), cam.intrinsics(r, 2)});
  return {{"name", cam.name}, {"width", cam.width}, {"height", cam.height},
          {"near", cam.near}, {"far", cam.far},     {"intrinsics", k}};
}

// robomimic's data.attrs["env_args"]: enough to rebuild the environment.
std::string EnvArgsJson(const DatasetInfo& info) {
  nlohmann::json cameras = nlohmann::json::array();
  for (const auto& cam : info.cameras) cameras.push_back(CameraJson(cam));
  nlohmann::json env = {{"env_name", info.task_id},
                        {"type", "decobench"},
                        {"env_version", fmt::format("decobench-dataset-v{}", info.format_version)},
                        {"env_kwargs",
                         {{"task_id", info.task_id},
                          {"control_rate_hz", info.control_rate_hz},
                          {"camera_names",
                           [&] {
                             nlohmann::json n = nlohmann::json::array();
                             for (const auto& cam : info.cameras) n.push_back(cam.name);
                             return n;
                           }()},
                          {"cameras", cameras},
                          {"images_at_keyframes_only", info.images_at_keyframes_only}}}};
  return env.dump();
}

std::string JsonList(const std::vector<std::string>& items) { return nlohmann::json(items).dump(); }

// File attributes and /cameras (identical in per-episode and merged files).
void WriteFileHeader(const Loc& root, const DatasetInfo& info) {
  std::int32_t version = info.format_version;
  h5::WriteNumericAttr(root, "format_version", H5T_STD_I32LE, H5T_NATIVE_INT32, &version);
  h5::WriteAttr(root, "task_id", info.task_id);
  h5::WriteAttr(root, "scene_xml", info.scene_xml);
  h5::WriteNumericAttr(root, "control_rate_hz", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                       &info.control_rate_hz);
  h5::WriteBoolAttr(root, "images_at_keyframes_only", info.images_at_keyframes_only);
  h5::WriteAttr(root, "created_by", info.created_by);
  if (!info.provenance.empty()) h5::WriteAttr(root, "provenance", info.provenance);
  std::vector<std::string> names;
  for (const auto& cam : info.cameras) names.push_back(cam.name);
  h5::WriteAttr(root, "camera_names", names);

  Handle cameras = h5::CreateGroup(root, "cameras");
  Loc cameras_loc{cameras.get(), root.file, "/cameras"};
  for (const auto& cam : info.cameras) {
    Handle g = h5::CreateGroup(cameras_loc, cam.name);
    Loc loc{g.get(), root.file, cameras_loc.Child(cam.name)};
    std::int32_t w = cam.width, h = cam.height;
    h5::WriteNumericAttr(loc, "width", H5T_STD_I32LE, H5T_NATIVE_INT32, &w);
    h5::WriteNumericAttr(loc, "height", H5T_STD_I32LE, H5T_NATIVE_INT32, &h);
    h5::WriteNumericAttr(loc, "near", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &cam.near);
    h5::WriteNumericAttr(loc, "far", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &cam.far);
    // Eigen is column-major; HDF5 wants row-major.
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> k = cam.intrinsics;
    h5::WriteDoubleArrayAttr(loc, "intrinsics", {3, 3}, k.data());
  }
}

void WriteDataAttrs(const Loc& data, const DatasetInfo& info, std::int64_t total) {
  h5::WriteNumericAttr(data, "total", H5T_STD_I64LE, H5T_NATIVE_INT64, &total);
  h5::WriteAttr(data, "env_args", EnvArgsJson(info));
}

template <typename T, size_t N>
std::vector<T> Flatten(const std::vector<Frame>& frames, std::array<T, N> Frame::*member) {
  std::vector<T> out;
  out.reserve(frames.size() * N);
  for (const auto& f : frames) out.insert(out.end(), (f.*member).begin(), (f.*member).end());
  return out;
}

// Writes /data/demo_<i> of one episode (already validated).
void WriteEpisodeGroup(const Loc& data, const DatasetInfo& info, const Episode& ep,
                       int compression_level) {
  const std::string name = h5::DemoGroupName(ep.index);
  Handle demo = h5::CreateGroup(data, name);
  Loc d{demo.get(), data.file, data.Child(name)};
  const auto n = static_cast<hsize_t>(ep.frames.size());
  const auto k = static_cast<hsize_t>(ep.keyframes.size());
  const std::vector<int> image_frames = ImageFrameIndices(ep);
  const auto r = static_cast<hsize_t>(image_frames.size());

  // Attributes.
  std::int64_t num_samples = static_cast<std::int64_t>(n);
  h5::WriteNumericAttr(d, "num_samples", H5T_STD_I64LE, H5T_NATIVE_INT64, &num_samples);
  std::int32_t index = ep.index, variation = ep.variation;
  h5::WriteNumericAttr(d, "episode_index", H5T_STD_I32LE, H5T_NATIVE_INT32, &index);
  h5::WriteAttr(d, "task_id", ep.task_id);
  h5::WriteNumericAttr(d, "variation", H5T_STD_I32LE, H5T_NATIVE_INT32, &variation);
  h5::WriteAttr(d, "variation_name", ep.variation_name);
  h5::WriteNumericAttr(d, "seed", H5T_STD_U64LE, H5T_NATIVE_UINT64, &ep.seed);
  h5::WriteAttr(d, "instruction", ep.instruction);
  h5::WriteAttr(d, "skill_chain", JsonList(ep.skill_chain));
  h5::WriteAttr(d, "skill_instructions", JsonList(ep.skill_instructions));
  h5::WriteBoolAttr(d, "success", ep.success);
  std::int64_t num_keyframes = static_cast<std::int64_t>(k);
  std::int64_t num_image_frames = static_cast<std::int64_t>(r);
  h5::WriteNumericAttr(d, "num_keyframes", H5T_STD_I64LE, H5T_NATIVE_INT64, &num_keyframes);
  h5::WriteNumericAttr(d, "num_image_frames", H5T_STD_I64LE, H5T_NATIVE_INT64, &num_image_frames);
  for (const auto& [key, value] : ep.extra_attributes) h5::WriteAttr(d, key, value);

  // Observations.
  Handle obs = h5::CreateGroup(d, "obs");
  Loc o{obs.get(), d.file, d.Child("obs")};
  const h5::Layout images{.chunk_rows = true, .deflate_level = compression_level};
  // Image chunks are encoded here (or were at record time) and written as they are.
  std::optional<ImageEncoder> encoder;
  for (size_t c = 0; c < info.cameras.size(); ++c) {
    const CameraSpec& cam = info.cameras[c];
    const auto h = static_cast<hsize_t>(cam.height), w = static_cast<hsize_t>(cam.width);
    h5::ChunkWriter rgb(o, cam.name + "_rgb", H5T_STD_U8LE, {r, h, w, 3}, images);
    h5::ChunkWriter depth(o, cam.name + "_depth", H5T_STD_U16LE, {r, h, w}, images);
    const double scale = kDepthScale;
    h5::WriteNumericAttr(depth.loc(), "scale", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &scale);
    h5::ChunkWriter mask(o, cam.name + "_mask", H5T_STD_I32LE, {r, h, w}, images);
    std::vector<double> extrinsics;
    extrinsics.reserve(r * 16);
    for (hsize_t row = 0; row < r; ++row) {
      const CameraFrame& cf = ep.frames[image_frames[row]].cameras[c];
      if (cf.encoded) {
        rgb.Write(row, cf.encoded->rgb.data(), cf.encoded->rgb.size());
        depth.Write(row, cf.encoded->depth.data(), cf.encoded->depth.size());
        mask.Write(row, cf.encoded->mask.data(), cf.encoded->mask.size());
      } else {
        if (!encoder) encoder.emplace(compression_level);
        ImageEncoder::Chunks chunks =
            encoder->EncodeInPlace(cam, cf.rgb.data(), cf.depth.data(), cf.mask.data());
        rgb.Write(row, chunks.rgb->data(), chunks.rgb->size());
        depth.Write(row, chunks.depth->data(), chunks.depth->size());
        mask.Write(row, chunks.mask->data(), chunks.mask->size());
      }
      Eigen::Matrix<double, 4, 4, Eigen::RowMajor> e = cf.extrinsics;
      extrinsics.insert(extrinsics.end(), e.data(), e.data() + 16);
    }
    h5::WriteDataset(o, cam.name + "_extrinsics", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {r, 4, 4},
                     extrinsics.data());
  }
  if (!info.cameras.empty()) {
    h5::WriteDataset(o, "image_frame_index", H5T_STD_I32LE, H5T_NATIVE_INT, {r},
                     image_frames.data());
  }
  std::vector<double> time, opening;
  std::vector<std::int32_t> gripper_open, skill_index;
  for (const auto& f : ep.frames) {
    time.push_back(f.time);
    opening.push_back(f.gripper_open_amount);
    gripper_open.push_back(f.gripper_open);
    skill_index.push_back(f.skill_index);
  }
  h5::WriteDataset(o, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, time.data());
  h5::WriteDataset(o, "tcp_pose", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 7},
                   Flatten(ep.frames, &Frame::tcp_pose).data());
  h5::WriteDataset(o, "gripper_open_amount", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n},
                   opening.data());
  h5::WriteDataset(o, "gripper_open", H5T_STD_I32LE, H5T_NATIVE_INT32, {n}, gripper_open.data());
  h5::WriteDataset(o, "joint_positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 7},
                   Flatten(ep.frames, &Frame::joint_positions).data());
  h5::WriteDataset(o, "joint_velocities", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 7},
                   Flatten(ep.frames, &Frame::joint_velocities).data());
  h5::WriteDataset(o, "finger_positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 2},
                   Flatten(ep.frames, &Frame::finger_positions).data());
  h5::WriteDataset(o, "skill_index", H5T_STD_I32LE, H5T_NATIVE_INT32, {n}, skill_index.data());
  obs.Reset();

  // Full simulator states, per-frame actions, keyframes, subtask boundaries.
  const auto s = static_cast<hsize_t>(ep.frames.front().sim_state.size());
  std::vector<double> states;
  states.reserve(n * s);
  for (const auto& f : ep.frames)
    states.insert(states.end(), f.sim_state.begin(), f.sim_state.end());
  h5::WriteDataset(d, "states", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, s}, states.data());
  std::vector<double> actions;
  for (const auto& a : PerFrameActions(ep)) actions.insert(actions.end(), a.begin(), a.end());
  h5::WriteDataset(d, "actions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                   {static_cast<hsize_t>(actions.size() / 8), 8}, actions.data());

  Handle keyframes = h5::CreateGroup(d, "keyframes");
  Loc kl{keyframes.get(), d.file, d.Child("keyframes")};
  std::vector<std::int32_t> kf_index, kf_ignore, kf_skill;
  std::vector<double> kf_action;
  for (const auto& kf : ep.keyframes) {
    kf_index.push_back(kf.frame_index);
    kf_ignore.push_back(kf.ignore_collisions);
    kf_skill.push_back(kf.skill_index);
    auto a = ActionVector(kf);
    kf_action.insert(kf_action.end(), a.begin(), a.end());
  }
  h5::WriteDataset(kl, "frame_index", H5T_STD_I32LE, H5T_NATIVE_INT32, {k}, kf_index.data());
  h5::WriteDataset(kl, "action", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {k, 8}, kf_action.data());
  h5::WriteDataset(kl, "ignore_collisions", H5T_STD_I32LE, H5T_NATIVE_INT32, {k}, kf_ignore.data());
  h5::WriteDataset(kl, "skill_index", H5T_STD_I32LE, H5T_NATIVE_INT32, {k}, kf_skill.data());
  keyframes.Reset();

  h5::WriteDataset(d, "subtask_end_frames", H5T_STD_I32LE, H5T_NATIVE_INT,
                   {static_cast<hsize_t>(ep.subtask_end_frames.size())},
                   ep.subtask_end_frames.data());
}

void FsyncPath(const fs::path& path, bool directory) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
  if (fd < 0) {
    throw std::system_error(errno, std::generic_category(),
                            fmt::format("{}: cannot open for fsync", path.string()));
  }
  int rc = ::fsync(fd);
  int err = errno;
  ::close(fd);
  if (rc != 0) {
    throw std::system_error(err, std::generic_category(),
                            fmt::format("{}: fsync failed", path.string()));
  }
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The index of a "demo_<i>.hdf5" file name, or nullopt.
std::optional<int> ParseEpisodeFileName(const std::string& name) {
  if (!EndsWith(name, ".hdf5")) return std::nullopt;
  return h5::ParseDemoGroupName(name.substr(0, name.size() - 5));
}

void CheckCompression(int level) {
  if (level < 0 || level > 9) {
    throw std::invalid_argument(
        fmt::format("WriterOptions.compression_level: is {}, must be 0-9", level));
  }
  if (level > 0 &&
      (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0 || H5Zfilter_avail(H5Z_FILTER_SHUFFLE) <= 0)) {
    throw std::runtime_error("this HDF5 library lacks the deflate or shuffle filter");
  }
}

// Encoded images must have been compressed as this file declares.
void CheckEncodedLevel(const Episode& episode, int compression_level) {
  for (size_t t = 0; t < episode.frames.size(); ++t) {
    for (size_t c = 0; c < episode.frames[t].cameras.size(); ++c) {
      const auto& encoded = episode.frames[t].cameras[c].encoded;
      if (encoded && encoded->compression_level != compression_level) {
        throw std::invalid_argument(fmt::format(
            "episode.frames[{}].cameras[{}].encoded: compressed at level {}, but the dataset is "
            "written at level {} (WriterOptions::compression_level)",
            t, c, encoded->compression_level, compression_level));
      }
    }
  }
}

// Writes a dataset file at `path` (not atomic): `info`'s header, then a /data group that `fill`
// fills, then /data's attributes with the frame total that `fill` returns.
void WriteDatasetFile(const fs::path& path, const DatasetInfo& info,
                      const std::function<std::int64_t(const Loc& data)>& fill) {
  h5::QuietErrors quiet;
  const std::string file_name = Name(path);
  Handle file = CreateFile(path);
  {
    Loc root{file.get(), file_name, "/"};
    WriteFileHeader(root, info);
    Handle data = h5::CreateGroup(root, "data");
    const Loc data_loc{data.get(), file_name, "/data"};
    WriteDataAttrs(data_loc, info, fill(data_loc));
  }
  CloseFile(file, file_name);
}

// Writes `build(tmp)` to "<final_path>.<tag>.tmp", fsyncs it (when durable), calls the hook,
// and renames it to `final_path`; a failed build removes the temporary file.
void CommitFile(const fs::path& final_path, const std::string& tag, bool durable,
                const std::function<void(const fs::path&)>& build,
                const std::function<void(const fs::path&, const fs::path&)>& before_commit) {
  const fs::path tmp(fmt::format("{}.{}{}", final_path.string(), tag, kTmpSuffix));
  try {
    build(tmp);
    if (durable) FsyncPath(tmp, false);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  // An exception from the hook behaves like a crash here: the temporary file stays behind.
  if (before_commit) before_commit(tmp, final_path);
  fs::rename(tmp, final_path);  // atomic replacement on POSIX file systems
  if (durable) FsyncPath(final_path.parent_path(), true);
}

}  // namespace

void WriteEpisodeFile(const fs::path& path, const DatasetInfo& info, const Episode& episode,
                      int compression_level) {
  ValidateInfo(info);
  ValidateEpisode(info, episode);
  CheckCompression(compression_level);
  CheckEncodedLevel(episode, compression_level);
  WriteDatasetFile(path, info, [&](const Loc& data) {
    WriteEpisodeGroup(data, info, episode, compression_level);
    return static_cast<std::int64_t>(episode.frames.size());
  });
}

void WriteMergedFile(const fs::path& path, const DatasetInfo& info,
                     const std::vector<EpisodeSource>& sources) {
  WriteDatasetFile(path, info, [&](const Loc& data) {
    const std::string& file_name = data.file;
    Handle copy_props = h5::CheckId(H5Pcreate(H5P_OBJECT_COPY), file_name, "", "H5Pcreate failed");
    std::map<fs::path, Handle> open_sources;  // each source file opened once
    std::int64_t total = 0;
    for (const EpisodeSource& source : sources) {
      const std::string source_name = Name(source.file);
      Handle& handle = open_sources[source.file];
      if (!handle.valid()) {
        handle = h5::CheckId(H5Fopen(source.file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                             source_name, "", "cannot open the episode's file");
      }
      const std::string group = "/data/" + h5::DemoGroupName(source.index);
      {
        Handle demo = h5::CheckId(H5Gopen2(handle.get(), group.c_str(), H5P_DEFAULT), source_name,
                                  group, "cannot open episode group");
        total += h5::ReadIntAttr(Loc{demo.get(), source_name, group}, "num_samples");
      }
      h5::Check(H5Ocopy(handle.get(), group.c_str(), data.id,
                        h5::DemoGroupName(source.index).c_str(), copy_props.get(), H5P_DEFAULT),
                file_name, group, fmt::format("cannot copy the episode from {}", source_name));
    }
    return total;
  });
}

void MergeDatasetFiles(const std::vector<fs::path>& inputs, const fs::path& out_file) {
  if (inputs.empty()) throw std::invalid_argument("MergeDatasetFiles: no input files");
  std::vector<EpisodeSource> sources;
  std::map<int, fs::path> owner;
  std::optional<DatasetInfo> info;
  fs::path first;
  for (const fs::path& input : inputs) {
    const DatasetReader reader(input);  // validates; names the file
    if (!info) {
      info = reader.info();
      first = input;
    } else if (std::string diff = LayoutDifference(*info, reader.info()); !diff.empty()) {
      throw std::runtime_error(fmt::format(
          "{}: was written with another layout or configuration than {} ({}); the files of one "
          "merge come from the shards of one run",
          input.string(), first.string(), diff));
    } else if (info->created_by != reader.info().created_by) {
      throw std::runtime_error(fmt::format(
          "{}: was made by `{}`, {} by `{}`; the files of one merge come from one command",
          input.string(), reader.info().created_by, first.string(), info->created_by));
    }
    for (int index : reader.EpisodeIndices()) {
      auto [it, fresh] = owner.emplace(index, input);
      if (!fresh) {
        throw std::runtime_error(fmt::format(
            "{}: episode {} is also in {}; each episode belongs to one shard, so one file is "
            "from another run: move it away",
            input.string(), index, it->second.string()));
      }
    }
  }
  for (const auto& [index, file] : owner) sources.push_back({index, file});
  const std::string tag = fmt::format("{}-merge", ::getpid());
  CommitFile(
      out_file, tag, true, [&](const fs::path& tmp) { WriteMergedFile(tmp, *info, sources); },
      nullptr);
}

DatasetWriter::DatasetWriter(const fs::path& out_dir, DatasetInfo info, WriterOptions options)
    : info_(std::move(info)), options_(std::move(options)), out_dir_(out_dir) {
  ValidateInfo(info_);
  CheckCompression(options_.compression_level);
  staging_dir_ = out_dir_ / info_.task_id;
  final_path_ = out_dir_ / (info_.task_id + ".hdf5");
  lock_path_ = staging_dir_ / kLockName;
  static std::atomic<int> writer_count{0};
  tmp_tag_ = fmt::format("{}-{}", ::getpid(), writer_count++);
  fs::create_directories(staging_dir_);

  lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw std::system_error(errno, std::generic_category(),
                            fmt::format("{}: cannot create the lock file", lock_path_.string()));
  }
  try {
    // Alone: temporary files can only be debris of dead writers. Otherwise leave them alone.
    const bool exclusive = ::flock(lock_fd_, LOCK_EX | LOCK_NB) == 0;
    if (!exclusive) LockShared();
    if (exclusive) RemoveLeftovers();
    Scan(exclusive);
    if (exclusive) LockShared();
  } catch (...) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw;
  }
}

DatasetWriter::~DatasetWriter() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

bool DatasetWriter::TryLockExclusive() {
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) == 0) return true;
  if (errno != EWOULDBLOCK) {
    throw std::system_error(errno, std::generic_category(),
                            fmt::format("{}: cannot lock", lock_path_.string()));
  }
  LockShared();  // a failed conversion may have dropped the shared lock
  return false;
}

void DatasetWriter::LockShared() {
  // Blocks only while another writer holds the lock exclusively (clean-up or Finalize).
  while (::flock(lock_fd_, LOCK_SH) != 0) {
    if (errno != EINTR) {
      throw std::system_error(errno, std::generic_category(),
                              fmt::format("{}: cannot lock", lock_path_.string()));
    }
  }
}

void DatasetWriter::RemoveLeftovers() {
  // Everything temporary in the staging folder; in out_dir only "<task_id>.hdf5.<tag>.tmp".
  for (const auto& entry : fs::directory_iterator(staging_dir_)) {
    if (EndsWith(entry.path().filename().string(), kTmpSuffix)) fs::remove(entry.path());
  }
  const std::string stem = info_.task_id + ".hdf5";
  for (const auto& entry : fs::directory_iterator(out_dir_)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(stem, 0) != 0 || !EndsWith(name, kTmpSuffix)) continue;
    const std::string rest = name.substr(stem.size());  // ".tmp" or ".<pid>-<n>.tmp"
    if (rest.find_first_not_of(".0123456789-tmp") == std::string::npos) fs::remove(entry.path());
  }
}

void DatasetWriter::Scan(bool exclusive) {
  merged_.clear();
  if (fs::exists(final_path_)) {
    DatasetReader merged(final_path_);
    if (std::string diff = LayoutDifference(info_, merged.info()); !diff.empty()) {
      throw std::runtime_error(
          fmt::format("{}: was written with a different layout or configuration ({}); use another "
                      "output folder or delete it",
                      final_path_.string(), diff));
    }
    merged_.insert(merged.EpisodeIndices().begin(), merged.EpisodeIndices().end());
  }
  std::set<int> staged;
  for (const auto& entry : fs::directory_iterator(staging_dir_)) {
    std::optional<int> index = ParseEpisodeFileName(entry.path().filename().string());
    if (!index) continue;             // temporary, set-aside or foreign files
    if (staged_.count(*index) > 0) {  // already validated
      staged.insert(*index);
      continue;
    }
    std::optional<DatasetReader> reader;
    try {
      reader.emplace(entry.path());
    } catch (const std::exception&) {
      // Only possible after a power loss with durable = false or outside interference. Keep the
      // bytes for inspection but do not count the episode: it will be written again.
      if (exclusive) fs::rename(entry.path(), fs::path(entry.path().string() + ".corrupt"));
      continue;
    }
    if (std::string diff = LayoutDifference(info_, reader->info()); !diff.empty()) {
      throw std::runtime_error(
          fmt::format("{}: was written with a different layout or configuration ({}); use another "
                      "output folder or delete {}",
                      entry.path().string(), diff, staging_dir_.string()));
    }
    if (reader->NumEpisodes() == 1 && reader->HasEpisode(*index)) staged.insert(*index);
  }
  staged_ = std::move(staged);
}

void DatasetWriter::Refresh() { Scan(false); }

fs::path DatasetWriter::EpisodePath(int index) const {
  return staging_dir_ / (h5::DemoGroupName(index) + ".hdf5");
}

std::set<int> DatasetWriter::FinishedEpisodes() const {
  std::set<int> all = staged_;
  all.insert(merged_.begin(), merged_.end());
  return all;
}

bool DatasetWriter::IsFinished(int index) const {
  return staged_.count(index) > 0 || merged_.count(index) > 0;
}

void DatasetWriter::Commit(const fs::path& final_path,
                           const std::function<void(const fs::path&)>& build) {
  CommitFile(final_path, tmp_tag_, options_.durable, build, options_.before_commit);
}

void DatasetWriter::WriteEpisode(const Episode& episode) {
  ValidateEpisode(info_, episode);
  Commit(EpisodePath(episode.index), [&](const fs::path& tmp) {
    WriteEpisodeFile(tmp, info_, episode, options_.compression_level);
  });
  staged_.insert(episode.index);
}

fs::path DatasetWriter::Finalize(bool remove_episode_files) {
  if (!TryLockExclusive()) {
    throw std::runtime_error(fmt::format(
        "{}: another writer of task '{}' is still running; finalize after it has finished",
        lock_path_.string(), info_.task_id));
  }
  struct Relock {
    DatasetWriter* self;
    ~Relock() { ::flock(self->lock_fd_, LOCK_SH); }  // exclusive -> shared cannot conflict
  } relock{this};
  Scan(true);
  const std::set<int> episodes = FinishedEpisodes();
  std::vector<EpisodeSource> sources;
  for (int index : episodes) {
    sources.push_back({index, staged_.count(index) > 0 ? EpisodePath(index) : final_path_});
  }
  Commit(final_path_, [&](const fs::path& tmp) { WriteMergedFile(tmp, info_, sources); });
  merged_ = episodes;
  if (remove_episode_files) {
    for (int index : staged_) fs::remove(EpisodePath(index));
    staged_.clear();
    if (options_.durable) FsyncPath(staging_dir_, true);
  }
  return final_path_;
}

}  // namespace decobench::dataset
