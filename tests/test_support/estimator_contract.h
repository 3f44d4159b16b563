#pragma once
// What every TargetEstimator promises (target_estimator.h), checked the same way for each
// implementation: bad frames throw and change nothing, time order, StartFrom and Reset,
// LOST after the timeout. Each takes a fresh estimator of the synthetic scene's paper
// target with lost_timeout = 0.5 s and the rough start.

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "estimation/target_estimator.h"
#include "test_support/orbit_frames.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace test {

inline void ExpectBadFramesThrowAndChangeNothing(TargetEstimator* estimator,
                                                 const SyntheticScene& scene) {
  View view = OrbitFrameAt(scene, 0);
  view.uv_px.conservativeResize(2, 4);
  view.found.pop_back();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { estimator->ProcessFrame(view); },
      {"expected 5 features per frame", "received 4 positions and 4 flags"});
  view = OrbitFrameAt(scene, 0);
  view.found.push_back(true);
  ExpectThrowWithMessage<std::invalid_argument>([&] { estimator->ProcessFrame(view); },
                                                {"received 5 positions and 6 flags"});
  view = OrbitFrameAt(scene, 0);
  view.X_BE.matrix()(0, 3) = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowWithMessage<std::invalid_argument>([&] { estimator->ProcessFrame(view); },
                                                {"expected a finite X_BE"});
  EXPECT_FALSE(estimator->initialized());
  for (int k = 0; k < 5; ++k) estimator->ProcessFrame(OrbitFrameAt(scene, k));
  ASSERT_TRUE(estimator->initialized());
  const PoseVector pose = estimator->pose();
  const Eigen::VectorXd beta = estimator->beta_O();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { estimator->ProcessFrame(OrbitFrameAt(scene, 2)); },
      {"expected frames in time order", "received utime 99999 after 166665"});
  EXPECT_THROW(estimator->ProcessFrame(OrbitFrameAt(scene, 4)), std::invalid_argument);
  EXPECT_EQ(estimator->pose(), pose);
  EXPECT_EQ(estimator->beta_O(), beta);
  EXPECT_NO_THROW(estimator->ProcessFrame(OrbitFrameAt(scene, 5)));
}

// StartFrom replaces the estimate (the pose; the model too unless the estimator is given
// it), Reset forgets it but keeps the time order, and the next frame starts again.
inline void ExpectStartFromAndReset(TargetEstimator* estimator, const SyntheticScene& scene,
                                    bool takes_start_model = true) {
  const TargetLayout layout = PaperLayout();
  for (int k = 0; k < 10; ++k) estimator->ProcessFrame(OrbitFrameAt(scene, k));
  const View view = OrbitFrameAt(scene, 10);
  const StartEstimate start = PerturbedStart(scene, layout, view);
  estimator->StartFrom(start, view);
  EXPECT_TRUE(estimator->initialized());
  EXPECT_EQ(estimator->status(), EstimatorStatus::kTracking);
  EXPECT_LT((estimator->pose() - PoseVectorFromPose(start.X_EO)).cwiseAbs().maxCoeff(), 1e-12);
  if (takes_start_model) {
    EXPECT_LT((estimator->points_O() - start.points_O).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_TRUE(estimator->model_covariance().isApprox(start.model_std * start.model_std *
                                                       Eigen::MatrixXd::Identity(9, 9)));
  } else {
    EXPECT_EQ(estimator->points_O(), scene.points_O());
  }
  // The start view counts as processed.
  ExpectThrowWithMessage<std::invalid_argument>([&] { estimator->StartFrom(start, view); },
                                                {"expected a start view after utime"});
  EXPECT_THROW(estimator->ProcessFrame(view), std::invalid_argument);
  StartEstimate bad = start;
  bad.points_O.conservativeResize(3, 4);
  EXPECT_THROW(estimator->StartFrom(bad, OrbitFrameAt(scene, 11)), std::invalid_argument);
  EXPECT_TRUE(estimator->ProcessFrame(OrbitFrameAt(scene, 11)).pose_updated);

  estimator->Reset();
  EXPECT_FALSE(estimator->initialized());
  EXPECT_EQ(estimator->status(), EstimatorStatus::kInitialising);
  if (takes_start_model) {
    EXPECT_FALSE(estimator->model_converged());
  }
  EXPECT_THROW(estimator->ProcessFrame(OrbitFrameAt(scene, 11)), std::invalid_argument);
  // The next complete frame starts again (rough start: a planar model).
  EXPECT_TRUE(estimator->ProcessFrame(OrbitFrameAt(scene, 12)).initialized_now);
  EXPECT_EQ(estimator->status(), EstimatorStatus::kTracking);
  if (takes_start_model) {
    EXPECT_EQ(estimator->points_O().row(2).norm(), 0.0);
  }
}

// Predict-only frames (two features) for longer than lost_timeout = 0.5 s: LOST, and the
// next full frame tracks again.
inline void ExpectLostAfterTheTimeout(TargetEstimator* estimator, const SyntheticScene& scene) {
  int k = 0;
  for (; k < 10; ++k) estimator->ProcessFrame(OrbitFrameAt(scene, k));
  ASSERT_EQ(estimator->status(), EstimatorStatus::kTracking);
  // Frame i is (i + 1) / 30 s after the last update, so the timeout passes at i = 15.
  for (int i = 0; i < 20; ++i, ++k) {
    View view = OrbitFrameAt(scene, k);
    for (int j = 2; j < 5; ++j) view.found[j] = false;
    EXPECT_FALSE(estimator->ProcessFrame(view).pose_updated);
    EXPECT_EQ(estimator->status(), i < 15 ? EstimatorStatus::kTracking : EstimatorStatus::kLost)
        << "predict-only frame " << i;
  }
  EXPECT_TRUE(estimator->ProcessFrame(OrbitFrameAt(scene, k)).pose_updated);
  EXPECT_EQ(estimator->status(), EstimatorStatus::kTracking);
}

}  // namespace test
}  // namespace pbvs
