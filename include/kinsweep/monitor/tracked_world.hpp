// Tracked obstacles in the cycle: people (or carts) reported by a tracker in the root
// frame, each an SSCH with a velocity estimate and an error bound, swept over the time
// until the robot stands still and checked against every moving body's swept volume.
// A tracker thread publishes; the cycle reads the latest list without a lock.
// Proof and use: docs/sensed-world.md#tracked-objects.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "kinsweep/tree/frame_volumes.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/sensed_world.hpp"
#include "kinsweep/sensing/snapshot_buffer.hpp"
#include "kinsweep/sensing/tracked_object.hpp"

namespace kinsweep {

struct TrackerSpec {
  std::string name = "tracker";
  std::size_t max_objects = 16;  ///< most objects one list may hold
  std::size_t max_points = 8;    ///< most points of one object's shape
  /// A list older than this [s] stops the robot (fail safe).
  double max_age = std::numeric_limits<double>::infinity();
};

/// One published list of objects, positions at capture_time, in the root frame.
struct TrackedList {
  std::vector<TrackedObject> objects;
  double capture_time = 0.0;
  bool valid = false;  ///< false: nothing published yet (the cycle stops)
};

/// The tracker of one model: which bodies it is checked against (every body with a moving
/// joint between its link and the root) and its feed.
class TrackedWorld {
 public:
  /// Throws Error naming the tracker for zero capacities or a non-positive max_age.
  TrackedWorld(const Model& model, TrackerSpec spec);
  TrackedWorld(const TrackedWorld&) = delete;
  TrackedWorld& operator=(const TrackedWorld&) = delete;

  const Model& model() const { return *model_; }
  const TrackerSpec& spec() const { return spec_; }
  std::span<const BodyIndex> checked_bodies() const { return checked_; }

  /// Writer (the tracker's thread): validates every object (Error naming it, or naming the
  /// capacity exceeded) and publishes the list. Allocates (buffers are reused).
  void publish(std::span<const TrackedObject> objects, double capture_time);
  /// Reader (the cycle): the newest list. Never blocks, never allocates.
  const TrackedList& latest() { return buffer_.latest(); }

 private:
  const Model* model_;
  TrackerSpec spec_;
  std::vector<BodyIndex> checked_;
  SnapshotBuffer<TrackedList> buffer_;
};

/// One (object, body) result: distance between the body's swept volume in the root frame
/// and everything the object can occupy until standstill.
struct TrackedPair {
  int object = -1;
  BodyIndex body;
  DistanceResult distance;  ///< exact, or the certified lower bound (status LowerBoundOnly)
};

struct TrackedResult {
  Verdict verdict = Verdict::Stop;
  SensedError error = SensedError::None;  ///< NoSnapshot, Stale, FromFuture, NoStopTime, NonFinite
  InputIndex error_input;
  int closest = -1;  ///< index into TrackedWorkspace::pairs()
  double min_distance = std::numeric_limits<double>::infinity();
  double stop_time = 0.0;
  int exact = 0, bounded = 0;
};

/// Per-thread scratch and results, sized from the tracker's capacities.
class TrackedWorkspace {
 public:
  /// Sizes the root-frame volumes for `ws` (any Workspace of the model): the cycle sweeps
  /// them from `ws`'s volumes on demand (FrameVolumes).
  TrackedWorkspace(const TrackedWorld& world, const Workspace& ws);
  std::span<const TrackedPair> pairs() const { return std::span<const TrackedPair>(pairs_).first(count_); }
  const TrackedResult& result() const { return result_; }

 private:
  friend TrackedResult update_tracked(const Model&, const State&, const Workspace&, TrackedWorld&, TrackedWorkspace&,
                                      const SensedOptions&);
  std::vector<TrackedPair> pairs_;
  std::size_t count_ = 0;
  std::vector<Vec3> swept_;  // one object's swept points
  FrameVolumes volumes_;     // per checked body: its root-frame volume
  TrackedResult result_;
};

/// After sweep(): every tracked object of the latest list, swept over [age, age + T_stop],
/// against every checked body's root volume. Pairs whose bounding spheres (the body's
/// coarse volume's, FrameVolumes) are farther apart than the safety distance keep that
/// certified lower bound; the others get the exact SSCH distance. STOP when any is at or below the safety distance, or on any error
/// (no list yet, a stale or future list, no stop time for a moving object). Uses
/// options.now / clock_s / horizon. Never throws, never allocates.
TrackedResult update_tracked(const Model& model, const State& state, const Workspace& ws, TrackedWorld& world,
                             TrackedWorkspace& tws, const SensedOptions& options = {});

}  // namespace kinsweep
