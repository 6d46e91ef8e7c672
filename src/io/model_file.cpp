#include "kinsweep/io/model_file.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include <yaml-cpp/yaml.h>

#include "input_sources.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/fitting/mesh_hull.hpp"
#include "kinsweep/geometry/primitives.hpp"
#include "kinsweep/io/srdf.hpp"
#include "kinsweep/io/urdf_import.hpp"

namespace kinsweep {

namespace fs = std::filesystem;

namespace {

/// Typed, checked access to YAML nodes; every error names file, line and key path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)), dir_(fs::absolute(fs::path(file_)).parent_path()) {}

  const std::string& file() const { return file_; }

  /// Where node `n` (at key path `key`) is: the file, its line, the key.
  ErrorContext where(const YAML::Node& n, const std::string& key) const {
    const YAML::Mark mark = n.Mark();
    return ErrorContext::of_file(file_, mark.line >= 0 ? mark.line + 1 : 0, key);
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& message) const {
    throw Error(where(n, key), message);
  }

  /// An error from below (a builder or a loader) placed at `key`: one this file raised is
  /// placed already; one without a file keeps its joint; one of another file (a URDF the
  /// model file names) is nested whole.
  [[noreturn]] void rethrow_at(const Error& e, const YAML::Node& n, const std::string& key) const {
    throw e.placed_at(where(n, key));
  }

  void map(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(n, key, "expected a mapping");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, join(key, k), "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& key, const std::string& sub) { return key.empty() ? sub : key + "." + sub; }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a string");
    const std::string s = n.as<std::string>();
    if (s.empty()) fail(n, key, "empty string");
    return s;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    double x = 0.0;
    if (!YAML::convert<double>::decode(n, x)) fail(n, key, "'" + n.Scalar() + "' is not a number");
    if (!std::isfinite(x)) fail(n, key, "non-finite value '" + n.Scalar() + "'");
    return x;
  }

  double non_negative(const YAML::Node& n, const std::string& key) const {
    const double x = number(n, key);
    if (x < 0.0) fail(n, key, "must be >= 0");
    return x;
  }

  double positive(const YAML::Node& n, const std::string& key) const {
    const double x = number(n, key);
    if (!(x > 0.0)) fail(n, key, "must be > 0");
    return x;
  }

  int integer(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected an integer");
    int x = 0;
    if (!YAML::convert<int>::decode(n, x)) fail(n, key, "'" + n.Scalar() + "' is not an integer");
    return x;
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected true or false");
    bool b = false;
    if (!YAML::convert<bool>::decode(n, b)) fail(n, key, "'" + n.Scalar() + "' is not true or false");
    return b;
  }

  Vec3 vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected a list of 3 numbers");
    return Vec3(number(n[0], key), number(n[1], key), number(n[2], key));
  }

  Interval interval(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, key, "expected [lo, hi]");
    const Interval i{number(n[0], key), number(n[1], key)};
    if (i.lo > i.hi) fail(n, key, "lo > hi");
    return i;
  }

  /// {xyz: [x, y, z], rpy: [roll, pitch, yaw]}, URDF convention (R = Rz(yaw)·Ry(pitch)·Rx(roll)).
  Isometry origin(const YAML::Node& n, const std::string& key) const {
    map(n, key, {"xyz", "rpy"});
    Isometry X = Isometry::Identity();
    if (n["xyz"]) X.translation() = vec3(n["xyz"], join(key, "xyz"));
    if (n["rpy"]) {
      const Vec3 rpy = vec3(n["rpy"], join(key, "rpy"));
      X.linear() = rotation_rpy(rpy);
    }
    return X;
  }

  /// "circ2", or {type: circn, n: 8}, or {type: vehicle_circ, L: 4}.
  OperationSpec operation(const YAML::Node& n, const std::string& key) const {
    OperationSpec spec;
    if (n.IsScalar()) {
      try {
        spec = parse_operation_spec(n.as<std::string>());
      } catch (const Error& e) {
        fail(n, key, e.what());
      }
    } else {
      map(n, key, {"type", "n", "L"});
      if (!n["type"]) fail(n, key, "missing 'type'");
      spec.type = string(n["type"], join(key, "type"));
      if (n["n"]) spec.n = integer(n["n"], join(key, "n"));
      if (n["L"]) spec.L = integer(n["L"], join(key, "L"));
    }
    try {
      operation_joint_kind(spec.type);
    } catch (const Error& e) {
      fail(n, key, e.what());
    }
    return spec;
  }

  std::string path(const YAML::Node& n, const std::string& key) const {
    const fs::path p(string(n, key));
    return (p.is_absolute() ? p : dir_ / p).lexically_normal().string();
  }

  std::vector<std::string> paths(const YAML::Node& n, const std::string& key) const {
    std::vector<std::string> out;
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) out.push_back(path(n[i], key));
    } else {
      out.push_back(path(n, key));
    }
    return out;
  }

  std::vector<std::pair<std::string, std::string>> name_pairs(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) fail(n, key, "expected a list of [name, name] pairs");
    std::vector<std::pair<std::string, std::string>> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsSequence() || n[i].size() != 2) fail(n[i], key, "expected [name, name]");
      out.emplace_back(string(n[i][0], key), string(n[i][1], key));
    }
    return out;
  }

 private:
  std::string file_;
  fs::path dir_;
};

void apply_joint_braking(const Reader& r, const YAML::Node& n, const std::string& key, JointBraking& b) {
  if (!n) return;
  r.map(n, key,
        {"latency", "deceleration", "safety_factor", "position_uncertainty", "velocity_uncertainty",
         "latency_acceleration"});
  if (n["latency"]) b.latency = r.non_negative(n["latency"], Reader::join(key, "latency"));
  if (n["deceleration"]) b.deceleration = r.positive(n["deceleration"], Reader::join(key, "deceleration"));
  if (n["safety_factor"]) {
    b.safety_factor = r.number(n["safety_factor"], Reader::join(key, "safety_factor"));
    if (b.safety_factor < 1.0) r.fail(n["safety_factor"], Reader::join(key, "safety_factor"), "must be >= 1");
  }
  if (n["position_uncertainty"])
    b.position_uncertainty = r.non_negative(n["position_uncertainty"], Reader::join(key, "position_uncertainty"));
  if (n["velocity_uncertainty"])
    b.velocity_uncertainty = r.non_negative(n["velocity_uncertainty"], Reader::join(key, "velocity_uncertainty"));
  if (n["latency_acceleration"])
    b.latency_acceleration = r.non_negative(n["latency_acceleration"], Reader::join(key, "latency_acceleration"));
}

void apply_vehicle_braking(const Reader& r, const YAML::Node& n, const std::string& key, VehicleBraking& b) {
  if (!n) return;
  r.map(n, key,
        {"latency", "linear_deceleration", "angular_deceleration", "safety_factor", "linear_velocity_uncertainty",
         "angular_velocity_uncertainty", "latency_linear_acceleration", "latency_angular_acceleration",
         "slip_speed"});
  if (n["latency"]) b.latency = r.non_negative(n["latency"], Reader::join(key, "latency"));
  if (n["linear_deceleration"])
    b.linear_deceleration = r.positive(n["linear_deceleration"], Reader::join(key, "linear_deceleration"));
  if (n["angular_deceleration"])
    b.angular_deceleration = r.positive(n["angular_deceleration"], Reader::join(key, "angular_deceleration"));
  if (n["safety_factor"]) {
    b.safety_factor = r.number(n["safety_factor"], Reader::join(key, "safety_factor"));
    if (b.safety_factor < 1.0) r.fail(n["safety_factor"], Reader::join(key, "safety_factor"), "must be >= 1");
  }
  if (n["linear_velocity_uncertainty"])
    b.linear_velocity_uncertainty =
        r.non_negative(n["linear_velocity_uncertainty"], Reader::join(key, "linear_velocity_uncertainty"));
  if (n["angular_velocity_uncertainty"])
    b.angular_velocity_uncertainty =
        r.non_negative(n["angular_velocity_uncertainty"], Reader::join(key, "angular_velocity_uncertainty"));
  if (n["latency_linear_acceleration"])
    b.latency_linear_acceleration =
        r.non_negative(n["latency_linear_acceleration"], Reader::join(key, "latency_linear_acceleration"));
  if (n["latency_angular_acceleration"])
    b.latency_angular_acceleration =
        r.non_negative(n["latency_angular_acceleration"], Reader::join(key, "latency_angular_acceleration"));
  if (n["slip_speed"]) b.slip_speed = r.non_negative(n["slip_speed"], Reader::join(key, "slip_speed"));
}

/// Everything the file says about operations, braking and shapes, shared by the
/// URDF part and the file's own joints.
struct Settings {
  UrdfImportOptions urdf;  // defaults, per-joint ops, planar/floating, cylinder, braking
  YAML::Node input_braking;  // braking.inputs (per input, partial)
  std::string input_braking_key = "braking.inputs";
};

Settings read_settings(const Reader& r, const YAML::Node& root) {
  Settings s;
  UrdfImportOptions& o = s.urdf;
  o.reject_unknown_names = false;  // checked at the end, against the whole model

  if (const YAML::Node ops = root["operations"]) {
    r.map(ops, "operations", {"revolute", "prismatic", "joints"});
    if (ops["revolute"]) o.revolute_op = r.operation(ops["revolute"], "operations.revolute");
    if (ops["prismatic"]) o.prismatic_op = r.operation(ops["prismatic"], "operations.prismatic");
    if (const YAML::Node joints = ops["joints"]) {
      if (!joints.IsMap()) r.fail(joints, "operations.joints", "expected a mapping joint: operation");
      for (const auto& kv : joints) {
        const std::string name = kv.first.as<std::string>();
        o.joint_ops[name] = r.operation(kv.second, "operations.joints." + name);
      }
    }
  }
  if (const YAML::Node p = root["planar"]) {
    r.map(p, "planar", {"location", "orientation", "vehicle", "hold_fixed"});
    if (p["location"]) o.planar.location = r.operation(p["location"], "planar.location");
    if (p["orientation"]) o.planar.orientation = r.operation(p["orientation"], "planar.orientation");
    if (p["vehicle"]) o.planar.vehicle = r.operation(p["vehicle"], "planar.vehicle");
    if (p["hold_fixed"]) o.planar.hold_fixed = r.boolean(p["hold_fixed"], "planar.hold_fixed");
  }
  if (const YAML::Node f = root["floating"]) {
    r.map(f, "floating", {"location", "orientation"});
    if (f["location"]) o.floating.location = r.operation(f["location"], "floating.location");
    if (f["orientation"]) o.floating.orientation = r.operation(f["orientation"], "floating.orientation");
  }
  if (const YAML::Node c = root["cylinder"]) {
    r.map(c, "cylinder", {"kind", "segments"});
    if (c["kind"]) {
      const std::string kind = r.string(c["kind"], "cylinder.kind");
      if (kind == "prism") {
        o.cylinder.kind = CylinderOptions::Kind::Prism;
      } else if (kind == "capsule") {
        o.cylinder.kind = CylinderOptions::Kind::Capsule;
      } else {
        r.fail(c["kind"], "cylinder.kind", "unknown kind '" + kind + "' (prism, capsule)");
      }
    }
    if (c["segments"]) {
      o.cylinder.segments = r.integer(c["segments"], "cylinder.segments");
      if (o.cylinder.segments < 3) r.fail(c["segments"], "cylinder.segments", "must be >= 3");
    }
  }
  if (const YAML::Node pp = root["package_paths"]) {
    if (!pp.IsMap()) r.fail(pp, "package_paths", "expected a mapping package: folder");
    for (const auto& kv : pp) {
      const std::string name = kv.first.as<std::string>();
      o.package_paths[name] = r.path(kv.second, "package_paths." + name);
    }
  }
  if (const YAML::Node b = root["braking"]) {
    r.map(b, "braking",
          {"latency", "safety_factor", "position_uncertainty", "velocity_uncertainty", "latency_acceleration",
           "revolute", "prismatic", "vehicle", "inputs"});
    // Shared keys first, then the per-kind sections refine them.
    YAML::Node shared(YAML::NodeType::Map);
    for (const char* k :
         {"latency", "safety_factor", "position_uncertainty", "velocity_uncertainty", "latency_acceleration"})
      if (b[k]) shared[k] = b[k];
    apply_joint_braking(r, shared, "braking", o.revolute_braking);
    apply_joint_braking(r, shared, "braking", o.prismatic_braking);
    if (b["latency"]) o.vehicle_braking.latency = r.non_negative(b["latency"], "braking.latency");
    if (b["safety_factor"]) o.vehicle_braking.safety_factor = o.revolute_braking.safety_factor;
    apply_joint_braking(r, b["revolute"], "braking.revolute", o.revolute_braking);
    apply_joint_braking(r, b["prismatic"], "braking.prismatic", o.prismatic_braking);
    apply_vehicle_braking(r, b["vehicle"], "braking.vehicle", o.vehicle_braking);
    if (const YAML::Node in = b["inputs"]) {
      if (!in.IsMap()) r.fail(in, "braking.inputs", "expected a mapping input: braking");
      s.input_braking = in;
    }
  }
  return s;
}

/// The joints the file adds, and how they become inputs.
struct FileJoints {
  InputSources sources;                           // file order
  std::map<std::string, YAML::Node> mimic_nodes;  // joint -> its 'mimic' node, for errors
  std::map<std::string, YAML::Node> loose;        // location/orientation/vehicle joints needing an input
};

void add_file_joint(const Reader& r, const YAML::Node& n, const std::string& key, const Settings& s,
                    ModelBuilder& builder, FileJoints& out) {
  r.map(n, key, {"name", "type", "parent", "child", "origin", "axis", "limits", "op", "mimic"});
  for (const char* k : {"name", "type", "parent", "child"})
    if (!n[k]) r.fail(n, key, std::string("missing '") + k + "'");
  const std::string name = r.string(n["name"], Reader::join(key, "name"));
  const std::string jkey = "joints." + name;
  const std::string type = r.string(n["type"], Reader::join(jkey, "type"));
  const std::string parent = r.string(n["parent"], Reader::join(jkey, "parent"));
  const std::string child = r.string(n["child"], Reader::join(jkey, "child"));
  const Isometry X = n["origin"] ? r.origin(n["origin"], Reader::join(jkey, "origin")) : Isometry::Identity();
  const UrdfImportOptions& o = s.urdf;

  const bool one_dof = type == "revolute" || type == "continuous" || type == "prismatic";
  if (n["axis"] && !one_dof) r.fail(n["axis"], Reader::join(jkey, "axis"), "only revolute, continuous and prismatic joints have an axis");
  if (n["limits"] && !(type == "revolute" || type == "prismatic"))
    r.fail(n["limits"], Reader::join(jkey, "limits"), "only revolute and prismatic joints have limits");
  if (n["mimic"] && !one_dof) r.fail(n["mimic"], Reader::join(jkey, "mimic"), "only 1-DOF joints can mimic");
  if (n["op"] && (type == "fixed" || type == "planar" || type == "floating"))
    r.fail(n["op"], Reader::join(jkey, "op"),
           type == "fixed" ? "a fixed joint has no operation"
                           : "set the operations of a " + type + " joint under operations.joints (\"" + name +
                                 "/location\", ...) or the " + type + " section");

  auto op_of = [&](const OperationSpec& fallback) {
    if (n["op"]) return r.operation(n["op"], Reader::join(jkey, "op"));
    const auto it = o.joint_ops.find(name);
    return it == o.joint_ops.end() ? fallback : it->second;
  };
  auto context = [&](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      r.rethrow_at(e, n, jkey);
    }
  };

  ModelBuilder::JointSpec spec;
  spec.name = name;
  spec.parent = parent;
  spec.child = child;
  spec.X_parent_joint = X;
  if (one_dof) {
    if (!n["axis"]) r.fail(n, jkey, "missing 'axis'");
    const Vec3 axis = r.vec3(n["axis"], Reader::join(jkey, "axis"));
    if (!(axis.norm() > 1e-12)) r.fail(n["axis"], Reader::join(jkey, "axis"), "zero axis");
    spec.axis = axis.normalized();
    spec.kind = type == "prismatic" ? JointKind::Prismatic : JointKind::Revolute;
    if (n["limits"]) spec.limits = r.interval(n["limits"], Reader::join(jkey, "limits"));
    const OperationSpec op = op_of(type == "prismatic" ? o.prismatic_op : o.revolute_op);
    context([&] {
      spec.op = make_joint_operation(name, spec.kind, op, spec.axis, spec.limits);
      builder.add_joint(spec);
    });
    if (const YAML::Node m = n["mimic"]) {
      const std::string mkey = Reader::join(jkey, "mimic");
      r.map(m, mkey, {"joint", "multiplier", "offset"});
      if (!m["joint"]) r.fail(m, mkey, "missing 'joint'");
      MimicLink mimic{name, r.string(m["joint"], Reader::join(mkey, "joint"))};
      if (m["multiplier"]) mimic.multiplier = r.number(m["multiplier"], Reader::join(mkey, "multiplier"));
      if (m["offset"]) mimic.offset = r.number(m["offset"], Reader::join(mkey, "offset"));
      out.sources.mimics.push_back(std::move(mimic));
      out.mimic_nodes[name] = m;
    } else {
      out.sources.one_dof.push_back(name);
    }
  } else if (type == "fixed") {
    spec.kind = JointKind::Fixed;
    context([&] { builder.add_joint(spec); });
  } else if (type == "planar") {
    context([&] {
      if (o.planar.hold_fixed) {
        spec.kind = JointKind::Fixed;
        builder.add_joint(spec);
        return;
      }
      out.sources.composites.push_back(
          {name, InputKind::Planar, add_planar_joints(builder, name, parent, child, X, o.planar, o.joint_ops)});
    });
  } else if (type == "floating") {
    context([&] {
      out.sources.composites.push_back(
          {name, InputKind::Floating, add_floating_joints(builder, name, parent, child, X, o.floating, o.joint_ops)});
    });
  } else if (type == "location" || type == "orientation" || type == "vehicle") {
    spec.kind = type == "location" ? JointKind::Location
                : type == "orientation" ? JointKind::Orientation
                                        : JointKind::Vehicle;
    const OperationSpec op = op_of(type == "location"      ? o.planar.location
                                   : type == "orientation" ? o.planar.orientation
                                                           : o.planar.vehicle);
    context([&] {
      spec.op = make_joint_operation(name, spec.kind, op, Vec3::UnitZ(), std::nullopt);
      builder.add_joint(spec);
    });
    out.loose[name] = n;
  } else {
    r.fail(n["type"], Reader::join(jkey, "type"),
           "unknown joint type '" + type +
               "' (fixed, revolute, continuous, prismatic, planar, floating, location, orientation, vehicle)");
  }
}

/// Adds the file's joints parent-first: a joint whose parent frame does not exist yet
/// waits until a later joint creates it.
void add_file_joints(const Reader& r, const YAML::Node& joints, const Settings& s, ModelBuilder& builder,
                     FileJoints& out) {
  if (!joints.IsSequence()) r.fail(joints, "joints", "expected a list of joints");
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < joints.size(); ++i) pending.push_back(i);
  while (!pending.empty()) {
    std::vector<std::size_t> waiting;
    for (std::size_t i : pending) {
      const YAML::Node n = joints[i];
      const std::string key = "joints[" + std::to_string(i) + "]";
      if (n.IsMap() && n["parent"] && n["parent"].IsScalar() && !builder.has_frame(n["parent"].as<std::string>())) {
        waiting.push_back(i);
        continue;
      }
      add_file_joint(r, n, key, s, builder, out);
    }
    if (waiting.size() == pending.size()) {
      const YAML::Node n = joints[waiting.front()];
      r.fail(n["parent"], "joints[" + std::to_string(waiting.front()) + "].parent",
             "unknown parent frame '" + n["parent"].as<std::string>() + "'");
    }
    pending = std::move(waiting);
  }
}

JointBraking braking_for(const Reader& r, const Settings& s, const std::string& input, JointKind kind) {
  JointBraking b = kind == JointKind::Prismatic ? s.urdf.prismatic_braking : s.urdf.revolute_braking;
  if (s.input_braking.IsMap() && s.input_braking[input])
    apply_joint_braking(r, s.input_braking[input], "braking.inputs." + input, b);
  return b;
}

VehicleBraking vehicle_braking_for(const Reader& r, const Settings& s, const std::string& input) {
  VehicleBraking b = s.urdf.vehicle_braking;
  if (s.input_braking.IsMap() && s.input_braking[input])
    apply_vehicle_braking(r, s.input_braking[input], "braking.inputs." + input, b);
  return b;
}

void add_file_inputs(const Reader& r, const YAML::Node& root, const Settings& s, ModelBuilder& builder,
                     FileJoints& joints) {
  InputCallbacks callbacks;
  callbacks.braking = [&](const std::string& name, JointKind kind) { return braking_for(r, s, name, kind); };
  callbacks.vehicle_braking = [&](const std::string& name, InputKind kind) {
    return kind == InputKind::Planar ? vehicle_braking_for(r, s, name) : VehicleBraking{};
  };
  callbacks.fail = [&](const MimicLink& m, MimicFault fault, const std::string& target) {
    const std::string key = "joints." + m.joint + ".mimic";
    if (fault == MimicFault::Cycle) r.fail(joints.mimic_nodes.at(m.joint), key, "mimic cycle");
    r.fail(joints.mimic_nodes.at(m.joint), key,
           "'" + target + "' is not a revolute, continuous or prismatic joint of this file");
  };
  add_inputs(builder, joints.sources, callbacks);

  // Explicit inputs group loose location/orientation/vehicle joints.
  if (const YAML::Node inputs = root["inputs"]) {
    if (!inputs.IsSequence()) r.fail(inputs, "inputs", "expected a list of inputs");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const YAML::Node n = inputs[i];
      const std::string key = "inputs[" + std::to_string(i) + "]";
      r.map(n, key, {"name", "kind", "joints"});
      for (const char* k : {"name", "kind", "joints"})
        if (!n[k]) r.fail(n, key, std::string("missing '") + k + "'");
      const std::string name = r.string(n["name"], Reader::join(key, "name"));
      const std::string kind = r.string(n["kind"], Reader::join(key, "kind"));
      std::vector<JointKind> expected;
      InputKind input_kind;
      if (kind == "planar") {
        input_kind = InputKind::Planar;
        expected = {JointKind::Location, JointKind::Orientation, JointKind::Vehicle};
      } else if (kind == "floating") {
        input_kind = InputKind::Floating;
        expected = {JointKind::Location, JointKind::Orientation};
      } else {
        r.fail(n["kind"], Reader::join(key, "kind"), "unknown input kind '" + kind + "' (planar, floating)");
      }
      const YAML::Node list = n["joints"];
      const std::string lkey = Reader::join(key, "joints");
      if (!list.IsSequence() || list.size() != expected.size())
        r.fail(list, lkey, "a " + kind + " input drives " + std::to_string(expected.size()) + " joints (" +
                               (kind == "planar" ? "location, orientation, vehicle" : "location, orientation") + ")");
      std::vector<ModelBuilder::Drive> drives;
      for (std::size_t k = 0; k < expected.size(); ++k) {
        const std::string j = r.string(list[k], lkey);
        if (!joints.loose.count(j))
          r.fail(list[k], lkey, "'" + j + "' is not a location, orientation or vehicle joint of this file");
        const Joint& joint = builder.peek().joints()[static_cast<std::size_t>(builder.peek().find_joint(j))];
        if (joint.kind != expected[k])
          r.fail(list[k], lkey, "'" + j + "' is a " + to_string(joint.kind) + " joint; position " +
                                    std::to_string(k) + " needs a " + to_string(expected[k]) + " joint");
        if (k > 0) {
          const Joint& prev = builder.peek().joints()[static_cast<std::size_t>(builder.peek().find_joint(drives.back().joint))];
          if (joint.parent_frame != prev.child_frame)
            r.fail(list[k], lkey, "'" + j + "' must be the child joint of '" + drives.back().joint + "'");
        }
        drives.push_back({j, 1.0, 0.0});
      }
      try {
        builder.add_input(name, input_kind, drives, std::nullopt, JointBraking{},
                          input_kind == InputKind::Planar ? vehicle_braking_for(r, s, name) : VehicleBraking{});
      } catch (const Error& e) {
        r.fail(n, key, e.what());
      }
      for (const auto& d : drives) joints.loose.erase(d.joint);
    }
  }
  if (!joints.loose.empty()) {
    const auto& [name, node] = *joints.loose.begin();
    r.fail(node, "joints." + name, "no input drives this joint; group it under 'inputs'");
  }
}

// An explicit SSCH's points: a non-empty list of [x, y, z].
Ssch points_ssch(const Reader& r, const YAML::Node& p, const std::string& key) {
  if (!p.IsSequence() || p.size() == 0) r.fail(p, key, "expected a non-empty list of [x, y, z]");
  Ssch shape;
  for (std::size_t k = 0; k < p.size(); ++k) shape.points.push_back(r.vec3(p[k], key));
  return shape;
}

void add_file_bodies(const Reader& r, const YAML::Node& bodies, const Settings& s, ModelBuilder& builder) {
  if (!bodies.IsSequence()) r.fail(bodies, "bodies", "expected a list of bodies");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const YAML::Node n = bodies[i];
    const std::string key = "bodies[" + std::to_string(i) + "]";
    r.map(n, key, {"name", "frame", "origin", "box", "sphere", "cylinder", "mesh", "points", "radius", "padding"});
    for (const char* k : {"name", "frame"})
      if (!n[k]) r.fail(n, key, std::string("missing '") + k + "'");
    const std::string name = r.string(n["name"], Reader::join(key, "name"));
    const std::string bkey = "bodies." + name;
    const std::string frame = r.string(n["frame"], Reader::join(bkey, "frame"));
    if (!builder.has_frame(frame)) r.fail(n["frame"], Reader::join(bkey, "frame"), "unknown frame '" + frame + "'");
    const Isometry X = n["origin"] ? r.origin(n["origin"], Reader::join(bkey, "origin")) : Isometry::Identity();

    int shapes = 0;
    for (const char* k : {"box", "sphere", "cylinder", "mesh", "points"}) shapes += n[k] ? 1 : 0;
    if (shapes != 1) r.fail(n, bkey, "give exactly one of box, sphere, cylinder, mesh, points");
    if (n["radius"] && !n["points"]) r.fail(n["radius"], Reader::join(bkey, "radius"), "'radius' goes with 'points'; use 'padding' to inflate a shape");

    Ssch shape;
    try {
      if (n["box"]) {
        const Vec3 size = r.vec3(n["box"], Reader::join(bkey, "box"));
        if ((size.array() < 0.0).any()) r.fail(n["box"], Reader::join(bkey, "box"), "sizes must be >= 0");
        shape = box_ssch(size);
      } else if (n["sphere"]) {
        shape = sphere_ssch(r.non_negative(n["sphere"], Reader::join(bkey, "sphere")));
      } else if (const YAML::Node c = n["cylinder"]) {
        const std::string ckey = Reader::join(bkey, "cylinder");
        r.map(c, ckey, {"radius", "length"});
        if (!c["radius"] || !c["length"]) r.fail(c, ckey, "needs radius and length");
        shape = cylinder_ssch(r.non_negative(c["radius"], Reader::join(ckey, "radius")),
                              r.non_negative(c["length"], Reader::join(ckey, "length")), s.urdf.cylinder);
      } else if (const YAML::Node m = n["mesh"]) {
        const std::string mkey = Reader::join(bkey, "mesh");
        std::string file;
        Vec3 scale = Vec3::Ones();
        if (m.IsScalar()) {
          file = r.path(m, mkey);
        } else {
          r.map(m, mkey, {"file", "scale"});
          if (!m["file"]) r.fail(m, mkey, "missing 'file'");
          file = r.path(m["file"], Reader::join(mkey, "file"));
          if (m["scale"]) scale = r.vec3(m["scale"], Reader::join(mkey, "scale"));
        }
        shape = mesh_ssch(file, scale);
      } else {
        shape = points_ssch(r, n["points"], Reader::join(bkey, "points"));
        if (n["radius"]) shape.radius = r.non_negative(n["radius"], Reader::join(bkey, "radius"));
      }
    } catch (const Error& e) {
      r.rethrow_at(e, n, bkey);
    }
    if (n["padding"]) shape.radius += r.non_negative(n["padding"], Reader::join(bkey, "padding"));
    try {
      builder.add_body(name, frame, transformed(X, shape));
    } catch (const Error& e) {
      r.fail(n, bkey, e.what());
    }
  }
}

}  // namespace

ModelFile read_model_file(const std::string& path, const ModelFileOverrides& overrides) {
  std::error_code ec;
  require(fs::is_regular_file(path, ec), ErrorContext::of_file(path), "model file not found");
  YAML::Node loaded;
  try {
    loaded = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorContext::of_file(path), std::string("malformed YAML: ") + e.what());
  }
  const YAML::Node root = loaded;  // const: lookups never insert keys
  const Reader r(path);
  if (!root.IsMap()) throw Error(ErrorContext::of_file(path), "expected a YAML mapping at the top level");

  try {
    r.map(root, "",
          {"version", "name", "urdf", "srdf", "root", "mount", "operations", "planar", "floating", "cylinder",
           "package_paths", "joints", "inputs", "bodies", "shapes", "safety_distance", "braking", "pairs", "home"});
    if (root["version"] && r.integer(root["version"], "version") != 1)
      r.fail(root["version"], "version", "unsupported version (this reader knows version 1)");
    Settings settings = read_settings(r, root);
    if (overrides.hold_planar_fixed) settings.urdf.planar.hold_fixed = true;

    UrdfImportOptions urdf_options = settings.urdf;
    for (const auto& [name, dir] : overrides.package_paths) urdf_options.package_paths[name] = dir;
    urdf_options.adjust_braking = [&](const std::string& input, JointKind kind, JointBraking& b) {
      if (settings.input_braking.IsMap() && settings.input_braking[input])
        apply_joint_braking(r, settings.input_braking[input], "braking.inputs." + input, b);
      (void)kind;
    };
    urdf_options.adjust_vehicle_braking = [&](const std::string& input, VehicleBraking& b) {
      if (settings.input_braking.IsMap() && settings.input_braking[input])
        apply_vehicle_braking(r, settings.input_braking[input], "braking.inputs." + input, b);
    };

    std::optional<ModelBuilder> builder;
    const std::string name_given = root["name"] ? r.string(root["name"], "name") : "";
    FileJoints file_joints;
    if (root["urdf"]) {
      const std::string urdf = r.path(root["urdf"], "urdf");
      const UrdfInfo info = read_urdf_info(urdf);
      const std::string name = name_given.empty() ? info.robot_name : name_given;
      if (const YAML::Node mount = root["mount"]) {
        // The URDF hangs below a new root, on one joint of the file's kinds.
        r.map(mount, "mount", {"root", "joint"});
        if (!mount["root"] || !mount["joint"]) r.fail(mount, "mount", "needs 'root' and 'joint'");
        if (root["root"]) r.fail(root["root"], "root", "with 'mount', the root is mount.root");
        builder.emplace(r.string(mount["root"], "mount.root"), name);
        YAML::Node joint = YAML::Clone(mount["joint"]);
        if (!joint.IsMap()) r.fail(mount["joint"], "mount.joint", "expected a joint mapping");
        if (joint["parent"] || joint["child"])
          r.fail(mount["joint"], "mount.joint", "parent and child are implied (mount.root and the URDF root link)");
        joint["parent"] = mount["root"];
        joint["child"] = info.root_link;
        add_file_joint(r, joint, "mount.joint", settings, *builder, file_joints);
      } else {
        if (root["root"]) r.fail(root["root"], "root", "the root is the URDF's root link; use 'mount' to add one below it");
        builder.emplace(info.root_link, name);
      }
      append_urdf(*builder, urdf, urdf_options);
    } else {
      if (!root["root"])
        throw Error(ErrorContext::of_file(path), "needs 'urdf' or 'root' (the root frame of a tree defined here)");
      if (root["mount"]) r.fail(root["mount"], "mount", "'mount' needs 'urdf'");
      const std::string name = name_given.empty() ? fs::path(path).stem().string() : name_given;
      builder.emplace(r.string(root["root"], "root"), name);
    }

    if (root["joints"]) add_file_joints(r, root["joints"], settings, *builder, file_joints);
    add_file_inputs(r, root, settings, *builder, file_joints);
    if (root["bodies"]) add_file_bodies(r, root["bodies"], settings, *builder);
    if (const YAML::Node shapes = root["shapes"]) {
      // Replacement SSCHs for existing bodies, e.g. written by `kinsweep fit`.
      if (!shapes.IsMap()) r.fail(shapes, "shapes", "expected a mapping body -> {points, radius}");
      for (const auto& entry : shapes) {
        const std::string body = r.string(entry.first, "shapes");
        const std::string skey = "shapes." + body;
        r.map(entry.second, skey, {"points", "radius"});
        if (builder->peek().find_body(body) < 0) r.fail(entry.first, skey, "unknown body '" + body + "'");
        if (!entry.second["points"]) r.fail(entry.second, skey, "missing 'points'");
        Ssch shape = points_ssch(r, entry.second["points"], Reader::join(skey, "points"));
        shape.radius = entry.second["radius"] ? r.non_negative(entry.second["radius"], Reader::join(skey, "radius")) : 0.0;
        try {
          builder->set_body_shape(body, std::move(shape));
        } catch (const Error& e) {
          r.fail(entry.second, skey, e.what());
        }
      }
    }
    if (root["safety_distance"])
      builder->set_safety_distance(r.non_negative(root["safety_distance"], "safety_distance"));

    // Every name the file refers to must exist in the finished tree.
    const Model& m = builder->peek();
    if (root["operations"] && root["operations"]["joints"])
      for (const auto& kv : root["operations"]["joints"]) {
        const std::string name = kv.first.as<std::string>();
        if (m.find_joint(name) < 0) r.fail(kv.first, "operations.joints." + name, "unknown joint '" + name + "'");
      }
    if (settings.input_braking.IsMap())
      for (const auto& kv : settings.input_braking) {
        const std::string name = kv.first.as<std::string>();
        if (m.find_input(name) < 0) r.fail(kv.first, "braking.inputs." + name, "unknown input '" + name + "'");
      }

    // A named posture the viewers open at (1-DOF inputs; the rest at zero).
    std::map<std::string, double> home;
    if (const YAML::Node h = root["home"]) {
      if (!h.IsMap()) r.fail(h, "home", "expected a mapping joint -> position");
      for (const auto& kv : h) {
        const std::string name = r.string(kv.first, "home");
        const std::string key = "home." + name;
        const auto i = m.find_input(name);
        if (i < 0) r.fail(kv.first, key, "unknown joint '" + name + "'");
        if (m.input(i).kind != InputKind::OneDof)
          r.fail(kv.first, key, "'" + name + "' is not a one-degree-of-freedom joint");
        home[name] = r.number(kv.second, key);
      }
    }

    PairFilter filter;
    std::vector<std::string> warnings;
    if (const YAML::Node srdf = root["srdf"]) {
      for (const std::string& file : r.paths(srdf, "srdf")) {
        const SrdfDisabledCollisions d = read_srdf_disabled_collisions(file, m);
        d.add_to(filter);
        warnings.insert(warnings.end(), d.warnings.begin(), d.warnings.end());
      }
    }
    if (const YAML::Node pairs = root["pairs"]) {
      r.map(pairs, "pairs", {"skip_adjacent", "disable", "allow"});
      if (pairs["skip_adjacent"]) filter.skip_adjacent = r.boolean(pairs["skip_adjacent"], "pairs.skip_adjacent");
      for (const char* list : {"disable", "allow"}) {
        if (!pairs[list]) continue;
        const std::string key = std::string("pairs.") + list;
        const auto names = r.name_pairs(pairs[list], key);
        for (std::size_t i = 0; i < names.size(); ++i)
          for (const std::string* nm : {&names[i].first, &names[i].second})
            if (m.find_frame(*nm) < 0 && m.find_body(*nm) < 0)
              r.fail(pairs[list][i], key, "'" + *nm + "' is neither a body nor a frame");
        auto& target = std::string(list) == "disable" ? filter.disabled : filter.allowed;
        target.insert(target.end(), names.begin(), names.end());
      }
    }
    return ModelFile{std::move(*builder), std::move(filter), std::move(warnings), std::move(home)};
  } catch (const Error& e) {
    throw e.in_file(path);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorContext::of_file(path), e.what());
  }
}

Model load_model_file(const std::string& path, std::vector<std::string>* warnings) {
  ModelFile file = read_model_file(path);
  for (const std::string& w : file.warnings) {
    if (warnings) {
      warnings->push_back(w);
    } else {
      std::cerr << "kinsweep: warning: " << w << '\n';
    }
  }
  file.builder.set_pair_filter(std::move(file.pairs));
  return file.builder.build();
}

}  // namespace kinsweep
