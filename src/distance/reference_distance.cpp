#include "kinsweep/distance/reference_distance.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

using Real = long double;
using V3 = Eigen::Matrix<Real, 3, 1>;

// Wolfe (1976), "Finding the nearest point in a polytope". Returns barycentric
// weights over `q` of the minimum-norm point of conv(q).
std::vector<Real> wolfe_min_norm(const std::vector<V3>& q) {
  const int n = static_cast<int>(q.size());
  Real scale = 0;
  for (const V3& p : q) scale = std::max(scale, p.squaredNorm());
  const Real eps = 1e-24L * std::max<Real>(scale, 1e-30L);

  int start = 0;
  for (int i = 1; i < n; ++i)
    if (q[i].squaredNorm() < q[start].squaredNorm()) start = i;
  std::vector<int> S{start};
  std::vector<Real> lambda{1};
  V3 x = q[start];

  for (int major = 0; major < 10000; ++major) {
    int best = 0;
    Real best_dot = x.dot(q[0]);
    for (int i = 1; i < n; ++i) {
      const Real d = x.dot(q[i]);
      if (d < best_dot) best_dot = d, best = i;
    }
    if (x.squaredNorm() - best_dot <= eps || x.squaredNorm() <= eps) break;
    if (std::find(S.begin(), S.end(), best) != S.end()) break;  // no progress possible
    S.push_back(best);
    lambda.push_back(0);

    for (int minor = 0; minor < 100; ++minor) {
      // Affine minimum-norm point of aff(S): y = s0 + D c, D^T D c = -D^T s0.
      const int m = static_cast<int>(S.size());
      std::vector<Real> mu(m, 0);
      if (m == 1) {
        mu[0] = 1;
      } else {
        Eigen::Matrix<Real, 3, Eigen::Dynamic> D(3, m - 1);
        for (int i = 1; i < m; ++i) D.col(i - 1) = q[S[i]] - q[S[0]];
        Eigen::Matrix<Real, Eigen::Dynamic, 1> c =
            (D.transpose() * D).completeOrthogonalDecomposition().solve(-D.transpose() * q[S[0]]);
        mu[0] = 1;
        for (int i = 1; i < m; ++i) mu[i] = c(i - 1), mu[0] -= c(i - 1);
      }
      bool interior = true;
      for (int i = 0; i < m; ++i)
        if (mu[i] <= 0) interior = false;
      if (interior) {
        lambda = mu;
        break;
      }
      Real theta = 1;
      for (int i = 0; i < m; ++i)
        if (mu[i] <= 0 && lambda[i] - mu[i] > 0) theta = std::min(theta, lambda[i] / (lambda[i] - mu[i]));
      for (int i = 0; i < m; ++i) lambda[i] = lambda[i] + theta * (mu[i] - lambda[i]);
      // Drop points whose weight vanished (at least one does).
      int worst = 0;
      for (int i = 1; i < m; ++i)
        if (lambda[i] < lambda[worst]) worst = i;
      std::vector<int> S2;
      std::vector<Real> l2;
      for (int i = 0; i < m; ++i) {
        if (i == worst || lambda[i] <= 0) continue;
        S2.push_back(S[i]);
        l2.push_back(lambda[i]);
      }
      Real sum = 0;
      for (Real l : l2) sum += l;
      for (Real& l : l2) l /= sum;
      S = S2;
      lambda = l2;
      if (S.size() == 1) break;
    }
    x = V3::Zero();
    for (size_t i = 0; i < S.size(); ++i) x += lambda[i] * q[S[i]];
  }
  std::vector<Real> w(n, 0);
  for (size_t i = 0; i < S.size(); ++i) w[S[i]] = lambda[i];
  return w;
}

void check_points(std::span<const Vec3> pts, const char* what) {
  require(!pts.empty(), std::string(what) + ": empty point set");
  for (const Vec3& p : pts) require(p.allFinite(), std::string(what) + ": non-finite point");
}

}  // namespace

ReferenceResult reference_point_hull_distance(std::span<const Vec3> points, const Vec3& x) {
  check_points(points, "reference_point_hull_distance");
  std::vector<V3> q;
  q.reserve(points.size());
  for (const Vec3& p : points) q.push_back((p - x).cast<Real>());
  const std::vector<Real> w = wolfe_min_norm(q);
  V3 c = V3::Zero();
  for (size_t i = 0; i < q.size(); ++i) c += w[i] * points[i].cast<Real>();
  ReferenceResult r;
  r.closest_a = c.cast<double>();
  r.closest_b = x;
  r.distance = static_cast<double>((c - x.cast<Real>()).norm());
  return r;
}

ReferenceResult reference_hull_distance(std::span<const Vec3> a, std::span<const Vec3> b) {
  check_points(a, "reference_hull_distance(a)");
  check_points(b, "reference_hull_distance(b)");
  std::vector<V3> q;
  q.reserve(a.size() * b.size());
  for (const Vec3& pa : a)
    for (const Vec3& pb : b) q.push_back(pa.cast<Real>() - pb.cast<Real>());
  const std::vector<Real> w = wolfe_min_norm(q);
  V3 ca = V3::Zero(), cb = V3::Zero();
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      const Real wij = w[i * b.size() + j];
      ca += wij * a[i].cast<Real>();
      cb += wij * b[j].cast<Real>();
    }
  ReferenceResult r;
  r.closest_a = ca.cast<double>();
  r.closest_b = cb.cast<double>();
  r.distance = static_cast<double>((ca - cb).norm());
  return r;
}

}  // namespace kinsweep
