#include <decobench/decompose/instruction_library.h>

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace decobench::decompose {
namespace fs = std::filesystem;
using nlohmann::json;

InstructionLibraryFile BuildLibrary(const DecomposeReport& report, const task::TaskRegistry& registry) {
  InstructionLibraryFile lib;
  lib.granularity = GranularityName(report.granularity);
  struct Poses {
    std::vector<Pose> in_frame, in_base;
  };
  std::map<std::string, Poses> task_poses;
  std::map<std::string, std::map<task::Fields, Poses>> variation_poses;
  for (const EpisodeDecomposition& e : report.episodes) {
    for (const LabelledSegment& s : e.segments) {
      if (!s.valid) continue;
      const task::TaskSpec& atomic = registry.Get(s.step.task);
      LibraryEntry& entry = lib.tasks[s.dataset_task];
      if (entry.id.empty()) {
        entry.id = s.dataset_task;
        entry.atomic_task = s.step.task;
        entry.half = s.segment.half;
        entry.cycles = s.segment.cycles;
        entry.dataset = s.dataset_task + ".hdf5";
        const InteractionTarget& target = TargetOf(s.step.task);
        entry.goal_frame = target.frame;
        entry.goal_frame_kind = target.frame_is_site ? "site" : "body";
      }
      ++entry.episodes;
      ++entry.sources[e.task_id];
      auto it = std::find_if(entry.variations.begin(), entry.variations.end(),
                             [&](const LibraryVariation& v) { return v.fields == s.step.fields; });
      if (it == entry.variations.end()) {
        LibraryVariation v;
        v.name = atomic.variations.empty() ? "" : atomic.variations.at(s.step.variation).name;
        v.fields = s.step.fields;
        v.full_instructions = atomic.InstructionsFor(s.step.fields);
        v.half_instructions = atomic.HalfInstructionsFor(s.step.fields);
        v.instructions = s.segment.half < 0
                             ? v.full_instructions
                             : std::vector<std::string>{v.half_instructions.at(s.segment.half)};
        v.goal_frame = s.goal_frame;
        entry.variations.push_back(std::move(v));
        it = entry.variations.end() - 1;
      }
      ++it->episodes;
      Poses& vp = variation_poses[s.dataset_task][s.step.fields];
      vp.in_frame.push_back(s.goal_in_frame);
      vp.in_base.push_back(s.goal_pose);
      task_poses[s.dataset_task].in_frame.push_back(s.goal_in_frame);
      task_poses[s.dataset_task].in_base.push_back(s.goal_pose);
    }
  }
  for (auto& [id, entry] : lib.tasks) {
    entry.goal_in_frame = ComputePoseStats(task_poses[id].in_frame, true);
    entry.goal_in_base = ComputePoseStats(task_poses[id].in_base, true);
    for (LibraryVariation& v : entry.variations) {
      const Poses& p = variation_poses[id][v.fields];
      v.goal_in_frame = ComputePoseStats(p.in_frame, true);
      v.goal_in_base = ComputePoseStats(p.in_base, true);
    }
    std::sort(entry.variations.begin(), entry.variations.end(),
              [](const LibraryVariation& a, const LibraryVariation& b) {
                return a.name != b.name ? a.name < b.name : a.fields < b.fields;
              });
  }
  return lib;
}

namespace {

json StatsJson(const PoseStats& s) {
  const Eigen::Quaterniond& q = s.orientation_mean;
  return json{{"count", s.count},
              {"position_mean", {s.position_mean.x(), s.position_mean.y(), s.position_mean.z()}},
              {"position_std", {s.position_std.x(), s.position_std.y(), s.position_std.z()}},
              {"orientation_mean_xyzw", {q.x(), q.y(), q.z(), q.w()}},
              {"orientation_std_deg", s.orientation_std_deg}};
}

// Reads `key` of `j` as T, naming label and path on failure.
template <typename T>
T Get(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::invalid_argument(fmt::format("{}: missing key '{}'", where, key));
  }
  try {
    return j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw std::invalid_argument(fmt::format("{}.{}: {}", where, key, e.what()));
  }
}

Eigen::Vector3d Vec3(const json& j, const std::string& key, const std::string& where) {
  const auto v = Get<std::vector<double>>(j, key, where);
  if (v.size() != 3) throw std::invalid_argument(fmt::format("{}.{}: expected 3 numbers", where, key));
  return {v[0], v[1], v[2]};
}

PoseStats StatsFrom(const json& j, const std::string& where) {
  PoseStats s;
  s.count = Get<int>(j, "count", where);
  s.position_mean = Vec3(j, "position_mean", where);
  s.position_std = Vec3(j, "position_std", where);
  const auto q = Get<std::vector<double>>(j, "orientation_mean_xyzw", where);
  if (q.size() != 4) {
    throw std::invalid_argument(fmt::format("{}.orientation_mean_xyzw: expected 4 numbers", where));
  }
  s.orientation_mean = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
  s.orientation_std_deg = Get<double>(j, "orientation_std_deg", where);
  return s;
}

}  // namespace

json ToJson(const InstructionLibraryFile& lib) {
  json tasks = json::object();
  for (const auto& [id, e] : lib.tasks) {
    json variations = json::array();
    for (const LibraryVariation& v : e.variations) {
      variations.push_back({{"name", v.name},
                            {"fields", v.fields},
                            {"instructions", v.instructions},
                            {"full_instructions", v.full_instructions},
                            {"half_instructions", v.half_instructions},
                            {"goal_frame", v.goal_frame},
                            {"episodes", v.episodes},
                            {"goal_pose_in_frame", StatsJson(v.goal_in_frame)},
                            {"goal_pose_in_base", StatsJson(v.goal_in_base)}});
    }
    tasks[id] = {{"atomic_task", e.atomic_task},
                 {"half", e.half < 0 ? json(nullptr) : json(e.half + 1)},
                 {"cycles", e.cycles},
                 {"episodes", e.episodes},
                 {"dataset", e.dataset},
                 {"goal_frame", e.goal_frame},
                 {"goal_frame_kind", e.goal_frame_kind},
                 {"goal_pose_in_frame", StatsJson(e.goal_in_frame)},
                 {"goal_pose_in_base", StatsJson(e.goal_in_base)},
                 {"sources", e.sources},
                 {"variations", variations}};
  }
  return {{"format", kLibraryFormat},
          {"granularity", lib.granularity},
          {"created_by", lib.created_by},
          {"base_frame", "panda_link0"},
          {"pose_convention", "position metres; quaternion x y z w"},
          {"tasks", tasks}};
}

InstructionLibraryFile FromJson(const json& j, const std::string& label) {
  const std::string format = Get<std::string>(j, "format", label);
  if (format != kLibraryFormat) {
    throw std::invalid_argument(fmt::format("{}: format '{}' is not {}", label, format, kLibraryFormat));
  }
  InstructionLibraryFile lib;
  lib.granularity = Get<std::string>(j, "granularity", label);
  ParseGranularity(lib.granularity);
  lib.created_by = Get<std::string>(j, "created_by", label);
  const json tasks = Get<json>(j, "tasks", label);
  if (!tasks.is_object()) throw std::invalid_argument(fmt::format("{}.tasks: expected an object", label));
  for (const auto& [id, t] : tasks.items()) {
    const std::string where = fmt::format("{}.tasks.{}", label, id);
    LibraryEntry e;
    e.id = id;
    e.atomic_task = Get<std::string>(t, "atomic_task", where);
    e.half = t.contains("half") && !t.at("half").is_null() ? Get<int>(t, "half", where) - 1 : -1;
    e.cycles = Get<int>(t, "cycles", where);
    e.episodes = Get<int>(t, "episodes", where);
    e.dataset = Get<std::string>(t, "dataset", where);
    e.goal_frame = Get<std::string>(t, "goal_frame", where);
    e.goal_frame_kind = Get<std::string>(t, "goal_frame_kind", where);
    e.goal_in_frame = StatsFrom(Get<json>(t, "goal_pose_in_frame", where), where + ".goal_pose_in_frame");
    e.goal_in_base = StatsFrom(Get<json>(t, "goal_pose_in_base", where), where + ".goal_pose_in_base");
    e.sources = Get<std::map<std::string, int>>(t, "sources", where);
    const json variations = Get<json>(t, "variations", where);
    for (size_t i = 0; i < variations.size(); ++i) {
      const std::string vw = fmt::format("{}.variations[{}]", where, i);
      const json& vj = variations[i];
      LibraryVariation v;
      v.name = Get<std::string>(vj, "name", vw);
      v.fields = Get<task::Fields>(vj, "fields", vw);
      v.instructions = Get<std::vector<std::string>>(vj, "instructions", vw);
      v.full_instructions = Get<std::vector<std::string>>(vj, "full_instructions", vw);
      v.half_instructions = Get<std::vector<std::string>>(vj, "half_instructions", vw);
      v.goal_frame = Get<std::string>(vj, "goal_frame", vw);
      v.episodes = Get<int>(vj, "episodes", vw);
      v.goal_in_frame = StatsFrom(Get<json>(vj, "goal_pose_in_frame", vw), vw + ".goal_pose_in_frame");
      v.goal_in_base = StatsFrom(Get<json>(vj, "goal_pose_in_base", vw), vw + ".goal_pose_in_base");
      e.variations.push_back(std::move(v));
    }
    lib.tasks[id] = std::move(e);
  }
  return lib;
}

void WriteInstructionLibrary(const fs::path& path, const InstructionLibraryFile& library) {
  if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp);
    out << ToJson(library).dump(2) << "\n";
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  }
  fs::rename(tmp, path);
}

InstructionLibraryFile ReadInstructionLibrary(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the instruction library", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  try {
    return FromJson(j, path.string());
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace decobench::decompose
