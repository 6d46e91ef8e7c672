// The sensed world: point clouds from depth cameras and lidars, checked every cycle
// against the robot's swept volumes, certified. Set-up (SensedWorld), snapshots built
// beside the cycle (SensorFeed), and the cycle step (SensedWorkspace, run_cycle).
// Frames, the check-frame rule, the inflation and stop-time proofs, threads and the
// fail-safe rules: docs/sensed-world.md.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/sensing/cloud_distance.hpp"
#include "kinsweep/sensing/cloud_filter.hpp"
#include "kinsweep/sensing/obstacle_cloud.hpp"
#include "kinsweep/sensing/snapshot_buffer.hpp"
#include "kinsweep/tree/frame_volumes.hpp"

namespace kinsweep {

/// One sensor: where it is, how its points become obstacles, and what it may miss.
struct SensorSpec {
  std::string name;                              ///< for messages and reports
  std::string frame;                             ///< frame it is attached to ("world", "base_link", "head")
  Isometry X_frame_sensor = Isometry::Identity(); ///< its pose in that frame (maps sensor to frame coordinates)
  CloudBuildOptions cells;                       ///< voxel resolution and point radius
  /// Bound on the speed of every sensed obstacle [m/s] (ISO 13855: 1.6 walking, 2.0 hands).
  double obstacle_speed = 0.0;
  bool self_filter = true;    ///< drop points on the robot's own checked bodies at capture
  double self_padding = 0.02; ///< [m] how near a body a point must be to be dropped
  /// Keep only points in this box, given in a named frame (placed at the capture configuration).
  struct Region {
    std::string frame;
    Isometry X_frame_box = Isometry::Identity();
    Vec3 half_extents = Vec3::Zero();
  };
  std::optional<Region> region;
  /// Drop points at most `height` above the plane normal·p = offset of a named frame.
  struct Ground {
    std::string frame;
    Vec3 normal = Vec3::UnitZ();
    double offset = 0.0;
    double height = 0.02;
  };
  std::optional<Ground> ground;
  /// Error bounds of the sensor's pose in the check frame at capture [m, rad]: calibration,
  /// joint encoders at capture, and the ego-motion measured between capture and now.
  double capture_position_error = 0.0;
  double capture_angle_error = 0.0;
  /// A snapshot older than this [s] stops the robot (fail safe).
  double max_age = std::numeric_limits<double>::infinity();
};

/// One published cloud, in its sensor's check frame at the capture configuration.
struct CloudSnapshot {
  ObstacleCloud cloud;
  double capture_time = 0.0;       ///< [s], the clock of SensedOptions
  double capture_inflation = 0.0;  ///< [m] Δ + 2 sin(β/2)·(farthest point from the sensor)
  Isometry X_root_check = Isometry::Identity();  ///< the check frame at capture (ego-motion)
  CloudFilterStats stats;
  bool valid = false;  ///< false: nothing published yet (the cycle stops)
};

/// The check frame of a sensor attached to `frame`: the parent frame of the vehicle joint
/// nearest the root on the path from `frame` to the root (the paper's VehiclePose frame),
/// else the root (0).
FrameIndex sensor_check_frame(const Model& model, FrameIndex frame);

class SensorFeed;

/// The sensors of one model, validated, with their check frames and checked bodies.
/// Owns one SensorFeed per sensor. Not copyable or movable (the feeds point back at it).
class SensedWorld {
 public:
  /// Throws Error naming the sensor and field: an unknown frame, a pose or option that is
  /// not finite, a negative speed, padding or error, a non-positive max_age.
  SensedWorld(const Model& model, std::vector<SensorSpec> specs);
  ~SensedWorld();
  SensedWorld(const SensedWorld&) = delete;
  SensedWorld& operator=(const SensedWorld&) = delete;

  const Model& model() const { return *model_; }
  int sensors() const { return static_cast<int>(specs_.size()); }
  const SensorSpec& spec(int sensor) const { return specs_[static_cast<std::size_t>(sensor)]; }
  FrameIndex attached_frame(int sensor) const { return attached_[static_cast<std::size_t>(sensor)]; }
  FrameIndex check_frame(int sensor) const { return check_[static_cast<std::size_t>(sensor)]; }
  /// Bodies checked against the sensor's cloud: on a path through the check frame, with at
  /// least one moving joint between their link and it.
  std::span<const BodyIndex> checked_bodies(int sensor) const;
  /// Level of check_frame(sensor) in Model::body_path(checked_bodies(sensor)[k]).
  std::span<const int> check_levels(int sensor) const;

  /// The feed of one sensor: one writer thread ingests, one cycle thread reads.
  SensorFeed& feed(int sensor) { return *feeds_[static_cast<std::size_t>(sensor)]; }

 private:
  const Model* model_;
  std::vector<SensorSpec> specs_;
  std::vector<FrameIndex> attached_, check_, region_frame_, ground_frame_;
  std::vector<std::vector<BodyIndex>> checked_;
  std::vector<std::vector<int>> levels_;
  std::vector<std::unique_ptr<SensorFeed>> feeds_;
  friend class SensorFeed;
};

/// What one ingest did.
struct IngestReport {
  CloudFilterStats stats;
  double capture_inflation = 0.0;
  std::size_t cells = 0;
};

/// The snapshots of one sensor: built beside the cycle, handed over without a lock.
class SensorFeed {
 public:
  SensorFeed(const SensedWorld& world, int sensor);

  /// Writer: maps `p_sensor` (the sensor's frame) into the check frame at the capture
  /// configuration, filters it (non-finite, region, ground, self) and publishes the
  /// rebuilt cloud. Allocates (buffers are reused frame after frame). Throws Error for a
  /// capture state of the wrong size or with NaN, or a non-finite capture_time; nothing
  /// is published then.
  IngestReport ingest(std::span<const Vec3> p_sensor, const State& capture_state, double capture_time);

  /// Reader (the cycle): the newest published snapshot (valid == false before the first).
  /// Never blocks, never allocates.
  const CloudSnapshot& latest() { return buffer_.latest(); }
  std::uint64_t published() const { return buffer_.published(); }

 private:
  const SensedWorld* world_;
  int sensor_;
  SnapshotBuffer<CloudSnapshot> buffer_;
  std::vector<Vec3> kept_;
  std::vector<Ssch> self_bodies_;
};

/// One (sensor, checked body) result of a cycle.
struct SensedPair {
  int sensor = -1;
  BodyIndex body;
  FrameIndex frame;  ///< the check frame: distance and witnesses are in it (at the braking start)
  int level = -1;  ///< of `frame` in the body's path
  double inflation = 0.0;  ///< obstacle growth used [m]
  CloudDistance distance;  ///< certified lower bound; `exact` says whether it is exact to the cells
};

enum class SensedError {
  None,
  NoSnapshot,   ///< nothing published yet
  Stale,        ///< snapshot older than SensorSpec::max_age
  FromFuture,   ///< capture_time after now: the clocks disagree
  NoStopTime,   ///< obstacle_speed > 0, an input without a velocity and no horizon
  NonFinite,    ///< now, the stop time or the inflation is not finite
};

struct SensedResult {
  Verdict verdict = Verdict::Stop;
  SensedError error = SensedError::None;  ///< the first one found
  int error_sensor = -1;
  InputIndex error_input;                   ///< NoStopTime: the input without a stop time
  int closest = -1;                       ///< index into SensedWorkspace::pairs()
  double min_distance = std::numeric_limits<double>::infinity();
  double stop_time = 0.0;                 ///< T_stop used [s]
  int exact = 0, bounded = 0;             ///< queries exact to the cells / lower bounds only
  /// Bodies whose full check-frame volume was swept this cycle: those below the frames
  /// sweep() reaches whose coarse volume could not clear them (FrameVolumes).
  int full_volumes = 0;
  /// Bodies cleared by a cluster's coarse volume (several bodies' balls in one, swept and
  /// queried once) without a query of their own; their distance is that cluster's bound.
  int cluster_cleared = 0;
};

/// Options of the sensed step. Times in seconds, on the clock of capture_time.
struct SensedOptions {
  /// The current time; NaN: read clock_s (or std::chrono::steady_clock when null).
  double now = std::numeric_limits<double>::quiet_NaN();
  double (*clock_s)() = nullptr;
  /// Time to standstill of inputs given without a velocity (intervals) [s]; NaN: none.
  double horizon = std::numeric_limits<double>::quiet_NaN();
  /// Wall-clock budget of the cloud queries [µs] (clock: CycleOptions::clock_us); 0: none.
  double budget_us = 0.0;
  /// Most exact SSCH-to-cell distances per query; -1: none. With either limit, or a
  /// limited CycleOptions (a budget, max_refinements or a finite refine_below), queries
  /// stop once certified above the safety distance (or refine_below when larger), and a
  /// body's coarse check-frame volume is tried before its full one (FrameVolumes).
  int max_exact = -1;
  /// Limited, query clusters of bodies before single bodies (FrameVolumes::clusters).
  /// Off: every body on its own, as a baseline for benchmarks.
  bool clusters = true;
};

/// Per-thread scratch and results of the sensed step, sized at set-up.
class SensedWorkspace {
 public:
  /// Sizes the check-frame volumes for `ws` (any Workspace of world.model()): the
  /// cycle sweeps them from `ws`'s volumes on demand (FrameVolumes).
  SensedWorkspace(const SensedWorld& world, const Workspace& ws);

  std::span<const SensedPair> pairs() const { return pairs_; }
  /// The snapshot of `sensor` the last cycle read (nullptr before the first cycle). Valid
  /// until the next cycle.
  const CloudSnapshot* snapshot(int sensor) const { return snapshots_[static_cast<std::size_t>(sensor)]; }
  const SensedResult& result() const { return result_; }

 private:
  friend SensedResult update_sensed(const Model&, const State&, const Workspace&, SensedWorld&, SensedWorkspace&,
                                    const CycleOptions&, const SensedOptions&);
  friend CycleResult run_cycle(const Model&, const State&, Workspace&, SensedWorld&, SensedWorkspace&,
                               const CycleOptions&, const SensedOptions&);
  std::vector<SensedPair> pairs_;
  std::vector<const CloudSnapshot*> snapshots_;
  std::vector<int> order_;
  std::vector<double> lower_;
  std::vector<char> cleared_;  // per pair: cleared by a cluster this cycle
  std::vector<int> stack_;     // clusters still to query
  std::vector<Vec3> moved_;  // a volume mapped into the check frame at capture
  std::vector<Isometry> X_capture_now_;  // per sensor: check frame now -> at capture
  std::vector<char> moved_frame_;        // per sensor: X_capture_now_ is not the identity
  std::vector<char> usable_;             // per sensor: its snapshot may be queried
  std::vector<double> inflation_;        // per sensor [m]
  FrameVolumes volumes_;                 // per pair: its body in the check frame
  CloudQueryScratch scratch_{128};
  SensedResult result_;
};

/// The current time of `options` [s]: `now` when finite, else clock_s(), else
/// std::chrono::steady_clock. Shared by the sensed and the tracked steps.
double sensed_now(const SensedOptions& options);

/// T_stop: the longest certified time to standstill of the state's inputs [s]; inputs given
/// as intervals take `horizon`. NaN with *missing_input set when one has none and horizon
/// is NaN. Never throws, never allocates.
double cycle_stop_time(const Model& model, const State& state, double horizon, InputIndex* missing_input);

/// The sensed step, after sweep() (and update_distances): every checked body's volume at
/// its check frame against its sensor's latest snapshot, grown by
/// v·(age + T_stop) + capture_inflation. Never throws, never allocates.
SensedResult update_sensed(const Model& model, const State& state, const Workspace& ws, SensedWorld& world,
                           SensedWorkspace& sws, const CycleOptions& cycle = {}, const SensedOptions& options = {});

/// A full cycle with the sensed world: run_cycle, then update_sensed; STOP when either
/// stops. Never throws, never allocates.
CycleResult run_cycle(const Model& model, const State& state, Workspace& ws, SensedWorld& world, SensedWorkspace& sws,
                      const CycleOptions& cycle = {}, const SensedOptions& options = {});

/// The sensed step's error as a sentence naming the sensor (and input), "" for None.
std::string describe_error(const Model& model, const SensedWorld& world, const SensedResult& result);

}  // namespace kinsweep
