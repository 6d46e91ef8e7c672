// Depth images to organised clouds, and unknown space behind pixels without a reading
// (docs/sensor-input.md#depth-images, #unknown-space for the covering proof).
#include "kinsweep/sensor_io/depth_image.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "image_header.hpp"
#include "read_bytes.hpp"

namespace kinsweep {

namespace {

using sensor_io_detail::fail;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_intrinsics(const std::string& who, const DepthIntrinsics& k) {
  if (k.width <= 0 || k.height <= 0) fail(who, "intrinsics", "width and height must be positive");
  if (!(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.fx) || !std::isfinite(k.fy))
    fail(who, "intrinsics", "fx and fy must be positive and finite");
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy)) fail(who, "intrinsics", "cx and cy must be finite");
  const std::size_t n = k.distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    fail(who, "distortion", std::to_string(n) + " coefficients (OpenCV takes 4, 5, 8, 12 or 14)");
  for (double d : k.distortion)
    if (!std::isfinite(d)) fail(who, "distortion", "coefficients must be finite");
}

bool has_distortion(const DepthIntrinsics& k) {
  return std::any_of(k.distortion.begin(), k.distortion.end(), [](double d) { return d != 0.0; });
}

// Normalised coordinates (x/z, y/z) of the image points (u, v), all at once: without
// distortion directly, else by cv::undistortPoints iterated to convergence.
std::vector<cv::Point2d> normalise(const DepthIntrinsics& k, const std::vector<cv::Point2d>& uv) {
  std::vector<cv::Point2d> out(uv.size());
  if (!has_distortion(k)) {
    for (std::size_t i = 0; i < uv.size(); ++i) out[i] = {(uv[i].x - k.cx) / k.fx, (uv[i].y - k.cy) / k.fy};
    return out;
  }
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  cv::undistortPoints(uv, out, K, k.distortion, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
  return out;
}

}  // namespace

PointCloud read_depth_image(const std::string& path, const DepthIntrinsics& k, const DepthOptions& options) {
  check_intrinsics(path, k);
  if (!std::filesystem::is_regular_file(path)) fail(path, "file", "cannot open for reading");
  // Far above any depth camera's frame; keeps the read and the decoder's int sizes bounded.
  if (std::filesystem::file_size(path) > (std::uintmax_t(1) << 30)) fail(path, "file", "over 1 GiB");
  const std::string bytes = sensor_io_detail::read_bytes(path);
  // The declared size first: decoders allocate for it before anything else is known.
  const sensor_io_detail::ImageHeader header = sensor_io_detail::read_image_header(path, bytes);
  auto check_size = [&](std::uint64_t w, std::uint64_t h) {
    if (w != std::uint64_t(k.width) || h != std::uint64_t(k.height))
      fail(path, "image size", std::to_string(w) + "x" + std::to_string(h) + ", the intrinsics say " +
                                   std::to_string(k.width) + "x" + std::to_string(k.height));
  };
  check_size(header.width, header.height);
  cv::Mat img;
  try {
    const cv::Mat encoded(1, int(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    img = cv::imdecode(encoded, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception& e) {  // some malformed headers make the decoders throw
    fail(path, "image", "OpenCV cannot decode it: " + e.err);
  }
  if (img.empty()) fail(path, "image", std::string("OpenCV cannot decode this ") + header.format + " file");
  if (img.channels() != 1)
    fail(path, "image type", std::to_string(img.channels()) + " channels; a depth image has one");
  if (img.depth() != CV_16U && img.depth() != CV_32F)
    fail(path, "image type", "pixel type is neither 16-bit unsigned nor 32-bit float");
  check_size(std::uint64_t(img.cols), std::uint64_t(img.rows));
  if (img.depth() == CV_16U && !(options.depth_scale > 0 && std::isfinite(options.depth_scale)))
    fail(path, "depth_scale", "must be positive and finite");

  std::vector<cv::Point2d> uv(std::size_t(k.width) * std::size_t(k.height));
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) uv[std::size_t(v) * std::size_t(k.width) + std::size_t(u)] = {double(u), double(v)};
  const std::vector<cv::Point2d> ray = normalise(k, uv);

  PointCloud cloud;
  cloud.width = std::size_t(k.width);
  cloud.height = std::size_t(k.height);
  cloud.points.resize(uv.size());
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(k.width) + std::size_t(u);
      // z along the optical axis (not the range along the ray), as depth cameras report.
      double z = img.depth() == CV_16U ? img.at<std::uint16_t>(v, u) * options.depth_scale : img.at<float>(v, u);
      const bool reading = std::isfinite(z) && z > 0 && z > options.min_depth && z <= options.max_depth;
      cloud.points[i] = reading ? Vec3(ray[i].x * z, ray[i].y * z, z) : Vec3(kNaN, kNaN, kNaN);
    }
  return cloud;
}

void add_unknown_space(const PointCloud& depth, const DepthIntrinsics& k, const UnknownSpace& unknown,
                       std::vector<Vec3>& out) {
  const std::string who = "unknown space";
  check_intrinsics(who, k);
  if (depth.width != std::size_t(k.width) || depth.height != std::size_t(k.height) ||
      depth.points.size() != depth.width * depth.height)
    fail(who, "depth", "not the organised cloud of these intrinsics");
  const double s = unknown.spacing;
  if (!(s > 0) || !std::isfinite(s)) fail(who, "spacing", "must be positive and finite");
  if (!unknown.lo.allFinite() || !unknown.hi.allFinite() || (unknown.hi.array() < unknown.lo.array()).any())
    fail(who, "region", "lo and hi must be finite with lo <= hi");
  // Only z > 0 is in front of the camera: cut the box there (the cell grid stays
  // anchored at unknown.lo).
  const Vec3 lo(unknown.lo.x(), unknown.lo.y(), std::max(unknown.lo.z(), 0.0));
  const Vec3 hi = unknown.hi;
  if (hi.z() <= 0) return;

  // The cells of edge s tiling the box; a sample is the centre of every cell that meets
  // some unknown pixel's frustum. Dedup by cell also subsamples pixels whose footprint is
  // below s: many such pixels share one cell.
  std::int64_t n[3];
  for (int a = 0; a < 3; ++a) {
    const double cells = std::ceil((hi[a] - unknown.lo[a]) / s);
    if (!(cells < 1e6)) fail(who, "spacing", "too fine for the region (over 10^6 cells per axis)");
    n[a] = std::max<std::int64_t>(1, std::int64_t(cells));
  }
  if (double(n[0]) * double(n[1]) * double(n[2]) > double(1u << 30))
    fail(who, "spacing", "too fine for the region (over 2^30 cells)");
  std::vector<bool> hit(std::size_t(n[0] * n[1] * n[2]), false);
  auto cell = [&](double x, int a) {
    return std::clamp<std::int64_t>(std::int64_t(std::floor((x - unknown.lo[a]) / s)), 0, n[a] - 1);
  };

  // Pixel corners (u ± 0.5, v ± 0.5) in normalised coordinates; a pixel's footprint is
  // bounded by the rectangle of its four corners (exact without distortion).
  const int W = k.width, H = k.height;
  std::vector<cv::Point2d> corners_uv(std::size_t(W + 1) * std::size_t(H + 1));
  for (int v = 0; v <= H; ++v)
    for (int u = 0; u <= W; ++u) corners_uv[std::size_t(v) * std::size_t(W + 1) + std::size_t(u)] = {u - 0.5, v - 0.5};
  const std::vector<cv::Point2d> corner = normalise(k, corners_uv);
  // Distortion bends the pixel's edges between its corners: a margin of 1% of the
  // footprint keeps the rectangle around them (docs/sensor-input.md#unknown-space).
  const double margin = has_distortion(k) ? 0.01 : 0.0;

  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      if (!std::isnan(depth.points[std::size_t(v) * std::size_t(W) + std::size_t(u)].z())) continue;
      double a = 1e300, b = -1e300, c = 1e300, d = -1e300;  // [a,b]×[c,d] bounds x/z, y/z
      for (int dv = 0; dv <= 1; ++dv)
        for (int du = 0; du <= 1; ++du) {
          const cv::Point2d& p = corner[std::size_t(v + dv) * std::size_t(W + 1) + std::size_t(u + du)];
          a = std::min(a, p.x), b = std::max(b, p.x), c = std::min(c, p.y), d = std::max(d, p.y);
        }
      const double mx = margin * (b - a), my = margin * (d - c);
      a -= mx, b += mx, c -= my, d += my;
      for (std::int64_t kz = cell(lo.z(), 2); kz < n[2]; ++kz) {
        const double z0 = std::max(lo.z(), unknown.lo.z() + double(kz) * s);
        const double z1 = std::min(hi.z(), unknown.lo.z() + double(kz + 1) * s);
        if (z1 < z0) continue;
        // Over z in [z0, z1] the frustum's x = z·t, t in [a, b], spans these bounds (linear in z).
        const double x0 = std::min(z0 * a, z1 * a), x1 = std::max(z0 * b, z1 * b);
        const double y0 = std::min(z0 * c, z1 * c), y1 = std::max(z0 * d, z1 * d);
        if (x1 < lo.x() || x0 > hi.x() || y1 < lo.y() || y0 > hi.y()) continue;
        const std::int64_t kx0 = cell(x0, 0), kx1 = cell(x1, 0), ky0 = cell(y0, 1), ky1 = cell(y1, 1);
        for (std::int64_t ky = ky0; ky <= ky1; ++ky)
          for (std::int64_t kx = kx0; kx <= kx1; ++kx) hit[std::size_t((kz * n[1] + ky) * n[0] + kx)] = true;
      }
    }
  for (std::int64_t kz = 0; kz < n[2]; ++kz)
    for (std::int64_t ky = 0; ky < n[1]; ++ky)
      for (std::int64_t kx = 0; kx < n[0]; ++kx)
        if (hit[std::size_t((kz * n[1] + ky) * n[0] + kx)])
          out.emplace_back(unknown.lo.x() + (double(kx) + 0.5) * s, unknown.lo.y() + (double(ky) + 0.5) * s,
                           unknown.lo.z() + (double(kz) + 0.5) * s);
}

}  // namespace kinsweep
