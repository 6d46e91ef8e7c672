// JointOperation::differentiate() and braking_interval_derivative() against central
// differences, and differentiate()'s points against what the sweep writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "kinsweep/joints/braking.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/joints/prismatic.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

using testing::Rng;
using testing::uniform;

double relative(double a, double b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-3}); }

struct Worst {
  double error = 0.0;
  long entries = 0;
  void add(double a, double b) {
    error = std::max(error, relative(a, b));
    ++entries;
  }
};

// What differentiate() gives for one input point.
struct Collected final : SweepDerivativeSink {
  std::vector<Vec3> x, d_lo, d_hi;
  std::vector<Mat3> d_p;
  double r = 0.0, radius_d_lo = 0.0, radius_d_hi = 0.0;
  Vec3 radius_d_p = Vec3::Zero();
  bool smooth = true;
  void point(std::size_t, const Vec3& p, const Mat3& dp, const Vec3& lo, const Vec3& hi) override {
    x.push_back(p), d_p.push_back(dp), d_lo.push_back(lo), d_hi.push_back(hi);
  }
  void radius(std::size_t, double radius_value, const Vec3& dp, double lo, double hi, bool s) override {
    r = radius_value, radius_d_p = dp, radius_d_lo = lo, radius_d_hi = hi, smooth = s;
  }
};

SweepDerivative collect(const JointOperation& op, const JointMotion& m, const Isometry* X, const Vec3& p, Collected& c) {
  c = Collected{};
  return op.differentiate(m, X, std::span<const Vec3>(&p, 1), c);
}

// One operation at one (motion, X, p): every derivative against five-point differences
// of differentiate() itself, its points against sweep_batch()'s.
void check_operation(const JointOperation& op, const JointMotion& m, const Isometry* X, const Vec3& p, Worst& worst) {
  Collected d;
  ASSERT_EQ(collect(op, m, X, p, d), SweepDerivative::Defined) << op.name();
  // The points are the sweep's, in its order.
  std::vector<Vec3> out(static_cast<std::size_t>(op.max_points()));
  SweepTask task{std::span<const Vec3>(&p, 1), out.data(), {}};
  op.sweep_batch(m, X, std::span<SweepTask>(&task, 1));
  ASSERT_EQ(static_cast<std::size_t>(task.result.count), d.x.size()) << op.name();
  EXPECT_NEAR(task.result.radius, d.r, 1e-14 * (1.0 + p.norm())) << op.name();
  for (std::size_t i = 0; i < d.x.size(); ++i) EXPECT_LE((out[i] - d.x[i]).norm(), 1e-13 * (1.0 + p.norm() + 10.0));

  // Five-point differences (error ~h⁴): the curvature grows as 1/width, and the narrowest
  // width is 1e-3.
  const double h = 1e-5;
  const auto differences = [&](auto perturb, auto analytic_point, double analytic_radius) {
    Collected at[4];
    const double steps[4] = {2 * h, h, -h, -2 * h}, weights[4] = {-1, 8, -8, 1};
    for (int s = 0; s < 4; ++s) {
      JointMotion ms = m;
      Vec3 ps = p;
      perturb(ms, ps, steps[s]);
      ASSERT_NE(collect(op, ms, X, ps, at[s]), SweepDerivative::Unsupported);
      ASSERT_EQ(at[s].x.size(), d.x.size());
    }
    for (std::size_t i = 0; i < d.x.size(); ++i) {
      Vec3 fd = Vec3::Zero();
      for (int s = 0; s < 4; ++s) fd += weights[s] * at[s].x[i];
      fd /= 12 * h;
      const Vec3 a = analytic_point(i);
      for (int c = 0; c < 3; ++c) worst.add(a[c], fd[c]);
      for (int c = 0; c < 3; ++c) EXPECT_LE(relative(a[c], fd[c]), 1e-6) << op.name() << " point " << i;
    }
    double fd_r = 0.0;
    for (int s = 0; s < 4; ++s) fd_r += weights[s] * at[s].r;
    fd_r /= 12 * h;
    worst.add(analytic_radius, fd_r);
    EXPECT_LE(relative(analytic_radius, fd_r), 1e-6) << op.name() << " radius";
  };
  differences([](JointMotion& x, Vec3&, double s) { x.q.lo += s; }, [&](std::size_t i) { return d.d_lo[i]; }, d.radius_d_lo);
  differences([](JointMotion& x, Vec3&, double s) { x.q.hi += s; }, [&](std::size_t i) { return d.d_hi[i]; }, d.radius_d_hi);
  for (int c = 0; c < 3; ++c)
    differences([c](JointMotion&, Vec3& x, double s) { x[c] += s; }, [&](std::size_t i) { return Vec3(d.d_p[i].col(c)); },
                d.radius_d_p[c]);
}

TEST(OperationDerivative, MatchesCentralDifferences) {
  Rng rng(41);
  const char* specs[] = {"circ1", "circ2", "circn:3", "circn:8", "trans1", "trans2"};
  for (const char* spec : specs) {
    Worst worst;
    int samples = 0;
    for (int k = 0; k < 300; ++k) {
      const Vec3 axis = testing::random_unit(rng);
      const JointOperationPtr op = make_operation(parse_operation_spec(spec), axis, std::nullopt);
      JointMotion m;
      // Widths from nearly 0 to nearly 2π, both sub-arc counts (not at π itself).
      const double lo = uniform(rng, -4, 4);
      double width = k % 3 == 0 ? uniform(rng, 1e-3, 1e-2) : uniform(rng, 0.01, 3.0);
      if (k % 7 == 0) width = uniform(rng, 3.3, 6.0);
      m.q = {lo, lo + width};
      Isometry X = Isometry::Identity();
      X.linear() = testing::random_rotation(rng, std::numbers::pi);
      X.translation() = testing::in_ball(rng, 1.0);
      // Points near the axis too (not on it: ρ is not differentiable there).
      Vec3 p = testing::in_ball(rng, 1.0);
      if (k % 5 == 0) p = axis.dot(p) * axis + 1e-3 * testing::random_unit(rng).cross(axis).normalized();
      check_operation(*op, m, k % 2 ? &X : nullptr, p, worst);
      ++samples;
    }
    std::printf("%-8s %d samples, %ld entries, worst relative error %.1e\n", spec, samples, worst.entries, worst.error);
    EXPECT_GT(worst.entries, 1000);
  }
}

TEST(OperationDerivative, FlagsWhereTheFormChanges) {
  Collected d;
  const Circ2 circ2(Vec3::UnitZ());
  JointMotion m;
  m.q = {0.3, 0.3};  // a zero width grows into an arc on one side only
  EXPECT_EQ(collect(circ2, m, nullptr, Vec3(1, 0, 0), d), SweepDerivative::Kink);
  m.q = {0.0, std::numbers::pi};  // one sub-arc below π, two above
  EXPECT_EQ(collect(circ2, m, nullptr, Vec3(1, 0, 0), d), SweepDerivative::Kink);
  m.q = {0.0, 0.5};
  EXPECT_EQ(collect(circ2, m, nullptr, Vec3(0, 0, 2), d), SweepDerivative::Defined);
  EXPECT_FALSE(d.smooth);  // on the axis: ρ = 0
  EXPECT_EQ(d.x.size(), 1u);  // the centre, as the sweep writes it
  const Trans2 trans2(Vec3::UnitX());
  m.q = {0.1, 0.1};
  EXPECT_EQ(collect(trans2, m, nullptr, Vec3(1, 0, 0), d), SweepDerivative::Kink);
  JointMotion vehicle;
  EXPECT_EQ(collect(*make_operation(parse_operation_spec("vehicle_circ:2"), Vec3::UnitZ(), std::nullopt), vehicle, nullptr,
                    Vec3(1, 0, 0), d),
            SweepDerivative::Unsupported);
}

TEST(BrakingDerivative, MatchesCentralDifferences) {
  Rng rng(42);
  Worst worst;
  long kinks = 0, checked = 0;
  for (int k = 0; k < 4000; ++k) {
    JointBraking b;
    b.latency = uniform(rng, 0.0, 0.05);
    b.deceleration = uniform(rng, 0.5, 10.0);
    b.safety_factor = uniform(rng, 1.0, 2.0);
    b.position_uncertainty = k % 4 == 0 ? 0.0 : uniform(rng, 0.0, 0.01);
    b.velocity_uncertainty = k % 3 == 0 ? 0.0 : uniform(rng, 0.0, 0.05);
    b.latency_acceleration = k % 2 == 0 ? 0.0 : uniform(rng, 0.0, 5.0);
    const double q = uniform(rng, -2, 2), v = k % 11 == 0 ? 0.0 : uniform(rng, -2, 2);
    std::optional<Interval> limits;
    if (k % 5 == 0) limits = Interval{q - uniform(rng, 0.0, 0.3), q + uniform(rng, 0.0, 0.3)};
    BrakingIntervalDerivative d;
    if (!braking_interval_derivative(q, v, b, limits, d)) {
      ++kinks;
      continue;
    }
    const double h = 1e-7;
    const Interval qp = braking_interval(q + h, v, b, limits), qm = braking_interval(q - h, v, b, limits);
    const Interval vp = braking_interval(q, v + h, b, limits), vm = braking_interval(q, v - h, b, limits);
    const double fd[4] = {(qp.lo - qm.lo) / (2 * h), (vp.lo - vm.lo) / (2 * h), (qp.hi - qm.hi) / (2 * h), (vp.hi - vm.hi) / (2 * h)};
    const double an[4] = {d.lo_q, d.lo_v, d.hi_q, d.hi_v};
    // A kink within the step (a limit, or the reach leaving 0) shows as the two halves'
    // one-sided differences disagreeing: skipped, as the function is not smooth there.
    const Interval q0 = braking_interval(q, v, b, limits);
    const double one_sided[4] = {(qp.lo - q0.lo) / h, (vp.lo - q0.lo) / h, (qp.hi - q0.hi) / h, (vp.hi - q0.hi) / h};
    bool smooth = true;
    for (int c = 0; c < 4; ++c) smooth = smooth && relative(one_sided[c], fd[c]) < 1e-4;
    if (!smooth) continue;
    ++checked;
    for (int c = 0; c < 4; ++c) {
      worst.add(an[c], fd[c]);
      EXPECT_LE(relative(an[c], fd[c]), 1e-6) << "sample " << k << " entry " << c << ": " << an[c] << " vs " << fd[c];
    }
  }
  std::printf("braking: %ld checked, %ld kinks flagged, worst relative error %.1e\n", checked, kinks, worst.error);
  EXPECT_GT(checked, 2500);
  EXPECT_GT(kinks, 30);  // 61 measured: at rest without uncertainty, and at the limits
}

}  // namespace
}  // namespace kinsweep
