// Shared by the fuzz targets: the loaders read files, so each input is written to a
// scratch folder first. The folder also holds the small robots that model files and
// states refer to (links into tests/data and models/), so inputs can name them.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <console_bridge/console.h>

namespace kinsweep::fuzz {

namespace fs = std::filesystem;

/// The per-process scratch folder: <tmp>/kinsweep_fuzz_<pid>, with justin_like.urdf,
/// justin_like.yaml, panda_primitives.urdf, panda.srdf and justin_fig8.json (a state)
/// beside the input. Created on first use, removed at exit.
inline const fs::path& scratch() {
  static const fs::path dir = [] {
    // urdfdom reports every rejected file on stderr; the fuzzer only needs the outcome.
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
    const fs::path d = fs::temp_directory_path() / ("kinsweep_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    const fs::path src(KINSWEEP_SOURCE_DIR);
    const fs::path links[][2] = {
        {src / "models/justin_like/justin_like.urdf", d / "justin_like.urdf"},
        {src / "models/justin_like/justin_like.yaml", d / "justin_like.yaml"},
        {src / "tests/data/panda/panda_primitives.urdf", d / "panda_primitives.urdf"},
        {src / "tests/data/panda/panda.srdf", d / "panda.srdf"},
        {src / "tests/data/justin_like_fig8_state.json", d / "justin_fig8.json"},
    };
    for (const auto& [from, to] : links) fs::create_symlink(from, to);
    static struct Cleanup {
      fs::path d;
      ~Cleanup() {
        std::error_code ec;
        fs::remove_all(d, ec);
      }
    } cleanup{d};
    return d;
  }();
  return dir;
}

/// Writes the fuzz input to scratch()/name and returns the path.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* name) {
  const fs::path p = scratch() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

}  // namespace kinsweep::fuzz
