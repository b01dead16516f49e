// adrc/cascade_analysis.hpp — linear analysis of the cascade (17)/(21) for choosing kp2, kd2.
//
// Assumptions (phase "no compensation", §5 schedule t < 20 s): the spring is engaged
// (DZ(Δx) = Δx ∓ d/2, slope 1), the observers are in their sliding mode so x̃4 = x4 and
// ẽ4 = e4 = x2 − ẋ1r, and Γ̃ = Ψ̃ = 0. Then, for regulation (r = 0) and with
// κ = k2/m2, β2 = b2/m2, β1 = b1/m1, K = (k1+k2)/m1 + kp2, the loop is linear:
//   x1r = −(kp1·x3 + kd1·x4)/κ
//   ẍ1  = −K·(x1 − x1r) − β1·x2 − kd2·(x2 − ẋ1r)      (from (6), (36) with Ψ̃ = 0)
//   ẍ3  =  κ·(x1 − x3) − β2·x4                           (from (8), engaged)
// and its characteristic polynomial is
//   (s² + β2·s + κ)(s² + (β1 + kd2)·s + K) + (kd2·s + K)(kd1·s + kp1).
// ẋ1r depends on ẋ4, so the loop is written in the state (x1, x2, x3, x4) with
// ẋ1r = −(kp1·x4 + kd1·ẍ3)/κ substituted. The uncoupled designs are (18) and (23):
//   outer  s² + (β2 + kd1)s + (κ + kp1),   inner  s² + (β1 + kd2)s + K.
//
// The sampled inner loop (sampled_inner_loop): the same inner stage run at a sample time Ts
// with the implicit observer (27) on its sliding manifold (adrc/sliding_mode_observer.hpp:
// σ = 0, so ŷ_{k+1} = e3_k and ẽ4_{k+1} = (e3_k − e3_{k−1})/Ts, a backward difference one
// sample old when u_k uses it), the plant m1 under ZOH with the spring engaged and x3, x1r
// held at 0 (the outer loop is ~5× slower):
//   x_{k+1} = Φ·x_k + Γ·u_k,  x = (x1, x2),  (Φ, Γ) the ZOH of ẍ1 = (−(k1+k2)x1 − b1x2 + ka u)/m1
//   u_k = m1/ka·(−kp2·e3_k − kd2·(e3_{k−1} − e3_{k−2})/Ts),  e3 = x1.
// Its state is (x1, x2, e3_{k−1}, e3_{k−2}); the loop is stable iff the spectral radius of the
// 4×4 transition matrix is < 1. As Ts → 0, log(λ)/Ts of its two slow eigenvalues tend to the
// roots of (23). kd2·Ts is the number that matters: the derivative acts on a difference of
// two samples, delayed by 1.5·Ts on average.
//
// The inner gains for a sample time (inner_gains_for_sample_time): docs/model.md's rule
// ωn2 = 5·ωn1, ζ2 = 1 is a continuous-time rule; at Ts = 4.42 ms (the ECP 210's servo period)
// the sampled inner loop above is unstable with it (spectral radius 1.067). The rule for a
// sample time keeps the given gains' ζ2 and takes, on a fixed grid of 4001 geometric points
// ωn2 ∈ [ω_lo, ωn2 of the given gains] (ω_lo the least ωn2 with kp2, kd2 >= 0), the one with the
// smallest spectral radius (the highest such ωn2 on a tie), then
//   kp2 = ωn2² − (k1+k2)/m1 [1/s²],   kd2 = 2·ζ2·ωn2 − b1/m1 [1/s]   (inverting (23)).
// It never raises ωn2 above the given gains' (as Ts → 0 the radius falls with ωn2 and the given
// gains come back unchanged). A grid, not an optimizer: the rule is the scan.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <complex>

#include "adrc/controller.hpp"
#include "adrc/plant.hpp"

namespace adrc {

struct CascadePoles {
  Eigen::Vector4cd closed_loop;  ///< eigenvalues of the linear cascade above [1/s]
  Eigen::Vector2cd outer;        ///< roots of (18)
  Eigen::Vector2cd inner;        ///< roots of (23)
  double max_real() const { return closed_loop.real().maxCoeff(); }
};

/// The 4×4 state matrix of the linear cascade (x1, x2, x3, x4).
inline Eigen::Matrix4d cascade_matrix(const PlantParameters<double>& p, const ControllerGains<double>& g) {
  p.validate();
  g.validate();
  const double kap = p.k2 / p.m2, b2 = p.b2 / p.m2, b1 = p.b1 / p.m1;
  const double K = (p.k1 + p.k2) / p.m1 + g.kp2;
  // Rows of ẍ3 = κx1 − κx3 − β2x4 as a linear form in (x1, x2, x3, x4).
  const Eigen::RowVector4d x3dd(kap, 0.0, -kap, -b2);
  const Eigen::RowVector4d x1r = Eigen::RowVector4d(0.0, 0.0, -g.kp1, -g.kd1) / kap;
  const Eigen::RowVector4d x1r_dot = (Eigen::RowVector4d(0.0, 0.0, 0.0, -g.kp1) - g.kd1 * x3dd) / kap;
  const Eigen::RowVector4d x1(1.0, 0.0, 0.0, 0.0), x2(0.0, 1.0, 0.0, 0.0);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A(0, 1) = 1.0;
  A.row(1) = -K * (x1 - x1r) - b1 * x2 - g.kd2 * (x2 - x1r_dot);
  A(2, 3) = 1.0;
  A.row(3) = x3dd;
  return A;
}

inline Eigen::Vector2cd quadratic_roots(double b, double c) {
  const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4 * c));
  return Eigen::Vector2cd((-b + disc) / 2.0, (-b - disc) / 2.0);
}

inline CascadePoles cascade_poles(const PlantParameters<double>& p, const ControllerGains<double>& g) {
  CascadePoles r;
  r.closed_loop = Eigen::EigenSolver<Eigen::Matrix4d>(cascade_matrix(p, g)).eigenvalues();
  r.outer = quadratic_roots(p.b2 / p.m2 + g.kd1, p.k2 / p.m2 + g.kp1);
  r.inner = quadratic_roots(p.b1 / p.m1 + g.kd2, (p.k1 + p.k2) / p.m1 + g.kp2);
  return r;
}

struct SampledInnerLoop {
  Eigen::Matrix4d transition;    ///< (x1, x2, e3_{k−1}, e3_{k−2}) → next
  Eigen::Vector4cd eigenvalues;  ///< of transition [–]
  double spectral_radius;        ///< max |λ|; < 1 is stable
  double dominant_frequency_hz;  ///< |arg λ|/(2π·Ts) of the eigenvalue of largest modulus [Hz]
};

namespace detail {

/// The ZOH of m1 with the spring engaged, ẍ1 = (−(k1+k2)x1 − b1x2 + ka u)/m1, over ts [s]:
/// Φ (2×2) and Γ (2×1). It depends on the plant and ts only, not on the gains.
struct InnerZoh {
  Eigen::Matrix2d phi;
  Eigen::Vector2d gamma;
};

inline InnerZoh inner_zoh(const PlantParameters<double>& p, double ts) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();  // [A B; 0 0]·Ts: exp gives the ZOH (Φ, Γ)
  M(0, 1) = 1.0;
  M(1, 0) = -(p.k1 + p.k2) / p.m1;
  M(1, 1) = -p.b1 / p.m1;
  M(1, 2) = p.ka / p.m1;
  const Eigen::Matrix3d E = (M * ts).exp();
  return {E.topLeftCorner<2, 2>(), E.topRightCorner<2, 1>()};
}

/// The sampled inner loop from its plant's ZOH z (validated inputs).
inline SampledInnerLoop sampled_inner_loop(const InnerZoh& z, const PlantParameters<double>& p,
                                           const ControllerGains<double>& g, double ts) {
  const double c = p.m1 / p.ka;
  const Eigen::RowVector4d K(-c * g.kp2, 0.0, -c * g.kd2 / ts, c * g.kd2 / ts);
  SampledInnerLoop r;
  r.transition.setZero();
  r.transition.topLeftCorner<2, 2>() = z.phi;
  r.transition.topRows<2>() += z.gamma * K;
  r.transition(2, 0) = 1.0;
  r.transition(3, 2) = 1.0;
  r.eigenvalues = Eigen::EigenSolver<Eigen::Matrix4d>(r.transition).eigenvalues();
  int i = 0;
  r.spectral_radius = r.eigenvalues.cwiseAbs().maxCoeff(&i);
  r.dominant_frequency_hz = std::abs(std::arg(r.eigenvalues(i))) / (2.0 * M_PI * ts);
  return r;
}

}  // namespace detail

/// The sampled inner loop of the header comment at sample time ts [s] > 0.
inline SampledInnerLoop sampled_inner_loop(const PlantParameters<double>& p, const ControllerGains<double>& g,
                                           double ts) {
  p.validate();
  g.validate();
  detail::require_positive("sampled_inner_loop", "ts", ts, "sample time [s]");
  return detail::sampled_inner_loop(detail::inner_zoh(p, ts), p, g, ts);
}

struct InnerGainsForSampleTime {
  ControllerGains<double> gains;  ///< the given gains with kp2 [1/s²], kd2 [1/s] replaced
  double omega_n2;                ///< the chosen inner natural frequency ωn2 [rad/s]
  double zeta2;                   ///< the inner damping ratio, the given gains' [–]
  double spectral_radius;         ///< of the sampled inner loop at the chosen gains [–]
  double given_spectral_radius;   ///< of the sampled inner loop at the given gains [–]
  bool unchanged;                 ///< the given gains' ωn2 was the grid's best point
};

/// The inner gains of the rule in the header comment for sample time ts [s] > 0: the given
/// gains' ζ2 kept, ωn2 the grid point of [ω_lo, given ωn2] with the least spectral radius of
/// sampled_inner_loop (ζ2 > 0 always: b1 > 0, kd2 >= 0). Throws adrc::invalid_argument if
/// the plant or gains are invalid or ts is not positive and finite.
inline InnerGainsForSampleTime inner_gains_for_sample_time(const PlantParameters<double>& p,
                                                           const ControllerGains<double>& g, double ts) {
  p.validate();
  g.validate();
  detail::require_positive("inner_gains_for_sample_time", "ts", ts, "sample time [s]");
  const double k12 = (p.k1 + p.k2) / p.m1, b1 = p.b1 / p.m1;
  const double w_hi = std::sqrt(k12 + g.kp2);
  const double zeta = (b1 + g.kd2) / (2.0 * w_hi);
  const double w_lo = std::max(std::sqrt(k12), b1 / (2.0 * zeta));
  auto at = [&](double w) {
    ControllerGains<double> h = g;
    h.kp2 = std::max(0.0, w * w - k12);
    h.kd2 = std::max(0.0, 2.0 * zeta * w - b1);
    return h;
  };
  InnerGainsForSampleTime r;
  r.zeta2 = zeta;
  const detail::InnerZoh zoh = detail::inner_zoh(p, ts);  // the same for every ωn2 of the scan
  r.given_spectral_radius = detail::sampled_inner_loop(zoh, p, g, ts).spectral_radius;
  r.gains = g;
  r.omega_n2 = w_hi;
  r.spectral_radius = r.given_spectral_radius;
  r.unchanged = true;
  if (!(w_hi > w_lo)) return r;
  constexpr int n = 4001;
  for (int i = n - 2; i >= 0; --i) {  // from the top, so a tie keeps the higher ωn2
    const double w = w_lo * std::pow(w_hi / w_lo, double(i) / double(n - 1));
    const ControllerGains<double> h = at(w);
    const double rho = detail::sampled_inner_loop(zoh, p, h, ts).spectral_radius;
    if (rho < r.spectral_radius) {
      r.gains = h;
      r.omega_n2 = w;
      r.spectral_radius = rho;
      r.unchanged = false;
    }
  }
  return r;
}

}  // namespace adrc
