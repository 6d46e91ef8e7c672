// kinsweep.generate_collision_matrix and kinsweep.write_srdf: the self-collision matrix
// of a bare URDF, as MoveIt's Setup Assistant writes it (docs/collision-matrix.md).
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "kinsweep/io/collision_matrix.hpp"

namespace kinsweep::python {

void bind_srdf(py::module_& m) {
  m.def(
      "generate_collision_matrix",
      [](const Model& model, int samples, std::uint64_t seed, std::function<void(int, int)> progress) {
        CollisionMatrixOptions options;
        options.samples = samples;
        options.seed = seed;
        if (progress)
          options.progress = [&progress](int done, int total) {
            py::gil_scoped_acquire gil;
            progress(done, total);
          };
        CollisionMatrix matrix;
        {
          py::gil_scoped_release release;  // seconds of sampling; other Python threads may run
          matrix = compute_collision_matrix(model, options);
        }
        py::list disabled;
        for (const SrdfDisabledPair& p : matrix.disabled) disabled.append(py::make_tuple(p.link1, p.link2, p.reason));
        py::dict counts;
        for (std::size_t r = 0; r < kCollisionReasons; ++r)
          counts[collision_matrix_reason_name(static_cast<CollisionReason>(r))] = matrix.counts[r];
        py::dict out;
        out["disabled"] = disabled;
        out["counts"] = counts;
        out["link_pairs"] = matrix.link_pairs;
        out["enabled"] = matrix.enabled();
        out["samples"] = matrix.samples;
        return out;
      },
      py::arg("model"), py::arg("samples") = CollisionMatrixOptions{}.samples,
      py::arg("seed") = CollisionMatrixOptions{}.seed, py::arg("progress") = py::none(),
      R"doc(The self-collision matrix of `model`: which link pairs can be left unchecked, and why.

Every pair of links with collision bodies is classified as MoveIt's Setup Assistant
does: 'Adjacent' (joined by a joint, links without bodies bridged), 'Default' (in contact
with every joint at 0 clamped into its limits), 'Always' (in contact in all `samples`
random configurations), 'Never' (in contact in none of them; statistical: a pair
disabled as Never is not checked). Contact: exact SSCH distance <= 0. The same `seed`
gives the same matrix; `progress(done, total)` is called every 1% of the samples.

Returns a dict: 'disabled' (a list of (link1, link2, reason), link1 < link2, sorted),
'counts' (pairs per reason), 'link_pairs', 'enabled' (pairs left checked), 'samples'.
Write it with kinsweep.write_srdf(path, model.name, result['disabled']).

Raises kinsweep.Error for samples < 1 and for inputs that cannot be sampled (a
prismatic joint without limits), naming the input. See docs/collision-matrix.md.
)doc");

  m.def(
      "write_srdf",
      [](const std::filesystem::path& path, const std::string& robot_name,
         const std::vector<std::tuple<std::string, std::string, std::string>>& disabled) {
        std::vector<SrdfDisabledPair> entries;
        for (const auto& [a, b, reason] : disabled) entries.push_back({a, b, reason});
        write_srdf(path.string(), robot_name, entries);
      },
      py::arg("path"), py::arg("robot_name"), py::arg("disabled"),
      R"doc(Writes an SRDF with one <disable_collisions link1 link2 reason/> per (link1, link2, reason)
of `disabled` (e.g. generate_collision_matrix(model)['disabled']); load_model(urdf,
srdf=path) then leaves these pairs unchecked.

Raises kinsweep.Error naming the path when it cannot be written.
)doc");
}

}  // namespace kinsweep::python
