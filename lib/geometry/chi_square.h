#pragma once
// Quantiles of the chi-square distribution, for consistency gates (Wilson-Hilferty: the cube
// root of chi-square(k) / k is nearly normal; within 1 % of the exact quantile for k >= 2 at
// the 0.999 level, closer for larger k).

#include <cmath>

namespace pbvs {

// z: the standard normal quantile of the level, e.g. 3.0902 for 0.999. dof >= 1.
inline double ChiSquareQuantile(int dof, double z) {
  const double k = static_cast<double>(dof);
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

inline constexpr double kNormalQuantile999 = 3.090232306167813;

}  // namespace pbvs
