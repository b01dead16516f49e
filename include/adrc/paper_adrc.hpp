// adrc/paper_adrc.hpp — the paper's controller as one part (adrc/controller_concept.hpp):
// observers (27)/(28) (adrc/sliding_mode_observer.hpp), the Butterworth filters (34)
// (adrc/butterworth.hpp) and the cascade (35)/(36) (adrc/controller.hpp), with the
// compensation schedule (Γ̃ on at 20 s, Ψ̃ on at 40 s in the paper).
//
// State z (8), units in brackets:
//   z0, z1  observer (27): ẽ3 [m], ẽ4 [m/s]
//   z2, z3  observer (28): x̃3 [m], x̃4 [m/s]
//   z4, z5  filter (34) on c3·φ(e3 − ẽ3): Ψ̃ [m/s²], dΨ̃/dt [m/s³] (first-order filter: 0)
//   z6, z7  filter (34) on c6·φ(x3 − x̃3): Γ̃ [m/s²], dΓ̃/dt [m/s³] (first-order filter: 0)
// Evaluation at t (no algebraic loop): x1r by (35) from y2 = x3, x̃4, Γ̃; e3 = y1 − x1r; u by
// (36) from y2, x1r, e3, ẽ4, Ψ̃; then the observers' and filters' derivatives. All model
// coefficients are the nominal plant's. With a BacklashInverse (adrc/controller.hpp) x1r is
// shifted across the gap before e3 and u (the backlash-inverse baseline). The sampled form is adrc::SampledController
// (adrc/sampled_controller.hpp), reached through discretize(ts, method).
// Γ̃ scale α ∈ [0, 1] (gamma_scale, default 1 = the paper): (35) uses α·Γ̃ instead of Γ̃ — the
// first improved design of the limit-cycle study, which weakens the unit-gain Γ̃ loop across the
// gap. It is applied at the Γ̃ filter's input, c6·φ(x3 − x̃3) → α·c6·φ(x3 − x̃3): the filter is
// linear and starts at rest, so z6, z7 are then exactly α·Γ̃ and α·dΓ̃/dt, and every consumer of
// them (x1r, its derivative in the recorder, the sampled form) sees the scaled estimate with no
// second code path. The recorded Γ̃ column is therefore α·Γ̃. α = 1 leaves every value as before
// (1·x = x in IEEE arithmetic).
// Γ̃ filter ratio r (gamma_filter_ratio, default 1 = the paper): the Γ̃ filter runs at r·ωc, the
// Ψ̃ filter at ωc (used by the play inverse's residual Γ̃, adrc/play_inverse_adrc.hpp).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "adrc/butterworth.hpp"
#include "adrc/controller.hpp"
#include "adrc/controller_concept.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/plant.hpp"
#include "adrc/sliding_mode_observer.hpp"
#include "adrc/switching.hpp"

namespace adrc {

/// Observer gains of (27)/(28) as in §5: c1 = 50, c2 = 1, c3 = 10, c4 = 50, c5 = 1, c6 = 5.
template <typename Scalar = double>
struct ObserverGains {
  Scalar c1 = Scalar(50), c2 = Scalar(1), c3 = Scalar(10);  ///< (27): [1/s], [1/s²], [m/s²]
  Scalar c4 = Scalar(50), c5 = Scalar(1), c6 = Scalar(5);   ///< (28): [1/s], [1/s²], [m/s²]
  Scalar lambda_e = Scalar(0), lambda_x = Scalar(0);        ///< super-twisting terms; paper 0

  template <typename T>
  ObserverGains<T> cast() const {
    auto v = [](const Scalar& x) { return T(detail::value_of(x)); };
    return {v(c1), v(c2), v(c3), v(c4), v(c5), v(c6), v(lambda_e), v(lambda_x)};
  }
};

/// Times [s] at which Γ̃ and Ψ̃ compensation switch on (paper: 20 s and 40 s).
struct CompensationSchedule {
  double gamma_on = 20.0;
  double psi_on = 40.0;
  /// When a backlash inverse (if any) switches on [s]; −∞ = always (the backlash-inverse baseline).
  double inverse_on = -std::numeric_limits<double>::infinity();
  Compensation at(double t) const { return {t >= gamma_on, t >= psi_on, t >= inverse_on}; }
  void validate() const {
    if (std::isnan(inverse_on))
      detail::fail("CompensationSchedule", "inverse_on", inverse_on, "switch time [s]", "not NaN");
    if (std::isnan(gamma_on))
      detail::fail("CompensationSchedule", "gamma_on", gamma_on, "switch time [s]", "not NaN");
    if (std::isnan(psi_on))
      detail::fail("CompensationSchedule", "psi_on", psi_on, "switch time [s]", "not NaN");
  }
};

/// Observer (27) for the nominal plant.
template <typename Scalar>
SlidingModeObserver<Scalar> make_error_observer(const PlantParameters<Scalar>& p,
                                                const ObserverGains<Scalar>& g,
                                                const SwitchingFunction<Scalar>& phi) {
  return SlidingModeObserver<Scalar>({p.b1 / p.m1, g.c1, g.c2, g.c3, g.lambda_e, phi});
}

/// Observer (28) for the nominal plant.
template <typename Scalar>
SlidingModeObserver<Scalar> make_position_observer(const PlantParameters<Scalar>& p,
                                                   const ObserverGains<Scalar>& g,
                                                   const SwitchingFunction<Scalar>& phi) {
  return SlidingModeObserver<Scalar>({p.b2 / p.m2, g.c4, g.c5, g.c6, g.lambda_x, phi});
}

/// The cascade's part of one evaluation: the laws (35)/(36) at the compensation the schedule
/// gives, and the drifts of observers (27) and (28) [m/s²] that the observer step needs
/// (shared by the continuous form and the sampled one, adrc/sampled_controller.hpp).
template <typename Scalar>
struct PaperAdrcLaw {
  ControllerOutput<Scalar> ctrl;  ///< x1r, e1, ẽ2, e3, u
  Compensation comp;
  Scalar drift_e;  ///< −(k1+k2)/m1·e3 + k2/m1·x3 − (k1+k2)/m1·x1r + ka/m1·u (+ ψm), input of (27)
  Scalar drift_x;  ///< k2/m2·(x1 − x3), input of (28)
};

/// Everything the paper's controller computes in one evaluation.
template <typename Scalar>
struct PaperAdrcEval {
  ControllerOutput<Scalar> ctrl;  ///< x1r, e1, ẽ2, e3, u
  Compensation comp;
  Scalar psi_injection;    ///< c3·φ(e3 − ẽ3) [m/s²], input of the Ψ̃ filter
  Scalar gamma_injection;  ///< c6·φ(x3 − x̃3) [m/s²], input of the Γ̃ filter
  Eigen::Matrix<Scalar, 8, 1> zdot;
};

template <typename Scalar_ = double>
class PaperAdrc {
 public:
  using Scalar = Scalar_;
  static constexpr int kStates = 8;
  using State = Eigen::Matrix<Scalar, 8, 1>;
  enum Index : int { kE3Hat = 0, kE4Hat, kX3Hat, kX4Hat, kPsi, kPsiDot, kGamma, kGammaDot };

  PaperAdrc(const PlantParameters<Scalar>& nominal, const ControllerGains<Scalar>& gains,
            const ObserverGains<Scalar>& observer, const ButterworthParameters<Scalar>& filter,
            const SwitchingFunction<Scalar>& phi, const CompensationSchedule& schedule,
            const BacklashInverse& inverse = {}, double gamma_scale = 1.0, double gamma_filter_ratio = 1.0)
      : nominal_(nominal),
        observer_gains_(observer),
        filter_parameters_(filter),
        phi_(phi),
        schedule_((schedule.validate(), schedule)),
        gamma_scale_(gamma_scale),
        gamma_filter_ratio_(gamma_filter_ratio),
        controller_(nominal, gains, inverse),
        obs_e_(make_error_observer(nominal, observer, phi)),
        obs_x_(make_position_observer(nominal, observer, phi)),
        filter_(filter),
        gamma_filter_((detail::require_positive("PaperAdrc", "gamma_filter_ratio", gamma_filter_ratio,
                                                "Gamma_hat filter cut-off over omega_c [-]"),
                       gamma_filter_parameters())) {
    if (!(gamma_scale >= 0.0 && gamma_scale <= 1.0))
      detail::fail("PaperAdrc", "gamma_scale", gamma_scale, "Gamma_hat scale alpha of (35) [-]", "in [0, 1]");
    k12_m1_ = (nominal.k1 + nominal.k2) / nominal.m1;
    k2_m1_ = nominal.k2 / nominal.m1;
    ka_m1_ = nominal.ka / nominal.m1;
    k2_m2_ = nominal.k2 / nominal.m2;
  }

  const CascadedController<Scalar>& cascade() const { return controller_; }
  const PlantParameters<Scalar>& nominal() const { return nominal_; }
  const ObserverGains<Scalar>& observer_gains() const { return observer_gains_; }
  const ButterworthParameters<Scalar>& filter_parameters() const { return filter_parameters_; }
  const SwitchingFunction<Scalar>& phi() const { return phi_; }
  const CompensationSchedule& schedule() const { return schedule_; }
  /// α of the Γ̃ feed-forward (header comment) [–].
  double gamma_scale() const { return gamma_scale_; }
  /// The Γ̃ filter's cut-off over ωc [–] (1 = the paper: both filters (34) alike).
  double gamma_filter_ratio() const { return gamma_filter_ratio_; }
  /// The Γ̃ filter's parameters: cut-off gamma_filter_ratio()·ωc [rad/s].
  ButterworthParameters<Scalar> gamma_filter_parameters() const {
    return {filter_parameters_.omega_c * Scalar(gamma_filter_ratio_), filter_parameters_.order};
  }

  /// Every intermediate signal of the evaluation at (t, z, y, ref).
  /// `play`: what a hysteresis-aware inverse's play model adds (PlayModelInput of
  /// adrc/controller.hpp; the default is none, the paper's controller).
  PaperAdrcEval<Scalar> evaluate_all(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                     const ReferenceSample<Scalar>& ref,
                                     const PlayModelInput<Scalar>& play = {}) const {
    const PaperAdrcLaw<Scalar> l = law(t, z, y, ref, play);
    PaperAdrcEval<Scalar> s;
    s.ctrl = l.ctrl;
    s.comp = l.comp;
    const typename SlidingModeObserver<Scalar>::State se(z(kE3Hat), z(kE4Hat));
    const typename SlidingModeObserver<Scalar>::State sx(z(kX3Hat), z(kX4Hat));
    s.zdot.template segment<2>(kE3Hat) = obs_e_.derivative(se, l.ctrl.e3, l.drift_e);
    s.zdot.template segment<2>(kX3Hat) = obs_x_.derivative(sx, y.y2, l.drift_x);
    s.psi_injection = obs_e_.injection(se, l.ctrl.e3);
    s.gamma_injection = Scalar(gamma_scale_) * obs_x_.injection(sx, y.y2);
    s.zdot.template segment<2>(kPsi) = filter_.derivative(z.template segment<2>(kPsi), s.psi_injection);
    s.zdot.template segment<2>(kGamma) = gamma_filter_.derivative(z.template segment<2>(kGamma), s.gamma_injection);
    return s;
  }

  /// The laws and the observers' drifts at (t, z, y, ref) (PaperAdrcLaw). The modelled part
  /// ψm of Ψ (play.spring_correction) enters observer (27)'s drift at all times, so that Ψ̃
  /// estimates the remainder Ψ − ψm, and (36) with Ψ̃ when the Ψ̃ switch is on.
  PaperAdrcLaw<Scalar> law(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                           const ReferenceSample<Scalar>& ref, const PlayModelInput<Scalar>& play = {}) const {
    PaperAdrcLaw<Scalar> l;
    l.comp = schedule_.at(detail::value_of(t));
    ControllerInput<Scalar> in;
    in.ref = ref;
    in.y1 = y.y1;
    in.y2 = y.y2;
    in.x4_hat = z(kX4Hat);
    in.e4_hat = z(kE4Hat);
    in.gamma_hat = z(kGamma);
    in.psi_hat = z(kPsi);
    in.play = play;
    l.ctrl = controller_.compute(in, l.comp);
    const Scalar u = l.ctrl.u;
    l.drift_e = -k12_m1_ * l.ctrl.e3 + k2_m1_ * y.y2 - k12_m1_ * l.ctrl.x1r + ka_m1_ * u + play.spring_correction;
    l.drift_x = k2_m2_ * (y.y1 - y.y2) + play.gap_correction;
    return l;
  }

  const SlidingModeObserver<Scalar>& error_observer() const { return obs_e_; }     ///< (27)
  const SlidingModeObserver<Scalar>& position_observer() const { return obs_x_; }  ///< (28)
  const ButterworthLowPass2<Scalar>& filter() const { return filter_; }            ///< (34), Ψ̃
  const ButterworthLowPass2<Scalar>& gamma_filter() const { return gamma_filter_; }  ///< (34), Γ̃

  ControllerEval<Scalar, 8> evaluate(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                     const ReferenceSample<Scalar>& ref) const {
    const PaperAdrcEval<Scalar> s = evaluate_all(t, z, y, ref);
    return {s.ctrl.u, s.zdot};
  }

  /// The compensation switch times in (t0, t1).
  std::vector<double> events(double t0, double t1) const {
    std::vector<double> e;
    for (double ts : {schedule_.gamma_on, schedule_.psi_on, schedule_.inverse_on})
      if (ts > t0 && ts < t1) e.push_back(ts);
    return e;
  }

  /// Positions ε/100 [m]: 1 % of the boundary layer, so that the injection c·φ(e/ε) is resolved.
  double position_tolerance() const { return detail::value_of(phi_.epsilon) / 100.0; }
  /// Observer positions ε/100, velocities 100× that [m/s], Γ̃, Ψ̃ 1e-5 m/s² (1e-4 of their
  /// typical 0.1 m/s²), their rates 1e-3 m/s³.
  Eigen::Matrix<double, 8, 1> absolute_tolerance() const {
    const double p = position_tolerance(), v = 100.0 * p;
    Eigen::Matrix<double, 8, 1> a;
    a << p, v, p, v, 1e-5, 1e-3, 1e-5, 1e-3;
    return a;
  }

  void require_continuous(const char* who) const {
    if (phi_.kind == Switching::Sign)
      detail::fail(who, "phi.kind", 0.0, "switching function (0 = sign)",
                   "Tanh or BoundaryLayer: CVODE needs a continuous right-hand side");
  }

  template <typename T>
  PaperAdrc<T> cast() const {
    return PaperAdrc<T>(nominal_.template cast<T>(), controller_.gains().template cast<T>(),
                        observer_gains_.template cast<T>(), filter_parameters_.template cast<T>(),
                        phi_.template cast<T>(), schedule_, controller_.inverse(), gamma_scale_, gamma_filter_ratio_);
  }

 private:
  PlantParameters<Scalar> nominal_;
  ObserverGains<Scalar> observer_gains_;
  ButterworthParameters<Scalar> filter_parameters_;
  SwitchingFunction<Scalar> phi_;
  CompensationSchedule schedule_;
  double gamma_scale_;
  double gamma_filter_ratio_;
  CascadedController<Scalar> controller_;
  SlidingModeObserver<Scalar> obs_e_, obs_x_;
  ButterworthLowPass2<Scalar> filter_, gamma_filter_;
  Scalar k12_m1_, k2_m1_, ka_m1_, k2_m2_;  // nominal coefficients, computed once
};

}  // namespace adrc
