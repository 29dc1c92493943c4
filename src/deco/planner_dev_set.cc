// Loading and scoring the planner's development set (see planner_dev_set.h).
#include <decobench/deco/planner_dev_set.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/skill_model.h>
#include <decobench/sim/simulation.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <sstream>

namespace decobench::deco {
namespace {

constexpr std::uint64_t kDefaultSeed = 1000;  // tuning seeds are >= 1000

[[noreturn]] void Fail(const std::filesystem::path& path, const YAML::Node& node,
                       const std::string& what) {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  throw DevSetError(fmt::format("{}:{}: {}", path.string(), line, what));
}

std::string Scalar(const std::filesystem::path& path, const YAML::Node& map, const char* key,
                   bool required = true) {
  const YAML::Node v = map[key];
  if (!v) {
    if (required) Fail(path, map, fmt::format("missing field '{}'", key));
    return "";
  }
  if (!v.IsScalar()) Fail(path, v, fmt::format("field '{}' must be a string", key));
  return v.as<std::string>();
}

PlanStatus StatusNamed(const std::filesystem::path& path, const YAML::Node& node) {
  const std::string name = node.as<std::string>();
  for (int s = 0; s <= static_cast<int>(PlanStatus::kInvalidInput); ++s) {
    if (name == PlanStatusName(static_cast<PlanStatus>(s))) return static_cast<PlanStatus>(s);
  }
  Fail(path, node, fmt::format("expect_status: unknown status '{}'", name));
}

SceneFacts FactsFromTask(const task::TaskRegistry& registry, const std::filesystem::path& asset_dir,
                         const std::string& task_id, const std::string& variation,
                         std::uint64_t seed) {
  const task::TaskSpec& spec = registry.Get(task_id);
  const int v = spec.VariationIndex(variation);
  task::BoundTask bound(spec, task::LoadSceneModel(spec, asset_dir));
  sim::Simulation sim(bound.model());
  bound.ApplyInitialState(sim, v, seed);
  return SceneFactsFromSimulation(sim);
}

SceneFacts ExplicitFacts(const std::filesystem::path& path, const YAML::Node& node) {
  SceneFacts f;
  if (const YAML::Node d = node["drawers"]) {
    if (!d.IsMap()) Fail(path, d, "drawers must map a drawer name to its opening in metres");
    for (const auto& kv : d) f.drawer_opening[kv.first.as<std::string>()] = kv.second.as<double>();
  }
  if (const YAML::Node o = node["objects"]) {
    if (!o.IsMap()) Fail(path, o, "objects must map a body to its place");
    for (const auto& kv : o)
      f.object_place[kv.first.as<std::string>()] = kv.second.as<std::string>();
  }
  if (node["dirt_total"]) f.dirt_total = node["dirt_total"].as<int>();
  if (node["dirt_in_dustpan"]) f.dirt_in_dustpan = node["dirt_in_dustpan"].as<int>();
  if (node["held"]) f.held_object = node["held"].as<std::string>();
  return f;
}

// The skill argument fields of `task`, in argument order.
std::vector<std::string> ArgFields(const std::string& task) {
  for (const SkillSchema& s : BuiltInSkills()) {
    if (s.task != task) continue;
    std::vector<std::string> out;
    for (const SkillArg& a : s.args) out.push_back(a.field);
    return out;
  }
  return {};
}

}  // namespace

DevSet LoadDevSet(const std::filesystem::path& path, const task::TaskRegistry& registry,
                  const std::filesystem::path& asset_dir) {
  DevSet set;
  set.path = path;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw DevSetError(fmt::format("{}: {}", path.string(), e.what()));
  }
  if (!root.IsMap()) throw DevSetError(path.string() + ": expected a map with scenes and items");
  auto from_task = [&](const YAML::Node& at, const std::string& task_id,
                       const std::string& variation, std::uint64_t seed) {
    try {
      return FactsFromTask(registry, asset_dir, task_id, variation, seed);
    } catch (const std::exception& e) {
      Fail(path, at, fmt::format("task {} variation {}: {}", task_id, variation, e.what()));
    }
  };
  if (const YAML::Node scenes = root["scenes"]) {
    for (const auto& kv : scenes) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node& s = kv.second;
      if (s["from_task"]) {
        const std::uint64_t seed = s["seed"] ? s["seed"].as<std::uint64_t>() : kDefaultSeed;
        set.scenes[name] =
            from_task(s, Scalar(path, s, "from_task"), Scalar(path, s, "variation"), seed);
      } else {
        set.scenes[name] = ExplicitFacts(path, s);
      }
    }
  }
  const YAML::Node items = root["items"];
  if (!items || !items.IsSequence()) Fail(path, root, "missing sequence 'items'");
  for (const YAML::Node& n : items) {
    DevSetItem item;
    item.line = n.Mark().line + 1;
    item.category = Scalar(path, n, "category");
    item.text = Scalar(path, n, "text");
    const std::string scene = Scalar(path, n, "scene", false);
    const std::string task_id = Scalar(path, n, "task", false);
    if (!scene.empty()) {
      if (!set.scenes.count(scene)) Fail(path, n, fmt::format("unknown scene '{}'", scene));
      item.scene = scene;
    } else if (!task_id.empty()) {
      const std::string variation = Scalar(path, n, "variation");
      item.scene = task_id + "/" + variation;
      if (!set.scenes.count(item.scene))
        set.scenes[item.scene] = from_task(n, task_id, variation, kDefaultSeed);
    } else {
      Fail(path, n, "an item needs 'scene' or 'task' + 'variation'");
    }
    if (n["expect_status"]) item.expect_status = StatusNamed(path, n["expect_status"]);
    if (const YAML::Node e = n["expect"]) {
      if (!e.IsSequence()) Fail(path, e, "expect must be a list of steps");
      for (const YAML::Node& step : e) {
        const std::string s = step.as<std::string>();
        const std::string task = s.substr(0, s.find(' '));
        if (ArgFields(task).empty() && !registry.Find(task))
          Fail(path, step, fmt::format("unknown atomic task '{}'", task));
        item.expect.push_back(s);
      }
    }
    if (item.expect.empty() && item.expect_status == PlanStatus::kOk)
      Fail(path, n, "an item needs 'expect' (steps) or 'expect_status'");
    set.items.push_back(std::move(item));
  }
  return set;
}

std::string CompactStep(const PlannedStep& step) {
  std::string out = step.task;
  for (const std::string& field : ArgFields(step.task)) {
    auto it = step.fields.find(field);
    out += " " + (it == step.fields.end() ? std::string("?") : it->second);
  }
  return out;
}

DevSetReport RunDevSet(const DevSet& set, Planner& planner, const InstructionLibrary& library) {
  DevSetReport report;
  for (const DevSetItem& item : set.items) {
    PlannerObservation observation;
    observation.facts = set.scenes.at(item.scene);
    const PlanResult r = planner.Plan(item.text, observation, library);
    DevSetOutcome o;
    o.item = &item;
    o.status = r.status;
    o.detail = r.detail;
    for (const PlannedStep& s : r.steps) o.steps.push_back(CompactStep(s));
    if (item.expect_status == PlanStatus::kOk) {
      o.correct = r.status == PlanStatus::kOk && o.steps == item.expect;
    } else {
      o.correct = r.status == item.expect_status;
    }
    auto& [ok, total] = report.per_category[item.category];
    ++total;
    if (o.correct) {
      ++ok;
      ++report.correct;
    }
    report.outcomes.push_back(std::move(o));
  }
  return report;
}

std::string DevSetReportMarkdown(const DevSet& set, const DevSetReport& report,
                                 const std::string& command) {
  std::ostringstream md;
  auto pct = [](int a, int b) { return b ? 100.0 * a / b : 0.0; };
  md << "# Symbolic planner accuracy on the development set\n\n";
  md << "Produced by `" << command << "` from `" << set.path.filename().string()
     << "` (exact atomic-skill sequence, or the expected typed status where no plan is "
        "correct).\n\n";
  md << fmt::format("**Overall: {} / {} = {:.1f} %**\n\n", report.correct, report.outcomes.size(),
                    100.0 * report.Accuracy());
  md << "| category | correct | total | accuracy |\n|---|---:|---:|---:|\n";
  for (const auto& [category, counts] : report.per_category) {
    md << fmt::format("| {} | {} | {} | {:.1f} % |\n", category, counts.first, counts.second,
                      pct(counts.first, counts.second));
  }
  md << "\n## Failures\n\n";
  int failures = 0;
  for (const DevSetOutcome& o : report.outcomes) {
    if (o.correct) continue;
    ++failures;
    std::string expected = o.item->expect_status == PlanStatus::kOk
                               ? fmt::format("{}", fmt::join(o.item->expect, ", "))
                               : PlanStatusName(o.item->expect_status);
    std::string got = o.status == PlanStatus::kOk ? fmt::format("{}", fmt::join(o.steps, ", "))
                                                  : PlanStatusName(o.status);
    md << fmt::format("- line {} [{}] \"{}\" (scene {})\n  - expected: {}\n  - got: {}\n",
                      o.item->line, o.item->category, o.item->text, o.item->scene, expected, got);
    if (!o.detail.empty()) md << "  - detail: " << o.detail << "\n";
  }
  if (failures == 0) md << "None.\n";
  return md.str();
}

}  // namespace decobench::deco
