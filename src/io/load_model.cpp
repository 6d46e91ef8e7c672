#include "kinsweep/io/load_model.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <map>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/io/model_file.hpp"
#include "kinsweep/io/srdf.hpp"

namespace kinsweep {

namespace {

// A body's static shape in an ancestor frame it reaches through fixed joints only.
Ssch rigid_shape_in(const Model& m, int body, int frame) {
  Isometry X = Isometry::Identity();
  for (int f = m.bodies()[body].frame; f != frame; f = m.frames()[f].parent)
    X = m.joints()[m.frames()[f].parent_joint].X_parent_joint * X;
  return transformed(X, m.bodies()[body].shape);
}

// Rigid pairs are not checked (PairFilter::skip_rigid); one that overlaps is most likely a
// modelling error (a gripper inside its flange's volume) worth naming, once per link pair.
void warn_overlapping_rigid_pairs(const Model& m, std::vector<std::string>& warnings) {
  std::map<std::pair<int, int>, std::pair<int, double>> by_links;  // frames -> (pairs, closest)
  for (const BodyPair& p : m.rigid_pairs()) {
    const Ssch a = rigid_shape_in(m, p.a, p.frame), b = rigid_shape_in(m, p.b, p.frame);
    const double d = ssch_distance(a.view(), b.view()).distance;
    if (d > m.safety_distance()) continue;
    auto& [count, closest] = by_links.try_emplace({m.bodies()[p.a].frame, m.bodies()[p.b].frame}, 0, d).first->second;
    ++count;
    closest = std::min(closest, d);
  }
  for (const auto& [links, entry] : by_links)
    warnings.push_back("links '" + m.frames()[links.first].name + "' and '" + m.frames()[links.second].name + "': " +
                       std::to_string(entry.first) + " body pair(s) within the safety distance (closest " +
                       std::to_string(entry.second) +
                       " m), but no moving joint lies between them, so they are not checked");
}

}  // namespace

Model load_model(const std::string& path, const LoadOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });

  std::vector<std::string> warnings;
  // Named references, not a structured binding: clang 14 (the fuzz build) cannot
  // capture bindings in the lambda below.
  auto loaded = [&]() -> std::pair<ModelBuilder, PairFilter> {
    if (ext == ".urdf") {
      UrdfImportOptions urdf = options.urdf;
      for (const auto& [name, dir] : options.package_paths) urdf.package_paths[name] = dir;
      if (options.hold_planar_fixed) urdf.planar.hold_fixed = true;
      return {import_urdf(path, urdf), PairFilter{}};
    }
    if (ext == ".yaml" || ext == ".yml") {
      ModelFile file = read_model_file(path, {options.package_paths, options.hold_planar_fixed});
      warnings = std::move(file.warnings);
      if (options.home) *options.home = std::move(file.home);
      return {std::move(file.builder), std::move(file.pairs)};
    }
    require(ext != ".xacro", path + ": a xacro file; expand it to a URDF first: xacro " + path + " > robot.urdf (ROS's xacro "
                                    "command; Debian/ROS package ros-*-xacro or python3-xacro)");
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
      throw Error(ErrorContext::of_joint(j.name), what + ": " + e.what());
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
    require(index >= 0, ErrorContext::of_file(path), "operation override for unknown joint '" + name + "'");
    replace(builder.peek().joints()[static_cast<std::size_t>(index)], text, "operation override");
  }
  if (options.safety_distance) builder.set_safety_distance(*options.safety_distance);

  builder.set_pair_filter(std::move(filter));
  Model model = builder.build();
  warn_overlapping_rigid_pairs(model, warnings);
  for (const std::string& w : warnings) {
    if (options.warnings) {
      options.warnings->push_back(w);
    } else {
      std::cerr << "kinsweep: warning: " << w << '\n';
    }
  }
  return model;
}

}  // namespace kinsweep
