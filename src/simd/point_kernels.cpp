// The point kernels (kinsweep/simd/point_kernels.hpp). With Highway this file is
// compiled once per instruction set (hwy/foreach_target.h includes it again for each);
// the scalar path, the dispatch and the target control are compiled once.
//
// Bit-identical results on every target rest on three things:
// - the same operations in the same order: a dot product is ((x·x' + y·y') + z·z'), a
//   matrix row likewise, then the translation added;
// - no FMA contraction: this file is built with -ffp-contract=off, so a·b + c stays two
//   roundings on targets that have FMA too;
// - maxima and minima, which are exact, and index ties broken by the lowest index.
#include "kinsweep/simd/point_kernels.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

// The scalar path, once: Highway includes this file again for each target.
#ifndef KINSWEEP_SIMD_SCALAR_KERNELS
#define KINSWEEP_SIMD_SCALAR_KERNELS
static_assert(sizeof(kinsweep::Vec3) == 3 * sizeof(double), "Vec3 arrays must be x, y, z interleaved");

namespace kinsweep::simd {
namespace scalar {

// Each scalar kernel can start at any point with the state of the points before it, so
// the SIMD kernels finish their last partial block with it.

inline void scan(const double* p, std::size_t begin, std::size_t n, const double* d, double& best_score,
                 std::size_t& best, double* e) {
  const double x0 = p[0], y0 = p[1], z0 = p[2];
  for (std::size_t i = begin; i < n; ++i) {
    const double qx = p[3 * i] - x0, qy = p[3 * i + 1] - y0, qz = p[3 * i + 2] - z0;
    const double s = d[0] * qx + d[1] * qy + d[2] * qz;
    if (s > best_score) best_score = s, best = i;
    if (e) e[0] = std::max(e[0], std::abs(qx)), e[1] = std::max(e[1], std::abs(qy)), e[2] = std::max(e[2], std::abs(qz));
  }
}

inline void box(const double* p, std::size_t begin, std::size_t n, double* lo, double* hi) {
  for (std::size_t i = begin; i < n; ++i)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[3 * i + k]), hi[k] = std::max(hi[k], p[3 * i + k]);
}

inline double max_squared_distance(const double* p, std::size_t begin, std::size_t n, const double* c, double r2) {
  for (std::size_t i = begin; i < n; ++i) {
    const double x = p[3 * i] - c[0], y = p[3 * i + 1] - c[1], z = p[3 * i + 2] - c[2];
    r2 = std::max(r2, x * x + y * y + z * z);
  }
  return r2;
}

// One input point of arc_points(): writes its points at out, returns how many.
inline int arc_point(const ArcMaps& maps, const Vec3& p, Vec3* out, ArcPoints& r) {
  const Vec3& a = maps.axis;
  const double dot = a.x() * p.x() + a.y() * p.y() + a.z() * p.z();
  const double cx = dot * a.x(), cy = dot * a.y(), cz = dot * a.z();
  const double ex = p.x() - cx, ey = p.y() - cy, ez = p.z() - cz;
  const double rho2 = ex * ex + ey * ey + ez * ez;
  if (maps.all_centres || (maps.axis_test && rho2 <= 1e-24 * (cx * cx + cy * cy + cz * cz))) {
    const Vec3 c(cx, cy, cz);
    out[0] = maps.bound ? Vec3(maps.R * c + maps.t) : c;
    r.centre_rho2 = std::max(r.centre_rho2, rho2);
    return 1;
  }
  for (int i = 0; i < maps.count; ++i) {
    const double* m = maps.m[i].data();  // column-major: m[3·col + row]
    for (int row = 0; row < 3; ++row)
      out[i][row] = m[row] * p.x() + m[3 + row] * p.y() + m[6 + row] * p.z() + maps.t[row];
  }
  r.mapped_rho2 = std::max(r.mapped_rho2, rho2);
  return maps.count;
}

inline void arc_points(const ArcMaps& maps, const Vec3* in, std::size_t begin, std::size_t n, Vec3* out,
                       ArcPoints& r) {
  for (std::size_t k = begin; k < n; ++k) r.count += arc_point(maps, in[k], out + r.count, r);
}

// The three nearest so far, nearest first, and their squared distances.
struct Nearest {
  double d[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                 std::numeric_limits<double>::infinity()};
  std::size_t* at;

  inline void offer(double e, std::size_t k) {
    if (e < d[0]) {
      d[2] = d[1], at[2] = at[1], d[1] = d[0], at[1] = at[0], d[0] = e, at[0] = k;
    } else if (e < d[1]) {
      d[2] = d[1], at[2] = at[1], d[1] = e, at[1] = k;
    } else if (e < d[2]) {
      d[2] = e, at[2] = k;
    }
  }
};

inline void nearest_three(const double* x, const double* y, const double* z, std::size_t begin, std::size_t n,
                          const Vec3& p, Nearest& near) {
  for (std::size_t k = begin; k < n; ++k) {
    const double ex = x[k] - p.x(), ey = y[k] - p.y(), ez = z[k] - p.z();
    near.offer(ex * ex + ey * ey + ez * ez, k);
  }
}

inline void affine_points(const Mat3& M, const Vec3* t, std::size_t count, const Vec3* in, std::size_t begin,
                          std::size_t n, Vec3* out) {
  const double* m = M.data();  // column-major: m[3·col + row]
  for (std::size_t k = begin; k < n; ++k) {
    const Vec3& p = in[k];
    for (std::size_t i = 0; i < count; ++i)
      for (int row = 0; row < 3; ++row)
        out[k * count + i][row] = m[row] * p.x() + m[3 + row] * p.y() + m[6 + row] * p.z() + t[i][row];
  }
}

}  // namespace scalar
}  // namespace kinsweep::simd
#endif  // KINSWEEP_SIMD_SCALAR_KERNELS

#if KINSWEEP_HAVE_HWY
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/point_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace kinsweep::simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
constexpr std::size_t kMaxLanes = hn::MaxLanes(D());

// The target this copy is compiled for: what the dispatch chose.
std::int64_t Target() { return HWY_TARGET; }

// Dot product of three lane vectors with a constant vector, as the scalar path orders it.
HWY_INLINE V dot3(V ax, V ay, V az, V x, V y, V z) {
  return hn::Add(hn::Add(hn::Mul(ax, x), hn::Mul(ay, y)), hn::Mul(az, z));
}

HWY_INLINE double max_lane(D d, V v) { return hn::GetLane(hn::MaxOfLanes(d, v)); }

int SupportScan(const double* p, std::size_t n, const double* dir, double* extent) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  const V x0 = hn::Set(d, p[0]), y0 = hn::Set(d, p[1]), z0 = hn::Set(d, p[2]);
  const V dx = hn::Set(d, dir[0]), dy = hn::Set(d, dir[1]), dz = hn::Set(d, dir[2]);
  V best = hn::Zero(d), index = hn::Zero(d), ex = hn::Zero(d), ey = ex, ez = ex;
  V lane_index = hn::Iota(d, 0.0);  // indices as doubles: exact below 2^53
  const V step = hn::Set(d, static_cast<double>(N));
  // From p_0 itself, which scores exactly ±0 and never beats the best (>= 0): so a set of
  // a multiple of N points, the common case, leaves no tail.
  std::size_t i = 0;
  for (; i + N <= n; i += N) {
    V x, y, z;
    hn::LoadInterleaved3(d, p + 3 * i, x, y, z);
    x = hn::Sub(x, x0), y = hn::Sub(y, y0), z = hn::Sub(z, z0);
    const V s = dot3(dx, dy, dz, x, y, z);
    const auto better = hn::Gt(s, best);
    best = hn::IfThenElse(better, s, best);
    index = hn::IfThenElse(better, lane_index, index);
    lane_index = hn::Add(lane_index, step);
    if (extent) ex = hn::Max(ex, hn::Abs(x)), ey = hn::Max(ey, hn::Abs(y)), ez = hn::Max(ez, hn::Abs(z));
  }
  // The best lane, the lowest index among equal scores: the scalar scan's choice. Lanes
  // that never found a positive score hold index 0.
  double best_score = 0.0, e[3] = {0.0, 0.0, 0.0};
  std::size_t best_i = 0;
  if (i > 0) {
    HWY_ALIGN double score[kMaxLanes], at[kMaxLanes];
    hn::Store(best, d, score);
    hn::Store(index, d, at);
    for (std::size_t l = 0; l < N; ++l) {
      const auto k = static_cast<std::size_t>(at[l]);
      if (score[l] > best_score || (score[l] == best_score && score[l] > 0.0 && k < best_i)) best_score = score[l], best_i = k;
    }
    if (extent) e[0] = max_lane(d, ex), e[1] = max_lane(d, ey), e[2] = max_lane(d, ez);
  }
  // The last partial block the scalar way, from the blocks' state.
  scalar::scan(p, std::max<std::size_t>(i, 1), n, dir, best_score, best_i, extent ? e : nullptr);
  if (extent) *extent = e[0] + e[1] + e[2];
  return static_cast<int>(best_i);
}

void Box(const double* p, std::size_t n, double* lo, double* hi) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = p[k];
  std::size_t i = 0;
  if (n >= N) {
    V lx = hn::Set(d, p[0]), ly = hn::Set(d, p[1]), lz = hn::Set(d, p[2]);
    V hx = lx, hy = ly, hz = lz;
    for (; i + N <= n; i += N) {
      V x, y, z;
      hn::LoadInterleaved3(d, p + 3 * i, x, y, z);
      lx = hn::Min(lx, x), ly = hn::Min(ly, y), lz = hn::Min(lz, z);
      hx = hn::Max(hx, x), hy = hn::Max(hy, y), hz = hn::Max(hz, z);
    }
    lo[0] = hn::GetLane(hn::MinOfLanes(d, lx)), lo[1] = hn::GetLane(hn::MinOfLanes(d, ly));
    lo[2] = hn::GetLane(hn::MinOfLanes(d, lz));
    hi[0] = max_lane(d, hx), hi[1] = max_lane(d, hy), hi[2] = max_lane(d, hz);
  }
  scalar::box(p, i, n, lo, hi);
}

double MaxSquaredDistance(const double* p, std::size_t n, const double* c) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  const V cx = hn::Set(d, c[0]), cy = hn::Set(d, c[1]), cz = hn::Set(d, c[2]);
  V r2 = hn::Zero(d);
  std::size_t i = 0;
  for (; i + N <= n; i += N) {
    V x, y, z;
    hn::LoadInterleaved3(d, p + 3 * i, x, y, z);
    x = hn::Sub(x, cx), y = hn::Sub(y, cy), z = hn::Sub(z, cz);
    r2 = hn::Max(r2, dot3(x, y, z, x, y, z));
  }
  return scalar::max_squared_distance(p, i, n, c, i > 0 ? max_lane(d, r2) : 0.0);
}

// One map M·p + t on a block: row r is ((m_r0·x + m_r1·y) + m_r2·z) + t_r, as the scalar
// path computes it.
struct MapLanes {
  V m[9];
  HWY_INLINE void set(D d, const Mat3& M) {
    for (int j = 0; j < 9; ++j) m[j] = hn::Set(d, M.data()[j]);  // column-major
  }
  HWY_INLINE void apply(const V* t, V x, V y, V z, V& ox, V& oy, V& oz) const {
    ox = hn::Add(dot3(m[0], m[3], m[6], x, y, z), t[0]);
    oy = hn::Add(dot3(m[1], m[4], m[7], x, y, z), t[1]);
    oz = hn::Add(dot3(m[2], m[5], m[8], x, y, z), t[2]);
  }
};

void ArcPointsKernel(const ArcMaps& maps, const Vec3* in, std::size_t n, Vec3* out, ArcPoints& r) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  std::size_t k = 0;
  if (!maps.all_centres && n >= N) {
    const std::size_t count = static_cast<std::size_t>(maps.count);
    const V ax = hn::Set(d, maps.axis.x()), ay = hn::Set(d, maps.axis.y()), az = hn::Set(d, maps.axis.z());
    const V tiny = hn::Set(d, 1e-24);
    const V t[3] = {hn::Set(d, maps.t.x()), hn::Set(d, maps.t.y()), hn::Set(d, maps.t.z())};
    MapLanes one;  // Circ1: its one map stays in registers
    if (count == 1) one.set(d, maps.m[0]);
    V mapped = hn::Set(d, -1.0);
    HWY_ALIGN double block[3 * kMaxLanes];
    for (; k + N <= n; k += N) {
      V x, y, z;
      hn::LoadInterleaved3(d, in[k].data(), x, y, z);
      const V dot = dot3(ax, ay, az, x, y, z);
      const V cx = hn::Mul(dot, ax), cy = hn::Mul(dot, ay), cz = hn::Mul(dot, az);
      const V ex = hn::Sub(x, cx), ey = hn::Sub(y, cy), ez = hn::Sub(z, cz);
      const V rho2 = dot3(ex, ey, ez, ex, ey, ez);
      // A point on the axis becomes its centre: that block goes the scalar way.
      if (maps.axis_test && !hn::AllFalse(d, hn::Le(rho2, hn::Mul(tiny, dot3(cx, cy, cz, cx, cy, cz))))) {
        scalar::arc_points(maps, in, k, k + N, out, r);
        continue;
      }
      mapped = hn::Max(mapped, rho2);
      Vec3* dst = out + r.count;
      V ox, oy, oz;
      if (count == 1) {
        one.apply(t, x, y, z, ox, oy, oz);
        hn::StoreInterleaved3(ox, oy, oz, d, dst->data());
      } else {
        for (std::size_t i = 0; i < count; ++i) {
          MapLanes mi;
          mi.set(d, maps.m[i]);
          mi.apply(t, x, y, z, ox, oy, oz);
          hn::StoreInterleaved3(ox, oy, oz, d, block);
          for (std::size_t l = 0; l < N; ++l) dst[l * count + i] = Vec3(block[3 * l], block[3 * l + 1], block[3 * l + 2]);
        }
      }
      r.count += static_cast<int>(N * count);
    }
    r.mapped_rho2 = std::max(r.mapped_rho2, max_lane(d, mapped));
  }
  // The last partial block the scalar way.
  scalar::arc_points(maps, in, k, n, out, r);
}

void AffinePoints(const Mat3& M, const Vec3* t, std::size_t count, const Vec3* in, std::size_t n, Vec3* out) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  MapLanes map;
  map.set(d, M);
  HWY_ALIGN double block[3 * kMaxLanes];
  std::size_t k = 0;
  for (; k + N <= n; k += N) {
    V x, y, z;
    hn::LoadInterleaved3(d, in[k].data(), x, y, z);
    for (std::size_t i = 0; i < count; ++i) {
      const V ti[3] = {hn::Set(d, t[i].x()), hn::Set(d, t[i].y()), hn::Set(d, t[i].z())};
      V ox, oy, oz;
      map.apply(ti, x, y, z, ox, oy, oz);
      if (count == 1) {
        hn::StoreInterleaved3(ox, oy, oz, d, out[k].data());
        continue;
      }
      hn::StoreInterleaved3(ox, oy, oz, d, block);
      for (std::size_t l = 0; l < N; ++l)
        out[(k + l) * count + i] = Vec3(block[3 * l], block[3 * l + 1], block[3 * l + 2]);
    }
  }
  scalar::affine_points(M, t, count, in, k, n, out);
}

void NearestThree(const double* x, const double* y, const double* z, std::size_t n, const Vec3& p,
                  scalar::Nearest& near) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  const V px = hn::Set(d, p.x()), py = hn::Set(d, p.y()), pz = hn::Set(d, p.z());
  HWY_ALIGN double block[kMaxLanes];
  std::size_t k = 0;
  for (; k + N <= n; k += N) {
    const V ex = hn::Sub(hn::LoadU(d, x + k), px), ey = hn::Sub(hn::LoadU(d, y + k), py);
    const V ez = hn::Sub(hn::LoadU(d, z + k), pz);
    const V e = dot3(ex, ey, ez, ex, ey, ez);
    // No point of the block nearer than the third nearest: the selection would pass over
    // every one of them.
    if (hn::AllFalse(d, hn::Lt(e, hn::Set(d, near.d[2])))) continue;
    hn::Store(e, d, block);
    for (std::size_t l = 0; l < N; ++l) near.offer(block[l], k + l);
  }
  scalar::nearest_three(x, y, z, k, n, p, near);
}

}  // namespace HWY_NAMESPACE
}  // namespace kinsweep::simd
HWY_AFTER_NAMESPACE();
#endif  // KINSWEEP_HAVE_HWY

#if !KINSWEEP_HAVE_HWY || HWY_ONCE
namespace kinsweep::simd {

#if KINSWEEP_HAVE_HWY
HWY_EXPORT(SupportScan);
HWY_EXPORT(Box);
HWY_EXPORT(MaxSquaredDistance);
HWY_EXPORT(ArcPointsKernel);
HWY_EXPORT(AffinePoints);
HWY_EXPORT(NearestThree);
HWY_EXPORT(Target);
#endif

namespace {

// The scalar path pinned (set_target("scalar")), or the only one.
std::atomic<bool> pinned_scalar{!KINSWEEP_HAVE_HWY};

bool use_scalar() { return pinned_scalar.load(std::memory_order_relaxed); }

}  // namespace

int support_scan(const Vec3* p, std::size_t n, const Vec3& d, double* extent) {
#if KINSWEEP_HAVE_HWY
  if (!use_scalar()) return HWY_DYNAMIC_DISPATCH(SupportScan)(p->data(), n, d.data(), extent);
#endif
  double best_score = 0.0, e[3] = {0.0, 0.0, 0.0};
  std::size_t best = 0;
  scalar::scan(p->data(), 1, n, d.data(), best_score, best, extent ? e : nullptr);
  if (extent) *extent = e[0] + e[1] + e[2];
  return static_cast<int>(best);
}

void box(const Vec3* p, std::size_t n, Vec3& lo, Vec3& hi) {
#if KINSWEEP_HAVE_HWY
  if (!use_scalar()) return HWY_DYNAMIC_DISPATCH(Box)(p->data(), n, lo.data(), hi.data());
#endif
  lo = hi = p[0];
  scalar::box(p->data(), 1, n, lo.data(), hi.data());
}

double max_squared_distance(const Vec3* p, std::size_t n, const Vec3& c) {
  if (n == 0) return 0.0;
#if KINSWEEP_HAVE_HWY
  if (!use_scalar()) return HWY_DYNAMIC_DISPATCH(MaxSquaredDistance)(p->data(), n, c.data());
#endif
  return scalar::max_squared_distance(p->data(), 0, n, c.data(), 0.0);
}

ArcPoints arc_points(const ArcMaps& maps, const Vec3* in, std::size_t n, Vec3* out) {
  ArcPoints r;
#if KINSWEEP_HAVE_HWY
  if (!use_scalar()) {
    HWY_DYNAMIC_DISPATCH(ArcPointsKernel)(maps, in, n, out, r);
    return r;
  }
#endif
  scalar::arc_points(maps, in, 0, n, out, r);
  return r;
}

void affine_points(const Mat3& M, const Vec3* t, int count, const Vec3* in, std::size_t n, Vec3* out) {
  const auto c = static_cast<std::size_t>(count);
#if KINSWEEP_HAVE_HWY
  if (!use_scalar()) return HWY_DYNAMIC_DISPATCH(AffinePoints)(M, t, c, in, n, out);
#endif
  scalar::affine_points(M, t, c, in, 0, n, out);
}

double nearest_three(const double* x, const double* y, const double* z, std::size_t n, const Vec3& p,
                     std::size_t nearest[3]) {
  nearest[0] = nearest[1] = nearest[2] = 0;
  scalar::Nearest near{.at = nearest};
#if KINSWEEP_HAVE_HWY
  if (!use_scalar()) {
    HWY_DYNAMIC_DISPATCH(NearestThree)(x, y, z, n, p, near);
    return near.d[0];
  }
#endif
  scalar::nearest_three(x, y, z, 0, n, p, near);
  return near.d[0];
}

std::vector<std::string> targets() {
  std::vector<std::string> names;
#if KINSWEEP_HAVE_HWY
  const std::string now = target();
  hwy::SetSupportedTargetsForTest(0);  // the CPU's own set, not a pinned one
  for (const std::int64_t t : hwy::SupportedAndGeneratedTargets())
    if (t != HWY_SCALAR && t != HWY_EMU128) names.emplace_back(hwy::TargetName(t));  // "scalar" is ours
  if (now != "scalar") set_target(now);  // restore what was pinned
#endif
  names.emplace_back("scalar");
  return names;
}

std::string target() {
#if KINSWEEP_HAVE_HWY
  if (!use_scalar()) return hwy::TargetName(HWY_DYNAMIC_DISPATCH(Target)());
#endif
  return "scalar";
}

bool set_target(const std::string& name) {
  if (name == "scalar") {
    pinned_scalar = true;
    return true;
  }
#if KINSWEEP_HAVE_HWY
  if (name.empty()) {
    hwy::SetSupportedTargetsForTest(0);
    pinned_scalar = false;
    return true;
  }
  hwy::SetSupportedTargetsForTest(0);
  for (const std::int64_t t : hwy::SupportedAndGeneratedTargets())
    if (name == hwy::TargetName(t)) {
      hwy::SetSupportedTargetsForTest(t);
      pinned_scalar = false;
      return true;
    }
  return false;
#else
  return name.empty();
#endif
}

}  // namespace kinsweep::simd
#endif  // !KINSWEEP_HAVE_HWY || HWY_ONCE
