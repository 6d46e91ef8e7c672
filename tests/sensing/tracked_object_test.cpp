// Tracked obstacles swept over [age, age + horizon]: every position any admissible
// velocity history reaches lies inside the swept SSCH (exact point-to-hull distance),
// the samples reach its boundary, and a shrunk radius is caught.
#include <gtest/gtest.h>

#include <random>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/sensing/tracked_object.hpp"
#include "sensing/cloud_test_support.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using testing::scaled;
using namespace testing::sensing;

// A point of the object's SSCH at capture: a random convex combination of its points
// (a vertex a quarter of the time) plus an offset in the ball (on its sphere half the time).
Vec3 sample_in(Rng& rng, const Ssch& s) {
  Vec3 p = Vec3::Zero();
  if (rng() % 4 == 0) {
    p = s.points[rng() % s.points.size()];
  } else {
    double total = 0.0;
    for (const Vec3& q : s.points) {
      const double w = uni(rng, 0.0, 1.0);
      p += w * q;
      total += w;
    }
    p /= total;
  }
  return p + s.radius * (rng() % 2 ? 1.0 : uni(rng, 0.0, 1.0)) * unit(rng);
}

// Where the point is at time t under a piecewise-constant velocity u + e_k with
// |e_k| <= δ (on the bound half the time): the histories the guarantee covers.
Vec3 moved(Rng& rng, const Vec3& p, const TrackedObject& o, double t) {
  const int pieces = 1 + static_cast<int>(rng() % 4);
  Vec3 x = p;
  for (int k = 0; k < pieces; ++k) {
    const double e = o.velocity_error * (rng() % 2 ? 1.0 : uni(rng, 0.0, 1.0));
    x += (o.velocity + e * unit(rng)) * (t / pieces);
  }
  return x;
}

struct Sweep {
  int samples = 0, violations = 0, near_boundary = 0;
  double worst_excess = -1e300;
};

Sweep run(std::uint64_t seed, int objects, double shrink) {
  Rng rng(seed);
  Sweep out;
  std::vector<Vec3> buffer;
  for (int i = 0; i < objects; ++i) {
    TrackedObject o;
    o.name = "person";
    o.shape = random_body(rng, 6, 1.0);
    if (rng() % 3 != 0) o.velocity = uni(rng, 0.0, 2.0) * unit(rng);  // else a bound alone
    o.velocity_error = rng() % 5 == 0 ? 0.0 : uni(rng, 0.0, 1.6);
    const double age = rng() % 4 == 0 ? 0.0 : uni(rng, 0.0, 0.3);
    const double horizon = rng() % 5 == 0 ? 0.0 : uni(rng, 0.0, 1.0);
    validate_tracked(o);
    buffer.resize(swept_tracked_points(o));
    SschView v = sweep_tracked(o, age, horizon, buffer);
    EXPECT_LE(v.points.size(), buffer.size());
    v.radius *= shrink;
    for (int k = 0; k < 40; ++k) {
      // Interval ends a third of the time each way, else inside.
      const int which = static_cast<int>(rng() % 3);
      const double t = which == 0 ? age : which == 1 ? age + horizon : uni(rng, age, age + horizon);
      const Vec3 x = moved(rng, sample_in(rng, o.shape), o, t);
      const double excess = reference_point_hull_distance(v.points, x).distance - v.radius;
      ++out.samples;
      out.worst_excess = std::max(out.worst_excess, excess);
      if (excess > tol(v.radius)) ++out.violations;
      if (excess > -0.02 * std::max(v.radius, 1e-3)) ++out.near_boundary;
    }
  }
  return out;
}

TEST(TrackedObject, EveryAdmissibleMotionStaysInsideTheSweep) {
  const Sweep s = run(7, scaled(500, 100), 1.0);
  EXPECT_EQ(s.violations, 0) << "worst excess " << s.worst_excess;
  // Not vacuous: the samples reach the boundary (points on the shape's sphere, moved
  // at the full velocity error to the end of the horizon). Measured near 8 %.
  EXPECT_GE(static_cast<double>(s.near_boundary) / s.samples, 0.04) << s.near_boundary << " of " << s.samples;
}

TEST(TrackedObject, AShrunkRadiusIsCaught) {
  const Sweep s = run(7, scaled(500, 100), 0.9);
  EXPECT_GT(s.violations, s.samples / 100) << s.violations << " of " << s.samples;
}

TEST(TrackedObject, ABoundAloneGrowsTheShapeInPlace) {
  TrackedObject o;
  o.name = "walker";
  o.shape.points = {Vec3(1, 0, 0), Vec3(1, 0, 1.8)};
  o.shape.radius = 0.25;
  o.velocity_error = 1.6;  // ISO 13855 walking speed
  std::vector<Vec3> out(swept_tracked_points(o));
  ASSERT_EQ(out.size(), 2u);
  const SschView v = sweep_tracked(o, 0.1, 0.4, out);
  EXPECT_EQ(v.points.size(), 2u);
  EXPECT_NEAR(v.radius, 0.25 + 1.6 * 0.5, 1e-12);
  EXPECT_GE(v.radius, 0.25 + 1.6 * 0.5);
}

TEST(TrackedObject, InvalidObjectsAreRefusedByName) {
  TrackedObject o;
  o.name = "cart";
  EXPECT_THROW(validate_tracked(o), Error);  // no points
  o.shape.points = {Vec3(0, 0, 0)};
  o.velocity = Vec3(std::nan(""), 0, 0);
  try {
    validate_tracked(o);
    FAIL() << "NaN velocity accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'cart'"), std::string::npos) << e.what();
  }
  o.velocity = Vec3::Zero();
  o.velocity_error = -1.0;
  EXPECT_THROW(validate_tracked(o), Error);
  o.velocity_error = 0.0;
  o.shape.radius = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate_tracked(o), Error);
}

}  // namespace
}  // namespace kinsweep
