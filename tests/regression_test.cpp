// Regression test of the four paper runs (full 60 s, the reproduction's CVODE settings):
// every phase's max|e1| and max|u| against the values stored below within 3 %, and the CSV
// written by the example path has the right columns and no NaN.
//
// The stored values were produced by this code with ./scripts/reproduce.sh (BDF order <= 2,
// eps = 1e-5 m, atol = eps/100 on positions); they are the numbers of docs/reproduction.md. They guard against
// unintended changes, not against the paper: the paper comparison is in docs/reproduction.md.
#include <gtest/gtest.h>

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
    // differences of the right-hand side), by +3.2 %; all others by < 0.2 %.
    {"fig08_tracking_d0.001", {3.24109e-4, 1.06903e-4, 1.02818e-4}, {3.6262, 4.34782, 1.03068}},
    {"fig09_tracking_d0.01", {2.54027e-3, 3.48720e-3, 2.90695e-3}, {3.59874, 14.0993, 2.99301}},
    {"fig11_regulation_d0.001", {1.50007e-5, 3.45566e-4, 2.87053e-4}, {65.3889, 65.2952, 65.2818}},
    {"fig13_regulation_d0.01", {1.02826e-3, 3.45353e-3, 2.86897e-3}, {65.4776, 71.2972, 65.5126}},
};

class Regression : public ::testing::TestWithParam<Stored> {};

TEST_P(Regression, PhaseBandsCsvColumnsAndNoNaN) {
  const Stored& s = GetParam();
  const auto res = adrc::sim::run_paper(adrc::sim::paper_run(s.run), adrc::sim::SolverSettings{});
  ASSERT_EQ(res.phases.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(res.phases[k].max_abs_e1, s.e1[k], 0.03 * s.e1[k]) << s.run << " " << res.phases[k].name;
    EXPECT_NEAR(res.phases[k].max_abs_u, s.u[k], 0.03 * s.u[k]) << s.run << " " << res.phases[k].name;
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
  EXPECT_EQ(columns, static_cast<std::size_t>(adrc::sim::Row::kColumns));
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

INSTANTIATE_TEST_SUITE_P(PaperRuns, Regression, ::testing::ValuesIn(kStored),
                         [](const ::testing::TestParamInfo<Stored>& i) {
                           std::string n = i.param.run;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
