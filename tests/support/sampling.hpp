// Brute-force sampling of motions for conservativeness tests: configurations drawn from
// a joint's motion set (with extra weight on the ends), forward kinematics, and points
// of a body's SSCH.
#pragma once

#include <random>

#include "kinsweep/joints/joint_motion.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep::testing {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi);
Vec3 random_unit(Rng& rng);
/// A point of the ball of radius r; half the draws lie on its sphere.
Vec3 in_ball(Rng& rng, double r);

/// A rotation by a uniform angle in [0, max_angle] about a uniform axis.
Mat3 random_rotation(Rng& rng, double max_angle);

/// X_veh+ of eqs. (20) and (23): pose after arc length s and heading change a,
/// travelling in direction phi of the vehicle frame.
Isometry vehicle_pose(double s, double a, double phi);

/// One configuration of joint j within motion m: the transform T_{i*<-i}.
/// A quarter of the draws sit on the ends of the intervals or error bounds.
Isometry sample_joint(Rng& rng, const Joint& j, const JointMotion& m);

/// A point of the SSCH `shape`: a random convex combination (often a vertex), plus a
/// ball offset (often on the sphere).
Vec3 sample_body_point(Rng& rng, const Ssch& shape);

/// Maps p from frames[path[0]] to frames[path[level]] through one sampled
/// configuration of every joint on the way (joint samples in `joint_samples`, indexed
/// by joint, must be drawn by the caller so several points share one configuration).
Vec3 forward(const Model& model, std::span<const FrameIndex> path, int level, std::span<const Isometry> joint_samples,
             const Vec3& p);

}  // namespace kinsweep::testing
