// The native model file (YAML): a URDF plus overrides and extensions, or a whole
// tree without URDF. The format is specified in docs/model-file.md.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// A model file as read: the builder (tree, inputs, bodies, safety distance) and the
/// pair filter (SRDF pairs, deny and allow lists), kept apart so callers can extend
/// both before building.
struct ModelFile {
  ModelBuilder builder;
  PairFilter pairs;
  /// Non-fatal findings (SRDF pairs naming unknown links), naming file and line.
  std::vector<std::string> warnings;
  /// `home`: a posture the viewers open at, 1-DOF input -> position (others at zero).
  std::map<std::string, double> home;
};

/// Reads the model file at `path`. Relative paths in it (urdf, srdf, meshes,
/// package_paths) are relative to the file's folder.
/// Throws Error naming the file, the line and the key for malformed YAML, unknown
/// keys, wrong types, non-finite numbers, unknown names or operation types, and any
/// error of the referenced URDF or SRDF.
/// What a caller sets over a model file's own settings.
struct ModelFileOverrides {
  /// package:// roots, package name -> folder, ahead of the file's package_paths.
  std::map<std::string, std::string> package_paths;
  /// Holds every planar joint fixed at its zero pose (planar.hold_fixed), whatever the file says.
  bool hold_planar_fixed = false;
};
ModelFile read_model_file(const std::string& path, const ModelFileOverrides& overrides = {});

/// read_model_file(path) built with its pair filter; warnings go to `warnings`, or
/// to stderr when it is null.
Model load_model_file(const std::string& path, std::vector<std::string>* warnings = nullptr);

}  // namespace kinsweep
