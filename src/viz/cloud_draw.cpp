// Sensed clouds drawn into images and exported as cell meshes, coloured by distance.
#include "kinsweep/viz/cloud_draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/viz/render.hpp"
#include "kinsweep/viz/ssch_mesh.hpp"

namespace kinsweep::viz {
namespace {

bool finite(const Vec3& p) { return p.allFinite(); }

int byte_of(float c) { return static_cast<int>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

std::string metres(double d) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.2f", d);
  return b;
}

}  // namespace

std::array<float, 4> cloud_colour(double d, const CloudColours& colours) {
  double t = colours.span > 0 ? d / colours.span : (d > 0 ? 1.0 : 0.0);
  t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
  // Hue 0° (red) to 240° (blue) at full saturation and value.
  const double h = 4.0 * t;  // in 60° sectors
  const int sector = std::min(3, static_cast<int>(h));
  const auto f = static_cast<float>(h - sector);
  switch (sector) {
    case 0: return {1.0f, f, 0.0f, colours.alpha};         // red -> yellow
    case 1: return {1.0f - f, 1.0f, 0.0f, colours.alpha};  // yellow -> green
    case 2: return {0.0f, 1.0f, f, colours.alpha};         // green -> cyan
    default: return {0.0f, 1.0f - f, 1.0f, colours.alpha}; // cyan -> blue
  }
}

std::vector<double> point_distances(std::span<const Vec3> points, std::span<const SschView> volumes, double cap) {
  // Boxes of the volumes (grown by their radii): the distance to a box never exceeds the
  // distance to the volume inside it, so a box at least as far as the best so far is skipped.
  std::vector<Vec3> lo, hi;
  for (const SschView& v : volumes) {
    Vec3 l = Vec3::Constant(std::numeric_limits<double>::infinity()), h = -l;
    for (const Vec3& p : v.points) l = l.cwiseMin(p), h = h.cwiseMax(p);
    lo.push_back(l.array() - v.radius);
    hi.push_back(h.array() + v.radius);
  }
  std::vector<double> out(points.size(), std::numeric_limits<double>::quiet_NaN());
  DistanceCache cache;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!finite(p)) continue;
    double best = cap;
    for (std::size_t k = 0; k < volumes.size(); ++k) {
      if (volumes[k].points.empty()) continue;
      const double box = (lo[k] - p).cwiseMax(p - hi[k]).cwiseMax(0.0).norm();
      if (box >= best) continue;
      const SschView point{std::span<const Vec3>(&p, 1), 0.0};
      best = std::min(best, ssch_distance(point, volumes[k], {}, &cache).distance);
    }
    out[i] = best;
  }
  return out;
}

std::vector<Vec3> subsample(std::span<const Vec3> points, std::size_t max_points) {
  std::vector<Vec3> out;
  if (max_points == 0) return out;
  const std::size_t n = static_cast<std::size_t>(std::count_if(points.begin(), points.end(), finite));
  const std::size_t k = std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  out.reserve(std::min(n, max_points));
  std::size_t seen = 0;
  for (const Vec3& p : points) {
    if (!finite(p)) continue;
    if (seen++ % k == 0) out.push_back(p);
  }
  return out;
}

std::size_t draw_cloud(cv::Mat& image, const Intrinsics& in, const Isometry& X_camera_root,
                       std::span<const Vec3> points, std::span<const double> distances,
                       const CloudDrawOptions& options) {
  require(image.type() == CV_8UC3 && image.cols == in.width && image.rows == in.height,
          "draw_cloud: expected a CV_8UC3 image of the intrinsics' size");
  require(distances.size() == points.size(), "draw_cloud: " + std::to_string(distances.size()) + " distances for " +
                                                 std::to_string(points.size()) + " points");
  const std::vector<Eigen::Vector2d> px = project(in, X_camera_root, points);
  std::vector<std::size_t> order;
  std::vector<double> depth(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!px[i].allFinite()) continue;
    depth[i] = (X_camera_root * points[i]).z();
    if (depth[i] < options.near) continue;
    if (px[i].x() < -0.5 || px[i].y() < -0.5 || px[i].x() >= in.width - 0.5 || px[i].y() >= in.height - 0.5) continue;
    order.push_back(i);
  }
  // Far to near; the highlighted (near the robot) last of all.
  const auto key = [&](std::size_t i) {
    const bool top = options.highlight_below > 0 && distances[i] < options.highlight_below;
    return std::pair<int, double>(top ? 1 : 0, -depth[i]);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  for (const std::size_t i : order) {
    const cv::Point c(static_cast<int>(std::lround(px[i].x())), static_cast<int>(std::lround(px[i].y())));
    const cv::Scalar bgr = bgr_of(cloud_colour(distances[i], options.colours));
    const bool top = options.highlight_below > 0 && distances[i] < options.highlight_below;
    if (top) cv::circle(image, c, options.radius_px + 2, cv::Scalar(20, 20, 20), cv::FILLED, cv::LINE_8);
    if (options.radius_px <= 0) {
      image.at<cv::Vec3b>(c) = cv::Vec3b(static_cast<uchar>(bgr[0]), static_cast<uchar>(bgr[1]), static_cast<uchar>(bgr[2]));
    } else {
      cv::circle(image, c, options.radius_px, bgr, cv::FILLED, cv::LINE_8);
    }
  }
  return order.size();
}

void draw_markers(cv::Mat& image, const Intrinsics& in, const Isometry& X_camera_root, std::span<const Vec3> points,
                  const cv::Scalar& bgr, int radius_px) {
  const std::vector<Eigen::Vector2d> px = project(in, X_camera_root, points);
  for (const Eigen::Vector2d& p : px) {
    if (!p.allFinite()) continue;
    const cv::Point c(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    cv::circle(image, c, radius_px + 1, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::circle(image, c, radius_px, bgr, 2, cv::LINE_AA);
    cv::line(image, c - cv::Point(radius_px / 2, 0), c + cv::Point(radius_px / 2, 0), bgr, 1, cv::LINE_AA);
    cv::line(image, c - cv::Point(0, radius_px / 2), c + cv::Point(0, radius_px / 2), bgr, 1, cv::LINE_AA);
  }
}

void draw_cloud_legend(cv::Mat& image, const CloudColours& colours) {
  const double scale = std::max(0.35, image.rows / 1000.0);
  const int margin = static_cast<int>(std::lround(12 * scale / 0.6));
  const int w = std::min(image.cols / 3, static_cast<int>(std::lround(260 * scale / 0.6)));
  const int h = std::max(6, static_cast<int>(std::lround(14 * scale / 0.6)));
  const int text_h = static_cast<int>(std::lround(32 * scale / 0.6));
  const int x0 = image.cols - margin - w, y0 = image.rows - margin - h - text_h;
  if (w < 20 || y0 < text_h) return;
  cv::Mat back = image(cv::Rect(x0 - 4, y0 - text_h, w + 8, h + 2 * text_h + 4) & cv::Rect(0, 0, image.cols, image.rows));
  back *= 0.35;
  for (int x = 0; x < w; ++x)
    cv::line(image, {x0 + x, y0}, {x0 + x, y0 + h}, bgr_of(cloud_colour(colours.span * x / (w - 1), colours)));
  const double small = 0.8 * scale;
  const int thick = std::max(1, static_cast<int>(std::lround(1.5 * scale)));
  const cv::Scalar white(235, 235, 235);
  cv::putText(image, "cloud: distance to nearest volume", {x0, y0 - text_h / 4}, cv::FONT_HERSHEY_SIMPLEX, small, white,
              thick, cv::LINE_AA);
  cv::putText(image, "0 m", {x0, y0 + h + 3 * text_h / 4}, cv::FONT_HERSHEY_SIMPLEX, small, white, thick, cv::LINE_AA);
  const std::string right = ">= " + metres(colours.span) + " m";
  int baseline = 0;
  const int tw = cv::getTextSize(right, cv::FONT_HERSHEY_SIMPLEX, small, thick, &baseline).width;
  cv::putText(image, right, {x0 + w - tw, y0 + h + 3 * text_h / 4}, cv::FONT_HERSHEY_SIMPLEX, small, white, thick,
              cv::LINE_AA);
}

std::vector<NamedMesh> cell_meshes(std::span<const CellBall> cells, const Isometry& X_root_cloud,
                                   std::span<const double> distances, const CellMeshOptions& options) {
  require(options.segments >= 4, "cell_meshes: segments must be >= 4");
  require(options.colour_bins >= 1, "cell_meshes: colour_bins must be >= 1");
  require(distances.empty() || distances.size() == cells.size(), "cell_meshes: one distance per cell expected");
  // One unit sphere, tessellated once, scaled into every cell (inscribed, as every SSCH mesh).
  const Vec3 origin = Vec3::Zero();
  const TriangleMesh unit = tessellate(SschView{std::span<const Vec3>(&origin, 1), 1.0}, {.segments = options.segments});
  const int bins = distances.empty() ? 1 : options.colour_bins + 1;
  std::vector<NamedMesh> meshes(static_cast<std::size_t>(bins));
  const double span = options.colours.span;
  for (int b = 0; b < bins; ++b) {
    NamedMesh& m = meshes[static_cast<std::size_t>(b)];
    if (distances.empty()) {
      m.name = "cells";
      m.rgba = {0.6f, 0.6f, 0.6f, options.colours.alpha};
    } else if (b < options.colour_bins) {
      const double lo = span * b / options.colour_bins, hi = span * (b + 1) / options.colour_bins;
      m.name = "cells/" + metres(lo) + "-" + metres(hi) + "m";
      m.rgba = cloud_colour(0.5 * (lo + hi), options.colours);
    } else {
      m.name = "cells/>=" + metres(span) + "m";
      m.rgba = cloud_colour(span, options.colours);
    }
  }
  for (std::size_t c = 0; c < cells.size(); ++c) {
    int b = 0;
    if (!distances.empty()) {
      const double d = distances[c];
      b = std::isnan(d) ? 0 : std::clamp(static_cast<int>(std::floor(d / span * options.colour_bins)), 0, options.colour_bins);
    }
    TriangleMesh& mesh = meshes[static_cast<std::size_t>(b)].mesh;
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    const Vec3 centre = X_root_cloud * cells[c].center;
    for (std::size_t v = 0; v < unit.vertices.size(); ++v) {
      mesh.vertices.push_back(centre + cells[c].radius * X_root_cloud.linear() * unit.vertices[v]);
      mesh.normals.push_back(X_root_cloud.linear() * unit.normals[v]);
    }
    for (const auto& t : unit.triangles) mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
  std::erase_if(meshes, [](const NamedMesh& m) { return m.mesh.vertices.empty(); });
  return meshes;
}

void write_cells_ply(const std::string& path, std::span<const CellBall> cells, const Isometry& X_root_cloud,
                     std::span<const double> distances, const CloudColours& colours) {
  require(distances.empty() || distances.size() == cells.size(), "write_cells_ply: one distance per cell expected");
  std::ofstream out(path, std::ios::binary);
  require(static_cast<bool>(out), "cells export: cannot write '" + path + "'");
  out << "ply\nformat ascii 1.0\ncomment kinsweep obstacle cells: ball centres and radii [m]\n"
      << "element vertex " << cells.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\nproperty float radius\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  char line[160];
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const Vec3 p = X_root_cloud * cells[c].center;
    const std::array<float, 4> rgba = distances.empty() ? std::array<float, 4>{0.6f, 0.6f, 0.6f, 1.0f}
                                                        : cloud_colour(distances[c], colours);
    std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %.6g %d %d %d\n", p.x(), p.y(), p.z(), cells[c].radius,
                  byte_of(rgba[0]), byte_of(rgba[1]), byte_of(rgba[2]));
    out << line;
  }
  out.flush();
  require(static_cast<bool>(out), "cells export: writing '" + path + "' failed");
}

}  // namespace kinsweep::viz
