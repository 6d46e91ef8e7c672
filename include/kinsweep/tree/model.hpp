// The immutable kinematic tree: frames, abstract joints, bodies and the checked pairs.
// Built once by ModelBuilder; the real-time cycle only reads it.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "kinsweep/core/index.hpp"
#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/joints/joint_kind.hpp"
#include "kinsweep/joints/joint_operation.hpp"
#include "kinsweep/joints/braking.hpp"

namespace kinsweep {

/// A frame C_k of the tree. Frame 0 is the root.
struct Frame {
  std::string name;
  FrameIndex parent;        ///< parent frame, invalid (-1) for the root
  JointIndex parent_joint;  ///< joint whose child this frame is, invalid for the root
  int depth = 0;          ///< 0 for the root
  /// False for the intermediate frames of an expanded planar or floating joint;
  /// link adjacency (pair filtering) looks through them.
  bool is_link = true;
};

/// An abstract joint J_i between parent frame C_j and child frame C_i (eq. (4)):
///   T_{j<-i}(q) = X_parent_joint · X(a, q).
struct Joint {
  std::string name;
  JointKind kind = JointKind::Fixed;
  FrameIndex parent_frame;
  FrameIndex child_frame;
  Isometry X_parent_joint = Isometry::Identity();  ///< T_{j<-i*}
  Vec3 axis = Vec3::UnitZ();  ///< unit axis in the joint frame (revolute, prismatic)
  std::optional<Interval> limits;  ///< joint-coordinate limits (1-DOF joints)
  JointOperationPtr op;            ///< null for fixed joints
  /// The model input that drives this joint, invalid (-1) for fixed joints. A 1-DOF joint's
  /// coordinate is multiplier·x + offset of the input's coordinate x (mimic joints).
  InputIndex input;
  double multiplier = 1.0;
  double offset = 0.0;
};

/// A user-facing joint: what STATE.json names. A planar URDF joint is one input that
/// drives three abstract joints (location, orientation, vehicle; Fig. 4).
enum class InputKind { OneDof, Planar, Floating };

struct Input {
  std::string name;
  InputKind kind = InputKind::OneDof;
  std::vector<JointIndex> joints;   ///< abstract joints it drives
  std::optional<Interval> limits;   ///< 1-DOF coordinate limits
  JointBraking braking;             ///< 1-DOF braking model
  VehicleBraking vehicle_braking;   ///< planar braking model
};

/// A collision body: one SSCH rigidly attached to a frame.
struct Body {
  std::string name;   ///< "<link>" or "<link>#<k>"
  FrameIndex frame;   ///< the frame it is attached to (its link)
  Ssch shape;         ///< V_i^i, in that frame
};

/// A checked pair, compared in the lowest common frame of the two bodies' links.
struct BodyPair {
  BodyIndex a;
  BodyIndex b;
  FrameIndex frame;
};

class ModelBuilder;

class Model {
 public:
  const std::string& name() const { return name_; }
  std::span<const Frame> frames() const { return frames_; }
  std::span<const Joint> joints() const { return joints_; }
  std::span<const Input> inputs() const { return inputs_; }
  std::span<const Body> bodies() const { return bodies_; }
  std::span<const BodyPair> pairs() const { return pairs_; }
  /// Pairs left out because no moving joint lies between their bodies (both reach their
  /// common frame through fixed joints only): their distance never changes, so braking
  /// cannot change it either (PairFilter::skip_rigid). Loaders warn when one overlaps.
  std::span<const BodyPair> rigid_pairs() const { return rigid_pairs_; }
  double safety_distance() const { return safety_distance_; }

  /// One element by its typed index (valid, in range).
  const Frame& frame(FrameIndex f) const { return frames_[f.index()]; }
  const Joint& joint(JointIndex j) const { return joints_[j.index()]; }
  const Input& input(InputIndex i) const { return inputs_[i.index()]; }
  const Body& body(BodyIndex b) const { return bodies_[b.index()]; }
  const BodyPair& pair(PairIndex p) const { return pairs_[p.index()]; }
  /// The joint whose child `f` is: invalid for the root.
  JointIndex joint_below(FrameIndex f) const { return frames_[f.index()].parent_joint; }

  /// Frames from the body's own frame down to the root (inclusive).
  std::span<const FrameIndex> body_path(BodyIndex body) const;
  /// The joint between levels `level` and `level + 1` of the body's path (the parent
  /// joint of the frame at `level`).
  JointIndex path_joint(BodyIndex body, int level) const { return joint_below(body_path(body)[static_cast<std::size_t>(level)]); }
  /// The level of `frame` in the body's path, or the path's size if it is not on it.
  int path_level(BodyIndex body, FrameIndex frame) const;
  /// Whether a moving joint lies on the body's path to the root: false for the
  /// environment (tables, walls), true for the robot's bodies.
  bool moves_in_root(BodyIndex body) const;
  /// Whether `frame` reaches its ancestor `ancestor` through fixed joints only.
  bool fixed_up_to(FrameIndex frame, FrameIndex ancestor) const;

  /// Index by name, or invalid (-1).
  FrameIndex find_frame(const std::string& name) const;
  JointIndex find_joint(const std::string& name) const;
  InputIndex find_input(const std::string& name) const;
  BodyIndex find_body(const std::string& name) const;

  /// Lowest common ancestor of two frames.
  FrameIndex common_frame(FrameIndex frame_a, FrameIndex frame_b) const;

  /// Nearest proper ancestor of `frame` that is a link (skips intermediate frames), invalid at the root.
  FrameIndex parent_link(FrameIndex frame) const;

 private:
  friend class ModelBuilder;
  std::string name_;
  std::vector<Frame> frames_;
  std::vector<Joint> joints_;
  std::vector<Input> inputs_;
  std::vector<Body> bodies_;
  std::vector<BodyPair> pairs_;
  std::vector<BodyPair> rigid_pairs_;
  std::vector<FrameIndex> path_frames_;  // concatenated body paths
  std::vector<int> path_offset_;    // body -> first index in path_frames_, size bodies+1
  double safety_distance_ = 0.0;
  std::unordered_map<std::string, FrameIndex> frame_index_;
  std::unordered_map<std::string, JointIndex> joint_index_;
  std::unordered_map<std::string, InputIndex> input_index_;
  std::unordered_map<std::string, BodyIndex> body_index_;
};

/// Which body pairs are checked. Names may be body names or link (frame) names.
struct PairFilter {
  bool skip_adjacent = true;  ///< skip parent-child link pairs (links joined by one joint)
  /// Skip pairs with no moving joint between them (Model::rigid_pairs): a welded
  /// gripper and its flange, two bodies of the room. They would stop the robot forever
  /// if they touch, and can never come closer if they do not.
  bool skip_rigid = true;
  /// Pairs never checked (user deny list): each name is a body, or a frame standing for
  /// every body on it.
  std::vector<std::pair<std::string, std::string>> disabled;
  /// Pairs of links never checked (SRDF disable_collisions): each name stands for the
  /// link's own collision bodies only ("<link>", "<link>#k" as the URDF import names
  /// them), never for bodies a model file hangs on that link's frame, such as a table on
  /// a robot's base link, which must still be checked.
  std::vector<std::pair<std::string, std::string>> disabled_links;
  /// Pairs always checked, even when adjacent or disabled (user allow list).
  std::vector<std::pair<std::string, std::string>> allowed;
};

/// Builds a Model. Frames are created by joints: add_joint(spec) creates spec's child
/// frame. Throws Error with the offending name on any inconsistency.
class ModelBuilder {
 public:
  explicit ModelBuilder(std::string root_frame, std::string model_name = "");

  struct JointSpec {
    std::string name;
    JointKind kind = JointKind::Fixed;
    std::string parent;   ///< existing frame
    std::string child;    ///< new frame
    Isometry X_parent_joint = Isometry::Identity();
    Vec3 axis = Vec3::UnitZ();
    std::optional<Interval> limits;
    JointOperationPtr op;  ///< required unless kind == Fixed
    bool child_is_link = true;  ///< false for intermediate frames (Frame::is_link)
  };
  /// Returns the joint index.
  JointIndex add_joint(const JointSpec& spec);

  /// Adds an input driving the given joints (by name). For 1-DOF inputs the first
  /// joint is the master; further joints are mimics with their multiplier/offset.
  struct Drive {
    std::string joint;
    double multiplier = 1.0;
    double offset = 0.0;
  };
  InputIndex add_input(const std::string& name, InputKind kind, const std::vector<Drive>& drives,
                std::optional<Interval> limits = std::nullopt, JointBraking braking = {},
                VehicleBraking vehicle_braking = {});

  BodyIndex add_body(const std::string& name, const std::string& frame, Ssch shape);

  /// Moves a body's SSCH (e.g. after fitting); points in the body's frame.
  void set_body_shape(const std::string& name, Ssch shape);
  void set_safety_distance(double d);
  void set_pair_filter(PairFilter filter);
  /// Replaces the operation of an existing joint (per-joint operation choice).
  void set_operation(const std::string& joint, JointOperationPtr op);

  bool has_frame(const std::string& name) const;
  /// Read access while building (loaders look names up).
  const Model& peek() const { return model_; }

  Model build();

 private:
  Model model_;
  PairFilter filter_;
};

}  // namespace kinsweep
