#include "kinsweep/io/load_model.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/model_file.hpp"
#include "kinsweep/io/srdf.hpp"

namespace kinsweep {

Model load_model(const std::string& path, const LoadOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });

  std::vector<std::string> warnings;
  // Named references, not a structured binding: clang 14 (the fuzz build) cannot
  // capture bindings in the lambda below.
  auto loaded = [&]() -> std::pair<ModelBuilder, PairFilter> {
    if (ext == ".urdf") return {import_urdf(path, options.urdf), PairFilter{}};
    if (ext == ".yaml" || ext == ".yml") {
      ModelFile file = read_model_file(path);
      warnings = std::move(file.warnings);
      return {std::move(file.builder), std::move(file.pairs)};
    }
    throw Error(path + ": unknown model file extension '" + ext + "' (.urdf, .yaml, .yml)");
  }();
  ModelBuilder& builder = loaded.first;
  PairFilter& filter = loaded.second;

  if (options.srdf && !options.srdf->empty()) {
    const SrdfDisabledCollisions d = read_srdf_disabled_collisions(*options.srdf, builder.peek());
    d.add_to(filter);
    warnings.insert(warnings.end(), d.warnings.begin(), d.warnings.end());
  }

  // Overrides: the global ones replace every joint of their kind, then per joint.
  auto replace = [&](const Joint& j, const std::string& text, const std::string& what) {
    OperationSpec spec;
    try {
      spec = parse_operation_spec(text);
    } catch (const Error& e) {
      throw Error(what + ": " + e.what());
    }
    builder.set_operation(j.name, make_joint_operation(j.name, j.kind, spec, j.axis, j.limits));
  };
  for (const Joint& j : builder.peek().joints()) {
    if (!options.revolute_op.empty() && j.kind == JointKind::Revolute)
      replace(j, options.revolute_op, "revolute operation override");
    if (!options.vehicle_op.empty() && j.kind == JointKind::Vehicle)
      replace(j, options.vehicle_op, "vehicle operation override");
  }
  for (const auto& [name, text] : options.joint_ops) {
    const int index = builder.peek().find_joint(name);
    require(index >= 0, path + ": operation override for unknown joint '" + name + "'");
    replace(builder.peek().joints()[static_cast<std::size_t>(index)], text, "operation override for joint '" + name + "'");
  }
  if (options.safety_distance) builder.set_safety_distance(*options.safety_distance);

  for (const std::string& w : warnings) {
    if (options.warnings) {
      options.warnings->push_back(w);
    } else {
      std::cerr << "kinsweep: warning: " << w << '\n';
    }
  }
  builder.set_pair_filter(std::move(filter));
  return builder.build();
}

}  // namespace kinsweep
