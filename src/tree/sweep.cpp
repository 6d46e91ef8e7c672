#include <algorithm>

#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/workspace.hpp"

namespace kinsweep {

// Eq. (7): V(r + max_k r_k; [T_{j<-i*} p_k^l]) contains T_{j<-i} V(r; [p_k]), applied
// joint by joint from the body's frame to the root (eq. (8)).
void sweep(const Model& model, Workspace& ws) {
  const auto bodies = model.bodies();
  const auto frames = model.frames();
  const auto joints = model.joints();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto path = model.body_path(static_cast<int>(b));
    // Level 0 (the static shape) was stored by the Workspace constructor.
    Workspace::Slot* slot = &ws.slots_[static_cast<std::size_t>(ws.slot_begin_[b])];

    for (std::size_t level = 1; level < path.size(); ++level) {
      const Workspace::Slot& from = slot[level - 1];
      Workspace::Slot& to = slot[level];
      const Vec3* in = ws.pool_.data() + from.offset;
      Vec3* dst = ws.pool_.data() + to.offset;
      const int j = frames[path[level - 1]].parent_joint;
      const Joint& joint = joints[j];
      const Isometry& X = joint.X_parent_joint;
      std::size_t count = 0;
      double extra = 0.0;
      if (!joint.op) {
        for (std::size_t k = 0; k < from.count; ++k) dst[k] = X * in[k];
        count = from.count;
      } else {
        const JointMotion& motion = ws.motions_[static_cast<std::size_t>(j)];
        // Over the cap, a non-multiplying variant (Circ1 for Circ2) costs less tightness
        // than dropping points afterwards.
        const JointOperation* op = joint.op.get();
        const std::size_t cap = ws.reducer_.cap();
        if (cap != 0 && from.count * static_cast<std::size_t>(op->max_points()) > cap)
          if (const JointOperation* one = op->one_point_variant()) op = one;
        const PointSweep ps = op->apply_all(motion, std::span<const Vec3>(in, from.count), dst);
        for (int l = 0; l < ps.count; ++l) dst[l] = X * dst[l];
        count = static_cast<std::size_t>(ps.count);
        extra = ps.radius;
      }
      double growth = 0.0;
      count = ws.reducer_.reduce(dst, count, &growth);
      to.count = count;
      to.radius = from.radius + extra + growth;
      to.bounds = bounding_sphere(SschView{std::span<const Vec3>(dst, count), to.radius});
    }
  }
}

}  // namespace kinsweep
