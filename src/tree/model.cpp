#include "kinsweep/tree/model.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "kinsweep/core/error.hpp"

namespace kinsweep {

namespace {
template <class Index>
Index lookup(const std::unordered_map<std::string, Index>& index, const std::string& name) {
  const auto it = index.find(name);
  return it == index.end() ? Index() : it->second;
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

std::span<const FrameIndex> Model::body_path(BodyIndex body) const {
  const auto begin = static_cast<std::size_t>(path_offset_[body.index()]);
  const auto end = static_cast<std::size_t>(path_offset_[body.index() + 1]);
  return std::span<const FrameIndex>(path_frames_).subspan(begin, end - begin);
}

int Model::path_level(BodyIndex body, FrameIndex frame) const {
  const auto path = body_path(body);
  return static_cast<int>(std::find(path.begin(), path.end(), frame) - path.begin());
}

bool Model::moves_in_root(BodyIndex body) const {
  for (const FrameIndex f : body_path(body)) {
    const JointIndex j = joint_below(f);
    if (j.is_valid() && joint(j).kind != JointKind::Fixed) return true;
  }
  return false;
}

bool Model::fixed_up_to(FrameIndex frame, FrameIndex ancestor) const {
  for (FrameIndex f = frame; f != ancestor; f = this->frame(f).parent)
    if (joint(joint_below(f)).kind != JointKind::Fixed) return false;
  return true;
}

FrameIndex Model::find_frame(const std::string& name) const { return lookup(frame_index_, name); }
JointIndex Model::find_joint(const std::string& name) const { return lookup(joint_index_, name); }
InputIndex Model::find_input(const std::string& name) const { return lookup(input_index_, name); }
BodyIndex Model::find_body(const std::string& name) const { return lookup(body_index_, name); }

FrameIndex Model::common_frame(FrameIndex a, FrameIndex b) const {
  while (frame(a).depth > frame(b).depth) a = frame(a).parent;
  while (frame(b).depth > frame(a).depth) b = frame(b).parent;
  while (a != b) {
    a = frame(a).parent;
    b = frame(b).parent;
  }
  return a;
}

FrameIndex Model::parent_link(FrameIndex f) const {
  FrameIndex p = frame(f).parent;
  while (p.is_valid() && !frame(p).is_link) p = frame(p).parent;
  return p;
}

ModelBuilder::ModelBuilder(std::string root_frame, std::string model_name) {
  require(!root_frame.empty(), "model: the root frame needs a name");
  model_.name_ = std::move(model_name);
  model_.frames_.push_back(Frame{root_frame, FrameIndex(), JointIndex(), 0, true});
  model_.frame_index_[root_frame] = FrameIndex(0);
}

bool ModelBuilder::has_frame(const std::string& name) const { return model_.find_frame(name) >= 0; }

JointIndex ModelBuilder::add_joint(const JointSpec& spec) {
  const ErrorContext where = ErrorContext::of_joint(spec.name);
  require(!spec.name.empty(), "joint: empty name (child frame '" + spec.child + "')");
  require(model_.find_joint(spec.name) < 0, where, "duplicate joint name");
  const FrameIndex parent = model_.find_frame(spec.parent);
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
  const JointIndex joint_index(static_cast<int>(model_.joints_.size()));
  const FrameIndex child(static_cast<int>(model_.frames_.size()));
  j.child_frame = child;
  model_.frames_.push_back(Frame{spec.child, parent, joint_index, model_.frame(parent).depth + 1, spec.child_is_link});
  model_.frame_index_[spec.child] = child;
  model_.joint_index_[spec.name] = joint_index;
  model_.joints_.push_back(std::move(j));
  return joint_index;
}

InputIndex ModelBuilder::add_input(const std::string& name, InputKind kind, const std::vector<Drive>& drives,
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
  nonneg(vehicle_braking.latency_linear_acceleration, "latency_linear_acceleration");
  nonneg(vehicle_braking.latency_angular_acceleration, "latency_angular_acceleration");
  nonneg(vehicle_braking.slip_speed, "slip_speed");
  if (limits)
    require(std::isfinite(limits->lo) && std::isfinite(limits->hi) && limits->lo <= limits->hi, where + ": invalid limits");
  Input in;
  in.name = name;
  in.kind = kind;
  in.limits = limits;
  in.braking = braking;
  in.vehicle_braking = vehicle_braking;
  const InputIndex index(static_cast<int>(model_.inputs_.size()));
  for (const Drive& d : drives) {
    const JointIndex j = model_.find_joint(d.joint);
    require(j.is_valid(), where + ": unknown joint '" + d.joint + "'");
    Joint& joint = model_.joints_[j.index()];
    require(joint.kind != JointKind::Fixed, where + ": joint '" + d.joint + "' is fixed");
    require(!joint.input.is_valid(), where + ": joint '" + d.joint + "' is already driven by '" +
                                         (joint.input.is_valid() ? model_.input(joint.input).name : "") + "'");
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

BodyIndex ModelBuilder::add_body(const std::string& name, const std::string& frame, Ssch shape) {
  const std::string where = "body '" + name + "'";
  require(!name.empty(), "body: empty name on frame '" + frame + "'");
  require(model_.find_body(name) < 0, where + ": duplicate body name");
  const FrameIndex f = model_.find_frame(frame);
  require(f.is_valid(), where + ": unknown frame '" + frame + "'");
  require(!shape.points.empty(), where + ": SSCH has no points");
  require(std::isfinite(shape.radius) && shape.radius >= 0, where + ": radius must be finite and >= 0");
  for (const Vec3& p : shape.points) require(p.allFinite(), where + ": non-finite point");
  const BodyIndex index(static_cast<int>(model_.bodies_.size()));
  model_.bodies_.push_back(Body{name, f, std::move(shape)});
  model_.body_index_[name] = index;
  return index;
}

void ModelBuilder::set_body_shape(const std::string& name, Ssch shape) {
  const BodyIndex b = model_.find_body(name);
  require(b.is_valid(), "set_body_shape: unknown body '" + name + "'");
  require(!shape.points.empty(), "body '" + name + "': SSCH has no points");
  model_.bodies_[b.index()].shape = std::move(shape);
}

void ModelBuilder::set_safety_distance(double d) {
  require(std::isfinite(d) && d >= 0, "safety_distance must be finite and >= 0");
  model_.safety_distance_ = d;
}

void ModelBuilder::set_pair_filter(PairFilter filter) { filter_ = std::move(filter); }

void ModelBuilder::set_operation(const std::string& joint, JointOperationPtr op) {
  const JointIndex j = model_.find_joint(joint);
  require(j.is_valid(), "set_operation: unknown joint '" + joint + "'");
  require(op != nullptr, "set_operation: null operation for joint '" + joint + "'");
  Joint& target = model_.joints_[j.index()];
  require(target.kind != JointKind::Fixed, "set_operation: joint '" + joint + "' is fixed");
  require_matching_kind(ErrorContext::of_joint(joint), target.kind, *op);
  target.op = std::move(op);
}

Model ModelBuilder::build() {
  Model& m = model_;
  for (const Joint& j : m.joints_)
    require(j.kind == JointKind::Fixed || j.input.is_valid(), ErrorContext::of_joint(j.name), "no input drives it");

  // Body paths: own frame down to the root.
  m.path_frames_.clear();
  m.path_offset_.assign(1, 0);
  for (const Body& b : m.bodies_) {
    for (FrameIndex f = b.frame; f.is_valid(); f = m.frame(f).parent) m.path_frames_.push_back(f);
    m.path_offset_.push_back(static_cast<int>(m.path_frames_.size()));
  }

  // Resolve pair-filter names to frames or bodies.
  auto matches = [&](const std::string& name, BodyIndex body) {
    return m.body(body).name == name || m.frame(m.body(body).frame).name == name;
  };
  auto check_name = [&](const std::string& name, const char* list) {
    require(m.find_body(name).is_valid() || m.find_frame(name).is_valid(),
            std::string(list) + ": '" + name + "' is neither a body nor a frame");
  };
  for (const auto& [a, b] : filter_.allowed) check_name(a, "allowed pair"), check_name(b, "allowed pair");
  // A link's own collision bodies: "<link>" and "<link>#k" (urdf_import's names).
  auto own = [&](const std::string& link, BodyIndex body) {
    const std::string& name = m.body(body).name;
    return name == link || (name.size() > link.size() && name.compare(0, link.size(), link) == 0 && name[link.size()] == '#');
  };
  auto listed_with = [&](const std::vector<std::pair<std::string, std::string>>& list, BodyIndex i, BodyIndex k, const auto& match) {
    for (const auto& [a, b] : list)
      if ((match(a, i) && match(b, k)) || (match(a, k) && match(b, i))) return true;
    return false;
  };
  auto listed = [&](const std::vector<std::pair<std::string, std::string>>& list, BodyIndex i, BodyIndex k) {
    return listed_with(list, i, k, matches);
  };

  m.pairs_.clear();
  m.rigid_pairs_.clear();
  const int n = static_cast<int>(m.bodies_.size());
  for (BodyIndex i(0); i < n; ++i) {
    for (BodyIndex k(i + 1); k < n; ++k) {
      const FrameIndex fa = m.body(i).frame, fb = m.body(k).frame;
      bool check = fa != fb;
      if (check && filter_.skip_adjacent && (m.parent_link(fa) == fb || m.parent_link(fb) == fa)) check = false;
      if (check && (listed(filter_.disabled, i, k) || listed_with(filter_.disabled_links, i, k, own))) check = false;
      const FrameIndex common = m.common_frame(fa, fb);
      if (check && filter_.skip_rigid && m.fixed_up_to(fa, common) && m.fixed_up_to(fb, common)) {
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
