#include "geometry/visp_adapter.h"

#include <gtest/gtest.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRzyxVector.h>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

TEST(VispAdapterTest, PoseRoundTripIsExact) {
  const Pose X_AB = MakePose(RotationFromRpy(Vector3(0.3, -0.4, 1.2)), Vector3(0.1, -0.2, 0.3));
  vpHomogeneousMatrix aMb;
  ToVisp(X_AB, &aMb);
  EXPECT_DOUBLE_EQ(aMb[0][3], 0.1);
  EXPECT_DOUBLE_EQ(aMb[2][3], 0.3);
  EXPECT_TRUE(FromVisp(aMb).isApprox(X_AB, 1e-15));
}

TEST(VispAdapterTest, TransformsPointsLikeVisp) {
  const Pose X_AB = MakePose(RotationFromRpy(Vector3(-0.7, 0.2, 0.5)), Vector3(1.0, 2.0, 3.0));
  vpHomogeneousMatrix aMb;
  ToVisp(X_AB, &aMb);
  const vpColVector p_B({0.3, -0.1, 0.7, 1.0});
  const vpColVector p_A = aMb * p_B;
  const Vector3 expected = X_AB * Vector3(0.3, -0.1, 0.7);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p_A[i], expected[i], 1e-14);
}

TEST(VispAdapterTest, RpyMatchesVispRzyxVector) {
  const Vector3 rpy(0.4, -0.3, 2.0);
  vpRzyxVector rzyx;
  ToVisp(rpy, &rzyx);
  const vpRotationMatrix R_visp(rzyx);
  const Matrix3 R = RotationFromRpy(rpy);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(R_visp[r][c], R(r, c), 1e-14);
  }
  EXPECT_TRUE(FromVisp(rzyx).isApprox(rpy));
}

TEST(VispAdapterTest, RejectsAMatrixThatIsNotARotation) {
  vpHomogeneousMatrix aMb;
  aMb[0][0] = 2.0;
  try {
    FromVisp(aMb);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected a rotation matrix"), std::string::npos);
  }
}

}  // namespace
}  // namespace pbvs
