// STATE.json: the measured state of one cycle. Format: docs/state-file.md.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// Parses {"joints": {...}}. Throws Error naming the joint and key on unknown joints,
/// unknown keys, non-numbers, NaN/infinite values and inverted intervals.
State parse_state(const nlohmann::json& doc, const Model& model, const std::string& source = "state");

/// Reads and parses a STATE.json file.
State load_state(const std::string& path, const Model& model);

}  // namespace kinsweep
