// adrc/linear_eso.hpp — the third-order linear extended state observer (ESO) of linear ADRC,
// with Gao's bandwidth parameterization, in continuous time and in the discrete ZOH "current
// estimator" form.
//
// For a second-order channel  ÿ = f + b0·v  (f the total disturbance [m/s²], v the input, b0
// its nominal gain) the ESO with state ẑ = (ẑ1 [m], ẑ2 [m/s], ẑ3 [m/s²]) estimates (y, ẏ, f):
//   dẑ1/dt = ẑ2 + β1·(y − ẑ1)
//   dẑ2/dt = ẑ3 + b0·v + β2·(y − ẑ1)
//   dẑ3/dt =            β3·(y − ẑ1),       β = (3ωo, 3ωo², ωo³)        (Gao, ACC 2003)
// so that the estimation error has the characteristic polynomial (s + ωo)³; ωo [rad/s].
// With a constant f the error decays to zero; with a ramp ḟ = a the steady errors are
//   y − ẑ1 = a/ωo³,  ẏ − ẑ2 = 3a/ωo²,  f − ẑ3 = 3a/ωo       (from the error dynamics).
//
// Discrete "current estimator" (Miklosovic, Radke & Gao, ASME JDSMC 128, 2006): with the
// exact ZOH of the integrator chain over Ts,
//   Φ = [1 Ts Ts²/2; 0 1 Ts; 0 0 1],  Γ = b0·(Ts²/2, Ts, 0)ᵀ,
// the stored state is the prediction z̄_k; at sample k
//   correct  ẑ_k = z̄_k + L·(y_k − z̄1_k)            (uses the current measurement)
//   predict  z̄_{k+1} = Φ·ẑ_k + Γ·v_k
// with L chosen so that the error matrix (I − L·C)·Φ has the triple eigenvalue β = e^{−ωo·Ts}:
//   L = (1 − β³,  3/(2Ts)·(1 − β)²·(1 + β),  (1 − β)³/Ts²).
// The control v_k uses ẑ_k, so the order within a sample is read → correct → u → predict.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"

namespace adrc {

template <typename Scalar = double>
class LinearEso {
 public:
  using State = Eigen::Matrix<Scalar, 3, 1>;

  /// @param omega_o observer bandwidth ωo [rad/s] > 0; @param b0 nominal input gain > 0 (its
  /// unit makes b0·v an acceleration [m/s²]).
  LinearEso(Scalar omega_o, Scalar b0) : wo_(omega_o), b0_(b0) {
    detail::require_positive("LinearEso", "omega_o", detail::value_of(omega_o), "observer bandwidth [rad/s]");
    detail::require_positive("LinearEso", "b0", detail::value_of(b0), "nominal input gain");
    beta_ << Scalar(3) * wo_, Scalar(3) * wo_ * wo_, wo_ * wo_ * wo_;
  }

  Scalar omega_o() const { return wo_; }
  Scalar b0() const { return b0_; }
  const State& gains() const { return beta_; }

  /// dẑ/dt for measurement y and input v.
  State derivative(const State& z, const Scalar& y, const Scalar& v) const {
    const Scalar e = y - z(0);
    State d;
    d(0) = z(1) + beta_(0) * e;
    d(1) = z(2) + b0_ * v + beta_(1) * e;
    d(2) = beta_(2) * e;
    return d;
  }

 private:
  Scalar wo_, b0_;
  State beta_;
};

/// The discrete current-estimator form of LinearEso at sample time ts.
template <typename Scalar = double>
class DiscreteLinearEso {
 public:
  using State = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix = Eigen::Matrix<Scalar, 3, 3>;

  DiscreteLinearEso(Scalar omega_o, Scalar b0, Scalar ts) : b0_(b0), ts_(ts) {
    detail::require_positive("DiscreteLinearEso", "omega_o", detail::value_of(omega_o), "observer bandwidth [rad/s]");
    detail::require_positive("DiscreteLinearEso", "b0", detail::value_of(b0), "nominal input gain");
    detail::require_positive("DiscreteLinearEso", "ts", detail::value_of(ts), "sample time [s]");
    using std::exp;
    phi_ << Scalar(1), ts, ts * ts / Scalar(2), Scalar(0), Scalar(1), ts, Scalar(0), Scalar(0), Scalar(1);
    gamma_ << b0 * ts * ts / Scalar(2), b0 * ts, Scalar(0);
    const Scalar beta = exp(-omega_o * ts), one_minus = Scalar(1) - beta;
    l_ << Scalar(1) - beta * beta * beta, Scalar(3) / (Scalar(2) * ts) * one_minus * one_minus * (Scalar(1) + beta),
        one_minus * one_minus * one_minus / (ts * ts);
  }

  const Matrix& phi() const { return phi_; }
  const State& gamma() const { return gamma_; }
  const State& gain() const { return l_; }

  /// ẑ_k from the prediction z̄_k and the measurement y_k.
  State correct(const State& predicted, const Scalar& y) const { return predicted + l_ * (y - predicted(0)); }
  /// z̄_{k+1} from ẑ_k and the input v_k held over the sample.
  State predict(const State& corrected, const Scalar& v) const { return phi_ * corrected + gamma_ * v; }

 private:
  Scalar b0_, ts_;
  Matrix phi_;
  State gamma_, l_;
};

}  // namespace adrc
