// URDF import: any byte string is either a model or a kinsweep::Error; a model that
// fits a bounded workspace also runs one cycle at its null state, which must be valid.
#include <cstdlib>

#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/urdf_import.hpp"
#include "kinsweep/monitor/monitor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kinsweep;
  const std::string path = fuzz::write_input(data, size, "input.urdf");
  try {
    const Model model = load_urdf(path);
    // A small point budget keeps each run fast; the refusal above it is an Error too.
    Workspace ws(model, WorkspaceOptions{.max_points_per_volume = 64, .max_total_points = 200'000});
    const CycleResult r = run_cycle(model, State::null(model), ws);
    if (r.error != StateError::None) std::abort();  // the null state is always valid
  } catch (const Error&) {
  }
  return 0;
}
