// Basic numeric types shared by every module. Units: metres and radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kinsweep {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// Rigid transform X_A_B: maps coordinates in frame B to coordinates in frame A.
using Isometry = Eigen::Isometry3d;

/// A closed interval [lo, hi] of a joint coordinate (rad or m). lo <= hi.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  double width() const { return hi - lo; }
  double mid() const { return 0.5 * (lo + hi); }
  bool contains(double x) const { return lo <= x && x <= hi; }
};

/// The rotation of roll, pitch, yaw (x, y, z) as URDF and STATE.json give it: fixed-axis
/// x, then y, then z, i.e. R = Rz(yaw)·Ry(pitch)·Rx(roll).
inline Mat3 rotation_rpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

}  // namespace kinsweep
