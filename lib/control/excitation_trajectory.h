#pragma once
// The joint-space excitation the controller runs before servoing, so that the model
// estimator sees the target from views far enough apart (paper section V.B): a smooth move
// from where the arm is to the start of the ellipse, then the ellipse (robot/camera_motion.h)
// solved by inverse kinematics along the way.

#include <optional>

#include "geometry/pose.h"
#include "robot/camera_motion.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct ExcitationOptions {
  EllipseMotion motion;       // the camera centre's path, looking straight down
  double approach_time = 3.0; // s, shortest move to the ellipse start, >= 0
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

// Checks, before anything moves, that the arm can follow the whole ellipse starting from
// `seed`: exact IK at `samples` phases, every joint within the limits less `margin`, and the
// joint speeds between samples within velocity_factor * max_velocity. Throws
// std::runtime_error saying which phase fails and why.
void CheckExcitationFeasible(const SerialArm& arm, const Pose& X_EC,
                             const ExcitationOptions& options, const JointVector& seed,
                             double velocity_factor, double margin, int samples = 72);

class ExcitationTrajectory {
 public:
  // `arm` must outlive the trajectory. Plans the approach from q_start to the ellipse start.
  // Its duration is approach_time, or longer if needed to keep every joint below
  // velocity_factor * max_velocity: the approach follows
  //   q(s) = q_start + (q_0 - q_start) (1 - cos(pi s)) / 2,  s in [0, 1],
  // whose peak speed is pi / 2 times the mean, and starts and ends at rest. Throws
  // std::runtime_error if the ellipse start cannot be reached, std::invalid_argument for bad
  // arguments. The IK for the ellipse start begins at ik_seed (default: q_start).
  ExcitationTrajectory(const SerialArm& arm, const Pose& X_EC, const ExcitationOptions& options,
                       const JointVector& q_start, double velocity_factor,
                       const std::optional<JointVector>& ik_seed = std::nullopt);

  // Joint target at excitation time t (s since the excitation began, paused time excluded;
  // t < 0 is taken as 0). On the ellipse the IK starts from the previous answer, so calls
  // should come in increasing t. Throws std::runtime_error if the IK fails.
  JointVector PositionAt(double t);

  double approach_duration() const { return approach_duration_; }  // s
  bool on_ellipse(double t) const { return t >= approach_duration_; }

 private:
  const SerialArm& arm_;
  Pose X_EC_;
  ExcitationOptions options_;
  JointVector q_start_;
  JointVector q_ellipse_start_;
  JointVector q_last_;
  double approach_duration_ = 0.0;
};

}  // namespace pbvs
