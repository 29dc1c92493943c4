#include <decobench/learn/model.h>
#include <decobench/policy/instruction_tokens.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace decobench::learn {
namespace {

using nlohmann::json;

json Vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json Quat(const Eigen::Quaterniond& q) { return json::array({q.x(), q.y(), q.z(), q.w()}); }

json MatcherJson(const std::optional<SegmentMatcher>& m) {
  if (!m) return nullptr;
  return {{"mean", Vec(m->mean)},
          {"stddev", Vec(m->stddev)},
          {"training_geom", m->training_geom},
          {"hit_rate", m->hit_rate},
          {"max_distance", m->max_distance}};
}

// Exemplars as compact rows: key (3), offset (3), rotation x y z w (4).
json ExemplarsJson(const std::vector<Exemplar>& exemplars) {
  json rows = json::array();
  for (const Exemplar& e : exemplars) {
    rows.push_back({e.key.x(), e.key.y(), e.key.z(), e.offset.x(), e.offset.y(), e.offset.z(),
                    e.rotation.x(), e.rotation.y(), e.rotation.z(), e.rotation.w()});
  }
  return rows;
}

json TargetJson(const PoseTarget& t) {
  return {{"position",
           {{"mode", PositionModeName(t.position_mode)},
            {"offset", Vec(t.offset)},
            {"reference", MatcherJson(t.position_reference)},
            {"yaw_center", t.position_yaw_center},
            {"error_m", t.position_error},
            {"fixed_height", t.fixed_height ? json(*t.fixed_height) : json(nullptr)}}},
          {"rotation",
           {{"mode", RotationModeName(t.rotation_mode)},
            {"quaternion_xyzw", Quat(t.rotation)},
            {"reference", MatcherJson(t.rotation_reference)},
            {"yaw_center", t.rotation_yaw_center},
            {"world_mean_xyzw", Quat(t.world_mean)},
            {"error_rad", t.rotation_error}}},
          {"predictor", PredictorName(t.predictor)},
          {"exemplars", ExemplarsJson(t.exemplars)},
          {"key_mean", Vec(t.key_mean)},
          {"linear", t.has_linear ? Vec(Eigen::Map<const Eigen::Matrix<double, 24, 1>>(
                                        Eigen::Matrix<double, 4, 6>(t.linear.transpose()).data()))
                                  : json(nullptr)}};
}

// Positions, offsets and errors of a model are within this many metres of the robot: the
// workspace is about a metre across.
constexpr double kMaxOffset = 5.0;
constexpr double kTwoPi = 2 * M_PI;
// No number of a model is practically larger (features are normalised, lengths in metres).
constexpr double kMaxMagnitude = 1e6;

// Reads fields of a JSON object, naming the file and the path of every missing or wrong field.
class Reader {
 public:
  Reader(const std::string& label, std::string path, const json& j)
      : label_(label), path_(std::move(path)), j_(j) {
    if (!j_.is_object()) Fail("", "expected an object");
  }
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw ModelError(fmt::format("{}: {}{}{}: {}", label_, path_,
                                 path_.empty() || field.empty() ? "" : ".", field, what));
  }
  const json& Get(const std::string& field) const {
    auto it = j_.find(field);
    if (it == j_.end()) Fail(field, "missing");
    return *it;
  }
  Reader Child(const std::string& field) const { return Reader(label_, Sub(field), Get(field)); }
  std::string Sub(const std::string& field) const {
    return path_.empty() ? field : path_ + "." + field;
  }
  // A finite number in [lo, hi] (docs/learned_policy.md, "Model file ranges").
  double Number(const std::string& field, double lo = -kMaxMagnitude,
                double hi = kMaxMagnitude, const char* unit = "") const {
    const json& v = Get(field);
    if (!v.is_number()) Fail(field, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(field, "not finite");
    if (d < lo || d > hi) Fail(field, OutOfRange(d, lo, hi, unit));
    return d;
  }
  static std::string OutOfRange(double d, double lo, double hi, const char* unit) {
    return fmt::format("{} is outside the allowed range {} to {}{}{}", d, lo, hi,
                       *unit ? " " : "", unit);
  }
  int Int(const std::string& field) const {
    const json& v = Get(field);
    if (!v.is_number_integer()) Fail(field, "expected an integer");
    return v.get<int>();
  }
  bool Bool(const std::string& field) const {
    const json& v = Get(field);
    if (!v.is_boolean()) Fail(field, "expected true or false");
    return v.get<bool>();
  }
  std::string String(const std::string& field) const {
    const json& v = Get(field);
    if (!v.is_string()) Fail(field, "expected a string");
    return v.get<std::string>();
  }
  Eigen::VectorXd Vector(const std::string& field, int n, double lo = -kMaxMagnitude,
                         double hi = kMaxMagnitude, const char* unit = "") const {
    const json& v = Get(field);
    if (!v.is_array() || static_cast<int>(v.size()) != n) {
      Fail(field, fmt::format("expected an array of {} numbers", n));
    }
    Eigen::VectorXd out(n);
    for (int i = 0; i < n; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
        Fail(field, fmt::format("entry {} is not a finite number", i));
      }
      out[i] = v[i].get<double>();
      if (out[i] < lo || out[i] > hi) {
        Fail(field, fmt::format("entry {}: {}", i, OutOfRange(out[i], lo, hi, unit)));
      }
    }
    return out;
  }

  Eigen::Quaterniond Quaternion(const std::string& field) const {
    const Eigen::VectorXd v = Vector(field, 4);
    Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    if (std::abs(q.norm() - 1.0) > 1e-3) Fail(field, "not a unit quaternion (x y z w)");
    return q.normalized();
  }
  bool IsNull(const std::string& field) const { return Get(field).is_null(); }
  const json& raw() const { return j_; }
  const std::string& path() const { return path_; }
  const std::string& label() const { return label_; }

 private:
  const std::string& label_;
  std::string path_;
  const json& j_;
};

std::optional<SegmentMatcher> ReadMatcher(const Reader& r, const std::string& field) {
  if (r.IsNull(field)) return std::nullopt;
  const Reader m = r.Child(field);
  SegmentMatcher out;
  out.mean = m.Vector("mean", kFeatureDim);
  out.stddev = m.Vector("stddev", kFeatureDim);
  for (int i = 0; i < kFeatureDim; ++i) {
    if (out.stddev[i] <= 0) m.Fail("stddev", fmt::format("entry {} is not positive", i));
  }
  out.training_geom = m.Int("training_geom");
  out.hit_rate = m.Number("hit_rate", 0, 1);
  out.max_distance = m.Number("max_distance", 0, kMaxMagnitude);
  return out;
}

PositionMode ParsePositionMode(const Reader& r) {
  const std::string s = r.String("mode");
  for (PositionMode m : {PositionMode::kWorld, PositionMode::kTcp, PositionMode::kSegment,
                         PositionMode::kSegmentYaw}) {
    if (s == PositionModeName(m)) return m;
  }
  r.Fail("mode", fmt::format("unknown position mode '{}' (expected world, tcp, segment, "
                             "segment_yaw)",
                             s));
}

RotationMode ParseRotationMode(const Reader& r) {
  const std::string s = r.String("mode");
  for (RotationMode m : {RotationMode::kWorld, RotationMode::kTcp, RotationMode::kSegmentYaw}) {
    if (s == RotationModeName(m)) return m;
  }
  r.Fail("mode", fmt::format("unknown rotation mode '{}' (expected world, tcp, segment_yaw)", s));
}

PoseTarget ReadTarget(const Reader& r) {
  PoseTarget t;
  const Reader p = r.Child("position");
  t.position_mode = ParsePositionMode(p);
  t.offset = p.Vector("offset", 3, -kMaxOffset, kMaxOffset, "m");
  t.position_reference = ReadMatcher(p, "reference");
  const bool needs_p =
      t.position_mode == PositionMode::kSegment || t.position_mode == PositionMode::kSegmentYaw;
  if (needs_p != t.position_reference.has_value()) {
    p.Fail("reference",
           needs_p ? "missing: a segment mode needs a reference" : "must be null for this mode");
  }
  t.position_yaw_center = p.Number("yaw_center", -kTwoPi, kTwoPi, "rad");
  t.position_error = p.Number("error_m", 0, kMaxOffset, "m");
  if (!p.IsNull("fixed_height")) t.fixed_height = p.Number("fixed_height", -kMaxOffset, kMaxOffset, "m");
  const Reader q = r.Child("rotation");
  t.rotation_mode = ParseRotationMode(q);
  t.rotation = q.Quaternion("quaternion_xyzw");
  t.rotation_reference = ReadMatcher(q, "reference");
  const bool needs_q = t.rotation_mode == RotationMode::kSegmentYaw;
  if (needs_q != t.rotation_reference.has_value()) {
    q.Fail("reference",
           needs_q ? "missing: a segment mode needs a reference" : "must be null for this mode");
  }
  t.rotation_yaw_center = q.Number("yaw_center", -kTwoPi, kTwoPi, "rad");
  t.world_mean = q.Quaternion("world_mean_xyzw");
  t.rotation_error = q.Number("error_rad", 0, kTwoPi, "rad");
  const std::string predictor = r.String("predictor");
  bool known = false;
  for (Predictor p : {Predictor::kSingle, Predictor::kNearest, Predictor::kLinear}) {
    if (predictor == PredictorName(p)) t.predictor = p, known = true;
  }
  if (!known) {
    r.Fail("predictor",
           fmt::format("unknown predictor '{}' (expected single, nearest, linear)", predictor));
  }
  const json& rows = r.Get("exemplars");
  if (!rows.is_array()) r.Fail("exemplars", "expected an array of rows");
  for (size_t i = 0; i < rows.size(); ++i) {
    const json& row = rows[i];
    bool ok = row.is_array() && row.size() == 10;
    for (size_t k = 0; ok && k < 10; ++k) {
      ok = row[k].is_number() && std::isfinite(row[k].get<double>()) &&
           std::abs(row[k].get<double>()) <= kMaxOffset;
    }
    if (!ok) {
      r.Fail("exemplars", fmt::format("row {}: expected 10 finite numbers (key x y z, offset x y "
                                      "z, rotation x y z w), each within ±{} m",
                                      i, kMaxOffset));
    }
    Exemplar e;
    e.key = Eigen::Vector3d(row[0].get<double>(), row[1].get<double>(), row[2].get<double>());
    e.offset = Eigen::Vector3d(row[3].get<double>(), row[4].get<double>(), row[5].get<double>());
    e.rotation = Eigen::Quaterniond(row[9].get<double>(), row[6].get<double>(),
                                    row[7].get<double>(), row[8].get<double>());
    if (std::abs(e.rotation.norm() - 1.0) > 1e-3) {
      r.Fail("exemplars", fmt::format("row {}: rotation is not a unit quaternion", i));
    }
    e.rotation.normalize();
    t.exemplars.push_back(e);
  }
  t.key_mean = r.Vector("key_mean", 3, -kMaxOffset, kMaxOffset, "m");
  if (!r.IsNull("linear")) {
    const Eigen::VectorXd c = r.Vector("linear", 24);  // row-major 6 x 4
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 4; ++j) t.linear(i, j) = c[4 * i + j];
    }
    t.has_linear = true;
  }
  if (t.predictor == Predictor::kNearest && (t.exemplars.empty() || !t.KeyReference())) {
    r.Fail("predictor", "'nearest' needs exemplars and a segment reference");
  }
  if (t.predictor == Predictor::kLinear && (!t.has_linear || !t.KeyReference())) {
    r.Fail("predictor", "'linear' needs the linear coefficients and a segment reference");
  }
  return t;
}

std::string Normalize(const std::string& s) {
  std::string out;
  bool space = false;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

}  // namespace

const char* PositionModeName(PositionMode mode) {
  switch (mode) {
    case PositionMode::kWorld:
      return "world";
    case PositionMode::kTcp:
      return "tcp";
    case PositionMode::kSegment:
      return "segment";
    case PositionMode::kSegmentYaw:
      return "segment_yaw";
  }
  return "?";
}

const char* RotationModeName(RotationMode mode) {
  switch (mode) {
    case RotationMode::kWorld:
      return "world";
    case RotationMode::kTcp:
      return "tcp";
    case RotationMode::kSegmentYaw:
      return "segment_yaw";
  }
  return "?";
}

double SegmentMatcher::Distance(const Segment& segment) const {
  const FeatureVector z = (segment.Features() - mean).cwiseQuotient(stddev);
  return z.squaredNorm() / kFeatureDim;
}

int SegmentMatcher::Best(const std::vector<Segment>& segments, double* distance) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < segments.size(); ++i) {
    const double d = Distance(segments[i]);
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  if (distance) *distance = best_d;
  return best;
}

Eigen::Quaterniond YawRotation(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

double NearestEquivalent(double yaw, double period, double center) {
  double d = std::fmod(yaw - center, period);
  if (d > period / 2) d -= period;
  if (d < -period / 2) d += period;
  return center + d;
}

Eigen::Quaterniond Flipped(const Eigen::Quaterniond& q) {
  return q * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
}

double GripperAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min(a.angularDistance(b), Flipped(a).angularDistance(b));
}

const char* PredictorName(Predictor predictor) {
  switch (predictor) {
    case Predictor::kSingle:
      return "single";
    case Predictor::kNearest:
      return "nearest";
    case Predictor::kLinear:
      return "linear";
  }
  return "?";
}

const SegmentMatcher* PoseTarget::KeyReference() const {
  if (position_reference) return &*position_reference;
  if (rotation_reference) return &*rotation_reference;
  return nullptr;
}

std::vector<int> NearestExemplars(const PoseTarget& t, const std::vector<Segment>& segments,
                                  int k) {
  std::vector<int> out;
  const SegmentMatcher* key = t.KeyReference();
  if (t.exemplars.empty() || !key) return out;
  const int i = key->Best(segments);
  if (i < 0) return out;
  const Eigen::Vector3d& c = segments[i].centroid;
  std::vector<std::pair<double, int>> order;
  for (size_t e = 0; e < t.exemplars.size(); ++e) {
    order.emplace_back((t.exemplars[e].key - c).squaredNorm(), static_cast<int>(e));
  }
  const size_t n = std::min<size_t>(std::max(k, 0), order.size());
  std::partial_sort(order.begin(), order.begin() + n, order.end());
  for (size_t e = 0; e < n; ++e) out.push_back(order[e].second);
  return out;
}

std::optional<Pose> PredictPose(const PoseTarget& target, const std::vector<Segment>& segments,
                                const Pose& tcp, std::string* why, int exemplar) {
  if (exemplar == -1 && target.predictor == Predictor::kNearest) {
    const std::vector<int> nearest = NearestExemplars(target, segments, 1);
    if (!nearest.empty()) exemplar = nearest.front();
  }
  if (exemplar == -1 && target.predictor == Predictor::kLinear) exemplar = kLinearCandidate;
  PoseTarget t_copy;
  const PoseTarget* tp = &target;
  if (exemplar == kLinearCandidate && target.has_linear && target.KeyReference()) {
    const int i = target.KeyReference()->Best(segments);
    if (i >= 0) {
      Eigen::Vector4d x;
      x << segments[i].centroid - target.key_mean, 1.0;
      const Eigen::Matrix<double, 6, 1> v = target.linear * x;
      t_copy = target;
      t_copy.offset = v.head<3>();
      const Eigen::Vector3d w = v.tail<3>();
      t_copy.rotation =
          w.norm() < 1e-12
              ? target.rotation
              : (target.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())))
                    .normalized();
      tp = &t_copy;
    }
  }
  if (exemplar >= 0 && exemplar < static_cast<int>(target.exemplars.size())) {
    // Only the offset and rotation differ; the modes and references stay the target's.
    t_copy = target;
    t_copy.offset = target.exemplars[exemplar].offset;
    t_copy.rotation = target.exemplars[exemplar].rotation;
    tp = &t_copy;
  }
  const PoseTarget& t = *tp;
  auto find = [&](const SegmentMatcher& m, const char* what) -> const Segment* {
    const int i = m.Best(segments);
    if (i < 0) {
      if (why) *why = fmt::format("no segment in the observation for the {} reference", what);
      return nullptr;
    }
    return &segments[i];
  };
  Pose out;
  switch (t.position_mode) {
    case PositionMode::kWorld:
      out.position = t.offset;
      break;
    case PositionMode::kTcp:
      out.position = tcp.position + t.offset;
      break;
    case PositionMode::kSegment:
    case PositionMode::kSegmentYaw: {
      const Segment* s = find(*t.position_reference, "position");
      if (!s) return std::nullopt;
      if (t.position_mode == PositionMode::kSegment) {
        out.position = s->centroid + t.offset;
      } else {
        const double yaw = NearestEquivalent(s->yaw, s->yaw_period, t.position_yaw_center);
        out.position = s->centroid + YawRotation(yaw) * t.offset;
      }
      break;
    }
  }
  if (t.fixed_height) out.position.z() = *t.fixed_height;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  switch (t.rotation_mode) {
    case RotationMode::kWorld:
      q = t.rotation;
      break;
    case RotationMode::kTcp:
      q = tcp.orientation * t.rotation;
      break;
    case RotationMode::kSegmentYaw: {
      const Segment* s = find(*t.rotation_reference, "rotation");
      if (!s) return std::nullopt;
      const double yaw = NearestEquivalent(s->yaw, s->yaw_period, t.rotation_yaw_center);
      q = YawRotation(yaw) * t.rotation;
      break;
    }
  }
  q.normalize();
  if (Flipped(q).angularDistance(t.world_mean) < q.angularDistance(t.world_mean)) q = Flipped(q);
  out.orientation = q;
  return out;
}

std::string ModelToJson(const LearnedModel& model) {
  json skills = json::array();
  for (const SkillModel& s : model.skills) {
    json steps = json::array();
    for (const StepModel& st : s.steps) {
      steps.push_back({{"gripper_open", st.gripper_open},
                       {"ignore_collisions", st.ignore_collisions},
                       {"gripper_open_vote", st.gripper_open_vote},
                       {"ignore_collisions_vote", st.ignore_collisions_vote},
                       {"action", TargetJson(st.action)},
                       {"goal", TargetJson(st.goal)}});
    }
    skills.push_back({{"dataset", s.dataset},
                      {"variation", s.variation},
                      {"variation_name", s.variation_name},
                      {"instructions", s.instructions},
                      {"episodes", s.episodes},
                      {"dropped", s.dropped},
                      {"steps", steps}});
  }
  json names = json::array();
  for (const char* n : FeatureNames()) names.push_back(n);
  json j = {{"format", kModelFormat},
            {"version", model.version},
            {"created_by", model.created_by},
            {"feature_names", names},
            {"skills", skills}};
  return j.dump(1) + "\n";
}

void SaveModel(const LearnedModel& model, const std::filesystem::path& path) {
  const std::string text = ModelToJson(model);
  std::filesystem::path tmp = path;
  tmp += fmt::format(".{}.tmp", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", tmp.string()));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error(
        fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  }
}

LearnedModel ParseModel(const std::string& text, const std::string& label) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ModelError(fmt::format("{}: not JSON ({})", label, e.what()));
  }
  const Reader r(label, "", j);
  const std::string format = r.String("format");
  if (format != kModelFormat) {
    r.Fail("format", fmt::format("is '{}', expected '{}'", format, kModelFormat));
  }
  LearnedModel model;
  model.version = r.Int("version");
  if (model.version != kModelVersion) {
    r.Fail("version", fmt::format("is {}, this build reads version {} (retrain with `decobench "
                                  "train`)",
                                  model.version, kModelVersion));
  }
  model.created_by = r.String("created_by");
  const json& names = r.Get("feature_names");
  bool names_ok = names.is_array() && names.size() == kFeatureDim;
  for (int i = 0; names_ok && i < kFeatureDim; ++i) {
    names_ok = names[i].is_string() && names[i].get<std::string>() == FeatureNames()[i];
  }
  if (!names_ok) r.Fail("feature_names", "do not match this build's features");
  const json& skills = r.Get("skills");
  if (!skills.is_array() || skills.empty()) r.Fail("skills", "expected a non-empty array");
  for (size_t i = 0; i < skills.size(); ++i) {
    const Reader s(label, fmt::format("skills[{}]", i), skills[i]);
    SkillModel skill;
    skill.dataset = s.String("dataset");
    skill.variation = s.Int("variation");
    skill.variation_name = s.String("variation_name");
    const json& ins = s.Get("instructions");
    if (!ins.is_array() || ins.empty()) s.Fail("instructions", "expected a non-empty array");
    for (const json& t : ins) {
      if (!t.is_string()) s.Fail("instructions", "expected strings");
      skill.instructions.push_back(t.get<std::string>());
    }
    skill.episodes = s.Int("episodes");
    skill.dropped = s.Int("dropped");
    const json& steps = s.Get("steps");
    if (!steps.is_array() || steps.empty()) s.Fail("steps", "expected a non-empty array");
    for (size_t k = 0; k < steps.size(); ++k) {
      const Reader st(label, fmt::format("skills[{}].steps[{}]", i, k), steps[k]);
      StepModel step;
      step.gripper_open = st.Bool("gripper_open");
      step.ignore_collisions = st.Bool("ignore_collisions");
      step.gripper_open_vote = st.Number("gripper_open_vote", 0, 1);
      step.ignore_collisions_vote = st.Number("ignore_collisions_vote", 0, 1);
      step.action = ReadTarget(st.Child("action"));
      step.goal = ReadTarget(st.Child("goal"));
      skill.steps.push_back(std::move(step));
    }
    model.skills.push_back(std::move(skill));
  }
  return model;
}

LearnedModel LoadModel(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(fmt::format("{}: cannot open the model file", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseModel(buffer.str(), path.string());
}

namespace {

double Cosine(const std::vector<std::pair<int, double>>& v,
              const std::vector<std::pair<int, double>>& u) {
  double dot = 0.0;
  size_t a = 0, b = 0;
  while (a < v.size() && b < u.size()) {
    if (v[a].first == u[b].first) {
      dot += v[a++].second * u[b++].second;
    } else if (v[a].first < u[b].first) {
      ++a;
    } else {
      ++b;
    }
  }
  return dot;
}

bool Contains(const std::vector<std::string>& sorted, const std::string& w) {
  return std::binary_search(sorted.begin(), sorted.end(), w);
}

}  // namespace

void InstructionIndex::TfIdf::Fit(const std::vector<std::vector<std::string>>& docs) {
  std::map<std::string, int> df;
  for (const auto& d : docs) {
    std::vector<std::string> uniq = d;
    std::sort(uniq.begin(), uniq.end());
    uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
    for (const std::string& w : uniq) ++df[w];
  }
  vocabulary.clear();
  idf.clear();
  for (const auto& [w, n] : df) {
    vocabulary.push_back(w);
    idf.push_back(std::log((1.0 + docs.size()) / (1.0 + n)) + 1.0);
  }
}

std::vector<std::pair<int, double>> InstructionIndex::TfIdf::Vector(
    const std::vector<std::string>& tokens) const {
  std::map<int, double> tf;
  for (const std::string& w : tokens) {
    auto it = std::lower_bound(vocabulary.begin(), vocabulary.end(), w);
    if (it == vocabulary.end() || *it != w) continue;
    const int i = static_cast<int>(it - vocabulary.begin());
    tf[i] += idf[i];
  }
  double norm = 0.0;
  for (const auto& [i, v] : tf) norm += v * v;
  norm = std::sqrt(norm);
  std::vector<std::pair<int, double>> out;
  for (const auto& [i, v] : tf) out.emplace_back(i, v / norm);
  return out;
}

std::vector<std::string> InstructionIndex::Strip(const std::vector<std::string>& tokens) const {
  std::vector<std::string> out;
  for (const std::string& w : tokens) {
    if (!Contains(variation_words_, w)) out.push_back(w);
  }
  return out;
}

InstructionIndex::InstructionIndex(const LearnedModel& model) {
  // Variation words: the words of the variation labels of the datasets with several
  // variations ("top", "strawberry", "jello"; labels of the training set).
  std::map<std::string, int> variations_of;
  for (const SkillModel& skill : model.skills) ++variations_of[skill.dataset];
  skill_specific_.assign(model.skills.size(), {});
  skill_dataset_.clear();
  std::set<std::string> all_specific;
  for (size_t k = 0; k < model.skills.size(); ++k) {
    const SkillModel& skill = model.skills[k];
    skill_dataset_.push_back(skill.dataset);
    if (variations_of[skill.dataset] < 2) continue;
    std::string name = skill.variation_name;
    std::replace(name.begin(), name.end(), '_', ' ');
    for (const std::string& w : policy::InstructionTokens(name)) {
      skill_specific_[k].push_back(w);
      all_specific.insert(w);
    }
    std::sort(skill_specific_[k].begin(), skill_specific_[k].end());
  }
  variation_words_.assign(all_specific.begin(), all_specific.end());

  std::vector<std::vector<std::string>> docs;
  for (size_t s = 0; s < model.skills.size(); ++s) {
    for (const std::string& text : model.skills[s].instructions) {
      texts_.push_back(text);
      skills_.push_back(static_cast<int>(s));
      docs.push_back(policy::InstructionTokens(text));
    }
  }
  full_.Fit(docs);
  for (const auto& d : docs) vectors_.push_back(full_.Vector(d));
  std::vector<std::vector<std::string>> stripped;
  for (const auto& d : docs) stripped.push_back(Strip(d));
  stripped_.Fit(stripped);
  for (const auto& d : stripped) stripped_vectors_.push_back(stripped_.Vector(d));
  // A label word another variation's instructions use too ("top" in "put it on top of the chest"
  // of the middle drawer's) does not name this variation for sure.
  label_ambiguous_.assign(model.skills.size(), false);
  for (size_t k = 0; k < model.skills.size(); ++k) {
    for (size_t i = 0; i < docs.size(); ++i) {
      const int other = skills_[i];
      if (other == static_cast<int>(k) || skill_dataset_[other] != skill_dataset_[k]) continue;
      for (const std::string& w : skill_specific_[k]) {
        if (std::find(docs[i].begin(), docs[i].end(), w) != docs[i].end()) {
          label_ambiguous_[k] = true;
        }
      }
    }
  }
}

InstructionIndex::Match InstructionIndex::Find(const std::string& instruction) const {
  Match m;
  const std::string norm = Normalize(instruction);
  for (size_t i = 0; i < texts_.size(); ++i) {
    if (Normalize(texts_[i]) == norm) {
      m.skill = skills_[i];
      m.score = 1.0;
      m.exact = true;
      m.nearest = texts_[i];
      return m;
    }
  }
  const std::vector<std::string> tokens = policy::InstructionTokens(instruction);
  // 1. What to do: the dataset of the most similar training instruction, variation words left
  //    out (falls back to the full words when the stripped instruction shares none).
  const auto sv = stripped_.Vector(Strip(tokens));
  const auto v = full_.Vector(tokens);
  std::string dataset;
  double best = 0.0;
  for (size_t i = 0; i < texts_.size(); ++i) {
    const double c = Cosine(sv, stripped_vectors_[i]);
    if (c > best + 1e-12) best = c, dataset = skill_dataset_[skills_[i]];
  }
  if (dataset.empty()) {
    for (size_t i = 0; i < texts_.size(); ++i) {
      const double c = Cosine(v, vectors_[i]);
      if (c > best + 1e-12) best = c, dataset = skill_dataset_[skills_[i]];
    }
  }
  if (dataset.empty()) return m;  // no word in common with any training instruction
  // 2. Which variation: those whose label words the instruction names (all of them); among
  //    several (or none), the nearest training instruction (full words) decides.
  std::set<int> named;
  for (size_t s = 0; s < skill_dataset_.size(); ++s) {
    if (skill_dataset_[s] != dataset || skill_specific_[s].empty()) continue;
    bool all = true;
    for (const std::string& w : skill_specific_[s]) {
      all = all && std::find(tokens.begin(), tokens.end(), w) != tokens.end();
    }
    if (all) named.insert(static_cast<int>(s));
  }
  // Of several named variations, those named by words used only for them win.
  std::set<int> sure;
  for (int s : named) {
    if (!label_ambiguous_[s]) sure.insert(s);
  }
  if (!sure.empty()) named = sure;
  m.score = 0.0;
  for (size_t i = 0; i < texts_.size(); ++i) {
    if (skill_dataset_[skills_[i]] != dataset) continue;
    if (!named.empty() && !named.count(skills_[i])) continue;
    const double c = Cosine(v, vectors_[i]);
    if (m.skill < 0 || c > m.score + 1e-12) {
      m.score = c;
      m.skill = skills_[i];
      m.nearest = texts_[i];
    }
  }
  return m;
}

}  // namespace decobench::learn
