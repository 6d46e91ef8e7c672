// PCD reader: every encoding written here and read back (organised and not, NaN entries,
// extra fields before and after x y z, COUNT > 1, double coordinates), the real PCL
// clouds in tests/data/sensors, and the errors (each names the file and the field).
#include <liblzf/lzf.h>  // the test target has no liblzf include path of its own

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "kinsweep/sensor_io/cloud_file.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

using testing::error_of;
using testing::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct FieldSpec {
  std::string name;
  int size;
  char type;
  int count;
};

// The bytes of element k of field f of point i: coordinates for x y z, a pattern otherwise.
void put_value(std::string& out, const FieldSpec& f, const Vec3& p, std::size_t i, int k) {
  const int axis = f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : -1;
  if (f.type == 'F') {
    const double v = axis >= 0 ? p[axis] : 0.25 * double(i) + k;
    if (f.size == 4) {
      const float fv = float(v);
      out.append(reinterpret_cast<const char*>(&fv), 4);
    } else {
      out.append(reinterpret_cast<const char*>(&v), 8);
    }
  } else {
    const std::uint64_t v = (i * 7 + std::uint64_t(k)) & ((f.size == 8) ? ~0ull : ((1ull << (8 * f.size)) - 1));
    out.append(reinterpret_cast<const char*>(&v), std::size_t(f.size));  // little-endian host
  }
}

std::string ascii_value(const FieldSpec& f, const Vec3& p, std::size_t i, int k) {
  const int axis = f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : -1;
  if (f.type == 'F') {
    const double v = axis >= 0 ? p[axis] : 0.25 * double(i) + k;
    if (std::isnan(v)) return "nan";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", f.size == 4 ? double(float(v)) : v);
    return buf;
  }
  return std::to_string(i * 7 + std::uint64_t(k));
}

/// A PCD file of `points` with `fields` in `encoding`; width·height must be points.size().
std::string make_pcd(const std::vector<FieldSpec>& fields, const std::vector<Vec3>& points, std::size_t width,
                     std::size_t height, const std::string& encoding) {
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) h += " " + f.name;
  h += "\nSIZE";
  for (const auto& f : fields) h += " " + std::to_string(f.size);
  h += "\nTYPE";
  for (const auto& f : fields) h += std::string(" ") + f.type;
  h += "\nCOUNT";
  for (const auto& f : fields) h += " " + std::to_string(f.count);
  h += "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
       "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points.size()) + "\nDATA " + encoding + "\n";
  std::string body;
  if (encoding == "ascii") {
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::string line;
      for (const auto& f : fields)
        for (int k = 0; k < f.count; ++k) line += (line.empty() ? "" : " ") + ascii_value(f, points[i], i, k);
      body += line + "\n";
    }
  } else if (encoding == "binary") {
    for (std::size_t i = 0; i < points.size(); ++i)
      for (const auto& f : fields)
        for (int k = 0; k < f.count; ++k) put_value(body, f, points[i], i, k);
  } else {  // binary_compressed: structure of arrays, then LZF
    std::string soa;
    for (const auto& f : fields)
      for (std::size_t i = 0; i < points.size(); ++i)
        for (int k = 0; k < f.count; ++k) put_value(soa, f, points[i], i, k);
    std::vector<char> z(soa.size() + soa.size() / 16 + 64);
    const unsigned n = soa.empty() ? 0 : lzf_compress(soa.data(), unsigned(soa.size()), z.data(), unsigned(z.size()));
    EXPECT_TRUE(soa.empty() || n > 0);
    const std::uint32_t sizes[2] = {n, std::uint32_t(soa.size())};
    body.append(reinterpret_cast<const char*>(sizes), 8);
    body.append(z.data(), n);
  }
  return h + body;
}

std::vector<Vec3> sample_points(std::size_t n, bool with_nan) {
  std::vector<Vec3> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = Vec3(0.1 * double(i) - 1.3, std::sin(double(i)) * 2.0, 0.5 + 1e-3 * double(i * i));
    if (with_nan && i % 5 == 2) p[i] = Vec3(kNaN, kNaN, kNaN);
  }
  return p;
}

// Same points (NaN where NaN), after rounding to float when the file stores floats.
void expect_same(const std::vector<Vec3>& want, const PointCloud& got, bool as_float) {
  ASSERT_EQ(got.points.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double w = as_float ? double(float(want[i][a])) : want[i][a];
      if (std::isnan(w))
        EXPECT_TRUE(std::isnan(got.points[i][a])) << "point " << i;
      else
        EXPECT_EQ(got.points[i][a], w) << "point " << i << " axis " << a;
    }
}

const std::vector<FieldSpec> kPlain = {{"x", 4, 'F', 1}, {"y", 4, 'F', 1}, {"z", 4, 'F', 1}};
// Extra fields before, between and after x y z, COUNT > 1, every integer size.
const std::vector<FieldSpec> kMixed = {{"intensity", 2, 'U', 1}, {"x", 4, 'F', 1}, {"hist", 4, 'F', 3},
                                       {"y", 4, 'F', 1},         {"label", 1, 'I', 5}, {"z", 4, 'F', 1},
                                       {"rgb", 4, 'U', 1},       {"stamp", 8, 'U', 1}};
const std::vector<FieldSpec> kDouble = {{"x", 8, 'F', 1}, {"normal_x", 4, 'F', 1}, {"y", 8, 'F', 1},
                                        {"z", 8, 'F', 1}, {"curvature", 8, 'F', 2}};

class PcdEncoding : public ::testing::TestWithParam<std::string> {};

TEST_P(PcdEncoding, UnorganisedPlainRoundTrip) {
  const TempDir dir("pcd_plain_" + GetParam());
  const auto pts = sample_points(57, false);
  const PointCloud c = read_pcd(dir.write("a.pcd", make_pcd(kPlain, pts, pts.size(), 1, GetParam())));
  expect_same(pts, c, true);
  EXPECT_EQ(c.width, pts.size());
  EXPECT_EQ(c.height, 1u);
  EXPECT_FALSE(c.organised());
}

TEST_P(PcdEncoding, OrganisedWithNaNAndExtraFields) {
  const TempDir dir("pcd_organised_" + GetParam());
  const auto pts = sample_points(8 * 6, true);
  const PointCloud c = read_pcd(dir.write("o.pcd", make_pcd(kMixed, pts, 8, 6, GetParam())));
  expect_same(pts, c, true);
  EXPECT_EQ(c.width, 8u);
  EXPECT_EQ(c.height, 6u);
  EXPECT_TRUE(c.organised());
}

TEST_P(PcdEncoding, DoubleCoordinatesKeepFullPrecision) {
  const TempDir dir("pcd_double_" + GetParam());
  auto pts = sample_points(33, true);
  pts[0] = Vec3(1.0 / 3.0, -2.0 / 7.0, 1e-9 + 1.0);  // not representable as float
  const PointCloud c = read_pcd(dir.write("d.pcd", make_pcd(kDouble, pts, 11, 3, GetParam())));
  expect_same(pts, c, false);
  EXPECT_EQ(c.points[0].x(), 1.0 / 3.0);
}

TEST_P(PcdEncoding, EmptyCloud) {
  const TempDir dir("pcd_empty_" + GetParam());
  const PointCloud c = read_pcd(dir.write("e.pcd", make_pcd(kPlain, {}, 0, 1, GetParam())));
  EXPECT_TRUE(c.points.empty());
}

INSTANTIATE_TEST_SUITE_P(Pcd, PcdEncoding, ::testing::Values("ascii", "binary", "binary_compressed"));

TEST(Pcd, AsciiAcceptsCrLfCommentsAndNoCountOrPoints) {
  const TempDir dir("pcd_ascii_loose");
  const std::string text =
      "# comment\r\nVERSION .7\r\nFIELDS x y z\r\nSIZE 4 4 4\r\nTYPE F F F\r\nWIDTH 2\r\nDATA ascii\r\n"
      "1 2 3\r\n\r\n+4.5 -5e-1 nan\r\n";
  const PointCloud c = read_pcd(dir.write("l.pcd", text));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0], Vec3(1, 2, 3));
  EXPECT_EQ(c.points[1].x(), 4.5);
  EXPECT_EQ(c.points[1].y(), -0.5);
  EXPECT_TRUE(std::isnan(c.points[1].z()));
}

// The real clouds: finite-point counts as tests/data/sensors/README.md gives them.
std::size_t finite(const PointCloud& c) {
  std::size_t n = 0;
  for (const Vec3& p : c.points) n += p.allFinite();
  return n;
}

TEST(Pcd, RealPclScenes) {
  const std::string dir = std::string(KINSWEEP_TEST_DATA) + "/sensors/pcl_scenes/";
  const PointCloud mug = read_pcd(dir + "table_scene_mug_stereo_textured.pcd");
  EXPECT_EQ(mug.width, 640u);
  EXPECT_EQ(mug.height, 480u);
  EXPECT_EQ(mug.points.size(), 640u * 480u);
  EXPECT_EQ(finite(mug), 209280u);
  const PointCloud office = read_cloud(dir + "office1.pcd");
  EXPECT_EQ(office.points.size(), 640u * 480u);
  EXPECT_EQ(finite(office), 254456u);
}

TEST(Pcd, RealKinectFrames) {
  const std::string dir = std::string(KINSWEEP_TEST_DATA) + "/sensors/pcl_kinect_sequence/";
  for (const char* f : {"frame_20121214T142255.814212", "frame_20121214T142256.068683", "frame_20121214T142256.332395"}) {
    const PointCloud c = read_pcd(dir + f + ".pcd");
    EXPECT_TRUE(c.organised());
    EXPECT_EQ(c.width, 640u);
    EXPECT_EQ(c.height, 480u);
    const std::size_t n = finite(c);
    EXPECT_GT(n, 260000u) << f;
    EXPECT_LT(n, 285000u) << f;
    // Optical frame: every finite point in front of the camera, within the Kinect's range.
    for (const Vec3& p : c.points)
      if (p.allFinite()) {
        ASSERT_GT(p.z(), 0.3) << f;
        ASSERT_LT(p.z(), 10.0) << f;
      }
  }
}

// ---- errors: each names the file and the field ---------------------------------------

void expect_error(const std::string& path, const std::string& field, const std::string& detail) {
  const std::string m = error_of([&] { (void)read_pcd(path); });
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find(": " + field + ":"), std::string::npos) << m;
  EXPECT_NE(m.find(detail), std::string::npos) << m;
}

TEST(PcdErrors, MissingFile) {
  const std::string p = "/nonexistent/kinsweep/cloud.pcd";
  expect_error(p, "file", "cannot open");
  const std::string m = error_of([&] { (void)read_cloud(p); });
  EXPECT_NE(m.find(p), std::string::npos) << m;
}

TEST(PcdErrors, TruncatedData) {
  const TempDir dir("pcd_err_trunc");
  const auto pts = sample_points(40, false);
  for (const std::string enc : {"ascii", "binary", "binary_compressed"}) {
    std::string f = make_pcd(kMixed, pts, pts.size(), 1, enc);
    f.resize(f.size() - 30);
    expect_error(dir.write(enc + ".pcd", f), "DATA", "truncated");
  }
  // Cut inside the 8-byte size header of binary_compressed.
  std::string f = make_pcd(kPlain, pts, pts.size(), 1, "binary_compressed");
  f.resize(f.find("DATA binary_compressed\n") + 23 + 5);
  expect_error(dir.write("sizes.pcd", f), "DATA", "truncated");
}

TEST(PcdErrors, CorruptLzf) {
  const TempDir dir("pcd_err_lzf");
  const auto pts = sample_points(200, false);
  std::string f = make_pcd(kPlain, pts, pts.size(), 1, "binary_compressed");
  const std::size_t data = f.find("DATA binary_compressed\n") + 23;
  // A back-reference before the start of the output: lzf_decompress returns 0.
  std::string bad = f;
  bad[data + 8] = char(0xE0);
  bad[data + 9] = char(0xFF);
  expect_error(dir.write("backref.pcd", bad), "DATA", "corrupt LZF");
  // Declared uncompressed size that the header's POINTS·point size contradicts.
  bad = f;
  bad[data + 4] = char(bad[data + 4] + 4);
  expect_error(dir.write("usize.pcd", bad), "DATA", "uncompressed size");
  // Compressed stream cut short (size field shrunk consistently): fewer bytes come out.
  bad = f;
  std::uint32_t csize;
  std::memcpy(&csize, &bad[data], 4);
  csize -= 40;
  std::memcpy(&bad[data], &csize, 4);
  expect_error(dir.write("short.pcd", bad), "DATA", "corrupt LZF");
}

TEST(PcdErrors, WrongSizes) {
  const TempDir dir("pcd_err_sizes");
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  expect_error(dir.write("points.pcd", head + "WIDTH 4\nHEIGHT 2\nPOINTS 7\nDATA ascii\n"), "POINTS",
               "differs from WIDTH");
  expect_error(dir.write("size.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n0 0 0\n"), "SIZE",
               "2 values for 3 FIELDS");
  expect_error(dir.write("count.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\nWIDTH 1\nDATA ascii\n"),
               "COUNT", "2 values");
  expect_error(dir.write("size3.pcd", "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n"), "SIZE",
               "size 3");
  expect_error(dir.write("fsize.pcd", "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n"), "TYPE",
               "F of size 2");
  expect_error(dir.write("values.pcd", head + "WIDTH 2\nDATA ascii\n1 2 3\n1 2\n"), "DATA", "point 1 has 2 values");
  expect_error(dir.write("huge.pcd", head + "WIDTH 4000000000\nHEIGHT 4000000000\nDATA binary\n"), "WIDTH",
               "exceeds");
  // 4 GiB declared, a few bytes present: refused before any allocation.
  expect_error(dir.write("lie.pcd", head + "WIDTH 100000000\nDATA binary\nabcdefgh"), "DATA", "truncated");
  std::string lie = head + "WIDTH 100000000\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {4, 1200000000u};
  lie.append(reinterpret_cast<const char*>(sizes), 8);
  lie += "abcd";
  expect_error(dir.write("lie_lzf.pcd", lie), "DATA", "more than LZF can expand");
}

TEST(PcdErrors, BadHeader) {
  const TempDir dir("pcd_err_header");
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n";
  expect_error(dir.write("enc.pcd", head + "DATA binary_lz4\n"), "DATA", "unknown encoding 'binary_lz4'");
  expect_error(dir.write("nodata.pcd", head), "DATA", "missing");
  expect_error(dir.write("type.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n"), "TYPE",
               "unknown type 'Q'");
  expect_error(dir.write("intx.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE I F F\nWIDTH 1\nDATA ascii\n"), "TYPE",
               "'x' is not F");
  expect_error(dir.write("noz.pcd", "FIELDS x y w\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n"), "FIELDS",
               "no field 'z'");
  expect_error(dir.write("width.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -3\nDATA ascii\n"), "WIDTH",
               "not a non-negative integer");
  expect_error(dir.write("key.pcd", "FIELDS x y z\nBOGUS 1\n"), "header", "unknown line 'BOGUS'");
  expect_error(dir.write("view.pcd", head + "VIEWPOINT 0 0 0 1 0 0\nDATA ascii\n0 0 0\n"), "VIEWPOINT", "7 values");
  expect_error(dir.write("num.pcd", head + "DATA ascii\n0 zero 0\n"), "DATA", "'zero' is not a number");
  expect_error(dir.write("empty.pcd", ""), "DATA", "missing");
}

}  // namespace
}  // namespace kinsweep
