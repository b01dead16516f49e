// adrc/describing_function.hpp — harmonic balance of the Γ̃ loop across the backlash gap, the
// analysis of docs/limit_cycle.md.
//
// The loop. Write the spring-2 deflection as δ = Δx − q with q = sat(Δx) = −Sat(Δx, d) (eq. (4);
// adrc/saturation.hpp): q is the part of Δx = x3 − x1 [m] that the gap swallows (slope ≈ 1
// inside the gap, ±d/2 outside). The nominal model's unmodelled term of (8) is then
// Γ = k2/m2·q [m/s²]. Cut the loop at q and linearize everything else:
//   * the observers (27)/(28) in sliding mode: x̃4 = x4, ẽ4 = ė3, and the switching term's
//     equivalent value is the disturbance, so Γ̃ = α·F(s)·Γ with F the Butterworth filter (34)
//     F(s) = ωc²/(s² + √2ωc·s + ωc²) and α the Γ̃ scale of adrc/paper_adrc.hpp;
//   * Ψ̃ off (the Γ̃ phase, t ∈ [20, 40) s), r = 0 (regulation);
//   * outer law (35): x1r = −C(s)·x3 − (m2/k2)·Γ̃,  C(s) = m2/k2·(kp1 + kd1·s);
//   * inner law (36) on plant (6): x1 = G(s)·x1r − Gq(s)·q with
//       D1 = m1 s² + (b1 + m1 kd2) s + K,  K = k1 + k2 + m1 kp2,
//       G = (m1 kd2 s + K)/D1,  Gq = k2/D1;
//   * plant (8): (m2 s² + b2 s + k2)·x3 = k2·x1 + k2·q.
// Eliminating x1, x1r, x3 gives the loop from q back to the nonlinearity's input Δx [m/m]:
//   L(s) = Δx/q = (1 + G C)·k2·(1 − α G F − Gq)/P + α G F + Gq,   P = m2 s² + b2 s + k2 (1 + G C).
// L(0) = 1 for every α and ωc: inside the gap (q = Δx) the loop has unit DC gain, the neutral
// mode of docs/reproduction.md.
//
// Harmonic balance. For Δx = A·sin ωt the first harmonic of q is N(A)·Δx, with N the describing
// function of the (odd, memoryless) nonlinearity; N ∈ (0, 1], decreasing in A. A periodic
// solution needs L(jω)·N(A) = 1: ω where L(jω) is real and > 1, and A with N(A) = 1/L(jω).
// For the exact clamp (ε → 0 of the smooth Sat) N(A) = 1 for A ≤ d/2 and
//   N(A) = (2/π)·(asin a + a·√(1 − a²)),  a = d/(2A)   (A > d/2),
// so the frequency does not depend on d and the amplitude is proportional to d.
//
// Units: ω [rad/s], A [m], d [m]; L and N are dimensionless. Parameters are the nominal plant's.
#pragma once

#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <vector>

#include "adrc/controller.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/plant.hpp"

namespace adrc {

/// What L(s) depends on: the nominal plant, the cascade's gains, the Γ̃ filter and its scale.
struct GammaLoop {
  PlantParameters<double> plant{};
  ControllerGains<double> gains{};
  double omega_c = 50.0;  ///< Butterworth cut-off ωc [rad/s], > 0
  double alpha = 1.0;     ///< Γ̃ scale α [–], in [0, 1]

  void validate() const {
    plant.validate();
    gains.validate();
    detail::require_positive("GammaLoop", "omega_c", omega_c, "filter cut-off omega_c [rad/s]");
    if (!(alpha >= 0.0 && alpha <= 1.0))
      detail::fail("GammaLoop", "alpha", alpha, "Gamma_hat scale alpha [-]", "in [0, 1]");
  }

  /// L(jω) of the header comment [–], ω ≥ 0 [rad/s].
  std::complex<double> response(double omega) const {
    if (!(omega >= 0.0) || !std::isfinite(omega))
      detail::fail("GammaLoop::response", "omega", omega, "angular frequency [rad/s]", ">= 0 and finite");
    using C = std::complex<double>;
    const PlantParameters<double>& p = plant;
    const C s(0.0, omega);
    const double K = p.k1 + p.k2 + p.m1 * gains.kp2;
    const C D1 = p.m1 * s * s + (p.b1 + p.m1 * gains.kd2) * s + K;
    const C G = (p.m1 * gains.kd2 * s + K) / D1;
    const C Gq = p.k2 / D1;
    const C F = alpha * omega_c * omega_c / (s * s + std::sqrt(2.0) * omega_c * s + omega_c * omega_c);
    const C Cs = p.m2 / p.k2 * (gains.kp1 + gains.kd1 * s);
    const C P = p.m2 * s * s + p.b2 * s + p.k2 * (1.0 + G * Cs);
    return (1.0 + G * Cs) * p.k2 * (1.0 - G * F - Gq) / P + G * F + Gq;
  }
};

/// Describing function of the exact clamp to [−d/2, d/2] for amplitude A [m] (header comment).
inline double clamp_describing_function(double amplitude, double d) {
  detail::require_positive("clamp_describing_function", "amplitude", amplitude, "amplitude [m]");
  detail::require_positive("clamp_describing_function", "d", d, "backlash length [m]");
  const double a = d / (2.0 * amplitude);
  if (a >= 1.0) return 1.0;
  return 2.0 / M_PI * (std::asin(a) + a * std::sqrt(1.0 - a * a));
}

/// Describing function of an odd memoryless nonlinearity f [m → m] at amplitude A [m]:
/// N(A) = 1/(πA)·∫₀^{2π} f(A sin θ) sin θ dθ, by the composite midpoint rule on n points of a
/// quarter period (f odd: the four quarters are equal), exact to O(n⁻²) for a piecewise-smooth f.
inline double describing_function(const std::function<double(double)>& f, double amplitude, int n = 4096) {
  detail::require_positive("describing_function", "amplitude", amplitude, "amplitude [m]");
  if (n < 8) detail::fail("describing_function", "n", n, "quadrature points [-]", ">= 8");
  const double h = (M_PI / 2) / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double th = (i + 0.5) * h;
    sum += f(amplitude * std::sin(th)) * std::sin(th);
  }
  return 4.0 * sum * h / (M_PI * amplitude);
}

/// A solution of Im L(jω) = 0 with Re L(jω) > 1: a candidate limit cycle of the Γ̃ loop.
struct PhaseCrossing {
  double omega;  ///< [rad/s]
  double gain;   ///< L(jω) there (real, > 1) [–]; the cycle needs N(A) = 1/gain
};

/// Every crossing of the real axis right of 1 on a log grid of n points in [w_lo, w_hi] [rad/s],
/// each refined by bisection to a relative 1e-12 in ω. Sorted by ω.
inline std::vector<PhaseCrossing> phase_crossings(const GammaLoop& loop, double w_lo = 0.05, double w_hi = 2000.0,
                                                  int n = 20000) {
  loop.validate();
  if (!(w_lo > 0.0 && w_hi > w_lo && std::isfinite(w_hi)))
    detail::fail("phase_crossings", "w_hi", w_hi, "upper grid frequency [rad/s]", "finite and > w_lo > 0");
  if (n < 2) detail::fail("phase_crossings", "n", n, "grid points [-]", ">= 2");
  std::vector<PhaseCrossing> out;
  const double r = std::log(w_hi / w_lo) / (n - 1);
  double wa = w_lo;
  std::complex<double> la = loop.response(wa);
  for (int i = 1; i < n; ++i) {
    const double wb = w_lo * std::exp(r * i);
    const std::complex<double> lb = loop.response(wb);
    if ((la.imag() < 0) != (lb.imag() < 0)) {
      double lo = wa, hi = wb;
      const bool neg_lo = la.imag() < 0;
      while (hi - lo > 1e-12 * hi) {
        const double mid = 0.5 * (lo + hi);
        if ((loop.response(mid).imag() < 0) == neg_lo) lo = mid; else hi = mid;
      }
      const double w = 0.5 * (lo + hi);
      const double g = loop.response(w).real();
      if (g > 1.0) out.push_back({w, g});
    }
    wa = wb;
    la = lb;
  }
  return out;
}

/// The amplitude A [m] at which a describing function n(A), decreasing in A, equals `target`
/// ∈ (0, 1): bisection on log A in [a_lo, a_hi] to a relative 1e-10. Throws if the target is not
/// bracketed (n(a_lo) < target: the loop gain is too small for a cycle even at small A).
inline double amplitude_for_gain(const std::function<double(double)>& n_of_a, double target, double a_lo,
                                 double a_hi) {
  if (!(target > 0.0 && target < 1.0))
    detail::fail("amplitude_for_gain", "target", target, "describing-function value 1/L [-]", "in (0, 1)");
  detail::require_positive("amplitude_for_gain", "a_lo", a_lo, "lower amplitude [m]");
  if (!(a_hi > a_lo)) detail::fail("amplitude_for_gain", "a_hi", a_hi, "upper amplitude [m]", "> a_lo");
  if (n_of_a(a_lo) < target || n_of_a(a_hi) > target)
    detail::fail("amplitude_for_gain", "target", target, "describing-function value 1/L [-]",
                 "between N(a_hi) and N(a_lo)");
  double lo = a_lo, hi = a_hi;
  while (hi / lo > 1.0 + 1e-10) {
    const double mid = std::sqrt(lo * hi);
    if (n_of_a(mid) > target) lo = mid; else hi = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace adrc
