// The bundled model, loaded from the installed share folder, and one cycle at rest.
#include <cstdio>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/monitor.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const kinsweep::Model model = kinsweep::load_model(argv[1]);
  kinsweep::Workspace ws(model);
  const kinsweep::CycleResult r = kinsweep::run_cycle(model, kinsweep::State::null(model), ws);
  std::printf("load: %s, %zu bodies, error %d\n", model.name().c_str(), model.bodies().size(), static_cast<int>(r.error));
  return model.bodies().empty() ? 1 : 0;
}
