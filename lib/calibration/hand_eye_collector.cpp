#include "calibration/hand_eye_collector.h"

#include "calibration/board_pose.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace pbvs {

void HandEyeCollectorOptions::Validate() const {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream msg;
      msg << "hand-eye collector: " << name << ": expected a finite number > 0, received " << v;
      throw std::invalid_argument(msg.str());
    }
  };
  positive(rest_time_s, "rest_time_s");
  positive(rest_tolerance_rad, "rest_tolerance_rad");
  positive(min_new_rotation_deg, "min_new_rotation_deg");
  positive(max_pnp_rms_px, "max_pnp_rms_px");
}

HandEyeCollector::HandEyeCollector(const SerialArm& arm, const PinholeCamera& camera,
                                   const CalibrationBoard& board,
                                   const HandEyeCollectorOptions& options)
    : arm_(arm), camera_(camera), board_(board), options_(options) {
  options_.Validate();
}

void HandEyeCollector::OnRobotStatus(const RobotStatus& status) {
  const JointState& q = status.joints;
  if (q.position.size() != arm_.num_joints()) return;
  if (!joints_.empty() && q.utime <= joints_.back().utime) return;
  joints_.push_back(q);
  const int64_t keep = std::llround(2e6 * options_.rest_time_s);
  while (joints_.size() > 2 && joints_.back().utime - joints_.front().utime > keep) {
    joints_.pop_front();
  }
  // The arm moved: a new rest may give a new sample.
  const double moved = (q.position - joints_.front().position).cwiseAbs().maxCoeff();
  if (moved > options_.rest_tolerance_rad) taken_at_this_rest_ = false;
}

bool HandEyeCollector::AtRest(int64_t at_utime) const {
  // Every status within rest_time_s before at_utime within tolerance of the newest.
  if (joints_.empty()) return false;
  const int64_t from = at_utime - std::llround(1e6 * options_.rest_time_s);
  if (joints_.front().utime > from) return false;  // not enough history yet
  const JointState& newest = joints_.back();
  for (const JointState& q : joints_) {
    if (q.utime < from) continue;
    if ((q.position - newest.position).cwiseAbs().maxCoeff() > options_.rest_tolerance_rad) {
      return false;
    }
  }
  return true;
}

bool HandEyeCollector::OnImage(const GrayImage& image) {
  if (joints_.empty()) {
    status_ = "waiting for ROBOT_STATUS";
    return false;
  }
  if (taken_at_this_rest_) {
    status_ = "sample " + std::to_string(samples_.size()) + " taken: waiting for the arm to move";
    return false;
  }
  if (!AtRest(image.utime) || joints_.back().utime < image.utime) {
    status_ = "waiting for the arm to rest (" + std::to_string(options_.rest_time_s) + " s within " +
              std::to_string(options_.rest_tolerance_rad) + " rad)";
    return false;
  }
  const Pose X_BE = arm_.ForwardKinematics(joints_.back().position);
  if (!samples_.empty()) {
    const double turned =
        Eigen::AngleAxisd(samples_.back().X_BE.linear().transpose() * X_BE.linear()).angle();
    if (turned < options_.min_new_rotation_deg * M_PI / 180.0) {
      taken_at_this_rest_ = true;
      status_ = "at rest where the flange turned only " + std::to_string(turned * 180.0 / M_PI) +
                " deg from the last sample: move it more";
      return false;
    }
  }
  const std::optional<std::vector<Vector2>> points =
      DetectBoard(image.pixels, image.width, image.height, board_);
  if (!points) {
    status_ = "at rest, but the whole board is not in image " + std::to_string(image.seq);
    return false;
  }
  const std::optional<BoardPose> pose = EstimateBoardPose(*points, board_, camera_.intrinsics());
  if (!pose) {
    status_ = "solvePnP failed on image " + std::to_string(image.seq);
    return false;
  }
  const double rms = pose->rms_px;
  if (rms > options_.max_pnp_rms_px) {
    status_ = "the board's pose in image " + std::to_string(image.seq) + " reprojects at " +
              std::to_string(rms) + " px RMS, above " + std::to_string(options_.max_pnp_rms_px) +
              ": not kept";
    return false;
  }
  const Pose X_CO = pose->X_CO;
  samples_.push_back({X_BE, X_CO, "image " + std::to_string(image.seq), *points});
  pnp_rms_.push_back(rms);
  taken_at_this_rest_ = true;
  status_ = "sample " + std::to_string(samples_.size()) + " taken (board at " +
            std::to_string(X_CO.translation().norm()) + " m, PnP RMS " + std::to_string(rms) +
            " px): move the arm to the next pose";
  return true;
}

}  // namespace pbvs
