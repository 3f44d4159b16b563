#include "estimation/kalman_update.h"

#include <Eigen/Cholesky>

namespace pbvs {

void KalmanUpdate(const Eigen::MatrixXd& H, const Eigen::VectorXd& innovation, double r,
                  Eigen::VectorXd* x, Eigen::MatrixXd* P) {
  const Eigen::MatrixXd PHt = *P * H.transpose();
  Eigen::MatrixXd S = H * PHt;
  S.diagonal().array() += r;
  const Eigen::MatrixXd K = S.ldlt().solve(PHt.transpose()).transpose();
  *x += K * innovation;
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(P->rows(), P->cols()) - K * H;
  *P = I_KH * *P * I_KH.transpose() + r * K * K.transpose();
  *P = (0.5 * (*P + P->transpose())).eval();  // eval: the transpose aliases *P
}

}  // namespace pbvs
