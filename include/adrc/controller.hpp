// adrc/controller.hpp — the cascaded ADRC output-feedback controller, eqs. (35)–(36).
//
// Outer stage (underactuated subsystem (15)): m1's position is the virtual input,
//   x1r = m2/k2·( k2/m2·r + b2/m2·ṙ + r̈ − Γ̃ − kp1·e1 − kd1·ẽ2 )                         (35)
//   e1 = x3 − r [m] (measured), ẽ2 = x̃4 − ṙ [m/s] (x̃4 from observer (28)).
// Inner stage (actuated subsystem (20)): u makes x1 track x1r,
//   u = m1/ka·( −k2/m1·x3 + (k1+k2)/m1·x1r − Ψ̃ − kp2·e3 − kd2·ẽ4 )                       (36)
//   e3 = x1 − x1r [m] (measured), ẽ4 [m/s] from observer (27). u in [V].
// Commanded-voltage limit (ours, not the paper's; off by default): with gains.u_limit > 0,
//   u ← clamp(u, −u_limit, u_limit)                                                       [V]
// and every user of ControllerOutput::u sees the clamped value, so observer (27)'s drift is fed
// the voltage actually commanded (adrc/paper_adrc.hpp) — the ESO anti-windup that
// adrc/ladrc_controller.hpp uses. It is how one asks the cascade to stay under a voltage (the
// 3 V of docs/improved.md) instead of leaving it to the amplifier's clip.
// Γ̃, Ψ̃ [m/s²] are the filtered injections of (28), (27) (eqs. (32)–(34)); each enters only
// when its compensation switch is on (the paper: Γ̃ from t = 20 s, Ψ̃ from t = 40 s), and a play
// model may leave Γ̃ out of an evaluation (PlayModelInput::omit_gamma; never by default).
// Modelled part of Ψ (ours, adrc/play_inverse_adrc.hpp; 0 by default): with a play model of the
// gap, (36) uses Ψ̃ + ψm in place of Ψ̃, ψm = PlayModelInput::spring_correction [m/s²], under the
// same switch.
// Slew-limited crossing (ours, adrc/play_inverse_adrc.hpp's crossing_accel; off by default):
// with PlayModelInput::shift_limited, x1r = x1r0 + s̄ with s̄ the controller's limited state in
// place of the inverse's shift; ControllerOutput::shift reports the shift as computed, s̄'s target.
// Hold at rest (ours, adrc/play_inverse_adrc.hpp's rest_hold; off by default): while the inverse is
// on, x1r0 ← (x3 − p̂) + g·(x1r0 − (x3 − p̂)) with g = PlayModelInput::demand_gate in [0, 1], after
// the deflection bound and before the inverse; g = 0 gives the inverse a zero argument.
// Rest-point outer law (ours, adrc/play_inverse_adrc.hpp's rest_point; off by default): while the
// inverse is on and PlayModelInput::rest_point is set, (35) uses kp1 = (b2·kd1 − k2)/m2, which
// may be negative (the outer loop then softens spring 2), in place of gains.kp1.
// Side hysteresis (ours, adrc/play_inverse_adrc.hpp's side_hysteresis; off by default): the
// inverse's argument gains PlayModelInput::shift_feedback [m].
// All model coefficients are the nominal plant parameters.
//
// With exact Γ, Ψ, x4 and e4 these laws give the error dynamics
//   ë1 = −(k2/m2 + kp1)·e1 − (b2/m2 + kd1)·ė1 + k2/m2·e3                   (18), (25)
//   ë3 = −((k1+k2)/m1 + kp2)·e3 − (b1/m1 + kd2)·ė3                          (23)
// (see adrc/ideal_controller.hpp). Defaults: kp1 = 158.8 [1/s²], kd1 = 3.76 [1/s] read from
// (39); kp2, kd2 are not in the paper; our choice and its stability analysis are in
// docs/model.md, "Choice of kp2 and kd2".
#pragma once

#include <cmath>

#include "adrc/backlash_inverse.hpp"
#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"

namespace adrc {

template <typename Scalar = double>
struct ControllerGains {
  Scalar kp1 = Scalar(158.8);  ///< outer proportional gain [1/s²], >= 0 (eq. (39))
  Scalar kd1 = Scalar(3.76);   ///< outer derivative gain [1/s], >= 0 (eq. (39))
  Scalar kp2 = Scalar(7533.0);  ///< inner proportional gain [1/s²], >= 0 (ours: ωn2 = 5·ωn1, ζ2 = 1)
  Scalar kd2 = Scalar(174.7);   ///< inner derivative gain [1/s], >= 0 (ours: ωn2 = 5·ωn1, ζ2 = 1)
  double u_limit = 0.0;  ///< commanded-voltage limit of (36) [V], >= 0 (header comment); 0 = none (the paper)

  void validate() const {
    constexpr const char* w = "ControllerGains";
    detail::require_nonnegative(w, "kp1", kp1, "gain kp1 [1/s^2]");
    detail::require_nonnegative(w, "kd1", kd1, "gain kd1 [1/s]");
    detail::require_nonnegative(w, "kp2", kp2, "gain kp2 [1/s^2]");
    detail::require_nonnegative(w, "kd2", kd2, "gain kd2 [1/s]");
    detail::require_nonnegative(w, "u_limit", u_limit, "commanded-voltage limit of (36) [V]");
  }

  template <typename T>
  ControllerGains<T> cast() const {
    auto v = [](const Scalar& x) { return T(detail::value_of(x)); };
    return {v(kp1), v(kd1), v(kp2), v(kd2), u_limit};
  }
};

/// Which estimated disturbance is fed forward.
struct Compensation {
  bool gamma = false;  ///< add Γ̃ in x1r (35)
  bool psi = false;    ///< add Ψ̃ in u (36)
  bool inverse = true; ///< apply the backlash inverse, when the controller has one
};

/// What the play model of a hysteresis-aware inverse (adrc/play_inverse_adrc.hpp) adds to one
/// evaluation of the cascade; the defaults leave the cascade as it is.
template <typename Scalar = double>
struct PlayModelInput {
  /// Held spring-2 deflection estimate p̂ [m]; 0 = the memoryless dead-zone inverse of
  /// adrc/backlash_inverse.hpp.
  Scalar deflection_hat = Scalar(0);
  /// d̂/d of an inverse with an online gap estimate [–]; 1 = the nominal gap.
  Scalar gap_scale = Scalar(1);
  /// Bound L on the outer loop's deflection demand |x1r0 − x3| before the inverse [m]; 0 = none
  /// (adrc/play_inverse_adrc.hpp, deflection_limit).
  double deflection_limit = 0.0;
  /// ψm [m/s²]: the modelled part of Ψ, the spring-2 force the linear model of (36) and (27)
  /// misses, −k2/m1·(Δx − p̂) (adrc/play_inverse_adrc.hpp); 0 = none (the paper).
  Scalar spring_correction = Scalar(0);
  /// Γm [m/s²]: the modelled part of Γ, k2/m2·(Δx − p̂), which observer (28)'s drift takes in so
  /// that Γ̃ estimates the rest (adrc/play_inverse_adrc.hpp); 0 = none (the paper). Not fed
  /// forward: the inverse realizes the modelled deflection.
  Scalar gap_correction = Scalar(0);
  /// Leave Γ̃ out of (35) in this evaluation although its switch is on (a Γ̃ residual scheduled
  /// by the reference's motion, adrc/play_inverse_adrc.hpp); false = the switch alone decides.
  bool omit_gamma = false;
  /// Slew-limited crossing (adrc/play_inverse_adrc.hpp, crossing_accel): the inverse's shift
  /// across the gap is replaced by the controller's limited state `shift_state` [m]; false = the
  /// shift as computed.
  bool shift_limited = false;
  Scalar shift_state = Scalar(0);
  /// Gate g in [0, 1] on the outer demand beyond the held deflection while the inverse is on
  /// (adrc/play_inverse_adrc.hpp, rest_hold): x1r0 ← (x3 − p̂) + g·(x1r0 − (x3 − p̂)), so that
  /// g = 0 sends m1 to the middle of the play model's gap; 1 = the demand as computed.
  Scalar demand_gate = Scalar(1);
  /// The rest-point outer law (adrc/play_inverse_adrc.hpp, rest_point): while the inverse is on,
  /// (35) uses kp1 = (b2·kd1 − k2)/m2 in place of gains.kp1; false = gains.kp1.
  bool rest_point = false;
  /// Added to the inverse's argument [m] (adrc/play_inverse_adrc.hpp, side_hysteresis): the
  /// shift's own positive feedback θ·s̄/ĥ, which holds its side; 0 = none.
  Scalar shift_feedback = Scalar(0);
};

/// What the controller reads in one evaluation.
template <typename Scalar = double>
struct ControllerInput {
  ReferenceSample<Scalar> ref{};  ///< r, ṙ, r̈
  Scalar y1 = Scalar(0);          ///< measured x1 [m]
  Scalar y2 = Scalar(0);          ///< measured x3 [m]
  Scalar x4_hat = Scalar(0);      ///< x̃4 from (28) [m/s]
  Scalar e4_hat = Scalar(0);      ///< ẽ4 from (27) [m/s]
  Scalar gamma_hat = Scalar(0);   ///< Γ̃ [m/s²]
  Scalar psi_hat = Scalar(0);     ///< Ψ̃ [m/s²]
  PlayModelInput<Scalar> play{};  ///< the play model's part (defaults: none)
};

template <typename Scalar = double>
struct ControllerOutput {
  Scalar x1r;     ///< virtual reference (35) [m]
  Scalar e1;      ///< x3 − r [m]
  Scalar e2_hat;  ///< x̃4 − ṙ [m/s]
  Scalar e3;      ///< x1 − x1r [m]
  Scalar u;       ///< control (36) [V]
  /// The backlash inverse's shift of x1r [m] as computed (0 when off); with
  /// PlayModelInput::shift_limited, x1r carries the limited state instead and this is its target.
  Scalar shift = Scalar(0);
};

template <typename Scalar = double>
class CascadedController {
 public:
  explicit CascadedController(const PlantParameters<Scalar>& nominal = {},
                              const ControllerGains<Scalar>& gains = {}, const BacklashInverse& inverse = {})
      : p_(nominal), g_(gains), inverse_(inverse) {
    p_.validate();
    g_.validate();
    inverse_.validate();
    // Coefficients of (35)–(36), computed once (no divisions per call).
    m2_k2_ = p_.m2 / p_.k2;
    k2_m2_ = p_.k2 / p_.m2;
    b2_m2_ = p_.b2 / p_.m2;
    m1_ka_ = p_.m1 / p_.ka;
    k2_m1_ = p_.k2 / p_.m1;
    k12_m1_ = (p_.k1 + p_.k2) / p_.m1;
  }

  const ControllerGains<Scalar>& gains() const { return g_; }
  const PlantParameters<Scalar>& nominal() const { return p_; }

  /// Eq. (35), with the outer gain kp1 [1/s²] (gains.kp1 by default).
  Scalar virtual_reference(const ReferenceSample<Scalar>& ref, const Scalar& e1,
                           const Scalar& e2_hat, const Scalar& gamma_hat) const {
    return virtual_reference(ref, e1, e2_hat, gamma_hat, g_.kp1);
  }
  Scalar virtual_reference(const ReferenceSample<Scalar>& ref, const Scalar& e1, const Scalar& e2_hat,
                           const Scalar& gamma_hat, const Scalar& kp1) const {
    return m2_k2_ * (k2_m2_ * ref.r + b2_m2_ * ref.rd + ref.rdd - gamma_hat - kp1 * e1 - g_.kd1 * e2_hat);
  }
  /// The rest-point law's kp1 = (b2·kd1 − k2)/m2 [1/s²] (nominal b2, k2, m2): with it the
  /// feedback part of (35)'s deflection demand x3 − x1r0 is b2/k2·kd1·(e1 + m2/b2·ẽ2), and the
  /// ideal error dynamics (18) are (s + kd1)(s + b2/m2) (adrc/play_inverse_adrc.hpp, rest_point).
  Scalar rest_point_kp1() const { return b2_m2_ * g_.kd1 - k2_m2_; }

  /// Eq. (36).
  Scalar control(const Scalar& y2, const Scalar& x1r, const Scalar& e3, const Scalar& e4_hat,
                 const Scalar& psi_hat) const {
    return m1_ka_ * (-k2_m1_ * y2 + k12_m1_ * x1r - psi_hat - g_.kp2 * e3 - g_.kd2 * e4_hat);
  }

  /// Both stages for one set of measurements and estimates.
  ControllerOutput<Scalar> compute(const ControllerInput<Scalar>& in, Compensation comp) const {
    ControllerOutput<Scalar> out;
    out.e1 = in.y2 - in.ref.r;
    out.e2_hat = in.x4_hat - in.ref.rd;
    const bool rest_point = in.play.rest_point && comp.inverse && inverse_.enabled();
    out.x1r = virtual_reference(in.ref, out.e1, out.e2_hat, comp.gamma && !in.play.omit_gamma ? in.gamma_hat : Scalar(0),
                                rest_point ? rest_point_kp1() : g_.kp1);
    if (in.play.deflection_limit > 0.0) {  // a nested saturation of the outer loop's demand
      const Scalar lim = static_cast<Scalar>(in.play.deflection_limit);
      if (out.x1r > in.y2 + lim) out.x1r = in.y2 + lim;
      if (out.x1r < in.y2 - lim) out.x1r = in.y2 - lim;
    }
    if (inverse_.enabled() && comp.inverse) {
      using std::tanh;
      if (in.play.demand_gate != Scalar(1)) {  // a hold at rest (rest_hold): the demand about x3 − p̂
        const Scalar centre = in.y2 - in.play.deflection_hat;
        out.x1r = centre + in.play.demand_gate * (out.x1r - centre);
      }
      out.shift = p_.d * in.play.gap_scale / Scalar(2) *
                  tanh((out.x1r - in.y2 + in.play.deflection_hat + in.play.shift_feedback) / Scalar(inverse_.width));
    }
    out.x1r += in.play.shift_limited ? in.play.shift_state : out.shift;
    out.e3 = in.y1 - out.x1r;
    const Scalar psi = comp.psi ? Scalar(in.psi_hat + in.play.spring_correction) : Scalar(0);
    out.u = detail::clamp_limit(control(in.y2, out.x1r, out.e3, in.e4_hat, psi), g_.u_limit);
    return out;
  }

  const BacklashInverse& inverse() const { return inverse_; }

  /// k = ∂(shift)/∂(x1r0 − x3) of the backlash inverse at the unshifted x1r0 [–] (0 when off):
  /// d/dt of the shifted x1r is ẋ1r0·(1 + k) − k·ẋ3.
  Scalar inverse_slope(const Scalar& x1r0, const Scalar& y2) const {
    if (!inverse_.enabled()) return Scalar(0);
    using std::tanh;
    const Scalar th = tanh((x1r0 - y2) / Scalar(inverse_.width));
    return p_.d / (Scalar(2) * Scalar(inverse_.width)) * (Scalar(1) - th * th);
  }

  template <typename T>
  CascadedController<T> cast() const {
    return CascadedController<T>(p_.template cast<T>(), g_.template cast<T>(), inverse_);
  }

 private:
  PlantParameters<Scalar> p_;
  ControllerGains<Scalar> g_;
  BacklashInverse inverse_;
  Scalar m2_k2_, k2_m2_, b2_m2_, m1_ka_, k2_m1_, k12_m1_;
};

using CascadedControllerd = CascadedController<double>;

}  // namespace adrc
