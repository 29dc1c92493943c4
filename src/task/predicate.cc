// The predicate registry and the built-in predicates.
#include <decobench/task/predicate.h>

#include <Eigen/Core>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace decobench::task {
namespace {

const char* ArgTypeName(ArgType type) {
  switch (type) {
    case ArgType::kString:
      return "a name";
    case ArgType::kStringList:
      return "a list of names";
    case ArgType::kNumber:
      return "a number";
  }
  return "?";
}

int CountOf(const mjModel* m, mjtObj type) {
  switch (type) {
    case mjOBJ_BODY:
      return m->nbody;
    case mjOBJ_JOINT:
      return m->njnt;
    case mjOBJ_SITE:
      return m->nsite;
    case mjOBJ_GEOM:
      return m->ngeom;
    default:
      return 0;
  }
}

const char* ObjName(mjtObj type) {
  switch (type) {
    case mjOBJ_BODY:
      return "body";
    case mjOBJ_JOINT:
      return "joint";
    case mjOBJ_SITE:
      return "site";
    case mjOBJ_GEOM:
      return "geom";
    default:
      return "object";
  }
}

bool IsInSubtree(const mjModel* m, int body, int root) {
  while (body > 0) {
    if (body == root) return true;
    body = m->body_parentid[body];
  }
  return body == root;
}

std::string BodyName(const sim::Model& model, int body) { return model.Name(mjOBJ_BODY, body); }

// ---- joint_above / joint_below ----
class JointComparison : public Predicate {
 public:
  JointComparison(const BoundArgs& args, bool above)
      : joint_(args.ScalarJoint("joint")),
        value_(args.Number("value")),
        above_(above),
        name_(args.model().Name(mjOBJ_JOINT, joint_)) {
    qpos_adr_ = args.model().get()->jnt_qposadr[joint_];
  }
  bool Holds(const sim::Simulation& sim) const override {
    double q = sim.d()->qpos[qpos_adr_];
    return above_ ? q > value_ : q < value_;
  }
  std::string Explain(const sim::Simulation& sim) const override {
    return fmt::format("joint {} = {:.4f} {} {}: {}", name_, sim.d()->qpos[qpos_adr_],
                       above_ ? ">" : "<", value_, Holds(sim) ? "true" : "false");
  }

 private:
  int joint_;
  double value_;
  bool above_;
  std::string name_;
  int qpos_adr_ = 0;
};

Eigen::Vector3d LocalPosition(const mjModel* m, const mjData* d, int body, int site) {
  Eigen::Vector3d delta(d->xpos[3 * body] - d->site_xpos[3 * site],
                        d->xpos[3 * body + 1] - d->site_xpos[3 * site + 1],
                        d->xpos[3 * body + 2] - d->site_xpos[3 * site + 2]);
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d->site_xmat + 9 * site);
  return rotation.transpose() * delta;
}

std::string DescribeInside(const sim::Model& model, const mjData* d, int body, int site) {
  Eigen::Vector3d p = LocalPosition(model.get(), d, body, site);
  const double* size = model.get()->site_size + 3 * site;
  return fmt::format("{} at ({:.3f}, {:.3f}, {:.3f}) in {} (half sizes {:.3f}, {:.3f}, {:.3f}): {}",
                     BodyName(model, body), p.x(), p.y(), p.z(), model.Name(mjOBJ_SITE, site),
                     size[0], size[1], size[2],
                     InsideBoxSite(model.get(), d, body, site) ? "inside" : "outside");
}

// ---- inside_region / all_inside_region ----
class InsideRegion : public Predicate {
 public:
  InsideRegion(std::vector<int> bodies, int site) : bodies_(std::move(bodies)), site_(site) {}
  bool Holds(const sim::Simulation& sim) const override {
    return std::all_of(bodies_.begin(), bodies_.end(), [&](int body) {
      return InsideBoxSite(sim.m(), sim.d(), body, site_);
    });
  }
  std::string Explain(const sim::Simulation& sim) const override {
    std::string out;
    for (int body : bodies_) {
      if (!out.empty()) out += "; ";
      out += DescribeInside(sim.model(), sim.d(), body, site_);
    }
    return out + (Holds(sim) ? ": true" : ": false");
  }

 private:
  std::vector<int> bodies_;
  int site_;
};

// ---- one_in_each_region ----
class OneInEachRegion : public Predicate {
 public:
  OneInEachRegion(std::vector<int> bodies, std::vector<int> regions)
      : bodies_(std::move(bodies)), regions_(std::move(regions)) {}
  bool Holds(const sim::Simulation& sim) const override {
    std::vector<bool> used(bodies_.size(), false);
    return Match(sim, 0, used);
  }
  std::string Explain(const sim::Simulation& sim) const override {
    std::string out = fmt::format("one distinct body in each region: {}; ",
                                  Holds(sim) ? "true" : "false");
    for (size_t r = 0; r < regions_.size(); ++r) {
      for (size_t b = 0; b < bodies_.size(); ++b) {
        if (r + b > 0) out += "; ";
        out += DescribeInside(sim.model(), sim.d(), bodies_[b], regions_[r]);
      }
    }
    return out;
  }

 private:
  // Backtracking over region r onwards: assign each region a distinct unused body inside it.
  bool Match(const sim::Simulation& sim, size_t r, std::vector<bool>& used) const {
    if (r == regions_.size()) return true;
    for (size_t b = 0; b < bodies_.size(); ++b) {
      if (used[b] || !InsideBoxSite(sim.m(), sim.d(), bodies_[b], regions_[r])) continue;
      used[b] = true;
      if (Match(sim, r + 1, used)) return true;
      used[b] = false;
    }
    return false;
  }
  std::vector<int> bodies_;
  std::vector<int> regions_;
};

// ---- not_grasped ----
class NotGrasped : public Predicate {
 public:
  explicit NotGrasped(const BoundArgs& args) : body_(args.Body("body")) {
    const char* kFingers[2] = {"panda_left_finger", "panda_right_finger"};
    for (int i = 0; i < 2; ++i) {
      fingers_[i] = args.model().FindId(mjOBJ_BODY, kFingers[i]);
      if (fingers_[i] < 0) {
        args.Fail("body", fmt::format("not_grasped needs the gripper's finger bodies "
                                      "panda_left_finger and panda_right_finger; the scene has "
                                      "no body '{}'",
                                      kFingers[i]));
      }
    }
  }
  bool Holds(const sim::Simulation& sim) const override {
    return !TouchesBoth(sim.m(), sim.d(), body_, fingers_[0], fingers_[1]);
  }
  std::string Explain(const sim::Simulation& sim) const override {
    return fmt::format("{} {} both fingers: not grasped {}", BodyName(sim.model(), body_),
                       Holds(sim) ? "does not touch" : "touches", Holds(sim) ? "true" : "false");
  }

 private:
  int body_;
  int fingers_[2] = {-1, -1};
};

// ---- resting ----
class Resting : public Predicate {
 public:
  explicit Resting(const BoundArgs& args)
      : body_(args.Body("body")), max_speed_(args.Number("max_speed")) {
    if (max_speed_ <= 0) args.Fail("max_speed", "max_speed must be > 0 (m/s)");
  }
  double Speed(const sim::Simulation& sim) const {
    mjtNum velocity[6];
    mj_objectVelocity(sim.m(), sim.d(), mjOBJ_BODY, body_, velocity, 0);
    return std::sqrt(velocity[3] * velocity[3] + velocity[4] * velocity[4] +
                     velocity[5] * velocity[5]);
  }
  bool Holds(const sim::Simulation& sim) const override { return Speed(sim) < max_speed_; }
  std::string Explain(const sim::Simulation& sim) const override {
    return fmt::format("{} speed {:.4f} m/s < {}: {}", BodyName(sim.model(), body_), Speed(sim),
                       max_speed_, Holds(sim) ? "true" : "false");
  }

 private:
  int body_;
  double max_speed_;
};

// The built-in predicates: adding one is one entry here (and its test case in
// tests/task/predicate_test.cc, which fails for any registered predicate without one).
std::vector<PredicateInfo> BuiltinPredicates() {
  using T = ArgType;
  return {
      {"joint_above",
       "a slide or hinge joint's position is above value",
       {{"joint", T::kString, true, 0, "joint name"}, {"value", T::kNumber, true, 0, "threshold"}},
       [](const BoundArgs& a) { return std::make_unique<JointComparison>(a, true); }},
      {"joint_below",
       "a slide or hinge joint's position is below value",
       {{"joint", T::kString, true, 0, "joint name"}, {"value", T::kNumber, true, 0, "threshold"}},
       [](const BoundArgs& a) { return std::make_unique<JointComparison>(a, false); }},
      {"inside_region",
       "the body's frame origin lies inside a box site (in the site's frame; sites move with "
       "their bodies)",
       {{"body", T::kString, true, 0, "body name"},
        {"region", T::kString, true, 0, "box site name"}},
       [](const BoundArgs& a) {
         return std::make_unique<InsideRegion>(std::vector<int>{a.Body("body")},
                                               a.Region("region"));
       }},
      {"all_inside_region",
       "every listed body lies inside the box site",
       {{"bodies", T::kStringList, true, 0, "body names"},
        {"region", T::kString, true, 0, "box site name"}},
       [](const BoundArgs& a) {
         return std::make_unique<InsideRegion>(a.Bodies("bodies"), a.Region("region"));
       }},
      {"one_in_each_region",
       "each listed region holds a different one of the listed bodies (any assignment)",
       {{"bodies", T::kStringList, true, 0, "body names"},
        {"regions", T::kStringList, true, 0, "box site names"}},
       [](const BoundArgs& a) -> std::unique_ptr<Predicate> {
         std::vector<int> bodies = a.Bodies("bodies");
         std::vector<int> regions = a.Regions("regions");
         if (regions.size() > bodies.size()) {
           a.Fail("regions", fmt::format("{} regions need at least as many bodies (got {})",
                                         regions.size(), bodies.size()));
         }
         return std::make_unique<OneInEachRegion>(std::move(bodies), std::move(regions));
       }},
      {"not_grasped",
       "the body is not in contact with both finger bodies (panda_left_finger, "
       "panda_right_finger)",
       {{"body", T::kString, true, 0, "body name"}},
       [](const BoundArgs& a) { return std::make_unique<NotGrasped>(a); }},
      {"resting",
       "the body's linear speed is below max_speed",
       {{"body", T::kString, true, 0, "body name"},
        {"max_speed", T::kNumber, false, 0.05, "m/s, default 0.05"}},
       [](const BoundArgs& a) { return std::make_unique<Resting>(a); }},
  };
}

}  // namespace

bool InsideBoxSite(const mjModel* m, const mjData* d, int body, int site) {
  Eigen::Vector3d p = LocalPosition(m, d, body, site);
  const double* size = m->site_size + 3 * site;
  return std::abs(p.x()) <= size[0] && std::abs(p.y()) <= size[1] && std::abs(p.z()) <= size[2];
}

bool TouchesBoth(const mjModel* m, const mjData* d, int body, int finger_a, int finger_b) {
  bool touches_a = false, touches_b = false;
  for (int i = 0; i < d->ncon; ++i) {
    int b1 = m->geom_bodyid[d->contact[i].geom1];
    int b2 = m->geom_bodyid[d->contact[i].geom2];
    int other = b1 == body ? b2 : (b2 == body ? b1 : -1);
    if (other < 0) continue;
    touches_a = touches_a || IsInSubtree(m, other, finger_a);
    touches_b = touches_b || IsInSubtree(m, other, finger_b);
  }
  return touches_a && touches_b;
}

BindContext::BindContext(const sim::Model& model, std::filesystem::path file, Fields fields,
                         std::string variation)
    : model_(model),
      file_(std::move(file)),
      fields_(std::move(fields)),
      variation_(std::move(variation)) {}

void BindContext::Fail(const SourceMark& mark, const std::string& path,
                       const std::string& problem) const {
  throw TaskSpecError(file_, mark.line, mark.column, path,
                      variation_.empty() ? problem
                                         : fmt::format("{} [variation '{}']", problem, variation_));
}

std::string BindContext::Resolve(const LocatedString& s) const {
  std::string missing;
  auto text = TrySubstitute(s.value, fields_, &missing);
  if (!text) {
    Fail(s.mark, s.path,
         fmt::format("template field {{{}}} in \"{}\" is not bound; bind `{}: ...`", missing,
                     s.value, missing));
  }
  return *text;
}

int BindContext::Id(mjtObj type, const LocatedString& s) const {
  std::string name = Resolve(s);
  int id = model_.FindId(type, name);
  if (id >= 0) return id;
  std::vector<std::string> names;
  for (int i = 0; i < CountOf(model_.get(), type); ++i) {
    std::string n = model_.Name(type, i);
    if (!n.empty()) names.push_back(n);
  }
  std::string hint = ClosestMatch(name, names);
  std::string from = name == s.value ? "" : fmt::format(" (from \"{}\")", s.value);
  Fail(s.mark, s.path,
       fmt::format("unknown {} '{}'{} in scene {}{}; its {}s: {}", ObjName(type), name, from,
                   model_.source(), hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint),
                   ObjName(type), JoinNames(names)));
}

int BindContext::BoxSite(const LocatedString& s) const {
  int site = Site(s);
  if (model_.get()->site_type[site] != mjGEOM_BOX) {
    Fail(s.mark, s.path,
         fmt::format("site '{}' is not a box; a region must be a box site (type=\"box\")",
                     model_.Name(mjOBJ_SITE, site)));
  }
  return site;
}

int BindContext::ScalarJoint(const LocatedString& s) const {
  int joint = Joint(s);
  int type = model_.get()->jnt_type[joint];
  if (type != mjJNT_SLIDE && type != mjJNT_HINGE) {
    Fail(s.mark, s.path,
         fmt::format("joint '{}' is a free or ball joint; only slide and hinge joints have one "
                     "position value",
                     model_.Name(mjOBJ_JOINT, joint)));
  }
  return joint;
}

const PredicateSpec::Arg& BoundArgs::Arg(const std::string& name, ArgType type) const {
  auto it = spec_.args.find(name);
  if (it == spec_.args.end() || it->second.type != type) {
    throw std::logic_error(fmt::format("predicate {} reads undeclared argument '{}' as {}",
                                       spec_.name, name, ArgTypeName(type)));
  }
  return it->second;
}

double BoundArgs::Number(const std::string& name) const {
  return Arg(name, ArgType::kNumber).number;
}

int BoundArgs::ScalarJoint(const std::string& name) const {
  return context_.ScalarJoint(Arg(name, ArgType::kString).text);
}

int BoundArgs::Body(const std::string& name) const {
  return context_.Body(Arg(name, ArgType::kString).text);
}

int BoundArgs::Region(const std::string& name) const {
  return context_.BoxSite(Arg(name, ArgType::kString).text);
}

std::vector<int> BoundArgs::Bodies(const std::string& name) const {
  std::vector<int> ids;
  for (const LocatedString& s : Arg(name, ArgType::kStringList).list) {
    int id = context_.Body(s);
    if (std::count(ids.begin(), ids.end(), id)) {
      context_.Fail(s.mark, s.path,
                    fmt::format("body '{}' is listed twice", context_.model().Name(mjOBJ_BODY, id)));
    }
    ids.push_back(id);
  }
  return ids;
}

std::vector<int> BoundArgs::Regions(const std::string& name) const {
  std::vector<int> ids;
  for (const LocatedString& s : Arg(name, ArgType::kStringList).list) {
    int id = context_.BoxSite(s);
    if (std::count(ids.begin(), ids.end(), id)) {
      context_.Fail(s.mark, s.path,
                    fmt::format("region '{}' is listed twice", context_.model().Name(mjOBJ_SITE, id)));
    }
    ids.push_back(id);
  }
  return ids;
}

void BoundArgs::Fail(const std::string& name, const std::string& problem) const {
  auto it = spec_.args.find(name);
  if (it == spec_.args.end()) context_.Fail(spec_.mark, spec_.path, problem);
  context_.Fail(it->second.mark, it->second.path, problem);
}

PredicateRegistry::PredicateRegistry() : entries_(BuiltinPredicates()) {}

const PredicateRegistry& PredicateRegistry::Instance() {
  static const PredicateRegistry registry;
  return registry;
}

const PredicateInfo* PredicateRegistry::Find(const std::string& name) const {
  for (const PredicateInfo& info : entries_) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

std::vector<std::string> PredicateRegistry::Names() const {
  std::vector<std::string> names;
  for (const PredicateInfo& info : entries_) names.push_back(info.name);
  return names;
}

PredicateSpec ParsePredicate(const YamlReader& reader, const YAML::Node& node,
                             const std::string& path) {
  YamlMap map(reader, node, path, {});
  PredicateSpec spec;
  spec.mark = map.mark();
  spec.path = path;
  LocatedString name = reader.String(map.Required("predicate"), map.Path("predicate"));
  const PredicateRegistry& registry = PredicateRegistry::Instance();
  const PredicateInfo* info = registry.Find(name.value);
  if (!info) {
    std::string hint = ClosestMatch(name.value, registry.Names());
    reader.Fail(name.mark, name.path,
                fmt::format("unknown predicate '{}'{}; registered predicates: {}", name.value,
                            hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                            JoinNames(registry.Names())));
  }
  spec.name = info->name;
  std::vector<std::string> allowed{"predicate"};
  for (const ArgSpec& arg : info->args) allowed.push_back(arg.name);
  for (const std::string& key : map.keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string hint = ClosestMatch(key, allowed);
    reader.Fail(map.KeyMark(key), map.Path(key),
                fmt::format("predicate {} has no argument '{}'{}; its keys: {}", info->name, key,
                            hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                            JoinNames(allowed)));
  }
  for (const ArgSpec& arg : info->args) {
    PredicateSpec::Arg value;
    value.type = arg.type;
    value.path = map.Path(arg.name);
    auto node_value = map.Find(arg.name);
    if (!node_value) {
      if (arg.required) {
        reader.Fail(map.mark(), value.path,
                    fmt::format("predicate {} needs '{}' ({}, {}); add `{}: ...`", info->name,
                                arg.name, ArgTypeName(arg.type), arg.doc, arg.name));
      }
      value.mark = map.mark();
      value.number = arg.default_number;
      spec.args.emplace(arg.name, std::move(value));
      continue;
    }
    value.mark = MarkOf(*node_value);
    switch (arg.type) {
      case ArgType::kString:
        value.text = reader.String(*node_value, value.path);
        break;
      case ArgType::kStringList:
        value.list = reader.StringList(*node_value, value.path);
        if (value.list.empty()) reader.Fail(*node_value, value.path, "the list cannot be empty");
        break;
      case ArgType::kNumber:
        value.number = reader.Number(*node_value, value.path);
        break;
    }
    spec.args.emplace(arg.name, std::move(value));
  }
  return spec;
}

std::unique_ptr<Predicate> BindPredicate(const PredicateSpec& spec, const BindContext& context) {
  const PredicateInfo* info = PredicateRegistry::Instance().Find(spec.name);
  if (!info) throw std::logic_error("unregistered predicate " + spec.name);
  return info->factory(BoundArgs(spec, context));
}

std::unique_ptr<Predicate> MakePredicate(const std::string& yaml, const sim::Model& model,
                                         const Fields& fields) {
  const std::filesystem::path label = "<predicate>";
  YAML::Node root = ParseYamlText(yaml, label);
  YamlReader reader(label);
  PredicateSpec spec = ParsePredicate(reader, root, "predicate");
  BindContext context(model, label, fields, "");
  return BindPredicate(spec, context);
}

}  // namespace decobench::task
