#include "kinsweep/tree/model.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "kinsweep/core/error.hpp"

namespace kinsweep {

namespace {
int lookup(const std::unordered_map<std::string, int>& index, const std::string& name) {
  const auto it = index.find(name);
  return it == index.end() ? -1 : it->second;
}
// An operation reads the motion fields of one joint kind; on a joint of another kind it
// would read fields that are never set (Circ2 on a location joint sees q = [0, 0] and
// returns the point unmoved), so the swept volume would miss the motion.
void require_matching_kind(const ErrorContext& where, JointKind joint_kind, const JointOperation& op) {
  require(op.motion_kind() == joint_kind, where,
          "operation '" + op.name() + "' sweeps " + to_string(op.motion_kind()) + " motion, but the joint is " +
              to_string(joint_kind));
}
}  // namespace

std::span<const int> Model::body_path(int body) const {
  const auto begin = static_cast<std::size_t>(path_offset_[body]);
  const auto end = static_cast<std::size_t>(path_offset_[body + 1]);
  return std::span<const int>(path_frames_).subspan(begin, end - begin);
}

int Model::find_frame(const std::string& name) const { return lookup(frame_index_, name); }
int Model::find_joint(const std::string& name) const { return lookup(joint_index_, name); }
int Model::find_input(const std::string& name) const { return lookup(input_index_, name); }
int Model::find_body(const std::string& name) const { return lookup(body_index_, name); }

int Model::common_frame(int a, int b) const {
  while (frames_[a].depth > frames_[b].depth) a = frames_[a].parent;
  while (frames_[b].depth > frames_[a].depth) b = frames_[b].parent;
  while (a != b) {
    a = frames_[a].parent;
    b = frames_[b].parent;
  }
  return a;
}

int Model::parent_link(int frame) const {
  int f = frames_[frame].parent;
  while (f >= 0 && !frames_[f].is_link) f = frames_[f].parent;
  return f;
}

ModelBuilder::ModelBuilder(std::string root_frame, std::string model_name) {
  require(!root_frame.empty(), "model: the root frame needs a name");
  model_.name_ = std::move(model_name);
  model_.frames_.push_back(Frame{root_frame, -1, -1, 0, true});
  model_.frame_index_[root_frame] = 0;
}

bool ModelBuilder::has_frame(const std::string& name) const { return model_.find_frame(name) >= 0; }

int ModelBuilder::add_joint(const JointSpec& spec) {
  const ErrorContext where = ErrorContext::of_joint(spec.name);
  require(!spec.name.empty(), "joint: empty name (child frame '" + spec.child + "')");
  require(model_.find_joint(spec.name) < 0, where, "duplicate joint name");
  const int parent = model_.find_frame(spec.parent);
  // Frames come only from joints on frames that exist, so every frame reaches the root.
  require(parent >= 0, where, "unknown parent frame '" + spec.parent + "'");
  require(!spec.child.empty(), where, "empty child frame name");
  require(model_.find_frame(spec.child) < 0, where, "child frame '" + spec.child + "' already exists");
  require(spec.X_parent_joint.matrix().allFinite(), where, "non-finite origin");
  require(spec.kind == JointKind::Fixed || spec.op != nullptr, where, "a moving joint needs an operation");
  if (spec.kind != JointKind::Fixed) require_matching_kind(where, spec.kind, *spec.op);
  if (spec.kind == JointKind::Revolute || spec.kind == JointKind::Prismatic) {
    require(spec.axis.allFinite() && std::abs(spec.axis.norm() - 1.0) < 1e-9, where, "axis must be a unit vector");
  }
  if (spec.limits) {
    require(std::isfinite(spec.limits->lo) && std::isfinite(spec.limits->hi) && spec.limits->lo <= spec.limits->hi,
            where, "invalid limits");
  }
  Joint j;
  j.name = spec.name;
  j.kind = spec.kind;
  j.parent_frame = parent;
  j.X_parent_joint = spec.X_parent_joint;
  j.axis = spec.axis;
  j.limits = spec.limits;
  j.op = spec.kind == JointKind::Fixed ? nullptr : spec.op;
  const int joint_index = static_cast<int>(model_.joints_.size());
  const int child = static_cast<int>(model_.frames_.size());
  j.child_frame = child;
  model_.frames_.push_back(Frame{spec.child, parent, joint_index, model_.frames_[parent].depth + 1, spec.child_is_link});
  model_.frame_index_[spec.child] = child;
  model_.joint_index_[spec.name] = joint_index;
  model_.joints_.push_back(std::move(j));
  return joint_index;
}

int ModelBuilder::add_input(const std::string& name, InputKind kind, const std::vector<Drive>& drives,
                            std::optional<Interval> limits, JointBraking braking, VehicleBraking vehicle_braking) {
  const std::string where = "input '" + name + "'";
  require(!name.empty(), "input: empty name");
  require(model_.find_input(name) < 0, where + ": duplicate input name");
  require(!drives.empty(), where + ": drives no joint");
  const auto nonneg = [&](double x, const char* key) {
    require(std::isfinite(x) && x >= 0, where + ": braking " + key + " must be finite and >= 0");
  };
  const auto positive = [&](double x, const char* key) {
    require(std::isfinite(x) && x > 0, where + ": braking " + key + " must be finite and > 0");
  };
  nonneg(braking.latency, "latency");
  positive(braking.deceleration, "deceleration");
  require(std::isfinite(braking.safety_factor) && braking.safety_factor >= 1, where + ": braking safety_factor must be >= 1");
  nonneg(braking.position_uncertainty, "position_uncertainty");
  nonneg(braking.velocity_uncertainty, "velocity_uncertainty");
  nonneg(braking.latency_acceleration, "latency_acceleration");
  nonneg(vehicle_braking.latency, "latency");
  positive(vehicle_braking.linear_deceleration, "linear_deceleration");
  positive(vehicle_braking.angular_deceleration, "angular_deceleration");
  require(std::isfinite(vehicle_braking.safety_factor) && vehicle_braking.safety_factor >= 1,
          where + ": vehicle braking safety_factor must be >= 1");
  nonneg(vehicle_braking.linear_velocity_uncertainty, "linear_velocity_uncertainty");
  nonneg(vehicle_braking.angular_velocity_uncertainty, "angular_velocity_uncertainty");
  if (limits)
    require(std::isfinite(limits->lo) && std::isfinite(limits->hi) && limits->lo <= limits->hi, where + ": invalid limits");
  Input in;
  in.name = name;
  in.kind = kind;
  in.limits = limits;
  in.braking = braking;
  in.vehicle_braking = vehicle_braking;
  const int index = static_cast<int>(model_.inputs_.size());
  for (const Drive& d : drives) {
    const int j = model_.find_joint(d.joint);
    require(j >= 0, where + ": unknown joint '" + d.joint + "'");
    Joint& joint = model_.joints_[j];
    require(joint.kind != JointKind::Fixed, where + ": joint '" + d.joint + "' is fixed");
    require(joint.input < 0, where + ": joint '" + d.joint + "' is already driven by '" +
                                 (joint.input >= 0 ? model_.inputs_[joint.input].name : "") + "'");
    require(std::isfinite(d.multiplier) && std::isfinite(d.offset), where + ": non-finite mimic multiplier/offset");
    joint.input = index;
    joint.multiplier = d.multiplier;
    joint.offset = d.offset;
    in.joints.push_back(j);
  }
  model_.input_index_[name] = index;
  model_.inputs_.push_back(std::move(in));
  return index;
}

int ModelBuilder::add_body(const std::string& name, const std::string& frame, Ssch shape) {
  const std::string where = "body '" + name + "'";
  require(!name.empty(), "body: empty name on frame '" + frame + "'");
  require(model_.find_body(name) < 0, where + ": duplicate body name");
  const int f = model_.find_frame(frame);
  require(f >= 0, where + ": unknown frame '" + frame + "'");
  require(!shape.points.empty(), where + ": SSCH has no points");
  require(std::isfinite(shape.radius) && shape.radius >= 0, where + ": radius must be finite and >= 0");
  for (const Vec3& p : shape.points) require(p.allFinite(), where + ": non-finite point");
  const int index = static_cast<int>(model_.bodies_.size());
  model_.bodies_.push_back(Body{name, f, std::move(shape)});
  model_.body_index_[name] = index;
  return index;
}

void ModelBuilder::set_body_shape(const std::string& name, Ssch shape) {
  const int b = model_.find_body(name);
  require(b >= 0, "set_body_shape: unknown body '" + name + "'");
  require(!shape.points.empty(), "body '" + name + "': SSCH has no points");
  model_.bodies_[b].shape = std::move(shape);
}

void ModelBuilder::set_safety_distance(double d) {
  require(std::isfinite(d) && d >= 0, "safety_distance must be finite and >= 0");
  model_.safety_distance_ = d;
}

void ModelBuilder::set_pair_filter(PairFilter filter) { filter_ = std::move(filter); }

void ModelBuilder::set_operation(const std::string& joint, JointOperationPtr op) {
  const int j = model_.find_joint(joint);
  require(j >= 0, "set_operation: unknown joint '" + joint + "'");
  require(op != nullptr, "set_operation: null operation for joint '" + joint + "'");
  require(model_.joints_[j].kind != JointKind::Fixed, "set_operation: joint '" + joint + "' is fixed");
  require_matching_kind(ErrorContext::of_joint(joint), model_.joints_[j].kind, *op);
  model_.joints_[j].op = std::move(op);
}

Model ModelBuilder::build() {
  Model& m = model_;
  for (const Joint& j : m.joints_)
    require(j.kind == JointKind::Fixed || j.input >= 0, ErrorContext::of_joint(j.name), "no input drives it");

  // Body paths: own frame down to the root.
  m.path_frames_.clear();
  m.path_offset_.assign(1, 0);
  for (const Body& b : m.bodies_) {
    for (int f = b.frame; f >= 0; f = m.frames_[f].parent) m.path_frames_.push_back(f);
    m.path_offset_.push_back(static_cast<int>(m.path_frames_.size()));
  }

  // Resolve pair-filter names to frames or bodies.
  auto matches = [&](const std::string& name, int body) {
    return m.bodies_[body].name == name || m.frames_[m.bodies_[body].frame].name == name;
  };
  auto check_name = [&](const std::string& name, const char* list) {
    require(m.find_body(name) >= 0 || m.find_frame(name) >= 0,
            std::string(list) + ": '" + name + "' is neither a body nor a frame");
  };
  for (const auto& [a, b] : filter_.allowed) check_name(a, "allowed pair"), check_name(b, "allowed pair");
  // A link's own collision bodies: "<link>" and "<link>#k" (urdf_import's names).
  auto own = [&](const std::string& link, int body) {
    const std::string& name = m.bodies_[body].name;
    return name == link || (name.size() > link.size() && name.compare(0, link.size(), link) == 0 && name[link.size()] == '#');
  };
  auto listed_with = [&](const std::vector<std::pair<std::string, std::string>>& list, int i, int k, const auto& match) {
    for (const auto& [a, b] : list)
      if ((match(a, i) && match(b, k)) || (match(a, k) && match(b, i))) return true;
    return false;
  };
  auto listed = [&](const std::vector<std::pair<std::string, std::string>>& list, int i, int k) {
    return listed_with(list, i, k, matches);
  };

  // Whether a frame reaches `ancestor` through fixed joints only.
  const auto fixed_up_to = [&](int frame, int ancestor) {
    for (int f = frame; f != ancestor; f = m.frames_[f].parent)
      if (m.joints_[m.frames_[f].parent_joint].kind != JointKind::Fixed) return false;
    return true;
  };
  m.pairs_.clear();
  m.rigid_pairs_.clear();
  const int n = static_cast<int>(m.bodies_.size());
  for (int i = 0; i < n; ++i) {
    for (int k = i + 1; k < n; ++k) {
      const int fa = m.bodies_[i].frame, fb = m.bodies_[k].frame;
      bool check = fa != fb;
      if (check && filter_.skip_adjacent && (m.parent_link(fa) == fb || m.parent_link(fb) == fa)) check = false;
      if (check && (listed(filter_.disabled, i, k) || listed_with(filter_.disabled_links, i, k, own))) check = false;
      const int common = m.common_frame(fa, fb);
      if (check && filter_.skip_rigid && fixed_up_to(fa, common) && fixed_up_to(fb, common)) {
        m.rigid_pairs_.push_back(BodyPair{i, k, common});
        check = false;
      }
      if (listed(filter_.allowed, i, k)) check = true;
      if (check) m.pairs_.push_back(BodyPair{i, k, common});
    }
  }
  return std::move(model_);
}

}  // namespace kinsweep
