// adrc benchmarks (Google Benchmark). Run through ./scripts/bench.sh, which builds in Release,
// runs this binary once (so that every ratio is formed from medians measured in the same
// process) and writes build/bench/bench.json and the table of docs/performance.md.
//
// Benchmarks:
//   PaperRun/cvode        one full 60 s fig08 closed-loop run with the reproduction's CVODE
//                         settings; output every 1 ms (e1, u) and the per-phase error bands
//   PaperRun/euler_1e-5   the same with the paper's exact-sign explicit Euler at Ts = 1e-5 s
//   PaperRun/odeint_dopri5  the same right-hand side with boost odeint's best fit here, the
//                         controlled dopri5 (rosenbrock4 is measured on 0.5 s only: it needs
//                         millions of steps); odeint is a benchmark-only dependency
//   ControllerUpdate<T>   one sampled-data step of controller + both observers + both filters
//   Rhs, Jacobian         one closed-loop right-hand side; one AutoDiff 12×12 Jacobian
//   JacobianSimulateCvode the same Jacobian by sim::loop_jacobian (simulate_cvode's, 20 derivatives)
//   Horizon/*             cost against the simulated horizon (CVODE, Euler)
//   SampledTs/*           10 s of the experiment emulation (adrc/sim/sampled_simulation.hpp)
//                         against Ts: with the default RK4 substep (≤ 5e-6 s) and with one
//                         substep per sample
//   SampledPlant/rk4|cvode  0.5 s of the emulation with each plant integrator (the choice)
//   MonteCarlo/threads:K  a 16-run, 60 s continuous study on K threads → runs/s, efficiency
//   MonteCarlo/runs:N     N runs on 2 threads (scaling with the number of runs)
// Before timing, the error bands of the CVODE, Euler and odeint runs are compared and written
// to --accuracy FILE (JSON): the speed comparison is only meaningful at equal accuracy.
#include <benchmark/benchmark.h>

#include <adrc/sampled_controller.hpp>
#include <adrc/sim/improved.hpp>
#include <adrc/sim/monte_carlo.hpp>
#include <adrc/sim/paper_runs.hpp>

#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace {

namespace sim = adrc::sim;
using State12 = sim::State12;
const char* kRun = "fig08_tracking_d0.001";

/// Records what the error bands need (t, e1, u) at the output grid.
struct BandSampler {
  const adrc::ClosedLoop<double>* loop;
  std::vector<sim::Row>* rows;
  void operator()(double t, const State12& x) const {
    const auto s = loop->evaluate(t, x);
    sim::Row r{};
    r.t = t;
    r.e1 = s.ctrl.e1;
    r.u = s.ctrl.u;
    rows->push_back(r);
  }
};

std::vector<sim::PhaseMetrics> bands(const adrc::ClosedLoop<double>& loop, const std::vector<sim::Row>& rows,
                                     double t_final) {
  const auto& run = sim::paper_run(kRun);
  return sim::phase_metrics(rows, run.kind, loop.config().schedule, t_final, loop.events(0.0, t_final));
}

std::vector<sim::PhaseMetrics> run_cvode(double t_final, double epsilon = 0.0) {
  sim::SolverSettings s;
  if (epsilon > 0) s.phi.epsilon = epsilon;
  const adrc::ClosedLoop<double> loop(sim::paper_config(sim::paper_run(kRun), s));
  sim::SimulationOptions opt;
  opt.t_final = t_final;
  std::vector<sim::Row> rows;
  rows.reserve(static_cast<std::size_t>(opt.num_outputs() + 1));
  sim::simulate_cvode(loop, State12::Zero(), opt, s.cvode, BandSampler{&loop, &rows});
  return bands(loop, rows, t_final);
}

std::vector<sim::PhaseMetrics> run_euler(double t_final, double ts) {
  const auto s = sim::euler_settings(ts);
  const adrc::ClosedLoop<double> loop(sim::paper_config(sim::paper_run(kRun), s));
  sim::SimulationOptions opt;
  opt.t_final = t_final;
  std::vector<sim::Row> rows;
  rows.reserve(static_cast<std::size_t>(opt.num_outputs() + 1));
  sim::simulate_euler(loop, State12::Zero(), opt, ts, BandSampler{&loop, &rows});
  return bands(loop, rows, t_final);
}

// boost odeint on the same regularized right-hand side (ε and tolerances of the reproduction;
// odeint takes one scalar atol, so the tightest of ours, ε/100, is used for every state).
namespace odeint = boost::numeric::odeint;
using UVector = boost::numeric::ublas::vector<double>;
using UMatrix = boost::numeric::ublas::matrix<double>;

std::vector<sim::PhaseMetrics> run_odeint(bool rosenbrock, double t_final, long* steps_out = nullptr) {
  const sim::SolverSettings s;
  const adrc::ClosedLoop<double> loop(sim::paper_config(sim::paper_run(kRun), s));
  using AD = Eigen::AutoDiffScalar<State12>;
  const adrc::ClosedLoop<AD> ad = loop.cast<AD>();
  const double atol = s.phi.epsilon / 100.0, rtol = s.cvode.rtol;
  std::vector<sim::Row> rows;
  rows.reserve(60001);
  BandSampler sampler{&loop, &rows};
  long steps = 0;
  std::vector<double> bounds = {0.0};
  for (double e : loop.events(0.0, t_final)) bounds.push_back(e);
  bounds.push_back(t_final);
  UVector x(12, 0.0);
  sampler(0.0, State12::Zero());
  for (std::size_t seg = 0; seg + 1 < bounds.size(); ++seg) {
    std::vector<double> times;
    times.push_back(bounds[seg]);
    for (long k = std::lround(bounds[seg] * 1000) + 1; k <= std::lround(bounds[seg + 1] * 1000); ++k)
      times.push_back(static_cast<double>(k) * 1e-3);
    auto obs = [&](const UVector& u, double t) {
      if (t == bounds[seg]) return;  // already recorded at the end of the previous segment
      State12 X;
      for (int i = 0; i < 12; ++i) X(i) = u(i);
      sampler(t, X);
    };
    if (rosenbrock) {
      auto f = [&](const UVector& u, UVector& du, double t) {
        State12 X;
        for (int i = 0; i < 12; ++i) X(i) = u(i);
        const State12 d = loop.derivative(t, X);
        for (int i = 0; i < 12; ++i) du(i) = d(i);
      };
      auto jac = [&](const UVector& u, UMatrix& J, double t, UVector& dfdt) {
        Eigen::Matrix<AD, 12, 1> Xa;
        for (int i = 0; i < 12; ++i) Xa(i) = AD(u(i), 12, i);
        const auto fa = ad.derivative(AD(t), Xa);
        for (int i = 0; i < 12; ++i)
          for (int j = 0; j < 12; ++j) J(i, j) = fa(i).derivatives()(j);
        // ∂f/∂t by a central difference (the reference is the only explicit time dependence).
        const double h = 1e-7;
        State12 X;
        for (int i = 0; i < 12; ++i) X(i) = u(i);
        const State12 d = (loop.derivative(t + h, X) - loop.derivative(t - h, X)) / (2 * h);
        for (int i = 0; i < 12; ++i) dfdt(i) = d(i);
      };
      steps += static_cast<long>(odeint::integrate_times(
          odeint::make_dense_output(atol, rtol, odeint::rosenbrock4<double>()),
          std::make_pair(f, jac), x, times.begin(), times.end(), 1e-4, obs));
    } else {
      auto f = [&](const UVector& u, UVector& du, double t) {
        State12 X;
        for (int i = 0; i < 12; ++i) X(i) = u(i);
        const State12 d = loop.derivative(t, X);
        for (int i = 0; i < 12; ++i) du(i) = d(i);
      };
      steps += static_cast<long>(odeint::integrate_times(
          odeint::make_dense_output(atol, rtol, odeint::runge_kutta_dopri5<UVector>()), f, x,
          times.begin(), times.end(), 1e-5, obs));
    }
  }
  if (steps_out) *steps_out = steps;
  return bands(loop, rows, t_final);
}

void BM_PaperRunCvode(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(run_cvode(60.0));
}
/// The same with the previous reproduction boundary layer ε = 1e-6 m (now 1e-5 m).
void BM_PaperRunCvodeEps1e6(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(run_cvode(60.0, 1e-6));
}
void BM_PaperRunEuler(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(run_euler(60.0, 1e-5));
}
void BM_PaperRunOdeintDopri5(benchmark::State& st) {
  long steps = 0;
  for (auto _ : st) benchmark::DoNotOptimize(run_odeint(false, 60.0, &steps));
  st.counters["steps"] = static_cast<double>(steps);
}
/// rosenbrock4 needs millions of steps even for 0.5 s (docs/performance.md): a short horizon.
void BM_OdeintRosenbrockShort(benchmark::State& st) {
  long steps = 0;
  for (auto _ : st) benchmark::DoNotOptimize(run_odeint(true, 0.5, &steps));
  st.counters["steps"] = static_cast<double>(steps);
}
void BM_HorizonCvode(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(run_cvode(static_cast<double>(st.range(0))));
}
void BM_HorizonEuler(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(run_euler(static_cast<double>(st.range(0)), 1e-5));
}

/// 10 s of the experiment emulation of fig10 for Ts = 10^-arg; substep: 0 = the default RK4
/// substep (≤ 5e-6 s), 1 = one RK4 step per sample.
void sampled_ts(benchmark::State& st, bool one_substep) {
  const double ts = std::pow(10.0, -static_cast<double>(st.range(0)));
  const auto& run = sim::paper_run("fig10_tracking_d0.001_exp");
  auto so = sim::SampledOptions::experiment();
  so.ts = ts;
  if (one_substep) so.plant_max_step = ts;
  const auto settings = sim::experiment_settings(so);
  sim::SimulationOptions opt;
  opt.t_final = 10.0;
  long samples = 0;
  for (auto _ : st) {
    const auto r = sim::run_paper(run, settings, opt);
    samples = r.sampled.samples;
    benchmark::DoNotOptimize(r.phases);
  }
  st.counters["samples"] = static_cast<double>(samples);
  st.counters["substeps"] = static_cast<double>(so.substeps());
}
void BM_SampledTs(benchmark::State& st) { sampled_ts(st, false); }
void BM_SampledTsOneSubstep(benchmark::State& st) { sampled_ts(st, true); }

/// 0.5 s of the ideal emulation (smooth backlash) with the plant integrated by RK4 (arg 0) or
/// by CVODE re-initialized at every sample (arg 1).
void BM_SampledPlant(benchmark::State& st) {
  const auto& run = sim::paper_run("fig08_tracking_d0.001");
  auto so = sim::SampledOptions::ideal(1e-5);
  if (st.range(0) == 1) {
    so.integrator = sim::PlantIntegrator::Cvode;
    so.cvode.rtol = 1e-10;
  }
  sim::SimulationOptions opt;
  opt.t_final = 0.5;
  for (auto _ : st) benchmark::DoNotOptimize(sim::run_paper(run, sim::experiment_settings(so), opt).phases);
}

sim::MonteCarloSpec mc_spec(long n) {
  sim::MonteCarloSpec s;
  s.n = n;
  s.seed = 7;
  s.spread = sim::ParameterSpread::all(0.1);
  return s;
}
/// A 16-run study (fig08, ±10 %, 60 s, continuous) on st.range(0) threads.
void BM_MonteCarloThreads(benchmark::State& st) {
  const auto spec = mc_spec(16);
  for (auto _ : st)
    benchmark::DoNotOptimize(sim::run_monte_carlo(spec, {}, static_cast<unsigned>(st.range(0))));
  st.counters["runs_per_s"] = benchmark::Counter(16.0 * static_cast<double>(st.iterations()),
                                                 benchmark::Counter::kIsRate);
}
/// st.range(0) runs on 2 threads.
void BM_MonteCarloRuns(benchmark::State& st) {
  const auto spec = mc_spec(st.range(0));
  for (auto _ : st) benchmark::DoNotOptimize(sim::run_monte_carlo(spec, {}, 2));
}

template <typename T>
void BM_ControllerUpdate(benchmark::State& st) {
  adrc::ClosedLoopConfig<T> c;
  c.phi = {adrc::Switching::Sign, T(0)};
  c.schedule = {0.0, 0.0};  // both compensations on: every term is computed
  adrc::SampledController<T> sc(c, T(1e-5), adrc::SampledDiscretization::ZohFilters);
  const adrc::ReferenceSample<T> ref{T(0.004), T(0.009), T(-0.004), T(0), T(0)};
  T y1 = T(0.001), y2 = T(0.002);
  long k = 0;
  for (auto _ : st) {
    const auto s = sc.step(T(50), y1, y2, ref);
    benchmark::DoNotOptimize(s.ctrl.u);
    y1 += T(1e-9) * static_cast<T>(k & 7);  // keep the inputs changing
    ++k;
  }
}

void BM_Rhs(benchmark::State& st) {
  const adrc::ClosedLoop<double> loop(sim::paper_config(sim::paper_run(kRun), sim::SolverSettings{}));
  State12 X = State12::Constant(1e-3);
  double t = 45.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(X);
    const State12 d = loop.derivative(t, X);
    benchmark::DoNotOptimize(d);
    t += 1e-9;
  }
}

void BM_Jacobian(benchmark::State& st) {
  const adrc::ClosedLoop<double> loop(sim::paper_config(sim::paper_run(kRun), sim::SolverSettings{}));
  using AD = Eigen::AutoDiffScalar<State12>;
  const adrc::ClosedLoop<AD> ad = loop.cast<AD>();
  State12 X = State12::Constant(1e-3);
  Eigen::Matrix<double, 12, 12> J;
  for (auto _ : st) {
    Eigen::Matrix<AD, 12, 1> Xa;
    for (int i = 0; i < 12; ++i) Xa(i) = AD(X(i), 12, i);
    const auto f = ad.derivative(AD(45.0), Xa);
    for (int i = 0; i < 12; ++i) J.row(i) = f(i).derivatives().transpose();
    benchmark::DoNotOptimize(J);
  }
}

/// The same Jacobian by sim::loop_jacobian, the function simulate_cvode calls (JacobianScalar,
/// sim::kJacobianStates derivatives).
void BM_JacobianSimulateCvode(benchmark::State& st) {
  const adrc::ClosedLoop<double> loop(sim::paper_config(sim::paper_run(kRun), sim::SolverSettings{}));
  const auto ad = loop.cast<sim::JacobianScalar>();
  const State12 X = State12::Constant(1e-3);
  for (auto _ : st) {
    Eigen::Matrix<double, 12, 12> J = sim::loop_jacobian<12>(ad, 45.0, X);
    benchmark::DoNotOptimize(J);
  }
}

void write_accuracy(const std::string& path) {
  long dp_steps = 0;
  const auto cv = run_cvode(60.0), eu = run_euler(60.0, 1e-5), ro = run_odeint(false, 60.0, &dp_steps);
  sim::JsonWriter w;
  w.begin_object();
  auto dump = [&](const char* name, const std::vector<sim::PhaseMetrics>& m) {
    w.key(name).begin_array();
    for (const auto& p : m) w.value(p.max_abs_e1);
    w.end_array();
  };
  dump("cvode_max_abs_e1", cv);
  dump("euler_max_abs_e1", eu);
  dump("odeint_dopri5_max_abs_e1", ro);
  double worst = 0, worst_ro = 0;
  for (std::size_t k = 0; k < cv.size(); ++k) {
    worst = std::max(worst, std::abs(cv[k].max_abs_e1 - eu[k].max_abs_e1) / eu[k].max_abs_e1);
    worst_ro = std::max(worst_ro, std::abs(ro[k].max_abs_e1 - eu[k].max_abs_e1) / eu[k].max_abs_e1);
  }
  w.field("cvode_vs_euler_max_rel_diff", worst);
  w.field("odeint_vs_euler_max_rel_diff", worst_ro);
  w.field("odeint_dopri5_steps", dp_steps);
  w.end_object();
  sim::write_file_atomically(path, w.str());
  std::printf("accuracy: CVODE vs Euler max relative difference of the phase bands %.3f %% "
              "(target <= 1 %%); odeint dopri5 vs Euler %.3f %%\n",
              100 * worst, 100 * worst_ro);
}

}  // namespace

BENCHMARK(BM_PaperRunCvode)->Name("PaperRun/cvode")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_PaperRunCvodeEps1e6)->Name("PaperRun/cvode_eps1e-6")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_PaperRunEuler)->Name("PaperRun/euler_1e-5")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_PaperRunOdeintDopri5)->Name("PaperRun/odeint_dopri5")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_OdeintRosenbrockShort)->Name("Odeint/rosenbrock4_0.5s")->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);
// The cost of each controller of the comparison (docs/comparison.md), ns per call: one
// sampled step at the ECP's Ts = 0.884 ms, and one right-hand side of its continuous closed
// loop (plant + controller), at the rules' defaults. The paper controller's sampled step is
// ControllerUpdate/double; its right-hand side is Rhs.
template <typename C>
void BM_ControllerStep(benchmark::State& st, C c) {
  const auto d = c.discretize(8.84e-4);
  typename C::State z = C::State::Zero();
  const adrc::ReferenceSample<double> ref{0.004, 0.009, -0.004, 0, 0};
  double y1 = 0.001;
  long k = 0;
  for (auto _ : st) {
    const auto s = d.step(50.0, z, {y1, 0.002}, ref);
    z = s.next;
    benchmark::DoNotOptimize(s.u);
    y1 += 1e-9 * static_cast<double>(k & 7);
    ++k;
  }
}

template <typename Loop>
void BM_LoopRhs(benchmark::State& st, Loop loop) {
  typename Loop::State X = Loop::State::Constant(1e-3);
  double t = 45.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(X);
    const typename Loop::State d = loop.derivative(t, X);
    benchmark::DoNotOptimize(d);
    t += 1e-9;
  }
}

adrc::ClosedLoop<double> backlash_inverse_loop() {
  adrc::ClosedLoopConfig<double> c = sim::paper_config(sim::paper_run(kRun), sim::SolverSettings{});
  c.inverse = adrc::BacklashInverse::from_rule(c.nominal.d);
  c.schedule.gamma_on = std::numeric_limits<double>::infinity();
  return adrc::ClosedLoop<double>(c);
}
template <typename C>
adrc::ControlLoop<C> loop_of(const C& c) {
  return adrc::ControlLoop<C>(adrc::TwoMassPlant<double>(adrc::PlantParameters<double>{}), c,
                              adrc::SineReference<double>(0.01, 1.0));
}

BENCHMARK_CAPTURE(BM_ControllerStep, ladrc, adrc::CascadedLadrc<double>{})->Name("ControllerStep/ladrc");
BENCHMARK_CAPTURE(BM_ControllerStep, pid, adrc::CascadedPid<double>{})->Name("ControllerStep/pid");
BENCHMARK_CAPTURE(BM_LoopRhs, ladrc, loop_of(adrc::CascadedLadrc<double>{}))->Name("LoopRhs/ladrc");
BENCHMARK_CAPTURE(BM_LoopRhs, pid, loop_of(adrc::CascadedPid<double>{}))->Name("LoopRhs/pid");
BENCHMARK_CAPTURE(BM_LoopRhs, backlash_inverse, backlash_inverse_loop())->Name("LoopRhs/backlash_inverse");
// The improved design (docs/improved.md): the paper's controller + the play-model inverse (10
// states; 11 with the slew-limited crossing).
// The play-model inverse at the paper's gains and the rule's width (play_inverse), and at the
// improved design's stored setting (adrc/sim/improved.hpp; improved): the same structure, with
// kp1, w/d and the super-twisting observers' λ set, so their difference is the setting's cost.
// SlewLimited: design 18's 11-state form (the slew-limited crossing, adrc/play_inverse_adrc.hpp)
// at the stored setting with its rule's a = 3.6 m/s² and Tf = 10 ms (improved_slew): its
// difference from `improved` is the option's cost.
// GapFilter: design 19's 15-state form (the deflection-filter gap estimate) on top of the slew
// limit, at its rule a = 50 1/s, beta = 0.1 and gamma = 1 1/s (improved_gapfilter): its
// difference from `improved_slew` is the estimate's cost (gamma only scales one product).
template <bool SlewLimited = false, bool GapFilter = false>
adrc::PlayInverseAdrc<double, SlewLimited, GapFilter> play_inverse_controller(bool stored_setting) {
  adrc::ClosedLoopConfig<double> c = sim::paper_config(sim::paper_run(kRun), sim::SolverSettings{});
  sim::ControllerSpec spec;
  if (stored_setting) sim::apply_improved(spec, c.gains, c.observer);
  if constexpr (SlewLimited) {
    spec.play_inverse.crossing_accel = 3.6;
    spec.play_inverse.crossing_time = 0.01;
  }
  if constexpr (GapFilter) {
    spec.play_inverse.gap_rate = 1.0;
    spec.play_inverse.gap_bound = 0.1;
    spec.play_inverse.gap_filter = 50.0;
  }
  return adrc::PlayInverseAdrc<double, SlewLimited, GapFilter>(c.nominal, c.gains, c.observer, c.filter, c.phi, c.schedule,
                                                    spec.play_inverse);
}
BENCHMARK_CAPTURE(BM_LoopRhs, play_inverse, loop_of(play_inverse_controller(false)))->Name("LoopRhs/play_inverse");
BENCHMARK_CAPTURE(BM_ControllerStep, play_inverse, play_inverse_controller(false))->Name("ControllerStep/play_inverse");
BENCHMARK_CAPTURE(BM_LoopRhs, improved, loop_of(play_inverse_controller(true)))->Name("LoopRhs/improved");
BENCHMARK_CAPTURE(BM_ControllerStep, improved, play_inverse_controller(true))->Name("ControllerStep/improved");
BENCHMARK_CAPTURE(BM_LoopRhs, improved_slew, loop_of(play_inverse_controller<true>(true)))->Name("LoopRhs/improved_slew");
BENCHMARK_CAPTURE(BM_ControllerStep, improved_slew, play_inverse_controller<true>(true))->Name("ControllerStep/improved_slew");
BENCHMARK_CAPTURE(BM_LoopRhs, improved_gapfilter, loop_of(play_inverse_controller<true, true>(true)))->Name("LoopRhs/improved_gapfilter");
BENCHMARK_CAPTURE(BM_ControllerStep, improved_gapfilter, play_inverse_controller<true, true>(true))->Name("ControllerStep/improved_gapfilter");
BENCHMARK(BM_ControllerUpdate<double>)->Name("ControllerUpdate/double");
BENCHMARK(BM_ControllerUpdate<float>)->Name("ControllerUpdate/float");
BENCHMARK(BM_Rhs)->Name("Rhs");
BENCHMARK(BM_Jacobian)->Name("Jacobian");
BENCHMARK(BM_JacobianSimulateCvode)->Name("JacobianSimulateCvode");
BENCHMARK(BM_HorizonCvode)->Name("Horizon/cvode")->Arg(10)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_HorizonEuler)->Name("Horizon/euler_1e-5")->Arg(10)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SampledTs)->Name("SampledTs/default_substep")->Arg(3)->Arg(4)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SampledTsOneSubstep)->Name("SampledTs/one_substep")->Arg(3)->Arg(4)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SampledPlant)->Name("SampledPlant")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MonteCarloThreads)->Name("MonteCarlo/threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_MonteCarloRuns)->Name("MonteCarlo/runs")->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

int main(int argc, char** argv) {
  if (const char* t = std::getenv("ADRC_ODEINT_PROBE")) {  // quick cost probe of odeint
    long steps = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto m = run_odeint(std::strcmp(std::getenv("ADRC_ODEINT_KIND") ? std::getenv("ADRC_ODEINT_KIND") : "ros", "ros") == 0, std::atof(t), &steps);
    std::printf("odeint %s s: %ld steps, %.3f s, e1 %g\n", t, steps,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), m[0].max_abs_e1);
    return 0;
  }
  // --single cvode|euler|odeint: one fig08 run and exit, for instruction counts under
  // valgrind --tool=callgrind (stable on a noisy machine; docs/performance.md).
  if (argc == 3 && std::strcmp(argv[1], "--single") == 0) {
    const std::string which = argv[2];
    std::vector<sim::PhaseMetrics> m;
    if (which == "cvode")
      m = run_cvode(60.0);
    else if (which == "euler")
      m = run_euler(60.0, 1e-5);
    else if (which == "odeint")
      m = run_odeint(false, 60.0);
    else {
      std::fprintf(stderr, "--single takes cvode, euler or odeint\n");
      return 2;
    }
    std::printf("%s: max|e1| %.5g %.5g %.5g\n", which.c_str(), m[0].max_abs_e1, m[1].max_abs_e1,
                m[2].max_abs_e1);
    return 0;
  }
  std::string accuracy = "accuracy.json";
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--accuracy") == 0 && i + 1 < argc) {
      accuracy = argv[++i];
    } else {
      rest.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  try {
    write_accuracy(accuracy);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adrc_bench: accuracy check failed: %s\n", e.what());
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
