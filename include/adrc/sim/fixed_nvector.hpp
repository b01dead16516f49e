// adrc/sim/fixed_nvector.hpp — a SUNDIALS N_Vector of compile-time length N.
//
// CVODE does all its vector algebra through the N_Vector operation table. The serial
// implementation (NVECTOR_SERIAL) loops over a run-time length, branches on special
// coefficients (a = ±1, b = ±1) and, without fused operations, builds z = Σ cᵢ xᵢ from one
// N_VLinearSum per term. For the closed loop (n = 12) those calls were half of CVODE's
// instructions (docs/performance.md, callgrind). This vector implements the same operations
// with the length N fixed at compile time, so every loop is unrolled, and provides the fused
// N_VLinearCombination and N_VScaleAddMulti directly.
//
// Semantics are those of the SUNDIALS 6.4 manual, "Description of the NVECTOR operations":
//   linearsum z = a·x + b·y   const z = c   prod z = x∘y   div z = x/y   scale z = c·x
//   abs z = |x|   inv z = 1/x   addconst z = x + b   dotprod Σ xᵢyᵢ   maxnorm maxᵢ|xᵢ|
//   wrmsnorm √(Σ (xᵢwᵢ)²/N)   wrmsnormmask (only where idᵢ > 0, still /N)   min minᵢ xᵢ
//   wl2norm √Σ (xᵢwᵢ)²   l1norm Σ |xᵢ|   compare zᵢ = (|xᵢ| ≥ c)   invtest zᵢ = 1/xᵢ, false if
//   some xᵢ = 0   constrmask mᵢ = 1 where constraint cᵢ ∈ {±1, ±2} fails   minquotient
//   min over yᵢ ≠ 0 of xᵢ/yᵢ (BIG_REAL if none)   linearcombination z = Σ cⱼXⱼ
//   scaleaddmulti Zⱼ = aⱼ·x + Yⱼ.
// Every operation is element-wise, so z may alias any input, as the manual allows. The data
// are reachable with N_VGetArrayPointer (and replaceable with N_VSetArrayPointer, which
// CVODE's difference-quotient Jacobian uses on column views). The vector ID is
// SUNDIALS_NVEC_CUSTOM, so SUNLinSol_Dense (serial vectors only) cannot take it; the
// integrator pairs it with its Eigen solver (adrc/sim/cvode_integrator.hpp).
//
// Tested against NVECTOR_SERIAL operation by operation (tests/cvode_integrator_test.cpp).
#pragma once

#include <sundials/sundials_math.h>
#include <sundials/sundials_nvector.h>

#include <cmath>
#include <new>

namespace adrc::sim {

namespace detail_nvector {

template <int N>
struct Content {
  double* data;  ///< buf, or a caller's array after N_VSetArrayPointer / N_VCloneEmpty
  alignas(16) double buf[N];
};

template <int N>
struct FixedOps {
  static_assert(N > 0, "fixed N_Vector length must be positive");
  static double* d(N_Vector v) { return static_cast<Content<N>*>(v->content)->data; }

  static N_Vector_ID id(N_Vector) { return SUNDIALS_NVEC_CUSTOM; }
  /// Gives v (its ops set) its content, the data pointing at its own buffer or at nothing
  /// (N_VCloneEmpty); frees v and returns nullptr if the allocation fails.
  static N_Vector attach_content(N_Vector v, bool own_data) {
    auto* c = new (std::nothrow) Content<N>;
    if (!c) {
      N_VFreeEmpty(v);
      return nullptr;
    }
    c->data = own_data ? c->buf : nullptr;
    v->content = c;
    return v;
  }
  static N_Vector clone_of(N_Vector w, bool own_data) {
    if (!w) return nullptr;
    N_Vector v = N_VNewEmpty(w->sunctx);
    if (!v) return nullptr;
    if (N_VCopyOps(w, v) != 0) {
      N_VFreeEmpty(v);
      return nullptr;
    }
    return attach_content(v, own_data);
  }
  static N_Vector clone_empty(N_Vector w) { return clone_of(w, false); }
  static N_Vector clone(N_Vector w) { return clone_of(w, true); }
  static void destroy(N_Vector v) {
    if (!v) return;
    delete static_cast<Content<N>*>(v->content);
    v->content = nullptr;
    N_VFreeEmpty(v);
  }
  static void space(N_Vector, sunindextype* lrw, sunindextype* liw) {
    *lrw = N;
    *liw = 1;
  }
  static realtype* get_array(N_Vector v) { return d(v); }
  static void set_array(realtype* p, N_Vector v) { static_cast<Content<N>*>(v->content)->data = p; }
  static sunindextype length(N_Vector) { return N; }

  static void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
    const double *X = d(x), *Y = d(y);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = a * X[i] + b * Y[i];
  }
  static void constant(realtype c, N_Vector z) {
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = c;
  }
  static void prod(N_Vector x, N_Vector y, N_Vector z) {
    const double *X = d(x), *Y = d(y);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = X[i] * Y[i];
  }
  static void div(N_Vector x, N_Vector y, N_Vector z) {
    const double *X = d(x), *Y = d(y);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = X[i] / Y[i];
  }
  static void scale(realtype c, N_Vector x, N_Vector z) {
    const double* X = d(x);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = c * X[i];
  }
  static void abs(N_Vector x, N_Vector z) {
    const double* X = d(x);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = std::fabs(X[i]);
  }
  static void inv(N_Vector x, N_Vector z) {
    const double* X = d(x);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = 1.0 / X[i];
  }
  static void add_const(N_Vector x, realtype b, N_Vector z) {
    const double* X = d(x);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = X[i] + b;
  }
  static realtype dot(N_Vector x, N_Vector y) {
    const double *X = d(x), *Y = d(y);
    double s = 0.0;
    for (int i = 0; i < N; ++i) s += X[i] * Y[i];
    return s;
  }
  static realtype max_norm(N_Vector x) {
    const double* X = d(x);
    double m = 0.0;
    for (int i = 0; i < N; ++i) m = std::fabs(X[i]) > m ? std::fabs(X[i]) : m;
    return m;
  }
  static double weighted_square_sum(N_Vector x, N_Vector w) {  // Σ (xᵢwᵢ)², in index order
    const double *X = d(x), *W = d(w);
    double s = 0.0;
    for (int i = 0; i < N; ++i) {
      const double p = X[i] * W[i];
      s += p * p;
    }
    return s;
  }
  static realtype wrms(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w) / N); }
  static realtype wrms_mask(N_Vector x, N_Vector w, N_Vector id) {
    const double *X = d(x), *W = d(w), *I = d(id);
    double s = 0.0;
    for (int i = 0; i < N; ++i) {
      if (I[i] > 0.0) {
        const double p = X[i] * W[i];
        s += p * p;
      }
    }
    return std::sqrt(s / N);
  }
  static realtype min(N_Vector x) {
    const double* X = d(x);
    double m = X[0];
    for (int i = 1; i < N; ++i) m = X[i] < m ? X[i] : m;
    return m;
  }
  static realtype wl2(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w)); }
  static realtype l1(N_Vector x) {
    const double* X = d(x);
    double s = 0.0;
    for (int i = 0; i < N; ++i) s += std::fabs(X[i]);
    return s;
  }
  static void compare(realtype c, N_Vector x, N_Vector z) {
    const double* X = d(x);
    double* Z = d(z);
    for (int i = 0; i < N; ++i) Z[i] = std::fabs(X[i]) >= c ? 1.0 : 0.0;
  }
  static booleantype inv_test(N_Vector x, N_Vector z) {
    const double* X = d(x);
    double* Z = d(z);
    booleantype ok = SUNTRUE;
    for (int i = 0; i < N; ++i) {
      if (X[i] == 0.0)
        ok = SUNFALSE;
      else
        Z[i] = 1.0 / X[i];
    }
    return ok;
  }
  static booleantype constr_mask(N_Vector c, N_Vector x, N_Vector m) {
    // cᵢ = ±2: xᵢ·cᵢ > 0 required; cᵢ = ±1: xᵢ·cᵢ >= 0; cᵢ = 0: no constraint.
    const double *C = d(c), *X = d(x);
    double* M = d(m);
    booleantype ok = SUNTRUE;
    for (int i = 0; i < N; ++i) {
      M[i] = 0.0;
      if (C[i] == 0.0) continue;
      const double a = std::fabs(C[i]), p = X[i] * C[i];
      if ((a > 1.5 && p <= 0.0) || (a > 0.5 && p < 0.0)) {
        ok = SUNFALSE;
        M[i] = 1.0;
      }
    }
    return ok;
  }
  static realtype min_quotient(N_Vector num, N_Vector denom) {
    const double *X = d(num), *Y = d(denom);
    double m = BIG_REAL;
    for (int i = 0; i < N; ++i) {
      if (Y[i] == 0.0) continue;
      const double q = X[i] / Y[i];
      m = q < m ? q : m;
    }
    return m;
  }
  static int linear_combination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
    if (nvec < 1) return -1;
    double* Z = d(z);
    double acc[N];
    const double* X0 = d(X[0]);
    for (int i = 0; i < N; ++i) acc[i] = c[0] * X0[i];
    for (int j = 1; j < nvec; ++j) {
      const double* Xj = d(X[j]);
      for (int i = 0; i < N; ++i) acc[i] += c[j] * Xj[i];
    }
    for (int i = 0; i < N; ++i) Z[i] = acc[i];
    return 0;
  }
  static int scale_add_multi(int nvec, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
    if (nvec < 1) return -1;
    const double* X = d(x);
    for (int j = 0; j < nvec; ++j) {
      const double* Yj = d(Y[j]);
      double* Zj = d(Z[j]);
      for (int i = 0; i < N; ++i) Zj[i] = a[j] * X[i] + Yj[i];
    }
    return 0;
  }
};

}  // namespace detail_nvector

/// A new N_Vector of length N on ctx (values uninitialized), or nullptr if allocation
/// fails. Free it with N_VDestroy; clones made by SUNDIALS are of the same kind.
template <int N>
N_Vector make_fixed_nvector(SUNContext ctx) {
  using F = detail_nvector::FixedOps<N>;
  N_Vector v = N_VNewEmpty(ctx);
  if (!v) return nullptr;
  N_Vector_Ops o = v->ops;
  o->nvgetvectorid = &F::id;
  o->nvclone = &F::clone;
  o->nvcloneempty = &F::clone_empty;
  o->nvdestroy = &F::destroy;
  o->nvspace = &F::space;
  o->nvgetarraypointer = &F::get_array;
  o->nvsetarraypointer = &F::set_array;
  o->nvgetlength = &F::length;
  o->nvlinearsum = &F::linear_sum;
  o->nvconst = &F::constant;
  o->nvprod = &F::prod;
  o->nvdiv = &F::div;
  o->nvscale = &F::scale;
  o->nvabs = &F::abs;
  o->nvinv = &F::inv;
  o->nvaddconst = &F::add_const;
  o->nvdotprod = &F::dot;
  o->nvmaxnorm = &F::max_norm;
  o->nvwrmsnorm = &F::wrms;
  o->nvwrmsnormmask = &F::wrms_mask;
  o->nvmin = &F::min;
  o->nvwl2norm = &F::wl2;
  o->nvl1norm = &F::l1;
  o->nvcompare = &F::compare;
  o->nvinvtest = &F::inv_test;
  o->nvconstrmask = &F::constr_mask;
  o->nvminquotient = &F::min_quotient;
  o->nvlinearcombination = &F::linear_combination;
  o->nvscaleaddmulti = &F::scale_add_multi;
  return F::attach_content(v, true);
}

}  // namespace adrc::sim
