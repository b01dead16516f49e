// Every core class instantiated with float, checked against the double instantiation on the
// same inputs (relative agreement at float precision), so that float users get the same model.
#include <gtest/gtest.h>

#include <cmath>

#include "adrc/adrc.hpp"

namespace {

template <typename A, typename B>
void expect_close(const A& f, const B& d, double rel, const char* what) {
  for (int i = 0; i < d.size(); ++i)
    EXPECT_NEAR(double(f(i)), d(i), rel * (std::abs(d(i)) + 1e-3 * d.cwiseAbs().maxCoeff()))
        << what << "[" << i << "]";
}

TEST(Float, ClosedLoopDerivativeMatchesDouble) {
  for (bool pulse : {false, true}) {
    adrc::ClosedLoopConfig<double> cd;
    cd.phi = {adrc::Switching::BoundaryLayer, 1e-4};
    if (pulse) cd.reference = adrc::PulseReference<double>();
    const adrc::ClosedLoop<double> ld(cd);
    const adrc::ClosedLoop<float> lf = ld.cast<float>();
    Eigen::Matrix<double, 12, 1> X;
    X << 1e-3, -2e-3, 3e-3, 1e-2, 1e-4, 2e-3, 2.9e-3, 1.1e-2, 0.05, 0.3, -0.07, 1.0;
    for (double t : {1.0, 25.0, 45.0}) {
      const auto fd = ld.derivative(t, X);
      const auto ff = lf.derivative(float(t), X.cast<float>());
      expect_close(ff, fd, 2e-3, "closed loop");
    }
  }
}

TEST(Float, ComponentsMatchDouble) {
  const adrc::PlantParameters<double> p;
  const adrc::TwoMassPlant<double> pd(p);
  const adrc::TwoMassPlant<float> pf = pd.cast<float>();
  const Eigen::Vector4d x(0.01, 0.02, 0.015, -0.03);
  expect_close(pf.derivative(x.cast<float>(), 1.0f), pd.derivative(x, 1.0), 1e-4, "plant");

  const adrc::CascadedController<double> cd;
  const adrc::CascadedController<float> cf = cd.cast<float>();
  adrc::ControllerInput<double> in;
  in.ref = adrc::SineReference<double>()(0.7);
  in.y1 = 0.004;
  in.y2 = 0.006;
  in.x4_hat = 0.01;
  adrc::ControllerInput<float> inf;
  inf.ref = adrc::SineReference<float>()(0.7f);
  inf.y1 = 0.004f;
  inf.y2 = 0.006f;
  inf.x4_hat = 0.01f;
  EXPECT_NEAR(cf.compute(inf, {}).u, cd.compute(in, {}).u, 1e-4 * std::abs(cd.compute(in, {}).u));

  adrc::PlayOperator<float> play(0.002f);
  EXPECT_FLOAT_EQ(play.update(0.005f), 0.004f);
  EXPECT_FLOAT_EQ(play.update(0.0045f), 0.004f);

  const adrc::SmoothPulseReference<float> sp;
  EXPECT_NEAR(sp(0.25f).r, adrc::SmoothPulseReference<double>()(0.25).r, 1e-7);

  const adrc::DiscreteButterworthLowPass2<float> zf({50.0f}, 1e-3f);
  const adrc::DiscreteButterworthLowPass2<double> zd({50.0}, 1e-3);
  expect_close(zf.Ad().reshaped(), zd.Ad().reshaped(), 1e-5, "ZOH Ad");

  adrc::ClosedLoopConfig<float> c;
  c.phi = {adrc::Switching::Sign, 0.0f};
  adrc::SampledController<float> sc(c, 1e-5f);
  EXPECT_TRUE(std::isfinite(sc.step(0.1f, 0.001f, 0.002f).ctrl.u));

  const adrc::IdealController<float> ideal(pf);
  const auto o = ideal.compute(Eigen::Vector4f(0.02f, 0.0f, 0.0f, 0.0f), {});
  EXPECT_NEAR(o.solvability, 1.0f, 1e-5f);
}

}  // namespace
