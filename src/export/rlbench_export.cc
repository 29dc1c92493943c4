#include <decobench/dataset/dataset_reader.h>
#include <decobench/export/pickle_writer.h>
#include <decobench/export/rlbench_export.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>
#include <png.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

namespace decobench::exporter {
namespace fs = std::filesystem;

namespace {

// RLBench's camera names; each has <name>_{rgb,depth,mask,point_cloud} Observation attributes.
const std::vector<std::string>& RlbenchCameras() {
  static const std::vector<std::string> names = {"left_shoulder", "right_shoulder", "overhead",
                                                 "wrist", "front"};
  return names;
}

void PushMatrix(PickleWriter& w, const double* data, std::int64_t rows, std::int64_t cols) {
  std::vector<double> values(static_cast<size_t>(rows * cols));
  for (std::int64_t r = 0; r < rows; ++r) {
    for (std::int64_t c = 0; c < cols; ++c)
      values[r * cols + c] = data[c * rows + r];  // Eigen is column-major
  }
  w.Float64Array({rows, cols}, values);
}

template <size_t N>
void PushVector(PickleWriter& w, const std::array<double, N>& v) {
  w.Float64Array({static_cast<std::int64_t>(N)}, std::vector<double>(v.begin(), v.end()));
}

void PushObservation(PickleWriter& w, const dataset::DatasetInfo& info, const dataset::Frame& frame,
                     int frame_index, double ignore_collisions) {
  w.BeginObject("rlbench.backend.observation", "Observation");
  w.EmptyDict();
  w.Mark();
  // Images and point clouds are stored as PNGs (or not at all), as RLBench's dataset generator
  // does before pickling.
  for (const std::string& camera : RlbenchCameras()) {
    for (const char* kind : {"rgb", "depth", "mask", "point_cloud"}) {
      w.String(camera + "_" + kind);
      w.None();
    }
  }
  w.String("joint_velocities");
  PushVector(w, frame.joint_velocities);
  w.String("joint_positions");
  PushVector(w, frame.joint_positions);
  w.String("joint_forces");
  w.None();
  w.String("gripper_open");
  w.Float(static_cast<double>(frame.gripper_open));
  w.String("gripper_pose");
  PushVector(w, frame.tcp_pose);
  w.String("gripper_matrix");
  const Eigen::Matrix4d pose = PoseMatrix(frame.tcp_pose);
  PushMatrix(w, pose.data(), 4, 4);
  w.String("gripper_joint_positions");
  PushVector(w, frame.finger_positions);
  w.String("gripper_touch_forces");
  w.None();
  w.String("task_low_dim_state");
  w.None();
  // PerAct's fork of RLBench records the flag of the waypoint being moved to at every frame.
  w.String("ignore_collisions");
  w.Float64Array({}, {ignore_collisions});
  w.String("misc");
  w.EmptyDict();
  w.Mark();
  for (size_t c = 0; c < info.cameras.size(); ++c) {
    const dataset::CameraSpec& spec = info.cameras[c];
    const Eigen::Matrix4d extrinsics = RlbenchExtrinsics(frame.cameras.at(c).extrinsics);
    const Eigen::Matrix3d intrinsics = RlbenchIntrinsics(spec.intrinsics);
    w.String(spec.name + "_camera_extrinsics");
    PushMatrix(w, extrinsics.data(), 4, 4);
    w.String(spec.name + "_camera_intrinsics");
    PushMatrix(w, intrinsics.data(), 3, 3);
    w.String(spec.name + "_camera_near");
    w.Float(spec.near);
    w.String(spec.name + "_camera_far");
    w.Float(spec.far);
  }
  w.String("decobench_frame_index");
  w.Int(frame_index);
  w.String("decobench_time");
  w.Float(frame.time);
  w.String("decobench_skill_index");
  w.Int(frame.skill_index);
  w.SetItemsFromMark();
  w.SetItemsFromMark();
  w.EndObject();
}

// libpng error handling: the error callback longjmps back into WritePngBuffer's setjmp.
void PngError(png_structp png, png_const_charp message) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  if (text) *text = message;
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}

void PngAppend(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void PngFlush(png_structp) {}

// Encodes into `out`; returns false (and sets `error`) on a libpng error. Only trivially
// destructible locals live between setjmp and the end, as longjmp requires.
bool WritePngBuffer(std::string* out, std::string* error, png_bytep* rows, int width, int height,
                    int color_type, int level) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, PngError, PngWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, out, PngAppend, PngFlush);
  png_set_compression_level(png, level);
  // No row filters: on rendered RGB, 24-bit depth and coded masks this gave smaller files than
  // libpng's adaptive choice (27.0 vs 28.5 MB for 6 open_drawer episodes) in half the time.
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

std::int64_t WriteFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    throw std::runtime_error(
        fmt::format("{}: cannot write ({} bytes); check the free space and "
                    "permissions of the output folder",
                    path.string(), bytes.size()));
  }
  return static_cast<std::int64_t>(bytes.size());
}

std::int64_t WritePng(const fs::path& path, const std::uint8_t* pixels, int width, int height,
                      int channels, int level) {
  WritePngFile(path, pixels, width, height, channels, level);
  return static_cast<std::int64_t>(fs::file_size(path));
}

// The dataset files named by `inputs`: files as given, folders' *.hdf5 in name order.
std::vector<fs::path> DatasetFiles(const std::vector<fs::path>& inputs) {
  if (inputs.empty()) throw std::invalid_argument("export: no input given (--in FILE_OR_FOLDER)");
  std::vector<fs::path> files;
  for (const fs::path& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::directory_iterator(in)) {
        if (entry.is_regular_file() && entry.path().extension() == ".hdf5")
          found.push_back(entry.path());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) {
        throw std::invalid_argument(fmt::format(
            "{}: the folder holds no dataset (*.hdf5); give the folder `decobench generate` or "
            "`decobench decompose` wrote, or a dataset file",
            in.string()));
      }
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(in, ec)) {
      files.push_back(in);
    } else {
      throw std::invalid_argument(fmt::format("{}: no such dataset file or folder", in.string()));
    }
  }
  return files;
}

// Frame t's ignore-collisions flag: the one of the keyframe being moved to (the first with
// frame_index > t; the last keyframe at or after it), as PerAct's fork records it.
std::vector<double> PerFrameIgnoreCollisions(const dataset::Episode& episode) {
  std::vector<double> flags(episode.frames.size(), 0.0);
  size_t k = 0;
  for (size_t t = 0; t < flags.size() && !episode.keyframes.empty(); ++t) {
    while (k + 1 < episode.keyframes.size() &&
           episode.keyframes[k].frame_index <= static_cast<int>(t)) {
      ++k;
    }
    flags[t] = episode.keyframes[k].ignore_collisions ? 1.0 : 0.0;
  }
  return flags;
}

}  // namespace

std::vector<std::uint8_t> EncodeDepthRgb(const std::vector<float>& depth_m, double near,
                                         double far) {
  if (!(far > near)) {
    throw std::invalid_argument(
        fmt::format("depth encoding: far ({}) must be greater than near ({})", far, near));
  }
  std::vector<std::uint8_t> rgb(depth_m.size() * 3);
  const double range = far - near;
  const float far_float = static_cast<float>(far);
  for (size_t i = 0; i < depth_m.size(); ++i) {
    double d = (static_cast<double>(depth_m[i]) - near) / range;
    if (!(d >= 0.0)) d = 0.0;  // also NaN
    // Depth images are float: `far` rounded to float (no surface) is the far plane, 1.0.
    if (d > 1.0 || depth_m[i] >= far_float) d = 1.0;
    const auto v = static_cast<std::uint32_t>(std::floor(d * kRlbenchDepthScale + 0.5));
    rgb[3 * i] = static_cast<std::uint8_t>(v >> 16);
    rgb[3 * i + 1] = static_cast<std::uint8_t>((v >> 8) & 0xff);
    rgb[3 * i + 2] = static_cast<std::uint8_t>(v & 0xff);
  }
  return rgb;
}

std::vector<std::uint8_t> EncodeMaskRgb(const std::vector<std::int32_t>& mask) {
  std::vector<std::uint8_t> rgb(mask.size() * 3);
  for (size_t i = 0; i < mask.size(); ++i) {
    const std::uint32_t handle = mask[i] < 0 ? 0u : static_cast<std::uint32_t>(mask[i]) + 1u;
    if (handle > 0xffffffu) {
      throw std::invalid_argument(
          fmt::format("mask encoding: geom id {} does not fit RLBench's 24-bit handles", mask[i]));
    }
    rgb[3 * i] = static_cast<std::uint8_t>(handle & 0xff);
    rgb[3 * i + 1] = static_cast<std::uint8_t>((handle >> 8) & 0xff);
    rgb[3 * i + 2] = static_cast<std::uint8_t>(handle >> 16);
  }
  return rgb;
}

Eigen::Matrix3d RlbenchIntrinsics(const Eigen::Matrix3d& opencv) {
  Eigen::Matrix3d k = opencv;
  k(0, 0) = -opencv(0, 0);
  k(1, 1) = -opencv(1, 1);
  return k;
}

Eigen::Matrix4d RlbenchExtrinsics(const Eigen::Matrix4d& opencv_camera_to_world) {
  Eigen::Matrix4d e = opencv_camera_to_world;
  e.col(0).head<3>() = -opencv_camera_to_world.col(0).head<3>();
  e.col(1).head<3>() = -opencv_camera_to_world.col(1).head<3>();
  return e;
}

Eigen::Matrix4d PoseMatrix(const std::array<double, 7>& pose) {
  Eigen::Quaterniond q(pose[6], pose[3], pose[4], pose[5]);
  q.normalize();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q.toRotationMatrix();
  m(0, 3) = pose[0];
  m(1, 3) = pose[1];
  m(2, 3) = pose[2];
  return m;
}

std::string LowDimPickle(const dataset::DatasetInfo& info, const dataset::Episode& episode,
                         int variation_number) {
  const std::vector<double> ignore = PerFrameIgnoreCollisions(episode);
  PickleWriter w;
  w.BeginObject("rlbench.demo", "Demo");
  w.EmptyDict();
  w.Mark();
  w.String("_observations");
  w.EmptyList();
  w.Mark();
  for (size_t t = 0; t < episode.frames.size(); ++t) {
    if (episode.frames[t].cameras.size() != info.cameras.size()) {
      throw std::invalid_argument(fmt::format(
          "episode {} frame {}: has no images; RLBench's layout needs images at every frame",
          episode.index, t));
    }
    PushObservation(w, info, episode.frames[t], static_cast<int>(t), ignore[t]);
  }
  w.AppendsFromMark();
  // RLBench stores numpy's random state here (for Demo.restore_state); the simulator state
  // that reproduces a DeCoBench episode is its seed, kept under random_seed's side.
  w.String("random_seed");
  w.None();
  w.String("num_reset_attempts");
  w.None();
  w.String("variation_number");
  w.Int(variation_number);
  w.String("decobench_seed");
  w.Int(static_cast<std::int64_t>(episode.seed));
  w.String("decobench_episode_index");
  w.Int(episode.index);
  // The keyframes the demonstrator executed (the dataset's keyframes/frame_index); RLBench-based
  // learners recompute theirs from joint velocities and the gripper (docs/export.md).
  w.String("decobench_keyframes");
  w.EmptyList();
  w.Mark();
  for (const dataset::KeyframeAction& k : episode.keyframes) w.Int(k.frame_index);
  w.AppendsFromMark();
  w.SetItemsFromMark();
  w.EndObject();
  return w.Finish();
}

std::string DescriptionsPickle(const std::vector<std::string>& descriptions) {
  PickleWriter w;
  w.EmptyList();
  w.Mark();
  for (const std::string& d : descriptions) w.String(d);
  w.AppendsFromMark();
  return w.Finish();
}

std::string IntPickle(int value) {
  PickleWriter w;
  w.Int(value);
  return w.Finish();
}

void WritePngFile(const fs::path& path, const std::uint8_t* pixels, int width, int height,
                  int channels, int level) {
  if (channels < 1 || channels > 4 || width <= 0 || height <= 0 || !pixels) {
    throw std::invalid_argument(fmt::format("{}: cannot write a {}x{} PNG with {} channels",
                                            path.string(), width, height, channels));
  }
  if (level < 0 || level > 9) {
    throw std::invalid_argument(fmt::format("PNG compression level {} is not 0-9", level));
  }
  static constexpr int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                        PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int r = 0; r < height; ++r) {
    rows[r] = const_cast<png_bytep>(pixels + static_cast<size_t>(r) * width * channels);
  }
  std::string encoded, error;
  encoded.reserve(static_cast<size_t>(width) * height * channels / 2 + 256);
  if (!WritePngBuffer(&encoded, &error, rows.data(), width, height, kColorTypes[channels - 1],
                      level)) {
    throw std::runtime_error(fmt::format("{}: cannot encode PNG: {}", path.string(),
                                         error.empty() ? "libpng failed" : error));
  }
  WriteFile(path, encoded);
}

RlbenchExportSummary ExportRlbench(const RlbenchExportOptions& options,
                                   const std::function<void(const std::string&)>& progress) {
  if (options.out_dir.empty()) {
    throw std::invalid_argument("export: no output folder given (--out DIR)");
  }
  // "out/" and "out" are the same folder; its temporary sibling must be outside it.
  fs::path out = fs::absolute(options.out_dir).lexically_normal();
  if (!out.has_filename()) out = out.parent_path();
  if (options.png_level < 0 || options.png_level > 9) {
    throw std::invalid_argument(fmt::format("export: PNG level {} is not 0-9", options.png_level));
  }
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) {
      throw std::invalid_argument(
          fmt::format("{}: exists and is not a folder; choose another --out (nothing was written)",
                      out.string()));
    }
    if (!fs::is_empty(out, ec)) {
      throw std::invalid_argument(fmt::format(
          "{}: the output folder exists and is not empty; choose a new folder or remove it "
          "(nothing was written, nothing overwritten)",
          out.string()));
    }
  }

  // Open every dataset first: a corrupt or unsuitable file stops the export before any output.
  const std::vector<fs::path> files = DatasetFiles(options.inputs);
  std::vector<dataset::DatasetReader> readers;
  std::set<std::string> task_ids;
  for (const fs::path& file : files) {
    try {
      readers.emplace_back(file);
    } catch (const std::exception& e) {
      throw std::runtime_error(
          fmt::format("cannot export {}: {} (nothing was written)", file.string(), e.what()));
    }
    const dataset::DatasetInfo& info = readers.back().info();
    if (info.cameras.empty()) {
      throw std::invalid_argument(fmt::format(
          "{}: the dataset has no cameras (generated with --images none); RLBench's layout needs "
          "images at every frame: regenerate with `decobench generate --images all`",
          file.string()));
    }
    if (info.images_at_keyframes_only) {
      throw std::invalid_argument(fmt::format(
          "{}: the dataset has images only at keyframes (generated with --images keyframes); "
          "RLBench's layout needs images at every frame, and keeping only the frames with images "
          "would change the keyframes RLBench-based training recomputes from joint velocities: "
          "regenerate with `decobench generate --images all`",
          file.string()));
    }
    if (!task_ids.insert(info.task_id).second) {
      throw std::invalid_argument(fmt::format(
          "{}: a second dataset of task '{}' among the inputs; export one dataset per task",
          file.string(), info.task_id));
    }
  }

  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const fs::path tmp = parent / fmt::format(".{}.export-{}.tmp", out.filename().string(), getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);

  RlbenchExportSummary summary;
  try {
    for (size_t d = 0; d < readers.size(); ++d) {
      const dataset::DatasetReader& reader = readers[d];
      const dataset::DatasetInfo& info = reader.info();
      // Group the successful episodes by variation; collect each variation's instructions.
      std::map<int, std::vector<int>> by_variation;
      std::map<int, std::vector<std::string>> descriptions;
      for (int index : reader.EpisodeIndices()) {
        const dataset::Episode low = reader.ReadEpisode(index, /*with_images=*/false);
        if (!low.success) {
          ++summary.skipped_unsuccessful;
          continue;
        }
        by_variation[low.variation].push_back(index);
        std::vector<std::string>& texts = descriptions[low.variation];
        if (!low.instruction.empty() &&
            std::find(texts.begin(), texts.end(), low.instruction) == texts.end()) {
          texts.push_back(low.instruction);
        }
      }
      // The task's own instruction list, when the episodes' instructions all come from it.
      const task::TaskSpec* spec =
          options.registry ? options.registry->Find(info.task_id) : nullptr;
      for (auto& [variation, texts] : descriptions) {
        if (!spec || variation < 0 || variation >= spec->num_variations()) continue;
        const std::vector<std::string> listed = spec->Instructions(variation);
        const bool all_listed = std::all_of(texts.begin(), texts.end(), [&](const std::string& t) {
          return std::find(listed.begin(), listed.end(), t) != listed.end();
        });
        if (all_listed && !listed.empty()) texts = listed;
      }
      ++summary.tasks;
      const fs::path task_dir = tmp / info.task_id;
      // One episode folder: the PNGs of every frame, low_dim_obs.pkl and, as PerAct's fork of
      // RLBench writes them (read by RVT, 3D Diffuser Actor, ARP), the two variation pickles.
      auto export_episode = [&](int index, int variation, const fs::path& ep_dir,
                                const std::string& folder_name) {
        const dataset::Episode episode = reader.ReadEpisode(index);
        for (size_t c = 0; c < info.cameras.size(); ++c) {
          for (const char* kind : {"rgb", "depth", "mask"}) {
            fs::create_directories(ep_dir / (info.cameras[c].name + "_" + kind));
          }
        }
        for (size_t t = 0; t < episode.frames.size(); ++t) {
          const dataset::Frame& frame = episode.frames[t];
          if (frame.cameras.size() != info.cameras.size()) {
            throw std::runtime_error(fmt::format(
                "{}: episode {} frame {} has no images; RLBench's layout needs images at every "
                "frame: regenerate with `decobench generate --images all`",
                reader.path().string(), episode.index, t));
          }
          const std::string png = fmt::format("{}.png", t);
          for (size_t c = 0; c < info.cameras.size(); ++c) {
            const dataset::CameraSpec& spec = info.cameras[c];
            const dataset::CameraFrame& images = frame.cameras[c];
            const int w = spec.width, h = spec.height;
            summary.bytes += WritePng(ep_dir / (spec.name + "_rgb") / png, images.rgb.data(), w, h,
                                      3, options.png_level);
            const std::vector<std::uint8_t> depth =
                EncodeDepthRgb(images.depth, spec.near, spec.far);
            summary.bytes += WritePng(ep_dir / (spec.name + "_depth") / png, depth.data(), w, h, 3,
                                      options.png_level);
            const std::vector<std::uint8_t> mask = EncodeMaskRgb(images.mask);
            summary.bytes += WritePng(ep_dir / (spec.name + "_mask") / png, mask.data(), w, h, 3,
                                      options.png_level);
          }
        }
        summary.bytes +=
            WriteFile(ep_dir / "low_dim_obs.pkl", LowDimPickle(info, episode, variation));
        summary.bytes += WriteFile(ep_dir / "variation_descriptions.pkl",
                                   DescriptionsPickle(descriptions[variation]));
        summary.bytes += WriteFile(ep_dir / "variation_number.pkl", IntPickle(variation));
        ++summary.episodes;
        summary.frames += static_cast<std::int64_t>(episode.frames.size());
        if (progress) {
          progress(fmt::format("{} {} <- demo_{} (variation {}, {} frames)", info.task_id,
                               folder_name, episode.index, variation, episode.frames.size()));
        }
      };
      summary.variations += static_cast<int>(by_variation.size());
      if (options.all_variations) {
        // PerAct's pre-generated layout: one folder, episodes in dataset order.
        std::vector<std::pair<int, int>> all;  // (dataset index, variation)
        for (const auto& [variation, indices] : by_variation) {
          for (int index : indices) all.emplace_back(index, variation);
        }
        std::sort(all.begin(), all.end());
        for (size_t k = 0; k < all.size(); ++k) {
          const std::string name = fmt::format("all_variations/episodes/episode{}", k);
          export_episode(all[k].first, all[k].second, task_dir / name, name);
        }
      } else {
        for (const auto& [variation, indices] : by_variation) {
          const fs::path var_dir = task_dir / fmt::format("variation{}", variation);
          fs::create_directories(var_dir / "episodes");
          summary.bytes += WriteFile(var_dir / "variation_descriptions.pkl",
                                     DescriptionsPickle(descriptions[variation]));
          summary.bytes += WriteFile(var_dir / "variation_number.pkl", IntPickle(variation));
          for (size_t k = 0; k < indices.size(); ++k) {
            const std::string name = fmt::format("variation{}/episodes/episode{}", variation, k);
            export_episode(indices[k], variation, task_dir / name, name);
          }
        }
      }
    }
    if (fs::exists(out)) fs::remove(out);  // checked empty above
    fs::rename(tmp, out);
  } catch (const std::exception& e) {
    fs::remove_all(tmp, ec);
    throw std::runtime_error(
        fmt::format("{} (export stopped; nothing was written to {})", e.what(), out.string()));
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return summary;
}

}  // namespace decobench::exporter
