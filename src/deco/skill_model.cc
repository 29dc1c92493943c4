#include <decobench/config.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/skill_model.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace decobench::deco {
namespace {

int DrawerOrder(const std::string& drawer) {
  if (drawer == "bottom") return 0;
  if (drawer == "middle") return 1;
  if (drawer == "top") return 2;
  return 3;
}

int IndexIn(const std::vector<std::string>& names, const std::string& name) {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

bool OtherDrawersClosed(const SymbolicState& s, int drawer) {
  for (size_t d = 0; d < s.drawers.size(); ++d) {
    if (static_cast<int>(d) != drawer && s.drawers[d] != DrawerState::kClosed) return false;
  }
  return true;
}

// Objects other than `object` at `place`.
int CountAt(const SymbolicState& s, int place, int object) {
  int n = 0;
  for (size_t o = 0; o < s.places.size(); ++o) {
    if (static_cast<int>(o) != object && s.places[o] == place) ++n;
  }
  return n;
}

SkillArg DrawerArg() { return {SkillArg::Kind::kDrawer, "o", true, nullptr}; }

using Applicable = std::function<bool(const World&, const SymbolicState&, const std::vector<int>&)>;
using Apply = std::function<void(const World&, SymbolicState&, const std::vector<int>&)>;

SkillSchema Skill(std::string task, std::vector<SkillArg> args, Applicable applicable, Apply apply,
                  std::string summary,
                  std::function<bool(const std::string&)> implicit_object = nullptr,
                  bool acts_on_dirt = false) {
  SkillSchema skill;
  skill.task = std::move(task);
  skill.args = std::move(args);
  skill.applicable = std::move(applicable);
  skill.apply = std::move(apply);
  skill.summary = std::move(summary);
  skill.implicit_object = std::move(implicit_object);
  skill.acts_on_dirt = acts_on_dirt;
  return skill;
}

std::vector<SkillSchema> MakeSkills(const ContainerCapacity& capacity) {
  using Args = std::vector<int>;
  std::vector<SkillSchema> skills;
  // Drawer domain. Only one drawer is open at a time: the atomic tasks start with every other
  // drawer closed, and the chains close one drawer before opening the next.
  skills.push_back(Skill(
      "open_drawer", {DrawerArg()},
      [](const World&, const SymbolicState& s, const Args& a) {
        return s.drawers[a[0]] != DrawerState::kOpen && OtherDrawersClosed(s, a[0]);
      },
      [](const World&, SymbolicState& s, const Args& a) { s.drawers[a[0]] = DrawerState::kOpen; },
      "drawer o not open and every other drawer closed -> drawer o open"));
  skills.back().rationale =
      "every drawer skill was demonstrated with the other drawers closed, so the model opens one "
      "drawer at a time";
  skills.push_back(Skill(
      "put_in_opened_drawer", {DrawerArg(), {SkillArg::Kind::kObject, "object", false, IsBlock}},
      [drawer_capacity = capacity.drawer](const World& w, const SymbolicState& s, const Args& a) {
        return s.drawers[a[0]] == DrawerState::kOpen && s.places[a[1]] == kPlaceIdChestTop &&
               CountAt(s, w.DrawerPlaceIndex(a[0]), a[1]) < drawer_capacity;
      },
      [](const World& w, SymbolicState& s, const Args& a) {
        s.places[a[1]] = w.DrawerPlaceIndex(a[0]);
      },
      fmt::format("drawer o open, block on the chest top, fewer than {} objects in drawer o -> "
                  "block in drawer o",
                  capacity.drawer)));
  skills.push_back(Skill(
      "take_out_of_opened_drawer",
      {DrawerArg(), {SkillArg::Kind::kObject, "object", false, IsBlock}},
      [](const World& w, const SymbolicState& s, const Args& a) {
        return s.drawers[a[0]] == DrawerState::kOpen && s.places[a[1]] == w.DrawerPlaceIndex(a[0]);
      },
      [](const World&, SymbolicState& s, const Args& a) { s.places[a[1]] = kPlaceIdChestTop; },
      "drawer o open, block in drawer o -> block on the chest top"));
  skills.push_back(Skill(
      "box_out_of_opened_drawer",
      {DrawerArg(), {SkillArg::Kind::kObject, "object", false, IsJelloBox}},
      [](const World& w, const SymbolicState& s, const Args& a) {
        return s.drawers[a[0]] == DrawerState::kOpen && s.places[a[1]] == w.DrawerPlaceIndex(a[0]);
      },
      [](const World&, SymbolicState& s, const Args& a) { s.places[a[1]] = kPlaceIdChestTop; },
      "drawer o open, jello box in drawer o -> jello box on the chest top"));
  skills.push_back(Skill(
      "close_drawer", {DrawerArg()},
      [](const World&, const SymbolicState& s, const Args& a) {
        return s.drawers[a[0]] != DrawerState::kClosed;
      },
      [](const World&, SymbolicState& s, const Args& a) { s.drawers[a[0]] = DrawerState::kClosed; },
      "drawer o not closed -> drawer o closed"));
  // Cupboard domain. box_in_cupboard picks a grocery from a surface top-down and puts it into a
  // free slot of the cupboard: as many fit as the cupboard has slots (container_capacity.yaml).
  skills.push_back(Skill(
      "box_out_of_cupboard", {{SkillArg::Kind::kObject, "g", true, IsGrocery}},
      [](const World&, const SymbolicState& s, const Args& a) {
        return s.places[a[0]] == kPlaceIdCupboard;
      },
      [](const World&, SymbolicState& s, const Args& a) { s.places[a[0]] = kPlaceIdTable; },
      "grocery g in the cupboard -> g on the table"));
  skills.push_back(Skill(
      "box_in_cupboard", {{SkillArg::Kind::kObject, "g", true, IsGrocery}},
      [cupboard_capacity = capacity.cupboard](const World&, const SymbolicState& s, const Args& a) {
        const int place = s.places[a[0]];
        return (place == kPlaceIdTable || place == kPlaceIdChestTop) &&
               CountAt(s, kPlaceIdCupboard, a[0]) < cupboard_capacity;
      },
      [](const World&, SymbolicState& s, const Args& a) { s.places[a[0]] = kPlaceIdCupboard; },
      fmt::format("grocery g on the table (or the chest top), fewer than {} objects in the "
                  "cupboard -> g in the cupboard",
                  capacity.cupboard)));
  skills.push_back(Skill(
      "broom_out_of_cupboard", {},
      [](const World& w, const SymbolicState& s, const Args&) {
        return w.broom() >= 0 && s.places[w.broom()] == kPlaceIdCupboard;
      },
      [](const World& w, SymbolicState& s, const Args&) { s.places[w.broom()] = kPlaceIdHolder; },
      "broom in the cupboard -> broom in its holder on the table", IsBroom));
  // Rubbish domain. Sweeping pushes the broom across the table: it was shown with no rubbish
  // lying there (sweep_and_drop drops the rubbish first). The sweep returns the broom to its
  // holder.
  skills.push_back(Skill(
      "rubbish_in_dustpan", {},
      [](const World& w, const SymbolicState& s, const Args&) {
        return w.rubbish() >= 0 && s.places[w.rubbish()] == kPlaceIdTable;
      },
      [](const World& w, SymbolicState& s, const Args&) {
        s.places[w.rubbish()] = kPlaceIdDustpan;
      },
      "rubbish on the table -> rubbish in the dustpan", IsRubbish));
  skills.push_back(Skill(
      "sweep_to_dustpan", {},
      [](const World& w, const SymbolicState& s, const Args&) {
        return w.dirt_total() > 0 && !s.all_dirt_in_dustpan && w.broom() >= 0 &&
               s.places[w.broom()] == kPlaceIdHolder &&
               (w.rubbish() < 0 || s.places[w.rubbish()] != kPlaceIdTable);
      },
      [](const World&, SymbolicState& s, const Args&) { s.all_dirt_in_dustpan = true; },
      "dirt outside the dustpan, broom in its holder, no rubbish on the table -> all dirt in the "
      "dustpan (broom back in its holder)",
      nullptr, true));
  return skills;
}

}  // namespace

DrawerState DrawerStateOf(double opening) {
  if (opening > kDrawerOpenAbove) return DrawerState::kOpen;
  if (opening < kDrawerClosedBelow) return DrawerState::kClosed;
  return DrawerState::kAjar;
}

const char* DrawerStateName(DrawerState state) {
  switch (state) {
    case DrawerState::kClosed:
      return "closed";
    case DrawerState::kAjar:
      return "ajar";
    case DrawerState::kOpen:
      return "open";
  }
  return "unknown";
}

bool IsBlock(const std::string& body) { return body.rfind("block", 0) == 0; }
bool IsJelloBox(const std::string& body) { return body == "jello" || body == "strawberry_jello"; }
bool IsGrocery(const std::string& body) {
  return body == "strawberry_jello" || body == "spam" || body == "sugar";
}
bool IsBroom(const std::string& body) { return body == "broom"; }
bool IsRubbish(const std::string& body) { return body == "rubbish"; }

World World::FromFacts(const SceneFacts& facts) {
  World w;
  for (const auto& [drawer, opening] : facts.drawer_opening) w.drawers_.push_back(drawer);
  std::stable_sort(
      w.drawers_.begin(), w.drawers_.end(), [](const std::string& a, const std::string& b) {
        return DrawerOrder(a) != DrawerOrder(b) ? DrawerOrder(a) < DrawerOrder(b) : a < b;
      });
  for (const auto& [body, place] : facts.object_place) w.objects_.push_back(body);  // map: sorted
  w.places_ = {kPlaceUnknown,  kPlaceChestTop, kPlaceTable,
               kPlaceCupboard, kPlaceDustpan,  kPlaceHolder};
  for (const std::string& drawer : w.drawers_) {
    w.drawer_place_.push_back(static_cast<int>(w.places_.size()));
    w.places_.push_back(DrawerPlace(drawer));
  }
  for (const auto& [body, place] : facts.object_place) {
    if (IndexIn(w.places_, place) < 0) w.places_.push_back(place);
  }
  w.dirt_total_ = facts.dirt_total;
  for (size_t o = 0; o < w.objects_.size(); ++o) {
    if (IsBroom(w.objects_[o]) && w.broom_ < 0) w.broom_ = static_cast<int>(o);
    if (IsRubbish(w.objects_[o]) && w.rubbish_ < 0) w.rubbish_ = static_cast<int>(o);
  }
  return w;
}

int World::DrawerIndex(const std::string& name) const { return IndexIn(drawers_, name); }
int World::ObjectIndex(const std::string& name) const { return IndexIn(objects_, name); }
int World::PlaceIndex(const std::string& name) const { return IndexIn(places_, name); }

SymbolicState StateFromFacts(const World& world, const SceneFacts& facts) {
  SymbolicState s;
  for (const std::string& drawer : world.drawers()) {
    s.drawers.push_back(DrawerStateOf(facts.drawer_opening.at(drawer)));
  }
  for (const std::string& body : world.objects()) {
    s.places.push_back(world.PlaceIndex(facts.object_place.at(body)));
  }
  s.all_dirt_in_dustpan = facts.dirt_total > 0 && facts.dirt_in_dustpan >= facts.dirt_total;
  s.held = facts.held_object.empty() ? -1 : world.ObjectIndex(facts.held_object);
  return s;
}

std::uint64_t HashState(const SymbolicState& state) {
  std::uint64_t hash = 14695981039346656037ull;
  auto mix = [&hash](std::uint64_t value) {
    hash ^= value;
    hash *= 1099511628211ull;
  };
  for (DrawerState d : state.drawers) mix(static_cast<std::uint64_t>(d) + 1);
  mix(0xff);
  for (int p : state.places) mix(static_cast<std::uint64_t>(p) + 1);
  mix(state.all_dirt_in_dustpan ? 2 : 1);
  mix(static_cast<std::uint64_t>(state.held + 1));
  return hash;
}

ContainerCapacity LoadContainerCapacity(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(
        fmt::format("container capacity file {}: {}", path.string(), e.what()));
  }
  auto read = [&](const char* container) {
    const YAML::Node n = root[container];
    if (!n || !n["capacity"]) {
      throw std::runtime_error(fmt::format("{}: missing {}.capacity", path.string(), container));
    }
    const int value = n["capacity"].as<int>();
    if (value < 1) {
      throw std::runtime_error(fmt::format("{}:{}: {}.capacity must be at least 1", path.string(),
                                           n["capacity"].Mark().line + 1, container));
    }
    return value;
  };
  ContainerCapacity c;
  c.cupboard = read("cupboard");
  c.drawer = read("drawer");
  return c;
}

const ContainerCapacity& DefaultContainerCapacity() {
  static const ContainerCapacity capacity = LoadContainerCapacity(
      std::filesystem::path(kAssetDir) / "objects" / "container_capacity.yaml");
  return capacity;
}

std::vector<SkillSchema> MakeBuiltInSkills(const ContainerCapacity& capacity) {
  return MakeSkills(capacity);
}

const std::vector<SkillSchema>& BuiltInSkills() {
  static const std::vector<SkillSchema> skills = MakeSkills(DefaultContainerCapacity());
  return skills;
}

std::string GroundedAction::Describe() const { return DescribeStep(task, fields); }

std::string DescribeStep(const std::string& task, const task::Fields& fields) {
  std::string out = task + " {";
  bool first = true;
  for (const auto& [key, value] : fields) {
    out += fmt::format("{}{}: {}", first ? "" : ", ", key, value);
    first = false;
  }
  return out + "}";
}

std::vector<GroundedAction> GroundActions(const World& world, const InstructionLibrary& library,
                                          const std::vector<SkillSchema>& skills) {
  std::vector<GroundedAction> actions;
  for (size_t k = 0; k < skills.size(); ++k) {
    const SkillSchema& skill = skills[k];
    // Candidate values per argument.
    std::vector<std::vector<int>> values;
    for (const SkillArg& arg : skill.args) {
      std::vector<int> v;
      if (arg.kind == SkillArg::Kind::kDrawer) {
        for (size_t d = 0; d < world.drawers().size(); ++d) v.push_back(static_cast<int>(d));
      } else {
        for (size_t o = 0; o < world.objects().size(); ++o) {
          if (!arg.accepts || arg.accepts(world.objects()[o])) v.push_back(static_cast<int>(o));
        }
      }
      values.push_back(std::move(v));
    }
    // Skills about something the scene lacks do not exist in it.
    if (skill.acts_on_dirt && world.dirt_total() == 0) continue;
    if (skill.implicit_object &&
        std::none_of(world.objects().begin(), world.objects().end(), skill.implicit_object)) {
      continue;
    }
    std::vector<int> choice(skill.args.size(), 0);
    bool empty = false;
    for (const auto& v : values) empty = empty || v.empty();
    if (empty) continue;
    while (true) {
      GroundedAction action;
      action.skill = static_cast<int>(k);
      action.task = skill.task;
      task::Fields selector, params;
      for (size_t i = 0; i < skill.args.size(); ++i) {
        const int value = values[i][choice[i]];
        action.args.push_back(value);
        const SkillArg& arg = skill.args[i];
        const std::string& name =
            arg.kind == SkillArg::Kind::kDrawer ? world.drawers()[value] : world.objects()[value];
        (arg.selects_variation ? selector : params)[arg.field] = name;
      }
      task::Fields both = selector;
      both.insert(params.begin(), params.end());
      std::vector<const AtomicInstruction*> found = library.Find(skill.task, both);
      if (found.empty()) found = library.Find(skill.task, selector);
      if (!found.empty()) {
        action.in_library = true;
        action.instruction = found.front()->text;
        action.fields = found.front()->fields;
        for (const auto& [key, value] : params) action.fields[key] = value;
      } else {
        action.fields = both;
      }
      actions.push_back(std::move(action));
      // Next combination (last argument fastest).
      int i = static_cast<int>(choice.size()) - 1;
      while (i >= 0 && ++choice[i] == static_cast<int>(values[i].size())) choice[i--] = 0;
      if (i < 0) break;
    }
  }
  return actions;
}

}  // namespace decobench::deco
