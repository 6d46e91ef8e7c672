// How a loader's joints become inputs: one routine for the URDF and the YAML loaders.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "kinsweep/joints/braking.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// Joint `joint` follows `target`: q_joint = multiplier·q_target + offset (URDF <mimic>).
struct MimicLink {
  std::string joint, target;
  double multiplier = 1.0, offset = 0.0;
};

/// An input that drives several abstract joints at once (a planar or floating joint).
struct CompositeInput {
  std::string name;
  InputKind kind = InputKind::Planar;
  std::vector<std::string> joints;
};

/// What the loader found, in file order.
struct InputSources {
  std::vector<std::string> one_dof;  ///< 1-DOF joints that mimic none: one input each
  std::vector<MimicLink> mimics;     ///< 1-DOF joints that do
  std::vector<CompositeInput> composites;
};

/// Why a mimic chain has no input: it loops, or it ends at a joint that is not in one_dof.
enum class MimicFault { Cycle, NotAnInput };

/// The loader's braking parameters of an input, and its report of a broken mimic chain,
/// which names the file's context and must throw.
struct InputCallbacks {
  std::function<JointBraking(const std::string& input, JointKind kind)> braking;
  std::function<VehicleBraking(const std::string& input, InputKind kind)> vehicle_braking;
  std::function<void(const MimicLink& link, MimicFault fault, const std::string& target)> fail;
};

/// Adds one OneDof input per joint of one_dof, in order, driving it and every joint whose
/// mimic chain ends at it (multipliers and offsets composed along the chain), then one
/// input per composite. Returns the inputs' names.
std::vector<std::string> add_inputs(ModelBuilder& builder, const InputSources& sources,
                                    const InputCallbacks& callbacks);

}  // namespace kinsweep
