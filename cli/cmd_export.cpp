// `kinsweep export MODEL --state STATE.json --out FILE`: the swept volumes of one monitor cycle
// (or, with --static, the bodies at the state's configuration) as an OBJ, PLY or glTF file.
#include <cstdio>
#include <iostream>
#include <memory>

#include "common.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/mesh_export.hpp"
#include "kinsweep/viz/scene.hpp"
#include "registry.hpp"

namespace kinsweep::cli {
namespace {

struct ExportCommand {
  ModelOptions model;
  std::string state;
  std::string out;
  int segments = viz::TessellationOptions{}.segments;
  bool bodies_only = false;
};

int run_export(const ExportCommand& command) {
  const Model model = load(command.model);
  const State state = load_state(command.state, model);
  const viz::TessellationOptions tessellation{command.segments};
  Workspace ws(model, WorkspaceOptions{.volumes = VolumeSet::Every});  // every frame: the meshes are in the root frame
  const CycleResult cycle = run_cycle(model, state, ws);
  if (cycle.error != StateError::None) {
    std::cerr << "kinsweep: error: " << describe_error(model, cycle) << "\nverdict: STOP\n";
    return kInputError;
  }
  const std::vector<viz::NamedMesh> meshes = command.bodies_only ? viz::body_meshes(model, state, tessellation)
                                                                 : viz::swept_volume_meshes(model, ws, tessellation);
  viz::write_mesh_file(command.out, meshes);
  std::size_t vertices = 0, triangles = 0;
  for (const viz::NamedMesh& m : meshes) {
    vertices += m.mesh.vertices.size();
    triangles += m.mesh.triangles.size();
  }
  std::printf("wrote %zu %s (%zu vertices, %zu triangles) to %s\n", meshes.size(),
              command.bodies_only ? "bodies" : "swept volumes", vertices, triangles, command.out.c_str());
  std::printf("verdict of the cycle: %s (min distance %.4f m)\n", cycle.verdict == Verdict::Stop ? "STOP" : "SAFE",
              cycle.min_distance);
  return kSafe;
}

const RegisterCommand registration{[](CLI::App& app) {
  auto command = std::make_shared<ExportCommand>();
  CLI::App* sub = app.add_subcommand(
      "export", "Write one cycle's swept volumes (or, with --static, the bodies) as a mesh file (.obj, .ply, .gltf)");
  add_model_options(*sub, command->model);
  sub->add_option("--state", command->state, "STATE.json")->required();
  sub->add_option("--out", command->out, "Output mesh file: .obj, .ply or .gltf")->required();
  sub->add_option("--segments", command->segments, "Segments per full circle of the curved patches (>= 4)")
      ->check(CLI::Range(4, 1024));
  sub->add_flag("--static", command->bodies_only, "Export the bodies at the state's positions, not the swept volumes");
  return std::pair<CLI::App*, CommandRunner>{sub, [command] { return run_export(*command); }};
}};

}  // namespace
}  // namespace kinsweep::cli
