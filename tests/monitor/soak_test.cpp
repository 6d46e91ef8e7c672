// Soak: many monitor cycles on justin_like and the Panda with random states, a share of
// them hostile. Every cycle must not allocate and must finish; every invalid state must
// give its error, naming the joint, and STOP; and for valid states no sampled
// configuration may come closer than the distance the cycle reports for a pair, so no
// "safe" verdict hides a collision. CI runs a reduced count; KINSWEEP_SOAK_CYCLES sets
// the count per robot (docs/hardening.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "support/allocation_count.hpp"
#include "support/random_state.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"
#include "support/scratch.hpp"

#include <nlohmann/json.hpp>

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

long soak_cycles() {
  if (const char* text = std::getenv("KINSWEEP_SOAK_CYCLES")) return std::max(1L, std::atol(text));
  return scaled(5000, 500);
}

Model justin_like() { return load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml"); }

Model panda() {
  LoadOptions o;
  o.srdf = std::string(KINSWEEP_TEST_DATA) + "/panda/panda.srdf";
  return load_model(std::string(KINSWEEP_TEST_DATA) + "/panda/panda.urdf", o);
}

enum class Kind { Valid, Extreme, Invalid };

// Valid but far outside normal operation: 10^3 rad intervals, 10^9 velocities,
// positions beyond the limits, vehicles braking over kilometres.
void make_extreme(Rng& rng, const Model& model, State& s) {
  const int n = 1 + static_cast<int>(rng() % 3);
  for (int k = 0; k < n; ++k) {
    const std::size_t i = rng() % s.inputs.size();
    InputState& x = s.inputs[i];
    if (model.inputs()[i].kind == InputKind::OneDof) {
      switch (rng() % 3) {
        case 0:
          x.mode = InputState::Mode::Interval;
          x.interval = {-500.0, 500.0 * uniform(rng, 0, 1)};
          break;
        case 1:
          x.mode = InputState::Mode::PositionVelocity;
          x.position = uniform(rng, -1e3, 1e3);
          x.velocity = (rng() % 2) ? 1e9 : -1e9;
          break;
        default:
          x.mode = InputState::Mode::Interval;
          x.interval = {1e3, 1e3 + uniform(rng, 0, 1)};
          break;
      }
      continue;
    }
    x.mode = InputState::Mode::Pose;
    if (rng() % 2) {
      x.from_velocity = true;
      x.linear_velocity = (rng() % 2) ? 1e9 : -1e9;
      x.angular_velocity = uniform(rng, -1e9, 1e9);
    } else {
      x.from_velocity = false;
      x.s = {-1e3, 1e3};
      x.alpha = {-1e3, 1e3};
    }
    x.position_error = 1e3 * uniform(rng, 0, 1);
    x.angle_error = 1e3;
    x.phi = {-1e3, 1e3};
    x.phi = testing::swept_travel(model, model.inputs()[i], x.phi);  // sideways only where it is swept
  }
}

struct Corruption {
  StateError error;
  int input;  // -1: the whole state
};

// Makes one input (or the state's size) invalid in a way the mode actually reads.
Corruption make_invalid(Rng& rng, const Model& model, const Model& other, State& s) {
  const double bad[] = {kNaN, kInf, -kInf};
  const double nonfinite = bad[rng() % 3];
  switch (rng() % 12) {
    case 0:
      s.inputs.pop_back();
      return {StateError::WrongSize, -1};
    case 1:
      s = State::null(other);
      return {StateError::WrongSize, -1};
    case 2:
      s.inputs.clear();
      return {StateError::WrongSize, -1};
    default:
      break;
  }
  const int i = static_cast<int>(rng() % s.inputs.size());
  InputState& x = s.inputs[static_cast<std::size_t>(i)];
  if (model.inputs()[static_cast<std::size_t>(i)].kind == InputKind::OneDof) {
    switch (rng() % 6) {
      case 0:
        x.mode = InputState::Mode::Interval;
        x.interval = {nonfinite, 0.0};
        return {StateError::NonFinite, i};
      case 1:
        x.mode = InputState::Mode::Interval;
        x.interval = {0.0, nonfinite};
        return {StateError::NonFinite, i};
      case 2:
        x.mode = InputState::Mode::Interval;
        x.interval = (rng() % 2) ? Interval{1e3, -1e3} : Interval{0.5, 0.5 - 1e-12};
        return {StateError::InvertedInterval, i};
      case 3:
        x.mode = InputState::Mode::PositionVelocity;
        x.position = nonfinite;
        return {StateError::NonFinite, i};
      case 4:
        x.mode = InputState::Mode::PositionVelocity;
        x.velocity = nonfinite;
        return {StateError::NonFinite, i};
      default:
        x.mode = InputState::Mode::Pose;  // not a 1-DOF mode
        return {StateError::InvalidParameter, i};
    }
  }
  x.mode = InputState::Mode::Pose;
  x.from_velocity = false;
  x.s = x.alpha = x.phi = Interval{0.0, 0.0};
  switch (rng() % 7) {
    case 0:
      x.xyz[static_cast<int>(rng() % 3)] = nonfinite;
      return {StateError::NonFinite, i};
    case 1:
      x.rpy[static_cast<int>(rng() % 3)] = nonfinite;
      return {StateError::NonFinite, i};
    case 2:
      x.position_error = (rng() % 2) ? nonfinite : -1e-3;
      return {std::isfinite(x.position_error) ? StateError::InvalidParameter : StateError::NonFinite, i};
    case 3:
      x.s = {0.2, -0.2};
      return {StateError::InvertedInterval, i};
    case 4:
      x.alpha = {nonfinite, 0.0};
      return {StateError::NonFinite, i};
    case 5:
      x.from_velocity = true;
      x.linear_velocity = nonfinite;
      return {StateError::NonFinite, i};
    default:
      x.mode = InputState::Mode::Interval;  // not a pose mode
      return {StateError::InvalidParameter, i};
  }
}

struct Figures {
  long cycles = 0, valid = 0, extreme = 0, invalid = 0, stops = 0, safe = 0, extreme_stops = 0;
  long checked_cycles = 0, checked_pairs = 0, checked_safe = 0, near_pairs = 0, huge_pairs = 0;
  long allocations = 0;
  double worst_us = 0.0;
};

// The joints from a body's frame up to `level` of its path, with their motions.
std::string describe_motions(const Model& model, const Workspace& ws, BodyIndex body, int level) {
  std::ostringstream os;
  const auto path = model.body_path(body);
  for (int l = 0; l < level; ++l) {
    const int j = model.frames()[static_cast<std::size_t>(path[l])].parent_joint;
    const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
    const JointMotion& m = ws.motions()[static_cast<std::size_t>(j)];
    os << "  " << joint.name << " (" << to_string(joint.kind) << (joint.op ? ", " + joint.op->name() : "")
       << "): q [" << m.q.lo << ", " << m.q.hi << "] s [" << m.s.lo << ", " << m.s.hi << "] alpha [" << m.alpha.lo
       << ", " << m.alpha.hi << "] phi [" << m.phi.lo << ", " << m.phi.hi << "] t " << m.translation.transpose()
       << " dp " << m.position_error << " da " << m.angle_error << "\n";
  }
  return os.str();
}

// One configuration sampled within the motions of ws: every pair's exact distance at
// that configuration must be at least the distance the cycle reported for it.
void check_sampled_configuration(Rng& rng, const Model& model, const Workspace& ws, const CycleResult& r,
                                 Figures& f) {
  const auto joints = model.joints();
  std::vector<Isometry> config(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
  // Body points in each frame of their path at this configuration, computed on demand.
  std::vector<std::vector<std::vector<Vec3>>> placed(model.bodies().size());
  const auto points = [&](BodyIndex body, int level) -> const std::vector<Vec3>& {
    auto& levels = placed[static_cast<std::size_t>(body)];
    if (levels.empty()) levels.resize(static_cast<std::size_t>(ws.levels(body)));
    auto& out = levels[static_cast<std::size_t>(level)];
    if (out.empty())
      for (const Vec3& p : model.bodies()[static_cast<std::size_t>(body)].shape.points)
        out.push_back(forward(model, model.body_path(body), level, config, p));
    return out;
  };
  const auto pairs = model.pairs();
  for (const PairIndex p : indices<PairIndex>(pairs.size())) {
    const PairIndex pi = p;
    const auto& pa = points(pairs[p].a, ws.pair_level_a(pi));
    const auto& pb = points(pairs[p].b, ws.pair_level_b(pi));
    const double ra = model.bodies()[static_cast<std::size_t>(pairs[p].a)].shape.radius;
    const double rb = model.bodies()[static_cast<std::size_t>(pairs[p].b)].shape.radius;
    const DistanceResult exact = ssch_distance(SschView{pa, ra}, SschView{pb, rb});
    const double reported = ws.pairs()[p].distance.distance;
    // Distances are exact to rounding, which grows with the coordinates of the volumes
    // (docs/hardening.md: volumes reaching 10^17 m are off by millimetres).
    const BoundingSphere& sa = ws.pair_bounds_a(pi);
    const BoundingSphere& sb = ws.pair_bounds_b(pi);
    const double scale = 1.0 + std::max(sa.center.norm() + sa.radius, sb.center.norm() + sb.radius);
    if (scale > 1e6) ++f.huge_pairs;
    ASSERT_GE(exact.lower_bound, reported - 1e-9 * scale)
        << "pair " << model.bodies()[static_cast<std::size_t>(pairs[p].a)].name << " / "
        << model.bodies()[static_cast<std::size_t>(pairs[p].b)].name << ": a sampled configuration is closer than "
        << "the cycle's distance (status " << static_cast<int>(ws.pairs()[p].distance.status) << ", "
        << ws.pairs()[p].distance.iterations << " iterations, volume radii "
        << sa.radius << " and " << sb.radius
        << "); motions on the way:\n"
        << describe_motions(model, ws, pairs[p].a, ws.pair_level_a(pi))
        << describe_motions(model, ws, pairs[p].b, ws.pair_level_b(pi));
    if (r.verdict == Verdict::Safe) ASSERT_GT(exact.lower_bound, model.safety_distance() - 1e-9 * scale);
    ++f.checked_pairs;
    if (exact.lower_bound < reported + 0.05) ++f.near_pairs;
  }
  ++f.checked_cycles;
  if (r.verdict == Verdict::Safe) ++f.checked_safe;
}

void soak(const Model& model, const Model& other, const char* name, std::uint64_t seed,
          const State* posture = nullptr) {
  Rng rng(seed);
  Workspace ws(model);
  const long cycles = soak_cycles();
  Figures f;
  for (long c = 0; c < cycles; ++c) {
    State state = random_state(rng, model, posture);
    const int draw = static_cast<int>(rng() % 20);
    const Kind kind = draw < 3 ? Kind::Invalid : draw < 5 ? Kind::Extreme : Kind::Valid;
    Corruption bad{StateError::None, -1};
    if (kind == Kind::Extreme) make_extreme(rng, model, state);
    if (kind == Kind::Invalid) bad = make_invalid(rng, model, other, state);

    const long before = allocations.load();
    const auto start = std::chrono::steady_clock::now();
    const CycleResult r = run_cycle(model, state, ws);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    f.allocations += allocations.load() - before;
    f.worst_us = std::max(f.worst_us, us);
    ++f.cycles;
    r.verdict == Verdict::Stop ? ++f.stops : ++f.safe;

    if (kind == Kind::Invalid) {
      ++f.invalid;
      ASSERT_EQ(r.verdict, Verdict::Stop) << name << " cycle " << c;
      ASSERT_EQ(r.error, bad.error) << name << " cycle " << c << ": " << describe_error(model, r);
      ASSERT_EQ(r.error_input, bad.input) << name << " cycle " << c;
      const std::string message = describe_error(model, r);
      const std::string expected =
          bad.input < 0 ? "state" : "'" + model.inputs()[static_cast<std::size_t>(bad.input)].name + "'";
      ASSERT_NE(message.find(expected), std::string::npos) << message;
      continue;
    }
    kind == Kind::Extreme ? ++f.extreme : ++f.valid;
    if (kind == Kind::Extreme && r.verdict == Verdict::Stop) ++f.extreme_stops;
    ASSERT_EQ(r.error, StateError::None) << name << " cycle " << c << ": " << describe_error(model, r);
    ASSERT_FALSE(std::isnan(r.min_distance)) << name << " cycle " << c;
    if (c % 16 == 0 || (kind == Kind::Extreme && c % 4 == 0)) {
      check_sampled_configuration(rng, model, ws, r, f);
      if (::testing::Test::HasFatalFailure()) {
        ADD_FAILURE() << name << " cycle " << c << (kind == Kind::Extreme ? ", an extreme state" : ", a normal state");
        return;
      }
    }
  }
  std::printf(
      "soak %s: %ld cycles (%ld valid, %ld extreme of which %ld STOP, %ld invalid), %ld STOP, %ld safe; %ld configurations "
      "sampled (%ld in safe cycles), %ld pair checks (%ld with volumes beyond 10^6 m), %ld within 5 cm of the "
      "reported distance; worst cycle %.0f us; %ld allocations\n",
      name, f.cycles, f.valid, f.extreme, f.extreme_stops, f.invalid, f.stops, f.safe, f.checked_cycles, f.checked_safe,
      f.checked_pairs, f.huge_pairs, f.near_pairs, f.worst_us, f.allocations);
  EXPECT_EQ(f.allocations, 0) << name << ": the cycle allocated";
  // A second per cycle is a hang under any sanitizer.
  EXPECT_LT(f.worst_us, 1e6) << name;
  // Not vacuous: both verdicts occur, and checks reach the reported distances.
  EXPECT_GT(f.safe, f.cycles / 20) << name;
  EXPECT_GT(f.checked_safe, 0) << name;
  EXPECT_GT(f.stops, f.invalid) << name;
  EXPECT_GT(f.near_pairs, 0) << name;
}

TEST(Soak, JustinLike) {
  const Model justin = justin_like(), other = panda();
  // Its arms hang into the base at the null configuration: half the states stay near
  // the working posture of the Fig. 8 state instead.
  const State posture = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", justin);
  soak(justin, other, "justin_like", 20261213, &posture);
}

TEST(Soak, Panda) {
  const Model model = panda(), other = justin_like();
  soak(model, other, "panda", 20261214);
}

// Hostile STATE.json documents: each is an Error naming the joint and key, and the CLI
// (which reports STOP for any input error) never reaches a cycle with them.
TEST(Soak, HostileStateFilesAreErrorsNamingTheJoint) {
  const Model model = panda();
  using nlohmann::json;
  struct Case {
    std::string text;
    std::string names;
  } cases[] = {
      {R"({"joints": {"panda_joint9": {"interval": [0, 1]}}})", "'panda_joint9': unknown joint"},
      {R"({"joints": {"panda_finger_joint2": {"position": 0.01}}})", "'panda_finger_joint2'"},
      {R"({"joints": {"panda_joint1": {"interval": [1000, -1000]}}})", "'panda_joint1'.interval: inverted"},
      {R"({"joints": {"panda_joint1": {"interval": [0, 1e999]}}})", "malformed"},
      {R"({"joints": {"panda_joint2": {"position": NaN}}})", "malformed"},
      {R"({"joints": {"panda_joint2": {"velocity": "fast"}}})", "'panda_joint2'.velocity: expected a number"},
      {R"({"joints": {"panda_joint2": {"speed": 1e9}}})", "'panda_joint2': unknown key 'speed'"},
      {R"({"joints": []})", "'joints' must be an object"},
      {R"([])", "expected a JSON object"},
      {"", "malformed"},
  };
  for (const Case& c : cases) {
    std::string message;
    try {
      json doc;
      try {
        doc = json::parse(c.text);
      } catch (const json::exception& e) {
        throw Error(std::string("state: malformed JSON: ") + e.what());
      }
      (void)parse_state(doc, model);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const Error& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(c.names), std::string::npos) << c.text << " -> " << message;
  }
}

// Empty models: an empty file is an Error naming it; a model without bodies has no pair
// to check, and every invalid state of it still stops.
TEST(Soak, EmptyModels) {
  const TempDir dir("soak_empty_models");
  const std::pair<std::string, std::string> cases[] = {
      {dir.write("empty.urdf", ""), "malformed XML"},
      {dir.write("no_links.urdf", "<robot name=\"r\"/>"), "not a valid URDF"},
      {dir.write("empty.yaml", ""), "expected a YAML mapping"},
      {dir.write("no_root.yaml", "version: 1\n"), "needs 'urdf' or 'root'"},
  };
  for (const auto& [file, says] : cases) {
    std::string message;
    try {
      (void)load_model(file);
      ADD_FAILURE() << "accepted " << file;
    } catch (const Error& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(says), std::string::npos) << message;
  }
  ModelBuilder b("world", "empty");
  const Model empty = b.build();
  Workspace ws(empty);
  const CycleResult r = run_cycle(empty, State::null(empty), ws);
  EXPECT_EQ(r.error, StateError::None);
  EXPECT_EQ(r.closest_pair, -1);
  State wrong;
  wrong.inputs.resize(1);
  EXPECT_EQ(run_cycle(empty, wrong, ws).verdict, Verdict::Stop);
  EXPECT_EQ(run_cycle(empty, wrong, ws).error, StateError::WrongSize);
}

}  // namespace
}  // namespace kinsweep
