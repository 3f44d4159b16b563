#pragma once
// The excitation planned from what the camera sees: camera positions on a cone around the
// line of sight to the estimated target centre, at the depth the camera starts from, the
// optical axis on that centre as far as the arm allows (look-at inverse kinematics,
// robot/inverse_kinematics.h), so that the model EKF's view pairs get parallax wherever the
// target lies (paper section V.B moves the camera on an ellipse fixed in the base instead,
// control/excitation_trajectory.h).
//
// "As far as the arm allows": a CRS-style 5-joint arm keeps its optical axis parallel to its
// vertical arm plane, so it cannot look at a point from most positions across that plane.
// Each view is therefore a whole camera pose (z_C on c, x_C as close to e_u as that allows)
// solved in the least-squares sense, weighing the rotation error by the depth
// (rotation_weight = D m/rad), so both residuals are shifts at the target; the feasibility
// checks below run on the camera poses the arm actually reaches. A 6-joint arm reaches them.
//
// A plan is feasible at scale s when over a whole period, sampled `samples` times: the IK is
// exact, every joint stays within the limits less limit_margin and below velocity_factor *
// max_velocity between samples, every feature's predicted image (the estimated model through
// the planned camera pose) stays image_margin_px inside the image, and no two features'
// images come closer than min_separation_px plus their dots' image radii. The planner tries
// the configured parallax, then shrinks by shrink_factor the axis (u or v) the first failure
// lies along (|cos phi| >= |sin phi|: u), down to min_scale on both, and says why.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct TargetExcitationOptions {
  // rad, the angle at the target between views half a period apart, along the image's u and
  // v axes (the amplitude as parallax, independent of the depth), each in (0, pi/2).
  Eigen::Vector2d parallax = Eigen::Vector2d(24.0, 16.0) * M_PI / 180.0;
  double period = 4.0;              // s, > 0
  double ramp_time = 1.0;           // s, > 0, from rest to the planned amplitude
  double image_margin_px = 20.0;    // px, >= 0
  double min_separation_px = 4.0;   // px, >= 0, plus the dots' image radii
  double min_scale = 0.25;          // (0, 1]: the smallest share of `parallax` tried
  double shrink_factor = 0.8;       // (0, 1): each try's share of the previous
  double centre_speed = 0.02;       // m/s, > 0
  // What makes the hand-eye pose observable from the target (docs/decoupled_ekf.md,
  // "Hand-eye observability"): a cone about the line of sight at constant depth, always aimed
  // at the target centre, trades X_EC's translation along the optical axis with the model's
  // scale, whatever its duration. The depth therefore changes by depth_amplitude (m, >= 0) at
  // twice the cone's frequency and the aim point circles the centre by aim_amplitude (m, >= 0)
  // at three times it, both scaled like the parallax: one period still holds the whole
  // motion, so the feasibility checks below cover it. 0 for both: the plain cone.
  double depth_amplitude = 0.0;
  double aim_amplitude = 0.0;
  // ... and the view turns about the line of sight by roll_amplitude (rad, >= 0) once per
  // period on top of its turn towards the goal's roll: the rotation about the optical axis
  // that makes X_EC's translation across the axis observable. A 5-joint arm makes it only in
  // part (its look-at leaves no joint for it; the least-squares view trades a little aim).
  double roll_amplitude = 0.0;
  // s, > 0: a new estimate re-plans at most this often (a plan is ~40-300 look-at solutions;
  // the all-images estimator changes the model on every frame).
  double replan_period = 1.0;
  int samples = 36;                 // per period, >= 8
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

struct ExcitationPlanReport {
  bool feasible = false;
  // The share of `parallax` planned along u and v (0 if infeasible).
  Eigen::Vector2d scale = Eigen::Vector2d::Zero();
  std::string message;   // what was planned and, if shrunk or refused, why
};

// What the plan is made around: the estimate of the target.
struct ExcitationTarget {
  Pose X_BO = Pose::Identity();   // the estimated target pose in B
  Eigen::Matrix3Xd points_O;      // m, the estimated model, 3 x p
  std::vector<int> labels;        // per point, to name them in messages
  std::vector<double> dot_radii;  // m per point, or empty (no dot sizes known)
  // Throws std::invalid_argument unless finite, p >= 1, and labels (and dot_radii, if any)
  // one per point.
  void Validate() const;
};

// The cone of camera positions (see the top of this file).
struct ConeGeometry {
  // The view's x axis at `roll` (rad) about the axis: e_u turned by roll about a.
  Vector3 XReference(double roll) const;
  Vector3 centre_B = Vector3::Zero();  // c, m
  Vector3 axis_B = Vector3::UnitZ();   // a, unit
  Vector3 across_u_B = Vector3::UnitX();  // e_u, unit, perpendicular to a
  Vector3 across_v_B = Vector3::UnitY();  // e_v = a x e_u
  double depth = 0.3;                  // D, m
  double depth_amplitude = 0.0;        // m, TargetExcitationOptions::depth_amplitude
  double aim_amplitude = 0.0;          // m, TargetExcitationOptions::aim_amplitude
  double roll_amplitude = 0.0;         // rad, TargetExcitationOptions::roll_amplitude
  // The views' extra turn about the axis at phase phi: s a_roll sin(phi + pi/4).
  double RollWobble(double phase, const Eigen::Vector2d& scale) const;
  // The point the camera looks at, phase phi: c + s a_aim (cos 3phi e_u + sin 3phi e_v),
  // s = min(scale) (ramped like the parallax).
  Vector3 AimPoint(double phase, const Eigen::Vector2d& scale) const;
  // The camera centre at phase phi (rad) and scales s, for half-angles alpha (rad): on the
  // cone's ray at depth D + s a_depth sin(2 phi) from the aim point.
  Vector3 CameraPosition(double phase, const Eigen::Vector2d& scale,
                         const Eigen::Vector2d& alpha) const;
};

class TargetExcitation {
 public:
  // `arm` must outlive this object.
  TargetExcitation(const SerialArm& arm, const Pose& X_EC, const CameraIntrinsics& intrinsics,
                   const TargetExcitationOptions& options, double velocity_factor,
                   double limit_margin);

  // Plans around the estimated target from the arm at rest at q_start. With a goal camera
  // pose (the one the servo will drive to, X_BC* = X_BO X_EO*^-1 X_EC) the views turn about
  // the line of sight towards its roll, at half a turn per period, the way round whose whole
  // motion is feasible: the servo then has the large turn about the optical axis done (which
  // a 5-joint arm makes with its wrist roll, limited to one turn). An infeasible plan
  // (report.feasible false) leaves nothing to run. Throws std::invalid_argument for bad
  // arguments.
  ExcitationPlanReport Start(const JointVector& q_start, const ExcitationTarget& target,
                             const std::optional<Pose>& X_BC_goal = std::nullopt);
  // Re-plans around a new estimate (and goal) from where the motion is: the centre moves to
  // it at centre_speed, the amplitude to the new scale at 1 / ramp_time per second.
  // Infeasible: the motion keeps its last plan and the report says why (the caller decides).
  ExcitationPlanReport Replan(const ExcitationTarget& target,
                              const std::optional<Pose>& X_BC_goal = std::nullopt);

  // Advances the motion by dt >= 0 s and returns the joint target. Throws
  // std::runtime_error if the IK fails (the arm cannot follow).
  JointVector Step(double dt);

  bool started() const { return started_; }
  double time() const { return time_; }          // s since Start
  double roll() const { return roll_; }          // rad, the views' turn about the axis
  double planned_roll() const { return planned_roll_; }
  // The amplitude in use and planned, shares of `parallax` along u and v.
  const Eigen::Vector2d& scale() const { return scale_; }
  const Eigen::Vector2d& planned_scale() const { return planned_scale_; }
  const ConeGeometry& cone() const { return cone_; }
  // rad: the parallax of views half a period apart at the amplitude in use.
  Eigen::Vector2d parallax_now() const { return scale_.cwiseProduct(options_.parallax); }

 private:
  struct ConeFailure {
    std::string reason;
    double phase = 0.0;  // rad, where it failed
  };
  // Why the cone at `scale` is infeasible (the first failure met), or nothing if it is
  // feasible; the IK starts at q_seed, the samples run from `phase` (rad) while the roll turns
  // from roll_from to roll_to at the roll rate, then one more period.
  std::optional<ConeFailure> CheckCone(const ConeGeometry& cone, const Eigen::Vector2d& scale,
                                       double phase, const JointVector& q_seed,
                                       const ExcitationTarget& target, double roll_from,
                                       double roll_to) const;
  // The largest feasible scales from `phase`, `q_seed` and `roll_from`, turning to the goal's
  // roll (the short way round, else the long one) if there is a goal.
  ExcitationPlanReport Plan(const ConeGeometry& cone, double phase, const JointVector& q_seed,
                            const ExcitationTarget& target, double roll_from,
                            const std::optional<Pose>& X_BC_goal, double* roll_to);
  // "feature 4 would leave the image (u, v = ...)" if a feature's predicted image at q is
  // not margin_px (plus its dot's radius) inside the image; fills uv and radius_px if given.
  std::optional<std::string> FeatureOutsideImage(const JointVector& q,
                                                 const ExcitationTarget& target,
                                                 double margin_px,
                                                 Eigen::Matrix2Xd* uv = nullptr,
                                                 Eigen::VectorXd* radius_px = nullptr) const;
  // rad/s: the views turn about the line of sight at half a turn per period.
  double RollRate() const { return M_PI / options_.period; }
  // The least-squares view (see the top) of the camera at `p_BC` looking at `look_at_B`
  // with x_C towards x_reference_B, from `seed`; nullopt if the solver gives nothing finite.
  std::optional<JointVector> SolveView(const Vector3& p_BC, const Vector3& look_at_B,
                                       const Vector3& x_reference_B, double depth,
                                       const JointVector& seed) const;

  const SerialArm& arm_;
  Pose X_EC_;
  PinholeCamera camera_;
  TargetExcitationOptions options_;
  double velocity_factor_;
  double limit_margin_;

  bool started_ = false;
  ConeGeometry cone_;             // the motion's, its centre moving towards target_centre_
  Vector3 target_centre_B_ = Vector3::Zero();
  JointVector q_start_;
  JointVector q_path_;            // the last look-at solution on the cone
  double ramp_duration_ = 1.0;    // s, the blend from q_start onto the cone
  double time_ = 0.0;
  double phase_ = 0.0;            // rad
  double roll_ = 0.0;             // rad
  double planned_roll_ = 0.0;     // rad
  Eigen::Vector2d scale_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d planned_scale_ = Eigen::Vector2d::Zero();
};

}  // namespace pbvs
