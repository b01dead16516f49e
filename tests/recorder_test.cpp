// Tests of adrc/sim/recorder.hpp, metrics.hpp and json.hpp: the true Γ, Ψ, e4 against finite
// differences of the recorded trajectory, the error-band windows on hand-made data, and the
// atomic, validated output files.
#include "adrc/sim/recorder.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <sys/resource.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adrc/sim/json.hpp"
#include "adrc/sim/metrics.hpp"
#include "adrc/sim/paper_runs.hpp"
#include "adrc/sim/simulate.hpp"
#include "asymmetric.hpp"
#include "temp_dir.hpp"

namespace {

using adrc::sim::Row;

// A smooth (wide boundary layer) run recorded every 1e-5 s, so that central differences of the
// recorded columns resolve ẋ4, ė4 and ẋ1r.
// Asymmetric parameters (tests/asymmetric.hpp): an m1<->m2 or b1<->b2 swap in the true Γ, Ψ
// or e4 cannot hide behind equal numbers.
std::vector<Row> smooth_run(bool mismatch, double inverse_width = 0.0) {
  adrc::ClosedLoopConfig<double> c = adrc_test::asymmetric_config({adrc::Switching::Tanh, 1e-3});
  c.schedule = {0.1, 0.2};
  c.inverse.width = inverse_width;
  if (!mismatch) c.truth.reset();
  const adrc::ClosedLoop<double> loop(c);
  adrc::sim::Recorder rec(loop);
  adrc::sim::SimulationOptions opt;
  opt.t_final = 0.3;
  opt.output_dt = 1e-5;
  adrc::sim::CvodeOptions co;
  co.rtol = 1e-11;
  co.atol_scale = 1e-6;  // positions 1e-11 m for ε = 1e-3 m
  co.max_order = 5;
  adrc::sim::simulate_cvode(loop, adrc::sim::State12::Zero(), opt, co,
                            adrc::sim::SampleFn12([&](double t, const adrc::sim::State12& x) { rec.sample(t, x); }));
  return rec.rows();
}

void check_true_disturbances(bool mismatch, double inverse_width = 0.0) {
  const auto rows = smooth_run(mismatch, inverse_width);
  const adrc::PlantParameters<double> p = adrc_test::asymmetric_nominal();  // what the loop believes
  const double h = 1e-5;
  int checked = 0;
  for (std::size_t k = 2; k + 2 < rows.size(); ++k) {
    const Row &a = rows[k - 1], &r = rows[k], &b = rows[k + 1];
    // Skip the samples next to the switch times, where ẋ1r and ė4 jump.
    if (std::abs(r.t - 0.1) < 3e-5 || std::abs(r.t - 0.2) < 3e-5) continue;
    const double x4dot = (b.x4 - a.x4) / (2 * h);
    const double e4dot = (b.e4() - a.e4()) / (2 * h);
    const double x1r_dot = (b.x1r - a.x1r) / (2 * h);
    // Γ = ẋ4 − (k2/m2·(x1 − x3) − b2/m2·x4)
    const double gamma = x4dot - (p.k2 / p.m2 * (r.x1 - r.x3) - p.b2 / p.m2 * r.x4);
    // Ψ = ė4 − (−(k1+k2)/m1·e3 − b1/m1·e4 + k2/m1·x3 − (k1+k2)/m1·x1r + ka/m1·u)
    const double psi = e4dot - (-(p.k1 + p.k2) / p.m1 * r.e3 - p.b1 / p.m1 * r.e4() +
                                p.k2 / p.m1 * r.x3 - (p.k1 + p.k2) / p.m1 * r.x1r + p.ka / p.m1 * r.u);
    EXPECT_NEAR(r.gamma(), gamma, 1e-4 + 1e-4 * std::abs(gamma)) << "t=" << r.t;
    EXPECT_NEAR(r.psi(), psi, 1e-3 + 1e-3 * std::abs(psi)) << "t=" << r.t;
    EXPECT_NEAR(r.e4(), r.x2 - x1r_dot, 1e-6 + 1e-5 * std::abs(r.e4())) << "t=" << r.t;
    ++checked;
  }
  EXPECT_GT(checked, 29000);
}

TEST(Recorder, TrueGammaPsiAndE4MatchFiniteDifferences) { check_true_disturbances(false); }
TEST(Recorder, TrueGammaPsiAndE4MatchFiniteDifferencesUnderMismatch) { check_true_disturbances(true); }
// With the backlash inverse, ẋ1r includes the shift's rate (closed_loop.hpp) and ẍ1r its curvature.
TEST(Recorder, TrueGammaPsiAndE4MatchFiniteDifferencesWithTheBacklashInverse) {
  check_true_disturbances(true, 2e-4);
}

Row row_at(double t, double e1, double u) {
  Row r{};
  r.t = t;
  r.e1 = e1;
  r.u = u;
  return r;
}

TEST(Metrics, TrackingUsesTheLastTenSecondsOfEachPhase) {
  std::vector<Row> rows;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    // A spike at t = 5 (outside every window) and a ramp inside.
    rows.push_back(row_at(t, k == 50 ? 1.0 : 1e-3 * t, k == 50 ? 7.0 : 0.5));
  }
  const auto m = adrc::sim::phase_metrics(rows, adrc::sim::ReferenceKind::Tracking, {}, 60.0, {});
  ASSERT_EQ(m.size(), 3u);
  EXPECT_NEAR(m[0].max_abs_e1, 1e-3 * 19.9, 1e-12);  // window [10, 20)
  EXPECT_NEAR(m[1].max_abs_e1, 1e-3 * 39.9, 1e-12);  // [30, 40)
  EXPECT_NEAR(m[2].max_abs_e1, 1e-3 * 60.0, 1e-12);  // [50, 60]
  EXPECT_DOUBLE_EQ(m[0].max_abs_u, 7.0);             // u over the whole phase
  EXPECT_DOUBLE_EQ(m[1].max_abs_u, 0.5);
}

TEST(Metrics, RegulationUsesTheLastSecondOfEveryPlateau) {
  std::vector<Row> rows;
  for (int k = 0; k <= 6000; ++k) {
    const double t = 0.01 * k;
    const double since = std::fmod(t, 5.0);
    // Large error early in each plateau, a plateau-specific small error in its last second.
    const double e = since < 4.0 ? 0.5 : 1e-4 * (1 + std::floor(t / 5.0));
    rows.push_back(row_at(t, e, 1.0));
  }
  std::vector<double> edges;
  for (int i = 1; i < 12; ++i) edges.push_back(5.0 * i);
  const auto m = adrc::sim::phase_metrics(rows, adrc::sim::ReferenceKind::Regulation, {}, 60.0, edges);
  EXPECT_NEAR(m[0].max_abs_e1, 4e-4, 1e-15);   // plateaus 0..3, the last is 4
  EXPECT_NEAR(m[1].max_abs_e1, 8e-4, 1e-15);
  EXPECT_NEAR(m[2].max_abs_e1, 12e-4, 1e-15);  // t = 60 starts a new plateau: excluded
}

// TV(u) per second of a sine of amplitude A and frequency f is 4·A·f; a square wave of
// amplitude A switching every sample of 1 ms adds 2A per sample, 2000·A per second.
TEST(Metrics, TotalVariationOfUPerSecondOverTheBandWindows) {
  std::vector<Row> rows;
  for (int k = 0; k <= 60000; ++k) {
    const double t = 1e-3 * k;
    const double u = t < 20 ? 0.7 * std::sin(2 * M_PI * 1.5 * t)  // 4·0.7·1.5 = 4.2 V/s
                            : (t < 40 ? (k % 2 ? 0.01 : -0.01)      // 2000·0.01 = 20 V/s
                                      : 2.0);                       // constant: 0
    rows.push_back(row_at(t, 0.0, u));
  }
  const auto m = adrc::sim::phase_metrics(rows, adrc::sim::ReferenceKind::Tracking, {}, 60.0, {});
  ASSERT_EQ(m.size(), 3u);
  EXPECT_NEAR(m[0].tv_u_band, 4.2, 4.2e-3);  // window [10, 20): 15 whole periods
  EXPECT_NEAR(m[1].tv_u_band, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(m[2].tv_u_band, 0.0);
  EXPECT_DOUBLE_EQ(m[0].rms_e1_band, 0.0);  // e1 = 0 throughout
}

// RMS of e1 over the band windows: a sine of amplitude A has RMS A/√2 over whole periods.
TEST(Metrics, RmsOfE1OverTheBandWindows) {
  std::vector<Row> rows;
  for (int k = 0; k <= 60000; ++k) {
    const double t = 1e-3 * k;
    rows.push_back(row_at(t, t < 20 ? 2e-3 * std::sin(2 * M_PI * t) : 1e-3, 0.0));
  }
  const auto m = adrc::sim::phase_metrics(rows, adrc::sim::ReferenceKind::Tracking, {}, 60.0, {});
  EXPECT_NEAR(m[0].rms_e1_band, 2e-3 / std::sqrt(2.0), 1e-9);  // [10, 20): 10 whole periods
  EXPECT_NEAR(m[1].rms_e1_band, 1e-3, 1e-15);
}

TEST(Metrics, ShortHorizonKeepsOnlyReachedPhases) {
  std::vector<Row> rows = {row_at(0, 0, 0), row_at(25, 0.1, 2)};
  const auto m = adrc::sim::phase_metrics(rows, adrc::sim::ReferenceKind::Tracking, {}, 25.0, {});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[1].t1, 25.0);
  EXPECT_DOUBLE_EQ(m[1].max_abs_e1, 0.1);
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Csv, HeaderCarriesUnitsAndFileAppearsAtomically) {
  const adrc_test::TempDir tmp("adrc_csv_test");
  const auto& dir = tmp.path();
  const std::string path = (dir / "a.csv").string();
  std::vector<Row> rows = {row_at(0, 0.5, 1), row_at(0.001, -0.25, 2)};
  adrc::sim::write_csv(path, rows);
  const std::string text = read(path);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "t [s],r [m],rd [m/s],x1 [m],x2 [m/s],x3 [m],x4 [m/s],x1r [m],e1 [m],e3 [m],u [V],"
            "x3_hat [m],x4_hat [m/s],e3_hat [m],e4_hat [m/s],Gamma_hat [m/s^2],Psi_hat [m/s^2],"
            "Gamma [m/s^2],Psi [m/s^2],e4 [m/s]");
  EXPECT_NE(text.find("\n0.001,0,0,0,0,0,0,0,-0.25,0,2,"), std::string::npos);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Csv, UnwritablePathThrowsAndLeavesNothing) {
  try {
    adrc::sim::write_csv("/nonexistent-dir/x.csv", {row_at(0, 0, 0)});
    FAIL();
  } catch (const adrc::io_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv.tmp."), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

TEST(Csv, NeverReplacesADevice) {
  try {
    adrc::sim::write_file_atomically("/dev/null", "x");
    FAIL();
  } catch (const adrc::io_error& e) {
    EXPECT_STREQ(e.what(), "refusing to replace '/dev/null': it exists and is not a regular file");
  }
}

// Runs write() under a file-size limit of `limit` bytes (a full file system, simulated without
// privileges: writes past it fail with EFBIG, SIGXFSZ ignored) and returns the io_error's message.
template <typename Write>
std::string io_error_under_file_limit(rlim_t limit, Write&& write) {
  struct rlimit old {};
  if (getrlimit(RLIMIT_FSIZE, &old) != 0) return "getrlimit failed";
  struct rlimit small = old;
  small.rlim_cur = limit;
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  if (setrlimit(RLIMIT_FSIZE, &small) != 0) return "setrlimit failed";
  std::string what;
  try {
    write();
  } catch (const adrc::io_error& e) {
    what = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  return what;
}

TEST(Csv, FullDiskThrowsAndLeavesNoFile) {
  // Neither the target nor the temporary file may remain.
  const adrc_test::TempDir tmp("adrc_csv_test_full");
  const auto& dir = tmp.path();
  const std::string what = io_error_under_file_limit(4096, [&] {
    adrc::sim::write_file_atomically((dir / "big.csv").string(), std::string(1 << 20, 'x'));
  });
  EXPECT_NE(what.find("cannot write"), std::string::npos) << what;
  EXPECT_NE(what.find("File too large"), std::string::npos) << what;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Csv, RefusesNonFiniteValues) {
  const adrc_test::TempDir tmp("adrc_csv_test_nan");
  const auto& dir = tmp.path();
  Row r = row_at(0.5, NAN, 0);
  try {
    adrc::sim::write_csv((dir / "n.csv").string(), {r});
    FAIL();
  } catch (const adrc::io_error& e) {
    EXPECT_STREQ(e.what(), "refusing to write a non-finite value in column 'e1 [m]' at t = 0.5 s");
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

TEST(Csv, EveryCellParsesBackToTheExactDouble) {
  // Values that a fixed precision would round: thirds, sums with representation error,
  // subnormals, the extremes, negative zero, and a recorded trajectory.
  const double awkward[] = {1.0 / 3.0, 0.1 + 0.2, -2.0 / 7.0, 5e-324, 2.2250738585072014e-308,
                            1.7976931348623157e308, -0.0, 1e-5, 123456789.123456789,
                            -9.87654321e-12, 0.001, 65.38912345678901};
  std::vector<Row> rows;
  for (double a : awkward) {
    Row r = row_at(a, -a, a / 3.0);
    r.psi() = std::nextafter(a, 1.0);
    rows.push_back(r);
  }
  for (const Row& r : smooth_run(false)) {
    if (rows.size() > 3000) break;
    rows.push_back(r);
  }
  const adrc_test::TempDir tmp("adrc_csv_roundtrip");
  const auto& dir = tmp.path();
  const std::string path = (dir / "r.csv").string();
  adrc::sim::write_csv(path, rows);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::size_t k = 0;
  for (; std::getline(in, line); ++k) {
    ASSERT_LT(k, rows.size());
    const auto cells = split(line);
    const int columns = adrc::sim::paper_layout().columns();  // 11 common + the paper's 9 signals
    ASSERT_EQ(columns, 20);
    ASSERT_EQ(cells.size(), static_cast<std::size_t>(columns)) << line;
    const auto v = rows[k].values();
    for (int i = 0; i < columns; ++i) {
      const double back = std::strtod(cells[static_cast<std::size_t>(i)].c_str(), nullptr);
      ASSERT_EQ(std::memcmp(&back, &v[static_cast<std::size_t>(i)], sizeof back), 0)
          << "row " << k << " column " << i << ": '" << cells[static_cast<std::size_t>(i)] << "'";
    }
  }
  EXPECT_EQ(k, rows.size());
}

TEST(Csv, StreamedFileAppearsOnlyAtCommitAndHoldsEveryRow) {
  const adrc_test::TempDir tmp("adrc_csv_stream");
  const auto& dir = tmp.path();
  const std::string path = (dir / "s.csv").string();
  const std::size_t n = 10 * adrc::sim::CsvWriter::kBlock + 17;  // many blocks and a partial one
  {
    adrc::sim::CsvWriter w(path);
    for (std::size_t i = 0; i < n; ++i) w.write(row_at(static_cast<double>(i) * 1e-3, 1e-4, 0.5));
    EXPECT_FALSE(std::filesystem::exists(path)) << "visible before commit()";
    w.commit();
    EXPECT_EQ(w.rows(), n);
  }
  std::ifstream in(path);
  std::size_t lines = 0;
  std::string line, last;
  while (std::getline(in, line)) {
    ++lines;
    last = line;
  }
  EXPECT_EQ(lines, n + 1);
  EXPECT_DOUBLE_EQ(std::strtod(split(last)[0].c_str(), nullptr), static_cast<double>(n - 1) * 1e-3);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

TEST(Csv, StreamedNonFiniteValueFailsTheWriteAndLeavesNothing) {
  const adrc_test::TempDir tmp("adrc_csv_stream_nan");
  const auto& dir = tmp.path();
  std::string what;
  try {
    adrc::sim::CsvWriter w((dir / "n.csv").string());
    // Two bad rows in different blocks: the earlier one is reported, whichever formatter
    // thread meets its block first.
    ASSERT_LT(2 * adrc::sim::CsvWriter::kBlock, 5000u);
    for (std::size_t i = 0; i < 5000 + 2 * adrc::sim::CsvWriter::kBlock; ++i) {
      Row r = row_at(static_cast<double>(i) * 1e-3, 0, 0);
      if (i == 5000) r.x3 = INFINITY;
      if (i == 5000 + adrc::sim::CsvWriter::kBlock) r.u = NAN;
      w.write(r);
    }
    w.commit();
  } catch (const adrc::io_error& e) {
    what = e.what();
  }
  EXPECT_EQ(what, "refusing to write a non-finite value in column 'x3 [m]' at t = 5 s");
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Csv, AbandonedStreamLeavesNothing) {
  const adrc_test::TempDir tmp("adrc_csv_stream_abandon");
  const auto& dir = tmp.path();
  {
    adrc::sim::CsvWriter w((dir / "a.csv").string());
    for (std::size_t i = 0; i < 5 * adrc::sim::CsvWriter::kBlock; ++i) w.write(row_at(0, 0, 0));
  }  // no commit(): a run that failed or was stopped
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Csv, StreamedWriteOnAFullDiskThrowsAndLeavesNothing) {
  const adrc_test::TempDir tmp("adrc_csv_stream_full");
  const auto& dir = tmp.path();
  const std::string what = io_error_under_file_limit(64 * 1024, [&] {
    adrc::sim::CsvWriter w((dir / "big.csv").string());
    for (std::size_t i = 0; i < 20 * adrc::sim::CsvWriter::kBlock; ++i)
      w.write(row_at(1.0 / 3.0, 1.0 / 7.0, 1.0 / 9.0));
    w.commit();
  });
  EXPECT_NE(what.find("cannot write"), std::string::npos) << what;
  EXPECT_NE(what.find("File too large"), std::string::npos) << what;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Json, WritesNestedStructureAndRejectsNonFinite) {
  adrc::sim::JsonWriter w;
  w.begin_object().field("run", "x\"y").field("d", 0.001).key("phases").begin_array();
  w.begin_object().field("t0", 0.0).end_object();
  w.end_array().end_object();
  EXPECT_EQ(w.str(), "{\n  \"run\": \"x\\\"y\",\n  \"d\": 0.001,\n  \"phases\": [\n    {\n      \"t0\": 0\n    }\n  ]\n}\n");
  adrc::sim::JsonWriter bad;
  bad.begin_object();
  EXPECT_THROW(bad.field("v", NAN), adrc::io_error);
}

}  // namespace
