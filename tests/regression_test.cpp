// Regression test of the four paper runs (full 60 s, the reproduction's CVODE settings):
// every phase's max|e1| against the values stored below within 1 %, max|u| within 3 % (and, in
// the uncompensated phase of the regulation runs, against the pulse-edge formula), and the CSV
// written by the example path has the right columns and no NaN.
//
// The stored values were produced by this code with ./scripts/reproduce.sh (BDF order <= 2,
// eps = 1e-5 m, atol = eps/100 on positions); they are the numbers of docs/reproduction.md. They
// guard against unintended changes, not against the paper. Their independent anchors: the
// library's Euler path at 1e-5 s agrees with an oracle written separately from the paper within
// 0.5 % on every band (tests/oracle_test.cpp), and CVODE agrees with that Euler path within
// 0.5 % on every band (docs/reproduction.md, convergence table; PaperRuns/CvodeVsEuler asserts
// it on fig08 and fig09). So 1 % on the bands leaves room for the two, and no more. Exception:
// fig11's uncompensated band (1.4e-5 m, 1.4 % of d) depends on CVODE's step sequence, which
// rounding-level changes move. Measured on five equally valid solver variants (the fixed-size
// vectors of the default; NVECTOR_SERIAL with the Eigen LU; NVECTOR_SERIAL with SUNLinSol_Dense;
// rtol 1e-9; atol halved) it spans 1.407e-5 … 1.543e-5 m, up to +9.7 % from the default's value,
// so it keeps 10 %. max|u|
// keeps 3 %: in the chattering phases it is the peak of a sample-level oscillation (the
// convergence table shows −4 % from ε = 1e-6 to 1e-5 m for fig09's Γ̃+Ψ̃ phase).
#include <gtest/gtest.h>

#include "run_param_name.hpp"

#include "temp_dir.hpp"

#include <cctype>
#include <string>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adrc/sim/paper_runs.hpp"

namespace {

struct Stored {
  const char* run;
  double e1[3];
  double u[3];
};

const Stored kStored[] = {
    // Stored at ε = 1e-5 m (changed from 1e-6 m; the bands moved by at most 1.2 %, max|u| in
    // the chattering fig09 Γ̃+Ψ̃ phase by −4 %: docs/reproduction.md, convergence), after the
    // cancellation-free Sat inside the gap: that moved fig11's uncompensated band, 1.5e-5 m and
    // the most sensitive number here (CVODE's step sequence changes with rounding-level
    // differences of the right-hand side), by +3.2 %; all others by < 0.2 %. The fixed-size
    // N_Vector moved that band again, by −6.2 % (1.50007e-5 → 1.40681e-5), and nothing else
    // by more than 0.1 %.
    {"fig08_tracking_d0.001", {3.24109e-4, 1.06903e-4, 1.02818e-4}, {3.6262, 4.34782, 1.03068}},
    {"fig09_tracking_d0.01", {2.54027e-3, 3.48720e-3, 2.90695e-3}, {3.59874, 14.0993, 2.99301}},
    {"fig11_regulation_d0.001", {1.40681e-5, 3.45566e-4, 2.87053e-4}, {65.3889, 65.2952, 65.2818}},
    {"fig13_regulation_d0.01", {1.02826e-3, 3.45353e-3, 2.86897e-3}, {65.4776, 71.2972, 65.5126}},
};

class Regression : public ::testing::TestWithParam<Stored> {};

TEST_P(Regression, PhaseBandsCsvColumnsAndNoNaN) {
  const Stored& s = GetParam();
  const auto res = adrc::sim::run_paper(adrc::sim::paper_run(s.run), adrc::sim::SolverSettings{});
  ASSERT_EQ(res.phases.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const double band_tol = (std::string(s.run) == "fig11_regulation_d0.001" && k == 0) ? 0.10 : 0.01;
    EXPECT_NEAR(res.phases[k].max_abs_e1, s.e1[k], band_tol * s.e1[k]) << s.run << " " << res.phases[k].name;
    EXPECT_NEAR(res.phases[k].max_abs_u, s.u[k], 0.03 * s.u[k]) << s.run << " " << res.phases[k].name;
  }
  if (std::string(s.run).find("regulation") != std::string::npos) {
    // The uncompensated phase's max|u| is the jump of u at a pulse edge, fixed by the gains:
    // r jumps by Δr, so (35) moves x1r by Δx1r = Δr·(1 + kp1·m2/k2) (through −kp1·e1), and (36)
    // moves u by Δx1r·((k1 + k2) + kp2·m1)/ka (through (k1+k2)/m1·x1r and −kp2·e3). At t = 0
    // the loop is exactly at rest, so |u(0)| is that jump; before later rising edges (r = 0)
    // it is near rest (|u| < 0.1 V): hence 0.5 %.
    const adrc::PlantParameters<double> p;
    const adrc::ControllerGains<double> g;
    const double dr = 0.01;
    const double dx1r = dr * (1.0 + g.kp1 * p.m2 / p.k2);
    const double du = dx1r * ((p.k1 + p.k2) + g.kp2 * p.m1) / p.ka;
    EXPECT_NEAR(res.phases[0].max_abs_u, du, 5e-3 * du) << s.run << ": pulse-edge jump of u";
  }
  EXPECT_EQ(res.rows.size(), 60001u);
  const adrc_test::TempDir tmp("adrc_regression");
  const auto path = tmp / (std::string(s.run) + ".csv");
  adrc::sim::write_csv(path.string(), res.rows);
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::size_t columns = 1;
  for (char c : line) columns += c == ',';
  EXPECT_EQ(columns, 20u);  // 11 common columns + the paper's 9 signals
  EXPECT_EQ(line.substr(0, 5), "t [s]");
  std::size_t lines = 0;
  while (std::getline(f, line)) {
    ++lines;
    std::size_t n = 1;
    for (char c : line) n += c == ',';
    ASSERT_EQ(n, columns) << "line " << lines;
    ASSERT_EQ(line.find("nan"), std::string::npos) << "line " << lines;
    ASSERT_EQ(line.find("inf"), std::string::npos) << "line " << lines;
  }
  EXPECT_EQ(lines, 60001u);
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(PaperRuns, Regression, ::testing::ValuesIn(kStored), adrc_test::RunParamName{});

}  // namespace
