#include "calibration/hand_eye.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/vision/vpHandEyeCalibration.h>

#include "geometry/roll_pitch_yaw.h"
#include "geometry/so3.h"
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

struct SolverName {
  HandEyeSolver solver;
  const char* name;
};
constexpr SolverName kSolverNames[] = {
    {HandEyeSolver::kVisp, "visp"},     {HandEyeSolver::kTsai, "tsai"},
    {HandEyeSolver::kPark, "park"},     {HandEyeSolver::kHoraud, "horaud"},
    {HandEyeSolver::kAndreff, "andreff"}, {HandEyeSolver::kDaniilidis, "daniilidis"},
    {HandEyeSolver::kShah, "shah"},     {HandEyeSolver::kLi, "li"},
};

cv::Mat CvMatrix(const Matrix3& R) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = R(r, c);
  }
  return m;
}
cv::Mat CvVector(const Vector3& t) { return (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z()); }
Pose FromCv(const cv::Mat& R, const cv::Mat& t) {
  Matrix3 R_eigen;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R_eigen(r, c) = R.at<double>(r, c);
  }
  return MakePose(R_eigen, Vector3(t.at<double>(0), t.at<double>(1), t.at<double>(2)));
}

// OpenCV's solvers, in calib3d.hpp's names: gripper2base is X_BE, target2cam X_CO, cam2gripper
// X_EC; the robot-world ones take world2cam X_CO and base2gripper X_EB and give
// gripper2cam X_CE with base2world X_OB.
Pose SolveWithOpenCv(const std::vector<HandEyeSample>& samples, HandEyeSolver solver) {
  std::vector<cv::Mat> R_BE, p_BE, R_CO, p_CO, R_EB, p_EB;
  for (const HandEyeSample& s : samples) {
    R_BE.push_back(CvMatrix(s.X_BE.linear()));
    p_BE.push_back(CvVector(s.X_BE.translation()));
    R_CO.push_back(CvMatrix(s.X_CO.linear()));
    p_CO.push_back(CvVector(s.X_CO.translation()));
    const Pose X_EB = s.X_BE.inverse();
    R_EB.push_back(CvMatrix(X_EB.linear()));
    p_EB.push_back(CvVector(X_EB.translation()));
  }
  cv::Mat R, t;
  if (solver == HandEyeSolver::kShah || solver == HandEyeSolver::kLi) {
    cv::Mat R_OB, p_OB;
    cv::calibrateRobotWorldHandEye(R_CO, p_CO, R_EB, p_EB, R_OB, p_OB, R, t,
                                   solver == HandEyeSolver::kShah ? cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH
                                                                  : cv::CALIB_ROBOT_WORLD_HAND_EYE_LI);
    return FromCv(R, t).inverse();
  }
  const cv::HandEyeCalibrationMethod method =
      solver == HandEyeSolver::kTsai      ? cv::CALIB_HAND_EYE_TSAI
      : solver == HandEyeSolver::kPark    ? cv::CALIB_HAND_EYE_PARK
      : solver == HandEyeSolver::kHoraud  ? cv::CALIB_HAND_EYE_HORAUD
      : solver == HandEyeSolver::kAndreff ? cv::CALIB_HAND_EYE_ANDREFF
                                          : cv::CALIB_HAND_EYE_DANIILIDIS;
  cv::calibrateHandEye(R_BE, p_BE, R_CO, p_CO, R, t, method);
  return FromCv(R, t);
}

// The AX = XB solution by `solver`; std::runtime_error naming the solver if it fails or
// returns something that is not a pose (OpenCV 4.6's Andreff can return NaN,
// opencv/opencv#17986).
Pose SolveAxXb(const std::vector<HandEyeSample>& samples, HandEyeSolver solver) {
  Pose X_EC = Pose::Identity();
  const std::string name = HandEyeSolverName(solver);
  if (solver == HandEyeSolver::kVisp) {
    std::vector<vpHomogeneousMatrix> cMo(samples.size()), rMe(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
      ToVisp(samples[i].X_CO, &cMo[i]);
      ToVisp(samples[i].X_BE, &rMe[i]);
    }
    vpHomogeneousMatrix eMc;
    int status = 0;
    {
      const Silence quiet;
      status = vpHandEyeCalibration::calibrate(cMo, rMe, eMc);
    }
    if (status != 0) {
      throw std::runtime_error("vpHandEyeCalibration::calibrate failed (status " + std::to_string(status) + ")");
    }
    X_EC = FromVisp(eMc);
  } else {
    try {
      X_EC = SolveWithOpenCv(samples, solver);
    } catch (const cv::Exception& e) {
      throw std::runtime_error("the " + name + " hand-eye solver (OpenCV) failed: " + e.what());
    }
  }
  if (!IsRigid(X_EC, 1e-6)) {
    throw std::runtime_error("the " + name +
                             " hand-eye solver: expected a pose, received one that is not finite "
                             "or not a rotation");
  }
  return X_EC;
}

// The refusals: too few samples, too little rotation, parallel axes (result's
// rotations_used and axis_spread_deg are set).
void CheckSamplesDetermineXec(const std::vector<HandEyeSample>& samples,
                              const HandEyeOptions& options, HandEyeResult* result) {
  const int n = static_cast<int>(samples.size());
  if (n < options.min_samples) {
    throw CalibrationRefused("expected at least " + std::to_string(options.min_samples) +
                             " samples at rest with the board found, received " +
                             std::to_string(n));
  }
  // The relative motions' rotation axes (flange from sample i to j, every pair): their
  // scatter's smallest eigenvalues say whether they span 3-D space.
  Matrix3 scatter = Matrix3::Zero();
  const double min_rotation = options.min_rotation_deg * M_PI / 180.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Matrix3 R = samples[i].X_BE.linear().transpose() * samples[j].X_BE.linear();
      const Eigen::AngleAxisd motion(R);
      if (motion.angle() < min_rotation) continue;
      scatter += motion.axis() * motion.axis().transpose();
      ++result->rotations_used;
    }
  }
  if (result->rotations_used < 2) {
    throw CalibrationRefused("expected flange rotations of at least " +
                             std::to_string(options.min_rotation_deg) +
                             " deg between samples, received " +
                             std::to_string(result->rotations_used) +
                             " such pairs: turn the wrist between the poses");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3> axes(scatter / result->rotations_used);
  // Unit axes: the scatter's eigenvalues sum to 1, and the axes' RMS angle from their best
  // line is asin(sqrt(e_min + e_mid)): 0 when all are parallel (the translation along them
  // is then undetermined), 45 deg for two perpendicular axes (enough: Tsai-Lenz needs two
  // non-parallel ones), 55 deg for axes in every direction.
  const Eigen::Vector3d e = axes.eigenvalues().cwiseMax(0.0);
  result->axis_spread_deg = std::asin(std::min(1.0, std::sqrt(e[0] + e[1]))) * 180.0 / M_PI;
  if (result->axis_spread_deg < options.min_axis_spread_deg) {
    std::ostringstream msg;
    msg << std::setprecision(3) << "the flange's rotation axes are nearly parallel (spread "
        << result->axis_spread_deg << " deg, expected at least " << options.min_axis_spread_deg
        << " deg): the translation of X_EC along them is undetermined; rotate about other axes "
           "(tilt as well as roll)";
    throw CalibrationRefused(msg.str());
  }
}

// The board in B per sample against their mean (rotation mean by the chordal average,
// projected back onto SO(3)); returns the mean, the refinement's start for X_BO.
Pose SetBoardResiduals(const std::vector<HandEyeSample>& samples, HandEyeResult* result) {
  const double n = static_cast<double>(samples.size());
  std::vector<Pose> X_BO;
  Vector3 mean_t = Vector3::Zero();
  Matrix3 mean_R = Matrix3::Zero();
  for (const HandEyeSample& s : samples) {
    X_BO.push_back(s.X_BE * result->X_EC * s.X_CO);
    mean_t += X_BO.back().translation() / n;
    mean_R += X_BO.back().linear() / n;
  }
  const Eigen::JacobiSVD<Matrix3> svd(mean_R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) R = -R;
  double sq_t = 0.0, sq_a = 0.0;
  result->position_residuals.clear();
  result->angle_residuals.clear();
  for (const Pose& X : X_BO) {
    const double dt = (X.translation() - mean_t).norm();
    const double da = AngleOf(R.transpose() * X.linear());
    result->position_residuals.push_back(dt);
    result->angle_residuals.push_back(da);
    sq_t += dt * dt;
    sq_a += da * da;
  }
  result->position_rms = std::sqrt(sq_t / n);
  result->angle_rms = std::sqrt(sq_a / n);
  return MakePose(R, mean_t);
}

}  // namespace

std::vector<HandEyeSolver> AllHandEyeSolvers() {
  std::vector<HandEyeSolver> all;
  for (const SolverName& s : kSolverNames) all.push_back(s.solver);
  return all;
}

std::string HandEyeSolverName(HandEyeSolver solver) {
  for (const SolverName& s : kSolverNames) {
    if (s.solver == solver) return s.name;
  }
  return "unknown";
}

HandEyeSolver ParseHandEyeSolver(const std::string& name) {
  std::string names;
  for (const SolverName& s : kSolverNames) {
    if (name == s.name) return s.solver;
    names += (names.empty() ? "" : ", ") + std::string(s.name);
  }
  throw std::invalid_argument("--solver: expected one of " + names + ", received '" + name + "'");
}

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
  if (HandEyeSolverName(solver) == "unknown") {
    throw std::invalid_argument("hand-eye options: solver: expected a HandEyeSolver, received " +
                                std::to_string(static_cast<int>(solver)));
  }
  refinement.Validate();
}

HandEyeResult CalibrateHandEye(const std::vector<HandEyeSample>& samples,
                               const HandEyeOptions& options) {
  options.Validate();
  HandEyeResult result;
  CheckSamplesDetermineXec(samples, options, &result);
  for (size_t i = 0; i < samples.size(); ++i) {
    CheckRigid(samples[i].X_BE, "hand-eye sample " + std::to_string(i) + " X_BE");
    CheckRigid(samples[i].X_CO, "hand-eye sample " + std::to_string(i) + " X_CO");
  }
  result.solver = options.solver;
  result.X_EC = result.initial_X_EC = SolveAxXb(samples, options.solver);
  SetBoardResiduals(samples, &result);
  return result;
}

HandEyeResult CalibrateHandEye(const std::vector<HandEyeSample>& samples,
                               const CalibrationBoard& board, const CameraIntrinsics& intrinsics,
                               const HandEyeOptions& options) {
  HandEyeResult result = CalibrateHandEye(samples, options);
  if (!options.refine) return result;
  const Eigen::Matrix3Xd points_O = board.Points();
  std::vector<HandEyeView> views;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (static_cast<Eigen::Index>(samples[i].points.size()) != points_O.cols()) {
      throw std::invalid_argument("hand-eye sample " + std::to_string(i) + " (" + samples[i].name +
                                  "): expected the board's " + std::to_string(points_O.cols()) +
                                  " points for the refinement, received " +
                                  std::to_string(samples[i].points.size()));
    }
    views.push_back({samples[i].X_BE, samples[i].points});
  }
  // X_BO starts at the board's mean pose in B under the AX = XB X_EC.
  const Pose X_BO = SetBoardResiduals(samples, &result);
  result.refinement =
      RefineHandEye(intrinsics, points_O, views, result.initial_X_EC, X_BO, options.refinement);
  result.X_EC = result.refinement->X_EC;
  SetBoardResiduals(samples, &result);
  return result;
}

std::string HandEyeReport(const HandEyeResult& r, const std::vector<HandEyeSample>& samples) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  const Vector3 rpy = RpyFromRotation(r.X_EC.linear()) * 180.0 / M_PI;
  out << "X_EC: translation [" << r.X_EC.translation().x() << ", " << r.X_EC.translation().y()
      << ", " << r.X_EC.translation().z() << "] m, rpy_deg [" << rpy.x() << ", " << rpy.y()
      << ", " << rpy.z() << "]\n";
  const std::optional<HandEyeRefinement>& f = r.refinement;
  if (f) {
    // The 1-sigma figures an operator judges the calibration by (hand_eye_refinement.h).
    const double deg = 180.0 / M_PI;
    out << std::setprecision(3) << "X_EC std (1 sigma, pixel noise " << f->pixel_std
        << " px from the residuals): position " << 1e3 * f->position_std_norm << " mm (x "
        << 1e3 * f->position_std.x() << ", y " << 1e3 * f->position_std.y() << ", z "
        << 1e3 * f->position_std.z() << " mm along E), rotation " << deg * f->angle_std_norm
        << " deg (x " << deg * f->angle_std.x() << ", y " << deg * f->angle_std.y() << ", z "
        << deg * f->angle_std.z() << " deg about E)\n"
        << "refined on " << f->num_points << " points: reprojection RMS " << f->rms_px
        << " px, from " << f->initial_rms_px << " px at the " << HandEyeSolverName(r.solver)
        << " AX = XB start, " << 1e3 * (r.initial_X_EC.translation() - r.X_EC.translation()).norm()
        << " mm and " << deg * AngleOf(r.initial_X_EC.linear().transpose() * r.X_EC.linear())
        << " deg away; " << f->termination << "\n";
  } else {
    out << "X_EC by " << HandEyeSolverName(r.solver) << " AX = XB, not refined\n";
  }
  out << "samples: " << samples.size() << "; relative rotations used " << r.rotations_used
      << ", their axes' spread " << std::setprecision(1) << r.axis_spread_deg << " deg\n"
      << std::setprecision(3) << "the board in B over the samples: position RMS "
      << 1e3 * r.position_rms << " mm, rotation RMS " << r.angle_rms * 180.0 / M_PI << " deg\n"
      << "| sample | position residual (mm) | rotation residual (deg) |"
      << (f ? " reprojection RMS (px) |\n|---|---|---|---|\n" : "\n|---|---|---|\n");
  for (size_t i = 0; i < samples.size() && i < r.position_residuals.size(); ++i) {
    out << "| " << samples[i].name << " | " << 1e3 * r.position_residuals[i] << " | "
        << r.angle_residuals[i] * 180.0 / M_PI << " |";
    if (f && i < f->view_rms_px.size()) out << " " << f->view_rms_px[i] << " |";
    out << "\n";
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
