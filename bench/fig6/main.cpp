// Fig. 6 of the paper: how the labelling process limits the accuracy of the camera pose.
//
// justin_like is "photographed" by ground-truth cameras; nothing but the labelling is imperfect
// (no calibration, model or kinematic error), as in the paper's experiment with CAD images.
// A label has two clicks:
//  - in the camera image, at the feature's true pixel plus Gaussian noise (sigma_image px);
//  - in the 3D view of the model, rendered from the labelling perspective V: at the feature's
//    pixel in V plus Gaussian noise (sigma_click px), turned into a 3D point by casting the ray
//    from V through that pixel onto the exact SSCH surface of the robot's bodies.
// Features such as joint centres lie inside the bodies: the user clicks where they appear to be,
// and the picked surface point lies on V's ray through the feature. Only when V is the camera's
// own perspective does that point project onto the feature's pixel in the camera image; the
// farther V is from it, the larger the label's 3D error. Method and results: docs/ar-validation.md.
//
//   kinsweep_fig6 [--trials 100] [--seed 1] [--out-dir DIR] [--model URDF]
//   kinsweep_fig6 --write-fixture tests/data/ar     (the 29-label test fixture)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/camera.hpp"
#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/camera_pose.hpp"
#include "kinsweep/viz/frame_poses.hpp"
#include "kinsweep/viz/raycast.hpp"

namespace {

using namespace kinsweep;
using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

viz::Intrinsics intrinsics() {
  viz::Intrinsics in;
  in.width = 1024;
  in.height = 768;
  in.fx = in.fy = 900.0;  // 59 deg horizontal field of view
  in.cx = 511.5;
  in.cy = 383.5;
  return in;
}

// The robot in its room, facing -y (towards the cameras), at one configuration.
const char* kPoseFig5 = R"({"joints": {"vehicle": {"pose": [0, 0, -1.5708]},
  "left_arm_j2": {"position": 0.2}, "right_arm_j2": {"position": -0.2}}})";
// Arms reaching forward, torso twisted and leaning: joint centres at different depths.
const char* kPoseFig7 = R"({"joints": {"vehicle": {"pose": [0, 0, -1.5708]},
  "torso_j1": {"position": 0.25}, "torso_j2": {"position": 0.15}, "torso_j3": {"position": -0.1},
  "torso_j4": {"position": 0.05}, "neck_j1": {"position": -0.2}, "neck_j2": {"position": 0.2},
  "left_arm_j1": {"position": -1.1}, "left_arm_j3": {"position": -0.5},
  "right_arm_j1": {"position": 0.9}, "right_arm_j3": {"position": 0.6}}})";

struct Scene {
  State state;
  std::vector<Isometry> X_root_frame;
  std::vector<Ssch> bodies_root;      // robot bodies only: what the user clicks on
  std::vector<std::string> body_names;
};

bool is_environment(const Model& model, int frame) {
  // Bodies whose path to the root has no moving joint: table, shelf, wall.
  for (int f = frame; f > 0; f = model.frames()[static_cast<std::size_t>(f)].parent)
    if (model.joints()[static_cast<std::size_t>(model.frames()[static_cast<std::size_t>(f)].parent_joint)].kind !=
        JointKind::Fixed)
      return false;
  return true;
}

Scene make_scene(const Model& model, const char* state_json) {
  Scene s;
  s.state = parse_state(json::parse(state_json), model, "fig6 state");
  s.X_root_frame = viz::frame_poses(model, s.state);
  for (const Body& b : model.bodies()) {
    if (is_environment(model, b.frame)) continue;
    s.bodies_root.push_back(transformed(s.X_root_frame[static_cast<std::size_t>(b.frame)], b.shape));
    s.body_names.push_back(b.name);
  }
  return s;
}

struct Feature {
  std::string name;
  std::string link;
  Vec3 p_link;
  std::vector<std::string> bodies;  // a click landing on another body is redone
};

Vec3 eye_point(double side) {
  // On the head sphere (centre (0.02, 0, 0.12), radius 0.12 in `head`), 25 deg off the nose.
  const Vec3 d = Vec3(std::cos(25 * kDeg), side * std::sin(25 * kDeg), 0.15).normalized();
  return Vec3(0.02, 0, 0.12) + 0.12 * d;
}

std::vector<Feature> features_a() {
  return {{"left_eye", "head", eye_point(1), {"head"}},
          {"right_eye", "head", eye_point(-1), {"head"}},
          {"left_hand", "left_hand", {0, 0, -0.1}, {"left_hand"}},
          {"right_hand", "right_hand", {0, 0, -0.1}, {"right_hand"}}};
}

std::vector<Feature> features_b() {
  auto f = features_a();
  for (int k = 0; k < 4; ++k) {
    const std::string w = "wheel_" + std::to_string(k);
    f.push_back({w, w, Vec3::Zero(), {w}});
  }
  return f;
}

std::vector<Feature> features_c() {
  return {{"torso_j2", "torso_2", Vec3::Zero(), {"torso_1", "torso_2"}},
          {"torso_j3", "torso_3", Vec3::Zero(), {"torso_2", "torso_3"}},
          {"left_arm_j7", "left_hand", Vec3(0, 0, -0.015), {"left_wrist_2", "left_hand"}},
          {"right_arm_j7", "right_hand", Vec3(0, 0, -0.015), {"right_wrist_2", "right_hand"}}};
}

Vec3 root_point(const Model& model, const Scene& s, const Feature& f) {
  const auto frame = model.find_frame(f.link);
  require(frame >= 0, "fig6: unknown link " + f.link);
  return s.X_root_frame[static_cast<std::size_t>(frame)] * f.p_link;
}

struct Noise {
  double image_px = 1.0;  // camera image click
  double click_px = 1.0;  // 3D view click
};

// One label: the image click and the picked 3D point from view V. Returns false when no click
// within 50 tries lands on the feature's bodies (the feature is hidden in V).
bool label(const Model& model, const Scene& s, const Feature& f, const Isometry& X_camera_root,
           const Isometry& X_view_root, const Noise& noise, std::mt19937_64& rng, viz::Correspondence& out) {
  const viz::Intrinsics in = intrinsics();
  std::normal_distribution<double> n01(0.0, 1.0);
  const Vec3 p = root_point(model, s, f);
  const auto px_camera = viz::project(in, X_camera_root, std::span<const Vec3>(&p, 1))[0];
  const auto px_view = viz::project(in, X_view_root, std::span<const Vec3>(&p, 1))[0];
  if (!px_camera.allFinite() || !px_view.allFinite()) return false;
  out.name = f.name;
  out.pixel = px_camera + noise.image_px * Eigen::Vector2d(n01(rng), n01(rng));
  for (int attempt = 0; attempt < 50; ++attempt) {
    const Eigen::Vector2d click = px_view + noise.click_px * Eigen::Vector2d(n01(rng), n01(rng));
    const viz::RayHit hit = viz::raycast(viz::pixel_ray(in, X_view_root, click), s.bodies_root);
    if (!hit.hit) continue;
    const std::string& body = s.body_names[static_cast<std::size_t>(hit.object)];
    bool ok = false;
    for (const auto& b : f.bodies) ok = ok || body == b;
    if (!ok) continue;
    out.point = hit.point;
    return true;
  }
  return false;
}

// A rough hand-adjusted perspective: the true view orbited about its target by 10-25 deg,
// tilted, zoomed by 0.85-1.2 and re-aimed by a few centimetres.
Isometry rough_view(const Vec3& eye, const Vec3& target, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> yaw_mag(10 * kDeg, 25 * kDeg), zoom(0.85, 1.2), sign(-1, 1);
  std::normal_distribution<double> tilt(0, 5 * kDeg), aim(0, 0.05);
  const double yaw = (sign(rng) < 0 ? -1 : 1) * yaw_mag(rng);
  Vec3 d = eye - target;
  d = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * d;
  const Vec3 side = d.cross(Vec3::UnitZ()).normalized();
  d = Eigen::AngleAxisd(tilt(rng), side) * d;
  const Vec3 new_target = target + Vec3(aim(rng), aim(rng), aim(rng));
  return viz::look_at(new_target + zoom(rng) * d, new_target);
}

struct SetSpec {
  std::string name;
  const Scene* scene;
  std::vector<Feature> features;
  Vec3 eye, target;
  enum class View { True, Rough, Refit } view;
};

struct Trial {
  std::string set;
  int trial = 0;
  bool ok = false;
  double position_m = NAN, rotation_deg = NAN, rms_px = NAN, view_angle_deg = NAN, condition = NAN;
  int warnings = 0;
  std::string note;
};

int run(const Model& model, int trials, std::uint64_t seed, const std::string& out_dir) {
  const Scene fig5 = make_scene(model, kPoseFig5), fig7 = make_scene(model, kPoseFig7);
  // A and B: a low camera in front of the robot (all four wheels in view, none hidden by the base).
  const Vec3 eye_ab(1.0, -2.9, 0.8), target_ab(0, 0, 0.9);
  const Vec3 eye_c(1.8, -2.4, 1.7), target_c(0, 0, 1.1);
  const std::vector<SetSpec> sets = {
      {"A", &fig5, features_a(), eye_ab, target_ab, SetSpec::View::True},
      {"B", &fig5, features_b(), eye_ab, target_ab, SetSpec::View::True},
      {"C1", &fig7, features_c(), eye_c, target_c, SetSpec::View::True},
      {"C2", &fig7, features_c(), eye_c, target_c, SetSpec::View::Rough},
      {"C3", &fig7, features_c(), eye_c, target_c, SetSpec::View::Refit},
  };
  const Noise noise;
  const viz::Intrinsics in = intrinsics();
  // Every feature must be visible from the true camera: say which body hides it otherwise.
  for (const SetSpec& set : sets) {
    const Isometry X_camera_root = viz::look_at(set.eye, set.target);
    for (const Feature& f : set.features) {
      const Vec3 p = root_point(model, *set.scene, f);
      const Vec3 c = X_camera_root.inverse().translation();
      const viz::RayHit hit = viz::raycast(viz::Ray{c, (p - c).normalized()}, set.scene->bodies_root);
      const std::string body = hit.hit ? set.scene->body_names[static_cast<std::size_t>(hit.object)] : "nothing";
      if (std::find(f.bodies.begin(), f.bodies.end(), body) == f.bodies.end())
        std::fprintf(stderr, "set %s: feature %s at [%.3f %.3f %.3f] is hidden by %s\n", set.name.c_str(), f.name.c_str(),
                     p.x(), p.y(), p.z(), body.c_str());
    }
  }
  std::vector<Trial> results;
  std::vector<Isometry> c2_fits(static_cast<std::size_t>(trials));
  std::vector<bool> c2_ok(static_cast<std::size_t>(trials), false);
  for (std::size_t si = 0; si < sets.size(); ++si) {
    const SetSpec& set = sets[si];
    const Isometry X_camera_root = viz::look_at(set.eye, set.target);
    for (int t = 0; t < trials; ++t) {
      // One stream per (set, trial): a set's results do not depend on which sets ran before.
      std::mt19937_64 rng(seed * 1000003ULL + si * 10007ULL + static_cast<std::uint64_t>(t));
      Trial r;
      r.set = set.name;
      r.trial = t;
      Isometry X_view_root = X_camera_root;
      if (set.view == SetSpec::View::Rough) {
        // Same rough view as C3's step (II): C3 continues from C2's fit of this trial.
        std::mt19937_64 view_rng(seed * 7919ULL + static_cast<std::uint64_t>(t));
        X_view_root = rough_view(set.eye, set.target, view_rng);
      }
      if (set.view == SetSpec::View::Refit) {
        if (!c2_ok[static_cast<std::size_t>(t)]) {
          r.note = "C2 fit failed";
          results.push_back(r);
          continue;
        }
        X_view_root = c2_fits[static_cast<std::size_t>(t)];
      }
      r.view_angle_deg = viz::rotation_error(X_view_root, X_camera_root) / kDeg;
      std::vector<viz::Correspondence> labels;
      bool all = true;
      for (const Feature& f : set.features) {
        viz::Correspondence c;
        if (label(model, *set.scene, f, X_camera_root, X_view_root, noise, rng, c)) {
          labels.push_back(c);
        } else {
          all = false;
          r.note = "feature " + f.name + " hidden in the labelling view";
        }
      }
      if (all) {
        try {
          const viz::CameraPose pose = viz::calibrate(in, labels);
          r.ok = true;
          r.position_m = viz::position_error(pose.X_camera_ref, X_camera_root);
          r.rotation_deg = viz::rotation_error(pose.X_camera_ref, X_camera_root) / kDeg;
          r.rms_px = pose.rms_px;
          r.condition = pose.condition_number;
          r.warnings = static_cast<int>(pose.warnings.size());
          if (set.view == SetSpec::View::Rough) {
            c2_fits[static_cast<std::size_t>(t)] = pose.X_camera_ref;
            c2_ok[static_cast<std::size_t>(t)] = true;
          }
        } catch (const Error& e) {
          r.note = e.what();
        }
      }
      results.push_back(r);
    }
  }

  fs::create_directories(out_dir);
  std::ofstream csv(fs::path(out_dir) / "fig6.csv");
  csv << "set,trial,ok,position_error_m,rotation_error_deg,rms_px,view_angle_deg,condition,warnings,note\n";
  for (const Trial& r : results)
    csv << r.set << "," << r.trial << "," << (r.ok ? 1 : 0) << "," << r.position_m << "," << r.rotation_deg << ","
        << r.rms_px << "," << r.view_angle_deg << "," << r.condition << "," << r.warnings << ",\"" << r.note << "\"\n";

  json summary;
  summary["trials"] = trials;
  summary["seed"] = seed;
  summary["noise_px"] = {{"image", noise.image_px}, {"click", noise.click_px}};
  summary["intrinsics"] = viz::intrinsics_to_json(in);
  std::printf("%-4s %5s %14s %14s %14s %14s %9s %9s\n", "set", "ok", "pos mean [cm]", "pos std [cm]",
              "rot mean [deg]", "rot std [deg]", "view[deg]", "warned");
  for (const SetSpec& set : sets) {
    std::vector<double> pos, rot, view;
    int warned = 0, failed = 0;
    for (const Trial& r : results) {
      if (r.set != set.name) continue;
      if (!r.ok) {
        ++failed;
        continue;
      }
      pos.push_back(r.position_m);
      rot.push_back(r.rotation_deg);
      view.push_back(r.view_angle_deg);
      warned += r.warnings > 0;
    }
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? NAN : s / static_cast<double>(v.size());
    };
    auto stdev = [&](const std::vector<double>& v) {
      const double m = mean(v);
      double s = 0;
      for (double x : v) s += (x - m) * (x - m);
      return v.size() < 2 ? NAN : std::sqrt(s / static_cast<double>(v.size() - 1));
    };
    std::vector<double> sorted = pos;
    std::sort(sorted.begin(), sorted.end());
    const double median_pos = sorted.empty() ? NAN : sorted[sorted.size() / 2];
    summary["sets"][set.name] = {{"labels", set.features.size()},
                                 {"ok", pos.size()},
                                 {"failed", failed},
                                 {"warned", warned},
                                 {"position_error_m", {{"mean", mean(pos)}, {"std", stdev(pos)}, {"median", median_pos}}},
                                 {"rotation_error_deg", {{"mean", mean(rot)}, {"std", stdev(rot)}}},
                                 {"view_angle_deg", {{"mean", mean(view)}}}};
    std::printf("%-4s %5zu %14.2f %14.2f %14.3f %14.3f %9.1f %9d\n", set.name.c_str(), pos.size(), 100 * mean(pos),
                100 * stdev(pos), mean(rot), stdev(rot), mean(view), warned);
  }
  std::ofstream(fs::path(out_dir) / "fig6.json") << summary.dump(2) << "\n";
  std::printf("wrote %s/fig6.csv and fig6.json\n", out_dir.c_str());
  return 0;
}

// The test fixture: one label per robot body (its SSCH centroid), camera 3 m away, 0.5 px noise.
int write_fixture(const Model& model, const std::string& dir) {
  const Scene s = make_scene(model, kPoseFig7);
  const viz::Intrinsics in = intrinsics();
  viz::Camera camera;
  camera.intrinsics = in;
  camera.X_camera_root = viz::look_at(Vec3(1.8, -2.4, 1.7), Vec3(0, 0, 1.1));
  std::mt19937_64 rng(29);
  std::normal_distribution<double> noise(0.0, 0.5);
  json root_labels = json::array(), link_labels = json::array();
  for (const Body& b : model.bodies()) {
    if (is_environment(model, b.frame)) continue;
    Vec3 p_link = Vec3::Zero();
    for (const Vec3& p : b.shape.points) p_link += p;
    p_link /= static_cast<double>(b.shape.points.size());
    const Vec3 p_root = s.X_root_frame[static_cast<std::size_t>(b.frame)] * p_link;
    const auto px = viz::project(in, camera.X_camera_root, std::span<const Vec3>(&p_root, 1))[0];
    const Eigen::Vector2d noisy = px + Eigen::Vector2d(noise(rng), noise(rng));
    const std::string link = model.frames()[static_cast<std::size_t>(b.frame)].name;
    root_labels.push_back({{"name", b.name}, {"pixel", {noisy.x(), noisy.y()}}, {"point", {p_root.x(), p_root.y(), p_root.z()}}});
    link_labels.push_back({{"name", b.name}, {"link", link}, {"pixel", {noisy.x(), noisy.y()}},
                           {"point", {p_link.x(), p_link.y(), p_link.z()}}});
  }
  fs::create_directories(dir);
  const std::string about =
      "Synthetic labels on tests/data/justin_like/justin_like.urdf: one per robot body (centroid of its SSCH points), "
      "pixels from the camera in justin_like_29_camera.json plus Gaussian noise of 0.5 px (seed 29). Written by "
      "kinsweep_fig6 --write-fixture.";
  std::ofstream(fs::path(dir) / "justin_like_29_labels.json")
      << json{{"about", about + " Points in the root frame."}, {"intrinsics", viz::intrinsics_to_json(in)}, {"labels", root_labels}}.dump(1) << "\n";
  std::ofstream(fs::path(dir) / "justin_like_29_link_labels.json")
      << json{{"about", about + " Points in their link frames, at the configuration of justin_like_29_state.json."},
              {"intrinsics", viz::intrinsics_to_json(in)}, {"state", "justin_like_29_state.json"}, {"labels", link_labels}}.dump(1) << "\n";
  json cam = viz::camera_to_json(camera);
  cam["about"] = "The true camera of justin_like_29_labels.json: 3.06 m from the robot.";
  std::ofstream(fs::path(dir) / "justin_like_29_camera.json") << cam.dump(1) << "\n";
  json state = json::parse(kPoseFig7);
  state["about"] = "The configuration of justin_like_29_link_labels.json.";
  std::ofstream(fs::path(dir) / "justin_like_29_state.json") << state.dump(1) << "\n";
  std::printf("wrote %zu labels to %s\n", root_labels.size(), dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 100;
  std::uint64_t seed = 1;
  std::string out_dir = "fig6_out", fixture;
  std::string model_path = std::string(KINSWEEP_SOURCE_DIR) + "/tests/data/justin_like/justin_like.urdf";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw kinsweep::Error(a + ": missing value");
      return argv[++i];
    };
    try {
      if (a == "--trials") trials = std::stoi(value());
      else if (a == "--seed") seed = std::stoull(value());
      else if (a == "--out-dir") out_dir = value();
      else if (a == "--model") model_path = value();
      else if (a == "--write-fixture") fixture = value();
      else throw kinsweep::Error("unknown argument '" + a + "' (--trials N --seed S --out-dir DIR --model URDF --write-fixture DIR)");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kinsweep_fig6: %s\n", e.what());
      return 2;
    }
  }
  try {
    if (trials < 1) throw kinsweep::Error("--trials must be >= 1");
    const kinsweep::Model model = kinsweep::load_model(model_path);
    return fixture.empty() ? run(model, trials, seed, out_dir) : write_fixture(model, fixture);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinsweep_fig6: error: %s\n", e.what());
    return 1;
  }
}
