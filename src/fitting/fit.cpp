#include "kinsweep/fitting/fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "fit_descent.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/fitting/mesh_hull.hpp"
#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/fitting/ssch_volume.hpp"

namespace kinsweep {

double point_hull_distance(std::span<const Vec3> points, const Vec3& x) {
  const SschView a{std::span<const Vec3>(&x, 1), 0.0};
  const SschView b{points, 0.0};
  const DistanceResult d = ssch_distance(a, b);
  if (d.status == DistanceStatus::Overlap) return 0.0;
  if (d.status == DistanceStatus::Converged) {
    // The witness is an explicit convex combination of the points, so its distance
    // to x bounds the true distance from above (up to one rounding of the norm).
    return std::max(d.core_distance, (d.witness_b - x).norm());
  }
  return reference_point_hull_distance(points, x).distance;
}

namespace {

/// max over check[order...] of d(x, conv(points)); stops as soon as the running maximum
/// exceeds `cutoff` (the partial maximum is then still a lower bound of the full one).
/// `worst` receives the index (into check) of the maximiser.
/// With `stop_at_cutoff`, it also stops once the maximum reaches `cutoff` (a move that
/// does not lower the radius is rejected after one query).
double required_radius(std::span<const Vec3> points, std::span<const Vec3> check, double cutoff,
                       std::size_t* worst = nullptr, std::size_t first = 0, bool stop_at_cutoff = false) {
  double r = 0.0;
  std::size_t arg = first;
  const std::size_t n = check.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (first + k) % n;  // the previous maximiser first: early exits
    const double d = point_hull_distance(points, check[i]);
    if (d > r) {
      r = d;
      arg = i;
    }
    if (r > cutoff || (stop_at_cutoff && r >= cutoff)) break;
  }
  if (worst) *worst = arg;
  return r;
}

/// Volume estimate of V(r; points) for ranking moves of the radius-only improvement:
/// Steiner's formula without the mean-curvature term, vol + area·r + 4/3·π·r³.
double volume_score(std::span<const Vec3> points, double r) {
  HullMeasures h = hull_measures(points);
  h.mean = 0.0;
  return ssch_volume(h, r);
}

/// Lazy greedy removal on the hull vertices H. Removing a point only shrinks the hull,
/// so each candidate's cost (the required radius without it) can only grow as points
/// are removed: a cost computed at an earlier step is a lower bound, and a candidate
/// whose fresh cost is still the smallest in the queue is the exact greedy choice.
/// Returns the removal order of hull indices (down to one point left); the greedy set of
/// M points is the hull without the first n − M removed ones.
std::vector<std::size_t> greedy_order(const std::vector<Vec3>& hull, std::size_t max_points, int* evaluations) {
  const std::size_t n = hull.size();
  std::vector<char> alive(n, 1);
  std::vector<std::size_t> order;
  std::vector<Vec3> dropped;  // removed hull vertices: the only ones outside conv(kept)
  std::vector<Vec3> trial;
  trial.reserve(n);
  dropped.reserve(n);

  struct Entry {
    double cost;
    std::size_t index;
    std::size_t stamp;  // step at which cost is exact; SIZE_MAX: a lower bound only
    bool operator<(const Entry& o) const {  // min-heap on cost, ties by index
      return cost != o.cost ? cost > o.cost : index > o.index;
    }
  };
  constexpr std::size_t kBound = std::numeric_limits<std::size_t>::max();
  std::priority_queue<Entry> queue;
  for (std::size_t i = 0; i < n; ++i) queue.push({0.0, i, kBound});

  std::size_t count = n;
  std::size_t step = 0;
  while (count > max_points) {
    Entry top = queue.top();
    queue.pop();
    if (top.stamp == step) {  // fresh and minimal: remove it
      alive[top.index] = 0;
      dropped.push_back(hull[top.index]);
      order.push_back(top.index);
      --count;
      ++step;
      continue;
    }
    // Recompute: the dropped point itself first (usually the maximiser), then the
    // earlier dropped points; stop once it exceeds the next candidate's lower bound.
    trial.clear();
    for (std::size_t j = 0; j < n; ++j)
      if (alive[j] && j != top.index) trial.push_back(hull[j]);
    const double cutoff = queue.empty() ? std::numeric_limits<double>::infinity() : queue.top().cost;
    double cost = point_hull_distance(trial, hull[top.index]);
    bool complete = true;
    for (std::size_t k = 0; k < dropped.size(); ++k) {
      if (cost > cutoff) {  // cannot win this step: the partial maximum is a lower bound
        complete = false;
        break;
      }
      cost = std::max(cost, point_hull_distance(trial, dropped[dropped.size() - 1 - k]));
    }
    ++*evaluations;
    queue.push({std::max(cost, top.cost), top.index, complete ? step : kBound});
  }
  return order;
}

/// The greedy set of m points: the hull without the first n − m removals.
std::vector<Vec3> greedy_set(const std::vector<Vec3>& hull, const std::vector<std::size_t>& order, std::size_t m) {
  std::vector<char> alive(hull.size(), 1);
  for (std::size_t k = 0; k + m < hull.size(); ++k) alive[order[k]] = 0;
  std::vector<Vec3> kept;
  for (std::size_t j = 0; j < hull.size(); ++j)
    if (alive[j]) kept.push_back(hull[j]);
  return kept;
}

/// Pattern search on the kept points: move one point by ±step along the outward radial
/// direction, the outward normal at the worst hull vertex and the axes; keep a move when
/// the required radius over the hull vertices drops and the volume score does not grow
/// (moving points outward alone can buy a zero radius with a bloated hull). Halves the
/// step after each pass.
double improve(std::vector<Vec3>& points, const std::vector<Vec3>& hull, double r, int passes, int* evaluations) {
  if (points.size() < 2 || r <= 0.0) return r;
  std::size_t worst = 0;
  r = required_radius(points, hull, std::numeric_limits<double>::infinity(), &worst);
  double score = volume_score(points, r);
  double step = 0.5 * r;
  for (int pass = 0; pass < passes && r > 0.0; ++pass) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      Vec3 centroid = Vec3::Zero();
      for (const Vec3& p : points) centroid += p;
      centroid /= double(points.size());
      const Vec3 x = hull[worst];
      const DistanceResult d =
          ssch_distance({std::span<const Vec3>(&x, 1), 0.0}, {std::span<const Vec3>(points), 0.0});
      Vec3 dirs[8] = {points[k] - centroid, x - d.witness_b, Vec3::UnitX(), -Vec3::UnitX(),
                      Vec3::UnitY(),        -Vec3::UnitY(),  Vec3::UnitZ(), -Vec3::UnitZ()};
      for (Vec3& u : dirs) {
        const double len = u.norm();
        if (!(len > 0.0)) continue;
        u /= len;
        for (int repeat = 0; repeat < 4; ++repeat) {  // keep going while it helps
          const Vec3 saved = points[k];
          points[k] = saved + step * u;
          std::size_t w = worst;
          const double rt = required_radius(points, hull, r, &w, worst, true);
          ++*evaluations;
          const double st = rt < r ? volume_score(points, rt) : 0.0;
          if (rt < r && st <= score) {
            r = rt;
            score = st;
            worst = w;
          } else {
            points[k] = saved;
            break;
          }
        }
      }
    }
    step *= 0.5;
  }
  return r;
}

}  // namespace

FitResult fit_ssch(std::span<const Vec3> vertices, const FitOptions& options) {
  require(!vertices.empty(), "fit_ssch: empty vertex set");
  require(options.max_points >= 1, "fit_ssch: max_points must be >= 1, got " + std::to_string(options.max_points));
  require(options.improvement_passes >= 0 && options.volume_samples >= 0,
          "fit_ssch: improvement_passes and volume_samples must be >= 0");
  Vec3 lo = vertices[0], hi = vertices[0];
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec3& v = vertices[i];
    require(v.allFinite(), "fit_ssch: vertex " + std::to_string(i) + " of " + std::to_string(vertices.size()) +
                               " is not finite (" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " +
                               std::to_string(v.z()) + ")");
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double scale = (hi - lo).norm() + std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());

  // Candidate points: the hull vertices (for flat sets, the hull of their projection).
  // conv(check) ⊇ conv(vertices) for full-dimensional sets; for flat ones the final
  // check on every vertex covers the projection offsets.
  const Ssch hull = hull_ssch(vertices);
  const std::vector<Vec3>& check = hull.points;
  const std::size_t n = static_cast<std::size_t>(options.max_points);

  FitResult result;
  std::vector<Vec3> points;
  double r_fit = 0.0;
  if (check.size() <= n) {
    points = check;
    r_fit = required_radius(points, check, std::numeric_limits<double>::infinity());
  } else if (options.method == FitOptions::Method::Directions) {
    points = check;
    const std::vector<Vec3> dirs = reduction_directions(n);
    std::vector<unsigned char> flags(points.size());
    double growth = 0.0;
    points.resize(reduce_points(points.data(), points.size(), dirs, flags.data(), &growth));
    result.iterations = 1;
    r_fit = required_radius(points, check, std::numeric_limits<double>::infinity());
  } else if (options.descend_volume) {
    // Constraint generation: descend on a working set of hull vertices (the extremes
    // along 48 directions), then add the vertices the result leaves farthest outside and
    // descend again. Meshes have up to ~1000 hull vertices, and every candidate costs
    // one distance per vertex of the working set.
    std::vector<Vec3> work = check;
    if (work.size() > 64) {
      const std::vector<Vec3> dirs = reduction_directions(48);
      std::vector<unsigned char> flags(work.size());
      double growth = 0.0;
      work.resize(reduce_points(work.data(), work.size(), dirs, flags.data(), &growth));
    }
    for (int round = 0;; ++round) {
      std::vector<std::vector<Vec3>> seeds;
      if (work.size() > n) seeds.push_back(greedy_set(work, greedy_order(work, n, &result.iterations), n));
      const detail::DescentResult d = detail::descend_volume(work, n, seeds, &result.iterations);
      points = d.points;
      std::vector<std::pair<double, std::size_t>> outside;
      r_fit = 0.0;
      for (std::size_t i = 0; i < check.size(); ++i) {
        const double dist = point_hull_distance(points, check[i]);
        r_fit = std::max(r_fit, dist);
        if (dist > d.radius) outside.emplace_back(-dist, i);
      }
      if (outside.empty() || round == 3) break;
      std::sort(outside.begin(), outside.end());
      for (std::size_t k = 0; k < std::min<std::size_t>(16, outside.size()); ++k) work.push_back(check[outside[k].second]);
    }
  } else {
    // F(m) = improve(greedy set of m points) depends on the input and m only; returning
    // the best F(m) over m <= N makes the radius non-increasing in N, which local
    // improvement alone does not ensure (it stops in different local optima).
    const std::vector<std::size_t> order = greedy_order(check, 1, &result.iterations);
    r_fit = std::numeric_limits<double>::infinity();
    for (std::size_t m = 1; m <= n; ++m) {
      std::vector<Vec3> candidate = greedy_set(check, order, m);
      double r = required_radius(candidate, check, std::numeric_limits<double>::infinity());
      r = improve(candidate, check, r, options.improvement_passes, &result.iterations);
      if (r < r_fit) {
        r_fit = r;
        points = std::move(candidate);
      }
    }
  }

  // Guarantee: every input vertex, exact distance, then a margin for the ~1e-12
  // relative accuracy of the distance and the rounding of the inside test.
  double r_meas = 0.0;
  for (const Vec3& v : vertices) r_meas = std::max(r_meas, point_hull_distance(points, v));
  result.max_excess_before_growth = r_meas - r_fit;
  result.ssch.points = std::move(points);
  result.ssch.radius = std::max(r_fit, r_meas) + 1e-9 * scale;

  result.hull_volume = check.size() >= 4 ? hull_measures(check).volume : 0.0;
  result.ssch_volume = ssch_volume(result.ssch.points, result.ssch.radius);
  if (options.volume_samples > 0) {
    Vec3 blo = result.ssch.points[0], bhi = result.ssch.points[0];
    for (const Vec3& p : result.ssch.points) {
      blo = blo.cwiseMin(p);
      bhi = bhi.cwiseMax(p);
    }
    const double r = result.ssch.radius;
    blo.array() -= r;
    bhi.array() += r;
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    int inside = 0;
    for (int s = 0; s < options.volume_samples; ++s) {
      const Vec3 x(blo.x() + (bhi.x() - blo.x()) * u01(rng), blo.y() + (bhi.y() - blo.y()) * u01(rng),
                   blo.z() + (bhi.z() - blo.z()) * u01(rng));
      if (point_hull_distance(result.ssch.points, x) <= r) ++inside;
    }
    result.ssch_volume_estimate = (bhi - blo).prod() * double(inside) / double(options.volume_samples);
  }
  return result;
}

}  // namespace kinsweep
