#include "fit_descent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "kinsweep/fitting/fit.hpp"
#include "kinsweep/geometry/principal_axes.hpp"
#include "kinsweep/fitting/ssch_volume.hpp"

namespace kinsweep::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// f(P) = vol(conv P ⊕ B_r(P)), r(P) = max_h d(h, conv P): the least SSCH on P that
/// holds every h. The volume grows with r, so once the running maximum of the distances
/// makes it exceed `cutoff` the candidate cannot win and the rest is skipped.
class Objective {
 public:
  Objective(std::span<const Vec3> hull, int* evaluations) : hull_(hull), evaluations_(evaluations) {}

  double operator()(std::span<const Vec3> points, double cutoff, double* radius = nullptr) {
    ++*evaluations_;
    const HullMeasures m = hull_measures(points);
    if (!(ssch_volume(m, 0.0) < cutoff)) return kInf;
    double r = 0.0;
    std::size_t arg = worst_;
    for (std::size_t k = 0; k < hull_.size(); ++k) {
      const std::size_t i = (worst_ + k) % hull_.size();  // the last maximiser first
      const double d = point_hull_distance(points, hull_[i]);
      if (d <= r) continue;
      r = d;
      arg = i;
      if (!(ssch_volume(m, r) < cutoff)) {
        worst_ = i;
        return kInf;
      }
    }
    worst_ = arg;
    if (radius) *radius = r;
    return ssch_volume(m, r);
  }

 private:
  std::span<const Vec3> hull_;
  std::size_t worst_ = 0;
  int* evaluations_;
};

/// Compass search (Kolda, Lewis and Torczon, SIAM Review 45(3), 2003, §3): each
/// coordinate in turn moves by ±step and keeps the first improvement; a pass with none
/// halves every step. f(x, cutoff) may return kInf for anything not below cutoff.
template <class F>
double compass_search(std::vector<double>& x, std::vector<double> step, int halvings, int max_evaluations, F&& f) {
  double best = f(x, kInf);
  int evaluations = 1;
  for (int level = 0; level < halvings && evaluations < max_evaluations;) {
    bool improved = false;
    for (std::size_t i = 0; i < x.size() && evaluations < max_evaluations; ++i) {
      for (const double sign : {1.0, -1.0}) {
        const double saved = x[i];
        x[i] = saved + sign * step[i];
        const double v = f(x, best);
        ++evaluations;
        if (v < best) {
          best = v;
          improved = true;
          break;
        }
        x[i] = saved;
      }
    }
    if (!improved) {
      for (double& s : step) s *= 0.5;
      ++level;
    }
  }
  return best;
}

/// An oriented box around the hull: centre, axes (columns) and half-extents along them,
/// sorted so that half(0) >= half(1) >= half(2).
struct Frame {
  Vec3 center;
  Eigen::Matrix3d axes;
  Vec3 half;
};

Frame box_frame(std::span<const Vec3> hull, const Eigen::Matrix3d& R) {
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (const Vec3& p : hull) {
    const Vec3 q = R.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  int order[3] = {0, 1, 2};
  const Vec3 half = 0.5 * (hi - lo);
  std::sort(order, order + 3, [&](int a, int b) { return half(a) > half(b); });
  Frame f;
  f.center = R * (0.5 * (lo + hi));
  for (int k = 0; k < 3; ++k) {
    f.axes.col(k) = R.col(order[k]);
    f.half(k) = half(order[k]);
  }
  return f;
}

/// A shape family: points as a function of a few parameters, laid in a frame.
struct Family {
  std::vector<double> x0;
  std::vector<Vec3> (*make)(const Frame&, int axis, double phase, int count, const std::vector<double>& x);
  int axis = 0;
  double phase = 0.0;
  int count = 0;
};

Vec3 in_frame(const Frame& f, double a, double b, double c) { return f.center + f.axes * Vec3(a, b, c); }

/// Capsule along axis `axis`: centre ± t·e_axis.
std::vector<Vec3> capsule(const Frame& f, int axis, double, int, const std::vector<double>& x) {
  Vec3 e = Vec3::Zero();
  e(axis) = x[0];
  return {in_frame(f, e.x(), e.y(), e.z()), in_frame(f, -e.x(), -e.y(), -e.z())};
}

/// Rectangle in the plane normal to `axis` (a lozenge or rounded slab): ±p, ±q on the
/// other two axes.
std::vector<Vec3> rectangle(const Frame& f, int axis, double, int, const std::vector<double>& x) {
  std::vector<Vec3> out;
  const int j = (axis + 1) % 3, k = (axis + 2) % 3;
  for (const double sj : {1.0, -1.0})
    for (const double sk : {1.0, -1.0}) {
      Vec3 c = Vec3::Zero();
      c(j) = sj * x[0];
      c(k) = sk * x[1];
      out.push_back(in_frame(f, c.x(), c.y(), c.z()));
    }
  return out;
}

/// Box corners ±p, ±q, ±s (a rounded box).
std::vector<Vec3> box(const Frame& f, int, double, int, const std::vector<double>& x) {
  std::vector<Vec3> out;
  for (const double a : {1.0, -1.0})
    for (const double b : {1.0, -1.0})
      for (const double c : {1.0, -1.0}) out.push_back(in_frame(f, a * x[0], b * x[1], c * x[2]));
  return out;
}

/// Regular `count`-gon of circumradius x[0] normal to `axis`, at ±x[1] along it when
/// x has two entries (a prism of 2·count points), else in the mid-plane. The frame's
/// other two axes have been turned so that phase 0 points at the farthest hull vertex.
std::vector<Vec3> polygon(const Frame& f, int axis, double phase, int count, const std::vector<double>& x) {
  std::vector<Vec3> out;
  const int j = (axis + 1) % 3, k = (axis + 2) % 3;
  const int layers = x.size() > 1 ? 2 : 1;
  for (int layer = 0; layer < layers; ++layer)
    for (int i = 0; i < count; ++i) {
      const double t = phase + 2.0 * std::numbers::pi * i / count;
      Vec3 c = Vec3::Zero();
      c(j) = x[0] * std::cos(t);
      c(k) = x[0] * std::sin(t);
      if (layers == 2) c(axis) = layer ? -x[1] : x[1];
      out.push_back(in_frame(f, c.x(), c.y(), c.z()));
    }
  return out;
}

/// The frame turned about axis `axis` so that its next axis points at the hull vertex
/// farthest from that axis (polygon phase 0 then sits on it), with that distance.
Frame turned_to_farthest(const Frame& f, std::span<const Vec3> hull, int axis, double* farthest) {
  const int j = (axis + 1) % 3, k = (axis + 2) % 3;
  double best = 0.0, angle = 0.0;
  for (const Vec3& p : hull) {
    const Vec3 q = f.axes.transpose() * (p - f.center);
    const double d = std::hypot(q(j), q(k));
    if (d > best) {
      best = d;
      angle = std::atan2(q(k), q(j));
    }
  }
  Frame g = f;
  g.axes.col(j) = std::cos(angle) * f.axes.col(j) + std::sin(angle) * f.axes.col(k);
  g.axes.col(k) = f.axes.col(axis).cross(g.axes.col(j));
  *farthest = best;
  return g;
}

struct Candidate {
  std::vector<Vec3> points;
  double volume = kInf;
};

}  // namespace

DescentResult descend_volume(std::span<const Vec3> hull, std::size_t n, std::span<const std::vector<Vec3>> seeds,
                             int* evaluations) {
  Objective objective(hull, evaluations);
  // Principal axes find a turned box or cylinder; the body's own axes cover the cases
  // where they are ill-defined (a cube, a square-section bar).
  const Frame frames[2] = {box_frame(hull, principal_axes(hull)), box_frame(hull, Eigen::Matrix3d::Identity())};
  const int best_frame = frames[0].half.prod() <= frames[1].half.prod() ? 0 : 1;

  std::vector<Candidate> candidates;
  const auto add = [&](std::vector<Vec3> points) {
    Candidate c;
    c.volume = objective(points, kInf);
    c.points = std::move(points);
    candidates.push_back(std::move(c));
  };
  // Each family: the parameters by compass search from the box's own sizes.
  const auto fit_family = [&](const Frame& f, const Family& family) {
    std::vector<double> x = family.x0;
    std::vector<double> step(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) step[i] = 0.25 * std::max(x[i], 1e-3 * f.half(0));
    compass_search(x, step, 10, 80, [&](const std::vector<double>& y, double cutoff) {
      for (const double v : y)
        if (v < 0.0) return kInf;  // the same shape as |v|: no need to search it twice
      return objective(family.make(f, family.axis, family.phase, family.count, y), cutoff);
    });
    add(family.make(f, family.axis, family.phase, family.count, x));
  };
  add({frames[best_frame].center});
  for (int fi = 0; fi < 2; ++fi) {
    const Frame& f = frames[fi];
    if (fi == 1 && (f.axes.transpose() * frames[0].axes).cwiseAbs().colwise().maxCoeff().minCoeff() > 1.0 - 1e-9 &&
        (f.center - frames[0].center).norm() <= 1e-12 * (1.0 + f.half(0)))
      break;  // the principal axes are the body's: nothing new
    if (n >= 2) fit_family(f, {{f.half(0)}, capsule, 0});
    if (n >= 4)
      for (int axis = 0; axis < 3; ++axis) {
        const int j = (axis + 1) % 3, k = (axis + 2) % 3;
        fit_family(f, {{f.half(j), f.half(k)}, rectangle, axis});
      }
    if (n >= 8) fit_family(f, {{f.half(0), f.half(1), f.half(2)}, box});
  }
  // Polygons and prisms about each axis of the tighter frame: discs and cylinders.
  for (int axis = 0; axis < 3; ++axis) {
    double rho = 0.0;
    const Frame f = turned_to_farthest(frames[best_frame], hull, axis, &rho);
    if (!(rho > 0.0)) continue;
    for (const int count : {static_cast<int>(n), static_cast<int>(n / 2)}) {
      if (count < 3 || count > 64) continue;
      // Phase 0 sits on the farthest vertex; a quarter turn of one side apart up to half a
      // side covers polygons that should sit on the hull's edges instead (a square on
      // an octagon prism).
      for (int quarter = 0; quarter < (count <= 8 ? 4 : 2); ++quarter) {
        const double phase = quarter * (count <= 8 ? 0.25 : 0.5) * 2.0 * std::numbers::pi / count;
        if (count == static_cast<int>(n)) fit_family(f, {{rho}, polygon, axis, phase, count});
        if (2 * count == static_cast<int>(n) || 2 * count + 1 == static_cast<int>(n))
          fit_family(f, {{rho, f.half(axis)}, polygon, axis, phase, count});
      }
    }
  }
  for (const std::vector<Vec3>& s : seeds) add(s);

  // Compass search over every coordinate (in the tighter frame's axes) of the best three.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.volume < b.volume; });
  const Frame& f = frames[best_frame];
  const std::size_t refined = std::min<std::size_t>(3, candidates.size());
  for (std::size_t c = 0; c < refined; ++c) {
    std::vector<double> x;
    for (const Vec3& p : candidates[c].points) {
      const Vec3 q = f.axes.transpose() * (p - f.center);
      x.insert(x.end(), {q.x(), q.y(), q.z()});
    }
    std::vector<Vec3> points(candidates[c].points.size());
    const auto place = [&](const std::vector<double>& y) {
      for (std::size_t i = 0; i < points.size(); ++i) points[i] = in_frame(f, y[3 * i], y[3 * i + 1], y[3 * i + 2]);
    };
    const std::vector<double> step(x.size(), 0.1 * f.half(0));
    candidates[c].volume =
        compass_search(x, step, 10, 40 * static_cast<int>(x.size()) + 200,
                       [&](const std::vector<double>& y, double cutoff) {
                         place(y);
                         return objective(points, cutoff);
                       });
    place(x);
    candidates[c].points = points;
  }
  const auto best = std::min_element(candidates.begin(), candidates.end(),
                                     [](const Candidate& a, const Candidate& b) { return a.volume < b.volume; });
  DescentResult result;
  result.points = best->points;
  result.volume = objective(result.points, kInf, &result.radius);
  return result;
}

}  // namespace kinsweep::detail
