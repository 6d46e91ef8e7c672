#include "kinsweep/geometry/pieces.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "kinsweep/geometry/principal_axes.hpp"

namespace kinsweep {
namespace {

// The box of `points` along the orthonormal columns of `axes`, padded by a relative
// margin for the rounding of the dot products and of mapping corners back.
OrientedBox box_along(std::span<const Vec3> points, const Mat3& axes) {
  OrientedBox b;
  b.axes = axes;
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  double scale = 0.0;
  for (const Vec3& p : points) {
    const Vec3 x = axes.transpose() * p;
    lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  const Vec3 mid = 0.5 * (lo + hi);
  b.center = axes * mid;
  const double pad = 1e-12 * (1.0 + scale);
  b.lo = (lo - mid).array() - pad;
  b.hi = (hi - mid).array() + pad;
  return b;
}

double volume(const OrientedBox& b) { return (b.hi - b.lo).prod(); }

// The edges at points[0] to its three nearest points, when they are mutually orthogonal:
// the axes of a box given by its corners.
bool edge_axes(std::span<const Vec3> points, Mat3& axes) {
  if (points.size() < 4) return false;
  std::array<std::pair<double, Vec3>, 3> nearest;
  nearest.fill({INFINITY, Vec3::Zero()});
  for (std::size_t k = 1; k < points.size(); ++k) {
    const Vec3 e = points[k] - points[0];
    const double n = e.squaredNorm();
    if (!(n > 0.0)) continue;
    if (n < nearest[2].first) {
      nearest[2] = {n, e};
      std::sort(nearest.begin(), nearest.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    }
  }
  if (!std::isfinite(nearest[2].first)) return false;
  for (int i = 0; i < 3; ++i) axes.col(i) = nearest[static_cast<std::size_t>(i)].second.normalized();
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(axes.col(i).dot(axes.col(j))) > 1e-9) return false;
  // Orthonormal to rounding: re-orthogonalise so box_along's transposes are inverses.
  const Vec3 x = axes.col(0), y = (axes.col(1) - axes.col(1).dot(x) * x).normalized();
  axes.col(0) = x, axes.col(1) = y, axes.col(2) = x.cross(y);
  return true;
}

}  // namespace

OrientedBox tight_box(std::span<const Vec3> points) {
  OrientedBox best = box_along(points, Mat3::Identity());
  const auto consider = [&](const Mat3& axes) {
    const OrientedBox b = box_along(points, axes);
    if (volume(b) < volume(best)) best = b;
  };
  if (points.size() >= 2) {
    Mat3 pca = principal_axes(points);
    pca.col(2) = pca.col(0).cross(pca.col(1));  // right-handed
    consider(pca);
  }
  Mat3 edges;
  if (edge_axes(points, edges)) consider(edges);
  return best;
}

std::vector<Ssch> split_into_pieces(SschView v, double max_extent, int max_pieces) {
  std::vector<Ssch> pieces;
  if (v.points.empty() || !(max_extent > 0.0) || !std::isfinite(max_extent) || max_pieces < 2) return pieces;
  const OrientedBox box = tight_box(v.points);
  const Vec3 extent = box.hi - box.lo;
  if (!extent.allFinite() || extent.maxCoeff() <= max_extent) return pieces;
  // Cells per axis; the edge grows by 10 % until they fit the limit.
  std::array<int, 3> n{};
  for (double edge = max_extent;; edge *= 1.1) {
    for (int i = 0; i < 3; ++i) n[static_cast<std::size_t>(i)] = std::max(1, static_cast<int>(std::ceil(extent[i] / edge)));
    if (static_cast<long>(n[0]) * n[1] * n[2] <= max_pieces) break;
  }
  // Cell boundaries by one expression, so neighbours share theirs exactly: the cells tile
  // [lo, hi] in box coordinates. Mapping a corner back rounds by a few ulps of the
  // coordinates, which the pad on the radius covers.
  const auto cut = [&](int axis, int k) {
    const auto a = static_cast<std::size_t>(axis);
    return k == n[a] ? box.hi[axis] : box.lo[axis] + extent[axis] * (static_cast<double>(k) / n[a]);
  };
  double scale = box.center.cwiseAbs().maxCoeff() + extent.norm();
  const double radius = v.radius + 1e-12 * (1.0 + scale);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        Ssch piece;
        piece.radius = radius;
        for (int c = 0; c < 8; ++c) {
          const Vec3 local(cut(0, i + (c & 1)), cut(1, j + ((c >> 1) & 1)), cut(2, k + ((c >> 2) & 1)));
          piece.points.push_back(box.center + box.axes * local);
        }
        pieces.push_back(std::move(piece));
      }
  return pieces;
}

}  // namespace kinsweep
