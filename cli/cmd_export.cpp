// `kinsweep export MODEL --state STATE.json --out FILE`: the swept volumes of one monitor cycle
// (or, with --static, the bodies at the state's configuration) as an OBJ, PLY or glTF file;
// with --cells, beside them the obstacle cells of a sensed cloud.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cloud_view.hpp"
#include "common.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/viz/cloud_draw.hpp"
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
  CloudViewOptions cloud;
  bool cells = false;          ///< add the obstacle cells to --out
  std::string cells_ply;       ///< the cells as points with radii
  int cell_segments = 6;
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
  std::vector<viz::NamedMesh> meshes = command.bodies_only ? viz::body_meshes(model, state, tessellation)
                                                           : viz::swept_volume_meshes(model, ws, tessellation);
  const std::size_t volumes = meshes.size();
  std::size_t cells = 0;
  if (command.cloud.any()) {
    const CloudView cloud = load_cloud_view(model, state, command.cloud, nullptr);
    const auto balls = cloud.cells_root.cells();
    // Each cell coloured by the distance from its ball to the nearest swept volume.
    std::vector<Vec3> centres;
    for (const CellBall& c : balls) centres.push_back(c.center);
    const viz::CloudColours colours;
    std::vector<double> d = viz::point_distances(centres, root_volumes(model, ws), 2 * colours.span);
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::max(0.0, d[i] - balls[i].radius);
    if (command.cells) {
      for (viz::NamedMesh& m : viz::cell_meshes(balls, Isometry::Identity(), d, {.segments = command.cell_segments}))
        meshes.push_back(std::move(m));
    }
    if (!command.cells_ply.empty()) viz::write_cells_ply(command.cells_ply, balls, Isometry::Identity(), d);
    cells = balls.size();
    std::printf("cloud: %zu points read, %zu kept (%zu the robot's own), %zu cells\n", cloud.read, cloud.points_root.size(),
                cloud.stats.self_filtered, cells);
  } else {
    require(!command.cells && command.cells_ply.empty(), "--cells and --cells-ply need --cloud or --depth");
  }
  viz::write_mesh_file(command.out, meshes);
  std::size_t vertices = 0, triangles = 0;
  for (const viz::NamedMesh& m : meshes) {
    vertices += m.mesh.vertices.size();
    triangles += m.mesh.triangles.size();
  }
  std::printf("wrote %zu %s%s (%zu vertices, %zu triangles) to %s\n", volumes,
              command.bodies_only ? "bodies" : "swept volumes", command.cells ? " and the cells" : "", vertices, triangles,
              command.out.c_str());
  if (!command.cells_ply.empty()) std::printf("wrote %zu cells to %s\n", cells, command.cells_ply.c_str());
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
  add_cloud_view_options(*sub, command->cloud);
  sub->add_flag("--cells", command->cells, "Add the cloud's obstacle cells to --out as low-poly spheres, coloured by distance");
  sub->add_option("--cells-ply", command->cells_ply, "Write the cells as a PLY of points with a radius property");
  sub->add_option("--cell-segments", command->cell_segments, "Segments per circle of a cell's sphere (default 6)")
      ->check(CLI::Range(4, 64));
  return std::pair<CLI::App*, CommandRunner>{sub, [command] { return run_export(*command); }};
}};

}  // namespace
}  // namespace kinsweep::cli
