// A large SSCH split into pieces of bounded extent whose union contains it: the sub-boxes
// of a tight oriented box around its points, each with the SSCH's radius. A lifted
// obstacle's sweep grows with its farthest point from the moving joints' axes; each piece
// grows with its own (docs/realtime.md#lifted-pieces). Set-up only: allocates.
#pragma once

#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep {

/// The box the pieces subdivide: centre + axes · [lo, hi] (axes orthonormal columns).
struct OrientedBox {
  Vec3 center = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
};

/// The smallest of three oriented boxes around `points` (non-empty): the frame's axes,
/// the principal axes, and the edges at one point when they are orthogonal (a box's own
/// axes, so a box is its own oriented box). Its bounds are padded for rounding, so every
/// point lies inside.
OrientedBox tight_box(std::span<const Vec3> points);

/// `v` split into sub-boxes of `tight_box(v.points)` no longer than `max_extent` along any
/// axis, at most `max_pieces` of them (the edge grows until they fit), each an 8-point
/// SSCH of radius v.radius (padded for rounding). Their union contains V(v): every point
/// of the hull lies in the oriented box, the sub-boxes tile it, and the radius is the
/// same. Empty when v fits within max_extent already, or when max_extent <= 0 or is not
/// finite (no split). Exact for a box; for other hulls a piece is the whole sub-box, so
/// it can reach beyond the hull.
std::vector<Ssch> split_into_pieces(SschView v, double max_extent, int max_pieces);

}  // namespace kinsweep
