// Tests of adrc/sim/cvode_integrator.hpp: accuracy against an analytic solution, the Jacobian
// path, stop/reinit, error propagation (flags and exceptions from the right-hand side).
#include "adrc/sim/cvode_integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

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

// Six decoupled damped oscillators, all ω and ζ different (12 states, a fixed size): each pair
// (x, ẋ) has the closed form of exact() with its own ω, ζ.
constexpr double kWs[6] = {3.0, 5.5, 8.0, 11.0, 17.0, 23.0};
constexpr double kZs[6] = {0.05, 0.3, 0.12, 0.7, 0.2, 0.45};
void oscs(double, const double* y, double* yd) {
  for (int k = 0; k < 6; ++k) {
    yd[2 * k] = y[2 * k + 1];
    yd[2 * k + 1] = -kWs[k] * kWs[k] * y[2 * k] - 2 * kZs[k] * kWs[k] * y[2 * k + 1];
  }
}
Eigen::VectorXd oscs_exact(double t) {
  Eigen::VectorXd y(12);
  for (int k = 0; k < 6; ++k) {
    const double w = kWs[k], z = kZs[k], s = z * w, wd = w * std::sqrt(1 - z * z);
    y(2 * k) = std::exp(-s * t) * (std::cos(wd * t) + s / wd * std::sin(wd * t));
    y(2 * k + 1) = -std::exp(-s * t) * (w * w / wd) * std::sin(wd * t);
  }
  return y;
}

TEST(CvodeIntegrator, FixedSizeAndSerialVectorsMatchTheAnalyticSolution) {
  Eigen::VectorXd y0(12);
  for (int k = 0; k < 6; ++k) y0.segment<2>(2 * k) << 1.0, 0.0;
  const Eigen::VectorXd atol = Eigen::VectorXd::Constant(12, 1e-10);
  for (bool fixed : {true, false}) {
    for (bool dq_jacobian : {true, false}) {
      CvodeOptions o = accurate();
      o.fixed_size_vectors = fixed;
      // The difference-quotient Jacobian puts column views into the vectors
      // (N_VCloneEmpty + N_VSetArrayPointer); an analytic one does not.
      CvodeIntegrator::Jacobian jac;
      if (!dq_jacobian)
        jac = [](double, const double*, double* J) {
          for (int i = 0; i < 144; ++i) J[i] = 0.0;
          for (int k = 0; k < 6; ++k) {
            const int c = 2 * k;  // column-major: J(r, c) at J[r + 12 c]
            J[c + 12 * (c + 1)] = 1.0;
            J[(c + 1) + 12 * c] = -kWs[k] * kWs[k];
            J[(c + 1) + 12 * (c + 1)] = -2 * kZs[k] * kWs[k];
          }
        };
      CvodeIntegrator integ(oscs, jac, 0.0, y0, atol, o);
      EXPECT_EQ(integ.uses_fixed_size_vectors(), fixed);
      for (double t = 0.25; t <= 2.0 + 1e-12; t += 0.25) {
        const Eigen::VectorXd y = integ.advance(t), ref = oscs_exact(t);
        for (int i = 0; i < 12; ++i)
          EXPECT_LT(std::abs(y(i) - ref(i)) / (1e-10 * std::abs(ref(i)) + 1e-10), 1000.0)
              << "fixed=" << fixed << " dq=" << dq_jacobian << " t=" << t << " i=" << i;
      }
    }
  }
  // Other sizes fall back to NVECTOR_SERIAL, and so does SUNDIALS' own dense solver.
  CvodeIntegrator two(osc, osc_jac, 0.0, Eigen::Vector2d(1, 0), Eigen::Vector2d(1e-12, 1e-10));
  EXPECT_FALSE(two.uses_fixed_size_vectors());
  CvodeOptions dense;
  dense.linear_solver = adrc::sim::LinearSolver::SundialsDense;
  EXPECT_FALSE(CvodeIntegrator(oscs, nullptr, 0.0, y0, atol, dense).uses_fixed_size_vectors());
}

// Operation by operation against NVECTOR_SERIAL (SUNDIALS' own implementation), length 13, on
// random data with zeros and negative entries where an operation treats them specially.
TEST(FixedNVector, EveryOperationMatchesNvectorSerial) {
  constexpr int N = 13;
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  auto fill = [&](N_Vector a, N_Vector b, bool zeros) {
    for (int i = 0; i < N; ++i) {
      const double v = (zeros && i % 4 == 1) ? 0.0 : u(gen);
      N_VGetArrayPointer(a)[i] = N_VGetArrayPointer(b)[i] = v;
    }
  };
  std::vector<N_Vector> F, S;  // fixed, serial: x, y, w, z
  for (int k = 0; k < 4; ++k) {
    F.push_back(adrc::sim::make_fixed_nvector<N>(ctx));
    S.push_back(N_VNew_Serial(N, ctx));
  }
  auto reset = [&] {
    fill(F[0], S[0], true);
    fill(F[1], S[1], true);
    fill(F[2], S[2], false);
    fill(F[3], S[3], false);
  };
  auto expect_same = [&](N_Vector f, N_Vector s, const char* op) {
    for (int i = 0; i < N; ++i)
      EXPECT_NEAR(N_VGetArrayPointer(f)[i], N_VGetArrayPointer(s)[i],
                  1e-15 * (1 + std::abs(N_VGetArrayPointer(s)[i])))
          << op << " i=" << i;
  };
  auto scalar = [](double f, double s, const char* op) {
    EXPECT_NEAR(f, s, 1e-14 * (1 + std::abs(s))) << op;
  };
  for (int rep = 0; rep < 3; ++rep) {
    for (auto [a, b] : {std::pair{1.0, 1.0}, {1.0, -1.0}, {-1.0, 1.0}, {0.7, 0.7}, {0.3, -2.5}}) {
      reset();
      N_VLinearSum(a, F[0], b, F[1], F[3]);
      N_VLinearSum(a, S[0], b, S[1], S[3]);
      expect_same(F[3], S[3], "linearsum");
      N_VLinearSum(a, F[0], b, F[1], F[0]);  // z aliases x
      N_VLinearSum(a, S[0], b, S[1], S[0]);
      expect_same(F[0], S[0], "linearsum aliased");
    }
    reset();
    N_VConst(0.25, F[3]), N_VConst(0.25, S[3]), expect_same(F[3], S[3], "const");
    N_VProd(F[0], F[1], F[3]), N_VProd(S[0], S[1], S[3]), expect_same(F[3], S[3], "prod");
    N_VDiv(F[0], F[2], F[3]), N_VDiv(S[0], S[2], S[3]), expect_same(F[3], S[3], "div");
    N_VScale(-1.5, F[0], F[3]), N_VScale(-1.5, S[0], S[3]), expect_same(F[3], S[3], "scale");
    N_VAbs(F[0], F[3]), N_VAbs(S[0], S[3]), expect_same(F[3], S[3], "abs");
    N_VInv(F[2], F[3]), N_VInv(S[2], S[3]), expect_same(F[3], S[3], "inv");
    N_VAddConst(F[0], 0.5, F[3]), N_VAddConst(S[0], 0.5, S[3]), expect_same(F[3], S[3], "addconst");
    N_VCompare(1.0, F[0], F[3]), N_VCompare(1.0, S[0], S[3]), expect_same(F[3], S[3], "compare");
    scalar(N_VDotProd(F[0], F[1]), N_VDotProd(S[0], S[1]), "dotprod");
    scalar(N_VMaxNorm(F[0]), N_VMaxNorm(S[0]), "maxnorm");
    scalar(N_VWrmsNorm(F[0], F[2]), N_VWrmsNorm(S[0], S[2]), "wrmsnorm");
    scalar(N_VWrmsNormMask(F[0], F[2], F[1]), N_VWrmsNormMask(S[0], S[2], S[1]), "wrmsnormmask");
    scalar(N_VMin(F[0]), N_VMin(S[0]), "min");
    scalar(N_VWL2Norm(F[0], F[2]), N_VWL2Norm(S[0], S[2]), "wl2norm");
    scalar(N_VL1Norm(F[0]), N_VL1Norm(S[0]), "l1norm");
    scalar(N_VMinQuotient(F[0], F[1]), N_VMinQuotient(S[0], S[1]), "minquotient");
    EXPECT_EQ(N_VInvTest(F[1], F[3]), N_VInvTest(S[1], S[3]));  // F[1] has zeros: false
    EXPECT_EQ(N_VInvTest(F[2], F[3]), SUNTRUE);
    EXPECT_EQ(N_VInvTest(S[2], S[3]), SUNTRUE);
    expect_same(F[3], S[3], "invtest");
    // Constraints: every code in {-2, -1, 0, 1, 2} against x of both signs and zero.
    for (int i = 0; i < N; ++i)
      N_VGetArrayPointer(F[2])[i] = N_VGetArrayPointer(S[2])[i] = double(i % 5 - 2);
    EXPECT_EQ(N_VConstrMask(F[2], F[0], F[3]), N_VConstrMask(S[2], S[0], S[3]));
    expect_same(F[3], S[3], "constrmask");
    reset();
    double c[3] = {1.0, -0.4, 2.2};
    N_Vector XF[3] = {F[3], F[1], F[2]}, XS[3] = {S[3], S[1], S[2]};
    // z aliases X[0], as CVODE's prediction does.
    EXPECT_EQ(N_VLinearCombination(3, c, XF, F[3]), 0);
    EXPECT_EQ(N_VLinearCombination(3, c, XS, S[3]), 0);
    expect_same(F[3], S[3], "linearcombination");
    reset();
    N_Vector YF[2] = {F[1], F[2]}, YS[2] = {S[1], S[2]}, ZF[2] = {F[3], F[2]}, ZS[2] = {S[3], S[2]};
    EXPECT_EQ(N_VScaleAddMulti(2, c, F[0], YF, ZF), 0);
    EXPECT_EQ(N_VScaleAddMulti(2, c, S[0], YS, ZS), 0);
    expect_same(F[3], S[3], "scaleaddmulti");
    expect_same(F[2], S[2], "scaleaddmulti aliased");
  }
  EXPECT_EQ(N_VGetLength(F[0]), N);
  EXPECT_EQ(N_VGetVectorID(F[0]), SUNDIALS_NVEC_CUSTOM);
  N_Vector clone = N_VClone(F[0]);  // a clone is the same kind and owns its own data
  ASSERT_NE(clone, nullptr);
  EXPECT_NE(N_VGetArrayPointer(clone), N_VGetArrayPointer(F[0]));
  N_VScale(1.0, F[0], clone);
  expect_same(clone, S[0], "clone");
  N_VDestroy(clone);
  for (int k = 0; k < 4; ++k) N_VDestroy(F[k]), N_VDestroy(S[k]);
  SUNContext_Free(&ctx);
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
