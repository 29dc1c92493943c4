// Strict loading of task files and the task registry.
#include <decobench/config.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace decobench::task {
namespace {

// Ranges of the numbers of initial_state (docs/tasks.md, "Limits"): the workspace is a table
// about a metre across in front of the robot.
constexpr NumberBounds kPlacement{-2.0, 2.0, "metres from the world origin: the workspace"};
constexpr NumberBounds kYaw{-2 * std::numbers::pi, 2 * std::numbers::pi, "radians"};
constexpr NumberBounds kJointValue{-10.0, 10.0, "radians or metres of a joint"};
constexpr NumberBounds kDistance{0.0, 1.0, "metres"};
constexpr NumberBounds kSkillCount{1, 100, "completed skills of an episode"};
constexpr NumberBounds kEpisodeTime{0.0, 600.0, "simulated seconds after the episode's start"};
const std::vector<std::string> kPerturbationTriggers = {"after_skill", "at_time"};
const std::vector<std::string> kPerturbationEffects = {"set_joint", "move_body", "open_gripper"};

const std::vector<std::string> kTopKeys = {"id",     "kind",       "domain",        "scene",
                                           "description", "skill",  "params",        "variations",
                                           "instructions", "half_instructions", "chain",
                                           "initial_state", "success", "paper_task", "suite",
                                           "perturbations"};
const std::vector<std::string> kKinds = {"atomic", "source", "long_horizon"};
const std::vector<std::string> kDomains = {"drawer", "cupboard", "rubbish", "cross"};

std::string FieldList(const Fields& fields) {
  std::string out;
  for (const auto& [key, value] : fields) {
    if (!out.empty()) out += ", ";
    out += key + ": " + value;
  }
  return "{" + out + "}";
}

std::string NameList(const std::set<std::string>& names) {
  return JoinNames(std::vector<std::string>(names.begin(), names.end()));
}

// Parses a whole task file into a TaskSpec; everything but cross-task checks.
class TaskParser {
 public:
  TaskParser(const YAML::Node& root, const std::filesystem::path& file)
      : root_(root), reader_(file) {}

  TaskSpec Parse() {
    YamlMap top(reader_, root_, "", kTopKeys);
    spec_.file = reader_.file();
    auto detail = std::make_shared<TaskSpec::Detail>();
    detail_ = detail.get();

    LocatedString id = reader_.String(top.Required("id"), "id");
    if (!IsIdentifier(id.value)) {
      reader_.Fail(id.mark, "id",
                   fmt::format("'{}' is not a valid id; use lower case letters, digits and '_'",
                               id.value));
    }
    std::filesystem::path file = reader_.file();
    if (file.extension() == ".yaml" && file.stem().string() != id.value) {
      reader_.Fail(id.mark, "id",
                   fmt::format("id '{}' does not match the file name '{}'; rename the file to "
                               "{}.yaml or change the id",
                               id.value, file.filename().string(), id.value));
    }
    spec_.id = id.value;
    detail_->id_mark = id.mark;

    LocatedString kind = reader_.String(top.Required("kind"), "kind");
    if (kind.value == "atomic") {
      spec_.kind = TaskKind::kAtomic;
    } else if (kind.value == "source") {
      spec_.kind = TaskKind::kSource;
    } else if (kind.value == "long_horizon") {
      spec_.kind = TaskKind::kLongHorizon;
    } else {
      std::string hint = ClosestMatch(kind.value, kKinds);
      reader_.Fail(kind.mark, "kind",
                   fmt::format("unknown kind '{}'{}; use one of: {}", kind.value,
                               hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                               JoinNames(kKinds)));
    }

    LocatedString domain = reader_.String(top.Required("domain"), "domain");
    if (std::find(kDomains.begin(), kDomains.end(), domain.value) == kDomains.end()) {
      reader_.Fail(domain.mark, "domain",
                   fmt::format("unknown domain '{}'; use one of: {}", domain.value,
                               JoinNames(kDomains)));
    }
    spec_.domain = domain.value;

    LocatedString scene = reader_.String(top.Required("scene"), "scene");
    if (!IsIdentifier(scene.value)) {
      reader_.Fail(scene.mark, "scene",
                   fmt::format("'{}' is not a scene name; write the name of "
                               "assets/scenes/<name>.xml without the folder or extension",
                               scene.value));
    }
    spec_.scene = scene.value;
    detail_->scene_mark = scene.mark;

    if (auto node = top.Find("description")) {
      description_ = reader_.String(*node, "description");
      spec_.description = description_.value;
    }

    const bool atomic = spec_.kind == TaskKind::kAtomic;
    if (atomic) {
      LocatedString skill = reader_.String(top.Required("skill"), "skill");
      if (!IsIdentifier(skill.value)) {
        reader_.Fail(skill.mark, "skill",
                     fmt::format("'{}' is not a valid skill id; use lower case letters, digits "
                                 "and '_'",
                                 skill.value));
      }
      spec_.skill = skill.value;
      if (top.Has("chain")) {
        reader_.Fail(top.KeyMark("chain"), "chain",
                     "only source and long_horizon tasks have a chain; remove it from an "
                     "atomic task (or change its kind)");
      }
    } else if (top.Has("skill")) {
      reader_.Fail(top.KeyMark("skill"), "skill",
                   fmt::format("a {} task runs through its chain of atomic tasks and names no "
                               "skill; remove `skill`",
                               kind.value));
    }

    if (auto node = top.Find("paper_task")) spec_.paper_task = reader_.Bool(*node, "paper_task");
    if (auto node = top.Find("suite")) {
      LocatedString suite = reader_.String(*node, "suite");
      if (!IsIdentifier(suite.value) ||
          std::find(kKinds.begin(), kKinds.end(), suite.value) != kKinds.end()) {
        reader_.Fail(suite.mark, "suite",
                     fmt::format("'{}' is not a suite name; use lower case letters, digits and "
                                 "'_', other than a task kind ({})",
                                 suite.value, JoinNames(kKinds)));
      }
      spec_.suite = suite.value;
    }
    if (auto node = top.Find("params")) ParseParams(*node);
    ParseVariations(top.Required("variations"));
    if (top.Has("description")) CheckTemplate(description_);
    ParseInstructions(top.Required("instructions"));
    if (auto node = top.Find("half_instructions")) {
      if (!atomic) {
        reader_.Fail(top.KeyMark("half_instructions"), "half_instructions",
                     "only atomic tasks have half-interaction instructions; remove them (the "
                     "chain's atomic tasks carry their own)");
      }
      for (const LocatedString& s : reader_.StringList(*node, "half_instructions")) {
        if (s.value.empty()) reader_.Fail(s.mark, s.path, "an instruction cannot be empty");
        CheckTemplate(s);
        spec_.half_instructions.push_back(s.value);
      }
    }
    if (!atomic) ParseChain(top.Required("chain"));
    ParseInitialState(top.Required("initial_state"), top.KeyMark("initial_state"));
    ParseSuccess(top.Required("success"));
    if (auto node = top.Find("perturbations")) ParsePerturbations(*node);

    spec_.detail = std::move(detail);
    return std::move(spec_);
  }

 private:
  // Rejects placeholders that are not bound by every variation (or a param).
  void CheckTemplate(const LocatedString& s) const {
    for (const std::string& name : Placeholders(s.value)) {
      if (bound_.count(name)) continue;
      std::string hint = ClosestMatch(name, {bound_.begin(), bound_.end()});
      reader_.Fail(
          s.mark, s.path,
          fmt::format("template field {{{}}} in \"{}\" is not bound by every variation{}; bind "
                      "`{}: ...` in each variation (or in params), or fix the name (bound "
                      "fields: {})",
                      name, s.value, hint.empty() ? "" : fmt::format(" (did you mean {{{}}}?)", hint),
                      name, bound_.empty() ? "none" : NameList(bound_)));
    }
  }

  void ParseParams(const YAML::Node& node) {
    YamlMap params(reader_, node, "params", {});
    for (const std::string& key : params.keys()) {
      if (!IsIdentifier(key) || key == "name" || key == "task") {
        reader_.Fail(params.KeyMark(key), params.Path(key),
                     fmt::format("'{}' cannot be a field name; use lower case letters, digits "
                                 "and '_' (not 'name' or 'task')",
                                 key));
      }
      LocatedString value = reader_.String(*params.Find(key), params.Path(key));
      if (!Placeholders(value.value).empty()) {
        reader_.Fail(value.mark, value.path, "a param's default cannot itself be a template");
      }
      spec_.params[key] = value.value;
      bound_.insert(key);
    }
  }

  void ParseVariations(const YAML::Node& node) {
    const YAML::Node& list = reader_.Sequence(node, "variations");
    if (list.size() == 0) {
      reader_.Fail(list, "variations",
                   "a task needs at least one variation; add `- {name: default}`");
    }
    std::set<std::string> first_keys;
    std::map<Fields, std::string> seen_fields;
    std::set<std::string> seen_names;
    for (size_t i = 0; i < list.size(); ++i) {
      std::string path = fmt::format("variations[{}]", i);
      YamlMap map(reader_, list[i], path, {});
      Variation variation;
      LocatedString name = reader_.String(map.Required("name"), map.Path("name"));
      if (!IsIdentifier(name.value)) {
        reader_.Fail(name.mark, name.path,
                     fmt::format("'{}' is not a valid variation name; use lower case letters, "
                                 "digits and '_'",
                                 name.value));
      }
      // A set, not a scan of the earlier variations: loading stays linear in the file's size.
      if (!seen_names.insert(name.value).second) {
        reader_.Fail(name.mark, name.path,
                     fmt::format("duplicate variation name '{}'; names must be unique",
                                 name.value));
      }
      variation.name = name.value;
      std::set<std::string> keys;
      for (const std::string& key : map.keys()) {
        if (key == "name") continue;
        if (!IsIdentifier(key) || key == "task") {
          reader_.Fail(map.KeyMark(key), map.Path(key),
                       fmt::format("'{}' cannot be a field name; use lower case letters, digits "
                                   "and '_' (not 'task')",
                                   key));
        }
        if (spec_.params.count(key)) {
          reader_.Fail(map.KeyMark(key), map.Path(key),
                       fmt::format("field '{}' is already a param; bind it either in params or "
                                   "in the variations, not both",
                                   key));
        }
        LocatedString value = reader_.String(*map.Find(key), map.Path(key));
        if (!Placeholders(value.value).empty()) {
          reader_.Fail(value.mark, value.path, "a variation's field value cannot be a template");
        }
        variation.fields[key] = value.value;
        keys.insert(key);
      }
      if (i == 0) {
        first_keys = keys;
      } else if (keys != first_keys) {
        reader_.Fail(map.mark(), path,
                     fmt::format("binds fields {{{}}} but variations[0] binds {{{}}}; every "
                                 "variation must bind the same fields",
                                 NameList(keys), NameList(first_keys)));
      }
      if (auto it = seen_fields.find(variation.fields); it != seen_fields.end()) {
        reader_.Fail(map.mark(), path,
                     fmt::format("binds the same fields {} as variation '{}'; variations must "
                                 "differ",
                                 FieldList(variation.fields), it->second));
      }
      seen_fields.emplace(variation.fields, variation.name);
      spec_.variations.push_back(std::move(variation));
    }
    bound_.insert(first_keys.begin(), first_keys.end());
  }

  void ParseInstructions(const YAML::Node& node) {
    std::vector<LocatedString> list = reader_.StringList(node, "instructions");
    if (list.empty()) {
      reader_.Fail(node, "instructions",
                   "a task needs at least one instruction (several paraphrases are better)");
    }
    for (const LocatedString& s : list) {
      if (s.value.empty()) reader_.Fail(s.mark, s.path, "an instruction cannot be empty");
      if (std::count(spec_.instructions.begin(), spec_.instructions.end(), s.value)) {
        reader_.Fail(s.mark, s.path,
                     fmt::format("duplicate instruction \"{}\"; remove the copy", s.value));
      }
      CheckTemplate(s);
      spec_.instructions.push_back(s.value);
    }
  }

  void ParseChain(const YAML::Node& node) {
    const YAML::Node& list = reader_.Sequence(node, "chain");
    if (list.size() == 0) {
      reader_.Fail(list, "chain", "a chain needs at least one atomic step");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      ChainStepSpec step;
      step.path = fmt::format("chain[{}]", i);
      YamlMap map(reader_, list[i], step.path, {});
      step.mark = map.mark();
      step.task = reader_.String(map.Required("task"), map.Path("task"));
      ChainStep plain{step.task.value, {}};
      for (const std::string& key : map.keys()) {
        if (key == "task") continue;
        LocatedString value = reader_.String(*map.Find(key), map.Path(key));
        CheckTemplate(value);
        plain.fields[key] = value.value;
        step.fields[key] = std::move(value);
        step.key_marks[key] = map.KeyMark(key);
      }
      spec_.chain.push_back(std::move(plain));
      detail_->chain.push_back(std::move(step));
    }
  }

  LocatedString TemplateString(const YamlMap& map, const std::string& key) {
    LocatedString s = reader_.String(map.Required(key), map.Path(key));
    CheckTemplate(s);
    return s;
  }

  void ParseInitialState(const YAML::Node& node, const SourceMark& key_mark) {
    YamlMap map(reader_, node, "initial_state",
                {"fixtures", "joints", "objects", "min_distance", "park"});
    InitialStateSpec& init = detail_->initial_state;
    init.mark = key_mark;
    if (auto fixtures = map.Find("fixtures")) {
      const YAML::Node& list = reader_.Sequence(*fixtures, "initial_state.fixtures");
      for (size_t i = 0; i < list.size(); ++i) {
        YamlMap f(reader_, list[i], fmt::format("initial_state.fixtures[{}]", i),
                  {"body", "x", "y", "yaw"});
        InitialStateSpec::Fixture fixture;
        fixture.body = TemplateString(f, "body");
        if (auto x = f.Find("x")) fixture.x = reader_.Range(*x, f.Path("x"), kPlacement);
        if (auto y = f.Find("y")) fixture.y = reader_.Range(*y, f.Path("y"), kPlacement);
        if (auto yaw = f.Find("yaw")) fixture.yaw = reader_.Range(*yaw, f.Path("yaw"), kYaw);
        init.fixtures.push_back(std::move(fixture));
      }
    }
    if (auto joints = map.Find("joints")) {
      const YAML::Node& list = reader_.Sequence(*joints, "initial_state.joints");
      for (size_t i = 0; i < list.size(); ++i) {
        YamlMap j(reader_, list[i], fmt::format("initial_state.joints[{}]", i),
                  {"joint", "value"});
        InitialStateSpec::Joint joint;
        joint.joint = TemplateString(j, "joint");
        joint.value = reader_.Range(j.Required("value"), j.Path("value"), kJointValue);
        init.joints.push_back(std::move(joint));
      }
    }
    if (auto objects = map.Find("objects")) {
      const YAML::Node& list = reader_.Sequence(*objects, "initial_state.objects");
      for (size_t i = 0; i < list.size(); ++i) {
        YamlMap o(reader_, list[i], fmt::format("initial_state.objects[{}]", i),
                  {"body", "region", "margin", "min_distance", "yaw"});
        InitialStateSpec::Object object;
        object.mark = o.mark();
        object.path = o.path();
        object.body = TemplateString(o, "body");
        object.region = TemplateString(o, "region");
        if (auto margin = o.Find("margin")) {
          object.margin = reader_.Number(*margin, o.Path("margin"), kDistance);
          if (object.margin < 0) {
            reader_.Fail(*margin, o.Path("margin"), "margin must be >= 0 (metres)");
          }
        }
        if (auto distance = o.Find("min_distance")) {
          object.min_distance = reader_.Number(*distance, o.Path("min_distance"), kDistance);
          if (*object.min_distance < 0) {
            reader_.Fail(*distance, o.Path("min_distance"), "min_distance must be >= 0 (metres)");
          }
        }
        if (auto yaw = o.Find("yaw")) {
          object.yaw = reader_.Range(*yaw, o.Path("yaw"), kYaw);
        } else {
          object.yaw = {-std::numbers::pi, std::numbers::pi, o.mark(), o.Path("yaw")};
        }
        init.objects.push_back(std::move(object));
      }
    }
    if (auto min_distance = map.Find("min_distance")) {
      init.min_distance =
          reader_.Number(*min_distance, "initial_state.min_distance", kDistance);
      if (init.min_distance < 0) {
        reader_.Fail(*min_distance, "initial_state.min_distance",
                     "min_distance must be >= 0 (metres)");
      }
    }
    if (auto park = map.Find("park")) {
      init.park = reader_.StringList(*park, "initial_state.park");
      for (const LocatedString& s : init.park) CheckTemplate(s);
    }
  }

  // `perturbations:` a list of maps with exactly one trigger and one effect each.
  void ParsePerturbations(const YAML::Node& node) {
    const YAML::Node& list = reader_.Sequence(node, "perturbations");
    std::vector<std::string> keys = kPerturbationTriggers;
    keys.insert(keys.end(), kPerturbationEffects.begin(), kPerturbationEffects.end());
    keys.push_back("description");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string path = fmt::format("perturbations[{}]", i);
      YamlMap map(reader_, list[i], path, keys);
      PerturbationSpec p;
      p.mark = map.mark();
      p.path = path;
      auto exactly_one = [&](const std::vector<std::string>& names, const char* what) {
        std::string found;
        for (const std::string& name : names) {
          if (!map.Has(name)) continue;
          if (!found.empty()) {
            reader_.Fail(map.KeyMark(name), map.Path(name),
                         fmt::format("a perturbation has one {}; '{}' and '{}' are both given "
                                     "(write two perturbations)",
                                     what, found, name));
          }
          found = name;
        }
        if (found.empty()) {
          reader_.Fail(map.mark(), path,
                       fmt::format("a perturbation needs a {}: one of {}", what, JoinNames(names)));
        }
        return found;
      };
      const std::string trigger = exactly_one(kPerturbationTriggers, "trigger");
      if (trigger == "after_skill") {
        p.trigger = PerturbationSpec::Trigger::kAfterSkill;
        const YAML::Node n = map.Required("after_skill");
        const double k = reader_.Number(n, map.Path("after_skill"), kSkillCount);
        if (k != std::floor(k)) {
          reader_.Fail(n, map.Path("after_skill"),
                       "after_skill counts completed skills: write a whole number (1 = after the "
                       "first skill)");
        }
        p.after_skill = static_cast<int>(k);
      } else {
        p.trigger = PerturbationSpec::Trigger::kAtTime;
        p.at_time = reader_.Number(map.Required("at_time"), map.Path("at_time"), kEpisodeTime);
      }
      const std::string effect = exactly_one(kPerturbationEffects, "effect");
      const YAML::Node e = map.Required(effect);
      if (effect == "set_joint") {
        p.effect = PerturbationSpec::Effect::kSetJoint;
        YamlMap j(reader_, e, map.Path("set_joint"), {"joint", "value"});
        p.joint = TemplateString(j, "joint");
        p.value = reader_.Range(j.Required("value"), j.Path("value"), kJointValue);
      } else if (effect == "move_body") {
        p.effect = PerturbationSpec::Effect::kMoveBody;
        YamlMap b(reader_, e, map.Path("move_body"), {"body", "region"});
        p.body = TemplateString(b, "body");
        p.region = TemplateString(b, "region");
      } else {
        p.effect = PerturbationSpec::Effect::kOpenGripper;
        if (!reader_.Bool(e, map.Path("open_gripper"))) {
          reader_.Fail(e, map.Path("open_gripper"),
                       "open_gripper: false does nothing; write true or remove the perturbation");
        }
      }
      if (auto d = map.Find("description")) p.description = reader_.String(*d, map.Path("description")).value;
      detail_->perturbations.push_back(std::move(p));
    }
  }

  void ParseSuccess(const YAML::Node& node) {
    const YAML::Node& list = reader_.Sequence(node, "success");
    if (list.size() == 0) {
      reader_.Fail(list, "success", "a task needs at least one success predicate");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      PredicateSpec predicate = ParsePredicate(reader_, list[i], fmt::format("success[{}]", i));
      for (const auto& [name, arg] : predicate.args) {
        if (arg.type == ArgType::kString) CheckTemplate(arg.text);
        if (arg.type == ArgType::kStringList) {
          for (const LocatedString& s : arg.list) CheckTemplate(s);
        }
      }
      detail_->success.push_back(std::move(predicate));
    }
  }

  const YAML::Node& root_;
  YamlReader reader_;
  TaskSpec spec_;
  TaskSpec::Detail* detail_ = nullptr;
  std::set<std::string> bound_;  // params and variation fields
  LocatedString description_;
};

}  // namespace

const char* TaskKindName(TaskKind kind) {
  switch (kind) {
    case TaskKind::kAtomic:
      return "atomic";
    case TaskKind::kSource:
      return "source";
    case TaskKind::kLongHorizon:
      return "long_horizon";
  }
  return "?";
}

int TaskSpec::VariationIndex(const std::string& name) const {
  std::vector<std::string> names;
  for (int v = 0; v < num_variations(); ++v) {
    if (variations[v].name == name) return v;
    names.push_back(variations[v].name);
  }
  throw std::out_of_range(fmt::format("task {} has no variation '{}'; its variations: {}", id,
                                      name, JoinNames(names)));
}

Fields TaskSpec::FieldsOf(int v) const {
  if (v < 0 || v >= num_variations()) {
    throw std::out_of_range(fmt::format("task {} has {} variations; variation {} does not exist",
                                        id, num_variations(), v));
  }
  Fields fields = params;
  for (const auto& [key, value] : variations[v].fields) fields[key] = value;
  return fields;
}

std::vector<std::string> TaskSpec::Instructions(int v) const {
  return InstructionsFor(FieldsOf(v));
}

namespace {

std::vector<std::string> SubstituteAll(const std::vector<std::string>& templates,
                                       const Fields& fields, const std::string& id) {
  std::vector<std::string> out;
  for (const std::string& instruction : templates) {
    std::string missing;
    auto text = TrySubstitute(instruction, fields, &missing);
    if (!text) {
      throw std::invalid_argument(fmt::format("instruction \"{}\" of task {} needs field '{}'",
                                              instruction, id, missing));
    }
    out.push_back(std::move(*text));
  }
  return out;
}

}  // namespace

std::vector<std::string> TaskSpec::InstructionsFor(const Fields& fields) const {
  return SubstituteAll(instructions, fields, id);
}

std::vector<std::string> TaskSpec::HalfInstructionsFor(const Fields& fields) const {
  return SubstituteAll(half_instructions, fields, id);
}

std::vector<ChainStep> TaskSpec::Chain(int v) const {
  Fields fields = FieldsOf(v);
  std::vector<ChainStep> out;
  for (const ChainStep& step : chain) {
    ChainStep bound{step.task, {}};
    for (const auto& [key, value] : step.fields) {
      std::string missing;
      auto text = TrySubstitute(value, fields, &missing);
      if (!text) {
        throw std::invalid_argument(
            fmt::format("chain field {} of task {} needs field '{}'", key, id, missing));
      }
      bound.fields[key] = std::move(*text);
    }
    out.push_back(std::move(bound));
  }
  return out;
}

sim::ModelPtr LoadSceneModel(const TaskSpec& spec, const std::filesystem::path& asset_dir) {
  std::filesystem::path scenes = asset_dir / "scenes";
  std::filesystem::path path = scenes / (spec.scene + ".xml");
  if (!std::filesystem::exists(path)) {
    std::vector<std::string> names;
    if (std::filesystem::is_directory(scenes)) {
      for (const auto& entry : std::filesystem::directory_iterator(scenes)) {
        if (entry.path().extension() == ".xml") names.push_back(entry.path().stem().string());
      }
    }
    std::sort(names.begin(), names.end());
    SourceMark mark = spec.detail ? spec.detail->scene_mark : SourceMark{};
    throw TaskSpecError(spec.file, mark.line, mark.column, "scene",
                        fmt::format("no scene file {}; shipped scenes: {}", path.string(),
                                    names.empty() ? "none" : JoinNames(names)));
  }
  return sim::Model::FromFile(path);
}

TaskSpec TaskRegistry::LoadText(const std::string& text, const std::filesystem::path& label) {
  YAML::Node root = ParseYamlText(text, label);
  return TaskParser(root, label).Parse();
}

TaskSpec TaskRegistry::LoadFile(const std::filesystem::path& file) {
  YAML::Node root = ParseYamlFile(file);
  return TaskParser(root, file).Parse();
}

TaskRegistry TaskRegistry::Load(const std::filesystem::path& dir) {
  return Load(std::vector<std::filesystem::path>{dir});
}

TaskRegistry TaskRegistry::Load(const std::vector<std::filesystem::path>& paths) {
  std::vector<std::filesystem::path> files;
  for (const std::filesystem::path& path : paths) {
    if (std::filesystem::is_directory(path)) {
      std::vector<std::filesystem::path> found;
      for (const auto& entry : std::filesystem::recursive_directory_iterator(path)) {
        if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
          found.push_back(entry.path());
        }
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (std::filesystem::exists(path)) {
      files.push_back(path);
    } else {
      throw TaskSpecError(path, 0, 0, "", "no such task file or folder");
    }
  }
  TaskRegistry registry;
  std::unordered_map<std::string, std::filesystem::path> where;
  for (const std::filesystem::path& file : files) {
    TaskSpec spec = LoadFile(file);
    if (auto it = where.find(spec.id); it != where.end()) {
      throw TaskSpecError(file, spec.detail->id_mark.line, spec.detail->id_mark.column, "id",
                          fmt::format("duplicate id '{}': also defined in {}; task ids must be "
                                      "unique",
                                      spec.id, it->second.string()));
    }
    where.emplace(spec.id, file);
    registry.tasks_.push_back(std::move(spec));
  }
  std::map<std::string, sim::ModelPtr> scenes;  // compiled once per scene
  for (const TaskSpec& spec : registry.tasks_) {
    for (int v = 0; v < spec.num_variations(); ++v) registry.Steps(spec, v);
    // A perturbation names joints and bodies of the scene: checked now, not when an episode
    // reaches its trigger (binding the other tasks is left to their users: it compiles a model).
    if (spec.detail->perturbations.empty()) continue;
    sim::ModelPtr& model = scenes[spec.scene];
    if (!model) model = LoadSceneModel(spec, kAssetDir);
    BoundTask(spec, model);
  }
  return registry;
}

const TaskSpec* TaskRegistry::Find(const std::string& id) const {
  for (const TaskSpec& spec : tasks_) {
    if (spec.id == id) return &spec;
  }
  return nullptr;
}

const TaskSpec& TaskRegistry::Get(const std::string& id) const {
  if (const TaskSpec* spec = Find(id)) return *spec;
  std::vector<std::string> ids;
  for (const TaskSpec& spec : tasks_) ids.push_back(spec.id);
  std::string hint = ClosestMatch(id, ids);
  throw TaskSpecError("<registry>", 0, 0, "id",
                      fmt::format("no task '{}'{}; known tasks: {}", id,
                                  hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                                  JoinNames(ids, 100)));
}

std::vector<std::string> TaskRegistry::Select(const std::vector<std::string>& names,
                                              const std::string& option) const {
  std::vector<std::string> ids;
  auto add = [&ids](const std::string& id) {
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  };
  std::set<std::string> suites;
  for (const TaskSpec& spec : tasks_) {
    if (!spec.suite.empty()) suites.insert(spec.suite);
  }
  for (const std::string& name : names) {
    if (Find(name) != nullptr) {
      add(name);
      continue;
    }
    bool group = false;
    for (const TaskSpec& spec : tasks_) {
      const bool main = spec.suite.empty();
      if ((main && (name == "all" || name == TaskKindName(spec.kind))) ||
          (!main && name == spec.suite)) {
        add(spec.id);
        group = true;
      }
    }
    if (group) continue;
    std::vector<std::string> known;
    for (const TaskSpec& spec : tasks_) known.push_back(spec.id);
    const std::string hint = ClosestMatch(name, known);
    throw std::invalid_argument(fmt::format(
        "{}: '{}' is neither a task id{}, a kind (atomic, source, long_horizon, all) nor a "
        "suite{}; `decobench tasks` lists the ids",
        option, name, hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
        suites.empty() ? "" : " (" + JoinNames({suites.begin(), suites.end()}, 20) + ")"));
  }
  return ids;
}

std::vector<AtomicStep> TaskRegistry::Steps(const TaskSpec& spec, int v) const {
  std::vector<AtomicStep> steps;
  if (!spec.detail) return steps;
  const YamlReader reader(spec.file);
  const Fields fields = spec.FieldsOf(v);
  const std::string& variation_name = spec.variations[v].name;
  for (const ChainStepSpec& step : spec.detail->chain) {
    const TaskSpec* atomic = Find(step.task.value);
    if (!atomic) {
      std::vector<std::string> atomic_ids;
      for (const TaskSpec& t : tasks_) {
        if (t.kind == TaskKind::kAtomic) atomic_ids.push_back(t.id);
      }
      std::string hint = ClosestMatch(step.task.value, atomic_ids);
      reader.Fail(step.task.mark, step.task.path,
                  fmt::format("unknown task '{}'{}; a chain step names an atomic task: {}",
                              step.task.value,
                              hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                              atomic_ids.empty() ? "none loaded" : JoinNames(atomic_ids)));
    }
    if (atomic->kind != TaskKind::kAtomic) {
      reader.Fail(step.task.mark, step.task.path,
                  fmt::format("'{}' is a {} task; chain steps must name atomic tasks",
                              atomic->id, TaskKindName(atomic->kind)));
    }
    const Fields& first = atomic->variations.front().fields;
    std::vector<std::string> allowed;
    for (const auto& [key, value] : first) allowed.push_back(key + " (variation)");
    for (const auto& [key, value] : atomic->params) allowed.push_back(key + " (param)");
    for (const auto& [key, value] : step.fields) {
      if (!first.count(key) && !atomic->params.count(key)) {
        reader.Fail(step.key_marks.at(key), step.path + "." + key,
                    fmt::format("atomic task '{}' has no field '{}'; its fields: {}", atomic->id,
                                key, allowed.empty() ? "none" : JoinNames(allowed)));
      }
    }
    Fields selector;
    for (const auto& [key, value] : first) {
      auto it = step.fields.find(key);
      if (it == step.fields.end()) {
        reader.Fail(step.mark, step.path + "." + key,
                    fmt::format("missing field '{}' that selects the variation of '{}'; add "
                                "`{}: ...`",
                                key, atomic->id, key));
      }
      selector[key] = TrySubstitute(it->second.value, fields).value();
    }
    int match = -1;
    for (int a = 0; a < atomic->num_variations(); ++a) {
      if (atomic->variations[a].fields == selector) match = a;
    }
    if (match < 0) {
      std::vector<std::string> options;
      for (const Variation& av : atomic->variations) {
        options.push_back(av.name + " " + FieldList(av.fields));
      }
      const LocatedString& at = step.fields.at(first.begin()->first);
      reader.Fail(at.mark, at.path,
                  fmt::format("with variation '{}' this step selects {}, which matches no "
                              "variation of '{}' (its variations: {})",
                              variation_name, FieldList(selector), atomic->id,
                              JoinNames(options)));
    }
    AtomicStep resolved{atomic->id, match, atomic->FieldsOf(match)};
    for (const auto& [key, value] : step.fields) {
      if (atomic->params.count(key)) resolved.fields[key] = TrySubstitute(value.value, fields).value();
    }
    steps.push_back(std::move(resolved));
  }
  return steps;
}

}  // namespace decobench::task
