// STATE.json against the bundled justin_like (planar base, mimic-free) and the Panda:
// any byte string is either a State or a kinsweep::Error. A parsed State runs one
// cycle, which must not crash and must say STOP whenever it reports a state error.
#include <cstdlib>

#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"

namespace {

struct Robot {
  kinsweep::Model model;
  kinsweep::Workspace ws;
  explicit Robot(kinsweep::Model m) : model(std::move(m)), ws(model) {}
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kinsweep;
  static Robot robots[] = {
      Robot(load_model((fuzz::scratch() / "justin_like.yaml").string())),
      Robot(load_model((fuzz::scratch() / "panda_primitives.urdf").string(),
                       LoadOptions{.srdf = (fuzz::scratch() / "panda.srdf").string()})),
  };
  const std::string path = fuzz::write_input(data, size, "input.json");
  for (Robot& robot : robots) {
    try {
      const State state = load_state(path, robot.model);
      const CycleResult r = run_cycle(robot.model, state, robot.ws);
      if (r.error != StateError::None && r.verdict != Verdict::Stop) std::abort();
      if (r.error != StateError::None && describe_error(robot.model, r).empty()) std::abort();
    } catch (const Error&) {
    }
  }
  return 0;
}
