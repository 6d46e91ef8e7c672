#include "kinsweep/sensing/cloud_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"

namespace kinsweep {
namespace {

bool finite(const Vec3& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

/// The self bodies bucketed on a coarse grid over the union of their boxes (grown by
/// the padding): a point far from every body costs one box test, a point near them a
/// box test per body of its bucket, and only points inside a body's box the exact test.
class SelfBuckets {
 public:
  SelfBuckets(std::span<const Ssch> bodies, double padding) : bodies_(bodies), padding_(padding) {
    lo_ = Vec3::Constant(std::numeric_limits<double>::infinity());
    hi_ = -lo_;
    box_lo_.reserve(bodies.size());
    box_hi_.reserve(bodies.size());
    double mean_size = 0.0;
    for (const Ssch& b : bodies) {
      Vec3 l = b.points[0], h = b.points[0];
      for (const Vec3& p : b.points) l = l.cwiseMin(p), h = h.cwiseMax(p);
      // Grown by a relative margin as well: the box test only culls, it must never
      // cull a point the exact test would remove.
      const double grow = (b.radius + padding) * (1.0 + 1e-9) + 1e-9 * (l.cwiseAbs().maxCoeff() + h.cwiseAbs().maxCoeff());
      l.array() -= grow;
      h.array() += grow;
      box_lo_.push_back(l);
      box_hi_.push_back(h);
      lo_ = lo_.cwiseMin(l);
      hi_ = hi_.cwiseMax(h);
      mean_size += (h - l).maxCoeff();
    }
    cache_.resize(bodies.size());
    outside_.resize(bodies.size());
    if (bodies.empty()) return;
    mean_size /= static_cast<double>(bodies.size());
    // Buckets about half a body's size, at most 64 per axis: most lists hold one body or none.
    for (int k = 0; k < 3; ++k) {
      dims_[k] = std::clamp(static_cast<int>(2.0 * (hi_[k] - lo_[k]) / std::max(mean_size, 1e-9)), 1, 64);
      scale_[k] = dims_[k] / std::max(hi_[k] - lo_[k], 1e-300);
    }
    const int n_buckets = dims_[0] * dims_[1] * dims_[2];
    start_.assign(static_cast<std::size_t>(n_buckets) + 1, 0);
    // Two passes (count, fill): CSR lists of the bodies overlapping each bucket.
    for (int pass = 0; pass < 2; ++pass) {
      for (int bi = 0; bi < static_cast<int>(bodies.size()); ++bi) {
        int a[3], e[3];
        for (int k = 0; k < 3; ++k) {
          a[k] = bucket(box_lo_[bi][k], k);
          e[k] = bucket(box_hi_[bi][k], k);
        }
        for (int x = a[0]; x <= e[0]; ++x)
          for (int y = a[1]; y <= e[1]; ++y)
            for (int z = a[2]; z <= e[2]; ++z) {
              const int cell = (x * dims_[1] + y) * dims_[2] + z;
              if (pass == 0) {
                ++start_[cell + 1];
              } else {
                list_[fill_[cell]++] = bi;
              }
            }
      }
      if (pass == 0) {
        for (int c = 0; c < n_buckets; ++c) start_[c + 1] += start_[c];
        list_.resize(start_[n_buckets]);
        fill_.assign(start_.begin(), start_.end() - 1);
      }
    }
  }

  /// True when p is within the padding of some body. Points of a depth image come
  /// in rows: the body that removed the previous point is tried first, and GJK is warm
  /// started from that body's last direction.
  bool near(const Vec3& p) const {
    if (bodies_.empty()) return false;
    if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
    // Within the padding of the last point removed by GJK, by the triangle inequality:
    // d(p) <= |p − a| + d(a) (a 1e-9 margin for the rounding of both).
    if (anchor_d_ >= 0.0 && ((p - anchor_).norm() + anchor_d_) * (1.0 + 1e-9) <= padding_) return true;
    if (last_ >= 0 && within(last_, p)) return true;
    const int cell = (bucket(p.x(), 0) * dims_[1] + bucket(p.y(), 1)) * dims_[2] + bucket(p.z(), 2);
    for (int i = start_[cell]; i < start_[cell + 1]; ++i) {
      const int bi = list_[i];
      if (bi != last_ && within(bi, p)) {
        last_ = bi;
        return true;
      }
    }
    return false;
  }

 private:
  bool within(int bi, const Vec3& p) const {
    if ((p.array() < box_lo_[bi].array()).any() || (p.array() > box_hi_[bi].array()).any()) return false;
    const Ssch& b = bodies_[bi];
    // Outside the padding by the triangle inequality from this body's last point that GJK
    // found outside: d(p) >= d(q) − |p − q| (a 1e-9 margin for the rounding of both).
    // Such a point is kept, so an error here could only keep a point, never drop one.
    Outside& o = outside_[bi];
    if (o.distance > 0.0 && ((p - o.point).norm() + padding_) * (1.0 + 1e-9) < o.distance) return false;
    // A vertex within the padding decides without GJK (its distance bounds the hull's
    // from above), with a relative margin for its rounding.
    const double reach = b.radius + padding_;
    for (const Vec3& v : b.points)
      if ((v - p).squaredNorm() * (1.0 + 1e-12) <= reach * reach) return true;
    const DistanceResult r = ssch_distance(b.view(), SschView{std::span<const Vec3>(&p, 1), 0.0}, {}, &cache_[bi]);
    if (!(r.distance <= padding_)) {
      if (r.distance > padding_) o = {p, r.distance};
      return false;
    }
    anchor_ = p;
    anchor_d_ = r.distance;
    return true;
  }

  int bucket(double x, int k) const {
    return std::clamp(static_cast<int>((x - lo_[k]) * scale_[k]), 0, dims_[k] - 1);
  }

  std::span<const Ssch> bodies_;
  double padding_;
  Vec3 lo_, hi_;
  int dims_[3] = {1, 1, 1};
  double scale_[3] = {0, 0, 0};
  std::vector<Vec3> box_lo_, box_hi_;
  std::vector<int> start_, list_, fill_;
  mutable std::vector<DistanceCache> cache_;
  struct Outside {
    Vec3 point = Vec3::Zero();
    double distance = 0.0;  ///< its distance to the body; 0: none yet
  };
  mutable std::vector<Outside> outside_;
  mutable int last_ = -1;
  mutable Vec3 anchor_ = Vec3::Zero();
  mutable double anchor_d_ = -1.0;
};

}  // namespace

namespace {

void validate(const CloudFilter& filter) {
  require(std::isfinite(filter.self_padding) && filter.self_padding >= 0.0,
          "filter_cloud: self_padding must be finite and >= 0, got " + std::to_string(filter.self_padding));
  if (filter.region) {
    require(filter.region->X_cloud_box.matrix().allFinite(), "filter_cloud: region pose is not finite");
    require(filter.region->half_extents.allFinite() && (filter.region->half_extents.array() >= 0.0).all(),
            "filter_cloud: region half_extents must be finite and >= 0");
  }
  if (filter.ground) {
    const GroundFilter& g = *filter.ground;
    require(g.normal.allFinite() && std::abs(g.normal.norm() - 1.0) <= 1e-6,
            "filter_cloud: ground normal must be a finite unit vector");
    require(std::isfinite(g.offset) && std::isfinite(g.height), "filter_cloud: ground offset and height must be finite");
  }
  for (std::size_t i = 0; i < filter.self_bodies.size(); ++i) {
    const Ssch& b = filter.self_bodies[i];
    bool ok = !b.points.empty() && std::isfinite(b.radius) && b.radius >= 0.0;
    for (const Vec3& p : b.points) ok = ok && finite(p);
    require(ok, "filter_cloud: self body " + std::to_string(i) +
                    " must have points, all finite, and a finite radius >= 0");
  }
}

/// One pass over the points: transform (unless the input is already in the cloud's
/// frame), then every filter. The cheap tests are evaluated without branches and the
/// output written at a cursor that only advances for a kept point: the NaN holes and
/// region edges of a depth frame come in runs a branch predictor misses.
constexpr double kMax = std::numeric_limits<double>::max();

template <bool kTransform>
CloudFilterStats run_filter(std::span<const Vec3> in, const Isometry& X_cloud_in, const CloudFilter& filter,
                            std::vector<Vec3>& out) {
  const SelfBuckets self(filter.self_bodies, filter.self_padding);
  const Mat3 R = X_cloud_in.linear();
  const Vec3 t = X_cloud_in.translation();
  Mat3 R_box = Mat3::Identity();
  Vec3 t_box = Vec3::Zero(), half = Vec3::Constant(std::numeric_limits<double>::infinity());
  if (filter.region) {
    const Isometry X_box_cloud = filter.region->X_cloud_box.inverse(Eigen::Isometry);
    R_box = X_box_cloud.linear();
    t_box = X_box_cloud.translation();
    half = filter.region->half_extents;
  }
  // Without a ground filter the level is −∞: no finite point is at or below it.
  const Vec3 g_normal = filter.ground ? filter.ground->normal : Vec3::UnitZ();
  const double g_offset = filter.ground ? filter.ground->offset : 0.0;
  const double g_height = filter.ground ? filter.ground->height : -std::numeric_limits<double>::infinity();

  CloudFilterStats stats;
  stats.points_in = in.size();
  out.resize(in.size());
  Vec3* cursor = out.data();
  std::size_t non_finite = 0, outside = 0, low = 0, own = 0;
  double range_sq = 0.0;
  // The matrices as scalars: Eigen's fixed-size products spill them in this loop.
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2), r20 = R(2, 0),
               r21 = R(2, 1), r22 = R(2, 2), tx = t.x(), ty = t.y(), tz = t.z();
  const double b00 = R_box(0, 0), b01 = R_box(0, 1), b02 = R_box(0, 2), b10 = R_box(1, 0), b11 = R_box(1, 1),
               b12 = R_box(1, 2), b20 = R_box(2, 0), b21 = R_box(2, 1), b22 = R_box(2, 2), bx = t_box.x(), by = t_box.y(),
               bz = t_box.z(), hx = half.x(), hy = half.y(), hz = half.z();
  const double gx = g_normal.x(), gy = g_normal.y(), gz = g_normal.z();
  for (const Vec3& p_in : in) {
    const double x = p_in.x(), y = p_in.y(), z = p_in.z();
    const bool fin = std::abs(x) <= kMax && std::abs(y) <= kMax && std::abs(z) <= kMax;
    double px = x, py = y, pz = z;
    if constexpr (kTransform) {
      px = r00 * x + r01 * y + r02 * z + tx;
      py = r10 * x + r11 * y + r12 * z + ty;
      pz = r20 * x + r21 * y + r22 * z + tz;
    }
    // Without a region the half extents are infinite: every finite point is inside.
    const bool inside = std::abs(b00 * px + b01 * py + b02 * pz + bx) <= hx &&
                        std::abs(b10 * px + b11 * py + b12 * pz + by) <= hy &&
                        std::abs(b20 * px + b21 * py + b22 * pz + bz) <= hz;
    // The old filter's expression, negated: a NaN is "above", but it is counted non-finite.
    const bool above = !(gx * px + gy * py + gz * pz - g_offset <= g_height);
    const double r2 = x * x + y * y + z * z;
    range_sq = std::max(range_sq, fin ? r2 : 0.0);
    non_finite += !fin;
    outside += fin & !inside;
    low += fin & inside & !above;
    bool keep = fin & inside & above;
    const Vec3 p(px, py, pz);
    if (keep && self.near(p)) {
      ++own;
      keep = false;
    }
    *cursor = p;
    cursor += keep;
  }
  out.resize(static_cast<std::size_t>(cursor - out.data()));
  stats.non_finite = non_finite;
  stats.outside_region = outside;
  stats.ground = low;
  stats.self_filtered = own;
  stats.points_used = out.size();
  stats.input_range = range_sq > 0.0 ? std::nextafter(std::sqrt(range_sq) * (1.0 + 4.0 * std::numeric_limits<double>::epsilon()),
                                                      std::numeric_limits<double>::infinity())
                                     : 0.0;
  return stats;
}

}  // namespace

CloudFilterStats filter_cloud(std::span<const Vec3> in, const CloudFilter& filter, std::vector<Vec3>& out) {
  validate(filter);
  return run_filter<false>(in, Isometry::Identity(), filter, out);
}

CloudFilterStats filter_cloud(std::span<const Vec3> in, const Isometry& X_cloud_in, const CloudFilter& filter,
                              std::vector<Vec3>& out) {
  require(X_cloud_in.matrix().allFinite(), "filter_cloud: X_cloud_in is not finite");
  validate(filter);
  return run_filter<true>(in, X_cloud_in, filter, out);
}

}  // namespace kinsweep
