// Worked example: a user-defined joint type (a screw joint) plugged into kinsweep.
//
//  1. sweeps one point through the operation and prints the SSCH;
//  2. checks the operation against its exact motion, Monte Carlo, with exact
//     point-to-hull distances (kinsweep::reference_point_hull_distance);
//  3. registers it as a JointKind::Custom joint of a model, runs a monitor cycle and
//     checks the body's swept volume against the sampled motion of the body.
// Returns nonzero when a check fails, so it doubles as a test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/monitor/frame_poses.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "screw_joint.hpp"

using kinsweep::Interval;
using kinsweep::JointMotion;
using kinsweep::Ssch;
using kinsweep::Vec3;
using screw_example::ScrewJoint;

namespace {

// Sweeps p_child through `op` over `motion` into an owning SSCH (set-up style code:
// the real-time cycle uses Workspace buffers instead).
Ssch sweep_point(const ScrewJoint& op, const JointMotion& motion, const Vec3& p_child) {
  Ssch s;
  s.points.resize(static_cast<std::size_t>(op.max_points()));
  const kinsweep::PointSweep ps = op.apply(motion, p_child, s.points.data());
  s.points.resize(static_cast<std::size_t>(ps.count));
  s.radius = ps.radius;
  return s;
}

// Distance of x outside V(r; points): max(0, d(x, conv) - r); negative when inside.
double excess(const Ssch& s, const Vec3& x) {
  return kinsweep::reference_point_hull_distance(s.points, x).distance - s.radius;
}

// Part 1.
void print_one_sweep() {
  const ScrewJoint screw(/*pitch=*/0.05, /*pieces=*/4);
  JointMotion motion;
  motion.q = {0.2, 1.4};
  const Vec3 p_child(0.3, 0.1, 0.05);
  const Ssch s = sweep_point(screw, motion, p_child);
  std::printf("1. %s over alpha in [%.2f, %.2f] rad, p_child = (%.2f, %.2f, %.2f):\n", screw.name().c_str(),
              motion.q.lo, motion.q.hi, p_child.x(), p_child.y(), p_child.z());
  std::printf("   SSCH with %zu points, radius %.6f m\n", s.points.size(), s.radius);
  for (const Vec3& q : s.points) std::printf("   (% .5f, % .5f, % .5f)\n", q.x(), q.y(), q.z());
}

// Part 2: Monte Carlo against the exact helix, with a guard that the samples reach
// the boundary of the SSCH (a check that never gets near the boundary proves nothing).
bool monte_carlo_check() {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int pieces_choice[] = {1, 2, 3, 4, 8};
  const int cases = 2000, samples = 60;
  long checked = 0, outside = 0, near_boundary = 0, circ_cases = 0, touching_cases = 0;
  double worst = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < cases; ++c) {
    const double pitch = 0.4 * U(rng) - 0.2;
    const int pieces = pieces_choice[c % 5];
    const ScrewJoint screw(pitch, pieces);
    const Vec3 p(2.0 * U(rng) - 1.0, 2.0 * U(rng) - 1.0, 2.0 * U(rng) - 1.0);
    // Widths up to 3 turns: the wide ones exercise the square fallback.
    const double width = (c % 7 == 0) ? 6.0 * std::numbers::pi * U(rng) : 2.0 * U(rng);
    const double start = 20.0 * U(rng) - 10.0;
    JointMotion motion;
    motion.q = {start, start + width};
    const Ssch s = sweep_point(screw, motion, p);
    if (static_cast<int>(s.points.size()) > screw.max_points()) {
      std::printf("FAIL: %zu points > max_points %d\n", s.points.size(), screw.max_points());
      return false;
    }
    const bool circ = width / pieces <= std::numbers::pi;
    double case_max = -std::numeric_limits<double>::infinity();
    for (int k = 0; k <= samples; ++k) {
      // Both ends, the piece boundaries' neighbourhood and the interior.
      const double t = (k == 0) ? 0.0 : (k == samples ? 1.0 : U(rng));
      const double alpha = motion.q.lo + t * width;
      const double e = excess(s, screw.transform(alpha, p));
      ++checked;
      worst = std::max(worst, e);
      case_max = std::max(case_max, e);
      if (e > 1e-12) {
        ++outside;
        if (outside <= 5)
          std::printf("FAIL: alpha %.6f outside by %.3e (pitch %.3f, pieces %d, width %.3f)\n", alpha, e, pitch,
                      pieces, width);
      }
      if (e > -0.5 * s.radius) ++near_boundary;
    }
    if (circ && s.radius > 1e-6) {
      ++circ_cases;
      if (case_max > -1e-3 * s.radius) ++touching_cases;
    }
  }
  const double near_rate = static_cast<double>(near_boundary) / checked;
  const double touch_rate = circ_cases ? static_cast<double>(touching_cases) / circ_cases : 0.0;
  std::printf("2. Monte Carlo: %ld samples in %d cases, %ld outside, worst excess %.3e m\n", checked, cases, outside,
              worst);
  std::printf("   samples within r/2 of the boundary: %.1f%%; arc cases touching the boundary: %.1f%%\n",
              100.0 * near_rate, 100.0 * touch_rate);
  bool ok = outside == 0;
  if (near_rate < 0.2 || touch_rate < 0.5) {
    std::printf("FAIL: samples do not reach the boundary; the check would be vacuous\n");
    ok = false;
  }
  return ok;
}

// Part 3: the screw joint inside a model. world --fixed--> column --screw--> carriage,
// and a static post in the world frame.
bool model_check() {
  using namespace kinsweep;
  ModelBuilder builder("world", "screw_demo");

  ModelBuilder::JointSpec column;
  column.name = "column_mount";
  column.kind = JointKind::Fixed;
  column.parent = "world";
  column.child = "column";
  column.X_parent_joint = Isometry(Eigen::Translation3d(0.0, 0.0, 0.2));
  builder.add_joint(column);

  ModelBuilder::JointSpec lift;
  lift.name = "lift";
  lift.kind = JointKind::Custom;  // Custom joints read JointMotion::q
  lift.parent = "column";
  lift.child = "carriage";
  lift.X_parent_joint = Isometry(Eigen::Translation3d(0.0, 0.0, 0.3));
  lift.limits = Interval{-6.0, 6.0};
  // By name, as a loader or the command line would ask for it: the registered type.
  lift.op = make_operation(parse_operation_spec("screw:4"), Vec3::UnitZ());
  const int lift_joint = builder.add_joint(lift);

  JointBraking braking;
  braking.latency = 0.02;
  braking.deceleration = 6.0;
  braking.safety_factor = 2.0;
  braking.position_uncertainty = 0.002;
  braking.velocity_uncertainty = 0.02;
  builder.add_input("lift", InputKind::OneDof, {{"lift"}}, Interval{-6.0, 6.0}, braking);

  Ssch arm;  // a 0.4 m × 0.1 m × 0.05 m plate reaching out from the screw axis
  for (double x : {0.0, 0.4})
    for (double y : {-0.05, 0.05})
      for (double z : {-0.025, 0.025}) arm.points.emplace_back(x, y, z);
  arm.radius = 0.01;
  builder.add_body("carriage", "carriage", arm);
  builder.add_body("post", "world", Ssch{{Vec3(0.0, 0.9, 0.0), Vec3(0.0, 0.9, 1.5)}, 0.05});

  const Model model = builder.build();
  Workspace ws(model);

  State state = State::null(model);
  InputState& in = state.inputs[static_cast<std::size_t>(model.find_input("lift"))];
  in.mode = InputState::Mode::PositionVelocity;
  in.position = 0.3;
  in.velocity = 2.0;  // rad/s, turning towards the post
  const CycleResult result = run_cycle(model, state, ws);
  if (result.error != StateError::None) {
    std::printf("FAIL: %s\n", describe_error(model, result).c_str());
    return false;
  }
  const Interval q = ws.motions()[static_cast<std::size_t>(lift_joint)].q;
  std::printf("3. model '%s': lift alpha in [%.4f, %.4f] rad, verdict %s, min distance %.4f m\n",
              model.name().c_str(), q.lo, q.hi, result.verdict == Verdict::Safe ? "Safe" : "Stop",
              result.min_distance);

  // The swept volume of the carriage in the world frame must contain the moving
  // plate: each moved vertex within r_swept - r_plate of the swept hull (convexity).
  const BodyIndex body = model.find_body("carriage");
  const SschView swept = ws.volume(body, ws.levels(body) - 1);
  const std::vector<Vec3> swept_points(swept.points.begin(), swept.points.end());
  const auto& op = static_cast<const ScrewJoint&>(*model.joints()[lift_joint].op);
  const Isometry X_world_lift =
      model.joints()[model.find_joint("column_mount")].X_parent_joint * model.joints()[lift_joint].X_parent_joint;
  double worst = -std::numeric_limits<double>::infinity();
  long checked = 0;
  for (int k = 0; k <= 400; ++k) {
    const double alpha = q.lo + (q.hi - q.lo) * k / 400.0;
    for (const Vec3& p : arm.points) {
      const Vec3 p_world = X_world_lift * op.transform(alpha, p);
      const double d = reference_point_hull_distance(swept_points, p_world).distance;
      worst = std::max(worst, d - (swept.radius - arm.radius));
      ++checked;
    }
  }
  std::printf("   swept volume: %zu points, radius %.4f m; %ld moved vertices checked, worst excess %.3e m\n",
              swept.points.size(), swept.radius, checked, worst);
  if (worst > 1e-12) {
    std::printf("FAIL: the swept volume misses the moving body\n");
    return false;
  }

  // Frame poses know the custom joint through transform_at(): the carriage's origin is
  // the screw's motion of the point (0, 0, 0) at the measured position.
  const std::vector<Isometry> poses = frame_poses(model, state);
  const Vec3 carriage = poses[static_cast<std::size_t>(model.find_frame("carriage"))].translation();
  const Vec3 expected = X_world_lift * op.transform(in.position, Vec3::Zero());
  std::printf("4. frame poses: carriage at (%.4f, %.4f, %.4f), %.1e m from the screw's motion\n", carriage.x(),
              carriage.y(), carriage.z(), (carriage - expected).norm());
  if ((carriage - expected).norm() > 1e-12) {
    std::printf("FAIL: frame poses disagree with the joint's motion\n");
    return false;
  }
  return true;
}

}  // namespace

// The type under its name, for loaders, model files and the command line
// (docs/custom-joints.md#a-name-for-the-operation): "screw:N" with N pieces.
void register_screw() {
  kinsweep::register_operation_type(
      {"screw", kinsweep::JointKind::Custom, kinsweep::OperationParameter::ArcPoints,
       [](const kinsweep::OperationSpec& spec, const Vec3&, std::optional<kinsweep::Interval>) -> kinsweep::JointOperationPtr {
         return std::make_shared<ScrewJoint>(/*pitch=*/0.04, /*pieces=*/spec.n);
       }});
}

int main() {
  register_screw();
  try {
    print_one_sweep();
    const bool mc = monte_carlo_check();
    const bool model = model_check();
    std::printf("%s\n", mc && model ? "all checks passed" : "CHECKS FAILED");
    return mc && model ? 0 : 1;
  } catch (const kinsweep::Error& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
}
