// The JSON contract of `kinsweep sweep --json` (docs/cli.md).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "kinsweep/monitor/distance_jacobian.hpp"
#include "kinsweep/monitor/swept_jacobian.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/sensed_world.hpp"

namespace kinsweep {

/// {"root", "safety_distance", "bodies": [{name, link, volumes: [{frame, radius, points}]}],
///  "pairs": [{a, b, frame, distance}], "stop"} for the cycle just run on `ws`.
nlohmann::json sweep_to_json(const Model& model, const Workspace& ws, const CycleResult& result);
/// The same, with the bodies' volumes read from `volumes` (swept under the same motions,
/// for example a VolumeSet::Every workspace) and the pairs from `pairs`, the cycle's.
nlohmann::json sweep_to_json(const Model& model, const Workspace& volumes, const Workspace& pairs,
                             const CycleResult& result);

/// Adds to every entry of doc["pairs"] (a sweep_to_json document of `model`) the pair's
/// static distance and its gradient after distance_jacobians (docs/jacobians.md):
/// "static_distance" [m] (null when not computed), "jacobian_status" ("defined",
/// "penetration", "not_unique", "not_converged", "not_computed") and "jacobian":
/// {coordinate name (configuration_names): ∂d/∂q} over the coordinates of the joints
/// between the pair's bodies and its common frame, or null unless "defined".
void add_jacobians_to_json(nlohmann::json& doc, const Model& model, const JacobianWorkspace& jws);

/// Adds to every entry of doc["pairs"] the pair's swept-distance gradient after
/// swept_distance_jacobians (docs/jacobians.md#swept-distances): "swept_jacobian_status"
/// (as "jacobian_status", and "kink", "unsupported") and "swept_jacobian":
/// {"position": {input: ∂d/∂position}, "velocity": {input: ∂d/∂velocity}} over the 1-DOF
/// inputs that move a joint between the pair's bodies and its common frame, or null
/// unless "defined"; "swept_distance_is_cycle": whether the gradient is of the distance
/// the cycle reported.
void add_swept_jacobians_to_json(nlohmann::json& doc, const Model& model, const SweptJacobianWorkspace& sjws);

/// The "environment" section of one sensor after a sensed cycle (docs/cli.md):
/// {"sensor", "frame" (attached), "check_frame", "points_in", "points_used", "non_finite",
///  "outside_region", "ground", "self_filtered", "cells", "point_radius", "resolution",
///  "tightness", "capture_inflation", "inflation", "age", "stop_time", "stop", "error"?,
///  "pairs": [{"body", "frame", "distance", "lower_bound_only", "witness_body",
///  "witness_cloud"}]}, one pair per checked body (its nearest obstacle), witnesses in
/// the pair's frame. A distance with no obstacle is null (infinite).
nlohmann::json environment_to_json(const Model& model, const SensedWorld& world, const SensedWorkspace& sws,
                                   int sensor = 0);

}  // namespace kinsweep
