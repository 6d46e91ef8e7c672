#include "common.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <unistd.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/joints/operation_registry.hpp"

namespace kinsweep::cli {

void add_model_options(CLI::App& app, ModelOptions& o, bool model_positional) {
  if (model_positional)
    app.add_option("model", o.model, "Robot model: a .urdf or a native .yaml model file")->required();
  else
    app.add_option("--model", o.model, "Robot model (default: the bundled justin_like)");
  app.add_option("--srdf", o.srdf, "SRDF whose disable_collisions pairs are skipped");
  app.add_option("--revolute-op", o.revolute_op,
                 "Operation for every revolute joint: " + operation_type_list(JointKind::Revolute));
  app.add_option("--joint-op", o.joint_ops,
                 "Per-joint operation, JOINT=OP (repeatable): " + operation_type_list());
  app.add_option("--vehicle-op", o.vehicle_op, "Planar joints: " + operation_type_list(JointKind::Vehicle));
  app.add_option("--package-path", o.package_paths,
                 "Folder of a package for package:// mesh URIs, NAME=DIR (repeatable; before ROS_PACKAGE_PATH, "
                 "AMENT_PREFIX_PATH and the package.xml above the URDF)");
}

Model load(const ModelOptions& o, std::map<std::string, double>* home) {
  LoadOptions options;
  options.home = home;
  if (!o.srdf.empty()) options.srdf = o.srdf;
  if (!o.revolute_op.empty()) options.revolute_op = o.revolute_op;
  if (!o.vehicle_op.empty()) options.vehicle_op = o.vehicle_op;
  for (const std::string& s : o.joint_ops) {
    const auto eq = s.find('=');
    require(eq != std::string::npos && eq > 0, "--joint-op '" + s + "': expected JOINT=OP");
    options.joint_ops[s.substr(0, eq)] = s.substr(eq + 1);
  }
  for (const std::string& s : o.package_paths) {
    const auto eq = s.find('=');
    require(eq != std::string::npos && eq > 0 && eq + 1 < s.size(), "--package-path '" + s + "': expected NAME=DIR");
    options.package_paths[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return load_model(o.model, options);
}

std::string bundled_model_path() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    exe[n] = 0;
    const fs::path dir = fs::path(exe).parent_path();
    candidates.push_back(dir / "../share/kinsweep/models/justin_like/justin_like.yaml");
    candidates.push_back(dir / "../models/justin_like/justin_like.yaml");
  }
  candidates.push_back(fs::path(KINSWEEP_SOURCE_DIR) / "models/justin_like/justin_like.yaml");
  for (const fs::path& p : candidates)
    if (fs::exists(p)) return fs::weakly_canonical(p).string();
  throw Error("bundled model justin_like.yaml not found; pass --model");
}

void print_pair_table(const Model& model, const Workspace& ws, int limit) {
  const auto pairs = model.pairs();
  std::vector<std::size_t> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  const auto value = [&](std::size_t p) { return ws.pairs()[p].distance.distance; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return value(x) < value(y); });
  const std::size_t rows = limit < 0 ? order.size() : std::min(order.size(), static_cast<std::size_t>(limit));
  std::printf("%4s  %-22s %-22s %-16s %12s  %s\n", "#", "body a", "body b", "frame", "distance [m]", "");
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t p = order[r];
    const DistanceResult& d = ws.pairs()[p].distance;
    const double dist = value(p);
    const PairResult& pr = ws.pairs()[p];
    const std::string subdivided = pr.subdivision_boxes > 0 ? "  (subdivided: " + std::to_string(pr.subdivision_boxes) +
                                                                 " boxes, depth " + std::to_string(pr.subdivision_depth) + ")"
                                                           : "";
    std::printf("%4zu  %-22s %-22s %-16s %12.6f  %s%s\n", r + 1, model.bodies()[pairs[p].a].name.c_str(),
                model.bodies()[pairs[p].b].name.c_str(), model.frame(ws.distance_frame(PairIndex(static_cast<int>(p)))).name.c_str(), dist,
                !is_exact(d.status) ? "(lower bound)"
                : dist <= model.safety_distance()      ? "<= safety distance"
                                                       : "",
                subdivided.c_str());
  }
}

void add_cycle_options(CLI::App& app, CycleOptions& cycle) {
  app.add_option("--budget-us", cycle.budget_us,
                 "Wall-clock budget for exact distances [us]; pairs left over keep certified lower bounds")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--refine-below", cycle.refine_below,
                 "Exact distances only for pairs whose lower bound is at most this [m] (default: all)");
  app.add_flag("--verdict-only", cycle.verdict_only,
               "End refinement at the first pair that settles a STOP; later pairs keep certified lower bounds");
  app.add_option("--subdivide", cycle.subdivision.max_boxes,
                 "Split the joint intervals of pairs that would stop into at most this many sub-boxes per pair "
                 "(certified; docs/subdivision.md)")
      ->default_val(cycle.subdivision.max_boxes)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--subdivide-cycle", cycle.subdivision.max_boxes_per_cycle,
                 "Most sub-boxes per cycle over all pairs (-1: no limit)")
      ->default_val(cycle.subdivision.max_boxes_per_cycle);
  // A report shows each lifted pair's tighter bound, not only what the verdict needed.
  cycle.recheck_every_lifted_pair = true;
  app.add_flag("!--lifted-until-stop", cycle.recheck_every_lifted_pair,
               "Check lifted pairs in their common frame only until one confirms STOP, as the real-time cycle does");
  cycle.subdivide_every_stopping_pair = true;
  app.add_flag("!--subdivide-until-stop", cycle.subdivide_every_stopping_pair,
               "Subdivide stopping pairs only until one cannot be cleared, as the real-time cycle does");
}

}  // namespace kinsweep::cli
