#include "kinsweep/tree/frame_volumes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "kinsweep/core/error.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

FrameVolumes::FrameVolumes(const Model& model, const SweptVolumes& ws, std::span<const Entry> entries)
    : entries_(entries.begin(), entries.end()) {
  const std::size_t cap = ws.point_cap();
  const auto kept = [&](std::size_t n) { return cap == 0 ? n : std::min(n, cap); };
  std::size_t buffer = 1;
  std::vector<std::size_t> ball_points;
  for (const Entry& e : entries_) {
    require(e.body.is_valid() && e.body < static_cast<int>(model.bodies().size()), "FrameVolumes: body index out of range");
    const auto path = model.body_path(e.body);
    require(e.level >= 0 && e.level < static_cast<int>(path.size()),
            "FrameVolumes: level " + std::to_string(e.level) + " is outside the path of body '" +
                model.body(e.body).name + "'");
    int from = e.level;
    while (!ws.has_volume(e.body, from)) --from;  // level 0 always is
    from_.push_back(from);
    // Points before reduction at each remaining joint: the full volume's and the ball's.
    std::size_t full = kept(ws.volume_capacity(e.body, from)), ball = 1;
    buffer = std::max(buffer, full);
    for (int l = from; l < e.level; ++l) {
      const Joint& j = model.joint(model.path_joint(e.body, l));
      const auto factor = static_cast<std::size_t>(j.op ? j.op->max_points() : 1);
      buffer = std::max(buffer, full * factor);
      full = kept(full * factor);
      ball = kept(ball * factor);
    }
    const bool own = from != e.level;  // else ws's volume is used as it is
    ball_points.push_back(ball);
    coarse_offset_.push_back(coarse_points_.size());
    coarse_points_.resize(coarse_points_.size() + (own ? ball : 0));
    full_offset_.push_back(full_points_.size());
    full_points_.resize(full_points_.size() + (own ? full : 0));
    largest_ = std::max({largest_, full, ball});
  }

  // Clusters: entries with the same tag and the same frames at both ends of what is left
  // to sweep (a tree has one path between two frames, so the same joints).
  const std::size_t n = entries_.size();
  const auto frame_at = [&](std::size_t k, int level) {
    return model.body_path(entries_[k].body)[static_cast<std::size_t>(level)];
  };
  std::vector<char> grouped(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (grouped[k] || from_[k] == entries_[k].level) continue;
    const auto start = static_cast<int>(members_.size());
    for (std::size_t j = k; j < n; ++j)
      if (!grouped[j] && from_[j] != entries_[j].level && entries_[j].tag == entries_[k].tag &&
          frame_at(j, from_[j]) == frame_at(k, from_[k]) && frame_at(j, entries_[j].level) == frame_at(k, entries_[k].level)) {
        grouped[j] = 1;
        members_.push_back(static_cast<int>(j));
      }
    const int count = static_cast<int>(members_.size()) - start;
    if (count < 2) {
      members_.resize(static_cast<std::size_t>(start));
      continue;
    }
    const auto add = [&](int first, int size, bool root) {
      Cluster c;
      c.first = first;
      c.count = size;
      c.root = root;
      clusters_.push_back(c);
      cluster_offset_.push_back(coarse_points_.size());
      coarse_points_.resize(coarse_points_.size() + ball_points[k]);
    };
    const std::size_t root = clusters_.size();
    add(start, count, true);
    // Beneath the root, runs of about √n entries: a query of each costs one sweep of a
    // point, and a run that clears spares its members theirs.
    if (count > 4) {
      const int run = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
      clusters_[root].child_first = static_cast<int>(clusters_.size());
      for (int first = 0; first < count; first += run) {
        const int size = std::min(run, count - first);
        if (size < 2) continue;
        add(start + first, size, false);
        ++clusters_[root].child_count;
      }
    }
  }

  ball_.assign(n, BoundingSphere{});
  ball_ready_.assign(n, 0);
  coarse_count_.assign(n, 0);
  coarse_radius_.assign(n, 0.0);
  coarse_bounds_.assign(n, BoundingSphere{});
  coarse_ready_.assign(n, 0);
  cluster_count_.assign(clusters_.size(), 0);
  cluster_radius_.assign(clusters_.size(), 0.0);
  cluster_ball_.assign(clusters_.size(), BoundingSphere{});
  cluster_ready_.assign(clusters_.size(), 0);
  full_count_.assign(n, 0);
  full_radius_.assign(n, 0.0);
  full_ready_.assign(n, 0);
  chain_ = ChainSweep(buffer, cap);
}

void FrameVolumes::update() {
  std::fill(ball_ready_.begin(), ball_ready_.end(), 0);
  std::fill(coarse_ready_.begin(), coarse_ready_.end(), 0);
  std::fill(cluster_ready_.begin(), cluster_ready_.end(), 0);
  std::fill(full_ready_.begin(), full_ready_.end(), 0);
}

const BoundingSphere& FrameVolumes::entry_ball(const SweptVolumes& ws, int k) {
  const auto u = static_cast<std::size_t>(k);
  if (!ball_ready_[u]) {
    ball_[u] = bounding_sphere(ws.volume(entries_[u].body, from_[u]));
    ball_ready_[u] = 1;
  }
  return ball_[u];
}

SschView FrameVolumes::sweep_ball(const Model& model, const SweptVolumes& ws, int k, const BoundingSphere& ball,
                                  std::size_t offset) {
  const auto u = static_cast<std::size_t>(k);
  // Every point of the ball is within `reach` of its centre, so what it sweeps lies within
  // `reach` of what the centre sweeps (a joint's rigid motions move all of a ball alike).
  // The relative margin covers the norm's rounding.
  const double reach = ball.radius * (1.0 + 1e-12) + 1e-12 * ball.center.norm();
  const SschView swept = chain_.sweep_from(model, entries_[u].body, SschView{std::span<const Vec3>(&ball.center, 1), reach},
                                           from_[u], entries_[u].level, ws.motions(), 1);
  // No buffers for it (never with set-up's sizes): unbounded, an empty view.
  if (swept.points.empty()) return SschView{std::span<const Vec3>(), swept.radius};
  std::copy(swept.points.begin(), swept.points.end(), coarse_points_.begin() + static_cast<std::ptrdiff_t>(offset));
  return SschView{std::span<const Vec3>(coarse_points_).subspan(offset, swept.points.size()), swept.radius};
}

SschView FrameVolumes::coarse(const Model& model, const SweptVolumes& ws, int k) {
  const auto u = static_cast<std::size_t>(k);
  if (from_[u] == entries_[u].level) return ws.volume(entries_[u].body, from_[u]);
  if (!coarse_ready_[u]) {
    const BoundingSphere& ball = entry_ball(ws, k);
    const SschView swept = sweep_ball(model, ws, k, ball, coarse_offset_[u]);
    coarse_count_[u] = swept.points.size();
    coarse_radius_[u] = swept.radius;
    coarse_bounds_[u] = swept.points.empty() ? BoundingSphere{ball.center, swept.radius} : bounding_sphere(swept);
    coarse_ready_[u] = 1;
  }
  return SschView{std::span<const Vec3>(coarse_points_).subspan(coarse_offset_[u], coarse_count_[u]), coarse_radius_[u]};
}

const BoundingSphere& FrameVolumes::coarse_bounds(const Model& model, const SweptVolumes& ws, int k) {
  const auto u = static_cast<std::size_t>(k);
  if (from_[u] == entries_[u].level) {
    if (!coarse_ready_[u]) coarse_bounds_[u] = bounding_sphere(ws.volume(entries_[u].body, from_[u]));
    coarse_ready_[u] = 1;
  } else {
    coarse(model, ws, k);
  }
  return coarse_bounds_[u];
}

SschView FrameVolumes::cluster_coarse(const Model& model, const SweptVolumes& ws, int c) {
  const auto u = static_cast<std::size_t>(c);
  const Cluster& cl = clusters_[u];
  if (!cluster_ready_[u]) {
    // A ball around the members' balls: centred on their box, reaching the farthest.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int i = cl.first; i < cl.first + cl.count; ++i) {
      const BoundingSphere& b = entry_ball(ws, members_[static_cast<std::size_t>(i)]);
      lo = lo.cwiseMin(b.center - Vec3::Constant(b.radius));
      hi = hi.cwiseMax(b.center + Vec3::Constant(b.radius));
    }
    BoundingSphere& all = cluster_ball_[u];
    all = BoundingSphere{0.5 * lo + 0.5 * hi, 0.0};
    for (int i = cl.first; i < cl.first + cl.count; ++i) {
      const BoundingSphere& b = entry_ball(ws, members_[static_cast<std::size_t>(i)]);
      const double r = (b.center - all.center).norm() + b.radius;
      if (!(r <= all.radius)) all.radius = r;  // NaN propagates
    }
    const SschView swept = sweep_ball(model, ws, members_[static_cast<std::size_t>(cl.first)], all, cluster_offset_[u]);
    cluster_count_[u] = swept.points.size();
    cluster_radius_[u] = swept.radius;
    cluster_ready_[u] = 1;
  }
  return SschView{std::span<const Vec3>(coarse_points_).subspan(cluster_offset_[u], cluster_count_[u]), cluster_radius_[u]};
}

SschView FrameVolumes::full(const Model& model, const SweptVolumes& ws, int k) {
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
