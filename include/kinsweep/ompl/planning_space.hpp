// The joints OMPL plans for: an ompl::base::RealVectorStateSpace over chosen 1-DOF
// inputs of a model, every other configuration coordinate held at a fixed value (a
// gripper, or a mobile base parked at one pose). Background: docs/ompl.md.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <ompl/base/State.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "kinsweep/tree/model.hpp"

namespace kinsweep {

class PlanningSpace {
 public:
  /// `planned`: names of 1-DOF inputs with limits, in the order of the OMPL coordinates;
  /// empty: every 1-DOF input of the model. `q_fixed`: a configuration vector
  /// (configuration_size, batch.hpp) whose other coordinates are held; empty: zeros.
  /// Throws Error naming the input for an unknown, repeated, non-1-DOF or unlimited
  /// input, and for a q_fixed of the wrong size or with a non-finite value.
  /// The Model must outlive the space.
  explicit PlanningSpace(const Model& model, std::vector<std::string> planned = {},
                         std::vector<double> q_fixed = {});

  const Model& model() const { return model_; }
  /// Number of planned coordinates (the OMPL dimension).
  std::size_t dimension() const { return coordinate_.size(); }
  /// Model input of planned coordinate i.
  InputIndex input(std::size_t i) const { return inputs_[i]; }
  const std::vector<double>& fixed_configuration() const { return q_fixed_; }

  /// A RealVectorStateSpace of dimension() with the inputs' limits as bounds and their
  /// names as dimension names.
  std::shared_ptr<ompl::base::RealVectorStateSpace> make_state_space() const;

  /// The configuration vector of `state` (a RealVectorStateSpace state of this space):
  /// q_fixed with the planned coordinates replaced. q.size() == configuration_size.
  void configuration(const ompl::base::State* state, std::span<double> q) const;
  std::vector<double> configuration(const ompl::base::State* state) const;

  /// The planned coordinates of a configuration vector, written into `state`.
  void to_state(std::span<const double> q, ompl::base::State* state) const;

 private:
  const Model& model_;
  std::vector<InputIndex> inputs_;               // per planned coordinate
  std::vector<std::size_t> coordinate_;   // per planned coordinate: index in q
  std::vector<double> q_fixed_;
};

}  // namespace kinsweep
