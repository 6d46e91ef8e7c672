// Orientation operations Rot3D1, Rot3D4: known values and seeded Monte Carlo over the
// cap of eq. (14).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <numbers>

#include "kinsweep/joints/orientation.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

using testing::apply_checked;
using testing::axis_angle;
using testing::ContainmentStats;
using testing::log_uniform;
using testing::random_direction;
using testing::random_direction_orthogonal;
using testing::random_rotation;
using testing::ssch_excess;
using testing::uniform_real;
constexpr double kPi = std::numbers::pi;

JointMotion orientation_motion(const Mat3& R, double beta) {
  JointMotion m;
  m.rotation = R;
  m.angle_error = beta;
  return m;
}

TEST(Rot3D1, SmallestBallOfTheCap) {
  const Vec3 p(0, 0, 2);
  for (const double beta : {0.1, 0.7, 1.5}) {
    const auto r = apply_checked(Rot3D1(), orientation_motion(Mat3::Identity(), beta), p);
    ASSERT_EQ(r.points.size(), 1u);
    EXPECT_NEAR((r.points[0] - std::cos(beta) * p).norm(), 0.0, 1e-15);
    EXPECT_NEAR(r.radius, 2 * std::sin(beta), 1e-15);
    // Never larger than eq. (15)'s radius 2 sin(β/2)‖p‖.
    EXPECT_LE(r.radius, 2 * std::sin(beta / 2) * 2 + 1e-15);
    // The rim of the cap lies on the ball's surface.
    const Vec3 rim = axis_angle(Vec3::UnitX(), beta) * p;
    EXPECT_NEAR(ssch_excess(r.view(), rim), 0.0, 1e-14);
  }
  const auto big = apply_checked(Rot3D1(), orientation_motion(Mat3::Identity(), 2.0), p);
  EXPECT_EQ(big.points[0], Vec3::Zero());
  EXPECT_EQ(big.radius, 2.0);
}

TEST(Rot3D4, SquareTouchesCapAndDegenerateInputs) {
  const Vec3 p(0.0, 0.0, 1.0);
  const double beta = 0.6;
  const auto r = apply_checked(Rot3D4(), orientation_motion(Mat3::Identity(), beta), p);
  ASSERT_EQ(r.points.size(), 4u);
  EXPECT_NEAR(r.radius, (1 - std::cos(beta)) / 2, 1e-15);
  for (const Vec3& q : r.points) {
    EXPECT_NEAR(q.z(), (1 + std::cos(beta)) / 2, 1e-15);
    EXPECT_NEAR(q.head<2>().norm(), std::sqrt(2.0) * std::sin(beta), 1e-15);
  }
  // p* itself and rim points along e1 touch the SSCH.
  EXPECT_NEAR(ssch_excess(r.view(), p), 0.0, 1e-14);
  // p = 0 and β = 0: one point.
  EXPECT_EQ(apply_checked(Rot3D4(), orientation_motion(Mat3::Identity(), beta), Vec3::Zero()).points.size(), 1u);
  EXPECT_EQ(apply_checked(Rot3D4(), orientation_motion(Mat3::Identity(), 0.0), p).points.size(), 1u);
  // Beyond the switch angle: the origin ball.
  const auto ball = apply_checked(Rot3D4(), orientation_motion(Mat3::Identity(), 2.0), p);
  ASSERT_EQ(ball.points.size(), 1u);
  EXPECT_EQ(ball.radius, 1.0);
  EXPECT_NEAR(Rot3D4::ball_switch_angle(), 1.6280, 1e-4);
}

enum class Case { Zero, Tiny, Generic, NearHalfPi, BeyondHalfPi, NearSwitch, BeyondPi, PointAtOrigin, Count };
const char* case_name(Case c) {
  static const char* names[] = {"beta = 0",       "tiny beta",  "generic beta", "beta near pi/2",
                                "beta in (pi/2, pi)", "beta near switch", "beta >= pi", "p = 0"};
  return names[int(c)];
}

// `random_rate`: the least share of the draws not on the boundary by construction (no rim,
// β > 0, p ≠ 0) that must lie within the band of the volume's boundary.
ContainmentStats orientation_monte_carlo(const std::string& label, const JointOperation& op, std::uint64_t seed,
                                         bool expect_conservative = true, int draws = 2400, double random_rate = 0.0) {
  std::mt19937_64 rng(seed);
  const double sw = Rot3D4::ball_switch_angle();
  std::map<Case, ContainmentStats> stats, random;
  for (int d = 0; d < draws; ++d) {
    const Case c = Case(d % int(Case::Count));
    const Mat3 R = random_rotation(rng);
    Vec3 p = log_uniform(rng, -2, 1) * random_direction(rng);
    double beta = uniform_real(rng, 0, kPi / 2);
    switch (c) {
      case Case::Zero: beta = 0; break;
      case Case::Tiny: beta = log_uniform(rng, -10, -3); break;
      case Case::NearHalfPi: beta = kPi / 2 + (d % 2 ? 1 : -1) * log_uniform(rng, -14, -4); break;
      case Case::BeyondHalfPi: beta = uniform_real(rng, kPi / 2, kPi); break;
      case Case::NearSwitch: beta = sw + (d % 2 ? 1 : -1) * log_uniform(rng, -14, -4); break;
      case Case::BeyondPi: beta = uniform_real(rng, kPi, 7); break;
      case Case::PointAtOrigin: p = Vec3::Zero(); break;
      default: break;
    }
    const auto r = apply_checked(op, orientation_motion(R, beta), p);
    const Vec3 p_star = R * p;
    const double scale = std::max(p.norm(), 1e-300);
    const double top = std::min(beta, kPi);
    for (int i = 0; i < 50; ++i) {
      // Rim samples (axis ⟂ p*, angle β) touch the bound; the rest fill the cap.
      const bool rim = i % 3 == 0 && p_star.norm() > 0;
      const Vec3 axis = rim ? random_direction_orthogonal(rng, p_star.normalized()) : random_direction(rng);
      const double angle = i == 1 ? 0.0 : rim ? top : top * std::sqrt(uniform_real(rng, 0, 1));
      const Mat3 R_true = axis_angle(axis, angle) * R;  // angle(R·R_true^T) = angle <= β
      stats[c].check(r.view(), R_true * p, scale);
      // Neither a rim nor the unmoved point: on the boundary only where the bound is tight.
      if (!rim && i != 1 && c != Case::Zero && c != Case::PointAtOrigin) random[c].check(r.view(), R_true * p, scale);
    }
  }
  testing::ContainmentStats total, interior;
  for (const auto& [c, st] : stats) {
    std::printf("  %s\n", st.summary(label + " / " + case_name(c)).c_str());
    if (expect_conservative) {
      EXPECT_EQ(st.violations, 0) << label << " / " << case_name(c);
      EXPECT_GT(st.hits, 0) << label << " / " << case_name(c);
    }
    total.merge(st);
  }
  for (const auto& [c, st] : random) interior.merge(st);
  std::printf("%s\n%s\n", total.summary(label).c_str(), interior.summary(label + ", random draws").c_str());
  if (expect_conservative) {
    EXPECT_GE(total.samples, 100000);
    EXPECT_GE(interior.hit_rate(), random_rate) << label;
  }
  return total;
}

// Random draws within the band of the boundary, measured: Rot3D1 83.4 %, Rot3D4 67.5 %;
// asserted at about half.
TEST(OrientationMonteCarlo, Rot3D1) { orientation_monte_carlo("rot3d1", Rot3D1(), 301, true, 2400, 0.4); }
TEST(OrientationMonteCarlo, Rot3D4) { orientation_monte_carlo("rot3d4", Rot3D4(), 302, true, 2400, 0.3); }

// Rot3D4 with its square shrunk to f3 = 0.8·sin β (NOTES.md §1).
class Rot3D4Shrunk final : public PointwiseOperation {
 public:
  kinsweep::JointKind motion_kind() const override { return kinsweep::JointKind::Orientation; }
  std::string name() const override { return "rot3d4 f3 = 0.8 sin(beta)"; }
  int max_points() const override { return 4; }
  PointSweep apply_point(const JointMotion& m, const Vec3& p, Vec3* out) const override {
    const PointSweep s = Rot3D4().apply(m, p, out);
    if (s.count != 4) return s;
    const Vec3 centre = 0.25 * (out[0] + out[1] + out[2] + out[3]);
    for (int i = 0; i < 4; ++i) out[i] = centre + 0.8 * (out[i] - centre);
    return s;
  }
};

TEST(OrientationMonteCarlo, DetectsNonConservativeBounds) {
  const ContainmentStats f3 = orientation_monte_carlo("rot3d4 f3 = 0.8 sin(beta), expected to fail", Rot3D4Shrunk(),
                                                      303, false, 480);
  EXPECT_GT(f3.violations, 0);
  for (const bool four : {false, true}) {
    const JointOperationPtr op = four ? JointOperationPtr(std::make_shared<Rot3D4>()) : std::make_shared<Rot3D1>();
    const ContainmentStats st = orientation_monte_carlo(op->name() + " radius x 0.99, expected to fail",
                                                        testing::ScaledRadiusOperation(op, 0.99), 304, false, 480);
    EXPECT_GT(st.violations, 0) << op->name();
  }
}

}  // namespace
}  // namespace kinsweep
