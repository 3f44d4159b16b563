#include "estimation/baselines/augmented_state_ekf.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support/orbit_frames.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ModelError;
using test::OrbitFrameAt;
using test::PaperLayout;
using test::SyntheticScene;

// Exact pixels and encoders. The assumed pixel noise stays at 0.5 px: a much smaller R makes
// the EKF overconfident early (linearisation) and it then converges far more slowly.
EstimatorOptions NoiseFreeOptions(bool ego_motion) {
  return test::NoiseFreeEstimatorOptions(ego_motion, 0.5);
}

// Mean distance of the non-origin points from the origin, estimate over truth.
double ModelScale(const TargetEstimator& estimator, const SyntheticScene& scene) {
  return estimator.points_O().colwise().norm().sum() / scene.points_O().colwise().norm().sum();
}

TEST(AugmentedStateEkfTest, NoiseFreeWithEgoMotionConvergesToTheTrueModelAndPose) {
  const SyntheticScene scene;
  AugmentedStateEkf estimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions(true));
  EXPECT_EQ(estimator.name(), "augmented");
  const View first = OrbitFrameAt(scene, 0);
  estimator.StartFrom(test::PerturbedStart(scene, PaperLayout(), first), first);
  ASSERT_GT(ModelError(estimator, scene), 1e-3);
  const int frames = 30 * 30;
  for (int k = 1; k <= frames; ++k) {
    const EstimatorFrameReport report = estimator.ProcessFrame(OrbitFrameAt(scene, k));
    ASSERT_TRUE(report.pose_updated) << "frame " << k;
    EXPECT_EQ(report.num_features_used, 5);
    EXPECT_FALSE(report.reset_non_finite);
  }
  // From 2 mm and 3-4 mm / 2 deg to ~10 um and ~1e-5 rad in 30 s (the EKF converges
  // slowly along the weakly observable scale direction).
  EXPECT_LT(ModelError(estimator, scene), 3e-5);
  EXPECT_TRUE(estimator.model_converged());
  const View last = OrbitFrameAt(scene, frames);
  EXPECT_LT(test::TranslationError(estimator.X_EO(), scene.X_EO(last)), 1e-4);
  EXPECT_LT(test::RotationError(estimator.X_EO(), scene.X_EO(last)), 5e-5);
  EXPECT_EQ(estimator.status(), EstimatorStatus::kTracking);
  EXPECT_EQ(estimator.last_utime(), last.utime);
}

TEST(AugmentedStateEkfTest, ImagesAloneDoNotFixTheScaleTheEncodersDo) {
  // A start that is the truth scaled by 1.05, model and translation together: every image
  // agrees with it.
  const SyntheticScene scene;
  const View first = OrbitFrameAt(scene, 0);
  const double s = 1.05;
  const Pose X_EO = scene.X_EO(first);
  const StartEstimate scaled{s * scene.points_O(), MakePose(X_EO.linear(), s * X_EO.translation()),
                             0.003, InitializationMethod::kMidpoint};
  for (const bool ego_motion : {false, true}) {
    AugmentedStateEkf estimator(scene.camera(), PaperLayout(), scene.X_EC(),
                                NoiseFreeOptions(ego_motion));
    estimator.StartFrom(scaled, first);
    for (int k = 1; k <= 30 * 30; ++k) estimator.ProcessFrame(OrbitFrameAt(scene, k));
    if (ego_motion) {
      EXPECT_NEAR(ModelScale(estimator, scene), 1.0, 0.002);
    } else {
      // Only the prior's lack of scale symmetry moves it (to ~1.04 here).
      EXPECT_GT(ModelScale(estimator, scene), 1.03);
      EXPECT_LT(ModelScale(estimator, scene), s + 1e-3);
    }
  }
}

TEST(AugmentedStateEkfTest, InvalidOptionsThrow) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions(false);
  options.lost_timeout = 0.0;
  EXPECT_THROW(AugmentedStateEkf(scene.camera(), PaperLayout(), scene.X_EC(), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
