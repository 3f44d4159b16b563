#include "calibration/hand_eye.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/vision/vpHandEyeCalibration.h>

#include "geometry/roll_pitch_yaw.h"
#include "geometry/visp_adapter.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace pbvs {
namespace {

double AngleOf(const Matrix3& R) { return Eigen::AngleAxisd(R).angle(); }

// Redirects std::cout, and stdout underneath it, while alive: vpHandEyeCalibration prints
// its intermediate results ("Rotation and translation after VVS") with printf as well.
class Silence {
 public:
  Silence() : saved_(std::cout.rdbuf(sink_.rdbuf())) {
    std::fflush(stdout);
    saved_fd_ = dup(STDOUT_FILENO);
    const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_fd_ >= 0 && null >= 0) dup2(null, STDOUT_FILENO);
    if (null >= 0) close(null);
  }
  ~Silence() {
    std::fflush(stdout);
    if (saved_fd_ >= 0) {
      dup2(saved_fd_, STDOUT_FILENO);
      close(saved_fd_);
    }
    std::cout.rdbuf(saved_);
  }
  Silence(const Silence&) = delete;
  Silence& operator=(const Silence&) = delete;

 private:
  std::ostringstream sink_;
  std::streambuf* saved_;
  int saved_fd_ = -1;
};

}  // namespace

void HandEyeOptions::Validate() const {
  if (min_samples < 3) {
    throw std::invalid_argument("hand-eye options: min_samples: expected >= 3, received " +
                                std::to_string(min_samples));
  }
  if (!(min_axis_spread_deg >= 0.0 && min_axis_spread_deg < 90.0)) {
    throw std::invalid_argument("hand-eye options: min_axis_spread_deg: expected [0, 90) deg, received " +
                                std::to_string(min_axis_spread_deg));
  }
  if (!(min_rotation_deg > 0.0 && min_rotation_deg < 90.0)) {
    throw std::invalid_argument("hand-eye options: min_rotation_deg: expected (0, 90) deg, received " +
                                std::to_string(min_rotation_deg));
  }
}

HandEyeResult CalibrateHandEye(const std::vector<HandEyeSample>& samples,
                               const HandEyeOptions& options) {
  options.Validate();
  const int n = static_cast<int>(samples.size());
  if (n < options.min_samples) {
    throw CalibrationRefused("expected at least " + std::to_string(options.min_samples) +
                             " samples at rest with the board found, received " +
                             std::to_string(n));
  }
  // The relative motions' rotation axes (flange from sample i to j, every pair): their
  // scatter's smallest eigenvalues say whether they span 3-D space.
  HandEyeResult result;
  Matrix3 scatter = Matrix3::Zero();
  const double min_rotation = options.min_rotation_deg * M_PI / 180.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Matrix3 R = samples[i].X_BE.linear().transpose() * samples[j].X_BE.linear();
      const Eigen::AngleAxisd motion(R);
      if (motion.angle() < min_rotation) continue;
      scatter += motion.axis() * motion.axis().transpose();
      ++result.rotations_used;
    }
  }
  if (result.rotations_used < 2) {
    throw CalibrationRefused("expected flange rotations of at least " +
                             std::to_string(options.min_rotation_deg) +
                             " deg between samples, received " +
                             std::to_string(result.rotations_used) +
                             " such pairs: turn the wrist between the poses");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3> axes(scatter / result.rotations_used);
  // Unit axes: the scatter's eigenvalues sum to 1, and the axes' RMS angle from their best
  // line is asin(sqrt(e_min + e_mid)): 0 when all are parallel (the translation along them
  // is then undetermined), 45 deg for two perpendicular axes (enough: Tsai-Lenz needs two
  // non-parallel ones), 55 deg for axes in every direction.
  const Eigen::Vector3d e = axes.eigenvalues().cwiseMax(0.0);
  result.axis_spread_deg = std::asin(std::min(1.0, std::sqrt(e[0] + e[1]))) * 180.0 / M_PI;
  if (result.axis_spread_deg < options.min_axis_spread_deg) {
    std::ostringstream msg;
    msg << std::setprecision(3) << "the flange's rotation axes are nearly parallel (spread "
        << result.axis_spread_deg << " deg, expected at least " << options.min_axis_spread_deg
        << " deg): the translation of X_EC along them is undetermined; rotate about other axes "
           "(tilt as well as roll)";
    throw CalibrationRefused(msg.str());
  }
  std::vector<vpHomogeneousMatrix> cMo(static_cast<size_t>(n)), rMe(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    ToVisp(samples[i].X_CO, &cMo[static_cast<size_t>(i)]);
    ToVisp(samples[i].X_BE, &rMe[static_cast<size_t>(i)]);
  }
  vpHomogeneousMatrix eMc;
  int status = 0;
  {
    const Silence quiet;
    status = vpHandEyeCalibration::calibrate(cMo, rMe, eMc);
  }
  if (status != 0) throw std::runtime_error("vpHandEyeCalibration::calibrate failed (status " + std::to_string(status) + ")");
  result.X_EC = FromVisp(eMc);
  // Residuals: the board in B per sample against their mean (rotation mean by the chordal
  // average, projected back onto SO(3)).
  std::vector<Pose> X_BO;
  Vector3 mean_t = Vector3::Zero();
  Matrix3 mean_R = Matrix3::Zero();
  for (const HandEyeSample& s : samples) {
    X_BO.push_back(s.X_BE * result.X_EC * s.X_CO);
    mean_t += X_BO.back().translation() / n;
    mean_R += X_BO.back().linear() / n;
  }
  const Eigen::JacobiSVD<Matrix3> svd(mean_R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) R = -R;
  double sq_t = 0.0, sq_a = 0.0;
  for (const Pose& X : X_BO) {
    const double dt = (X.translation() - mean_t).norm();
    const double da = AngleOf(R.transpose() * X.linear());
    result.position_residuals.push_back(dt);
    result.angle_residuals.push_back(da);
    sq_t += dt * dt;
    sq_a += da * da;
  }
  result.position_rms = std::sqrt(sq_t / n);
  result.angle_rms = std::sqrt(sq_a / n);
  return result;
}

std::string HandEyeReport(const HandEyeResult& r, const std::vector<HandEyeSample>& samples) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  const Vector3 rpy = RpyFromRotation(r.X_EC.linear()) * 180.0 / M_PI;
  out << "X_EC: translation [" << r.X_EC.translation().x() << ", " << r.X_EC.translation().y()
      << ", " << r.X_EC.translation().z() << "] m, rpy_deg [" << rpy.x() << ", " << rpy.y()
      << ", " << rpy.z() << "]\n"
      << "samples: " << samples.size() << "; relative rotations used " << r.rotations_used
      << ", their axes' spread " << std::setprecision(1) << r.axis_spread_deg << " deg\n"
      << std::setprecision(3) << "the board in B over the samples: position RMS "
      << 1e3 * r.position_rms << " mm, rotation RMS " << r.angle_rms * 180.0 / M_PI << " deg\n"
      << "| sample | position residual (mm) | rotation residual (deg) |\n|---|---|---|\n";
  for (size_t i = 0; i < samples.size() && i < r.position_residuals.size(); ++i) {
    out << "| " << samples[i].name << " | " << 1e3 * r.position_residuals[i] << " | "
        << r.angle_residuals[i] * 180.0 / M_PI << " |\n";
  }
  return out.str();
}

std::string ReplaceCameraYamlXec(const std::string& yaml, const Pose& X_EC, const std::string& note) {
  std::istringstream in(yaml);
  std::ostringstream out;
  std::string line;
  bool replaced = false, skipping = false;
  out << std::setprecision(9);
  const Vector3 t = X_EC.translation();
  const Vector3 rpy = RpyFromRotation(X_EC.linear()) * 180.0 / M_PI;
  while (std::getline(in, line)) {
    if (skipping) {
      if (!line.empty() && (line[0] == ' ' || line[0] == '\t')) continue;
      skipping = false;
    }
    if (!replaced && line.rfind("X_EC:", 0) == 0) {
      out << "X_EC:  # " << note << "\n"
          << "  translation: [" << t.x() << ", " << t.y() << ", " << t.z() << "]  # m\n"
          << "  rpy_deg: [" << rpy.x() << ", " << rpy.y() << ", " << rpy.z() << "]\n";
      replaced = true;
      // A block mapping's entries follow indented; an inline one is on this line alone.
      skipping = line.find('{') == std::string::npos;
      continue;
    }
    out << line << "\n";
  }
  if (!replaced) {
    throw std::invalid_argument("camera.yaml: expected a top-level X_EC entry to replace, found none");
  }
  return out.str();
}

void WriteVispEmc(const Pose& X_EC, const std::string& path) {
  vpHomogeneousMatrix eMc;
  ToVisp(X_EC, &eMc);
  const vpPoseVector ePc(eMc);
  if (!vpPoseVector::saveYAML(path, ePc, "# eMc (pbvs_calibrate_hand_eye): tx ty tz (m) tux tuy tuz (rad)")) {
    throw std::runtime_error("cannot write the ViSP eMc file '" + path + "'");
  }
}

}  // namespace pbvs
