#include "estimation/decoupled_estimator.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::PaperLayout;
using test::SyntheticScene;

constexpr double kRate = 30.0;                // Hz
constexpr int64_t kFramePeriodUs = 33333;     // 1 / 30 s

// The camera orbits the target at ~0.25 m, looking at it, with a slow height wobble.
Pose OrbitAt(const SyntheticScene& scene, int k) {
  const double t = k / kRate;
  return scene.OrbitX_BC(0.5 * t, 0.08, 0.24 + 0.02 * std::sin(0.7 * t));
}
View FrameAt(const SyntheticScene& scene, int k) {
  return scene.ViewFrom(OrbitAt(scene, k), (k + 1) * kFramePeriodUs);
}

// For exact pixels the assumed pixel noise only sets how fast the (wrong) rough prior is
// forgotten: 0.05 px lets a handful of model updates reach 1e-6 m.
EstimatorOptions NoiseFreeOptions() {
  EstimatorOptions options;
  options.target_plane_height = 0.0;
  options.pose_ekf.pixel_std = 0.05;
  options.model_update_interval = 30;
  return options;
}

double ModelError(const DecoupledEstimator& estimator, const SyntheticScene& scene) {
  return (estimator.points_O() - scene.points_O()).cwiseAbs().maxCoeff();
}

TEST(DecoupledEstimatorTest, NoiseFreeOrbitConvergesFromTheRoughStart) {
  const SyntheticScene scene;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions());
  EXPECT_EQ(estimator.status(), EstimatorStatus::kInitialising);
  EXPECT_FALSE(estimator.initialized());

  const EstimatorFrameReport first = estimator.ProcessFrame(FrameAt(scene, 0));
  ASSERT_TRUE(first.initialized_now);
  EXPECT_EQ(estimator.status(), EstimatorStatus::kTracking);
  const double rough_error = ModelError(estimator, scene);
  EXPECT_GT(rough_error, 1e-3);  // the rough model is planar: Z2, Z3 are off by cm
  EXPECT_EQ(estimator.points_O().row(2).norm(), 0.0);

  int model_updates = 0;
  const int frames = 8 * 30 + 1;
  for (int k = 1; k < frames; ++k) {
    const EstimatorFrameReport report = estimator.ProcessFrame(FrameAt(scene, k));
    EXPECT_TRUE(report.pose_updated) << "frame " << k;
    EXPECT_EQ(report.num_features_used, 5);
    EXPECT_EQ(report.model_update_attempted, k % 30 == 0) << "frame " << k;
    if (report.model_update_attempted) {
      EXPECT_TRUE(report.model_updated) << "frame " << k << ": " << report.model_skip.reason;
    }
    if (report.model_updated) ++model_updates;
  }
  EXPECT_EQ(model_updates, 8);
  EXPECT_EQ(estimator.model_version(), 1 + 8);
  EXPECT_EQ(estimator.model_ekf().num_updates(), 8);
  EXPECT_EQ(estimator.status(), EstimatorStatus::kTracking);
  EXPECT_LT(ModelError(estimator, scene), 1e-6);
  EXPECT_TRUE(estimator.model_converged());
  // With the converged model the pose EKF follows the true relative pose.
  const View last = FrameAt(scene, frames - 1);
  EXPECT_LT(test::TranslationError(estimator.X_EO(), scene.X_EO(last)), 1e-5);
  EXPECT_LT(test::RotationError(estimator.X_EO(), scene.X_EO(last)), 2e-4);
  EXPECT_EQ(estimator.last_utime(), last.utime);
}

TEST(DecoupledEstimatorTest, MidpointInitialisationIsExactForExactViews) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.initialization = InitializationMethod::kMidpoint;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  int k = 0;
  for (; k < 300 && !estimator.initialized(); ++k) {
    const EstimatorFrameReport report = estimator.ProcessFrame(FrameAt(scene, k));
    if (!report.initialized_now) {
      EXPECT_EQ(estimator.status(), EstimatorStatus::kInitialising);
    }
  }
  ASSERT_TRUE(estimator.initialized());
  // The first frame is the anchor; initialisation waits for init_min_parallax_deg (5 deg) of
  // ray angle, about 20 frames of this orbit, not a single frame.
  EXPECT_GT(k, 5);
  EXPECT_LT(ModelError(estimator, scene), 1e-9);
  EXPECT_LT(test::TranslationError(estimator.X_EO(), scene.X_EO(FrameAt(scene, k - 1))), 1e-9);
  EXPECT_LT(test::RotationError(estimator.X_EO(), scene.X_EO(FrameAt(scene, k - 1))), 1e-8);
}

TEST(DecoupledEstimatorTest, OutOfOrderOrRepeatedUtimeThrowsAndChangesNothing) {
  const SyntheticScene scene;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions());
  for (int k = 0; k < 5; ++k) estimator.ProcessFrame(FrameAt(scene, k));
  const PoseState state = estimator.pose_ekf().state();
  const int64_t last_utime = estimator.last_utime();
  View older = FrameAt(scene, 2);
  ExpectThrowWithMessage<std::invalid_argument>([&] { estimator.ProcessFrame(older); },
                                                {"expected frames in time order"});
  EXPECT_THROW(estimator.ProcessFrame(FrameAt(scene, 4)), std::invalid_argument);
  EXPECT_EQ(estimator.pose_ekf().state(), state);
  EXPECT_EQ(estimator.last_utime(), last_utime);
  EXPECT_NO_THROW(estimator.ProcessFrame(FrameAt(scene, 5)));
}

TEST(DecoupledEstimatorTest, WrongFeatureCountThrows) {
  const SyntheticScene scene;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions());
  View view = FrameAt(scene, 0);
  view.uv_px.conservativeResize(2, 4);
  view.found.pop_back();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { estimator.ProcessFrame(view); },
      {"expected 5 features per frame", "received 4 positions and 4 flags"});
  view = FrameAt(scene, 0);
  view.found.push_back(true);
  EXPECT_THROW(estimator.ProcessFrame(view), std::invalid_argument);
  view = FrameAt(scene, 0);
  view.X_BE.matrix()(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(estimator.ProcessFrame(view), std::invalid_argument);
  EXPECT_FALSE(estimator.initialized());
}

TEST(DecoupledEstimatorTest, RoughStartWaitsForACompleteUsableView) {
  const SyntheticScene scene;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions());
  View missing = FrameAt(scene, 0);
  missing.found[2] = false;
  EXPECT_FALSE(estimator.ProcessFrame(missing).initialized_now);
  // Below the table plane the optical axis cannot meet it: no rough estimate.
  View below = FrameAt(scene, 1);
  below.X_BE.translation().z() -= 1.0;
  EXPECT_FALSE(estimator.ProcessFrame(below).initialized_now);
  EXPECT_EQ(estimator.status(), EstimatorStatus::kInitialising);
  EXPECT_TRUE(estimator.ProcessFrame(FrameAt(scene, 2)).initialized_now);
  EXPECT_EQ(estimator.status(), EstimatorStatus::kTracking);
}

TEST(DecoupledEstimatorTest, LostAfterTheTimeoutWithoutUpdatesAndBackToTracking) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.lost_timeout = 0.5;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  int k = 0;
  for (; k < 10; ++k) estimator.ProcessFrame(FrameAt(scene, k));
  ASSERT_EQ(estimator.status(), EstimatorStatus::kTracking);
  // Two features only: predict-only frames. Frame i is (i + 1) / 30 s after the last update,
  // so the 0.5 s timeout passes at i = 15.
  for (int i = 0; i < 20; ++i, ++k) {
    View view = FrameAt(scene, k);
    for (int j = 2; j < 5; ++j) view.found[j] = false;
    const EstimatorFrameReport report = estimator.ProcessFrame(view);
    EXPECT_FALSE(report.pose_updated);
    EXPECT_EQ(estimator.status(),
              i < 15 ? EstimatorStatus::kTracking : EstimatorStatus::kLost)
        << "predict-only frame " << i;
  }
  const EstimatorFrameReport back = estimator.ProcessFrame(FrameAt(scene, k));
  EXPECT_TRUE(back.pose_updated) << back.reacquire_refusal;
  EXPECT_TRUE(back.pose_reacquired) << back.reacquire_refusal;  // LOST: found again by PnP
  EXPECT_EQ(estimator.status(), EstimatorStatus::kTracking);
}

TEST(DecoupledEstimatorTest, SmallMotionSkipsModelUpdatesWithAReason) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.model_update_interval = 3;  // 0.1 s of orbit: well under 2 deg of parallax
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  estimator.ProcessFrame(FrameAt(scene, 0));
  EstimatorFrameReport report;
  for (int k = 1; k <= 3; ++k) report = estimator.ProcessFrame(FrameAt(scene, k));
  EXPECT_TRUE(report.model_update_attempted);
  EXPECT_FALSE(report.model_updated);
  EXPECT_NE(report.model_skip.reason.find("parallax"), std::string::npos)
      << report.model_skip.reason;
  EXPECT_EQ(estimator.model_version(), 1);
}

// Frames 0..last with the frame origin missing at frame `missing`; the frames whose model
// update was attempted and those where it succeeded.
void RunWithAMissingFeature(DecoupledEstimator* estimator, const SyntheticScene& scene,
                            int missing, int last, std::vector<int>* attempted,
                            std::vector<int>* updated) {
  for (int k = 0; k <= last; ++k) {
    View view = FrameAt(scene, k);
    if (k == missing) view.found[PaperLayout().origin_index()] = false;
    const EstimatorFrameReport report = estimator->ProcessFrame(view);
    if (report.model_update_attempted) attempted->push_back(k);
    if (report.model_updated) updated->push_back(k);
  }
}

TEST(DecoupledEstimatorTest, ASkippedUpdateIsRetriedOnTheNextFrame) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();  // N = 30
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  std::vector<int> attempted, updated;
  RunWithAMissingFeature(&estimator, scene, 30, 90, &attempted, &updated);
  // Frame 30's pair lacks the origin, and so does frame 60's (30, 60): the next frames'
  // pairs (1, 31) and (31, 61) are used instead, and the schedule goes on at 90.
  EXPECT_EQ(attempted, (std::vector<int>{30, 31, 60, 61, 90}));
  EXPECT_EQ(updated, (std::vector<int>{31, 61, 90}));
}

TEST(DecoupledEstimatorTest, WithoutRetryASkippedUpdateWaitsForTheNextScheduledFrame) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.retry_skipped_updates = false;  // the paper
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  std::vector<int> attempted, updated;
  RunWithAMissingFeature(&estimator, scene, 30, 90, &attempted, &updated);
  EXPECT_EQ(attempted, (std::vector<int>{30, 60, 90}));
  EXPECT_EQ(updated, (std::vector<int>{90}));
}

TEST(DecoupledEstimatorTest, ResetForgetsEverythingButTimeOrderAndTheModelVersion) {
  const SyntheticScene scene;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions());
  int k = 0;
  for (; k <= 30; ++k) estimator.ProcessFrame(FrameAt(scene, k));
  ASSERT_EQ(estimator.model_version(), 2);
  estimator.Reset();
  EXPECT_FALSE(estimator.initialized());
  EXPECT_FALSE(estimator.model_ekf().initialized());
  EXPECT_EQ(estimator.status(), EstimatorStatus::kInitialising);
  EXPECT_EQ(estimator.model_version(), 2);
  EXPECT_EQ(estimator.last_utime(), FrameAt(scene, 30).utime);
  EXPECT_THROW(estimator.ProcessFrame(FrameAt(scene, 30)), std::invalid_argument);
  // The next usable frame initialises again, as from scratch.
  const EstimatorFrameReport report = estimator.ProcessFrame(FrameAt(scene, k));
  EXPECT_TRUE(report.initialized_now);
  EXPECT_EQ(estimator.model_version(), 3);
  EXPECT_EQ(estimator.model_ekf().num_updates(), 0);
  // The model update comes N frames after the new start, not on the old schedule.
  for (int i = 1; i <= 30; ++i) {
    EXPECT_EQ(estimator.ProcessFrame(FrameAt(scene, k + i)).model_update_attempted, i == 30);
  }
}

TEST(DecoupledEstimatorTest, MidpointAfterRoughSwitchesOnceTheViewsAreFarEnoughApart) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.midpoint_after_rough = true;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  ASSERT_TRUE(estimator.ProcessFrame(FrameAt(scene, 0)).initialized_now);
  EXPECT_GT(ModelError(estimator, scene), 1e-3);  // rough
  int switched_at = -1;
  for (int k = 1; k < 100; ++k) {
    const EstimatorFrameReport report = estimator.ProcessFrame(FrameAt(scene, k));
    EXPECT_TRUE(report.pose_updated);
    if (report.switched_to_midpoint) {
      EXPECT_EQ(switched_at, -1) << "switched twice";
      switched_at = k;
      // Exact views: the midpoint model and the eq. (8) pose are exact.
      EXPECT_LT(ModelError(estimator, scene), 1e-9);
      EXPECT_LT(test::TranslationError(estimator.X_EO(), scene.X_EO(FrameAt(scene, k))), 1e-9);
      EXPECT_EQ(estimator.model_version(), 2);
    }
  }
  // As for a midpoint start: about 20 frames of this orbit for 5 deg of parallax.
  EXPECT_GT(switched_at, 5);
  EXPECT_LT(switched_at, 60);
  EXPECT_LT(ModelError(estimator, scene), 1e-6);
  // Off by default: the rough model stays until the first model update.
  DecoupledEstimator plain(scene.camera(), PaperLayout(), scene.X_EC(), NoiseFreeOptions());
  for (int k = 0; k < 29; ++k) {
    EXPECT_FALSE(plain.ProcessFrame(FrameAt(scene, k)).switched_to_midpoint);
  }
  EXPECT_EQ(plain.model_version(), 1);
}

TEST(DecoupledEstimatorTest, TheGateWaitsForTheFirstModelUpdate) {
  // The rough model is too wrong to judge features by: a 40 px outlier passes before the
  // first model update (frame 30) and is gated after it.
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.pose_ekf.gate_chi2 = 13.8;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  for (int k = 0; k <= 60; ++k) {
    View view = FrameAt(scene, k);
    if (k == 20 || k == 50) view.uv_px(0, 2) += 40.0;
    const EstimatorFrameReport report = estimator.ProcessFrame(view);
    if (k == 20) {
      EXPECT_EQ(report.num_features_gated, 0);
      EXPECT_EQ(report.num_features_used, 5);
    }
    if (k == 50) {
      EXPECT_EQ(report.num_features_gated, 1);
      EXPECT_EQ(report.num_features_used, 4);
    }
  }
}

// Runs `frames` exact frames of the orbit; returns the frames that attempted a model update
// and checks that each attempt updated.
std::vector<int> RunNoiseFree(DecoupledEstimator* estimator, const SyntheticScene& scene,
                              int frames) {
  std::vector<int> attempted;
  for (int k = 0; k < frames; ++k) {
    const EstimatorFrameReport report = estimator->ProcessFrame(FrameAt(scene, k));
    if (!report.model_update_attempted) continue;
    attempted.push_back(k);
    EXPECT_TRUE(report.model_updated) << "frame " << k << ": " << report.model_skip.reason;
  }
  return attempted;
}

TEST(DecoupledEstimatorTest, EveryFramePairsUpdateOnEveryFrameFromN) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.model_update_pairs = ModelUpdatePairs::kEveryFrame;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  const std::vector<int> attempted = RunNoiseFree(&estimator, scene, 4 * 30 + 1);
  ASSERT_EQ(attempted.size(), 3u * 30 + 1);
  EXPECT_EQ(attempted.front(), 30);
  EXPECT_EQ(attempted.back(), 120);
  EXPECT_LT(ModelError(estimator, scene), 1e-6);
}

TEST(DecoupledEstimatorTest, DisjointPairsUpdateInTheOddBlocksOfN) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.model_update_pairs = ModelUpdatePairs::kDisjoint;
  DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
  const std::vector<int> attempted = RunNoiseFree(&estimator, scene, 4 * 30);
  std::vector<int> expected;
  for (int k = 30; k < 60; ++k) expected.push_back(k);
  for (int k = 90; k < 120; ++k) expected.push_back(k);
  EXPECT_EQ(attempted, expected);
  EXPECT_LT(ModelError(estimator, scene), 1e-6);
}

TEST(DecoupledEstimatorTest, NoiseFreeOrbitConvergesWithTheTargetPoseInTheModelEkf) {
  const SyntheticScene scene;
  for (const ModelUpdatePairs pairs :
       {ModelUpdatePairs::kPaper, ModelUpdatePairs::kEveryFrame, ModelUpdatePairs::kDisjoint}) {
    EstimatorOptions options = NoiseFreeOptions();
    options.model_update_pairs = pairs;
    options.model_ekf.estimate_target_pose = true;
    DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
    RunNoiseFree(&estimator, scene, 8 * 30 + 1);
    const std::string name = ModelUpdatePairsName(pairs);
    EXPECT_LT(ModelError(estimator, scene), 1e-6) << name;
    EXPECT_LT(test::TranslationError(estimator.model_ekf().X_BO(), scene.X_BO()), 1e-6) << name;
    EXPECT_LT(test::RotationError(estimator.model_ekf().X_BO(), scene.X_BO()), 1e-5) << name;
    EXPECT_TRUE(estimator.model_converged()) << name;
  }
}

// Pixels with 1 px noise: told 1 px, the estimator converges and says nothing; told 0.25 px
// its covariance shrinks below the threshold all the same, but the NIS monitor sees the
// innovations 4x too large and withholds `converged`, with the reason.
TEST(DecoupledEstimatorTest, ConvergenceIsWithheldWhileTheInnovationsDoNotFitThePixelNoise) {
  const SyntheticScene scene;
  for (const double told : {1.0, 0.25}) {
    EstimatorOptions options = NoiseFreeOptions();
    options.pose_ekf.pixel_std = told;
    options.model_update_pairs = ModelUpdatePairs::kDisjoint;
    options.model_ekf.estimate_target_pose = true;
    options.model_ekf.relinearisation_window = 30;
    options.model_ekf.noise_at_estimate = true;
    options.model_converged_std = 0.005;
    DecoupledEstimator estimator(scene.camera(), PaperLayout(), scene.X_EC(), options);
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int k = 0; k < 20 * 30; ++k) {
      View view = FrameAt(scene, k);
      for (int j = 0; j < view.uv_px.cols(); ++j) {
        view.uv_px.col(j) += Vector2(noise(rng), noise(rng));
      }
      estimator.ProcessFrame(view);
    }
    const double std_max = std::sqrt(estimator.model_covariance().diagonal().maxCoeff());
    ASSERT_LT(std_max, options.model_converged_std) << "told " << told << " px";
    if (told == 1.0) {
      EXPECT_TRUE(estimator.model_converged());
      EXPECT_EQ(estimator.consistency_warning(), "");
    } else {
      EXPECT_FALSE(estimator.model_converged());
      EXPECT_NE(estimator.consistency_warning().find("too large for the 0.25 px"),
                std::string::npos)
          << estimator.consistency_warning();
    }
  }
}

TEST(DecoupledEstimatorTest, InvalidOptionsThrow) {
  const SyntheticScene scene;
  EstimatorOptions options = NoiseFreeOptions();
  options.model_update_interval = 0;
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { DecoupledEstimator(scene.camera(), PaperLayout(), scene.X_EC(), options); },
      {"model_update_interval"});
  options = NoiseFreeOptions();
  options.overlapping_pairs_noise_scale = 0.5;
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { DecoupledEstimator(scene.camera(), PaperLayout(), scene.X_EC(), options); },
      {"overlapping_pairs_noise_scale: expected a finite number >= 1", "received 0.5"});
  options = NoiseFreeOptions();
  options.lost_timeout = -1.0;
  EXPECT_THROW(DecoupledEstimator(scene.camera(), PaperLayout(), scene.X_EC(), options),
               std::invalid_argument);
}

TEST(EstimatorStatusTest, ToStringNamesEachStatus) {
  EXPECT_STREQ(ToString(EstimatorStatus::kInitialising), "INITIALISING");
  EXPECT_STREQ(ToString(EstimatorStatus::kTracking), "TRACKING");
  EXPECT_STREQ(ToString(EstimatorStatus::kLost), "LOST");
}

}  // namespace
}  // namespace pbvs
