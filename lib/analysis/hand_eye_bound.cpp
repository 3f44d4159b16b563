#include "analysis/hand_eye_bound.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "analysis/cramer_rao.h"
#include "geometry/so3.h"

namespace pbvs {
namespace {

// Entries of a null direction that weigh less than this share of its pivot (in the scaled
// coordinates) are left out of its description.
constexpr double kDescribedShare = 0.02;
// A pivot is taken from the preferred block (X_EC, then X_BO) when that block's largest entry
// is at least this share of the largest remaining one: the direction is then said in terms of
// the hand-eye unknown it moves, which is what the study asks about.
constexpr double kPreferredShare = 0.3;

[[noreturn]] void Fail(const std::string& what, const std::string& expected, double received) {
  std::ostringstream msg;
  msg << what << ": expected " << expected << ", received " << received;
  throw std::invalid_argument(msg.str());
}

// The inverse of the right Jacobian of SO(3) at phi: Log(Exp(phi) Exp(d)) = phi + J_r^-1 d.
Matrix3 InverseRightJacobian(const Vector3& phi) {
  const double angle = phi.norm();
  const Matrix3 S = Skew(phi);
  // 1/angle^2 - (1 + cos) / (2 angle sin), whose series is 1/12 + angle^2/720 near zero.
  const double c = angle < 1e-4 ? 1.0 / 12.0 + angle * angle / 720.0
                                 : 1.0 / (angle * angle) -
                                       (1.0 + std::cos(angle)) / (2.0 * angle * std::sin(angle));
  return Matrix3::Identity() + 0.5 * S + c * S * S;
}

// The rows a pivot is preferred from, best first: the last six unknowns (X_EC), the six
// before them (X_BO), then all.
std::vector<std::pair<int, int>> PivotBlocks(int m) {
  std::vector<std::pair<int, int>> blocks;
  if (m >= 12) {
    blocks.push_back({m - 6, m});
    blocks.push_back({m - 12, m - 6});
  }
  blocks.push_back({0, m});
  return blocks;
}

// Spans the null space Y (scaled coordinates, orthonormal columns) by directions that are 1
// at one unknown each and 0 at the others' (Gauss-Jordan with the pivots chosen as above).
std::vector<NullDirection> ReadableNullDirections(Eigen::MatrixXd Y, const Eigen::VectorXd& scale,
                                                  const std::vector<std::string>& names) {
  const int m = static_cast<int>(Y.rows());
  const int k = static_cast<int>(Y.cols());
  std::vector<bool> used(m, false);
  std::vector<int> pivots;
  for (int c = 0; c < k; ++c) {
    auto best_in = [&](int begin, int end, int* row, int* col) {
      double best = -1.0;
      for (int r = begin; r < end; ++r) {
        if (used[r]) continue;
        for (int j = c; j < k; ++j) {
          if (std::abs(Y(r, j)) > best) {
            best = std::abs(Y(r, j));
            *row = r;
            *col = j;
          }
        }
      }
      return best;
    };
    int row = 0, col = c;
    const double largest = best_in(0, m, &row, &col);
    for (const auto& [begin, end] : PivotBlocks(m)) {
      int r = 0, j = c;
      if (best_in(begin, end, &r, &j) >= kPreferredShare * largest) {
        row = r;
        col = j;
        break;
      }
    }
    Y.col(c).swap(Y.col(col));
    Y.col(c) /= Y(row, c);
    for (int j = 0; j < k; ++j) {
      if (j != c) Y.col(j) -= Y(row, j) * Y.col(c);
    }
    used[row] = true;
    pivots.push_back(row);
  }
  std::vector<NullDirection> directions;
  for (int c = 0; c < k; ++c) {
    NullDirection d;
    d.pivot = pivots[c];
    // Physical units: x = S y; normalised to 1 at the pivot.
    d.direction = scale.cwiseProduct(Y.col(c));
    d.direction /= d.direction[d.pivot];
    std::vector<int> order;
    for (int i = 0; i < m; ++i) {
      if (i == d.pivot || std::abs(Y(i, c)) >= kDescribedShare) order.push_back(i);
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      if (a == d.pivot || b == d.pivot) return a == d.pivot && b != d.pivot;
      return std::abs(Y(a, c)) > std::abs(Y(b, c));
    });
    std::ostringstream text;
    text << std::showpos << std::setprecision(3);
    for (size_t i = 0; i < order.size(); ++i) {
      text << (i == 0 ? "" : ", ") << names[order[i]] << " " << d.direction[order[i]];
    }
    d.description = text.str();
    directions.push_back(std::move(d));
  }
  return directions;
}

}  // namespace

Eigen::MatrixXd HandEyeProjectionJacobian(const PinholeCamera& camera, const TargetLayout& layout,
                                          const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                          const Pose& X_BC, int j) {
  const int n = layout.num_free();
  Eigen::MatrixXd J(2, n + 12);
  J.leftCols(n + 6) = ProjectionJacobian(camera, layout, points_O, X_BO, X_BC, j);
  const Vector3 p_C = X_BC.inverse() * (X_BO * Vector3(points_O.col(j)));
  const Eigen::Matrix<double, 2, 3> J_uv_pC = camera.ProjectJacobian(p_C);
  // X_BC * exp(delta) sees p_C as exp(delta)^-1 p_C = p_C + p_C x omega - t to first order.
  J.block<2, 3>(0, n + 6) = J_uv_pC * Skew(p_C);
  J.block<2, 3>(0, n + 9) = -J_uv_pC;
  return J;
}

void HandEyePrior::Validate(const std::string& what) const {
  CheckRigid(X_EC, what + ".X_EC");
  for (int i = 0; i < 3; ++i) {
    if (!(rotation_std[i] > 0.0)) {
      Fail(what + ".rotation_std[" + std::to_string(i) + "]", "a std in (0, +inf] rad",
           rotation_std[i]);
    }
    if (!(translation_std[i] > 0.0)) {
      Fail(what + ".translation_std[" + std::to_string(i) + "]", "a std in (0, +inf] m",
           translation_std[i]);
    }
  }
}

Vector6 HandEyePrior::Weights() const {
  Vector6 w;
  w << rotation_std.array().square().inverse(), translation_std.array().square().inverse();
  return w;  // 1 / inf^2 = 0: a free axis
}

Vector6 HandEyePriorResidual(const HandEyePrior& prior, const Pose& X_EC, Matrix6* jacobian) {
  const Matrix3 R = prior.X_EC.linear().transpose() * X_EC.linear();
  const Eigen::AngleAxisd angle_axis(R);
  Vector6 e;
  e.head<3>() = angle_axis.angle() * angle_axis.axis();
  e.tail<3>() = prior.X_EC.linear().transpose() * (X_EC.translation() - prior.X_EC.translation());
  if (jacobian != nullptr) {
    // X_EC * exp(delta): R -> R Exp(omega), p_EC -> p_EC + R_EC t.
    jacobian->setZero();
    jacobian->topLeftCorner<3, 3>() = InverseRightJacobian(e.head<3>());
    jacobian->bottomRightCorner<3, 3>() = R;
  }
  return e;
}

InformationAnalysis AnalyseInformation(const Eigen::MatrixXd& H,
                                       const std::vector<std::string>& names,
                                       double rank_tolerance) {
  const int m = static_cast<int>(H.rows());
  if (H.cols() != m || !H.allFinite() || static_cast<int>(names.size()) != m) {
    std::ostringstream msg;
    msg << "information analysis: expected a finite square matrix and a name per unknown, "
        << "received " << H.rows() << " x " << H.cols() << (H.allFinite() ? "" : " (not finite)")
        << " and " << names.size() << " names";
    throw std::invalid_argument(msg.str());
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    Fail("information analysis: rank_tolerance", "a number in (0, 1)", rank_tolerance);
  }
  InformationAnalysis analysis;
  analysis.num_unknowns = m;
  // Jacobi scaling: each unknown in units of its std with the others known, so that metres
  // and radians, a model coordinate and a pose angle, compare. An unknown with no information
  // at all keeps a floored scale and shows as a null direction of its own.
  const double largest_diagonal = std::max(H.diagonal().maxCoeff(), 0.0);
  const Eigen::VectorXd scale =
      H.diagonal().cwiseMax(1e-300 + 1e-30 * largest_diagonal).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = scale.asDiagonal() * H * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (scaled + scaled.transpose()));
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double largest = values.size() > 0 ? values.maxCoeff() : 0.0;
  analysis.relative_eigenvalues =
      largest > 0.0 ? Eigen::VectorXd(values / largest) : Eigen::VectorXd::Zero(m);
  int num_null = 0;
  while (num_null < m && !(analysis.relative_eigenvalues[num_null] > rank_tolerance)) ++num_null;
  analysis.rank = m - num_null;
  if (num_null > 0) {
    analysis.null_directions =
        ReadableNullDirections(eigen.eigenvectors().leftCols(num_null), scale, names);
    return analysis;
  }
  analysis.covariance = scale.asDiagonal() * eigen.eigenvectors() *
                        values.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose() *
                        scale.asDiagonal();
  analysis.covariance = 0.5 * (analysis.covariance + analysis.covariance.transpose());
  return analysis;
}

std::vector<std::string> HandEyeUnknownNames(const TargetLayout& layout) {
  std::vector<std::string> names = layout.CoordinateNames();
  for (const char* frame : {"X_BO", "X_EC"}) {
    const std::string in = std::string(frame) == "X_BO" ? "[O]" : "[C]";
    for (const char* part : {"omega_x", "omega_y", "omega_z", "t_x", "t_y", "t_z"}) {
      names.push_back(std::string(frame) + "." + part + in);
    }
  }
  return names;
}

void HandEyeBoundOptions::Validate(int num_points) const {
  const std::string what = "hand-eye bound options: ";
  if (!(pixel_std > 0.0) || !std::isfinite(pixel_std)) {
    Fail(what + "pixel_std", "a finite number > 0 px", pixel_std);
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    Fail(what + "rank_tolerance", "a number in (0, 1)", rank_tolerance);
  }
  for (size_t i = 0; i < known_distances.size(); ++i) {
    const KnownDistance& d = known_distances[i];
    const std::string at = what + "known_distances[" + std::to_string(i) + "].";
    if (d.point_a < 0 || d.point_a >= num_points) {
      Fail(at + "point_a", "a point index in [0, " + std::to_string(num_points) + ")", d.point_a);
    }
    if (d.point_b < 0 || d.point_b >= num_points || d.point_b == d.point_a) {
      Fail(at + "point_b", "a point index in [0, " + std::to_string(num_points) + ") other than "
                               "point_a", d.point_b);
    }
    if (!(d.std > 0.0) || !std::isfinite(d.std)) Fail(at + "std", "a finite std > 0 m", d.std);
  }
  if (hand_eye_prior) hand_eye_prior->Validate(what + "hand_eye_prior");
}

HandEyeBound HandEyeCramerRaoBound(const PinholeCamera& camera, const TargetLayout& layout,
                                   const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                   const Pose& X_EC, const std::vector<Pose>& X_BE,
                                   const HandEyeBoundOptions& options) {
  const int p = layout.num_points();
  options.Validate(p);
  if (points_O.cols() != p || !points_O.allFinite()) {
    std::ostringstream msg;
    msg << "hand-eye bound: points_O: expected " << p << " finite points, received "
        << points_O.cols() << (points_O.allFinite() ? "" : " (not finite)");
    throw std::invalid_argument(msg.str());
  }
  CheckRigid(X_BO, "hand-eye bound: X_BO");
  CheckRigid(X_EC, "hand-eye bound: X_EC");
  const int n = layout.num_free();
  const int m = n + 12;
  HandEyeBound bound;
  bound.information = Eigen::MatrixXd::Zero(m, m);
  for (size_t k = 0; k < X_BE.size(); ++k) {
    CheckRigid(X_BE[k], "hand-eye bound: X_BE[" + std::to_string(k) + "]");
    const Pose X_BC = X_BE[k] * X_EC;
    const Pose X_CO = X_BC.inverse() * X_BO;
    bool seen = false;
    for (int j = 0; j < p; ++j) {
      const Vector3 p_C = X_CO * Vector3(points_O.col(j));
      if (p_C.z() < PinholeCamera::kMinDepth || !camera.IsInImage(camera.Project(p_C))) continue;
      const Eigen::MatrixXd J = HandEyeProjectionJacobian(camera, layout, points_O, X_BO, X_BC, j);
      bound.information.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
      ++bound.num_measurements;
      seen = true;
    }
    bound.num_views += seen ? 1 : 0;
  }
  bound.information = bound.information.selfadjointView<Eigen::Lower>();
  bound.information /= options.pixel_std * options.pixel_std;
  // A known length |p_a - p_b|: its gradient in beta_O, u^T (d p_a - d p_b), u the unit
  // vector between them.
  for (const KnownDistance& d : options.known_distances) {
    const Vector3 u = (points_O.col(d.point_a) - points_O.col(d.point_b)).normalized();
    Eigen::VectorXd g = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < n; ++i) {
      const int row = layout.free_rows()[i];
      const double sign = row / 3 == d.point_a ? 1.0 : (row / 3 == d.point_b ? -1.0 : 0.0);
      g[i] = sign * u[row % 3];
    }
    bound.information.noalias() += g * g.transpose() / (d.std * d.std);
  }
  if (options.hand_eye_prior) {
    Matrix6 J;
    HandEyePriorResidual(*options.hand_eye_prior, X_EC, &J);
    bound.information.bottomRightCorner<6, 6>() +=
        J.transpose() * options.hand_eye_prior->Weights().asDiagonal() * J;
  }
  bound.analysis =
      AnalyseInformation(bound.information, HandEyeUnknownNames(layout), options.rank_tolerance);
  if (bound.analysis.full_rank()) {
    const Eigen::MatrixXd& P = bound.analysis.covariance;
    bound.model_std = P.topLeftCorner(n, n).diagonal().cwiseMax(0.0).cwiseSqrt();
    bound.X_EC_covariance = P.bottomRightCorner<6, 6>();
    bound.X_EC_rotation_std = bound.X_EC_covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    bound.X_EC_translation_std =
        bound.X_EC_covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
  }
  return bound;
}

}  // namespace pbvs
