// adrc/butterworth.hpp — the 2nd-order Butterworth low-pass filter of eq. (34), or (order = 1,
// not the paper's) the first-order Butterworth low-pass.
//
//     F(s) = ωc² / (s² + √2·ωc·s + ωc²),   ωc [rad/s] (paper: 50 rad/s)
//     order 1:  F(s) = ωc / (s + ωc)  (the same cut-off, half the phase lag at ω ≪ ωc: ω/ωc
//               against √2·ω/ωc rad, and −20 instead of −40 dB/decade above ωc)
// The paper prints 1.4142 for √2 (relative difference 1e-5); we use √2, which is what makes
// the filter Butterworth (|F(jωc)| = 1/√2 exactly).
//
// Continuous state-space form (for use inside an ODE), state q = (y, ẏ):
//     q̇ = A q + B w,   A = [0 1; −ωc² −√2ωc],  B = [0; ωc²],   y = q1.
// Order 1 keeps the two-element state, so that every controller's state layout stays the same:
//     A = [−ωc 0; 0 0],  B = [ωc; 0],  y = q1, and q2 stays at its initial 0 (not ẏ).
// The input w is the observer injection c·φ(e) [m/s²]; y is the estimate Γ̃ or Ψ̃ [m/s²].
//
// Discrete form for a fixed sample time Ts [s]: q_{k+1} = Ad q_k + Bd w_k, y_k = Cd q_k + Dd w_k.
//   ZeroOrderHold (default): Ad = e^{A·Ts}, Bd = A⁻¹(Ad − I)B, Cd = [1 0], Dd = 0. It is exact
//     for an input held constant over each sample, which is precisely what a sampled-data
//     observer produces (φ(e_k) is computed once per sample and held), so the discrete filter
//     reproduces the continuous one at the sample instants with no approximation at all.
//     e^{A·Ts} is evaluated in closed form: with σ = ωc/√2, ωd = ωc/√2,
//     e^{At} = e^{−σt}[cos(ωd t)·I + sin(ωd t)/ωd·(A + σI)].
//     Order 1: Ad = diag(e^{−ωc·Ts}, 1), Bd = (1 − e^{−ωc·Ts}, 0).
//   TustinPrewarped: the bilinear map s = K(z−1)/(z+1), K = ωc / tan(ωc·Ts/2), which matches
//     the frequency response exactly at ωc; offered for comparison with textbook designs.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"

namespace adrc {

template <typename Scalar = double>
struct ButterworthParameters {
  Scalar omega_c = Scalar(50);  ///< cut-off frequency ωc [rad/s], > 0
  int order = 2;                ///< 2 (eq. (34)) or 1 (header comment)

  void validate() const {
    detail::require_positive("ButterworthParameters", "omega_c", omega_c,
                             "cut-off frequency omega_c [rad/s]");
    if (order != 1 && order != 2)
      detail::fail("ButterworthParameters", "order", double(order), "filter order [-]", "1 or 2");
  }
  template <typename T>
  ButterworthParameters<T> cast() const {
    return {T(detail::value_of(omega_c)), order};
  }
};

template <typename Scalar = double>
class ButterworthLowPass2 {
 public:
  static constexpr int kStates = 2;
  using State = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix = Eigen::Matrix<Scalar, 2, 2>;

  explicit ButterworthLowPass2(const ButterworthParameters<Scalar>& p = {}) : p_(p) {
    p_.validate();
    using std::sqrt;
    two_zeta_wc_ = sqrt(Scalar(2)) * p_.omega_c;
    wc2_ = p_.omega_c * p_.omega_c;
  }

  Scalar omega_c() const { return p_.omega_c; }
  int order() const { return p_.order; }

  /// q̇ for input w.
  State derivative(const State& q, const Scalar& w) const {
    if (p_.order == 1) return State(p_.omega_c * (w - q(0)), Scalar(0));
    return State(q(1), wc2_ * (w - q(0)) - two_zeta_wc_ * q(1));
  }
  static Scalar output(const State& q) { return q(0); }

  Matrix A() const {
    Matrix a;
    if (p_.order == 1)
      a << -p_.omega_c, Scalar(0), Scalar(0), Scalar(0);
    else
      a << Scalar(0), Scalar(1), -wc2_, -two_zeta_wc_;
    return a;
  }
  State B() const { return p_.order == 1 ? State(p_.omega_c, Scalar(0)) : State(Scalar(0), wc2_); }

  template <typename T>
  ButterworthLowPass2<T> cast() const {
    return ButterworthLowPass2<T>(p_.template cast<T>());
  }

 private:
  ButterworthParameters<Scalar> p_;
  Scalar two_zeta_wc_;
  Scalar wc2_;
};

enum class Discretization { ZeroOrderHold, TustinPrewarped };

template <typename Scalar = double>
class DiscreteButterworthLowPass2 {
 public:
  using State = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix = Eigen::Matrix<Scalar, 2, 2>;
  using Row = Eigen::Matrix<Scalar, 1, 2>;

  /// @param ts sample time [s], > 0 and finite.
  DiscreteButterworthLowPass2(const ButterworthParameters<Scalar>& p, Scalar ts,
                              Discretization method = Discretization::ZeroOrderHold)
      : method_(method), ts_(ts) {
    p.validate();
    detail::require_positive("DiscreteButterworthLowPass2", "ts", ts, "sample time [s]");
    const ButterworthLowPass2<Scalar> c(p);
    const Matrix a = c.A();
    const State b = c.B();
    const Matrix I = Matrix::Identity();
    using std::cos;
    using std::exp;
    using std::sin;
    using std::sqrt;
    using std::tan;
    if (method == Discretization::ZeroOrderHold && p.order == 1) {
      const Scalar e = exp(-p.omega_c * ts);
      ad_ << e, Scalar(0), Scalar(0), Scalar(1);
      bd_ << Scalar(1) - e, Scalar(0);
      cd_ << Scalar(1), Scalar(0);
      dd_ = Scalar(0);
    } else if (method == Discretization::ZeroOrderHold) {
      const Scalar sigma = p.omega_c / sqrt(Scalar(2));
      const Scalar wd = sigma;  // ωc·sqrt(1 − ζ²) with ζ = 1/√2
      ad_ = exp(-sigma * ts) * (cos(wd * ts) * I + sin(wd * ts) / wd * (a + sigma * I));
      bd_ = a.inverse() * (ad_ - I) * b;
      cd_ << Scalar(1), Scalar(0);
      dd_ = Scalar(0);
    } else {
      const Scalar k = p.omega_c / tan(p.omega_c * ts / Scalar(2));  // prewarped 2/Ts
      const Matrix m = (I - a / k).inverse();
      ad_ = m * (I + a / k);
      bd_ = m * b * (Scalar(2) / k);
      const Row c0(Scalar(1), Scalar(0));
      cd_ = c0 * m;
      dd_ = (c0 * m * b)(0) / k;
    }
  }

  /// q_{k+1} for input w_k.
  State next(const State& q, const Scalar& w) const { return ad_ * q + bd_ * w; }
  /// y_k for state q_k and input w_k.
  Scalar output(const State& q, const Scalar& w) const { return (cd_ * q)(0) + dd_ * w; }

  const Matrix& Ad() const { return ad_; }
  const State& Bd() const { return bd_; }
  const Row& Cd() const { return cd_; }
  Scalar Dd() const { return dd_; }
  Scalar ts() const { return ts_; }
  Discretization method() const { return method_; }

 private:
  Discretization method_;
  Scalar ts_;
  Matrix ad_;
  State bd_;
  Row cd_;
  Scalar dd_;
};

using ButterworthLowPass2d = ButterworthLowPass2<double>;
using DiscreteButterworthLowPass2d = DiscreteButterworthLowPass2<double>;

}  // namespace adrc
