// Tightness of the revolute operations: prints the table of docs/joints.md#tightness.
// For a unit-radius arc of width w: the radius r/ρ, and the Hausdorff distance of the
// SSCH from the convex hull of the arc, over ρ. Both sets are convex and the SSCH holds
// the hull, so the distance is max over directions u of h_SSCH(u) − h_arc(u); out of
// the arc's plane it is r, in the plane r + max_u (max_i p_i·u − h_arc(u)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <vector>

#include "kinsweep/joints/revolute.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

constexpr double kPi = std::numbers::pi;

struct Tightness {
  double radius = 0.0;     // r / ρ
  double hausdorff = 0.0;  // d_H(SSCH, conv(arc)) / ρ
};

Tightness measure(const JointOperation& op, double width) {
  JointMotion m;
  m.q = {-width / 2, width / 2};
  const testing::SweepResult r = testing::apply_checked(op, m, Vec3::UnitX());
  const double phi = width / 2;
  double excess = 0.0;
  constexpr int kDirections = 200000;
  for (int k = 0; k < kDirections; ++k) {
    const double g = -kPi + 2 * kPi * k / kDirections;
    const Vec3 u(std::cos(g), std::sin(g), 0);
    double h_pts = -1e300;
    for (const Vec3& p : r.points) h_pts = std::max(h_pts, p.dot(u));
    // Support of the arc θ ∈ [−φ, φ]: 1 if u points into the arc, else the nearer end.
    const double h_arc = std::abs(g) <= phi ? 1.0 : std::cos(std::abs(g) - phi);
    excess = std::max(excess, h_pts - h_arc);
  }
  return {r.radius, r.radius + excess};
}

TEST(RevoluteTightness, PrintsTable) {
  const std::vector<double> widths{0.01, 0.1, 0.5, 1.0, 2.0, 3.0};
  const std::vector<std::pair<std::string, JointOperationPtr>> ops{
      {"Circ1", std::make_shared<Circ1>(Vec3::UnitZ())},
      {"Circ2", std::make_shared<Circ2>(Vec3::UnitZ())},
      {"CircN N=3", std::make_shared<CircN>(Vec3::UnitZ(), 3)},
      {"CircN N=4", std::make_shared<CircN>(Vec3::UnitZ(), 4)},
      {"CircN N=8", std::make_shared<CircN>(Vec3::UnitZ(), 8)},
  };
  std::map<std::string, std::vector<Tightness>> t;
  for (const auto& [name, op] : ops)
    for (const double w : widths) t[name].push_back(measure(*op, w));

  for (const bool hausdorff : {false, true}) {
    std::printf("\n%s\n", hausdorff ? "Hausdorff distance from conv(arc) / rho" : "radius / rho");
    std::printf("| operation | points |");
    for (const double w : widths) std::printf(" w = %g |", w);
    std::printf("\n|---|---|");
    for (size_t i = 0; i < widths.size(); ++i) std::printf("---|");
    std::printf("\n");
    for (const auto& [name, op] : ops) {
      std::printf("| %s | %d |", name.c_str(), op->max_points());
      for (const Tightness& x : t[name]) std::printf(" %.3g |", hausdorff ? x.hausdorff : x.radius);
      std::printf("\n");
    }
  }

  for (size_t i = 0; i < widths.size(); ++i) {
    // More points, tighter: CircN (N > 2) beats Circ2 beats Circ1 in both measures.
    EXPECT_LT(t["Circ2"][i].hausdorff, t["Circ1"][i].hausdorff) << widths[i];
    EXPECT_LT(t["CircN N=3"][i].hausdorff, t["Circ2"][i].hausdorff) << widths[i];
    EXPECT_LT(t["CircN N=4"][i].hausdorff, t["CircN N=3"][i].hausdorff) << widths[i];
    EXPECT_LT(t["CircN N=8"][i].hausdorff, t["CircN N=4"][i].hausdorff) << widths[i];
    EXPECT_LT(t["CircN N=3"][i].radius, t["Circ2"][i].radius) << widths[i];
    // Known radii: Circ1 sin(w/2), Circ2 sin²(w/4), CircN sin²(w/(4(N−1))).
    EXPECT_NEAR(t["Circ1"][i].radius, std::sin(widths[i] / 2), 1e-15);
    EXPECT_NEAR(t["Circ2"][i].radius, std::pow(std::sin(widths[i] / 4), 2), 1e-15);
    EXPECT_NEAR(t["CircN N=8"][i].radius, std::pow(std::sin(widths[i] / 28), 2), 1e-15);
  }
}

}  // namespace
}  // namespace kinsweep
