// The native YAML model file: any byte string is either a model or a kinsweep::Error.
// Inputs may name the robots in the scratch folder (urdf: justin_like.urdf). A model
// that fits a bounded workspace runs one cycle at its null state, which must be valid.
#include <cstdlib>

#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/model_file.hpp"
#include "kinsweep/monitor/monitor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kinsweep;
  const std::string path = fuzz::write_input(data, size, "input.yaml");
  try {
    std::vector<std::string> warnings;
    const Model model = load_model_file(path, &warnings);
    Workspace ws(model, WorkspaceOptions{.max_points_per_volume = 64, .max_total_points = 200'000});
    const CycleResult r = run_cycle(model, State::null(model), ws);
    if (r.error != StateError::None) std::abort();
  } catch (const Error&) {
  }
  return 0;
}
