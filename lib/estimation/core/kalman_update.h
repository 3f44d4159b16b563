#pragma once
// The EKF measurement update for a measurement with isotropic noise r (section IV's K, x and
// P equations): K = P H^T (H P H^T + r I)^-1, x += K nu, and P in Joseph form,
// (I - K H) P (I - K H)^T + r K K^T, which keeps P symmetric positive definite despite
// rounding. A template over the state's vector and covariance types, so the pose EKF's
// fixed 12-state (it runs on every frame of the closed loop) keeps fixed-size gains while
// the augmented-state filter runs the same code on its dynamic state.

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace pbvs {

template <typename StateVector, typename StateCovariance>
void KalmanUpdate(const Eigen::MatrixXd& H, const Eigen::VectorXd& innovation, double r,
                  StateVector* x, StateCovariance* P) {
  constexpr int kRows = StateVector::RowsAtCompileTime;  // Eigen::Dynamic for a dynamic state
  const Eigen::MatrixXd PHt = *P * H.transpose();
  Eigen::MatrixXd S = H * PHt;
  S.diagonal().array() += r;
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  const Eigen::Matrix<double, kRows, Eigen::Dynamic> K = S_ldlt.solve(PHt.transpose()).transpose();
  *x += K * innovation;
  const StateCovariance I_KH = StateCovariance::Identity(P->rows(), P->cols()) - K * H;
  *P = I_KH * *P * I_KH.transpose() + r * K * K.transpose();
  *P = (0.5 * (*P + P->transpose())).eval();  // eval: the transpose aliases *P
}

}  // namespace pbvs
