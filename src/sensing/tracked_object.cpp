#include "kinsweep/sensing/tracked_object.hpp"

#include <cmath>
#include <limits>

#include "kinsweep/core/error.hpp"

namespace kinsweep {

SschView sweep_tracked(const TrackedObject& object, double age, double horizon, std::span<Vec3> out) {
  const double t_end = age + horizon;
  const auto& pts = object.shape.points;
  const bool moving = !object.velocity.isZero(0.0);
  const Vec3 start = object.velocity * age, end = object.velocity * t_end;
  std::size_t n = 0;
  for (const Vec3& p : pts) {
    out[n++] = p + start;
    if (moving) out[n++] = p + end;
  }
  // p + u·t is a convex combination of its two ends for t in [age, t_end], and the
  // error of the integrated velocity stays within δ·t <= δ·t_end. The additions above
  // round by an ulp of the coordinates, which the radius covers.
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, out[i].cwiseAbs().maxCoeff());
  const double rounding = 4.0 * std::numeric_limits<double>::epsilon() * scale;
  const double radius = (object.shape.radius + object.velocity_error * t_end + rounding) *
                        (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
  return SschView{out.first(n), radius};
}

void validate_tracked(const TrackedObject& object) {
  const std::string where = "tracked object '" + object.name + "'";
  require(!object.shape.points.empty(), where + ": shape has no points");
  for (const Vec3& p : object.shape.points) require(p.allFinite(), where + ": non-finite point");
  require(std::isfinite(object.shape.radius) && object.shape.radius >= 0, where + ": radius must be finite and >= 0");
  require(object.velocity.allFinite(), where + ": non-finite velocity");
  require(std::isfinite(object.velocity_error) && object.velocity_error >= 0,
          where + ": velocity_error must be finite and >= 0");
}

}  // namespace kinsweep
