// adrc/ladrc_controller.hpp — cascaded linear ADRC (Gao's bandwidth parameterization), a
// baseline for the paper's controller. A controller in the sense of
// adrc/controller_concept.hpp; state z (6): the outer ESO (ẑ1 [m], ẑ2 [m/s], ẑ3 [m/s²]) and the
// inner ESO (ŵ1 [m], ŵ2 [m/s], ŵ3 [m/s²]) of adrc/linear_eso.hpp.
//
// Outer stage, y = x3, input the *measured* x1, b0 = k2/m2 (nominal) [1/s²]:
//   ESO on (x3, x4, f_o) with ẍ3 = f_o + b0·x1, bandwidth ωo
//   x1r = (ωc²·(r − ẑ1) + 2ωc·(ṙ − ẑ2) + r̈ − ẑ3)/b0                                   [m]
// Inner stage, y = x1, input u, b0,i = ka/m1 (nominal) [m/(V·s²)]:
//   ESO on (x1, x2, f_i) with ẍ1 = f_i + b0,i·u, bandwidth ωo,i
//   u = (ωc,i²·(x1r − ŵ1) − 2ωc,i·ŵ2 − ŵ3)/b0,i                                         [V]
// (no derivative of x1r is used). With exact estimates each stage's error obeys
// ë + 2ωc·ė + ωc²·e = 0: critically damped at ωc.
//
// Tuning rule (LadrcParameters::from_rule), stated before any run of our plant:
//   outer ωc = the paper's outer natural frequency √(k2/m2 + kp1) = 17.8 rad/s (eq. (18) with
//   kp1 = 158.8: the same tracking bandwidth as the controller it is compared with),
//   inner ωc,i = 5·ωc (the separation our kp2, kd2 use, docs/model.md),
//   ωo = 5·ωc in each stage (Gao 2003 recommends ωo ≈ 3–5·ωc; 5 the usual choice, as in
//   Herbst's and pyadrc's examples).
// validate() refuses bandwidths that are not > 0 and finite, and ωo < ωc in a stage (the
// rule's premise: the observer faster than the loop it serves). With u_limit > 0 (the
// actuator's limit, when the controller knows it) u is clamped and the inner ESO sees the
// clamped u: the standard ADRC anti-windup.
//
// Sampled form (discretize(ts)): both ESOs in the current-estimator ZOH form of Miklosovic,
// Radke & Gao (2006); at sample k: read y → correct both ESOs → x1r_k, u_k → predict.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "adrc/controller_concept.hpp"
#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/linear_eso.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"

namespace adrc {

template <typename Scalar = double>
struct LadrcParameters {
  // Defaults: from_rule(paper nominal plant, kp1 = 158.8), ωc = √(77.81/0.49 + 158.8).
  Scalar omega_c = Scalar(17.821221012246802);   ///< outer controller bandwidth ωc [rad/s]
  Scalar omega_o = Scalar(89.10610506123402);    ///< outer ESO bandwidth ωo [rad/s], >= ωc
  Scalar omega_ci = Scalar(89.10610506123402);   ///< inner controller bandwidth ωc,i [rad/s]
  Scalar omega_oi = Scalar(445.53052530617003);  ///< inner ESO bandwidth ωo,i [rad/s], >= ωc,i
  /// Actuator limit known to the controller [V], >= 0; 0 = none. When > 0, u is clamped to
  /// ±u_limit and the inner ESO is fed the clamped u (the usual ADRC anti-windup, as in
  /// MathWorks' ADRC block): an ESO fed the unclamped command would attribute the missing
  /// acceleration to the disturbance.
  double u_limit = 0.0;

  /// The rule of the header comment for an outer bandwidth omega_c [rad/s].
  static LadrcParameters from_rule(Scalar omega_c) {
    return {omega_c, Scalar(5) * omega_c, Scalar(5) * omega_c, Scalar(25) * omega_c, 0.0};
  }
  /// The rule applied to a nominal plant and the paper's outer gain kp1 [1/s²].
  static LadrcParameters from_rule(const PlantParameters<double>& nominal, double kp1 = 158.8) {
    return from_rule(Scalar(std::sqrt(nominal.k2 / nominal.m2 + kp1)));
  }

  void validate() const {
    constexpr const char* w = "LadrcParameters";
    detail::require_positive(w, "omega_c", detail::value_of(omega_c), "outer controller bandwidth [rad/s]");
    detail::require_positive(w, "omega_o", detail::value_of(omega_o), "outer observer bandwidth [rad/s]");
    detail::require_positive(w, "omega_ci", detail::value_of(omega_ci), "inner controller bandwidth [rad/s]");
    detail::require_positive(w, "omega_oi", detail::value_of(omega_oi), "inner observer bandwidth [rad/s]");
    detail::require_nonnegative(w, "u_limit", u_limit, "actuator limit known to the controller [V]");
    if (omega_o < omega_c)
      detail::fail(w, "omega_o", detail::value_of(omega_o), "outer observer bandwidth [rad/s]",
                   ">= omega_c (the observer must be faster than the loop it serves)");
    if (omega_oi < omega_ci)
      detail::fail(w, "omega_oi", detail::value_of(omega_oi), "inner observer bandwidth [rad/s]",
                   ">= omega_ci (the observer must be faster than the loop it serves)");
  }

  template <typename T>
  LadrcParameters<T> cast() const {
    auto v = [](const Scalar& x) { return T(detail::value_of(x)); };
    return {v(omega_c), v(omega_o), v(omega_ci), v(omega_oi), u_limit};
  }
};

template <typename Scalar_ = double>
class CascadedLadrc {
 public:
  using Scalar = Scalar_;
  static constexpr int kStates = 6;
  using State = Eigen::Matrix<Scalar, 6, 1>;
  enum Index : int { kZ1 = 0, kZ2, kZ3, kW1, kW2, kW3 };

  /// Named internal signals for recordings (signals() order), with units.
  static std::vector<std::string> signal_names() {
    return {"z1 [m]", "z2 [m/s]", "z3 [m/s^2]", "w1 [m]", "w2 [m/s]", "w3 [m/s^2]"};
  }

  explicit CascadedLadrc(const PlantParameters<Scalar>& nominal = {}, const LadrcParameters<Scalar>& p = {})
      : nominal_((nominal.validate(), nominal)),
        p_((p.validate(), p)),
        outer_(p.omega_o, nominal.k2 / nominal.m2),
        inner_(p.omega_oi, nominal.ka / nominal.m1) {}

  const LadrcParameters<Scalar>& parameters() const { return p_; }
  const PlantParameters<Scalar>& nominal() const { return nominal_; }

  /// x1r [m] from the outer ESO's estimate.
  Scalar virtual_reference(const Eigen::Matrix<Scalar, 3, 1>& z, const ReferenceSample<Scalar>& ref) const {
    const Scalar& wc = p_.omega_c;
    return (wc * wc * (ref.r - z(0)) + Scalar(2) * wc * (ref.rd - z(1)) + ref.rdd - z(2)) / outer_.b0();
  }
  /// u [V] from x1r and the inner ESO's estimate (clamped to ±u_limit when it is set).
  Scalar control(const Scalar& x1r, const Eigen::Matrix<Scalar, 3, 1>& w) const {
    const Scalar& wc = p_.omega_ci;
    return detail::clamp_limit(Scalar((wc * wc * (x1r - w(0)) - Scalar(2) * wc * w(1) - w(2)) / inner_.b0()),
                               p_.u_limit);
  }

  ControllerEval<Scalar, 6> evaluate(const Scalar& /*t*/, const State& z, const Measurement<Scalar>& y,
                                     const ReferenceSample<Scalar>& ref) const {
    return evaluate_shaped(z, y, ref, y.y1, [](const Scalar& x1r) { return x1r; });
  }
  /// evaluate() with the outer ESO fed `outer_input` [m] instead of the measured x1, and x1r
  /// replaced by shape(x1r) [m] before the inner stage: the hook a backlash inverse uses
  /// (adrc/ladrc_play_inverse.hpp). evaluate() is (y.y1, identity).
  template <typename Shape>
  ControllerEval<Scalar, 6> evaluate_shaped(const State& z, const Measurement<Scalar>& y,
                                            const ReferenceSample<Scalar>& ref, const Scalar& outer_input,
                                            const Shape& shape) const {
    const Eigen::Matrix<Scalar, 3, 1> zo = z.template head<3>(), zi = z.template tail<3>();
    ControllerEval<Scalar, 6> e;
    const Scalar x1r = shape(virtual_reference(zo, ref));
    e.u = control(x1r, zi);
    e.zdot.template head<3>() = outer_.derivative(zo, y.y2, outer_input);
    e.zdot.template tail<3>() = inner_.derivative(zi, y.y1, e.u);
    return e;
  }

  /// x1r [m] and the recorded signals (signal_names() order) at (z, y, ref). For the sampled
  /// form, z is the stored prediction z̄_k.
  RecordedSignals<6> signals(const Scalar& /*t*/, const State& z, const Measurement<Scalar>& /*y*/,
                             const ReferenceSample<Scalar>& ref) const {
    RecordedSignals<6> r;
    r.x1r = detail::value_of(virtual_reference(z.template head<3>(), ref));
    for (int i = 0; i < 6; ++i) r.values[static_cast<std::size_t>(i)] = detail::value_of(z(i));
    return r;
  }

  std::vector<double> events(double, double) const { return {}; }
  /// 1e-7 m: the plant resolution the paper controller's reproduction setting (ε = 1e-5 m) uses.
  double position_tolerance() const { return 1e-7; }
  /// ESO positions as the plant's, velocities 100× [m/s], total disturbances 1e-5 m/s².
  Eigen::Matrix<double, 6, 1> absolute_tolerance() const {
    const double p = position_tolerance(), v = 100.0 * p;
    Eigen::Matrix<double, 6, 1> a;
    a << p, v, 1e-5, p, v, 1e-5;
    return a;
  }
  void require_continuous(const char*) const {}  // linear: always continuous

  template <typename T>
  CascadedLadrc<T> cast() const {
    return CascadedLadrc<T>(nominal_.template cast<T>(), p_.template cast<T>());
  }

  /// The sampled form at sample time ts [s] > 0.
  class Discrete {
   public:
    Discrete(const CascadedLadrc& c, Scalar ts)
        : c_(c), outer_(c.p_.omega_o, c.outer_.b0(), ts), inner_(c.p_.omega_oi, c.inner_.b0(), ts) {}
    /// One sample from the stored predictions z (read → correct → u → predict).
    SampledEval<Scalar, 6> step(const Scalar& /*t*/, const State& z, const Measurement<Scalar>& y,
                                const ReferenceSample<Scalar>& ref) const {
      return step_shaped(z, y, ref, y.y1, [](const Scalar& x1r) { return x1r; });
    }
    /// step() with evaluate_shaped()'s outer ESO input and x1r shape.
    template <typename Shape>
    SampledEval<Scalar, 6> step_shaped(const State& z, const Measurement<Scalar>& y, const ReferenceSample<Scalar>& ref,
                                       const Scalar& outer_input, const Shape& shape) const {
      const auto zo = outer_.correct(z.template head<3>(), y.y2);
      const auto zi = inner_.correct(z.template tail<3>(), y.y1);
      SampledEval<Scalar, 6> s;
      s.u = c_.control(shape(c_.virtual_reference(zo, ref)), zi);
      s.next.template head<3>() = outer_.predict(zo, outer_input);
      s.next.template tail<3>() = inner_.predict(zi, s.u);
      return s;
    }

   private:
    CascadedLadrc c_;
    DiscreteLinearEso<Scalar> outer_, inner_;
  };
  Discrete discretize(Scalar ts) const { return Discrete(*this, ts); }

 private:
  PlantParameters<Scalar> nominal_;
  LadrcParameters<Scalar> p_;
  LinearEso<Scalar> outer_, inner_;
};

}  // namespace adrc
