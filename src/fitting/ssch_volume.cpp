#include "kinsweep/fitting/ssch_volume.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "kinsweep/geometry/principal_axes.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace kinsweep {
namespace {

/// Area and perimeter of the convex hull of 2D points (Andrew's monotone chain).
/// `ring` (optional) receives the hull's vertices as indices into q, in order.
void polygon_measures(const std::vector<Eigen::Vector2d>& q, double* area, double* perimeter,
                      std::vector<std::size_t>* ring = nullptr) {
  std::vector<std::size_t> order(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return q[a].x() != q[b].x() ? q[a].x() < q[b].x() : q[a].y() < q[b].y(); });
  const auto cross = [&](std::size_t o, std::size_t a, std::size_t b) {
    return (q[a].x() - q[o].x()) * (q[b].y() - q[o].y()) - (q[a].y() - q[o].y()) * (q[b].x() - q[o].x());
  };
  std::vector<std::size_t> h(2 * q.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {  // lower chain
    while (k >= 2 && cross(h[k - 2], h[k - 1], order[i]) <= 0) --k;
    h[k++] = order[i];
  }
  for (std::size_t i = q.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && cross(h[k - 2], h[k - 1], order[i]) <= 0) --k;
    h[k++] = order[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  *area = *perimeter = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d& a = q[h[i]];
    const Eigen::Vector2d& b = q[h[(i + 1) % h.size()]];
    *area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    *perimeter += (b - a).norm();
  }
  if (ring) *ring = std::move(h);
}

/// Small sets by brute force, without qhull's set-up cost (~90 µs for 8 points, 50
/// times this): every plane through three points with all points on one side (within
/// `tolerance`) is a face; its points' 2D hull gives its area and edges.
bool small_polytope_measures(std::span<const Vec3> points, double tolerance, HullMeasures* m) {
  const std::size_t n = points.size();
  Vec3 inside = Vec3::Zero();
  for (const Vec3& p : points) inside += p;
  inside /= double(n);
  struct Edge {
    std::uint32_t key;
    Vec3 normal;
  };
  std::vector<std::uint32_t> faces;  // point masks of the faces found
  std::vector<Edge> edges;
  m->dimension = 3;
  m->volume = m->area = m->mean = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Vec3 normal = (points[j] - points[i]).cross(points[k] - points[i]);
        const double len = normal.norm();
        if (!(len > tolerance * (points[j] - points[i]).norm())) continue;
        normal /= len;
        if (normal.dot(inside - points[i]) > 0.0) normal = -normal;
        std::uint32_t mask = 0;
        bool face = true;
        for (std::size_t l = 0; l < n && face; ++l) {
          const double h = normal.dot(points[l] - points[i]);
          if (h > tolerance) face = false;
          if (h >= -tolerance) mask |= 1u << l;
        }
        if (!face || std::find(faces.begin(), faces.end(), mask) != faces.end()) continue;
        faces.push_back(mask);
        const Vec3 u = (points[j] - points[i]).normalized();
        const Vec3 v = normal.cross(u);
        std::vector<Eigen::Vector2d> q;
        std::vector<std::uint32_t> index;
        for (std::size_t l = 0; l < n; ++l)
          if (mask >> l & 1u) {
            q.emplace_back(u.dot(points[l] - points[i]), v.dot(points[l] - points[i]));
            index.push_back(static_cast<std::uint32_t>(l));
          }
        std::vector<std::size_t> ring;
        double area = 0.0, perimeter = 0.0;
        polygon_measures(q, &area, &perimeter, &ring);
        m->area += area;
        m->volume += area * normal.dot(points[i] - inside) / 3.0;
        for (std::size_t e = 0; e < ring.size(); ++e) {
          const std::uint32_t a = index[ring[e]], b = index[ring[(e + 1) % ring.size()]];
          const std::uint32_t key = std::min(a, b) << 16 | std::max(a, b);
          const auto other = std::find_if(edges.begin(), edges.end(), [&](const Edge& x) { return x.key == key; });
          if (other == edges.end()) {
            edges.push_back({key, normal});
            continue;
          }
          m->mean += 0.5 * (points[a] - points[b]).norm() *
                     std::acos(std::clamp(other->normal.dot(normal), -1.0, 1.0));
        }
      }
  return !faces.empty();
}

/// Qhull's triangulated hull ("Qt"): V and S from qh_getarea, M from the normals of
/// adjacent triangles (coplanar triangles of one face share a normal: φ = 0).
bool polytope_measures(std::span<const Vec3> points, HullMeasures* m) {
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, stderr);
  // Qhull reports flat input on its error file; the caller falls back to 2D. One sink for
  // all calls: a temporary file per call costs more than the hull of a few points.
  static FILE* const sink = [] {
    FILE* f = std::fopen("/dev/null", "w");
    return f ? f : std::tmpfile();
  }();
  char command[] = "qhull Qt";
  const int code =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, command, nullptr, sink);
  if (code == 0) {
    qh_getarea(qh, qh->facet_list);
    m->dimension = 3;
    m->volume = qh->totvol;
    m->area = qh->totarea;
    m->mean = 0.0;
    facetT* facet;
    facetT *neighbor, **neighborp;
    FORALLfacets {
      FOREACHneighbor_(facet) {
        if (neighbor->id < facet->id) continue;  // each edge once
        const double* shared[2];
        int count = 0;
        vertexT *vertex, **vertexp;
        FOREACHvertex_(facet->vertices) {
          if (count < 2 && qh_setin(neighbor->vertices, vertex)) shared[count] = vertex->point;
          if (qh_setin(neighbor->vertices, vertex)) ++count;
        }
        if (count != 2) continue;
        const double length = std::sqrt((shared[0][0] - shared[1][0]) * (shared[0][0] - shared[1][0]) +
                                        (shared[0][1] - shared[1][1]) * (shared[0][1] - shared[1][1]) +
                                        (shared[0][2] - shared[1][2]) * (shared[0][2] - shared[1][2]));
        double c = 0.0;
        for (int i = 0; i < 3; ++i) c += facet->normal[i] * neighbor->normal[i];
        m->mean += 0.5 * length * std::acos(std::clamp(c, -1.0, 1.0));
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return code == 0;
}

}  // namespace

HullMeasures hull_measures(std::span<const Vec3> points) {
  HullMeasures m;
  Vec3 centroid;
  const Mat3 axes = principal_axes(points, &centroid);
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  for (const Vec3& p : points) {
    const Vec3 q = axes.transpose() * (p - centroid);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec3 extent = hi - lo;  // ascending eigenvalues: column 2 is the principal axis
  const double thin = 1e-12 * extent.maxCoeff();
  if (!(extent.maxCoeff() > 0.0)) return m;
  if (extent(0) > thin && extent(1) > thin && points.size() >= 4) {
    if (points.size() <= 20 ? small_polytope_measures(points, 1e-12 * extent.maxCoeff(), &m)
                            : polytope_measures(points, &m))
      return m;
  }
  if (extent(1) > thin) {
    std::vector<Eigen::Vector2d> q;
    q.reserve(points.size());
    for (const Vec3& p : points)
      q.emplace_back(axes.col(2).dot(p - centroid), axes.col(1).dot(p - centroid));
    double area = 0.0, perimeter = 0.0;
    polygon_measures(q, &area, &perimeter);
    m.dimension = 2;
    m.area = 2.0 * area;
    m.mean = 0.5 * std::numbers::pi * perimeter;
    return m;
  }
  m.dimension = 1;
  m.mean = std::numbers::pi * extent(2);
  return m;
}

double ssch_volume(const HullMeasures& h, double r) {
  return h.volume + r * (h.area + r * (h.mean + r * (4.0 / 3.0 * std::numbers::pi)));
}

double ssch_volume(std::span<const Vec3> points, double radius) { return ssch_volume(hull_measures(points), radius); }

}  // namespace kinsweep
