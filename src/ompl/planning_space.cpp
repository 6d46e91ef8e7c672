// The planned coordinates of a model and their place in its configuration vector.
#include "kinsweep/ompl/planning_space.hpp"

#include <algorithm>
#include <cmath>

#include "kinsweep/core/error.hpp"
#include "kinsweep/monitor/batch.hpp"

namespace kinsweep {

PlanningSpace::PlanningSpace(const Model& model, std::vector<std::string> planned, std::vector<double> q_fixed)
    : model_(model), q_fixed_(std::move(q_fixed)) {
  const std::size_t n = configuration_size(model);
  if (q_fixed_.empty()) q_fixed_.assign(n, 0.0);
  require(q_fixed_.size() == n, "PlanningSpace: fixed configuration of model '" + model.name() + "' has " +
                                    std::to_string(q_fixed_.size()) + " coordinates, expected " + std::to_string(n));
  // Offsets of each input's coordinates in q (batch.hpp: 1, 3 or 6 per input).
  std::vector<std::size_t> offset;
  std::size_t k = 0;
  for (const Input& in : model.inputs()) {
    offset.push_back(k);
    k += in.kind == InputKind::OneDof ? 1 : in.kind == InputKind::Planar ? 3 : 6;
  }
  for (std::size_t i = 0; i < model.inputs().size(); ++i)
    for (std::size_t c = offset[i]; c < (i + 1 < offset.size() ? offset[i + 1] : n); ++c)
      require(std::isfinite(q_fixed_[c]),
              "PlanningSpace: fixed configuration: joint '" + model.inputs()[i].name + "': NaN or infinite value");
  if (planned.empty())
    for (const Input& in : model.inputs())
      if (in.kind == InputKind::OneDof) planned.push_back(in.name);
  for (const std::string& name : planned) {
    const auto i = model.find_input(name);
    require(i >= 0, "PlanningSpace: model '" + model.name() + "' has no joint '" + name + "'");
    const Input& in = model.input(i);
    require(in.kind == InputKind::OneDof, "PlanningSpace: joint '" + name + "' is planar or floating; hold it fixed");
    require(in.limits.has_value(), "PlanningSpace: joint '" + name + "' has no limits to bound the planning space");
    require(std::find(inputs_.begin(), inputs_.end(), i) == inputs_.end(),
            "PlanningSpace: joint '" + name + "' is planned twice");
    inputs_.push_back(i);
    coordinate_.push_back(offset[static_cast<std::size_t>(i)]);
  }
}

std::shared_ptr<ompl::base::RealVectorStateSpace> PlanningSpace::make_state_space() const {
  auto space = std::make_shared<ompl::base::RealVectorStateSpace>(static_cast<unsigned int>(dimension()));
  ompl::base::RealVectorBounds bounds(static_cast<unsigned int>(dimension()));
  for (std::size_t i = 0; i < dimension(); ++i) {
    const Input& in = model_.input(inputs_[i]);
    bounds.setLow(static_cast<unsigned int>(i), in.limits->lo);
    bounds.setHigh(static_cast<unsigned int>(i), in.limits->hi);
    space->setDimensionName(static_cast<unsigned int>(i), in.name);
  }
  space->setBounds(bounds);
  return space;
}

void PlanningSpace::configuration(const ompl::base::State* state, std::span<double> q) const {
  require(q.size() == q_fixed_.size(), "PlanningSpace::configuration: output of wrong size");
  std::copy(q_fixed_.begin(), q_fixed_.end(), q.begin());
  const double* x = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  for (std::size_t i = 0; i < dimension(); ++i) q[coordinate_[i]] = x[i];
}

std::vector<double> PlanningSpace::configuration(const ompl::base::State* state) const {
  std::vector<double> q(q_fixed_.size());
  configuration(state, q);
  return q;
}

void PlanningSpace::to_state(std::span<const double> q, ompl::base::State* state) const {
  require(q.size() == q_fixed_.size(), "PlanningSpace::to_state: configuration of wrong size");
  double* x = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  for (std::size_t i = 0; i < dimension(); ++i) x[i] = q[coordinate_[i]];
}

}  // namespace kinsweep
