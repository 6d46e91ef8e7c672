// The JSON contract of `kinsweep sweep --json` (docs/cli.md).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "kinsweep/monitor/monitor.hpp"

namespace kinsweep {

/// {"root", "safety_distance", "bodies": [{name, link, volumes: [{frame, radius, points}]}],
///  "pairs": [{a, b, frame, distance}], "stop"} for the cycle just run on `ws`.
nlohmann::json sweep_to_json(const Model& model, const Workspace& ws, const CycleResult& result);

}  // namespace kinsweep
