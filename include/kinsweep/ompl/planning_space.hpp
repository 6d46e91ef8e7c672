// The joints OMPL plans for: chosen 1-DOF inputs of a model, and planar bases, every other
// configuration coordinate held at a fixed value (a gripper, or a base parked at one
// pose). Background: docs/ompl.md.
#pragma once

#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <ompl/base/State.h>
#include <ompl/base/StateSpace.h>

#include "kinsweep/core/types.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// Where a planned planar input (x, y, yaw) may go: x and y bounds [m]. The yaw is free
/// on the circle; OMPL's SE2 space moves it the short way round.
struct PlanarBounds {
  Interval x, y;
};

class PlanningSpace {
 public:
  /// `planned`: names of 1-DOF inputs with limits, and of planar inputs with an entry in
  /// `planar`, in the order of the OMPL coordinates; empty: every 1-DOF input of the model
  /// and every planar input that `planar` bounds. `q_fixed`: a configuration vector
  /// (configuration_size, batch.hpp) whose other coordinates are held; empty: zeros.
  /// Throws Error naming the input for an unknown, repeated, floating, unlimited or
  /// unbounded input, for bounds of an input that is not planned or not planar, for empty
  /// or non-finite bounds, and for a q_fixed of the wrong size or with a non-finite value.
  /// The Model must outlive the space.
  explicit PlanningSpace(const Model& model, std::vector<std::string> planned = {},
                         std::vector<double> q_fixed = {}, std::map<std::string, PlanarBounds> planar = {});

  const Model& model() const { return model_; }
  /// Number of planned coordinates (the OMPL dimension): 1 per 1-DOF input, 3 per planar.
  std::size_t dimension() const { return coordinate_.size(); }
  /// Model input of planned coordinate i.
  InputIndex input(std::size_t i) const { return inputs_[i]; }
  /// Index in the configuration vector of planned coordinate i.
  std::size_t coordinate(std::size_t i) const { return coordinate_[i]; }
  /// The range of planned coordinate i: a 1-DOF input's limits, a planar input's x or y
  /// bounds, [-π, π] for its yaw.
  const Interval& bounds(std::size_t i) const { return bounds_[i]; }
  /// True when some planned input is planar (the state space is then compound).
  bool has_planar() const { return !planar_.empty(); }
  const std::vector<double>& fixed_configuration() const { return q_fixed_; }

  /// Without a planar input: a RealVectorStateSpace of dimension() with the inputs' limits
  /// as bounds and their names as dimension names. With one: a CompoundStateSpace of one
  /// SE2StateSpace per planar input, in planned order, then one RealVectorStateSpace of
  /// the 1-DOF inputs, in planned order. Components are named after their inputs.
  ompl::base::StateSpacePtr make_state_space() const;

  /// The configuration vector of `state` (a state of make_state_space()): q_fixed with the
  /// planned coordinates replaced. q.size() == configuration_size.
  void configuration(const ompl::base::State* state, std::span<double> q) const;
  std::vector<double> configuration(const ompl::base::State* state) const;

  /// The two ends of the motion s1 -> s2 as configuration vectors whose straight segment
  /// is the motion OMPL interpolates: each planar yaw of q2 is q1's plus the signed
  /// difference of at most π, as SO2StateSpace::interpolate turns.
  void motion(const ompl::base::State* s1, const ompl::base::State* s2, std::span<double> q1,
              std::span<double> q2) const;

  /// The planned coordinates of a configuration vector, written into `state`; a planar yaw
  /// is wrapped into [-π, π].
  void to_state(std::span<const double> q, ompl::base::State* state) const;

 private:
  const Model& model_;
  std::vector<InputIndex> inputs_;        // per planned coordinate
  std::vector<std::size_t> coordinate_;   // per planned coordinate: index in q
  std::vector<Interval> bounds_;          // per planned coordinate
  std::vector<std::size_t> planar_;       // per planned planar input: index of its x in q
  std::vector<std::size_t> one_dof_;      // per planned 1-DOF input: index in q
  std::vector<double> q_fixed_;
};

}  // namespace kinsweep
