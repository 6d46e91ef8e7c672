// The one exception type of kinsweep. Every message names the offending input.
#pragma once

#include <stdexcept>
#include <string>

namespace kinsweep {

/// Thrown for invalid input: malformed files, unknown names, NaN or infinite values,
/// inverted intervals. The message names the input (file, joint, key) that caused it.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws Error(what + ": " + detail) unless `ok`.
inline void require(bool ok, const std::string& what) {
  if (!ok) throw Error(what);
}

}  // namespace kinsweep
