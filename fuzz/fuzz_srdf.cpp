// SRDF <disable_collisions>: any byte string gives pairs (and warnings) or a
// kinsweep::Error; the pairs then filter the Panda model, which must still build.
#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/srdf.hpp"
#include "kinsweep/io/urdf_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kinsweep;
  static const ModelBuilder panda = import_urdf((fuzz::scratch() / "panda_primitives.urdf").string());
  const std::string path = fuzz::write_input(data, size, "input.srdf");
  try {
    const SrdfDisabledCollisions srdf = read_srdf_disabled_collisions(path, panda.peek());
    PairFilter filter;
    srdf.add_to(filter);
    ModelBuilder b = panda;
    b.set_pair_filter(std::move(filter));
    (void)b.build();
  } catch (const Error&) {
  }
  return 0;
}
