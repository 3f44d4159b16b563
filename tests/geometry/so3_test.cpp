#include "geometry/so3.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

TEST(So3Test, SkewIsTheCrossProductAndAntisymmetric) {
  const Vector3 a(0.3, -1.2, 2.5), b(-0.7, 0.4, 1.1);
  EXPECT_TRUE((Skew(a) * b).isApprox(a.cross(b), 1e-15));
  EXPECT_TRUE((Skew(a) + Skew(a).transpose()).isZero(0.0));
  EXPECT_TRUE((Skew(a) * a).isZero(1e-15));
}

}  // namespace
}  // namespace pbvs
