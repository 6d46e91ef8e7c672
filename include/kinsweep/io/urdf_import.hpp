// URDF import: links become frames, URDF joints become abstract joints with inputs,
// collision elements become SSCH bodies. Mapping and naming rules: docs/model-file.md
// ("URDF mapping"); shape covers: docs/geometry.md.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/primitives.hpp"
#include "kinsweep/joints/braking.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// How a URDF planar joint <j> is expanded (Fig. 4 of the paper):
///   parent --<j>/location--> frame "<j>/location" --<j>/orientation--> frame
///   "<j>/orientation" (the vehicle pose, where braking starts) --<j>/vehicle--> child.
/// The location joint carries the URDF <origin>; one Planar input "<j>" drives all three.
struct PlanarOptions {
  OperationSpec location{.type = "trans3d1"};
  OperationSpec orientation{.type = "rot3d1"};  ///< or rot3d4
  OperationSpec vehicle{.type = "vehicle_circ", .L = 2};  ///< or vehicle_x, *_omni
  /// Hold every planar joint fixed at its <origin>: one fixed joint "<j>", no input.
  bool hold_fixed = false;
};

/// How a URDF floating joint <j> is expanded: parent --<j>/location--> frame
/// "<j>/location" --<j>/orientation--> child, one Floating input "<j>".
struct FloatingOptions {
  OperationSpec location{.type = "trans3d1"};
  OperationSpec orientation{.type = "rot3d1"};
};

struct UrdfImportOptions {
  /// Operation of revolute and continuous joints, and of prismatic joints.
  OperationSpec revolute_op{.type = "circ2"};
  OperationSpec prismatic_op{.type = "trans2"};
  /// Per abstract joint, by name (a URDF joint name, or "<j>/location",
  /// "<j>/orientation", "<j>/vehicle" of an expanded joint). Overrides the defaults.
  std::map<std::string, OperationSpec> joint_ops;
  PlanarOptions planar;
  FloatingOptions floating;

  /// Braking of 1-DOF inputs by the kind of their master joint, and per input name.
  JointBraking revolute_braking{.latency = 0.0, .deceleration = 10.0};  // rad/s²
  JointBraking prismatic_braking{.latency = 0.0, .deceleration = 1.0};  // m/s²
  std::map<std::string, JointBraking> input_braking;
  /// Braking of planar inputs, default and per input name.
  VehicleBraking vehicle_braking{.linear_deceleration = 1.0, .angular_deceleration = 1.0};
  std::map<std::string, VehicleBraking> input_vehicle_braking;
  /// Optional last word on every input's braking, after the defaults and maps above:
  /// called with the input name and the kind of its (master) joint.
  std::function<void(const std::string& input, JointKind kind, JointBraking& braking)> adjust_braking;
  std::function<void(const std::string& input, VehicleBraking& braking)> adjust_vehicle_braking;

  CylinderOptions cylinder;
  /// Import <collision> elements as bodies (false: kinematics only).
  bool collision = true;
  /// package:// resolution: package name -> directory. Unlisted packages are looked up
  /// as ROS tools do: in ROS_PACKAGE_PATH, in AMENT_PREFIX_PATH (share/NAME), then in the
  /// nearest folder above the URDF whose package.xml names the package or which is named
  /// so; last, as a folder of that name beside an ancestor, or in the URDF's folder.
  std::map<std::string, std::string> package_paths;
  /// Throw when joint_ops, input_braking or input_vehicle_braking name a joint or
  /// input the URDF does not have (catches typos). Loaders that add joints of their
  /// own after the import switch it off and check the names themselves.
  bool reject_unknown_names = true;
};

/// One URDF <collision> element, as read (before conversion to an SSCH).
struct UrdfCollision {
  enum class Shape { Box, Sphere, Cylinder, Mesh };
  std::string link;
  std::string body;           ///< "<link>" or "<link>#<k>"
  Shape shape = Shape::Box;
  Isometry X_link_geometry = Isometry::Identity();  ///< the <collision><origin>
  Vec3 box_size = Vec3::Zero();
  double radius = 0.0;        ///< sphere, cylinder
  double length = 0.0;        ///< cylinder
  std::string mesh_file;      ///< resolved path
  Vec3 mesh_scale = Vec3::Ones();
};

/// Every collision element of the URDF at `path`, in link order of the file.
/// Throws Error as import_urdf does.
std::vector<UrdfCollision> read_urdf_collisions(const std::string& path, const UrdfImportOptions& options = {});

/// The SSCH of one collision element in its link's frame.
Ssch collision_ssch(const UrdfCollision& collision, const CylinderOptions& cylinder = {});

/// The robot name and root link of the URDF at `path` (parses the file, loads no mesh).
struct UrdfInfo {
  std::string robot_name;
  std::string root_link;
};
UrdfInfo read_urdf_info(const std::string& path);

/// A builder holding the URDF's tree: root frame = root link, then every joint in
/// depth-first order (children in file order), inputs, and bodies. Callers may add
/// joints, bodies, a pair filter and a safety distance before build().
/// Throws Error naming the file and the element for malformed XML, unknown joint
/// types, non-finite or invalid numbers, zero axes, missing meshes, unknown
/// operation types or operations that do not fit the joint.
ModelBuilder import_urdf(const std::string& path, const UrdfImportOptions& options = {});

/// As import_urdf, into an existing builder that already has a frame named like the
/// URDF's root link (e.g. created by a joint that mounts the robot on a vehicle).
void append_urdf(ModelBuilder& builder, const std::string& path, const UrdfImportOptions& options = {});

/// import_urdf(path, options).build(), with no pair filter beyond adjacency.
Model load_urdf(const std::string& path, const UrdfImportOptions& options = {});

/// Composite joints, as the URDF and model-file loaders expand them (names above).
/// Each adds its abstract joints to `builder` (child frame `child` last) and returns
/// their names in chain order; the caller adds the input. Operations come from
/// `joint_ops` by abstract joint name, else from `options`.
std::vector<std::string> add_planar_joints(ModelBuilder& builder, const std::string& name, const std::string& parent,
                                           const std::string& child, const Isometry& X_parent_joint,
                                           const PlanarOptions& options,
                                           const std::map<std::string, OperationSpec>& joint_ops = {});
std::vector<std::string> add_floating_joints(ModelBuilder& builder, const std::string& name,
                                             const std::string& parent, const std::string& child,
                                             const Isometry& X_parent_joint, const FloatingOptions& options,
                                             const std::map<std::string, OperationSpec>& joint_ops = {});

/// make_operation with the checks a loader needs: the type must serve `kind`; errors
/// name `joint`.
JointOperationPtr make_joint_operation(const std::string& joint, JointKind kind, const OperationSpec& spec,
                                       const Vec3& axis, std::optional<Interval> limits);

}  // namespace kinsweep
