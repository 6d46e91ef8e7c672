// ssch_distance against the Wolfe reference (long double), plus metamorphic checks:
// swap A and B, rigid motion, radius additivity, witness consistency, certified lower
// bounds under iteration limits, warm start, determinism, and no allocation.
#include "kinsweep/distance/ssch_distance.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/distance/support.hpp"
#include "support/allocation_counter.hpp"
#include "support/scale.hpp"


namespace kinsweep {
namespace {

// ---------------------------------------------------------------- random pairs

enum class Shape { General, Single, Duplicates, Collinear, Coplanar, NearlyCoplanar, kCount };
enum class Placement { Separated, Touching, Overlapping, kCount };

const char* shape_name(Shape s) {
  static const char* names[] = {"general",   "single",   "duplicates",
                                "collinear", "coplanar", "nearly-coplanar"};
  return names[static_cast<int>(s)];
}

struct Pair {
  std::vector<Vec3> a, b;
  double ra = 0.0, rb = 0.0;
  Shape shape_a = Shape::General, shape_b = Shape::General;
  Placement placement = Placement::Separated;
  SschView va() const { return {a, ra}; }
  SschView vb() const { return {b, rb}; }
};

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Vec3 cube() { return Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)); }
  Vec3 unit() {
    Vec3 d;
    do d = cube();
    while (d.squaredNorm() < 1e-4 || d.squaredNorm() > 1.0);
    return d.normalized();
  }
  Mat3 rotation() { return Eigen::Quaterniond::UnitRandom().toRotationMatrix(); }

  std::vector<Vec3> set(int n, Shape shape, const Vec3& centre, double scale) {
    const Vec3 e1 = unit(), e2 = e1.unitOrthogonal(), e3 = e1.cross(e2);
    if (shape == Shape::Single) n = 1;
    std::vector<Vec3> pts;
    for (int i = 0; i < n; ++i) {
      switch (shape) {
        case Shape::Collinear:
          pts.push_back(centre + scale * uniform(-1, 1) * e1);
          break;
        case Shape::Coplanar:
          pts.push_back(centre + scale * (uniform(-1, 1) * e1 + uniform(-1, 1) * e2));
          break;
        case Shape::NearlyCoplanar:
          pts.push_back(centre + scale * (uniform(-1, 1) * e1 + uniform(-1, 1) * e2 +
                                          1e-9 * uniform(-1, 1) * e3));
          break;
        case Shape::Duplicates:
          if (i > 0 && uniform(0, 1) < 0.5) {
            pts.push_back(pts[integer(0, i - 1)]);
            break;
          }
          [[fallthrough]];
        default:
          pts.push_back(centre + scale * cube());
      }
    }
    return pts;
  }

  /// A random pair: sizes 1..max_n, each shape with equal probability, a random
  /// placement, and, by `variant`: plain, offset by 1e3, or scaled by 1e-4.
  Pair pair(int max_n, int variant) {
    Pair p;
    p.shape_a = static_cast<Shape>(integer(0, static_cast<int>(Shape::kCount) - 1));
    p.shape_b = static_cast<Shape>(integer(0, static_cast<int>(Shape::kCount) - 1));
    p.placement = static_cast<Placement>(integer(0, static_cast<int>(Placement::kCount) - 1));
    const double scale = variant == 2 ? 1e-4 : 1.0;
    const Vec3 offset = variant == 1 ? Vec3(Vec3(1e3, -1e3, 1e3) + cube()) : Vec3(Vec3::Zero());
    const Vec3 ca = offset + scale * 0.5 * cube();
    const Vec3 cb = p.placement == Placement::Overlapping ? ca + scale * 0.3 * cube()
                                                          : ca + scale * uniform(2.2, 4.0) * unit();
    // Flat sets are capped (collinear 6, planar 16 points): the Wolfe reference is slow on
    // large flat sets, and a segment's hull has only two extreme points anyway.
    auto size = [&](Shape s) {
      const int cap = s == Shape::Collinear ? 6 : s >= Shape::Coplanar ? 16 : max_n;
      return integer(1, std::min(max_n, cap));
    };
    p.a = set(size(p.shape_a), p.shape_a, ca, scale);
    p.b = set(size(p.shape_b), p.shape_b, cb, scale);
    if (p.placement == Placement::Touching) {
      // Slide B along the separating direction until the gap is δ (exact in exact
      // arithmetic: the separating plane moves with B).
      const ReferenceResult r = reference_hull_distance(p.a, p.b);
      if (r.distance > 0) {
        const Vec3 n = (r.closest_b - r.closest_a) / r.distance;
        const double deltas[] = {0.0, 1e-12, 1e-9, 1e-6, 1e-3};
        const double delta = deltas[integer(0, 4)] * scale;
        for (Vec3& q : p.b) q -= (r.distance - delta) * n;
      }
    }
    if (integer(0, 1)) p.ra = scale * uniform(0.0, 0.2), p.rb = scale * uniform(0.0, 0.2);
    return p;
  }

 private:
  std::mt19937_64 rng_;
};

/// Size of the Minkowski difference: max_ij |a_i − b_j| (at least 1e-6, for two
/// single points slid into contact). Rounding errors scale with it.
double pair_scale(const Pair& p) {
  double s = 0.0;
  for (const Vec3& a : p.a)
    for (const Vec3& b : p.b) s = std::max(s, (a - b).norm());
  return std::max(s, 1e-6);
}

/// Accuracy band: 1e-9 relative plus 1e-12 of the pair's size (the absolute error
/// inherent in double-precision coordinates of that size), plus twice the default
/// DistanceOptions::absolute_tolerance (1e-15), below which cores count as touching.
constexpr double kEps = std::numeric_limits<double>::epsilon();

double tolerance(double d, double scale) { return 1e-9 * d + 1e-12 * scale + 2e-15; }

double ssch_reference(const Pair& p, double* core = nullptr) {
  const double d = reference_hull_distance(p.a, p.b).distance;
  if (core) *core = d;
  return std::max(0.0, d - p.ra - p.rb);
}

/// Certified lower bound on the core distance from any direction n (A towards B):
/// min_j b_j·n̂ − max_i a_i·n̂, in long double. Independent of both algorithms.
double separation_along(const Pair& p, const Vec3& n) {
  using Real = long double;
  if (!(n.squaredNorm() > 0.0)) return -1e300;
  const Eigen::Matrix<Real, 3, 1> u = n.cast<Real>() / n.cast<Real>().norm();
  Real max_a = -1e300L, min_b = 1e300L;
  for (const Vec3& x : p.a) max_a = std::max(max_a, u.dot(x.cast<Real>()));
  for (const Vec3& x : p.b) min_b = std::min(min_b, u.dot(x.cast<Real>()));
  return static_cast<double>(min_b - max_a);
}

bool nearly_coplanar(const Pair& p) {
  return p.shape_a == Shape::NearlyCoplanar || p.shape_b == Shape::NearlyCoplanar;
}

// ---------------------------------------------------------------- accuracy

// The reference's closest points are convex combinations, so its distance is an upper
// bound U on the truth; a direction n gives a certified lower bound L(n). ssch_distance
// must lie in [L − tol, U + tol] for L from both its own and the reference's direction,
// and within tol of U. On nearly coplanar sets (1e-9 thick) the Wolfe reference stops
// early (up to ~3e-10·scale above the truth, see reference_distance_test.cpp); there
// ssch_distance must instead be certified by its own direction: L(n_gjk) >= d − tol.
TEST(SschDistance, MatchesReferenceOnRandomPairs) {
  Generator gen(0xd157a9ce);
  const int kPairs = testing::scaled(12000, 300);  // KINSWEEP_TEST_SCALE; bounds below are relative
  double worst_band = 0.0;                      // err / tol
  double worst_rel[3] = {}, worst_abs[3] = {};  // per variant: plain, offset 1e3, scale 1e-4
  double worst_cert[3] = {};  // per variant: (d − L)/d, d > 0.1·scale: certified error bound
  int counts[3][3] = {};      // [placement][status]
  int near_touch = 0, positive = 0, reference_loose = 0, flat_certified = 0;
  for (int t = 0; t < kPairs; ++t) {
    const Pair p = gen.pair(32, t % 3);
    const ReferenceResult ref = reference_hull_distance(p.a, p.b);
    const double core_ref = ref.distance;
    const double d_ref = std::max(0.0, core_ref - (p.ra + p.rb));
    const double s = pair_scale(p);
    const DistanceResult r = ssch_distance(p.va(), p.vb());
    counts[static_cast<int>(p.placement)][static_cast<int>(r.status)]++;
    SCOPED_TRACE(::testing::Message() << "pair " << t << " shapes " << shape_name(p.shape_a) << "/"
                                    << shape_name(p.shape_b) << " sizes " << p.a.size() << "/"
                                    << p.b.size() << " variant " << t % 3);
    ASSERT_NE(r.status, DistanceStatus::IterationLimit);
    const double tol = tolerance(core_ref, s);

    // Bracket [L, U] of the true core distance.
    double lower = -1e300;
    if (r.status != DistanceStatus::Overlap) lower = separation_along(p, r.direction);
    const double lower_gjk = lower;
    if (core_ref > 0) lower = std::max(lower, separation_along(p, ref.closest_b - ref.closest_a));
    EXPECT_LE(r.core_distance, core_ref + tol) << "above the reference's upper bound";
    EXPECT_GE(r.core_distance, lower - tol) << "below a certified lower bound";
    // d is (up to rounding) the distance of two points of the hulls, so d − L bounds the
    // error of d whatever the reference's own error.
    if (r.status != DistanceStatus::Overlap && core_ref > 0.1 * s)
      worst_cert[t % 3] = std::max(worst_cert[t % 3], (r.core_distance - lower) / r.core_distance);

    const double err = std::abs(r.core_distance - core_ref);
    if (!nearly_coplanar(p)) {
      EXPECT_LE(err, tol) << "core " << r.core_distance << " ref " << core_ref;
      EXPECT_LE(std::abs(r.distance - d_ref), tolerance(d_ref, s));
    } else {
      reference_loose += err > tol;
      // A direction tilted by θ certifies only d − θ·scale, and in double precision θ can
      // reach ~ε·scale/d; so this check bites for distances that are not tiny.
      const double cert_tol = tol + 64.0 * kEps * s * s / std::max(r.core_distance, 1e-300);
      if (r.status != DistanceStatus::Overlap && r.core_distance > tol) {
        EXPECT_GE(lower_gjk, r.core_distance - cert_tol)
            << "own direction does not certify the distance";
        flat_certified += lower_gjk >= r.core_distance - tol;
      }
    }
    if (!nearly_coplanar(p)) {
      worst_band = std::max(worst_band, err / tol);
      worst_abs[t % 3] = std::max(worst_abs[t % 3], err);
      if (core_ref > 1e-3 * s) worst_rel[t % 3] = std::max(worst_rel[t % 3], err / core_ref);
    }
    near_touch += core_ref < 1e-6 * s;

    // Certified lower bound, and distance/core consistency.
    EXPECT_LE(r.lower_bound, r.distance);
    EXPECT_LE(r.lower_bound, d_ref + tolerance(d_ref, s));
    EXPECT_GE(r.lower_bound, 0.0);
    EXPECT_EQ(r.distance, std::max(0.0, r.core_distance - (p.ra + p.rb)));

    // Witnesses lie in their SSCHs (point-to-hull reference; looser on nearly coplanar
    // sets, where that reference is only good to ~1e-10·scale); their gap is the
    // distance when it is positive.
    const double tol_w = 2e-12 * s + 2e-15;
    const double tol_in =
        p.shape_a == Shape::NearlyCoplanar || p.shape_b == Shape::NearlyCoplanar ? 1e-9 * s : tol_w;
    EXPECT_LE(reference_point_hull_distance(p.a, r.witness_a).distance, p.ra + tol_in);
    EXPECT_LE(reference_point_hull_distance(p.b, r.witness_b).distance, p.rb + tol_in);
    if (r.status == DistanceStatus::Overlap) {
      EXPECT_EQ(r.distance, 0.0);
      EXPECT_EQ(r.direction, Vec3::Zero());
      EXPECT_LE((r.witness_a - r.witness_b).norm(), tol_w);
    } else {
      EXPECT_NEAR(r.direction.norm(), 1.0, 1e-12);
      if (r.distance > 0) {
        ++positive;
        EXPECT_NEAR((r.witness_b - r.witness_a).norm(), r.distance, tol_w);
        EXPECT_GE((r.witness_b - r.witness_a).dot(r.direction), -tol_w);
      } else {
        EXPECT_NEAR((r.witness_b - r.witness_a).norm(), r.core_distance, tol_w);
      }
    }
  }
  // Hit-rate guards: every placement and outcome occurs often.
  const int kSep = static_cast<int>(Placement::Separated),
            kTouch = static_cast<int>(Placement::Touching),
            kOver = static_cast<int>(Placement::Overlapping);
  const int kConv = static_cast<int>(DistanceStatus::Converged),
            kOv = static_cast<int>(DistanceStatus::Overlap);
  EXPECT_GE(counts[kSep][kConv], kPairs / 4);
  EXPECT_GE(counts[kTouch][kConv], kPairs / 8);
  EXPECT_GE(counts[kOver][kOv], kPairs / 8);
  EXPECT_GE(near_touch, kPairs / 10);
  EXPECT_GE(positive, kPairs / 4);
  EXPECT_GE(flat_certified, kPairs / 20);
  std::printf(
      "[ssch_distance vs reference] %d pairs: separated %d/%d, touching %d/%d, overlapping %d/%d "
      "(converged/overlap), %d within 1e-6·scale\n"
      "  not nearly coplanar, plain / offset 1e3 / scale 1e-4: worst |Δd|/d = %.3g / %.3g / %.3g "
      "(d > 1e-3·scale), worst |Δd| = %.3g / %.3g / %.3g; worst |Δd|/tol = %.3g\n"
      "  certified: worst (d − L)/d = %.3g / %.3g / %.3g (d > 0.1·scale, L the best lower bound "
      "from a direction)\n"
      "  nearly coplanar: %d certified by their own direction, %d where the reference is looser "
      "than tol\n",
      kPairs, counts[kSep][kConv], counts[kSep][kOv], counts[kTouch][kConv], counts[kTouch][kOv],
      counts[kOver][kConv], counts[kOver][kOv], near_touch, worst_rel[0], worst_rel[1],
      worst_rel[2], worst_abs[0], worst_abs[1], worst_abs[2], worst_band, worst_cert[0],
      worst_cert[1], worst_cert[2], flat_certified, reference_loose);
}

TEST(SschDistance, KnownCases) {
  // Two unit cubes 0.5 apart along x, with radii 0.1 and 0.05.
  std::vector<Vec3> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  std::vector<Vec3> cube2 = cube;
  for (Vec3& p : cube2) p += Vec3(1.5, 0.2, -0.3);
  DistanceResult r = ssch_distance({cube, 0.1}, {cube2, 0.05});
  EXPECT_EQ(r.status, DistanceStatus::Converged);
  EXPECT_NEAR(r.core_distance, 0.5, 1e-15);
  EXPECT_NEAR(r.distance, 0.35, 1e-15);
  EXPECT_NEAR(r.direction.x(), 1.0, 1e-15);
  EXPECT_NEAR(r.witness_a.x(), 1.1, 1e-15);
  EXPECT_NEAR(r.witness_b.x(), 1.45, 1e-15);

  // A point inside a hull: overlap.
  const std::vector<Vec3> inside{Vec3(0.3, 0.4, 0.5)};
  r = ssch_distance({cube, 0.0}, {inside, 0.0});
  EXPECT_EQ(r.status, DistanceStatus::Overlap);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_LE((r.witness_a - inside[0]).norm(), 1e-15);

  // Two coincident points, two spheres.
  const std::vector<Vec3> p0{Vec3(1, 2, 3)}, p1{Vec3(1, 2, 7)};
  EXPECT_EQ(ssch_distance({p0, 0.5}, {p0, 0.5}).status, DistanceStatus::Overlap);
  r = ssch_distance({p0, 0.5}, {p1, 1.0});
  EXPECT_EQ(r.distance, 2.5);
  EXPECT_EQ(r.witness_a, Vec3(1, 2, 3.5));
  EXPECT_EQ(r.witness_b, Vec3(1, 2, 6));

  // Cores disjoint but closer than the radii: Converged with distance 0, core witnesses.
  r = ssch_distance({p0, 3.0}, {p1, 2.0});
  EXPECT_EQ(r.status, DistanceStatus::Converged);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_EQ(r.core_distance, 4.0);
  EXPECT_EQ(r.witness_a, p0[0]);
  EXPECT_EQ(r.witness_b, p1[0]);
  EXPECT_EQ(r.direction, Vec3(0, 0, 1));

  // Parallel capsules (closest points not unique): distance between the axes.
  const std::vector<Vec3> cap_a{Vec3(0, 0, 0), Vec3(2, 0, 0)},
      cap_b{Vec3(1, 0.7, 0), Vec3(3, 0.7, 0)};
  r = ssch_distance({cap_a, 0.2}, {cap_b, 0.3});
  EXPECT_NEAR(r.distance, 0.2, 1e-15);
  EXPECT_NEAR((r.witness_b - r.witness_a).norm(), 0.2, 1e-15);

  // Crossing segments at distance 1e-7 (capsule-like pair that peers get wrong).
  const std::vector<Vec3> seg_a{Vec3(-1, 0, 0), Vec3(1, 0, 0)},
      seg_b{Vec3(0, -1, 1e-7), Vec3(0, 1, 1e-7)};
  r = ssch_distance({seg_a, 0.0}, {seg_b, 0.0});
  EXPECT_NEAR(r.distance, 1e-7, 1e-20);

  // Empty input is rejected.
  EXPECT_THROW(ssch_distance({std::span<const Vec3>(), 0.0}, {p0, 0.0}), Error);
}

// ---------------------------------------------------------------- metamorphic

TEST(SschDistance, SwapIsMirrored) {
  Generator gen(0x5a4b);
  int mirrored = 0;
  for (int t = 0; t < 3000; ++t) {
    const Pair p = gen.pair(16, t % 3);
    const double s = pair_scale(p);
    const DistanceResult ab = ssch_distance(p.va(), p.vb());
    const DistanceResult ba = ssch_distance(p.vb(), p.va());
    SCOPED_TRACE(::testing::Message() << "pair " << t);
    EXPECT_NEAR(ab.distance, ba.distance, tolerance(ab.distance, s));
    EXPECT_EQ(ab.status, ba.status);
    EXPECT_LE((ab.witness_a - ba.witness_b).norm(), 1e-12 * s);
    EXPECT_LE((ab.witness_b - ba.witness_a).norm(), 1e-12 * s);
    if (ab.status != DistanceStatus::Overlap) {
      EXPECT_LE((ab.direction + ba.direction).norm(),
                1e-12 * s / std::max(ab.core_distance, 1e-300));
      ++mirrored;
    }
  }
  EXPECT_GE(mirrored, 1500);
}

TEST(SschDistance, RigidMotionInvariance) {
  Generator gen(0x7161d);
  double worst = 0.0;
  int directions = 0;
  for (int t = 0; t < 3000; ++t) {
    const Pair p = gen.pair(16, t % 3);
    const double s = pair_scale(p);
    Isometry X = Isometry::Identity();
    X.linear() = gen.rotation();
    X.translation() = 10.0 * gen.cube();
    Pair q = p;
    double coord = 0.0;
    for (Vec3& x : q.a) x = X * x, coord = std::max(coord, x.lpNorm<Eigen::Infinity>());
    for (Vec3& x : q.b) x = X * x, coord = std::max(coord, x.lpNorm<Eigen::Infinity>());
    // Moving the points rounds them by ~ε·|coordinates|: the problem itself changes by that.
    const double moved = 8.0 * std::numeric_limits<double>::epsilon() * coord;
    const DistanceResult r0 = ssch_distance(p.va(), p.vb());
    const DistanceResult r1 = ssch_distance(q.va(), q.vb());
    const double tol = tolerance(r0.distance, s) + moved;
    worst = std::max(worst, std::abs(r0.distance - r1.distance) / tol);
    EXPECT_NEAR(r0.distance, r1.distance, tol) << "pair " << t;
    if (r0.status != DistanceStatus::Overlap && r1.status != DistanceStatus::Overlap &&
        r0.core_distance > 1e3 * tol) {
      ++directions;
      EXPECT_LE((X.linear() * r0.direction - r1.direction).norm(), 10.0 * tol / r0.core_distance)
          << "pair " << t;
    }
  }
  EXPECT_GE(directions, 1500);
  std::printf("[rigid motion] worst |Δd|/tol = %.3g, %d directions compared\n", worst, directions);
}

TEST(SschDistance, RadiusAdditivity) {
  Generator gen(0x4ad1);
  int clamped = 0;
  for (int t = 0; t < 3000; ++t) {
    Pair p = gen.pair(16, t % 3);
    p.ra = p.rb = 0.0;
    const double s = pair_scale(p);
    const DistanceResult core = ssch_distance(p.va(), p.vb());
    // Radii up to a little more than the core distance, so both regimes occur.
    p.ra = gen.uniform(0.0, 0.7) * core.core_distance;
    p.rb = gen.uniform(0.0, 0.7) * core.core_distance;
    const DistanceResult r = ssch_distance(p.va(), p.vb());
    EXPECT_NEAR(r.distance, std::max(0.0, core.core_distance - p.ra - p.rb),
                tolerance(core.core_distance, s))
        << "pair " << t;
    EXPECT_EQ(r.core_distance, core.core_distance);
    if (core.status == DistanceStatus::Converged && r.distance == 0.0) {
      ++clamped;
      EXPECT_EQ(r.status, DistanceStatus::Converged);  // cores disjoint: not an overlap
      EXPECT_EQ(r.witness_a, core.witness_a);          // core witnesses
      EXPECT_EQ(r.witness_b, core.witness_b);
    }
  }
  EXPECT_GE(clamped, 300);
}

// ---------------------------------------------------------------- lower bound, limits

TEST(SschDistance, IterationLimitGivesCertifiedLowerBound) {
  Generator gen(0x11b);
  int limited = 0, positive_bounds = 0;
  const int pairs = testing::scaled(3000, 300);  // KINSWEEP_TEST_SCALE
  for (int t = 0; t < pairs; ++t) {
    const Pair p = gen.pair(32, t % 3);
    const double d_ref = ssch_reference(p);
    const double s = pair_scale(p);
    for (int k = 1; k <= 3; ++k) {
      DistanceOptions opt;
      opt.max_iterations = k;
      const DistanceResult r = ssch_distance(p.va(), p.vb(), opt);
      EXPECT_LE(r.iterations, k);
      EXPECT_LE(r.lower_bound, d_ref + 1e-14 * s) << "pair " << t << " k " << k;
      EXPECT_LE(r.lower_bound, r.distance);
      if (r.status == DistanceStatus::IterationLimit) {
        ++limited;
        positive_bounds += r.lower_bound > 0;
        EXPECT_EQ(r.distance, r.lower_bound);
      } else {
        EXPECT_NEAR(r.distance, d_ref, tolerance(d_ref, s));
      }
    }
  }
  EXPECT_GE(limited, pairs);
  EXPECT_GE(positive_bounds, pairs / 3);
  std::printf("[iteration limit 1..3] %d limited results, %d with a positive bound\n", limited,
              positive_bounds);
}

// ---------------------------------------------------------------- warm start, determinism

TEST(SschDistance, WarmStartGivesSameAnswer) {
  Generator gen(0x3a53);
  long cold_iterations = 0, warm_iterations = 0;
  for (int t = 0; t < 3000; ++t) {
    const Pair p = gen.pair(32, t % 3);
    const double s = pair_scale(p);
    // Previous cycle: the same pair, B slightly moved.
    Pair prev = p;
    const Mat3 R = Eigen::AngleAxisd(0.01, gen.unit()).toRotationMatrix();
    for (Vec3& x : prev.b) x = R * (x - p.b[0]) + p.b[0] + 0.01 * s * gen.cube();
    DistanceCache cache;
    ssch_distance(prev.va(), prev.vb(), {}, &cache);
    const DistanceResult warm = ssch_distance(p.va(), p.vb(), {}, &cache);
    const DistanceResult cold = ssch_distance(p.va(), p.vb());
    EXPECT_NEAR(warm.distance, cold.distance, tolerance(cold.distance, s)) << "pair " << t;
    // Overlap may be decided differently only for cores touching within rounding. On
    // 1e-9-thick sets that is the thickness scale: the direction, hence the core distance
    // near contact, is only good to ~ε·S²/d there (see the accuracy test; measured with
    // clang: a touching pair offset by 1e3, Overlap warm and 3.5e-11·S cold, the reference
    // 2.5e-11·S).
    if ((warm.status == DistanceStatus::Overlap) != (cold.status == DistanceStatus::Overlap)) {
      const double band = nearly_coplanar(p) ? 1e-9 * s : tolerance(0.0, s);
      double core_ref = 0.0;
      ssch_reference(p, &core_ref);
      EXPECT_LE(std::max(warm.core_distance, cold.core_distance), band)
          << "pair " << t << " shapes " << shape_name(p.shape_a) << "/" << shape_name(p.shape_b) << " warm "
          << static_cast<int>(warm.status) << " " << warm.core_distance << ", cold " << static_cast<int>(cold.status)
          << " " << cold.core_distance << ", reference " << core_ref;
    }
    if (warm.status != DistanceStatus::Overlap) {
      EXPECT_EQ(cache.direction, warm.direction);
    }
    cold_iterations += cold.iterations;
    warm_iterations += warm.iterations;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
  std::printf("[warm start] mean iterations cold %.2f, warm %.2f\n", cold_iterations / 3000.0,
              warm_iterations / 3000.0);
}

bool same_bits(const DistanceResult& x, const DistanceResult& y) {
  auto eq = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  auto eqv = [&](const Vec3& a, const Vec3& b) {
    return eq(a.x(), b.x()) && eq(a.y(), b.y()) && eq(a.z(), b.z());
  };
  return x.status == y.status && x.iterations == y.iterations && eq(x.distance, y.distance) &&
         eq(x.core_distance, y.core_distance) && eq(x.lower_bound, y.lower_bound) &&
         eqv(x.witness_a, y.witness_a) && eqv(x.witness_b, y.witness_b) &&
         eqv(x.direction, y.direction);
}

TEST(SschDistance, DeterministicBitForBit) {
  Generator gen(0xde7);
  for (int t = 0; t < 2000; ++t) {
    const Pair p = gen.pair(32, t % 3);
    DistanceCache c1, c2;
    c1.direction = c2.direction = gen.cube();
    const DistanceResult r1 = ssch_distance(p.va(), p.vb(), {}, &c1);
    const DistanceResult r2 = ssch_distance(p.va(), p.vb(), {}, &c2);
    EXPECT_TRUE(same_bits(r1, r2)) << "pair " << t;
    EXPECT_TRUE(same_bits(ssch_distance(p.va(), p.vb()), ssch_distance(p.va(), p.vb())))
        << "pair " << t;
  }
}

TEST(SschDistance, NeverAllocates) {
  Generator gen(0xa110c);
  std::vector<Pair> pairs;
  for (int t = 0; t < 500; ++t) pairs.push_back(gen.pair(32, t % 3));
  DistanceCache cache;
  double sum = 0.0;
  const long before = kinsweep::testing::allocations.load();
  for (const Pair& p : pairs) {
    sum += ssch_distance(p.va(), p.vb(), {}, &cache).distance;
    sum += ssch_distance(p.va(), p.vb()).distance;
  }
  EXPECT_EQ(kinsweep::testing::allocations.load() - before, 0);
  EXPECT_GT(sum, 0.0);
}

TEST(SupportMap, TransformedSupportMatchesMovedPoints) {
  Generator gen(0x5c);
  for (int t = 0; t < 500; ++t) {
    std::vector<Vec3> p_B = gen.set(gen.integer(1, 20), Shape::General, gen.cube(), 1.0);
    Isometry X_A_B = Isometry::Identity();
    X_A_B.linear() = gen.rotation();
    X_A_B.translation() = gen.cube();
    std::vector<Vec3> p_A;
    for (const Vec3& p : p_B) p_A.push_back(X_A_B * p);
    const PointSetSupport s_B{p_B};
    static_assert(SupportMap<PointSetSupport>);
    static_assert(SupportMap<TransformedSupport<PointSetSupport>>);
    const TransformedSupport<PointSetSupport> s_A{s_B, X_A_B};
    const Vec3 d = gen.cube();
    const Vec3 expected = PointSetSupport{p_A}.support(d);
    EXPECT_NEAR(d.dot(s_A.support(d)), d.dot(expected), 1e-12);
  }
}

}  // namespace
}  // namespace kinsweep
