// Triangle mesh of a sphere-swept convex hull (SSCH): what viewers and exporters draw.
#pragma once

#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/viz/triangle_mesh.hpp"

namespace kinsweep::viz {

/// Resolution of the curved parts of an SSCH surface.
struct TessellationOptions {
  int segments = 16;  ///< segments per full circle, for edge cylinders and vertex sphere patches (>= 4, <= 1024)
};

/// Watertight, outward-oriented, convex mesh of conv(volume.points) ⊕ ball(volume.radius),
/// inscribed: the whole mesh lies inside the SSCH, near its surface. Handles one point (sphere), two (capsule),
/// collinear, coplanar and duplicate points; radius 0 gives the plain hull (double-sided
/// if flat; empty for a segment or a point). Every mesh point x satisfies
/// r - tessellation_tolerance(r) <= d(x, conv(points)) <= r (docs/visualisation.md). Throws Error
/// for no points, non-finite points, a negative/non-finite radius or segments outside [4, 1024].
TriangleMesh tessellate(SschView volume, const TessellationOptions& options = {});

/// Bound on the distance of any mesh point from the true SSCH surface, for that radius.
double tessellation_tolerance(double radius, const TessellationOptions& options);

}  // namespace kinsweep::viz
