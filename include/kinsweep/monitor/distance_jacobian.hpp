// Static distance Jacobians: the gradient ∂d/∂q of every checked pair's exact SSCH
// distance at one configuration, from its witness points and separating direction.
// Derivation, differentiability and tests: docs/jacobians.md.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

namespace kinsweep {

/// Whether a pair's gradient is defined at the configuration.
enum class JacobianStatus {
  Defined,       ///< d > 0 with a unique witness pair: the gradient is exact
  Penetration,   ///< d <= 0 (the SSCHs touch or overlap): d is not differentiable there
  NotUnique,     ///< the closest points are not unique (parallel edges, an edge or a face
                 ///< on a face): d has a kink there in general
  NotConverged,  ///< GJK stopped at its iteration limit: no exact witness
  NotComputed,   ///< left out (JacobianOptions::refined_in, refine_below) or a bad configuration
  Kink,          ///< swept distances: the motion is where an operation, a radius or a braking
                 ///< interval changes form (docs/jacobians.md#where-the-swept-gradient-is-not-defined)
  Unsupported    ///< swept distances: an operation on the path gives no derivatives, a
                 ///< volume was reduced, or an input is not given by position and velocity
};

const char* to_string(JacobianStatus status);

/// One pair's static distance and gradient. Points and direction in the root frame.
struct PairJacobian {
  JacobianStatus status = JacobianStatus::NotComputed;
  /// The exact SSCH distance at the configuration [m]: |p_a - p_b| between the core
  /// witnesses minus both radii (NotUnique: GJK's, as exact); 0 on penetration, NaN when
  /// not computed.
  double distance = std::numeric_limits<double>::quiet_NaN();
  /// Closest points on body a's and b's SSCH surfaces (NotUnique: one such pair; zero on
  /// penetration and when not computed).
  Vec3 p_root_a = Vec3::Zero();
  Vec3 p_root_b = Vec3::Zero();
  /// Unit direction from b's witness towards a's: moving a along it increases d.
  Vec3 n_root_ba = Vec3::Zero();
};

struct JacobianOptions {
  /// Only the pairs the last cycle on this workspace refined (exact distance): the
  /// cycle's own choice of the pairs near enough to matter (CycleOptions::refine_below,
  /// budget). Null: every pair. The others get status NotComputed.
  const Workspace* refined_in = nullptr;
  /// Pairs whose bounding-sphere lower bound at the configuration exceeds this [m] are
  /// not computed either. Infinity: no such limit.
  double refine_below = std::numeric_limits<double>::infinity();
  DistanceOptions distance = {};
  /// Hull points within this fraction of the pair's size of the supporting plane
  /// belong to the witness feature; features that meet in more than one point are
  /// NotUnique.
  double feature_tolerance = 1e-9;
};

struct JacobianResult {
  /// NonFinite, or WrongSize (q's length, or refined_in of another model): nothing computed.
  StateError error = StateError::None;
  InputIndex error_input;                 ///< the input the error names
  int pairs_defined = 0;                ///< status Defined
  int pairs_undefined = 0;              ///< Penetration, NotUnique or NotConverged
  int pairs_skipped = 0;                ///< NotComputed
};

/// "joint 'x': NaN or infinite value", as describe_error(Model, CycleResult).
std::string describe_error(const Model& model, const JacobianResult& result);

/// The names of the configuration coordinates (batch.hpp's configuration_size order), as
/// STATE.json names them: a 1-DOF input by its name, a planar one as "<name>.x",
/// "<name>.y", "<name>.theta", a floating one as "<name>.x", ".y", ".z", ".roll",
/// ".pitch", ".yaw".
std::vector<std::string> configuration_names(const Model& model);

/// Preallocated scratch and results of distance_jacobians for one model: posed bodies,
/// joint axes, per-pair results and the pairs × coordinates gradient matrix.
/// Throws Error naming the joint for a model with a Custom joint (its motion at a
/// configuration is unknown).
class JacobianWorkspace {
 public:
  explicit JacobianWorkspace(const Model& model);

  /// Coordinates per gradient: configuration_size(model).
  std::size_t coordinates() const { return coordinates_; }
  /// Per model pair (Model::pairs() order), valid after distance_jacobians.
  std::span<const PairJacobian> pairs() const { return pairs_; }
  /// ∂d/∂q of pair `pair` [m/rad, m/m]: coordinates() values, configuration order. 0
  /// for every joint above the pair's common frame (it moves both bodies alike); NaN
  /// unless the pair's status is Defined.
  std::span<const double> gradient(PairIndex pair) const {
    return std::span<const double>(jacobian_).subspan(static_cast<std::size_t>(pair) * coordinates_, coordinates_);
  }
  /// Whether configuration coordinate `coordinate` drives a joint between pair `pair`'s
  /// bodies and its common frame (the entries of its gradient that can be nonzero).
  bool moves(PairIndex pair, std::size_t coordinate) const {
    return moves_[static_cast<std::size_t>(pair) * coordinates_ + coordinate] != 0;
  }
  /// Every gradient, row-major: pairs × coordinates.
  std::span<const double> jacobian() const { return jacobian_; }

 private:
  friend JacobianResult distance_jacobians(const Model&, std::span<const double>, JacobianWorkspace&,
                                           const JacobianOptions&);
  friend JacobianResult distance_jacobians(const Model&, const State&, JacobianWorkspace&, const JacobianOptions&);
  // Up to three unit motions of a joint at the configuration: a point p of its child
  // moves by (ω × p + v) per unit of configuration coordinate `coordinate`.
  struct JointMotionRates {
    int count = 0;
    int coordinate[3] = {0, 0, 0};
    Vec3 omega[3];
    Vec3 v[3];
  };
  std::size_t coordinates_ = 0;
  std::vector<int> input_offset_;      // input -> first coordinate
  std::vector<Isometry> X_root_frame_;
  std::vector<JointMotionRates> rates_;  // per joint
  std::vector<Vec3> p_root_;             // every body's points, posed on first use per call
  std::vector<int> posed_;               // body -> the call that posed it
  int call_ = 0;
  std::vector<std::size_t> body_offset_;  // body -> first point, size bodies + 1
  std::vector<Vec3> center_body_;         // bounding sphere centre, body frame
  std::vector<double> sphere_radius_;     // bounding sphere radius, SSCH radius included
  std::vector<int> feature_a_, feature_b_;  // scratch: witness feature point indices
  std::vector<DistanceCache> caches_;       // per pair: warm start across calls
  std::vector<PairJacobian> pairs_;
  std::vector<double> jacobian_;
  std::vector<char> moves_;  // pairs × coordinates
  std::vector<int> written_;  // the pairs the last call computed (reset on the next)
  std::size_t written_count_ = 0;
  std::vector<double> q_;  // the State overload's configuration
};

/// Every pair's static distance and gradient at configuration `q` (batch.hpp's layout:
/// per input 1, 3 (x, y, θ) or 6 (x, y, z, roll, pitch, yaw) coordinates). A planar
/// input's z, roll and pitch are 0; vehicle joints are at their braking start (identity).
/// Returns WrongSize for a q of another length, NonFinite naming the input for a NaN or
/// infinite coordinate (then no pair is computed). Never throws; never allocates.
JacobianResult distance_jacobians(const Model& model, std::span<const double> q, JacobianWorkspace& jws,
                                  const JacobianOptions& options = {});

/// The same at the configuration of `state`, as frame_poses reads it: a 1-DOF input at
/// its position (PositionVelocity) or interval midpoint (Interval), planar and floating
/// inputs at their pose, Null inputs at 0. Never throws; never allocates.
JacobianResult distance_jacobians(const Model& model, const State& state, JacobianWorkspace& jws,
                                  const JacobianOptions& options = {});

}  // namespace kinsweep
