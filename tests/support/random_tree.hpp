// Random kinematic trees of mixed joints with a state, for Monte-Carlo tests of the
// sweep and of everything built on it, and brute-force placement of their bodies.
#pragma once

#include <span>

#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "support/sampling.hpp"

namespace kinsweep::testing {

struct RandomTree {
  Model model;
  State state;
};

/// `joints` random joints (revolute Circ1/Circ2/CircN, prismatic, fixed, and without
/// `mobile` omnidirectional vehicles) with random bodies, and a state of intervals and
/// poses. `mobile`: a mobile base first (location, orientation and an invertible vehicle
/// operation in a chain from the root, as URDF planar joints expand), the other joints
/// below it, and obstacles fixed to the root, some through fixed joints.
RandomTree make_tree(Rng& rng, int joints, bool mobile = false);

/// The pose of frame `frame` in the root frame at one sampled configuration (one
/// transform T_{i*<-i} per joint, as sample_joint draws them).
Isometry X_root(const Model& model, int frame, std::span<const Isometry> config);

/// Body `body`'s SSCH placed in the root frame at that configuration.
Ssch placed(const Model& model, int body, std::span<const Isometry> config);

}  // namespace kinsweep::testing
