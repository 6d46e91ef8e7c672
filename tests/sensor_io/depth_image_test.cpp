// Depth images: back-projection (pinhole and OpenCV distortion), the type and size
// errors, unknown space covering every frustum point within spacing·√3/2, and THE
// cross-check: the PCL Kinect frames' PCD clouds against their own 16-bit depth images.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "kinsweep/sensor_io/cloud_file.hpp"
#include "kinsweep/sensor_io/depth_image.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

using testing::error_of;
using testing::TempDir;

// 16-bit PGM (big-endian samples): OpenCV reads it as CV_16UC1.
std::string pgm16(int w, int h, const std::vector<std::uint16_t>& d) {
  std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n65535\n";
  for (std::uint16_t v : d) s += char(v >> 8), s += char(v & 0xff);
  return s;
}

// Minimal uncompressed little-endian TIFF of 32-bit float samples (SampleFormat 3).
std::string tiff_float(int w, int h, const std::vector<float>& d) {
  std::string s = "II*";
  s += '\0';
  auto u16 = [&](std::uint16_t v) { s += char(v & 0xff), s += char(v >> 8); };
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) s += char((v >> (8 * i)) & 0xff);
  };
  u32(8);
  const std::uint16_t n = 10;
  u16(n);
  auto entry = [&](std::uint16_t tag, std::uint16_t type, std::uint32_t value) {
    u16(tag), u16(type), u32(1), u32(value);  // SHORT values sit in the low bytes
  };
  const std::uint32_t data = 8 + 2 + 12 * n + 4;
  entry(256, 4, std::uint32_t(w));
  entry(257, 4, std::uint32_t(h));
  entry(258, 3, 32);
  entry(259, 3, 1);
  entry(262, 3, 1);
  entry(273, 4, data);
  entry(277, 3, 1);
  entry(278, 4, std::uint32_t(h));
  entry(279, 4, std::uint32_t(4 * d.size()));
  entry(339, 3, 3);
  u32(0);
  s.append(reinterpret_cast<const char*>(d.data()), 4 * d.size());
  return s;
}

DepthIntrinsics small(int w, int h) { return {.width = w, .height = h, .fx = 20, .fy = 22, .cx = 7.5, .cy = 5.0}; }

// OpenCV's forward model (k1 k2 p1 p2 k3): normalised (x, y) to pixel (u, v).
void distort(const DepthIntrinsics& k, double x, double y, double& u, double& v) {
  const auto& d = k.distortion;
  const double r2 = x * x + y * y, radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  u = k.fx * xd + k.cx, v = k.fy * yd + k.cy;
}

TEST(DepthImage, SixteenBitBackProjection) {
  const TempDir dir("depth16");
  const int w = 16, h = 12;
  std::vector<std::uint16_t> d(w * h);
  for (int i = 0; i < w * h; ++i) d[i] = i % 7 == 3 ? 0 : std::uint16_t(800 + 3 * i);
  const auto k = small(w, h);
  const PointCloud c = read_depth_image(dir.write("d.pgm", pgm16(w, h, d)), k);
  ASSERT_EQ(c.points.size(), std::size_t(w * h));
  EXPECT_EQ(c.width, std::size_t(w));
  EXPECT_EQ(c.height, std::size_t(h));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      const Vec3& p = c.points[i];
      if (d[i] == 0) {
        EXPECT_TRUE(std::isnan(p.x()) && std::isnan(p.y()) && std::isnan(p.z()));
        continue;
      }
      const double z = d[i] * 0.001;
      EXPECT_NEAR(p.z(), z, 1e-15);
      EXPECT_NEAR(p.x(), (u - k.cx) / k.fx * z, 1e-14);
      EXPECT_NEAR(p.y(), (v - k.cy) / k.fy * z, 1e-14);
    }
  // min/max depth turn readings into no reading.
  const PointCloud clipped = read_depth_image(dir.path.string() + "/d.pgm", k, {.min_depth = 0.9, .max_depth = 1.0});
  for (int i = 0; i < w * h; ++i) {
    const double z = d[i] * 0.001;
    EXPECT_EQ(std::isnan(clipped.points[i].z()), !(z > 0.9 && z <= 1.0)) << i;
  }
}

TEST(DepthImage, FloatMetresWithNaNAndZero) {
  const TempDir dir("depth32");
  const int w = 16, h = 12;
  std::vector<float> d(w * h);
  for (int i = 0; i < w * h; ++i) d[i] = i % 5 == 0 ? NAN : i % 5 == 1 ? 0.0f : 0.5f + 0.01f * i;
  const auto k = small(w, h);
  const PointCloud c = read_depth_image(dir.write("d.tiff", tiff_float(w, h, d)), k, {.depth_scale = 123});
  for (int i = 0; i < w * h; ++i) {
    if (i % 5 <= 1) {
      EXPECT_TRUE(std::isnan(c.points[i].z())) << i;
    } else {
      EXPECT_EQ(c.points[i].z(), double(d[i])) << i;  // metres, depth_scale ignored
      EXPECT_NEAR(c.points[i].x(), ((i % w) - k.cx) / k.fx * d[i], 1e-12);
    }
  }
}

TEST(DepthImage, DistortedRaysReprojectToTheirPixels) {
  const TempDir dir("depth_dist");
  const int w = 64, h = 48;
  auto k = small(w, h);
  k.fx = k.fy = 50, k.cx = 31.5, k.cy = 23.5;
  k.distortion = {-0.28, 0.09, 0.001, -0.0015, -0.01};
  const PointCloud c = read_depth_image(dir.write("d.pgm", pgm16(w, h, std::vector<std::uint16_t>(w * h, 1500))), k);
  double worst = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Vec3& p = c.points[v * w + u];
      ASSERT_NEAR(p.z(), 1.5, 1e-12);
      double pu, pv;
      distort(k, p.x() / p.z(), p.y() / p.z(), pu, pv);
      worst = std::max({worst, std::abs(pu - u), std::abs(pv - v)});
    }
  EXPECT_LT(worst, 1e-6) << "reprojection error [px]";
}

TEST(DepthImage, Errors) {
  const TempDir dir("depth_err");
  const auto k = small(16, 12);
  auto expect = [&](const std::string& p, const std::string& needle, DepthIntrinsics kk) {
    const std::string m = error_of([&] { (void)read_depth_image(p, kk); });
    EXPECT_NE(m.find(p + ": " + needle), std::string::npos) << m;
  };
  expect((dir.path / "none.png").string(), "file: cannot open", k);
  expect(dir.write("junk.png", "not an image"), "image: not a PNG, TIFF, PGM or PFM file", k);
  expect(dir.write("cut.png", std::string("\x89PNG\r\n\x1a\n", 8)), "image header: a PNG file without its IHDR", k);
  expect(dir.write("cut.pgm", "P5\n16"), "image header: a PNM header without", k);
  expect(dir.write("eight.pgm", "P5\n16 12\n255\n" + std::string(16 * 12, '\x10')), "image type: pixel type", k);
  expect(dir.write("rgb.ppm", "P6\n16 12\n255\n" + std::string(3 * 16 * 12, '\x10')), "image type: 3 channels", k);
  const std::string ok = dir.write("ok.pgm", pgm16(16, 12, std::vector<std::uint16_t>(16 * 12, 1000)));
  expect(ok, "image size: 16x12, the intrinsics say 17x12", small(17, 12));
  auto bad = k;
  bad.fx = 0;
  expect(ok, "intrinsics: fx and fy", bad);
  bad = k;
  bad.distortion = {0.1, 0.2, 0.3};
  expect(ok, "distortion: 3 coefficients", bad);
  // A TIFF header that made OpenCV's decoder throw (found by fuzz_depth; its first byte
  // picks the container there) declares 65287x65535 pixels: refused from the header now,
  // before the decoder runs (the read still turns a decoder's cv::Exception into an Error).
  std::ifstream in(std::string(KINSWEEP_SOURCE_DIR) + "/fuzz/corpus/depth/regression-imread-throws", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1u);
  expect(dir.write("throws.tiff", bytes.substr(1)), "image size: 65287x65535, the intrinsics say 16x12", k);
}

// A few hundred bytes whose header declares a huge image (found by fuzz_depth: OpenCV
// allocated 3.9 GB for one) are refused from the header, before any decoder allocates.
TEST(DepthImage, HugeDeclaredSizesAreRefusedBeforeDecoding) {
  const TempDir dir("depth_huge");
  const auto k = small(16, 12);
  auto expect = [&](const std::string& p, const std::string& needle) {
    const std::string m = error_of([&] { (void)read_depth_image(p, k); });
    EXPECT_NE(m.find(p + ": " + needle), std::string::npos) << m;
  };
  std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\x01\x86\xa0\0\x01\x86\xa0\x10\0\0\0\0", 13);  // 100000 x 100000, 16-bit grey
  expect(dir.write("huge.png", png), "image size: 100000x100000, the intrinsics say 16x12");
  expect(dir.write("huge.tiff", tiff_float(100000, 100000, std::vector<float>(4, 1.0f))),
         "image size: 100000x100000, the intrinsics say 16x12");
  expect(dir.write("huge.pgm", "P5\n# a comment\n100000 100000\n65535\n"),
         "image size: 100000x100000, the intrinsics say 16x12");
  expect(dir.write("huge.pfm", "Pf\n100000 100000\n-1\n"), "image size: 100000x100000, the intrinsics say 16x12");
  // The right size, but strips (or tiles) that OpenCV would allocate whole.
  std::string strips = tiff_float(16, 12, std::vector<float>(16 * 12, 1.0f));
  const std::size_t rows_per_strip = 8 + 2 + 12 * 7 + 8;  // entry 278's value
  strips[rows_per_strip] = '\xff', strips[rows_per_strip + 1] = '\xff', strips[rows_per_strip + 2] = '\xff';
  expect(dir.write("strips.tiff", strips), "image header: TIFF strips of 16777215 rows in an image of 12");
  std::string samples = tiff_float(16, 12, std::vector<float>(16 * 12, 1.0f));
  samples[8 + 2 + 12 * 6 + 8] = 3;  // entry 277, SamplesPerPixel
  expect(dir.write("samples.tiff", samples), "image type: 3 samples per pixel");
  std::string cut = tiff_float(16, 12, {});
  cut[4] = '\xff';  // the first directory's offset, past the end
  expect(dir.write("cut.tiff", cut), "image header: the first TIFF directory lies outside the file");
  // A PFM of the right size reads (float metres, little-endian for a negative scale).
  const std::vector<float> metres(16 * 12, 1.5f);
  const std::string pfm = "Pf\n16 12\n-1\n" + std::string(reinterpret_cast<const char*>(metres.data()), 4 * metres.size());
  const PointCloud c = read_depth_image(dir.write("ok.pfm", pfm), k);
  ASSERT_EQ(c.points.size(), metres.size());
  for (const Vec3& p : c.points) EXPECT_EQ(p.z(), 1.5);
}

// ---- unknown space -------------------------------------------------------------------

// Every sampled point of an unknown pixel's frustum inside the box has a sample within
// spacing·√3/2; pixels with readings add nothing.
void check_unknown(const DepthIntrinsics& k, bool distorted) {
  const TempDir dir(distorted ? "unknown_dist" : "unknown");
  const int w = k.width, h = k.height;
  std::vector<std::uint16_t> d(w * h, 900);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if ((u > 3 && u < 9 && v > 2 && v < 8) || u == 0 || (u + v) % 11 == 0) d[v * w + u] = 0;
  const PointCloud depth = read_depth_image(dir.write("d.pgm", pgm16(w, h, d)), k);
  const UnknownSpace box{.lo = Vec3(-0.6, -0.4, 0.2), .hi = Vec3(0.5, 0.45, 1.7), .spacing = 0.05};
  std::vector<Vec3> samples;
  add_unknown_space(depth, k, box, samples);
  ASSERT_FALSE(samples.empty());
  const double r = box.spacing * std::sqrt(3.0) / 2 + 1e-12;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> un(-1.0, 1.0), uz(0.0, 1.8);
  int checked = 0;
  for (int n = 0; n < 400000 && checked < 4000; ++n) {
    // A random point in front of the camera; which pixel's frustum is it in?
    const double z = uz(rng), x = un(rng) * z, y = un(rng) * z;
    const Vec3 q(x, y, z);
    if ((q.array() < box.lo.array()).any() || (q.array() > box.hi.array()).any()) continue;
    double u, v;
    if (distorted)
      distort(k, x / z, y / z, u, v);
    else
      u = k.fx * x / z + k.cx, v = k.fy * y / z + k.cy;
    const int pu = int(std::floor(u + 0.5)), pv = int(std::floor(v + 0.5));
    if (pu < 0 || pu >= w || pv < 0 || pv >= h || d[pv * w + pu] != 0) continue;
    double best = 1e9;
    for (const Vec3& s : samples) best = std::min(best, (s - q).norm());
    ASSERT_LE(best, r) << "point " << q.transpose() << " of pixel " << pu << "," << pv;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  std::vector<Vec3> none;
  const PointCloud full = read_depth_image(dir.write("full.pgm", pgm16(w, h, std::vector<std::uint16_t>(w * h, 900))), k);
  add_unknown_space(full, k, box, none);
  EXPECT_TRUE(none.empty());
}

TEST(UnknownSpace, CoversEveryFrustumPointInTheBox) { check_unknown(small(16, 12), false); }

TEST(UnknownSpace, CoversWithDistortion) {
  auto k = small(16, 12);
  k.distortion = {-0.25, 0.07, 0.002, -0.001, 0.0};
  check_unknown(k, true);
}

TEST(UnknownSpace, Errors) {
  PointCloud wrong;
  wrong.width = 3;
  wrong.height = 2;
  wrong.points.resize(6);
  std::vector<Vec3> out;
  EXPECT_NE(error_of([&] { add_unknown_space(wrong, small(16, 12), {}, out); }).find("unknown space: depth"),
            std::string::npos);
}

// ---- THE cross-check: PCD clouds against the depth images they were made from --------

TEST(DepthImage, KinectFramesAgreeWithTheirPcdClouds) {
  const std::string dir = std::string(KINSWEEP_TEST_DATA) + "/sensors/pcl_kinect_sequence/";
  // intrinsics.xml: fx = fy = 525, cx = 320, cy = 240, z_multiplication_factor 0.001.
  const DepthIntrinsics k{.width = 640, .height = 480, .fx = 525, .fy = 525, .cx = 320, .cy = 240};
  for (const char* f : {"frame_20121214T142255.814212", "frame_20121214T142256.068683", "frame_20121214T142256.332395"}) {
    const PointCloud pcd = read_pcd(dir + f + ".pcd");
    const PointCloud img = read_depth_image(dir + f + "_depth.tiff", k);
    ASSERT_EQ(pcd.points.size(), img.points.size());
    std::size_t valid = 0, mismatched = 0;
    double dz = 0, dxy = 0, rel = 0;
    for (std::size_t i = 0; i < pcd.points.size(); ++i) {
      const bool a = pcd.points[i].allFinite(), b = img.points[i].allFinite();
      if (a != b) {
        ++mismatched;
        continue;
      }
      if (!a) continue;
      ++valid;
      const Vec3 e = pcd.points[i] - img.points[i];
      dz = std::max(dz, std::abs(e.z()));
      dxy = std::max({dxy, std::abs(e.x()), std::abs(e.y())});
      rel = std::max(rel, e.norm() / img.points[i].z());
    }
    std::printf("%s: %zu valid in both, %zu valid in one only, max |dz| %.3g m, max |dx|,|dy| %.3g m, "
                "max |d|/z %.3g\n", f, valid, mismatched, dz, dxy, rel);
    EXPECT_EQ(mismatched, 0u) << f;
    EXPECT_GT(valid, 260000u) << f;
    // Same depth to float rounding of the millimetre value: the PCD stores float z.
    EXPECT_LT(dz, 1e-6) << f;
    EXPECT_LT(rel, 1e-6) << f;
  }
}

}  // namespace
}  // namespace kinsweep
