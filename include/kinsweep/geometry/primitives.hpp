// Conservative SSCHs of the URDF primitive shapes, each in the shape's own frame
// (centred at the origin; a cylinder's axis is z). Proofs: docs/geometry.md.
#pragma once

#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep {

/// Box with edge lengths size = (x, y, z) [m], all >= 0: its 8 corners, r = 0
/// (exact). A zero edge length merges the coincident corners.
/// Throws Error for negative or non-finite sizes.
Ssch box_ssch(const Vec3& size);

/// Sphere of radius r >= 0: one point at the origin with radius r (exact).
Ssch sphere_ssch(double radius);

/// How a cylinder is covered.
struct CylinderOptions {
  enum class Kind {
    /// Prism over the regular k-gon circumscribing the end discs:
    /// 2k points (circumradius R / cos(π/k)) at z = ±h/2, r = 0.
    /// Touches the cylinder on k side lines and on both end faces; the largest gap
    /// is R·(1/cos(π/k) - 1) at the k-gon's corners.
    Prism,
    /// Capsule on the axis: points (0, 0, ±h/2), r = R. Touches the whole side; the
    /// ends overshoot by R.
    Capsule
  };
  Kind kind = Kind::Prism;
  int segments = 8;  ///< k for Prism, >= 3
};

/// Cylinder {(x, y, z) : x² + y² <= R², |z| <= h/2} with R = radius, h = length.
/// Conservative: the returned SSCH contains the cylinder (docs/geometry.md).
/// Throws Error for negative or non-finite dimensions or segments < 3.
Ssch cylinder_ssch(double radius, double length, const CylinderOptions& options = {});

}  // namespace kinsweep
