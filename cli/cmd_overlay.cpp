// `kinsweep overlay`: swept volumes drawn onto camera images (Sec. IV of the paper), for one
// image or a whole video replayed from a joint-state log; `kinsweep render`: the synthetic
// camera image of the robot that the overlay can be checked against.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cloud_view.hpp"
#include "common.hpp"
#include "registry.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/cloud_draw.hpp"
#include "kinsweep/viz/depth_render.hpp"
#include "kinsweep/viz/frame_poses.hpp"
#include "kinsweep/viz/render.hpp"
#include "kinsweep/viz/scene.hpp"
#include "kinsweep/viz/state_log.hpp"

namespace kinsweep::cli {
namespace {

namespace fs = std::filesystem;

struct OverlayOptions {
  ModelOptions model;
  std::string state, camera, image, out;
  bool meshes = false;
  int segments = 16;
  double span = 0.25;   // colour ramp [m]
  float alpha = 0.4f;   // volume opacity
  bool legend = true;
  // --video
  bool video = false;
  std::string log, frames;
  double fps = 0;       // 0: from the video file
  double start = NAN;   // log time of the first frame (default: the first sample)
  CloudViewOptions cloud;
  bool draw_cloud = false;
  int cloud_px = 1;
};

struct RenderOptions {
  ModelOptions model;
  std::string state, camera, out;
  std::string background = "plain";
  double floor = 0;
  int segments = 24;
  std::uint64_t seed = 1;
  CloudViewOptions cloud;
  bool draw_cloud = false;
  int cloud_px = 1;
  std::string depth_out;  // 16-bit depth image of the bodies, millimetres
};

constexpr std::size_t kMarkedBodies = 5;  // nearest obstacle points marked, one per body

/// The cloud's points into `image`, coloured by their distance to the swept volumes of the
/// cycle just run on `ws`, with the nearest obstacle point of the nearest bodies marked.
void draw_sensed(cv::Mat& image, const Model& model, const State& state, const Workspace& ws, const viz::Camera& camera,
                 const Isometry& X_camera_root, const CloudViewOptions& options, int radius_px) {
  const CloudView cloud = load_cloud_view(model, state, options, &camera);
  const viz::CloudColours colours;
  const std::vector<double> d = viz::point_distances(cloud.points_root, root_volumes(model, ws), colours.span);
  const std::size_t drawn = viz::draw_cloud(image, camera.intrinsics, X_camera_root, cloud.points_root, d,
                                            {.radius_px = radius_px, .colours = colours, .highlight_below = 0.05});
  std::vector<Vec3> nearest;
  for (const BodyCloudDistance& b : body_cloud_distances(model, ws, cloud.cells_root))
    if (b.distance.cell >= 0 && nearest.size() < kMarkedBodies) nearest.push_back(b.distance.witness_cloud);
  viz::draw_markers(image, camera.intrinsics, X_camera_root, nearest, cv::Scalar(255, 255, 255));
  viz::draw_cloud_legend(image, colours);
  std::printf("cloud: %zu points kept of %zu (%zu the robot's own), %zu drawn\n", cloud.points_root.size(), cloud.read,
              cloud.stats.self_filtered, drawn);
}

/// The camera's root pose at the state's configuration (attached cameras move with a link).
Isometry camera_pose(const Model& model, const viz::Camera& camera, const State& state) {
  if (camera.attached_frame.empty()) return camera.X_camera_root;
  const auto frame = model.find_frame(camera.attached_frame);
  require(frame >= 0, "camera: frame '" + camera.attached_frame + "' is not a frame of model '" + model.name() + "'");
  const std::vector<Isometry> X_root_frame = viz::frame_poses(model, state);
  return camera.X_camera_frame * X_root_frame[static_cast<std::size_t>(frame)].inverse();
}

void require_size(const cv::Mat& image, const viz::Intrinsics& in, const std::string& what) {
  require(image.cols == in.width && image.rows == in.height,
          what + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
              " pixels but the camera's intrinsics are " + std::to_string(in.width) + "x" + std::to_string(in.height));
}

std::string metres(double d) {
  if (std::isinf(d)) return "inf";
  char b[32];
  std::snprintf(b, sizeof(b), "%.3f m", d);
  return b;
}

/// Text with a dark box behind it, top-left corner at `origin`; returns the box height.
int label(cv::Mat& image, const std::string& text, cv::Point origin, double scale, const cv::Scalar& colour) {
  int baseline = 0;
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * scale)));
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const int pad = std::max(2, static_cast<int>(std::lround(6 * scale)));
  const cv::Rect box(origin.x, origin.y, size.width + 2 * pad, size.height + baseline + 2 * pad);
  cv::Mat roi = image(box & cv::Rect(0, 0, image.cols, image.rows));
  roi *= 0.35;  // darken, keep the scene visible
  cv::putText(image, text, {origin.x + pad, origin.y + pad + size.height}, cv::FONT_HERSHEY_SIMPLEX, scale, colour,
              thickness, cv::LINE_AA);
  return box.height;
}

/// Verdict at the top left; colour ramp and safety distance at the bottom left.
void draw_legend(cv::Mat& image, const Model& model, const CycleResult* result, const viz::DistanceColours& colours) {
  const double scale = std::max(0.35, image.rows / 1000.0);
  const int margin = static_cast<int>(std::lround(12 * scale / 0.6));
  if (result == nullptr) {
    label(image, "no state: STOP", {margin, margin}, scale, {60, 60, 255});
  } else {
    const bool stop = result->verdict == Verdict::Stop;
    std::string text = stop ? "STOP" : "SAFE";
    if (result->closest_pair >= 0) {
      const BodyPair& p = model.pairs()[static_cast<std::size_t>(result->closest_pair)];
      text += "  nearest " + model.body(p.a).name + " - " +
              model.body(p.b).name + " " + metres(result->min_distance);
    }
    label(image, text, {margin, margin}, scale, stop ? cv::Scalar(60, 60, 255) : cv::Scalar(90, 230, 90));
  }
  // The ramp, in the exact colours the meshes are painted in (before shading).
  const double ds = model.safety_distance();
  const int w = std::min(image.cols - 2 * margin, static_cast<int>(std::lround(260 * scale / 0.6)));
  const int h = std::max(6, static_cast<int>(std::lround(14 * scale / 0.6)));
  const int text_h = static_cast<int>(std::lround(32 * scale / 0.6));
  const int y0 = image.rows - margin - h - text_h;
  if (w < 20 || y0 < 0) return;
  cv::Mat back = image(cv::Rect(margin - 4, y0 - text_h, w + 8, h + 2 * text_h + 4) & cv::Rect(0, 0, image.cols, image.rows));
  back *= 0.35;
  for (int x = 0; x < w; ++x) {
    const double d = ds + colours.span * x / (w - 1);
    cv::line(image, {margin + x, y0}, {margin + x, y0 + h}, viz::bgr_of(viz::distance_colour(d, ds, colours)));
  }
  const double small = 0.8 * scale;
  const int thick = std::max(1, static_cast<int>(std::lround(1.5 * scale)));
  const cv::Scalar white(235, 235, 235);
  cv::putText(image, "distance to nearest body", {margin, y0 - text_h / 4}, cv::FONT_HERSHEY_SIMPLEX, small, white, thick,
              cv::LINE_AA);
  cv::putText(image, "d_s " + metres(ds), {margin, y0 + h + 3 * text_h / 4}, cv::FONT_HERSHEY_SIMPLEX, small, white, thick,
              cv::LINE_AA);
  const std::string right = "+" + metres(colours.span);
  int baseline = 0;
  const int tw = cv::getTextSize(right, cv::FONT_HERSHEY_SIMPLEX, small, thick, &baseline).width;
  cv::putText(image, right, {margin + w - tw, y0 + h + 3 * text_h / 4}, cv::FONT_HERSHEY_SIMPLEX, small, white, thick,
              cv::LINE_AA);
}

/// One monitor cycle for `state` and its overlay drawn into `image`.
CycleResult overlay_frame(cv::Mat& image, const Model& model, const State& state, Workspace& ws,
                          const viz::Camera& camera, const OverlayOptions& o) {
  const CycleResult result = run_cycle(model, state, ws);
  if (result.error != StateError::None) throw Error(describe_error(model, result));
  const Isometry X_camera_root = camera_pose(model, camera, state);
  const viz::TessellationOptions tess{.segments = o.segments};
  const viz::DistanceColours colours{.span = o.span, .alpha = o.alpha};
  if (o.meshes) {
    // The collision shapes at the configuration, pale and outlined, under the volumes.
    std::vector<viz::NamedMesh> bodies = viz::body_meshes(model, state, tess);
    for (viz::NamedMesh& m : bodies) m.rgba = {0.85f, 0.85f, 0.90f, 0.35f};
    viz::DrawOptions draw;
    draw.outline = true;
    viz::draw_meshes(image, camera.intrinsics, X_camera_root, bodies, draw);
  }
  if (o.draw_cloud) draw_sensed(image, model, state, ws, camera, X_camera_root, o.cloud, o.cloud_px);
  const std::vector<viz::NamedMesh> volumes = viz::swept_volume_meshes(model, ws, tess, colours);
  viz::draw_meshes(image, camera.intrinsics, X_camera_root, volumes);
  if (o.legend) draw_legend(image, model, &result, colours);
  return result;
}

/// Frames of an image sequence (printf pattern or folder) or a video file.
class FrameSource {
 public:
  explicit FrameSource(const std::string& input) {
    if (input.find('%') != std::string::npos) {
      static const std::regex pattern(R"(^[^%]*%0?[0-9]*d[^%]*$)");
      require(std::regex_match(input, pattern), "--frames '" + input + "': expected one %d-style number, e.g. frames/%04d.png");
      const auto name = [&](int i) {
        std::vector<char> b(input.size() + 32);
        std::snprintf(b.data(), b.size(), input.c_str(), i);
        return std::string(b.data());
      };
      int i = fs::exists(name(0)) ? 0 : 1;
      for (; fs::exists(name(i)); ++i) files_.push_back(name(i));
      require(!files_.empty(), "--frames '" + input + "': no file " + name(0) + " or " + name(1));
    } else if (fs::is_directory(input)) {
      for (const auto& e : fs::directory_iterator(input)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" ||
                                    ext == ".tif" || ext == ".tiff"))
          files_.push_back(e.path().string());
      }
      std::sort(files_.begin(), files_.end());
      require(!files_.empty(), "--frames '" + input + "': no images (.png, .jpg, .bmp, .tif) in the folder");
    } else {
      require(fs::is_regular_file(input), "--frames '" + input + "': no such file, folder or pattern");
      capture_.open(input);
      require(capture_.isOpened(), "--frames '" + input + "': cannot open as a video");
    }
  }

  bool is_video() const { return capture_.isOpened(); }
  double video_fps() const { return is_video() ? capture_.get(cv::CAP_PROP_FPS) : 0.0; }
  /// Frame count, -1 when the video does not say.
  int count() const {
    if (!is_video()) return static_cast<int>(files_.size());
    const double n = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    return n > 0 ? static_cast<int>(n) : -1;
  }

  /// The next frame as 8-bit BGR; false at the end.
  bool next(cv::Mat& frame) {
    if (is_video()) {
      if (!capture_.read(frame)) return false;
    } else {
      if (index_ >= files_.size()) return false;
      const std::string& f = files_[index_++];
      frame = cv::imread(f, cv::IMREAD_COLOR);
      require(!frame.empty(), "--frames: cannot read image '" + f + "'");
    }
    return true;
  }

 private:
  std::vector<std::string> files_;
  std::size_t index_ = 0;
  cv::VideoCapture capture_;
};

void progress(int done, int total) {
  const int width = 30;
  if (total > 0) {
    const int filled = std::min(width, width * done / total);
    std::fprintf(stderr, "\roverlay [%s%s] %d/%d frames", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), done, total);
  } else {
    std::fprintf(stderr, "\roverlay %d frames", done);
  }
  std::fflush(stderr);
}

int run_overlay_video(const Model& model, const viz::Camera& camera, const OverlayOptions& o) {
  const viz::StateLog log = viz::load_state_log(o.log, model);
  FrameSource source(o.frames);
  double fps = o.fps;
  if (fps <= 0) {
    require(source.is_video(), "--fps is required for an image sequence (its frames carry no time)");
    fps = source.video_fps();
    require(std::isfinite(fps) && fps > 0, "--frames '" + o.frames + "': the video has no frame rate; give --fps");
  }
  const double start = std::isnan(o.start) ? log.times.front() : o.start;
  const int total = source.count();
  const bool tty = isatty(STDERR_FILENO) != 0;
  cv::VideoWriter writer;
  Workspace ws(model, WorkspaceOptions{.volumes = VolumeSet::Every});  // drawn in the root frame
  cv::Mat frame;
  int done = 0, before_log = 0, after_log = 0, stops = 0;
  while (source.next(frame)) {
    if (done == 0) {
      require_size(frame, camera.intrinsics, "frame 0 of '" + o.frames + "'");
      std::string ext = fs::path(o.out).extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      const int fourcc = ext == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
      writer.open(o.out, fourcc, fps, frame.size());
      require(writer.isOpened(), "--out '" + o.out + "': cannot write a video (use .avi, MJPG)");
    } else {
      require_size(frame, camera.intrinsics, "frame " + std::to_string(done) + " of '" + o.frames + "'");
    }
    const double t = start + done / fps;
    const int sample = log.latest_at(t);
    if (sample < 0) {
      ++before_log;
      if (o.legend) draw_legend(frame, model, nullptr, {.span = o.span, .alpha = o.alpha});
    } else {
      if (t > log.times.back()) ++after_log;
      const CycleResult r = overlay_frame(frame, model, log.states[static_cast<std::size_t>(sample)], ws, camera, o);
      stops += r.verdict == Verdict::Stop;
    }
    writer.write(frame);
    ++done;
    if (tty) progress(done, total);
  }
  require(done > 0, "--frames '" + o.frames + "': no frames");
  progress(done, total > 0 ? total : done);
  std::fprintf(stderr, "\n");
  if (before_log > 0)
    std::fprintf(stderr, "kinsweep: %d frames precede the log's first sample (drawn as STOP, no state)\n", before_log);
  if (after_log > 0)
    std::fprintf(stderr, "kinsweep: %d frames follow the log's last sample (they show its state)\n", after_log);
  std::printf("%d frames at %.3f fps written to %s, %d with verdict STOP\n", done, fps, o.out.c_str(), stops);
  return kSafe;
}

int run_overlay(const OverlayOptions& o) {
  require(o.segments >= 4, "--segments must be >= 4");
  require(o.span > 0 && std::isfinite(o.span), "--span must be > 0");
  require(o.alpha >= 0 && o.alpha <= 1, "--alpha must be in [0, 1]");
  require(!o.draw_cloud || o.cloud.any(), "--draw-cloud needs --cloud or --depth");
  if (o.video) {
    require(!o.draw_cloud, "--draw-cloud draws one image, not a --video");
    require(!o.log.empty() && !o.frames.empty(), "overlay --video needs --log and --frames");
    require(o.state.empty() && o.image.empty(), "overlay --video takes --log and --frames, not --state and --image");
  } else {
    require(!o.state.empty() && !o.image.empty(), "overlay needs --state and --image (or --video with --log and --frames)");
    require(o.log.empty() && o.frames.empty(), "--log and --frames need --video");
  }
  const Model model = load(o.model);
  const viz::Camera camera = viz::load_camera(o.camera);
  if (o.video) return run_overlay_video(model, camera, o);

  const State state = load_state(o.state, model);
  cv::Mat image = cv::imread(o.image, cv::IMREAD_COLOR);
  require(!image.empty(), "--image '" + o.image + "': cannot read the image");
  require_size(image, camera.intrinsics, "--image '" + o.image + "'");
  Workspace ws(model, WorkspaceOptions{.volumes = VolumeSet::Every});  // drawn in the root frame
  const CycleResult result = overlay_frame(image, model, state, ws, camera, o);
  require(cv::imwrite(o.out, image), "--out '" + o.out + "': cannot write the image");
  std::printf("verdict: %s\n", result.verdict == Verdict::Stop ? "STOP" : "SAFE");
  return kSafe;
}

int run_render(const RenderOptions& o) {
  require(o.segments >= 4, "--segments must be >= 4");
  require(o.floor >= 0 && std::isfinite(o.floor), "--floor must be >= 0");
  const Model model = load(o.model);
  const State state = load_state(o.state, model);
  const viz::Camera camera = viz::load_camera(o.camera);
  viz::SyntheticOptions options;
  options.background =
      o.background == "textured" ? viz::SyntheticOptions::Background::Textured : viz::SyntheticOptions::Background::Plain;
  options.floor_size = o.floor;
  options.seed = o.seed;
  options.tessellation.segments = o.segments;
  require(!o.draw_cloud || o.cloud.any(), "--draw-cloud needs --cloud or --depth");
  const Isometry X_camera_root = camera_pose(model, camera, state);
  cv::Mat image = viz::render_synthetic(model, state, camera.intrinsics, X_camera_root, options);
  if (o.draw_cloud) {
    // Coloured by the swept volumes of the state's cycle, as the overlay.
    Workspace ws(model, WorkspaceOptions{.volumes = VolumeSet::Every});
    const CycleResult result = run_cycle(model, state, ws);
    if (result.error != StateError::None) throw Error(describe_error(model, result));
    draw_sensed(image, model, state, ws, camera, X_camera_root, o.cloud, o.cloud_px);
  }
  require(cv::imwrite(o.out, image), "--out '" + o.out + "': cannot write the image");
  if (!o.depth_out.empty()) {
    const viz::DepthRender depth = viz::render_depth(model, state, camera.intrinsics, X_camera_root, {});
    require(cv::imwrite(o.depth_out, viz::to_depth16(depth.depth, 0.001)),
            "--depth-out '" + o.depth_out + "': cannot write the image");
  }
  return kSafe;
}

const RegisterCommand register_overlay{[](CLI::App& app) -> std::pair<CLI::App*, CommandRunner> {
  auto o = std::make_shared<OverlayOptions>();
  CLI::App* sub = app.add_subcommand(
      "overlay", "Draw the swept volumes of one monitor cycle onto a camera image, or onto every frame of a video");
  add_model_options(*sub, o->model);
  sub->add_option("--state", o->state, "STATE.json (one image)");
  sub->add_option("--camera", o->camera, "CAMERA.json: intrinsics and pose (kinsweep calibrate)")->required();
  sub->add_option("--image", o->image, "Camera image to draw on (one image)");
  sub->add_option("--out", o->out, "Output image (.png, .jpg) or, with --video, video (.avi)")->required();
  sub->add_flag("--meshes", o->meshes, "Also draw the bodies' collision shapes at the configuration");
  sub->add_option("--segments", o->segments, "Tessellation: segments per full circle (default 16)");
  sub->add_option("--span", o->span, "Colour ramp: metres from red (safety distance) to green (default 0.25)");
  sub->add_option("--alpha", o->alpha, "Opacity of the volumes (default 0.4)");
  sub->add_flag("!--no-legend", o->legend, "Leave out the verdict and the colour ramp");
  sub->add_flag("--video", o->video, "Replay a joint-state log over a video or an image sequence");
  sub->add_option("--log", o->log, "--video: joint-state log (.csv or .jsonl, docs/overlay.md)");
  sub->add_option("--frames", o->frames, "--video: video file, image folder, or pattern like frames/%04d.png");
  sub->add_option("--fps", o->fps, "--video: frame rate (default: the video's; required for images)");
  sub->add_option("--start", o->start, "--video: log time of the first frame [s] (default: the first sample)");
  add_cloud_view_options(*sub, o->cloud);
  sub->add_flag("--draw-cloud", o->draw_cloud, "Draw the cloud's points, coloured by distance to the nearest volume");
  sub->add_option("--cloud-px", o->cloud_px, "Radius of a drawn cloud point [px] (default 1)");
  return {sub, [o] { return run_overlay(*o); }};
}};

const RegisterCommand register_render{[](CLI::App& app) -> std::pair<CLI::App*, CommandRunner> {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "Synthetic camera image of the robot's bodies at a state's configuration");
  add_model_options(*sub, o->model);
  sub->add_option("--state", o->state, "STATE.json (positions; motion is ignored)")->required();
  sub->add_option("--camera", o->camera, "CAMERA.json: intrinsics and pose")->required();
  sub->add_option("--out", o->out, "Output image (.png)")->required();
  sub->add_option("--background", o->background, "plain (default) or textured")
      ->check(CLI::IsMember({"plain", "textured"}));
  sub->add_option("--floor", o->floor, "Checkered floor at z = 0, this many metres square (default 0: none)");
  sub->add_option("--segments", o->segments, "Tessellation: segments per full circle (default 24)");
  sub->add_option("--seed", o->seed, "Seed of the textured background");
  sub->add_option("--depth-out", o->depth_out, "Also write the bodies' depth image (16-bit PNG, millimetres; exact SSCH ray casts)");
  add_cloud_view_options(*sub, o->cloud);
  sub->add_flag("--draw-cloud", o->draw_cloud, "Draw the cloud's points, coloured by distance to the nearest volume");
  sub->add_option("--cloud-px", o->cloud_px, "Radius of a drawn cloud point [px] (default 1)");
  return {sub, [o] { return run_render(*o); }};
}};

}  // namespace
}  // namespace kinsweep::cli
