// tests/controller_checks.hpp — checks shared by the tests of the controllers of
// adrc/controller_concept.hpp (ladrc_test.cpp, pid_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>

#include "adrc/control_loop.hpp"
#include "asymmetric.hpp"

namespace adrc_test {

/// Coefficients of ∏(s − λi), highest power first.
inline Eigen::VectorXd poly_of_roots(const Eigen::VectorXcd& r) {
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(r.size() + 1);
  c(0) = 1.0;
  for (int k = 0; k < r.size(); ++k)
    for (int i = k + 1; i >= 1; --i) c(i) -= r(k) * c(i - 1);
  return c.real();
}

/// Worst |x3| difference [m] between controller c's sampled form at ts under ZOH and its
/// continuous form, both on the asymmetric plant with the mismatched truth (RK4 at 1e-5 s or
/// ts), over 1 s of a 5 mm / 2 rad/s sine. The sampled form converges to the continuous one as
/// ts → 0 at first order.
template <typename C>
double sampled_vs_continuous(const C& c, double ts) {
  const adrc::TwoMassPlant<double> plant(asymmetric_nominal(), asymmetric_truth());
  const adrc::SineReference<double> ref(0.005, 2.0);
  const adrc::ControlLoop<C> loop(plant, c, ref);
  const auto disc = c.discretize(ts);
  typename adrc::ControlLoop<C>::State X = adrc::ControlLoop<C>::State::Zero();
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  typename C::State z = C::State::Zero();
  const int sub = std::max(1, static_cast<int>(std::lround(ts / 1e-5)));
  const double h = ts / sub;
  double worst = 0;
  const long n = std::lround(1.0 / ts);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * ts;
    const auto s = disc.step(t, z, {x(0), x(2)}, ref(t));
    z = s.next;
    for (int j = 0; j < sub; ++j) {
      const double tj = t + j * h;
      auto fp = [&](const Eigen::Vector4d& xs) { return plant.derivative(xs, s.u); };
      const Eigen::Vector4d a1 = fp(x), a2 = fp(x + h / 2 * a1), a3 = fp(x + h / 2 * a2), a4 = fp(x + h * a3);
      x += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      const auto k1 = loop.derivative(tj, X), k2 = loop.derivative(tj + h / 2, X + h / 2 * k1),
                 k3 = loop.derivative(tj + h / 2, X + h / 2 * k2), k4 = loop.derivative(tj + h, X + h * k3);
      X += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    worst = std::max(worst, std::abs(x(2) - X(2)));
  }
  EXPECT_GT(std::abs(X.template head<4>().cwiseAbs().maxCoeff()), 1e-3);
  return worst;
}

}  // namespace adrc_test
