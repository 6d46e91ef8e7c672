// `kinsweep srdf ROBOT.urdf --out ROBOT.srdf`: the self-collision matrix MoveIt's Setup
// Assistant would write, for a URDF that comes without an SRDF (docs/collision-matrix.md).
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "common.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/collision_matrix.hpp"
#include "registry.hpp"

namespace kinsweep::cli {
namespace {

struct SrdfCommand {
  ModelOptions model;
  std::string out;
  int samples = CollisionMatrixOptions{}.samples;
  std::uint64_t seed = CollisionMatrixOptions{}.seed;
};

void progress_bar(int done, int total) {
  const int width = 30;
  const int filled = static_cast<int>(static_cast<long>(width) * done / total);
  std::fprintf(stderr, "\rsampling [%s%s] %d/%d", std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
               done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

int run_srdf(const SrdfCommand& command) {
  require(command.samples >= 1, "srdf: --samples must be >= 1, got " + std::to_string(command.samples));
  const Model model = load(command.model);
  CollisionMatrixOptions options;
  options.samples = command.samples;
  options.seed = command.seed;
  options.progress = progress_bar;
  const auto t0 = std::chrono::steady_clock::now();
  const CollisionMatrix matrix = compute_collision_matrix(model, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_srdf(command.out, model.name(), matrix.disabled);

  std::printf("%-10s %6s\n", "reason", "pairs");
  for (std::size_t r = 0; r < kCollisionReasons; ++r)
    std::printf("%-10s %6zu\n", collision_matrix_reason_name(static_cast<CollisionReason>(r)), matrix.counts[r]);
  std::printf("%-10s %6zu\n", "enabled", matrix.enabled());
  std::printf("\n%zu link pairs, %zu disabled, %d samples (seed %llu), %.2f s\nwrote %s\n", matrix.link_pairs,
              matrix.disabled.size(), matrix.samples, static_cast<unsigned long long>(command.seed), seconds,
              command.out.c_str());
  return kSafe;
}

const RegisterCommand registration{[](CLI::App& app) {
  auto command = std::make_shared<SrdfCommand>();
  CLI::App* sub = app.add_subcommand(
      "srdf", "Write the self-collision matrix of a URDF as an SRDF (MoveIt's Adjacent, Default, Always, Never)");
  // The model only: the matrix covers every link pair, whatever a pair filter says.
  sub->add_option("model", command->model.model, "Robot model: a .urdf (or a native .yaml model file)")->required();
  sub->add_option("--out", command->out, "Output SRDF")->required();
  sub->add_option("--samples", command->samples, "Random configurations for Always and Never (default 10000)");
  sub->add_option("--seed", command->seed, "Seed of the configurations (default 1)");
  return std::pair<CLI::App*, CommandRunner>{sub, [command] { return run_srdf(*command); }};
}};

}  // namespace
}  // namespace kinsweep::cli
