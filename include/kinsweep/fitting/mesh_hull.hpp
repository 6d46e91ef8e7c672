// SSCHs of triangle meshes: the vertices of the mesh's convex hull, r = 0.
// Loading uses assimp (STL, DAE, OBJ, PLY, ...), the hull uses qhull. See docs/geometry.md.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep {

/// Every vertex of the mesh file at `path`, in the file's frame, metres.
/// Node transforms of the file are applied; for COLLADA the <unit> scale is honoured
/// and the <up_axis> is ignored (the ROS convention: the file's z is up).
/// Throws Error naming the file if it is missing, unreadable or has no vertices.
std::vector<Vec3> load_mesh_vertices(const std::string& path);

/// The smallest SSCH this module builds around a point set: conv(result.points) ⊕
/// ball(result.radius) contains conv(points).
///  - Full-dimensional sets: the vertices of the convex hull (a subset of `points`,
///    duplicates removed, in input order), r = 0. Qhull merges nearly coplanar
///    facets; any input point it leaves above a merged facet by more than its
///    distance roundoff is kept as an extra vertex, so no point is lost.
///  - Sets thinner than 1e-4 of their extent along a principal axis (planar,
///    collinear, a single point): the hull of their projection onto the principal
///    plane or line, with r = the largest distance of a point from it (<= the
///    thickness), which covers the dropped offsets (docs/geometry.md).
/// Conservative up to floating-point roundoff: qhull's facet merging can leave input
/// points outside by ~1e-13 of the extent (the worst seen on the test meshes).
/// Throws Error for an empty set or non-finite coordinates.
Ssch hull_ssch(std::span<const Vec3> points);

/// SSCH of a mesh file under the per-axis scale (URDF <mesh scale>; components may be
/// negative, which mirrors, or unequal): hull_ssch of the scaled vertices.
Ssch mesh_ssch(const std::string& path, const Vec3& scale = Vec3::Ones());

}  // namespace kinsweep
