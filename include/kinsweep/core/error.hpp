// The one exception type of kinsweep. Every message names the offending input.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace kinsweep {

/// Where an input error is, as far as the code that throws knows it: empty fields
/// (line 0) are unknown. Loaders fill what they know as the error passes through them.
struct ErrorContext {
  std::string file;   ///< the file being read
  int line = 0;       ///< 1-based line in it
  std::string key;    ///< key path in a model or state file, e.g. "joints.elbow.mimic"
  std::string joint;  ///< the joint the error is about

  static ErrorContext of_file(std::string file, int line = 0, std::string key = {}) {
    ErrorContext c;
    c.file = std::move(file), c.line = line, c.key = std::move(key);
    return c;
  }
  static ErrorContext of_joint(std::string joint, std::string file = {}) {
    ErrorContext c;
    c.joint = std::move(joint), c.file = std::move(file);
    return c;
  }
};

/// Thrown for invalid input: malformed files, unknown names, NaN or infinite values,
/// inverted intervals. what() names the input that caused it, as
/// "file:line: 'key': joint 'name': detail" with the unknown parts left out; context()
/// holds the same parts as fields.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what), detail_(what) {}
  Error(ErrorContext context, const std::string& detail)
      : std::runtime_error(format(context, detail)), context_(std::move(context)), detail_(detail) {}

  const ErrorContext& context() const { return context_; }
  /// The message without its context.
  const std::string& detail() const { return detail_; }

  /// This error as seen from `where`, as a loader rethrows what its parts raised:
  /// unchanged if it is in where's file already; with where's file, line and key filled in
  /// if it names no file (keeping its joint, and its line and key where `where` has none);
  /// nested whole if it is in another file (a URDF that a model file names).
  Error placed_at(const ErrorContext& where) const {
    if (context_.file == where.file) return *this;
    if (!context_.file.empty()) return Error(where, what());
    ErrorContext c = context_;
    c.file = where.file;
    if (where.line > 0) c.line = where.line;
    if (!where.key.empty()) c.key = where.key;
    return Error(std::move(c), detail_);
  }
  /// placed_at() a whole file.
  Error in_file(const std::string& file) const { return placed_at(ErrorContext::of_file(file)); }

 private:
  static std::string format(const ErrorContext& c, const std::string& detail) {
    std::string out;
    if (!c.file.empty()) {
      out += c.file;
      if (c.line > 0) out.append(":").append(std::to_string(c.line));
      out += ": ";
    }
    if (!c.key.empty()) out.append("'").append(c.key).append("': ");
    if (!c.joint.empty()) out.append("joint '").append(c.joint).append("': ");
    out += detail;
    return out;
  }

  ErrorContext context_;
  std::string detail_;
};

/// Throws Error(what) unless `ok`.
inline void require(bool ok, const std::string& what) {
  if (!ok) throw Error(what);
}

/// Throws Error(context, detail) unless `ok`.
inline void require(bool ok, const ErrorContext& context, const std::string& detail) {
  if (!ok) throw Error(context, detail);
}

}  // namespace kinsweep
