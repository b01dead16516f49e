// adrc/sim/cvode_integrator.hpp — a move-only RAII wrapper of SUNDIALS 6.x CVODE (BDF, dense).
//
// Integrates ẏ = f(t, y), y ∈ Rⁿ, with the variable-order BDF method, Newton iteration and a
// dense direct linear solver, using either a user Jacobian ∂f/∂y or CVODE's difference
// quotients. It owns, and frees in reverse order of creation,
//   SUNContext → N_Vector → SUNMatrix (dense) → SUNLinearSolver (dense) → CVODE memory.
// The N_Vector is of compile-time length (adrc/sim/fixed_nvector.hpp) for the closed loops'
// sizes (kFixedSizes) with the Eigen solver, and NVECTOR_SERIAL otherwise.
// Every SUNDIALS return code is checked; a failure throws adrc::solver_error carrying the
// function name, CVodeGetReturnFlagName(flag) and t. CVODE's own error messages are captured
// (never printed) and appended to the exception text. An exception thrown by f or the
// Jacobian is caught at the C boundary (the callback returns −1, unrecoverable) and rethrown
// once CVode() has returned.
//
// Known-time discontinuities (events) are handled by the caller: integrate to the event with
// set_stop_time(), then reinit() there (CVodeReInit), as adrc/sim/simulate.hpp does.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "adrc/detail/validation.hpp"
#include "adrc/exceptions.hpp"
#include "adrc/sim/fixed_nvector.hpp"

namespace adrc::sim {

/// Which dense direct solver CVODE's Newton iteration uses.
enum class LinearSolver {
  Eigen,          ///< Eigen::PartialPivLU wrapped as a SUNLinearSolver (default: faster for small n)
  SundialsDense,  ///< SUNDIALS' own SUNLinSol_Dense
};

struct CvodeOptions {
  double rtol = 1e-8;         ///< relative tolerance, > 0
  double atol_scale = 1.0;    ///< multiplies the per-state absolute tolerances, > 0
  double max_step = 0.0;      ///< [s], >= 0; 0 = no limit
  long max_num_steps = 10'000'000;  ///< per advance(); simulate_cvode: between outputs; > 0
  /// BDF order limit, 1..5. Default 2: BDF1–2 are A-stable, BDF3–5 are not, and the
  /// regularized sliding-mode observers have lightly damped fast modes (gain c/ε) close to
  /// the imaginary axis; at orders 3–5 CVODE needed 3–17× more steps for the same answer
  /// (docs/reproduction.md, convergence table).
  int max_order = 2;
  bool stability_limit_detection = true;  ///< CVodeSetStabLimDet (BDF orders 3–5)
  int max_err_test_fails = 7;  ///< error-test failures allowed in one step, >= 1 (CVODE's default)
  LinearSolver linear_solver = LinearSolver::Eigen;
  /// With the Eigen solver and n in CvodeIntegrator::kFixedSizes: compile-time-length vectors
  /// and LU (same results to rounding, fewer instructions per step); false = NVECTOR_SERIAL.
  bool fixed_size_vectors = true;

  void validate() const {
    detail::require_positive("CvodeOptions", "rtol", rtol, "relative tolerance");
    detail::require_positive("CvodeOptions", "atol_scale", atol_scale, "absolute tolerance scale");
    detail::require_nonnegative("CvodeOptions", "max_step", max_step, "maximum step [s]");
    if (max_num_steps <= 0)
      detail::fail("CvodeOptions", "max_num_steps", double(max_num_steps), "step limit", "> 0");
    if (max_order < 1 || max_order > 5)
      detail::fail("CvodeOptions", "max_order", max_order, "BDF order", "in 1..5");
    if (max_err_test_fails < 1)
      detail::fail("CvodeOptions", "max_err_test_fails", max_err_test_fails,
                   "error-test failures per step", ">= 1");
  }
};

/// Counters every SUNDIALS example prints (CVodeGet*).
struct SolverStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_solver_setups = 0, error_test_fails = 0,
       nonlin_iters = 0, nonlin_conv_fails = 0, reinits = 0;
  double last_step = 0.0;  ///< [s]

  SolverStats& operator+=(const SolverStats& o) {
    steps += o.steps;
    rhs_evals += o.rhs_evals;
    jac_evals += o.jac_evals;
    lin_solver_setups += o.lin_solver_setups;
    error_test_fails += o.error_test_fails;
    nonlin_iters += o.nonlin_iters;
    nonlin_conv_fails += o.nonlin_conv_fails;
    reinits += o.reinits;
    last_step = o.last_step;
    return *this;
  }
};

class CvodeIntegrator {
 public:
  using Vector = Eigen::VectorXd;
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;
  /// Writes ∂f/∂y column-major into J (n×n).
  using Jacobian = std::function<void(double t, const double* y, double* J)>;

  /// @param atol per-state absolute tolerances (scaled by options.atol_scale), each > 0.
  /// @param jac  optional analytic Jacobian; empty = CVODE difference quotients.
  CvodeIntegrator(Rhs f, Jacobian jac, double t0, const Vector& y0, const Vector& atol,
                  const CvodeOptions& options = {})
      : impl_(std::make_unique<Impl>()) {
    options.validate();
    const auto n = y0.size();
    if (n <= 0 || atol.size() != n)
      detail::fail("CvodeIntegrator", "atol.size()", double(atol.size()),
                   "number of absolute tolerances", "equal to y0.size() > 0");
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!std::isfinite(y0(i)))
        detail::fail("CvodeIntegrator", ("y0[" + std::to_string(i) + "]").c_str(), y0(i),
                     "initial state", "finite");
      if (!(atol(i) > 0 && std::isfinite(atol(i))))
        detail::fail("CvodeIntegrator", ("atol[" + std::to_string(i) + "]").c_str(), atol(i),
                     "absolute tolerance", "> 0 and finite");
    }
    Impl& m = *impl_;
    m.f = std::move(f);
    m.jac = std::move(jac);
    m.n = n;
    m.t = t0;
    check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
    m.fixed = options.fixed_size_vectors && options.linear_solver == LinearSolver::Eigen &&
              is_fixed_size(n);
    m.y = new_vector(m.ctx, n, m.fixed);
    if (!m.y) throw solver_error("N_VNew", "NULL", t0);
    m.atol = new_vector(m.ctx, n, m.fixed);
    if (!m.atol) throw solver_error("N_VNew", "NULL", t0);
    Eigen::Map<Vector>(N_VGetArrayPointer(m.y), n) = y0;
    Eigen::Map<Vector>(N_VGetArrayPointer(m.atol), n) = atol * options.atol_scale;
    m.A = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), m.ctx);
    if (!m.A) throw solver_error("SUNDenseMatrix", "NULL", t0);
    m.LS = options.linear_solver == LinearSolver::Eigen ? make_eigen_solver(m.ctx, n, m.fixed)
                                                        : SUNLinSol_Dense(m.y, m.A, m.ctx);
    if (!m.LS)
      throw solver_error(options.linear_solver == LinearSolver::Eigen ? "SUNLinSolNewEmpty"
                                                                      : "SUNLinSol_Dense",
                         "NULL", t0);
    m.mem = CVodeCreate(CV_BDF, m.ctx);
    if (!m.mem) throw solver_error("CVodeCreate", "NULL", t0);
    check(CVodeSetErrHandlerFn(m.mem, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
    check(CVodeInit(m.mem, &Impl::rhs, t0, m.y), "CVodeInit");
    check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
    check(CVodeSVtolerances(m.mem, options.rtol, m.atol), "CVodeSVtolerances");
    check(CVodeSetLinearSolver(m.mem, m.LS, m.A), "CVodeSetLinearSolver");
    if (m.jac) check(CVodeSetJacFn(m.mem, &Impl::jacobian), "CVodeSetJacFn");
    if (options.max_step > 0) check(CVodeSetMaxStep(m.mem, options.max_step), "CVodeSetMaxStep");
    check(CVodeSetMaxNumSteps(m.mem, options.max_num_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxOrd(m.mem, options.max_order), "CVodeSetMaxOrd");
    check(CVodeSetMaxErrTestFails(m.mem, options.max_err_test_fails), "CVodeSetMaxErrTestFails");
    check(CVodeSetStabLimDet(m.mem, options.stability_limit_detection ? SUNTRUE : SUNFALSE),
          "CVodeSetStabLimDet");
  }

  CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept = default;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  ~CvodeIntegrator() = default;

  /// Integrates to tout (CV_NORMAL: interpolated at tout) and returns y(tout).
  Eigen::Map<const Vector> advance(double tout) {
    call_cvode(tout, CV_NORMAL);
    return state();
  }

  /// Takes one internal step towards tout (CV_ONE_STEP) and returns the time reached; the
  /// solution anywhere in the last step is then available from interpolate().
  double step(double tout) { return call_cvode(tout, CV_ONE_STEP); }

  /// y(t) for t within the last internal step, from CVODE's interpolant (CVodeGetDky, k = 0).
  void interpolate(double t, Eigen::Ref<Vector> y) const {
    Impl& m = *impl_;
    if (y.size() != m.n) detail::fail("CvodeIntegrator", "y.size()", double(y.size()), "output size", "== n");
    if (!m.dky) m.dky = new_vector(m.ctx, m.n, m.fixed);
    if (!m.dky) throw solver_error("N_VNew", "NULL", t);
    check(CVodeGetDky(m.mem, t, 0, m.dky), "CVodeGetDky");
    y = Eigen::Map<const Vector>(N_VGetArrayPointer(m.dky), m.n);
  }

  /// Never step past t_stop (the next event). CVodeSetStopTime.
  void set_stop_time(double t_stop) {
    check(CVodeSetStopTime(impl_->mem, t_stop), "CVodeSetStopTime");
  }

  /// Restarts the integration at (t0, y0) keeping all options (CVodeReInit). CVodeReInit
  /// zeroes CVODE's counters; stats() keeps counting across restarts.
  void reinit(double t0, const Vector& y0) {
    Impl& m = *impl_;
    m.before_reinit += counters();
    Eigen::Map<Vector>(N_VGetArrayPointer(m.y), m.n) = y0;
    check(CVodeReInit(m.mem, t0, m.y), "CVodeReInit");
    m.t = t0;
    ++m.reinits;
  }

  Eigen::Map<const Vector> state() const {
    return Eigen::Map<const Vector>(N_VGetArrayPointer(impl_->y), impl_->n);
  }
  double time() const { return impl_->t; }

  /// The state sizes with compile-time-length vectors and LU: the closed loops of
  /// adrc/control_loop.hpp, 4 plant states + the controller's (PID 3, LADRC 6, paper 8,
  /// play inverse 9).
  static constexpr int kFixedSizes[] = {7, 10, 12, 13};
  static constexpr bool is_fixed_size(Eigen::Index n) {
    for (int k : kFixedSizes)
      if (n == k) return true;
    return false;
  }
  /// Whether this integrator runs on the fixed-size vectors (see CvodeOptions).
  bool uses_fixed_size_vectors() const { return impl_->fixed; }

  /// Totals since construction, summed over every reinit().
  SolverStats stats() const {
    SolverStats s = impl_->before_reinit;
    s += counters();
    s.reinits = impl_->reinits;
    return s;
  }

 private:
  /// CVODE's counters since the last (re)initialization.
  SolverStats counters() const {
    const Impl& m = *impl_;
    SolverStats s;
    check(CVodeGetNumSteps(m.mem, &s.steps), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(m.mem, &s.rhs_evals), "CVodeGetNumRhsEvals");
    check(CVodeGetNumJacEvals(m.mem, &s.jac_evals), "CVodeGetNumJacEvals");
    check(CVodeGetNumLinSolvSetups(m.mem, &s.lin_solver_setups), "CVodeGetNumLinSolvSetups");
    check(CVodeGetNumErrTestFails(m.mem, &s.error_test_fails), "CVodeGetNumErrTestFails");
    check(CVodeGetNumNonlinSolvIters(m.mem, &s.nonlin_iters), "CVodeGetNumNonlinSolvIters");
    check(CVodeGetNumNonlinSolvConvFails(m.mem, &s.nonlin_conv_fails),
          "CVodeGetNumNonlinSolvConvFails");
    check(CVodeGetLastStep(m.mem, &s.last_step), "CVodeGetLastStep");
    return s;
  }

  struct Impl {
    Rhs f;
    Jacobian jac;
    Eigen::Index n = 0;
    bool fixed = false;
    double t = 0.0;
    long reinits = 0;
    SolverStats before_reinit{};
    std::exception_ptr pending;
    std::string last_message;
    SUNContext ctx = nullptr;
    N_Vector y = nullptr;
    N_Vector atol = nullptr;
    N_Vector dky = nullptr;  // interpolation output, created on first use
    SUNMatrix A = nullptr;
    SUNLinearSolver LS = nullptr;
    void* mem = nullptr;

    ~Impl() {  // reverse order of creation
      if (mem) CVodeFree(&mem);
      if (LS) SUNLinSolFree(LS);
      if (A) SUNMatDestroy(A);
      if (dky) N_VDestroy(dky);
      if (atol) N_VDestroy(atol);
      if (y) N_VDestroy(y);
      if (ctx) SUNContext_Free(&ctx);
    }

    static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
      auto* m = static_cast<Impl*>(user);
      try {
        m->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
        return 0;
      } catch (...) {
        m->pending = std::current_exception();
        return -1;
      }
    }
    static int jacobian(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector,
                        N_Vector, N_Vector) {
      auto* m = static_cast<Impl*>(user);
      try {
        m->jac(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J));
        return 0;
      } catch (...) {
        m->pending = std::current_exception();
        return -1;
      }
    }
    static void error_handler(int, const char* module, const char* function, char* msg, void* user) {
      auto* m = static_cast<Impl*>(user);
      m->last_message = std::string(module) + "/" + function + ": " + msg;
    }
  };

  /// A SUNLinearSolver (direct) whose setup is an Eigen partial-pivoting LU of the dense
  /// Newton matrix and whose solve is the LU solve. A zero pivot reports SUNLS_LUFACT_FAIL
  /// (recoverable: CVODE retries with a smaller step), as SUNLinSol_Dense does. N is the
  /// compile-time size (12 for the closed loop: fully unrolled, no allocation) or Dynamic.
  template <int N>
  struct EigenLu {
    using Matrix = Eigen::Matrix<double, N, N>;
    using Vec = Eigen::Matrix<double, N, 1>;
    Eigen::Index n;
    Eigen::PartialPivLU<Matrix> lu;
  };
  template <int N>
  static SUNLinearSolver make_eigen_solver_n(SUNContext ctx, Eigen::Index n) {
    using C = EigenLu<N>;
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) return nullptr;
    S->content = new C{n, Eigen::PartialPivLU<typename C::Matrix>(n)};
    S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
    S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
    S->ops->setup = [](SUNLinearSolver L, SUNMatrix A) -> int {
      auto* c = static_cast<C*>(L->content);
      c->lu.compute(Eigen::Map<const typename C::Matrix>(SUNDenseMatrix_Data(A), c->n, c->n));
      const auto piv = c->lu.matrixLU().diagonal().cwiseAbs().eval();
      return (piv.array() > 0.0).all() && piv.allFinite() ? 0 : SUNLS_LUFACT_FAIL;
    };
    S->ops->solve = [](SUNLinearSolver L, SUNMatrix, N_Vector x, N_Vector b, realtype) -> int {
      auto* c = static_cast<C*>(L->content);
      const Eigen::Map<const typename C::Vec> bb(N_VGetArrayPointer(b), c->n);
      Eigen::Map<typename C::Vec> xx(N_VGetArrayPointer(x), c->n);
      if constexpr (N == Eigen::Dynamic) {
        xx = c->lu.solve(bb);
      } else {
        // P A = L U: x = U⁻¹ L⁻¹ P b by plain substitution. For a compile-time N this is a
        // third of the instructions of Eigen's blocked triangular solves (callgrind, n = 12).
        const auto& LU = c->lu.matrixLU();
        typename C::Vec y = c->lu.permutationP() * bb;
        const double* a = LU.data();  // column-major: LU(i, j) = a[i + N j]
#pragma GCC unroll 16
        for (int i = 1; i < N; ++i) {
          double s = y(i);
#pragma GCC unroll 16
          for (int j = 0; j < i; ++j) s -= a[i + N * j] * y(j);
          y(i) = s;
        }
#pragma GCC unroll 16
        for (int i = N - 1; i >= 0; --i) {
          double s = y(i);
#pragma GCC unroll 16
          for (int j = i + 1; j < N; ++j) s -= a[i + N * j] * y(j);
          y(i) = s / a[i + N * i];
        }
        xx = y;
      }
      return 0;
    };
    S->ops->free = [](SUNLinearSolver L) -> int {
      delete static_cast<C*>(L->content);
      L->content = nullptr;
      SUNLinSolFreeEmpty(L);
      return 0;
    };
    return S;
  }
  /// Calls f(std::integral_constant<int, N>{}) for the N of kFixedSizes equal to n; false if
  /// n is not one of them.
  template <typename F, std::size_t... I>
  static bool with_fixed_size(Eigen::Index n, F&& f, std::index_sequence<I...>) {
    return ((n == kFixedSizes[I] && (f(std::integral_constant<int, kFixedSizes[I]>{}), true)) || ...);
  }
  template <typename F>
  static bool with_fixed_size(Eigen::Index n, F&& f) {
    return with_fixed_size(n, f, std::make_index_sequence<std::size(kFixedSizes)>{});
  }
  static SUNLinearSolver make_eigen_solver(SUNContext ctx, Eigen::Index n, bool fixed) {
    SUNLinearSolver S = nullptr;
    if (fixed && with_fixed_size(n, [&](auto N) { S = make_eigen_solver_n<decltype(N)::value>(ctx, n); }))
      return S;
    return make_eigen_solver_n<Eigen::Dynamic>(ctx, n);
  }
  static N_Vector new_vector(SUNContext ctx, Eigen::Index n, bool fixed) {
    N_Vector v = nullptr;
    if (fixed && with_fixed_size(n, [&](auto N) { v = make_fixed_nvector<decltype(N)::value>(ctx); })) return v;
    return N_VNew_Serial(static_cast<sunindextype>(n), ctx);
  }

  /// CVode() with the pending exception of a callback rethrown, and failures as solver_error.
  double call_cvode(double tout, int itask) {
    Impl& m = *impl_;
    double tret = m.t;
    m.last_message.clear();
    const int flag = CVode(m.mem, tout, m.y, &tret, itask);
    m.t = tret;
    if (m.pending) {
      std::exception_ptr e = m.pending;
      m.pending = nullptr;
      std::rethrow_exception(e);
    }
    if (flag < 0) throw_flag("CVode", flag, tret);
    return tret;
  }

  static std::string flag_name(int flag) {
    char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
    std::string s = name ? name : "UNKNOWN";
    std::free(name);
    return s;
  }
  [[noreturn]] void throw_flag(const char* fn, int flag, double t) const {
    throw solver_error(fn, flag_name(flag), t, impl_->last_message);
  }
  void check(int flag, const char* fn) const {
    if (flag < 0) throw_flag(fn, flag, impl_->t);
  }

  std::unique_ptr<Impl> impl_;
};

}  // namespace adrc::sim
