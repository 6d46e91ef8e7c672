// Volumes of chosen bodies in a frame the cycle's sweep() does not reach: the check
// frame of a sensed cloud or of tracked objects. Swept on demand from the deepest volume
// sweep() computes, in two steps: a coarse volume (that volume's bounding ball swept
// through the remaining joints, one point per operation), which contains the full one
// and clears most bodies; the full volume only for those it cannot clear. On a mobile
// robot this avoids sweeping every body through the base's joints every cycle.
// docs/sensed-world.md#on-demand-volumes.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/tree/chain_sweep.hpp"
#include "kinsweep/tree/workspace.hpp"

namespace kinsweep {

class Model;

class FrameVolumes {
 public:
  struct Entry {
    int body = -1;
    int level = -1;  ///< of the target frame in Model::body_path(body)
  };

  FrameVolumes() = default;
  /// Sizes every buffer for `entries` on `ws` (set-up). Throws Error naming the body for a
  /// level outside its path.
  FrameVolumes(const Model& model, const Workspace& ws, std::span<const Entry> entries);

  std::size_t size() const { return entries_.size(); }
  const Entry& entry(int k) const { return entries_[static_cast<std::size_t>(k)]; }
  /// The level sweep() computes that entry k starts from (== level: nothing to sweep).
  int from_level(int k) const { return from_[static_cast<std::size_t>(k)]; }

  /// After sweep(model, ws): marks the full volumes of the last cycle stale and, with
  /// `with_coarse`, computes every entry's coarse volume and its bounding sphere (a caller that
  /// wants only full volumes skips that work). Never allocates.
  void update(const Model& model, const Workspace& ws, bool with_coarse = true);
  /// Entry k's coarse volume: like full(k), it contains everything the body can sweep
  /// (not full(k) itself, which is another such set). Valid until the next update();
  /// ws's own volume where from_level(k) == level.
  SschView coarse(const Workspace& ws, int k) const;
  const BoundingSphere& coarse_bounds(int k) const { return coarse_bounds_[static_cast<std::size_t>(k)]; }

  /// Entry k's volume, bit-identical to what sweep() would compute in the target frame,
  /// swept at most once per update(): valid until the next one. Never allocates.
  SschView full(const Model& model, const Workspace& ws, int k);
  /// Most points coarse(k) or full(k) can have: scratch for copies is sized by this.
  std::size_t largest() const { return largest_; }

 private:
  std::vector<Entry> entries_;
  std::vector<int> from_;
  std::vector<std::size_t> coarse_offset_, coarse_count_;
  std::vector<double> coarse_radius_;
  std::vector<BoundingSphere> coarse_bounds_;
  std::vector<Vec3> coarse_points_;
  std::vector<std::size_t> full_offset_, full_count_;
  std::vector<double> full_radius_;
  std::vector<char> full_ready_;
  std::vector<Vec3> full_points_;
  std::size_t largest_ = 0;
  ChainSweep chain_;
};

}  // namespace kinsweep
