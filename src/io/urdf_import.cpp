#include "kinsweep/io/urdf_import.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "input_sources.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/fitting/mesh_hull.hpp"

namespace kinsweep {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------
// Operations

JointOperationPtr make_joint_operation(const std::string& joint, JointKind kind, const OperationSpec& spec,
                                       const Vec3& axis, std::optional<Interval> limits) {
  const ErrorContext where = ErrorContext::of_joint(joint);
  const std::string on = std::string(to_string(kind)) + " joint: ";
  JointKind serves;
  try {
    serves = operation_joint_kind(spec.type);
  } catch (const Error& e) {
    throw Error(where, on + e.what());
  }
  require(serves == kind, where, on + "operation '" + spec.type + "' is for " + to_string(serves) + " joints");
  JointOperationPtr op;
  try {
    op = make_operation(spec, axis, limits);
  } catch (const Error& e) {
    throw Error(where, on + "operation '" + spec.type + "': " + e.what());
  }
  require(op != nullptr, where, on + "operation '" + spec.type + "' could not be created");
  return op;
}

// ---------------------------------------------------------------------------------
// Reading and checking the file

namespace {

struct ParsedUrdf {
  std::string path;
  fs::path dir;
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> link_order;   // file order
  std::vector<std::string> joint_order;  // file order
};

std::string read_text(const std::string& path) {
  std::error_code ec;
  require(fs::is_regular_file(path, ec), ErrorContext::of_file(path), "file not found");
  std::ifstream in(path, std::ios::binary);
  require(in.good(), ErrorContext::of_file(path), "cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Numeric attribute `attr` of `e`: `count` whitespace-separated finite numbers.
void check_numbers(const tinyxml2::XMLElement& e, const char* attr, int count, bool non_negative,
                   const ErrorContext& file, const std::string& where) {
  const char* value = e.Attribute(attr);
  if (value == nullptr) return;
  const std::string text(value);
  const std::string ctx = where + " <" + e.Name() + " " + attr + "=\"" + text + "\"> (line " +
                          std::to_string(e.GetLineNum()) + ")";
  const char* p = text.data();
  const char* end = p + text.size();
  int got = 0;
  while (true) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    double x = 0.0;
    // from_chars rejects a leading '+', which XML number attributes may carry.
    const char* start = (*p == '+') ? p + 1 : p;
    const auto [next, ec] = std::from_chars(start, end, x);
    require(ec == std::errc() && (next == end || std::isspace(static_cast<unsigned char>(*next))), file,
            ctx + ": not a number");
    require(std::isfinite(x), file, ctx + ": non-finite value");
    require(!non_negative || x >= 0.0, file, ctx + ": must be >= 0");
    ++got;
    p = next;
  }
  require(got == count, file, ctx + ": expected " + std::to_string(count) + " number" + (count > 1 ? "s" : ""));
}

/// Checks every number under a <link> or <joint> element, recursively.
void check_element_numbers(const tinyxml2::XMLElement& e, const ErrorContext& file, const std::string& where) {
  const std::string name = e.Name();
  if (name == "origin") {
    check_numbers(e, "xyz", 3, false, file, where);
    check_numbers(e, "rpy", 3, false, file, where);
  } else if (name == "axis") {
    check_numbers(e, "xyz", 3, false, file, where);
  } else if (name == "limit") {
    for (const char* a : {"lower", "upper"}) check_numbers(e, a, 1, false, file, where);
    for (const char* a : {"effort", "velocity"}) check_numbers(e, a, 1, true, file, where);
  } else if (name == "mimic") {
    for (const char* a : {"multiplier", "offset"}) check_numbers(e, a, 1, false, file, where);
  } else if (name == "box") {
    check_numbers(e, "size", 3, true, file, where);
  } else if (name == "sphere") {
    check_numbers(e, "radius", 1, true, file, where);
  } else if (name == "cylinder") {
    check_numbers(e, "radius", 1, true, file, where);
    check_numbers(e, "length", 1, true, file, where);
  } else if (name == "mesh") {
    check_numbers(e, "scale", 3, false, file, where);
  } else if (name == "dynamics") {
    for (const char* a : {"damping", "friction"}) check_numbers(e, a, 1, false, file, where);
  } else if (name == "safety_controller") {
    for (const char* a : {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"})
      check_numbers(e, a, 1, false, file, where);
  } else if (name == "mass") {
    check_numbers(e, "value", 1, false, file, where);
  } else if (name == "inertia") {
    for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) check_numbers(e, a, 1, false, file, where);
  }
  for (const tinyxml2::XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement())
    check_element_numbers(*c, file, where);
}

ParsedUrdf parse_urdf(const std::string& path) {
  ParsedUrdf out;
  out.path = path;
  out.dir = fs::absolute(fs::path(path)).parent_path();
  const ErrorContext file = ErrorContext::of_file(path);
  const std::string text = read_text(path);

  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw Error(file, std::string("malformed XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  require(robot != nullptr, file, "no <robot> element");

  static const std::set<std::string> known_types = {"revolute", "continuous", "prismatic",
                                                    "fixed",    "floating",   "planar"};
  std::map<std::string, std::string> parent_of;  // child link -> parent link, by the joints
  std::map<std::string, std::string> joint_of;   // child link -> "joint 'name' (line N)"
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag != "link" && tag != "joint") continue;
    const char* name_attr = e->Attribute("name");
    const std::string line = " (line " + std::to_string(e->GetLineNum()) + ")";
    require(name_attr != nullptr && *name_attr != '\0', file, "<" + tag + "> without a name" + line);
    const std::string name = name_attr;
    const std::string where = tag + " '" + name + "'";
    // '&' is where XML readers part ways (urdfdom's drops an invalid entity that tinyxml2
    // keeps), so the tree checked here could differ from the one urdfdom builds.
    require(name.find('&') == std::string::npos, file, where + ": a name with '&'" + line);
    check_element_numbers(*e, file, where);
    if (tag == "link") {
      out.link_order.push_back(name);
      continue;
    }
    const char* type_attr = e->Attribute("type");
    const std::string type = type_attr ? type_attr : "";
    require(known_types.count(type) > 0, file, where + ": unknown joint type '" + type + "'" + line);
    if (type == "revolute" || type == "prismatic")
      require(e->FirstChildElement("limit") != nullptr, file, where + ": a " + type + " joint needs a <limit>" + line);
    for (const char* role : {"parent", "child"}) {
      const tinyxml2::XMLElement* r = e->FirstChildElement(role);
      require(r != nullptr && r->Attribute("link") != nullptr, file, where + ": missing <" + role + " link=...>" + line);
      require(std::string(r->Attribute("link")).find('&') == std::string::npos,
              file, where + ": <" + role + "> names a link with '&'" + line);
    }
    const std::string child = e->FirstChildElement("child")->Attribute("link");
    require(parent_of.emplace(child, e->FirstChildElement("parent")->Attribute("link")).second,
            file, where + ": link '" + child + "' is already the child of another joint" + line);
    joint_of[child] = where + line;
    out.joint_order.push_back(name);
  }
  // urdfdom leaks the links of a kinematic loop when it rejects the file: refuse loops here,
  // and joints naming links the file does not have.
  const std::set<std::string> links(out.link_order.begin(), out.link_order.end());
  for (const auto& [child, parent] : parent_of) {
    require(links.count(parent) > 0, file, joint_of[child] + ": <parent> names link '" + parent + "', which the file does not define");
    require(links.count(child) > 0, file, joint_of[child] + ": <child> names link '" + child + "', which the file does not define");
  }
  for (const auto& entry : parent_of) {
    std::string link = entry.first;
    for (std::size_t steps = 0; parent_of.count(link); ++steps) {
      link = parent_of.at(link);
      require(steps < parent_of.size() && link != entry.first,
              file, "kinematic loop through link '" + entry.first + "' (a URDF must be a tree)");
    }
  }

  out.model = urdf::parseURDF(text);
  require(out.model != nullptr && out.model->getRoot() != nullptr,
          file, "not a valid URDF (urdfdom rejected it; its reason is printed on stderr)");
  return out;
}

Isometry to_isometry(const urdf::Pose& pose) {
  Isometry X = Isometry::Identity();
  X.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

bool has_prefix(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// The <name> of `dir/package.xml` (a ROS package manifest), or "" when there is none.
std::string package_xml_name(const fs::path& dir) {
  std::error_code ec;
  const fs::path manifest = dir / "package.xml";
  if (!fs::is_regular_file(manifest, ec)) return "";
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(manifest.string().c_str()) != tinyxml2::XML_SUCCESS) return "";
  const tinyxml2::XMLElement* pkg = doc.FirstChildElement("package");
  const tinyxml2::XMLElement* name = pkg ? pkg->FirstChildElement("name") : nullptr;
  if (!name || !name->GetText()) return "";
  std::string text = name->GetText();
  const auto first = text.find_first_not_of(" \t\r\n"), last = text.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

std::string resolve_mesh_path(const ParsedUrdf& urdf, const UrdfImportOptions& options, const std::string& filename,
                              const std::string& where) {
  const ErrorContext file = ErrorContext::of_file(urdf.path);
  std::error_code ec;
  if (has_prefix(filename, "file://")) return filename.substr(7);
  if (!has_prefix(filename, "package://")) {
    const fs::path p(filename);
    return (p.is_absolute() ? p : urdf.dir / p).lexically_normal().string();
  }
  const std::string rest = filename.substr(10);
  const auto slash = rest.find('/');
  require(slash != std::string::npos && slash > 0, file, where + ": malformed package URI '" + filename + "'");
  const std::string package = rest.substr(0, slash);
  const std::string inner = rest.substr(slash + 1);
  // The order of ROS tools and Pinocchio: the caller's map, ROS_PACKAGE_PATH,
  // AMENT_PREFIX_PATH, then the URDF's own package (the nearest folder above it whose
  // package.xml names the package, or which is called so: a clone need not be).
  std::vector<fs::path> candidates;
  if (const auto it = options.package_paths.find(package); it != options.package_paths.end()) {
    candidates.push_back(fs::path(it->second) / inner);
  } else {
    const auto each_dir = [](const char* list, const auto& add) {
      if (!list) return;
      std::stringstream paths(list);
      for (std::string dir; std::getline(paths, dir, ':');)
        if (!dir.empty()) add(fs::path(dir));
    };
    each_dir(std::getenv("ROS_PACKAGE_PATH"), [&](const fs::path& d) {
      candidates.push_back(d / package / inner);
      if (package_xml_name(d) == package) candidates.push_back(d / inner);  // a package folder itself
    });
    each_dir(std::getenv("AMENT_PREFIX_PATH"), [&](const fs::path& d) { candidates.push_back(d / "share" / package / inner); });
    for (fs::path dir = urdf.dir; !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == package || package_xml_name(dir) == package) {
        candidates.push_back(dir / inner);
        break;
      }
      if (dir == dir.root_path()) break;
    }
    // Older layouts: a sibling folder named like the package, or the URDF's folder.
    for (fs::path dir = urdf.dir; !dir.empty(); dir = dir.parent_path()) {
      candidates.push_back(dir / package / inner);
      if (dir == dir.root_path()) break;
    }
    candidates.push_back(urdf.dir / inner);
  }
  for (const fs::path& c : candidates)
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  std::string tried;
  for (const fs::path& c : candidates) tried += "\n  " + c.string();
  throw Error(file, where + ": mesh '" + filename + "' not found; tried:" + tried);
}

std::vector<UrdfCollision> collect_collisions(const ParsedUrdf& urdf, const UrdfImportOptions& options) {
  const ErrorContext file = ErrorContext::of_file(urdf.path);
  std::vector<UrdfCollision> out;
  for (const std::string& link_name : urdf.link_order) {
    const urdf::LinkConstSharedPtr link = urdf.model->getLink(link_name);
    if (!link) continue;
    const auto& elements = link->collision_array;
    for (std::size_t k = 0; k < elements.size(); ++k) {
      const urdf::CollisionSharedPtr& c = elements[k];
      UrdfCollision u;
      u.link = link_name;
      u.body = elements.size() == 1 ? link_name : link_name + "#" + std::to_string(k);
      const std::string where = "link '" + link_name + "' collision " + std::to_string(k);
      require(c && c->geometry, file, where + ": no geometry");
      u.X_link_geometry = to_isometry(c->origin);
      require(u.X_link_geometry.matrix().allFinite(), file, where + ": non-finite <origin>");
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          u.shape = UrdfCollision::Shape::Box;
          u.box_size = Vec3(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::SPHERE:
          u.shape = UrdfCollision::Shape::Sphere;
          u.radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
          u.shape = UrdfCollision::Shape::Cylinder;
          u.radius = cyl.radius;
          u.length = cyl.length;
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
          u.shape = UrdfCollision::Shape::Mesh;
          u.mesh_file = resolve_mesh_path(urdf, options, m.filename, where);
          u.mesh_scale = Vec3(m.scale.x, m.scale.y, m.scale.z);
          require(u.mesh_scale.allFinite(), file, where + ": non-finite mesh scale");
          std::error_code ec;
          require(fs::is_regular_file(u.mesh_file, ec),
                  file, where + ": mesh file '" + u.mesh_file + "' (from '" + m.filename + "') not found");
          break;
        }
        default:
          throw Error(file, where + ": unsupported geometry type");
      }
      out.push_back(std::move(u));
    }
  }
  return out;
}

using MeshCache = std::unordered_map<std::string, std::vector<Vec3>>;

Ssch collision_ssch_cached(const UrdfCollision& c, const CylinderOptions& cylinder, MeshCache* cache) {
  const std::string where = "link '" + c.link + "' (body '" + c.body + "')";
  Ssch s_geometry;
  try {
    switch (c.shape) {
      case UrdfCollision::Shape::Box: s_geometry = box_ssch(c.box_size); break;
      case UrdfCollision::Shape::Sphere: s_geometry = sphere_ssch(c.radius); break;
      case UrdfCollision::Shape::Cylinder: s_geometry = cylinder_ssch(c.radius, c.length, cylinder); break;
      case UrdfCollision::Shape::Mesh: {
        std::vector<Vec3> loaded;
        const std::vector<Vec3>* raw = nullptr;
        if (cache) {
          auto it = cache->find(c.mesh_file);
          if (it == cache->end()) it = cache->emplace(c.mesh_file, load_mesh_vertices(c.mesh_file)).first;
          raw = &it->second;
        } else {
          loaded = load_mesh_vertices(c.mesh_file);
          raw = &loaded;
        }
        std::vector<Vec3> scaled(raw->size());
        for (std::size_t i = 0; i < raw->size(); ++i) scaled[i] = (*raw)[i].cwiseProduct(c.mesh_scale);
        s_geometry = hull_ssch(scaled);
        break;
      }
    }
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  return transformed(c.X_link_geometry, s_geometry);
}

const OperationSpec& op_for(const std::map<std::string, OperationSpec>& joint_ops, const std::string& joint,
                            const OperationSpec& fallback) {
  const auto it = joint_ops.find(joint);
  return it == joint_ops.end() ? fallback : it->second;
}

void append_parsed(ModelBuilder& builder, const ParsedUrdf& urdf, const UrdfImportOptions& options) {
  const std::string root = urdf.model->getRoot()->name;
  const ErrorContext file = ErrorContext::of_file(urdf.path);
  require(builder.has_frame(root), file, "the builder has no frame for the root link '" + root + "'");

  std::unordered_map<std::string, std::vector<std::string>> children;  // parent link -> joints
  for (const std::string& name : urdf.joint_order) {
    const urdf::JointConstSharedPtr j = urdf.model->getJoint(name);
    if (j) children[j->parent_link_name].push_back(name);
  }

  std::vector<std::string> one_dof;  // in depth-first order
  std::vector<CompositeInput> composites;
  std::set<std::string> abstract_joints;

  auto add = [&](ModelBuilder::JointSpec spec) {
    abstract_joints.insert(spec.name);
    builder.add_joint(spec);
  };

  std::function<void(const std::string&)> visit = [&](const std::string& link) {
    const auto it = children.find(link);
    if (it == children.end()) return;
    for (const std::string& name : it->second) {
      const urdf::JointConstSharedPtr j = urdf.model->getJoint(name);
      const ErrorContext where = ErrorContext::of_joint(name, urdf.path);
      const Isometry X_parent_joint = to_isometry(j->parent_to_joint_origin_transform);
      require(X_parent_joint.matrix().allFinite(), where, "non-finite <origin>");
      const Vec3 axis_raw(j->axis.x, j->axis.y, j->axis.z);
      const std::string& parent = j->parent_link_name;
      const std::string& child = j->child_link_name;

      ModelBuilder::JointSpec spec;
      spec.name = name;
      spec.parent = parent;
      spec.child = child;
      spec.X_parent_joint = X_parent_joint;
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          require(axis_raw.allFinite() && axis_raw.norm() > 1e-12, where, "zero <axis>");
          const bool revolute = j->type != urdf::Joint::PRISMATIC;
          spec.kind = revolute ? JointKind::Revolute : JointKind::Prismatic;
          spec.axis = axis_raw.normalized();
          if (j->type != urdf::Joint::CONTINUOUS && j->limits) {
            require(j->limits->lower <= j->limits->upper,
                    where, "<limit> lower " + std::to_string(j->limits->lower) + " > upper " +
                        std::to_string(j->limits->upper));
            spec.limits = Interval{j->limits->lower, j->limits->upper};
          }
          const OperationSpec& op = op_for(options.joint_ops, name, revolute ? options.revolute_op : options.prismatic_op);
          spec.op = make_joint_operation(name, spec.kind, op, spec.axis, spec.limits);
          add(spec);
          one_dof.push_back(name);
          break;
        }
        case urdf::Joint::FIXED:
          spec.kind = JointKind::Fixed;
          add(spec);
          break;
        case urdf::Joint::PLANAR: {
          require(axis_raw.allFinite() && axis_raw.norm() > 1e-12, where, "zero <axis>");
          const Vec3 normal = axis_raw.normalized();
          require((normal - Vec3::UnitZ()).norm() < 1e-9,
                  where, "planar normal <axis> (" + std::to_string(normal.x()) + ", " + std::to_string(normal.y()) +
                      ", " + std::to_string(normal.z()) +
                      ") is not +z; vehicles move in the x-y plane of the joint frame: rotate the <origin> so "
                      "its z axis is the plane normal and use <axis xyz=\"0 0 1\"/>");
          if (options.planar.hold_fixed) {
            spec.kind = JointKind::Fixed;
            add(spec);
            break;
          }
          const auto names =
              add_planar_joints(builder, name, parent, child, X_parent_joint, options.planar, options.joint_ops);
          abstract_joints.insert(names.begin(), names.end());
          composites.push_back({name, InputKind::Planar, names});
          break;
        }
        case urdf::Joint::FLOATING: {
          const auto names =
              add_floating_joints(builder, name, parent, child, X_parent_joint, options.floating, options.joint_ops);
          abstract_joints.insert(names.begin(), names.end());
          composites.push_back({name, InputKind::Floating, names});
          break;
        }
        default:
          throw Error(where, "unknown joint type");
      }
      visit(child);
    }
  };
  visit(root);

  // Inputs: one per 1-DOF joint that mimics no other, driving its mimics too.
  InputSources sources;
  for (const std::string& name : one_dof) {
    const urdf::JointConstSharedPtr j = urdf.model->getJoint(name);
    if (j->mimic)
      sources.mimics.push_back({name, j->mimic->joint_name, j->mimic->multiplier, j->mimic->offset});
    else
      sources.one_dof.push_back(name);
  }
  sources.composites = std::move(composites);
  InputCallbacks callbacks;
  callbacks.braking = [&](const std::string& name, JointKind kind) {
    JointBraking braking = kind == JointKind::Revolute ? options.revolute_braking : options.prismatic_braking;
    if (const auto it = options.input_braking.find(name); it != options.input_braking.end()) braking = it->second;
    if (options.adjust_braking) options.adjust_braking(name, kind, braking);
    return braking;
  };
  callbacks.vehicle_braking = [&](const std::string& name, InputKind kind) {
    VehicleBraking vb = options.vehicle_braking;
    if (const auto it = options.input_vehicle_braking.find(name); it != options.input_vehicle_braking.end())
      vb = it->second;
    if (kind == InputKind::Planar && options.adjust_vehicle_braking) options.adjust_vehicle_braking(name, vb);
    return vb;
  };
  callbacks.fail = [&](const MimicLink& link, MimicFault fault, const std::string& target) {
    const ErrorContext where = ErrorContext::of_joint(link.joint, urdf.path);
    const std::string mimic = "<mimic joint=\"" + target + "\">: ";
    if (fault == MimicFault::Cycle) throw Error(where, mimic + "mimic cycle");
    if (!urdf.model->getJoint(target)) throw Error(where, mimic + "unknown joint");
    throw Error(where, mimic + "the mimicked joint must be revolute, continuous or prismatic");
  };
  const std::vector<std::string> input_names = add_inputs(builder, sources, callbacks);
  const std::set<std::string> inputs(input_names.begin(), input_names.end());

  if (options.collision) {
    MeshCache cache;
    for (const UrdfCollision& c : collect_collisions(urdf, options)) {
      Ssch s;
      try {
        s = collision_ssch_cached(c, options.cylinder, &cache);
      } catch (const Error& e) {
        throw e.in_file(urdf.path);
      }
      builder.add_body(c.body, c.link, std::move(s));
    }
  }

  if (options.reject_unknown_names) {
    for (const auto& [name, spec] : options.joint_ops)
      require(abstract_joints.count(name) > 0, file, "operation given for unknown joint '" + name + "'");
    for (const auto& [name, b] : options.input_braking)
      require(inputs.count(name) > 0, file, "braking given for unknown input '" + name + "'");
    for (const auto& [name, b] : options.input_vehicle_braking)
      require(inputs.count(name) > 0, file, "vehicle braking given for unknown input '" + name + "'");
  }
}

}  // namespace

// ---------------------------------------------------------------------------------
// Public entry points

namespace {

// parent --<name>/location--> frame <name>/location --<name>/orientation--> `child`:
// the location + orientation pair shared by planar and floating joints (Fig. 4).
void add_pose_joints(ModelBuilder& builder, const std::string& name, const std::string& parent,
                     const std::string& child, bool child_is_link, const Isometry& X_parent_joint,
                     const OperationSpec& location, const OperationSpec& orientation,
                     const std::map<std::string, OperationSpec>& joint_ops) {
  const std::string loc = name + "/location", ori = name + "/orientation";
  ModelBuilder::JointSpec l;
  l.name = loc;
  l.kind = JointKind::Location;
  l.parent = parent;
  l.child = loc;
  l.child_is_link = false;
  l.X_parent_joint = X_parent_joint;
  l.op = make_joint_operation(loc, l.kind, op_for(joint_ops, loc, location), Vec3::UnitZ(), std::nullopt);
  builder.add_joint(l);
  ModelBuilder::JointSpec o;
  o.name = ori;
  o.kind = JointKind::Orientation;
  o.parent = loc;
  o.child = child;
  o.child_is_link = child_is_link;
  o.op = make_joint_operation(ori, o.kind, op_for(joint_ops, ori, orientation), Vec3::UnitZ(), std::nullopt);
  builder.add_joint(o);
}

}  // namespace

std::vector<std::string> add_planar_joints(ModelBuilder& builder, const std::string& name, const std::string& parent,
                                           const std::string& child, const Isometry& X_parent_joint,
                                           const PlanarOptions& options,
                                           const std::map<std::string, OperationSpec>& joint_ops) {
  const std::string loc = name + "/location", ori = name + "/orientation", veh = name + "/vehicle";
  add_pose_joints(builder, name, parent, ori, false, X_parent_joint, options.location, options.orientation, joint_ops);
  ModelBuilder::JointSpec v;
  v.name = veh;
  v.kind = JointKind::Vehicle;
  v.parent = ori;
  v.child = child;
  v.op = make_joint_operation(veh, v.kind, op_for(joint_ops, veh, options.vehicle), Vec3::UnitZ(), std::nullopt);
  builder.add_joint(v);
  return {loc, ori, veh};
}

std::vector<std::string> add_floating_joints(ModelBuilder& builder, const std::string& name,
                                             const std::string& parent, const std::string& child,
                                             const Isometry& X_parent_joint, const FloatingOptions& options,
                                             const std::map<std::string, OperationSpec>& joint_ops) {
  add_pose_joints(builder, name, parent, child, true, X_parent_joint, options.location, options.orientation, joint_ops);
  return {name + "/location", name + "/orientation"};
}

std::vector<UrdfCollision> read_urdf_collisions(const std::string& path, const UrdfImportOptions& options) {
  return collect_collisions(parse_urdf(path), options);
}

Ssch collision_ssch(const UrdfCollision& collision, const CylinderOptions& cylinder) {
  return collision_ssch_cached(collision, cylinder, nullptr);
}

UrdfInfo read_urdf_info(const std::string& path) {
  const ParsedUrdf urdf = parse_urdf(path);
  return {urdf.model->getName(), urdf.model->getRoot()->name};
}

namespace {
/// Builder errors name the joint or body but not the file; add it.
void append_with_context(ModelBuilder& builder, const ParsedUrdf& urdf, const UrdfImportOptions& options) {
  try {
    append_parsed(builder, urdf, options);
  } catch (const Error& e) {
    throw e.in_file(urdf.path);
  }
}
}  // namespace

ModelBuilder import_urdf(const std::string& path, const UrdfImportOptions& options) {
  const ParsedUrdf urdf = parse_urdf(path);
  ModelBuilder builder(urdf.model->getRoot()->name, urdf.model->getName());
  append_with_context(builder, urdf, options);
  return builder;
}

void append_urdf(ModelBuilder& builder, const std::string& path, const UrdfImportOptions& options) {
  append_with_context(builder, parse_urdf(path), options);
}

Model load_urdf(const std::string& path, const UrdfImportOptions& options) {
  return import_urdf(path, options).build();
}

}  // namespace kinsweep
