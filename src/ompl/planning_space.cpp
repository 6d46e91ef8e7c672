// The planned coordinates of a model, their place in its configuration vector, and the
// OMPL state space over them.
#include "kinsweep/ompl/planning_space.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/monitor/batch.hpp"

namespace kinsweep {
namespace {

namespace ob = ompl::base;
constexpr double kPi = std::numbers::pi;

bool finite_nonempty(const Interval& r) { return std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi; }

// The 1-DOF part of a state of make_state_space(): the whole RealVector state, or the
// compound's component after its `planar` SE2 ones. State: ob::State or const ob::State.
template <class State>
auto* one_dof_part(State* state, std::size_t planar) {
  using Real = ob::RealVectorStateSpace::StateType;
  if (planar == 0) return state->template as<Real>();
  return state->template as<ob::CompoundStateSpace::StateType>()->template as<Real>(static_cast<unsigned int>(planar));
}

}  // namespace

PlanningSpace::PlanningSpace(const Model& model, std::vector<std::string> planned, std::vector<double> q_fixed,
                             std::map<std::string, PlanarBounds> planar)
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
    for (std::size_t c = k; c < k + configuration_coordinates(in.kind); ++c)
      require(std::isfinite(q_fixed_[c]),
              "PlanningSpace: fixed configuration: joint '" + in.name + "': NaN or infinite value");
    k += configuration_coordinates(in.kind);
  }
  for (const auto& [name, b] : planar) {
    const auto i = model.find_input(name);
    require(i >= 0, "PlanningSpace: model '" + model.name() + "' has no joint '" + name + "'");
    require(model.input(i).kind == InputKind::Planar, "PlanningSpace: joint '" + name + "' has planar bounds but is not planar");
    require(finite_nonempty(b.x) && finite_nonempty(b.y),
            "PlanningSpace: joint '" + name + "': planar bounds must be finite with lo <= hi");
  }
  if (planned.empty())
    for (const Input& in : model.inputs())
      if (in.kind == InputKind::OneDof || (in.kind == InputKind::Planar && planar.count(in.name))) planned.push_back(in.name);
  std::vector<InputIndex> seen;
  for (const std::string& name : planned) {
    const auto i = model.find_input(name);
    require(i >= 0, "PlanningSpace: model '" + model.name() + "' has no joint '" + name + "'");
    require(std::find(seen.begin(), seen.end(), i) == seen.end(), "PlanningSpace: joint '" + name + "' is planned twice");
    seen.push_back(i);
    const Input& in = model.input(i);
    const std::size_t at = offset[static_cast<std::size_t>(i)];
    require(in.kind != InputKind::Floating, "PlanningSpace: joint '" + name + "' is floating; hold it fixed");
    if (in.kind == InputKind::Planar) {
      const auto b = planar.find(name);
      require(b != planar.end(), "PlanningSpace: planar joint '" + name + "' has no x, y bounds to plan in");
      planar_.push_back(at);
      const Interval ranges[3] = {b->second.x, b->second.y, {-kPi, kPi}};
      for (std::size_t c = 0; c < 3; ++c) {
        inputs_.push_back(i);
        coordinate_.push_back(at + c);
        bounds_.push_back(ranges[c]);
      }
    } else {
      require(in.limits.has_value(), "PlanningSpace: joint '" + name + "' has no limits to bound the planning space");
      one_dof_.push_back(at);
      inputs_.push_back(i);
      coordinate_.push_back(at);
      bounds_.push_back(*in.limits);
    }
  }
  for (const auto& [name, b] : planar)
    require(std::find(seen.begin(), seen.end(), model.find_input(name)) != seen.end(),
            "PlanningSpace: joint '" + name + "' has planar bounds but is not planned");
}

namespace {

// The 1-DOF coordinates' RealVectorStateSpace, named after their inputs.
std::shared_ptr<ob::RealVectorStateSpace> one_dof_space(const PlanningSpace& ps, const Model& model) {
  std::vector<std::size_t> dims;
  for (std::size_t i = 0; i < ps.dimension(); ++i)
    if (model.input(ps.input(i)).kind == InputKind::OneDof) dims.push_back(i);
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned int>(dims.size()));
  ob::RealVectorBounds bounds(static_cast<unsigned int>(dims.size()));
  for (std::size_t d = 0; d < dims.size(); ++d) {
    bounds.setLow(static_cast<unsigned int>(d), ps.bounds(dims[d]).lo);
    bounds.setHigh(static_cast<unsigned int>(d), ps.bounds(dims[d]).hi);
    space->setDimensionName(static_cast<unsigned int>(d), model.input(ps.input(dims[d])).name);
  }
  space->setBounds(bounds);
  return space;
}

}  // namespace

ob::StateSpacePtr PlanningSpace::make_state_space() const {
  if (!has_planar()) return one_dof_space(*this, model_);
  auto compound = std::make_shared<ob::CompoundStateSpace>();
  for (std::size_t i = 0; i < dimension(); i += model_.input(inputs_[i]).kind == InputKind::Planar ? 3 : 1) {
    if (model_.input(inputs_[i]).kind != InputKind::Planar) continue;
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds xy(2);
    xy.setLow(0, bounds_[i].lo);
    xy.setHigh(0, bounds_[i].hi);
    xy.setLow(1, bounds_[i + 1].lo);
    xy.setHigh(1, bounds_[i + 1].hi);
    se2->setBounds(xy);
    se2->setName(model_.input(inputs_[i]).name);
    compound->addSubspace(se2, 1.0);
  }
  if (!one_dof_.empty()) compound->addSubspace(one_dof_space(*this, model_), 1.0);
  compound->lock();
  return compound;
}

void PlanningSpace::configuration(const ob::State* state, std::span<double> q) const {
  require(q.size() == q_fixed_.size(), "PlanningSpace::configuration: output of wrong size");
  std::copy(q_fixed_.begin(), q_fixed_.end(), q.begin());
  for (std::size_t p = 0; p < planar_.size(); ++p) {
    const auto* se2 = state->as<ob::CompoundStateSpace::StateType>()->as<ob::SE2StateSpace::StateType>(
        static_cast<unsigned int>(p));
    q[planar_[p]] = se2->getX();
    q[planar_[p] + 1] = se2->getY();
    q[planar_[p] + 2] = se2->getYaw();
  }
  if (one_dof_.empty()) return;
  const double* x = one_dof_part(state, planar_.size())->values;
  for (std::size_t d = 0; d < one_dof_.size(); ++d) q[one_dof_[d]] = x[d];
}

std::vector<double> PlanningSpace::configuration(const ob::State* state) const {
  std::vector<double> q(q_fixed_.size());
  configuration(state, q);
  return q;
}

void PlanningSpace::motion(const ob::State* s1, const ob::State* s2, std::span<double> q1,
                           std::span<double> q2) const {
  configuration(s1, q1);
  configuration(s2, q2);
  // SO2StateSpace::interpolate: linear when |Δ| <= π, else the other way round.
  for (std::size_t at : planar_) {
    const double d = q2[at + 2] - q1[at + 2];
    if (std::abs(d) > kPi) q2[at + 2] = q1[at + 2] + (d > 0.0 ? d - 2.0 * kPi : d + 2.0 * kPi);
  }
}

void PlanningSpace::to_state(std::span<const double> q, ob::State* state) const {
  require(q.size() == q_fixed_.size(), "PlanningSpace::to_state: configuration of wrong size");
  for (std::size_t p = 0; p < planar_.size(); ++p) {
    auto* se2 = state->as<ob::CompoundStateSpace::StateType>()->as<ob::SE2StateSpace::StateType>(
        static_cast<unsigned int>(p));
    se2->setXY(q[planar_[p]], q[planar_[p] + 1]);
    // remainder() maps into [-π, π]; the rotation is the same.
    se2->setYaw(std::remainder(q[planar_[p] + 2], 2.0 * kPi));
  }
  if (one_dof_.empty()) return;
  double* x = one_dof_part(state, planar_.size())->values;
  for (std::size_t d = 0; d < one_dof_.size(); ++d) x[d] = q[one_dof_[d]];
}

}  // namespace kinsweep
