// Checked reads of JSON values, shared by the file readers: each error names the field.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "kinsweep/core/error.hpp"

namespace kinsweep::detail {

/// A finite number at `where`, else Error naming it.
inline double json_number(const nlohmann::json& v, const std::string& where) {
  require(v.is_number(), where + ": expected a number, got " + std::string(v.type_name()));
  const double x = v.get<double>();
  require(std::isfinite(x), where + ": NaN or infinite value");
  return x;
}

}  // namespace kinsweep::detail
