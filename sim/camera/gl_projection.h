#pragma once
// The OpenGL projection that reproduces the pinhole of lib/camera exactly, so rendered
// features land where PinholeCamera::Project puts them.
//
// Pixel convention: the bus's and lib/camera's (lcm_types/image_feature_t.lcm): the centre
// of the pixel in column i, row j is (i, j), as in ViSP and OpenCV, so that pixel covers
// [i - 0.5, i + 0.5) x [j - 0.5, j + 0.5). GL's window coordinates (and the AprilTag
// library's) put pixel centres at i + 0.5 instead; kPixelCentre below is the one place that
// maps between them for the renderer.
//
// Eye coordinates are the camera frame C itself (x right, y down, z along the optical axis),
// so the modelview matrix is X_CW and no axis flip is needed. With the viewport covering the
// whole (supersampled) render target of s*width x s*height, the matrix maps p_C to window
// coordinates
//   x_w = s * (u - kPixelCentre + 0.5),  y_w = s * (v - kPixelCentre + 0.5),
//   u = u0 + px X/Z,  v = v0 + py Y/Z,
// so image pixel (i, j) is the s x s block of window pixels [s i, s i + s) x [s j, s j + s),
// whose GL sample points sit at their centres, and box-filtering the blocks gives each
// pixel the area fraction of what covers it. y_w grows with v, so the image is upside down
// in GL's y-up window, which makes glReadPixels' bottom-up rows come out v-down. The
// handedness flip is harmless: nothing is culled.

#include <Eigen/Core>

#include "camera/pinhole_camera.h"

namespace pbvs {

// Image coordinates (pixels) of the centre of pixel (0, 0) along u and along v.
inline constexpr double kPixelCentre = 0.0;

// Column-major 4x4 (pass .data() to glLoadMatrixd). near_clip < far_clip, both > 0 (m); the
// normalised depth rises with Z from -1 at near_clip to +1 at far_clip.
Eigen::Matrix4d PinholeProjectionMatrix(const CameraIntrinsics& intrinsics, double near_clip,
                                        double far_clip);

// Window coordinates of p_C under that matrix and a viewport of supersampling * (width,
// height): what GL computes, for tests. Returns (x_w, y_w).
Eigen::Vector2d WindowFromCamera(const Eigen::Matrix4d& projection,
                                 const CameraIntrinsics& intrinsics, int supersampling,
                                 const Vector3& p_C);

}  // namespace pbvs
