// kinsweep.load_model and kinsweep.Model: the immutable tree, read-only from Python.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "bindings.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"

namespace kinsweep::python {
namespace {

const char* input_kind_name(InputKind kind) {
  switch (kind) {
    case InputKind::OneDof: return "one_dof";
    case InputKind::Planar: return "planar";
    case InputKind::Floating: return "floating";
  }
  return "unknown";
}

int body_index(const Model& model, const std::string& name) {
  const auto b = model.find_body(name);
  if (b < 0) throw Error("model '" + model.name() + "': unknown body '" + name + "'");
  return b;
}

std::shared_ptr<Model> load(const std::filesystem::path& path, const std::optional<std::filesystem::path>& srdf,
                                  const std::optional<std::string>& revolute_op,
                                  const std::optional<std::string>& vehicle_op,
                                  const std::optional<std::map<std::string, std::string>>& joint_ops,
                                  std::optional<double> safety_distance,
                                  const std::optional<std::map<std::string, std::filesystem::path>>& package_paths) {
  LoadOptions options;
  if (package_paths)
    for (const auto& [name, dir] : *package_paths) options.package_paths[name] = dir.string();
  if (srdf && !srdf->empty()) options.srdf = srdf->string();
  if (revolute_op) options.revolute_op = *revolute_op;
  if (vehicle_op) options.vehicle_op = *vehicle_op;
  if (joint_ops) options.joint_ops = *joint_ops;
  options.safety_distance = safety_distance;
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  std::shared_ptr<Model> model;
  {
    // Mesh loading and hull fitting can take a while; other Python threads may run.
    py::gil_scoped_release release;
    model = std::make_shared<Model>(load_model(path.string(), options));
  }
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  return model;
}

}  // namespace

void bind_model(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>> model(m, "Model", R"doc(An immutable robot model: frames, joints, inputs, collision bodies (each one SSCH)
and the checked body pairs. Create it with kinsweep.load_model(); share it between
monitors (one Monitor per thread).

Units: metres and radians. Frame 0 (Model.root) is the root of the tree.
)doc");
  model
      .def_property_readonly("name", [](const Model& self) { return self.name(); }, "Model (robot) name.")
      .def_property_readonly(
          "root", [](const Model& self) { return self.frames()[0].name; }, "Name of the root frame.")
      .def_property_readonly(
          "frames",
          [](const Model& self) {
            py::list out;
            for (const Frame& f : self.frames()) out.append(f.name);
            return out;
          },
          "Every frame, root first, including the intermediate frames of expanded planar and\n"
          "floating joints ('<j>/location', '<j>/orientation').")
      .def_property_readonly(
          "links",
          [](const Model& self) {
            py::list out;
            for (const Frame& f : self.frames())
              if (f.is_link) out.append(f.name);
            return out;
          },
          "The frames that are links (Model.frames without the intermediate frames).")
      .def_property_readonly(
          "joints",
          [](const Model& self) {
            py::list out;
            for (const Joint& j : self.joints()) out.append(j.name);
            return out;
          },
          "Names of the abstract joints, in tree order (a planar URDF joint 'j' appears as\n"
          "'j/location', 'j/orientation', 'j/vehicle').")
      .def_property_readonly(
          "inputs",
          [](const Model& self) {
            py::list out;
            for (const Input& in : self.inputs()) out.append(py::make_tuple(in.name, input_kind_name(in.kind)));
            return out;
          },
          "The joints a state names, as (name, kind) with kind 'one_dof', 'planar' or 'floating'.")
      .def_property_readonly(
          "limits",
          [](const Model& self) {
            py::dict out;
            for (const Input& in : self.inputs())
              if (in.limits) out[py::str(in.name)] = py::make_tuple(in.limits->lo, in.limits->hi);
            return out;
          },
          "Coordinate limits (lo, hi) of the 1-DOF inputs that have them, by input name [rad or m].")
      .def_property_readonly(
          "bodies",
          [](const Model& self) {
            py::list out;
            for (const Body& b : self.bodies()) out.append(b.name);
            return out;
          },
          "Names of the collision bodies ('<link>' or '<link>#<k>').")
      .def_property_readonly(
          "pairs",
          [](const Model& self) {
            py::list out;
            const auto frames = self.frames();
            const auto bodies = self.bodies();
            for (const BodyPair& p : self.pairs())
              out.append(py::make_tuple(bodies[p.a].name, bodies[p.b].name, frames[p.frame].name));
            return out;
          },
          "The checked body pairs as (body_a, body_b, frame): each is compared in its lowest\n"
          "common frame. CycleResult.pairs has the same order.")
      .def_property_readonly("safety_distance", &Model::safety_distance,
                             "STOP when any pair distance is at most this [m].")
      .def(
          "body",
          [](const Model& self, const std::string& name) {
            const Body& b = self.bodies()[static_cast<std::size_t>(body_index(self, name))];
            py::dict out;
            out["name"] = b.name;
            out["link"] = self.frames()[b.frame].name;
            out["radius"] = b.shape.radius;
            out["points"] = points_array(b.shape.points);
            return out;
          },
          py::arg("name"),
          "The static SSCH of a body in its link frame: dict(name, link, radius, points (n, 3)).\n"
          "Raises kinsweep.Error for an unknown body.")
      .def("__repr__", [](const Model& self) {
        return "<kinsweep.Model '" + self.name() + "': " + std::to_string(self.bodies().size()) + " bodies, " +
               std::to_string(self.pairs().size()) + " pairs, " + std::to_string(self.inputs().size()) + " inputs>";
      });

  m.def(
      "load_model",
      [](const std::filesystem::path& path, const std::optional<std::filesystem::path>& srdf,
         const std::optional<std::string>& revolute_op, const std::optional<std::string>& vehicle_op,
         const std::optional<std::map<std::string, std::string>>& joint_ops, std::optional<double> safety_distance,
         const std::optional<std::map<std::string, std::filesystem::path>>& package_paths) {
        return load(path, srdf, revolute_op, vehicle_op, joint_ops, safety_distance, package_paths);
      },
      py::arg("path"), py::arg("srdf") = py::none(), py::arg("revolute_op") = py::none(),
      py::arg("vehicle_op") = py::none(), py::arg("joint_ops") = py::none(), py::arg("safety_distance") = py::none(),
      py::arg("package_paths") = py::none(),
      R"doc(Loads a robot model from a .urdf file or a native .yaml/.yml model file.

Args:
    path: the model file.
    srdf: an SRDF whose <disable_collisions> pairs are not checked.
    revolute_op: operation of every revolute joint: 'circ1', 'circ2', 'circn:N'.
    vehicle_op: operation of every vehicle (planar) joint: 'vehicle_circ:L',
        'vehicle_x', 'vehicle_circ_omni:L', 'vehicle_x_omni'.
    joint_ops: per abstract joint, e.g. {'panda_joint1': 'circn:8'}; applied last.
    safety_distance: replaces the file's safety distance [m].
    package_paths: package:// roots, {'name': folder}; searched before
        ROS_PACKAGE_PATH, AMENT_PREFIX_PATH and the package.xml above the URDF.

Non-fatal problems (SRDF links the model does not have) are issued as UserWarning.
Raises kinsweep.Error (message naming the file and element) for any invalid input,
with the message the command line prints.
)doc");
}

}  // namespace kinsweep::python
