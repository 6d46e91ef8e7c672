// Free functions: braking intervals (docs/braking.md) and the exact SSCH distance
// (docs/distance.md).
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <vector>

#include "bindings.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/fitting/fit.hpp"
#include "kinsweep/joints/braking.hpp"

namespace kinsweep::python {

// (n, 3) or a single point (3,).
std::vector<Vec3> points_arg(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const std::string& where) {
  const bool single = a.ndim() == 1 && a.shape(0) == 3;
  require(single || (a.ndim() == 2 && a.shape(1) == 3 && a.shape(0) >= 1),
          where + ": expected an array of shape (n, 3) with n >= 1");
  const py::ssize_t n = single ? 1 : a.shape(0);
  std::vector<Vec3> points(static_cast<std::size_t>(n));
  const double* data = a.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    points[static_cast<std::size_t>(i)] = Vec3(data[3 * i], data[3 * i + 1], data[3 * i + 2]);
    require(points[static_cast<std::size_t>(i)].allFinite(),
            where + "[" + std::to_string(i) + "]: NaN or infinite value");
  }
  return points;
}

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::optional<Interval> interval_arg(py::handle value, const std::string& where) {
  if (value.is_none()) return std::nullopt;
  std::vector<double> v;
  try {
    v = value.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw Error(where + ": expected (lo, hi)");
  }
  require(v.size() == 2, where + ": expected (lo, hi)");
  return Interval{v[0], v[1]};
}



}  // namespace

void bind_functions(py::module_& m) {
  m.def(
      "braking_interval",
      [](double q, double v, double latency, double deceleration, double safety_factor, double position_uncertainty,
         double velocity_uncertainty, py::object limits, double latency_acceleration) {
        const JointBraking braking{.latency = latency,
                                   .deceleration = deceleration,
                                   .safety_factor = safety_factor,
                                   .position_uncertainty = position_uncertainty,
                                   .velocity_uncertainty = velocity_uncertainty,
                                   .latency_acceleration = latency_acceleration};
        const Interval i = braking_interval(q, v, braking, interval_arg(limits, "braking_interval: limits"));
        return py::make_tuple(i.lo, i.hi);
      },
      py::arg("q"), py::arg("v"), py::arg("latency") = 0.0, py::arg("deceleration") = 1.0,
      py::arg("safety_factor") = 1.0, py::arg("position_uncertainty") = 0.0, py::arg("velocity_uncertainty") = 0.0,
      py::arg("limits") = py::none(), py::arg("latency_acceleration") = 0.0, R"doc(Interval (lo, hi) of every position a 1-DOF joint can take from now until standstill.

The joint, at position q [rad or m] with velocity v [rad/s or m/s], keeps moving for
`latency` [s] (accelerating by at most `latency_acceleration`), then brakes with
deceleration / safety_factor [rad/s² or m/s²]; any true position within
q ± position_uncertainty and velocity within v ± velocity_uncertainty is covered.
Clipped to `limits` (lo, hi) when given. Derivation and proof: docs/braking.md.

Raises kinsweep.Error naming the parameter on non-finite or invalid values
(deceleration <= 0, safety_factor < 1, negative uncertainties or latency).
)doc");

  m.def(
      "vehicle_braking_intervals",
      [](double v, double omega, double latency, double linear_deceleration, double angular_deceleration,
         double safety_factor, double linear_velocity_uncertainty, double angular_velocity_uncertainty,
         double latency_linear_acceleration, double latency_angular_acceleration, double slip_speed,
         bool with_deviation) {
        const VehicleBraking braking{.latency = latency,
                                     .linear_deceleration = linear_deceleration,
                                     .angular_deceleration = angular_deceleration,
                                     .safety_factor = safety_factor,
                                     .linear_velocity_uncertainty = linear_velocity_uncertainty,
                                     .angular_velocity_uncertainty = angular_velocity_uncertainty,
                                     .latency_linear_acceleration = latency_linear_acceleration,
                                     .latency_angular_acceleration = latency_angular_acceleration,
                                     .slip_speed = slip_speed};
        const VehicleBrakingIntervals r = vehicle_braking_intervals(v, omega, braking);
        const py::tuple s = py::make_tuple(r.s.lo, r.s.hi), alpha = py::make_tuple(r.alpha.lo, r.alpha.hi);
        if (!with_deviation) return py::make_tuple(s, alpha);
        return py::make_tuple(s, alpha, r.deviation.path, r.deviation.heading);
      },
      py::arg("v"), py::arg("omega"), py::arg("latency") = 0.0, py::arg("linear_deceleration") = 1.0,
      py::arg("angular_deceleration") = 1.0, py::arg("safety_factor") = 1.0,
      py::arg("linear_velocity_uncertainty") = 0.0, py::arg("angular_velocity_uncertainty") = 0.0,
      py::arg("latency_linear_acceleration") = 0.0, py::arg("latency_angular_acceleration") = 0.0,
      py::arg("slip_speed") = 0.0, py::arg("with_deviation") = false, R"doc(Braking distance and heading-change intervals ((s_lo, s_hi), (alpha_lo, alpha_hi)) of
a vehicle with linear velocity v [m/s] and yaw rate omega [rad/s] under circular
braking (v and omega decrease proportionally). Every braking motion is
λ·(s', α') with s' in s, α' in alpha, λ in [0, 1] (eq. (21)); these are the 's'
and 'alpha' of a planar joint in STATE.json. Derivation: docs/braking.md.

With latency accelerations (the drive may change v and omega until the brake acts)
or slip_speed (the base slides off its arc at up to that speed until it stops) the
path strays from those arcs: with_deviation=True also returns path_deviation [m]
and heading_deviation [rad], the bound path_deviation + heading_deviation·rho on how
far a point at rho from the z axis strays (the monitor adds it to the volumes).

Raises kinsweep.Error naming the parameter on non-finite or invalid values.
)doc");

  m.def(
      "ssch_distance",
      [](const Array& points_a, double radius_a, const Array& points_b, double radius_b) {
        const std::vector<Vec3> a = points_arg(points_a, "ssch_distance: points_a");
        const std::vector<Vec3> b = points_arg(points_b, "ssch_distance: points_b");
        require(std::isfinite(radius_a) && radius_a >= 0, "ssch_distance: radius_a: must be finite and >= 0");
        require(std::isfinite(radius_b) && radius_b >= 0, "ssch_distance: radius_b: must be finite and >= 0");
        const DistanceResult d = ssch_distance(SschView{a, radius_a}, SschView{b, radius_b});
        py::dict out;
        out["distance"] = d.distance;
        out["witness_a"] = vec3_array(d.witness_a);
        out["witness_b"] = vec3_array(d.witness_b);
        out["direction"] = vec3_array(d.direction);
        out["status"] = status_name(d.status);
        out["core_distance"] = d.core_distance;
        out["lower_bound"] = d.lower_bound;
        out["iterations"] = d.iterations;
        return out;
      },
      py::arg("points_a"), py::arg("radius_a"), py::arg("points_b"), py::arg("radius_b"), R"doc(Exact distance between two sphere-swept convex hulls conv(points) ⊕ ball(radius)
given in one frame (GJK; no hull is built). Points: arrays of shape (n, 3) [m].

Returns a dict: distance (max(0, core_distance - radius_a - radius_b)), witness_a,
witness_b (closest points, numpy (3,)), direction (unit, from a towards b; zero when
the hulls overlap), status ('converged', 'overlap' or 'iteration_limit', when
distance is only the certified lower_bound), core_distance (between the hulls),
lower_bound, iterations.
Raises kinsweep.Error for empty, misshapen or non-finite input.
)doc");

  m.def(
      "fit_ssch",
      [](const Array& vertices, int max_points, const std::string& method) {
        const std::vector<Vec3> v = points_arg(vertices, "fit_ssch: vertices");
        require(method == "greedy" || method == "directions",
                "fit_ssch: method must be 'greedy' or 'directions', got '" + method + "'");
        FitOptions options;
        options.max_points = max_points;
        options.method = method == "greedy" ? FitOptions::Method::Greedy : FitOptions::Method::Directions;
        FitResult r;
        {
          py::gil_scoped_release release;
          r = fit_ssch(v, options);
        }
        py::dict out;
        out["points"] = points_array(r.ssch.points);
        out["radius"] = r.ssch.radius;
        out["hull_volume"] = r.hull_volume;
        out["ssch_volume_estimate"] = r.ssch_volume_estimate;
        return out;
      },
      py::arg("vertices"), py::arg("max_points") = 12, py::arg("method") = "greedy",
      R"doc(Conservative SSCH of at most max_points points containing every vertex (docs/fitting.md).
vertices: array (n, 3) [m], e.g. a mesh's vertices. method: 'greedy' (tightest) or
'directions' (fastest). Every vertex is checked exactly after fitting and the radius
grown where needed.

Returns a dict: points (numpy (m, 3), m <= max_points), radius, hull_volume,
ssch_volume_estimate. Raises kinsweep.Error for empty or non-finite input.
)doc");
}

}  // namespace kinsweep::python
