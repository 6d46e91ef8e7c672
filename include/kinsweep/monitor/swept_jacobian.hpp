// Swept-distance Jacobians: the derivative of every pair's swept distance (the distance
// of the two bodies' volumes until standstill, in the pair's common frame) with respect
// to the current positions and velocities of the 1-DOF inputs. How much clearance a
// little less speed buys. Derivation and tests: docs/jacobians.md#swept-distances.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/joints/braking.hpp"
#include "kinsweep/joints/joint_operation.hpp"
#include "kinsweep/monitor/distance_jacobian.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// One pair's swept distance and whether its gradient is defined.
struct SweptPairJacobian {
  /// Defined, Penetration, NotUnique, NotConverged, Kink, Unsupported or NotComputed.
  JacobianStatus status = JacobianStatus::NotComputed;
  /// The pair's one-shot swept distance [m] in the frame the cycle checked it in: both
  /// bodies' SSCHs swept down to the common frame as the cycle sweeps them, or for a lifted
  /// pair the moving body's against the cycle's lifted volume. NaN when not computed.
  double distance = std::numeric_limits<double>::quiet_NaN();
  /// Whether the cycle reported this distance for the pair (exact, not as pieces or
  /// boxes). A pair checked as lifted pieces or subdivided was reported with another,
  /// tighter bound, whose derivative this is not.
  bool is_cycle_distance = false;
  /// Unit direction from b's witness towards a's (Defined only), common frame.
  Vec3 n_ba = Vec3::Zero();
};

struct SweptJacobianOptions {
  /// Pairs whose cycle distance exceeds this [m] are not computed. Infinity: every pair
  /// the cycle computed exactly.
  double refine_below = std::numeric_limits<double>::infinity();
  DistanceOptions distance = {};
  /// Hull points within this fraction of the pair's size of the supporting plane belong
  /// to the witness feature (JacobianOptions::feature_tolerance).
  double feature_tolerance = 1e-9;
};

struct SweptJacobianResult {
  /// WrongSize (the state's, or a workspace of another model), or NonFinite naming the
  /// input (a NaN or infinite position or velocity): no pair is computed. A state the
  /// cycle refused gives no gradients either: call this only after a cycle without error.
  StateError error = StateError::None;
  InputIndex error_input;   ///< the input the error names
  int pairs_defined = 0;    ///< status Defined
  int pairs_undefined = 0;  ///< Penetration, NotUnique, NotConverged, Kink or Unsupported
  int pairs_skipped = 0;    ///< NotComputed
};

/// "joint 'x': NaN or infinite value", as describe_error(Model, CycleResult).
std::string describe_error(const Model& model, const SweptJacobianResult& result);

/// Preallocated scratch and results of swept_distance_jacobians() for one model and the
/// workspace its cycle runs on: a few bodies' sweeps with how each point came from the
/// level before, per pair the results and the pairs × inputs gradients.
class SweptJacobianWorkspace {
 public:
  SweptJacobianWorkspace(const Model& model, const Workspace& ws);

  /// Gradient length: one entry per input (Model::inputs() order).
  std::size_t inputs() const { return inputs_; }
  std::span<const SweptPairJacobian> pairs() const { return pairs_; }
  /// ∂d/∂position [m/rad, m/m] and ∂d/∂velocity [m/(rad/s), m/(m/s) = s] of pair `pair`'s
  /// swept distance, per input: the 1-DOF inputs. 0 for an input that moves no joint
  /// between the bodies and the common frame; NaN for a planar or floating input that does
  /// (the base of a lifted pair, held), and for every input unless Defined.
  std::span<const double> d_position(PairIndex pair) const { return row(d_position_, pair); }
  std::span<const double> d_velocity(PairIndex pair) const { return row(d_velocity_, pair); }

  /// Every output point of a joint: how it came from its input point `src` of the level
  /// before (the joint operation's derivatives, or a fixed transform's rotation).
  struct Record {
    Mat3 d_p;
    Vec3 d_lo, d_hi;
    int src = 0;
  };
  /// A point of a level whose radius is the level's largest, or ties with it.
  struct RadiusTerm {
    int input = 0;
    Vec3 d_p = Vec3::Zero();
    double d_lo = 0.0, d_hi = 0.0;
  };
  static constexpr int kTies = 8;  ///< tied radii compared per level; more count as a kink
  /// One body swept with records, down to `swept` levels of its path.
  struct Side {
    BodyIndex body;
    int swept = -1;                   // levels computed (-1: none)
    bool unsupported = false;         // level `swept` could not be differentiated
    std::vector<std::size_t> offset;  // per level: its first point
    std::vector<std::size_t> count;   // per level: its points
    std::vector<char> kink;           // per level: a kink in the levels below it
    std::vector<double> radius;       // per level: the volume's radius there
    std::vector<int> joint;           // per level: the joint below it
    std::vector<Vec3> points;
    std::vector<Record> records;
    std::vector<RadiusTerm> terms;    // per level, kTies slots
    std::vector<int> terms_count;     // per level
    long used = 0;                    // for reuse, least recently used first
  };

 private:
  friend SweptJacobianResult swept_distance_jacobians(const Model&, const State&, const Workspace&,
                                                      SweptJacobianWorkspace&, const SweptJacobianOptions&);
  std::span<const double> row(const std::vector<double>& m, PairIndex pair) const {
    return std::span<const double>(m).subspan(static_cast<std::size_t>(pair) * inputs_, inputs_);
  }
  // The side holding `body` swept to at least `level`, sweeping it into the least
  // recently used one (not `keep`) when none does.
  Side& side(const Model& model, const Workspace& ws, BodyIndex body, int level, const Side* keep);
  void sweep_side(const Model& model, const Workspace& ws, BodyIndex body, int level, Side& side);
  // Adds adj·∂x/∂q.lo and adj·∂x/∂q.hi of point `index` of `level` to lo[j], hi[j] for
  // every driven joint j below it, down its records.
  void pull_back(const Side& side, int level, std::size_t index, Vec3 adj, std::vector<double>& lo,
                 std::vector<double>& hi) const;
  std::size_t inputs_ = 0;
  std::size_t capacity_ = 0;  // points per level
  int depth_ = 0;             // most levels of a path
  static constexpr int kSides = 8;
  Side sides_[kSides];
  Side held_;  // a lifted pair's lifted volume, held (level 0 only)
  long calls_ = 0;
  std::vector<int> first_unsupported_;      // per body: the first level whose joint gives no derivatives
  std::vector<char> driven_;                // per joint: its interval has derivatives this call
  std::vector<double> lo_, hi_;             // per joint: ∂d/∂q.lo, ∂d/∂q.hi of the pair
  std::vector<double> lo_a_, hi_a_, lo_b_, hi_b_;  // per joint: scratch gradients compared
  std::vector<int> touched_;                // joints whose entries above are set
  std::vector<int> feature_[2];             // witness feature point indices
  std::vector<double> d_lo_, d_hi_;         // per input: ∂d/∂x.lo, ∂d/∂x.hi of its interval
  std::vector<BrakingIntervalDerivative> braking_;  // per input: its interval's derivatives this call
  std::vector<char> braking_kink_;                  // per input: ... which have a kink
  std::vector<SweptPairJacobian> pairs_;
  std::vector<double> d_position_, d_velocity_;
  std::vector<int> written_;  // the pairs the last call computed (reset on the next)
  std::size_t written_count_ = 0;
};

/// Every pair's swept distance and its gradient in the inputs' positions and velocities,
/// at `state`, for the volumes the last run_cycle(model, state, ws, ...) swept (ws's
/// motions). Only pairs the cycle computed exactly (is_exact) and within
/// options.refine_below are computed. A lifted pair holds its base (the lifted volume). Each is swept again with its derivatives: through
/// the revolute and prismatic operations (JointOperation::differentiate), the braking
/// intervals (braking_interval_derivative) and the witness features (the envelope
/// theorem, as for static distances), back from the witnesses only. A body's sweep is
/// reused by the next pairs of that body. Never throws, never allocates.
SweptJacobianResult swept_distance_jacobians(const Model& model, const State& state, const Workspace& ws,
                                             SweptJacobianWorkspace& sjws, const SweptJacobianOptions& options = {});

}  // namespace kinsweep
