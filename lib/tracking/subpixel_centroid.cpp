#include "tracking/subpixel_centroid.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

namespace pbvs {

DotCentroid RefineDarkDotCentroid(const GrayImage& image, const Vector2& initial,
                                  const DotWindow& window, int iterations, double min_contrast) {
  DotCentroid result;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(window.moments);
  if (eigen.info() != Eigen::Success || !(eigen.eigenvalues().minCoeff() > 0.0) ||
      !eigen.eigenvalues().allFinite()) {
    result.failure = "expected positive-definite dot moments";
    return result;
  }
  // Semi-axes of the dot along the eigenvectors, then of the window and of the ring's outside.
  const Eigen::Vector2d dot_axes = 2.0 * eigen.eigenvalues().cwiseSqrt();
  const Eigen::Vector2d inner = dot_axes.array() + window.margin;
  const Eigen::Vector2d outer = inner.array() + window.ring_width;
  const Eigen::Matrix2d to_axes = eigen.eigenvectors().transpose();
  const double reach = outer.maxCoeff();

  Vector2 estimate = initial;
  std::vector<uint8_t> ring;
  for (int iteration = 0; iteration < std::max(iterations, 1); ++iteration) {
    const int u_first = static_cast<int>(std::floor(estimate.x() - reach));
    const int u_last = static_cast<int>(std::ceil(estimate.x() + reach));
    const int v_first = static_cast<int>(std::floor(estimate.y() - reach));
    const int v_last = static_cast<int>(std::ceil(estimate.y() + reach));
    if (u_first < 0 || v_first < 0 || u_last >= image.width || v_last >= image.height) {
      std::ostringstream failure;
      failure << "refinement window around (" << estimate.x() << ", " << estimate.y()
              << ") leaves the image";
      result.failure = failure.str();
      return result;
    }

    // One pass sorts the pixels into window and ring; the window's are kept for the sums.
    ring.clear();
    uint8_t darkest = 255;
    double sum_i = 0.0;
    double sum_iu = 0.0;
    double sum_iv = 0.0;
    double count = 0.0;
    double sum_u = 0.0;
    double sum_v = 0.0;
    for (int v = v_first; v <= v_last; ++v) {
      const uint8_t* row = image.pixels.data() + static_cast<size_t>(v) * image.width;
      for (int u = u_first; u <= u_last; ++u) {
        const Eigen::Vector2d p = to_axes * Eigen::Vector2d(u - estimate.x(), v - estimate.y());
        const double q_inner = (p.array() / inner.array()).square().sum();
        if (q_inner <= 1.0) {
          const double value = row[u];
          darkest = std::min(darkest, row[u]);
          sum_i += value;
          sum_iu += value * u;
          sum_iv += value * v;
          count += 1.0;
          sum_u += u;
          sum_v += v;
        } else if ((p.array() / outer.array()).square().sum() <= 1.0) {
          ring.push_back(row[u]);
        }
      }
    }
    if (ring.empty() || count == 0.0) {
      result.failure = "expected a refinement window and ring of at least one pixel";
      return result;
    }
    // The median: robust to a neighbour or a plate edge clipping part of the ring.
    std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
    const double background = ring[ring.size() / 2];
    result.background = background;
    result.contrast = background - darkest;
    if (result.contrast < min_contrast) {
      std::ostringstream failure;
      failure << "expected a dot contrast >= " << min_contrast << " gray levels, received "
              << result.contrast;
      result.failure = failure.str();
      return result;
    }
    // sum over the window of (background - I) and of (background - I) * x.
    const double sum_w = background * count - sum_i;
    if (!(sum_w > 0.0)) {
      result.failure = "expected a dark dot in the refinement window, received none";
      return result;
    }
    estimate =
        Vector2((background * sum_u - sum_iu) / sum_w, (background * sum_v - sum_iv) / sum_w);
    const double max_shift = 0.5 * dot_axes.minCoeff();
    if ((estimate - initial).norm() > max_shift) {
      std::ostringstream failure;
      failure << "expected the refined centre within " << max_shift
              << " px of the thresholded one, received a shift of (" << estimate.x() - initial.x()
              << ", " << estimate.y() - initial.y() << ")";
      result.failure = failure.str();
      return result;
    }
  }
  result.ok = true;
  result.centroid = estimate;
  return result;
}

}  // namespace pbvs
