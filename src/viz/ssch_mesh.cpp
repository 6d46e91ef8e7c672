// SSCH tessellation: the convex hull of the Minkowski sum of the core's extreme points and a
// UV-sphere direction polytope. Construction, tolerance and watertightness: docs/visualisation.md.
#include "kinsweep/viz/ssch_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"

namespace kinsweep::viz {
namespace {

constexpr int kMaxSegments = 1024;

void validate(const TessellationOptions& options) {
  require(options.segments >= 4 && options.segments <= kMaxSegments,
          "tessellation: segments must be in [4, " + std::to_string(kMaxSegments) + "], got " +
              std::to_string(options.segments));
}

/// Longitude steps: `segments`; latitude bands: ceil(segments / 2), so no band is taller than
/// a longitude step is wide.
int latitude_bands(const TessellationOptions& options) { return (options.segments + 1) / 2; }

/// Unit directions of a UV sphere: both poles and latitude_bands - 1 rings of `segments`.
std::vector<Vec3> sphere_directions(const TessellationOptions& options) {
  const int n = options.segments, m = latitude_bands(options);
  std::vector<Vec3> d;
  d.reserve(static_cast<std::size_t>(n * (m - 1) + 2));
  d.emplace_back(0.0, 0.0, -1.0);
  for (int k = 1; k < m; ++k) {
    const double phi = -std::numbers::pi / 2 + std::numbers::pi * k / m;
    for (int j = 0; j < n; ++j) {
      const double lambda = 2.0 * std::numbers::pi * j / n;
      d.emplace_back(std::cos(phi) * std::cos(lambda), std::cos(phi) * std::sin(lambda), std::sin(phi));
    }
  }
  d.emplace_back(0.0, 0.0, 1.0);
  return d;
}

/// One qhull run (reentrant library), freed on destruction. Qhull's messages go to a
/// scratch file: failures are reported by the return code.
class QhullRun {
 public:
  QhullRun(int dim, std::span<const Vec3> points) : errfile_(std::tmpfile(), &close_file) {
    coords_.reserve(points.size() * static_cast<std::size_t>(dim));
    for (const Vec3& p : points)
      for (int k = 0; k < dim; ++k) coords_.push_back(p[k]);
    FILE* err = errfile_ ? errfile_.get() : stderr;  // no scratch file: messages to stderr
    qh_zero(&qh_, err);
    char command[] = "qhull";
    code_ = qh_new_qhull(&qh_, dim, static_cast<int>(points.size()), coords_.data(), False, command, nullptr, err);
  }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  bool ok() const { return code_ == 0; }
  qhT* get() { return &qh_; }

 private:
  static int close_file(FILE* f) { return f ? std::fclose(f) : 0; }
  std::unique_ptr<FILE, int (*)(FILE*)> errfile_;
  std::vector<double> coords_;
  qhT qh_;
  int code_ = -1;
};

/// Indices of the 2-D convex hull of (u, v) coordinates, counter-clockwise, exactly collinear
/// points dropped (Andrew's monotone chain).
std::vector<std::size_t> hull_2d(const std::vector<Eigen::Vector2d>& uv) {
  std::vector<std::size_t> order(uv.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return uv[a].x() != uv[b].x() ? uv[a].x() < uv[b].x() : uv[a].y() < uv[b].y();
  });
  const auto cross = [&](std::size_t o, std::size_t a, std::size_t b) {
    const Eigen::Vector2d oa = uv[a] - uv[o], ob = uv[b] - uv[o];
    return oa.x() * ob.y() - oa.y() * ob.x();
  };
  std::vector<std::size_t> h(2 * order.size());
  std::size_t k = 0;
  for (std::size_t i : order) {  // lower chain
    while (k >= 2 && cross(h[k - 2], h[k - 1], i) <= 0) --k;
    h[k++] = i;
  }
  for (std::size_t t = order.size() - 1, lower = k + 1; t-- > 0;) {  // upper chain
    const std::size_t i = order[t];
    while (k >= lower && cross(h[k - 2], h[k - 1], i) <= 0) --k;
    h[k++] = i;
  }
  h.resize(k > 1 ? k - 1 : k);  // the last point repeats the first
  return h;
}

/// The extreme points of the core conv(points), as a subset of the input (no duplicates), with
/// its affine dimension. Sets thinner than `flat` along a principal axis count as lower
/// dimensional; the dropped points then lie within `flat` of the hull of the kept ones.
struct Core {
  std::vector<Vec3> points;
  int dimension = 0;
  Vec3 normal = Vec3::UnitZ();  ///< unit normal of a planar core, e1 x e2 of its chart
};

Core extreme_points(std::span<const Vec3> points, double flat) {
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  Mat3 scatter = Mat3::Zero();
  for (const Vec3& p : points) scatter += (p - centre) * (p - centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  const Mat3 axes = eig.eigenvectors();  // columns, ascending eigenvalue: e3 = col 2 is the widest
  Vec3 width = Vec3::Zero();
  for (const Vec3& p : points) width = width.cwiseMax(((p - centre).transpose() * axes).transpose().cwiseAbs());

  Core core;
  core.dimension = static_cast<int>((width.array() > flat).count());
  if (core.dimension == 3) {
    QhullRun run(3, points);
    if (run.ok()) {
      qhT* qh = run.get();
      vertexT* vertex;
      std::vector<int> ids;
      FORALLvertices ids.push_back(qh_pointid(qh, vertex->point));
      std::sort(ids.begin(), ids.end());  // input order: deterministic
      for (int id : ids) core.points.push_back(points[static_cast<std::size_t>(id)]);
      return core;
    }
    core.dimension = 2;  // qhull found it flat after all
  }
  if (core.dimension == 2) {
    const Vec3 e1 = axes.col(2), e2 = axes.col(1);
    std::vector<Eigen::Vector2d> uv;
    uv.reserve(points.size());
    for (const Vec3& p : points) uv.emplace_back((p - centre).dot(e1), (p - centre).dot(e2));
    for (std::size_t i : hull_2d(uv)) core.points.push_back(points[i]);
    core.normal = e1.cross(e2).normalized();
    if (core.points.size() >= 3) return core;
    core.dimension = 1;
  }
  const Vec3 axis = axes.col(2);
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if ((points[i] - points[lo]).dot(axis) < 0) lo = i;
    if ((points[i] - points[hi]).dot(axis) > 0) hi = i;
  }
  core.points.push_back(points[lo]);
  if (core.dimension == 1 && hi != lo) core.points.push_back(points[hi]);
  else core.dimension = 0;
  return core;
}

/// The hull qhull computed, every facet fan-triangulated from its vertex loop. qhull's facets
/// are convex polygons (coplanar ones merged); neighbouring facets share their ridge's two
/// vertices, so the triangles close up into a sphere.
TriangleMesh hull_mesh(qhT* qh, std::span<const Vec3> points) {
  TriangleMesh mesh;
  std::vector<std::int64_t> index_of(points.size(), -1);
  std::vector<std::uint32_t> loop;
  facetT* facet;
  vertexT *vertex, **vertexp;
  FORALLfacets {
    loop.clear();
    setT* vertices = qh_facet3vertex(qh, facet);  // counter-clockwise seen from outside
    FOREACHvertex_(vertices) {
      const auto id = static_cast<std::size_t>(qh_pointid(qh, vertex->point));
      if (index_of[id] < 0) {
        index_of[id] = static_cast<std::int64_t>(mesh.vertices.size());
        mesh.vertices.push_back(points[id]);
      }
      loop.push_back(static_cast<std::uint32_t>(index_of[id]));
    }
    qh_settempfree(qh, &vertices);
    if (loop.size() < 3) continue;
    // Guard the orientation against qhull's convention: the loop's area vector must point
    // along the facet's outward normal.
    Vec3 area = Vec3::Zero();
    for (std::size_t k = 0; k < loop.size(); ++k)
      area += mesh.vertices[loop[k]].cross(mesh.vertices[loop[(k + 1) % loop.size()]]);
    const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);
    if (area.dot(normal) < 0) std::reverse(loop.begin(), loop.end());
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) mesh.triangles.push_back({loop[0], loop[k], loop[k + 1]});
  }
  return mesh;
}

/// Area-weighted vertex normals (for flat-faced hulls, where the surface normal at a vertex
/// is not unique).
void average_normals(TriangleMesh& mesh) {
  mesh.normals.assign(mesh.vertices.size(), Vec3::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (std::uint32_t i : t) mesh.normals[i] += n;
  }
  for (Vec3& n : mesh.normals) n = n.norm() > 0 ? Vec3(n.normalized()) : Vec3(Vec3::UnitZ());
}

/// Radius 0, flat core: the polygon, once facing each side (vertices duplicated so each side
/// has its own normal).
TriangleMesh flat_polygon(const Core& core) {
  TriangleMesh mesh;
  const auto n = static_cast<std::uint32_t>(core.points.size());
  for (int side = 0; side < 2; ++side) {
    const Vec3 normal = side == 0 ? core.normal : Vec3(-core.normal);
    for (const Vec3& p : core.points) {
      mesh.vertices.push_back(p);
      mesh.normals.push_back(normal);
    }
  }
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    mesh.triangles.push_back({0, k, k + 1});
    mesh.triangles.push_back({n, n + k + 1, n + k});
  }
  return mesh;
}

/// Radius 0: the plain hull (double-sided polygon if flat; nothing for a segment or a point).
TriangleMesh plain_hull(const Core& core) {
  if (core.dimension == 3) {
    QhullRun run(3, core.points);
    if (run.ok()) {
      TriangleMesh mesh = hull_mesh(run.get(), core.points);
      average_normals(mesh);
      return mesh;
    }
  }
  if (core.dimension >= 2 && core.points.size() >= 3) return flat_polygon(core);
  return {};
}

}  // namespace

double tessellation_tolerance(double radius, const TessellationOptions& options) {
  validate(options);
  // Hausdorff distance r (1 - rho), rho >= cos(pi/n) cos(pi/(2m)) the inradius of the UV
  // sphere polytope (docs/visualisation.md).
  const double n = options.segments, m = latitude_bands(options);
  return radius * (1.0 - std::cos(std::numbers::pi / n) * std::cos(std::numbers::pi / (2.0 * m)));
}

TriangleMesh tessellate(SschView volume, const TessellationOptions& options) {
  validate(options);
  require(!volume.points.empty(), "tessellate: the SSCH has no points");
  require(std::isfinite(volume.radius) && volume.radius >= 0.0,
          "tessellate: radius must be finite and >= 0, got " + std::to_string(volume.radius));
  double extent = 0.0;
  for (const Vec3& p : volume.points) {
    require(p.allFinite(), "tessellate: non-finite point");
    extent = std::max(extent, (p - volume.points[0]).cwiseAbs().maxCoeff());
  }
  const double r = volume.radius;
  // Thinner than this the core is drawn flat: far below any tessellation tolerance.
  const double flat = 1e-9 * std::max(extent, r);
  const Core core = extreme_points(volume.points, flat);
  if (r == 0.0) return plain_hull(core);

  // conv(core) ⊕ r·conv(D) is the hull of the pairwise sums; it lies inside the SSCH and is
  // full-dimensional whatever the core, so qhull never sees a degenerate input.
  const std::vector<Vec3> directions = sphere_directions(options);
  // p + r·d can only be a vertex of the sum when some u in the normal cone of d (the
  // directions nearer d than any other d', within the covering angle theta of d) is maximised
  // by p; then p·d >= h(d) - |u - d|·|p* - p| with p* the maximiser of d. The rest is skipped
  // (interior to the hull, so the result is unchanged) and qhull gets far fewer points.
  const double rho = 1.0 - tessellation_tolerance(1.0, options);
  const double chord = 2.0 * std::sin(0.5 * std::acos(rho)) * 1.01 + 1e-9;
  std::vector<Vec3> sums;
  sums.reserve(core.points.size() * directions.size());
  for (const Vec3& d : directions) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < core.points.size(); ++i)
      if (core.points[i].dot(d) > core.points[best].dot(d)) best = i;
    const Vec3& top = core.points[best];
    const double h = top.dot(d);
    for (const Vec3& p : core.points)
      if (p.dot(d) + chord * (p - top).norm() + flat >= h) sums.push_back(p + r * d);
  }
  QhullRun run(3, sums);
  if (!run.ok()) return plain_hull(core);  // only for r negligible against a flat core
  TriangleMesh mesh = hull_mesh(run.get(), sums);

  // The exact SSCH normal at a vertex v: from the nearest core point towards v.
  mesh.normals.resize(mesh.vertices.size());
  const SschView core_view{core.points, 0.0};
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    const DistanceResult d = ssch_distance(SschView{std::span<const Vec3>(&v, 1), 0.0}, core_view);
    const Vec3 out = v - d.witness_b;
    mesh.normals[i] = out.norm() > 0 ? Vec3(out.normalized()) : Vec3(Vec3::UnitZ());
  }
  return mesh;
}

}  // namespace kinsweep::viz
