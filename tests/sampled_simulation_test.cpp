// Tests of adrc/sim/sampled_simulation.hpp: convergence of the ideal sampled loop to the
// continuous one, the documented order of one sample, sensor and actuator effects, the plant
// integrator choice and the experiment runs' set-up.
#include "adrc/sim/sampled_simulation.hpp"

#include <gtest/gtest.h>

#include "asymmetric.hpp"

#include <cmath>
#include <vector>

#include "adrc/sim/paper_runs.hpp"

namespace {

using namespace adrc::sim;

std::vector<SampledRow> run_rows(const adrc::ClosedLoopConfig<double>& cfg, const SampledOptions& so,
                                 const SimulationOptions& opt, SampledStats* stats = nullptr) {
  std::vector<SampledRow> rows;
  const SampledStats s = simulate_sampled(cfg, so, opt, [&](const SampledRow& r) { rows.push_back(r); });
  if (stats) *stats = s;
  return rows;
}

adrc::ClosedLoopConfig<double> sign_config(const char* run) {
  return paper_config(paper_run(run), experiment_settings());
}

// The sampled loop with everything ideal converges to the continuous closed loop (CVODE, tanh
// ε = 1e-6) as Ts → 0, over 25 s of fig08 (the uncompensated phase and 5 s of Γ̃ compensation).
TEST(SampledSimulation, IdealLoopConvergesToTheContinuousLoop) {
  const PaperRun& run = paper_run("fig08_tracking_d0.001");
  SimulationOptions opt;
  opt.t_final = 25.0;
  const RunResult cont = run_paper(run, SolverSettings{}, opt);
  std::vector<double> gap;
  for (double ts : {1e-4, 2e-5, 1e-5}) {
    const RunResult s = run_paper(run, experiment_settings(SampledOptions::ideal(ts)), opt);
    ASSERT_EQ(s.rows.size(), cont.rows.size());
    ASSERT_EQ(s.phases.size(), 2u);
    double band_gap = 0;
    for (std::size_t i = 0; i < 2; ++i)
      band_gap = std::max(band_gap, std::abs(s.phases[i].max_abs_e1 / cont.phases[i].max_abs_e1 - 1));
    gap.push_back(band_gap);
    double dx3 = 0;
    for (std::size_t k = 0; k < s.rows.size(); ++k)
      dx3 = std::max(dx3, std::abs(s.rows[k].x3 - cont.rows[k].x3));
    // At the paper's Ts the trajectories stay within 0.5 % of the reference amplitude.
    if (ts == 1e-5) {
      EXPECT_LT(dx3, 5e-5);
    }
  }
  // The error bands approach the continuous ones monotonically as Ts shrinks, and at the
  // paper's 1e-5 s agree within the 2 % that CVODE and the paper's Euler agree within.
  EXPECT_LT(gap[1], gap[0]);
  EXPECT_LT(gap[2], gap[1]);
  EXPECT_LT(gap[2], 0.02);
}

// The exact-ZOH filter discretization (SampledDiscretization::ZohFilters, otherwise never run by
// a test) against the Euler filters and against the continuous loop, over the same 25 s of fig08:
// the two discretizations differ by O(ωc·Ts) (ωc·Ts = 5e-3 at 1e-4 s), so their band gap must
// shrink with Ts and be below 0.5 % at 1e-5 s; and the ZOH path converges to the continuous loop
// as the Euler path does (within 2 % at the paper's Ts, the CVODE-vs-Euler agreement).
TEST(SampledSimulation, ZohFiltersConvergeToEulerFiltersAndToTheContinuousLoop) {
  const PaperRun& run = paper_run("fig08_tracking_d0.001");
  SimulationOptions opt;
  opt.t_final = 25.0;
  const RunResult cont = run_paper(run, SolverSettings{}, opt);
  std::vector<double> zoh_vs_euler, zoh_vs_cont;
  for (double ts : {1e-4, 2e-5, 1e-5}) {
    SampledOptions zoh = SampledOptions::ideal(ts);
    zoh.discretization = adrc::SampledDiscretization::ZohFilters;
    SampledOptions eul = SampledOptions::ideal(ts);
    eul.discretization = adrc::SampledDiscretization::Euler;
    const RunResult z = run_paper(run, experiment_settings(zoh), opt);
    const RunResult e = run_paper(run, experiment_settings(eul), opt);
    ASSERT_EQ(z.phases.size(), 2u);
    double ze = 0, zc = 0;
    for (std::size_t i = 0; i < 2; ++i) {
      ze = std::max(ze, std::abs(z.phases[i].max_abs_e1 / e.phases[i].max_abs_e1 - 1));
      zc = std::max(zc, std::abs(z.phases[i].max_abs_e1 / cont.phases[i].max_abs_e1 - 1));
    }
    zoh_vs_euler.push_back(ze);
    zoh_vs_cont.push_back(zc);
  }
  EXPECT_LT(zoh_vs_euler[2], zoh_vs_euler[0]);
  EXPECT_LT(zoh_vs_euler[2], 0.005);
  EXPECT_LT(zoh_vs_cont[2], zoh_vs_cont[0]);
  EXPECT_LT(zoh_vs_cont[2], 0.02);
}

// The documented order within a sample, restated by hand: read (quantize) → u → update → hold.
TEST(SampledSimulation, OneSampleIsReadComputeUpdateThenHold) {
  for (bool delay : {false, true}) {
    auto cfg = sign_config("fig10_tracking_d0.001_exp");
    SampledOptions so = SampledOptions::experiment();
    so.ts = 1e-4;
    so.actuator.one_sample_delay = delay;
    SimulationOptions opt;
    opt.t_final = 0.05;
    opt.output_dt = so.ts;
    const auto rows = run_rows(cfg, so, opt);
    ASSERT_EQ(rows.size(), 501u);

    adrc::EmulatedPlant<double> plant(*cfg.truth, adrc::BacklashModel::Play);
    adrc::SampledController<double> ctrl(cfg, so.ts);
    const double q = so.sensors.encoder_resolution, lsb = so.actuator.dac_lsb();
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    double held = 0, previous = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const double t = static_cast<double>(k) * so.ts;
      const double y1 = q * std::nearbyint(x(0) / q), y2 = q * std::nearbyint(x(2) / q);
      const double u = ctrl.step(t, y1, y2).ctrl.u;
      const double v = std::clamp(lsb * std::nearbyint(std::clamp(u, -10.0, 10.0) / lsb), -10.0, 10.0);
      held = delay ? previous : v;
      previous = v;
      ASSERT_EQ(rows[k].y1, y1) << "k=" << k;
      ASSERT_EQ(rows[k].y2, y2) << "k=" << k;
      ASSERT_EQ(rows[k].u_command, u) << "k=" << k;
      ASSERT_EQ(rows[k].row.u, held) << "k=" << k;
      ASSERT_EQ(rows[k].row.x3, x(2)) << "k=" << k;
      plant.advance(x, held, so.ts / so.substeps(), so.substeps());
    }
    EXPECT_GT(std::abs(rows.back().row.x3), 1e-5);  // it moved
    if (delay) {
      EXPECT_EQ(rows[0].row.u, 0.0);  // v_{-1} = 0
    }
  }
}

TEST(SampledSimulation, MeasurementsLieOnTheEncoderGrid) {
  auto cfg = sign_config("fig10_tracking_d0.001_exp");
  SampledOptions so = SampledOptions::experiment();
  so.sensors.noise_std = 2e-5;  // noise before the encoder: still on the grid
  so.sensors.noise_seed = 7;
  SimulationOptions opt;
  opt.t_final = 1.0;
  const auto rows = run_rows(cfg, so, opt);
  const double q = kEcpEncoderResolution;
  int off_zero = 0;
  for (const auto& r : rows) {
    for (double y : {r.y1, r.y2}) {
      const double counts = y / q;
      ASSERT_NEAR(counts, std::nearbyint(counts), 1e-6) << "t=" << r.row.t;
    }
    if (r.y2 != 0.0) ++off_zero;
  }
  EXPECT_GT(off_zero, 100);
  EXPECT_NEAR(q, 4.4e-6, 0.02e-6);  // ECP 210: 2 266 counts/cm
}

TEST(SampledSimulation, NoiseIsSeededAndReproducible) {
  auto cfg = sign_config("fig08_tracking_d0.001");
  SampledOptions so = SampledOptions::ideal(1e-4);
  so.sensors.noise_std = 1e-5;
  SimulationOptions opt;
  opt.t_final = 0.5;
  opt.output_dt = 1e-4;
  so.sensors.noise_seed = 1;
  const auto a = run_rows(cfg, so, opt), b = run_rows(cfg, so, opt);
  so.sensors.noise_seed = 2;
  const auto c = run_rows(cfg, so, opt);
  ASSERT_EQ(a.size(), b.size());
  double mean = 0, var = 0;
  bool differ = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].y1, b[k].y1);
    ASSERT_EQ(a[k].row.x3, b[k].row.x3);
    differ = differ || a[k].y1 != c[k].y1;
    const double n = a[k].y1 - a[k].row.x1;  // the noise itself (no quantization here)
    mean += n;
    var += n * n;
  }
  mean /= double(a.size());
  var /= double(a.size());
  EXPECT_TRUE(differ);
  EXPECT_NEAR(std::sqrt(var), 1e-5, 0.05e-5);  // 5001 samples: σ within ±5 %
  EXPECT_NEAR(mean, 0.0, 4 * 1e-5 / std::sqrt(5001.0));
}

TEST(SampledSimulation, TheAmplifierLimitIsNeverExceeded) {
  // The regulation run asks up to ±65 V at the pulse edges (docs/reproduction.md).
  auto cfg = sign_config("fig11_regulation_d0.001_exp");
  SampledOptions so = SampledOptions::experiment();
  SimulationOptions opt;
  opt.t_final = 6.0;
  opt.output_dt = 1e-5;
  SampledStats st;
  const auto rows = run_rows(cfg, so, opt, &st);
  const double lsb = so.actuator.dac_lsb();
  EXPECT_DOUBLE_EQ(lsb, 20.0 / 65536.0);
  double max_v = 0;
  for (const auto& r : rows) {
    ASSERT_LE(std::abs(r.row.u), 10.0) << "t=" << r.row.t;
    const double codes = r.row.u / lsb;
    ASSERT_EQ(codes, std::nearbyint(codes)) << "t=" << r.row.t;  // on the DAC grid
    max_v = std::max(max_v, std::abs(r.row.u));
  }
  EXPECT_EQ(max_v, 10.0);  // the limit was reached ...
  EXPECT_GT(st.max_abs_u_command, 10.0);  // ... because more was asked
  EXPECT_GT(st.saturated_samples, 0);
  EXPECT_LT(st.saturated_samples, st.samples);
}

// The plant integrator: RK4 at the default 2 substeps per 1e-5 s sample is converged (8
// substeps agree to 1e-9 m), and CVODE re-initialized at every sample agrees with it.
TEST(SampledSimulation, Rk4PlantIntegrationIsConvergedAndAgreesWithCvode) {
  const auto cfg = sign_config("fig10_tracking_d0.001_exp");
  SimulationOptions opt;
  opt.t_final = 0.3;
  const SampledOptions base = SampledOptions::ideal(1e-5);
  ASSERT_EQ(base.substeps(), 2);
  SampledOptions fine = base, cv = base;
  fine.plant_max_step = base.ts / 8;
  cv.integrator = PlantIntegrator::Cvode;
  cv.cvode.rtol = 1e-10;
  SampledStats cst;
  const auto a = run_rows(cfg, base, opt), b = run_rows(cfg, fine, opt), c = run_rows(cfg, cv, opt, &cst);
  double d_fine = 0, d_cv = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    d_fine = std::max(d_fine, std::abs(a[k].row.x3 - b[k].row.x3));
    d_cv = std::max(d_cv, std::abs(a[k].row.x3 - c[k].row.x3));
  }
  EXPECT_LT(d_fine, 1e-9);
  EXPECT_LT(d_cv, 1e-6);  // the sign loop amplifies CVODE's per-sample 1e-10 errors
  EXPECT_GT(cst.cvode.reinits, 29000);
  for (const auto& r : a) EXPECT_TRUE(std::isfinite(r.row.psi()));
}

TEST(SampledSimulation, RecordedGammaIsTheTruePlantsDisturbance) {
  // Smooth backlash: the recorded Γ equals TwoMassPlant::Gamma with the same true parameters;
  // asymmetric nominal and true plants (tests/asymmetric.hpp), so no m1<->m2 swap can hide.
  const auto cfg = adrc_test::asymmetric_config({adrc::Switching::Sign, 0.0});
  SampledOptions so = SampledOptions::ideal(1e-4);
  SimulationOptions opt;
  opt.t_final = 2.0;
  const auto rows = run_rows(cfg, so, opt);
  const adrc::TwoMassPlant<double> plant(cfg.nominal, cfg.truth);
  for (const auto& r : rows) {
    const Eigen::Vector4d x(r.row.x1, r.row.x2, r.row.x3, r.row.x4);
    ASSERT_NEAR(r.row.gamma(), plant.Gamma(x, r.row.u), 1e-9) << "t=" << r.row.t;
  }
}

TEST(SampledSimulation, DivergenceIsDetectedAndNamed) {
  auto cfg = sign_config("fig08_tracking_d0.001");
  cfg.gains.kp2 = 0;
  cfg.gains.kd2 = 0;
  SimulationOptions opt;
  opt.t_final = 60;
  try {
    run_rows(cfg, SampledOptions::ideal(1e-4), opt);
    FAIL() << "no divergence detected";
  } catch (const adrc::solver_error& e) {
    EXPECT_EQ(e.flag_name(), "DIVERGED");
    EXPECT_NE(std::string(e.what()).find("exceeds the divergence limit"), std::string::npos) << e.what();
    EXPECT_GT(e.t(), 0.0);
  }
}

TEST(SampledSimulation, BadOptionsAreNamed) {
  const auto cfg = sign_config("fig08_tracking_d0.001");
  SimulationOptions opt;
  opt.t_final = 0.01;
  auto expect_error = [&](SampledOptions so, const char* text) {
    try {
      run_rows(cfg, so, opt);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  SampledOptions so = SampledOptions::ideal();
  so.ts = -1;
  expect_error(so, "SampledOptions.ts = -1");
  so = SampledOptions::ideal(3e-4);
  expect_error(so, "integer multiple of the sample time");
  so = SampledOptions::ideal();
  so.sensors.encoder_resolution = std::nan("");
  expect_error(so, "SensorOptions.encoder_resolution = nan");
  so = SampledOptions::ideal();
  so.actuator.dac_bits = 16;
  expect_error(so, "ActuatorOptions.dac_bits = 16");
  so = SampledOptions::experiment();
  so.integrator = PlantIntegrator::Cvode;
  expect_error(so, "play-operator");
}

TEST(SampledSimulation, ExperimentRunsStateTheirMismatch) {
  const PaperRun& run = paper_run("fig12_tracking_d0.01_exp");
  SimulationOptions opt;
  opt.t_final = 0.2;
  const RunResult r = run_paper(run, default_settings(run), opt);
  const std::string j = summary_json(r);
  for (const char* key : {"\"kind\": \"sampled\"", "\"backlash\": \"play\"", "\"u_max\": 10",
                          "\"true_over_nominal\"", "\"b1\": 1.2", "\"encoder_resolution\": 4.41306"})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
  ASSERT_TRUE(r.config.truth.has_value());
  EXPECT_DOUBLE_EQ(r.config.truth->m1, 0.49 * 1.05);
  EXPECT_DOUBLE_EQ(r.config.truth->d, 0.01);
}

}  // namespace
