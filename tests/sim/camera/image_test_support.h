#pragma once
// Helpers for the camera sim tests: dark blobs (connected components) with their areas and
// intensity centroids, AprilTag detection, and the shipped camera sim config.

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/camera/camera_sim_config.h"
#include "sim/camera/gl_projection.h"
#include "sim/camera/render_scene.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {
namespace test {

// Intrinsics with nothing round (px != py, the principal point off centre), so that a swapped
// axis or a half-pixel error in the projection shows.
inline CameraIntrinsics OddIntrinsics() {
  CameraIntrinsics k;
  k.px = 812.5;
  k.py = 771.25;
  k.u0 = 331.3;
  k.v0 = 228.7;
  k.width = 640;
  k.height = 480;
  return k;
}

inline std::string ShippedCameraSimConfig() {
  return std::string(PBVS_SOURCE_DIR) + "/config/camera_sim.yaml";
}

inline FloatImage ToFloat(const GrayImage& image) {
  FloatImage out;
  out.width = image.width;
  out.height = image.height;
  out.pixels.assign(image.pixels.begin(), image.pixels.end());
  return out;
}

struct Blob {
  double area = 0.0;      // px^2, antialiased: sum of the darkness fractions
  Vector2 centroid = Vector2::Zero();  // px, darkness-weighted, bus convention (kPixelCentre)
  int pixel_count = 0;    // pixels below the threshold
};

// Dark connected components (4-neighbour) of pixels below `threshold`. Each blob's area and
// centroid weigh every pixel within `grow` pixels of the component by
// clamp((background - I) / (background - foreground), 0, 1), so antialiased edges count by
// the fraction they are covered. Blobs touching the image border are dropped.
inline std::vector<Blob> FindDarkBlobs(const FloatImage& image, float threshold,
                                       float background, float foreground, int grow = 2) {
  const int w = image.width, h = image.height;
  std::vector<int> label(static_cast<size_t>(w) * h, -1);
  std::vector<Blob> blobs;
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (label[start] >= 0 || image.pixels[start] >= threshold) continue;
    const int id = static_cast<int>(blobs.size());
    int min_u = w, max_u = -1, min_v = h, max_v = -1, count = 0;
    stack.assign(1, start);
    label[start] = id;
    while (!stack.empty()) {
      const int index = stack.back();
      stack.pop_back();
      const int u = index % w, v = index / w;
      ++count;
      min_u = std::min(min_u, u); max_u = std::max(max_u, u);
      min_v = std::min(min_v, v); max_v = std::max(max_v, v);
      const int neighbours[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& d : neighbours) {
        const int nu = u + d[0], nv = v + d[1];
        if (nu < 0 || nv < 0 || nu >= w || nv >= h) continue;
        const int n = nv * w + nu;
        if (label[n] < 0 && image.pixels[n] < threshold) {
          label[n] = id;
          stack.push_back(n);
        }
      }
    }
    Blob blob;
    blob.pixel_count = count;
    blobs.push_back(blob);
    if (min_u - grow < 0 || min_v - grow < 0 || max_u + grow >= w || max_v + grow >= h) {
      blobs.back().pixel_count = -1;  // touches the border: dropped below
      continue;
    }
    double sum = 0.0, su = 0.0, sv = 0.0;
    for (int v = min_v - grow; v <= max_v + grow; ++v) {
      for (int u = min_u - grow; u <= max_u + grow; ++u) {
        const double darkness = std::clamp(
            (background - image.at(u, v)) / (background - foreground), 0.0f, 1.0f);
        sum += darkness;
        su += darkness * u;
        sv += darkness * v;
      }
    }
    blobs.back().area = sum;
    blobs.back().centroid = Vector2(su / sum, sv / sum) + Vector2::Constant(kPixelCentre);
  }
  blobs.erase(std::remove_if(blobs.begin(), blobs.end(),
                             [](const Blob& b) { return b.pixel_count < 0; }),
              blobs.end());
  return blobs;
}

// The blob whose centroid is nearest uv (nullptr if none).
inline const Blob* NearestBlob(const std::vector<Blob>& blobs, const Vector2& uv) {
  const Blob* best = nullptr;
  for (const Blob& blob : blobs) {
    if (best == nullptr || (blob.centroid - uv).norm() < (best->centroid - uv).norm()) {
      best = &blob;
    }
  }
  return best;
}

struct TagDetection {
  int id = -1;
  Vector2 centre;  // px
  int hamming = 0;
};

// The AprilTag library's pixel convention: it puts the centre of pixel (i, j) at
// (i + 0.5, j + 0.5) (apriltag_quad_thresh.c, "adjust for pixel center bias"); ViSP's
// vpDetectorAprilTag passes its coordinates on unchanged.
inline constexpr double kAprilTagPixelCentre = 0.5;

// tag36h11 detections with the apriltag library's detector at full resolution
// (quad_decimate 1, no blur: ViSP's vpDetectorAprilTag defaults wrap the same calls), centres
// converted to the bus convention.
inline std::vector<TagDetection> DetectTags36h11(const GrayImage& image) {
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(detector, family, 2);
  detector->quad_decimate = 1.0f;
  detector->quad_sigma = 0.0f;
  detector->refine_edges = 1;
  detector->nthreads = 1;
  std::vector<uint8_t> pixels = image.pixels;
  image_u8_t im{image.width, image.height, image.width, pixels.data()};
  zarray_t* detections = apriltag_detector_detect(detector, &im);
  std::vector<TagDetection> result;
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    const Vector2 centre = Vector2(det->c[0], det->c[1]) -
                           Vector2::Constant(kAprilTagPixelCentre - kPixelCentre);
    result.push_back({det->id, centre, det->hamming});
  }
  apriltag_detections_destroy(detections);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  return result;
}

}  // namespace test
}  // namespace pbvs
