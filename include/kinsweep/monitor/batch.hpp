// Batch checking for planners: many states or trajectory segments certified at once,
// spread over a fixed pool of threads. Background and measurements: docs/batch.md.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <atomic>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

namespace kinsweep {

/// Length of a configuration vector `q` of `model`: per input in Model::inputs() order,
/// 1 coordinate for a 1-DOF input, 3 for a planar one (x, y, yaw) and 6 for a floating
/// one (x, y, z, roll, pitch, yaw).
std::size_t configuration_size(const Model& model);

/// Coordinates one input takes in a configuration vector: 1, 3 (planar) or 6 (floating).
std::size_t configuration_coordinates(InputKind kind);

/// The State of one configuration: 1-DOF inputs at the zero-width interval [q, q],
/// planar / floating inputs at their pose with zero errors and no braking motion.
/// Throws Error when q.size() != configuration_size(model).
State configuration_state(const Model& model, std::span<const double> q);

/// A State whose swept volumes contain every configuration of the joint-space straight
/// segment q(t) = (1 - t) q_from + t q_to, t in [0, 1] (proof: docs/batch.md):
///  - 1-DOF input: the interval [min, max] of its two coordinates (exact: each
///    coordinate moves monotonically between its endpoints);
///  - planar input: the pose at the midpoint, position error |Δxy|/2 (the xy segment
///    lies in that ball), angle error |Δyaw|/2, no braking motion;
///  - floating input: the midpoint pose, position error |Δxyz|/2, angle error
///    (|Δroll| + |Δpitch| + |Δyaw|)/2 (bi-invariance of the rotation angle).
/// Ball radii carry a relative margin of 1e-12 against rounding of the midpoint.
/// Throws Error when a size differs from configuration_size(model).
State segment_state(const Model& model, std::span<const double> q_from, std::span<const double> q_to);

/// Runs run_cycle on many states at once with one Workspace per worker thread, all
/// sharing the read-only Model. Results are in input order and identical, bit for bit,
/// to run_cycle on a freshly constructed Workspace, whatever the thread count: every
/// item starts cold (pair warm starts cleared), so no result depends on which worker
/// ran which item before. (Exception: CycleOptions::budget_us makes results depend on
/// timing; use max_refinements for bounded deterministic work.)
///
/// The Model must outlive the checker. One check at a time per checker (calls are
/// serialised by a mutex); use one checker per planning thread for concurrent calls.
class BatchChecker {
 public:
  /// `threads` workers in total, the calling thread included; 0: hardware_concurrency.
  /// The workspaces and threads are created here, once.
  explicit BatchChecker(const Model& model, int threads = 0, const WorkspaceOptions& options = {});
  ~BatchChecker();
  BatchChecker(const BatchChecker&) = delete;
  BatchChecker& operator=(const BatchChecker&) = delete;

  int threads() const { return static_cast<int>(workspaces_.size()); }
  const Model& model() const { return model_; }

  /// run_cycle on every state; result i belongs to states[i].
  std::vector<CycleResult> check(std::span<const State> states, const CycleOptions& options = {});

  /// Certifies the straight segments between consecutive waypoints (configuration
  /// vectors, see configuration_size): result i covers waypoints[i] -> waypoints[i + 1]
  /// through segment_state. Fewer than two waypoints: no result. Throws Error on a
  /// waypoint of the wrong size (before any work).
  std::vector<CycleResult> check_path(std::span<const std::vector<double>> waypoints,
                                      const CycleOptions& options = {});

 private:
  void run(std::span<const State> states, const CycleOptions& options, std::span<CycleResult> out);
  void work(std::size_t worker);
  void worker_loop(std::size_t worker);

  const Model& model_;
  std::vector<Workspace> workspaces_;
  std::vector<std::thread> pool_;  // workers 1..threads-1; worker 0 is the caller

  std::mutex call_mutex_;  // one check at a time
  std::mutex mutex_;       // guards the job fields below
  std::condition_variable start_cv_, done_cv_;
  std::size_t generation_ = 0;  // incremented per job; workers wait for a new one
  std::size_t busy_ = 0;        // workers still on the current job
  bool stop_ = false;
  // Current job, read by workers while it runs.
  std::span<const State> job_states_;
  const CycleOptions* job_options_ = nullptr;
  std::span<CycleResult> job_out_;
  std::atomic<std::size_t> next_{0};
};

}  // namespace kinsweep
