// Braking and uncertainty intervals (Sec. III-B, step 1). Derivation and proof of
// conservativeness: docs/braking.md.
#pragma once

#include <optional>

#include "kinsweep/core/types.hpp"
#include "kinsweep/joints/joint_motion.hpp"

namespace kinsweep {

/// Braking model of one 1-DOF joint. Units: s, rad (or m), rad/s (m/s), rad/s² (m/s²).
struct JointBraking {
  /// Time from the measurement to the moment the brake acts; the joint keeps its
  /// velocity meanwhile.
  double latency = 0.0;
  /// Worst-case (smallest guaranteed) deceleration magnitude, > 0.
  double deceleration = 1.0;
  /// The deceleration used is deceleration / safety_factor (Sec. V uses 2). >= 1.
  double safety_factor = 1.0;
  /// Bounds on the measurement error of position and velocity (>= 0).
  double position_uncertainty = 0.0;
  double velocity_uncertainty = 0.0;
  /// Bound on |acceleration| during the latency (>= 0). 0 is the paper's model
  /// (constant velocity until the brake acts); a positive value also covers a
  /// controller that keeps accelerating the joint until the brake acts.
  double latency_acceleration = 0.0;
};

/// Braking model of a vehicle (planar) joint: circular braking, v and ω decrease
/// proportionally so the instantaneous centre of rotation stays fixed (Sec. III-C6).
struct VehicleBraking {
  double latency = 0.0;
  /// Worst-case linear [m/s²] and angular [rad/s²] deceleration magnitudes, > 0.
  double linear_deceleration = 1.0;
  double angular_deceleration = 1.0;
  double safety_factor = 1.0;
  /// Measurement error bounds on v [m/s] and ω [rad/s].
  double linear_velocity_uncertainty = 0.0;
  double angular_velocity_uncertainty = 0.0;
  /// Bounds on |dv/dt| [m/s²] and |dω/dt| [rad/s²] during the latency (>= 0). 0 is the
  /// paper's model ((v, ω) held until the brake acts); positive values also cover a drive
  /// that keeps accelerating the base until then. The path during the latency is then no
  /// arc; VehicleBrakingIntervals bounds how far it strays from the arcs the operations
  /// sweep (docs/braking.md#latency-acceleration-of-a-vehicle).
  double latency_linear_acceleration = 0.0;
  double latency_angular_acceleration = 0.0;
  /// Bound [m/s] (>= 0) on the speed at which the base slides off the arc its (v, ω)
  /// drive it on: side slip, wheel slip, from the measurement until (v, ω) reach 0. It
  /// moves the base without turning it, so every point strays by at most slip_speed times
  /// the stop time (docs/braking.md#slip). 0: the wheels hold.
  double slip_speed = 0.0;
};

/// Interval of every position the joint can take from now until standstill, when
/// braking starts after `latency` and decelerates at deceleration/safety_factor,
/// for any true position within q ± position_uncertainty and any true velocity
/// within v ± velocity_uncertainty; clipped to `limits` when given (an interval
/// wholly beyond a limit is extended to that limit instead, see docs/braking.md).
/// Throws Error naming the parameter on non-finite input or invalid parameters.
Interval braking_interval(double q, double v, const JointBraking& braking,
                          const std::optional<Interval>& limits = std::nullopt);

/// The derivatives of braking_interval()'s ends in the position q and the velocity v.
struct BrakingIntervalDerivative {
  double lo_q = 0.0, lo_v = 0.0;  ///< ∂lo/∂q, ∂lo/∂v
  double hi_q = 0.0, hi_v = 0.0;  ///< ∂hi/∂q, ∂hi/∂v
};

/// braking_interval()'s derivatives at (q, v), for the swept-distance Jacobians
/// (docs/jacobians.md#swept-distances). False where an end has a kink: a reach that
/// starts to grow from 0 (a joint at rest with no velocity uncertainty), or an end at a
/// limit; `out` then holds the derivatives of one side. Same preconditions as
/// try_braking_interval(); never throws.
bool braking_interval_derivative(double q, double v, const JointBraking& braking, const std::optional<Interval>& limits,
                                 BrakingIntervalDerivative& out) noexcept;

/// Braking distance and heading-change intervals of a vehicle moving with linear
/// velocity v [m/s] and yaw rate omega [rad/s], for eq. (21): every circular
/// braking motion is λ·(s', α') with (s', α') in s × alpha. With latency accelerations
/// or slip the true path strays from those arcs by at most `deviation` (0 without them).
struct VehicleBrakingIntervals {
  Interval s;
  Interval alpha;
  PathDeviation deviation;
};
VehicleBrakingIntervals vehicle_braking_intervals(double v, double omega, const VehicleBraking& braking);

/// The same two computations for the real-time cycle, which never throws: the braking
/// parameters must be valid (ModelBuilder refuses a model whose are not, so a built
/// Model's are), and q, v, omega finite (the cycle's state validation). False when the
/// result is not finite (a velocity too large for a finite braking distance).
bool try_braking_interval(double q, double v, const JointBraking& braking, const std::optional<Interval>& limits,
                          Interval& out) noexcept;
bool try_vehicle_braking_intervals(double v, double omega, const VehicleBraking& braking,
                                   VehicleBrakingIntervals& out) noexcept;

/// Certified bound on the time from the measurement until the joint stands still [s],
/// for any true velocity within v ± velocity_uncertainty: the latency, then the largest
/// speed reachable by then, (|v| + velocity_uncertainty + latency_acceleration·latency),
/// removed at deceleration/safety_factor. The motion braking_interval() covers ends by
/// then. Throws Error naming the parameter as braking_interval() does.
/// Proof: docs/sensed-world.md#stop-time.
double stop_time(double v, const JointBraking& braking);

/// The same for a vehicle braking circularly from (v, omega) (vehicle_braking_intervals):
/// latency + max(|v|'/a_lin, |omega|'/a_ang) at the largest |v|', |omega|' of the
/// uncertainty box, widened by the latency accelerations times the latency. Throws Error
/// as vehicle_braking_intervals() does.
double vehicle_stop_time(double v, double omega, const VehicleBraking& braking);

}  // namespace kinsweep
