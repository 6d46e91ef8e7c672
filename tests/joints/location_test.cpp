// Location operation Trans3D1: known values and seeded Monte Carlo over the ball of
// eq. (17).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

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

ContainmentStats location_monte_carlo(const std::string& label, const JointOperation& op, std::uint64_t seed,
                                      bool expect_conservative = true, int draws = 2000) {
  std::mt19937_64 rng(seed);
  ContainmentStats st, random;
  for (int d = 0; d < draws; ++d) {
    JointMotion m;
    m.translation = log_uniform(rng, -2, 2) * random_direction(rng);
    m.position_error = d % 4 == 0 ? 0.0 : d % 4 == 1 ? log_uniform(rng, -12, -4) : uniform_real(rng, 0, 2);
    const Vec3 p = log_uniform(rng, -2, 1) * random_direction(rng);
    const auto r = apply_checked(op, m, p);
    const double scale = std::max({p.norm(), m.translation.norm(), m.position_error});
    for (int i = 0; i < 50; ++i) {
      const bool on_sphere = i % 2;
      const double len = on_sphere ? m.position_error : m.position_error * std::cbrt(uniform_real(rng, 0, 1));
      const Vec3 x = p + m.translation + len * random_direction(rng);
      st.check(r.view(), x, scale);
      // Uniform in the ball of a non-zero error: on its boundary only by chance.
      if (!on_sphere && m.position_error > 0) random.check(r.view(), x, scale);
    }
  }
  std::printf("%s\n%s\n", st.summary(label).c_str(), random.summary(label + ", uniform in the ball").c_str());
  if (!expect_conservative) return st;
  EXPECT_GE(st.samples, 100000);
  EXPECT_EQ(st.violations, 0);
  EXPECT_GE(random.hit_rate(), 0.2);  // measured 37.3 %: the ball is the exact set
  return st;
}

TEST(LocationMonteCarlo, Trans3D1) { location_monte_carlo("trans3d1", Trans3D1(), 401); }

// Negative control: a ball 1 % too small is found out.
TEST(LocationMonteCarlo, DetectsShrunkRadius) {
  const testing::ScaledRadiusOperation shrunk(std::make_shared<Trans3D1>(), 0.99);
  EXPECT_GT(location_monte_carlo("trans3d1 radius x 0.99, expected to fail", shrunk, 402, false, 200).violations, 0);
}

}  // namespace
}  // namespace kinsweep
