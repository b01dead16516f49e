// Tests of adrc/sim/monte_carlo.hpp: reproducibility across thread counts, sharding and merge,
// the parameter draw, the statistics and bad input.
#include "adrc/sim/monte_carlo.hpp"

#include <gtest/gtest.h>

#include "temp_dir.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace adrc::sim;

MonteCarloSpec short_spec() {
  MonteCarloSpec s;
  s.n = 7;
  s.seed = 42;
  s.spread = ParameterSpread::all(0.2);
  s.t_final = 3.0;
  return s;
}

std::string tmp_path(const std::string& name) {
  static const adrc_test::TempDir dir("adrc_mc");  // one fresh directory per test process
  return (dir / name).string();
}

TEST(MonteCarlo, SameSeedIsBitForBitOnOneAndTwoThreads) {
  const MonteCarloSpec s = short_spec();
  const std::string one = monte_carlo_csv(s, run_monte_carlo(s, {}, 1));
  const std::string two = monte_carlo_csv(s, run_monte_carlo(s, {}, 2));
  EXPECT_EQ(one, two);
  MonteCarloSpec other = s;
  other.seed = 43;
  EXPECT_NE(monte_carlo_csv(other, run_monte_carlo(other, {}, 2)).substr(400), one.substr(400));
}

TEST(MonteCarlo, SampledModelIsReproducibleToo) {
  MonteCarloSpec s = short_spec();
  s.model = MonteCarloModel::Sampled;
  s.n = 2;
  s.t_final = 0.4;
  EXPECT_EQ(monte_carlo_csv(s, run_monte_carlo(s, {}, 1)), monte_carlo_csv(s, run_monte_carlo(s, {}, 2)));
}

// The study's line names the cascade's commanded-voltage limit when it is set, and only then
// (the line of every earlier study is unchanged).
TEST(MonteCarlo, SpecLineNamesTheCommandedVoltageLimit) {
  MonteCarloSpec s = short_spec();
  EXPECT_EQ(s.spec_line().find("command_u_limit"), std::string::npos);
  s.gains.u_limit = 2.5;
  EXPECT_NE(s.spec_line().find(" command_u_limit=2.5"), std::string::npos) << s.spec_line();
}

// The play inverse's model-based options appear in the line only when on, each by name (a study
// of design 11 is told apart from one of design 10, and from the stored design's).
TEST(MonteCarlo, SpecLineNamesTheResidualOptionsOnlyWhenOn) {
  MonteCarloSpec s = short_spec();
  s.controller.kind = ControllerKind::PlayInverse;
  const std::string plain = s.spec_line();
  EXPECT_EQ(plain.find("gamma_residual"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("residual_at_rest"), std::string::npos) << plain;
  s.controller.play_inverse.gamma_residual = true;
  s.controller.play_inverse.residual_filter_ratio = 0.1;
  const std::string slow = s.spec_line();
  EXPECT_NE(slow.find(" gamma_residual=1 residual_filter_ratio=0.1"), std::string::npos) << slow;
  EXPECT_EQ(slow.find("residual_at_rest"), std::string::npos) << slow;
  s.controller.play_inverse.residual_at_rest = true;
  const std::string rest = s.spec_line();
  EXPECT_NE(rest.find(" gamma_residual=1 residual_filter_ratio=0.1 residual_at_rest=1"), std::string::npos) << rest;
}

TEST(MonteCarlo, RunIDependsOnlyOnSeedAndI) {
  const MonteCarloSpec s = short_spec();
  const auto all = run_monte_carlo(s, {}, 2);
  const MonteCarloResult r5 = run_monte_carlo_one(s, 5);
  EXPECT_EQ(r5.truth.m1, all[5].truth.m1);
  EXPECT_EQ(r5.bands, all[5].bands);
}

TEST(MonteCarlo, MergedShardsEqualTheUnshardedRun) {
  const MonteCarloSpec s = short_spec();
  const std::string whole = monte_carlo_csv(s, run_monte_carlo(s, {}, 2));
  std::vector<std::string> files;
  long covered = 0;
  for (long k = 2; k >= 0; --k) {  // out of order on purpose
    const Shard sh{k, 3};
    const auto part = run_monte_carlo(s, sh, 1);
    covered += static_cast<long>(part.size());
    files.push_back(tmp_path("shard" + std::to_string(k) + ".csv"));
    write_file_atomically(files.back(), monte_carlo_csv(s, part));
  }
  EXPECT_EQ(covered, 7);
  EXPECT_EQ(table_csv(merge_monte_carlo(files)), whole);
  // Incomplete or overlapping sets are refused.
  EXPECT_THROW(merge_monte_carlo({files[0], files[1]}), adrc::invalid_argument);
  EXPECT_THROW(merge_monte_carlo({files[0], files[0], files[1], files[2]}), adrc::invalid_argument);
  // So is a shard of another study.
  MonteCarloSpec other = s;
  other.seed = 1;
  const std::string foreign = tmp_path("foreign.csv");
  write_file_atomically(foreign, monte_carlo_csv(other, run_monte_carlo(other, Shard{0, 3}, 1)));
  try {
    merge_monte_carlo({foreign, files[0], files[1]});
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("different study"), std::string::npos) << e.what();
  }
  for (const auto& f : files) std::remove(f.c_str());
  std::remove(foreign.c_str());
}

TEST(MonteCarlo, ShardsPartitionTheRuns) {
  for (long total : {1L, 7L, 100L})
    for (long n : {1L, 3L, 8L}) {
      long expect = 0;
      for (long k = 0; k < n; ++k) {
        const Shard sh{k, n};
        EXPECT_EQ(sh.begin(total), expect);
        EXPECT_GE(sh.end(total), sh.begin(total));
        EXPECT_LE(sh.end(total) - sh.begin(total), total / n + 1);
        expect = sh.end(total);
      }
      EXPECT_EQ(expect, total);
    }
  EXPECT_EQ(Shard::parse("2/5").k, 2);
  EXPECT_EQ(Shard::parse("2/5").n, 5);
  for (const char* bad : {"5/5", "1/0", "-1/2", "a/b", "1", "/2", "2/", "1/2/3", " 1/2", ""})
    EXPECT_THROW(Shard::parse(bad), adrc::invalid_argument) << bad;
}

TEST(MonteCarlo, DrawsStayInsideTheSpreadAndZeroSpreadIsNominal) {
  MonteCarloSpec s = short_spec();
  const adrc::PlantParameters<double> nom;
  double mean_m1 = 0;
  const int n = 4000;
  for (long i = 0; i < n; ++i) {
    const auto t = draw_parameters(s, nom, i);
    ASSERT_LE(std::abs(t.k2 / nom.k2 - 1), 0.2);
    ASSERT_LE(std::abs(t.d / nom.d - 1), 0.2);
    mean_m1 += t.m1 / nom.m1 - 1;
  }
  // Uniform on [-0.2, 0.2): mean 0, standard error 0.2/sqrt(3 n).
  EXPECT_NEAR(mean_m1 / n, 0.0, 4 * 0.2 / std::sqrt(3.0 * n));
  s.spread = ParameterSpread::all(0.0);
  const auto t = draw_parameters(s, nom, 3);
  EXPECT_EQ(t.m1, nom.m1);
  EXPECT_EQ(t.ka, nom.ka);
}

TEST(MonteCarlo, StatisticsAreNearestRank) {
  std::vector<MonteCarloRecord> rs;
  for (long i = 0; i < 20; ++i) rs.push_back({i, false, i % 5 == 0, double(i), {double(i + 1)}});
  rs.push_back({20, true, false, 0.0, {}});
  const auto s = summarize(rs);
  EXPECT_EQ(s.runs, 21);
  EXPECT_EQ(s.diverged, 1);
  EXPECT_EQ(s.hit_limit, 4);
  ASSERT_EQ(s.phases.size(), 1u);
  EXPECT_EQ(s.phases[0].runs, 20);
  EXPECT_EQ(s.phases[0].median, 10.0);  // rank ceil(0.5·20) = 10 of 1..20
  EXPECT_EQ(s.phases[0].p95, 19.0);     // rank ceil(0.95·20) = 19
  EXPECT_EQ(s.phases[0].max, 20.0);
}

TEST(MonteCarlo, DivergingRunsAreCountedNotThrown) {
  // kp2 = kd2 = 0 is never stable (docs/model.md): every run diverges, is reported with the
  // solver's message and no bands, and the study still completes.
  MonteCarloSpec s = short_spec();
  s.n = 3;
  s.gains.kp2 = 0;
  s.gains.kd2 = 0;
  const auto rs = run_monte_carlo(s, {}, 2);
  for (const auto& r : rs) {
    EXPECT_TRUE(r.diverged);
    EXPECT_TRUE(r.bands.empty());
    EXPECT_NE(r.failure.find("DIVERGED"), std::string::npos) << r.failure;
  }
  const auto sum = summarize(rs);
  EXPECT_EQ(sum.diverged, 3);
  EXPECT_TRUE(sum.phases.empty());
  const std::string csv = monte_carlo_csv(s, rs);
  EXPECT_NE(csv.find("kp2=0 kd2=0"), std::string::npos);
}

TEST(MonteCarlo, BandAtLimitMarksSaturationInTheLastBandWindow) {
  // A Sampled run applies clamp(u, ±u_limit): with a 0.05 V amplifier the loop cannot hold the
  // reference, so the last phase's band window sees the applied u at the limit in every run;
  // with 10 V the same short runs stay inside it. The flag survives the CSV and the summary.
  MonteCarloSpec s = short_spec();
  s.model = MonteCarloModel::Sampled;
  s.n = 2;
  s.t_final = 0.4;
  for (const double limit : {0.05, 10.0}) {
    s.u_limit = limit;
    const auto rs = run_monte_carlo(s, {}, 2);
    for (const auto& r : rs) {
      ASSERT_FALSE(r.diverged) << r.failure;
      EXPECT_LE(r.max_abs_u_band, limit);  // the applied u never exceeds the amplifier
      EXPECT_EQ(r.band_at_limit, limit < 1.0) << "u_limit " << limit << ", max|u| band " << r.max_abs_u_band;
      if (limit < 1.0) EXPECT_EQ(r.max_abs_u_band, limit);
      else EXPECT_GT(r.max_abs_u_band, 0.0);
    }
    const std::string path = tmp_path("band_at_limit.csv");
    write_file_atomically(path, monte_carlo_csv(s, rs));
    const MonteCarloSummary sum = summarize(read_monte_carlo_csv(path));
    EXPECT_EQ(sum.band_at_limit, limit < 1.0 ? 2 : 0);
    EXPECT_EQ(sum.band_at_limit, summarize(rs).band_at_limit);
  }
  // Continuous: the flag is max_abs_u_band >= u_limit with no amplifier in the loop.
  MonteCarloSpec c = short_spec();
  c.n = 3;
  c.u_limit = 1e-3;
  for (const auto& r : run_monte_carlo(c, {}, 2)) {
    EXPECT_LE(r.max_abs_u_band, r.max_abs_u);
    EXPECT_GT(r.max_abs_u_band, c.u_limit);
    EXPECT_TRUE(r.band_at_limit);
  }
}

TEST(MonteCarlo, BadSpecsAreNamed) {
  auto expect_error = [](MonteCarloSpec s, const char* text) {
    try {
      run_monte_carlo(s, {}, 1);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  MonteCarloSpec s = short_spec();
  s.n = 0;
  expect_error(s, "MonteCarloSpec.n = 0");
  s = short_spec();
  s.spread.k2 = -0.1;
  expect_error(s, "ParameterSpread.k2 = -0.1");
  s = short_spec();
  s.spread.m1 = 1.0;
  expect_error(s, "ParameterSpread.m1 = 1");
  s = short_spec();
  s.run = "fig99";
  expect_error(s, "unknown paper run 'fig99'");
  s = short_spec();
  s.t_final = std::nan("");
  expect_error(s, "MonteCarloSpec.t_final = nan");
}

}  // namespace

namespace {

// Known-answer vectors, so that "the same numbers on any machine" is tested rather than assumed.
// The expected values come from an independent Python implementation of the published
// algorithms (arbitrary-precision integers, IEEE doubles), itself checked against the authors'
// vectors: SplitMix64 from state 0 gives 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4,
// 0x06c45d188009454f; xoshiro256** from the state {1, 2, 3, 4} gives 11520, 0, 1509978240,
// 1215971899390074240 (the latter is not reachable through the seeding constructor, so the
// SplitMix64-seeded stream is checked instead).
TEST(Random, KnownAnswerVectors) {
  std::uint64_t state = 0;
  EXPECT_EQ(adrc::sim::splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(adrc::sim::splitmix64(state), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(adrc::sim::splitmix64(state), 0x06c45d188009454fULL);
  adrc::sim::Xoshiro256ss x(42);
  EXPECT_EQ(x.next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(x.next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(x.next(), 0xae17533239e499a1ULL);
  EXPECT_EQ(adrc::sim::seed_for(1, 0), 0x5e41ab087439611eULL);
  EXPECT_EQ(adrc::sim::seed_for(1, 1), 0x23a7f6b5d2d552d8ULL);
  EXPECT_EQ(adrc::sim::seed_for(1, 2), 0x2d826501f134ef03ULL);
}

TEST(Random, DrawParametersKnownAnswers) {
  adrc::sim::MonteCarloSpec spec;  // seed 1, ±10 % on all eight parameters
  adrc::PlantParameters<double> nominal;
  nominal.m1 = 0.49;
  nominal.m2 = 0.49;
  nominal.k1 = 121.61;
  nominal.k2 = 77.81;
  nominal.b1 = 1.73;
  nominal.b2 = 1.84;
  nominal.ka = 1.19;
  nominal.d = 0.001;
  const double want[2][8] = {
      {0.4779457614810081, 0.5304536410130649, 110.0186541211646, 71.45561043860049,
       1.6928275440323626, 1.7170414415296356, 1.1597788616304812, 0.0010147670681825058},
      {0.5182542360483676, 0.4840713483783034, 133.3817521702059, 76.22332957659897,
       1.7913551709859032, 1.8586612915936915, 1.0804765221995267, 0.0010170506605960252}};
  for (long i = 0; i < 2; ++i) {
    const auto t = adrc::sim::draw_parameters(spec, nominal, i);
    const double got[8] = {t.m1, t.m2, t.k1, t.k2, t.b1, t.b2, t.ka, t.d};
    for (int j = 0; j < 8; ++j) EXPECT_EQ(got[j], want[i][j]) << "run " << i << " parameter " << j;
  }
}

}  // namespace
