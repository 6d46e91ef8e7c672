// One entry point for every model source: .urdf files and .yaml/.yml model files.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kinsweep/io/urdf_import.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

struct LoadOptions {
  /// Import options for .urdf files. Model files carry their own settings.
  UrdfImportOptions urdf;
  /// package:// roots, package name -> folder, for a .urdf or a model file's URDF; they
  /// take precedence over urdf.package_paths and a model file's own.
  std::map<std::string, std::string> package_paths;
  /// Holds every planar joint fixed at its zero pose (a fixed-base variant), for a .urdf
  /// (urdf.planar.hold_fixed) and a model file alike.
  bool hold_planar_fixed = false;
  /// An SRDF whose <disable_collisions> pairs are added (besides a model file's own);
  /// unset or empty: none.
  std::optional<std::string> srdf;
  /// Operation for every revolute joint, replacing the file's choices, in the form of
  /// parse_operation_spec ("circ1", "circ2", "circn:6"); empty: keep the file's.
  std::string revolute_op;
  /// Operation for every vehicle joint ("vehicle_circ:2", "vehicle_x", ...); empty: keep.
  std::string vehicle_op;
  /// Per abstract joint (e.g. "torso_j1", "vehicle/vehicle"), applied after the two
  /// above. Throws Error for an unknown joint.
  std::map<std::string, std::string> joint_ops;
  /// Replaces the file's safety distance [m].
  std::optional<double> safety_distance;
  /// Receives non-fatal warnings (unknown SRDF links); null prints them to stderr.
  std::vector<std::string>* warnings = nullptr;
  /// Receives a model file's `home` posture (1-DOF input -> position); a URDF has none.
  std::map<std::string, double>* home = nullptr;
};

/// Loads a model: ".urdf" through import_urdf, ".yaml"/".yml" through
/// read_model_file (extension case-insensitive). Throws Error for other extensions
/// (a ".xacro" one names the xacro command that expands it) and for every error of the
/// loaders, naming the file.
Model load_model(const std::string& path, const LoadOptions& options = {});

}  // namespace kinsweep
