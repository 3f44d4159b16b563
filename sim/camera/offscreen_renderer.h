#pragma once
// Renders a RenderScene through the pinhole of lib/camera into an 8-bit-accurate grey image,
// offscreen with OSMesa (Mesa's software rasteriser; no display, no GPU). Antialiasing by
// supersampling: the scene is rasterised at `supersampling` times the image size, with GL
// sample points at the sub-pixel centres, and box-filtered down, so each output pixel is
// the area fraction of what covers it (to 1 / supersampling^2) and intensity centroids are
// sub-pixel accurate. The projection is gl_projection.h's. GL and OSMesa headers stay in the
// .cpp.

#include <memory>
#include <string>

#include "camera/pinhole_camera.h"
#include "sim/camera/render_scene.h"
#include "geometry/pose.h"

namespace pbvs {

struct OffscreenRendererOptions {
  int supersampling = 3;   // sub-pixels per pixel along u and v, in [1, 8]
  double near_clip = 0.01; // m, along the optical axis
  double far_clip = 10.0;  // m
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

// Each renderer owns an OSMesa context and makes it current on every call, so several can
// live in one process; use each from one thread at a time.
class OffscreenRenderer {
 public:
  // Creates the OSMesa context and a supersampled render target. Throws std::runtime_error if
  // OSMesa cannot create them (e.g. the size exceeds the implementation's limit).
  explicit OffscreenRenderer(const CameraIntrinsics& intrinsics,
                             const OffscreenRendererOptions& options = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Uploads the textures and compiles the geometry once; replaces any earlier scene. Throws
  // std::invalid_argument for a malformed scene (bad texture index or size, grey outside
  // [0, 1]).
  void SetScene(const RenderScene& scene);

  // The scene seen by a camera at X_WC (C: x right, y down, z along the optical axis): grey
  // levels in [0, 255], intrinsics.width x intrinsics.height, v down. Throws
  // std::runtime_error on an OpenGL error.
  FloatImage Render(const Pose& X_WC);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const OffscreenRendererOptions& options() const { return options_; }
  // GL_RENDERER and GL_VERSION, for the start-up log (e.g. "llvmpipe (LLVM 15.0.6, ...)").
  std::string gl_description() const;

 private:
  struct Impl;
  CameraIntrinsics intrinsics_;
  OffscreenRendererOptions options_;
  std::unique_ptr<Impl> impl_;
};

// Box filter: each output pixel is the mean of its factor x factor block of `input`
// (width and height multiples of factor, row-major). Exposed for tests.
FloatImage BoxDownsample(const uint8_t* input, int input_width, int input_height, int factor);

}  // namespace pbvs
