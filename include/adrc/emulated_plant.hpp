// adrc/emulated_plant.hpp — the "true" plant of an experiment emulation: eqs. (1)–(2) with a
// selectable backlash model, integrated by fixed-step RK4 under a held input.
//
// State x = (x1 [m], x2 [m/s], x3 [m], x4 [m/s]), input u [V], true parameters (adrc/plant.hpp).
// With the spring-2 deflection δ [m] (the backlash output),
//   ẋ1 = x2,   ẋ2 = (−k1·x1 − b1·x2 + k2·δ + ka·u + F1)/m1,
//   ẋ3 = x4,   ẋ4 = (−k2·δ − b2·x4 + F2)/m2,                      Δx = x3 − x1,
// which is (1) with δ = Δx + B(Δx) (docs/model.md: (3) needs B = Δx + Sat for (5)–(8)).
// The three models of δ:
//   Smooth    δ = Δx + Sat(Δx, d) of eqs. (3)–(4): the smooth dead zone the controller assumes.
//   DeadZone  δ = Δx − sat(Δx, d/2): the exact, memoryless dead zone (a massless spring end
//             moving freely in the gap), the ε → 0 limit of Smooth.
//   Play      δ = P[Δx](t), the play operator of width d (adrc/play_operator.hpp): eq. (2) with
//             SatH the stop operator of Fig. 4, δ = Δx − SatH(Δx) = Δx − (Δx − P[Δx]). The
//             deflection has memory: it stays constant while Δx moves inside the band of width
//             d around it (the spring end held in place, e.g. by friction, until the far side of
//             the gap takes it along). Fig. 3's "hysteresis and dead zone combination".
// Smooth and DeadZone give equal δ outside the gap; for a motion that sweeps the whole gap
// Play does too, but after a reversal Play keeps the last deflection where DeadZone drops to 0.
//
// Integration: classical RK4 with substep h. For Play, each RK4 stage evaluates the operator
// from the deflection committed at the start of the substep, δ = clamp(δ0, Δx − d/2, Δx + d/2),
// which is exact for a Δx monotone within the substep; the deflection is committed at the end.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "adrc/detail/validation.hpp"
#include "adrc/plant.hpp"
#include "adrc/saturation.hpp"

namespace adrc {

enum class BacklashModel { Smooth, DeadZone, Play };

inline const char* to_string(BacklashModel m) {
  switch (m) {
    case BacklashModel::Smooth: return "smooth";
    case BacklashModel::DeadZone: return "dead_zone";
    case BacklashModel::Play: return "play";
  }
  return "?";
}

template <typename Scalar = double>
class EmulatedPlant {
 public:
  using State = Eigen::Matrix<Scalar, 4, 1>;

  /// @param truth  the parameters that are integrated (validated).
  /// @param model  the backlash model of δ.
  /// @param delta0 initial deflection [m] (Play only); 0 for a plant at rest in the gap centre.
  explicit EmulatedPlant(const PlantParameters<Scalar>& truth = {},
                         BacklashModel model = BacklashModel::Smooth,
                         const ExternalForces<Scalar>& forces = {}, Scalar delta0 = Scalar(0))
      : p_((truth.validate(), truth)), model_(model), smooth_(p_.backlash()), delta_(delta0) {
    detail::require_finite("ExternalForces", "f1", forces.f1, "force on m1 [N]");
    detail::require_finite("ExternalForces", "f2", forces.f2, "force on m2 [N]");
    detail::require_finite("EmulatedPlant", "delta0", delta0, "initial deflection [m]");
    k1_m1_ = p_.k1 / p_.m1;
    b1_m1_ = p_.b1 / p_.m1;
    k2_m1_ = p_.k2 / p_.m1;
    ka_m1_ = p_.ka / p_.m1;
    f1_m1_ = forces.f1 / p_.m1;
    k2_m2_ = p_.k2 / p_.m2;
    b2_m2_ = p_.b2 / p_.m2;
    f2_m2_ = forces.f2 / p_.m2;
    half_d_ = p_.d / Scalar(2);
  }

  const PlantParameters<Scalar>& parameters() const { return p_; }
  BacklashModel model() const { return model_; }
  /// The committed deflection of the play operator [m] (Play only).
  Scalar play_deflection() const { return delta_; }

  /// δ(Δx) [m], for Play from the committed deflection (no commit).
  Scalar deflection(const Scalar& dx) const {
    switch (model_) {
      case BacklashModel::Smooth: return smooth_.dead_zone(dx);
      case BacklashModel::DeadZone: return exact_dead_zone(dx, p_.d);
      case BacklashModel::Play: return std::clamp(delta_, dx - half_d_, dx + half_d_);
    }
    return dx;
  }

  /// ẋ for input u [V], for Play from the committed deflection.
  State derivative(const State& x, const Scalar& u) const {
    const Scalar delta = deflection(x(2) - x(0));
    State xd;
    xd(0) = x(1);
    xd(1) = -k1_m1_ * x(0) - b1_m1_ * x(1) + k2_m1_ * delta + ka_m1_ * u + f1_m1_;
    xd(2) = x(3);
    xd(3) = -k2_m2_ * delta - b2_m2_ * x(3) + f2_m2_;
    return xd;
  }

  /// Advances x by n RK4 substeps of h [s] with u held, committing the play operator.
  void advance(State& x, const Scalar& u, const Scalar& h, int n = 1) {
    for (int i = 0; i < n; ++i) {
      const State k1 = derivative(x, u);
      const State k2 = derivative(x + (h / 2) * k1, u);
      const State k3 = derivative(x + (h / 2) * k2, u);
      const State k4 = derivative(x + h * k3, u);
      x += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
      commit(x);
    }
  }

  /// Feeds the play operator the current Δx (no effect for the memoryless models).
  void commit(const State& x) {
    if (model_ == BacklashModel::Play) delta_ = deflection(x(2) - x(0));
  }

 private:
  PlantParameters<Scalar> p_;
  BacklashModel model_;
  SmoothBacklash<Scalar> smooth_;
  Scalar delta_;
  Scalar k1_m1_, b1_m1_, k2_m1_, ka_m1_, f1_m1_, k2_m2_, b2_m2_, f2_m2_, half_d_;
};

}  // namespace adrc
