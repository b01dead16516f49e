// adrc/sampled_controller.hpp — the ADRC controller, both observers and both filters in
// discrete time at a sample time Ts, as run on the paper's dSPACE 1103 (§5.2).
//
// Discrete state z_k (8): observer (27) (ẽ3, ẽ4), observer (28) (x̃3, x̃4), the Ψ̃ filter
// (Ψ̃, dΨ̃/dt) and the Γ̃ filter (Γ̃, dΓ̃/dt), units as in adrc/closed_loop.hpp.
// One call of step(t_k, y1_k, y2_k) does, in this order:
//   1. read the sensors y1 = x1, y2 = x3 [m] (the arguments);
//   2. compute x1r by (35) and u_k by (36) from z_k — so u_k depends only on measurements up to
//      t_k and on estimates computed before t_k (no algebraic loop);
//   3. update the observers and filters to z_{k+1} using y_k, x1r_k and u_k.
// Discretizations (SampledDiscretization):
//   Euler      z_{k+1} = z_k + Ts·ż(z_k) for observers and filters: the paper's solver.
//   ZohFilters observers by explicit Euler; the filters (34) by their exact ZOH discretization
//              (adrc/butterworth.hpp), exact for the injection c·φ(e_k) held over the sample.
//   Implicit   the observers by the implicit (backward-Euler) scheme with the set-valued sign,
//              in closed form (SlidingModeObserver::implicit_step: a projection onto [−1, 1],
//              no iteration); the filters (34) by ZOH, fed with the multiplier c·s_k — the
//              equivalent value itself, so Γ̃ and Ψ̃ do not chatter at the sample rate. The
//              linear terms are implicit too (backward Euler), which keeps the inclusion scalar
//              and is A-stable for any Ts: exact ZOH of the linear part would need the matrix
//              exponential inside the inclusion, and the linear observer poles (≈ l1 = 50 1/s)
//              are slow next to 1/Ts even at 4.42 ms (l1·Ts ≤ 0.23). Super-twisting gains
//              λ > 0 are implicit too (their |σ|^{1/2} term in the same scalar inclusion, still
//              closed form). Needs the exact sign: the constructor throws otherwise. Acary &
//              Brogliato 2010, Acary, Brogliato & Orlov 2012 (docs/sample_rate.md).
// Euler and ZohFilters keep the observers explicit: their injection is discontinuous in the
// state, so no exact discretization of their linear part survives the switching term. (A Tustin filter,
// adrc/butterworth.hpp, has a direct feedthrough and no (Γ̃, dΓ̃/dt) state; it is not offered
// here because ẋ1r needs dΓ̃/dt.)
// The switching function is typically the exact sign here (Switching::Sign).
#pragma once

#include <Eigen/Core>

#include "adrc/butterworth.hpp"
#include "adrc/closed_loop.hpp"
#include "adrc/controller.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/paper_adrc.hpp"
#include "adrc/sliding_mode_observer.hpp"

namespace adrc {

enum class SampledDiscretization { Euler, ZohFilters, Implicit };

inline const char* to_string(SampledDiscretization m) {
  switch (m) {
    case SampledDiscretization::Euler: return "euler";
    case SampledDiscretization::ZohFilters: return "zoh_filters";
    case SampledDiscretization::Implicit: return "implicit";
  }
  return "?";
}

template <typename Scalar = double>
struct SampledStep {
  ControllerOutput<Scalar> ctrl;  ///< x1r, e1, ẽ2, e3, u at t_k
  Scalar psi_injection;           ///< c3·φ(e3 − ẽ3) at t_k [m/s²]
  Scalar gamma_injection;         ///< c6·φ(x3 − x̃3) at t_k [m/s²]
  /// dz/dt of the continuous-time observers and filters at (t_k, z_k, y_k, u_k): what explicit
  /// Euler multiplies by Ts (used to reconstruct ẋ1r and the true Ψ in recordings). Implicit:
  /// the observers' rate the step applied, (z_{k+1} − z_k)/Ts, and the filters' dz/dt with the
  /// multiplier c·s_k as input.
  Eigen::Matrix<Scalar, 8, 1> zdot;
};

/// Throws adrc::invalid_argument, naming the key, unless `method` can discretize observers with
/// switching function `phi`: Implicit needs the exact sign. (Every method takes super-twisting
/// gains λ ≥ 0.)
template <typename Scalar>
void require_discretizable(const char* who, SampledDiscretization method, const SwitchingFunction<Scalar>& phi) {
  if (method != SampledDiscretization::Implicit) return;
  if (phi.kind != Switching::Sign)  // named, not as a number (detail::fail prints a double)
    throw adrc::invalid_argument(std::string(who) + ".phi.kind = " + to_string(phi.kind) +
                                 ": the switching function with discretization implicit must be the exact sign: the "
                                 "implicit scheme discretizes the set-valued Sgn itself (solver.switching = sign)");
}

/// One sample of the paper's controller (steps 2 and 3 of the header comment): the signals at
/// t_k from z_k, and z advanced to z_{k+1} by `method`. `zoh` is the filters' ZOH form at the
/// same ts. `play` is what the play model of adrc/play_inverse_adrc.hpp adds (PlayModelInput of
/// adrc/controller.hpp; that controller shares these observers and filters); none by default.
/// `zoh_gamma`: the Γ̃ filter's ZOH form when its cut-off differs (PaperAdrc::gamma_filter_ratio);
/// nullptr = `zoh`.
template <typename Scalar>
SampledStep<Scalar> sampled_update(const PaperAdrc<Scalar>& adrc, const DiscreteButterworthLowPass2<Scalar>& zoh,
                                   SampledDiscretization method, const Scalar& ts, const Scalar& t,
                                   Eigen::Matrix<Scalar, 8, 1>& z, const Measurement<Scalar>& y,
                                   const ReferenceSample<Scalar>& ref, const PlayModelInput<Scalar>& play = {},
                                   const DiscreteButterworthLowPass2<Scalar>* zoh_gamma = nullptr) {
  const DiscreteButterworthLowPass2<Scalar>& zg = zoh_gamma ? *zoh_gamma : zoh;
  using A = PaperAdrc<Scalar>;
  SampledStep<Scalar> s;
  const auto& filter = adrc.filter();
  if (method == SampledDiscretization::Implicit) {
    // The laws of the continuous controller, then the observers' implicit step.
    const PaperAdrcLaw<Scalar> l = adrc.law(t, z, y, ref, play);
    s.ctrl = l.ctrl;
    const typename SlidingModeObserver<Scalar>::State se(z(A::kE3Hat), z(A::kE4Hat));
    const typename SlidingModeObserver<Scalar>::State sx(z(A::kX3Hat), z(A::kX4Hat));
    const auto ie = adrc.error_observer().implicit_step(se, l.ctrl.e3, l.drift_e, ts);
    const auto ix = adrc.position_observer().implicit_step(sx, y.y2, l.drift_x, ts);
    s.psi_injection = ie.injection;
    s.gamma_injection = Scalar(adrc.gamma_scale()) * ix.injection;  // α·Γ̃ (adrc/paper_adrc.hpp)
    s.zdot.template segment<2>(A::kE3Hat) = (ie.next - se) / ts;
    s.zdot.template segment<2>(A::kX3Hat) = (ix.next - sx) / ts;
    s.zdot.template segment<2>(A::kPsi) = filter.derivative(z.template segment<2>(A::kPsi), s.psi_injection);
    s.zdot.template segment<2>(A::kGamma) =
        adrc.gamma_filter().derivative(z.template segment<2>(A::kGamma), s.gamma_injection);
    z.template segment<2>(A::kE3Hat) = ie.next;
    z.template segment<2>(A::kX3Hat) = ix.next;
    z.template segment<2>(A::kPsi) = zoh.next(z.template segment<2>(A::kPsi), s.psi_injection);
    z.template segment<2>(A::kGamma) = zg.next(z.template segment<2>(A::kGamma), s.gamma_injection);
    return s;
  }
  // Explicit observers: the continuous controller's rates at z_k, times Ts (or ZOH filters).
  const PaperAdrcEval<Scalar> e = adrc.evaluate_all(t, z, y, ref, play);
  s.ctrl = e.ctrl;
  s.psi_injection = e.psi_injection;
  s.gamma_injection = e.gamma_injection;
  s.zdot = e.zdot;
  if (method == SampledDiscretization::Euler) {
    z += ts * s.zdot;
  } else {
    z.template head<4>() += ts * s.zdot.template head<4>();
    z.template segment<2>(A::kPsi) = zoh.next(z.template segment<2>(A::kPsi), s.psi_injection);
    z.template segment<2>(A::kGamma) = zg.next(z.template segment<2>(A::kGamma), s.gamma_injection);
  }
  return s;
}

template <typename Scalar = double>
class SampledController {
 public:
  static constexpr int kStates = 8;
  using State = Eigen::Matrix<Scalar, 8, 1>;
  enum Index : int { kE3Hat = 0, kE4Hat, kX3Hat, kX4Hat, kPsi, kPsiDot, kGamma, kGammaDot };

  /// Uses cfg's nominal plant, gains, observer gains, filter, switching function, schedule and
  /// reference (the true plant in cfg is not used). @param ts sample time [s], > 0.
  SampledController(const ClosedLoopConfig<Scalar>& cfg, Scalar ts,
                    SampledDiscretization method = SampledDiscretization::Euler)
      : cfg_((cfg.schedule.validate(), cfg)),
        ts_(ts),
        method_(method),
        adrc_(cfg.nominal, cfg.gains, cfg.observer, cfg.filter, cfg.phi, cfg.schedule, cfg.inverse, cfg.gamma_scale),
        zoh_(cfg.filter,
             (detail::require_positive("SampledController", "ts", ts, "sample time [s]"), ts)) {
    require_discretizable("SampledController", method, cfg.phi);
  }

  const State& state() const { return z_; }
  void reset(const State& z = State::Zero()) { z_ = z; }
  Scalar ts() const { return ts_; }
  SampledDiscretization discretization() const { return method_; }
  const CascadedController<Scalar>& cascade() const { return adrc_.cascade(); }
  /// The continuous-time controller whose laws and observers this one samples.
  const PaperAdrc<Scalar>& continuous() const { return adrc_; }
  const ClosedLoopConfig<Scalar>& config() const { return cfg_; }

  /// One sample: returns u_k and the signals at t_k, and advances the internal state.
  SampledStep<Scalar> step(const Scalar& t, const Scalar& y1, const Scalar& y2) {
    const ReferenceSample<Scalar> ref =
        std::visit([&](const auto& r) { return r(t); }, cfg_.reference);
    return step(t, y1, y2, ref);
  }

  /// As above with the reference sample given (r, ṙ, r̈ at t_k).
  SampledStep<Scalar> step(const Scalar& t, const Scalar& y1, const Scalar& y2,
                           const ReferenceSample<Scalar>& ref) {
    return sampled_update(adrc_, zoh_, method_, ts_, t, z_, Measurement<Scalar>{y1, y2}, ref);
  }

 private:
  ClosedLoopConfig<Scalar> cfg_;
  Scalar ts_;
  SampledDiscretization method_;
  PaperAdrc<Scalar> adrc_;
  DiscreteButterworthLowPass2<Scalar> zoh_;
  State z_ = State::Zero();
};

}  // namespace adrc
