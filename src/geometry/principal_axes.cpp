#include "kinsweep/geometry/principal_axes.hpp"

#include <Eigen/Eigenvalues>

namespace kinsweep {

Mat3 principal_axes(std::span<const Vec3> points, Vec3* centroid) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : points) c += p;
  c /= double(points.size());
  Mat3 scatter = Mat3::Zero();
  for (const Vec3& p : points) scatter += (p - c) * (p - c).transpose();
  if (centroid) *centroid = c;
  return Eigen::SelfAdjointEigenSolver<Mat3>(scatter).eigenvectors();
}

}  // namespace kinsweep
