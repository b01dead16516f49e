// Tests of adrc/sampled_controller.hpp: the order of operations within a sample, and that the
// sampled controller with Euler on a plant integrated by Euler at the same Ts reproduces the
// continuous closed loop integrated by Euler (the same arithmetic, assembled differently).
#include "adrc/sampled_controller.hpp"

#include <gtest/gtest.h>

#include "adrc/closed_loop.hpp"

namespace {

TEST(SampledController, ControlUsesEstimatesFromBeforeTheSample) {
  adrc::ClosedLoopConfig<double> c;
  c.phi = {adrc::Switching::Sign, 0.0};
  c.schedule = {0.0, 0.0};  // both compensations on
  adrc::SampledController<double> sc(c, 1e-5);
  adrc::SampledController<double>::State z;
  z << 1e-4, 2e-3, 3e-3, -1e-2, 0.05, 0.0, -0.03, 0.0;
  sc.reset(z);
  const double y1 = 0.002, y2 = 0.003;
  // Expected u from (35)/(36) with the estimates z (not the updated ones).
  const adrc::CascadedController<double> ctl(c.nominal, c.gains);
  adrc::ControllerInput<double> in;
  in.ref = adrc::SineReference<double>()(0.5);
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
  adrc::ClosedLoopConfig<double> c;
  c.phi = {adrc::Switching::Sign, 0.0};
  c.schedule = {0.2, 0.4};
  const adrc::ClosedLoop<double> loop(c);
  adrc::SampledController<double> sc(c, 1e-5);
  const adrc::TwoMassPlant<double> plant(c.nominal);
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

TEST(SampledController, RejectsBadSampleTime) {
  try {
    adrc::SampledController<double>({}, 0.0);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SampledController.ts = 0: sample time [s] must be > 0 and finite");
  }
}

}  // namespace
