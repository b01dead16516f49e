// adrc/closed_loop.hpp — plant, both observers, both filters and the controller as one ODE.
//
// State X (12), units in brackets:
//   X0..X3   plant x1 [m], x2 [m/s], x3 [m], x4 [m/s]                         eqs. (5)–(8)
//   X4, X5   observer (27): ẽ3 [m], ẽ4 [m/s]
//   X6, X7   observer (28): x̃3 [m], x̃4 [m/s]
//   X8, X9   filter (34) on c3·φ(e3 − ẽ3): Ψ̃ [m/s²], dΨ̃/dt [m/s³]
//   X10,X11  filter (34) on c6·φ(x3 − x̃3): Γ̃ [m/s²], dΓ̃/dt [m/s³]
// Evaluation order at time t (no algebraic loop): r(t); x1r by (35) from x3, x̃4, Γ̃;
// e3 = x1 − x1r; u by (36) from x3, x1r, e3, ẽ4, Ψ̃; then the plant, observers and filters.
// The compensation schedule (paper: Γ̃ on at 20 s, Ψ̃ on at 40 s) makes the right-hand side
// discontinuous in t at the switch times; integrators must stop there (see events()).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <variant>
#include <vector>

#include "adrc/butterworth.hpp"
#include "adrc/controller.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"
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
  Compensation at(double t) const { return {t >= gamma_on, t >= psi_on}; }
  void validate() const {
    if (std::isnan(gamma_on))
      detail::fail("CompensationSchedule", "gamma_on", gamma_on, "switch time [s]", "not NaN");
    if (std::isnan(psi_on))
      detail::fail("CompensationSchedule", "psi_on", psi_on, "switch time [s]", "not NaN");
  }
};

template <typename Scalar = double>
struct ClosedLoopConfig {
  PlantParameters<Scalar> nominal{};
  std::optional<PlantParameters<Scalar>> truth{};  ///< true plant; nominal if empty
  ExternalForces<Scalar> forces{};
  ControllerGains<Scalar> gains{};
  ObserverGains<Scalar> observer{};
  ButterworthParameters<Scalar> filter{};
  SwitchingFunction<Scalar> phi{};
  CompensationSchedule schedule{};
  Reference<Scalar> reference{SineReference<Scalar>{}};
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

/// Every intermediate signal of one right-hand-side evaluation.
template <typename Scalar>
struct ClosedLoopSignals {
  Eigen::Matrix<Scalar, 12, 1> xdot;
  ReferenceSample<Scalar> ref;
  ControllerOutput<Scalar> ctrl;
  Compensation comp;
  Scalar psi_injection;    ///< c3·φ(e3 − ẽ3) [m/s²], input of the Ψ̃ filter
  Scalar gamma_injection;  ///< c6·φ(x3 − x̃3) [m/s²], input of the Γ̃ filter
  Scalar x1r_dot;          ///< dx1r/dt along the flow [m/s]
};

template <typename Scalar = double>
class ClosedLoop {
 public:
  static constexpr int kStates = 12;
  using State = Eigen::Matrix<Scalar, 12, 1>;
  using PlantState = typename TwoMassPlant<Scalar>::State;
  enum Index : int { kX1 = 0, kX2, kX3, kX4, kE3Hat, kE4Hat, kX3Hat, kX4Hat, kPsi, kPsiDot, kGamma, kGammaDot };

  explicit ClosedLoop(const ClosedLoopConfig<Scalar>& cfg = {})
      : cfg_((cfg.schedule.validate(), cfg)),
        plant_(cfg.nominal, cfg.truth, cfg.forces),
        controller_(cfg.nominal, cfg.gains),
        obs_e_(make_error_observer(cfg.nominal, cfg.observer, cfg.phi)),
        obs_x_(make_position_observer(cfg.nominal, cfg.observer, cfg.phi)),
        filter_(cfg.filter) {
    const auto& p = cfg_.nominal;
    k12_m1_ = (p.k1 + p.k2) / p.m1;
    k2_m1_ = p.k2 / p.m1;
    ka_m1_ = p.ka / p.m1;
    k2_m2_ = p.k2 / p.m2;
    b2_m2_ = p.b2 / p.m2;
    m2_k2_ = p.m2 / p.k2;
  }

  const ClosedLoopConfig<Scalar>& config() const { return cfg_; }
  const TwoMassPlant<Scalar>& plant() const { return plant_; }
  const CascadedController<Scalar>& controller() const { return controller_; }

  ReferenceSample<Scalar> reference(const Scalar& t) const {
    return std::visit([&](const auto& r) { return r(t); }, cfg_.reference);
  }

  /// Times in (t0, t1) where the right-hand side is discontinuous in t: the compensation
  /// switches and the reference's edges; sorted, unique.
  std::vector<double> events(double t0, double t1) const {
    std::vector<double> e = std::visit([&](const auto& r) { return r.edges(t0, t1); }, cfg_.reference);
    for (double ts : {cfg_.schedule.gamma_on, cfg_.schedule.psi_on})
      if (ts > t0 && ts < t1) e.push_back(ts);
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    return e;
  }

  ClosedLoopSignals<Scalar> evaluate(const Scalar& t, const State& X) const {
    ClosedLoopSignals<Scalar> s;
    s.ref = reference(t);
    s.comp = cfg_.schedule.at(detail::value_of(t));
    ControllerInput<Scalar> in;
    in.ref = s.ref;
    in.y1 = X(kX1);
    in.y2 = X(kX3);
    in.x4_hat = X(kX4Hat);
    in.e4_hat = X(kE4Hat);
    in.gamma_hat = X(kGamma);
    in.psi_hat = X(kPsi);
    s.ctrl = controller_.compute(in, s.comp);
    const Scalar u = s.ctrl.u;

    const PlantState xp = X.template head<4>();
    s.xdot.template head<4>() = plant_.derivative(xp, u);

    const typename SlidingModeObserver<Scalar>::State se(X(kE3Hat), X(kE4Hat));
    const typename SlidingModeObserver<Scalar>::State sx(X(kX3Hat), X(kX4Hat));
    const Scalar drift_e = -k12_m1_ * s.ctrl.e3 + k2_m1_ * X(kX3) - k12_m1_ * s.ctrl.x1r + ka_m1_ * u;
    const Scalar drift_x = k2_m2_ * (X(kX1) - X(kX3));
    s.xdot.template segment<2>(kE3Hat) = obs_e_.derivative(se, s.ctrl.e3, drift_e);
    s.xdot.template segment<2>(kX3Hat) = obs_x_.derivative(sx, X(kX3), drift_x);

    s.psi_injection = obs_e_.injection(se, s.ctrl.e3);
    s.gamma_injection = obs_x_.injection(sx, X(kX3));
    s.xdot.template segment<2>(kPsi) =
        filter_.derivative(X.template segment<2>(kPsi), s.psi_injection);
    s.xdot.template segment<2>(kGamma) =
        filter_.derivative(X.template segment<2>(kGamma), s.gamma_injection);

    // d/dt of (35): ė1 = x4 − ṙ, dẽ2/dt = dx̃4/dt − r̈, dΓ̃/dt = X11.
    const Scalar gamma_rate = s.comp.gamma ? X(kGammaDot) : Scalar(0);
    const auto& g = controller_.gains();
    s.x1r_dot = m2_k2_ * (k2_m2_ * s.ref.rd + b2_m2_ * s.ref.rdd + s.ref.rddd - gamma_rate -
                          g.kp1 * (X(kX4) - s.ref.rd) - g.kd1 * (s.xdot(kX4Hat) - s.ref.rdd));
    return s;
  }

  State derivative(const Scalar& t, const State& X) const { return evaluate(t, X).xdot; }

  template <typename T>
  ClosedLoop<T> cast() const {
    ClosedLoopConfig<T> c;
    c.nominal = cfg_.nominal.template cast<T>();
    if (cfg_.truth) c.truth = cfg_.truth->template cast<T>();
    c.forces = {T(detail::value_of(cfg_.forces.f1)), T(detail::value_of(cfg_.forces.f2))};
    c.gains = cfg_.gains.template cast<T>();
    c.observer = cfg_.observer.template cast<T>();
    c.filter = {T(detail::value_of(cfg_.filter.omega_c))};
    c.phi = cfg_.phi.template cast<T>();
    c.schedule = cfg_.schedule;
    c.reference = cast_reference<T>(cfg_.reference);
    return ClosedLoop<T>(c);
  }

 private:
  ClosedLoopConfig<Scalar> cfg_;
  TwoMassPlant<Scalar> plant_;
  CascadedController<Scalar> controller_;
  SlidingModeObserver<Scalar> obs_e_;
  SlidingModeObserver<Scalar> obs_x_;
  ButterworthLowPass2<Scalar> filter_;
  Scalar k12_m1_, k2_m1_, ka_m1_, k2_m2_, b2_m2_, m2_k2_;  // nominal coefficients, computed once
};

using ClosedLoopd = ClosedLoop<double>;

}  // namespace adrc
