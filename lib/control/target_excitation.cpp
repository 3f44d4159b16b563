#include "control/target_excitation.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "config/option_checks.h"
#include "robot/inverse_kinematics.h"

namespace pbvs {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
// The least-squares look-at starts from the previous sample's answer, a few iterations away.
constexpr int kLookAtIterations = 30;
// Samples of the blend from the start onto the cone checked for the target staying in view.
constexpr int kBlendSamples = 8;

std::string Fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

// RequireOption with this file's prefix.
void Require(bool ok, const char* field, const std::string& expected, double received) {
  RequireOption(ok, std::string("target excitation ") + field, expected, received);
}

// `from` moved towards `to` by at most `step` (>= 0).
double MoveTowards(double from, double to, double step) {
  return from + std::clamp(to - from, -step, step);
}
Vector3 MoveTowards(const Vector3& from, const Vector3& to, double step) {
  const Vector3 d = to - from;
  const double distance = d.norm();
  return distance <= step ? to : Vector3(from + d * (step / distance));
}

Vector3 CentreOf(const ExcitationTarget& target) {
  return target.X_BO * Vector3(target.points_O.rowwise().mean());
}

}  // namespace

void TargetExcitationOptions::Validate() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  for (int i = 0; i < 2; ++i) {
    Require(positive(parallax[i]) && parallax[i] < M_PI, "parallax",
            "angles in (0, 180) deg", parallax[i] * kDegreesPerRadian);
  }
  Require(positive(period), "period", "a time > 0 s", period);
  Require(positive(ramp_time), "ramp_time", "a time > 0 s", ramp_time);
  Require(std::isfinite(image_margin_px) && image_margin_px >= 0.0, "image_margin_px",
          "a number >= 0 px", image_margin_px);
  Require(std::isfinite(min_separation_px) && min_separation_px >= 0.0, "min_separation_px",
          "a number >= 0 px", min_separation_px);
  Require(min_scale > 0.0 && min_scale <= 1.0, "min_scale", "a share in (0, 1]", min_scale);
  Require(shrink_factor > 0.0 && shrink_factor < 1.0, "shrink_factor", "a share in (0, 1)",
          shrink_factor);
  Require(positive(centre_speed), "centre_speed", "a speed > 0 m/s", centre_speed);
  Require(std::isfinite(depth_amplitude) && depth_amplitude >= 0.0, "depth_amplitude",
          "a number >= 0 m", depth_amplitude);
  Require(std::isfinite(aim_amplitude) && aim_amplitude >= 0.0, "aim_amplitude",
          "a number >= 0 m", aim_amplitude);
  Require(std::isfinite(roll_amplitude) && roll_amplitude >= 0.0 && roll_amplitude < M_PI,
          "roll_amplitude", "an angle in [0, 180) deg", roll_amplitude * kDegreesPerRadian);
  Require(positive(replan_period), "replan_period", "a time > 0 s", replan_period);
  Require(samples >= 8, "samples", "an integer >= 8", samples);
}

void ExcitationTarget::Validate() const {
  const int p = static_cast<int>(points_O.cols());
  if (p < 1 || !points_O.allFinite() || !X_BO.matrix().allFinite()) {
    throw std::invalid_argument(
        "excitation target: expected a finite X_BO and at least one finite model point, "
        "received " + std::to_string(p) + " points or non-finite numbers");
  }
  if (static_cast<int>(labels.size()) != p ||
      (!dot_radii.empty() && static_cast<int>(dot_radii.size()) != p)) {
    throw std::invalid_argument("excitation target: expected one label (and dot radius) per "
                                "point for " + std::to_string(p) + " points, received " +
                                std::to_string(labels.size()) + " labels and " +
                                std::to_string(dot_radii.size()) + " radii");
  }
}

Vector3 ConeGeometry::XReference(double roll) const {
  return std::cos(roll) * across_u_B + std::sin(roll) * axis_B.cross(across_u_B);
}

double ConeGeometry::RollWobble(double phase, const Eigen::Vector2d& scale) const {
  return std::max(0.0, scale.minCoeff()) * roll_amplitude * std::sin(phase + 0.25 * M_PI);
}

Vector3 ConeGeometry::AimPoint(double phase, const Eigen::Vector2d& scale) const {
  const double s = std::max(0.0, scale.minCoeff());
  return centre_B + s * aim_amplitude *
                        (std::cos(3.0 * phase) * across_u_B + std::sin(3.0 * phase) * across_v_B);
}

Vector3 ConeGeometry::CameraPosition(double phase, const Eigen::Vector2d& scale,
                                     const Eigen::Vector2d& alpha) const {
  const Vector3 direction = axis_B +
                            std::tan(scale.x() * alpha.x() * std::cos(phase)) * across_u_B +
                            std::tan(scale.y() * alpha.y() * std::sin(phase)) * across_v_B;
  const double s = std::max(0.0, scale.minCoeff());
  return AimPoint(phase, scale) +
         (depth + s * depth_amplitude * std::sin(2.0 * phase)) * direction.normalized();
}

TargetExcitation::TargetExcitation(const SerialArm& arm, const Pose& X_EC,
                                   const CameraIntrinsics& intrinsics,
                                   const TargetExcitationOptions& options, double velocity_factor,
                                   double limit_margin)
    : arm_(arm), X_EC_(X_EC), camera_(intrinsics), options_(options),
      velocity_factor_(velocity_factor), limit_margin_(limit_margin) {
  options_.Validate();
  Require(velocity_factor > 0.0 && velocity_factor <= 1.0, "velocity factor", "a share in (0, 1]",
          velocity_factor);
  Require(std::isfinite(limit_margin) && limit_margin >= 0.0, "limit margin", "a number >= 0 rad",
          limit_margin);
}

std::optional<JointVector> TargetExcitation::SolveView(const Vector3& p_BC,
                                                       const Vector3& look_at_B,
                                                       const Vector3& x_reference_B,
                                                       double depth,
                                                       const JointVector& seed) const {
  const Vector3 z = look_at_B - p_BC;
  if (z.norm() < 1e-6) return std::nullopt;
  // The camera at p_BC, z_C on the target, x_C as close to x_reference_B as that allows: a
  // whole pose, so that no joint is left free to wander between the samples.
  const Vector3 z_C = z.normalized();
  Vector3 x_C = x_reference_B - x_reference_B.dot(z_C) * z_C;
  if (x_C.norm() < 1e-6) x_C = z_C.unitOrthogonal();
  x_C.normalize();
  Matrix3 R_BC;
  R_BC << x_C, z_C.cross(x_C), z_C;
  IkOptions options;
  options.max_iterations = kLookAtIterations;
  // Rotation error times the depth: the shift it causes at the target, like the position's.
  options.rotation_weight = depth;
  const Pose X_BE = MakePose(R_BC, p_BC) * X_EC_.inverse(Eigen::Isometry);
  const IkResult ik = SolveInverseKinematics(arm_, X_BE, seed, options);
  if (!ik.q.allFinite()) return std::nullopt;
  return ik.q;
}

std::optional<std::string> TargetExcitation::FeatureOutsideImage(const JointVector& q,
                                                                 const ExcitationTarget& target,
                                                                 double margin_px,
                                                                 Eigen::Matrix2Xd* uv,
                                                                 Eigen::VectorXd* radius_px) const {
  const CameraIntrinsics& k = camera_.intrinsics();
  const int p = static_cast<int>(target.points_O.cols());
  const Pose X_CO = (arm_.ForwardKinematics(q) * X_EC_).inverse(Eigen::Isometry) * target.X_BO;
  for (int j = 0; j < p; ++j) {
    const Vector3 p_C = X_CO * target.points_O.col(j);
    const std::string feature = "feature " + std::to_string(target.labels[j]);
    if (p_C.z() < 1e-3) return feature + " would be behind the camera";
    const Vector2 uv_j = camera_.Project(p_C);
    const double radius =
        target.dot_radii.empty() ? 0.0 : std::max(k.px, k.py) * target.dot_radii[j] / p_C.z();
    if (uv) uv->col(j) = uv_j;
    if (radius_px) (*radius_px)[j] = radius;
    if (!camera_.IsInImage(uv_j, margin_px + radius)) {
      return feature + " would leave the image (u, v = " + Fixed(uv_j.x(), 0) + ", " +
             Fixed(uv_j.y(), 0) + " px, expected " + Fixed(margin_px + radius, 0) +
             " px inside " + std::to_string(k.width) + " x " + std::to_string(k.height) + ")";
    }
  }
  return std::nullopt;
}

std::optional<TargetExcitation::ConeFailure> TargetExcitation::CheckCone(
    const ConeGeometry& cone, const Eigen::Vector2d& scale, double phase,
    const JointVector& q_seed, const ExcitationTarget& target, double roll_from,
    double roll_to) const {
  const Eigen::Vector2d alpha = 0.5 * options_.parallax;
  const double dt = options_.period / options_.samples;
  const int p = static_cast<int>(target.points_O.cols());
  const double roll_step = RollRate() * dt;
  const int roll_samples = static_cast<int>(std::ceil(std::abs(roll_to - roll_from) / roll_step));
  JointVector q = q_seed;
  Eigen::Matrix2Xd uv(2, p);
  Eigen::VectorXd radius_px = Eigen::VectorXd::Zero(p);
  for (int s = 0; s <= roll_samples + options_.samples; ++s) {
    const double phi = phase + 2.0 * M_PI * s / options_.samples;
    const double roll = MoveTowards(roll_from, roll_to, s * roll_step);
    std::ostringstream where;
    where << "at phase " << Fixed(std::fmod(phi * kDegreesPerRadian, 360.0), 0) << " deg";
    const auto fail = [&](const std::string& reason) {
      return std::optional<ConeFailure>(ConeFailure{reason, phi});
    };
    const Vector3 p_BC = cone.CameraPosition(phi, scale, alpha);
    const std::optional<JointVector> solved =
        SolveView(p_BC, cone.AimPoint(phi, scale),
                  cone.XReference(roll + cone.RollWobble(phi, scale)), cone.depth, q);
    if (!solved) {
      return fail("the arm cannot put the camera at [" + Fixed(p_BC.x(), 3) + ", " +
                  Fixed(p_BC.y(), 3) + ", " + Fixed(p_BC.z(), 3) + "] m looking at the target " +
                  where.str());
    }
    for (int i = 0; i < arm_.num_joints(); ++i) {
      const DhJoint& joint = arm_.options().joints[i];
      const double qi = (*solved)[i];
      if (qi < joint.min_position + limit_margin_ || qi > joint.max_position - limit_margin_) {
        return fail("joint '" + joint.name + "' would reach " + Fixed(qi, 3) + " rad " +
                    where.str() + ", expected within [" + Fixed(joint.min_position, 3) + ", " +
                    Fixed(joint.max_position, 3) + "] less " + Fixed(limit_margin_, 3) + " rad");
      }
      const double limit = velocity_factor_ * joint.max_velocity;
      if (s > 0 && std::abs(qi - q[i]) / dt > limit) {
        return fail("joint '" + joint.name + "' would move at " +
                    Fixed(std::abs(qi - q[i]) / dt, 2) + " rad/s " + where.str() +
                    ", expected at most " + Fixed(limit, 2) + " rad/s");
      }
    }
    q = *solved;
    if (const std::optional<std::string> lost =
            FeatureOutsideImage(q, target, options_.image_margin_px, &uv, &radius_px)) {
      return fail(*lost + " " + where.str());
    }
    for (int i = 0; i < p; ++i) {
      for (int j = i + 1; j < p; ++j) {
        const double gap = (uv.col(i) - uv.col(j)).norm() - radius_px[i] - radius_px[j];
        if (gap < options_.min_separation_px) {
          return fail("features " + std::to_string(target.labels[i]) + " and " +
                      std::to_string(target.labels[j]) + " would overlap in the image " +
                      where.str() + " (" + Fixed(gap, 1) + " px apart, expected at least " +
                      Fixed(options_.min_separation_px, 1) + ")");
        }
      }
    }
  }
  return std::nullopt;
}

ExcitationPlanReport TargetExcitation::Plan(const ConeGeometry& cone, double phase,
                                            const JointVector& q_seed,
                                            const ExcitationTarget& target, double roll_from,
                                            const std::optional<Pose>& X_BC_goal,
                                            double* roll_to) {
  // With a goal, first turn towards its roll (the short way round, else the long way) at the
  // largest amplitude that allows it; only if no amplitude does, plan without the turn, which
  // the excitation itself does not need.
  std::vector<std::vector<double>> passes;
  if (X_BC_goal) {
    const Vector3 x_goal = X_BC_goal->linear().col(0);
    const Vector3 u = cone.XReference(roll_from);
    const double turn = std::atan2(u.cross(x_goal).dot(cone.axis_B), u.dot(x_goal));
    passes.push_back({roll_from + turn, roll_from + turn - std::copysign(2.0 * M_PI, turn)});
  }
  passes.push_back({roll_from});
  ExcitationPlanReport report;
  std::string first_failure;
  std::string last_failure;
  const double floor = options_.min_scale - 1e-12;
  for (const std::vector<double>& rolls : passes) {
    Eigen::Vector2d scale(1.0, 1.0);
    while (!report.feasible) {
      std::optional<ConeFailure> failure;
      for (const double roll : rolls) {
        failure = CheckCone(cone, scale, phase, q_seed, target, roll_from, roll);
        if (!failure) {
          report.feasible = true;
          report.scale = scale;
          *roll_to = roll;
          break;
        }
        if (first_failure.empty()) first_failure = failure->reason;
      }
      if (report.feasible) break;
      last_failure = failure->reason;
      // Shrink the axis the failure lies along; the other once that one is at its floor.
      const bool along_u =
          std::abs(std::cos(failure->phase)) >= std::abs(std::sin(failure->phase));
      const int axis = along_u ? 0 : 1;
      if (scale[axis] * options_.shrink_factor >= floor) {
        scale[axis] *= options_.shrink_factor;
      } else if (scale[1 - axis] * options_.shrink_factor >= floor) {
        scale[1 - axis] *= options_.shrink_factor;
      } else {
        break;
      }
    }
    if (report.feasible) break;
  }
  std::ostringstream msg;
  const Eigen::Vector2d full = options_.parallax * kDegreesPerRadian;
  if (report.feasible) {
    msg << "cone around the target centre [" << Fixed(cone.centre_B.x(), 3) << ", "
        << Fixed(cone.centre_B.y(), 3) << ", " << Fixed(cone.centre_B.z(), 3) << "] m at depth "
        << Fixed(cone.depth, 3) << " m, parallax " << Fixed(report.scale.x() * full.x(), 1)
        << " x " << Fixed(report.scale.y() * full.y(), 1) << " deg, period "
        << Fixed(options_.period, 1) << " s";
    if (X_BC_goal && std::abs(*roll_to - roll_from) > 1e-3) {
      msg << ", turning the view " << Fixed((*roll_to - roll_from) * kDegreesPerRadian, 0)
          << " deg about the line of sight towards the goal's";
    } else if (X_BC_goal && passes.size() > 1 && *roll_to == roll_from &&
               std::abs(passes.front().front() - roll_from) > 1e-3) {
      msg << ", not turning towards the goal's roll (neither way round is feasible)";
    }
    if (report.scale.minCoeff() < 1.0) {
      msg << " (shrunk from " << Fixed(full.x(), 1) << " x " << Fixed(full.y(), 1)
          << " deg: " << first_failure << ")";
    }
  } else {
    msg << "no feasible excitation around the target at depth " << Fixed(cone.depth, 3)
        << " m down to " << Fixed(100.0 * options_.min_scale, 0) << " % of the parallax "
        << Fixed(full.x(), 1) << " x " << Fixed(full.y(), 1) << " deg: " << last_failure;
  }
  report.message = msg.str();
  return report;
}

ExcitationPlanReport TargetExcitation::Start(const JointVector& q_start,
                                             const ExcitationTarget& target,
                                             const std::optional<Pose>& X_BC_goal) {
  target.Validate();
  const Pose X_BC = arm_.ForwardKinematics(q_start) * X_EC_;
  ConeGeometry cone;
  cone.centre_B = CentreOf(target);
  // The axis is the camera's own optical axis, moved to pass through the target centre: the
  // cone starts from the view that centres the target at the depth the camera sees it at, a
  // translation any arm can make (the target may start anywhere in the image).
  cone.axis_B = -X_BC.linear().col(2);
  cone.depth = (X_BC.inverse(Eigen::Isometry) * cone.centre_B).z();
  cone.depth_amplitude = options_.depth_amplitude;
  cone.aim_amplitude = options_.aim_amplitude;
  cone.roll_amplitude = options_.roll_amplitude;
  ExcitationPlanReport report;
  if (!(cone.depth > 1e-3)) {
    report.message = "no excitation: the estimated target centre is not in front of the camera";
    return report;
  }
  cone.across_u_B = X_BC.linear().col(0);
  cone.across_v_B = cone.axis_B.cross(cone.across_u_B);
  const Vector3 p_BC_centred = cone.CameraPosition(0.0, Eigen::Vector2d::Zero(),
                                                   Eigen::Vector2d::Zero());
  const std::optional<JointVector> q_first =
      SolveView(p_BC_centred, cone.centre_B, cone.across_u_B, cone.depth, q_start);
  if (!q_first) {
    report.message = "no excitation: the arm cannot move the camera over the estimated target";
    return report;
  }
  // The blend onto the cone, q_start + w (q_first - q_start), must keep the target in the
  // image (not yet by the margin: the start view may be closer to the edge than that).
  for (int k = 1; k <= kBlendSamples; ++k) {
    const double w = static_cast<double>(k) / kBlendSamples;
    const JointVector q = q_start + w * (*q_first - q_start);
    if (const std::optional<std::string> lost = FeatureOutsideImage(q, target, 0.0)) {
      report.message = "no excitation: moving over the estimated target, " + *lost;
      return report;
    }
  }
  double roll_to = 0.0;
  report = Plan(cone, 0.0, *q_first, target, 0.0, X_BC_goal, &roll_to);
  if (!report.feasible) return report;
  started_ = true;
  roll_ = 0.0;
  planned_roll_ = roll_to;
  cone_ = cone;
  target_centre_B_ = cone.centre_B;
  q_start_ = q_start;
  q_path_ = *q_first;
  time_ = 0.0;
  phase_ = 0.0;
  scale_.setZero();
  planned_scale_ = report.scale;
  // The blend from q_start onto the cone, q_start + w (q_path - q_start) with
  // w = (1 - cos(pi t / T)) / 2, peaks at pi / 2 times the mean speed: no slower than the
  // limits allow.
  ramp_duration_ = options_.ramp_time;
  for (int i = 0; i < arm_.num_joints(); ++i) {
    const double limit = velocity_factor_ * arm_.options().joints[i].max_velocity;
    ramp_duration_ =
        std::max(ramp_duration_, 0.5 * M_PI * std::abs((*q_first)[i] - q_start[i]) / limit);
  }
  return report;
}

ExcitationPlanReport TargetExcitation::Replan(const ExcitationTarget& target,
                                              const std::optional<Pose>& X_BC_goal) {
  if (!started_) throw std::logic_error("target excitation: Replan before a feasible Start");
  target.Validate();
  ConeGeometry cone = cone_;
  cone.centre_B = CentreOf(target);
  double roll_to = roll_;
  const ExcitationPlanReport report =
      Plan(cone, phase_, q_path_, target, roll_, X_BC_goal, &roll_to);
  if (report.feasible) {
    target_centre_B_ = cone.centre_B;
    planned_scale_ = report.scale;
    planned_roll_ = roll_to;
  }
  return report;
}

JointVector TargetExcitation::Step(double dt) {
  if (!started_) throw std::logic_error("target excitation: Step before a feasible Start");
  Require(std::isfinite(dt) && dt >= 0.0, "step", "a time >= 0 s", dt);
  time_ += dt;
  phase_ = std::fmod(phase_ + 2.0 * M_PI * dt / options_.period, 2.0 * M_PI);
  for (int axis = 0; axis < 2; ++axis) {
    scale_[axis] = MoveTowards(scale_[axis], planned_scale_[axis], dt / options_.ramp_time);
  }
  cone_.centre_B = MoveTowards(cone_.centre_B, target_centre_B_, options_.centre_speed * dt);
  roll_ = MoveTowards(roll_, planned_roll_, RollRate() * dt);
  const Vector3 p_BC = cone_.CameraPosition(phase_, scale_, 0.5 * options_.parallax);
  const std::optional<JointVector> q =
      SolveView(p_BC, cone_.AimPoint(phase_, scale_),
                cone_.XReference(roll_ + cone_.RollWobble(phase_, scale_)), cone_.depth, q_path_);
  if (!q) {
    std::ostringstream msg;
    msg << "the arm cannot follow the excitation: no look-at solution for the camera at ["
        << p_BC.transpose() << "] m";
    throw std::runtime_error(msg.str());
  }
  q_path_ = *q;
  if (time_ >= ramp_duration_) return q_path_;
  const double w = 0.5 * (1.0 - std::cos(M_PI * time_ / ramp_duration_));
  return q_start_ + w * (q_path_ - q_start_);
}

}  // namespace pbvs
