// Drawing root-frame triangle meshes into camera images through a pinhole camera with lens
// distortion: translucent overlays on photographs, and opaque synthetic camera images.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <opencv2/core.hpp>

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/viz/camera.hpp"
#include "kinsweep/viz/ssch_mesh.hpp"
#include "kinsweep/viz/triangle_mesh.hpp"

namespace kinsweep::viz {

/// How draw_meshes() shades and composites. Frames: camera (OpenCV: x right, y down, z forward).
struct DrawOptions {
  /// [m] Triangles are clipped at z_camera = near; nothing behind the camera is drawn.
  double near = 0.02;
  /// Skip triangles whose outside faces away from the camera (closed meshes show their
  /// front surface once, so a translucent mesh blends each pixel once).
  bool cull_back_faces = true;
  /// Per-pixel depth test on top of the far-to-near order: needed for opaque scenes whose
  /// meshes interpenetrate. Off for overlays, where translucent volumes show each other.
  bool depth_test = false;
  /// Direction towards the light in the camera frame (normalised when used): above, left
  /// and behind the camera.
  Vec3 light_camera{-0.4, -0.6, -1.0};
  /// Share of the colour lit whatever the normal; the rest is Lambert (n · l).
  double ambient = 0.35;
  /// Multiplies every mesh's alpha.
  float opacity = 1.0f;
  /// Draw each mesh's silhouette on top, in its colour darkened by half.
  bool outline = false;
  int outline_thickness = 1;
  /// Straight image edges only approximate distorted projections: a triangle edge whose
  /// projected midpoint lies farther than this [px] from the straight edge is halved.
  double max_curve_error_px = 0.5;
};

/// Draws meshes (vertices in the root frame, colours linear RGB with alpha = opacity) into a
/// CV_8UC3 BGR image (sRGB) seen by a camera at X_camera_root, with `intrinsics`' lens
/// distortion. Triangles are clipped to the near plane and to the region where the
/// distortion model is valid, back faces culled, sorted far to near (painter's algorithm;
/// ties by mesh and triangle index), shaded by Lambert with vertex normals, and blended
/// with the mesh alpha. Deterministic: same inputs, bit-identical image. Throws Error if
/// the image is not CV_8UC3 of the intrinsics' size.
void draw_meshes(cv::Mat& image_bgr, const Intrinsics& intrinsics, const Isometry& X_camera_root,
                 std::span<const NamedMesh> meshes_root, const DrawOptions& options = {});

/// The 8-bit BGR (sRGB) colour draw_meshes() paints a linear RGB colour in, unshaded:
/// for legends that must match the meshes.
cv::Scalar bgr_of(const std::array<float, 4>& rgba);

/// Behind the robot in a synthetic image.
struct SyntheticOptions {
  enum class Background {
    Plain,    ///< one colour (`background_bgr`): robot pixels are exactly those that differ
    Textured  ///< a checkerboard with seeded noise, for feature-based tests
  };
  Background background = Background::Plain;
  std::array<std::uint8_t, 3> background_bgr{48, 40, 36};
  int checker_px = 40;          ///< Textured: checker square size [px]
  std::uint64_t seed = 1;       ///< Textured: noise seed
  /// A checkered floor in the root frame's z = 0 plane, `floor_size` metres square around
  /// the origin with `floor_tile` metre tiles (0: no floor).
  double floor_size = 0.0;
  double floor_tile = 0.5;
  std::array<float, 4> robot_rgba{0.72f, 0.74f, 0.80f, 1.0f};
  std::array<float, 4> environment_rgba{0.55f, 0.40f, 0.26f, 1.0f};  ///< bodies fixed to the root
  TessellationOptions tessellation{.segments = 24};
  DrawOptions draw{.cull_back_faces = true, .depth_test = true, .ambient = 0.3};
};

/// A synthetic camera image of opaque meshes: the background, then the meshes (their own
/// colours, alpha ignored) with a depth buffer. Size from the intrinsics.
cv::Mat render_synthetic(const Intrinsics& intrinsics, const Isometry& X_camera_root,
                         std::span<const NamedMesh> meshes_root, const SyntheticOptions& options = {});

/// The robot's bodies at configuration_of(state) (scene.hpp body_meshes), robot bodies in
/// robot_rgba (brightness varied per link so links stay apart) and bodies fixed to the root
/// in environment_rgba, rendered by render_synthetic(). Throws Error on an invalid state.
cv::Mat render_synthetic(const Model& model, const State& state, const Intrinsics& intrinsics,
                         const Isometry& X_camera_root, const SyntheticOptions& options = {});

}  // namespace kinsweep::viz
