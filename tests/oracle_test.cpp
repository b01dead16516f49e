// An independent oracle for the assembled closed loop (issue: "tests that would catch a wrong
// loop"). oracle_run() below is a second reading of the paper, written from paper.md and
// notes.md in plain doubles, using none of the library's classes: plant (5)–(8) with the smooth
// Sat (4) taken literally, observers (27)/(28), the Butterworth filters (34) on the switching
// terms, the laws (35)/(36) with the compensation switches, explicit Euler with the exact sign
// at Ts = 1e-5 s, as on the paper's dSPACE. Its per-phase bands and max|u| must agree with the
// library's Euler path within 0.5 %, on the four paper runs and on two asymmetric parameter sets
// (m1 ≠ m2, k1 ≠ k2, b1 ≠ b2, c1..c6 all different, a true plant different from the nominal
// one), where a swapped m1/m2, b1/b2 or c3/c6 changes the answer.
//
// Conventions read from the paper (docs/model.md agrees): Δx = x3 − x1; (6) has +k2/m1·Sat and
// (8) −k2/m2·Sat; sign(0) = 0; √2 for the paper's printed 1.4142 in (34), as the library does.
// With 1.4142 literally, every band still agrees within 0.5 %, but max|u| of the Γ̃+Ψ̃ phase of
// fig09 and fig11 moves by 1.1–1.2 %: with the exact sign the chattering loop is that sensitive
// to a 1e-5 relative change of one filter coefficient, so the comparison would test the
// constant, not the wiring.
// the plant integrates the *true* parameters (that is what γ1, γ2 of (6), (8) stand for), the
// observers and laws the nominal ones; r(t) = A·sin(ωt) or a pulse that is `level` on
// [0, T/2) and 0 on [T/2, T). The metrics are restated here too: tracking, max|e1| over the last
// 10 s of each phase; regulation, over the last 1 s of every plateau; max|u| over the phase.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "adrc/sim/paper_runs.hpp"

namespace {

struct OraclePlant {
  double m1, m2, k1, k2, b1, b2, ka, d;
};
struct OracleSetup {
  OraclePlant nominal, truth;
  double kp1, kd1, kp2, kd2;
  double c1, c2, c3, c4, c5, c6;
  double omega_c;
  bool pulse;               // false: A·sin(ω t)
  double amplitude, omega;  // sine [m], [rad/s]
  double level, period;     // pulse [m], [s]
  double gamma_on, psi_on, t_final;
};
struct OraclePhase {
  double band, max_u;
};

double log_cosh(double z) {
  const double a = std::abs(z);
  return a + std::log1p(std::exp(-2.0 * a)) - std::log(2.0);
}
// Eq. (4), literally: Sat(Δx, d) = (log cosh ρ(Δx − d/2) − log cosh ρ(Δx + d/2)) / (2ρ), ρ = 10/d.
double sat4(double dx, double d) {
  const double rho = 10.0 / d;
  return (log_cosh(rho * (dx - d / 2)) - log_cosh(rho * (dx + d / 2))) / (2.0 * rho);
}
double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

std::vector<OraclePhase> oracle_run(const OracleSetup& S) {
  const double ts = 1e-5;
  const long steps = std::lround(S.t_final / ts), stride = 100;  // outputs every 1 ms
  const OraclePlant& N = S.nominal;
  const OraclePlant& T = S.truth;
  double x1 = 0, x2 = 0, x3 = 0, x4 = 0;        // plant
  double e3h = 0, e4h = 0, x3h = 0, x4h = 0;    // observers (27), (28)
  double psi = 0, psid = 0, gam = 0, gamd = 0;  // filters (34): Ψ̃, Γ̃ and their rates
  const double wc2 = S.omega_c * S.omega_c, twz = std::sqrt(2.0) * S.omega_c;
  const double bounds[4] = {0.0, S.gamma_on, S.psi_on, S.t_final};
  OraclePhase out[3] = {{0, 0}, {0, 0}, {0, 0}};
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * ts;
    double r, rd, rdd;
    if (S.pulse) {
      const double half = S.period / 2;
      const long n = static_cast<long>(std::floor(t / half + 1e-9));
      r = (n % 2 == 0) ? S.level : 0.0;
      rd = rdd = 0.0;
    } else {
      r = S.amplitude * std::sin(S.omega * t);
      rd = S.amplitude * S.omega * std::cos(S.omega * t);
      rdd = -S.amplitude * S.omega * S.omega * std::sin(S.omega * t);
    }
    const bool gamma_on = t >= S.gamma_on, psi_on = t >= S.psi_on;
    // (35): x1r from the measured x3 and the estimate x̃4.
    const double e1 = x3 - r, e2h = x4h - rd;
    const double x1r = N.m2 / N.k2 *
                       (N.k2 / N.m2 * r + N.b2 / N.m2 * rd + rdd - (gamma_on ? gam : 0.0) - S.kp1 * e1 - S.kd1 * e2h);
    // (36): u from the measured x1, x3 and the estimate ẽ4.
    const double e3 = x1 - x1r;
    const double u = N.m1 / N.ka *
                     (-N.k2 / N.m1 * x3 + (N.k1 + N.k2) / N.m1 * x1r - (psi_on ? psi : 0.0) - S.kp2 * e3 - S.kd2 * e4h);
    if (k % stride == 0) {
      // The metrics, on the 1 ms output grid.
      for (int p = 0; p < 3; ++p) {
        const bool last = p == 2;
        const double a = bounds[p], b = bounds[p + 1];
        if (!(t >= a && (last ? t <= b : t < b))) continue;
        out[p].max_u = std::max(out[p].max_u, std::abs(u));
        bool in_window;
        if (!S.pulse) {
          in_window = t >= std::max(a, b - 10.0);
        } else {
          // The plateau containing t ends at the next edge (or the phase end); window = last 1 s.
          const double half = S.period / 2;
          const double next_edge = (std::floor(t / half + 1e-9) + 1) * half;
          const double end = std::min(next_edge, b);
          const double start = std::max(std::floor(t / half + 1e-9) * half, a);
          in_window = t >= std::max(start, end - 1.0) && t < end;
        }
        if (in_window) out[p].band = std::max(out[p].band, std::abs(e1));
      }
    }
    if (k == steps) break;
    // Plant (5)–(8) with the true parameters.
    const double s = sat4(x3 - x1, T.d);
    const double dx1 = x2;
    const double dx2 = -(T.k1 + T.k2) / T.m1 * x1 - T.b1 / T.m1 * x2 + T.k2 / T.m1 * x3 + T.k2 / T.m1 * s + T.ka / T.m1 * u;
    const double dx3 = x4;
    const double dx4 = T.k2 / T.m2 * x1 - T.k2 / T.m2 * x3 - T.b2 / T.m2 * x4 - T.k2 / T.m2 * s;
    // Observer (27) on y_e = e3 (measurable), nominal parameters.
    const double ye = e3 - e3h;
    const double de3h = e4h + S.c1 * ye;
    const double de4h = -(N.k1 + N.k2) / N.m1 * e3 - N.b1 / N.m1 * e4h + N.k2 / N.m1 * x3 - (N.k1 + N.k2) / N.m1 * x1r +
                        N.ka / N.m1 * u + S.c2 * ye + S.c3 * sgn(ye);
    // Observer (28) on y2 = x3.
    const double y2 = x3 - x3h;
    const double dx3h = x4h + S.c4 * y2;
    const double dx4h = N.k2 / N.m2 * x1 - N.k2 / N.m2 * x3 - N.b2 / N.m2 * x4h + S.c5 * y2 + S.c6 * sgn(y2);
    // Filters (34) on the switching terms (equivalent control, (30)–(33)).
    const double dpsid = wc2 * (S.c3 * sgn(ye) - psi) - twz * psid;
    const double dgamd = wc2 * (S.c6 * sgn(y2) - gam) - twz * gamd;
    x1 += ts * dx1;
    x2 += ts * dx2;
    x3 += ts * dx3;
    x4 += ts * dx4;
    e3h += ts * de3h;
    e4h += ts * de4h;
    x3h += ts * dx3h;
    x4h += ts * dx4h;
    psi += ts * psid;
    psid += ts * dpsid;
    gam += ts * gamd;
    gamd += ts * dgamd;
  }
  return {out[0], out[1], out[2]};
}

// The paper's values (§5, notes.md), kp2 and kd2 being ours (docs/model.md).
OraclePlant paper_plant(double d) { return {0.49, 0.49, 121.61, 77.81, 1.73, 1.84, 1.19, d}; }
OracleSetup paper_setup(bool pulse, double d) {
  return {paper_plant(d), paper_plant(d), 158.8, 3.76, 7533.0, 174.7, 50, 1, 10, 50, 1, 5, 50.0,
          pulse, 0.01, 1.0, 0.01, 10.0, 20.0, 40.0, 60.0};
}

adrc::PlantParameters<double> to_library(const OraclePlant& p) {
  adrc::PlantParameters<double> q;
  q.m1 = p.m1;
  q.m2 = p.m2;
  q.k1 = p.k1;
  q.k2 = p.k2;
  q.b1 = p.b1;
  q.b2 = p.b2;
  q.ka = p.ka;
  q.d = p.d;
  return q;
}

// The same set-up through the library's classes and its Euler driver.
std::vector<adrc::sim::PhaseMetrics> library_run(const OracleSetup& S) {
  adrc::ClosedLoopConfig<double> c;
  c.nominal = to_library(S.nominal);
  c.truth = to_library(S.truth);
  c.gains = {S.kp1, S.kd1, S.kp2, S.kd2};
  c.observer = {S.c1, S.c2, S.c3, S.c4, S.c5, S.c6, 0.0, 0.0};
  c.filter = {S.omega_c};
  c.phi = {adrc::Switching::Sign, 0.0};
  c.schedule = {S.gamma_on, S.psi_on};
  if (S.pulse)
    c.reference = adrc::PulseReference<double>(S.level, S.period);
  else
    c.reference = adrc::SineReference<double>(S.amplitude, S.omega);
  adrc::sim::PaperRun meta{"oracle", S.pulse ? adrc::sim::ReferenceKind::Regulation : adrc::sim::ReferenceKind::Tracking,
                           S.nominal.d, "", 0, "", false};
  adrc::sim::SimulationOptions opt;
  opt.t_final = S.t_final;
  adrc::sim::RunOutput out;
  out.keep_rows = false;
  return adrc::sim::run_config(meta, c, adrc::sim::euler_settings(1e-5), opt, out).phases;
}

void expect_agree(const OracleSetup& S, const std::string& what) {
  const auto o = oracle_run(S);
  const auto l = library_run(S);
  ASSERT_EQ(l.size(), 3u) << what;
  for (std::size_t p = 0; p < 3; ++p) {
    EXPECT_NEAR(l[p].max_abs_e1, o[p].band, 5e-3 * o[p].band) << what << " phase " << l[p].name << " band";
    EXPECT_NEAR(l[p].max_abs_u, o[p].max_u, 5e-3 * o[p].max_u) << what << " phase " << l[p].name << " max|u|";
    EXPECT_GT(o[p].band, 0.0) << what;
  }
}

TEST(Oracle, PaperRunsAgreeWithTheIndependentReading) {
  expect_agree(paper_setup(false, 0.001), "fig08_tracking_d0.001");
  expect_agree(paper_setup(false, 0.01), "fig09_tracking_d0.01");
  expect_agree(paper_setup(true, 0.001), "fig11_regulation_d0.001");
  expect_agree(paper_setup(true, 0.01), "fig13_regulation_d0.01");
}

// Asymmetric sets: every parameter that a swap could confuse differs, the true plant differs from
// the nominal one, and the schedule is compressed to keep the test short (phases of 4 s).
OracleSetup asymmetric_tracking() {
  const OraclePlant nominal{0.55, 0.42, 131.0, 69.5, 1.52, 2.13, 1.31, 0.002};
  const OraclePlant truth{0.58, 0.40, 126.0, 72.0, 1.80, 2.40, 1.25, 0.0023};
  return {nominal, truth, 140.0, 4.3, 6900.0, 163.0, 44.0, 1.6, 8.5, 61.0, 0.7, 6.3, 42.0,
          false, 0.008, 1.3, 0, 1, 4.0, 8.0, 12.0};
}
OracleSetup asymmetric_regulation() {
  const OraclePlant nominal{0.44, 0.57, 115.0, 83.0, 1.95, 1.41, 1.12, 0.004};
  const OraclePlant truth{0.46, 0.55, 119.0, 80.0, 2.20, 1.70, 1.08, 0.0036};
  return {nominal, truth, 171.0, 3.2, 8100.0, 181.0, 57.0, 0.6, 11.5, 39.0, 1.9, 4.2, 57.0,
          true, 0.006, 0, 0.006, 4.0, 4.0, 8.0, 12.0};
}

TEST(Oracle, AsymmetricTrackingWithMismatchAgrees) { expect_agree(asymmetric_tracking(), "asymmetric tracking"); }
TEST(Oracle, AsymmetricRegulationWithMismatchAgrees) {
  expect_agree(asymmetric_regulation(), "asymmetric regulation");
}

// The asymmetric sets are sensitive to the swaps the symmetric paper values hide: the oracle
// itself, with m1 ↔ m2, b1 ↔ b2 or c3 ↔ c6 exchanged, moves a band or max|u| by more than the
// 0.5 % tolerance (otherwise agreement above would prove nothing about those terms). Measured:
// m1 ↔ m2 26 %, c3 ↔ c6 21 % (through max|u|; the bands alone move 0.4 %).
TEST(Oracle, AsymmetricSetsDistinguishTheSwapsTheyGuard) {
  const OracleSetup base = asymmetric_tracking();
  const auto ref = oracle_run(base);
  auto moved = [&](const OracleSetup& s) {
    const auto o = oracle_run(s);
    double worst = 0;
    for (int p = 0; p < 3; ++p) {
      worst = std::max(worst, std::abs(o[p].band - ref[p].band) / ref[p].band);
      worst = std::max(worst, std::abs(o[p].max_u - ref[p].max_u) / ref[p].max_u);
    }
    return worst;
  };
  OracleSetup m = base;
  std::swap(m.nominal.m1, m.nominal.m2);
  EXPECT_GT(moved(m), 0.02) << "m1 <-> m2";
  OracleSetup c = base;
  std::swap(c.c3, c.c6);
  EXPECT_GT(moved(c), 0.02) << "c3 <-> c6";
  OracleSetup b = base;
  std::swap(b.nominal.b1, b.nominal.b2);
  EXPECT_GT(moved(b), 0.005) << "b1 <-> b2";
}

}  // namespace
