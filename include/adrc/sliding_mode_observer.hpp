// adrc/sliding_mode_observer.hpp — the second-order sliding-mode observer of eqs. (27), (28).
//
// One class for both observers. For a measured position-like output y [m] of a system
//     ẏ = v,   v̇ = f_known − a·v + w(t)     (w unknown, bounded)
// the observer with state ŝ = (ŷ, v̂) is
//     dŷ/dt = v̂ + l1·e + λ·|e|^{1/2}·φ(e)
//     dv̂/dt = f_known − a·v̂ + l2·e + c·φ(e),          e = y − ŷ,
// where φ is the switching function (adrc/switching.hpp). λ = 0 gives the paper's observer;
// λ > 0 gives the classic super-twisting observer (Levant/Davila) in the same class.
// Error dynamics (29)–(31): with z = (y − ŷ, v − v̂) the sliding mode z = 0 is reached when c
// dominates |w|, and then the equivalent value of c·φ(e) equals w (eqs. (32), (33)). The
// injection signal c·φ(e) [m/s²] is therefore what the Butterworth filter (34) consumes.
//
// Instances (gains with units):
//   (27) y = e3, v = e4, a = b1/m1 [1/s], l1 = c1 [1/s], l2 = c2 [1/s²], c = c3 [m/s²],
//        f_known = −(k1+k2)/m1·e3 + k2/m1·x3 − (k1+k2)/m1·x1r + ka/m1·u; w = Ψ.
//   (28) y = x3, v = x4, a = b2/m2, l1 = c4, l2 = c5, c = c6,
//        f_known = k2/m2·x1 − k2/m2·x3; w = Γ.
// (The units of c1..c6 follow from e in m: l1 [1/s], l2 [1/s²], c [m/s²], λ [m^{1/2}/s].)
//
// Implicit (backward-Euler) step with the set-valued sign, implicit_step() — Acary & Brogliato,
// Syst. Control Lett. 59 (2010); Acary, Brogliato & Orlov, IEEE TAC 57 (2012); for
// differentiators and observers Mojallizadeh, Brogliato & Acary (2021). Over one sample h [s],
// with the measurement y = y_k held and the known drift f = f_k, solve for (ŷ', v̂') and s:
//     ŷ' = ŷ + h·(v̂' + l1·σ),   v̂' = v̂ + h·(f − a·v̂' + l2·σ + c·s),   s ∈ Sgn(σ),  σ = y − ŷ'.
// Everything is implicit (the linear terms by backward Euler: A-stable for any h, and the
// inclusion stays scalar). Eliminating v̂' and ŷ' leaves one scalar inclusion
//     A·σ = B − G·s,  s ∈ Sgn(σ),   A = 1 + h·l1 + h²·l2/q,  B = y − ŷ − h·(v̂ + h·f)/q,
//     G = h²·c/q,  q = 1 + h·a,
// whose unique solution is closed-form: s = proj_[−1,1](B/G), σ = (B − G·s)/A. When |B| ≤ G
// the observer is on the sliding manifold: σ = 0 exactly and s = B/G is the equivalent value
// (no chattering); otherwise s = sign(B). The injection c·s [m/s²] is what the filter (34)
// consumes. Only for the exact sign: the set-valued Sgn is what is discretized (implicit_step
// throws for a regularized φ).
// Super-twisting (λ > 0): the term λ·|σ|^{1/2}·sgn(σ) is implicit as well, in dŷ/dt at σ = y − ŷ',
// which adds h·λ·|σ|^{1/2}·sgn(σ) to the left side:
//     A·σ + h·λ·|σ|^{1/2}·sgn(σ) = B − G·s,  s ∈ Sgn(σ).
// The left side is strictly increasing in σ and 0 at σ = 0, so the solution is still unique and
// closed-form: |B| ≤ G gives the same σ = 0, s = B/G (the term vanishes on the manifold);
// otherwise s = sign(B) and r = |σ|^{1/2} is the positive root of A·r² + h·λ·r − (|B| − G) = 0,
//     r = 2·(|B| − G) / (h·λ + sqrt(h²·λ² + 4·A·(|B| − G))),   σ = sign(B)·r²
// (the form without cancellation; λ = 0 gives σ = (B − G·s)/A). This is backward Euler of the
// whole inclusion, the implicit method of Brogliato & Polyakov's tutorial (Int. J. Robust
// Nonlinear Control 31, 2021) and of Brogliato, Polyakov & Efimov's implicit super-twisting
// (IEEE TAC 65, 2020), written for this observer's structure; no iteration.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/switching.hpp"

namespace adrc {

template <typename Scalar = double>
struct SlidingModeObserverParameters {
  Scalar damping = Scalar(0);  ///< a [1/s], >= 0: the known damping of the observed velocity
  Scalar l1 = Scalar(50);      ///< linear injection into dŷ/dt [1/s], >= 0  (c1 or c4)
  Scalar l2 = Scalar(1);       ///< linear injection into dv̂/dt [1/s²], >= 0  (c2 or c5)
  Scalar c = Scalar(10);       ///< discontinuous gain [m/s²], >= 0          (c3 or c6)
  Scalar lambda = Scalar(0);   ///< super-twisting gain [m^{1/2}/s], >= 0; paper: 0
  SwitchingFunction<Scalar> phi{};

  void validate() const {
    constexpr const char* w = "SlidingModeObserverParameters";
    detail::require_nonnegative(w, "damping", damping, "known damping a [1/s]");
    detail::require_nonnegative(w, "l1", l1, "linear gain l1 [1/s]");
    detail::require_nonnegative(w, "l2", l2, "linear gain l2 [1/s^2]");
    detail::require_nonnegative(w, "c", c, "discontinuous gain c [m/s^2]");
    detail::require_nonnegative(w, "lambda", lambda, "super-twisting gain lambda [m^0.5/s]");
    phi.validate();
  }

  template <typename T>
  SlidingModeObserverParameters<T> cast() const {
    auto v = [](const Scalar& x) { return T(detail::value_of(x)); };
    return {v(damping), v(l1), v(l2), v(c), v(lambda), phi.template cast<T>()};
  }
};

template <typename Scalar = double>
class SlidingModeObserver {
 public:
  static constexpr int kStates = 2;
  using State = Eigen::Matrix<Scalar, 2, 1>;  ///< (ŷ [m], v̂ [m/s])

  explicit SlidingModeObserver(const SlidingModeObserverParameters<Scalar>& p = {}) : p_(p) {
    p_.validate();
  }

  const SlidingModeObserverParameters<Scalar>& parameters() const { return p_; }

  /// The discontinuous injection c·φ(y − ŷ) [m/s²] — the input of the equivalent-control filter.
  Scalar injection(const State& s, const Scalar& y) const { return p_.c * p_.phi(y - s(0)); }

  /// dŝ/dt for measurement y [m] and known drift f_known [m/s²].
  State derivative(const State& s, const Scalar& y, const Scalar& f_known) const {
    using std::abs;
    using std::sqrt;
    const Scalar e = y - s(0);
    const Scalar ph = p_.phi(e);
    State ds;
    ds(0) = s(1) + p_.l1 * e;
    // |e|^{1/2}·φ(e) is 0 at e = 0 and, for a regularized φ, differentiable there with slope 0;
    // evaluated as a product its derivative would be ∞·0 there (NaN in a Jacobian).
    if (p_.lambda != Scalar(0) && e != Scalar(0)) ds(0) += p_.lambda * sqrt(abs(e)) * ph;
    ds(1) = f_known - p_.damping * s(1) + p_.l2 * e + p_.c * ph;
    return ds;
  }

  /// d²v̂/dt² [m/s³] along a trajectory: the time derivative of derivative(s, y, f_known)(1),
  ///     d/dt (dv̂/dt) = ḟ − a·(dv̂/dt) + (l2 + c·φ′(e))·(ẏ − dŷ/dt),   e = y − ŷ,
  /// given ds = derivative(s, y, f_known), the measurement's rate ẏ [m/s] and the drift's rate
  /// ḟ [m/s³]. λ does not enter (it acts on dŷ/dt, which ds carries). With φ = sign the
  /// impulsive part at e = 0 is not included (φ′ = 0 almost everywhere).
  Scalar velocity_acceleration(const State& s, const State& ds, const Scalar& y, const Scalar& y_rate,
                               const Scalar& f_rate) const {
    return f_rate - p_.damping * ds(1) + (p_.l2 + p_.c * p_.phi.derivative(y - s(0))) * (y_rate - ds(0));
  }

  struct ImplicitStep {
    State next;        ///< (ŷ_{k+1} [m], v̂_{k+1} [m/s])
    Scalar injection;  ///< c·s, s ∈ [−1, 1] the multiplier of Sgn [m/s²]
    bool sliding;      ///< |B| ≤ G: on the manifold, σ = y − ŷ_{k+1} = 0
  };

  /// One implicit step of length h [s] > 0 with measurement y [m] and drift f_known [m/s²]
  /// (see the header comment), with λ ≥ 0. Throws adrc::invalid_argument unless phi is the
  /// exact sign.
  ImplicitStep implicit_step(const State& s, const Scalar& y, const Scalar& f_known, const Scalar& h) const {
    if (p_.phi.kind != Switching::Sign)
      detail::fail("SlidingModeObserver::implicit_step", "phi.kind", 0.0, "switching function",
                   "the exact sign (the implicit scheme discretizes the set-valued Sgn)");
    const Scalar q = Scalar(1) + h * p_.damping;
    const Scalar A = Scalar(1) + h * p_.l1 + h * h * p_.l2 / q;
    const Scalar B = y - s(0) - h * (s(1) + h * f_known) / q;
    const Scalar G = h * h * p_.c / q;
    ImplicitStep r;
    Scalar m;
    using std::abs;
    r.sliding = G > Scalar(0) && abs(B) <= G;
    if (r.sliding)
      m = B / G;
    else
      m = B > Scalar(0) ? Scalar(1) : (B < Scalar(0) ? Scalar(-1) : Scalar(0));
    Scalar sigma = Scalar(0);
    if (!r.sliding) {
      if (p_.lambda == Scalar(0)) {
        sigma = (B - G * m) / A;
      } else {
        using std::sqrt;
        const Scalar beta = abs(B) - G;  // > 0 off the manifold
        const Scalar hl = h * p_.lambda;
        const Scalar root = Scalar(2) * beta / (hl + sqrt(hl * hl + Scalar(4) * A * beta));
        sigma = m * root * root;
      }
    }
    r.next(1) = (s(1) + h * f_known + h * p_.l2 * sigma + h * p_.c * m) / q;
    r.next(0) = y - sigma;
    r.injection = p_.c * m;
    return r;
  }

  template <typename T>
  SlidingModeObserver<T> cast() const {
    return SlidingModeObserver<T>(p_.template cast<T>());
  }

 private:
  SlidingModeObserverParameters<Scalar> p_;
};

using SlidingModeObserverd = SlidingModeObserver<double>;

}  // namespace adrc
