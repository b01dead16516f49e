// Tests of adrc/butterworth.hpp against the analytic properties of eq. (34), and of its
// first-order option against those of ωc/(s + ωc).
#include "adrc/butterworth.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <cmath>

#include "adrc/paper_adrc.hpp"
#include "eigen_gtest.hpp"

namespace {

using adrc::ButterworthLowPass2;
using adrc::ButterworthParameters;
using adrc::DiscreteButterworthLowPass2;
using adrc::Discretization;

template <typename T>
class ButterworthTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ButterworthTest, Scalars);

// H(jω) = C (jωI − A)⁻¹ B from the state-space matrices.
template <typename S>
std::complex<double> continuous_response(const ButterworthLowPass2<S>& f, double w) {
  const Eigen::Matrix2cd A = f.A().template cast<double>().template cast<std::complex<double>>();
  const Eigen::Vector2cd B = f.B().template cast<double>().template cast<std::complex<double>>();
  const Eigen::Matrix2cd M = std::complex<double>(0, w) * Eigen::Matrix2cd::Identity() - A;
  return (M.inverse() * B)(0);
}

TYPED_TEST(ButterworthTest, DcGainOneAndMinus3dBAtCutoff) {
  using S = TypeParam;
  const ButterworthLowPass2<S> f(ButterworthParameters<S>{S(50)});
  const double tol = std::is_same_v<S, float> ? 1e-6 : 1e-12;
  EXPECT_NEAR(std::abs(continuous_response(f, 0.0)), 1.0, tol);
  EXPECT_NEAR(std::abs(continuous_response(f, 50.0)), 1.0 / std::sqrt(2.0), tol);
  // Butterworth: |H|² = 1/(1 + (ω/ωc)⁴) everywhere.
  for (double w : {5.0, 20.0, 100.0, 400.0})
    EXPECT_NEAR(std::norm(continuous_response(f, w)), 1.0 / (1.0 + std::pow(w / 50.0, 4)), tol);
}

// One classical RK4 step of filter f over h [s] under the held input w.
Eigen::Vector2d rk4_step(const ButterworthLowPass2<double>& f, const Eigen::Vector2d& q, double w, double h) {
  const Eigen::Vector2d k1 = f.derivative(q, w), k2 = f.derivative(q + h / 2 * k1, w),
                        k3 = f.derivative(q + h / 2 * k2, w), k4 = f.derivative(q + h * k3, w);
  return q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

TEST(Butterworth, StepResponseMatchesAnalyticForm) {
  // With ζ = 1/√2: y(t) = 1 − e^{−σt}(cos σt + sin σt), σ = ωc/√2. RK4 at 1e-5 s.
  const double wc = 50.0, sigma = wc / std::sqrt(2.0), h = 1e-5;
  const ButterworthLowPass2<double> f(ButterworthParameters<double>{wc});
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  for (int k = 1; k <= 20000; ++k) {
    q = rk4_step(f, q, 1.0, h);
    if (k % 1000 == 0) {
      const double t = k * h;
      const double y = 1 - std::exp(-sigma * t) * (std::cos(sigma * t) + std::sin(sigma * t));
      EXPECT_NEAR(ButterworthLowPass2<double>::output(q), y, 1e-12) << "t=" << t;
    }
  }
}

TEST(Butterworth, ZohIsExactForHeldInputs) {
  // Discrete ZOH step response equals the analytic continuous one at the sample instants.
  const double wc = 50.0, sigma = wc / std::sqrt(2.0);
  for (double ts : {1e-5, 1e-3, 4.42e-3, 0.05}) {
    const DiscreteButterworthLowPass2<double> f({wc}, ts);
    Eigen::Vector2d q = Eigen::Vector2d::Zero();
    for (int k = 1; k <= 200; ++k) {
      q = f.next(q, 1.0);
      const double t = k * ts;
      const double y = 1 - std::exp(-sigma * t) * (std::cos(sigma * t) + std::sin(sigma * t));
      ASSERT_NEAR(f.output(q, 1.0), y, 1e-12) << "ts=" << ts << " k=" << k;
    }
  }
}

TEST(Butterworth, DiscreteFormsMatchContinuousAtSmallStep) {
  const ButterworthLowPass2<double> c({50.0});
  const double ts = 1e-5;
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  const DiscreteButterworthLowPass2<double> zoh({50.0}, ts);
  // Ad = I + A·Ts + A²Ts²/2 + O(Ts³), Bd = (I·Ts + A·Ts²/2)·B + O(Ts³); with ‖A‖ ≈ 2500 the
  // remainders are below (Ts‖A‖)³/6 ≈ 2.6e-6 and Ts·(Ts‖A‖)²/6·ωc² ≈ 2.6e-6.
  const Eigen::Matrix2d A = c.A();
  EXPECT_EIGEN_NEAR(zoh.Ad(), I + A * ts + A * A * (ts * ts / 2), 3e-6);
  EXPECT_EIGEN_NEAR(zoh.Bd(), (I * ts + A * (ts * ts / 2)) * c.B(), 3e-6);
  const DiscreteButterworthLowPass2<double> tus({50.0}, ts, Discretization::TustinPrewarped);
  EXPECT_EIGEN_NEAR(tus.Ad(), zoh.Ad(), 1e-8);
}

TEST(Butterworth, TustinPrewarpedMatchesAtCutoffAndDc) {
  const double wc = 50.0;
  for (double ts : {1e-4, 4.42e-3, 0.02}) {
    const DiscreteButterworthLowPass2<double> f({wc}, ts, Discretization::TustinPrewarped);
    auto H = [&](double w) {
      const std::complex<double> z = std::exp(std::complex<double>(0, w * ts));
      const Eigen::Matrix2cd M = z * Eigen::Matrix2cd::Identity() - f.Ad().cast<std::complex<double>>();
      return (f.Cd().cast<std::complex<double>>() * M.inverse() * f.Bd().cast<std::complex<double>>())(0) +
             f.Dd();
    };
    EXPECT_NEAR(std::abs(H(0.0)), 1.0, 1e-10) << ts;
    EXPECT_NEAR(std::abs(H(wc)), 1.0 / std::sqrt(2.0), 1e-10) << ts;
  }
}

ButterworthParameters<double> first_order(double wc) { return {wc, 1}; }

TEST(ButterworthFirstOrder, ResponseIsTheFirstOrderLowPass) {
  const double wc = 37.0;
  const ButterworthLowPass2<double> f(first_order(wc));
  for (double w : {0.5, 5.0, 37.0, 100.0, 400.0}) {
    const std::complex<double> h = continuous_response(f, w);
    EXPECT_NEAR(std::norm(h), 1.0 / (1.0 + (w / wc) * (w / wc)), 1e-12) << w;
    EXPECT_NEAR(std::arg(h), -std::atan(w / wc), 1e-12) << w;
  }
}

TEST(ButterworthFirstOrder, StepResponseIsOneMinusTheExponentialAndTheSecondStateStaysZero) {
  const double wc = 37.0, h = 1e-5;
  const ButterworthLowPass2<double> f(first_order(wc));
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  for (int k = 1; k <= 20000; ++k) {
    q = rk4_step(f, q, 1.0, h);
    if (k % 1000 == 0) {
      EXPECT_NEAR(q(0), 1 - std::exp(-wc * k * h), 1e-12) << k;
      EXPECT_EQ(q(1), 0.0);
    }
  }
}

TEST(ButterworthFirstOrder, ZohIsExactForHeldInputsAndTustinMatchesAtCutoff) {
  const double wc = 37.0;
  for (double ts : {1e-5, 1e-3, 4.42e-3, 0.05}) {
    const DiscreteButterworthLowPass2<double> f(first_order(wc), ts);
    Eigen::Vector2d q = Eigen::Vector2d::Zero();
    for (int k = 1; k <= 200; ++k) {
      q = f.next(q, 1.0);
      ASSERT_NEAR(f.output(q, 1.0), 1 - std::exp(-wc * k * ts), 1e-12) << "ts=" << ts << " k=" << k;
      ASSERT_EQ(q(1), 0.0);
    }
    const DiscreteButterworthLowPass2<double> t(first_order(wc), ts, Discretization::TustinPrewarped);
    auto H = [&](double w) {  // the second state is neither driven nor read: leave it out
      const std::complex<double> z = std::exp(std::complex<double>(0, w * ts));
      return t.Cd()(0) * t.Bd()(0) / (z - t.Ad()(0, 0)) + t.Dd();
    };
    EXPECT_EQ(t.Bd()(1), 0.0);
    EXPECT_EQ(t.Cd()(1), 0.0);
    EXPECT_NEAR(std::abs(H(0.0)), 1.0, 1e-10) << ts;
    EXPECT_NEAR(std::abs(H(wc)), 1.0 / std::sqrt(2.0), 1e-10) << ts;
  }
}

TEST(ButterworthFirstOrder, ThePaperControllerKeepsTheOrderThroughCastAndTheGammaFilter) {
  const adrc::PaperAdrc<double> a({}, {}, {}, first_order(41.0), {adrc::Switching::Tanh, 1e-5}, {}, {}, 1.0, 0.3);
  EXPECT_EQ(a.filter().order(), 1);
  EXPECT_EQ(a.gamma_filter().order(), 1);
  EXPECT_DOUBLE_EQ(a.gamma_filter().omega_c(), 0.3 * 41.0);
  const auto c = a.cast<double>();
  EXPECT_EQ(c.filter().order(), 1);
  EXPECT_EQ(c.gamma_filter().order(), 1);
}

TEST(Butterworth, RejectsBadParameters) {
  EXPECT_THROW(ButterworthLowPass2<double>({0.0}), adrc::invalid_argument);
  for (int order : {0, 3}) {
    try {
      ButterworthLowPass2<double>({50.0, order});
      ADD_FAILURE() << order;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("ButterworthParameters.order"), std::string::npos) << e.what();
    }
  }
  try {
    DiscreteButterworthLowPass2<double>({50.0}, -1e-3);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "DiscreteButterworthLowPass2.ts = -0.001: sample time [s] must be > 0 and finite");
  }
}

}  // namespace
