// adrc/closed_loop.hpp — the paper's closed loop: the plant with the paper's controller part
// (adrc/paper_adrc.hpp: both observers, both filters, the cascade) as one ODE, i.e.
// ControlLoop<PaperAdrc> (adrc/control_loop.hpp) configured by one struct, plus the signals
// the recorder needs (ẋ1r and ẍ1r along the flow, the injections).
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
#include <limits>
#include <optional>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "adrc/butterworth.hpp"
#include "adrc/control_loop.hpp"
#include "adrc/controller.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/paper_adrc.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"
#include "adrc/sliding_mode_observer.hpp"
#include "adrc/switching.hpp"

namespace adrc {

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
  BacklashInverse inverse{};  ///< off by default (the paper's controller)
  double gamma_scale = 1.0;   ///< α of α·Γ̃ in (35), in [0, 1] (adrc/paper_adrc.hpp); 1 = the paper
};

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
  Scalar x1r_ddot;         ///< d²x1r/dt² along the flow [m/s²]; NaN unless asked for (evaluate)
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
        loop_(TwoMassPlant<Scalar>(cfg.nominal, cfg.truth, cfg.forces),
              PaperAdrc<Scalar>(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, cfg.schedule, cfg.inverse,
                                cfg.gamma_scale),
              cfg.reference) {
    const auto& p = cfg_.nominal;
    k2_m2_ = p.k2 / p.m2;
    b2_m2_ = p.b2 / p.m2;
    m2_k2_ = p.m2 / p.k2;
  }

  const ClosedLoopConfig<Scalar>& config() const { return cfg_; }
  const TwoMassPlant<Scalar>& plant() const { return loop_.plant(); }
  const CascadedController<Scalar>& controller() const { return loop_.controller().cascade(); }
  /// The same loop as plant + controller part (adrc/control_loop.hpp).
  const ControlLoop<PaperAdrc<Scalar>>& control_loop() const { return loop_; }

  ReferenceSample<Scalar> reference(const Scalar& t) const { return loop_.reference(t); }

  /// CVODE's absolute tolerances (ControlLoop::absolute_tolerance: positions ε/100, ...).
  Eigen::Matrix<double, 12, 1> absolute_tolerance() const { return loop_.absolute_tolerance(); }
  /// Throws unless the switching function is regularized (CVODE needs a continuous rhs).
  void require_continuous(const char* who) const { loop_.require_continuous(who); }

  /// Times in (t0, t1) where the right-hand side is discontinuous in t: the compensation
  /// switches and the reference's edges; sorted, unique.
  std::vector<double> events(double t0, double t1) const { return loop_.events(t0, t1); }

  /// Every signal at (t, X). ẍ1r only with `acceleration` (the recorder's true Ψ needs it),
  /// analytic: differentiating (35) once more, with e1 → x4 − ṙ, ẽ2 → dx̃4/dt − r̈ and
  /// Γ̃ → dΓ̃/dt = X11,
  ///   ẍ1r0 = m2/k2·(k2/m2·r̈ + b2/m2·r⃛ + r⁗ − dX11/dt − kp1·(ẋ4 − r̈) − kd1·(d²x̃4/dt² − r⃛)),
  /// d²x̃4/dt² from observer (28) (SlidingModeObserver::velocity_acceleration, drift rate
  /// k2/m2·(x2 − x4)), and, with the backlash inverse on, the shift's second derivative
  ///   ẍ1r = ẍ1r0·(1 + k) + k̇·(ẋ1r0 − x4) − k·ẋ4,   k̇ = −2·tanh(·)/w·k·(ẋ1r0 − x4).
  /// With φ = sign the impulses at the observer's switching are not included (as in docs/model.md).
  /// Checked against forward-mode AutoDiff of ẋ1r in tests/autodiff_test.cpp.
  ClosedLoopSignals<Scalar> evaluate(const Scalar& t, const State& X, bool acceleration = false) const {
    ClosedLoopSignals<Scalar> s = evaluate_dynamics(t, X);
    std::tie(s.x1r_dot, s.x1r_ddot) = x1r_rates(X, s, acceleration);
    return s;
  }

  /// Ẋ alone (evaluate() without ẋ1r, which the dynamics do not use).
  State derivative(const Scalar& t, const State& X) const { return evaluate_dynamics(t, X).xdot; }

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
    c.inverse = cfg_.inverse;
    c.gamma_scale = cfg_.gamma_scale;
    c.reference = cast_reference<T>(cfg_.reference);
    return ClosedLoop<T>(c);
  }

 private:
  /// Every signal but ẋ1r.
  ClosedLoopSignals<Scalar> evaluate_dynamics(const Scalar& t, const State& X) const {
    ClosedLoopSignals<Scalar> s;
    s.ref = reference(t);
    const PaperAdrcEval<Scalar> e = loop_.controller().evaluate_all(
        t, X.template tail<8>(), Measurement<Scalar>{X(kX1), X(kX3)}, s.ref);
    s.ctrl = e.ctrl;
    s.comp = e.comp;
    s.psi_injection = e.psi_injection;
    s.gamma_injection = e.gamma_injection;
    const PlantState xp = X.template head<4>();
    s.xdot.template head<4>() = loop_.plant().derivative(xp, s.ctrl.u);
    s.xdot.template tail<8>() = e.zdot;
    return s;
  }

  /// (ẋ1r, ẍ1r) at the point s describes (s.xdot, s.ref, s.ctrl and s.comp filled); ẍ1r only
  /// when `acceleration` (NaN otherwise).
  std::pair<Scalar, Scalar> x1r_rates(const State& X, const ClosedLoopSignals<Scalar>& s, bool acceleration) const {
    const auto& g = controller().gains();
    const auto& ref = s.ref;
    // d/dt of (35): ė1 = x4 − ṙ, dẽ2/dt = dx̃4/dt − r̈, dΓ̃/dt = X11.
    const Scalar gamma_rate = s.comp.gamma ? X(kGammaDot) : Scalar(0);
    const Scalar v0 = m2_k2_ * (k2_m2_ * ref.rd + b2_m2_ * ref.rdd + ref.rddd - gamma_rate -
                                g.kp1 * (X(kX4) - ref.rd) - g.kd1 * (s.xdot(kX4Hat) - ref.rdd));
    Scalar a0 = Scalar(std::numeric_limits<double>::quiet_NaN());
    if (acceleration) {
      // Observer (28): y = x3, ẏ = x4, drift k2/m2·(x1 − x3) with rate k2/m2·(x2 − x4).
      const typename SlidingModeObserver<Scalar>::State sx(X(kX3Hat), X(kX4Hat));
      const typename SlidingModeObserver<Scalar>::State dsx(s.xdot(kX3Hat), s.xdot(kX4Hat));
      const Scalar x4hat_acc = loop_.controller().position_observer().velocity_acceleration(
          sx, dsx, X(kX3), X(kX4), k2_m2_ * (X(kX2) - X(kX4)));
      const Scalar gamma_acc = s.comp.gamma ? s.xdot(kGammaDot) : Scalar(0);
      a0 = m2_k2_ * (k2_m2_ * ref.rdd + b2_m2_ * ref.rddd + ref.rdddd - gamma_acc -
                     g.kp1 * (s.xdot(kX4) - ref.rdd) - g.kd1 * (x4hat_acc - ref.rddd));
    }
    if (!(cfg_.inverse.enabled() && s.comp.inverse)) return {v0, a0};
    // The shift d/2·tanh((x1r0 − x3)/w) of the backlash inverse: its slope k (and k's rate).
    const Scalar x1r0 = controller().virtual_reference(ref, s.ctrl.e1, s.ctrl.e2_hat,
                                                       s.comp.gamma ? X(kGamma) : Scalar(0));
    const Scalar k = controller().inverse_slope(x1r0, X(kX3));
    const Scalar v = v0 * (Scalar(1) + k) - k * X(kX4);
    if (!acceleration) return {v, a0};
    using std::tanh;
    const Scalar w = Scalar(cfg_.inverse.width);
    const Scalar rel_rate = v0 - X(kX4);
    const Scalar k_rate = Scalar(-2) * tanh((x1r0 - X(kX3)) / w) / w * k * rel_rate;
    return {v, a0 * (Scalar(1) + k) + k_rate * rel_rate - k * s.xdot(kX4)};
  }

  ClosedLoopConfig<Scalar> cfg_;
  ControlLoop<PaperAdrc<Scalar>> loop_;
  Scalar k2_m2_, b2_m2_, m2_k2_;  // nominal coefficients of ẋ1r, computed once
};

using ClosedLoopd = ClosedLoop<double>;

}  // namespace adrc
