// `kinsweep fit MODEL`: conservative SSCHs of at most N points for every body with more,
// written as a native model file that every command loads directly.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common.hpp"
#include "registry.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/fitting/fit.hpp"

namespace kinsweep::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Bumped whenever fit_ssch's results change, so that no stale fit is served.
constexpr int kFitAlgorithmVersion = 2;  // 2: volume descent over points anywhere

// FNV-1a over the body's points, the fit settings and the algorithm version: the cache key.
std::string content_hash(const Ssch& shape, const FitOptions& options) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (const Vec3& p : shape.points) mix(p.data(), 3 * sizeof(double));
  mix(&shape.radius, sizeof(double));
  mix(&options.max_points, sizeof(int));
  const int method = static_cast<int>(options.method);
  mix(&method, sizeof(int));
  mix(&options.improvement_passes, sizeof(int));
  const int version = kFitAlgorithmVersion;
  mix(&version, sizeof(int));
  char text[32];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(h));
  return text;
}

fs::path cache_dir() {
  if (const char* x = std::getenv("KINSWEEP_CACHE_DIR")) return x;
  if (const char* x = std::getenv("XDG_CACHE_HOME")) return fs::path(x) / "kinsweep" / "fit";
  if (const char* x = std::getenv("HOME")) return fs::path(x) / ".cache" / "kinsweep" / "fit";
  return fs::temp_directory_path() / "kinsweep-fit";
}

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.17g", x);
  return b;
}

void progress(std::size_t done, std::size_t total, const std::string& what) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\rfitting [%s%s] %zu/%zu %-28.28s", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), done, total, what.c_str());
  if (done == total) std::fprintf(stderr, "\n");
}

}  // namespace

int run_fit(const ModelOptions& options, const FitCommand& command) {
  const fs::path model_path = fs::absolute(options.model);
  require(model_path.extension() == ".urdf", "fit: '" + options.model + "': give the robot's .urdf");
  require(command.points >= 1, "fit: --points must be >= 1");
  const Model model = load(options);
  FitOptions fit;
  fit.max_points = command.points;
  fit.method = command.method == "directions" ? FitOptions::Method::Directions : FitOptions::Method::Greedy;
  require(command.method == "greedy" || command.method == "directions",
          "fit: --method must be greedy or directions, got '" + command.method + "'");

  const fs::path cache = cache_dir();
  std::error_code ec;
  fs::create_directories(cache, ec);  // no cache is fine: fits are then recomputed

  struct Row {
    std::string body;
    std::size_t before = 0, after = 0;
    double radius = 0, ratio = 0, ms = 0;
    bool cached = false, fitted = false;
  };
  std::vector<Row> rows;
  json shapes = json::object();
  const auto bodies = model.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Body& body = bodies[b];
    progress(b, bodies.size(), body.name);
    Row row{body.name, body.shape.points.size(), body.shape.points.size(), body.shape.radius};
    if (body.shape.points.size() > static_cast<std::size_t>(command.points)) {
      const fs::path entry = cache / (content_hash(body.shape, fit) + ".json");
      json fitted;
      const auto t0 = std::chrono::steady_clock::now();
      if (std::ifstream in(entry); in.good()) {
        try {
          fitted = json::parse(in);
          row.cached = true;
        } catch (const json::exception&) {
          fitted = json();
        }
      }
      if (!row.cached) {
        FitResult r;
        try {
          r = fit_ssch(body.shape.points, fit);
        } catch (const Error& e) {
          throw Error("fit: body '" + body.name + "': " + e.what());
        }
        json pts = json::array();
        for (const Vec3& p : r.ssch.points) pts.push_back({p.x(), p.y(), p.z()});
        // The body's own radius (spheres, padding) adds to the fitted one.
        fitted = {{"points", pts},
                  {"radius", r.ssch.radius + body.shape.radius},
                  {"ratio", r.hull_volume > 0 ? r.ssch_volume_estimate / r.hull_volume : 0.0}};
        std::ofstream(entry) << fitted.dump();
      }
      row.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      row.after = fitted["points"].size();
      row.radius = fitted["radius"].get<double>();
      row.ratio = fitted["ratio"].get<double>();
      row.fitted = true;
      shapes[body.name] = fitted;
    }
    rows.push_back(row);
  }
  progress(bodies.size(), bodies.size(), "done");

  std::printf("%-28s %7s %6s %11s %11s %10s\n", "body", "points", "fit", "radius [m]", "vol/hull", "time [ms]");
  for (const Row& r : rows)
    std::printf("%-28s %7zu %6zu %11.5f %11s %10s\n", r.body.c_str(), r.before, r.after, r.radius,
                r.fitted && r.ratio > 0 ? number(r.ratio).substr(0, 6).c_str() : "-",
                r.fitted ? (r.cached ? "cached" : number(r.ms).substr(0, 7).c_str()) : "-");

  const fs::path out = fs::absolute(command.out.empty() ? model_path.parent_path() / (model_path.stem().string() + ".fitted.yaml")
                                                        : fs::path(command.out));
  std::ostringstream y;
  y << "# Written by `kinsweep fit`: at most " << command.points
    << " points per body; every collision vertex lies inside (checked exactly).\n";
  y << "version: 1\n";
  y << "urdf: " << json(fs::relative(model_path, out.parent_path()).string()).dump() << "\n";
  if (!options.srdf.empty()) y << "srdf: " << json(fs::relative(fs::absolute(options.srdf), out.parent_path()).string()).dump() << "\n";
  if (!options.package_paths.empty()) {  // the file loads its URDF's meshes as this run did
    y << "package_paths:\n";
    for (const std::string& p : options.package_paths) {
      const auto eq = p.find('=');  // checked by load()
      y << "  " << json(p.substr(0, eq)).dump() << ": "
        << json(fs::relative(fs::absolute(p.substr(eq + 1)), out.parent_path()).string()).dump() << "\n";
    }
  }
  y << "shapes:\n";
  for (const auto& [name, s] : shapes.items()) {
    y << "  " << json(name).dump() << ":\n    radius: " << number(s["radius"].get<double>()) << "\n    points:\n";
    for (const json& p : s["points"])
      y << "      - [" << number(p[0].get<double>()) << ", " << number(p[1].get<double>()) << ", "
        << number(p[2].get<double>()) << "]\n";
  }
  std::ofstream file(out);
  require(file.good(), "fit: cannot write '" + out.string() + "'");
  file << y.str();
  std::printf("\nwrote %s (%zu fitted bodies)\n", out.string().c_str(), shapes.size());
  return kSafe;
}

namespace {

const RegisterCommand registration{[](CLI::App& app) {
  auto options = std::make_shared<ModelOptions>();
  auto command = std::make_shared<FitCommand>();
  CLI::App* sub = app.add_subcommand("fit", "Fit conservative SSCHs of at most N points to every collision body and write a model file");
  add_model_options(*sub, *options);
  sub->add_option("--points", command->points, "Most points per body (default 12)");
  sub->add_option("--method", command->method, "greedy (tightest) or directions (fastest)");
  sub->add_option("--out", command->out, "Output model file (default: MODEL.fitted.yaml beside the URDF)");
  return std::pair<CLI::App*, CommandRunner>{sub, [options, command] { return run_fit(*options, *command); }};
}};

}  // namespace

}  // namespace kinsweep::cli
