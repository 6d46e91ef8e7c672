// Micro-benchmark: exact SSCH distance, kinsweep::ssch_distance against Bullet's
// btGjkPairDetector (double precision build), side by side on the same random pairs.
// Not part of the CMake build. Build and run from the repository root:
/*
    g++ -O3 -DNDEBUG -std=c++20 -DBT_USE_DOUBLE_PRECISION -I include -I /usr/include/eigen3 \
        -I /usr/include/bullet bench/distance_micro.cpp src/distance/ssch_distance.cpp \
        -lBulletCollision-float64 -lLinearMath-float64 -o /tmp/distance_micro && /tmp/distance_micro
*/
// Without Bullet, add -DKINSWEEP_BENCH_NO_BULLET and drop the Bullet flags.
//
// Pairs: centres uniform in [-1,1]³, points uniform in a ball of radius 0.3 around the
// centre, SSCH radius uniform in [0.01, 0.1]. Figures:
//   pass   — mean ns per query over one pass through all pairs (best of 7 passes);
//   median — per pair, best of 7 timings of 64 repeated queries; median over pairs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "kinsweep/distance/ssch_distance.hpp"

#ifndef KINSWEEP_BENCH_NO_BULLET
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <memory>
#endif

using kinsweep::Vec3;
using Clock = std::chrono::steady_clock;

namespace {

struct Pair {
  std::vector<Vec3> a, b;
  double ra = 0, rb = 0;
};

std::vector<Pair> make_pairs(int n_points, int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), ur(0.01, 0.1);
  auto in_ball = [&] {
    Vec3 p;
    do p = Vec3(u(rng), u(rng), u(rng));
    while (p.squaredNorm() > 1.0);
    return p;
  };
  std::vector<Pair> pairs(count);
  for (Pair& p : pairs) {
    const Vec3 ca(u(rng), u(rng), u(rng)), cb(u(rng), u(rng), u(rng));
    for (int i = 0; i < n_points; ++i) p.a.push_back(ca + 0.3 * in_ball());
    for (int i = 0; i < n_points; ++i) p.b.push_back(cb + 0.3 * in_ball());
    p.ra = ur(rng);
    p.rb = ur(rng);
  }
  return pairs;
}

volatile double g_sink = 0.0;

// f(i) runs query i and returns its distance. Returns {pass mean ns, median ns}.
template <class F>
std::pair<double, double> time_queries(int count, F&& f) {
  double best_pass = 1e300;
  for (int run = 0; run < 7; ++run) {
    double sum = 0.0;
    const auto t0 = Clock::now();
    for (int i = 0; i < count; ++i) sum += f(i);
    const auto t1 = Clock::now();
    g_sink = g_sink + sum;
    best_pass =
        std::min(best_pass, std::chrono::duration<double, std::nano>(t1 - t0).count() / count);
  }
  constexpr int kRepeat = 64;
  std::vector<double> per_pair(count);
  for (int i = 0; i < count; ++i) {
    double best = 1e300;
    for (int run = 0; run < 7; ++run) {
      double sum = 0.0;
      const auto t0 = Clock::now();
      for (int k = 0; k < kRepeat; ++k) sum += f(i);
      const auto t1 = Clock::now();
      g_sink = g_sink + sum;
      best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / kRepeat);
    }
    per_pair[i] = best;
  }
  std::nth_element(per_pair.begin(), per_pair.begin() + count / 2, per_pair.end());
  return {best_pass, per_pair[count / 2]};
}

}  // namespace

int main() {
  constexpr int kPairs = 2000;
  std::mt19937_64 rng(20240601);
  std::printf("%-6s %-22s %10s %10s %8s %10s\n", "points", "method", "pass ns", "median ns",
              "iters", "max |Δd|");
  for (int n : {1, 8, 32}) {
    const std::vector<Pair> pairs = make_pairs(n, kPairs, rng);
    std::vector<double> d_ref(kPairs);
    double iters = 0.0;
    for (int i = 0; i < kPairs; ++i) {
      const auto r = kinsweep::ssch_distance({pairs[i].a, pairs[i].ra}, {pairs[i].b, pairs[i].rb});
      d_ref[i] = r.distance;
      iters += r.iterations;
    }

    const auto cold = time_queries(kPairs, [&](int i) {
      return kinsweep::ssch_distance({pairs[i].a, pairs[i].ra}, {pairs[i].b, pairs[i].rb}).distance;
    });
    std::vector<kinsweep::DistanceCache> caches(kPairs);
    for (int i = 0; i < kPairs; ++i)
      kinsweep::ssch_distance({pairs[i].a, pairs[i].ra}, {pairs[i].b, pairs[i].rb}, {}, &caches[i]);
    double warm_iters = 0.0;
    for (int i = 0; i < kPairs; ++i) {
      kinsweep::DistanceCache c = caches[i];
      warm_iters +=
          kinsweep::ssch_distance({pairs[i].a, pairs[i].ra}, {pairs[i].b, pairs[i].rb}, {}, &c)
              .iterations;
    }
    const auto warm = time_queries(kPairs, [&](int i) {
      kinsweep::DistanceCache c = caches[i];  // same seed every repetition
      return kinsweep::ssch_distance({pairs[i].a, pairs[i].ra}, {pairs[i].b, pairs[i].rb}, {}, &c)
          .distance;
    });
    std::printf("%-6d %-22s %10.1f %10.1f %8.2f %10s\n", n, "kinsweep cold", cold.first,
                cold.second, iters / kPairs, "-");
    std::printf("%-6d %-22s %10.1f %10.1f %8.2f %10s\n", n, "kinsweep warm start", warm.first,
                warm.second, warm_iters / kPairs, "-");

#ifndef KINSWEEP_BENCH_NO_BULLET
    std::vector<std::unique_ptr<btConvexHullShape>> shapes_a, shapes_b;
    auto make_shape = [](const std::vector<Vec3>& pts, double r) {
      auto s = std::make_unique<btConvexHullShape>();
      for (const Vec3& p : pts) s->addPoint(btVector3(p.x(), p.y(), p.z()), false);
      s->recalcLocalAabb();
      s->setMargin(r);
      return s;
    };
    for (const Pair& p : pairs) {
      shapes_a.push_back(make_shape(p.a, p.ra));
      shapes_b.push_back(make_shape(p.b, p.rb));
    }
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    auto bullet = [&](int i) {
      btGjkPairDetector detector(shapes_a[i].get(), shapes_b[i].get(), &simplex, &epa);
      btGjkPairDetector::ClosestPointInput input;
      input.m_transformA.setIdentity();
      input.m_transformB.setIdentity();
      btPointCollector out;
      detector.getClosestPoints(input, out, nullptr);
      return std::max(0.0, static_cast<double>(out.m_distance));
    };
    double max_diff = 0.0;
    for (int i = 0; i < kPairs; ++i) max_diff = std::max(max_diff, std::abs(bullet(i) - d_ref[i]));
    const auto bt = time_queries(kPairs, bullet);
    char diff[32];
    std::snprintf(diff, sizeof diff, "%.2e", max_diff);
    std::printf("%-6d %-22s %10.1f %10.1f %8s %10s\n", n, "Bullet btGjkPairDetector", bt.first,
                bt.second, "-", diff);
    std::printf("%-6d %-22s %10.2f %10.2f\n", n, "speed-up (cold)", bt.first / cold.first,
                bt.second / cold.second);
#endif
  }
  return 0;
}
