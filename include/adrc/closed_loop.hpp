// adrc/closed_loop.hpp — the paper's closed loop: the plant with the paper's controller part
// (adrc/paper_adrc.hpp: both observers, both filters, the cascade) as one ODE, i.e.
// ControlLoop<PaperAdrc> (adrc/control_loop.hpp) configured by one struct, plus the signals
// the recorder needs (ẋ1r along the flow, the injections).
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

  ClosedLoopSignals<Scalar> evaluate(const Scalar& t, const State& X) const {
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

    // d/dt of (35): ė1 = x4 − ṙ, dẽ2/dt = dx̃4/dt − r̈, dΓ̃/dt = X11.
    const Scalar gamma_rate = s.comp.gamma ? X(kGammaDot) : Scalar(0);
    const auto& g = controller().gains();
    s.x1r_dot = m2_k2_ * (k2_m2_ * s.ref.rd + b2_m2_ * s.ref.rdd + s.ref.rddd - gamma_rate -
                          g.kp1 * (X(kX4) - s.ref.rd) - g.kd1 * (s.xdot(kX4Hat) - s.ref.rdd));
    if (cfg_.inverse.enabled()) {  // the shift's rate: ẋ1r = ẋ1r0·(1 + k) − k·ẋ3
      const Scalar x1r0 = controller().virtual_reference(s.ref, s.ctrl.e1, s.ctrl.e2_hat,
                                                         s.comp.gamma ? X(kGamma) : Scalar(0));
      const Scalar k = controller().inverse_slope(x1r0, X(kX3));
      s.x1r_dot = s.x1r_dot * (Scalar(1) + k) - k * X(kX4);
    }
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
    c.inverse = cfg_.inverse;
    c.gamma_scale = cfg_.gamma_scale;
    c.reference = cast_reference<T>(cfg_.reference);
    return ClosedLoop<T>(c);
  }

 private:
  ClosedLoopConfig<Scalar> cfg_;
  ControlLoop<PaperAdrc<Scalar>> loop_;
  Scalar k2_m2_, b2_m2_, m2_k2_;  // nominal coefficients of ẋ1r, computed once
};

using ClosedLoopd = ClosedLoop<double>;

}  // namespace adrc
