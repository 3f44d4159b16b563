#include "evaluation/run_checks.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

// A log with channels' receive times in step with the decoded messages, as ReadBusLog makes.
class LogBuilder {
 public:
  void Model(int64_t t, int version, bool converged) {
    ModelEstimate m;
    m.model_version = version;
    m.converged = converged;
    log_.target_model.push_back(m);
    log_.channels["TARGET_MODEL"].receive_utime.push_back(t);
  }
  void Pose(int64_t t, int64_t utime, int version, int features) {
    PoseEstimate p;
    p.utime = utime;
    p.model_version = version;
    p.num_features_used = features;
    log_.target_pose.push_back(p);
    log_.channels["TARGET_POSE"].receive_utime.push_back(t);
  }
  void Status(int64_t t, int64_t pose_utime, ServoMode mode) {
    ServoStatus s;
    s.utime = pose_utime;
    s.mode = mode;
    log_.servo_status.push_back(s);
    log_.channels["PBVS_STATUS"].receive_utime.push_back(t);
  }
  void Truth(int64_t t, double q0, int32_t flags = 0) {
    SimRobotTruth truth;
    truth.utime = t;
    truth.position = Eigen::Vector2d(q0, 0.0);
    log_.robot_truth.push_back(truth);
    log_.channels["SIM_ROBOT_TRUTH"].receive_utime.push_back(t);
    RobotStatus status;
    status.fault_flags = flags;
    log_.robot_status.push_back(status);
    log_.channels["ROBOT_STATUS"].receive_utime.push_back(t);
  }
  const BusLog& log() const { return log_; }

 private:
  BusLog log_;
};

TEST(RunChecksTest, ServoOnAConvergedModelFromEnoughFeaturesIsSafe) {
  LogBuilder b;
  b.Model(100, 3, true);
  b.Pose(110, 50, 3, 5);
  b.Status(120, 50, ServoMode::kServo);
  b.Status(125, 50, ServoMode::kConverged);
  const ServoSafety s = CheckServoSafety(b.log(), 4);
  EXPECT_EQ(s.servo_statuses, 2);
  EXPECT_TRUE(s.ok()) << s.first_violation;
}

TEST(RunChecksTest, ServoOnAReinitialisedGuessOrTooFewFeaturesIsCaught) {
  LogBuilder b;
  b.Model(100, 3, true);
  b.Pose(110, 50, 3, 2);                  // too few features
  b.Status(120, 50, ServoMode::kServo);
  b.Model(200, 4, false);                 // re-initialised: a new version, not converged
  b.Pose(210, 150, 4, 5);
  b.Status(220, 150, ServoMode::kServo);
  b.Pose(310, 250, 5, 5);                 // a version whose model was never published
  b.Status(320, 250, ServoMode::kConverged);
  const ServoSafety s = CheckServoSafety(b.log(), 4);
  EXPECT_EQ(s.servo_statuses, 3);
  EXPECT_EQ(s.on_too_few_features, 1);
  EXPECT_EQ(s.on_unconverged_model, 2);
  EXPECT_NE(s.first_violation.find("pose from 2 features"), std::string::npos) << s.first_violation;
}

TEST(RunChecksTest, AStatusActingOnTheEarlierPoseIsJudgedByThatPose) {
  // The logger received the 0-feature pose before the controller acted on it: the status
  // in between cites the earlier pose (its utime) and is judged by that one.
  LogBuilder b;
  b.Model(100, 3, true);
  b.Pose(110, 50, 3, 5);
  b.Pose(140, 83, 3, 0);
  b.Status(141, 50, ServoMode::kConverged);
  b.Status(150, 83, ServoMode::kHold);
  EXPECT_TRUE(CheckServoSafety(b.log(), 4).ok());
}

TEST(RunChecksTest, JointMotionAndFaultFlagsInAWindow) {
  LogBuilder b;
  b.Truth(0, 0.0);
  b.Truth(10, 0.0005);
  b.Truth(20, 0.0002, 16);
  b.Truth(30, 0.5);
  EXPECT_NEAR(*MaxJointMotion(b.log(), 0, 25), 0.0005, 1e-12);
  EXPECT_NEAR(*MaxJointMotion(b.log(), 0, 30), 0.5, 1e-12);
  EXPECT_FALSE(MaxJointMotion(b.log(), 31, 40).has_value());
  EXPECT_EQ(*FirstFaultFlag(b.log(), 16, 0), 20);
  EXPECT_FALSE(FirstFaultFlag(b.log(), 8, 0).has_value());
  EXPECT_FALSE(FirstFaultFlag(b.log(), 16, 21).has_value());
}

TEST(RunChecksTest, ModeHistoryCountsHoldsAndReturnsToExcitation) {
  LogBuilder b;
  b.Status(0, 0, ServoMode::kWait);
  b.Status(10, 0, ServoMode::kExcite);
  b.Status(20, 0, ServoMode::kHold);
  b.Status(30, 0, ServoMode::kExcite);  // before any SERVO: not a return
  b.Status(40, 0, ServoMode::kServo);
  b.Status(50, 0, ServoMode::kExcite);
  b.Status(60, 0, ServoMode::kHold);
  const ModeHistory h = DescribeModes(b.log());
  EXPECT_EQ(h.holds, 2);
  EXPECT_EQ(h.excites_after_servo, 1);
  EXPECT_NE(h.changes.find("SERVO -> EXCITE"), std::string::npos) << h.changes;
}

}  // namespace
}  // namespace pbvs
