#include "estimation/core/pose_from_model.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

struct Scene {
  PinholeCamera camera{CameraIntrinsics{}};
  Pose X_EC = MakePose(RotationFromRpy(Vector3(0.1, -0.05, 0.2)), Vector3(0.0, 0.045, 0.03));
  Pose X_EO = MakePose(RotationFromRpy(Vector3(2.9, 0.15, -0.4)), Vector3(0.02, -0.01, 0.25));
  Eigen::Matrix3Xd points_O;
  Scene() {
    points_O.resize(3, 6);
    points_O << 0, 0.06, 0.05, 0.0, 0.03, -0.02,  //
        0, 0.0, 0.04, 0.05, 0.02, 0.03,            //
        0, 0.0, 0.0, 0.01, 0.03, 0.015;
  }
  Eigen::Matrix2Xd Project(double noise_std, uint32_t seed) const {
    std::mt19937 random(seed);
    std::normal_distribution<double> noise(0.0, noise_std > 0.0 ? noise_std : 1.0);
    const Pose X_CO = X_EC.inverse(Eigen::Isometry) * X_EO;
    Eigen::Matrix2Xd uv(2, points_O.cols());
    for (int j = 0; j < points_O.cols(); ++j) {
      uv.col(j) = camera.Project(X_CO * points_O.col(j));
      if (noise_std > 0.0) uv.col(j) += Eigen::Vector2d(noise(random), noise(random));
    }
    return uv;
  }
};

double TranslationError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

TEST(PoseFromModelTest, NoiseFreePixelsGiveTheExactPose) {
  const Scene s;
  std::string why;
  const auto result = SolvePoseFromModel(s.camera, s.X_EC, s.points_O, {}, s.Project(0.0, 1),
                                         std::vector<bool>(6, true), 0.5, &why);
  ASSERT_TRUE(result.has_value()) << why;
  EXPECT_LT(TranslationError(result->X_EO, s.X_EO), 1e-9);
  EXPECT_LT((result->X_EO.linear() - s.X_EO.linear()).norm(), 1e-9);
  EXPECT_EQ(result->num_used, 6);
  EXPECT_LT(result->reprojection_rms_px, 1e-6);
}

TEST(PoseFromModelTest, NoisyPixelsPassTheGateAndFourFeaturesSuffice) {
  const Scene s;
  std::vector<bool> found(6, true);
  found[1] = found[4] = false;
  int accepted = 0;
  for (uint32_t seed = 1; seed <= 50; ++seed) {
    std::string why;
    const auto result = SolvePoseFromModel(s.camera, s.X_EC, s.points_O, {}, s.Project(0.5, seed),
                                           found, 0.5, &why);
    if (result) {
      ++accepted;
      EXPECT_EQ(result->num_used, 4);
      EXPECT_LT(TranslationError(result->X_EO, s.X_EO), 0.01);
    }
  }
  EXPECT_GE(accepted, 48);  // a 0.999 gate refuses about 1 in 1000 consistent views
}

TEST(PoseFromModelTest, SwappedLabelsOrTooFewFeaturesAreRefusedSayingWhy) {
  const Scene s;
  Eigen::Matrix2Xd uv = s.Project(0.0, 1);
  uv.col(0).swap(uv.col(1));
  std::string why;
  EXPECT_FALSE(SolvePoseFromModel(s.camera, s.X_EC, s.points_O, {}, uv, std::vector<bool>(6, true),
                                  0.5, &why));
  EXPECT_NE(why.find("above its 0.999 limit"), std::string::npos) << why;
  std::vector<bool> three(6, false);
  three[0] = three[2] = three[3] = true;
  EXPECT_FALSE(SolvePoseFromModel(s.camera, s.X_EC, s.points_O, {}, s.Project(0.0, 1), three, 0.5,
                                  &why));
  EXPECT_NE(why.find("expected at least 4 found features, received 3"), std::string::npos) << why;
}

TEST(PoseFromModelTest, TheModelsUncertaintyWidensTheGate) {
  // A model 1 mm off on one point: refused as exact at 0.1 px, accepted at its 1 mm std.
  const Scene s;
  Eigen::Matrix3Xd off = s.points_O;
  off(0, 4) += 0.001;  // across the view: about 3 px at 0.25 m
  std::string why;
  EXPECT_FALSE(SolvePoseFromModel(s.camera, s.X_EC, off, {}, s.Project(0.0, 1),
                                  std::vector<bool>(6, true), 0.1, &why));
  EXPECT_TRUE(SolvePoseFromModel(s.camera, s.X_EC, off, std::vector<double>(6, 0.001),
                                 s.Project(0.0, 1), std::vector<bool>(6, true), 0.1, &why))
      << why;
}

}  // namespace
}  // namespace pbvs
