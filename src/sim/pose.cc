#include <decobench/sim/pose.h>

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace decobench {

Eigen::Matrix4d Pose::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = orientation.toRotationMatrix();
  m.topRightCorner<3, 1>() = position;
  return m;
}

Pose Pose::operator*(const Pose& other) const {
  return {position + orientation * other.position, (orientation * other.orientation).normalized()};
}

Pose Pose::Inverse() const {
  Eigen::Quaterniond inv = orientation.conjugate();
  return {-(inv * position), inv};
}

Eigen::Vector3d Pose::operator*(const Eigen::Vector3d& point) const {
  return position + orientation * point;
}

std::array<double, 7> Pose::ToXyzXyzw() const {
  return {position.x(),      position.y(),      position.z(),     orientation.x(),
          orientation.y(),   orientation.z(),   orientation.w()};
}

Pose Pose::FromXyzXyzw(const std::array<double, 7>& v) {
  Pose p;
  p.position = {v[0], v[1], v[2]};
  p.orientation = Eigen::Quaterniond(v[6], v[3], v[4], v[5]);
  ValidateUnitQuaternion(p.orientation, "pose quaternion");
  p.orientation.normalize();
  return p;
}

Pose Pose::FromMujoco(const double* pos, const double* quat) {
  return {{pos[0], pos[1], pos[2]}, Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized()};
}

Pose Pose::FromMujocoMat(const double* pos, const double* mat) {
  Eigen::Matrix3d r;
  r << mat[0], mat[1], mat[2], mat[3], mat[4], mat[5], mat[6], mat[7], mat[8];
  return {{pos[0], pos[1], pos[2]}, Eigen::Quaterniond(r).normalized()};
}

std::string Pose::ToString() const {
  return fmt::format("({:.4f}, {:.4f}, {:.4f} | {:.4f}, {:.4f}, {:.4f}, {:.4f})", position.x(),
                     position.y(), position.z(), orientation.w(), orientation.x(), orientation.y(),
                     orientation.z());
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  double dot = std::abs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::min(1.0, dot));
}

void ValidateUnitQuaternion(const Eigen::Quaterniond& q, const std::string& field,
                            double tolerance) {
  const Eigen::Vector4d c = q.coeffs();
  if (!c.allFinite()) {
    throw std::invalid_argument(fmt::format("{}: quaternion has NaN or infinite components", field));
  }
  double norm = c.norm();
  if (std::abs(norm - 1.0) > tolerance) {
    throw std::invalid_argument(fmt::format(
        "{}: quaternion norm is {:.6f}, expected a unit quaternion (normalise it first)", field,
        norm));
  }
}

Pose Interpolate(const Pose& a, const Pose& b, double t) {
  return {a.position + t * (b.position - a.position), a.orientation.slerp(t, b.orientation)};
}

}  // namespace decobench
