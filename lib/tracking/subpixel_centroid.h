#pragma once
// Sub-pixel centre of a dark dot from its grey levels. A thresholded region (what vpDot2
// measures) throws away the partial coverage of the edge pixels, which leaves centroid
// errors near 0.1 px on 20 px dots; weighting every pixel near the dot by its darkness keeps
// it and brings the error to a few hundredths of a pixel, also under sensor noise.
// Coordinates in the pixel-centre convention (pixel (i, j) at (i, j)); see feature_tracker.h.

#include <Eigen/Core>
#include <string>

#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct DotCentroid {
  bool ok = false;
  Vector2 centroid = Vector2::Zero();  // pixels
  double background = 0.0;             // gray level, median of the ring around the window
  double contrast = 0.0;               // gray levels, background - darkest pixel of the window
  std::string failure;                 // why not ok
};

// Where to look: the dot's ellipse, grown by a margin that takes in its blurred edge, and a
// thin ring beyond that gives the background. The window follows the dot's own shape rather
// than a square so that it stays on the dot's immediate surround (in the camera sim a plate
// only 0.25 dot diameters wider than the dot, on a darker table).
struct DotWindow {
  // Second central moments of the dot's thresholded region (pixels^2), i.e. the covariance
  // of its pixel positions; a uniform ellipse of semi-axes a, b has eigenvalues a^2/4, b^2/4.
  Eigen::Matrix2d moments = Eigen::Matrix2d::Identity();
  double margin = 2.0;      // pixels added to both semi-axes
  double ring_width = 1.5;  // pixels of background ring beyond the window
};

// Grey-level weighted centroid sum(w_i x_i) / sum(w_i) of the dot near `initial`, with
// w_i = background - I_i over the window centred on the current estimate, re-centred
// `iterations` times. The weights are not clipped at zero so that background noise averages
// out instead of adding a bias.
// Fails if the ring leaves the image, the contrast is below min_contrast, the moments are not
// a proper ellipse, or the estimate moves by more than half the dot's smaller semi-axis from
// `initial` (something else is in the window).
DotCentroid RefineDarkDotCentroid(const GrayImage& image, const Vector2& initial,
                                  const DotWindow& window, int iterations, double min_contrast);

}  // namespace pbvs
