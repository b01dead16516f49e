// Tests of adrc/cascade_analysis.hpp: the state matrix's eigenvalues are the roots of the
// hand-derived characteristic polynomial, and the default gains are stable.
#include "adrc/cascade_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "asymmetric.hpp"

namespace {

// Coefficients of ∏(s − λi), highest power first.
Eigen::Matrix<double, 5, 1> poly_from_roots(const Eigen::Vector4cd& r) {
  Eigen::Matrix<std::complex<double>, 5, 1> c = Eigen::Matrix<std::complex<double>, 5, 1>::Zero();
  c(0) = 1.0;
  for (int k = 0; k < 4; ++k)
    for (int i = k + 1; i >= 1; --i) c(i) -= r(k) * c(i - 1);
  return c.real();
}

TEST(CascadeAnalysis, EigenvaluesAreRootsOfTheHandDerivedPolynomial) {
  // Asymmetric plant and outer gains (m1 ≠ m2, k1 ≠ k2, b1 ≠ b2; kp1, kd1 not the paper's), so
  // that a swapped coefficient in cascade_analysis.hpp changes the polynomial.
  const adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  for (auto [kp2, kd2] : {std::pair{6900.0, 163.0}, {400.0, 5.0}, {0.0, 20.0}}) {
    adrc::ControllerGains<double> g = adrc_test::asymmetric_gains();
    g.kp2 = kp2;
    g.kd2 = kd2;
    const double kap = p.k2 / p.m2, b2 = p.b2 / p.m2, b1 = p.b1 / p.m1;
    const double K = (p.k1 + p.k2) / p.m1 + kp2;
    // (s² + β2 s + κ)(s² + (β1+kd2) s + K) + (kd2 s + K)(kd1 s + kp1)
    const double a1 = b1 + kd2;
    Eigen::Matrix<double, 5, 1> expect;
    expect << 1.0, a1 + b2, K + b2 * a1 + kap + kd2 * g.kd1, b2 * K + kap * a1 + kd2 * g.kp1 + K * g.kd1,
        kap * K + K * g.kp1;
    const auto got = poly_from_roots(adrc::cascade_poles(p, g).closed_loop);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(got(i), expect(i), 1e-9 * std::abs(expect(i)) + 1e-9) << i;
  }
}

// A property of the paper's plant with our default kp2, kd2 (docs/model.md), so the paper's
// values here.
TEST(CascadeAnalysis, DefaultsAreStableAndInnerIsFiveTimesFaster) {
  const adrc::PlantParameters<double> p;
  const adrc::ControllerGains<double> g;
  const auto r = adrc::cascade_poles(p, g);
  EXPECT_LT(r.max_real(), 0.0);
  // ωn = √(λ1·λ2), ζ = −(λ1 + λ2)/(2ωn) for each quadratic.
  const double wn_outer = std::sqrt(std::abs(r.outer(0) * r.outer(1)));
  const double wn_inner = std::sqrt(std::abs(r.inner(0) * r.inner(1)));
  EXPECT_NEAR(wn_inner / wn_outer, 5.0, 0.001);
  EXPECT_NEAR(-(r.inner(0) + r.inner(1)).real() / (2 * wn_inner), 1.0, 1e-3);
  // kd2 = 0 is never stable for this cascade (see docs/model.md).
  adrc::ControllerGains<double> g0;
  g0.kd2 = 0.0;
  EXPECT_GT(adrc::cascade_poles(p, g0).max_real(), 0.0);
}

// As Ts → 0 the sampled inner loop's two slow eigenvalues are exp(λ·Ts) with λ the roots of
// (23), s² + (b1/m1 + kd2)s + (k1+k2)/m1 + kp2 (asymmetric plant and gains).
TEST(CascadeAnalysis, SampledInnerLoopTendsToTheContinuousOneAsTsShrinks) {
  const adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  const adrc::ControllerGains<double> g = adrc_test::asymmetric_gains();
  const Eigen::Vector2cd cont =
      adrc::quadratic_roots(1.52 / 0.55 + 163.0, (131.0 + 69.5) / 0.55 + 6900.0);  // literal numbers
  std::vector<double> err;  // largest |log(λ)/Ts − root| / |root|
  for (double ts : {1e-4, 1e-5, 1e-6}) {
    const auto r = adrc::sampled_inner_loop(p, g, ts);
    std::vector<std::complex<double>> slow;
    for (int i = 0; i < 4; ++i)
      if (std::abs(r.eigenvalues(i)) > 0.5) slow.push_back(std::log(r.eigenvalues(i)) / ts);
    ASSERT_EQ(slow.size(), 2u) << "Ts = " << ts;
    double worst = 0;
    for (int k = 0; k < 2; ++k) {
      double best = 1e300;
      for (const auto& z : slow) best = std::min(best, std::abs(z - cont(k)) / std::abs(cont(k)));
      worst = std::max(worst, best);
    }
    err.push_back(worst);
    EXPECT_LT(r.spectral_radius, 1.0);
  }
  // First-order convergence (the delayed difference): a tenth of Ts, a tenth of the error.
  EXPECT_LT(err[1], 0.13 * err[0]);
  EXPECT_LT(err[2], 0.11 * err[1]);
  EXPECT_LT(err[2], 1e-3);
}

// The paper's plant and gains: stable at the ECP's 0.884 ms, unstable at its 4.42 ms (the
// oscillation the sample-rate sweep shows, docs/sample_rate.md), kd2·Ts = 0.15 and 0.77.
TEST(CascadeAnalysis, SampledInnerLoopOfThePaperGainsAtTheEcpRates) {
  const adrc::PlantParameters<double> p;
  const adrc::ControllerGains<double> g;
  EXPECT_LT(adrc::sampled_inner_loop(p, g, 8.84e-4).spectral_radius, 0.96);
  const auto slow = adrc::sampled_inner_loop(p, g, 4.42e-3);
  EXPECT_GT(slow.spectral_radius, 1.0);
  EXPECT_GT(slow.dominant_frequency_hz, 10.0);
  EXPECT_THROW(adrc::sampled_inner_loop(p, g, 0.0), adrc::invalid_argument);
}

// The rule for a sample time (inner_gains_for_sample_time), checked by properties against an
// independent coarse scan written here (asymmetric plant and gains, ζ2 = 0.973, not 1).
TEST(CascadeAnalysis, InnerGainsForASampleTimeAreTheLeastRadiusOfTheFamily) {
  const adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  const adrc::ControllerGains<double> g = adrc_test::asymmetric_gains();
  const double k12 = (131.0 + 69.5) / 0.55, b1 = 1.52 / 0.55;  // literal numbers
  const double w_given = std::sqrt(k12 + 6900.0), zeta = (b1 + 163.0) / (2.0 * w_given);
  const double ts = 4.42e-3;
  const auto r = adrc::inner_gains_for_sample_time(p, g, ts);
  ASSERT_GT(r.given_spectral_radius, 1.0);  // the continuous rule's gains are unstable here
  EXPECT_FALSE(r.unchanged);
  EXPECT_LT(r.spectral_radius, 0.95);
  EXPECT_NEAR(r.spectral_radius, adrc::sampled_inner_loop(p, r.gains, ts).spectral_radius, 1e-15);
  EXPECT_NEAR(r.zeta2, zeta, 1e-12);
  // (23) inverted: the chosen ωn2 and the given ζ2 give back kp2 and kd2.
  EXPECT_NEAR(r.gains.kp2, r.omega_n2 * r.omega_n2 - k12, 1e-9 * r.gains.kp2);
  EXPECT_NEAR(r.gains.kd2, 2.0 * zeta * r.omega_n2 - b1, 1e-9 * r.gains.kd2);
  EXPECT_LT(r.omega_n2, w_given);
  // The outer gains are left alone.
  EXPECT_EQ(r.gains.kp1, g.kp1);
  EXPECT_EQ(r.gains.kd1, g.kd1);
  // No point of an independent 300-point linear scan of the same family is better by more than
  // the fine grid's resolution allows.
  double best = 1e300;
  for (int i = 0; i <= 300; ++i) {
    const double w = std::sqrt(k12) + (w_given - std::sqrt(k12)) * i / 300.0;
    adrc::ControllerGains<double> h = g;
    h.kp2 = std::max(0.0, w * w - k12);
    h.kd2 = 2.0 * zeta * w - b1;
    best = std::min(best, adrc::sampled_inner_loop(p, h, ts).spectral_radius);
  }
  EXPECT_LE(r.spectral_radius, best + 1e-3);
}

// Where the continuous rule's ωn2 is already the best of the family (small Ts), the gains come
// back unchanged; bad input is refused by name.
TEST(CascadeAnalysis, InnerGainsForASampleTimeKeepTheGainsWhereTheyAreBest) {
  const adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();
  const adrc::ControllerGains<double> g = adrc_test::asymmetric_gains();
  const auto r = adrc::inner_gains_for_sample_time(p, g, 1e-5);
  EXPECT_TRUE(r.unchanged);
  EXPECT_EQ(r.gains.kp2, g.kp2);
  EXPECT_EQ(r.gains.kd2, g.kd2);
  EXPECT_EQ(r.spectral_radius, r.given_spectral_radius);
  // The paper's gains at the ECP's 4.42 ms: the rule gives a stable inner loop.
  const auto paper = adrc::inner_gains_for_sample_time(adrc::PlantParameters<double>{}, adrc::ControllerGains<double>{}, 4.42e-3);
  EXPECT_GT(paper.given_spectral_radius, 1.0);
  EXPECT_LT(paper.spectral_radius, 0.9);
  try {
    (void)adrc::inner_gains_for_sample_time(p, g, 0.0);
    ADD_FAILURE() << "ts = 0 accepted";
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ts"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)adrc::inner_gains_for_sample_time(p, g, std::nan("")), adrc::invalid_argument);
}

}  // namespace
