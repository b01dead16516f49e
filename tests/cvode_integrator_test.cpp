// Tests of adrc/sim/cvode_integrator.hpp: accuracy against an analytic solution, the Jacobian
// path, stop/reinit, error propagation (flags and exceptions from the right-hand side).
#include "adrc/sim/cvode_integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

using adrc::sim::CvodeIntegrator;
using adrc::sim::CvodeOptions;

// Damped oscillator ẍ + 2ζω ẋ + ω² x = 0, x(0) = 1, ẋ(0) = 0, ζ = 0.1, ω = 20.
constexpr double kW = 20.0, kZ = 0.1;
void osc(double, const double* y, double* yd) {
  yd[0] = y[1];
  yd[1] = -kW * kW * y[0] - 2 * kZ * kW * y[1];
}
void osc_jac(double, const double*, double* J) {  // column-major
  J[0] = 0.0;
  J[1] = -kW * kW;
  J[2] = 1.0;
  J[3] = -2 * kZ * kW;
}
Eigen::Vector2d exact(double t) {
  const double s = kZ * kW, wd = kW * std::sqrt(1 - kZ * kZ);
  const double x = std::exp(-s * t) * (std::cos(wd * t) + s / wd * std::sin(wd * t));
  const double v = -std::exp(-s * t) * (kW * kW / wd) * std::sin(wd * t);
  return {x, v};
}

// SUNDIALS' weighted error |y − y*| / (rtol·|y*| + atol), bounded by `factor`: CVODE controls
// the local error, and over the ~6 periods integrated here the global error reaches ~100×
// the local tolerance, so the tests allow factor 1000.
// High-accuracy options for the wrapper tests: BDF up to order 5 (the closed-loop default of 2
// is chosen for stability, not accuracy).
CvodeOptions accurate() {
  CvodeOptions o;
  o.rtol = 1e-10;
  o.max_order = 5;
  return o;
}

void expect_weighted_error_within(const Eigen::Vector2d& y, const Eigen::Vector2d& ref,
                                     double rtol, double atol, double factor) {
  for (int i = 0; i < 2; ++i)
    EXPECT_LT(std::abs(y(i) - ref(i)) / (rtol * std::abs(ref(i)) + atol), factor) << "i=" << i;
}

TEST(CvodeIntegrator, MatchesAnalyticSolutionWithAndWithoutJacobian) {
  for (bool with_jac : {false, true}) {
    const CvodeOptions o = accurate();
    CvodeIntegrator integ(osc, with_jac ? CvodeIntegrator::Jacobian(osc_jac) : nullptr, 0.0,
                          Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10), o);
    for (double t = 0.1; t <= 2.0 + 1e-12; t += 0.1) {
      const Eigen::Vector2d y = integ.advance(t);
      expect_weighted_error_within(y, exact(t), 1e-10, 1e-10, 1000.0);
    }
    const auto s = integ.stats();
    EXPECT_GT(s.steps, 10);
    EXPECT_GT(s.rhs_evals, s.steps);
    if (with_jac) {
      EXPECT_GT(s.jac_evals, 0);
    }
  }
}

TEST(CvodeIntegrator, EigenAndSundialsLinearSolversAgree) {
  CvodeOptions a = accurate(), b = accurate();
  a.linear_solver = adrc::sim::LinearSolver::Eigen;
  b.linear_solver = adrc::sim::LinearSolver::SundialsDense;
  CvodeIntegrator ia(osc, osc_jac, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10), a);
  CvodeIntegrator ib(osc, osc_jac, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10), b);
  const Eigen::Vector2d ya = ia.advance(1.5), yb = ib.advance(1.5);
  expect_weighted_error_within(ya, exact(1.5), 1e-10, 1e-10, 1000.0);
  expect_weighted_error_within(yb, exact(1.5), 1e-10, 1e-10, 1000.0);
  EXPECT_NEAR(ya(0), yb(0), 1e-9);
}

TEST(CvodeIntegrator, StopTimeAndReinit) {
  CvodeIntegrator integ(osc, osc_jac, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10),
                        accurate());
  integ.set_stop_time(0.5);
  const Eigen::Vector2d y = integ.advance(0.7);  // stops at the stop time, not beyond
  EXPECT_DOUBLE_EQ(integ.time(), 0.5);
  expect_weighted_error_within(y, exact(0.5), 1e-10, 1e-10, 1000.0);
  // Restart from a different state at 0.5: the solution is then the shifted analytic one.
  integ.reinit(0.5, Eigen::Vector2d(1, 0));
  integ.set_stop_time(10.0);
  expect_weighted_error_within(integ.advance(1.3), exact(0.8), 1e-10, 1e-10, 1000.0);
  EXPECT_EQ(integ.stats().reinits, 1);
  // Counters keep counting across CVodeReInit (which zeroes CVODE's own).
  const auto before = integ.stats();
  integ.reinit(1.3, Eigen::Vector2d(1, 0));
  const auto after = integ.stats();
  EXPECT_EQ(after.steps, before.steps);
  EXPECT_EQ(after.rhs_evals, before.rhs_evals);
  integ.advance(1.5);
  EXPECT_GT(integ.stats().steps, after.steps);
}

TEST(CvodeIntegrator, TooMuchWorkThrowsSolverErrorWithFlagNameAndTime) {
  CvodeOptions o;
  o.max_num_steps = 5;
  CvodeIntegrator integ(osc, osc_jac, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10), o);
  try {
    integ.advance(10.0);
    FAIL() << "no exception";
  } catch (const adrc::solver_error& e) {
    EXPECT_EQ(e.function(), "CVode");
    EXPECT_EQ(e.flag_name(), "CV_TOO_MUCH_WORK");
    EXPECT_GT(e.t(), 0.0);
    EXPECT_LT(e.t(), 10.0);
    EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK at t = "), std::string::npos) << e.what();
  }
}

TEST(CvodeIntegrator, ExceptionInRightHandSideIsRethrownAfterCvodeReturns) {
  auto f = [](double t, const double* y, double* yd) {
    if (t > 0.25) throw std::domain_error("model left its domain at the test's request");
    osc(t, y, yd);
  };
  CvodeIntegrator integ(f, osc_jac, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10));
  EXPECT_NO_THROW(integ.advance(0.2));
  try {
    integ.advance(1.0);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_STREQ(e.what(), "model left its domain at the test's request");
  }
}

TEST(CvodeIntegrator, ErrorTestFailuresSurfaceAsSolverError) {
  // A right-hand side with a finite-time blow-up (ẏ = y², y(0) = 1 ⇒ y = 1/(1 − t)) cannot be
  // integrated past t = 1: CVODE reports a failure, which must not be silent.
  auto f = [](double, const double* y, double* yd) { yd[0] = y[0] * y[0]; };
  CvodeIntegrator integ(f, nullptr, 0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, 1e-10));
  EXPECT_THROW(integ.advance(2.0), adrc::solver_error);
}

TEST(CvodeIntegrator, MovedIntegratorKeepsWorking) {
  CvodeIntegrator a(osc, osc_jac, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10),
                    accurate());
  a.advance(0.3);
  CvodeIntegrator b(std::move(a));
  expect_weighted_error_within(b.advance(0.6), exact(0.6), 1e-10, 1e-10, 1000.0);
}

TEST(CvodeIntegrator, RejectsBadOptionsAndInputs) {
  auto msg = [](auto make) {
    try {
      make();
    } catch (const adrc::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  CvodeOptions o;
  o.rtol = 0;
  EXPECT_EQ(msg([&] { CvodeIntegrator(osc, nullptr, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), o); }),
            "CvodeOptions.rtol = 0: relative tolerance must be > 0 and finite");
  EXPECT_EQ(msg([&] { CvodeIntegrator(osc, nullptr, 0.0, Eigen::Vector2d(NAN, 0), Eigen::Vector2d(1, 1)); }),
            "CvodeIntegrator.y0[0] = nan: initial state must be finite");
  EXPECT_EQ(msg([&] { CvodeIntegrator(osc, nullptr, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1, -1)); }),
            "CvodeIntegrator.atol[1] = -1: absolute tolerance must be > 0 and finite");
  o = {};
  o.max_order = 7;
  EXPECT_EQ(msg([&] { CvodeIntegrator(osc, nullptr, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), o); }),
            "CvodeOptions.max_order = 7: BDF order must be in 1..5");
}

}  // namespace
