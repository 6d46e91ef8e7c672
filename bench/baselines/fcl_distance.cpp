#include "baselines/fcl_distance.hpp"

#include <algorithm>
#include <stdexcept>

#ifdef KINSWEEP_HAVE_FCL
#include <cmath>
#include <cstdio>
#include <map>
#include <span>
#include <vector>

#include <fcl/narrowphase/distance.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/geometry/shape/convex.h>

#include "baselines/fcl_convex.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}
#endif

namespace kinsweep::bench {

#ifdef KINSWEEP_HAVE_FCL

bool fcl_available() { return true; }

namespace {

// A convex polytope as fcl::Convex wants it: vertices and faces, each face encoded as
// its vertex count followed by its vertex indices, counter-clockwise seen from outside.
struct Hull {
  std::vector<Vec3> vertices;
  std::vector<int> faces;
  int num_faces = 0;
};

// qhull ("Qt": triangulated facets) on the points; false when qhull refuses (fewer
// than 4 points, flat or collinear input). `extra` adds options, e.g. "QJ".
bool qhull_hull(std::span<const Vec3> points, const char* extra, Hull& hull) {
  if (points.size() < 4) return false;
  static FILE* null_file = std::fopen("/dev/null", "w");
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  char flags[64];
  std::snprintf(flags, sizeof flags, "qhull Qt %s", extra);
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, null_file);
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, flags,
                                     nullptr, null_file);
  bool ok = exit_code == 0;
  if (ok) {
    std::map<int, int> index;  // input point -> hull vertex
    vertexT* vertex;
    vertexT** vertexp;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      index[id] = 0;
    }
    for (auto& [id, i] : index) {
      i = static_cast<int>(hull.vertices.size());
      hull.vertices.push_back(points[static_cast<std::size_t>(id)]);
    }
    facetT* facet;
    FORALLfacets {
      int v[3], k = 0;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) v[k] = index[qh_pointid(qh, vertex->point)];
        ++k;
      }
      if (k != 3) continue;
      const Vec3 n(facet->normal[0], facet->normal[1], facet->normal[2]);
      const Vec3& a = hull.vertices[static_cast<std::size_t>(v[0])];
      const Vec3& b = hull.vertices[static_cast<std::size_t>(v[1])];
      const Vec3& c = hull.vertices[static_cast<std::size_t>(v[2])];
      if ((b - a).cross(c - a).dot(n) < 0.0) std::swap(v[1], v[2]);
      hull.faces.insert(hull.faces.end(), {3, v[0], v[1], v[2]});
      ++hull.num_faces;
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (!ok) hull = Hull{};
  return ok;
}

// Hull of points qhull refuses: one point, a segment (no faces), or a flat convex
// polygon (its two sides as two faces). False when the points are not flat.
bool degenerate_hull(std::span<const Vec3> points, Hull& hull) {
  const Vec3 p0 = points[0];
  double extent = 0.0;
  std::size_t i1 = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (const double d = (points[i] - p0).norm(); d > extent) extent = d, i1 = i;
  const double tol = 1e-9 * std::max(1.0, extent + p0.norm());
  if (extent <= tol) {
    hull.vertices = {p0};
    return true;
  }
  const Vec3 u = (points[i1] - p0) / extent;
  double off = 0.0;
  std::size_t i2 = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 d = points[i] - p0;
    if (const double o = (d - d.dot(u) * u).norm(); o > off) off = o, i2 = i;
  }
  if (off <= tol) {  // collinear: the two extreme points
    const auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                              [&](const Vec3& a, const Vec3& b) { return a.dot(u) < b.dot(u); });
    hull.vertices = {*lo, *hi};
    return true;
  }
  const Vec3 n = u.cross(points[i2] - p0).normalized();
  for (const Vec3& p : points)
    if (std::abs(n.dot(p - p0)) > tol) return false;
  // Flat: Andrew's monotone chain in the plane's (u, v) coordinates.
  const Vec3 v = n.cross(u);
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto uv = [&](std::size_t i) {
    const Vec3 d = points[i] - p0;
    return std::pair<double, double>{d.dot(u), d.dot(v)};
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return uv(a) < uv(b); });
  const auto turn = [&](std::size_t o, std::size_t a, std::size_t b) {
    const auto [ox, oy] = uv(o);
    const auto [ax, ay] = uv(a);
    const auto [bx, by] = uv(b);
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox);
  };
  std::vector<std::size_t> chain(2 * order.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    while (k >= 2 && turn(chain[k - 2], chain[k - 1], order[i]) <= 0) --k;
    chain[k++] = order[i];
  }
  for (std::size_t i = order.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(chain[k - 2], chain[k - 1], order[i]) <= 0) --k;
    chain[k++] = order[i];
  }
  chain.resize(k - 1);  // counter-clockwise about n
  const int m = static_cast<int>(chain.size());
  for (std::size_t i : chain) hull.vertices.push_back(points[i]);
  hull.faces.push_back(m);
  for (int i = 0; i < m; ++i) hull.faces.push_back(i);
  hull.faces.push_back(m);
  for (int i = m - 1; i >= 0; --i) hull.faces.push_back(i);
  hull.num_faces = 2;
  return true;
}

Hull hull_faces(std::span<const Vec3> points) {
  Hull hull;
  if (qhull_hull(points, "", hull)) return hull;
  if (degenerate_hull(points, hull)) return hull;
  if (qhull_hull(points, "QJ", hull)) return hull;  // nearly flat: joggled topology
  throw std::runtime_error("fcl baseline: qhull failed on a point set of " + std::to_string(points.size()) + " points");
}

std::shared_ptr<fcl::Convex<double>> make_convex(const Hull& hull) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (const Vec3& p : hull.vertices) vertices->emplace_back(p.x(), p.y(), p.z());
  auto faces = std::make_shared<std::vector<int>>(hull.faces);
  return std::make_shared<fcl::Convex<double>>(vertices, hull.num_faces, faces);
}

}  // namespace

std::shared_ptr<fcl::Convex<double>> fcl_hull_convex(std::span<const Vec3> points) { return make_convex(hull_faces(points)); }

struct FclSschDistance::Impl {
  Hull hull_a, hull_b;
  double radii = 0.0;
  std::unique_ptr<fcl::CollisionObjectd> a, b;
  fcl::DistanceRequestd request;
};

FclSschDistance::FclSschDistance(SschView a, SschView b) : impl_(std::make_unique<Impl>()) {
  impl_->hull_a = hull_faces(a.points);
  impl_->hull_b = hull_faces(b.points);
  impl_->radii = a.radius + b.radius;
  impl_->a = std::make_unique<fcl::CollisionObjectd>(make_convex(impl_->hull_a), fcl::Transform3d::Identity());
  impl_->b = std::make_unique<fcl::CollisionObjectd>(make_convex(impl_->hull_b), fcl::Transform3d::Identity());
  impl_->request.gjk_solver_type = fcl::GST_LIBCCD;
}

double FclSschDistance::query() {
  fcl::DistanceResultd result;
  fcl::distance(impl_->a.get(), impl_->b.get(), impl_->request, result);
  return std::max(0.0, result.min_distance - impl_->radii);
}

int FclSschDistance::vertices_a() const { return static_cast<int>(impl_->hull_a.vertices.size()); }
int FclSschDistance::vertices_b() const { return static_cast<int>(impl_->hull_b.vertices.size()); }
int FclSschDistance::faces_a() const { return impl_->hull_a.num_faces; }
int FclSschDistance::faces_b() const { return impl_->hull_b.num_faces; }

#else

bool fcl_available() { return false; }

struct FclSschDistance::Impl {};

FclSschDistance::FclSschDistance(SschView, SschView) {
  throw std::runtime_error("kinsweep was built without FCL (libfcl-dev) or qhull");
}

double FclSschDistance::query() { return 0.0; }
int FclSschDistance::vertices_a() const { return 0; }
int FclSschDistance::vertices_b() const { return 0; }
int FclSschDistance::faces_a() const { return 0; }
int FclSschDistance::faces_b() const { return 0; }

#endif

FclSschDistance::~FclSschDistance() = default;
FclSschDistance::FclSschDistance(FclSschDistance&&) noexcept = default;
FclSschDistance& FclSschDistance::operator=(FclSschDistance&&) noexcept = default;

}  // namespace kinsweep::bench
