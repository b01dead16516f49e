// adrc/sim/simulate.hpp — closed-loop simulation of a loop on CVODE or explicit Euler: the
// paper's adrc::ClosedLoop, or adrc::ControlLoop<C> with any controller C
// (adrc/controller_concept.hpp). A Loop provides kStates, State, derivative(t, X), events(t0, t1),
// absolute_tolerance(), require_continuous(who) and cast<T>() (for the AutoDiff Jacobian).
//
// Both drivers start from X(0) = X0, integrate to t_final [s] and call
// on_sample(t, X) at t = 0, output_dt, 2·output_dt, … (1 ms for the paper runs).
//
// simulate_cvode: BDF with the AutoDiff Jacobian of the closed loop (loop.cast<JacobianScalar>()).
//   JacobianScalar carries kJacobianStates derivatives whatever the loop's N (≤ that): one
//   AutoDiff type for every loop, so the plant, the references and the observers are compiled
//   once for all controllers' Jacobians instead of once per state count. Entries N.. stay zero,
//   and entries 0..N-1 are computed by the same operations as with N derivatives. (A vector of
//   run-time size would cost nothing for small N, but Eigen's AutoDiff does not resize a
//   constant's empty derivatives inside nested expressions, e.g. wc·wc·(r − z0).)
//   The right-hand side is smooth between the known discontinuity times returned by
//   events() — the compensation switches (20 s, 40 s) and the pulse edges — so the
//   driver stops exactly at each event (CVodeSetStopTime) and restarts there (CVodeReInit).
//   The observers' switching function must be regularized (Tanh or BoundaryLayer, width ε).
// simulate_euler: X_{k+1} = X_k + Ts·f(t_k, X_k), t_k = k·Ts, the paper's real-time solver
//   (dSPACE, Ts = 1e-5 s); used with the exact sign. output_dt must be a multiple of Ts.
// Both throw adrc::solver_error if a plant state becomes non-finite or exceeds
// divergence_limit (|x1|, |x3| in m, |x2|, |x4| in m/s), naming the state and t.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <cmath>
#include <functional>
#include <string>

#include "adrc/closed_loop.hpp"
#include "adrc/sim/cvode_integrator.hpp"

namespace adrc::sim {

struct SimulationOptions {
  double t_final = 60.0;          ///< [s], > 0
  double output_dt = 1e-3;        ///< [s], > 0 and <= t_final
  double divergence_limit = 10.0;  ///< bound on |plant state| [m, m/s], > 0 (ECP 210 travel ±3 cm)

  void validate() const {
    detail::require_positive("SimulationOptions", "t_final", t_final, "horizon [s]");
    detail::require_positive("SimulationOptions", "output_dt", output_dt, "output step [s]");
    if (output_dt > t_final)
      detail::fail("SimulationOptions", "output_dt", output_dt, "output step [s]", "<= t_final");
    detail::require_positive("SimulationOptions", "divergence_limit", divergence_limit,
                             "divergence bound on the plant state");
  }
  long num_outputs() const { return std::lround(t_final / output_dt); }
};

/// The derivative count of every CVODE Jacobian: the largest closed-loop state count
/// simulate_cvode differentiates (ControlLoop<PlayInverseAdrc> with the slew limit and the gap
/// filter has 19), rounded up to a whole number of SSE2 packets.
inline constexpr int kJacobianStates = 20;
/// The AutoDiff scalar of every CVODE Jacobian.
using JacobianScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, kJacobianStates, 1>>;

/// ∂f/∂X [N×N] of a loop's right-hand side f(t, X) at (t, X) by forward-mode AutoDiff: the
/// Jacobian simulate_cvode gives CVODE. ad_loop is loop.cast<JacobianScalar>(); the first N of
/// its kJacobianStates directions are seeded and read.
template <int N, typename AdLoop>
Eigen::Matrix<double, N, N> loop_jacobian(const AdLoop& ad_loop, double t, const Eigen::Matrix<double, N, 1>& X) {
  static_assert(N <= kJacobianStates, "raise kJacobianStates to the loop's state count");
  Eigen::Matrix<JacobianScalar, N, 1> Xa;
  for (int i = 0; i < N; ++i) Xa(i) = JacobianScalar(X(i), kJacobianStates, i);
  const auto f = ad_loop.derivative(JacobianScalar(t), Xa);
  Eigen::Matrix<double, N, N> J;
  for (int i = 0; i < N; ++i) J.row(i) = f(i).derivatives().template head<N>().transpose();
  return J;
}

using State12 = Eigen::Matrix<double, 12, 1>;
/// A sample callback of the paper's loop, type-erased. simulate_cvode and simulate_euler of
/// ClosedLoop<double> with a SampleFn12 are compiled once in the project's own build
/// (src/runs.cpp, ADRC_EXTERN_RUNS below); every test and tool that drives the paper's loop
/// directly calls them instead of compiling the CVODE path and the loop's AutoDiff Jacobian
/// again. One indirect call per recorded sample.
using SampleFn12 = std::function<void(double t, const State12& X)>;

namespace detail_sim {
/// Throws solver_error(function, NON_FINITE_STATE | DIVERGED, t) naming the plant state that is
/// not finite or exceeds `limit` (|x1|, |x3| in m, |x2|, |x4| in m/s).
template <typename Plant>
void check_plant(const Plant& x, double t, double limit, const char* function) {
  static const char* names[4] = {"x1", "x2", "x3", "x4"};
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(x(i)))
      throw solver_error(function, "NON_FINITE_STATE", t,
                         std::string("plant state ") + names[i] + " is not finite");
    if (std::abs(x(i)) > limit)
      throw solver_error(function, "DIVERGED", t,
                         std::string("plant state ") + names[i] + " = " +
                             adrc::detail::format_value(x(i)) + " exceeds the divergence limit " +
                             adrc::detail::format_value(limit));
  }
}

template <int N>
void check_state(const Eigen::Matrix<double, N, 1>& X, double t, double limit) {
  for (int i = 4; i < N; ++i)
    if (!std::isfinite(X(i)))
      throw solver_error("simulate", "NON_FINITE_STATE", t,
                         "state X[" + std::to_string(i) + "] is not finite");
  check_plant(X.template head<4>(), t, limit, "simulate");
}
}  // namespace detail_sim

template <typename Loop, typename OnSample>
SolverStats simulate_cvode(const Loop& loop, const typename Loop::State& x0, const SimulationOptions& opt,
                           const CvodeOptions& cvode, OnSample&& on_sample) {
  constexpr int N = Loop::kStates;
  using StateN = Eigen::Matrix<double, N, 1>;
  opt.validate();
  cvode.validate();
  loop.require_continuous("simulate_cvode");
  const auto ad_loop = loop.template cast<JacobianScalar>();
  auto rhs = [&loop](double t, const double* y, double* yd) {
    Eigen::Map<StateN> out(yd);
    out = loop.derivative(t, Eigen::Map<const StateN>(y));
  };
  auto jac = [&ad_loop](double t, const double* y, double* J) {
    constexpr int n = Loop::kStates;  // not N: clang asks a local constexpr used here to be captured
    Eigen::Map<Eigen::Matrix<double, n, n>> Jm(J);
    Jm = loop_jacobian<n>(ad_loop, t, StateN(Eigen::Map<const StateN>(y)));
  };
  CvodeIntegrator integ(rhs, jac, 0.0, x0, loop.absolute_tolerance(), cvode);
  const long n_out = opt.num_outputs();
  const double t_final = static_cast<double>(n_out) * opt.output_dt;
  std::vector<double> stops = loop.events(0.0, t_final);
  stops.push_back(t_final);
  on_sample(0.0, x0);
  // One internal step at a time (CV_ONE_STEP); every output time inside the step just taken is
  // read from CVODE's interpolant. This costs one CVodeGetDky per output instead of one CVode
  // call per output.
  long k = 1;
  StateN x = x0;
  auto output_time = [&](long i, double t_stop) {
    const double tk = static_cast<double>(i) * opt.output_dt;
    return std::abs(tk - t_stop) <= 1e-9 * opt.output_dt ? t_stop : tk;
  };
  long steps_since_output = 0;  // CV_ONE_STEP never hits CVODE's own mxstep: enforce it here
  for (double t_stop : stops) {
    integ.set_stop_time(t_stop);
    while (integ.time() < t_stop) {
      const double t_reached = integ.step(t_stop);
      if (++steps_since_output > cvode.max_num_steps)
        throw solver_error("CVode", "CV_TOO_MUCH_WORK", t_reached,
                           "more than max_num_steps = " + std::to_string(cvode.max_num_steps) +
                               " steps between two outputs");
      for (; k <= n_out; ++k) {
        const double tk = output_time(k, t_stop);
        if (tk > t_reached) break;
        integ.interpolate(tk, x);
        detail_sim::check_state(x, tk, opt.divergence_limit);
        on_sample(tk, x);
        steps_since_output = 0;
      }
    }
    x = integ.state();
    detail_sim::check_state(x, t_stop, opt.divergence_limit);
    if (t_stop < t_final) integ.reinit(t_stop, x);
  }
  return integ.stats();
}

template <typename Loop, typename OnSample>
void simulate_euler(const Loop& loop, const typename Loop::State& x0, const SimulationOptions& opt,
                    double ts, OnSample&& on_sample) {
  opt.validate();
  adrc::detail::require_positive("simulate_euler", "ts", ts, "sample time [s]");
  const long stride = std::lround(opt.output_dt / ts);
  if (stride < 1 || std::abs(static_cast<double>(stride) * ts - opt.output_dt) > 1e-9 * opt.output_dt)
    adrc::detail::fail("simulate_euler", "ts", ts, "sample time [s]",
                       "an integer divisor of output_dt");
  const long n = opt.num_outputs() * stride;
  typename Loop::State x = x0;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * ts;
    if (k % stride == 0) {  // report on the same time grid as simulate_cvode
      const double t_out = static_cast<double>(k / stride) * opt.output_dt;
      detail_sim::check_state(x, t_out, opt.divergence_limit);
      on_sample(t_out, x);
    }
    if (k == n) break;
    x += ts * loop.derivative(t, x);
  }
}

#ifdef ADRC_EXTERN_RUNS
extern template SolverStats simulate_cvode<ClosedLoop<double>, SampleFn12>(
    const ClosedLoop<double>&, const State12&, const SimulationOptions&, const CvodeOptions&, SampleFn12&&);
extern template void simulate_euler<ClosedLoop<double>, SampleFn12>(
    const ClosedLoop<double>&, const State12&, const SimulationOptions&, double, SampleFn12&&);
#endif

}  // namespace adrc::sim
