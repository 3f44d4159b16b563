#pragma once
// Synthetic camera images for the tracker tests, drawn with OpenCV: anti-aliased dark dots at
// sub-pixel centres on a light plate, tag36h11 AprilTags under a homography, Gaussian noise.
// Positions are given and returned in the bus convention of image_feature_t (origin at the
// top-left corner of the top-left pixel; see lib/tracking/feature_tracker.h), so that a test
// compares tracker output with them directly.

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "lcm_bridge/bus_types.h"

namespace pbvs {
namespace test {

constexpr int kImageWidth = 640;
constexpr int kImageHeight = 480;
constexpr uint8_t kPlateGray = 200;
constexpr uint8_t kDotGray = 40;

// The paper target's dots seen head on from 0.25 m with px = 800: 3.2 px per mm, so the
// 6..10 mm dots of config/target.yaml are 19.2..32 px across.
constexpr double kPixelsPerMm = 3.2;
inline const std::vector<int> kLabels = {1, 2, 3, 4, 5};
inline const std::vector<double> kDiametersM = {0.006, 0.007, 0.008, 0.009, 0.010};

struct Dot {
  int label = 0;
  Vector2 uv = Vector2::Zero();  // pixels, bus convention
  double diameter_px = 0.0;
};

// The five dots at a spread of sub-pixel positions, label k with diameter kDiametersM[k-1].
inline std::vector<Dot> PaperDots(const Vector2& shift = Vector2::Zero()) {
  const std::vector<Vector2> centres = {
      {150.3, 140.7}, {300.61, 120.25}, {460.18, 190.9}, {220.77, 330.42}, {420.05, 350.56}};
  std::vector<Dot> dots;
  for (size_t i = 0; i < kLabels.size(); ++i) {
    dots.push_back({kLabels[i], centres[i] + shift, kDiametersM[i] * 1000.0 * kPixelsPerMm});
  }
  return dots;
}

inline cv::Mat PlateImage(int width = kImageWidth, int height = kImageHeight) {
  return cv::Mat(height, width, CV_8UC1, cv::Scalar(kPlateGray));
}

// Filled anti-aliased discs; OpenCV, like the bus, puts pixel centres at integers.
inline void DrawDots(cv::Mat* image, const std::vector<Dot>& dots) {
  constexpr int kShift = 8;
  constexpr double kScale = 1 << kShift;
  for (const Dot& dot : dots) {
    const cv::Point centre(static_cast<int>(std::lround(dot.uv.x() * kScale)),
                           static_cast<int>(std::lround(dot.uv.y() * kScale)));
    const int radius = static_cast<int>(std::lround(0.5 * dot.diameter_px * kScale));
    cv::circle(*image, centre, radius, cv::Scalar(kDotGray), cv::FILLED, cv::LINE_AA, kShift);
  }
}

// Adds zero-mean Gaussian noise of `sigma` gray levels (rounded, saturated).
inline void AddNoise(cv::Mat* image, double sigma, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int v = 0; v < image->rows; ++v) {
    uint8_t* row = image->ptr<uint8_t>(v);
    for (int u = 0; u < image->cols; ++u) {
      row[u] = cv::saturate_cast<uint8_t>(std::lround(row[u] + noise(rng)));
    }
  }
}

inline GrayImage ToGrayImage(const cv::Mat& image, int64_t seq = 0, int64_t utime = 0) {
  GrayImage gray;
  gray.utime = utime;
  gray.seq = seq;
  gray.width = image.cols;
  gray.height = image.rows;
  gray.pixels.resize(static_cast<size_t>(image.cols) * image.rows);
  for (int v = 0; v < image.rows; ++v) {
    std::memcpy(gray.pixels.data() + static_cast<size_t>(v) * image.cols, image.ptr<uint8_t>(v),
                static_cast<size_t>(image.cols));
  }
  return gray;
}

// The camera sim's look (sim/camera/scene.h): each dot on its own light square plate,
// plate_scale dot diameters across and turned by `angle`, on a mid-grey table; grey levels
// as its default shading gives them (table 0.5, plate 0.85, dot 0.06 of ~250).
constexpr uint8_t kSimTableGray = 125;
constexpr uint8_t kSimPlateGray = 212;
constexpr uint8_t kSimDotGray = 15;

inline GrayImage SimLikeDotImage(const std::vector<Dot>& dots, double angle,
                                 double noise_sigma = 0.0, uint32_t seed = 1,
                                 double plate_scale = 1.5) {
  constexpr int kShift = 8;
  constexpr double kScale = 1 << kShift;
  cv::Mat image = PlateImage();
  image.setTo(cv::Scalar(kSimTableGray));
  for (const Dot& dot : dots) {
    const double h = 0.5 * plate_scale * dot.diameter_px;
    std::vector<cv::Point> corners;
    for (int k = 0; k < 4; ++k) {
      const double a = angle + M_PI / 4.0 + k * M_PI / 2.0;
      const Vector2 c =
          dot.uv - Vector2::Constant(0.5) + std::sqrt(2.0) * h * Vector2(std::cos(a), std::sin(a));
      corners.emplace_back(static_cast<int>(std::lround(c.x() * kScale)),
                           static_cast<int>(std::lround(c.y() * kScale)));
    }
    cv::fillConvexPoly(image, corners, cv::Scalar(kSimPlateGray), cv::LINE_AA, kShift);
  }
  cv::Mat disc_layer = image.clone();
  DrawDots(&disc_layer, dots);
  // DrawDots paints kDotGray; repaint with the sim's darker dot level in proportion.
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double below = image.at<uint8_t>(v, u);
      const double drawn = disc_layer.at<uint8_t>(v, u);
      const double coverage = (below - drawn) / std::max(1.0, below - kDotGray);
      image.at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(
          std::lround(below + std::clamp(coverage, 0.0, 1.0) * (kSimDotGray - below)));
    }
  }
  if (noise_sigma > 0.0) AddNoise(&image, noise_sigma, seed);
  return ToGrayImage(image);
}

inline GrayImage DotImage(const std::vector<Dot>& dots, double noise_sigma = 0.0, uint32_t seed = 1,
                          int64_t seq = 0) {
  cv::Mat image = PlateImage();
  DrawDots(&image, dots);
  if (noise_sigma > 0.0) AddNoise(&image, noise_sigma, seed);
  return ToGrayImage(image, seq, 1000000 + seq * 33333);
}

// A tag36h11 tag drawn under the homography H from tag coordinates (cells, origin at the
// corner of the tag image including its white border, so the tag spans [0, 10]^2) to bus
// image coordinates. Supersampled 4x and box-filtered, like a camera integrating over pixels.
struct TagPlacement {
  int id = 0;
  cv::Matx33d H = cv::Matx33d::eye();
};

// The image of the tag's centre (5, 5) under H, bus convention.
inline Vector2 TagCentre(const TagPlacement& tag) {
  const cv::Vec3d p = tag.H * cv::Vec3d(5.0, 5.0, 1.0);
  return Vector2(p[0] / p[2], p[1] / p[2]);
}

// The homography sending the tag's corners (0,0), (10,0), (10,10), (0,10) to `corners`
// (bus convention, in that order).
inline cv::Matx33d TagHomography(const std::vector<Vector2>& corners) {
  std::vector<cv::Point2f> from = {{0.f, 0.f}, {10.f, 0.f}, {10.f, 10.f}, {0.f, 10.f}};
  std::vector<cv::Point2f> to;
  for (const Vector2& c : corners)
    to.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  return cv::Matx33d(cv::getPerspectiveTransform(from, to));
}

inline GrayImage TagImage(const std::vector<TagPlacement>& tags, double noise_sigma = 0.0,
                          uint32_t seed = 1, uint8_t background = 150) {
  constexpr int kSuper = 4;        // output supersampling
  constexpr int kCellPixels = 32;  // source pixels per tag cell
  cv::Mat high(kImageHeight * kSuper, kImageWidth * kSuper, CV_8UC1, cv::Scalar(background));
  apriltag_family_t* family = tag36h11_create();
  for (const TagPlacement& tag : tags) {
    image_u8_t* code = apriltag_to_image(family, static_cast<uint32_t>(tag.id));
    cv::Mat cells(code->height, code->width, CV_8UC1, code->buf, static_cast<size_t>(code->stride));
    cv::Mat source;
    cv::resize(cells, source, cv::Size(), kCellPixels, kCellPixels, cv::INTER_NEAREST);
    // Source pixel x_s (centre convention) is at tag coordinate (x_s + 0.5) / kCellPixels; a
    // bus coordinate x (pixel centres at integers) is at supersampled pixel
    // kSuper * x + (kSuper - 1) / 2, the centre of the kSuper pixels INTER_AREA averages.
    const cv::Matx33d from_source(1.0 / kCellPixels, 0.0, 0.5 / kCellPixels, 0.0, 1.0 / kCellPixels,
                                  0.5 / kCellPixels, 0.0, 0.0, 1.0);
    const double offset = 0.5 * (kSuper - 1);
    const cv::Matx33d to_high(kSuper, 0.0, offset, 0.0, kSuper, offset, 0.0, 0.0, 1.0);
    const cv::Matx33d M = to_high * tag.H * from_source;
    cv::warpPerspective(source, high, cv::Mat(M), high.size(), cv::INTER_LINEAR,
                        cv::BORDER_TRANSPARENT);
    // image_u8_destroy is not exported by Debian's libapriltag (it is in libapriltag-utils);
    // it frees the two blocks image_u8_create allocated, as this does.
    free(code->buf);
    free(code);
  }
  tag36h11_destroy(family);
  cv::Mat image;
  cv::resize(high, image, cv::Size(kImageWidth, kImageHeight), 0.0, 0.0, cv::INTER_AREA);
  if (noise_sigma > 0.0) AddNoise(&image, noise_sigma, seed);
  return ToGrayImage(image);
}

}  // namespace test
}  // namespace pbvs
