#include "calibration/view_planner.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "robot/inverse_kinematics.h"

namespace pbvs {
namespace {

constexpr double kNearEnoughPosition = 0.005;          // m
constexpr double kNearEnoughAngle = 2.0 * M_PI / 180;  // rad

// A rolled view aimed at the point again (ViewPlanOptions::centre_rolled_views). With the
// camera off the roll axis, a 5-DOF arm aims it at the point with a given roll only from
// one azimuth about the point (the arm's plane must pass the point at the camera's lateral
// offset, which the roll sets): the azimuths near the planned one are tried, nearest
// first, at the planned tilt and distance, each look-at IK seeded with the rolled joints;
// the first that reaches the point with the roll joint within 10 deg of the rolled one
// is taken.
std::optional<JointVector> CentreRolledView(const SerialArm& arm, const Pose& X_EC,
                                            const Vector3& look_at_B, const PlannedView& rolled,
                                            const ViewPlanOptions& options) {
  const double tilt = rolled.tilt_deg * M_PI / 180.0;
  const int roll_joint = static_cast<int>(rolled.q.size()) - 1;
  for (const double offset_deg : {0.0, 4.0, -4.0, 8.0, -8.0, 12.0, -12.0, 16.0, -16.0, 24.0,
                                  -24.0, 32.0, -32.0, 45.0, -45.0}) {
    if (tilt == 0.0 && offset_deg != 0.0) break;  // straight above: one centre
    const double azimuth = (rolled.azimuth_deg + offset_deg) * M_PI / 180.0;
    const Vector3 p_BC = look_at_B + options.distance * Vector3(std::sin(tilt) * std::cos(azimuth),
                                                                std::sin(tilt) * std::sin(azimuth),
                                                                std::cos(tilt));
    const IkResult ik = SolveLookAtInverseKinematics(arm, X_EC, p_BC, look_at_B, rolled.q);
    if ((ik.converged || (ik.position_error < kNearEnoughPosition &&
                          ik.rotation_error < kNearEnoughAngle)) &&
        std::abs(ik.q[roll_joint] - rolled.q[roll_joint]) < 10.0 * M_PI / 180.0 &&
        arm.WithinLimits(ik.q)) {
      return ik.q;
    }
  }
  return std::nullopt;
}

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
        if (options.centre_rolled_views && roll_deg != 0.0) {
          const std::optional<JointVector> centred = CentreRolledView(arm, X_EC, look_at_B, rolled, options);
          if (!centred) continue;
          rolled.q = *centred;
        }
        views.push_back(rolled);
      }
    }
  }
  return views;
}

}  // namespace pbvs
