#include "experiment/scene_distribution.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "camera/pinhole_camera.h"
#include "config/option_checks.h"
#include "robot/inverse_kinematics.h"
#include "robot/serial_arm.h"

namespace pbvs {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kMaxDraws = 50;
// A motion is shrunk by this factor per failed try, down to kMinScale of the drawn parallax:
// below that the scene is drawn again (a quarter of 10 deg is too little parallax to call
// the scene excited).
constexpr double kShrink = 0.8;
constexpr double kMinScale = 0.25;
// The look-at IK stops at this (m at the camera, rad of the line of sight).
constexpr double kIkTolerance = 1e-9;

void Require(bool ok, const char* field, const std::string& expected, double received) {
  RequireOption(ok, std::string("scene_distribution ") + field, expected, received);
}

double Uniform(std::mt19937_64* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

// Any unit vector perpendicular to d (unit).
Vector3 Perpendicular(const Vector3& d) {
  const Vector3 helper = std::abs(d.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  return d.cross(helper).normalized();
}

struct DrawnTarget {
  TargetConfig config;
  Eigen::Matrix3Xd points_T;  // in the table frame T (z up, xy on the table)
  Pose X_TO = Pose::Identity();
  double extent = 0.0;
};

// Features spread over a square of the table with heights, three of them chosen at random
// as origin, axis and plane feature; O is the frame they define (paper Fig. 2), tilted
// against the table whenever their heights differ.
bool DrawTarget(const SceneDistributionOptions& o, std::mt19937_64* rng, DrawnTarget* out,
                std::string* why) {
  const int p = std::uniform_int_distribution<int>(o.min_features, o.max_features)(*rng);
  const double e = Uniform(rng, o.min_extent, o.max_extent);
  const double h = Uniform(rng, 0.0, o.max_height);
  // Apart by half the spacing a square grid of p points over the extent would give.
  const double separation = 0.5 * e / std::ceil(std::sqrt(static_cast<double>(p)));
  Eigen::Matrix3Xd points(3, p);
  int placed = 0;
  for (int tries = 0; placed < p && tries < 1000; ++tries) {
    const Vector3 candidate(Uniform(rng, -0.5 * e, 0.5 * e), Uniform(rng, -0.5 * e, 0.5 * e),
                            Uniform(rng, 0.0, h));
    bool apart = true;
    for (int j = 0; j < placed && apart; ++j) {
      apart = (points.col(j).head<2>() - candidate.head<2>()).norm() >= separation;
    }
    if (apart) points.col(placed++) = candidate;
  }
  if (placed < p) {
    *why = "could not place " + std::to_string(p) + " features apart over " +
           std::to_string(e) + " m";
    return false;
  }
  const Vector3 centroid = points.rowwise().mean();
  const Eigen::Matrix3Xd centred = points.colwise() - centroid;
  const double relief = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues()(2) /
                        std::sqrt(static_cast<double>(p));
  if (relief < o.min_relief) {
    *why = "features nearly coplanar (relief " + std::to_string(relief) + " m)";
    return false;
  }
  // The frame features: the axis feature well away from the origin, the plane feature well
  // off their line, so that the frame is well defined.
  std::vector<int> order(p);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), *rng);
  int origin = -1, axis = -1, plane = -1;
  for (int a : order) {
    for (int b : order) {
      if (b == a || (points.col(b) - points.col(a)).norm() < e / 3.0) continue;
      const Vector3 x = (points.col(b) - points.col(a)).normalized();
      for (int c : order) {
        if (c == a || c == b) continue;
        const Vector3 v = points.col(c) - points.col(a);
        if ((v - v.dot(x) * x).norm() >= e / 5.0) {
          origin = a, axis = b, plane = c;
          break;
        }
      }
      if (origin >= 0) break;
    }
    if (origin >= 0) break;
  }
  if (origin < 0) {
    *why = "no three features span a well-defined frame";
    return false;
  }
  const Vector3 x = (points.col(axis) - points.col(origin)).normalized();
  const Vector3 z = x.cross(points.col(plane) - points.col(origin)).normalized();
  Matrix3 R_TO;
  R_TO << x, z.cross(x), z;
  out->X_TO = MakePose(R_TO, points.col(origin));
  out->points_T = points;
  out->extent = e;
  // Labels 1..p in a random order of the features, so the frame features carry any labels.
  std::vector<int> labels(p);
  std::iota(labels.begin(), labels.end(), 1);
  std::shuffle(labels.begin(), labels.end(), *rng);
  TargetConfig& target = out->config;
  target.labels = labels;
  target.points_O = out->X_TO.inverse() * points;
  target.dot_diameters.assign(p, 0.008);
  target.origin_label = labels[origin];
  target.axis_label = labels[axis];
  target.plane_label = labels[plane];
  return true;
}

CameraConfig DrawCamera(const CameraConfig& base, const SceneDistributionOptions& o,
                        std::mt19937_64* rng, double* fov_deg) {
  static const int kSizes[][2] = {{640, 480}, {800, 600}, {1024, 768}, {1280, 960}};
  const auto& size = kSizes[std::uniform_int_distribution<int>(0, 3)(*rng)];
  CameraConfig camera = base;
  CameraIntrinsics& k = camera.intrinsics;
  k.width = size[0];
  k.height = size[1];
  *fov_deg = Uniform(rng, o.min_fov_deg, o.max_fov_deg);
  k.px = 0.5 * k.width / std::tan(0.5 * *fov_deg * kDeg);
  k.py = k.px * Uniform(rng, 0.99, 1.01);
  k.u0 = 0.5 * k.width + Uniform(rng, -1.0, 1.0) * o.max_principal_offset * k.width;
  k.v0 = 0.5 * k.height + Uniform(rng, -1.0, 1.0) * o.max_principal_offset * k.height;
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vector3 axis = Vector3(normal(*rng), normal(*rng), normal(*rng)).normalized();
  const double tilt = Uniform(rng, 0.0, o.max_camera_tilt_deg * kDeg);
  const double roll = Uniform(rng, -M_PI, M_PI);
  const Vector3 tilt_axis = (axis - axis.z() * Vector3::UnitZ()).normalized();
  const Matrix3 R = Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix() *
                    Eigen::AngleAxisd(roll, Vector3::UnitZ()).toRotationMatrix();
  const Vector3 offset(Uniform(rng, -1.0, 1.0), Uniform(rng, -1.0, 1.0), Uniform(rng, -1.0, 1.0));
  camera.X_EC = MakePose(base.X_EC.linear() * R,
                         base.X_EC.translation() + o.max_camera_offset * offset);
  return camera;
}

// The camera's place at time t of a look-at motion: its centre and the point it looks at.
struct LookAt {
  Vector3 p_BC;
  Vector3 target_B;
};

struct Geometry {
  Vector3 centroid_B;  // the target's
  Vector3 d;           // unit line of sight at the centre of the motion (camera to target)
  Vector3 u, v;        // unit, perpendicular to d and to each other
  double depth = 0.0;
};

// Frames of the drawn motion at `scale` of its parallax, or false with the reason.
class MotionPlanner {
 public:
  MotionPlanner(const Scenario& scene, const Geometry& g, SceneMotionFamily family,
                double parallax, double period, double ellipticity, double ellipse_yaw,
                double margin_px, std::mt19937_64* rng)
      : margin_px_(margin_px),
        scene_(scene),
        arm_(scene.robot.arm),
        camera_(scene.camera.intrinsics),
        g_(g),
        family_(family),
        parallax_(parallax),
        period_(period),
        ellipticity_(ellipticity),
        ellipse_yaw_(ellipse_yaw) {
    for (int k = 0; k < 3; ++k) {
      sine_frequency_[k] = Uniform(rng, 0.5, 2.0) / period;
      sine_phase_[k] = Uniform(rng, -M_PI, M_PI);
      sine_weights_[k].resize(arm_.num_joints());
      for (int j = 0; j < arm_.num_joints(); ++j) sine_weights_[k][j] = Uniform(rng, -1.0, 1.0);
    }
  }

  // The central view's joints; false if the arm cannot look at the target from there.
  bool Centre(std::string* why) {
    const IkResult ik = Solve({g_.centroid_B - g_.depth * g_.d, g_.centroid_B},
                              scene_.robot.home_position);
    q_centre_ = ik.q;
    if (!arm_.WithinLimits(ik.q)) {
      *why = "the central view is outside the joint limits";
      return false;
    }
    if (!InView(ik.q, why)) {
      *why = "the central view: " + *why;
      return false;
    }
    return true;
  }

  // Joint angles at t (true motion) for the IK families from the frames solved last, for
  // the joint sines exactly.
  JointVector At(double t, double scale) const {
    JointVector q = q_centre_;
    const double amplitude = scale * parallax_ / 2.0;  // rad of each joint at unit weight
    for (int k = 0; k < 3; ++k) {
      q += amplitude / 3.0 * std::sin(2.0 * M_PI * sine_frequency_[k] * t + sine_phase_[k]) *
           sine_weights_[k];
    }
    return q;
  }

  bool Plan(double scale, std::vector<JointVector>* frames, std::string* why) const {
    const int n = static_cast<int>(std::floor(scene_.duration * scene_.camera_rate)) + 1;
    frames->clear();
    JointVector seed = q_centre_;
    // A periodic motion with its speed at the joint's max_velocity and harmonics up to the
    // second of its period accelerates at most 2 * 2 pi / period * max_velocity; beyond that
    // the compromise is swinging the wrist, not moving along the family's path.
    const double harmonics = 2.0;
    for (int i = 0; i < n; ++i) {
      const double t = i / scene_.camera_rate;
      JointVector q;
      if (family_ == SceneMotionFamily::kJointSines) {
        q = At(t, scale);
      } else {
        // A 5-joint arm cannot look at a point from everywhere (robot/inverse_kinematics.h):
        // its least-squares compromise, continued from the previous frame, is the motion.
        // The true camera pose is its forward kinematics, so the study stays exact.
        q = Solve(View(t, scale), seed).q;
      }
      if (!arm_.WithinLimits(q)) {
        *why = "a joint leaves its limits at t = " + std::to_string(t) + " s";
        return false;
      }
      // Where the look-at compromise swings the wrist round, the motion is not one the arm
      // can make: each joint within its max_velocity between frames.
      for (int j = 0; i > 0 && j < q.size(); ++j) {
        const double speed = std::abs(q[j] - seed[j]) * scene_.camera_rate;
        if (speed > arm_.options().joints[static_cast<size_t>(j)].max_velocity) {
          *why = "joint " + std::to_string(j + 1) + " would move at " + std::to_string(speed) +
                 " rad/s at t = " + std::to_string(t) + " s, above its max_velocity";
          return false;
        }
      }
      if (!InView(q, why)) {
        *why += " at t = " + std::to_string(t) + " s";
        return false;
      }
      if (frames->size() >= 2) {
        const JointVector acceleration =
            (q - 2.0 * seed + (*frames)[frames->size() - 2]) * scene_.camera_rate * scene_.camera_rate;
        for (int j = 0; j < q.size(); ++j) {
          const double limit = harmonics * 2.0 * M_PI / period_ *
                               arm_.options().joints[static_cast<size_t>(j)].max_velocity;
          if (std::abs(acceleration[j]) > limit) {
            *why = "joint " + std::to_string(j + 1) + " would accelerate at " +
                   std::to_string(std::abs(acceleration[j])) + " rad/s^2 at t = " +
                   std::to_string(t) + " s, above " + std::to_string(limit);
            return false;
          }
        }
      }
      frames->push_back(q);
      seed = q;
    }
    return true;
  }

  // Joint sines: the scale at which the camera's line of sight swings by the parallax
  // (measured over one slowest period at unit scale, so that the three families excite
  // alike).
  double SineScaleForParallax() const {
    const double slowest = 1.0 / *std::min_element(sine_frequency_, sine_frequency_ + 3);
    const Pose X_BC0 = arm_.ForwardKinematics(q_centre_) * scene_.camera.X_EC;
    double widest = 0.0;
    for (int i = 0; i <= 64; ++i) {
      const Pose X_BC = arm_.ForwardKinematics(At(slowest * i / 64.0, 1.0)) * scene_.camera.X_EC;
      // The angle at the target between this view and the central one, doubled: opposite
      // swings of the same size give that parallax.
      const Vector3 a = (X_BC.translation() - g_.centroid_B).normalized();
      const Vector3 b = (X_BC0.translation() - g_.centroid_B).normalized();
      widest = std::max(widest, 2.0 * std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
    }
    return widest > 0.0 ? parallax_ / widest : 1.0;
  }

 private:
  IkResult Solve(const LookAt& view, const JointVector& seed) const {
    IkOptions options;
    options.position_tolerance = options.rotation_tolerance = kIkTolerance;
    options.max_iterations = 1000;
    return SolveLookAtInverseKinematics(arm_, scene_.camera.X_EC, view.p_BC, view.target_B, seed,
                                        options);
  }

  LookAt View(double t, double scale) const {
    const double phase = 2.0 * M_PI * t / period_;
    // Half the parallax on each side of the centre, along u and (ellipticity) v.
    const double a = std::tan(0.5 * scale * parallax_) * g_.depth;
    const Vector3 centre = g_.centroid_B - g_.depth * g_.d;
    if (family_ == SceneMotionFamily::kEllipse) {
      // In the horizontal plane through the centre, the line of sight kept.
      const Vector3 e1(std::cos(ellipse_yaw_), std::sin(ellipse_yaw_), 0.0);
      const Vector3 e2(-e1.y(), e1.x(), 0.0);
      const Vector3 p = centre + a * std::cos(phase) * e1 + ellipticity_ * a * std::sin(phase) * e2;
      return {p, p + g_.depth * g_.d};
    }
    // Cone: on the sphere of the depth about the target, looking at it.
    const double au = 0.5 * scale * parallax_, av = ellipticity_ * au;
    const Vector3 dir = (g_.d + std::tan(au * std::cos(phase)) * g_.u +
                         std::tan(av * std::sin(phase)) * g_.v).normalized();
    return {g_.centroid_B - g_.depth * dir, g_.centroid_B};
  }

  bool InView(const JointVector& q, std::string* why) const {
    const Pose X_CB = (arm_.ForwardKinematics(q) * scene_.camera.X_EC).inverse();
    const Eigen::Matrix3Xd points_B = scene_.X_BO * scene_.target.points_O;
    const double margin = margin_px_;
    for (int j = 0; j < points_B.cols(); ++j) {
      const Vector3 p_C = X_CB * points_B.col(j);
      if (p_C.z() < 0.05) {
        *why = "a feature comes within 5 cm of the camera";
        return false;
      }
      const Vector2 uv = camera_.Project(p_C);
      const CameraIntrinsics& k = camera_.intrinsics();
      if (uv.x() < margin || uv.y() < margin || uv.x() > k.width - 1 - margin ||
          uv.y() > k.height - 1 - margin) {
        *why = "a feature leaves the image";
        return false;
      }
    }
    return true;
  }

  double margin_px_;  // every feature this far inside the image
  const Scenario& scene_;
  SerialArm arm_;
  PinholeCamera camera_;
  Geometry g_;
  SceneMotionFamily family_;
  double parallax_, period_, ellipticity_, ellipse_yaw_;
  double sine_frequency_[3] = {}, sine_phase_[3] = {};
  Eigen::VectorXd sine_weights_[3];
  JointVector q_centre_;
};

// The true joints at any time between frames: the frames' Catmull-Rom spline (the IK
// families; exact at the frames). Needs two frames or more.
JointVector Spline(const std::vector<JointVector>& frames, double rate, double t) {
  // Before the first and after the last frame (a ROBOT_STATUS sample just outside the run):
  // on at the end segments' velocity.
  const double last = static_cast<double>(frames.size() - 1);
  if (t * rate < 0.0) return frames[0] + t * rate * (frames[1] - frames[0]);
  if (t * rate > last) {
    return frames.back() + (t * rate - last) * (frames.back() - frames[frames.size() - 2]);
  }
  const double s = t * rate;
  const int i = std::min(static_cast<int>(s), static_cast<int>(frames.size()) - 2);
  const double u = s - i;
  const JointVector& p1 = frames[i];
  const JointVector& p2 = frames[i + 1];
  const JointVector& p0 = i > 0 ? frames[i - 1] : p1;
  const JointVector& p3 = i + 2 < static_cast<int>(frames.size()) ? frames[i + 2] : p2;
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u * u * u);
}

JointVector Quantise(const JointVector& q, double step) {
  if (step <= 0.0) return q;
  JointVector out = q;
  for (int i = 0; i < q.size(); ++i) out[i] = std::round(q[i] / step) * step;
  return out;
}

}  // namespace

const char* ToString(SceneMotionFamily family) {
  switch (family) {
    case SceneMotionFamily::kEllipse: return "ellipse";
    case SceneMotionFamily::kCone: return "cone";
    case SceneMotionFamily::kJointSines: return "joint_sines";
  }
  return "?";
}

void SceneDistributionOptions::Validate() const {
  Require(min_features >= 4, "min_features", "an integer >= 4", min_features);
  Require(max_features >= min_features, "max_features", "an integer >= min_features",
          max_features);
  Require(std::isfinite(min_extent) && min_extent > 0.0, "min_extent", "a length > 0 m",
          min_extent);
  Require(std::isfinite(max_extent) && max_extent >= min_extent, "max_extent",
          "a length >= min_extent", max_extent);
  Require(std::isfinite(max_height) && max_height >= 0.0, "max_height", "a length >= 0 m",
          max_height);
  Require(std::isfinite(min_relief) && min_relief >= 0.0, "min_relief", "a length >= 0 m",
          min_relief);
  Require(min_fov_deg > 0.0 && min_fov_deg < 170.0, "min_fov_deg", "an angle in (0, 170) deg",
          min_fov_deg);
  Require(max_fov_deg >= min_fov_deg && max_fov_deg < 170.0, "max_fov_deg",
          "an angle in [min_fov_deg, 170) deg", max_fov_deg);
  Require(max_principal_offset >= 0.0 && max_principal_offset < 0.5, "max_principal_offset",
          "a share in [0, 0.5)", max_principal_offset);
  Require(std::isfinite(max_camera_offset) && max_camera_offset >= 0.0, "max_camera_offset",
          "a length >= 0 m", max_camera_offset);
  Require(max_camera_tilt_deg >= 0.0 && max_camera_tilt_deg < 90.0, "max_camera_tilt_deg",
          "an angle in [0, 90) deg", max_camera_tilt_deg);
  Require(min_fill > 0.0 && min_fill <= 1.0, "min_fill", "a share in (0, 1]", min_fill);
  Require(max_fill >= min_fill && max_fill <= 1.0, "max_fill", "a share in [min_fill, 1]",
          max_fill);
  Require(max_view_tilt_deg >= 0.0 && max_view_tilt_deg < 90.0, "max_view_tilt_deg",
          "an angle in [0, 90) deg", max_view_tilt_deg);
  Require(std::isfinite(max_placement_offset) && max_placement_offset >= 0.0,
          "max_placement_offset", "a length >= 0 m", max_placement_offset);
  Require(min_parallax_deg > 0.0 && min_parallax_deg < 90.0, "min_parallax_deg",
          "an angle in (0, 90) deg", min_parallax_deg);
  Require(max_parallax_deg >= min_parallax_deg && max_parallax_deg < 90.0, "max_parallax_deg",
          "an angle in [min_parallax_deg, 90) deg", max_parallax_deg);
  Require(std::isfinite(min_period) && min_period > 0.0, "min_period", "a time > 0 s",
          min_period);
  Require(std::isfinite(max_period) && max_period >= min_period, "max_period",
          "a time >= min_period", max_period);
  Require(std::isfinite(min_status_rate) && min_status_rate > 0.0, "min_status_rate",
          "a rate > 0 Hz", min_status_rate);
  Require(std::isfinite(max_status_rate) && max_status_rate >= min_status_rate,
          "max_status_rate", "a rate >= min_status_rate", max_status_rate);
  Require(min_encoder_bits >= 0 && min_encoder_bits <= 30, "min_encoder_bits",
          "an integer in [0, 30] (0: no quantisation)", min_encoder_bits);
  Require(max_encoder_bits >= min_encoder_bits && max_encoder_bits <= 30, "max_encoder_bits",
          "an integer in [min_encoder_bits, 30]", max_encoder_bits);
  Require(std::isfinite(image_margin_px) && image_margin_px >= 0.0, "image_margin_px",
          "a margin >= 0 px", image_margin_px);
  Require(!families.empty(), "families", "at least one motion family", 0);
}

std::string DrawnScene::Describe() const {
  std::ostringstream out;
  out.precision(3);
  out << "seed " << seed << ": p = " << scenario.target.labels.size() << " over " << extent * 100
      << " cm, " << ToString(family) << " motion of " << parallax_deg * motion_scale
      << " deg parallax, period " << period << " s, depth " << depth << " m, "
      << scenario.camera.intrinsics.width << "x" << scenario.camera.intrinsics.height << " at "
      << fov_deg << " deg, ROBOT_STATUS " << status_rate_hz << " Hz, encoder step "
      << scenario.encoder_resolution << " rad, pixel noise " << scenario.pixel_noise_std << " px";
  if (!shrink_reason.empty()) out << " (motion shrunk: " << shrink_reason << ")";
  return out.str();
}

DrawnScene DrawScene(const Scenario& base, const SceneDistributionOptions& options,
                     uint64_t seed) {
  options.Validate();
  std::seed_seq seeds{seed, uint64_t{0x5ce7e}};
  std::mt19937_64 rng(seeds);
  std::string why;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    DrawnScene scene;
    scene.seed = seed;
    scene.scenario = base;
    Scenario& s = scene.scenario;
    DrawnTarget target;
    if (!DrawTarget(options, &rng, &target, &why)) continue;
    s.target = target.config;
    scene.extent = target.extent;
    s.camera = DrawCamera(base.camera, options, &rng, &scene.fov_deg);
    // The table: around the base target's place, turned by any yaw.
    const Vector3 table_B =
        base.X_BO.translation() +
        Vector3(Uniform(&rng, -1.0, 1.0), Uniform(&rng, -1.0, 1.0), 0.0) * options.max_placement_offset;
    const Pose X_BT = MakePose(
        Eigen::AngleAxisd(Uniform(&rng, -M_PI, M_PI), Vector3::UnitZ()).toRotationMatrix(), table_B);
    s.X_BO = X_BT * target.X_TO;
    Geometry g;
    g.centroid_B = X_BT * Vector3(target.points_T.rowwise().mean());
    const double tilt = Uniform(&rng, 0.0, options.max_view_tilt_deg * kDeg);
    const double azimuth = Uniform(&rng, -M_PI, M_PI);
    g.d = Vector3(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                  -std::cos(tilt));
    g.u = Perpendicular(g.d);
    g.v = g.d.cross(g.u);
    // Deep enough for the target to span `fill` of the image's smaller side.
    double radius = 0.0;
    for (int j = 0; j < target.points_T.cols(); ++j) {
      radius = std::max(radius, (X_BT * Vector3(target.points_T.col(j)) - g.centroid_B).norm());
    }
    const CameraIntrinsics& k = s.camera.intrinsics;
    const double fill = Uniform(&rng, options.min_fill, options.max_fill);
    g.depth = 2.0 * radius * std::min(k.px, k.py) / (fill * std::min(k.width, k.height));
    scene.depth = g.depth;
    scene.family = options.families[std::uniform_int_distribution<size_t>(
        0, options.families.size() - 1)(rng)];
    scene.parallax_deg = Uniform(&rng, options.min_parallax_deg, options.max_parallax_deg);
    scene.period = Uniform(&rng, options.min_period, options.max_period);
    const double ellipticity = Uniform(&rng, 0.5, 1.0);
    const double ellipse_yaw = Uniform(&rng, -M_PI, M_PI);
    scene.status_rate_hz = std::exp(Uniform(&rng, std::log(options.min_status_rate),
                                            std::log(options.max_status_rate)));
    const double status_phase = Uniform(&rng, 0.0, 1.0 / scene.status_rate_hz);
    const int bits =
        std::uniform_int_distribution<int>(options.min_encoder_bits, options.max_encoder_bits)(rng);
    s.encoder_resolution = bits == 0 ? 0.0 : 2.0 * M_PI / std::pow(2.0, bits);

    MotionPlanner planner(s, g, scene.family, scene.parallax_deg * kDeg, scene.period,
                          ellipticity, ellipse_yaw, options.image_margin_px, &rng);
    if (!planner.Centre(&why)) continue;
    double scale = 1.0;
    const double unit = scene.family == SceneMotionFamily::kJointSines
                            ? planner.SineScaleForParallax()
                            : 1.0;
    bool planned = false;
    for (; scale >= kMinScale; scale *= kShrink) {
      if (planner.Plan(unit * scale, &scene.q_true, &why)) {
        planned = true;
        break;
      }
      if (scene.shrink_reason.empty()) scene.shrink_reason = why;
    }
    if (!planned) {
      why = "the motion does not fit at " + std::to_string(kMinScale) + " of its parallax: " + why;
      continue;
    }
    scene.motion_scale = scale;
    // The encoders: ROBOT_STATUS samples on its own grid, quantised, interpolated to each
    // exposure between the two samples around it.
    const double rate = s.camera_rate;
    auto true_at = [&](double t) {
      return scene.family == SceneMotionFamily::kJointSines ? planner.At(t, unit * scale)
                                                            : Spline(scene.q_true, rate, t);
    };
    scene.q_encoder.reserve(scene.q_true.size());
    for (size_t i = 0; i < scene.q_true.size(); ++i) {
      const double t = static_cast<double>(i) / rate;
      const double before =
          status_phase + std::floor((t - status_phase) * scene.status_rate_hz) / scene.status_rate_hz;
      const double after = before + 1.0 / scene.status_rate_hz;
      const JointVector q0 = Quantise(true_at(before), s.encoder_resolution);
      const JointVector q1 = Quantise(true_at(after), s.encoder_resolution);
      scene.q_encoder.push_back(q0 + (t - before) * scene.status_rate_hz * (q1 - q0));
    }
    return scene;
  }
  throw std::runtime_error("scene seed " + std::to_string(seed) + ": no feasible scene in " +
                           std::to_string(kMaxDraws) + " draws; the last: " + why);
}

}  // namespace pbvs
