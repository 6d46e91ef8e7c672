#include "support/circular_braking.hpp"

#include <cmath>

namespace kinsweep::testing {

Vec3 rot_z(double a, const Vec3& p) {
  return {std::cos(a) * p.x() - std::sin(a) * p.y(), std::sin(a) * p.x() + std::cos(a) * p.y(), p.z()};
}

Vec3 circular(double phi, double s, double a, const Vec3& p) {
  Vec3 c;
  if (std::abs(a) < 1e-5) {
    c = Vec3(s * (1 - a * a / 6), s * (a / 2 - a * a * a / 24), 0);
  } else {
    const double h = std::sin(a / 2);
    c = Vec3(s / a * std::sin(a), s / a * 2 * h * h, 0);  // 1 − cos a without cancellation
  }
  return rot_z(a, p) + rot_z(phi, c);
}

}  // namespace kinsweep::testing
