// Exact volume of an SSCH V(r; P) = conv P ⊕ B_r by Steiner's formula:
//   vol = V + S·r + M·r² + 4/3·π·r³,   M = ½ Σ_edges ℓ_e·φ_e,
// where V and S are the volume and surface area of conv P, and φ_e is the angle between
// the outward normals of the two facets meeting at edge e (π minus the dihedral angle).
// Flat sets: S = 2·area, M = π/2·perimeter; segments: M = π·length. Derivation:
// docs/fitting.md, "Volume".
#pragma once

#include <span>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

/// The Steiner coefficients of conv(points).
struct HullMeasures {
  int dimension = 0;   ///< 0 point, 1 segment, 2 polygon, 3 polytope
  double volume = 0.0;  ///< V [m³]
  double area = 0.0;    ///< S [m²], both sides of a flat set
  double mean = 0.0;    ///< M [m], the edge term above
};

/// Steiner coefficients of conv(points) (qhull for full-dimensional sets; sets thinner
/// than 1e-12 of their extent are measured in their principal plane or line).
/// points non-empty and finite.
HullMeasures hull_measures(std::span<const Vec3> points);

/// vol(conv P ⊕ B_r) from the coefficients of conv P, r >= 0.
double ssch_volume(const HullMeasures& hull, double radius);

/// vol(conv points ⊕ B_radius).
double ssch_volume(std::span<const Vec3> points, double radius);

}  // namespace kinsweep
