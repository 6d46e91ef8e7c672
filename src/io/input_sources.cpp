#include "input_sources.hpp"

#include <set>
#include <unordered_map>

namespace kinsweep {

std::vector<std::string> add_inputs(ModelBuilder& builder, const InputSources& sources,
                                    const InputCallbacks& callbacks) {
  // Mimic chains, followed to the joint that owns the input.
  std::unordered_map<std::string, const MimicLink*> link_of;
  for (const MimicLink& m : sources.mimics) link_of[m.joint] = &m;
  const std::set<std::string> masters(sources.one_dof.begin(), sources.one_dof.end());
  std::unordered_map<std::string, std::vector<ModelBuilder::Drive>> drives_of;
  for (const MimicLink& m : sources.mimics) {
    double multiplier = 1.0, offset = 0.0;
    std::string target = m.joint;
    std::set<std::string> seen{target};
    while (link_of.count(target)) {
      // q = multiplier·q_target + offset, with q_target = m'·q_next + o'.
      const MimicLink& step = *link_of[target];
      offset += multiplier * step.offset;
      multiplier *= step.multiplier;
      target = step.target;
      if (!seen.insert(target).second) callbacks.fail(m, MimicFault::Cycle, target);
    }
    if (!masters.count(target)) callbacks.fail(m, MimicFault::NotAnInput, target);
    drives_of[target].push_back({m.joint, multiplier, offset});
  }

  std::vector<std::string> names;
  for (const std::string& name : sources.one_dof) {
    std::vector<ModelBuilder::Drive> drives{{name, 1.0, 0.0}};
    if (const auto it = drives_of.find(name); it != drives_of.end())
      drives.insert(drives.end(), it->second.begin(), it->second.end());
    const Joint& joint = builder.peek().joints()[static_cast<std::size_t>(builder.peek().find_joint(name))];
    builder.add_input(name, InputKind::OneDof, drives, joint.limits, callbacks.braking(name, joint.kind));
    names.push_back(name);
  }
  for (const CompositeInput& c : sources.composites) {
    std::vector<ModelBuilder::Drive> drives;
    for (const std::string& j : c.joints) drives.push_back({j, 1.0, 0.0});
    builder.add_input(c.name, c.kind, drives, std::nullopt, JointBraking{}, callbacks.vehicle_braking(c.name, c.kind));
    names.push_back(c.name);
  }
  return names;
}

}  // namespace kinsweep
