#include "calibration/view_planner.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "robot/inverse_kinematics.h"

namespace pbvs {
namespace {

constexpr double kNearEnoughPosition = 0.005;          // m
constexpr double kNearEnoughAngle = 2.0 * M_PI / 180;  // rad

}  // namespace

void ViewPlanOptions::Validate() const {
  if (!(distance > 0.0) || !std::isfinite(distance)) {
    std::ostringstream msg;
    msg << "view plan: distance: expected a finite distance > 0 m, received " << distance;
    throw std::invalid_argument(msg.str());
  }
  if (tilts_deg.empty()) throw std::invalid_argument("view plan: tilts_deg: expected at least one tilt, received none");
  for (const double tilt : tilts_deg) {
    if (!(tilt >= 0.0 && tilt < 80.0)) {
      std::ostringstream msg;
      msg << "view plan: tilts_deg: expected tilts in [0, 80) deg, received " << tilt;
      throw std::invalid_argument(msg.str());
    }
  }
  for (const double roll : rolls_deg) {
    if (!(std::abs(roll) <= 180.0)) {
      std::ostringstream msg;
      msg << "view plan: rolls_deg: expected rolls in [-180, 180] deg, received " << roll;
      throw std::invalid_argument(msg.str());
    }
  }
  if (azimuths < 1) {
    throw std::invalid_argument("view plan: azimuths: expected >= 1, received " + std::to_string(azimuths));
  }
}

std::vector<PlannedView> PlanCalibrationViews(const SerialArm& arm, const Pose& X_EC,
                                              const Vector3& look_at_B, const JointVector& q_seed,
                                              const ViewPlanOptions& options) {
  options.Validate();
  std::vector<PlannedView> views;
  JointVector seed = q_seed;
  for (const double tilt_deg : options.tilts_deg) {
    const int count = tilt_deg == 0.0 ? 1 : options.azimuths;
    for (int a = 0; a < count; ++a) {
      const double tilt = tilt_deg * M_PI / 180.0;
      const double azimuth = 2.0 * M_PI * a / count;
      const Vector3 offset(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                           std::cos(tilt));
      PlannedView view;
      view.p_BC = look_at_B + options.distance * offset;
      view.tilt_deg = tilt_deg;
      view.azimuth_deg = azimuth * 180.0 / M_PI;
      const IkResult ik = SolveLookAtInverseKinematics(arm, X_EC, view.p_BC, look_at_B, seed);
      // A 5-DOF arm reaches only some of these exactly; a view need not be exact, only
      // tilted and pointed at the point: within 5 mm and 2 deg will do.
      if (!ik.converged && !(ik.position_error < kNearEnoughPosition &&
                             ik.rotation_error < kNearEnoughAngle)) {
        continue;
      }
      seed = ik.q;
      for (const double roll_deg : options.rolls_deg) {
        PlannedView rolled = view;
        rolled.q = ik.q;
        rolled.q[rolled.q.size() - 1] += roll_deg * M_PI / 180.0;
        rolled.roll_deg = roll_deg;
        if (!arm.WithinLimits(rolled.q)) continue;
        views.push_back(rolled);
      }
    }
  }
  return views;
}

}  // namespace pbvs
