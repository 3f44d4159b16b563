#pragma once
// The hand-eye observability study (docs/decoupled_ekf.md, "Hand-eye observability"): which
// camera motions about a static target let its images fix the camera's pose on the flange
// X_EC together with the model and the target pose, and how well (analysis/hand_eye_bound.h).
//
// The motions are camera paths aimed at the target: the camera centre at `distance` from an
// aim point c, in a direction d(t) off the line of sight a (from the target towards the
// camera), its optical axis through the aim point, its x axis as close to e_u (across a) as
// that allows, turned by the roll about a:
//   cone:   d(t) turns round a at cone_half_angle, once per cone_period;
//   swing:  d(t) swings about e_v = a x e_u by cone_half_angle sin(2 pi t / cone_period), a
//           single-axis rotation of the camera about e_v through c;
// and, added to either, a depth change (distance + depth_amplitude sin(2 pi t / depth_period)),
// an aim-point wobble (c moves on a circle of aim_amplitude across a, once per aim_period) and
// a roll (roll_amplitude sin(2 pi t / roll_period)). The flange follows as X_BE = X_BC X_EC^-1:
// the study is about the geometry of the views, not about an arm that could make them.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/hand_eye_bound.h"
#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

struct HandEyeExcitationOptions {
  double rate_hz = 30.0;                          // Hz, frames per second, > 0
  double distance = 0.25;                         // m, camera centre to the aim point, > 0
  double cone_half_angle = 18.0 * M_PI / 180.0;   // rad, in (0, pi/2)
  double cone_period = 4.0;                       // s, > 0
  bool single_axis = false;                       // a swing instead of the cone
  double depth_amplitude = 0.0;                   // m, in [0, distance)
  double depth_period = 1.5;                      // s, > 0
  double aim_amplitude = 0.0;                     // m, >= 0
  double aim_period = 2.5;                        // s, > 0
  double roll_amplitude = 0.0;                    // rad, in [0, pi)
  double roll_period = 2.0;                       // s, > 0
  // Throws std::invalid_argument "hand-eye excitation options: FIELD: expected X, received Y".
  void Validate() const;
  // "cone 18 deg, 4 s; depth +-40 mm, 3 s; ..." for tables.
  std::string Describe() const;
};

// The camera poses X_BC of `frames` frames at t = k / rate_hz about the aim point centre_B,
// the line of sight axis_B (unit after normalising; from the target towards the camera).
// Throws std::invalid_argument for invalid options, frames < 0 or a zero axis.
std::vector<Pose> ExcitationCameraPoses(const HandEyeExcitationOptions& options,
                                        const Vector3& centre_B, const Vector3& axis_B,
                                        int frames);

// X_BE = X_BC X_EC^-1 for each camera pose.
std::vector<Pose> FlangePoses(const std::vector<Pose>& X_BC, const Pose& X_EC);

// The study's rich excitation: the cone (18 deg, 4 s, at 0.25 m, the controller's period) with a
// depth change of +-4 cm (1.5 s), an aim-point wobble of +-2 cm (2.5 s) and a roll of +-20 deg
// (2 s). Each ingredient completes a cycle within the study's shortest window (2.6 s), and the
// periods are incommensurate, so later cycles keep meeting new combinations: with commensurate
// periods the views repeat and the axial translation's std only falls as 1/sqrt(frames).
HandEyeExcitationOptions RichHandEyeExcitation();
// The study's target on the table: turned 0.4 rad about z_B, its origin at (0.35, 0.05, 0) m.
Pose StudyTargetPose();

struct HandEyeObservabilityOptions {
  double pixel_std = 0.5;              // px, > 0
  std::vector<int> frames = {78, 300};  // durations studied, frames at rate_hz, each >= 1
  // The rich excitation; the cone and the swing keep its rate, distance and cone and drop its
  // depth change, wobble (and, for the swing, the roll).
  HandEyeExcitationOptions excitation = RichHandEyeExcitation();
  Pose X_BO = StudyTargetPose();
  Vector3 line_of_sight_B = Vector3::UnitZ();  // the camera above the target
  // Case (d): the length between the layout's origin and axis features known to this std.
  double known_length_std = 1e-4;  // m, > 0
  double rank_tolerance = kDefaultRankTolerance;
  // Throws std::invalid_argument "hand-eye observability options: FIELD: expected X, received Y".
  void Validate() const;
};

struct HandEyeObservabilityRow {
  std::string label;       // "(a) cone", ...
  std::string excitation;  // HandEyeExcitationOptions::Describe() and any known length
  int frames = 0;
  double duration_s = 0.0;
  HandEyeBound bound;
};

// For each duration: (a) the cone with the rich excitation's roll, (b) the swing, (c) the
// rich excitation, (d) the cone of (a) with one known length. Aimed at the centroid of the
// target's points.
std::vector<HandEyeObservabilityRow> RunHandEyeObservabilityStudy(const PinholeCamera& camera,
                                                          const TargetLayout& layout,
                                                          const Eigen::Matrix3Xd& points_O,
                                                          const Pose& X_EC,
                                                          const HandEyeObservabilityOptions& options);

// The rows as a Markdown table (mm and deg), then each rank-deficient row's null directions.
std::string FormatHandEyeObservability(const std::vector<HandEyeObservabilityRow>& rows);

}  // namespace pbvs
