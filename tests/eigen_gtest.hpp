// tests/eigen_gtest.hpp — EXPECT_EIGEN_NEAR: element-wise comparison that prints both matrices.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>

namespace adrc::testing {

template <typename A, typename B>
::testing::AssertionResult EigenNear(const char* ea, const char* eb, const char*,
                                     const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                                     double tol) {
  if (a.rows() == b.rows() && a.cols() == b.cols() &&
      ((a - b).cwiseAbs().array() <= tol).all())
    return ::testing::AssertionSuccess();
  std::ostringstream os;
  os << ea << " and " << eb << " differ by more than " << tol << "\n"
     << ea << " =\n" << a << "\n" << eb << " =\n" << b;
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace adrc::testing

#define EXPECT_EIGEN_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::adrc::testing::EigenNear, a, b, tol)
