// Certified lower bounds of a pair's distance that are not its exact distance: the O(1)
// gaps of the volumes' bounding spheres and boxes, and the least distance to a lifted
// body's pieces. Shared by the cycle (monitor.cpp) and the subdivision.
#pragma once

#include <span>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/monitor/workspace.hpp"

namespace kinsweep {

/// Gap of the two bounding spheres: a certified lower bound of the SSCH distance, O(1).
double sphere_lower_bound(const BoundingSphere& sa, const BoundingSphere& sb);

/// Gap of the two bounding boxes, the same for axis-aligned boxes, O(1).
double box_lower_bound(const BoundingBox& a, const BoundingBox& b);

/// A lifted body's pieces (lifted_pieces()) against the moving body's volume `moving`, with
/// its bounding sphere and box, in the pieces' frame. The pieces cover the body, so the
/// least of their distances is a certified bound of the pair's. It is written to `out`
/// (true) only when it beats `beat`; the first piece at or below `beat` ends the check
/// (false), as the pair's bound could not rise. `pieces_a`: the pieces are the pair's body
/// a (the argument order of ssch_distance, which orders the witnesses). `runs` counts the
/// GJK runs. False for no pieces.
bool piece_distance(std::span<const Workspace::LiftedPiece> pieces, SschView moving, const BoundingSphere& sphere,
                    const BoundingBox& box, bool pieces_a, double beat, DistanceResult& out, int& runs);

}  // namespace kinsweep
