// What the viewers draw for one monitor cycle: every body's swept volume, or every body at a
// configuration, as coloured meshes in the root frame.
#pragma once

#include <array>
#include <vector>

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "kinsweep/viz/ssch_mesh.hpp"
#include "kinsweep/viz/triangle_mesh.hpp"

namespace kinsweep::viz {

/// Colour ramp of a body by the distance d to the nearest other body it is checked against:
/// red for d <= d_s (the model's safety distance), yellow at d_s + span/2, green for
/// d >= d_s + span, linear in between; bodies in no checked pair are green.
struct DistanceColours {
  double span = 0.25;  ///< [m] from red to green
  float alpha = 0.4f;  ///< opacity of every mesh
};

/// The ramp colour (rgba) of distance d for safety distance d_s.
std::array<float, 4> distance_colour(double d, double safety_distance, const DistanceColours& colours = {});

/// Per body, the smallest distance (exact or certified lower bound) of the pairs it is in,
/// infinity for bodies in no pair. Valid after update_distances() / run_cycle() on `ws`.
std::vector<double> nearest_distances(const Model& model, const Workspace& ws);

/// Every body's swept volume in the root frame (valid after run_cycle() on `ws`), named after
/// the body and coloured by nearest_distances().
std::vector<NamedMesh> swept_volume_meshes(const Model& model, const Workspace& ws,
                                           const TessellationOptions& tessellation = {},
                                           const DistanceColours& colours = {});

/// Every body's SSCH in the root frame at the configuration the state is at (frame_poses():
/// positions, interval midpoints, poses; no motion), named after the body and coloured by the
/// exact distances of its checked pairs at that configuration. Throws Error as frame_poses().
std::vector<NamedMesh> body_meshes(const Model& model, const State& state,
                                   const TessellationOptions& tessellation = {},
                                   const DistanceColours& colours = {.span = 0.25, .alpha = 1.0f});

}  // namespace kinsweep::viz
