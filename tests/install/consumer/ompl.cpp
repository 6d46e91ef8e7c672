// kinsweep::ompl from the package: the planning space of the bundled model.
#include <cstdio>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/ompl/planning_space.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const kinsweep::Model model = kinsweep::load_model(argv[1]);
  const kinsweep::PlanningSpace space(model);
  const auto state_space = space.make_state_space();
  std::printf("ompl: %zu planned coordinates\n", space.dimension());
  return state_space->getDimension() == space.dimension() && space.dimension() > 0 ? 0 : 1;
}
