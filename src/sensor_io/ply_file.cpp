// PLY reader: ascii, binary_little_endian and binary_big_endian. Only the vertex
// element's x, y, z are read (any scalar type, converted to double); every other
// property, list property and element is skipped by its declared type, with bounds
// checked before each read.
#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <string_view>
#include <vector>

#include "kinsweep/sensor_io/cloud_file.hpp"
#include "read_bytes.hpp"

namespace kinsweep {

namespace {

using sensor_io_detail::split;

using sensor_io_detail::fail;

enum class Kind { Int, Uint, Float };
struct Scalar {
  int size = 0;  // 0: unknown type name
  Kind kind = Kind::Int;
};

Scalar scalar_of(std::string_view t) {
  if (t == "char" || t == "int8") return {1, Kind::Int};
  if (t == "uchar" || t == "uint8") return {1, Kind::Uint};
  if (t == "short" || t == "int16") return {2, Kind::Int};
  if (t == "ushort" || t == "uint16") return {2, Kind::Uint};
  if (t == "int" || t == "int32") return {4, Kind::Int};
  if (t == "uint" || t == "uint32") return {4, Kind::Uint};
  if (t == "float" || t == "float32") return {4, Kind::Float};
  if (t == "double" || t == "float64") return {8, Kind::Float};
  return {};
}

struct Property {
  std::string name;
  Scalar type;
  bool list = false;
  Scalar count_type;
  int axis = -1;  // 0, 1, 2 for the vertex x, y, z
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
};

// One binary scalar as double; the file's byte order is swapped to the host's.
double load(const unsigned char* p, Scalar t, bool big_endian) {
  unsigned char b[8];
  std::memcpy(b, p, std::size_t(t.size));
  if (big_endian != (std::endian::native == std::endian::big))
    for (int i = 0; i < t.size / 2; ++i) std::swap(b[i], b[t.size - 1 - i]);
  switch (t.size) {
    case 1:
      return t.kind == Kind::Int ? double(std::int8_t(b[0])) : double(b[0]);
    case 2: {
      std::uint16_t u;
      std::memcpy(&u, b, 2);
      return t.kind == Kind::Int ? double(std::int16_t(u)) : double(u);
    }
    case 4: {
      if (t.kind == Kind::Float) {
        float f;
        std::memcpy(&f, b, 4);
        return f;
      }
      std::uint32_t u;
      std::memcpy(&u, b, 4);
      return t.kind == Kind::Int ? double(std::int32_t(u)) : double(u);
    }
    default: {
      double d;
      std::memcpy(&d, b, 8);
      return d;
    }
  }
}

}  // namespace

PointCloud read_ply(const std::string& path) {
  const std::string bytes = sensor_io_detail::read_bytes(path);
  const std::string_view all(bytes);

  std::vector<Element> elements;
  std::string format;
  std::size_t pos = 0, data_start = std::string::npos;
  bool first = true;
  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    const std::size_t next = end == std::string::npos ? all.size() : end + 1;
    if (end == std::string::npos) end = all.size();
    const auto tok = split(all.substr(pos, end - pos));
    pos = next;
    if (first) {
      if (tok.size() != 1 || tok[0] != "ply") fail(path, "magic", "the file does not start with 'ply'");
      first = false;
      continue;
    }
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (tok.size() != 3) fail(path, "format", "expects an encoding and a version");
      format = std::string(tok[1]);
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail(path, "format", "unknown encoding '" + format.substr(0, 40) + "'");
    } else if (key == "element") {
      if (tok.size() != 3) fail(path, "element", "expects a name and a count");
      Element e;
      e.name = std::string(tok[1]);
      const auto [p, ec] = std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), e.count);
      if (ec != std::errc() || p != tok[2].data() + tok[2].size() || e.count > (1ull << 32))
        fail(path, "element " + e.name, "count '" + std::string(tok[2].substr(0, 40)) + "' is not a valid count");
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) fail(path, "property", "before any element");
      Element& e = elements.back();
      Property prop;
      if (tok.size() == 5 && tok[1] == "list") {
        prop.list = true;
        prop.count_type = scalar_of(tok[2]);
        prop.type = scalar_of(tok[3]);
        prop.name = std::string(tok[4]);
        if (prop.count_type.size == 0 || prop.count_type.kind == Kind::Float)
          fail(path, "property " + prop.name, "list count type '" + std::string(tok[2].substr(0, 20)) +
                                                  "' is not an integer type");
      } else if (tok.size() == 3) {
        prop.type = scalar_of(tok[1]);
        prop.name = std::string(tok[2]);
      } else {
        fail(path, "property", "expects 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      if (prop.type.size == 0) fail(path, "property " + prop.name, "unknown type");
      if (e.name == "vertex" && (prop.name == "x" || prop.name == "y" || prop.name == "z")) {
        if (prop.list) fail(path, "property " + prop.name, "vertex coordinate is a list");
        prop.axis = prop.name[0] - 'x';
      }
      e.props.push_back(std::move(prop));
    } else if (key == "end_header") {
      data_start = pos;
      break;
    } else {
      fail(path, "header", "unknown line '" + std::string(key.substr(0, 40)) + "'");
    }
  }
  if (first) fail(path, "magic", "empty file");
  if (data_start == std::string::npos) fail(path, "end_header", "missing");
  if (format.empty()) fail(path, "format", "missing");
  const Element* vertex = nullptr;
  for (const Element& e : elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) fail(path, "element vertex", "missing");
  for (int a = 0; a < 3; ++a) {
    bool found = false;
    for (const Property& p : vertex->props) found = found || p.axis == a;
    if (!found) fail(path, "element vertex", std::string("no property '") + char('x' + a) + "'");
  }

  PointCloud cloud;
  const std::string_view data = all.substr(data_start);
  // Every element instance takes at least one byte (binary) or one token (ascii).
  cloud.points.reserve(std::min<std::uint64_t>(vertex->count, data.size() / (vertex->props.size() + 1) + 1));

  if (format == "ascii") {
    std::size_t p = 0;
    // `where` is built only on failure: one string per vertex would dominate the cost.
    auto where_of = [](const Element& e, std::uint64_t i) { return "element " + e.name + " " + std::to_string(i); };
    auto token = [&](const Element& e, std::uint64_t i) {
      while (p < data.size() && std::isspace(static_cast<unsigned char>(data[p]))) ++p;
      if (p >= data.size()) fail(path, where_of(e, i), "truncated data");
      const std::size_t b = p;
      while (p < data.size() && !std::isspace(static_cast<unsigned char>(data[p]))) ++p;
      return data.substr(b, p - b);
    };
    for (const Element& e : elements) {
      if (e.props.empty()) continue;
      for (std::uint64_t i = 0; i < e.count; ++i) {
        Vec3 v = Vec3::Zero();
        for (const Property& prop : e.props) {
          const std::string_view t = token(e, i);
          if (prop.list) {
            std::uint64_t n = 0;
            const auto [q, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
            if (ec != std::errc() || q != t.data() + t.size())
              fail(path, where_of(e, i), "list '" + prop.name + "' count '" + std::string(t.substr(0, 40)) + "' is not a count");
            for (std::uint64_t k = 0; k < n; ++k) (void)token(e, i);
          } else if (prop.axis >= 0 && &e == vertex) {
            std::string_view s = t;
            if (!s.empty() && s.front() == '+') s.remove_prefix(1);
            const auto [q, ec] = std::from_chars(s.data(), s.data() + s.size(), v[prop.axis]);
            if (ec != std::errc() || q != s.data() + s.size())
              fail(path, where_of(e, i), "property " + prop.name + ": '" + std::string(t.substr(0, 40)) + "' is not a number");
          }
        }
        if (&e == vertex) cloud.points.push_back(v);
      }
    }
  } else {
    const bool big = format == "binary_big_endian";
    const auto* raw = reinterpret_cast<const unsigned char*>(data.data());
    std::uint64_t p = 0;
    const std::uint64_t n_bytes = data.size();
    for (const Element& e : elements) {
      if (e.props.empty()) continue;
      for (std::uint64_t i = 0; i < e.count; ++i) {
        Vec3 v = Vec3::Zero();
        for (const Property& prop : e.props) {
          const Scalar first_type = prop.list ? prop.count_type : prop.type;
          if (n_bytes - p < std::uint64_t(first_type.size))
            fail(path, "element " + e.name + " " + std::to_string(i), "truncated data (property " + prop.name + ")");
          const double value = load(raw + p, first_type, big);
          p += std::uint64_t(first_type.size);
          if (prop.list) {
            if (value < 0) fail(path, "element " + e.name + " " + std::to_string(i), "negative list count");
            const std::uint64_t n = std::uint64_t(value);
            // n ≤ 2^32 (count types are at most 32 bits), so n·size cannot overflow.
            if (n * std::uint64_t(prop.type.size) > n_bytes - p)
              fail(path, "element " + e.name + " " + std::to_string(i), "truncated data (list " + prop.name + ")");
            p += n * std::uint64_t(prop.type.size);
          } else if (prop.axis >= 0 && &e == vertex) {
            v[prop.axis] = value;
          }
        }
        if (&e == vertex) cloud.points.push_back(v);
      }
    }
  }
  cloud.width = cloud.points.size();
  cloud.height = 1;
  return cloud;
}

}  // namespace kinsweep
