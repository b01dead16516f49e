// Tests of adrc/sim/simulate.hpp and the CVODE-versus-Euler agreement of the paper runs.
#include "adrc/sim/simulate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "adrc/sim/paper_runs.hpp"
#include "asymmetric.hpp"

namespace {

using adrc::sim::SimulationOptions;
using adrc::sim::State12;

TEST(Simulate, EventsAreTheSwitchesAndPulseEdges) {
  adrc::ClosedLoopConfig<double> c;
  c.reference = adrc::PulseReference<double>(0.01, 10.0);
  const adrc::ClosedLoop<double> loop(c);
  const auto e = loop.events(0.0, 60.0);
  std::vector<double> expect = {5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55};
  EXPECT_EQ(e, expect);  // 20 and 40 are both a switch and an edge: listed once
  c.reference = adrc::SineReference<double>();
  EXPECT_EQ(adrc::ClosedLoop<double>(c).events(0.0, 60.0), (std::vector<double>{20, 40}));
}

// The loop's samples every output_dt by CVODE (rtol 1e-10, positions atol ε/100·1e-3, order ≤ 5)
// and by explicit Euler at 1e-7 s, both from the zero state.
struct TwoIntegrators {
  std::vector<State12> cv, eu;
  adrc::sim::SolverStats stats;
};
TwoIntegrators cvode_and_fine_euler(const adrc::ClosedLoop<double>& loop, const SimulationOptions& opt) {
  TwoIntegrators r;
  adrc::sim::CvodeOptions co;
  co.rtol = 1e-10;
  co.atol_scale = 1e-3;  // positions 1e-9 m for ε = 1e-4 m
  co.max_order = 5;
  r.stats = adrc::sim::simulate_cvode(loop, State12::Zero(), opt, co,
                                      adrc::sim::SampleFn12([&](double, const State12& x) { r.cv.push_back(x); }));
  adrc::sim::simulate_euler(loop, State12::Zero(), opt, 1e-7,
                            adrc::sim::SampleFn12([&](double, const State12& x) { r.eu.push_back(x); }));
  return r;
}

/// Both integrators' samples agree within tol in each of the given states.
void expect_samples_agree(const TwoIntegrators& r, std::initializer_list<int> states, double tol) {
  ASSERT_EQ(r.cv.size(), r.eu.size());
  for (std::size_t k = 0; k < r.cv.size(); ++k)
    for (const int i : states) EXPECT_NEAR(r.cv[k](i), r.eu[k](i), tol) << "k=" << k << " state " << i;
}

// Two different integrators of the same regularized ODE agree: CVODE (rtol 1e-10) and
// explicit Euler at 1e-7 s over 1 s of the pulse run, which crosses an edge at 0.5 s here;
// asymmetric parameters with a mismatched true plant (tests/asymmetric.hpp).
TEST(Simulate, CvodeAgreesWithFineEulerOnTheSameRegularizedOde) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  c.reference = adrc::PulseReference<double>(0.01, 1.0);
  c.schedule = {0.3, 0.6};
  const adrc::ClosedLoop<double> loop(c);
  SimulationOptions opt;
  opt.t_final = 1.0;
  opt.output_dt = 0.01;
  const TwoIntegrators r = cvode_and_fine_euler(loop, opt);
  EXPECT_EQ(r.stats.reinits, 3);  // 0.3, 0.5, 0.6
  ASSERT_EQ(r.cv.size(), 101u);
  ASSERT_EQ(r.eu.size(), 101u);
  // Euler's global error is O(h): compare the plant positions with a tolerance of 1e-6 m.
  expect_samples_agree(r, {0, 2}, 1e-6);
  double travel = 0;
  for (const State12& x : r.cv) travel = std::max(travel, std::abs(x(2)));
  EXPECT_GT(travel, 3e-3);  // non-trivial motion
}

// The Jacobian simulate_cvode gives CVODE (loop_jacobian: JacobianScalar's 20 directions, the
// first N seeded) against central differences of the loop's right-hand side, on the paper's
// 12-state loop and the 7-state PID loop (N < 20: the directions N.. are not read), asymmetric
// plant with a model mismatch, at a state with the spring engaged and nonzero observer errors.
template <int N, typename Loop>
void expect_jacobian_matches_central_differences(const Loop& loop, double t, const Eigen::Matrix<double, N, 1>& X) {
  const Eigen::Matrix<double, N, N> J = adrc::sim::loop_jacobian<N>(loop.template cast<adrc::sim::JacobianScalar>(), t, X);
  for (int j = 0; j < N; ++j) {
    const double h = 1e-7 * std::max(1e-3, std::abs(X(j)));
    Eigen::Matrix<double, N, 1> xp = X, xm = X;
    xp(j) += h;
    xm(j) -= h;
    const Eigen::Matrix<double, N, 1> fd = (loop.derivative(t, xp) - loop.derivative(t, xm)) / (2 * h);
    for (int i = 0; i < N; ++i)
      EXPECT_NEAR(J(i, j), fd(i), 1e-5 * std::abs(fd(i)) + 1e-3) << "d f" << i << " / d x" << j;
  }
  EXPECT_GT(J.cwiseAbs().maxCoeff(), 1.0);  // not a zero matrix
}

TEST(Simulate, LoopJacobianMatchesCentralDifferences) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  c.schedule = {0.3, 0.6};
  const adrc::ClosedLoop<double> paper(c);
  State12 X;
  X << 0.004, 0.02, -0.003, -0.015, 0.0035, 0.01, -0.0026, -0.02, 0.3, -0.2, 1.5, -0.7;  // x3 - x1 = -7 mm
  expect_jacobian_matches_central_differences<12>(paper, 0.7, X);

  const adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  const adrc::CascadedPid<double> pid(p, adrc::PidParameters<double>::from_rule(p, 140.0));
  const adrc::ControlLoop<adrc::CascadedPid<double>> loop(adrc::TwoMassPlant<double>(adrc_test::asymmetric_truth()), pid,
                                                           adrc::SineReference<double>(0.0, 1.0));
  Eigen::Matrix<double, 7, 1> Y;
  Y << 0.004, 0.02, -0.003, -0.015, 1e-4, -2e-3, 5e-3;
  expect_jacobian_matches_central_differences<7>(loop, 0.7, Y);
}

// The super-twisting term λ·|e|^{1/2}·φ(e) of (27)/(28) (λ > 0) is differentiable at e = 0 for a
// regularized φ, but as a product its AutoDiff slope there is ∞·0; the loop starts at e = 0, so
// CVODE failed at t = 0 before the observer skipped the term at e = 0. Oracle: fine Euler.
TEST(Simulate, CvodeRunsTheSuperTwistingObserversFromZeroErrorAndAgreesWithEuler) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-4});
  c.observer.lambda_e = 4.5;
  c.observer.lambda_x = 3.2;
  c.schedule = {0.1, 0.2};
  const adrc::ClosedLoop<double> loop(c);
  SimulationOptions opt;
  opt.t_final = 0.3;
  opt.output_dt = 0.01;
  const TwoIntegrators r = cvode_and_fine_euler(loop, opt);
  ASSERT_EQ(r.cv.size(), 31u);
  ASSERT_EQ(r.eu.size(), 31u);
  expect_samples_agree(r, {0, 2, 6}, 1e-6);  // x1, x3 and x̃3, where λ acts
}

TEST(Simulate, UnstableGainsAreDetectedAndNamed) {
  adrc::ClosedLoopConfig<double> c;
  c.gains.kp2 = 0;
  c.gains.kd2 = 0;  // never stable (docs/model.md)
  c.phi = {adrc::Switching::Sign, 0.0};
  const adrc::ClosedLoop<double> loop(c);
  SimulationOptions opt;
  opt.t_final = 20.0;
  try {
    adrc::sim::simulate_euler(loop, State12::Zero(), opt, 1e-5, adrc::sim::SampleFn12([](double, const State12&) {}));
    FAIL() << "no exception";
  } catch (const adrc::solver_error& e) {
    EXPECT_EQ(e.flag_name(), "DIVERGED");
    EXPECT_LT(e.t(), 20.0);
    EXPECT_NE(std::string(e.what()).find("exceeds the divergence limit"), std::string::npos) << e.what();
  }
}

TEST(Simulate, CvodeRejectsTheExactSign) {
  adrc::ClosedLoopConfig<double> c;
  c.phi = {adrc::Switching::Sign, 0.0};
  EXPECT_THROW(adrc::sim::simulate_cvode(adrc::ClosedLoop<double>(c), State12::Zero(), {}, {},
                                         adrc::sim::SampleFn12([](double, const State12&) {})),
               adrc::invalid_argument);
}

TEST(Simulate, RejectsBadOptions) {
  SimulationOptions o;
  o.t_final = 0;
  try {
    o.validate();
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SimulationOptions.t_final = 0: horizon [s] must be > 0 and finite");
  }
  o = {};
  o.output_dt = 100;
  try {
    o.validate();
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SimulationOptions.output_dt = 100: output step [s] must be <= t_final");
  }
  const adrc::ClosedLoop<double> loop;
  EXPECT_THROW(adrc::sim::simulate_euler(loop, State12::Zero(), {}, 3e-4, adrc::sim::SampleFn12([](double, const State12&) {})),
               adrc::invalid_argument);  // 1 ms is not a multiple of 0.3 ms
}

// The reproduction's CVODE settings agree with the paper's exact-sign Euler at Ts = 1e-5 s
// within 2 % on every phase's max|e1|, on the full 60 s horizon of fig08 and fig09.
class CvodeVsEuler : public ::testing::TestWithParam<const char*> {};
TEST_P(CvodeVsEuler, PhaseErrorsAgreeWithin2Percent) {
  const auto& run = adrc::sim::paper_run(GetParam());
  const auto cv = adrc::sim::run_paper(run, adrc::sim::SolverSettings{});
  const auto eu = adrc::sim::run_paper(run, adrc::sim::euler_settings(1e-5));
  ASSERT_EQ(cv.phases.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const double a = cv.phases[k].max_abs_e1, b = eu.phases[k].max_abs_e1;
    EXPECT_NEAR(a, b, 0.02 * b) << run.name << " phase " << cv.phases[k].name;
  }
}
INSTANTIATE_TEST_SUITE_P(PaperRuns, CvodeVsEuler,
                         ::testing::Values("fig08_tracking_d0.001", "fig09_tracking_d0.01"));

}  // namespace
