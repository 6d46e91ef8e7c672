#include "kinsweep/fitting/mesh_hull.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Eigenvalues>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "kinsweep/core/error.hpp"

namespace kinsweep {

namespace {

using Mat4 = Eigen::Matrix4d;

/// Sets thinner than kFlat·(their extent) along a principal axis count as flat.
constexpr double kFlat = 1e-4;

Mat4 to_eigen(const aiMatrix4x4& m) {
  Mat4 out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return out;
}

void collect_vertices(const aiScene& scene, const aiNode& node, const Mat4& X_file_parent, std::vector<Vec3>& out) {
  const Mat4 X_file_node = X_file_parent * to_eigen(node.mTransformation);
  const bool identity = X_file_node.isIdentity(0.0);
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& a = mesh.mVertices[v];
      const Vec3 p_node(a.x, a.y, a.z);
      out.push_back(identity ? p_node : Vec3((X_file_node * p_node.homogeneous()).hnormalized()));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect_vertices(scene, *node.mChildren[c], X_file_node, out);
}

/// Runs qhull in `dim` dimensions on n distinct points (row-major coords) and returns
/// the indices of the hull vertices plus every point qhull left above its nearest
/// facet by more than its distance roundoff. Returns false (and the qhull message)
/// when qhull fails, e.g. on a flat input.
bool qhull_vertices(int dim, std::vector<double>& coords, std::vector<int>& ids, std::string& message) {
  const int n = static_cast<int>(coords.size()) / dim;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> errfile(std::tmpfile(), &std::fclose);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errfile.get());
  // Qc keeps the points qhull classifies as coplanar (near a facet, including vertices
  // dropped by facet merging) so they can be re-checked below.
  char command[] = "qhull Qc";
  const int code = qh_new_qhull(qh, dim, n, coords.data(), False, command, nullptr, errfile.get());
  if (code == 0) {
    vertexT* vertex;
    FORALLvertices ids.push_back(qh_pointid(qh, vertex->point));
    facetT* facet;
    FORALLfacets {
      pointT *point, **pointp;
      FOREACHpoint_(facet->coplanarset) {
        realT dist;
        qh_distplane(qh, point, facet, &dist);
        // Within DISTround the sign of dist is noise (the point is on the facet).
        if (dist > qh->DISTround) ids.push_back(qh_pointid(qh, point));
      }
    }
  } else if (errfile) {
    std::fflush(errfile.get());
    std::rewind(errfile.get());
    char buffer[512];
    const std::size_t got = std::fread(buffer, 1, sizeof(buffer) - 1, errfile.get());
    message.assign(buffer, got);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  // Qhull reports its own interior point with a negative id; keep input points only.
  std::erase_if(ids, [n](int id) { return id < 0 || id >= n; });
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return code == 0;
}

/// Hull of the projection of `points` onto the affine span {c + B·u} (B has `dim`
/// orthonormal columns, dim = 1 or 2), with the radius covering the dropped offsets.
Ssch projected_hull(std::span<const Vec3> points, const Vec3& c, const Eigen::Matrix<double, 3, Eigen::Dynamic>& B) {
  const int dim = static_cast<int>(B.cols());
  const std::size_t n = points.size();
  std::vector<Vec3> projected(n);
  double offset = 0.0;
  double scale = c.norm();
  for (std::size_t i = 0; i < n; ++i) {
    projected[i] = c + B * (B.transpose() * (points[i] - c));
    offset = std::max(offset, (points[i] - projected[i]).norm());
    scale = std::max(scale, points[i].norm());
  }
  Ssch s;
  // Rounding in the projection is a few ulps of |p|; 1e-14·|p| covers it.
  s.radius = offset + 1e-14 * scale;
  std::vector<int> ids;
  if (dim == 1) {
    auto coord = [&](std::size_t i) { return B.col(0).dot(points[i] - c); };
    std::size_t lo = 0, hi = 0;
    for (std::size_t i = 1; i < n; ++i) {
      if (coord(i) < coord(lo)) lo = i;
      if (coord(i) > coord(hi)) hi = i;
    }
    ids = {static_cast<int>(std::min(lo, hi)), static_cast<int>(std::max(lo, hi))};
    if (lo == hi) ids.pop_back();
  } else {
    std::vector<double> coords(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d u = B.transpose() * (points[i] - c);
      coords[2 * i] = u.x();
      coords[2 * i + 1] = u.y();
    }
    std::string message;
    if (!qhull_vertices(2, coords, ids, message)) throw Error("convex hull (planar point set): qhull failed: " + message);
  }
  for (int id : ids) s.points.push_back(projected[static_cast<std::size_t>(id)]);
  return s;
}

}  // namespace

std::vector<Vec3> load_mesh_vertices(const std::string& path) {
  std::error_code ec;
  require(std::filesystem::is_regular_file(path, ec), "mesh file '" + path + "' not found");
  Assimp::Importer importer;
  // ROS convention: a mesh's z axis is up whatever the COLLADA <up_axis> says.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw Error("mesh file '" + path + "': cannot be read: " + importer.GetErrorString());
  std::vector<Vec3> vertices;
  collect_vertices(*scene, *scene->mRootNode, Mat4::Identity(), vertices);
  require(!vertices.empty(), "mesh file '" + path + "': has no vertices");
  for (const Vec3& v : vertices) require(v.allFinite(), "mesh file '" + path + "': non-finite vertex");
  return vertices;
}

Ssch hull_ssch(std::span<const Vec3> points) {
  require(!points.empty(), "convex hull: empty point set");
  for (const Vec3& p : points) require(p.allFinite(), "convex hull: non-finite point");
  const std::size_t n = points.size();

  // Principal axes give the dimension of the set and the span for flat sets.
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : points) c += p;
  c /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : points) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  const Mat3 axes = eig.eigenvectors().rowwise().reverse();  // largest first
  Vec3 extent = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    double lo = 0.0, hi = 0.0;
    for (const Vec3& p : points) {
      const double t = axes.col(a).dot(p - c);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    extent[a] = hi - lo;
  }
  const double size = extent.maxCoeff();
  if (size == 0.0) {
    Ssch s;
    s.points.push_back(points[0]);
    return s;
  }
  // Qhull loses points of very thin sets by up to ~1e-10 of their size when it merges
  // nearly coplanar facets (docs/geometry.md); such sets take the projection, whose
  // radius is at most their thickness.
  if (extent[1] <= kFlat * size) return projected_hull(points, c, axes.leftCols(1));
  if (extent[2] <= kFlat * size) return projected_hull(points, c, axes.leftCols(2));

  // Meshes repeat each vertex once per face; qhull wants distinct points.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const auto less = [&](std::size_t a, std::size_t b) {
    const Vec3 &p = points[a], &q = points[b];
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3) || (p == q && a < b);
  };
  std::sort(order.begin(), order.end(), less);
  order.erase(std::unique(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a] == points[b]; }),
              order.end());
  std::sort(order.begin(), order.end());  // first occurrences, in input order

  std::vector<double> coords(3 * order.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    for (int k = 0; k < 3; ++k) coords[3 * i + static_cast<std::size_t>(k)] = points[order[i]][k];
  std::vector<int> ids;
  std::string message;
  if (!qhull_vertices(3, coords, ids, message)) {
    // Qhull refuses sets it considers flat at its own precision; they are thin
    // enough for the planar construction, whose radius absorbs the thickness.
    if (extent[2] <= 1e-2 * size) return projected_hull(points, c, axes.leftCols(2));
    throw Error("convex hull: qhull failed: " + message);
  }
  Ssch s;
  s.points.reserve(ids.size());
  for (int id : ids) s.points.push_back(points[order[static_cast<std::size_t>(id)]]);
  return s;
}

Ssch mesh_ssch(const std::string& path, const Vec3& scale) {
  require(scale.allFinite(), "mesh file '" + path + "': non-finite scale");
  std::vector<Vec3> vertices = load_mesh_vertices(path);
  for (Vec3& v : vertices) v = v.cwiseProduct(scale);
  return hull_ssch(vertices);
}

}  // namespace kinsweep
