// adrc/saturation.hpp — the smooth backlash model of eqs. (3)–(4), and exact references.
//
// Units: Δx = x3 − x1 [m], d = backlash length [m], ρ [1/m].
//
// Eq. (4), taken literally (this is `paper_sat`):
//     Sat(Δx, d) = 1/(2ρ) · ( log cosh a − log cosh b ),  a = ρ(Δx − d/2),  b = ρ(Δx + d/2),
// with ρ = 10/d by default. Note its sign: Sat → −d/2 as Δx → +∞ and Sat'(0) = −tanh(ρd/2)
// (= −tanh 5 for the default ρ). So Sat = −sat, where sat is a smoothed clamp to [−d/2, d/2].
// With this sign eqs. (6), (8) and (37) describe a spring with a dead zone of width d:
//     force on m2 = −k2·DZ(Δx),  force on m1 = +k2·DZ(Δx),  DZ(Δx) = Δx − sat(Δx) = Δx + Sat(Δx).
// See docs/model.md, "Sign conventions".
//
// Numerics: log cosh z overflows in double for |z| ≳ 710 (float: ≳ 89), and ρ·Δx is that large
// as soon as |Δx| ≳ 71·d. We use the exact identity
//     log cosh z = |z| + log1p(exp(−2|z|)) − log 2,
// in which exp never overflows; the two −log 2 cancel in eq. (4), and the two |·| terms are
// combined analytically (see paper_sat). The result is finite for every finite Δx (tested up to
// |Δx|/d = 1e6 and at ±max()).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"

namespace adrc {

/// Exact saturation: clamp(z, −d/2, d/2) [m].
template <typename Scalar>
Scalar exact_saturation(const Scalar& z, const Scalar& d) {
  const Scalar h = d / Scalar(2);
  if (z > h) return h;
  if (z < -h) return -h;
  return z;
}

/// Exact dead zone of total width d: z − clamp(z, −d/2, d/2) [m].
template <typename Scalar>
Scalar exact_dead_zone(const Scalar& z, const Scalar& d) {
  return z - exact_saturation(z, d);
}

/// The smooth backlash nonlinearity of eqs. (3)–(4) for one backlash length d.
///
/// Invariants: d > 0 [m], ρ > 0 [1/m] (ρ = 10/d unless given).
template <typename Scalar = double>
class SmoothBacklash {
 public:
  /// @param d    backlash length [m], > 0 and finite.
  /// @param rho  smoothness [1/m], > 0 and finite; 0 selects the paper's ρ = 10/d.
  explicit SmoothBacklash(Scalar d = Scalar(0.001), Scalar rho = Scalar(0)) : d_(d), rho_(rho) {
    detail::require_positive("SmoothBacklash", "d", d_, "backlash length [m]");
    if (detail::value_of(rho_) == 0.0) rho_ = Scalar(10) / d_;
    detail::require_positive("SmoothBacklash", "rho", rho_, "smoothness rho [1/m]");
    using std::exp;
    half_rho_d_ = rho_ * d_ / Scalar(2);
    // ρ·d overflowing would turn (z − h) into inf − inf = NaN in paper_sat, and a subnormal ρd/2
    // loses the digits that make |Sat| <= d/2 (both found by tests/fuzz/fuzz_numerics).
    const double h = static_cast<double>(detail::value_of(half_rho_d_));
    if (!std::isfinite(h) || h < static_cast<double>(std::numeric_limits<float>::min()))
      detail::fail("SmoothBacklash", "rho", detail::value_of(rho_), "smoothness rho [1/m]",
                   "such that rho*d is finite and rho*d/2 >= 1.2e-38");
    exp_minus_4h_ = exp(Scalar(-4) * half_rho_d_);
    one_minus_exp_minus_4h_ = -detail::expm1<Scalar>(Scalar(-4) * half_rho_d_);
  }

  Scalar d() const { return d_; }
  Scalar rho() const { return rho_; }

  /// Eq. (4) exactly as printed: Sat(Δx, d) [m]. Odd, bounded by d/2, slope −tanh(ρd/2) at 0.
  ///
  /// Evaluated for z = ρ|Δx| ≥ 0, h = ρd/2, with log cosh w = |w| + log1p(e^{−2|w|}) − log 2:
  ///   log cosh(z − h) − log cosh(z + h) = −2·min(z, h) + log1p(e1) − log1p(e2),
  ///   e1 = e^{−2|z−h|}, e2 = e^{−2(z+h)},
  ///   log1p(e1) − log1p(e2) = log1p((e1 − e2)/(1 + e2)),
  /// with the difference formed without cancellation:
  ///   z ≥ h: e2 = e1·e^{−4h},  e1 − e2 = e1·(1 − e^{−4h})   (1 − e^{−4h} = −expm1(−4h), once);
  ///   z < h: e1 − e2 = e1·(1 − e^{−4z}) = −e1·expm1(−4z),  e2 = e1 − (e1 − e2).
  /// So one exp and one log1p per call outside the gap and one more expm1 inside it. There are
  /// no large cancelling terms (accurate also at |Δx|/d = 1e6 in float, and for ρd ≪ 1 where
  /// e1 and e2 are both ≈ 1), and the result stays finite when ρ|Δx| overflows to +inf.
  Scalar paper_sat(const Scalar& dx) const {
    using std::exp;
    const bool negative = dx < Scalar(0);
    const Scalar z = negative ? Scalar(-rho_ * dx) : Scalar(rho_ * dx);
    const Scalar h = half_rho_d_;
    Scalar m, e2, diff;
    if (z >= h) {
      m = h;
      const Scalar e1 = exp(Scalar(-2) * (z - h));
      e2 = e1 * exp_minus_4h_;
      diff = e1 * one_minus_exp_minus_4h_;
    } else {
      m = z;
      const Scalar e1 = exp(Scalar(-2) * (h - z));
      diff = -e1 * detail::expm1<Scalar>(Scalar(-4) * z);  // in [0, e1]: never inf·0
      e2 = e1 - diff;
    }
    const Scalar v = (Scalar(-2) * m + detail::log1p(Scalar(diff / (Scalar(1) + e2)))) /
                     (Scalar(2) * rho_);
    return negative ? Scalar(-v) : v;
  }

  /// d Sat/dΔx of eq. (4) [–]: (tanh a − tanh b)/2, in [−tanh(ρd/2), 0).
  Scalar paper_sat_derivative(const Scalar& dx) const {
    using std::tanh;
    const Scalar h = d_ / Scalar(2);
    return (tanh(rho_ * (dx - h)) - tanh(rho_ * (dx + h))) / Scalar(2);
  }

  /// d² Sat/dΔx² of eq. (4) [1/m]: ρ/2 · (sech² a − sech² b).
  Scalar paper_sat_second_derivative(const Scalar& dx) const {
    using std::tanh;
    const Scalar h = d_ / Scalar(2);
    const Scalar ta = tanh(rho_ * (dx - h));
    const Scalar tb = tanh(rho_ * (dx + h));
    return rho_ / Scalar(2) * ((Scalar(1) - ta * ta) - (Scalar(1) - tb * tb));
  }

  /// Smooth saturation sat(Δx) = −Sat(Δx, d) [m]: → ±d/2 as Δx → ±∞.
  Scalar sat(const Scalar& dx) const { return -paper_sat(dx); }

  /// Smooth dead zone DZ(Δx) = Δx + Sat(Δx, d) [m]: the spring-2 deflection of eqs. (6), (8).
  Scalar dead_zone(const Scalar& dx) const { return dx + paper_sat(dx); }

  /// d DZ/dΔx = 1 + Sat'(Δx) [–], in (1 − tanh(ρd/2), 1].
  Scalar dead_zone_derivative(const Scalar& dx) const {
    return Scalar(1) + paper_sat_derivative(dx);
  }

  template <typename T>
  SmoothBacklash<T> cast() const {
    return SmoothBacklash<T>(T(detail::value_of(d_)), T(detail::value_of(rho_)));
  }

 private:
  Scalar d_;
  Scalar rho_;
  Scalar half_rho_d_;    // h = ρd/2
  Scalar exp_minus_4h_;  // e^{−4h}
  Scalar one_minus_exp_minus_4h_;  // 1 − e^{−4h}
};

using SmoothBacklashd = SmoothBacklash<double>;
using SmoothBacklashf = SmoothBacklash<float>;

}  // namespace adrc
