// PLY (ascii and both binary byte orders, other properties, lists and elements skipped)
// and OctoMap (.bt and .ot written with the octomap library, every occupied leaf covered).
#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "kinsweep/sensor_io/cloud_file.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

using testing::error_of;
using testing::TempDir;

std::vector<Vec3> some_points(int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(0.5 * i - 3.0, std::cos(i) * 1.5, 1.0 / 3.0 + 0.01 * i);
  return p;
}

const char* kHeaderTail =
    "element vertex %d\n"
    "property float x\nproperty double y\nproperty float nx\nproperty list uchar int idx\n"
    "property float z\nproperty uchar red\n"
    "element face 2\nproperty list uchar int vertex_indices\nproperty short flags\n"
    "end_header\n";

template <class T>
void put(std::string& out, T v, bool big) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big != (std::endian::native == std::endian::big))
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

std::string make_ply(const std::vector<Vec3>& p, const std::string& format) {
  char tail[512];
  std::snprintf(tail, sizeof tail, kHeaderTail, int(p.size()));
  std::string s = "ply\nformat " + format + " 1.0\ncomment written by the test\n"
                  "element camera 1\nproperty list uint short ids\nproperty float view_px\n" + tail;
  const bool big = format == "binary_big_endian";
  if (format == "ascii") {
    s.insert(s.find("end_header\n") + 11, "3 7 8 9 0.5\n");
    std::string body;
    char line[256];
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::snprintf(line, sizeof line, "%.9g %.17g 0.1 2 4 5 %.9g 200\n", double(float(p[i].x())), p[i].y(),
                    double(float(p[i].z())));
      body += line;
    }
    s += body + "3 0 1 2 -1\n4 0 1 2 3 7\n";
    return s;
  }
  put<std::uint32_t>(s, 3, big);
  for (short id : {7, 8, 9}) put<short>(s, id, big);
  put<float>(s, 0.5f, big);
  for (std::size_t i = 0; i < p.size(); ++i) {
    put<float>(s, float(p[i].x()), big);
    put<double>(s, p[i].y(), big);
    put<float>(s, 0.1f, big);
    put<unsigned char>(s, 2, big);
    put<int>(s, 4, big);
    put<int>(s, 5, big);
    put<float>(s, float(p[i].z()), big);
    put<unsigned char>(s, 200, big);
  }
  for (int f = 0; f < 2; ++f) {
    put<unsigned char>(s, 3, big);
    for (int k = 0; k < 3; ++k) put<int>(s, k, big);
    put<short>(s, -1, big);
  }
  return s;
}

class PlyFormat : public ::testing::TestWithParam<std::string> {};

TEST_P(PlyFormat, RoundTrip) {
  const TempDir dir("ply_" + GetParam());
  const auto pts = some_points(23);
  const PointCloud c = read_cloud(dir.write("a.ply", make_ply(pts, GetParam())));
  ASSERT_EQ(c.points.size(), pts.size());
  EXPECT_EQ(c.width, pts.size());
  EXPECT_EQ(c.height, 1u);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    // Float properties: the same float (ascii holds its 9-digit decimal, parsed as double).
    EXPECT_EQ(float(c.points[i].x()), float(pts[i].x()));
    EXPECT_EQ(c.points[i].y(), pts[i].y());  // a double property keeps full precision
    EXPECT_EQ(float(c.points[i].z()), float(pts[i].z()));
    if (GetParam() != "ascii") EXPECT_EQ(c.points[i].z(), double(float(pts[i].z())));
  }
}

TEST_P(PlyFormat, TruncatedIsAnErrorNamingTheElement) {
  const TempDir dir("ply_trunc_" + GetParam());
  std::string f = make_ply(some_points(5), GetParam());
  f.resize(f.size() - 12);
  const std::string p = dir.write("t.ply", f);
  const std::string m = error_of([&] { (void)read_ply(p); });
  EXPECT_NE(m.find(p + ": element face 1: truncated data"), std::string::npos) << m;
}

INSTANTIATE_TEST_SUITE_P(Ply, PlyFormat, ::testing::Values("ascii", "binary_little_endian", "binary_big_endian"));

TEST(PlyErrors, HeaderAndSizes) {
  const TempDir dir("ply_err");
  auto expect = [&](const std::string& name, const std::string& text, const std::string& needle) {
    const std::string p = dir.write(name, text);
    const std::string m = error_of([&] { (void)read_ply(p); });
    EXPECT_NE(m.find(p + ": " + needle), std::string::npos) << m;
  };
  expect("magic.ply", "plx\n", "magic: ");
  expect("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "format: unknown encoding");
  expect("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "end_header: missing");
  expect("novertex.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n", "element vertex: missing");
  expect("noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n",
         "element vertex: no property 'z'");
  expect("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
         "property x: unknown type");
  expect("count.ply", "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "element vertex: count");
  expect("listf.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int i\nend_header\n",
         "property i: list count type");
  expect("num.ply",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
         "end_header\n1 two 3\n",
         "element vertex 0: property y: 'two' is not a number");
  // A list claiming 2^32-1 entries in a few bytes: refused before any skip.
  std::string big = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty list uint float l\n"
                    "property float x\nproperty float y\nproperty float z\nend_header\n";
  big += std::string("\xff\xff\xff\xff", 4) + std::string(12, '\0');
  expect("biglist.ply", big, "element vertex 0: truncated data (list l)");
}

// ---- OctoMap ------------------------------------------------------------------------

octomap::OcTree make_tree() {
  octomap::OcTree tree(0.05);
  // A solid 8×8×8 block of finest cells aligned on a depth-13 node: pruned into one leaf
  // three levels coarser, which the reader must expand.
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
        for (int r = 0; r < 3; ++r)
          tree.updateNode(octomap::point3d(0.025f + 0.05f * i, 0.025f + 0.05f * j, 0.025f + 0.05f * k), true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n = 0; n < 300; ++n) tree.updateNode(octomap::point3d(u(rng), u(rng), u(rng) - 1.5f), n % 3 != 0);
  tree.updateInnerOccupancy();
  tree.prune();
  return tree;
}

void expect_covers(const octomap::OcTree& tree, const PointCloud& c, double leaf) {
  EXPECT_DOUBLE_EQ(leaf, 0.05);
  const double r = leaf * std::sqrt(3.0) / 2 + 1e-6;  // centres are stored as float
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::size_t leaves = 0, coarse = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    ++leaves;
    coarse += it.getDepth() < tree.getTreeDepth();
    const double s = it.getSize();
    const Vec3 centre(it.getX(), it.getY(), it.getZ());
    for (int n = 0; n < 12; ++n) {
      // Corners first (the farthest points from any centre), then random points.
      const Vec3 off = n < 8 ? Vec3((n & 1) - 0.5, ((n >> 1) & 1) - 0.5, ((n >> 2) & 1) - 0.5)
                             : Vec3(u(rng), u(rng), u(rng));
      const Vec3 q = centre + s * off;
      double best = 1e9;
      for (const Vec3& p : c.points) best = std::min(best, (p - q).norm());
      ASSERT_LE(best, r) << "leaf at " << centre.transpose() << " size " << s;
    }
  }
  EXPECT_GT(coarse, 0u);  // the block really was pruned into a coarse leaf
  EXPECT_GT(c.points.size(), leaves);
}

TEST(OctoMap, BinaryTreeCoversEveryOccupiedLeaf) {
  const TempDir dir("octomap_bt");
  octomap::OcTree tree = make_tree();
  const std::string p = (dir.path / "map.bt").string();
  ASSERT_TRUE(tree.writeBinary(p));  // max-likelihood, pruned: what the file holds
  double leaf = 0;
  const PointCloud c = read_cloud(p, &leaf);
  expect_covers(tree, c, leaf);
}

TEST(OctoMap, FullTreeCoversEveryOccupiedLeaf) {
  const TempDir dir("octomap_ot");
  const octomap::OcTree tree = make_tree();
  const std::string p = (dir.path / "map.ot").string();
  ASSERT_TRUE(tree.write(p));
  double leaf = 0;
  const PointCloud c = read_octomap(p, &leaf);
  expect_covers(tree, c, leaf);
}

TEST(OctoMap, Errors) {
  const TempDir dir("octomap_err");
  const std::string bad = dir.write("bad.ot", "# Octomap OcTree file\nid ColorOcTree\nsize 0\nres 0.1\ndata\n");
  EXPECT_NE(error_of([&] { (void)read_octomap(bad); }).find(bad + ": "), std::string::npos);
  const std::string junk = dir.write("junk.bt", "not an octree");
  EXPECT_NE(error_of([&] { (void)read_octomap(junk); }).find(junk + ": binary octree"), std::string::npos);
  const std::string missing = (dir.path / "none.bt").string();
  EXPECT_NE(error_of([&] { (void)read_cloud(missing); }).find(missing + ": file: cannot open"), std::string::npos);
  const std::string txt = dir.write("cloud.xyz", "1 2 3\n");
  EXPECT_NE(error_of([&] { (void)read_cloud(txt); }).find(txt + ": extension"), std::string::npos);
}

}  // namespace
}  // namespace kinsweep
