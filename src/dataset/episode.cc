#include <decobench/dataset/episode.h>
#include <decobench/provenance/provenance.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace decobench::dataset {

namespace {

[[noreturn]] void Invalid(const std::string& field, const std::string& what) {
  throw std::invalid_argument(fmt::format("{}: {}", field, what));
}

template <size_t N>
void CheckFinite(const std::array<double, N>& v, const std::string& field) {
  for (double x : v) {
    if (!std::isfinite(x)) Invalid(field, "contains NaN or infinity");
  }
}

}  // namespace

std::array<double, 8> ActionVector(const KeyframeAction& keyframe) {
  std::array<double, 8> a{};
  std::copy(keyframe.tcp_pose.begin(), keyframe.tcp_pose.end(), a.begin());
  a[7] = keyframe.gripper_open;
  return a;
}

std::vector<std::array<double, 8>> PerFrameActions(const Episode& episode) {
  std::vector<std::array<double, 8>> actions;
  if (episode.keyframes.empty()) return actions;
  actions.reserve(episode.frames.size());
  size_t k = 0;
  for (size_t t = 0; t < episode.frames.size(); ++t) {
    while (k + 1 < episode.keyframes.size() &&
           episode.keyframes[k].frame_index <= static_cast<int>(t)) {
      ++k;
    }
    actions.push_back(ActionVector(episode.keyframes[k]));
  }
  return actions;
}

std::vector<int> ImageFrameIndices(const Episode& episode) {
  std::vector<int> indices;
  for (size_t t = 0; t < episode.frames.size(); ++t) {
    if (!episode.frames[t].cameras.empty()) indices.push_back(static_cast<int>(t));
  }
  return indices;
}

const std::vector<std::string>& ReservedEpisodeAttributes() {
  static const std::vector<std::string> kReserved = {
      "num_samples",        "episode_index", "task_id",       "variation",
      "variation_name",     "seed",          "instruction",   "skill_chain",
      "skill_instructions", "success",       "num_keyframes", "num_image_frames"};
  return kReserved;
}

void ValidateInfo(const DatasetInfo& info) {
  if (info.task_id.empty()) Invalid("info.task_id", "is empty");
  if (info.task_id == "." || info.task_id == ".." ||
      info.task_id.find_first_of("/\\") != std::string::npos) {
    Invalid("info.task_id", fmt::format("'{}' is not usable as a file name", info.task_id));
  }
  if (!(info.control_rate_hz > 0) || !std::isfinite(info.control_rate_hz)) {
    Invalid("info.control_rate_hz", "must be a positive number");
  }
  if (info.format_version != kFormatVersion) {
    Invalid("info.format_version", fmt::format("is {}, this writer produces version {}",
                                               info.format_version, kFormatVersion));
  }
  for (size_t c = 0; c < info.cameras.size(); ++c) {
    const CameraSpec& cam = info.cameras[c];
    const std::string field = fmt::format("info.cameras[{}]", c);
    if (cam.name.empty() || cam.name.find('/') != std::string::npos) {
      Invalid(field + ".name", fmt::format("'{}' is not a valid camera name", cam.name));
    }
    for (size_t other = 0; other < c; ++other) {
      if (info.cameras[other].name == cam.name) {
        Invalid(field + ".name", fmt::format("duplicate camera '{}'", cam.name));
      }
    }
    if (cam.width <= 0 || cam.height <= 0) {
      Invalid(field, fmt::format("camera '{}' has size {}x{}", cam.name, cam.width, cam.height));
    }
    if (!cam.intrinsics.allFinite()) Invalid(field + ".intrinsics", "contains NaN or infinity");
  }
}

void ValidateEpisode(const DatasetInfo& info, const Episode& episode) {
  if (episode.index < 0) Invalid("episode.index", fmt::format("is {}", episode.index));
  if (episode.task_id != info.task_id) {
    Invalid("episode.task_id",
            fmt::format("is '{}' but the dataset is for task '{}'", episode.task_id, info.task_id));
  }
  if (episode.frames.empty()) Invalid("episode.frames", "is empty");
  if (!episode.skill_instructions.empty() &&
      episode.skill_instructions.size() != episode.skill_chain.size()) {
    Invalid("episode.skill_instructions",
            fmt::format("has {} entries for {} skills", episode.skill_instructions.size(),
                        episode.skill_chain.size()));
  }
  for (const auto& [key, value] : episode.extra_attributes) {
    const auto& reserved = ReservedEpisodeAttributes();
    if (key.empty() || std::find(reserved.begin(), reserved.end(), key) != reserved.end()) {
      Invalid(fmt::format("episode.extra_attributes['{}']", key), "is a reserved name");
    }
  }
  const int num_frames = static_cast<int>(episode.frames.size());
  const int num_skills = static_cast<int>(episode.skill_chain.size());
  auto check_skill = [&](int skill, const std::string& field) {
    if (num_skills > 0 && (skill < 0 || skill >= num_skills)) {
      Invalid(field, fmt::format("is {}, the skill chain has {} skills", skill, num_skills));
    }
  };

  const size_t state_size = episode.frames.front().sim_state.size();
  for (int t = 0; t < num_frames; ++t) {
    const Frame& f = episode.frames[t];
    const std::string field = fmt::format("episode.frames[{}]", t);
    if (!std::isfinite(f.time)) Invalid(field + ".time", "is not finite");
    if (t > 0 && f.time < episode.frames[t - 1].time) Invalid(field + ".time", "decreases");
    CheckFinite(f.tcp_pose, field + ".tcp_pose");
    if (f.sim_state.size() != state_size) {
      Invalid(field + ".sim_state",
              fmt::format("has {} values, frame 0 has {}", f.sim_state.size(), state_size));
    }
    check_skill(f.skill_index, field + ".skill_index");
    if (f.cameras.empty()) {
      if (!info.cameras.empty() && !info.images_at_keyframes_only) {
        Invalid(field + ".cameras",
                "is empty but the dataset records images at every frame "
                "(images_at_keyframes_only = false)");
      }
      continue;
    }
    if (f.cameras.size() != info.cameras.size()) {
      Invalid(field + ".cameras", fmt::format("has {} entries, the dataset has {} cameras",
                                              f.cameras.size(), info.cameras.size()));
    }
    for (size_t c = 0; c < f.cameras.size(); ++c) {
      const CameraSpec& spec = info.cameras[c];
      const CameraFrame& cf = f.cameras[c];
      const std::string cfield = fmt::format("{}.cameras[{}] ({})", field, c, spec.name);
      const size_t pixels = static_cast<size_t>(spec.width) * spec.height;
      if (!cf.extrinsics.allFinite()) Invalid(cfield + ".extrinsics", "contains NaN or infinity");
      if (cf.encoded) {
        const EncodedImages& e = *cf.encoded;
        if (!cf.rgb.empty() || !cf.depth.empty() || !cf.mask.empty()) {
          Invalid(cfield, "has both raw and encoded images");
        }
        if (e.width != spec.width || e.height != spec.height) {
          Invalid(cfield + ".encoded", fmt::format("is {}x{}, the camera is {}x{}", e.width,
                                                   e.height, spec.width, spec.height));
        }
        if (e.rgb.empty() || e.depth.empty() || e.mask.empty()) {
          Invalid(cfield + ".encoded", "has an empty chunk");
        }
        continue;
      }
      if (cf.rgb.size() != pixels * 3) {
        Invalid(cfield + ".rgb", fmt::format("has {} bytes, expected {}x{}x3 = {}", cf.rgb.size(),
                                             spec.height, spec.width, pixels * 3));
      }
      if (cf.depth.size() != pixels) {
        Invalid(cfield + ".depth", fmt::format("has {} values, expected {}x{} = {}",
                                               cf.depth.size(), spec.height, spec.width, pixels));
      }
      if (cf.mask.size() != pixels) {
        Invalid(cfield + ".mask", fmt::format("has {} values, expected {}x{} = {}", cf.mask.size(),
                                              spec.height, spec.width, pixels));
      }
    }
  }

  for (size_t k = 0; k < episode.keyframes.size(); ++k) {
    const KeyframeAction& kf = episode.keyframes[k];
    const std::string field = fmt::format("episode.keyframes[{}]", k);
    if (kf.frame_index < 0 || kf.frame_index >= num_frames) {
      Invalid(field + ".frame_index",
              fmt::format("is {}, the episode has {} frames", kf.frame_index, num_frames));
    }
    if (k > 0 && kf.frame_index <= episode.keyframes[k - 1].frame_index) {
      Invalid(field + ".frame_index",
              fmt::format("is {}, not after the previous keyframe's {}", kf.frame_index,
                          episode.keyframes[k - 1].frame_index));
    }
    CheckFinite(kf.tcp_pose, field + ".tcp_pose");
    check_skill(kf.skill_index, field + ".skill_index");
  }
  for (size_t s = 0; s < episode.subtask_end_frames.size(); ++s) {
    const int end = episode.subtask_end_frames[s];
    const std::string field = fmt::format("episode.subtask_end_frames[{}]", s);
    if (end < 0 || end >= num_frames) {
      Invalid(field, fmt::format("is {}, the episode has {} frames", end, num_frames));
    }
    if (s > 0 && end < episode.subtask_end_frames[s - 1]) {
      Invalid(field, "is before the previous subtask's end");
    }
  }
}

std::string LayoutDifference(const DatasetInfo& a, const DatasetInfo& b) {
  if (a.format_version != b.format_version) {
    return fmt::format("format_version {} vs {}", a.format_version, b.format_version);
  }
  if (a.task_id != b.task_id) return fmt::format("task_id '{}' vs '{}'", a.task_id, b.task_id);
  if (a.scene_xml != b.scene_xml) return "scene_xml differs";
  if (a.control_rate_hz != b.control_rate_hz) {
    return fmt::format("control_rate_hz {} vs {}", a.control_rate_hz, b.control_rate_hz);
  }
  if (a.images_at_keyframes_only != b.images_at_keyframes_only) {
    return fmt::format("images_at_keyframes_only {} vs {}", a.images_at_keyframes_only,
                       b.images_at_keyframes_only);
  }
  if (a.cameras.size() != b.cameras.size()) {
    return fmt::format("{} vs {} cameras", a.cameras.size(), b.cameras.size());
  }
  for (size_t c = 0; c < a.cameras.size(); ++c) {
    if (!(a.cameras[c] == b.cameras[c])) {
      return fmt::format("camera {} ('{}' vs '{}') differs", c, a.cameras[c].name,
                         b.cameras[c].name);
    }
  }
  if (a.provenance != b.provenance) {
    if (b.provenance.empty()) {
      return "the existing episodes were written without provenance (an older dataset), so "
             "their configuration cannot be checked";
    }
    if (a.provenance.empty()) return "the existing episodes carry a provenance, this writer none";
    try {
      const auto existing = provenance::Config::parse(b.provenance);
      const auto current = provenance::Config::parse(a.provenance);
      if (auto d = provenance::FirstDifference(existing, current)) {
        return "configuration " + provenance::DescribeDifference(*d);
      }
    } catch (const std::exception&) {
      return "the existing episodes' provenance attribute is not valid JSON";
    }
    return "configuration differs";
  }
  return "";
}

}  // namespace decobench::dataset
