// A sensed point cloud as an obstacle set: every point is a ball of radius point_radius
// (the sensor's noise); the points are clustered into voxel cells of edge `resolution`,
// and each cell becomes one ball (centre: the midpoint of its points' bounding box;
// radius: farthest point + point_radius) that holds every point ball of the cell. A bounding-volume hierarchy over the cell balls answers
// body-to-cloud distances (cloud_distance.hpp). Contracts and proofs: docs/sensing.md.
//
// Immutable once built. Building allocates and runs beside the cycle, never in it.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

/// One obstacle cell: a ball in the cloud's frame that contains the ball of radius
/// point_radius about every point the cell was built from.
struct CellBall {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

struct CloudBuildOptions {
  /// Voxel edge h [m], > 0. The tightness of every distance is h·√3 (docs/sensing.md).
  double resolution = 0.02;
  /// Radius of the ball each sensed point stands for [m], >= 0: the sensor's noise.
  double point_radius = 0.01;
};

class ObstacleCloud {
 public:
  /// A node of the hierarchy: an axis-aligned box holding the balls of cells
  /// [begin, begin + count) (cells() is ordered so that every node's cells are
  /// contiguous). Leaves have left == -1; inner nodes have both children.
  struct Node {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    int begin = 0, count = 0;
    int left = -1, right = -1;
  };

  /// An empty cloud: no obstacle, every distance infinite.
  ObstacleCloud() = default;

  /// Builds from `points` (in the cloud's frame; every coordinate finite and at most
  /// 1e9 m in magnitude, else Error naming the point's index). Throws Error for a
  /// resolution that is not finite and > 0 or a point radius that is not finite and
  /// >= 0. Allocates; O(n) (radix sort of voxel keys; O(n log n) only for a cloud
  /// spanning more than 2^21 voxels on an axis).
  static ObstacleCloud build(std::span<const Vec3> points, const CloudBuildOptions& options = {});

  /// Rebuilds in place, reusing this object's buffers (a snapshot slot rebuilt frame
  /// after frame allocates only when a frame needs more than any before it).
  void rebuild(std::span<const Vec3> points, const CloudBuildOptions& options = {});

  std::span<const CellBall> cells() const { return cells_; }
  std::span<const Node> nodes() const { return nodes_; }  ///< nodes()[0] is the root
  bool empty() const { return cells_.empty(); }
  /// Deepest root-to-leaf path (nodes), for sizing traversal scratch.
  int depth() const { return depth_; }
  std::size_t points_used() const { return points_used_; }
  double resolution() const { return resolution_; }
  double point_radius() const { return point_radius_; }
  /// The documented tightness: every reported distance is at least the exact distance
  /// to the point balls minus this (h·√3, the cell diagonal).
  double tightness() const;

 private:
  std::vector<CellBall> cells_;
  std::vector<Node> nodes_;
  int depth_ = 0;
  std::size_t points_used_ = 0;
  double resolution_ = 0.02;
  double point_radius_ = 0.01;
};

}  // namespace kinsweep
