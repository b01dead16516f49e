// Regression test of the four paper runs (full 60 s, the reproduction's CVODE settings):
// every phase's max|e1| and max|u| against the values stored below within 3 %, and the CSV
// written by the example path has the right columns and no NaN.
//
// The stored values were produced by this code with ./scripts/reproduce.sh (BDF order <= 2,
// eps = 1e-6 m, atol = eps/100 on positions); they are the numbers of docs/reproduction.md. They guard against
// unintended changes, not against the paper: the paper comparison is in docs/reproduction.md.
#include <gtest/gtest.h>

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
    {"fig08_tracking_d0.001", {3.24165e-4, 1.06723e-4, 1.02362e-4}, {3.62674, 4.3501, 1.03015}},
    {"fig09_tracking_d0.01", {2.54015e-3, 3.47665e-3, 2.89725e-3}, {3.59947, 14.1069, 3.12404}},
    {"fig11_regulation_d0.001", {1.43540e-5, 3.44458e-4, 2.86074e-4}, {65.3889, 65.292, 65.2831}},
    {"fig13_regulation_d0.01", {1.02773e-3, 3.44316e-3, 2.85941e-3}, {65.48, 71.3036, 65.5215}},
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
  const auto path = std::filesystem::temp_directory_path() / (std::string(s.run) + "_regression.csv");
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

INSTANTIATE_TEST_SUITE_P(PaperRuns, Regression, ::testing::ValuesIn(kStored));

}  // namespace
