#include "kinsweep/viz/state_log.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/state_file.hpp"

namespace kinsweep::viz {
namespace {

using json = nlohmann::json;

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream ss(line);
  while (std::getline(ss, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool skipped(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#';
}

/// Appends the sample, checking its time against the previous one.
void append(StateLog& log, double time, State state, const std::string& where) {
  require(std::isfinite(time), where + ": time is NaN or infinite");
  if (!log.times.empty())
    require(time > log.times.back(), where + ": time " + std::to_string(time) +
                                         " does not increase (previous sample at " +
                                         std::to_string(log.times.back()) + ")");
  log.times.push_back(time);
  log.states.push_back(std::move(state));
}

/// An input looked up by name, with messages for mimic and unknown joints.
InputIndex input_of(const Model& model, const std::string& name, const std::string& where) {
  const auto i = model.find_input(name);
  if (i.is_valid()) return i;
  require(model.find_joint(name) < 0, where + ": joint '" + name + "' is a mimic or internal joint; log its master");
  throw Error(where + ": unknown joint '" + name + "'");
}

// ---- CSV -----------------------------------------------------------------------------------

/// What one CSV column holds.
struct Column {
  int input = -1;   ///< -1: the time column
  std::string field;  ///< position, velocity, x, y, z, roll, pitch, yaw, v, omega
};

Column parse_header_field(const Model& model, const std::string& name, const std::string& where) {
  if (name == "time") return {};
  // A joint name may itself contain dots: the whole name wins over a suffix.
  if (const auto i = model.find_input(name); i >= 0) return {i, "position"};
  const auto dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) {
    input_of(model, name, where);  // throws: not an input
    throw Error(where + ": unknown joint '" + name + "'");
  }
  const std::string joint = name.substr(0, dot), field = name.substr(dot + 1);
  const InputIndex i = input_of(model, joint, where);
  const InputKind kind = model.input(i).kind;
  static const std::map<InputKind, std::vector<std::string>> fields{
      {InputKind::OneDof, {"position", "velocity"}},
      {InputKind::Planar, {"x", "y", "yaw", "v", "omega"}},
      {InputKind::Floating, {"x", "y", "z", "roll", "pitch", "yaw"}}};
  const std::vector<std::string>& allowed = fields.at(kind);
  if (std::find(allowed.begin(), allowed.end(), field) == allowed.end()) {
    std::string list;
    for (const std::string& f : allowed) list += (list.empty() ? "" : ", ") + joint + "." + f;
    throw Error(where + ": column '" + name + "': unknown field '" + field + "' (expected one of: " + list + ")");
  }
  return {i, field};
}

double parse_number(const std::string& text, const std::string& where) {
  require(!text.empty(), where + ": empty value");
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  require(end == text.c_str() + text.size(), where + ": '" + text + "' is not a number");
  require(std::isfinite(x), where + ": NaN or infinite value");
  return x;
}

/// The STATE.json document of one CSV row, so that parse_state validates it like a state file.
json state_doc(const Model& model, const std::vector<Column>& columns, const std::vector<double>& values) {
  std::map<int, std::map<std::string, double>> by_input;
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].input >= 0) by_input[columns[c].input][columns[c].field] = values[c];
  json joints = json::object();
  for (const auto& entry : by_input) {
    // Not a structured binding: clang 14 (the sanitizer and fuzz builds) cannot capture one.
    const InputIndex i(entry.first);
    const auto& f = entry.second;
    const Input& input = model.input(i);
    const auto get = [&](const char* key) { return f.count(key) ? f.at(key) : 0.0; };
    json spec = json::object();
    if (input.kind == InputKind::OneDof) {
      spec["position"] = get("position");
      spec["velocity"] = get("velocity");
    } else if (input.kind == InputKind::Planar) {
      spec["pose"] = {get("x"), get("y"), get("yaw")};
      if (f.count("v") || f.count("omega")) spec["velocity"] = {get("v"), get("omega")};
    } else {
      spec["xyz"] = {get("x"), get("y"), get("z")};
      spec["rpy"] = {get("roll"), get("pitch"), get("yaw")};
    }
    joints[input.name] = spec;
  }
  return json{{"joints", joints}};
}

// ---- JSON lines ----------------------------------------------------------------------------

json number_array(const json& v, std::size_t n, const std::string& where) {
  require(v.is_array() && v.size() == n, where + ": expected an array of " + std::to_string(n) + " numbers");
  for (std::size_t k = 0; k < n; ++k) {
    require(v[k].is_number(), where + "[" + std::to_string(k) + "]: expected a number");
    require(std::isfinite(v[k].get<double>()), where + "[" + std::to_string(k) + "]: NaN or infinite value");
  }
  return v;
}

double json_number(const json& v, const std::string& where) {
  require(v.is_number(), where + ": expected a number, got " + std::string(v.type_name()));
  const double x = v.get<double>();
  require(std::isfinite(x), where + ": NaN or infinite value");
  return x;
}

}  // namespace

int StateLog::latest_at(double t) const {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  return static_cast<int>(it - times.begin()) - 1;
}

StateLog parse_state_log_csv(std::istream& in, const Model& model, const std::string& source) {
  StateLog log;
  std::vector<Column> columns;
  std::vector<std::string> names;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (skipped(line)) continue;
    const std::string where = source + " line " + std::to_string(line_no);
    const std::vector<std::string> fields = split_csv(line);
    if (columns.empty()) {
      int time_columns = 0;
      for (const std::string& name : fields) {
        require(!name.empty(), where + ": empty column name");
        require(std::find(names.begin(), names.end(), name) == names.end(), where + ": column '" + name + "' appears twice");
        names.push_back(name);
        columns.push_back(parse_header_field(model, name, where));
        if (columns.back().input < 0) ++time_columns;
      }
      require(time_columns == 1, where + ": the header needs a 'time' column");
      continue;
    }
    require(fields.size() == columns.size(), where + ": " + std::to_string(fields.size()) + " values, the header has " +
                                                 std::to_string(columns.size()) + " columns");
    std::vector<double> values(fields.size());
    double time = 0;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      values[c] = parse_number(fields[c], where + ", column '" + names[c] + "'");
      if (columns[c].input < 0) time = values[c];
    }
    State state = parse_state(state_doc(model, columns, values), model, where);
    append(log, time, std::move(state), where);
  }
  require(!columns.empty(), source + ": empty log (no header)");
  require(!log.times.empty(), source + ": the log has a header but no samples");
  return log;
}

StateLog parse_state_log_jsonl(std::istream& in, const Model& model, const std::string& source) {
  StateLog log;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (skipped(line)) continue;
    const std::string where = source + " line " + std::to_string(line_no);
    json doc;
    try {
      doc = json::parse(line);
    } catch (const json::exception& e) {
      throw Error(where + ": malformed JSON: " + e.what());
    }
    require(doc.is_object(), where + ": expected a JSON object");
    for (const auto& [key, value] : doc.items())
      require(key == "time" || key == "positions" || key == "velocities",
              where + ": unknown key '" + key + "' (expected one of: time, positions, velocities)");
    require(doc.contains("time"), where + ": missing 'time'");
    const double time = json_number(doc["time"], where + ": time");
    json joints = json::object();
    for (const char* part : {"positions", "velocities"}) {
      if (!doc.contains(part)) continue;
      const json& map = doc[part];
      require(map.is_object(), where + ": '" + part + "' must be an object");
      const bool velocity = std::string(part) == "velocities";
      for (const auto& [name, value] : map.items()) {
        const std::string at = where + ": " + part + "." + name;
        const InputIndex i = input_of(model, name, where);
        const InputKind kind = model.input(i).kind;
        json& spec = joints[name];
        if (kind == InputKind::OneDof) {
          spec[velocity ? "velocity" : "position"] = json_number(value, at);
        } else if (kind == InputKind::Planar) {
          spec[velocity ? "velocity" : "pose"] = number_array(value, velocity ? 2 : 3, at);
        } else {
          require(!velocity, at + ": floating joints have no velocity in a log");
          const json v = number_array(value, 6, at);
          spec["xyz"] = {v[0], v[1], v[2]};
          spec["rpy"] = {v[3], v[4], v[5]};
        }
      }
    }
    for (auto& [name, spec] : joints.items())
      if (model.input(model.find_input(name)).kind == InputKind::OneDof &&
          !spec.contains("position"))
        spec["position"] = 0.0;
    State state = parse_state(json{{"joints", joints}}, model, where);
    append(log, time, std::move(state), where);
  }
  require(!log.times.empty(), source + ": the log has no samples");
  return log;
}

StateLog load_state_log(const std::string& path, const Model& model) {
  std::ifstream file(path);
  require(file.good(), "state log '" + path + "': cannot open");
  std::stringstream in;
  in << file.rdbuf();
  const std::string source = "state log '" + path + "'";
  const auto dot = path.rfind('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  bool jsonl = ext == ".jsonl" || ext == ".ndjson" || ext == ".json";
  if (ext != ".csv" && !jsonl) {
    const std::string text = in.str();
    const auto first = text.find_first_not_of(" \t\r\n");
    jsonl = first != std::string::npos && text[first] == '{';
  }
  return jsonl ? parse_state_log_jsonl(in, model, source) : parse_state_log_csv(in, model, source);
}

}  // namespace kinsweep::viz
