#pragma once
// Small gtest helpers: exceptions with message fragments, finite differences, pose distance.

#include <functional>
#include <initializer_list>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "geometry/pose.h"

namespace pbvs {
namespace test {

// Runs `call`; checks it throws an `Exception` whose message holds every fragment.
template <typename Exception, typename Call>
void ExpectThrowWithMessage(const Call& call, std::initializer_list<const char*> fragments) {
  try {
    call();
    ADD_FAILURE() << "expected an exception, nothing was thrown";
  } catch (const Exception& error) {
    const std::string message = error.what();
    for (const char* fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message '" << message << "' lacks '" << fragment << "'";
    }
  } catch (const std::exception& error) {
    ADD_FAILURE() << "wrong exception type, message: " << error.what();
  }
}

// Central finite-difference Jacobian of f: R^n -> R^m at x.
inline Eigen::MatrixXd NumericalJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double step) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd plus = x, minus = x;
    plus[i] += step;
    minus[i] -= step;
    J.col(i) = (f(plus) - f(minus)) / (2.0 * step);
  }
  return J;
}

inline double TranslationError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}
inline double RotationError(const Pose& a, const Pose& b) {
  return RotationAngleBetween(a.linear(), b.linear());
}

}  // namespace test
}  // namespace pbvs
