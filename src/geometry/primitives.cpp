#include "kinsweep/geometry/primitives.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "kinsweep/core/error.hpp"

namespace kinsweep {

namespace {
void require_length(double value, const char* what) {
  require(std::isfinite(value) && value >= 0.0,
          std::string(what) + " must be finite and >= 0 (got " + std::to_string(value) + ")");
}
}  // namespace

Ssch box_ssch(const Vec3& size) {
  require_length(size.x(), "box size x");
  require_length(size.y(), "box size y");
  require_length(size.z(), "box size z");
  const Vec3 half = 0.5 * size;
  // A zero edge would give each corner twice; one sign suffices on that axis.
  const int nx = half.x() > 0.0 ? 2 : 1;
  const int ny = half.y() > 0.0 ? 2 : 1;
  const int nz = half.z() > 0.0 ? 2 : 1;
  Ssch s;
  s.points.reserve(static_cast<std::size_t>(nx * ny * nz));
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz)
        s.points.emplace_back(ix ? -half.x() : half.x(), iy ? -half.y() : half.y(), iz ? -half.z() : half.z());
  return s;
}

Ssch sphere_ssch(double radius) {
  require_length(radius, "sphere radius");
  Ssch s;
  s.points.push_back(Vec3::Zero());
  s.radius = radius;
  return s;
}

Ssch cylinder_ssch(double radius, double length, const CylinderOptions& options) {
  require_length(radius, "cylinder radius");
  require_length(length, "cylinder length");
  const double half = 0.5 * length;
  Ssch s;
  if (options.kind == CylinderOptions::Kind::Capsule) {
    s.points.emplace_back(0.0, 0.0, half);
    if (half > 0.0) s.points.emplace_back(0.0, 0.0, -half);
    s.radius = radius;
    return s;
  }
  const int k = options.segments;
  require(k >= 3, "cylinder segments must be >= 3 (got " + std::to_string(k) + ")");
  // The regular k-gon with inradius R contains the disc of radius R; its
  // circumradius is R / cos(π/k). Enlarged by a relative 1e-14 (far above the few
  // ulps of error in cos/sin) so rounding cannot pull an edge inside the disc.
  const double step = 2.0 * std::numbers::pi / k;
  const double circumradius = radius / std::cos(std::numbers::pi / k) * (1.0 + 1e-14);
  s.points.reserve(static_cast<std::size_t>(2 * k));
  for (int sign = 0; sign < (half > 0.0 ? 2 : 1); ++sign) {
    const double z = sign ? -half : half;
    for (int i = 0; i < k; ++i) {
      const double theta = step * i;
      s.points.emplace_back(circumradius * std::cos(theta), circumradius * std::sin(theta), z);
    }
  }
  return s;
}

}  // namespace kinsweep
