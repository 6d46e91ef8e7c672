// Volumes of chosen bodies in a frame the cycle's sweep() does not reach: the check
// frame of a sensed cloud or of tracked objects. Swept on demand from the deepest volume
// sweep() computes, in two steps: a coarse volume (that volume's bounding ball swept
// through the remaining joints, one point per operation), which contains the full one
// and clears most bodies; the full volume only for those it cannot clear. On a mobile
// robot this avoids sweeping every body through the base's joints every cycle. Clusters of
// entries go one step coarser: one ball around several bodies' balls, swept once, clears
// them all. docs/sensed-world.md#on-demand-volumes.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/tree/chain_sweep.hpp"
#include "kinsweep/tree/swept_volumes.hpp"

namespace kinsweep {

class Model;

class FrameVolumes {
 public:
  struct Entry {
    BodyIndex body;
    int level = -1;  ///< of the target frame in Model::body_path(body)
    int tag = 0;     ///< entries of different tags never share a cluster (the sensed world: the sensor)
  };

  /// Entries with the same tag and the same joints left to sweep (from the same frame to
  /// the same frame), two or more: a root cluster over all of them, and beneath it runs of
  /// about √n consecutive entries (bodies in model order, so mostly one limb each).
  struct Cluster {
    int first = 0, count = 0;              ///< its entries: members()[first, first + count)
    int child_first = 0, child_count = 0;  ///< its sub-clusters: clusters()[child_first, ...)
    bool root = false;
  };

  FrameVolumes() = default;
  /// Sizes every buffer for `entries` on `ws` (set-up). Throws Error naming the body for a
  /// level outside its path.
  FrameVolumes(const Model& model, const SweptVolumes& ws, std::span<const Entry> entries);

  std::size_t size() const { return entries_.size(); }
  const Entry& entry(int k) const { return entries_[static_cast<std::size_t>(k)]; }
  /// The level sweep() computes that entry k starts from (== level: nothing to sweep).
  int from_level(int k) const { return from_[static_cast<std::size_t>(k)]; }

  /// After sweep(model, ws): marks every volume of the last cycle stale. Each is then
  /// swept on first use, at most once per update(). Never allocates.
  void update();
  /// Entry k's coarse volume: like full(k), it contains everything the body can sweep
  /// (not full(k) itself, which is another such set). Valid until the next update();
  /// ws's own volume where from_level(k) == level. Never allocates.
  SschView coarse(const Model& model, const SweptVolumes& ws, int k);
  /// A sphere containing coarse(k).
  const BoundingSphere& coarse_bounds(const Model& model, const SweptVolumes& ws, int k);

  std::span<const Cluster> clusters() const { return clusters_; }
  /// Entry indices, grouped by cluster (Cluster::first, count).
  std::span<const int> members() const { return members_; }
  /// Cluster c's coarse volume: a ball around every member's from-level volume, its centre
  /// swept through the joints they share. It contains everything each member can sweep.
  /// Valid until the next update(). Never allocates.
  SschView cluster_coarse(const Model& model, const SweptVolumes& ws, int c);
  /// The ball cluster_coarse(c) sweeps, in the frame its members start from.
  const BoundingSphere& cluster_ball(int c) const { return cluster_ball_[static_cast<std::size_t>(c)]; }

  /// Entry k's volume, bit-identical to what sweep() would compute in the target frame,
  /// swept at most once per update(): valid until the next one. Never allocates.
  SschView full(const Model& model, const SweptVolumes& ws, int k);
  /// Most points coarse(k) or full(k) can have: scratch for copies is sized by this.
  std::size_t largest() const { return largest_; }

 private:
  // The ball `ball` (a volume of entry k's body at from_level(k)) swept like that body.
  SschView sweep_ball(const Model& model, const SweptVolumes& ws, int k, const BoundingSphere& ball, std::size_t offset);
  const BoundingSphere& entry_ball(const SweptVolumes& ws, int k);

  std::vector<Entry> entries_;
  std::vector<int> from_;
  std::vector<BoundingSphere> ball_;  // per entry: around ws.volume(body, from), this update
  std::vector<char> ball_ready_;
  std::vector<std::size_t> coarse_offset_, coarse_count_;
  std::vector<double> coarse_radius_;
  std::vector<BoundingSphere> coarse_bounds_;
  std::vector<char> coarse_ready_;
  std::vector<Vec3> coarse_points_;  // the entries' coarse volumes, then the clusters'
  std::vector<Cluster> clusters_;
  std::vector<int> members_;
  std::vector<std::size_t> cluster_offset_, cluster_count_;
  std::vector<double> cluster_radius_;
  std::vector<BoundingSphere> cluster_ball_;
  std::vector<char> cluster_ready_;
  std::vector<std::size_t> full_offset_, full_count_;
  std::vector<double> full_radius_;
  std::vector<char> full_ready_;
  std::vector<Vec3> full_points_;
  std::size_t largest_ = 0;
  ChainSweep chain_;
};

}  // namespace kinsweep
