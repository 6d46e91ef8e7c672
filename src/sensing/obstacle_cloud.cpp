#include "kinsweep/sensing/obstacle_cloud.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
/// Coordinates beyond this are not sensed points; the bound keeps every voxel
/// computation far from overflow (docs/sensing.md#representation).
constexpr double kMaxCoordinate = 1e9;
/// Voxel indices per axis of the Morton key (3·21 = 63 bits).
constexpr int kAxisBits = 21;
constexpr int kLeafCells = 4;
constexpr int kDigitBits = 11;

// Spreads the low 21 bits of x to every third bit (Morton interleave).
std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffffULL;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// Build buffers of the calling thread, reused frame after frame (the builder thread
/// of a snapshot buffer allocates only when a frame is larger than any before it).
struct BuildScratch {
  std::vector<std::uint64_t> keys, keys_tmp;
  std::vector<std::uint32_t> order, order_tmp;
  std::vector<double> fine;  // fallback: 3 voxel indices per point
  std::vector<Vec3> sorted;
};

BuildScratch& build_scratch() {
  thread_local BuildScratch s;
  return s;
}

double round_down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
double round_up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

/// The ball of one cell: centre = midpoint of the points' bounding box (so every point
/// is within half its diagonal, <= h·√3/2: the tightness proof), radius = farthest point
/// + point_radius, rounded up to cover the rounding of its own computation.
CellBall make_cell(const Vec3* p, std::size_t n, double point_radius) {
  Vec3 lo = p[0], hi = p[0];
  for (std::size_t i = 1; i < n; ++i) {
    lo = lo.cwiseMin(p[i]);
    hi = hi.cwiseMax(p[i]);
  }
  CellBall c;
  c.center = 0.5 * lo + 0.5 * hi;  // no overflow, unlike 0.5·(lo + hi)
  double max_sq = 0.0, max_l1 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p[i] - c.center;
    max_sq = std::max(max_sq, d.squaredNorm());
    max_l1 = std::max(max_l1, d.lpNorm<1>());
  }
  // |d|² has relative error <= 3ε, sqrt and the sum one each: 8ε covers them. Below
  // 1e-280 squares may underflow: the L1 norm (>= L2, no squares) bounds instead.
  const double core = max_sq >= 1e-280 ? std::sqrt(max_sq) : max_l1;
  c.radius = round_up((core + point_radius) * (1.0 + 8.0 * kEps));
  return c;
}

// LSD radix sort of (key, index) on the low `bits` bits of the keys.
void radix_sort(BuildScratch& s, std::size_t n, int bits) {
  if (bits <= 0) return;
  const int passes = (bits + kDigitBits - 1) / kDigitBits;
  const int width = (bits + passes - 1) / passes;
  const std::uint64_t mask = (std::uint64_t{1} << width) - 1;
  s.keys_tmp.resize(n);
  s.order_tmp.resize(n);
  std::array<std::uint32_t, (1u << kDigitBits)> count{};
  for (int pass = 0; pass < passes; ++pass) {
    const int shift = pass * width;
    std::fill(count.begin(), count.begin() + (mask + 1), 0u);
    for (std::size_t i = 0; i < n; ++i) ++count[(s.keys[i] >> shift) & mask];
    std::uint32_t sum = 0;
    for (std::uint64_t d = 0; d <= mask; ++d) {
      const std::uint32_t c = count[d];
      count[d] = sum;
      sum += c;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t pos = count[(s.keys[i] >> shift) & mask]++;
      s.keys_tmp[pos] = s.keys[i];
      s.order_tmp[pos] = s.order[i];
    }
    s.keys.swap(s.keys_tmp);
    s.order.swap(s.order_tmp);
  }
}

}  // namespace

double ObstacleCloud::tightness() const { return resolution_ * std::sqrt(3.0); }

ObstacleCloud ObstacleCloud::build(std::span<const Vec3> points, const CloudBuildOptions& options) {
  ObstacleCloud cloud;
  cloud.rebuild(points, options);
  return cloud;
}

void ObstacleCloud::rebuild(std::span<const Vec3> points, const CloudBuildOptions& options) {
  const double h = options.resolution;
  // Messages are built only on failure: a rebuild allocates nothing it need not.
  if (!(std::isfinite(h) && h > 0.0))
    throw Error("ObstacleCloud: resolution must be finite and > 0, got " + std::to_string(h));
  if (!(std::isfinite(options.point_radius) && options.point_radius >= 0.0))
    throw Error("ObstacleCloud: point_radius must be finite and >= 0, got " + std::to_string(options.point_radius));
  if (points.size() >= (std::size_t{1} << 32)) throw Error("ObstacleCloud: more than 2^32 points");

  // Validate everything before touching this object: a throw leaves it unchanged.
  const std::size_t n = points.size();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    if (!(std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate &&
          std::abs(p.z()) <= kMaxCoordinate)) {
      throw Error("ObstacleCloud: point " + std::to_string(i) + " is not finite or beyond 1e9 m");
    }
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }

  resolution_ = h;
  point_radius_ = options.point_radius;
  points_used_ = n;
  cells_.clear();
  nodes_.clear();
  depth_ = 0;
  if (n == 0) return;

  BuildScratch& s = build_scratch();
  s.keys.resize(n);
  s.order.resize(n);
  s.sorted.resize(n);
  const double inv_h = 1.0 / h;
  // Voxel index of a coordinate: floor((x − lo)·(1/h)), monotone in x, so every index
  // lies in [0, index(hi)]. The same expression decides every point's cell.
  const Vec3 extent_cells = ((hi - lo) * inv_h).array().floor().matrix();
  const double max_index = extent_cells.maxCoeff();

  const bool fallback = !(max_index < static_cast<double>(1u << kAxisBits));
  if (!fallback) {
    // Fast path: 63-bit Morton keys, radix sort, O(n). Morton order makes the cells of
    // a range of keys spatially compact, so the hierarchy splits ranges of the order.
    int axis_bits = 0;
    while (static_cast<double>(std::uint64_t{1} << axis_bits) <= max_index) ++axis_bits;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = points[i];
      const auto ix = static_cast<std::uint64_t>(std::floor((p.x() - lo.x()) * inv_h));
      const auto iy = static_cast<std::uint64_t>(std::floor((p.y() - lo.y()) * inv_h));
      const auto iz = static_cast<std::uint64_t>(std::floor((p.z() - lo.z()) * inv_h));
      s.keys[i] = spread(ix) | spread(iy) << 1 | spread(iz) << 2;
      s.order[i] = static_cast<std::uint32_t>(i);
    }
    radix_sort(s, n, 3 * axis_bits);
  } else {
    // Huge extent for the resolution (> 2^21 voxels on an axis): voxel indices as
    // doubles, ordered by a coarse Morton key and then the exact indices.
    s.fine.resize(3 * n);
    const double coarse = (static_cast<double>(1u << kAxisBits) - 1.0) / max_index;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t key = 0;
      for (int k = 0; k < 3; ++k) {
        const double f = std::floor((points[i][k] - lo[k]) * inv_h);
        s.fine[3 * i + k] = f;
        key |= spread(static_cast<std::uint64_t>(f * coarse)) << k;
      }
      s.keys[i] = key;
      s.order[i] = static_cast<std::uint32_t>(i);
    }
    const double* f = s.fine.data();
    std::sort(s.order.begin(), s.order.end(), [&](std::uint32_t a, std::uint32_t b) {
      if (s.keys[a] != s.keys[b]) return s.keys[a] < s.keys[b];
      for (int k = 0; k < 3; ++k)
        if (f[3 * a + k] != f[3 * b + k]) return f[3 * a + k] < f[3 * b + k];
      return a < b;
    });
    s.keys_tmp.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.keys_tmp[i] = s.keys[s.order[i]];
    s.keys.swap(s.keys_tmp);
  }
  for (std::size_t i = 0; i < n; ++i) s.sorted[i] = points[s.order[i]];

  // Cells: runs of one voxel in the sorted order.
  auto same_voxel = [&](std::size_t a, std::size_t b) {
    if (s.keys[a] != s.keys[b]) return false;
    if (!fallback) return true;
    const double* f = s.fine.data();
    const std::uint32_t ia = s.order[a], ib = s.order[b];
    return f[3 * ia] == f[3 * ib] && f[3 * ia + 1] == f[3 * ib + 1] && f[3 * ia + 2] == f[3 * ib + 2];
  };
  for (std::size_t b = 0; b < n;) {
    std::size_t e = b + 1;
    while (e < n && same_voxel(b, e)) ++e;
    cells_.push_back(make_cell(s.sorted.data() + b, e - b, point_radius_));
    b = e;
  }

  // Hierarchy: median split of the Morton-ordered cells; nodes in preorder, the left
  // child right after its parent. Boxes hold the cell balls, rounded outward.
  const int n_cells = static_cast<int>(cells_.size());
  nodes_.reserve(static_cast<std::size_t>(2 * ((n_cells + kLeafCells - 1) / kLeafCells)));
  struct Builder {
    ObstacleCloud& c;
    int build(int begin, int count, int level) {
      const int index = static_cast<int>(c.nodes_.size());
      c.nodes_.emplace_back();
      c.depth_ = std::max(c.depth_, level);
      Node node;
      node.begin = begin;
      node.count = count;
      if (count <= kLeafCells) {
        node.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
        node.hi = -node.lo;
        for (int i = begin; i < begin + count; ++i) {
          const CellBall& b = c.cells_[i];
          for (int k = 0; k < 3; ++k) {
            node.lo[k] = std::min(node.lo[k], round_down(b.center[k] - b.radius));
            node.hi[k] = std::max(node.hi[k], round_up(b.center[k] + b.radius));
          }
        }
      } else {
        const int half = count / 2;
        node.left = build(begin, half, level + 1);
        node.right = build(begin + half, count - half, level + 1);
        const Node& l = c.nodes_[node.left];
        const Node& r = c.nodes_[node.right];
        node.lo = l.lo.cwiseMin(r.lo);
        node.hi = l.hi.cwiseMax(r.hi);
      }
      c.nodes_[index] = node;
      return index;
    }
  };
  Builder{*this}.build(0, n_cells, 1);
}

}  // namespace kinsweep
