#include "estimation/baselines/filter_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"

namespace pbvs {
namespace {

using test::PaperLayout;
using test::SyntheticScene;

// A filter that records what the base class asks of it; `fail` makes the next step
// non-finite or throw.
class RecordingEstimator final : public FilterEstimator {
 public:
  enum class Fail { kNone, kNonFinite, kGimbalLock };
  RecordingEstimator(const SyntheticScene& scene, const EstimatorOptions& options)
      : FilterEstimator("recording estimator", scene.camera(), PaperLayout(), scene.X_EC(),
                        options) {}
  std::string name() const override { return "recording"; }
  bool initialized() const override { return initialized_; }
  PoseVector pose() const override { return PoseVector::Zero(); }
  PoseVector pose_std() const override { return PoseVector::Zero(); }
  Eigen::Matrix3Xd points_O() const override { return Eigen::Matrix3Xd::Zero(3, 5); }
  Eigen::VectorXd beta_O() const override { return Eigen::VectorXd::Zero(9); }
  Eigen::MatrixXd model_covariance() const override { return Eigen::MatrixXd::Zero(9, 9); }
  bool model_converged() const override { return false; }

  int initializations = 0, steps = 0, resets = 0;
  double last_dt = 0.0;
  Pose last_X_EkEkm1 = Pose::Identity();
  bool update = true;
  Fail fail = Fail::kNone;

 private:
  void InitializeFilter(const StartEstimate&) override {
    ++initializations;
    initialized_ = true;
  }
  PoseUpdateResult StepFilter(double dt, const Pose& X_EkEkm1, const View&) override {
    ++steps;
    last_dt = dt;
    last_X_EkEkm1 = X_EkEkm1;
    if (fail == Fail::kGimbalLock) throw std::domain_error("gimbal lock");
    finite_ = fail != Fail::kNonFinite;
    PoseUpdateResult result;
    result.updated = update;
    result.num_used = 5;
    return result;
  }
  bool FilterFinite() const override { return finite_; }
  void ResetFilter() override {
    ++resets;
    initialized_ = false;
    finite_ = true;
  }
  bool initialized_ = false;
  bool finite_ = true;
};

EstimatorOptions Options() {
  EstimatorOptions options;
  options.lost_timeout = 0.1;
  return options;
}

View FrameAt(const SyntheticScene& scene, int k) {
  return scene.ViewFrom(scene.OrbitX_BC(0.05 * k), 1'000'000 + 33'333 * k);
}

TEST(FilterEstimatorTest, StartsStepsWithTheEncoderMotionAndTracks) {
  const SyntheticScene scene;
  RecordingEstimator estimator(scene, Options());
  EXPECT_EQ(estimator.status(), EstimatorStatus::kInitialising);
  const View first = FrameAt(scene, 0);
  EXPECT_TRUE(estimator.ProcessFrame(first).initialized_now);  // the rough start
  EXPECT_EQ(estimator.initializations, 1);
  EXPECT_EQ(estimator.status(), EstimatorStatus::kTracking);
  const View second = FrameAt(scene, 1);
  const EstimatorFrameReport report = estimator.ProcessFrame(second);
  EXPECT_EQ(estimator.steps, 1);
  EXPECT_NEAR(estimator.last_dt, 0.033333, 1e-9);
  const Pose expected = second.X_BE.inverse() * first.X_BE;
  EXPECT_TRUE(estimator.last_X_EkEkm1.matrix().isApprox(expected.matrix(), 1e-12));
  EXPECT_TRUE(report.pose_updated);
  EXPECT_EQ(report.num_features_used, 5);
  EXPECT_EQ(estimator.last_utime(), second.utime);
  // No updates for more than lost_timeout: LOST.
  estimator.update = false;
  for (int k = 2; k <= 6; ++k) estimator.ProcessFrame(FrameAt(scene, k));
  EXPECT_EQ(estimator.status(), EstimatorStatus::kLost);
}

TEST(FilterEstimatorTest, ANonFiniteStateOrGimbalLockResets) {
  const SyntheticScene scene;
  for (const auto fail :
       {RecordingEstimator::Fail::kNonFinite, RecordingEstimator::Fail::kGimbalLock}) {
    RecordingEstimator estimator(scene, Options());
    estimator.ProcessFrame(FrameAt(scene, 0));
    estimator.fail = fail;
    const EstimatorFrameReport report = estimator.ProcessFrame(FrameAt(scene, 1));
    EXPECT_TRUE(report.reset_non_finite);
    EXPECT_FALSE(estimator.initialized());
    EXPECT_EQ(estimator.resets, 1);
    EXPECT_EQ(estimator.status(), EstimatorStatus::kInitialising);
    estimator.fail = RecordingEstimator::Fail::kNone;
    EXPECT_TRUE(estimator.ProcessFrame(FrameAt(scene, 2)).initialized_now);  // starts again
  }
}

TEST(FilterEstimatorTest, StartFromAndBadInput) {
  const SyntheticScene scene;
  RecordingEstimator estimator(scene, Options());
  const View view = FrameAt(scene, 3);
  StartEstimate start{scene.points_O(), Pose::Identity(), 0.01, InitializationMethod::kRough};
  estimator.StartFrom(start, view);
  EXPECT_EQ(estimator.initializations, 1);
  EXPECT_EQ(estimator.status(), EstimatorStatus::kTracking);
  EXPECT_THROW(estimator.StartFrom(start, view), std::invalid_argument);  // not newer
  EXPECT_THROW(estimator.ProcessFrame(view), std::invalid_argument);      // not newer
  View wrong = FrameAt(scene, 4);
  wrong.found.pop_back();
  EXPECT_THROW(estimator.ProcessFrame(wrong), std::invalid_argument);
  start.model_std = 0.0;
  EXPECT_THROW(estimator.StartFrom(start, FrameAt(scene, 5)), std::invalid_argument);
  EXPECT_EQ(estimator.steps, 0);  // nothing reached the filter
  EstimatorOptions bad = Options();
  bad.lost_timeout = -1.0;
  EXPECT_THROW(RecordingEstimator(scene, bad), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
