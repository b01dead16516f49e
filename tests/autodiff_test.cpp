// Every core header instantiated with Eigen::AutoDiffScalar; AutoDiff derivatives checked
// against the analytic derivative of eq. (4) and against finite differences of the closed loop;
// AutoDiff as the oracle of the analytic ẍ1r (ClosedLoop::evaluate with acceleration) the recorder uses.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <cmath>
#include <random>

#include "adrc/adrc.hpp"
#include "asymmetric.hpp"
#include "eigen_gtest.hpp"

namespace {

// One AutoDiff type for the whole file (the closed loop's 12 states): the single-direction
// checks seed derivative 0 only (dir), so each template is compiled once, not for two types.
using AD12 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
/// v with derivative dv in direction 0 and none in the other 11.
AD12 dir(double v, double dv = 1.0) { return AD12(v, Eigen::Matrix<double, 12, 1>::Unit(0) * dv); }

// Explicit instantiation: every class template compiles with AutoDiff.
}  // namespace
template class adrc::SmoothBacklash<AD12>;
template class adrc::PlayOperator<AD12>;
template class adrc::TwoMassPlant<AD12>;
template class adrc::SlidingModeObserver<AD12>;
template class adrc::ButterworthLowPass2<AD12>;
template class adrc::DiscreteButterworthLowPass2<AD12>;
template class adrc::CascadedController<AD12>;
template class adrc::IdealController<AD12>;
template class adrc::SineReference<AD12>;
template class adrc::PulseReference<AD12>;
template class adrc::SmoothPulseReference<AD12>;
template class adrc::ClosedLoop<AD12>;

namespace {

TEST(AutoDiff, SmoothSaturationDerivativeAndLog1p) {
  const adrc::SmoothBacklash<AD12> bl(AD12(0.001));
  for (double x : {-0.003, -0.0005, 0.0, 0.0002, 0.0049, 1e3}) {
    const AD12 dx = dir(x);
    const AD12 s = bl.paper_sat(dx);
    EXPECT_NEAR(s.derivatives()(0), adrc::SmoothBacklash<double>(0.001).paper_sat_derivative(x), 1e-12)
        << "x=" << x;
    EXPECT_TRUE(std::isfinite(s.value()));
  }
  const AD12 y = dir(0.25);
  EXPECT_NEAR(adrc::detail::log1p(y).derivatives()(0), 1.0 / 1.25, 1e-15);
}

TEST(AutoDiff, IdealControlDerivativeMatchesFiniteDifferences) {
  // ∂u/∂x of the §3 controller by AutoDiff (its helper lambdas must not return expressions
  // that reference their temporaries) against central differences of the double version.
  const adrc::PlantParameters<double> p;
  const adrc::TwoMassPlant<double> plant(p);
  const adrc::IdealController<double> ideal(plant);
  const adrc::IdealController<AD12> ideal_ad(plant.cast<AD12>());
  const adrc::ReferenceSample<double> r = adrc::SineReference<double>()(0.3);
  const adrc::ReferenceSample<AD12> ra{AD12(r.r), AD12(r.rd), AD12(r.rdd), AD12(r.rddd), AD12(r.rdddd)};
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector4d x(0.02, 0.01, 0.003, -0.02);
    Eigen::Matrix<AD12, 4, 1> xa;
    for (int k = 0; k < 4; ++k) xa(k) = dir(x(k), k == i ? 1.0 : 0.0);
    const double dudx = ideal_ad.compute(xa, ra).u.derivatives()(0);
    const double h = 1e-7;
    Eigen::Vector4d xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (ideal.compute(xp, r).u - ideal.compute(xm, r).u) / (2 * h);
    EXPECT_NEAR(dudx, fd, 1e-5 * std::abs(fd) + 1e-6) << "state " << i;
    EXPECT_NEAR(ideal_ad.compute(xa, ra).u.value(), ideal.compute(x, r).u, 1e-12);
  }
}

TEST(AutoDiff, ClosedLoopJacobianMatchesFiniteDifferences) {
  adrc::ClosedLoopConfig<double> cfg;
  // ε comparable to the random state scale, so that the tanh is exercised in its curved part.
  cfg.phi = {adrc::Switching::Tanh, 1e-3};
  const adrc::ClosedLoop<double> loop(cfg);
  const adrc::ClosedLoop<AD12> ad = loop.cast<AD12>();
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::Matrix<double, 12, 1> X;
    for (int i = 0; i < 12; ++i) X(i) = 1e-3 * N(rng);
    const double t = 45.0;  // both compensations on: every coupling is active
    Eigen::Matrix<AD12, 12, 1> Xa;
    for (int i = 0; i < 12; ++i) Xa(i) = AD12(X(i), 12, i);
    const auto fa = ad.derivative(AD12(t), Xa);
    Eigen::Matrix<double, 12, 12> J, Jfd;
    for (int i = 0; i < 12; ++i) J.row(i) = fa(i).derivatives().transpose();
    for (int j = 0; j < 12; ++j) {
      const double h = 1e-8;
      Eigen::Matrix<double, 12, 1> Xp = X, Xm = X;
      Xp(j) += h;
      Xm(j) -= h;
      Jfd.col(j) = (loop.derivative(t, Xp) - loop.derivative(t, Xm)) / (2 * h);
    }
    // Central differences: truncation ≈ h²/6·|f'''| (< 1e-6 here), round-off ≈ 1e-16·|f|/h,
    // which scales with the row: tolerance 1e-6 relative to the entry and to the row's largest.
    Eigen::Matrix<double, 12, 12> tol;
    for (int i = 0; i < 12; ++i)
      tol.row(i) = (1e-6 * J.row(i).cwiseAbs().array() + 1e-6 * J.row(i).cwiseAbs().maxCoeff() + 1e-9).matrix();
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        EXPECT_NEAR(J(i, j), Jfd(i, j), tol(i, j)) << "seed 11 trial " << trial << " entry (" << i
                                                    << ", " << j << ")";
    EXPECT_EIGEN_NEAR(fa.unaryExpr([](const AD12& v) { return v.value(); }),
                      loop.derivative(t, X), 1e-12);
  }
}

// λ·|e|^{1/2}·tanh(e/ε) has slope 0 at e = 0 (it is O(|e|^{3/2})): the observer's Jacobian there
// is the linear part's, −l1 in dŷ/dt, not the NaN of ∞·0. Away from 0 it matches central
// differences.
TEST(AutoDiff, SuperTwistingObserverSlopeIsFiniteAtZeroError) {
  adrc::SlidingModeObserverParameters<AD12> p;
  p.l1 = 37.0;
  p.l2 = 2.0;
  p.c = 5.0;
  p.lambda = 3.2;
  p.phi = {adrc::Switching::Tanh, AD12(1e-4)};
  const adrc::SlidingModeObserver<AD12> obs(p);
  const adrc::SlidingModeObserver<double> obs_d(p.cast<double>());
  for (const double e : {0.0, 3e-5, -2e-4}) {
    const double y = 1e-3;
    adrc::SlidingModeObserver<AD12>::State s(dir(y - e, 1.0), AD12(0.01));
    const double slope = obs.derivative(s, AD12(y), AD12(0.3))(0).derivatives()(0);
    ASSERT_TRUE(std::isfinite(slope)) << e;
    if (e == 0.0) {
      EXPECT_DOUBLE_EQ(slope, -37.0);
      continue;
    }
    const double h = 1e-9;
    auto f = [&](double yhat) { return obs_d.derivative({yhat, 0.01}, y, 0.3)(0); };
    EXPECT_NEAR(slope, (f(y - e + h) - f(y - e - h)) / (2 * h), 1e-5 * std::abs(slope)) << e;
  }
}

// ẍ1r = d/dt ẋ1r along the flow by one directional forward-mode pass (seed (Ẋ, ṫ = 1)), the
// oracle of the hand-derived ẍ1r of ClosedLoop::evaluate(t, X, true). Asymmetric parameters with a model mismatch
// and forces; every switching kind, λ > 0, Γ̃ off and on, the backlash inverse off and on, the
// sine and the smooth pulse reference.
double x1r_ddot_by_autodiff(const adrc::ClosedLoop<double>& loop, double t, const Eigen::Matrix<double, 12, 1>& X) {
  const adrc::ClosedLoop<AD12> ad = loop.cast<AD12>();
  const auto xdot = loop.derivative(t, X);
  Eigen::Matrix<AD12, 12, 1> Xa;
  for (int i = 0; i < 12; ++i) Xa(i) = dir(X(i), xdot(i));
  return ad.evaluate(dir(t, 1.0), Xa).x1r_dot.derivatives()(0);
}

TEST(AutoDiff, AnalyticX1rAccelerationMatchesForwardModeAlongTheFlow) {
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  int checked = 0;
  for (const adrc::Switching kind : {adrc::Switching::Tanh, adrc::Switching::BoundaryLayer, adrc::Switching::Sign})
    for (const double lambda : {0.0, 0.7})
      for (const double width : {0.0, 3e-4})
        for (const bool pulse : {false, true}) {
          adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({kind, 2e-4});
          c.observer.lambda_x = lambda;
          c.observer.lambda_e = 1.3 * lambda;
          c.inverse.width = width;
          c.forces = {0.03, -0.02};
          c.gamma_scale = 0.8;
          if (pulse) c.reference = adrc::SmoothPulseReference<double>(0.006, 4.0, 0.9);
          const adrc::ClosedLoop<double> loop(c);
          adrc::ClosedLoopConfig<double> c0 = c;
          c0.inverse.width = 0.0;
          const adrc::ClosedLoop<double> unshifted(c0);
          for (const double t : {10.3, 25.2, 41.7}) {  // before Γ̃, Γ̃ on, both on; pulse mid-edge at 41.7
            using CL = adrc::ClosedLoopd;
            Eigen::Matrix<double, 12, 1> X;
            for (int i = 0; i < 12; ++i) X(i) = (i >= 8 ? 0.3 : 1e-3) * N(rng);
            // x3 such that x1r0 − x3 (affine in x3) is about the inverse's width, where the
            // shift is curved: otherwise its tanh saturates and k, k̇ vanish.
            auto gap = [&](double x3) {
              Eigen::Matrix<double, 12, 1> Y = X;
              Y(CL::kX3) = x3;
              return unshifted.evaluate(t, Y).ctrl.x1r - x3;
            };
            const double g0 = gap(0.0), g1 = gap(1e-3), target = 3e-4 * N(rng);
            X(CL::kX3) = (target - g0) / ((g1 - g0) / 1e-3);
            X(CL::kX3Hat) = X(CL::kX3) + 1e-4 * N(rng);  // |e| ~ ε: curved φ
            const double oracle = x1r_ddot_by_autodiff(loop, t, X);
            const double analytic = loop.evaluate(t, X, true).x1r_ddot;
            EXPECT_NEAR(analytic, oracle, 1e-9 * std::abs(oracle) + 1e-12)
                << adrc::to_string(kind) << " lambda " << lambda << " width " << width << " pulse " << pulse
                << " t " << t;
            ++checked;
          }
        }
  EXPECT_EQ(checked, 72);
}

}  // namespace
