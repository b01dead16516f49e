// Long-run stability (ctest label "long"): one hour of simulated time of the fig08 closed loop
// on CVODE with both compensations on from t = 0. No state may become non-finite or diverge
// (simulate_cvode checks every output), and the error band of the first 10 minutes after the
// start-up transient, [60, 600) s, and of the last 10 minutes, [3000, 3600] s, must agree within
// 5 %: the loop neither drifts nor slowly loses its sliding modes.
#include <gtest/gtest.h>

#include <cmath>

#include "adrc/sim/paper_runs.hpp"

namespace {

using namespace adrc::sim;

TEST(LongRun, OneHourWithoutDriftOrNaN) {
  const SolverSettings s;
  adrc::ClosedLoopConfig<double> cfg = paper_config(paper_run("fig08_tracking_d0.001"), s);
  cfg.schedule = {0.0, 0.0};
  const adrc::ClosedLoop<double> loop(cfg);
  SimulationOptions opt;
  opt.t_final = 3600.0;
  opt.output_dt = 1e-2;
  double first = 0, last = 0, max_abs_x = 0;
  long samples = 0;
  const SolverStats st = simulate_cvode(loop, State12::Zero(), opt, s.cvode, adrc::sim::SampleFn12([&](double t, const State12& x) {
    const double e1 = std::abs(loop.evaluate(t, x).ctrl.e1);
    if (t >= 60.0 && t < 600.0) first = std::max(first, e1);
    if (t >= 3000.0) last = std::max(last, e1);
    for (int i = 0; i < 12; ++i) ASSERT_TRUE(std::isfinite(x(i))) << "t=" << t;
    max_abs_x = std::max(max_abs_x, std::abs(x(2)));
    ++samples;
  }));
  EXPECT_EQ(samples, 360001);
  EXPECT_GT(first, 1e-5);                // a real band, not an empty window
  EXPECT_NEAR(last / first, 1.0, 0.05);  // no drift over the hour
  EXPECT_LT(max_abs_x, 0.011);           // x3 stays at the reference amplitude
  std::printf("first 10 min band %.4e m, last 10 min %.4e m, %ld CVODE steps\n", first, last, st.steps);
}

}  // namespace
