// split_into_pieces: the pieces' union contains the SSCH (sampled inside and on its
// boundary), each piece within the extent asked for, and a box tiled exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "kinsweep/geometry/pieces.hpp"
#include "support/containment.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

using testing::Rng;

Ssch random_shape(Rng& rng, int kind) {
  Ssch s;
  const Mat3 R = testing::random_rotation(rng, M_PI);
  const Vec3 c(testing::uniform(rng, -3, 3), testing::uniform(rng, -3, 3), testing::uniform(rng, -3, 3));
  const Vec3 size(testing::uniform(rng, 0.05, 2.0), testing::uniform(rng, 0.05, 2.0), testing::uniform(rng, 0.0, 1.0));
  if (kind == 0) {  // a rotated box by its corners, as a URDF box arrives
    for (int k = 0; k < 8; ++k)
      s.points.push_back(c + R * Vec3((k & 1) ? size.x() : -size.x(), (k & 2) ? size.y() : -size.y(),
                                      (k & 4) ? size.z() : -size.z()) * 0.5);
  } else if (kind == 1) {  // a random cloud
    for (int k = 0; k < 4 + static_cast<int>(rng() % 30); ++k)
      s.points.push_back(c + R * Vec3(testing::uniform(rng, -1, 1) * size.x(), testing::uniform(rng, -1, 1) * size.y(),
                                      testing::uniform(rng, -1, 1) * size.z()));
  } else if (kind == 2) {  // a flat polygon (a wall given by its outline)
    for (int k = 0; k < 4 + static_cast<int>(rng() % 8); ++k)
      s.points.push_back(c + R * Vec3(testing::uniform(rng, -1, 1) * size.x(), testing::uniform(rng, -1, 1) * size.y(), 0));
  } else {  // a segment (a capsule)
    s.points = {c, c + R * Vec3(size.x() + 1.0, 0, 0)};
  }
  s.radius = (rng() % 2) ? testing::uniform(rng, 0.0, 0.1) : 0.0;
  return s;
}

TEST(Pieces, UnionContainsTheVolumeAndEachPieceIsSmall) {
  Rng rng(20261220);
  long samples = 0, near = 0, split = 0;
  double worst = -1e9;
  for (int trial = 0; trial < 400; ++trial) {
    const int kind = trial % 4;
    const Ssch shape = random_shape(rng, kind);
    const double max_extent = testing::uniform(rng, 0.1, 0.8);
    const int max_pieces = 2 + static_cast<int>(rng() % 63);
    const std::vector<Ssch> pieces = split_into_pieces(shape.view(), max_extent, max_pieces);
    const OrientedBox box = tight_box(shape.points);
    if (pieces.empty()) {
      EXPECT_LE((box.hi - box.lo).maxCoeff(), max_extent) << "trial " << trial;
      continue;
    }
    ++split;
    ASSERT_LE(static_cast<int>(pieces.size()), max_pieces);
    // Every piece is one sub-box: its extent along the box axes is the cell's.
    const Vec3 extent = box.hi - box.lo;
    const double cells = static_cast<double>(pieces.size());
    double at_extent = 1;
    for (int i = 0; i < 3; ++i) at_extent *= std::max(1.0, std::ceil(extent[i] / max_extent));
    const bool fits = at_extent <= max_pieces;
    for (const Ssch& p : pieces) {
      ASSERT_EQ(p.points.size(), 8u);
      ASSERT_GE(p.radius, shape.radius);
      Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
      for (const Vec3& x : p.points) lo = lo.cwiseMin(box.axes.transpose() * x), hi = hi.cwiseMax(box.axes.transpose() * x);
      const Vec3 piece_extent = hi - lo;
      if (fits)  // the edge did not have to grow
        EXPECT_LE(piece_extent.maxCoeff(), max_extent * (1 + 1e-9)) << "trial " << trial;
      EXPECT_NEAR(piece_extent.prod() * cells, extent.prod(), 1e-9 * (1 + extent.prod())) << "trial " << trial;
    }
    for (int k = 0; k < 300; ++k) {
      const Vec3 x = testing::sample_body_point(rng, shape);
      double excess = INFINITY;
      for (const Ssch& p : pieces) excess = std::min(excess, testing::ssch_excess(p.view(), x));
      const double scale = 1.0 + x.norm();
      ASSERT_LE(excess, 1e-9 * scale) << "trial " << trial << " kind " << kind;
      worst = std::max(worst, excess);
      ++samples;
      if (excess > -0.01 * scale) ++near;
    }
  }
  std::printf("pieces: %ld shapes split, %ld samples, worst excess %.3e m, %.1f%% within 1%% of a piece's boundary\n",
              split, samples, worst, 100.0 * near / std::max(samples, 1L));
  EXPECT_GT(split, 200);
  EXPECT_GT(near, samples / 10);  // not vacuous: samples on the hull's surface reach the pieces' boundary
}

TEST(Pieces, ABoxIsItsOwnTightBoxAndNoSplitWhenSmall) {
  Rng rng(7);
  Ssch box;
  const Mat3 R = testing::random_rotation(rng, M_PI);
  for (int k = 0; k < 8; ++k) box.points.push_back(R * Vec3((k & 1) ? 0.6 : -0.6, (k & 2) ? 0.4 : -0.4, (k & 4) ? 0.375 : -0.375));
  const OrientedBox b = tight_box(box.points);
  EXPECT_NEAR((b.hi - b.lo).prod(), 1.2 * 0.8 * 0.75, 1e-9);
  EXPECT_EQ(split_into_pieces(box.view(), 0.5, 64).size(), 3u * 2u * 2u);
  EXPECT_TRUE(split_into_pieces(box.view(), 1.3, 64).empty());
  EXPECT_TRUE(split_into_pieces(box.view(), 0.0, 64).empty());
  EXPECT_TRUE(split_into_pieces(box.view(), INFINITY, 64).empty());
  EXPECT_EQ(split_into_pieces(box.view(), 0.01, 8).size(), 8u);  // the edge grows to fit the limit
}

}  // namespace
}  // namespace kinsweep
