// The OMPL layer against independent references: certified motions against dense exact
// samples, rejected ones against the first sampled contact, the validity checker against
// reference hull distances at forward-kinematics poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/frame_poses.hpp"
#include "kinsweep/ompl/motion_validator.hpp"
#include "kinsweep/ompl/state_validity_checker.hpp"
#include "support/scale.hpp"

namespace ob = ompl::base;
using namespace kinsweep;
using kinsweep::testing::scaled;

namespace {

const char* const kArm[] = {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                            "panda_joint5", "panda_joint6", "panda_joint7"};

class OmplPanda : public ::testing::Test {
 protected:
  OmplPanda()
      : model_(load_model(KINSWEEP_SOURCE_DIR "/examples/ompl_panda/panda_shelf.yaml")),
        space_(model_, std::vector<std::string>(std::begin(kArm), std::end(kArm))),
        si_(std::make_shared<ob::SpaceInformation>(space_.make_state_space())),
        checker_(model_, 1) {
    validity_ = std::make_shared<ExactStateValidityChecker>(si_, space_);
    si_->setStateValidityChecker(validity_);
    validator_ = std::make_shared<CertifiedMotionValidator>(si_, space_);
    si_->setMotionValidator(validator_);
    si_->setup();
  }

  std::vector<double> random_configuration() {
    std::vector<double> q = space_.fixed_configuration();
    for (std::size_t i = 0; i < space_.dimension(); ++i) {
      const Interval& r = *model_.inputs()[static_cast<std::size_t>(space_.input(i))].limits;
      q[i] = std::uniform_real_distribution<double>(r.lo, r.hi)(rng_);
    }
    return q;
  }
  // A configuration near q: every planned coordinate moved by at most `step`.
  std::vector<double> near(const std::vector<double>& q, double step) {
    std::vector<double> p = q;
    for (std::size_t i = 0; i < space_.dimension(); ++i) {
      const Interval& r = *model_.inputs()[static_cast<std::size_t>(space_.input(i))].limits;
      p[i] = std::clamp(q[i] + std::uniform_real_distribution<double>(-step, step)(rng_), r.lo, r.hi);
    }
    return p;
  }
  double distance(const std::vector<double>& q) { return check_configuration(checker_, q).min_distance; }
  static std::vector<double> lerp(const std::vector<double>& a, const std::vector<double>& b, double t) {
    std::vector<double> q(a.size());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = a[i] + (b[i] - a[i]) * t;
    return q;
  }
  ob::ScopedState<> state(const std::vector<double>& q) {
    ob::ScopedState<> s(si_);
    space_.to_state(q, s.get());
    return s;
  }

  Model model_;
  PlanningSpace space_;
  ob::SpaceInformationPtr si_;
  BatchChecker checker_;
  std::shared_ptr<ExactStateValidityChecker> validity_;
  std::shared_ptr<CertifiedMotionValidator> validator_;
  std::mt19937 rng_{7};
};

TEST_F(OmplPanda, CertifiedMotionIsCollisionFreeOnDenseSamples) {
  const int motions = scaled(12, 8);
  const int samples = 1000;
  int certified = 0, close = 0;
  double smallest_gap = std::numeric_limits<double>::infinity();
  while (certified < motions) {
    const std::vector<double> a = random_configuration();
    if (distance(a) <= 0.0) continue;
    const std::vector<double> b = near(a, 0.6);
    const MotionCertification c = validator_->certify(state(a).get(), state(b).get());
    if (!c.certified()) continue;
    ++certified;
    EXPECT_TRUE(validator_->checkMotion(state(a).get(), state(b).get()));
    if (c.min_distance < 0.02) ++close;
    for (int s = 0; s <= samples; ++s) {
      const double d = distance(lerp(a, b, static_cast<double>(s) / samples));
      ASSERT_GT(d, 0.0) << "certified motion " << certified << " collides at t = " << s / double(samples);
      ASSERT_LE(c.min_distance, d + 1e-9);
      smallest_gap = std::min(smallest_gap, d - c.min_distance);
    }
  }
  // Near the boundary, or the test proves nothing: certified motions passing within 2 cm.
  EXPECT_GE(close, motions / 6) << "too few certified motions near an obstacle";
  std::printf("certified motions: %d, %d within 2 cm; smallest sampled gap above the bound %.2e m\n", certified,
              close, smallest_gap);
}

TEST_F(OmplPanda, CollidingMotionRejectedWithLastValidBeforeFirstContact) {
  const int motions = scaled(10, 6);
  const int samples = 10000;
  int found = 0, with_prefix = 0;
  std::vector<double> ratios;  // last valid time over the first sampled contact
  while (found < motions) {
    const std::vector<double> a = random_configuration();
    if (distance(a) <= 0.01) continue;
    const std::vector<double> b = near(a, 1.0);
    // First sampled contact (coarse pass, then the dense samples up to it).
    int first = -1;
    for (int s = 0; s <= samples && first < 0; s += 50)
      if (distance(lerp(a, b, static_cast<double>(s) / samples)) <= 0.0) first = s;
    if (first < 0) continue;
    for (int s = std::max(0, first - 49); s <= first; ++s)
      if (distance(lerp(a, b, static_cast<double>(s) / samples)) <= 0.0) {
        first = s;
        break;
      }
    ++found;
    const double t_contact = static_cast<double>(first) / samples;
    ob::ScopedState<> sa = state(a), sb = state(b), last(si_);
    std::pair<ob::State*, double> last_valid{last.get(), -1.0};
    ASSERT_FALSE(validator_->checkMotion(sa.get(), sb.get(), last_valid));
    ASSERT_FALSE(validator_->checkMotion(sa.get(), sb.get()));
    const double t = last_valid.second;
    ASSERT_GE(t, 0.0);
    ASSERT_LT(t, t_contact) << "last valid time past the first sampled contact";
    const std::vector<double> q_last = space_.configuration(last.get());
    const std::vector<double> q_expected = lerp(a, b, t);
    for (std::size_t i = 0; i < q_last.size(); ++i) ASSERT_NEAR(q_last[i], q_expected[i], 1e-12);
    // The prefix is certified: dense samples of [0, t] are all free.
    for (int s = 0; s <= 500; ++s) ASSERT_GT(distance(lerp(a, b, t * s / 500.0)), 0.0);
    if (t > 0.9 * t_contact) ++with_prefix;
    ratios.push_back(t / t_contact);
  }
  std::sort(ratios.begin(), ratios.end());
  std::printf("last valid time / first sampled contact: median %.4f, smallest %.4f over %d motions\n",
              ratios[ratios.size() / 2], ratios.front(), found);
  // The prefix is not trivially s1: most reach past 90 % of the way to the contact.
  EXPECT_GE(with_prefix, motions / 2);
}

// A lower bound on the distance of two SSCHs: the gap of spheres around their centroids.
double sphere_gap(const Ssch& a, const Ssch& b) {
  auto sphere = [](const Ssch& s) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : s.points) c += p;
    c /= static_cast<double>(s.points.size());
    double r = 0.0;
    for (const Vec3& p : s.points) r = std::max(r, (p - c).norm());
    return std::make_pair(c, r + s.radius);
  };
  const auto [ca, ra] = sphere(a);
  const auto [cb, rb] = sphere(b);
  return (ca - cb).norm() - ra - rb;
}

TEST_F(OmplPanda, StateValidityCheckerMatchesExactStaticDistance) {
  const int states = scaled(60, 20);
  int valid = 0, invalid = 0;
  for (int k = 0; k < states; ++k) {
    const std::vector<double> q = random_configuration();
    // Reference: Wolfe's algorithm on every checked pair at forward-kinematics poses.
    const std::vector<Isometry> X_root = frame_poses(model_, configuration_state(model_, q));
    // Pairs in order of a bounding-sphere lower bound; those above the best so far are skipped.
    std::vector<std::pair<double, std::pair<Ssch, Ssch>>> pairs;
    for (const BodyPair& pair : model_.pairs()) {
      const Body& ba = model_.bodies()[static_cast<std::size_t>(pair.a)];
      const Body& bb = model_.bodies()[static_cast<std::size_t>(pair.b)];
      Ssch a = transformed(X_root[static_cast<std::size_t>(ba.frame)], ba.shape);
      Ssch b = transformed(X_root[static_cast<std::size_t>(bb.frame)], bb.shape);
      pairs.push_back({sphere_gap(a, b), {std::move(a), std::move(b)}});
    }
    std::sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    double reference = std::numeric_limits<double>::infinity();
    for (const auto& [bound, shapes] : pairs) {
      if (bound >= reference) break;
      const auto& [a, b] = shapes;
      const double d = reference_hull_distance(a.points, b.points).distance - a.radius - b.radius;
      reference = std::min(reference, std::max(0.0, d));
    }
    ob::ScopedState<> s = state(q);
    EXPECT_NEAR(validity_->clearance(s.get()), reference, 1e-7);
    EXPECT_EQ(validity_->isValid(s.get()), reference > 1e-7) << "reference distance " << reference;
    (reference > 0.0 ? valid : invalid)++;
  }
  EXPECT_GE(valid, states / 10);
  EXPECT_GE(invalid, states / 10);
}

TEST_F(OmplPanda, NonFiniteStatesAreRejectedNamingTheJoint) {
  std::vector<double> q = random_configuration();
  const std::vector<double> good = q;
  q[2] = std::numeric_limits<double>::quiet_NaN();  // panda_joint3
  ob::ScopedState<> bad = state(q), ok = state(good), last(si_);
  EXPECT_FALSE(validity_->isValid(bad.get()));
  EXPECT_NE(validity_->last_error().find("panda_joint3"), std::string::npos) << validity_->last_error();
  EXPECT_EQ(validity_->clearance(bad.get()), -std::numeric_limits<double>::infinity());

  for (bool nan_first : {false, true}) {
    const ob::State* s1 = nan_first ? bad.get() : ok.get();
    const ob::State* s2 = nan_first ? ok.get() : bad.get();
    const MotionCertification c = validator_->certify(s1, s2);
    EXPECT_EQ(c.outcome, MotionCertification::Outcome::Invalid);
    EXPECT_NE(c.error.find("panda_joint3"), std::string::npos) << c.error;
    std::pair<ob::State*, double> last_valid{last.get(), -1.0};
    EXPECT_FALSE(validator_->checkMotion(s1, s2, last_valid));
    EXPECT_EQ(last_valid.second, 0.0);
  }
  std::pair<ob::State*, double> last_valid{last.get(), -1.0};
  ASSERT_FALSE(validator_->checkMotion(ok.get(), bad.get(), last_valid));
  EXPECT_TRUE(si_->equalStates(last.get(), ok.get()));  // s1, not a NaN interpolation
  EXPECT_GE(validator_->statistics().invalid, 4);
}

TEST_F(OmplPanda, PlanningSpaceNamesBadInputs) {
  auto message = [&](std::vector<std::string> planned, std::vector<double> q_fixed = {}) {
    try {
      PlanningSpace space(model_, std::move(planned), std::move(q_fixed));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({"elbow"}).find("'elbow'"), std::string::npos);
  EXPECT_NE(message({"panda_joint1", "panda_joint1"}).find("twice"), std::string::npos);
  EXPECT_NE(message({}, {1.0, 2.0}).find("coordinates"), std::string::npos);
  std::vector<double> q(configuration_size(model_), 0.0);
  q[7] = INFINITY;  // the finger input
  EXPECT_NE(message({}, q).find("panda_finger_joint1"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// A planar base: the Justin-class model's vehicle input planned in an SE2 space beside its
// arms and torso.

class OmplPlanarBase : public ::testing::Test {
 protected:
  OmplPlanarBase()
      : model_(load_model(KINSWEEP_SOURCE_DIR "/models/justin_like/justin_like.yaml")),
        space_(model_, {}, {}, {{"vehicle", PlanarBounds{{-0.5, 0.5}, {-0.5, 0.5}}}}),
        si_(std::make_shared<ob::SpaceInformation>(space_.make_state_space())),
        checker_(model_, 1) {
    si_->setStateValidityChecker(std::make_shared<ExactStateValidityChecker>(si_, space_));
    validator_ = std::make_shared<CertifiedMotionValidator>(si_, space_);
    si_->setMotionValidator(validator_);
    si_->setup();
    for (std::size_t i = 0; i < space_.dimension(); ++i)
      if (model_.input(space_.input(i)).kind == InputKind::Planar) yaw_ = space_.coordinate(i);  // the third
  }

  // Uniform in the planned bounds; half of them with the yaw within 0.3 rad of ±π, where
  // a short turn crosses the wrap.
  std::vector<double> random_configuration() {
    std::vector<double> q = space_.fixed_configuration();
    for (std::size_t i = 0; i < space_.dimension(); ++i)
      q[space_.coordinate(i)] = uniform(space_.bounds(i).lo, space_.bounds(i).hi);
    if (uniform(0.0, 1.0) < 0.5) q[yaw_] = std::remainder(std::numbers::pi + uniform(-0.3, 0.3), 2.0 * std::numbers::pi);
    return q;
  }
  // Every planned coordinate moved by at most `step` (the yaw too, unclamped: to_state wraps it).
  std::vector<double> near(const std::vector<double>& q, double step) {
    std::vector<double> p = q;
    for (std::size_t i = 0; i < space_.dimension(); ++i) {
      const std::size_t c = space_.coordinate(i);
      p[c] = q[c] + uniform(-step, step);
      if (c != yaw_) p[c] = std::clamp(p[c], space_.bounds(i).lo, space_.bounds(i).hi);
    }
    return p;
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double distance(const std::vector<double>& q) { return check_configuration(checker_, q).min_distance; }
  ob::ScopedState<> state(const std::vector<double>& q) {
    ob::ScopedState<> s(si_);
    space_.to_state(q, s.get());
    return s;
  }
  // The configuration OMPL's own interpolation gives at t.
  std::vector<double> interpolated(const ob::State* a, const ob::State* b, double t) {
    ob::ScopedState<> s(si_);
    si_->getStateSpace()->interpolate(a, b, t, s.get());
    return space_.configuration(s.get());
  }

  Model model_;
  PlanningSpace space_;
  ob::SpaceInformationPtr si_;
  BatchChecker checker_;
  std::shared_ptr<CertifiedMotionValidator> validator_;
  std::size_t yaw_ = 0;
  std::mt19937 rng_{11};
};

TEST_F(OmplPlanarBase, MotionIsTheSegmentOmplInterpolates) {
  ASSERT_TRUE(space_.has_planar());
  const auto* compound = si_->getStateSpace()->as<ob::CompoundStateSpace>();
  ASSERT_EQ(compound->getSubspaceCount(), 2u);
  EXPECT_EQ(compound->getSubspace(0)->getName(), "vehicle");
  EXPECT_EQ(compound->getSubspace(1)->getDimension(), space_.dimension() - 3);
  const std::size_t n = space_.fixed_configuration().size();
  int wrapped = 0;
  const int pairs = 300;
  for (int k = 0; k < pairs; ++k) {
    std::vector<double> a = random_configuration(), b = near(a, 0.8);
    // Round trip: every coordinate back, the yaw wrapped into [-π, π].
    const std::vector<double> back = space_.configuration(state(b).get());
    for (std::size_t c = 0; c < n; ++c)
      ASSERT_NEAR(c == yaw_ ? std::remainder(back[c] - b[c], 2.0 * std::numbers::pi) : back[c] - b[c], 0.0, 1e-12);
    ASSERT_LE(std::abs(back[yaw_]), std::numbers::pi);
    ob::ScopedState<> sa = state(a), sb = state(b);
    std::vector<double> q1(n), q2(n);
    space_.motion(sa.get(), sb.get(), q1, q2);
    ASSERT_LE(std::abs(q2[yaw_] - q1[yaw_]), std::numbers::pi);
    if (std::abs(space_.configuration(sb.get())[yaw_] - q1[yaw_]) > std::numbers::pi) ++wrapped;
    for (double t : {0.0, 0.1, 0.25, 0.5, 0.77, 1.0}) {
      const std::vector<double> omp = interpolated(sa.get(), sb.get(), t);
      for (std::size_t c = 0; c < n; ++c) {
        const double lerp = q1[c] + (q2[c] - q1[c]) * t;
        ASSERT_NEAR(c == yaw_ ? std::remainder(omp[c] - lerp, 2.0 * std::numbers::pi) : omp[c] - lerp, 0.0, 1e-12)
            << "coordinate " << c << " at t = " << t;
      }
    }
  }
  // The wrap is exercised: a naive segment between the two yaws would turn the long way.
  EXPECT_GE(wrapped, pairs / 10);
  std::printf("%d of %d motions turn through the yaw wrap\n", wrapped, pairs);
}

TEST_F(OmplPlanarBase, CertifiedMotionIsCollisionFreeOnDenseSamples) {
  const int motions = scaled(12, 6);
  const int samples = 500;
  int certified = 0, close = 0, wrapped = 0;
  while (certified < motions) {
    const std::vector<double> a = random_configuration();
    if (distance(a) <= 0.0) continue;
    const std::vector<double> b = near(a, 0.25);
    ob::ScopedState<> sa = state(a), sb = state(b);
    const MotionCertification c = validator_->certify(sa.get(), sb.get());
    if (!c.certified()) continue;
    ++certified;
    if (std::abs(space_.configuration(sb.get())[yaw_] - space_.configuration(sa.get())[yaw_]) > std::numbers::pi)
      ++wrapped;
    if (c.min_distance < 0.02) ++close;
    for (int s = 0; s <= samples; ++s) {
      const double t = static_cast<double>(s) / samples;
      const double d = distance(interpolated(sa.get(), sb.get(), t));
      ASSERT_GT(d, 0.0) << "certified motion " << certified << " collides at t = " << t;
      ASSERT_LE(c.min_distance, d + 1e-9);
    }
  }
  EXPECT_GE(wrapped, 1) << "no certified motion turned through the yaw wrap";
  EXPECT_GE(close, motions / 6) << "too few certified motions near an obstacle";
  std::printf("certified base motions: %d, %d through the yaw wrap, %d within 2 cm\n", certified, wrapped, close);
}

TEST_F(OmplPlanarBase, PlanningSpaceNamesBadPlanarBounds) {
  auto message = [&](std::vector<std::string> planned, std::map<std::string, PlanarBounds> planar) {
    try {
      PlanningSpace space(model_, std::move(planned), {}, std::move(planar));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const PlanarBounds ok{{-1.0, 1.0}, {-1.0, 1.0}};
  EXPECT_NE(message({"vehicle"}, {}).find("'vehicle' has no x, y bounds"), std::string::npos);
  EXPECT_NE(message({"torso_j1"}, {{"vehicle", ok}}).find("'vehicle' has planar bounds but is not planned"),
            std::string::npos);
  EXPECT_NE(message({}, {{"torso_j1", ok}}).find("'torso_j1' has planar bounds but is not planar"),
            std::string::npos);
  EXPECT_NE(message({}, {{"vehicle", {{0.0, NAN}, {0.0, 1.0}}}}).find("'vehicle': planar bounds"), std::string::npos);
  EXPECT_NE(message({}, {{"vehicle", {{1.0, 0.0}, {0.0, 1.0}}}}).find("'vehicle': planar bounds"), std::string::npos);
  EXPECT_EQ(message({"vehicle", "torso_j1"}, {{"vehicle", ok}}), "");
  // Without bounds the base is held, as before: a RealVectorStateSpace of the 1-DOF inputs.
  const PlanningSpace held(model_);
  EXPECT_FALSE(held.has_planar());
  EXPECT_NE(dynamic_cast<ob::RealVectorStateSpace*>(held.make_state_space().get()), nullptr);
}

}  // namespace
