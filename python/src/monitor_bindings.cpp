// kinsweep.Monitor and kinsweep.CycleResult: one monitor (model + workspace + state)
// per thread; cycle() releases the GIL while the C++ cycle runs.
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/io/sweep_json.hpp"
#include "kinsweep/monitor/batch.hpp"
#include "kinsweep/monitor/distance_jacobian.hpp"
#include "kinsweep/monitor/swept_jacobian.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/sensed_world.hpp"
#include "kinsweep/monitor/speed_scaling.hpp"
#include "kinsweep/monitor/tracked_world.hpp"

namespace kinsweep::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;


// The distance a pair reports: exact, or its certified lower bound when not is_exact.
double reported(const DistanceResult& d) { return is_exact(d.status) ? d.distance : d.lower_bound; }

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// The outcome of one cycle, detached from the monitor: later cycles do not change it.
struct CycleOutcome {
  std::shared_ptr<const Model> model;
  CycleResult result;
  std::string error;                     ///< empty when the state was valid
  std::vector<DistanceResult> distances;  ///< per model pair; empty on error
  std::vector<int> frames;                ///< per model pair: the frame it was checked in
  std::vector<std::pair<int, int>> subdivision;  ///< per model pair: sub-boxes and depth (0, 0: none)
  std::vector<SensedPair> cloud;           ///< per (sensor, checked body); empty without a cloud
  double cloud_min_distance = std::numeric_limits<double>::infinity();
  std::vector<TrackedPair> tracked;        ///< per (object, checked body); empty without tracked objects
  std::vector<std::string> tracked_names;  ///< the objects' names
  double tracked_min_distance = std::numeric_limits<double>::infinity();

  py::dict tracked_pair(std::size_t k) const {
    const TrackedPair& p = tracked[k];
    py::dict out;
    out["object"] = tracked_names[static_cast<std::size_t>(p.object)];
    out["body"] = model->body(p.body).name;
    out["frame"] = model->frames()[0].name;
    out["distance"] = p.distance.distance;
    out["lower_bound_only"] = !is_exact(p.distance.status);
    return out;
  }

  py::dict cloud_pair(std::size_t k) const {
    const SensedPair& p = cloud[k];
    py::dict out;
    out["body"] = model->body(p.body).name;
    out["frame"] = model->frame(p.frame).name;
    out["distance"] = p.distance.distance;
    out["lower_bound_only"] = !p.distance.exact;
    out["witness_body"] = vec3_array(p.distance.witness_body);
    out["witness_cloud"] = vec3_array(p.distance.witness_cloud);
    out["inflation"] = p.inflation;
    return out;
  }

  py::dict pair(std::size_t p) const {
    const BodyPair& bp = model->pairs()[p];
    const DistanceResult& d = distances[p];
    py::dict out;
    out["a"] = model->bodies()[bp.a].name;
    out["b"] = model->bodies()[bp.b].name;
    out["frame"] = model->frames()[frames[p]].name;
    out["distance"] = reported(d);
    out["witness_a"] = vec3_array(d.witness_a);
    out["witness_b"] = vec3_array(d.witness_b);
    out["direction"] = vec3_array(d.direction);
    out["status"] = status_name(d.status);
    out["lower_bound_only"] = !is_exact(d.status);
    out["subdivision_boxes"] = subdivision[p].first;
    out["subdivision_depth"] = subdivision[p].second;
    return out;
  }
};

class Monitor {
 public:
  Monitor(std::shared_ptr<Model> model, std::size_t max_points_per_volume)
      : model_(std::move(model)),
        // The cycle sweeps only the volumes it checks; volumes() and sweep_json() read every
        // frame from a second workspace, swept on demand under the cycle's motions.
        ws_(*model_, WorkspaceOptions{.max_points_per_volume = max_points_per_volume}),
        all_(*model_, WorkspaceOptions{.max_points_per_volume = max_points_per_volume, .volumes = VolumeSet::Every}),
        state_(State::null(*model_)),
        scaler_(*model_) {}

  std::shared_ptr<Model> model() const { return model_; }

  void set_state(const py::dict& state) {
    std::string error;
    State parsed;
    try {
      parsed = parse_state(to_json(state, "state"), *model_, "state");
    } catch (const Error& e) {
      error = e.what();
    }
    commit(std::move(parsed), error);
  }

  void set_arrays(const std::vector<std::string>& names, const std::optional<Array>& positions,
                  const std::optional<Array>& velocities, const std::optional<Array>& intervals, bool keep_others) {
    State next;
    std::string error;
    try {
      next = arrays_state(names, positions, velocities, intervals, keep_others);
    } catch (const Error& e) {
      error = e.what();
    }
    commit(std::move(next), error);
  }

  static std::string tracked_error(const TrackedResult& r) {
    switch (r.error) {
      case SensedError::None: return "";
      case SensedError::NoSnapshot: return "tracked objects: no list published yet";
      case SensedError::Stale: return "tracked objects: the list is older than its max_age";
      case SensedError::FromFuture: return "tracked objects: captured after now (the clocks disagree)";
      case SensedError::NoStopTime:
        return "tracked objects: a moving object needs a stop time, and a joint is given without a velocity: pass horizon";
      case SensedError::NonFinite: return "tracked objects: the time, stop time or growth is not finite";
    }
    return "tracked objects: unusable";
  }

  CycleOutcome cycle(const std::optional<py::dict>& state, const CycleOptions& options, std::optional<double> now) {
    if (state) set_state(*state);
    CycleOutcome out{model_, CycleResult{}, {}, std::vector<DistanceResult>(model_->pairs().size()),
                     std::vector<int>(model_->pairs().size()),
                     std::vector<std::pair<int, int>>(model_->pairs().size()), {},
                     std::numeric_limits<double>::infinity(), {}, {},
                     std::numeric_limits<double>::infinity()};
    {
      // The GIL is released first and re-taken only after the lock is dropped, so no
      // thread ever waits for the GIL while holding the lock.
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      std::string cloud_error;
      if (!state_error_.empty()) {
        out.error = state_error_;  // CycleResult{} is already Stop
      } else if (world_) {
        SensedOptions sensed = sensed_;
        if (now) sensed.now = *now;
        out.result = run_cycle(*model_, state_, ws_, *world_, *sws_, options, sensed);
        if (out.result.error != StateError::None) out.error = describe_error(*model_, out.result);
        else cloud_error = describe_error(*model_, *world_, sws_->result());
      } else {
        out.result = run_cycle(*model_, state_, ws_, options);
        if (out.result.error != StateError::None) out.error = describe_error(*model_, out.result);
      }
      if (tracked_ && out.result.error == StateError::None) {
        SensedOptions t = tracked_options_;
        if (now) t.now = *now;
        const TrackedResult& tr = update_tracked(*model_, state_, ws_, *tracked_, *tws_, t);
        if (tr.verdict == Verdict::Stop) out.result.verdict = Verdict::Stop;
        if (tr.error != SensedError::None && cloud_error.empty()) cloud_error = tracked_error(tr);
        out.tracked.assign(tws_->pairs().begin(), tws_->pairs().end());
        out.tracked_names = tracked_names_;
        out.tracked_min_distance = tr.min_distance;
      }
      last_ = out.result;
      last_error_ = out.error;
      has_cycle_ = true;
      all_swept_ = false;
      if (out.error.empty()) {
        for (const PairIndex p : indices<PairIndex>(out.distances.size())) {
          out.distances[p] = ws_.pairs()[p].distance;
          out.frames[p] = ws_.distance_frame(p);
          out.subdivision[p] = {ws_.pairs()[p].subdivision_boxes, ws_.pairs()[p].subdivision_depth};
        }
        if (world_) {
          out.cloud.assign(sws_->pairs().begin(), sws_->pairs().end());
          out.cloud_min_distance = sws_->result().min_distance;
        }
        out.error = cloud_error;  // the cloud or the tracked list could not be used: the verdict is Stop
      }
    }
    if (!out.error.empty() && out.cloud.empty() && out.tracked.empty()) out.distances.clear();
    return out;
  }

  // The speed-scaling query on the current state, warm-started from the last call.
  py::dict speed_scale(const std::optional<py::dict>& state, const SpeedScalingOptions& options) {
    if (state) set_state(*state);
    SpeedScalingResult r;
    std::string error;
    bool sensed = false;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      if (world_ || tracked_) {
        sensed = true;
      } else if (!state_error_.empty()) {
        error = state_error_;  // SpeedScalingResult{} is already Stop
      } else {
        r = kinsweep::speed_scale(*model_, state_, ws_, scaler_, options);
        if (r.error != StateError::None) error = describe_error(*model_, r.cycle);
      }
      if (!sensed) has_cycle_ = false;  // the workspace holds the search's last cycle, not a cycle()'s
    }
    require(!sensed, "Monitor.speed_scale: checks the model's own pairs; call clear_point_cloud() and "
                     "clear_tracked_objects() first");
    py::dict out;
    out["scale"] = r.scale;
    out["verdict"] = r.verdict == Verdict::Stop ? "stop" : "safe";
    out["stop"] = r.verdict == Verdict::Stop;
    out["cycles"] = r.cycles;
    out["full_cycles"] = r.full_cycles;
    out["pair_checks"] = r.pair_checks;
    out["ramp"] = r.ramp;
    out["out_of_budget"] = r.out_of_budget;
    out["min_distance"] = r.cycle.min_distance;
    out["error"] = error.empty() ? py::object(py::none()) : py::str(error);
    return out;
  }

  void reset_speed_scale() {
    std::lock_guard<std::mutex> lock(mutex_);
    scaler_.reset();
  }

  // Points: (N, 3) float64, C-contiguous, read in place (no copy) while the GIL is released.
  void set_point_cloud(const py::array& points, const std::optional<std::string>& frame,
                       const std::optional<py::array>& pose, double point_radius, double speed, double resolution,
                       std::optional<double> capture_time, std::optional<double> age, bool self_filter,
                       double self_padding, std::optional<double> horizon, double max_age) {
    const std::string where = "set_point_cloud";
    require(points.dtype().is(py::dtype::of<double>()),
            where + ": points: expected a float64 array (np.asarray(points, dtype=np.float64)), got dtype " +
                std::string(py::str(points.dtype())));
    require(points.ndim() == 2 && points.shape(1) == 3, where + ": points: expected shape (N, 3), got " + shape_of(points));
    require(points.flags() & py::array::c_style,
            where + ": points: expected a C-contiguous array (np.ascontiguousarray(points))");
    require(!(capture_time && age), where + ": give capture_time or age, not both");
    SensorSpec spec;
    spec.name = "cloud";
    spec.frame = frame ? *frame : model_->frames()[0].name;
    if (pose) {
      const py::array_t<double, py::array::c_style | py::array::forcecast> m(*pose);
      require(m.ndim() == 2 && m.shape(0) == 4 && m.shape(1) == 4, where + ": pose: expected a 4x4 matrix, got " + shape_of(m));
      Eigen::Matrix4d X;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) X(r, c) = m.at(r, c);
      spec.X_frame_sensor.matrix() = X;
    }
    spec.cells.point_radius = point_radius;
    spec.cells.resolution = resolution;
    spec.obstacle_speed = speed;
    spec.self_filter = self_filter;
    spec.self_padding = self_padding;
    spec.max_age = max_age;
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
    const std::span<const Vec3> p_sensor(reinterpret_cast<const Vec3*>(points.data()), static_cast<std::size_t>(points.shape(0)));
    auto world = std::make_unique<SensedWorld>(*model_, std::vector<SensorSpec>{spec});  // throws naming the field
    auto sws = std::make_unique<SensedWorkspace>(*world, ws_);
    SensedOptions sensed;
    sensed.horizon = horizon ? *horizon : std::numeric_limits<double>::quiet_NaN();
    if (!capture_time) sensed.now = age ? *age : 0.0;  // capture at 0, seen `age` later
    State capture;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      require(state_error_.empty(), where + ": the monitor holds no valid state (" + state_error_ + ")");
      capture = state_;
    }
    {
      py::gil_scoped_release release;
      world->feed(0).ingest(p_sensor, capture, capture_time ? *capture_time : 0.0);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    sws_ = std::move(sws);
    world_ = std::move(world);
    sensed_ = sensed;
  }

  // objects: a list of dicts {points (n, 3), radius, velocity (3,), velocity_error, name}.
  void set_tracked_objects(const py::list& objects, std::optional<double> capture_time, std::optional<double> age,
                           std::optional<double> horizon, double max_age) {
    const std::string where = "set_tracked_objects";
    require(!(capture_time && age), where + ": give capture_time or age, not both");
    std::vector<TrackedObject> list;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const std::string at = where + ": objects[" + std::to_string(i) + "]";
      require(py::isinstance<py::dict>(objects[i]), at + ": expected a dict");
      const py::dict d = objects[i].cast<py::dict>();
      require(d.contains("points"), at + ": 'points' is missing");
      for (const auto& item : d) {
        const std::string key = py::str(item.first);
        require(key == "points" || key == "radius" || key == "velocity" || key == "velocity_error" || key == "name",
                at + ": unknown key '" + key + "'");
      }
      TrackedObject o;
      o.name = d.contains("name") ? py::str(d["name"]).cast<std::string>() : "object" + std::to_string(i);
      o.shape.points = points_arg(d["points"].cast<Array>(), at + ".points");
      o.shape.radius = d.contains("radius") ? d["radius"].cast<double>() : 0.0;
      if (d.contains("velocity")) {
        const std::vector<Vec3> v = points_arg(d["velocity"].cast<Array>(), at + ".velocity");
        require(v.size() == 1, at + ".velocity: expected 3 values");
        o.velocity = v[0];
      }
      o.velocity_error = d.contains("velocity_error") ? d["velocity_error"].cast<double>() : 0.0;
      names.push_back(o.name);
      list.push_back(std::move(o));
    }
    TrackerSpec spec;
    spec.name = where;
    spec.max_objects = std::max<std::size_t>(1, list.size());
    for (const TrackedObject& o : list) spec.max_points = std::max(spec.max_points, o.shape.points.size());
    spec.max_age = max_age;
    auto tracked = std::make_unique<TrackedWorld>(*model_, spec);  // throws naming the field
    tracked->publish(list, capture_time ? *capture_time : 0.0);     // validates every object, naming it
    auto tws = std::make_unique<TrackedWorkspace>(*tracked, ws_);
    SensedOptions options;
    options.horizon = horizon ? *horizon : std::numeric_limits<double>::quiet_NaN();
    if (!capture_time) options.now = age ? *age : 0.0;  // captured at 0, seen `age` later
    std::lock_guard<std::mutex> lock(mutex_);
    tws_ = std::move(tws);
    tracked_ = std::move(tracked);
    tracked_names_ = std::move(names);
    tracked_options_ = options;
  }

  void clear_tracked_objects() {
    std::lock_guard<std::mutex> lock(mutex_);
    tws_.reset();
    tracked_.reset();
    tracked_names_.clear();
  }

  void clear_point_cloud() {
    std::lock_guard<std::mutex> lock(mutex_);
    sws_.reset();
    world_.reset();
  }

  py::dict point_cloud_info() {
    std::lock_guard<std::mutex> lock(mutex_);
    require(world_ != nullptr, "point_cloud_info: no point cloud set");
    py::dict out;
    out["frame"] = model_->frame(world_->attached_frame(0)).name;
    out["check_frame"] = model_->frame(world_->check_frame(0)).name;
    py::list bodies;
    for (const BodyIndex b : world_->checked_bodies(0)) bodies.append(model_->body(b).name);
    out["checked_bodies"] = bodies;
    return out;
  }

  py::list volumes(py::handle body) {
    std::lock_guard<std::mutex> lock(mutex_);
    require_volumes("Monitor.volumes");
    const BodyIndex b = body_index(body);
    const auto path = model_->body_path(b);
    py::list out;
    const Workspace& all = all_volumes();
    for (int level = 0; level < all.levels(b); ++level) {
      const SschView v = all.volume(b, level);
      out.append(py::make_tuple(model_->frame(path[static_cast<std::size_t>(level)]).name, v.radius, points_array(v.points)));
    }
    return out;
  }

  py::tuple volume(py::handle body, const std::optional<std::string>& frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    require_volumes("Monitor.volume");
    const BodyIndex b = body_index(body);
    const auto path = model_->body_path(b);
    const Workspace& all = all_volumes();
    int level = all.levels(b) - 1;  // root
    if (frame) {
      level = -1;
      for (int l = 0; l < all.levels(b); ++l)
        if (model_->frames()[path[l]].name == *frame) level = l;
      if (level < 0)
        throw Error("Monitor.volume: body '" + model_->bodies()[b].name + "': frame '" + *frame +
                    "' is not on its path to the root");
    }
    const SschView v = all.volume(b, level);
    return py::make_tuple(v.radius, points_array(v.points));
  }

  // Static distances and their gradients (docs/jacobians.md) at the state's configuration,
  // or at q (read in place when float64 and C-contiguous).
  py::dict distance_jacobians(const std::optional<py::dict>& state, const std::optional<Array>& q, bool refined,
                              double refine_below) {
    const std::string where = "Monitor.distance_jacobians";
    require(!(state && q), where + ": give a state or q, not both");
    if (state) set_state(*state);
    if (q)
      require(q->ndim() == 1 && static_cast<std::size_t>(q->shape(0)) == configuration_size(*model_),
              where + ": q: expected shape (" + std::to_string(configuration_size(*model_)) + ",), got " + shape_of(*q));
    JacobianResult r;
    py::array_t<double> jacobian, distances, witness_a, witness_b, direction;
    py::array_t<bool> defined;
    py::list status;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!jws_) jws_ = std::make_unique<JacobianWorkspace>(*model_);  // throws for custom joints
      if (refined) require_volumes(where + "(refined=True)");
      require(q || state_error_.empty(), where + ": the monitor holds no valid state (" + state_error_ + ")");
      JacobianOptions options;
      options.refine_below = refine_below;
      if (refined) options.refined_in = &ws_;
      {
        py::gil_scoped_release release;
        r = q ? kinsweep::distance_jacobians(*model_, std::span<const double>(q->data(), static_cast<std::size_t>(q->shape(0))),
                                             *jws_, options)
              : kinsweep::distance_jacobians(*model_, state_, *jws_, options);
      }
      require(r.error == StateError::None, where + ": " + describe_error(*model_, r));
      const auto pairs = static_cast<py::ssize_t>(model_->pairs().size());
      const auto n = static_cast<py::ssize_t>(jws_->coordinates());
      jacobian = py::array_t<double>({pairs, n});
      std::copy(jws_->jacobian().begin(), jws_->jacobian().end(), jacobian.mutable_data());
      distances = py::array_t<double>(pairs);
      defined = py::array_t<bool>(pairs);
      witness_a = py::array_t<double>({pairs, py::ssize_t{3}});
      witness_b = py::array_t<double>({pairs, py::ssize_t{3}});
      direction = py::array_t<double>({pairs, py::ssize_t{3}});
      for (py::ssize_t p = 0; p < pairs; ++p) {
        const PairJacobian& pj = jws_->pairs()[static_cast<std::size_t>(p)];
        distances.mutable_at(p) = pj.distance;
        defined.mutable_at(p) = pj.status == JacobianStatus::Defined;
        for (py::ssize_t k = 0; k < 3; ++k) {
          witness_a.mutable_at(p, k) = pj.p_root_a[k];
          witness_b.mutable_at(p, k) = pj.p_root_b[k];
          direction.mutable_at(p, k) = pj.n_root_ba[k];
        }
        status.append(to_string(pj.status));
      }
    }
    py::dict out;
    out["coordinates"] = configuration_names(*model_);
    out["jacobian"] = jacobian;
    out["distances"] = distances;
    out["defined"] = defined;
    out["status"] = status;
    out["witness_a"] = witness_a;
    out["witness_b"] = witness_b;
    out["direction"] = direction;
    return out;
  }

  // Swept distances and their gradients in the inputs' positions and velocities
  // (docs/jacobians.md#swept-distances), for the last cycle's volumes.
  py::dict swept_distance_jacobians(double refine_below) {
    const std::string where = "Monitor.swept_distance_jacobians";
    py::array_t<double> d_position, d_velocity, distances;
    py::array_t<bool> defined, is_cycle;
    py::list status, inputs;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      require_volumes(where);
      if (!sjws_) sjws_ = std::make_unique<SweptJacobianWorkspace>(*model_, ws_);
      SweptJacobianOptions options;
      options.refine_below = refine_below;
      SweptJacobianResult r;
      {
        py::gil_scoped_release release;
        r = kinsweep::swept_distance_jacobians(*model_, state_, ws_, *sjws_, options);
      }
      require(r.error == StateError::None, where + ": " + describe_error(*model_, r));
      const auto pairs = static_cast<py::ssize_t>(model_->pairs().size());
      const auto n = static_cast<py::ssize_t>(sjws_->inputs());
      d_position = py::array_t<double>({pairs, n});
      d_velocity = py::array_t<double>({pairs, n});
      distances = py::array_t<double>(pairs);
      defined = py::array_t<bool>(pairs);
      is_cycle = py::array_t<bool>(pairs);
      for (py::ssize_t p = 0; p < pairs; ++p) {
        const PairIndex pair(static_cast<int>(p));
        const SweptPairJacobian& pj = sjws_->pairs()[static_cast<std::size_t>(p)];
        std::copy_n(sjws_->d_position(pair).data(), n, d_position.mutable_data(p, 0));
        std::copy_n(sjws_->d_velocity(pair).data(), n, d_velocity.mutable_data(p, 0));
        distances.mutable_at(p) = pj.distance;
        defined.mutable_at(p) = pj.status == JacobianStatus::Defined;
        is_cycle.mutable_at(p) = pj.is_cycle_distance;
        status.append(to_string(pj.status));
      }
      for (const Input& input : model_->inputs()) inputs.append(input.name);
    }
    py::dict out;
    out["inputs"] = inputs;
    out["d_position"] = d_position;
    out["d_velocity"] = d_velocity;
    out["distances"] = distances;
    out["defined"] = defined;
    out["is_cycle_distance"] = is_cycle;
    out["status"] = status;
    return out;
  }

  py::object sweep_json() {
    std::lock_guard<std::mutex> lock(mutex_);
    require_volumes("Monitor.sweep_json");
    nlohmann::json doc = sweep_to_json(*model_, all_volumes(), ws_, last_);
    if (world_ && sws_->snapshot(0)) doc["environment"] = environment_to_json(*model_, *world_, *sws_);
    return from_json(doc);
  }

 private:
  // Installs a new state, or on error the null state plus the error: every cycle then
  // gives STOP with that message until a valid state is set, so a caught exception
  // cannot leave an old state in use.
  void commit(State next, const std::string& error) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error.empty()) {
        state_ = std::move(next);
        state_error_.clear();
      } else {
        state_ = State::null(*model_);
        state_error_ = error;
      }
    }
    if (!error.empty()) throw Error(error);
  }

  State arrays_state(const std::vector<std::string>& names, const std::optional<Array>& positions,
                     const std::optional<Array>& velocities, const std::optional<Array>& intervals,
                     bool keep_others) {
    const std::string where = "set_arrays";
    const auto n = static_cast<py::ssize_t>(names.size());
    require(!(intervals && (positions || velocities)),
            where + ": give either intervals or positions/velocities, not both");
    require(intervals || positions || velocities, where + ": give positions and/or velocities, or intervals");
    const auto check_shape = [&](const std::optional<Array>& a, const char* what, bool pairs) {
      if (!a) return;
      const bool ok = pairs ? a->ndim() == 2 && a->shape(0) == n && a->shape(1) == 2 : a->ndim() == 1 && a->shape(0) == n;
      require(ok, where + ": " + what + ": expected shape (" + std::to_string(n) + (pairs ? ", 2)" : ",)") +
                      " for " + std::to_string(n) + " names, got " + shape_of(*a));
    };
    check_shape(positions, "positions", false);
    check_shape(velocities, "velocities", false);
    check_shape(intervals, "intervals", true);

    State state;
    if (keep_others) {
      std::lock_guard<std::mutex> lock(mutex_);
      state = state_error_.empty() ? state_ : State::null(*model_);
    } else {
      state = State::null(*model_);
    }
    std::vector<bool> seen(model_->inputs().size(), false);
    for (py::ssize_t k = 0; k < n; ++k) {
      const std::string& name = names[static_cast<std::size_t>(k)];
      const std::string joint = where + ": joint '" + name + "'";
      const auto i = model_->find_input(name);
      if (i < 0) {
        require(model_->find_joint(name) < 0, joint + ": is a mimic or internal joint; set its master instead");
        throw Error(joint + ": unknown joint");
      }
      const Input& input = model_->input(i);
      require(input.kind == InputKind::OneDof, joint + ": is a " +
                                                   std::string(input.kind == InputKind::Planar ? "planar" : "floating") +
                                                   " joint; set it with set_state");
      require(!seen[static_cast<std::size_t>(i)], joint + ": given twice");
      seen[static_cast<std::size_t>(i)] = true;
      // Values are taken as given: NaN, infinities and inverted intervals are refused by
      // the cycle itself (verdict STOP, CycleResult.error naming the joint).
      InputState& s = state.inputs[static_cast<std::size_t>(i)];
      s = InputState{};
      if (intervals) {
        s.mode = InputState::Mode::Interval;
        s.interval = {intervals->at(k, 0), intervals->at(k, 1)};
      } else {
        s.mode = InputState::Mode::PositionVelocity;
        s.position = positions ? positions->at(k) : 0.0;
        s.velocity = velocities ? velocities->at(k) : 0.0;
      }
    }
    return state;
  }

  // Every frame's volume of the last cycle (the caller holds mutex_ and has checked
  // require_volumes): swept once per cycle, under that cycle's motions.
  const Workspace& all_volumes() {
    if (!all_swept_) {
      std::copy(ws_.motions().begin(), ws_.motions().end(), all_.motions().begin());
      sweep(*model_, all_);
      all_swept_ = true;
    }
    return all_;
  }

  void require_volumes(const std::string& where) const {
    require(has_cycle_, where + ": no cycle has run yet; call cycle() first");
    require(last_error_.empty(), where + ": the last cycle had an invalid state (" + last_error_ + ")");
  }

  BodyIndex body_index(py::handle body) const {
    const int count = static_cast<int>(model_->bodies().size());
    if (PyIndex_Check(body.ptr()) && !PyBool_Check(body.ptr())) {  // int, numpy integers
      const Py_ssize_t b = PyNumber_AsSsize_t(body.ptr(), PyExc_OverflowError);
      if (b == -1 && PyErr_Occurred()) throw py::error_already_set();
      require(b >= 0 && b < count, "body index " + std::to_string(b) + " out of range [0, " +
                                       std::to_string(count) + ")");
      return BodyIndex(static_cast<int>(b));
    }
    require(PyUnicode_Check(body.ptr()), "body: expected a body name or index");
    const std::string name = body.cast<std::string>();
    const BodyIndex b = model_->find_body(name);
    require(b.is_valid(), "model '" + model_->name() + "': unknown body '" + name + "'");
    return b;
  }

  std::shared_ptr<Model> model_;
  Workspace ws_;
  Workspace all_;          // every frame, for volumes() and sweep_json()
  bool all_swept_ = false;  // all_ holds the last cycle's volumes
  State state_;
  SpeedScalingWorkspace scaler_;  // speed_scale's scratch state and warm start
  std::unique_ptr<JacobianWorkspace> jws_;  // distance_jacobians, made on first use
  std::unique_ptr<SweptJacobianWorkspace> sjws_;  // swept_distance_jacobians, made on first use
  std::string state_error_;  // non-empty: the last set_state/set_arrays failed
  CycleResult last_;
  std::string last_error_;
  bool has_cycle_ = false;
  std::unique_ptr<SensedWorld> world_;  // set_point_cloud
  std::unique_ptr<SensedWorkspace> sws_;
  SensedOptions sensed_;
  std::unique_ptr<TrackedWorld> tracked_;  // set_tracked_objects
  std::unique_ptr<TrackedWorkspace> tws_;
  std::vector<std::string> tracked_names_;
  SensedOptions tracked_options_;
  std::mutex mutex_;  // guards everything above against concurrent calls on one monitor
};

// The cycle keywords of cycle() and speed_scale() as CycleOptions.
CycleOptions cycle_options(double budget_us, int max_refinements, double refine_below, int subdivide,
                           int subdivide_cycle, bool verdict_only) {
  CycleOptions o{.budget_us = budget_us, .max_refinements = max_refinements, .refine_below = refine_below};
  o.verdict_only = verdict_only;
  o.subdivision.max_boxes = subdivide;
  o.subdivision.max_boxes_per_cycle = subdivide_cycle;
  return o;
}

}  // namespace

void bind_monitor(py::module_& m) {
  py::class_<CycleOutcome>(m, "CycleResult", R"doc(The outcome of one Monitor.cycle(). It does not change when the monitor runs again.

The verdict is 'stop' when some pair's distance (or certified lower bound) is at most
the model's safety distance, and also whenever the state was invalid: then `error`
holds the message naming the joint, and `pairs` is empty.
)doc")
      .def_property_readonly(
          "verdict", [](const CycleOutcome& c) { return c.result.verdict == Verdict::Stop ? "stop" : "safe"; },
          "'safe' or 'stop'.")
      .def_property_readonly(
          "stop", [](const CycleOutcome& c) { return c.result.verdict == Verdict::Stop; }, "True when the robot must brake.")
      .def_property_readonly(
          "error", [](const CycleOutcome& c) { return c.error.empty() ? py::object(py::none()) : py::str(c.error); },
          "None, or why the state could not be used (the verdict is then 'stop').")
      .def_property_readonly(
          "min_distance", [](const CycleOutcome& c) { return c.result.min_distance; },
          "Smallest pair distance [m] (inf without pairs; 0 when the state was invalid).")
      .def_property_readonly(
          "closest_pair",
          [](const CycleOutcome& c) {
            return c.result.closest_pair < 0 || !c.error.empty() ? py::object(py::none())
                                                                  : py::int_(c.result.closest_pair);
          },
          "Index into `pairs` (and Model.pairs) of the nearest pair, or None.")
      .def_property_readonly(
          "closest",
          [](const CycleOutcome& c) {
            return c.result.closest_pair < 0 || !c.error.empty()
                       ? py::object(py::none())
                       : py::object(c.pair(static_cast<std::size_t>(c.result.closest_pair)));
          },
          "The entry of `pairs` of the nearest pair, or None.")
      .def_property_readonly(
          "pairs_converged", [](const CycleOutcome& c) { return c.result.pairs_converged; },
          "Number of pairs with an exact distance.")
      .def_property_readonly(
          "pairs_bounded", [](const CycleOutcome& c) { return c.result.pairs_bounded; },
          "Number of pairs whose distance is only a certified lower bound.")
      .def_property_readonly(
          "pairs_subdivided", [](const CycleOutcome& c) { return c.result.pairs_subdivided; },
          "Number of stopping pairs refined by subdivision (cycle(subdivide=...)).")
      .def_property_readonly(
          "subdivision_boxes", [](const CycleOutcome& c) { return c.result.subdivision_boxes; },
          "Sub-boxes swept by the subdivision this cycle.")
      .def_property_readonly(
          "pairs",
          [](const CycleOutcome& c) {
            py::list out;
            for (const PairIndex p : indices<PairIndex>(c.distances.size())) out.append(c.pair(p));
            return out;
          },
          R"doc(Every checked pair, in Model.pairs order, as a dict:
a, b (body names), frame (the frame the distance was measured in: the common frame,
or the frame below a mobile base for a lifted pair, docs/realtime.md), distance [m]
(the certified lower bound when lower_bound_only), witness_a, witness_b (closest
points, numpy (3,), in `frame`), direction (unit, from a towards b; zero on overlap),
status ('converged', 'overlap'; or, when distance is only a certified lower bound:
'iteration_limit', or 'lower_bound_only' for a pair not refined this cycle, whose
witnesses are then from an earlier cycle), lower_bound_only, and subdivision_boxes,
subdivision_depth (the sub-boxes and deepest halving of cycle(subdivide=...); 0: not
subdivided; the distance is then the subdivision's, in the common frame).
Built on each access.)doc")
      .def_property_readonly(
          "distances",
          [](const CycleOutcome& c) {
            py::array_t<double> out(static_cast<py::ssize_t>(c.distances.size()));
            auto d = out.mutable_unchecked<1>();
            for (const PairIndex p : indices<PairIndex>(c.distances.size())) d(static_cast<py::ssize_t>(p)) = reported(c.distances[p]);
            return out;
          },
          "Pair distances [m] as a numpy array, in Model.pairs order (empty when the state was invalid).")
      .def_property_readonly(
          "cloud_pairs",
          [](const CycleOutcome& c) {
            py::list out;
            for (std::size_t k = 0; k < c.cloud.size(); ++k) out.append(c.cloud_pair(k));
            return out;
          },
          R"doc(With a point cloud (Monitor.set_point_cloud): one dict per checked body, its nearest
grown obstacle: body, frame (the check frame: the root, or below a mobile base the
frame before its braking joint; docs/sensed-world.md), distance [m] (certified lower
bound; 0 where the body reaches an obstacle; inf for an empty cloud),
lower_bound_only, witness_body, witness_cloud (numpy (3,), in `frame`), inflation [m]
(the obstacles' growth). Empty without a cloud.)doc")
      .def_property_readonly(
          "cloud_min_distance", [](const CycleOutcome& c) { return c.cloud_min_distance; },
          "Smallest cloud distance [m] (inf without a cloud or obstacle).")
      .def_property_readonly(
          "tracked_pairs",
          [](const CycleOutcome& c) {
            py::list out;
            for (std::size_t k = 0; k < c.tracked.size(); ++k) out.append(c.tracked_pair(k));
            return out;
          },
          R"doc(Every (tracked object, moving body) pair of set_tracked_objects, as a dict: object,
body (names), frame (the root), distance [m] between the body's swept volume and
everything the object can reach until standstill, lower_bound_only. Empty without
tracked objects.)doc")
      .def_property_readonly(
          "tracked_min_distance", [](const CycleOutcome& c) { return c.tracked_min_distance; },
          "Smallest tracked-object distance [m] (inf without tracked objects).")
      .def("__repr__", [](const CycleOutcome& c) {
        std::string s = "<kinsweep.CycleResult ";
        s += c.result.verdict == Verdict::Stop ? "stop" : "safe";
        if (!c.error.empty()) return s + ": " + c.error + ">";
        return s + ", min_distance " + std::to_string(c.result.min_distance) + ", " +
               std::to_string(c.distances.size()) + " pairs>";
      });

  py::class_<Monitor>(m, "Monitor", R"doc(A collision monitor for one model: the preallocated workspace (every swept volume,
the pair table and the distance warm starts) and the current state.

Use one Monitor per thread (calls on one monitor are serialised by a lock). Per
cycle: set the state (set_state or set_arrays), then cycle(). After a cycle,
volumes() and sweep_json() show the swept volumes of that cycle.

Invalid states: set_state and set_arrays raise kinsweep.Error for malformed input
(unknown joints or keys, wrong shapes, and in set_state also NaN, infinite values
and inverted intervals); the monitor then holds no usable state and every cycle()
returns verdict 'stop' with that message until a valid state is set. Values given
to set_arrays are not checked there: NaN, infinities and inverted intervals make
cycle() return verdict 'stop' with CycleResult.error naming the joint.
)doc")
      .def(py::init<std::shared_ptr<Model>, std::size_t>(), py::arg("model"), py::arg("max_points_per_volume") = WorkspaceOptions{}.max_points_per_volume,
           R"doc(Args:
    model: a kinsweep.Model (kept alive by the monitor).
    max_points_per_volume: most points a swept volume keeps; larger sets are reduced
        conservatively (extreme points kept, radius grown). 0: no cap, else >= 4.
Raises kinsweep.Error when the model's worst case needs too many points.
)doc")
      .def_property_readonly("model", &Monitor::model, "The monitored kinsweep.Model.")
      .def("set_state", &Monitor::set_state, py::arg("state"), R"doc(Sets the state from a dict with the structure of STATE.json (docs/state-file.md):
{'joints': {'elbow': {'position': 0.3, 'velocity': 1.2},
            'wrist': {'interval': [-0.1, 0.2]},
            'base':  {'pose': [x, y, yaw], 'velocity': [v, omega]}}}.
Joints not listed are at 0 with no motion. Values may be Python or numpy numbers,
lists, tuples or numpy arrays.
Raises kinsweep.Error naming the joint and key on unknown joints or keys, values
that are not numbers, NaN or infinite values and inverted intervals.
)doc")
      .def("set_arrays", &Monitor::set_arrays, py::arg("names"), py::arg("positions") = py::none(),
           py::arg("velocities") = py::none(), py::arg("intervals") = py::none(), py::arg("keep_others") = false,
           R"doc(Sets 1-DOF joints from numpy arrays.

Args:
    names: the 1-DOF joint (input) names.
    positions, velocities: arrays of shape (n,) [rad, rad/s or m, m/s]; the interval
        follows from the joint's braking model and is clipped to its limits. A
        missing one is 0.
    intervals: array of shape (n, 2) of explicit [lo, hi] coordinate intervals,
        instead of positions/velocities.
    keep_others: keep the current state of the joints not named (default: they
        are at 0 with no motion).
Raises kinsweep.Error on unknown, repeated or non-1-DOF names and wrong shapes.
The values themselves are checked by cycle() (see the class documentation).
)doc")
      .def(
          "cycle",
          [](Monitor& self, const std::optional<py::dict>& state, double budget_us, int max_refinements,
             double refine_below, int subdivide, int subdivide_cycle, bool every_pair, bool verdict_only,
             std::optional<double> now) {
            CycleOptions o = cycle_options(budget_us, max_refinements, refine_below, subdivide, subdivide_cycle, verdict_only);
            o.recheck_every_lifted_pair = o.subdivide_every_stopping_pair = every_pair;
            return self.cycle(state, o, now);
          },
          py::arg("state") = py::none(), py::kw_only(), py::arg("budget_us") = 0.0, py::arg("max_refinements") = -1,
          py::arg("refine_below") = std::numeric_limits<double>::infinity(),
          py::arg("subdivide") = SubdivisionOptions{}.max_boxes,
          py::arg("subdivide_cycle") = SubdivisionOptions{}.max_boxes_per_cycle, py::arg("every_pair") = false,
          py::arg("verdict_only") = false, py::arg("now") = py::none(), R"doc(Runs one monitor cycle on the current state (first set_state(state) when a state
dict is given): braking intervals, swept volumes, pair distances, verdict.
The GIL is released while the cycle runs. Returns a kinsweep.CycleResult.

Every pair first gets a cheap certified lower bound, then pairs are refined to their
exact distance in order of increasing lower bound, until one of these limits
(defaults: none, every pair exact) is reached; the others keep their lower bound
(status 'lower_bound_only'). The verdict stays conservative either way.
    budget_us: wall-clock budget for the refinement [µs]; 0: none.
    max_refinements: most pairs refined; -1: all.
    refine_below: pairs whose lower bound exceeds this [m] are not refined.
    subdivide: pairs that would still stop have their joint intervals split into at
        most this many sub-boxes each (certified; docs/subdivision.md); 0: off.
    subdivide_cycle: most sub-boxes per cycle over all pairs (-1: no limit).
    every_pair: re-check and subdivide every stopping pair, not only until one
        confirms 'stop' (the verdict is the same; each pair's distance is then as
        tight as the cycle can make it, for reports and planners; it costs more).
    verdict_only: end the refinement at the first pair that settles 'stop' (not
        lifted, no subdivision); the pairs after it keep their lower bounds. The same
        verdict, a cheaper 'stop' cycle.
    now: the current time [s] on the clock of set_point_cloud's capture_time (default:
        the age given there, or time.monotonic()).
With a point cloud set, every checked body is also checked against it
(CycleResult.cloud_pairs); a cloud that cannot be used (too old, no stop time) gives
'stop' with CycleResult.error saying why.
)doc")
      .def(
          "speed_scale",
          [](Monitor& self, const std::optional<py::dict>& state, int max_cycles, double tolerance, double budget_us,
             double cycle_budget_us, int max_refinements, double refine_below, int subdivide, int subdivide_cycle,
             bool verdict_only, bool ramp, int pair_checks) {
            SpeedScalingOptions o;
            o.max_cycles = max_cycles;
            o.tolerance = tolerance;
            o.budget_us = budget_us;
            o.cycle = cycle_options(cycle_budget_us, max_refinements, refine_below, subdivide, subdivide_cycle, false);
            o.verdict_only = verdict_only;
            o.ramp = ramp;
            o.pair_checks = pair_checks;
            return self.speed_scale(state, o);
          },
          py::arg("state") = py::none(), py::kw_only(), py::arg("max_cycles") = SpeedScalingOptions{}.max_cycles,
          py::arg("tolerance") = SpeedScalingOptions{}.tolerance, py::arg("budget_us") = 0.0,
          py::arg("cycle_budget_us") = 0.0, py::arg("max_refinements") = -1,
          py::arg("refine_below") = std::numeric_limits<double>::infinity(),
          py::arg("subdivide") = SubdivisionOptions{}.max_boxes,
          py::arg("subdivide_cycle") = SubdivisionOptions{}.max_boxes_per_cycle,
          py::arg("verdict_only") = SpeedScalingOptions{}.verdict_only, py::arg("ramp") = SpeedScalingOptions{}.ramp,
          py::arg("pair_checks") = SpeedScalingOptions{}.pair_checks,
          R"doc(The largest fraction λ in [0, 1] of the state's velocities (every joint and the
vehicle's (v, omega), scaled together) from which braking is certified safe, found by
bisection (docs/speed-scaling.md). First set_state(state) when a state dict is given.
The GIL is released while it runs.

Returns a dict: scale (λ; certified; 0 on 'stop'), verdict ('safe', or 'stop' when no
λ evaluated was certified, not even 0, or the state is invalid), stop, cycles (λ
evaluated), full_cycles and pair_checks (what they took), ramp (scale holds for every
slower speed too), out_of_budget (a limit ended the search early; scale is still
certified), min_distance (a certified bound of the least distance at scale), error
(None, or the message naming the joint).
    max_cycles: most cycles evaluated (default 8: λ = 1, six halvings, λ = 0).
    tolerance: stop once the certified λ is this close to an uncertified one above it.
    budget_us: wall-clock budget of the search [µs]; 0: none. A cycle starts only
        when the longest one so far still fits in what is left.
    cycle_budget_us, max_refinements, refine_below, subdivide, subdivide_cycle:
        every cycle's options, as budget_us, ... of cycle().
    verdict_only: every cycle ends at the first pair that settles a STOP (default
        True): the uncertified λ cost less, and the λ found is the same.
    ramp: after λ = 1 judge each λ by braking from every fraction of it at once, so
        that pairs certified at a larger λ are not checked again (default True).
    pair_checks: a ramp λ with at most this many uncertified pairs checks them alone
        instead of running a full cycle (default 16).
The monitor keeps the last λ as the next call's warm start (reset_speed_scale()
forgets it). Afterwards call cycle() before volumes() or sweep_json(). Raises
kinsweep.Error with a point cloud or tracked objects set (it checks the model's pairs).
)doc")
      .def("reset_speed_scale", &Monitor::reset_speed_scale,
           "Forgets speed_scale()'s warm start: the next call searches from scratch.")
      .def("set_point_cloud", &Monitor::set_point_cloud, py::arg("points"), py::kw_only(), py::arg("frame") = py::none(),
           py::arg("pose") = py::none(), py::arg("point_radius") = 0.01, py::arg("speed") = 0.0,
           py::arg("resolution") = 0.02, py::arg("capture_time") = py::none(), py::arg("age") = py::none(),
           py::arg("self_filter") = true, py::arg("self_padding") = 0.02, py::arg("horizon") = py::none(),
           py::arg("max_age") = std::numeric_limits<double>::infinity(),
           R"doc(Sets the sensed point cloud every later cycle checks the robot against
(docs/sensed-world.md). The current state is the capture configuration.

Args:
    points: numpy array of shape (N, 3), dtype float64, C-contiguous, in the sensor's
        frame [m]; read in place, not copied. Other dtypes or layouts raise
        kinsweep.Error (convert with np.ascontiguousarray(p, dtype=np.float64)). NaN rows
        are dropped and counted.
    frame: the frame the sensor is attached to (default: the root).
    pose: 4x4 pose of the sensor in `frame` (maps sensor to frame coordinates); None:
        identity.
    point_radius: radius of each point [m] (sensor noise).
    speed: bound on the obstacles' speed [m/s] (ISO 13855: 1.6 walking, 2.0 hands).
    resolution: voxel edge of the obstacle cells [m].
    capture_time: capture time [s] on time.monotonic()'s clock (cycles then use
        time.monotonic(), or their `now`); or
    age: the cloud's fixed age at every later cycle [s] (default 0).
    self_filter, self_padding: drop points within self_padding [m] of the robot's
        checked bodies at the capture configuration.
    horizon: time to standstill [s] of joints given as intervals (needed with speed > 0).
    max_age: a cloud older than this [s] gives 'stop'.
Raises kinsweep.Error naming the field: unknown frame, NaN pose, bad shapes or dtypes.
)doc")
      .def("clear_point_cloud", &Monitor::clear_point_cloud, "Removes the point cloud: cycles check the pairs only.")
      .def("set_tracked_objects", &Monitor::set_tracked_objects, py::arg("objects"), py::kw_only(),
           py::arg("capture_time") = py::none(), py::arg("age") = py::none(), py::arg("horizon") = py::none(),
           py::arg("max_age") = std::numeric_limits<double>::infinity(),
           R"doc(Sets the tracked obstacles (people, carts) every later cycle checks the moving bodies
against, in the root frame (docs/sensed-world.md#tracked-objects). Each object, at
capture, is swept over [age, age + T_stop] with its velocity estimate and error bound.

Args:
    objects: a list of dicts: points ((n, 3) or (3,) [m], in the root frame), radius [m]
        (default 0), velocity ((3,) estimate [m/s], default 0), velocity_error (bound on
        |v - velocity| [m/s], default 0; a speed bound alone is velocity 0 with
        velocity_error = v_max, ISO 13855: 1.6 walking), name (default 'objectI').
    capture_time: capture time [s] on time.monotonic()'s clock; or
    age: the list's fixed age at every later cycle [s] (default 0).
    horizon: time to standstill [s] of joints given as intervals (needed for moving
        objects when the state has intervals).
    max_age: a list older than this [s] gives 'stop'.
Raises kinsweep.Error naming the object and field: bad shapes, NaN, negative radius.
)doc")
      .def("clear_tracked_objects", &Monitor::clear_tracked_objects, "Removes the tracked objects.")
      .def("point_cloud_info", &Monitor::point_cloud_info,
           "{'frame', 'check_frame', 'checked_bodies'} of the point cloud set. Raises kinsweep.Error without one.")
      .def("volumes", &Monitor::volumes, py::arg("body"), R"doc(The swept volumes of one body (name or index) after the last cycle, from its own
link frame (the static SSCH) down to the root: a list of (frame, radius, points)
with points a numpy array of shape (n, 3) in that frame [m]. The volume in frame F
includes the sweeps of every joint between the body and F, not F's own parent joint.
Raises kinsweep.Error before the first cycle and after a cycle with an invalid state.
)doc")
      .def("volume", &Monitor::volume, py::arg("body"), py::arg("frame") = py::none(), R"doc(One swept volume of a body after the last cycle, as (radius, points (n, 3)), in
`frame` (default: the root frame). Raises kinsweep.Error as volumes() does, and
when the frame is not on the body's path to the root.
)doc")
      .def("distance_jacobians", &Monitor::distance_jacobians, py::arg("state") = py::none(), py::kw_only(),
           py::arg("q") = py::none(), py::arg("refined") = false,
           py::arg("refine_below") = std::numeric_limits<double>::infinity(),
           R"doc(Every pair's exact static distance and its gradient over the configuration
(docs/jacobians.md), at the current state's configuration (1-DOF joints at their
position or interval midpoint, planar and floating joints at their pose), after
set_state(state) when a state dict is given, or at the configuration vector q.
The GIL is released while it runs.

Returns a dict of numpy arrays, rows in Model.pairs order:
    coordinates: the names of the configuration coordinates (a 1-DOF joint's name;
        '<planar>.x', '.y', '.theta'; '<floating>.x', '.y', '.z', '.roll', '.pitch',
        '.yaw'), the columns of `jacobian` and the layout of q.
    jacobian: (pairs, coordinates) ∂d/∂q [m/rad, m/m]; 0 for joints above a pair's
        common frame; NaN rows where the gradient is not defined.
    distances: (pairs,) the static SSCH distances [m] (0 on penetration, NaN where not
        computed).
    defined: (pairs,) bool, True where the gradient is defined.
    status: per pair 'defined', 'penetration', 'not_unique' (the closest points are not
        unique: parallel edges, an edge or face on a face), 'not_converged' or
        'not_computed'.
    witness_a, witness_b: (pairs, 3) the closest points on the two SSCHs, root frame.
    direction: (pairs, 3) unit direction from witness_b towards witness_a.
Keywords:
    q: (coordinates,) float64 configuration, instead of the state.
    refined: only the pairs the last cycle() refined (exact distance).
    refine_below: only pairs whose bounding spheres come this near [m].
Raises kinsweep.Error naming the joint for a NaN or infinite coordinate, for q of the
wrong shape, and for a model with custom joints.
)doc")
      .def("swept_distance_jacobians", &Monitor::swept_distance_jacobians, py::kw_only(),
           py::arg("refine_below") = std::numeric_limits<double>::infinity(),
           R"doc(Every pair's swept distance (its two bodies' volumes until standstill, in the
pair's common frame) and its derivative in every input's position and velocity
(docs/jacobians.md#swept-distances), for the volumes of the last cycle(). The state's
1-DOF inputs on a pair's path must be given by position and velocity. The GIL is
released while it runs.

Returns a dict of numpy arrays, rows in Model.pairs order:
    inputs: the input names, the columns of d_position and d_velocity.
    d_position: (pairs, inputs) ∂d/∂position [m/rad, m/m].
    d_velocity: (pairs, inputs) ∂d/∂velocity [m/(rad/s), s]; -d_velocity·δv is the
        clearance that slowing by δv buys, to first order. Rows are NaN where the
        gradient is not defined, 0 for inputs off the pair's path; a lifted pair's
        base (a planar or floating input) is held, NaN.
    distances: (pairs,) the swept distances [m] (NaN where not computed).
    is_cycle_distance: (pairs,) bool, True where the cycle reported this distance (not
        lifted, not subdivided).
    defined: (pairs,) bool.
    status: per pair 'defined', 'penetration', 'not_unique', 'not_converged', 'kink' (an
        interval, a radius or a braking reach at a change of form), 'unsupported' (a
        vehicle, location or orientation joint on the path, a reduced volume, or an
        input given as an interval) or 'not_computed'.
Keywords:
    refine_below: only pairs whose cycle distance is at most this [m].
Raises kinsweep.Error when no valid cycle has run.
)doc")
      .def("sweep_json", &Monitor::sweep_json, R"doc(The document `kinsweep sweep --json` prints for the last cycle, as a dict:
{'root', 'safety_distance', 'bodies': [{'name', 'link', 'volumes': [{'frame',
'radius', 'points'}]}], 'pairs': [{'a', 'b', 'frame', 'distance'}], 'stop'}.
Raises kinsweep.Error as volumes() does.
)doc");
}

}  // namespace kinsweep::python
