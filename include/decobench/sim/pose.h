// Rigid poses and the quaternion conventions used across DeCoBench.
// Internally quaternions are Eigen (w, x, y, z); datasets follow RLBench's [x, y, z, qx, qy, qz, qw].
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <string>

namespace decobench {

// A rigid pose: position in metres and a unit orientation quaternion.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  // The 4x4 homogeneous matrix of this pose.
  Eigen::Matrix4d Matrix() const;
  // This pose composed with `other` (this * other).
  Pose operator*(const Pose& other) const;
  // The inverse transform.
  Pose Inverse() const;
  // Applies the pose to a point.
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const;
  // RLBench layout [x, y, z, qx, qy, qz, qw].
  std::array<double, 7> ToXyzXyzw() const;
  // Builds a pose from RLBench's [x, y, z, qx, qy, qz, qw]; the quaternion is validated.
  static Pose FromXyzXyzw(const std::array<double, 7>& v);
  // Builds a pose from MuJoCo position and (w, x, y, z) quaternion arrays.
  static Pose FromMujoco(const double* pos, const double* quat_wxyz);
  // Builds a pose from a MuJoCo position and a row-major 3x3 rotation matrix.
  static Pose FromMujocoMat(const double* pos, const double* mat9);
  // Human-readable "(x, y, z | w, x, y, z)".
  std::string ToString() const;
};

// Angle in radians between two orientations (0..pi), sign of the quaternion ignored.
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// Throws std::invalid_argument naming `field` if q has a NaN/inf or its norm differs from 1 by
// more than `tolerance` (RLBench-style inputs must be normalised by the caller).
void ValidateUnitQuaternion(const Eigen::Quaterniond& q, const std::string& field,
                            double tolerance = 1e-3);

// Spherical interpolation of poses: position linearly, orientation by slerp, t in [0, 1].
Pose Interpolate(const Pose& a, const Pose& b, double t);

}  // namespace decobench
