// Tests of adrc/describing_function.hpp: the Γ̃ loop's L(jω) against a state-space model written
// directly from eqs. (6), (8), (34), (35), (36) (no transfer-function algebra shared), its unit
// DC gain, and the describing functions against the closed form and each other.
#include "adrc/describing_function.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "adrc/saturation.hpp"
#include "asymmetric.hpp"

namespace {

// The linearized loop of the header comment as ẋ = A x + B q, Δx = C x, with
// x = (x1, x2, x3, x4, Γ̃, dΓ̃/dt), built column by column from the right-hand side.
struct LoopStateSpace {
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 1> B;
  Eigen::Matrix<double, 1, 6> C;
};

LoopStateSpace state_space(const adrc::GammaLoop& l) {
  const auto& p = l.plant;
  const auto& g = l.gains;
  const double wc = l.omega_c;
  auto rhs = [&](const Eigen::Matrix<double, 6, 1>& x, double q) {
    const double x1 = x(0), x2 = x(1), x3 = x(2), x4 = x(3), g1 = x(4), g2 = x(5);
    const double x4dot = (-p.k2 * (x3 - x1 - q) - p.b2 * x4) / p.m2;
    const double x1r = -p.m2 / p.k2 * (g.kp1 * x3 + g.kd1 * x4) - p.m2 / p.k2 * g1;
    const double x1r_dot = -p.m2 / p.k2 * (g.kp1 * x4 + g.kd1 * x4dot) - p.m2 / p.k2 * g2;
    const double e3 = x1 - x1r, e3dot = x2 - x1r_dot;
    const double kau = -p.k2 * x3 + (p.k1 + p.k2) * x1r - p.m1 * g.kp2 * e3 - p.m1 * g.kd2 * e3dot;
    Eigen::Matrix<double, 6, 1> f;
    f << x2, (-p.k1 * x1 - p.b1 * x2 + p.k2 * (x3 - x1 - q) + kau) / p.m1, x4, x4dot, g2,
        -wc * wc * g1 - std::sqrt(2.0) * wc * g2 + wc * wc * l.alpha * p.k2 / p.m2 * q;
    return f;
  };
  LoopStateSpace ss;
  for (int j = 0; j < 6; ++j) ss.A.col(j) = rhs(Eigen::Matrix<double, 6, 1>::Unit(j), 0.0);
  ss.B = rhs(Eigen::Matrix<double, 6, 1>::Zero(), 1.0);
  ss.C << -1, 0, 1, 0, 0, 0;
  return ss;
}

std::complex<double> ss_response(const LoopStateSpace& ss, double w) {
  const Eigen::Matrix<std::complex<double>, 6, 6> M =
      std::complex<double>(0, w) * Eigen::Matrix<std::complex<double>, 6, 6>::Identity() - ss.A.cast<std::complex<double>>();
  const Eigen::Matrix<std::complex<double>, 6, 1> x = M.partialPivLu().solve(ss.B.cast<std::complex<double>>());
  return (ss.C.cast<std::complex<double>>() * x)(0);
}

adrc::GammaLoop asymmetric_loop(double wc, double alpha) {
  adrc::GammaLoop l;
  l.plant = adrc_test::asymmetric_nominal();
  l.gains = adrc_test::asymmetric_gains();
  l.omega_c = wc;
  l.alpha = alpha;
  return l;
}

TEST(DescribingFunction, LoopResponseMatchesAStateSpaceModelOfTheEquations) {
  for (double wc : {23.0, 61.0}) {
    for (double alpha : {0.0, 0.37, 1.0}) {
      const adrc::GammaLoop l = asymmetric_loop(wc, alpha);
      const LoopStateSpace ss = state_space(l);
      for (double w : {0.3, 4.1, 17.0, 55.5, 240.0}) {
        const auto a = l.response(w), b = ss_response(ss, w);
        EXPECT_NEAR(std::abs(a - b), 0.0, 1e-9 * std::abs(b)) << "wc " << wc << " alpha " << alpha << " w " << w;
      }
    }
  }
}

TEST(DescribingFunction, UnitDcGainForEveryScaleAndFilter) {
  for (double wc : {7.0, 50.0, 300.0})
    for (double alpha : {0.0, 0.5, 1.0}) {
      const auto l0 = asymmetric_loop(wc, alpha).response(0.0);
      EXPECT_NEAR(l0.real(), 1.0, 1e-12);
      EXPECT_NEAR(l0.imag(), 0.0, 1e-12);
      // and the state-space model agrees at a tiny frequency
      EXPECT_NEAR(std::abs(ss_response(state_space(asymmetric_loop(wc, alpha)), 1e-7) - 1.0), 0.0, 1e-6);
    }
}

TEST(DescribingFunction, CrossingsAreOnTheRealAxisRightOfOne) {
  const adrc::GammaLoop l = asymmetric_loop(50.0, 1.0);
  const LoopStateSpace ss = state_space(l);
  const auto c = adrc::phase_crossings(l);
  ASSERT_FALSE(c.empty());
  for (const auto& x : c) {
    const auto v = ss_response(ss, x.omega);
    EXPECT_NEAR(v.imag(), 0.0, 1e-9);
    EXPECT_NEAR(v.real(), x.gain, 1e-9);
    EXPECT_GT(x.gain, 1.0);
  }
}

TEST(DescribingFunction, ClampClosedFormMatchesQuadratureAndLimits) {
  const double d = 0.007;
  auto clamp = [d](double z) { return adrc::exact_saturation(z, d); };
  for (double A : {0.001, 0.0035, 0.004, 0.01, 0.1}) {
    EXPECT_NEAR(adrc::describing_function(clamp, A, 20000), adrc::clamp_describing_function(A, d), 2e-6) << A;
  }
  EXPECT_DOUBLE_EQ(adrc::clamp_describing_function(0.5 * d, d), 1.0);
  // a ≪ 1: N → (4/π)·(d/2)/A, the describing function of a relay of height d/2
  const double A = 1e3 * d;
  EXPECT_NEAR(adrc::clamp_describing_function(A, d), 4.0 / M_PI * (d / 2) / A, 1e-9);
}

TEST(DescribingFunction, SmoothSatTendsToTheClampAndStaysBelowItsSlope) {
  const double d = 0.003;
  const adrc::SmoothBacklash<double> sharp(d, 1e4 / d), paper(d, 0.0);
  for (double A : {0.002, 0.005, 0.02}) {
    const double n_sharp = adrc::describing_function([&](double z) { return sharp.sat(z); }, A, 20000);
    EXPECT_NEAR(n_sharp, adrc::clamp_describing_function(A, d), 1e-4) << A;
    const double n_paper = adrc::describing_function([&](double z) { return paper.sat(z); }, A);
    EXPECT_LT(n_paper, std::tanh(5.0)) << A;  // slope bound of the paper's ρ = 10/d
    EXPECT_GT(n_paper, 0.0);
  }
}

TEST(DescribingFunction, AmplitudeForGainInvertsTheDescribingFunction) {
  const double d = 0.01;
  auto n = [d](double a) { return adrc::clamp_describing_function(a, d); };
  for (double A0 : {0.0052, 0.008, 0.03}) {
    EXPECT_NEAR(adrc::amplitude_for_gain(n, n(A0), 1e-4 * d, 1e3 * d), A0, 1e-8 * A0);
  }
  EXPECT_THROW(adrc::amplitude_for_gain(n, 1.5, 1e-4, 1.0), std::invalid_argument);
}

TEST(DescribingFunction, BadInputIsNamed) {
  adrc::GammaLoop l;
  l.alpha = 1.2;
  EXPECT_THROW(l.validate(), std::invalid_argument);
  l.alpha = 1.0;
  l.omega_c = 0.0;
  EXPECT_THROW(l.validate(), std::invalid_argument);
  EXPECT_THROW(adrc::GammaLoop{}.response(std::nan("")), std::invalid_argument);
  EXPECT_THROW(adrc::clamp_describing_function(-1.0, 0.01), std::invalid_argument);
}

}  // namespace
