#pragma once
// What pbvs_calibrate_hand_eye does with the bus's ROBOT_STATUS and CAMERA_IMAGE, free of
// LCM and the clock: it waits for the arm to come to rest (every joint within
// rest_tolerance_rad of where it was rest_time_s ago), takes the first image exposed after
// that, finds the board and its pose (OpenCV solvePnP with camera.yaml's intrinsics), and
// keeps (X_BE of the joints at rest, X_CO) as a sample; then it waits for the arm to move
// and rest again. Every wait and refusal has its reason (status()).

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_board.h"
#include "calibration/hand_eye.h"
#include "camera/pinhole_camera.h"
#include "lcm_bridge/bus_types.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct HandEyeCollectorOptions {
  double rest_time_s = 0.5;          // s the joints must have stayed put
  double rest_tolerance_rad = 2e-4;  // rad, per joint, over rest_time_s (about 2 encoder steps)
  // A new sample needs the flange to have turned at least this much (deg) since the last:
  // the same pose twice adds nothing.
  double min_new_rotation_deg = 3.0;
  // The board's points reprojected with the PnP pose: a pose worse than this (px RMS) is
  // not kept (a wrong detection, a blurred image).
  double max_pnp_rms_px = 1.0;
  void Validate() const;
};

class HandEyeCollector {
 public:
  HandEyeCollector(const SerialArm& arm, const PinholeCamera& camera,
                   const CalibrationBoard& board, const HandEyeCollectorOptions& options);

  void OnRobotStatus(const RobotStatus& status);
  // True if the image made a new sample.
  bool OnImage(const GrayImage& image);

  const std::vector<HandEyeSample>& samples() const { return samples_; }
  const std::vector<double>& pnp_rms_px() const { return pnp_rms_; }
  // What it waits for or why the last image was not kept, for the log and PBVS_HEALTH.
  const std::string& status() const { return status_; }

 private:
  bool AtRest(int64_t since_utime) const;

  SerialArm arm_;
  PinholeCamera camera_;
  CalibrationBoard board_;
  HandEyeCollectorOptions options_;
  std::deque<JointState> joints_;  // the last rest_time_s and a little more
  std::optional<int64_t> rest_since_;  // utime the current rest began (checked on images)
  bool taken_at_this_rest_ = false;
  std::vector<HandEyeSample> samples_;
  std::vector<double> pnp_rms_;
  std::string status_ = "waiting for ROBOT_STATUS";
};

}  // namespace pbvs
