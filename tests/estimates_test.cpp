// Closed-loop estimate tests: the observers (27)/(28) and the filters (34) inside the assembled
// loop, against the true signals the recorder computes (adrc/sim/recorder.hpp), on the
// asymmetric parameter set with a mismatched true plant (tests/asymmetric.hpp).
//
// What the theory promises (adrc/sliding_mode_observer.hpp, eqs. (29)–(33)), for an observer
// with gains l1 [1/s], l2 [1/s²], c [m/s²], the switching function tanh(e/ε) and an unknown input
// w with |w| < c:
//  - position: on the sliding manifold c·tanh(e/ε) = w_eq, so |y − ŷ| ≤ ε·atanh(max|w|/c);
//  - velocity: ė = (v − v̂) − l1·e, so |v − v̂| ≤ l1·|e| + |ė|, where |ė| ≤ ε·max|ẇ|/(c − max|w|)
//    differentiates the manifold condition (d/dt atanh(w/c) = ẇ/(c·(1 − (w/c)²)));
//  - disturbance: the injection equals w_eq = w on the manifold, so the filtered injection Γ̃
//    (or Ψ̃) equals the *same* Butterworth filter applied to the true Γ (Ψ). The test filters the
//    recorded truth with its own RK4 integration of (34) (not the library's filter class).
// The windows start 1 s after t = 0 and 0.5 s after each compensation switch (and, on the
// pulse, after each edge, where ẍ1r makes |Ψ| exceed c3 and the observer leaves the manifold —
// checked, not assumed, by the premise |w| < 0.9·c below): the slowest
// estimation transient is the filter's, 1/(ζωc) = 1/(0.707·42) ≈ 34 ms, and the observer's
// reaching phase ~ max|e(0)|/(c − |w|) is shorter; 0.5 s leaves > 10 time constants. Each
// bound is the formula's value times 2 (the margin for the terms the first-order argument
// drops), and 1.2 for the positions, where the manifold condition is exact to first order
// (measured: the position errors equal ε·atanh(max|w|/c) to 3 digits).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "adrc/sim/recorder.hpp"
#include "adrc/sim/simulate.hpp"
#include "asymmetric.hpp"

namespace {

using adrc::sim::Row;

constexpr double kEps = 1e-5;   // boundary layer [m]
constexpr double kDt = 1e-4;    // output step [s]
constexpr double kOmegaC = 42;  // the asymmetric set's Butterworth cut-off [rad/s]

std::vector<Row> run_asymmetric(bool pulse) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, kEps});
  c.schedule = {4.0, 8.0};
  if (pulse) c.reference = adrc::SmoothPulseReference<double>(0.006, 4.0, 0.2);
  const adrc::ClosedLoop<double> loop(c);
  adrc::sim::Recorder rec(loop);
  adrc::sim::SimulationOptions opt;
  opt.t_final = 12.0;
  opt.output_dt = kDt;
  adrc::sim::simulate_cvode(loop, adrc::sim::State12::Zero(), opt, adrc::sim::CvodeOptions{},
                            adrc::sim::SampleFn12([&](double t, const adrc::sim::State12& x) { rec.sample(t, x); }));
  return rec.rows();
}

using Get = double (*)(const Row&);

bool g_pulse = false;  // the pulse run also skips 0.5 s after each edge (every 2 s)

bool in_window(double t) {
  if (g_pulse && std::fmod(t, 2.0) < 0.5) return false;
  return t >= 1.0 && !(t >= 4.0 && t < 4.5) && !(t >= 8.0 && t < 8.5);
}

// The true signal w(t) through (34), H(s) = ωc²/(s² + √2·ωc·s + ωc²), from rest at t = 0,
// by RK4 with w interpolated linearly between the recorded samples.
std::vector<double> butterworth_of(const std::vector<Row>& rows, Get w) {
  std::vector<double> out(rows.size(), 0.0);
  double q = 0, qd = 0;
  auto f = [](double q_, double qd_, double in, double& dq, double& dqd) {
    dq = qd_;
    dqd = kOmegaC * kOmegaC * (in - q_) - std::sqrt(2.0) * kOmegaC * qd_;
  };
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    out[k] = q;
    const double h = rows[k + 1].t - rows[k].t, w0 = w(rows[k]), w1 = w(rows[k + 1]);
    double a1, b1, a2, b2, a3, b3, a4, b4;
    f(q, qd, w0, a1, b1);
    f(q + h / 2 * a1, qd + h / 2 * b1, (w0 + w1) / 2, a2, b2);
    f(q + h / 2 * a2, qd + h / 2 * b2, (w0 + w1) / 2, a3, b3);
    f(q + h * a3, qd + h * b3, w1, a4, b4);
    q += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    qd += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4);
  }
  out.back() = q;
  return out;
}

struct ObserverCheck {
  double max_pos, max_vel, max_w, max_wdot;  // in the windows
};

// Largest |y − ŷ|, |v − v̂| and the bounds' inputs max|w|, max|ẇ| (central differences).
ObserverCheck measure(const std::vector<Row>& rows, Get y, Get yhat, Get v, Get vhat, Get w) {
  ObserverCheck m{0, 0, 0, 0};
  for (std::size_t k = 1; k + 1 < rows.size(); ++k) {
    const Row& r = rows[k];
    if (!in_window(r.t)) continue;
    m.max_pos = std::max(m.max_pos, std::abs(y(r) - yhat(r)));
    m.max_vel = std::max(m.max_vel, std::abs(v(r) - vhat(r)));
    m.max_w = std::max(m.max_w, std::abs(w(r)));
    m.max_wdot = std::max(m.max_wdot, std::abs(w(rows[k + 1]) - w(rows[k - 1])) / (2 * kDt));
  }
  return m;
}

void check_estimates(bool pulse) {
  g_pulse = pulse;
  const std::vector<Row> rows = run_asymmetric(pulse);
  ASSERT_EQ(rows.size(), 120001u);
  const adrc::ObserverGains<double> g = adrc_test::asymmetric_observer();
  // Observer (28): y = x3, v = x4, w = Γ; gains c4 [1/s], c6 [m/s²].
  const ObserverCheck x = measure(rows, [](const Row& r) { return r.x3; }, [](const Row& r) { return r.x3_hat(); },
                                  [](const Row& r) { return r.x4; }, [](const Row& r) { return r.x4_hat(); },
                                  [](const Row& r) { return r.gamma(); });
  ASSERT_LT(x.max_w, 0.9 * g.c6) << "the test's premise |Γ| < c6 does not hold";
  const double pos_x = kEps * std::atanh(x.max_w / g.c6);
  const double vel_x = g.c4 * pos_x + kEps * x.max_wdot / (g.c6 - x.max_w);
  EXPECT_LT(x.max_pos, 1.2 * pos_x) << "|x3 - x3_hat|";
  EXPECT_LT(x.max_vel, 2 * vel_x) << "|x4 - x4_hat|";
  // Observer (27): y = e3, v = e4, w = Ψ; gains c1, c3.
  const ObserverCheck e = measure(rows, [](const Row& r) { return r.e3; }, [](const Row& r) { return r.e3_hat(); },
                                  [](const Row& r) { return r.e4(); }, [](const Row& r) { return r.e4_hat(); },
                                  [](const Row& r) { return r.psi(); });
  ASSERT_LT(e.max_w, 0.9 * g.c3) << "the test's premise |Psi| < c3 does not hold";
  const double pos_e = kEps * std::atanh(e.max_w / g.c3);
  const double vel_e = g.c1 * pos_e + kEps * e.max_wdot / (g.c3 - e.max_w);
  EXPECT_LT(e.max_pos, 1.2 * pos_e) << "|e3 - e3_hat|";
  EXPECT_LT(e.max_vel, 2 * vel_e) << "|e4 - e4_hat|";
  // Γ̃, Ψ̃ against the filtered truth. Off the manifold by at most the velocity error's rate:
  // the injection differs from w_eq by d/dt(v − v̂) + a·(v − v̂) + l2·e, whose filtered size is
  // ~0.2 % of max|w| here (measured); the bound is 1 % of max|w| (and it is not vacuous: the filter's
  // lag alone, Γ̃ against the unfiltered Γ, is checked to be larger below).
  const std::vector<double> fg = butterworth_of(rows, [](const Row& r) { return r.gamma(); });
  const std::vector<double> fp = butterworth_of(rows, [](const Row& r) { return r.psi(); });
  double err_g = 0, err_p = 0, lag_g = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (!in_window(rows[k].t)) continue;
    err_g = std::max(err_g, std::abs(rows[k].gamma_hat() - fg[k]));
    err_p = std::max(err_p, std::abs(rows[k].psi_hat() - fp[k]));
    lag_g = std::max(lag_g, std::abs(rows[k].gamma_hat() - rows[k].gamma()));
  }
  EXPECT_LT(err_g, 0.01 * x.max_w) << "Gamma_hat vs filtered Gamma (max|Gamma| = " << x.max_w << ")";
  EXPECT_LT(err_p, 0.01 * e.max_w) << "Psi_hat vs filtered Psi (max|Psi| = " << e.max_w << ")";
  EXPECT_GT(lag_g, 2 * err_g) << "the filtered-truth comparison must be tighter than the raw one";
  // Not vacuous: the estimated signals are not zero.
  EXPECT_GT(x.max_w, 1e-2);
  EXPECT_GT(e.max_w, 1e-2);
}

TEST(Estimates, ObserversAndFiltersTrackTheTruthOnTheSine) { check_estimates(false); }
TEST(Estimates, ObserversAndFiltersTrackTheTruthOnThePulse) { check_estimates(true); }

}  // namespace
