#include "kinsweep/tree/frame_volumes.hpp"

#include <algorithm>
#include <string>

#include "kinsweep/core/error.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

FrameVolumes::FrameVolumes(const Model& model, const Workspace& ws, std::span<const Entry> entries)
    : entries_(entries.begin(), entries.end()) {
  const std::size_t cap = ws.point_cap();
  const auto kept = [&](std::size_t n) { return cap == 0 ? n : std::min(n, cap); };
  const auto joints = model.joints();
  const auto frames = model.frames();
  std::size_t buffer = 1;
  for (const Entry& e : entries_) {
    require(e.body >= 0 && e.body < static_cast<int>(model.bodies().size()), "FrameVolumes: body index out of range");
    const auto path = model.body_path(e.body);
    require(e.level >= 0 && e.level < static_cast<int>(path.size()),
            "FrameVolumes: level " + std::to_string(e.level) + " is outside the path of body '" +
                model.bodies()[static_cast<std::size_t>(e.body)].name + "'");
    int from = e.level;
    while (!ws.has_volume(e.body, from)) --from;  // level 0 always is
    from_.push_back(from);
    // Points before reduction at each remaining joint: the full volume's and the ball's.
    std::size_t full = kept(ws.volume_capacity(e.body, from)), ball = 1;
    buffer = std::max(buffer, full);
    for (int l = from; l < e.level; ++l) {
      const Joint& j = joints[static_cast<std::size_t>(frames[static_cast<std::size_t>(path[static_cast<std::size_t>(l)])].parent_joint)];
      const auto factor = static_cast<std::size_t>(j.op ? j.op->max_points() : 1);
      buffer = std::max(buffer, full * factor);
      full = kept(full * factor);
      ball = kept(ball * factor);
    }
    const bool own = from != e.level;  // else ws's volume is used as it is
    coarse_offset_.push_back(coarse_points_.size());
    coarse_points_.resize(coarse_points_.size() + (own ? ball : 0));
    full_offset_.push_back(full_points_.size());
    full_points_.resize(full_points_.size() + (own ? full : 0));
    largest_ = std::max({largest_, full, ball});
  }
  coarse_count_.assign(entries_.size(), 0);
  coarse_radius_.assign(entries_.size(), 0.0);
  coarse_bounds_.assign(entries_.size(), BoundingSphere{});
  full_count_.assign(entries_.size(), 0);
  full_radius_.assign(entries_.size(), 0.0);
  full_ready_.assign(entries_.size(), 0);
  chain_ = ChainSweep(buffer, cap);
}

void FrameVolumes::update(const Model& model, const Workspace& ws, bool with_coarse) {
  std::fill(full_ready_.begin(), full_ready_.end(), 0);
  if (!with_coarse) return;
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& e = entries_[k];
    const SschView v = ws.volume(e.body, from_[k]);
    if (from_[k] == e.level) {
      coarse_bounds_[k] = bounding_sphere(v);
      continue;
    }
    // The ball around the volume: every point of it is within `reach` of `centre`, so
    // what it sweeps lies within `reach` of what the centre sweeps (the rigid motions of
    // a joint move all of a ball alike). The relative margin covers the norm's rounding.
    const BoundingSphere ball = bounding_sphere(v);
    const double reach = ball.radius * (1.0 + 1e-12) + 1e-12 * ball.center.norm();
    const SschView swept = chain_.sweep_from(model, e.body, SschView{std::span<const Vec3>(&ball.center, 1), reach},
                                             from_[k], e.level, ws.motions(), 1);
    if (swept.points.empty()) {  // no buffers for it: unbounded (never with set-up's sizes)
      coarse_count_[k] = 0;
      coarse_radius_[k] = swept.radius;
      coarse_bounds_[k] = BoundingSphere{ball.center, swept.radius};
      continue;
    }
    std::copy(swept.points.begin(), swept.points.end(), coarse_points_.begin() + static_cast<std::ptrdiff_t>(coarse_offset_[k]));
    coarse_count_[k] = swept.points.size();
    coarse_radius_[k] = swept.radius;
    coarse_bounds_[k] = bounding_sphere(coarse(ws, static_cast<int>(k)));
  }
}

SschView FrameVolumes::coarse(const Workspace& ws, int k) const {
  const auto u = static_cast<std::size_t>(k);
  if (from_[u] == entries_[u].level) return ws.volume(entries_[u].body, from_[u]);
  return SschView{std::span<const Vec3>(coarse_points_).subspan(coarse_offset_[u], coarse_count_[u]), coarse_radius_[u]};
}

SschView FrameVolumes::full(const Model& model, const Workspace& ws, int k) {
  const auto u = static_cast<std::size_t>(k);
  const Entry& e = entries_[u];
  const int from = from_[u];
  const SschView v = ws.volume(e.body, from);
  if (from == e.level) return v;
  if (!full_ready_[u]) {
    const SschView swept = chain_.sweep_from(model, e.body, v, from, e.level, ws.motions(), 0);
    std::copy(swept.points.begin(), swept.points.end(), full_points_.begin() + static_cast<std::ptrdiff_t>(full_offset_[u]));
    full_count_[u] = swept.points.size();  // 0 with an infinite radius: unbounded
    full_radius_[u] = swept.radius;
    full_ready_[u] = 1;
  }
  return SschView{std::span<const Vec3>(full_points_).subspan(full_offset_[u], full_count_[u]), full_radius_[u]};
}

}  // namespace kinsweep
