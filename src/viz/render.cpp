#include "kinsweep/viz/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/viz/scene.hpp"

namespace kinsweep::viz {
namespace {

using Rgba = std::array<float, 4>;

/// One mesh to draw and the colour it is drawn in (linear RGB, alpha = opacity).
struct Item {
  const TriangleMesh* mesh = nullptr;
  Rgba rgba{};
};

/// A vertex in the camera frame with its Lambert shade.
struct CamVertex {
  Vec3 p;
  float shade = 1.0f;
};

/// A vertex ready to rasterise: pixel, 1/z for the depth test, shade.
struct ScreenVertex {
  double x = 0, y = 0;
  double inv_z = 0;
  float shade = 1.0f;
};

struct ScreenTriangle {
  std::array<ScreenVertex, 3> v;
  double depth = 0;      // painter's key: centroid z in the camera frame
  int item = 0;          // ties: by mesh, then by emission order
  std::uint32_t order = 0;
};

/// Linear [0, 1] to sRGB [0, 255], tabulated: the per-pixel path stays arithmetic only.
class SrgbTable {
 public:
  SrgbTable() {
    for (int i = 0; i < kSize; ++i) {
      const double c = static_cast<double>(i) / (kSize - 1);
      const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
      table_[static_cast<std::size_t>(i)] = static_cast<float>(255.0 * s);
    }
  }
  float operator()(float linear) const {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return table_[static_cast<std::size_t>(std::lround(c * (kSize - 1)))];
  }

 private:
  static constexpr int kSize = 4096;
  std::array<float, kSize> table_{};
};

const SrgbTable& srgb() {
  static const SrgbTable table;
  return table;
}

/// Lexicographic order of points: makes every computation on an edge independent of the
/// direction the edge is walked, so neighbouring triangles agree bit for bit (no cracks, no
/// double-blended seams).
bool before(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

/// The part of camera space kept: z >= near and |x| <= sx z, |y| <= sy z. The side bounds
/// keep every projected point a little outside the image and inside the region where the
/// radial distortion polynomial is monotone (beyond it, cv::projectPoints folds far points
/// back into the image).
struct Frustum {
  double near = 0.02, sx = 1.0, sy = 1.0;
  /// Signed distances to the 5 planes, >= 0 inside.
  double plane(int k, const Vec3& p) const {
    switch (k) {
      case 0: return p.z() - near;
      case 1: return sx * p.z() - p.x();
      case 2: return sx * p.z() + p.x();
      case 3: return sy * p.z() - p.y();
      default: return sy * p.z() + p.y();
    }
  }
};

Frustum frustum_of(const Intrinsics& in, double near) {
  // Undistorted extent of the image border, sampled along its four edges.
  double max_x = 0, max_y = 0;
  constexpr int kSamples = 16;
  for (int i = 0; i <= kSamples; ++i) {
    const double u = (in.width - 1) * static_cast<double>(i) / kSamples;
    const double v = (in.height - 1) * static_cast<double>(i) / kSamples;
    for (const Eigen::Vector2d& px : {Eigen::Vector2d(u, 0), Eigen::Vector2d(u, in.height - 1),
                                      Eigen::Vector2d(0, v), Eigen::Vector2d(in.width - 1, v)}) {
      const Vec3 d = pixel_ray(in, Isometry::Identity(), px).direction_root;
      if (!d.allFinite() || !(d.z() > 0)) continue;
      max_x = std::max(max_x, std::abs(d.x() / d.z()));
      max_y = std::max(max_y, std::abs(d.y() / d.z()));
    }
  }
  const double pinhole_x = std::max(in.cx, in.width - 1 - in.cx) / in.fx;
  const double pinhole_y = std::max(in.cy, in.height - 1 - in.cy) / in.fy;
  Frustum f;
  f.near = near;
  f.sx = 1.15 * std::max(max_x, pinhole_x * 0.5);
  f.sy = 1.15 * std::max(max_y, pinhole_y * 0.5);
  // First radius where r (1 + k1 r^2 + k2 r^4 + k3 r^6) stops growing.
  const double k1 = in.distortion[0], k2 = in.distortion[1], k3 = in.distortion[4];
  double fold = std::numeric_limits<double>::infinity();
  for (double r = 0.01; r < 20.0; r += 0.01) {
    const double r2 = r * r;
    if (1 + 3 * k1 * r2 + 5 * k2 * r2 * r2 + 7 * k3 * r2 * r2 * r2 <= 0) {
      fold = r;
      break;
    }
  }
  const double corner = std::hypot(f.sx, f.sy);
  if (corner > 0.95 * fold) {
    const double s = 0.95 * fold / corner;
    f.sx *= s;
    f.sy *= s;
  }
  return f;
}

/// Sutherland-Hodgman clipping of a convex polygon against the frustum.
void clip(std::vector<CamVertex>& poly, const Frustum& f, std::vector<CamVertex>& scratch) {
  for (int k = 0; k < 5 && !poly.empty(); ++k) {
    scratch.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const CamVertex& a = poly[i];
      const CamVertex& b = poly[(i + 1) % poly.size()];
      const double da = f.plane(k, a.p), db = f.plane(k, b.p);
      if (da >= 0) scratch.push_back(a);
      if ((da >= 0) != (db >= 0)) {
        const bool ab = before(a.p, b.p);
        const CamVertex& s = ab ? a : b;
        const CamVertex& e = ab ? b : a;
        const double ds = ab ? da : db, de = ab ? db : da;
        const double t = ds / (ds - de);
        scratch.push_back({s.p + t * (e.p - s.p), static_cast<float>(s.shade + t * (e.shade - s.shade))});
      }
    }
    poly.swap(scratch);
  }
}

/// Triangles in the camera frame until they are projected: subdivided where the lens bends
/// their edges by more than a tolerance.
struct CamTriangle {
  std::array<CamVertex, 3> v;
  int item = 0;
  double depth = 0;
};

class Rasteriser {
 public:
  Rasteriser(cv::Mat& image, bool depth_test) : image_(image) {
    if (depth_test) depth_.assign(static_cast<std::size_t>(image.rows) * image.cols, 0.0f);
  }

  /// Blends `rgb` (linear) × shade with opacity alpha into every pixel centre the triangle
  /// covers (top-left rule: pixels on shared edges belong to exactly one triangle).
  void fill(const ScreenTriangle& t, const Rgba& rgba) {
    const SrgbTable& encode = srgb();
    const float alpha = std::clamp(rgba[3], 0.0f, 1.0f);
    cover(t, [&](int x, int y, double l0, double l1, double l2) {
      const double inv_z = l0 * t.v[0].inv_z + l1 * t.v[1].inv_z + l2 * t.v[2].inv_z;
      if (!depth_.empty()) {
        float& d = depth_[static_cast<std::size_t>(y) * image_.cols + x];
        if (static_cast<float>(inv_z) < d) return;
        d = static_cast<float>(inv_z);
      }
      const float shade = static_cast<float>(l0 * t.v[0].shade + l1 * t.v[1].shade + l2 * t.v[2].shade);
      cv::Vec3b& px = image_.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) {
        const float src = encode(rgba[static_cast<std::size_t>(2 - c)] * shade);
        const float out = alpha * src + (1.0f - alpha) * static_cast<float>(px[c]);
        px[c] = static_cast<std::uint8_t>(std::clamp(std::lround(out), 0L, 255L));
      }
    });
  }

  /// Marks the covered pixels in a CV_8U mask.
  void mark(const ScreenTriangle& t, cv::Mat& mask) const {
    cover(t, [&](int x, int y, double, double, double) { mask.at<std::uint8_t>(y, x) = 255; });
  }

 private:
  static constexpr std::int64_t kSub = 256;  // 8 bits of sub-pixel precision

  template <class Pixel>
  void cover(const ScreenTriangle& t, Pixel&& pixel) const {
    std::array<std::int64_t, 3> X{}, Y{};
    for (int i = 0; i < 3; ++i) {
      X[static_cast<std::size_t>(i)] = std::llround(t.v[static_cast<std::size_t>(i)].x * kSub);
      Y[static_cast<std::size_t>(i)] = std::llround(t.v[static_cast<std::size_t>(i)].y * kSub);
    }
    std::array<int, 3> id{0, 1, 2};
    std::int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    if (area == 0) return;
    if (area < 0) {
      std::swap(id[1], id[2]);
      area = -area;
    }
    const std::int64_t x0 = X[id[0]], y0 = Y[id[0]], x1 = X[id[1]], y1 = Y[id[1]], x2 = X[id[2]], y2 = Y[id[2]];
    const auto floor_div = [](std::int64_t a) { return a >= 0 ? a / kSub : -((-a + kSub - 1) / kSub); };
    const auto ceil_div = [&](std::int64_t a) { return -floor_div(-a); };
    const int xmin = static_cast<int>(std::max<std::int64_t>(0, ceil_div(std::min({x0, x1, x2}))));
    const int xmax = static_cast<int>(std::min<std::int64_t>(image_.cols - 1, floor_div(std::max({x0, x1, x2}))));
    const int ymin = static_cast<int>(std::max<std::int64_t>(0, ceil_div(std::min({y0, y1, y2}))));
    const int ymax = static_cast<int>(std::min<std::int64_t>(image_.rows - 1, floor_div(std::max({y0, y1, y2}))));
    if (xmin > xmax || ymin > ymax) return;
    // An edge owns its boundary pixels when walked one way only: the two triangles sharing
    // it walk it in opposite directions, so exactly one of them draws those pixels.
    const auto bias = [](std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by) -> std::int64_t {
      const std::int64_t dy = by - ay, dx = bx - ax;
      return (dy > 0 || (dy == 0 && dx < 0)) ? 0 : -1;
    };
    const std::int64_t b0 = bias(x1, y1, x2, y2), b1 = bias(x2, y2, x0, y0), b2 = bias(x0, y0, x1, y1);
    const double inv_area = 1.0 / static_cast<double>(area);
    const std::array<std::size_t, 3> slot{static_cast<std::size_t>(id[0]), static_cast<std::size_t>(id[1]),
                                          static_cast<std::size_t>(id[2])};
    for (int py = ymin; py <= ymax; ++py) {
      const std::int64_t Py = py * kSub;
      for (int px = xmin; px <= xmax; ++px) {
        const std::int64_t Px = px * kSub;
        const std::int64_t w0 = (x2 - x1) * (Py - y1) - (y2 - y1) * (Px - x1);
        const std::int64_t w1 = (x0 - x2) * (Py - y2) - (y0 - y2) * (Px - x2);
        const std::int64_t w2 = (x1 - x0) * (Py - y0) - (y1 - y0) * (Px - x0);
        if (w0 + b0 < 0 || w1 + b1 < 0 || w2 + b2 < 0) continue;
        std::array<double, 3> l{};
        l[slot[0]] = static_cast<double>(w0) * inv_area;
        l[slot[1]] = static_cast<double>(w1) * inv_area;
        l[slot[2]] = static_cast<double>(w2) * inv_area;
        pixel(px, py, l[0], l[1], l[2]);
      }
    }
  }

  cv::Mat& image_;
  std::vector<float> depth_;
};

Rgba darker(const Rgba& c) { return {0.5f * c[0], 0.5f * c[1], 0.5f * c[2], 1.0f}; }

/// Distance of the projected edge midpoint from the straight image edge [px].
double curve_error(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& m) {
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (!(len > 0)) return (m - a).norm();
  return std::abs(d.x() * (m.y() - a.y()) - d.y() * (m.x() - a.x())) / len;
}

void draw_items(cv::Mat& image, const Intrinsics& in, const Isometry& X_camera_root, std::span<const Item> items,
                const DrawOptions& o) {
  validate(in, "draw_meshes: camera intrinsics");
  require(image.type() == CV_8UC3, "draw_meshes: the image must be 8-bit BGR (CV_8UC3)");
  require(image.cols == in.width && image.rows == in.height,
          "draw_meshes: image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
              " but the camera intrinsics are " + std::to_string(in.width) + "x" + std::to_string(in.height));
  require(std::isfinite(o.near) && o.near > 0, "draw_meshes: near must be > 0");
  const Frustum frustum = frustum_of(in, o.near);
  require(o.light_camera.allFinite() && o.light_camera.norm() > 0, "draw_meshes: light_camera must be a nonzero direction");
  const Vec3 light = o.light_camera.normalized();
  const bool distorted = std::any_of(in.distortion.begin(), in.distortion.end(), [](double k) { return k != 0; });
  const float ambient = static_cast<float>(std::clamp(o.ambient, 0.0, 1.0));
  const auto shade_of = [&](const Vec3& n) {
    const double nn = n.norm();
    const double lambert = nn > 0 ? std::max(0.0, n.dot(light) / nn) : 0.0;
    return ambient + (1.0f - ambient) * static_cast<float>(lambert);
  };

  // 1. Camera frame, shading, culling and clipping.
  std::vector<CamTriangle> pending;
  std::vector<CamVertex> verts, poly, scratch;
  for (std::size_t m = 0; m < items.size(); ++m) {
    const TriangleMesh& mesh = *items[m].mesh;
    const bool vertex_normals = mesh.normals.size() == mesh.vertices.size();
    verts.resize(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      verts[i].p = X_camera_root * mesh.vertices[i];
      if (vertex_normals) verts[i].shade = shade_of(X_camera_root.linear() * mesh.normals[i]);
    }
    for (const auto& tri : mesh.triangles) {
      require(tri[0] < verts.size() && tri[1] < verts.size() && tri[2] < verts.size(),
              "draw_meshes: mesh " + std::to_string(m) + " has a triangle index out of range");
      std::array<CamVertex, 3> v{verts[tri[0]], verts[tri[1]], verts[tri[2]]};
      if (!v[0].p.allFinite() || !v[1].p.allFinite() || !v[2].p.allFinite()) continue;
      const Vec3 n = (v[1].p - v[0].p).cross(v[2].p - v[0].p);
      if (o.cull_back_faces && !(n.dot(v[0].p) < 0)) continue;  // camera at the origin
      if (!vertex_normals) {
        const float s = shade_of(n.dot(v[0].p) < 0 ? n : Vec3(-n));
        for (CamVertex& cv : v) cv.shade = s;
      }
      bool inside = true, outside = false;
      for (int k = 0; k < 5; ++k) {
        const double d0 = frustum.plane(k, v[0].p), d1 = frustum.plane(k, v[1].p), d2 = frustum.plane(k, v[2].p);
        inside = inside && d0 >= 0 && d1 >= 0 && d2 >= 0;
        outside = outside || (d0 < 0 && d1 < 0 && d2 < 0);
      }
      if (outside) continue;
      const double depth = (v[0].p.z() + v[1].p.z() + v[2].p.z()) / 3.0;  // of the whole triangle
      if (inside) {
        pending.push_back({v, static_cast<int>(m), depth});
        continue;
      }
      poly.assign(v.begin(), v.end());
      clip(poly, frustum, scratch);
      for (std::size_t i = 1; i + 1 < poly.size(); ++i)
        pending.push_back({{poly[0], poly[i], poly[i + 1]}, static_cast<int>(m), depth});
    }
  }

  // 2. Projection, in batches; with lens distortion, edges the lens bends are halved.
  std::vector<ScreenTriangle> screen;
  std::vector<CamTriangle> next;
  std::vector<Vec3> points;
  std::uint32_t order = 0;
  constexpr int kMaxRounds = 6;
  constexpr double kMinEdge = 1e-3;  // [m] no subdivision below
  for (int round = 0; !pending.empty(); ++round) {
    const bool refine = distorted && round < kMaxRounds;
    const int per = refine ? 6 : 3;
    points.clear();
    points.reserve(pending.size() * static_cast<std::size_t>(per));
    for (const CamTriangle& t : pending) {
      for (const CamVertex& v : t.v) points.push_back(v.p);
      if (refine)
        for (int e = 0; e < 3; ++e)
          points.push_back(0.5 * (t.v[static_cast<std::size_t>(e)].p + t.v[static_cast<std::size_t>((e + 1) % 3)].p));
    }
    const std::vector<Eigen::Vector2d> px = project(in, Isometry::Identity(), points);
    next.clear();
    for (std::size_t k = 0; k < pending.size(); ++k) {
      const CamTriangle& t = pending[k];
      const Eigen::Vector2d* p = px.data() + k * static_cast<std::size_t>(per);
      if (!p[0].allFinite() || !p[1].allFinite() || !p[2].allFinite()) continue;
      std::array<bool, 3> split{false, false, false};
      if (refine) {
        for (std::size_t e = 0; e < 3; ++e) {
          const std::size_t f = (e + 1) % 3;
          const bool ef = before(t.v[e].p, t.v[f].p);
          const Eigen::Vector2d& a = ef ? p[e] : p[f];
          const Eigen::Vector2d& b = ef ? p[f] : p[e];
          split[e] = (t.v[e].p - t.v[f].p).norm() > kMinEdge && p[3 + e].allFinite() &&
                     curve_error(a, b, p[3 + e]) > o.max_curve_error_px;
        }
      }
      const int splits = split[0] + split[1] + split[2];
      if (splits == 0) {
        ScreenTriangle s;
        for (std::size_t i = 0; i < 3; ++i)
          s.v[i] = {p[i].x(), p[i].y(), 1.0 / t.v[i].p.z(), t.v[i].shade};
        s.depth = t.depth;
        s.item = t.item;
        s.order = order++;
        screen.push_back(s);
        continue;
      }
      const auto mid = [&](std::size_t e) {
        const CamVertex& a = t.v[e];
        const CamVertex& b = t.v[(e + 1) % 3];
        return CamVertex{0.5 * (a.p + b.p), 0.5f * (a.shade + b.shade)};
      };
      const auto push = [&](const CamVertex& a, const CamVertex& b, const CamVertex& c) {
        next.push_back({{a, b, c}, t.item, t.depth});
      };
      if (splits == 3) {
        const CamVertex m0 = mid(0), m1 = mid(1), m2 = mid(2);
        push(t.v[0], m0, m2);
        push(m0, t.v[1], m1);
        push(m2, m1, t.v[2]);
        push(m0, m1, m2);
      } else if (splits == 1) {
        const std::size_t e = split[0] ? 0 : split[1] ? 1 : 2;
        const CamVertex a = t.v[e], b = t.v[(e + 1) % 3], c = t.v[(e + 2) % 3], m = mid(e);
        push(a, m, c);
        push(m, b, c);
      } else {
        const std::size_t keep = !split[0] ? 0 : !split[1] ? 1 : 2;  // the unsplit edge
        const CamVertex a = t.v[keep], b = t.v[(keep + 1) % 3], c = t.v[(keep + 2) % 3];
        const CamVertex mbc = mid((keep + 1) % 3), mca = mid((keep + 2) % 3);
        push(a, b, mbc);
        push(a, mbc, mca);
        push(mca, mbc, c);
      }
    }
    pending.swap(next);
  }

  // 3. Far to near, then blend.
  std::sort(screen.begin(), screen.end(), [](const ScreenTriangle& a, const ScreenTriangle& b) {
    if (a.depth != b.depth) return a.depth > b.depth;
    if (a.item != b.item) return a.item < b.item;
    return a.order < b.order;
  });
  Rasteriser raster(image, o.depth_test);
  for (const ScreenTriangle& t : screen) {
    Rgba c = items[static_cast<std::size_t>(t.item)].rgba;
    c[3] *= o.opacity;
    raster.fill(t, c);
  }

  // 4. Silhouettes, on top.
  if (!o.outline) return;
  std::vector<std::vector<const ScreenTriangle*>> by_item(items.size());
  for (const ScreenTriangle& t : screen) by_item[static_cast<std::size_t>(t.item)].push_back(&t);
  cv::Mat mask(image.rows, image.cols, CV_8U);
  for (std::size_t m = 0; m < items.size(); ++m) {
    if (by_item[m].empty()) continue;
    mask.setTo(0);
    for (const ScreenTriangle* t : by_item[m]) raster.mark(*t, mask);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    cv::drawContours(image, contours, -1, bgr_of(darker(items[m].rgba)), std::max(1, o.outline_thickness), cv::LINE_8);
  }
}

/// Two meshes of floor tiles in the z = 0 plane (alternating colours), facing +z.
std::array<TriangleMesh, 2> floor_tiles(double size, double tile) {
  std::array<TriangleMesh, 2> tiles;
  const int n = std::max(1, static_cast<int>(std::lround(size / tile)));
  const double h = 0.5 * n * tile;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      TriangleMesh& m = tiles[static_cast<std::size_t>((i + j) % 2)];
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      const double x0 = -h + i * tile, y0 = -h + j * tile;
      for (const auto& [x, y] : {std::pair{x0, y0}, {x0 + tile, y0}, {x0 + tile, y0 + tile}, {x0, y0 + tile}}) {
        m.vertices.emplace_back(x, y, 0.0);
        m.normals.push_back(Vec3::UnitZ());
      }
      m.triangles.push_back({base, base + 1, base + 2});
      m.triangles.push_back({base, base + 2, base + 3});
    }
  }
  return tiles;
}

cv::Mat background(const Intrinsics& in, const SyntheticOptions& o) {
  const cv::Scalar bg(o.background_bgr[0], o.background_bgr[1], o.background_bgr[2]);
  cv::Mat image(in.height, in.width, CV_8UC3, bg);
  if (o.background == SyntheticOptions::Background::Plain) return image;
  const int s = std::max(2, o.checker_px);
  const cv::Scalar light = bg * 1.8 + cv::Scalar(20, 20, 20);
  for (int y = 0; y < in.height; y += s)
    for (int x = 0; x < in.width; x += s)
      if (((x / s) + (y / s)) % 2 == 0)
        cv::rectangle(image, cv::Rect(x, y, s, s) & cv::Rect(0, 0, in.width, in.height), light, cv::FILLED);
  cv::Mat noise(in.height, in.width, CV_16SC3);
  cv::RNG rng(o.seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 10);
  cv::Mat image16;
  image.convertTo(image16, CV_16SC3);
  image16 += noise;
  image16.convertTo(image, CV_8UC3);  // saturates
  return image;
}

/// FNV-1a: a per-link brightness that does not depend on the platform.
float link_brightness(const std::string& name) {
  std::uint32_t h = 2166136261u;
  for (const char c : name) h = (h ^ static_cast<std::uint8_t>(c)) * 16777619u;
  return 0.8f + 0.35f * static_cast<float>(h % 1024u) / 1023.0f;
}

}  // namespace

cv::Scalar bgr_of(const std::array<float, 4>& rgba) {
  const SrgbTable& encode = srgb();
  return {std::round(encode(rgba[2])), std::round(encode(rgba[1])), std::round(encode(rgba[0]))};
}

void draw_meshes(cv::Mat& image_bgr, const Intrinsics& intrinsics, const Isometry& X_camera_root,
                 std::span<const NamedMesh> meshes_root, const DrawOptions& options) {
  std::vector<Item> items;
  items.reserve(meshes_root.size());
  for (const NamedMesh& m : meshes_root) items.push_back({&m.mesh, m.rgba});
  draw_items(image_bgr, intrinsics, X_camera_root, items, options);
}

cv::Mat render_synthetic(const Intrinsics& intrinsics, const Isometry& X_camera_root,
                         std::span<const NamedMesh> meshes_root, const SyntheticOptions& options) {
  validate(intrinsics, "render_synthetic: camera intrinsics");
  cv::Mat image = background(intrinsics, options);
  std::vector<Item> items;
  std::array<TriangleMesh, 2> tiles;
  if (options.floor_size > 0) {
    require(options.floor_tile > 0, "render_synthetic: floor_tile must be > 0");
    tiles = floor_tiles(options.floor_size, options.floor_tile);
    items.push_back({&tiles[0], {0.55f, 0.55f, 0.52f, 1.0f}});
    items.push_back({&tiles[1], {0.30f, 0.30f, 0.29f, 1.0f}});
  }
  for (const NamedMesh& m : meshes_root) items.push_back({&m.mesh, {m.rgba[0], m.rgba[1], m.rgba[2], 1.0f}});
  DrawOptions draw = options.draw;
  draw.opacity = 1.0f;
  draw_items(image, intrinsics, X_camera_root, items, draw);
  return image;
}

cv::Mat render_synthetic(const Model& model, const State& state, const Intrinsics& intrinsics,
                         const Isometry& X_camera_root, const SyntheticOptions& options) {
  std::vector<NamedMesh> meshes = body_meshes(model, state, options.tessellation);
  for (NamedMesh& m : meshes) {
    const BodyIndex body = model.find_body(m.name);
    bool environment = true;
    std::string link = m.name;
    if (body.is_valid()) {
      const std::span<const FrameIndex> path = model.body_path(body);
      link = model.frame(path[0]).name;
      environment = !model.moves_in_root(body);
    }
    const Rgba& base = environment ? options.environment_rgba : options.robot_rgba;
    const float k = environment ? 1.0f : link_brightness(link);
    m.rgba = {std::min(1.0f, base[0] * k), std::min(1.0f, base[1] * k), std::min(1.0f, base[2] * k), 1.0f};
  }
  return render_synthetic(intrinsics, X_camera_root, meshes, options);
}

}  // namespace kinsweep::viz
