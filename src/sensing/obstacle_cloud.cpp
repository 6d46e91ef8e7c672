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
  // Fast path: packed voxel index -> cell id (open addressing), and the cells' keys
  // and boxes, in first-seen order.
  std::vector<std::uint64_t> table_key;
  std::vector<std::uint32_t> table_id;
  std::vector<std::uint64_t> cell_key;
  std::vector<Vec3> cell_lo, cell_hi;
};

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // Morton keys use 63 bits

std::size_t slot(std::uint64_t key, int log2_capacity) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> (64 - log2_capacity));
}

void table_insert(BuildScratch& s, std::uint64_t key, std::uint32_t id, int log2_capacity) {
  const std::size_t mask = (std::size_t{1} << log2_capacity) - 1;
  std::size_t i = slot(key, log2_capacity);
  while (s.table_key[i] != kEmpty) i = (i + 1) & mask;
  s.table_key[i] = key;
  s.table_id[i] = id;
}

void table_reset(BuildScratch& s, int log2_capacity) {
  s.table_key.assign(std::size_t{1} << log2_capacity, kEmpty);
  s.table_id.resize(std::size_t{1} << log2_capacity);
  for (std::uint32_t id = 0; id < s.cell_key.size(); ++id) table_insert(s, s.cell_key[id], id, log2_capacity);
}

/// Radius of a ball about `center` holding balls of radius point_radius about points
/// whose largest squared distance is max_sq, rounded up.
double cell_radius(double max_sq, double point_radius) {
  // |d|² has relative error <= 3ε, sqrt and the sum one each: 8ε covers them. Squares
  // of components below 1e-154 may underflow: 1e-153 m covers what they lose.
  const double core = std::sqrt(max_sq) + 1e-153;
  return std::nextafter((core + point_radius) * (1.0 + 8.0 * kEps), std::numeric_limits<double>::infinity());
}

BuildScratch& build_scratch() {
  thread_local BuildScratch s;
  return s;
}

double round_down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
double round_up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

/// The ball of one cell from its points' bounding box [lo, hi]: centre = the box's
/// midpoint, radius = the distance to the box's farthest corner + point_radius, rounded
/// up. Every point lies in the box, so every point ball is inside, and the radius is at
/// most half the voxel diagonal + point_radius (the tightness proof). The box is known
/// after one pass; the farthest point itself would need a second pass over the points.
CellBall box_cell(const Vec3& lo, const Vec3& hi, double point_radius) {
  CellBall c;
  c.center = 0.5 * lo + 0.5 * hi;  // no overflow, unlike 0.5·(lo + hi)
  // Per axis the larger of the two computed gaps: every point's gap to the centre on
  // that axis is at most it (before rounding, which cell_radius covers).
  const Vec3 e = (hi - c.center).cwiseMax(c.center - lo);
  c.radius = cell_radius(e.squaredNorm(), point_radius);
  return c;
}

CellBall make_cell(const Vec3* p, std::size_t n, double point_radius) {
  Vec3 lo = p[0], hi = p[0];
  for (std::size_t i = 1; i < n; ++i) {
    lo = lo.cwiseMin(p[i]);
    hi = hi.cwiseMax(p[i]);
  }
  return box_cell(lo, hi, point_radius);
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

  // One pass validates every point and hashes it into its voxel. Nothing of this object changes before the pass is through: a throw
  // leaves it as it was.
  const std::size_t n = points.size();
  auto bad = [&](const Vec3& p) {
    return !(std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate && std::abs(p.z()) <= kMaxCoordinate);
  };
  auto throw_bad = [](std::size_t i) {
    throw Error("ObstacleCloud: point " + std::to_string(i) + " is not finite or beyond 1e9 m");
  };
  BuildScratch& s = build_scratch();
  const double inv_h = 1.0 / h;
  bool fallback = false;
  if (n > 0) {
    if (bad(points[0])) throw_bad(0);
    // Fast path, O(n), one sequential pass over the points: voxel indices on the fixed
    // grid of multiples of h (the cells of a static scene stay put from frame to frame),
    // relative to the first point's voxel and packed 21 bits per axis into a key, into an
    // open-addressing hash table of cells (consecutive points of a depth frame mostly
    // share a voxel: one compare). Each cell accumulates its points' box.
    constexpr double kIndexLimit = 4503599627370496.0;  // 2^52: floor through int64 is exact
    constexpr std::int64_t kReach = std::int64_t{1} << (kAxisBits - 1);  // ±2^20 voxels
    auto voxel = [&](double x, std::int64_t& v) {
      const double f = x * inv_h;
      if (!(std::abs(f) < kIndexLimit)) return false;  // also a NaN or infinite coordinate
      v = static_cast<std::int64_t>(f);
      v -= static_cast<double>(v) > f;  // floor
      return true;
    };
    std::int64_t base[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) fallback |= !voxel(points[0][k], base[k]);
    if (fallback)  // validated here: the pass below does not run
      for (std::size_t j = 0; j < n; ++j)
        if (bad(points[j])) throw_bad(j);
    s.cell_key.clear();
    s.cell_lo.clear();
    s.cell_hi.clear();
    int log2_capacity = 12;
    table_reset(s, log2_capacity);
    // The current run of points in one voxel accumulates its box locally; the cell's
    // box is updated when the run ends (a depth row crosses a voxel every few points).
    std::uint64_t last_key = kEmpty;
    std::uint32_t id = 0;
    Vec3 run_lo = Vec3::Zero(), run_hi = Vec3::Zero();
    auto flush = [&] {
      if (last_key == kEmpty) return;
      s.cell_lo[id] = s.cell_lo[id].cwiseMin(run_lo);
      s.cell_hi[id] = s.cell_hi[id].cwiseMax(run_hi);
    };
    for (std::size_t i = 0; i < n && !fallback; ++i) {
      const Vec3& p = points[i];
      if (bad(p)) throw_bad(i);
      // floor(x/h) − base + 2^20 in [0, 2^21): the same expression for every point,
      // monotone in p.
      std::uint64_t key = 0;
      for (int k = 0; k < 3; ++k) {
        std::int64_t v = 0;
        const bool ok = voxel(p[k], v);
        v -= base[k];
        if (!ok || v < -kReach || v >= kReach) {
          fallback = true;  // the cloud spans more than 2^20 voxels from its first point
          break;
        }
        key |= static_cast<std::uint64_t>(v + kReach) << (kAxisBits * k);
      }
      if (fallback) {
        for (std::size_t j = i + 1; j < n; ++j)
          if (bad(points[j])) throw_bad(j);
        break;
      }
      if (key == last_key) {
        run_lo = run_lo.cwiseMin(p);
        run_hi = run_hi.cwiseMax(p);
        continue;
      }
      flush();
      last_key = key;
      run_lo = run_hi = p;
      const std::size_t mask = (std::size_t{1} << log2_capacity) - 1;
      std::size_t j = slot(key, log2_capacity);
      while (s.table_key[j] != kEmpty && s.table_key[j] != key) j = (j + 1) & mask;
      if (s.table_key[j] == key) {
        id = s.table_id[j];
      } else {
        id = static_cast<std::uint32_t>(s.cell_key.size());
        s.cell_key.push_back(key);
        s.cell_lo.push_back(p);
        s.cell_hi.push_back(p);
        s.table_key[j] = key;
        s.table_id[j] = id;
        if (2 * s.cell_key.size() > (std::size_t{1} << log2_capacity)) table_reset(s, ++log2_capacity);
      }
    }
    if (!fallback) flush();
  }

  resolution_ = h;
  point_radius_ = options.point_radius;
  points_used_ = n;
  cells_.clear();
  nodes_.clear();
  depth_ = 0;
  if (n == 0) return;

  if (!fallback) {
    // The cells sorted by the Morton code of their voxel, relative to the lowest voxel
    // index on each axis (the keys are distinct: the order is unique). Morton order makes
    // the cells of a range of codes spatially compact, so the hierarchy splits ranges of it.
    const std::size_t n_cells = s.cell_key.size();
    constexpr std::uint64_t kAxisMask = (std::uint64_t{1} << kAxisBits) - 1;
    std::uint64_t low[3] = {kAxisMask, kAxisMask, kAxisMask}, high[3] = {0, 0, 0};
    for (const std::uint64_t key : s.cell_key)
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t v = key >> (kAxisBits * k) & kAxisMask;
        low[k] = std::min(low[k], v);
        high[k] = std::max(high[k], v);
      }
    const std::uint64_t span = std::max({high[0] - low[0], high[1] - low[1], high[2] - low[2]});
    s.keys.resize(n_cells);
    for (std::size_t c = 0; c < n_cells; ++c) {
      const std::uint64_t key = s.cell_key[c];
      s.keys[c] = spread((key & kAxisMask) - low[0]) | spread((key >> kAxisBits & kAxisMask) - low[1]) << 1 |
                  spread((key >> (2 * kAxisBits) & kAxisMask) - low[2]) << 2;
    }
    s.order.resize(n_cells);
    std::iota(s.order.begin(), s.order.end(), 0u);
    int axis_bits = 0;
    while ((std::uint64_t{1} << axis_bits) <= span) ++axis_bits;
    radix_sort(s, n_cells, 3 * axis_bits);
    cells_.resize(n_cells);
    for (std::size_t j = 0; j < n_cells; ++j) {
      const std::uint32_t c = s.order[j];
      cells_[j] = box_cell(s.cell_lo[c], s.cell_hi[c], point_radius_);
    }
  } else {
    // Huge extent for the resolution: voxel indices (on a grid anchored at the cloud's
    // lowest corner) as doubles, ordered by a coarse Morton key and then the exact
    // indices; a cell is a run of equal indices.
    Vec3 lo = points[0], hi = points[0];
    for (const Vec3& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double max_index = ((hi - lo) * inv_h).array().floor().maxCoeff();
    s.keys.resize(n);
    s.order.resize(n);
    s.sorted.resize(n);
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
    for (std::size_t i = 0; i < n; ++i) s.sorted[i] = points[s.order[i]];
    auto same_voxel = [&](std::size_t a, std::size_t b) {
      const std::uint32_t ia = s.order[a], ib = s.order[b];
      return f[3 * ia] == f[3 * ib] && f[3 * ia + 1] == f[3 * ib + 1] && f[3 * ia + 2] == f[3 * ib + 2];
    };
    for (std::size_t b = 0; b < n;) {
      std::size_t e = b + 1;
      while (e < n && same_voxel(b, e)) ++e;
      cells_.push_back(make_cell(s.sorted.data() + b, e - b, point_radius_));
      b = e;
    }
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
