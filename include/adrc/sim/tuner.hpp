// adrc/sim/tuner.hpp — bounded, derivative-free minimization of a simulation objective on NLopt
// (Debian libnlopt-cxx-dev; https://nlopt.readthedocs.io). No optimizer of our own: this header
// maps the problem onto NLopt, guards it, and records it.
//
// Problem: minimize f(p) over the box lo_i ≤ p_i ≤ hi_i, subject to g_j(p) ≤ 0, j = 1..m, when
// the problem has m ≥ 1 constraints (e.g. g_1 = max|u| in the band windows − u_max [V], g_2 =
// the worst ratio of a stage's band to the previous phase's − 1 [1]). The evaluation returns f
// and every g_j. NLopt works on the normalized x_i = (p_i − lo_i)/(hi_i − lo_i) ∈ [0, 1], so that
// parameters of different units and magnitudes get the same initial step (NLopt's default:
// a fraction of the box). Algorithms (TuneAlgorithm):
//   Cobyla      NLOPT_LN_COBYLA: linear approximations, the constraint natively (the default);
//   Bobyqa      NLOPT_LN_BOBYQA: quadratic models, box only;
//   NelderMead  NLOPT_LN_NELDERMEAD: simplex with bounds, box only;
//   Sbplx       NLOPT_LN_SBPLX: Rowan's subplex, box only;
//   DirectL     NLOPT_GN_DIRECT_L: Gablonsky's locally biased DIRECT, a *global* search of the
//               box by trisection of hyper-rectangles, box only. It ignores the start (its first
//               point is the box's centre) and, being deterministic, the seed. For rough
//               objectives with several basins, where a local algorithm stops in the one it
//               starts in.
// The box-only algorithms take the constraints through NLopt's augmented Lagrangian
// (NLOPT_AUGLAG with the chosen algorithm as its subsidiary optimizer).
//
// A candidate whose evaluation throws adrc::solver_error (the run diverged, CVODE failed) or
// adrc::invalid_argument (the parameters are inconsistent, e.g. an observer slower than its
// loop) is a bad candidate, not a failure of the search: it gets objective = failure_objective
// and every constraint = +failure_objective, and its message is kept in the history. Anything
// else propagates (an evaluation that returns the wrong number of constraints: std::logic_error).
// Of two infeasible candidates the better is the one whose largest violation max_j g_j is lower
// (each g_j in its own unit: scale them alike if that matters).
//
// Reproducible: the same problem, start, options and seed (nlopt::srand, for algorithms with
// random choices) give the same sequence of evaluations. Budget = the number of evaluations.
//
// recheck(): the best candidate re-evaluated at copies perturbed in its last digits,
// p_i·(1 + s_k·δ) with s = +1, −1, +2, −2, … and δ = 1e-9 by default. An objective that is not
// continuous at that scale has a best that is partly the luck of its digits (on the backlash
// runs a band of micrometres to a tenth of a millimetre, and a percentile over plant draws with
// it, can move by tens of per cent when a gain changes in its ninth digit: docs/improved.md,
// "Round D24 continued"); the copies' spread measures how much. It costs `copies` evaluations
// and does not count against the budget. digit_copy() makes the copies, for a caller that
// evaluates each candidate as the worst of it and its copies (adrc-tune --copies).
#pragma once

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "adrc/detail/validation.hpp"
#include "adrc/exceptions.hpp"

namespace adrc::sim {

/// One tuned parameter: its name (for messages and outputs), its box and its start [its unit].
struct TuneParameter {
  std::string name;
  double lower = 0, upper = 0, start = 0;

  void validate() const {
    const char* w = "TuneParameter";
    if (name.empty()) throw adrc::invalid_argument("TuneParameter: empty name");
    if (!std::isfinite(lower) || !std::isfinite(upper))
      throw adrc::invalid_argument("TuneParameter " + name + ": bounds must be finite, got [" +
                                   detail::format_value(lower) + ", " + detail::format_value(upper) + "]");
    if (!(lower < upper))
      throw adrc::invalid_argument("TuneParameter " + name + ": empty or inverted bounds [" +
                                   detail::format_value(lower) + ", " + detail::format_value(upper) +
                                   "] (need lower < upper)");
    if (!(start >= lower && start <= upper))
      detail::fail(w, "start", start, ("start of " + name).c_str(), "within its bounds");
  }
};

enum class TuneAlgorithm { Cobyla, Bobyqa, NelderMead, Sbplx, DirectL };

inline const char* to_string(TuneAlgorithm a) {
  switch (a) {
    case TuneAlgorithm::Cobyla: return "cobyla";
    case TuneAlgorithm::Bobyqa: return "bobyqa";
    case TuneAlgorithm::NelderMead: return "neldermead";
    case TuneAlgorithm::Sbplx: return "sbplx";
    case TuneAlgorithm::DirectL: return "direct";
  }
  return "?";
}

inline TuneAlgorithm tune_algorithm(const std::string& name) {
  for (TuneAlgorithm a : {TuneAlgorithm::Cobyla, TuneAlgorithm::Bobyqa, TuneAlgorithm::NelderMead, TuneAlgorithm::Sbplx,
                          TuneAlgorithm::DirectL})
    if (name == to_string(a)) return a;
  throw adrc::invalid_argument("unknown tuning algorithm '" + name + "': one of cobyla, bobyqa, neldermead, sbplx, direct");
}

struct TuneOptions {
  TuneAlgorithm algorithm = TuneAlgorithm::Cobyla;
  long budget = 100;          ///< evaluations, > 0
  double xtol_rel = 1e-4;     ///< stop when a step changes every normalized x by less, > 0
  std::uint64_t seed = 1;     ///< nlopt::srand
  int constraints = 0;        ///< m, the number of constraints g_j(p) ≤ 0, >= 0 (0 = box only)
  /// Objective of a diverged or invalid candidate, > 0. It must exceed every objective a valid
  /// candidate can have, or the search walks into the failing region: 10 m is above every band
  /// of a run that did not diverge (the default divergence limit is 10 m).
  double failure_objective = 10.0;

  void validate() const {
    if (budget <= 0) detail::fail("TuneOptions", "budget", double(budget), "number of evaluations", "> 0");
    if (constraints < 0) detail::fail("TuneOptions", "constraints", double(constraints), "number of constraints", ">= 0");
    detail::require_positive("TuneOptions", "xtol_rel", xtol_rel, "relative tolerance on x");
    detail::require_positive("TuneOptions", "failure_objective", failure_objective, "objective of a failed candidate");
  }
};

/// What an evaluation returns (the caller fills the objective and TuneOptions::constraints values).
struct TuneValue {
  double objective = 0;             ///< f(p), to minimize
  std::vector<double> constraints;  ///< g_j(p), one per TuneOptions::constraints; feasible when all ≤ 0

  /// max_j g_j [their units]; −∞ with no constraint.
  double max_violation() const {
    double v = -std::numeric_limits<double>::infinity();
    for (double g : constraints) v = std::max(v, g);
    return v;
  }
};

/// One evaluation as recorded.
struct TuneEvaluation {
  long index = 0;              ///< 1-based, in the order NLopt asked
  std::vector<double> p;       ///< the parameters [their units]
  TuneValue value;
  bool feasible = true;        ///< every constraint ≤ 0 (always when unconstrained) and not failed
  std::string failure;         ///< the message when the candidate diverged or was invalid
};

struct TuneResult {
  std::vector<double> best_p;  ///< the best feasible candidate (else the least infeasible)
  TuneValue best;
  bool best_feasible = false;
  long best_index = 0;
  long evaluations = 0;
  double wall_s = 0;
  std::string stop_reason;     ///< NLopt's result code, e.g. "MAXEVAL_REACHED"
  std::vector<TuneEvaluation> history;
};

namespace detail_tune {

inline const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    default: return "FAILURE";
  }
}

inline nlopt::algorithm nlopt_algorithm(TuneAlgorithm a) {
  switch (a) {
    case TuneAlgorithm::Cobyla: return nlopt::LN_COBYLA;
    case TuneAlgorithm::Bobyqa: return nlopt::LN_BOBYQA;
    case TuneAlgorithm::NelderMead: return nlopt::LN_NELDERMEAD;
    case TuneAlgorithm::Sbplx: return nlopt::LN_SBPLX;
    case TuneAlgorithm::DirectL: return nlopt::GN_DIRECT_L;
  }
  return nlopt::LN_COBYLA;
}

// f at p, a bad candidate (solver_error, invalid_argument, a non-finite value) recorded as one
// (objective and every constraint = failure_objective); e.index is left to the caller.
inline TuneEvaluation evaluate(const std::function<TuneValue(const std::vector<double>&)>& f, std::vector<double> p,
                               const TuneOptions& opt) {
  TuneEvaluation e;
  e.p = std::move(p);
  try {
    e.value = f(e.p);
    if (e.value.constraints.size() != static_cast<std::size_t>(opt.constraints))
      throw std::logic_error("tune: the evaluation returned " + std::to_string(e.value.constraints.size()) +
                             " constraint values, the problem has " + std::to_string(opt.constraints));
    bool finite = std::isfinite(e.value.objective);
    for (double g : e.value.constraints) finite = finite && std::isfinite(g);
    if (!finite) throw adrc::solver_error("tune", "NON_FINITE_OBJECTIVE", 0.0, "the evaluation returned a non-finite value");
    e.feasible = opt.constraints == 0 || e.value.max_violation() <= 0.0;
  } catch (const adrc::solver_error& err) {
    e.failure = std::string("diverged: ") + err.what();
  } catch (const adrc::invalid_argument& err) {
    e.failure = std::string("invalid: ") + err.what();
  }
  if (!e.failure.empty()) {
    e.value = {opt.failure_objective, std::vector<double>(static_cast<std::size_t>(opt.constraints), opt.failure_objective)};
    e.feasible = false;
  }
  return e;
}

// The state NLopt's C callbacks reach: the problem, and the last evaluation (NLopt asks for the
// objective and the constraints at the same x one after the other; each x is evaluated once).
struct Context {
  const std::vector<TuneParameter>* params;
  const std::function<TuneValue(const std::vector<double>&)>* f;
  const TuneOptions* opt;
  TuneResult* res;
  std::vector<double> last_x;
  TuneValue last{};
  bool have_last = false;
  bool budget_spent = false;  // a new x was asked for after `budget` evaluations
  std::exception_ptr error;  // an exception that is not a bad candidate, rethrown after NLopt

  std::vector<double> physical(const std::vector<double>& x) const {
    std::vector<double> p(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const TuneParameter& q = (*params)[i];
      const double xi = std::min(1.0, std::max(0.0, x[i]));  // COBYLA may step a hair outside
      p[i] = q.lower + xi * (q.upper - q.lower);
    }
    return p;
  }

  struct BudgetSpent {};

  const TuneValue& at(const std::vector<double>& x) {
    if (have_last && x == last_x) return last;
    // The budget is a hard limit on evaluations. NLopt's maxeval is one per optimizer, and the
    // augmented Lagrangian's outer and inner ones together can overrun it by one.
    if (static_cast<long>(res->history.size()) >= opt->budget) throw BudgetSpent{};
    TuneEvaluation e = evaluate(*f, physical(x), *opt);
    e.index = static_cast<long>(res->history.size()) + 1;
    // Best: feasible before infeasible; then the lower objective (feasible) or the lower
    // constraint violation (infeasible, not failed before failed).
    const bool better = [&] {
      if (res->history.empty()) return true;
      if (e.feasible != res->best_feasible) return e.feasible;
      if (e.feasible) return e.value.objective < res->best.objective;
      return e.value.max_violation() < res->best.max_violation();
    }();
    if (better) {
      res->best_p = e.p;
      res->best = e.value;
      res->best_feasible = e.feasible;
      res->best_index = e.index;
    }
    res->history.push_back(e);
    last_x = x;
    last = e.value;
    have_last = true;
    return last;
  }
};

// NLopt's C++ wrapper turns an exception in a callback into a bare result code; keep it and
// stop the search instead, so that tune() rethrows the original.
// `constraint`: the index j of g_j, or −1 for the objective.
inline double guarded(Context* c, unsigned n, const double* x, int constraint) {
  try {
    const TuneValue& v = c->at(std::vector<double>(x, x + n));
    return constraint >= 0 ? v.constraints[static_cast<std::size_t>(constraint)] : v.objective;
  } catch (const Context::BudgetSpent&) {
    c->budget_spent = true;
    throw nlopt::forced_stop();
  } catch (...) {
    c->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

inline double objective_cb(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only: NLopt never asks for it
  return guarded(static_cast<Context*>(data), n, x, -1);
}

// What constraint j's callback reaches.
struct ConstraintRef {
  Context* context;
  int index;
};

inline double constraint_cb(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;
  const auto* c = static_cast<const ConstraintRef*>(data);
  return guarded(c->context, n, x, c->index);
}

}  // namespace detail_tune

/// Minimizes f over the box of `params` from their starts (see the header comment). Throws
/// adrc::invalid_argument for a bad problem (no parameter, empty or inverted bounds, a start
/// outside them, a bad option).
inline TuneResult tune(const std::vector<TuneParameter>& params,
                       const std::function<TuneValue(const std::vector<double>&)>& f, const TuneOptions& opt) {
  if (params.empty()) throw adrc::invalid_argument("tune: no parameter to tune");
  for (const auto& p : params) p.validate();
  opt.validate();
  const auto n = static_cast<unsigned>(params.size());
  TuneResult res;
  detail_tune::Context ctx{&params, &f, &opt, &res, {}, {}, false, false, nullptr};
  const nlopt::algorithm alg = detail_tune::nlopt_algorithm(opt.algorithm);
  const bool auglag = opt.constraints > 0 && opt.algorithm != TuneAlgorithm::Cobyla;
  nlopt::opt o(auglag ? nlopt::AUGLAG : alg, n);
  o.set_lower_bounds(std::vector<double>(n, 0.0));
  o.set_upper_bounds(std::vector<double>(n, 1.0));
  o.set_min_objective(detail_tune::objective_cb, &ctx);
  std::vector<detail_tune::ConstraintRef> refs;  // outlives optimize(): NLopt keeps the pointers
  for (int j = 0; j < opt.constraints; ++j) refs.push_back({&ctx, j});
  for (auto& r : refs) o.add_inequality_constraint(detail_tune::constraint_cb, &r, 0.0);
  o.set_maxeval(static_cast<int>(std::min<long>(opt.budget, std::numeric_limits<int>::max())));
  o.set_xtol_rel(opt.xtol_rel);
  if (auglag) {
    nlopt::opt sub(alg, n);
    sub.set_xtol_rel(opt.xtol_rel);
    sub.set_maxeval(static_cast<int>(std::min<long>(opt.budget, std::numeric_limits<int>::max())));
    o.set_local_optimizer(sub);
  }
  nlopt::srand(static_cast<unsigned long>(opt.seed));
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i) x[i] = (params[i].start - params[i].lower) / (params[i].upper - params[i].lower);
  const auto t0 = std::chrono::steady_clock::now();
  double fx = 0;
  try {
    res.stop_reason = detail_tune::result_name(o.optimize(x, fx));
  } catch (const nlopt::roundoff_limited&) {
    res.stop_reason = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    res.stop_reason = ctx.budget_spent ? "MAXEVAL_REACHED" : "FORCED_STOP";
  } catch (const std::invalid_argument& e) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    throw adrc::invalid_argument(std::string("tune: NLopt refused the problem: ") + e.what());
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.evaluations = static_cast<long>(res.history.size());
  return res;
}

/// The multiplier s_k of digit copy k ≥ 1: +1, −1, +2, −2, …
inline double digit_multiplier(long k) { return (k % 2 == 1 ? 1.0 : -1.0) * static_cast<double>((k + 1) / 2); }

/// Digit copy k ≥ 1 of p: p_i·(1 + s_k·δ), a p_i at 0 moved by s_k·δ times its box width, each
/// clamped to its box [its unit].
inline std::vector<double> digit_copy(const std::vector<TuneParameter>& params, std::vector<double> p, long k,
                                      double relative_step) {
  if (p.size() != params.size())
    throw adrc::invalid_argument("digit_copy: " + std::to_string(p.size()) + " values for " + std::to_string(params.size()) +
                                 " parameters");
  const double s = digit_multiplier(k);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const TuneParameter& q = params[i];
    const double scale = p[i] != 0 ? std::abs(p[i]) : q.upper - q.lower;
    p[i] = std::min(q.upper, std::max(q.lower, p[i] + s * relative_step * scale));
  }
  return p;
}

/// The best candidate re-evaluated in its last digits (see the header comment).
struct TuneRecheck {
  double relative_step = 0;             ///< δ [1]
  std::vector<double> multipliers;      ///< s_k, copy k's p_i = p_i·(1 + s_k·δ) (clamped to the box)
  std::vector<TuneEvaluation> copies;   ///< index k = 1..copies
  double min_objective = 0, max_objective = 0;  ///< over the copies, feasible or not
  long feasible = 0;                    ///< how many copies are feasible
};

/// Re-evaluates `result.best_p` at `copies` ≥ 1 copies perturbed by s_k·δ relative (s = +1, −1,
/// +2, −2, …; a parameter at 0 is perturbed by s_k·δ times its box width), each clamped to its
/// box; f, opt.constraints and opt.failure_objective as in tune(). Throws adrc::invalid_argument
/// for copies < 1, δ outside (0, 1e-3], or a result without a best candidate.
inline TuneRecheck recheck(const std::vector<TuneParameter>& params,
                           const std::function<TuneValue(const std::vector<double>&)>& f, const TuneResult& result,
                           const TuneOptions& opt, long copies, double relative_step = 1e-9) {
  if (copies < 1) detail::fail("recheck", "copies", double(copies), "number of perturbed copies of the best", ">= 1");
  if (!(relative_step > 0 && relative_step <= 1e-3))
    detail::fail("recheck", "relative_step", relative_step, "relative perturbation of the last digits", "in (0, 1e-3]");
  if (result.best_p.size() != params.size())
    throw adrc::invalid_argument("recheck: the result has " + std::to_string(result.best_p.size()) +
                                 " best parameters, the problem " + std::to_string(params.size()));
  opt.validate();
  TuneRecheck r;
  r.relative_step = relative_step;
  for (long k = 1; k <= copies; ++k) {
    TuneEvaluation e = detail_tune::evaluate(f, digit_copy(params, result.best_p, k, relative_step), opt);
    e.index = k;
    r.multipliers.push_back(digit_multiplier(k));
    r.min_objective = k == 1 ? e.value.objective : std::min(r.min_objective, e.value.objective);
    r.max_objective = k == 1 ? e.value.objective : std::max(r.max_objective, e.value.objective);
    r.feasible += e.feasible;
    r.copies.push_back(std::move(e));
  }
  return r;
}

}  // namespace adrc::sim
