// An independent oracle for the assembled closed loop (issue: "tests that would catch a wrong
// loop"). oracle_run() below is a second reading of the paper, written from paper.md and
// notes.md in plain doubles, using none of the library's classes: plant (5)–(8) with the smooth
// Sat (4) taken literally, observers (27)/(28), the Butterworth filters (34) on the switching
// terms, the laws (35)/(36) with the compensation switches, explicit Euler with the exact sign
// at Ts = 1e-5 s, as on the paper's dSPACE; and, for the experiment emulations, the encoder, the
// DAC and ±10 V, and the play-operator backlash of eqs. (1)–(2) integrated by RK4 under ZOH.
// Its per-phase bands and max|u| must agree with the library's Euler path (and its sampled-data
// driver for the _exp runs) within 0.5 %, on the 4 paper runs, the 4 experiment emulations and on two asymmetric parameter sets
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
  // The experiment emulation (§5.2 as emulated): sensors and actuator of the dSPACE loop and
  // the hysteretic backlash. Off (false) for the simulation runs.
  bool emulate = false;
  double encoder_q = 0;     // encoder resolution [m/count]; y = q·round(x/q)
  double u_max = 0;         // amplifier limit [V]
  int dac_bits = 0;         // DAC resolution over [−u_max, u_max]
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
  double delta = 0;                             // emulation: the spring-2 deflection P[Δx]
  double e3h = 0, e4h = 0, x3h = 0, x4h = 0;    // observers (27), (28)
  double psi = 0, psid = 0, gam = 0, gamd = 0;  // filters (34): Ψ̃, Γ̃ and their rates
  const double wc2 = S.omega_c * S.omega_c, twz = std::sqrt(2.0) * S.omega_c;
  const double bounds[4] = {0.0, S.gamma_on, S.psi_on, S.t_final};
  const double lsb = S.dac_bits ? 2.0 * S.u_max / std::pow(2.0, S.dac_bits) : 0.0;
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
    // (9), (10): the measurements, through the encoder in the emulation.
    const double y1 = S.encoder_q > 0 ? S.encoder_q * std::nearbyint(x1 / S.encoder_q) : x1;
    const double y2 = S.encoder_q > 0 ? S.encoder_q * std::nearbyint(x3 / S.encoder_q) : x3;
    const bool gamma_on = t >= S.gamma_on, psi_on = t >= S.psi_on;
    // (35): x1r from the measured x3 and the estimate x̃4.
    const double e1 = y2 - r, e2h = x4h - rd;
    const double x1r = N.m2 / N.k2 *
                       (N.k2 / N.m2 * r + N.b2 / N.m2 * rd + rdd - (gamma_on ? gam : 0.0) - S.kp1 * e1 - S.kd1 * e2h);
    // (36): u from the measured x1, x3 and the estimate ẽ4.
    const double e3 = y1 - x1r;
    const double u = N.m1 / N.ka *
                     (-N.k2 / N.m1 * y2 + (N.k1 + N.k2) / N.m1 * x1r - (psi_on ? psi : 0.0) - S.kp2 * e3 - S.kd2 * e4h);
    // The voltage that reaches the plant: the DAC's grid and the amplifier limit.
    double v = u;
    if (S.u_max > 0) v = std::clamp(v, -S.u_max, S.u_max);
    if (lsb > 0) v = std::clamp(lsb * std::nearbyint(v / lsb), -S.u_max, S.u_max);
    if (k % stride == 0) {
      // The metrics, on the 1 ms output grid, of the true error x3 − r and the applied voltage.
      const double e1_true = x3 - r;
      for (int p = 0; p < 3; ++p) {
        const bool last = p == 2;
        const double a = bounds[p], b = bounds[p + 1];
        if (!(t >= a && (last ? t <= b : t < b))) continue;
        out[p].max_u = std::max(out[p].max_u, std::abs(v));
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
        if (in_window) out[p].band = std::max(out[p].band, std::abs(e1_true));
      }
    }
    if (k == steps) break;
    // Observer (27) on y_e = e3 (measurable), nominal parameters.
    const double ye = e3 - e3h;
    const double de3h = e4h + S.c1 * ye;
    const double de4h = -(N.k1 + N.k2) / N.m1 * e3 - N.b1 / N.m1 * e4h + N.k2 / N.m1 * y2 - (N.k1 + N.k2) / N.m1 * x1r +
                        N.ka / N.m1 * u + S.c2 * ye + S.c3 * sgn(ye);
    // Observer (28) on y2 = x3.
    const double yx = y2 - x3h;
    const double dx3h = x4h + S.c4 * yx;
    const double dx4h = N.k2 / N.m2 * y1 - N.k2 / N.m2 * y2 - N.b2 / N.m2 * x4h + S.c5 * yx + S.c6 * sgn(yx);
    // Filters (34) on the switching terms (equivalent control, (30)–(33)).
    const double dpsid = wc2 * (S.c3 * sgn(ye) - psi) - twz * psid;
    const double dgamd = wc2 * (S.c6 * sgn(yx) - gam) - twz * gamd;
    if (!S.emulate) {
      // Plant (5)–(8) with the true parameters, explicit Euler like the controller.
      const double s = sat4(x3 - x1, T.d);
      const double dx1 = x2;
      const double dx2 = -(T.k1 + T.k2) / T.m1 * x1 - T.b1 / T.m1 * x2 + T.k2 / T.m1 * x3 + T.k2 / T.m1 * s + T.ka / T.m1 * v;
      const double dx3 = x4;
      const double dx4 = T.k2 / T.m2 * x1 - T.k2 / T.m2 * x3 - T.b2 / T.m2 * x4 - T.k2 / T.m2 * s;
      x1 += ts * dx1;
      x2 += ts * dx2;
      x3 += ts * dx3;
      x4 += ts * dx4;
    } else {
      // Eqs. (1)–(2) with the hysteretic backlash: the spring-2 deflection is the play operator
      // of width d of Δx = x3 − x1, held while Δx moves inside the band around it. v is held
      // over the sample (ZOH); two RK4 substeps of Ts/2, the deflection clamped from its value
      // at the start of the substep and committed at its end.
      const double h = ts / 2;
      for (int sub = 0; sub < 2; ++sub) {
        auto f = [&](const double (&z)[4], double (&dz)[4]) {
          const double dx = z[2] - z[0];
          const double del = std::clamp(delta, dx - T.d / 2, dx + T.d / 2);
          dz[0] = z[1];
          dz[1] = (-T.k1 * z[0] - T.b1 * z[1] + T.k2 * del + T.ka * v) / T.m1;
          dz[2] = z[3];
          dz[3] = (-T.k2 * del - T.b2 * z[3]) / T.m2;
        };
        const double z0[4] = {x1, x2, x3, x4};
        double k1[4], k2[4], k3[4], k4[4], z[4];
        f(z0, k1);
        for (int i = 0; i < 4; ++i) z[i] = z0[i] + h / 2 * k1[i];
        f(z, k2);
        for (int i = 0; i < 4; ++i) z[i] = z0[i] + h / 2 * k2[i];
        f(z, k3);
        for (int i = 0; i < 4; ++i) z[i] = z0[i] + h * k3[i];
        f(z, k4);
        x1 = z0[0] + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
        x2 = z0[1] + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
        x3 = z0[2] + h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
        x4 = z0[3] + h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
        delta = std::clamp(delta, (x3 - x1) - T.d / 2, (x3 - x1) + T.d / 2);
      }
    }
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

// The four experiment emulations (adrc::sim::SampledOptions::experiment() and the fixed
// experiment_mismatch() of paper_runs.hpp, restated here as numbers): encoder 1/2266 cm, ±10 V
// behind a 16-bit DAC, the play-operator backlash, masses ±5 %, springs −3/+4 %, dampers +20 %,
// ka −5 %. The library's sampled-data driver must agree within 0.5 % on the band and max|u| of
// the uncompensated phase. The compensated phases are chaotic at the rounding level (exact sign,
// encoder grid, play operator and the Γ̃ loop across the gap): changing b1 or k2 of the oracle
// itself by ±1e-12 or ±3e-12 (relative) moved its Γ̃ and Γ̃+Ψ̃ bands by up to 2.0 and 3.2 %
// (fig10), 1.0 and 1.7 % (fig11), 0.2 and 0.3 % (fig12), 0.2 and 0.6 % (fig13), and max|u| by
// up to 10.6 % (fig10), while the uncompensated phase moved by ≤ 0.05 %. No correct
// implementation can agree more closely than that spread, so those phases compare within 5 %
// (bands) and 15 % (max|u|), the measured spread rounded up. (Measured: the library lies within
// 0.9 % and 8.8 % of the oracle there.)
OracleSetup experiment_setup(bool pulse, double d) {
  OracleSetup s = paper_setup(pulse, d);
  const OraclePlant& n = s.nominal;
  s.truth = {n.m1 * 1.05, n.m2 * 0.95, n.k1 * 0.97, n.k2 * 1.04, n.b1 * 1.20, n.b2 * 1.20, n.ka * 0.95, n.d};
  s.emulate = true;
  s.encoder_q = 0.01 / 2266.0;
  s.u_max = 10.0;
  s.dac_bits = 16;
  return s;
}

void expect_agree_emulation(const char* run, bool pulse, double d) {
  const OracleSetup S = experiment_setup(pulse, d);
  const auto o = oracle_run(S);
  adrc::sim::RunOutput out;
  out.keep_rows = false;
  const auto& meta = adrc::sim::paper_run(run);
  const auto l = adrc::sim::run_config(meta, adrc::sim::paper_config(meta, adrc::sim::default_settings(meta)),
                                       adrc::sim::default_settings(meta), {}, out)
                     .phases;
  ASSERT_EQ(l.size(), 3u) << run;
  for (std::size_t p = 0; p < 3; ++p) {
    const double band_tol = p == 0 ? 5e-3 : 0.05, u_tol = p == 0 ? 5e-3 : 0.15;
    EXPECT_NEAR(l[p].max_abs_e1, o[p].band, band_tol * o[p].band) << run << " phase " << l[p].name << " band";
    EXPECT_NEAR(l[p].max_abs_u, o[p].max_u, u_tol * o[p].max_u) << run << " phase " << l[p].name << " max|u|";
  }
}

TEST(Oracle, ExperimentEmulationsAgreeWithTheIndependentReading) {
  expect_agree_emulation("fig10_tracking_d0.001_exp", false, 0.001);
  expect_agree_emulation("fig11_regulation_d0.001_exp", true, 0.001);
  expect_agree_emulation("fig12_tracking_d0.01_exp", false, 0.01);
  expect_agree_emulation("fig13_regulation_d0.01_exp", true, 0.01);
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
