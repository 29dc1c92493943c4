#include <decobench/dataset/dataset_reader.h>
#include <decobench/task/atomic_instructions.h>
#include <decobench/policy/nearest_demo_policy.h>
#include <decobench/policy/oracle_policy.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <stdexcept>

namespace decobench::policy {

CameraMasks MaskBoxes(const std::string& camera, int width, int height,
                      const std::vector<std::int32_t>& mask) {
  CameraMasks out{camera, width, height, {}};
  std::map<std::int32_t, MaskBox> boxes;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const std::int32_t g = mask[static_cast<std::size_t>(row) * width + col];
      if (g < 0) continue;
      auto [it, added] = boxes.try_emplace(g, MaskBox{g, row, row, col, col});
      if (added) continue;
      MaskBox& b = it->second;
      b.row_min = std::min(b.row_min, row);
      b.row_max = std::max(b.row_max, row);
      b.col_min = std::min(b.col_min, col);
      b.col_max = std::max(b.col_max, col);
    }
  }
  for (const auto& [g, b] : boxes) out.boxes.push_back(b);
  return out;
}

std::int64_t MaskDistance(const std::vector<CameraMasks>& a, const std::vector<CameraMasks>& b) {
  std::int64_t total = 0;
  bool shared = false;
  for (const CameraMasks& ca : a) {
    const auto cb = std::find_if(b.begin(), b.end(), [&](const CameraMasks& c) {
      return c.camera == ca.camera && c.width == ca.width && c.height == ca.height;
    });
    if (cb == b.end()) continue;
    shared = true;
    const std::int64_t missing = ca.width + ca.height;
    // Both box lists are sorted by geom id: merge them.
    std::size_t i = 0, j = 0;
    while (i < ca.boxes.size() || j < cb->boxes.size()) {
      if (j == cb->boxes.size() || (i < ca.boxes.size() && ca.boxes[i].geom < cb->boxes[j].geom)) {
        total += missing;
        ++i;
      } else if (i == ca.boxes.size() || cb->boxes[j].geom < ca.boxes[i].geom) {
        total += missing;
        ++j;
      } else {
        const MaskBox &x = ca.boxes[i], &y = cb->boxes[j];
        total += std::abs(x.row_min - y.row_min) + std::abs(x.row_max - y.row_max) +
                 std::abs(x.col_min - y.col_min) + std::abs(x.col_max - y.col_max);
        ++i;
        ++j;
      }
    }
  }
  return shared ? total : -1;
}

std::shared_ptr<const DemoIndex> DemoIndex::Load(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) {
    throw std::runtime_error(
        fmt::format("nearest_demo: '{}' is not a folder of datasets", folder.string()));
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    if (e.is_regular_file() && e.path().extension() == ".hdf5") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end(), [](const auto& x, const auto& y) {
    return x.filename().string() < y.filename().string();
  });
  auto index = std::make_shared<DemoIndex>();
  for (const auto& file : files) {
    const dataset::DatasetReader reader(file);
    for (int i : reader.EpisodeIndices()) {
      const dataset::Episode ep = reader.ReadEpisode(i, true);
      if (!ep.success || ep.keyframes.empty()) continue;
      const std::vector<int> rows = dataset::ImageFrameIndices(ep);
      if (rows.empty()) {
        throw std::runtime_error(fmt::format(
            "nearest_demo: {}: demo_{} has no images (generate with --images keyframes or all)",
            file.string(), i));
      }
      DemoEntry d;
      d.file = file.filename().string();
      d.episode = i;
      d.task = ep.task_id;
      d.variation = ep.variation;
      d.instruction = ep.instruction;
      d.keyframes = ep.keyframes;
      const dataset::Frame& frame = ep.frames[rows.front()];
      for (std::size_t c = 0; c < reader.info().cameras.size(); ++c) {
        const dataset::CameraSpec& cam = reader.info().cameras[c];
        d.masks.push_back(MaskBoxes(cam.name, cam.width, cam.height, frame.cameras[c].mask));
      }
      index->demos.push_back(std::move(d));
    }
  }
  if (index->demos.empty()) {
    throw std::runtime_error(
        fmt::format("nearest_demo: no successful demonstration with keyframes in {} (*.hdf5)",
                    folder.string()));
  }
  return index;
}

NearestDemoPolicy::NearestDemoPolicy(std::shared_ptr<const DemoIndex> index)
    : index_(std::move(index)) {
  if (!index_) throw std::invalid_argument("NearestDemoPolicy: null index");
}

void NearestDemoPolicy::ResetEpisode() {
  instruction_.clear();
  candidates_.clear();
  chosen_ = -1;
  next_ = 0;
}

void NearestDemoPolicy::ResetSkill(const std::string& instruction) {
  instruction_ = instruction;
  candidates_.clear();
  chosen_ = -1;
  next_ = 0;
  // The distinct instructions in load order; each stands for its first demo's task variation.
  task::InstructionLibrary library;
  std::vector<int> first_demo;
  for (std::size_t i = 0; i < index_->demos.size(); ++i) {
    const DemoEntry& d = index_->demos[i];
    const bool seen =
        std::any_of(library.entries.begin(), library.entries.end(),
                    [&](const task::AtomicInstruction& e) { return e.text == d.instruction; });
    if (seen) continue;
    library.entries.push_back({d.task, {}, d.instruction});
    first_demo.push_back(static_cast<int>(i));
  }
  const InstructionMatch match = MatchInstruction(library, instruction);
  if (match.index < 0) return;
  const DemoEntry& best = index_->demos[first_demo[match.index]];
  for (std::size_t i = 0; i < index_->demos.size(); ++i) {
    const DemoEntry& d = index_->demos[i];
    if (d.task == best.task && d.variation == best.variation)
      candidates_.push_back(static_cast<int>(i));
  }
}

PolicyReply NearestDemoPolicy::Act(const Observation& observation) {
  PolicyReply reply;
  if (candidates_.empty()) {
    reply.status = PolicyStatus::kError;
    reply.detail =
        fmt::format("no demonstration instruction shares a word with '{}'", instruction_);
    return reply;
  }
  if (chosen_ < 0) {
    std::vector<CameraMasks> live;
    for (const render::CameraFrame& f : observation.cameras) {
      if (static_cast<int>(f.segmentation.size()) == f.pixel_count()) {
        live.push_back(MaskBoxes(f.name, f.width, f.height, f.segmentation));
      }
    }
    std::int64_t best = -1;
    for (int c : candidates_) {
      const std::int64_t d = MaskDistance(index_->demos[c].masks, live);
      if (d >= 0 && (best < 0 || d < best)) best = d, chosen_ = c;
    }
    if (chosen_ < 0) {
      reply.status = PolicyStatus::kError;
      reply.detail =
          "the observation has no segmentation mask of a camera the demonstrations "
          "have (same name and size)";
      return reply;
    }
  }
  const std::vector<dataset::KeyframeAction>& keys = index_->demos[chosen_].keyframes;
  const dataset::KeyframeAction& k = keys[std::min(next_, keys.size() - 1)];
  next_ = std::min(next_ + 1, keys.size());
  reply.action.tcp_pose = Pose::FromXyzXyzw(k.tcp_pose);
  reply.action.gripper_open = k.gripper_open != 0;
  reply.action.ignore_collisions = k.ignore_collisions != 0;
  // As the decomposition's replay executes demonstrations: contact moves are Cartesian lines.
  reply.action.mode =
      reply.action.ignore_collisions ? motion::MotionMode::kLinear : motion::MotionMode::kAuto;
  reply.action.goal_pose = Pose::FromXyzXyzw(keys.back().tcp_pose);
  return reply;
}

}  // namespace decobench::policy
