// adrc/ladrc_play_inverse.hpp — the LADRC baseline (adrc/ladrc_controller.hpp) with the
// hysteresis-aware backlash inverse of the improved design (adrc/play_inverse_adrc.hpp): issue
// 11's "the LADRC baseline with a backlash inverse" (docs/improved.md, design 14).
//
// Why. LADRC's outer ESO models m2 as ẍ3 = f_o + b0·x1 with b0 = k2/m2 and the measured x1 as
// its input, so the gap's whole effect, b0·(Δx − δ) with δ the deflection spring 2 holds
// (Δx = x3 − x1 [m]), lands in the total disturbance f_o, which the outer law cancels: the same
// estimate-the-gap-and-feed-it-back loop as the paper's Γ̃ (docs/limit_cycle.md). Here the gap
// is modelled instead, as in the improved design:
//   play model   p̂ = P_d[Δx] [m], the deflection the gap holds (eq. (2), adrc/play_operator.hpp);
//                continuous: dp̂/dt = κ·DZ(Δx − p̂), DZ(v) = v − clamp(v, ±h), h = σ·d/2;
//                sampled: the exact operator per sample, p̂_k = clamp(p̂_{k−1}, Δx_k − h, Δx_k + h);
//   ESO input    v = x3 − p̂ [m] instead of x1: with m2·ẍ3 = −k2·δ − b2·ẋ3 and δ ≈ p̂ this is the
//                spring end the linear model expects, so f_o keeps only what the play model
//                misses (parameter errors, the smooth model's tail);
//   inverse      LADRC's law gives x1r0, read as the wanted spring end, i.e. the wanted
//                deflection δ* = x3 − x1r0; m1 is sent to where the play operator produces it,
//                  x1r = x1r0 + h·tanh((x1r0 − x3 + p̂)/w),   w = (w/d)·σ·d   [m],
//                the improved design's inverse (PlayInverseAdrc) on LADRC's x1r0.
// The inner stage is LADRC's, unchanged (its ESO takes the spring's jump at a crossing as part
// of its disturbance). Schedule: the ESO input and the inverse switch on together at
// inverse_on [s] (the run's Γ̃ time, 20 s on the paper's runs: this design's compensation
// stage); before it the controller is CascadedLadrc exactly (tested), and p̂ runs from t = 0.
//
// Parameters: LadrcParameters (its rule, from_rule) and of PlayInverseParameters only the
// inverse's width_ratio (rule 0.1), kappa (rule 1000 1/s) and gap_scale σ (1). The improved
// design's model-based estimation options and gap estimate read its sliding-mode observers,
// which LADRC does not have: setting any of them throws, by name.
//
// State z (7): z0..z5 LADRC's (outer ESO ẑ1 [m], ẑ2 [m/s], ẑ3 [m/s²]; inner ESO ŵ1 [m], ŵ2 [m/s],
// ŵ3 [m/s²]), z6 = p̂ [m]. Sampled form (discretize(ts)): read → p̂_k → correct both ESOs → x1r0,
// inverse, u_k → predict (the outer ESO with v_k = x3,k − p̂_k after inverse_on).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "adrc/controller_concept.hpp"
#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/ladrc_controller.hpp"
#include "adrc/play_inverse_adrc.hpp"
#include "adrc/play_operator.hpp"
#include "adrc/saturation.hpp"

namespace adrc {

template <typename Scalar_ = double>
class PlayInverseLadrc {
 public:
  using Scalar = Scalar_;
  static constexpr int kStates = 7;
  using State = Eigen::Matrix<Scalar, 7, 1>;
  static constexpr int kDeflection = 6;

  static std::vector<std::string> signal_names() {
    std::vector<std::string> n = CascadedLadrc<Scalar>::signal_names();
    n.push_back("deflection_hat [m]");
    return n;
  }

  /// @param inverse_on  the time [s] >= 0 from which the ESO input and the inverse are on
  ///                    (+inf: never, i.e. LADRC with a play model that is not used).
  PlayInverseLadrc(const PlantParameters<Scalar>& nominal, const LadrcParameters<Scalar>& ladrc,
                   const PlayInverseParameters& p = {}, double inverse_on = 0.0)
      : ladrc_(nominal, ladrc), p_((validate_parameters(p), p)), inverse_on_(checked_time(inverse_on)),
        half_gap_(Scalar(p.gap_scale) * nominal.d / Scalar(2)),
        width_(Scalar(p.width(detail::value_of(nominal.d)))) {}

  const CascadedLadrc<Scalar>& ladrc() const { return ladrc_; }
  const PlayInverseParameters& parameters() const { return p_; }
  double inverse_on() const { return inverse_on_; }

  ControllerEval<Scalar, 7> evaluate(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                     const ReferenceSample<Scalar>& ref) const {
    const Scalar p = z(kDeflection);
    const bool on = is_on(t);
    const ControllerEval<Scalar, 6> e = ladrc_.evaluate_shaped(z.template head<6>(), y, ref, outer_input(on, y, p),
                                                               [&](const Scalar& x1r0) { return shape(on, x1r0, y, p); });
    ControllerEval<Scalar, 7> out;
    out.u = e.u;
    out.zdot.template head<6>() = e.zdot;
    out.zdot(kDeflection) = Scalar(p_.kappa) * exact_dead_zone(Scalar(y.y2 - y.y1 - p), Scalar(Scalar(2) * half_gap_));
    return out;
  }

  /// x1r [m] (after the inverse) and the recorded signals (signal_names() order) at (z, y, ref).
  RecordedSignals<7> signals(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                             const ReferenceSample<Scalar>& ref) const {
    return record(t, z, y, ref, z(kDeflection));
  }

  /// The ESO's input [m]: x3 − p̂ once the design is on, the measured x1 before.
  Scalar outer_input(bool on, const Measurement<Scalar>& y, const Scalar& p) const {
    return on ? Scalar(y.y2 - p) : y.y1;
  }
  /// x1r [m] from LADRC's x1r0 [m]: the inverse once on, x1r0 before (header comment).
  Scalar shape(bool on, const Scalar& x1r0, const Measurement<Scalar>& y, const Scalar& p) const {
    if (!on) return x1r0;
    using std::tanh;
    return x1r0 + half_gap_ * tanh((x1r0 - y.y2 + p) / width_);
  }
  /// The exact play operator of width 2h on Δx = y2 − y1, from the held value p [m].
  Scalar play_update(const Scalar& p, const Measurement<Scalar>& y) const {
    return play_step(p, Scalar(y.y2 - y.y1), half_gap_);
  }
  bool is_on(const Scalar& t) const { return detail::value_of(t) >= inverse_on_; }

  std::vector<double> events(double t0, double t1) const {
    if (inverse_on_ > t0 && inverse_on_ < t1) return {inverse_on_};
    return {};
  }
  double position_tolerance() const { return ladrc_.position_tolerance(); }
  Eigen::Matrix<double, 7, 1> absolute_tolerance() const {
    Eigen::Matrix<double, 7, 1> a;
    a << ladrc_.absolute_tolerance(), ladrc_.position_tolerance();
    return a;
  }
  void require_continuous(const char*) const {}  // tanh and the relaxed play model: continuous in z

  template <typename T>
  PlayInverseLadrc<T> cast() const {
    return PlayInverseLadrc<T>(ladrc_.nominal().template cast<T>(), ladrc_.parameters().template cast<T>(), p_,
                               inverse_on_);
  }

  /// The sampled form at sample time ts [s] > 0 (header comment).
  class Discrete {
   public:
    Discrete(const PlayInverseLadrc& c, Scalar ts) : c_(c), ladrc_(c.ladrc_.discretize(ts)) {}
    SampledEval<Scalar, 7> step(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                const ReferenceSample<Scalar>& ref) const {
      const Scalar p = c_.play_update(z(kDeflection), y);
      const bool on = c_.is_on(t);
      const SampledEval<Scalar, 6> e = ladrc_.step_shaped(z.template head<6>(), y, ref, c_.outer_input(on, y, p),
                                                          [&](const Scalar& x1r0) { return c_.shape(on, x1r0, y, p); });
      SampledEval<Scalar, 7> s;
      s.u = e.u;
      s.next.template head<6>() = e.next;
      s.next(kDeflection) = p;
      return s;
    }
    /// The signals at t_k from z_k (the stored predictions) and p̂ after this sample's update.
    RecordedSignals<7> signals(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                               const ReferenceSample<Scalar>& ref) const {
      return c_.record(t, z, y, ref, c_.play_update(z(kDeflection), y));
    }

   private:
    PlayInverseLadrc c_;
    typename CascadedLadrc<Scalar>::Discrete ladrc_;
  };
  Discrete discretize(Scalar ts) const { return Discrete(*this, ts); }

  /// Throws adrc::invalid_argument unless p is valid and every option it does not read is at its
  /// default (header comment), naming the first that is not.
  static void validate_parameters(const PlayInverseParameters& p) {
    p.validate();
    const PlayInverseParameters d{};
    auto refuse = [](const char* key, double v, const char* what) {
      detail::fail("PlayInverseLadrc", key, v, what,
                   "at its default: it reads the sliding-mode observers of play_inverse, which LADRC does not have");
    };
    if (p.spring_model) refuse("spring_model", 1.0, "play model's spring force in observer (27) [bool]");
    if (p.gamma_residual) refuse("gamma_residual", 1.0, "Gamma residual in observer (28) [bool]");
    if (p.residual_at_rest) refuse("residual_at_rest", 1.0, "residual only at rest [bool]");
    if (p.residual_filter_ratio != d.residual_filter_ratio)
      refuse("residual_filter_ratio", p.residual_filter_ratio, "residual filter ratio [-]");
    if (p.gap_rate != d.gap_rate) refuse("gap_rate", p.gap_rate, "gap-estimate adaptation rate [1/s]");
    if (p.gap_bound != d.gap_bound) refuse("gap_bound", p.gap_bound, "gap-estimate bound [-]");
    if (p.gap_until != d.gap_until) refuse("gap_until", p.gap_until, "gap-estimate freeze time [s]");
    if (p.outer_gap_ref != d.outer_gap_ref)
      refuse("outer_gap_ref", p.outer_gap_ref, "gap at which the cascade's kp1, kd1 are given [m]");
    if (p.deflection_limit != d.deflection_limit)
      refuse("deflection_limit", p.deflection_limit, "bound on the cascade's deflection demand [m]");
    if (p.crossing_accel != d.crossing_accel)
      refuse("crossing_accel", p.crossing_accel, "acceleration of the cascade's slew-limited crossing [m/s^2]");
    if (p.crossing_time != d.crossing_time)
      refuse("crossing_time", p.crossing_time, "time constant of the cascade's slew-limited crossing [s]");
  }

 private:
  static double checked_time(double t) {
    if (!(t >= 0.0))  // NaN fails too; +inf (never) is allowed
      detail::fail("PlayInverseLadrc", "inverse_on", t, "switch-on time of the inverse [s]", ">= 0");
    return t;
  }
  RecordedSignals<7> record(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                            const ReferenceSample<Scalar>& ref, const Scalar& p) const {
    RecordedSignals<7> r;
    r.x1r = detail::value_of(shape(is_on(t), ladrc_.virtual_reference(z.template head<3>(), ref), y, p));
    for (int i = 0; i < 6; ++i) r.values[static_cast<std::size_t>(i)] = detail::value_of(z(i));
    r.values[6] = detail::value_of(p);
    return r;
  }

  CascadedLadrc<Scalar> ladrc_;
  PlayInverseParameters p_;
  double inverse_on_;
  Scalar half_gap_;  // h = σ·d/2 [m]
  Scalar width_;     // w = (w/d)·σ·d [m]
};

}  // namespace adrc
