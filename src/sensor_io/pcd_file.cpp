// PCD reader (PCL's Point Cloud Data format, v0.5 to v0.7): ascii, binary (array of
// structs) and binary_compressed (LZF, structure of arrays). Only x, y, z are read;
// every other field is skipped by its SIZE·COUNT. VIEWPOINT is parsed and ignored, as
// PCL ignores it for the points: they are returned as stored (docs/sensor-input.md).
#include <lzf.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>
#include <vector>

#include "kinsweep/sensor_io/cloud_file.hpp"
#include "read_bytes.hpp"

namespace kinsweep {

namespace {

using sensor_io_detail::split;

using sensor_io_detail::fail;
using sensor_io_detail::mul_within;

// Header values are untrusted: these bounds keep every product far from overflow.
constexpr std::uint64_t kMaxCount = 1u << 20;         // elements of one field
constexpr std::uint64_t kMaxPointBytes = 1u << 24;    // bytes of one point
constexpr std::uint64_t kMaxPoints = 1ull << 32;      // points of one file
constexpr std::uint64_t kMaxDataBytes = 1ull << 40;   // points · point bytes

struct Field {
  std::string name;
  std::uint64_t size = 0, count = 1;
  char type = 0;
  std::uint64_t offset = 0;  // bytes before this field in one point (array of structs)
};

std::uint64_t parse_uint(std::string_view s, const std::string& path, const char* field) {
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size())
    fail(path, field, sensor_io_detail::quoted(s) + " is not a non-negative integer");
  return v;
}

bool parse_double(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

double load_float(const unsigned char* p, std::uint64_t size) {
  if (size == 4) {
    float f;
    std::memcpy(&f, p, 4);
    return f;
  }
  double d;
  std::memcpy(&d, p, 8);
  return d;
}

std::uint32_t load_u32_le(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

}  // namespace

PointCloud read_pcd(const std::string& path) {
  const std::string bytes = sensor_io_detail::read_bytes(path);
  const std::string_view all(bytes);

  std::vector<Field> fields;
  std::vector<std::string_view> sizes, types, counts;
  bool have_fields = false, have_size = false, have_type = false, have_count = false;
  bool have_width = false, have_height = false, have_points = false;
  std::uint64_t width = 0, height = 1, points = 0;
  std::string encoding;
  std::size_t pos = 0, data_start = std::string::npos;

  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    const std::size_t next = end == std::string::npos ? all.size() : end + 1;
    if (end == std::string::npos) end = all.size();
    const std::string_view line = all.substr(pos, end - pos);
    pos = next;
    const auto tok = split(line);
    if (tok.empty() || tok[0].front() == '#') continue;
    const std::string_view key = tok[0];
    const std::size_t n = tok.size() - 1;
    if (key == "VERSION") {
      continue;  // 0.5–0.7 differ only in fields this reader defaults
    } else if (key == "FIELDS" || key == "COLUMNS") {
      have_fields = true;
      fields.clear();
      for (std::size_t i = 1; i < tok.size(); ++i) fields.push_back(Field{.name = std::string(tok[i])});
    } else if (key == "SIZE") {
      have_size = true;
      sizes.assign(tok.begin() + 1, tok.end());
    } else if (key == "TYPE") {
      have_type = true;
      types.assign(tok.begin() + 1, tok.end());
    } else if (key == "COUNT") {
      have_count = true;
      counts.assign(tok.begin() + 1, tok.end());
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      const std::string field(key);
      if (n != 1) fail(path, field, "expects one value");
      const std::uint64_t v = parse_uint(tok[1], path, field.c_str());
      if (v > kMaxPoints) fail(path, field, std::to_string(v) + " exceeds the reader's limit");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
      (key == "WIDTH" ? have_width : key == "HEIGHT" ? have_height : have_points) = true;
    } else if (key == "VIEWPOINT") {
      // Parsed for validity only: the points are returned as stored (see the top).
      if (n != 7) fail(path, "VIEWPOINT", "expects 7 values (tx ty tz qw qx qy qz)");
      for (std::size_t i = 1; i < tok.size(); ++i) {
        double v;
        if (!parse_double(tok[i], v)) fail(path, "VIEWPOINT", sensor_io_detail::quoted(tok[i]) + " is not a number");
      }
    } else if (key == "DATA") {
      if (n != 1) fail(path, "DATA", "expects one encoding");
      encoding = std::string(tok[1]);
      data_start = pos;
      break;
    } else {
      fail(path, "header", "unknown line '" + std::string(key.substr(0, 40)) + "'");
    }
  }
  if (data_start == std::string::npos) fail(path, "DATA", "missing (no DATA line ends the header)");
  if (!have_fields || fields.empty()) fail(path, "FIELDS", "missing");
  if (!have_size) fail(path, "SIZE", "missing");
  if (!have_type) fail(path, "TYPE", "missing");
  if (!have_width) fail(path, "WIDTH", "missing");
  const std::string nf = std::to_string(fields.size());
  if (sizes.size() != fields.size()) fail(path, "SIZE", std::to_string(sizes.size()) + " values for " + nf + " FIELDS");
  if (types.size() != fields.size()) fail(path, "TYPE", std::to_string(types.size()) + " values for " + nf + " FIELDS");
  if (have_count && counts.size() != fields.size())
    fail(path, "COUNT", std::to_string(counts.size()) + " values for " + nf + " FIELDS");

  std::uint64_t point_bytes = 0, values_per_point = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    f.size = parse_uint(sizes[i], path, "SIZE");
    if (f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8)
      fail(path, "SIZE", "field '" + f.name + "': size " + std::to_string(f.size) + " is not 1, 2, 4 or 8");
    if (types[i].size() != 1 || (types[i][0] != 'F' && types[i][0] != 'I' && types[i][0] != 'U'))
      fail(path, "TYPE", "field '" + f.name + "': unknown type '" + std::string(types[i].substr(0, 8)) + "'");
    f.type = types[i][0];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      fail(path, "TYPE", "field '" + f.name + "': F of size " + std::to_string(f.size));
    if (have_count) f.count = parse_uint(counts[i], path, "COUNT");
    if (f.count == 0 || f.count > kMaxCount)
      fail(path, "COUNT", "field '" + f.name + "': count " + std::to_string(f.count) + " out of range");
    f.offset = point_bytes;
    point_bytes += f.size * f.count;
    values_per_point += f.count;
    if (point_bytes > kMaxPointBytes) fail(path, "SIZE", "a point exceeds the reader's limit");
  }
  const Field* xyz[3] = {nullptr, nullptr, nullptr};
  for (int a = 0; a < 3; ++a) {
    const char* name = a == 0 ? "x" : a == 1 ? "y" : "z";
    for (const Field& f : fields)
      if (f.name == name) {
        xyz[a] = &f;
        break;
      }
    if (!xyz[a]) fail(path, "FIELDS", std::string("no field '") + name + "'");
    if (xyz[a]->type != 'F') fail(path, "TYPE", std::string("field '") + name + "' is not F (float)");
    if (xyz[a]->count != 1) fail(path, "COUNT", std::string("field '") + name + "' has a count other than 1");
  }

  std::uint64_t declared = 0;
  if (!mul_within(width, height, kMaxPoints, declared))
    fail(path, "WIDTH", "WIDTH·HEIGHT exceeds the reader's limit");
  if (!have_points) points = declared;
  if (points != declared)
    fail(path, "POINTS", std::to_string(points) + " differs from WIDTH·HEIGHT = " + std::to_string(width) + "·" +
                             std::to_string(height));
  (void)have_height;  // HEIGHT defaults to 1 (unorganised), as in PCD v0.5

  std::uint64_t data_bytes = 0;
  if (!mul_within(points, point_bytes, kMaxDataBytes, data_bytes))
    fail(path, "POINTS", "POINTS·point size exceeds the reader's limit");

  PointCloud cloud;
  const std::string_view data = all.substr(data_start);
  const auto* raw = reinterpret_cast<const unsigned char*>(data.data());

  if (encoding == "ascii") {
    // One point per line, every element of every field in order.
    std::vector<std::size_t> token_of(3);
    for (int a = 0; a < 3; ++a) {
      std::size_t t = 0;
      for (const Field& f : fields) {
        if (&f == xyz[a]) break;
        t += f.count;
      }
      token_of[a] = t;
    }
    cloud.points.reserve(std::min<std::uint64_t>(points, data.size() / (2 * values_per_point) + 1));
    std::size_t p = 0;
    std::vector<std::string_view> tok;
    while (cloud.points.size() < points && p < data.size()) {
      std::size_t e = data.find('\n', p);
      if (e == std::string::npos) e = data.size();
      const std::string_view line = data.substr(p, e - p);
      p = e + 1;
      tok = split(line);
      if (tok.empty()) continue;
      const std::string where = "point " + std::to_string(cloud.points.size());
      if (e == data.size() && tok.size() < values_per_point)  // last line cut short
        fail(path, "DATA", "truncated: " + where + " has " + std::to_string(tok.size()) + " of " +
                               std::to_string(values_per_point) + " values");
      if (tok.size() != values_per_point)
        fail(path, "DATA", where + " has " + std::to_string(tok.size()) + " values, FIELDS/COUNT declare " +
                               std::to_string(values_per_point));
      Vec3 v;
      for (int a = 0; a < 3; ++a)
        if (!parse_double(tok[token_of[a]], v[a]))
          fail(path, "DATA", where + ": '" + std::string(tok[token_of[a]].substr(0, 40)) + "' is not a number");
      cloud.points.push_back(v);
    }
    if (cloud.points.size() < points)
      fail(path, "DATA", "truncated: " + std::to_string(cloud.points.size()) + " of " + std::to_string(points) +
                             " points (POINTS)");
  } else if (encoding == "binary") {
    if (data.size() < data_bytes)
      fail(path, "DATA", "truncated: " + std::to_string(data.size()) + " bytes, POINTS·point size declares " +
                             std::to_string(data_bytes));
    cloud.points.resize(points);
    for (std::uint64_t i = 0; i < points; ++i) {
      const unsigned char* pt = raw + i * point_bytes;
      for (int a = 0; a < 3; ++a) cloud.points[i][a] = load_float(pt + xyz[a]->offset, xyz[a]->size);
    }
  } else if (encoding == "binary_compressed") {
    if (data.size() < 8) fail(path, "DATA", "truncated: no compressed and uncompressed sizes");
    const std::uint64_t compressed = load_u32_le(raw), uncompressed = load_u32_le(raw + 4);
    if (compressed > data.size() - 8)
      fail(path, "DATA", "truncated: compressed size " + std::to_string(compressed) + ", " +
                             std::to_string(data.size() - 8) + " bytes present");
    if (uncompressed != data_bytes)
      fail(path, "DATA", "uncompressed size " + std::to_string(uncompressed) + " differs from POINTS·point size " +
                             std::to_string(data_bytes));
    // An LZF back-reference of 3 bytes expands to at most 264: refuse before allocating.
    if (uncompressed > 88 * compressed + 8)
      fail(path, "DATA", "uncompressed size " + std::to_string(uncompressed) + " is more than LZF can expand " +
                             std::to_string(compressed) + " bytes to (corrupt LZF header)");
    std::vector<unsigned char> soa(uncompressed);
    if (uncompressed > 0) {
      const unsigned got = lzf_decompress(raw + 8, unsigned(compressed), soa.data(), unsigned(uncompressed));
      if (got == 0 || got != uncompressed)
        fail(path, "DATA", "corrupt LZF data (decompressed " + std::to_string(got) + " of " +
                               std::to_string(uncompressed) + " bytes)");
    }
    // Structure of arrays: each field's values for all points, field after field.
    cloud.points.resize(points);
    for (int a = 0; a < 3; ++a) {
      const unsigned char* block = soa.data() + points * xyz[a]->offset;
      for (std::uint64_t i = 0; i < points; ++i) cloud.points[i][a] = load_float(block + i * xyz[a]->size, xyz[a]->size);
    }
  } else {
    fail(path, "DATA", "unknown encoding '" + encoding.substr(0, 40) + "' (ascii, binary, binary_compressed)");
  }

  if (height > 1) {
    cloud.width = width;
    cloud.height = height;
  } else {
    cloud.width = cloud.points.size();
    cloud.height = 1;
  }
  return cloud;
}

}  // namespace kinsweep
