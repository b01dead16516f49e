// Tests of adrc/sampled_controller.hpp: the order of operations within a sample, and that the
// sampled controller with Euler on a plant integrated by Euler at the same Ts reproduces the
// continuous closed loop integrated by Euler (the same arithmetic, assembled differently).
#include "adrc/sampled_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "adrc/closed_loop.hpp"
#include "asymmetric.hpp"

namespace {

// Asymmetric parameters throughout (tests/asymmetric.hpp): a swapped coefficient cannot hide.
TEST(SampledController, ControlUsesEstimatesFromBeforeTheSample) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Sign, 0.0});
  c.schedule = {0.0, 0.0};  // both compensations on
  adrc::SampledController<double> sc(c, 1e-5);
  adrc::SampledController<double>::State z;
  z << 1e-4, 2e-3, 3e-3, -1e-2, 0.05, 0.0, -0.03, 0.0;
  sc.reset(z);
  const double y1 = 0.002, y2 = 0.003;
  // Expected u from (35)/(36) with the estimates z (not the updated ones).
  const adrc::CascadedController<double> ctl(c.nominal, c.gains);
  adrc::ControllerInput<double> in;
  in.ref = adrc::SineReference<double>(0.008, 1.3)(0.5);
  in.y1 = y1;
  in.y2 = y2;
  in.x4_hat = z(3);
  in.e4_hat = z(1);
  in.gamma_hat = z(6);
  in.psi_hat = z(4);
  const double u_expected = ctl.compute(in, {true, true}).u;
  const auto s = sc.step(0.5, y1, y2);
  EXPECT_DOUBLE_EQ(s.ctrl.u, u_expected);
  EXPECT_NE(sc.state(), z);  // and the state has advanced
}

TEST(SampledController, EulerSampledLoopEqualsEulerContinuousLoop) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Sign, 0.0});
  c.schedule = {0.2, 0.4};
  const adrc::ClosedLoop<double> loop(c);
  adrc::SampledController<double> sc(c, 1e-5);
  const adrc::TwoMassPlant<double> plant(c.nominal, c.truth);
  Eigen::Matrix<double, 12, 1> X = Eigen::Matrix<double, 12, 1>::Zero();
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  const double h = 1e-5;
  for (int k = 0; k < 60000; ++k) {
    const double t = k * h;
    const auto s = sc.step(t, x(0), x(2));
    x += h * plant.derivative(x, s.ctrl.u);
    X += h * loop.derivative(t, X);
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x(i), X(i), 1e-12 + 1e-9 * std::abs(X(i))) << i;
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(sc.state()(i), X(4 + i), 1e-9 + 1e-7 * std::abs(X(4 + i))) << i;
  EXPECT_GT(std::abs(x(2)), 1e-3);
}

// α·Γ̃ (adrc/paper_adrc.hpp, gamma_scale): before Γ̃ is fed forward the loop does not depend on
// α, so every state is the same and the Γ̃ filter's states are exactly α times the α = 1 ones
// (the filter is linear and starts at rest); afterwards the continuous and the sampled paths
// still agree, so both consume the same scaled estimate.
TEST(PaperAdrc, GammaScaleScalesTheFedForwardEstimateOnly) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Sign, 0.0});
  c.schedule = {0.3, 0.45};
  adrc::ClosedLoopConfig<double> a = c;
  a.gamma_scale = 0.6;
  const adrc::ClosedLoop<double> l1(c), l6(a);
  using CL = adrc::ClosedLoop<double>;
  CL::State X1 = CL::State::Zero(), X6 = CL::State::Zero();
  const double h = 1e-5;
  for (int k = 0; k < 29000; ++k) {  // to 0.29 s < gamma_on
    X1 += h * l1.derivative(k * h, X1);
    X6 += h * l6.derivative(k * h, X6);
  }
  ASSERT_GT(std::abs(X1(CL::kGamma)), 1e-3);
  for (int i = 0; i < 12; ++i) {
    const double want = (i == CL::kGamma || i == CL::kGammaDot) ? 0.6 * X1(i) : X1(i);
    EXPECT_NEAR(X6(i), want, 1e-12 * (1 + std::abs(want))) << i;
  }
  // After gamma_on the trajectories part (α changes the loop), and the sampled form at Ts = h
  // with explicit Euler still equals the continuous loop under Euler, as for α = 1.
  adrc::SampledController<double> sc(a, h);
  const adrc::TwoMassPlant<double> plant(a.nominal, a.truth);
  CL::State X = CL::State::Zero();
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  for (int k = 0; k < 60000; ++k) {
    const auto st = sc.step(k * h, x(0), x(2));
    x += h * plant.derivative(x, st.ctrl.u);
    X += h * l6.derivative(k * h, X);
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x(i), X(i), 1e-12 + 1e-9 * std::abs(X(i))) << i;
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(sc.state()(i), X(4 + i), 1e-9 + 1e-7 * std::abs(X(4 + i))) << i;
  X1 = CL::State::Zero();
  for (int k = 0; k < 60000; ++k) X1 += h * l1.derivative(k * h, X1);
  EXPECT_GT(std::abs(X1(CL::kX3) - X(CL::kX3)), 1e-7);  // α acts once Γ̃ is fed forward
  // The implicit sampled form scales its multiplier the same way.
  adrc::SampledController<double> i1(c, 8.84e-4, adrc::SampledDiscretization::Implicit),
      i6(a, 8.84e-4, adrc::SampledDiscretization::Implicit);
  x = Eigen::Vector4d::Zero();
  for (int k = 0; k < 300; ++k) {  // to 0.265 s < gamma_on, on the same measurements
    const double t = k * 8.84e-4;
    const auto s1 = i1.step(t, x(0), x(2));
    const auto s6 = i6.step(t, x(0), x(2));
    EXPECT_DOUBLE_EQ(s6.ctrl.u, s1.ctrl.u);
    for (int j = 0; j < 40; ++j) x += 8.84e-4 / 40 * plant.derivative(x, s1.ctrl.u);
  }
  EXPECT_NEAR(i6.state()(6), 0.6 * i1.state()(6), 1e-12 * (1 + std::abs(i1.state()(6))));
  // α outside [0, 1] or NaN is named.
  for (double bad : {-0.1, 1.5, std::nan("")}) {
    a.gamma_scale = bad;
    try {
      const adrc::ClosedLoop<double> l(a);
      ADD_FAILURE() << bad;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("PaperAdrc.gamma_scale"), std::string::npos) << e.what();
    }
  }
}

TEST(SampledController, RejectsBadSampleTime) {
  try {
    adrc::SampledController<double>({}, 0.0);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SampledController.ts = 0: sample time [s] must be > 0 and finite");
  }
}

// The implicit and explicit schemes are two discretizations of the same continuous loop: as
// Ts → 0 their trajectories converge to each other (both are first order), on the asymmetric
// set with a mismatched plant (integrated by RK4 with the control held over the sample).
/// The asymmetric set with the exact sign and super-twisting gains λx = lambda, λe = 1.3·lambda
/// (two different gains; 0: the paper's observers).
adrc::ClosedLoopConfig<double> sign_config(double lambda) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Sign, 0.0});
  c.observer.lambda_e = 1.3 * lambda;
  c.observer.lambda_x = lambda;
  return c;
}

double implicit_vs_explicit(double h, double lambda = 0.0) {
  const adrc::ClosedLoopConfig<double> c = sign_config(lambda);
  adrc::SampledController<double> imp(c, h, adrc::SampledDiscretization::Implicit);
  adrc::SampledController<double> exp(c, h, adrc::SampledDiscretization::Euler);
  const adrc::TwoMassPlant<double> plant(c.nominal, c.truth);
  Eigen::Vector4d xi = Eigen::Vector4d::Zero(), xe = xi;
  auto rk4 = [&](Eigen::Vector4d& x, double u) {
    const auto k1 = plant.derivative(x, u);
    const auto k2 = plant.derivative(x + h / 2 * k1, u);
    const auto k3 = plant.derivative(x + h / 2 * k2, u);
    const auto k4 = plant.derivative(x + h * k3, u);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  double worst = 0;
  const long n = std::lround(0.5 / h);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    rk4(xi, imp.step(t, xi(0), xi(2)).ctrl.u);
    rk4(xe, exp.step(t, xe(0), xe(2)).ctrl.u);
    worst = std::max(worst, std::abs(xi(2) - xe(2)));
  }
  EXPECT_GT(std::abs(xi(2)), 1e-3);  // non-trivial motion
  return worst;
}

TEST(SampledController, ImplicitAndExplicitConvergeAsTsShrinks) {
  const double coarse = implicit_vs_explicit(1e-4), mid = implicit_vs_explicit(1e-5),
               fine = implicit_vs_explicit(1e-6);
  std::printf("implicit - explicit, max |x3| difference: %.3g %.3g %.3g m\n", coarse, mid, fine);
  EXPECT_LT(mid, 0.3 * coarse);
  EXPECT_LT(fine, 0.3 * mid);
  EXPECT_LT(fine, 1e-6);  // against x3 of several mm
}

TEST(SampledController, ImplicitAndExplicitSuperTwistingConvergeAsTsShrinks) {
  const double coarse = implicit_vs_explicit(1e-4, 3.198), mid = implicit_vs_explicit(1e-5, 3.198),
               fine = implicit_vs_explicit(1e-6, 3.198);
  std::printf("super-twisting implicit - explicit, max |x3| difference: %.3g %.3g %.3g m\n", coarse, mid, fine);
  EXPECT_LT(mid, 0.3 * coarse);
  EXPECT_LT(fine, 0.3 * mid);
  EXPECT_LT(fine, 1e-6);
  // And λ acts: the trajectories differ from λ = 0's by more than the discretization error.
  const adrc::ClosedLoopConfig<double> c = sign_config(3.198);
  adrc::SampledController<double> plain(sign_config(0.0), 1e-5, adrc::SampledDiscretization::Implicit);
  adrc::SampledController<double> st(c, 1e-5, adrc::SampledDiscretization::Implicit);
  const adrc::TwoMassPlant<double> plant(c.nominal, c.truth);
  Eigen::Vector4d xp = Eigen::Vector4d::Zero(), xs = xp;
  double diff = 0;
  for (long k = 0; k < 50000; ++k) {
    const double t = static_cast<double>(k) * 1e-5;
    xp += 1e-5 * plant.derivative(xp, plain.step(t, xp(0), xp(2)).ctrl.u);
    xs += 1e-5 * plant.derivative(xs, st.step(t, xs(0), xs(2)).ctrl.u);
    diff = std::max(diff, std::abs(xp(2) - xs(2)));
  }
  EXPECT_GT(diff, 10 * fine);
}

TEST(SampledController, ImplicitNeedsTheExactSign) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-5});
  try {
    adrc::SampledController<double>(c, 1e-3, adrc::SampledDiscretization::Implicit);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exact sign"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("phi.kind = tanh"), std::string::npos) << e.what();  // named, not a number
  }
  c.phi = {adrc::Switching::BoundaryLayer, 4.4e-6};  // the improved design's layer on the emulations
  EXPECT_THROW(adrc::SampledController<double>(c, 1e-3, adrc::SampledDiscretization::Implicit), adrc::invalid_argument);
  c.phi = {adrc::Switching::Sign, 0.0};
  EXPECT_NO_THROW(adrc::SampledController<double>(c, 1e-3, adrc::SampledDiscretization::Implicit));
  c.observer.lambda_x = 3.0;  // super-twisting is discretized implicitly too
  EXPECT_NO_THROW(adrc::SampledController<double>(c, 1e-3, adrc::SampledDiscretization::Implicit));
}

}  // namespace
