// Principal axes of a point set: the eigenvectors of its scatter matrix about the
// centroid, by ascending eigenvalue (column 2 is the direction of largest spread).
#pragma once

#include <span>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

/// Orthonormal columns, ascending spread; points non-empty. The centroid, if wanted.
Mat3 principal_axes(std::span<const Vec3> points, Vec3* centroid = nullptr);

}  // namespace kinsweep
