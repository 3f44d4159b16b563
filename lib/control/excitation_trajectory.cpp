#include "control/excitation_trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {

void ExcitationOptions::Validate() const {
  motion.Validate();
  if (!(std::isfinite(approach_time) && approach_time >= 0.0)) {
    std::ostringstream msg;
    msg << "excitation approach_time: expected a finite time >= 0 s, received "
        << approach_time;
    throw std::invalid_argument(msg.str());
  }
}

void CheckExcitationFeasible(const SerialArm& arm, const Pose& X_EC,
                             const ExcitationOptions& options, const JointVector& seed,
                             double velocity_factor, double margin, int samples) {
  options.Validate();
  if (samples < 2) throw std::invalid_argument("excitation check: expected >= 2 samples");
  const double dt = options.motion.period / samples;
  JointVector q = seed;
  JointVector q_previous;
  // One sample past a full period so the wrap from the last phase to the first is checked.
  for (int k = 0; k <= samples; ++k) {
    const double t = k * dt;
    std::ostringstream where;
    where << "excitation ellipse at t = " << t << " s of its " << options.motion.period
          << " s period: ";
    q = SolveCameraView(arm, X_EC, options.motion.ViewAt(t), q);
    if (!arm.WithinLimits(q, margin)) {
      std::ostringstream msg;
      msg << where.str() << "expected joints within the limits less a " << margin
          << " rad margin, received q = [" << q.transpose() << "] rad";
      throw std::runtime_error(msg.str());
    }
    if (k > 0) {
      for (int i = 0; i < arm.num_joints(); ++i) {
        const DhJoint& joint = arm.options().joints[i];
        const double speed = std::abs(q[i] - q_previous[i]) / dt;
        if (speed > velocity_factor * joint.max_velocity) {
          std::ostringstream msg;
          msg << where.str() << "joint '" << joint.name << "' would move at " << speed
              << " rad/s, expected at most " << velocity_factor * joint.max_velocity
              << " rad/s (velocity factor " << velocity_factor << " of " << joint.max_velocity
              << "): slow the ellipse (longer period or smaller radii)";
          throw std::runtime_error(msg.str());
        }
      }
    }
    q_previous = q;
  }
}

ExcitationTrajectory::ExcitationTrajectory(const SerialArm& arm, const Pose& X_EC,
                                           const ExcitationOptions& options,
                                           const JointVector& q_start, double velocity_factor,
                                           const std::optional<JointVector>& ik_seed)
    : arm_(arm), X_EC_(X_EC), options_(options), q_start_(q_start) {
  options_.Validate();
  if (!(velocity_factor > 0.0 && velocity_factor <= 1.0)) {
    std::ostringstream msg;
    msg << "excitation velocity factor: expected a number in (0, 1], received "
        << velocity_factor;
    throw std::invalid_argument(msg.str());
  }
  arm_.ForwardKinematics(q_start_);  // checks size and finiteness
  q_ellipse_start_ =
      SolveCameraView(arm_, X_EC_, options_.motion.ViewAt(0.0), ik_seed.value_or(q_start_));
  double duration = options_.approach_time;
  for (int i = 0; i < arm_.num_joints(); ++i) {
    const double distance = std::abs(q_ellipse_start_[i] - q_start_[i]);
    const double limit = velocity_factor * arm_.options().joints[i].max_velocity;
    duration = std::max(duration, 0.5 * M_PI * distance / limit);
  }
  approach_duration_ = duration;
  q_last_ = q_ellipse_start_;
}

JointVector ExcitationTrajectory::PositionAt(double t) {
  t = std::max(t, 0.0);
  if (t < approach_duration_) {
    const double s = t / approach_duration_;
    return q_start_ + (q_ellipse_start_ - q_start_) * 0.5 * (1.0 - std::cos(M_PI * s));
  }
  q_last_ = SolveCameraView(arm_, X_EC_, options_.motion.ViewAt(t - approach_duration_),
                            q_last_);
  return q_last_;
}

}  // namespace pbvs
