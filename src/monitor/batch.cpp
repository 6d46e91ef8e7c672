// Batch checking: configuration and segment states, and a persistent worker pool that
// runs run_cycle on many states with one Workspace per worker.
#include "kinsweep/monitor/batch.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

void require_size(const Model& model, std::span<const double> q, const char* what) {
  const std::size_t n = configuration_size(model);
  require(q.size() == n, std::string(what) + ": configuration of model '" + model.name() + "' has " +
                             std::to_string(n) + " coordinates, got " + std::to_string(q.size()));
}

// Rounding margin on a ball radius r around a rounded midpoint: the midpoint is off by
// at most a few ulps of the coordinates, which the absolute term covers for any
// coordinate below ~1e3 m.
double with_margin(double r, double scale) { return r * (1.0 + 1e-12) + 1e-15 * (1.0 + scale); }

}  // namespace

std::size_t configuration_coordinates(InputKind kind) {
  switch (kind) {
    case InputKind::OneDof: return 1;
    case InputKind::Planar: return 3;
    case InputKind::Floating: return 6;
  }
  return 1;
}

std::size_t configuration_size(const Model& model) {
  std::size_t n = 0;
  for (const Input& input : model.inputs()) n += configuration_coordinates(input.kind);
  return n;
}

State configuration_state(const Model& model, std::span<const double> q) {
  return segment_state(model, q, q);
}

State segment_state(const Model& model, std::span<const double> q_from, std::span<const double> q_to) {
  require_size(model, q_from, "segment_state (from)");
  require_size(model, q_to, "segment_state (to)");
  State state = State::null(model);
  std::size_t k = 0;
  for (std::size_t i = 0; i < model.inputs().size(); ++i) {
    const Input& input = model.inputs()[i];
    InputState& s = state.inputs[i];
    const double* a = q_from.data() + k;
    const double* b = q_to.data() + k;
    k += configuration_coordinates(input.kind);
    if (input.kind == InputKind::OneDof) {
      // Each coordinate of a straight segment moves monotonically between its ends.
      s.mode = InputState::Mode::Interval;
      // std::min/max would drop a NaN end: keep it, so the cycle stops naming the input.
      s.interval = std::isnan(a[0]) || std::isnan(b[0]) ? Interval{a[0] + b[0], a[0] + b[0]}
                                                         : Interval{std::min(a[0], b[0]), std::max(a[0], b[0])};
      continue;
    }
    s.mode = InputState::Mode::Pose;
    const bool same = std::equal(a, a + configuration_coordinates(input.kind), b);
    if (input.kind == InputKind::Planar) {
      const Vec3 pa(a[0], a[1], 0.0), pb(b[0], b[1], 0.0);
      s.xyz = 0.5 * (pa + pb);
      s.rpy = Vec3(0.0, 0.0, 0.5 * (a[2] + b[2]));
      if (!same) {
        // The xy segment lies in the ball around its midpoint of radius half its length;
        // the yaw stays within half its change of the middle yaw.
        s.position_error = with_margin(0.5 * (pb - pa).norm(), pa.cwiseAbs().maxCoeff() + pb.cwiseAbs().maxCoeff());
        s.angle_error = with_margin(0.5 * std::abs(b[2] - a[2]), std::abs(a[2]) + std::abs(b[2]));
      }
      continue;
    }
    const Vec3 pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]);
    const Vec3 ra(a[3], a[4], a[5]), rb(b[3], b[4], b[5]);
    s.xyz = 0.5 * (pa + pb);
    s.rpy = 0.5 * (ra + rb);
    if (!same) {
      // R(rpy) = Rz(y) Ry(p) Rx(r): the rotation angle is a bi-invariant metric, so by the
      // triangle inequality angle(R(rpy(t)), R(rpy_mid)) <= sum of the three angle changes.
      s.position_error = with_margin(0.5 * (pb - pa).norm(), pa.cwiseAbs().maxCoeff() + pb.cwiseAbs().maxCoeff());
      s.angle_error = with_margin(0.5 * (rb - ra).cwiseAbs().sum(), ra.cwiseAbs().sum() + rb.cwiseAbs().sum());
    }
  }
  return state;
}

BatchChecker::BatchChecker(const Model& model, int threads, const WorkspaceOptions& options) : model_(model) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workspaces_.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) workspaces_.emplace_back(model, options);
  pool_.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) pool_.emplace_back([this, t] { worker_loop(static_cast<std::size_t>(t)); });
}

BatchChecker::~BatchChecker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : pool_) t.join();
}

std::vector<CycleResult> BatchChecker::check(std::span<const State> states, const CycleOptions& options) {
  std::vector<CycleResult> out(states.size());
  run(states, options, out);
  return out;
}

std::vector<CycleResult> BatchChecker::check_path(std::span<const std::vector<double>> waypoints,
                                                  const CycleOptions& options) {
  if (waypoints.size() < 2) return {};
  std::vector<State> states;
  states.reserve(waypoints.size() - 1);
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i)
    states.push_back(segment_state(model_, waypoints[i], waypoints[i + 1]));
  return check(states, options);
}

void BatchChecker::run(std::span<const State> states, const CycleOptions& options, std::span<CycleResult> out) {
  std::lock_guard<std::mutex> call(call_mutex_);
  if (states.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_states_ = states;
    job_options_ = &options;
    job_out_ = out;
    next_.store(0, std::memory_order_relaxed);
    busy_ = pool_.size();
    ++generation_;
  }
  start_cv_.notify_all();
  work(0);  // the caller is worker 0
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [this] { return busy_ == 0; });
  job_states_ = {};
  job_options_ = nullptr;
  job_out_ = {};
}

void BatchChecker::work(std::size_t worker) {
  Workspace& ws = workspaces_[worker];
  const std::size_t n = job_states_.size();
  // Items are claimed one at a time: a cycle costs far more than the atomic increment,
  // and fine claiming balances uneven cycles (colliding states refine more pairs).
  for (std::size_t i = next_.fetch_add(1, std::memory_order_relaxed); i < n;
       i = next_.fetch_add(1, std::memory_order_relaxed)) {
    // Cold start: the result must not depend on what this workspace checked before.
    for (PairResult& p : ws.pairs()) p = PairResult{};
    job_out_[i] = run_cycle(model_, job_states_[i], ws, *job_options_);
  }
}

void BatchChecker::worker_loop(std::size_t worker) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    work(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_cv_.notify_one();
  }
}

}  // namespace kinsweep
