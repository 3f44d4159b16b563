#include "lcm_bridge/target_translators.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "lcm_bridge/lcm_test_helpers.h"

namespace pbvs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Pose fields travel as rpy, so Pose -> rpy -> Pose is exact only to rounding.
constexpr double kRpyRoundTripTolerance = 1e-14;

PoseEstimate MakePoseEstimate() {
  PoseEstimate estimate;
  estimate.utime = 5'000'000;
  estimate.publish_utime = 5'002'345;
  estimate.status = PoseEstimateStatus::kTracking;
  estimate.model_version = 3;
  PoseVector W;
  W << 0.05, -0.02, 0.45, 0.3, -0.2, 2.9;
  estimate.X_EO = PoseFromVector(W);
  estimate.velocity << 0.001, -0.002, 0.0, 0.01, 0.0, -0.03;
  estimate.std << 1e-3, 2e-3, 5e-3, 1e-2, 1e-2, 2e-2;
  estimate.num_features_used = 5;
  return estimate;
}

ModelEstimate MakeModelEstimate() {
  ModelEstimate estimate;
  estimate.utime = 6'000'000;
  estimate.publish_utime = 6'010'000;
  estimate.labels = {5, 1, 2, 3, 4};
  estimate.points_O.resize(3, 5);
  estimate.points_O << 0.0, 0.1, 0.07, 0.03, 0.02,  //
      0.0, 0.0, 0.05, 0.06, 0.08,                    //
      0.0, 0.0, 0.01, -0.01, 0.0;
  estimate.std_O.resize(3, 5);
  estimate.std_O << 0.0, 1e-3, 2e-3, 2e-3, 1e-3,  //
      0.0, 0.0, 2e-3, 2e-3, 1e-3,                  //
      0.0, 0.0, 3e-3, 3e-3, 0.0;
  estimate.update_count = 12;
  estimate.model_version = 13;
  estimate.converged = true;
  estimate.converged_std = 0.0005;
  estimate.skips_feature_missing = 3;
  estimate.skips_low_parallax = 40;
  estimate.skips_degenerate = 1;
  estimate.last_skip_reason = "frame feature 4 missing from a view";
  estimate.origin_label = 5;
  estimate.axis_label = 1;
  estimate.plane_label = 4;
  estimate.consistency_warning = "model innovations too large";
  estimate.innovation_fit_px = 6.33;
  PoseVector W_EC;
  W_EC << 0.0, 0.045, 0.03, 1.5, 0.01, -0.02;
  estimate.X_EC = PoseFromVector(W_EC);
  estimate.std_p_EC = Vector3(1e-4, 2e-4, 3e-4);
  estimate.std_theta_EC = Vector3(1e-3, 2e-3, 5e-4);
  estimate.hand_eye_state = HandEyeState::kRefined;
  estimate.hand_eye_message = "refined from 120 views";
  return estimate;
}

TEST(TargetTranslatorsTest, PoseRoundTripThroughBytes) {
  const PoseEstimate sent = MakePoseEstimate();
  const PoseEstimate received = FromLcm(test::EncodeDecode(ToLcm(sent)));
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_EQ(received.publish_utime, sent.publish_utime);
  EXPECT_EQ(received.status, sent.status);
  EXPECT_EQ(received.model_version, sent.model_version);
  EXPECT_TRUE(received.X_EO.matrix().isApprox(sent.X_EO.matrix(), kRpyRoundTripTolerance));
  EXPECT_TRUE(received.X_EO.translation() == sent.X_EO.translation());
  EXPECT_TRUE(received.velocity == sent.velocity);
  EXPECT_TRUE(received.std == sent.std);
  EXPECT_EQ(received.num_features_used, sent.num_features_used);
}

TEST(TargetTranslatorsTest, PoseFieldsFollowThePaperConvention) {
  // rpy_EO = (phi, theta, psi) with R_EO = Rz(phi) Ry(theta) Rx(psi) (docs/DESIGN.md).
  target_pose_t message = ToLcm(MakePoseEstimate());
  const double phi = 0.4, theta = -0.3, psi = 1.2;
  message.rpy_EO[0] = phi;
  message.rpy_EO[1] = theta;
  message.rpy_EO[2] = psi;
  message.p_EO[0] = 0.1;
  message.p_EO[1] = 0.2;
  message.p_EO[2] = 0.3;
  const PoseEstimate estimate = FromLcm(message);
  const Matrix3 R_EO = (Eigen::AngleAxisd(phi, Vector3::UnitZ()) *
                        Eigen::AngleAxisd(theta, Vector3::UnitY()) *
                        Eigen::AngleAxisd(psi, Vector3::UnitX()))
                           .toRotationMatrix();
  EXPECT_TRUE(estimate.X_EO.linear().isApprox(R_EO, 1e-15));
  EXPECT_TRUE(estimate.X_EO.translation() == Vector3(0.1, 0.2, 0.3));
  const target_pose_t back = ToLcm(estimate);
  EXPECT_NEAR(back.rpy_EO[0], phi, kRpyRoundTripTolerance);
  EXPECT_NEAR(back.rpy_EO[1], theta, kRpyRoundTripTolerance);
  EXPECT_NEAR(back.rpy_EO[2], psi, kRpyRoundTripTolerance);
  EXPECT_EQ(back.status, target_pose_t::STATUS_TRACKING);
}

TEST(TargetTranslatorsTest, PoseFromLcmRejectsBadInput) {
  const target_pose_t good = ToLcm(MakePoseEstimate());
  target_pose_t message = good;
  message.p_EO[2] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.p_EO[2]: expected a finite number");
  message = good;
  message.rpy_EO[0] = kInf;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.rpy_EO[0]");
  message = good;
  message.velocity[5] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.velocity[5]");
  message = good;
  message.std[3] = -1e-3;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.std[3]: expected a number >= 0");
  message = good;
  message.std[0] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.std[0]");
  message = good;
  message.status = 3;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.status: expected one of STATUS_INITIALISING");
  message = good;
  message.num_features_used = -1;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.num_features_used");
  message = good;
  message.publish_utime = -1;
  EXPECT_REJECTED(FromLcm(message), "target_pose_t.publish_utime");
}

TEST(TargetTranslatorsTest, PoseToLcmRefusesNonRotationsAndNaN) {
  PoseEstimate estimate = MakePoseEstimate();
  estimate.X_EO.linear() *= 1.1;
  EXPECT_REJECTED(ToLcm(estimate), "PoseEstimate.X_EO: expected a rotation matrix");
  estimate = MakePoseEstimate();
  estimate.X_EO.linear()(0, 0) = kNaN;
  EXPECT_REJECTED(ToLcm(estimate), "PoseEstimate.X_EO");
  estimate = MakePoseEstimate();
  estimate.X_EO.translation().y() = kInf;
  EXPECT_REJECTED(ToLcm(estimate), "PoseEstimate.X_EO translation[1]: expected a finite");
  estimate = MakePoseEstimate();
  estimate.velocity[0] = kNaN;
  EXPECT_REJECTED(ToLcm(estimate), "target_pose_t.velocity[0]");
}

TEST(TargetTranslatorsTest, ModelRoundTripThroughBytesIsExact) {
  const ModelEstimate sent = MakeModelEstimate();
  const target_model_t message = ToLcm(sent);
  EXPECT_EQ(message.num_features, 5);
  EXPECT_EQ(message.points_O[2][1], 0.05);  // row i of points_O is column i of the matrix
  const ModelEstimate received = FromLcm(test::EncodeDecode(message));
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_EQ(received.publish_utime, sent.publish_utime);
  EXPECT_EQ(received.labels, sent.labels);
  EXPECT_TRUE(received.points_O == sent.points_O);
  EXPECT_TRUE(received.std_O == sent.std_O);
  EXPECT_EQ(received.update_count, sent.update_count);
  EXPECT_EQ(received.model_version, sent.model_version);
  EXPECT_EQ(received.converged, sent.converged);
  EXPECT_EQ(received.converged_std, sent.converged_std);
  EXPECT_EQ(received.skips_feature_missing, sent.skips_feature_missing);
  EXPECT_EQ(received.skips_low_parallax, sent.skips_low_parallax);
  EXPECT_EQ(received.skips_degenerate, sent.skips_degenerate);
  EXPECT_EQ(received.last_skip_reason, sent.last_skip_reason);
  EXPECT_EQ(received.origin_label, sent.origin_label);
  EXPECT_EQ(received.axis_label, sent.axis_label);
  EXPECT_EQ(received.plane_label, sent.plane_label);
  EXPECT_EQ(received.consistency_warning, sent.consistency_warning);
  EXPECT_EQ(received.innovation_fit_px, sent.innovation_fit_px);
  EXPECT_TRUE(received.X_EC.translation() == sent.X_EC.translation());
  EXPECT_TRUE(received.X_EC.linear().isApprox(sent.X_EC.linear(), 1e-14));
  EXPECT_TRUE(received.std_p_EC == sent.std_p_EC);
  EXPECT_TRUE(received.std_theta_EC == sent.std_theta_EC);
  EXPECT_EQ(received.hand_eye_state, sent.hand_eye_state);
  EXPECT_EQ(received.hand_eye_message, sent.hand_eye_message);
}

TEST(TargetTranslatorsTest, EmptyModelBeforeInitialisationRoundTrips) {
  ModelEstimate empty;
  empty.utime = 10;
  const ModelEstimate received = FromLcm(test::EncodeDecode(ToLcm(empty)));
  EXPECT_TRUE(received.labels.empty());
  EXPECT_EQ(received.points_O.cols(), 0);
  EXPECT_FALSE(received.converged);
}

TEST(TargetTranslatorsTest, ModelFromLcmRejectsSizeMismatches) {
  const target_model_t good = ToLcm(MakeModelEstimate());
  target_model_t message = good;
  message.labels.pop_back();
  EXPECT_REJECTED(FromLcm(message), "target_model_t.labels: expected 5 entries");
  message = good;
  message.points_O.push_back({0.0, 0.0, 0.0});
  EXPECT_REJECTED(FromLcm(message), "target_model_t.points_O: expected 5 entries");
  message = good;
  message.std_O.pop_back();
  EXPECT_REJECTED(FromLcm(message), "target_model_t.std_O");
  message = good;
  message.points_O[1].pop_back();
  EXPECT_REJECTED(FromLcm(message), "target_model_t.points_O[1]: expected 3 entries");
  message = good;
  message.num_features = -2;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.num_features");
}

TEST(TargetTranslatorsTest, ModelFromLcmRejectsBadValues) {
  const target_model_t good = ToLcm(MakeModelEstimate());
  target_model_t message = good;
  message.points_O[3][2] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.points_O[3][2]: expected a finite number");
  message = good;
  message.std_O[1][0] = -1e-3;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.std_O[1][0]: expected a number >= 0");
  message = good;
  message.std_O[0][0] = kInf;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.std_O[0][0]");
  message = good;
  message.labels[4] = 1;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.labels[4]: expected unique labels");
  message = good;
  message.update_count = -1;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.update_count");
  message = good;
  message.converged_std = kNaN;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.converged_std");
  message = good;
  message.skips_low_parallax = -1;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.skips_low_parallax");
  message = good;
  message.innovation_fit_px = -1.0;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.innovation_fit_px");
  message = good;
  message.p_EC[1] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.p_EC[1]");
  message = good;
  message.std_theta_EC[0] = -1e-3;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.std_theta_EC[0]");
  message = good;
  message.hand_eye_state = 3;
  EXPECT_REJECTED(FromLcm(message), "target_model_t.hand_eye_state");
}

TEST(TargetTranslatorsTest, ModelFrameLabelsMustBeDistinctModelLabels) {
  const target_model_t good = ToLcm(MakeModelEstimate());
  target_model_t message = good;
  message.plane_label = 9;
  EXPECT_REJECTED(FromLcm(message),
                  "target_model_t.plane_label: expected one of the model's labels, received 9");
  message = good;
  message.axis_label = message.origin_label;
  EXPECT_REJECTED(FromLcm(message), "expected three different labels, received 5/5/4");
}

TEST(TargetTranslatorsTest, ModelToLcmRefusesInconsistentOrNonFiniteModels) {
  ModelEstimate estimate = MakeModelEstimate();
  estimate.labels.push_back(6);
  EXPECT_REJECTED(ToLcm(estimate), "ModelEstimate.points_O/std_O: expected 6 columns each");
  estimate = MakeModelEstimate();
  estimate.points_O(0, 1) = kNaN;
  EXPECT_REJECTED(ToLcm(estimate), "target_model_t.points_O[1][0]");
  estimate = MakeModelEstimate();
  estimate.std_O(2, 4) = -0.1;
  EXPECT_REJECTED(ToLcm(estimate), "target_model_t.std_O[4][2]");
}

}  // namespace
}  // namespace pbvs
