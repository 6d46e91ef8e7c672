#include "kinsweep/tree/workspace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinsweep/core/error.hpp"
#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

Workspace::Workspace(const Model& model, const WorkspaceOptions& options) {
  const std::size_t max_total_points = options.max_total_points;
  const std::size_t cap = options.max_points_per_volume;
  if (cap != 0 && cap < 4) throw Error("max_points_per_volume must be 0 (no cap) or at least 4");
  const auto kept = [&](std::size_t n) { return cap == 0 ? n : std::min(n, cap); };
  std::size_t largest = 0;
  const auto bodies = model.bodies();
  const auto frames = model.frames();
  const auto joints = model.joints();
  std::size_t total = 0;
  slot_begin_.assign(1, 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto path = model.body_path(static_cast<int>(b));
    std::size_t capacity = bodies[b].shape.points.size();  // level 0 may exceed the cap before reduction
    for (std::size_t level = 0; level < path.size(); ++level) {
      if (level > 0) {
        const Joint& j = joints[frames[path[level - 1]].parent_joint];
        const auto factor = static_cast<std::size_t>(j.op ? j.op->max_points() : 1);
        // Points multiply along the chain: refuse up front rather than explode.
        if (kept(capacity) > max_total_points / std::max<std::size_t>(factor, 1))
          throw Error("body '" + bodies[b].name + "': its swept volume in frame '" + frames[path[level]].name +
                      "' could need more than " + std::to_string(max_total_points) +
                      " points; use cheaper operations (circ1, trans1) or fewer points per body");
        capacity = kept(capacity) * factor;
      }
      largest = std::max(largest, capacity);
      slots_.push_back(Slot{total, capacity, 0, 0.0, {}});
      total += capacity;
      if (total > max_total_points)
        throw Error("model '" + model.name() + "': swept volumes need more than " + std::to_string(max_total_points) +
                    " points in total (at body '" + bodies[b].name + "')");
    }
    slot_begin_.push_back(static_cast<int>(slots_.size()));
  }
  pool_.assign(total, Vec3::Zero());
  reducer_ = PointReducer(cap, largest);
  // Level 0 is the static shape: constant, so stored (and reduced) once here.
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    Slot& s = slots_[static_cast<std::size_t>(slot_begin_[b])];
    const Ssch& shape = bodies[b].shape;
    std::copy(shape.points.begin(), shape.points.end(), pool_.begin() + static_cast<std::ptrdiff_t>(s.offset));
    double growth = 0.0;
    s.count = cap == 0 ? shape.points.size()
                       : reducer_.reduce(pool_.data() + s.offset, shape.points.size(), &growth);
    s.radius = shape.radius + growth;
    s.bounds = bounding_sphere(SschView{std::span<const Vec3>(pool_).subspan(s.offset, s.count), s.radius});
  }
  // Schedule: a frame at depth k (joints between it and the root) is crossed by its
  // parent joint only after every joint below it, so sort groups by depth, deepest first.
  std::vector<std::vector<Step>> by_joint(joints.size());
  std::vector<int> depth(joints.size(), 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto path = model.body_path(static_cast<int>(b));
    for (std::size_t level = 1; level < path.size(); ++level) {
      const int j = frames[path[level - 1]].parent_joint;
      by_joint[static_cast<std::size_t>(j)].push_back(Step{static_cast<int>(b), static_cast<int>(level)});
      depth[static_cast<std::size_t>(j)] = static_cast<int>(path.size() - level);
    }
  }
  std::vector<int> joint_order;
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (!by_joint[j].empty()) joint_order.push_back(static_cast<int>(j));
  std::stable_sort(joint_order.begin(), joint_order.end(), [&](int x, int y) { return depth[x] > depth[y]; });
  std::size_t largest_group = 0;
  for (const int j : joint_order) {
    const auto& steps = by_joint[static_cast<std::size_t>(j)];
    groups_.push_back(JointGroup{j, static_cast<int>(steps_.size()), static_cast<int>(steps_.size() + steps.size())});
    steps_.insert(steps_.end(), steps.begin(), steps.end());
    largest_group = std::max(largest_group, steps.size());
  }
  tasks_.assign(largest_group, SweepTask{});
  variant_tasks_.assign(largest_group, SweepTask{});
  task_steps_.assign(largest_group, 0);
  variant_steps_.assign(largest_group, 0);

  motions_.assign(joints.size(), JointMotion{});
  pairs_.assign(model.pairs().size(), PairResult{});
  pair_order_.assign(model.pairs().size(), 0);
  pair_lower_.assign(model.pairs().size(), 0.0);
  const auto pairs = model.pairs();
  for (const BodyPair& p : pairs) {
    const auto level_of = [&](int body) {
      const auto path = model.body_path(body);
      return static_cast<int>(std::find(path.begin(), path.end(), p.frame) - path.begin());
    };
    pair_level_a_.push_back(level_of(p.a));
    pair_level_b_.push_back(level_of(p.b));
  }
}

SschView Workspace::volume(int body, int level) const {
  const Slot& s = slots_[static_cast<std::size_t>(slot_begin_[body] + level)];
  return SschView{std::span<const Vec3>(pool_).subspan(s.offset, s.count), s.radius};
}

const BoundingSphere& Workspace::bounds(int body, int level) const {
  return slots_[static_cast<std::size_t>(slot_begin_[body] + level)].bounds;
}

BoundingSphere bounding_sphere(SschView v) {
  Vec3 lo = v.points[0], hi = v.points[0];
  for (const Vec3& p : v.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  BoundingSphere s;
  s.center = 0.5 * (lo + hi);
  double r2 = 0.0;
  for (const Vec3& p : v.points) r2 = std::max(r2, (p - s.center).squaredNorm());
  // Rounding of the centre and the norm: a relative margin keeps the sphere containing.
  s.radius = std::sqrt(r2) * (1.0 + 1e-12) + v.radius;
  return s;
}

int Workspace::levels(int body) const { return slot_begin_[body + 1] - slot_begin_[body]; }

}  // namespace kinsweep
