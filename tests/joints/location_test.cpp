// Location operation Trans3D1: known values and seeded Monte Carlo over the ball of
// eq. (17).
#include <gtest/gtest.h>

#include <cstdio>

#include "kinsweep/joints/location.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

using testing::apply_checked;
using testing::ContainmentStats;
using testing::log_uniform;
using testing::random_direction;
using testing::uniform_real;

TEST(Trans3D1, TranslatedPointWithErrorRadius) {
  JointMotion m;
  m.translation = Vec3(1, -2, 0.5);
  m.position_error = 0.25;
  const auto r = apply_checked(Trans3D1(), m, Vec3(0.1, 0.2, 0.3));
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_NEAR((r.points[0] - Vec3(1.1, -1.8, 0.8)).norm(), 0.0, 1e-15);
  EXPECT_EQ(r.radius, 0.25);
}

TEST(LocationMonteCarlo, Trans3D1) {
  std::mt19937_64 rng(401);
  ContainmentStats st;
  for (int d = 0; d < 2000; ++d) {
    JointMotion m;
    m.translation = log_uniform(rng, -2, 2) * random_direction(rng);
    m.position_error = d % 4 == 0 ? 0.0 : d % 4 == 1 ? log_uniform(rng, -12, -4) : uniform_real(rng, 0, 2);
    const Vec3 p = log_uniform(rng, -2, 1) * random_direction(rng);
    const auto r = apply_checked(Trans3D1(), m, p);
    const double scale = std::max({p.norm(), m.translation.norm(), m.position_error});
    for (int i = 0; i < 50; ++i) {
      const double len = i % 2 ? m.position_error : m.position_error * std::cbrt(uniform_real(rng, 0, 1));
      st.check(r.view(), p + m.translation + len * random_direction(rng), scale);
    }
  }
  std::printf("%s\n", st.summary("trans3d1").c_str());
  EXPECT_GE(st.samples, 100000);
  EXPECT_EQ(st.violations, 0);
  EXPECT_GT(st.hits, 0);
}

}  // namespace
}  // namespace kinsweep
