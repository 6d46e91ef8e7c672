// LABELS.json (camera calibration labels) with the justin_like model: any byte string
// is either a set of correspondences or a kinsweep::Error. Relative state paths resolve
// in the scratch folder, which holds justin_fig8.json.
#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/viz/labels_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kinsweep;
  static const Model justin = load_model((fuzz::scratch() / "justin_like.yaml").string());
  const std::string path = fuzz::write_input(data, size, "input.labels.json");
  try {
    (void)viz::load_labels(path, viz::LabelsContext{.model = &justin});
  } catch (const Error&) {
  }
  try {
    (void)viz::load_labels(path);  // without a model: link labels and states are errors
  } catch (const Error&) {
  }
  return 0;
}
