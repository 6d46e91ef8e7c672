// Internal to the sensor readers: whole-file reads and the one error format
// ("<file>: <field>: <detail>"), so every message names the file and the field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "kinsweep/core/error.hpp"

namespace kinsweep::sensor_io_detail {

[[noreturn]] inline void fail(const std::string& path, const std::string& field, const std::string& detail) {
  throw Error(path + ": " + field + ": " + detail);
}

/// 'text' (at most 40 characters of it), for messages. Built by appending: GCC 12's
/// -Wrestrict misfires on "'" + std::string(...).
inline std::string quoted(std::string_view text) {
  std::string q(1, '\'');
  q.append(text.substr(0, 40));
  q += '\'';
  return q;
}

/// The whitespace-separated tokens of one header line (spaces, tabs, a CR of CRLF files).
inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

/// The whole file; Error naming the file when it cannot be opened.
inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "file", "cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(path, "file", "read error");
  return std::move(s).str();
}

/// a·b when it fits in `limit`, else false: sizes from headers are untrusted.
inline bool mul_within(std::uint64_t a, std::uint64_t b, std::uint64_t limit, std::uint64_t& out) {
  if (a != 0 && b > limit / a) return false;
  out = a * b;
  return out <= limit;
}

}  // namespace kinsweep::sensor_io_detail
