// The self-collision matrix of a bare URDF, as MoveIt's Setup Assistant computes it: which
// link pairs can be left unchecked, and why. Written as an SRDF (docs/collision-matrix.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "kinsweep/io/srdf.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// Why a link pair is disabled, with MoveIt's names (collision_matrix_reason_name).
enum class CollisionReason {
  Adjacent,  ///< joined by one joint, or through links without collision geometry
  Default,   ///< in contact at the default posture
  Always,    ///< in contact in every sampled configuration
  Never,     ///< in contact in no sampled configuration (statistical, see the doc)
};
inline constexpr std::size_t kCollisionReasons = 4;

/// "Adjacent", "Default", "Always" or "Never".
const char* collision_matrix_reason_name(CollisionReason reason);

struct CollisionMatrixOptions {
  /// Random configurations for Always and Never (MoveIt's default). Must be >= 1.
  int samples = 10000;
  /// The same seed gives the same configurations, hence the same matrix.
  std::uint64_t seed = 1;
  /// Called with (samples done, samples) every 1% of the samples and at the end.
  std::function<void(int done, int total)> progress;
};

struct CollisionMatrix {
  /// The disabled link pairs, link1 < link2 by name, sorted by (link1, link2); `reason`
  /// holds collision_matrix_reason_name.
  std::vector<SrdfDisabledPair> disabled;
  /// Disabled pairs per reason, indexed by CollisionReason.
  std::array<std::size_t, kCollisionReasons> counts{};
  /// Pairs of links with collision geometry: the disabled ones and the rest.
  std::size_t link_pairs = 0;
  int samples = 0;

  std::size_t count(CollisionReason reason) const { return counts[static_cast<std::size_t>(reason)]; }
  /// Pairs left to be checked.
  std::size_t enabled() const { return link_pairs - disabled.size(); }
};

/// Classifies every pair of links that carry bodies, in MoveIt's order: Adjacent (the
/// link graph of every joint, fixed ones included, with links without geometry bridged
/// to their neighbours), Default (every 1-DOF input at 0 clamped into its limits), then
/// Always and Never over `samples` configurations uniform within the limits (continuous
/// joints over [-pi, pi]; planar and floating inputs held at their null pose). Contact:
/// some body of one link and some body of the other at SSCH distance <= 0 (a distance
/// that is only a lower bound counts as contact, keeping the pair enabled). Pairs joined
/// through fixed joints only never move relative to each other: one evaluation decides
/// them (Default or Never). The model's pair filter is ignored: every link pair counts.
/// Throws Error naming the input for non-finite limits or a prismatic input without
/// limits, and for samples < 1; naming the joint for a custom joint.
CollisionMatrix compute_collision_matrix(const Model& model, const CollisionMatrixOptions& options = {});

/// Writes a minimal SRDF: <robot name="robot_name"> with one <disable_collisions link1
/// link2 reason/> per entry, in order (read back by read_srdf_disabled_collisions).
/// Throws Error naming `path` when it cannot be written, and for an entry without links.
void write_srdf(const std::string& path, const std::string& robot_name, std::span<const SrdfDisabledPair> entries);

/// A link pair whose bodies overlap.
struct OverlappingLinks {
  std::string link1;
  std::string link2;
};

/// The checked pairs (Model::pairs()) whose bodies overlap (SSCH distance <= 0) at the
/// configuration of `state`, with no motion (frame_poses), one entry per link pair in
/// pair order. Throws Error as frame_poses does.
std::vector<OverlappingLinks> overlapping_checked_links(const Model& model, const State& state);

/// "" when no checked pair overlaps at `state`; otherwise one line naming up to
/// `max_named` link pairs and their count, pointing to `kinsweep srdf`: a bare URDF
/// whose bodies overlap stops in every posture. Never throws (a state frame_poses
/// rejects gives "").
std::string self_overlap_warning(const Model& model, const State& state, std::size_t max_named = 3);

}  // namespace kinsweep
