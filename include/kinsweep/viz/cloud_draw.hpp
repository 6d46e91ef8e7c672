// Drawing sensed clouds: points coloured by their distance to the nearest swept volume, in
// camera images (overlay, render) and as exportable meshes of the obstacle cells (export).
// Off the cycle: everything here allocates.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/sensing/obstacle_cloud.hpp"
#include "kinsweep/viz/camera.hpp"
#include "kinsweep/viz/triangle_mesh.hpp"

namespace kinsweep::viz {

/// Colour ramp of a cloud point by its distance d to the nearest swept volume: red at
/// d <= 0, through yellow, green and cyan, to blue at d >= span (hue 0° to 240°, linear).
struct CloudColours {
  double span = 0.5;  ///< [m] from red to blue
  float alpha = 1.0f;
};

/// The ramp colour (linear rgba) of distance d; NaN is red.
std::array<float, 4> cloud_colour(double d, const CloudColours& colours = {});

/// Per point, the distance to the nearest of `volumes` (all in one frame): exact (GJK) when
/// below `cap`, else any value >= cap (points are culled by box distances first, so a cloud
/// far from the robot costs a few box tests per point). NaN points get NaN. 0 inside a volume.
std::vector<double> point_distances(std::span<const Vec3> points, std::span<const SschView> volumes,
                                    double cap = std::numeric_limits<double>::infinity());

/// At most `max_points` of the finite points, in order: every k-th finite point with
/// k = ceil(finite / max_points), so an organised frame is thinned evenly over its pixels.
std::vector<Vec3> subsample(std::span<const Vec3> points, std::size_t max_points);

struct CloudDrawOptions {
  int radius_px = 1;          ///< dot radius (0: one pixel)
  CloudColours colours;
  double near = 0.02;         ///< [m] points closer to the camera plane are not drawn
  /// Points with a distance below this [m] are drawn last (on top) with a dark ring, so the
  /// points that matter stay visible in a dense cloud. 0: none.
  double highlight_below = 0.0;
};

/// Draws root-frame points into a CV_8UC3 BGR image through the camera (with distortion),
/// coloured by `distances` (same size as the points), far to near, each a filled dot.
/// Throws Error for a wrong image type or size, or a distance count that differs.
/// Returns how many points landed in the image.
std::size_t draw_cloud(cv::Mat& image_bgr, const Intrinsics& intrinsics, const Isometry& X_camera_root,
                       std::span<const Vec3> points_root, std::span<const double> distances,
                       const CloudDrawOptions& options = {});

/// Marks points (nearest obstacle points) as rings with a cross, in `bgr`.
void draw_markers(cv::Mat& image_bgr, const Intrinsics& intrinsics, const Isometry& X_camera_root,
                  std::span<const Vec3> points_root, const cv::Scalar& bgr, int radius_px = 7);

/// The cloud ramp as a legend at the bottom right: the colours of draw_cloud, 0 to span.
void draw_cloud_legend(cv::Mat& image_bgr, const CloudColours& colours);

struct CellMeshOptions {
  int segments = 6;       ///< low-poly sphere per cell: segments per circle (>= 4)
  int colour_bins = 10;   ///< one mesh per distance bin over [0, span], plus one beyond
  CloudColours colours;
};

/// The cell balls mapped by X_root_cloud as low-poly spheres (each inscribed in its ball: a
/// tessellated one-point SSCH, scaled), grouped into one mesh per distance bin named
/// "cells/<lo>-<hi>m" ("cells/>=<span>m" for the last) and coloured by the bin's middle.
/// `distances` per cell (same size as cells); empty: every cell in one grey mesh "cells".
std::vector<NamedMesh> cell_meshes(std::span<const CellBall> cells, const Isometry& X_root_cloud,
                                   std::span<const double> distances, const CellMeshOptions& options = {});

/// The cell balls as a binary-free ASCII PLY of points with a `radius` property and colours
/// by distance (`distances` empty: grey): for viewers that draw points with sizes.
void write_cells_ply(const std::string& path, std::span<const CellBall> cells, const Isometry& X_root_cloud,
                     std::span<const double> distances, const CloudColours& colours = {});

}  // namespace kinsweep::viz
