// tests/eigenvalues.hpp — eigenvalues of a test's small matrix, by one dynamic-size
// Eigen::EigenSolver: every fixed size (3, 5, 7, 10, …) would instantiate the solver again, and
// under the sanitizer build each instantiation costs tens of seconds of compile time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace adrc_test {

inline Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
}

}  // namespace adrc_test
