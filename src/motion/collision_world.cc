#include <decobench/motion/collision_world.h>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fmt/format.h>
#include <octomap/octomap.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace decobench::motion {
namespace {

// A collision object whose world AABB is set exactly by us (FCL's computeAABB() bounds rotated
// shapes by a cube around their bounding sphere, which is loose for boxes and capsules).
class GeomObject : public fcl::CollisionObjectd {
 public:
  using fcl::CollisionObjectd::CollisionObjectd;
  void SetAabb(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    aabb.min_ = lo;
    aabb.max_ = hi;
  }
};

// One MuJoCo geom as FCL sees it.
struct Geom {
  int geom_id = -1;
  int body_id = -1;
  int type = -1;         // mjtGeom
  Eigen::Vector3d size;  // MuJoCo half sizes, unpadded
  // Inflation of `padded` (m): the padding for robot geoms, padding minus the attached-contact
  // tolerance for scene geoms (used once attached); may be negative (shrunk).
  double padding = 0.0;
  std::unique_ptr<GeomObject> object;  // exact geometry
  std::unique_ptr<GeomObject> padded;  // inflated/shrunk copy; null when padding == 0
  // Pose relative to the hand while attached.
  Eigen::Matrix3d rel_rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rel_pos = Eigen::Vector3d::Zero();
  // Object used against the scene and the point cloud.
  GeomObject* scene_object() const { return padded ? padded.get() : object.get(); }
};

bool IsPlane(int type) { return type == mjGEOM_PLANE; }

// Smallest dimension that padding changes (radius or smallest half-size).
double SmallestPaddedSize(int type, const Eigen::Vector3d& s) {
  switch (type) {
    case mjGEOM_SPHERE:
    case mjGEOM_CAPSULE:
    case mjGEOM_CYLINDER:
      return s[0];
    default:
      return s.minCoeff();
  }
}

std::shared_ptr<fcl::CollisionGeometryd> MakeShape(int type, const Eigen::Vector3d& s, double pad) {
  switch (type) {
    case mjGEOM_SPHERE:
      return std::make_shared<fcl::Sphered>(s[0] + pad);
    case mjGEOM_CAPSULE:
      return std::make_shared<fcl::Capsuled>(s[0] + pad, 2.0 * s[1]);
    case mjGEOM_CYLINDER:
      return std::make_shared<fcl::Cylinderd>(s[0] + pad, 2.0 * (s[1] + pad));
    case mjGEOM_BOX:
      return std::make_shared<fcl::Boxd>(2.0 * (s.array() + pad).matrix());
    case mjGEOM_ELLIPSOID:
      return std::make_shared<fcl::Ellipsoidd>((s.array() + pad).matrix());
    case mjGEOM_PLANE:
      // The solid side of a MuJoCo plane is z <= 0 in the geom frame.
      return std::make_shared<fcl::Halfspaced>(Eigen::Vector3d::UnitZ(), pad);
    default:
      return nullptr;
  }
}

// Half extents of the world AABB of a primitive with rotation `r`.
Eigen::Vector3d AabbHalfExtents(int type, const Eigen::Vector3d& s, double pad,
                                const Eigen::Matrix3d& r) {
  switch (type) {
    case mjGEOM_SPHERE:
      return Eigen::Vector3d::Constant(s[0] + pad);
    case mjGEOM_CAPSULE:
      return (r.col(2).cwiseAbs() * s[1]).array() + (s[0] + pad);
    case mjGEOM_CYLINDER: {
      Eigen::Vector3d axis = r.col(2);
      Eigen::Vector3d radial =
          (Eigen::Vector3d::Ones() - axis.cwiseProduct(axis)).cwiseMax(0.0).cwiseSqrt();
      return axis.cwiseAbs() * (s[1] + pad) + radial * (s[0] + pad);
    }
    case mjGEOM_BOX:
      return r.cwiseAbs() * (s.array() + pad).matrix();
    case mjGEOM_ELLIPSOID: {
      Eigen::Matrix3d scaled = r * (s.array() + pad).matrix().asDiagonal();
      return scaled.rowwise().norm();
    }
    default:
      return Eigen::Vector3d::Constant(std::numeric_limits<double>::max() / 4);
  }
}

void SetPose(GeomObject* object, int type, const Eigen::Vector3d& size, double pad,
             const Eigen::Matrix3d& rot, const Eigen::Vector3d& pos) {
  object->setTransform(rot, pos);
  if (IsPlane(type)) {
    object->computeAABB();
    return;
  }
  Eigen::Vector3d half = AabbHalfExtents(type, size, pad, rot);
  object->SetAabb(pos - half, pos + half);
}

bool AabbOverlap(const fcl::AABBd& a, const fcl::AABBd& b) { return a.overlap(b); }

// True when the AABB `box` reaches the solid side (n.x <= d) of a halfspace.
bool AabbTouchesHalfspace(const fcl::AABBd& box, const Eigen::Vector3d& n, double d) {
  Eigen::Vector3d center = 0.5 * (box.min_ + box.max_);
  Eigen::Vector3d half = 0.5 * (box.max_ - box.min_);
  return n.dot(center) - n.cwiseAbs().dot(half) <= d;
}

bool Narrowphase(const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b) {
  static thread_local fcl::CollisionRequestd request = [] {
    fcl::CollisionRequestd r;
    r.num_max_contacts = 1;
    r.enable_contact = false;
    r.gjk_solver_type = fcl::GST_INDEP;
    return r;
  }();
  fcl::CollisionResultd result;
  return fcl::collide(a, b, request, result) > 0;
}

struct BroadphaseQuery {
  const fcl::CollisionObjectd* query = nullptr;
  const fcl::CollisionObjectd* hit = nullptr;
};

// Narrowphase for one broadphase candidate pair; stops the traversal on the first hit.
bool BroadphaseCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* query = static_cast<BroadphaseQuery*>(data);
  if (!AabbOverlap(o1->getAABB(), o2->getAABB())) return false;
  if (Narrowphase(o1, o2)) {
    query->hit = o1 == query->query ? o2 : o1;
    return true;
  }
  return false;
}

}  // namespace

std::string CollisionReport::Describe() const {
  const char* what = "";
  switch (kind) {
    case Kind::kNone:
      return "collision-free";
    case Kind::kRobotScene:
      what = "robot-scene";
      break;
    case Kind::kSelf:
      what = "self";
      break;
    case Kind::kAttachedScene:
      what = "attached-scene";
      break;
    case Kind::kAttachedRobot:
      what = "attached-robot";
      break;
    case Kind::kPointCloud:
      what = "point-cloud";
      break;
  }
  return fmt::format("{} collision: {} ({}) vs {} ({})", what, geom_a_name, body_a_name,
                     geom_b_name, body_b_name);
}

struct CollisionWorld::Impl {
  const mjModel* m = nullptr;
  mjData* d = nullptr;
  CollisionWorldOptions options;
  int root_body = -1;
  int hand_body = -1;
  std::vector<int> arm_qpos_adr;
  std::vector<int> arm_joint_ids;
  std::vector<int> finger_qpos_adr;
  std::vector<mjtNum> synced_qpos;

  // All geoms by geom id (null for skipped ones).
  std::vector<std::unique_ptr<Geom>> geoms;
  // Robot geoms not on the root body, hand subtree first (most likely to hit the scene).
  std::vector<Geom*> moving_robot;
  // All robot geoms (for self-collision, updated every check except the static root's).
  std::vector<Geom*> robot;
  // Self-collision pairs (indices into `robot`).
  std::vector<std::pair<int, int>> self_pairs;
  // Scene geoms in the broadphase (non-plane, not attached) and scene planes.
  fcl::DynamicAABBTreeCollisionManagerd scene_manager;
  std::vector<Geom*> scene_planes;
  // Attached geoms and the robot geoms they are checked against.
  std::vector<Geom*> attached;
  std::vector<Geom*> attach_robot_targets;
  std::vector<bool> in_hand_subtree;  // by body id

  // Per arm joint: robot geoms it moves, whether it moves the hand, which arm joints lie distal
  // to it, and the configuration-independent sweep radii (see SweepRadii()).
  std::vector<std::vector<Geom*>> distal_geoms;
  std::vector<bool> moves_hand;
  std::vector<std::vector<int>> distal_joints;
  JointVector sweep_radii = JointVector::Zero();

  // Point cloud.
  std::shared_ptr<fcl::OcTreed> octree;
  std::unique_ptr<fcl::CollisionObjectd> octree_object;
  fcl::AABBd cloud_box;

  ~Impl() {
    if (d) mj_deleteData(d);
  }

  bool InRobot(int body) const {
    for (int b = body; b > 0; b = m->body_parentid[b]) {
      if (b == root_body) return true;
    }
    return false;
  }

  bool InSubtree(int body, int root) const {
    for (int b = body; b >= 0; b = m->body_parentid[b]) {
      if (b == root) return true;
      if (b == 0) break;
    }
    return false;
  }

  int Depth(int body) const {
    int depth = 0;
    for (int b = body; b > 0; b = m->body_parentid[b]) ++depth;
    return depth;
  }

  int TreeDistance(int a, int b) const {
    int da = Depth(a), db = Depth(b), distance = 0;
    while (da > db) a = m->body_parentid[a], --da, ++distance;
    while (db > da) b = m->body_parentid[b], --db, ++distance;
    while (a != b) a = m->body_parentid[a], b = m->body_parentid[b], distance += 2;
    return distance;
  }

  Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> GeomRot(int g) const {
    return Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
  }
  Eigen::Map<const Eigen::Vector3d> GeomPos(int g) const {
    return Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
  }
  Eigen::Matrix3d BodyRot(int b) const {
    return Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
  }
  Eigen::Vector3d BodyPos(int b) const {
    return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * b);
  }

  // Moves `geom` to its pose in the scratch data.
  void UpdateFromData(Geom* geom) const {
    Eigen::Matrix3d rot = GeomRot(geom->geom_id);
    Eigen::Vector3d pos = GeomPos(geom->geom_id);
    SetPose(geom->object.get(), geom->type, geom->size, 0.0, rot, pos);
    if (geom->padded) SetPose(geom->padded.get(), geom->type, geom->size, geom->padding, rot, pos);
  }

  // Moves an attached geom with the hand.
  void UpdateAttached(Geom* geom, const Eigen::Matrix3d& hand_rot,
                      const Eigen::Vector3d& hand_pos) const {
    Eigen::Matrix3d rot = hand_rot * geom->rel_rot;
    Eigen::Vector3d pos = hand_pos + hand_rot * geom->rel_pos;
    SetPose(geom->object.get(), geom->type, geom->size, 0.0, rot, pos);
    if (geom->padded) SetPose(geom->padded.get(), geom->type, geom->size, geom->padding, rot, pos);
  }

  void Kinematics(const JointVector& q) const {
    for (int i = 0; i < 7; ++i) d->qpos[arm_qpos_adr[i]] = q[i];
    mj_kinematics(m, d);
    for (Geom* g : moving_robot) UpdateFromData(g);
    if (!attached.empty()) {
      Eigen::Matrix3d hand_rot = BodyRot(hand_body);
      Eigen::Vector3d hand_pos = BodyPos(hand_body);
      for (Geom* g : attached) UpdateAttached(g, hand_rot, hand_pos);
    }
  }

  // Restores the scratch data to the synced state and updates all scene objects from it.
  void ApplySyncedState() {
    std::copy(synced_qpos.begin(), synced_qpos.end(), d->qpos);
    mj_kinematics(m, d);
    for (auto& geom : geoms) {
      if (!geom) continue;
      bool is_attached = std::find(attached.begin(), attached.end(), geom.get()) != attached.end();
      if (!is_attached) UpdateFromData(geom.get());
    }
    scene_manager.update();
  }

  std::string GeomName(int g) const {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name && *name) return name;
    return fmt::format("geom#{}", g);
  }
  std::string BodyName(int b) const {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    if (name && *name) return name;
    return fmt::format("body#{}", b);
  }

  void Fill(CollisionReport* report, CollisionReport::Kind kind, int ga, int gb) const {
    if (!report) return;
    report->kind = kind;
    report->geom_a = ga;
    report->geom_b = gb;
    report->geom_a_name = GeomName(ga);
    report->body_a_name = BodyName(m->geom_bodyid[ga]);
    if (gb >= 0) {
      report->geom_b_name = GeomName(gb);
      report->body_b_name = BodyName(m->geom_bodyid[gb]);
    } else {
      report->geom_b_name = "point_cloud";
      report->body_b_name = "point_cloud";
    }
  }

  // `geom` (robot or attached) against the scene broadphase and the planes.
  bool AgainstScene(const Geom* geom, int* hit_geom) const {
    GeomObject* object = geom->scene_object();
    if (scene_manager.size() > 0) {
      BroadphaseQuery query;
      query.query = object;
      scene_manager.collide(object, &query, BroadphaseCallback);
      if (query.hit) {
        *hit_geom = static_cast<const Geom*>(query.hit->getUserData())->geom_id;
        return true;
      }
    }
    for (const Geom* plane : scene_planes) {
      const Eigen::Matrix3d rot = plane->object->getRotation();
      Eigen::Vector3d n = rot.col(2);
      double offset = n.dot(plane->object->getTranslation());
      if (!AabbTouchesHalfspace(object->getAABB(), n, offset)) continue;
      if (Narrowphase(object, plane->object.get())) {
        *hit_geom = plane->geom_id;
        return true;
      }
    }
    return false;
  }

  bool AgainstCloud(const Geom* geom) const {
    GeomObject* object = geom->scene_object();
    if (!AabbOverlap(object->getAABB(), cloud_box)) return false;
    return Narrowphase(object, octree_object.get());
  }

  bool Check(const JointVector& q, CollisionReport* report) const {
    Kinematics(q);
    int hit = -1;
    for (const Geom* g : moving_robot) {
      if (AgainstScene(g, &hit)) {
        Fill(report, CollisionReport::Kind::kRobotScene, g->geom_id, hit);
        return true;
      }
    }
    for (const Geom* g : attached) {
      if (AgainstScene(g, &hit)) {
        Fill(report, CollisionReport::Kind::kAttachedScene, g->geom_id, hit);
        return true;
      }
    }
    for (const auto& [i, j] : self_pairs) {
      const GeomObject* a = robot[i]->object.get();
      const GeomObject* b = robot[j]->object.get();
      if (AabbOverlap(a->getAABB(), b->getAABB()) && Narrowphase(a, b)) {
        Fill(report, CollisionReport::Kind::kSelf, robot[i]->geom_id, robot[j]->geom_id);
        return true;
      }
    }
    for (const Geom* g : attached) {
      for (const Geom* r : attach_robot_targets) {
        if (AabbOverlap(g->object->getAABB(), r->object->getAABB()) &&
            Narrowphase(g->object.get(), r->object.get())) {
          Fill(report, CollisionReport::Kind::kAttachedRobot, g->geom_id, r->geom_id);
          return true;
        }
      }
    }
    if (octree_object) {
      for (const Geom* g : moving_robot) {
        if (AgainstCloud(g)) {
          Fill(report, CollisionReport::Kind::kPointCloud, g->geom_id, -1);
          return true;
        }
      }
      for (const Geom* g : attached) {
        if (AgainstCloud(g)) {
          Fill(report, CollisionReport::Kind::kPointCloud, g->geom_id, -1);
          return true;
        }
      }
    }
    return false;
  }

  // Upper bound on how far body `b`'s frame origin can be from its parent's frame origin.
  double LinkBound(int b) const {
    double bound = Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * b).norm();
    for (int j = m->body_jntadr[b]; j >= 0 && j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
      if (m->jnt_type[j] == mjJNT_SLIDE) {
        bound += std::max(std::abs(m->jnt_range[2 * j]), std::abs(m->jnt_range[2 * j + 1]));
      } else {
        bound += 2.0 * Eigen::Map<const Eigen::Vector3d>(m->jnt_pos + 3 * j).norm();
      }
    }
    return bound;
  }

  // Bound on the distance from the origin of ancestor `top` to the origin of descendant `b`.
  double ChainBound(int b, int top) const {
    double length = 0.0;
    for (; b != top; b = m->body_parentid[b]) length += LinkBound(b);
    return length;
  }

  // Configuration-independent radii: hinge i moves no point faster than sweep_radii[i] per
  // radian (distance to the joint anchor, bounded along the kinematic chain); a slide joint moves
  // every distal point by exactly its displacement (radius 1).
  void ComputeSweepRadii() {
    for (int i = 0; i < 7; ++i) {
      int j = arm_joint_ids[i];
      if (m->jnt_type[j] == mjJNT_SLIDE) {
        sweep_radii[i] = 1.0;
        continue;
      }
      int top = m->jnt_bodyid[j];
      double anchor = Eigen::Map<const Eigen::Vector3d>(m->jnt_pos + 3 * j).norm();
      double r = 0.0;
      for (const Geom* g : distal_geoms[i]) {
        double extent = Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * g->geom_id).norm() +
                        m->geom_rbound[g->geom_id] + options.padding;
        r = std::max(r, anchor + ChainBound(g->body_id, top) + extent);
      }
      if (moves_hand[i]) {
        double hand = anchor + ChainBound(hand_body, top);
        for (const Geom* g : attached) {
          r = std::max(r, hand + g->rel_pos.norm() + m->geom_rbound[g->geom_id] + options.padding);
        }
      }
      sweep_radii[i] = r;
    }
  }

  // Along a -> b every point moves at most sum_i |dq_i| * max_t dist(point, axis_i(t)). The
  // distance to axis i at time t is at most its value at `a` plus how far the point can move
  // relative to link i, which only the distal joints can cause (bounded by their sweep radii).
  double SweepBound(const JointVector& a, const JointVector& b) const {
    const JointVector dq = (b - a).cwiseAbs();
    if (dq.sum() == 0.0) return 0.0;
    Kinematics(a);
    double total = 0.0;
    for (int i = 0; i < 7; ++i) {
      if (dq[i] == 0.0) continue;
      if (m->jnt_type[arm_joint_ids[i]] == mjJNT_SLIDE) {
        total += dq[i];
        continue;
      }
      int j = arm_joint_ids[i];
      Eigen::Map<const Eigen::Vector3d> anchor(d->xanchor + 3 * j), axis(d->xaxis + 3 * j);
      auto axis_distance = [&](const Eigen::Vector3d& c) {
        Eigen::Vector3d v = c - anchor;
        return (v - v.dot(axis) * axis).norm();
      };
      double rho = 0.0;
      for (const Geom* g : distal_geoms[i]) {
        rho = std::max(rho, axis_distance(GeomPos(g->geom_id)) + m->geom_rbound[g->geom_id]);
      }
      if (moves_hand[i]) {
        for (const Geom* g : attached) {
          rho = std::max(rho, axis_distance(g->object->getTranslation()) +
                                  m->geom_rbound[g->geom_id]);
        }
      }
      rho += options.padding;
      double growth = 0.0;
      for (int k : distal_joints[i]) growth += sweep_radii[k] * dq[k];
      total += dq[i] * std::min(sweep_radii[i], rho + growth);
    }
    return total;
  }

  void RebuildAttachTargets() {
    attach_robot_targets.clear();
    for (Geom* r : robot) {
      if (!in_hand_subtree[r->body_id]) attach_robot_targets.push_back(r);
    }
  }
};

CollisionWorld::CollisionWorld(sim::ModelPtr model, CollisionWorldOptions options)
    : model_(std::move(model)), impl_(std::make_unique<Impl>()) {
  if (!model_) throw CollisionWorldError("CollisionWorld: null model");
  Impl& w = *impl_;
  const mjModel* m = model_->get();
  w.m = m;
  w.options = std::move(options);
  const CollisionWorldOptions& opt = w.options;
  const std::string& src = model_->source();
  if (!(opt.padding >= 0.0)) {
    throw CollisionWorldError(fmt::format("CollisionWorld: negative padding {}", opt.padding));
  }
  if (!(opt.attached_contact_tolerance >= 0.0)) {
    throw CollisionWorldError(fmt::format("CollisionWorld: negative attached_contact_tolerance {}",
                                          opt.attached_contact_tolerance));
  }

  auto body_id = [&](const std::string& name, const char* what) {
    int id = model_->FindId(mjOBJ_BODY, name);
    if (id < 0) {
      throw CollisionWorldError(fmt::format("{}: no {} body named '{}'", src, what, name));
    }
    return id;
  };
  w.root_body = body_id(opt.root_body, "robot root");
  if (w.root_body == 0) throw CollisionWorldError(src + ": the robot root cannot be the world");
  w.hand_body = body_id(opt.hand_body, "hand");
  if (!w.InRobot(w.hand_body)) {
    throw CollisionWorldError(fmt::format("{}: hand body '{}' is not below robot root '{}'", src,
                                          opt.hand_body, opt.root_body));
  }

  if (opt.arm_joints.size() != 7) {
    throw CollisionWorldError(
        fmt::format("CollisionWorld: expected 7 arm joints, got {}", opt.arm_joints.size()));
  }
  for (int i = 0; i < 7; ++i) {
    const std::string& name = opt.arm_joints[i];
    int j = model_->FindId(mjOBJ_JOINT, name);
    if (j < 0) throw CollisionWorldError(fmt::format("{}: no arm joint named '{}'", src, name));
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
      throw CollisionWorldError(
          fmt::format("{}: arm joint '{}' is not a hinge or slide", src, name));
    }
    if (!w.InRobot(m->jnt_bodyid[j])) {
      throw CollisionWorldError(
          fmt::format("{}: arm joint '{}' is not below robot root '{}'", src, name, opt.root_body));
    }
    w.arm_joint_ids.push_back(j);
    w.arm_qpos_adr.push_back(m->jnt_qposadr[j]);
    if (m->jnt_limited[j]) {
      lower_[i] = m->jnt_range[2 * j];
      upper_[i] = m->jnt_range[2 * j + 1];
    } else {
      lower_[i] = -M_PI;
      upper_[i] = M_PI;
    }
  }
  for (const std::string& name : opt.finger_joints) {
    int j = model_->FindId(mjOBJ_JOINT, name);
    if (j < 0) throw CollisionWorldError(fmt::format("{}: no finger joint named '{}'", src, name));
    w.finger_qpos_adr.push_back(m->jnt_qposadr[j]);
  }
  w.in_hand_subtree.assign(m->nbody, false);
  for (int b = 0; b < m->nbody; ++b) w.in_hand_subtree[b] = w.InSubtree(b, w.hand_body);

  w.d = mj_makeData(m);
  if (!w.d) throw CollisionWorldError(src + ": mj_makeData failed");
  w.synced_qpos.assign(m->qpos0, m->qpos0 + m->nq);
  std::copy(w.synced_qpos.begin(), w.synced_qpos.end(), w.d->qpos);
  mj_kinematics(m, w.d);

  // One FCL object per geom.
  w.geoms.resize(m->ngeom);
  std::vector<fcl::CollisionObjectd*> scene_objects;
  std::vector<Geom*> hand_first, rest;
  for (int g = 0; g < m->ngeom; ++g) {
    bool visual = m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0;
    if (visual && !opt.include_visual_geoms) continue;
    int type = m->geom_type[g];
    int body = m->geom_bodyid[g];
    bool is_robot = w.InRobot(body);
    if (type == mjGEOM_MESH || type == mjGEOM_HFIELD || type == mjGEOM_NONE ||
        (is_robot && type == mjGEOM_PLANE)) {
      std::string what = fmt::format("geom '{}' of body '{}' has unsupported type {}",
                                     w.GeomName(g), w.BodyName(body), mju_type2Str(type));
      if (type == mjGEOM_MESH || type == mjGEOM_HFIELD) {
        what = fmt::format("geom '{}' of body '{}' is a {} (only primitives are supported)",
                           w.GeomName(g), w.BodyName(body),
                           type == mjGEOM_MESH ? "mesh" : "height field");
      }
      if (opt.skip_unsupported_geoms) {
        skipped_geoms_.push_back(w.GeomName(g));
        continue;
      }
      throw CollisionWorldError(fmt::format("{}: {}", src, what));
    }
    auto geom = std::make_unique<Geom>();
    geom->geom_id = g;
    geom->body_id = body;
    geom->type = type;
    geom->size = Eigen::Map<const Eigen::Vector3d>(m->geom_size + 3 * g);
    geom->object = std::make_unique<GeomObject>(MakeShape(type, geom->size, 0.0));
    geom->object->setUserData(geom.get());
    // Robot geoms are padded against the scene; scene geoms get the twin they use once attached
    // (padding minus the contact tolerance, never shrinking a geom below half its size).
    double pad = is_robot ? opt.padding : opt.padding - opt.attached_contact_tolerance;
    pad = std::max(pad, -0.5 * SmallestPaddedSize(type, geom->size));
    if (pad != 0.0 && body != w.root_body && !IsPlane(type)) {
      geom->padding = pad;
      geom->padded = std::make_unique<GeomObject>(MakeShape(type, geom->size, pad));
      geom->padded->setUserData(geom.get());
    }
    w.UpdateFromData(geom.get());
    if (is_robot) {
      w.robot.push_back(geom.get());
      if (body != w.root_body) (w.in_hand_subtree[body] ? hand_first : rest).push_back(geom.get());
    } else if (IsPlane(type)) {
      w.scene_planes.push_back(geom.get());
    } else {
      scene_objects.push_back(geom->object.get());
    }
    w.geoms[g] = std::move(geom);
  }
  // Distal links first: they are the likeliest to touch the scene.
  std::reverse(rest.begin(), rest.end());
  w.moving_robot = hand_first;
  w.moving_robot.insert(w.moving_robot.end(), rest.begin(), rest.end());
  w.scene_manager.registerObjects(scene_objects);
  w.scene_manager.setup();

  // Self-collision pairs.
  std::vector<std::pair<int, int>> excluded;
  for (const auto& [a, b] : opt.excluded_body_pairs) {
    int ia = body_id(a, "excluded-pair");
    int ib = body_id(b, "excluded-pair");
    excluded.emplace_back(std::min(ia, ib), std::max(ia, ib));
  }
  for (int i = 0; i < static_cast<int>(w.robot.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(w.robot.size()); ++j) {
      int ba = w.robot[i]->body_id, bb = w.robot[j]->body_id;
      if (w.TreeDistance(ba, bb) <= 2) continue;
      std::pair<int, int> key(std::min(ba, bb), std::max(ba, bb));
      if (std::find(excluded.begin(), excluded.end(), key) != excluded.end()) continue;
      // Distal geom first so that early-exit favours the pairs that fold most often.
      w.self_pairs.emplace_back(j, i);
    }
  }
  w.RebuildAttachTargets();

  // Sweep-bound bookkeeping.
  w.distal_geoms.resize(7);
  w.moves_hand.resize(7);
  w.distal_joints.resize(7);
  for (int i = 0; i < 7; ++i) {
    int top = m->jnt_bodyid[w.arm_joint_ids[i]];
    for (Geom* g : w.robot) {
      if (w.InSubtree(g->body_id, top)) w.distal_geoms[i].push_back(g);
    }
    w.moves_hand[i] = w.InSubtree(w.hand_body, top);
    for (int k = 0; k < 7; ++k) {
      if (k != i && w.InSubtree(m->jnt_bodyid[w.arm_joint_ids[k]], top)) {
        w.distal_joints[i].push_back(k);
      }
    }
  }
  w.ComputeSweepRadii();
}

CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;
CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::SyncScene(const mjData* data) {
  if (!data) throw CollisionWorldError("CollisionWorld::SyncScene: null mjData");
  Impl& w = *impl_;
  const mjModel* m = w.m;
  std::copy(data->qpos, data->qpos + m->nq, w.synced_qpos.begin());
  std::copy(data->mocap_pos, data->mocap_pos + 3 * m->nmocap, w.d->mocap_pos);
  std::copy(data->mocap_quat, data->mocap_quat + 4 * m->nmocap, w.d->mocap_quat);
  w.ApplySyncedState();
}

void CollisionWorld::SetFingerPosition(double finger_qpos) {
  Impl& w = *impl_;
  for (int adr : w.finger_qpos_adr) w.synced_qpos[adr] = finger_qpos;
  w.ApplySyncedState();
}

void CollisionWorld::AttachBody(int body_id) {
  Impl& w = *impl_;
  const mjModel* m = w.m;
  if (body_id <= 0 || body_id >= m->nbody) {
    throw CollisionWorldError(fmt::format("{}: cannot attach body id {} (valid: 1..{})",
                                          model_->source(), body_id, m->nbody - 1));
  }
  if (w.InRobot(body_id)) {
    throw CollisionWorldError(fmt::format("{}: cannot attach robot body '{}'", model_->source(),
                                          w.BodyName(body_id)));
  }
  if (std::find(attached_bodies_.begin(), attached_bodies_.end(), body_id) !=
      attached_bodies_.end()) {
    return;
  }
  // Poses at the synced state.
  std::copy(w.synced_qpos.begin(), w.synced_qpos.end(), w.d->qpos);
  mj_kinematics(m, w.d);
  Eigen::Matrix3d hand_rot = w.BodyRot(w.hand_body);
  Eigen::Vector3d hand_pos = w.BodyPos(w.hand_body);
  for (auto& geom : w.geoms) {
    if (!geom || !w.InSubtree(geom->body_id, body_id)) continue;
    if (std::find(w.attached.begin(), w.attached.end(), geom.get()) != w.attached.end()) continue;
    if (IsPlane(geom->type)) {
      throw CollisionWorldError(fmt::format("{}: cannot attach plane geom '{}'", model_->source(),
                                            w.GeomName(geom->geom_id)));
    }
    Eigen::Matrix3d rot = w.GeomRot(geom->geom_id);
    Eigen::Vector3d pos = w.GeomPos(geom->geom_id);
    geom->rel_rot = hand_rot.transpose() * rot;
    geom->rel_pos = hand_rot.transpose() * (pos - hand_pos);
    w.scene_manager.unregisterObject(geom->object.get());
    w.attached.push_back(geom.get());
  }
  w.scene_manager.update();
  attached_bodies_.push_back(body_id);
  w.ComputeSweepRadii();
}

void CollisionWorld::AttachBody(const std::string& body_name) {
  int id = model_->FindId(mjOBJ_BODY, body_name);
  if (id < 0) {
    throw CollisionWorldError(
        fmt::format("{}: cannot attach: no body named '{}'", model_->source(), body_name));
  }
  AttachBody(id);
}

void CollisionWorld::DetachAll() {
  Impl& w = *impl_;
  std::vector<Geom*> detached = std::move(w.attached);
  w.attached.clear();
  attached_bodies_.clear();
  for (Geom* geom : detached) w.scene_manager.registerObject(geom->object.get());
  w.ApplySyncedState();
  w.ComputeSweepRadii();
}

void CollisionWorld::SetPointCloudObstacle(const std::vector<Eigen::Vector3d>& points,
                                           double resolution) {
  if (!(resolution > 0.0)) {
    throw CollisionWorldError(
        fmt::format("SetPointCloudObstacle: resolution must be > 0, got {}", resolution));
  }
  Impl& w = *impl_;
  if (points.empty()) {
    ClearPointCloudObstacle();
    return;
  }
  auto tree = std::make_shared<octomap::OcTree>(resolution);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) {
      throw CollisionWorldError("SetPointCloudObstacle: point cloud contains a non-finite point");
    }
    tree->updateNode(octomap::point3d(p.x(), p.y(), p.z()), true, /*lazy_eval=*/true);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  tree->updateInnerOccupancy();
  w.octree = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(tree));
  w.octree_object = std::make_unique<fcl::CollisionObjectd>(w.octree);
  // Voxels extend up to one voxel beyond the points they contain.
  w.cloud_box = fcl::AABBd(lo - Eigen::Vector3d::Constant(resolution),
                           hi + Eigen::Vector3d::Constant(resolution));
}

void CollisionWorld::ClearPointCloudObstacle() {
  impl_->octree_object.reset();
  impl_->octree.reset();
}

bool CollisionWorld::has_point_cloud() const { return impl_->octree_object != nullptr; }

bool CollisionWorld::InCollision(const JointVector& q) const { return impl_->Check(q, nullptr); }

CollisionReport CollisionWorld::CheckCollision(const JointVector& q) const {
  CollisionReport report;
  impl_->Check(q, &report);
  return report;
}

JointVector CollisionWorld::SweepRadii() const { return impl_->sweep_radii; }

double CollisionWorld::SweepBound(const JointVector& a, const JointVector& b) const {
  return impl_->SweepBound(a, b);
}

const std::vector<std::string>& CollisionWorld::arm_joint_names() const {
  return impl_->options.arm_joints;
}

JointVector CollisionWorld::SyncedArmConfiguration() const {
  JointVector q;
  for (int i = 0; i < 7; ++i) q[i] = impl_->synced_qpos[impl_->arm_qpos_adr[i]];
  return q;
}

int CollisionWorld::num_self_collision_pairs() const {
  return static_cast<int>(impl_->self_pairs.size());
}

}  // namespace decobench::motion
