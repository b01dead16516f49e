// adrc/plant.hpp — the 2DOF mass-spring-damper plant with backlash, eqs. (5)–(10) and (37).
//
// State x = (x1, x2, x3, x4): x1 [m], x2 [m/s] position and velocity of the actuated mass m1;
// x3 [m], x4 [m/s] position and velocity of the unactuated mass m2. Input u [V].
// Outputs (9)–(10): y1 = x1, y2 = x3 [m]. Optional external forces F1, F2 [N] on m1, m2.
//
//   ẋ1 = x2                                                                              (5)
//   ẋ2 = −(k1+k2)/m1·x1 − b1/m1·x2 + k2/m1·x3 + k2/m1·Sat(Δx,d) + ka/m1·u + γ1 (+F1/m1)   (6)
//   ẋ3 = x4                                                                              (7)
//   ẋ4 =  k2/m2·x1 − k2/m2·x3 − b2/m2·x4 − k2/m2·Sat(Δx,d) + γ2 (+F2/m2)                 (8)
// with Δx = x3 − x1 and Sat of eq. (4) (adrc/saturation.hpp). Equivalently, with the smooth dead
// zone DZ(Δx) = Δx + Sat(Δx): ẋ2 = (−k1·x1 − b1·x2 + k2·DZ + ka·u)/m1,
// ẋ4 = (−k2·DZ − b2·x4)/m2. At the nominal values this is eq. (37)
// (406.98, 3.53, 158.8, 2.43, 3.76).
//
// γ1, γ2 are not inputs: the plant carries a nominal parameter set (what the controller and the
// observers believe) and a true parameter set (what is integrated). γ1, γ2 are the difference
// of eqs. (6), (8) evaluated with the true and with the nominal parameters.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/saturation.hpp"

namespace adrc {

/// Physical parameters of the ECP model 210 with backlash; defaults are the paper's nominal
/// values (§5). All in SI units.
template <typename Scalar = double>
struct PlantParameters {
  Scalar m1 = Scalar(0.49);    ///< mass 1 [kg], > 0
  Scalar m2 = Scalar(0.49);    ///< mass 2 [kg], > 0
  Scalar k1 = Scalar(121.61);  ///< spring 1 [N/m], > 0
  Scalar k2 = Scalar(77.81);   ///< spring 2 [N/m], > 0
  Scalar b1 = Scalar(1.73);    ///< damper 1 [kg/s], > 0
  Scalar b2 = Scalar(1.84);    ///< damper 2 [kg/s], > 0
  Scalar ka = Scalar(1.19);    ///< amplifier/motor constant k_a (= §5's k_m) [N/V], > 0
  Scalar d = Scalar(0.001);    ///< backlash length [m], > 0
  Scalar rho = Scalar(0);      ///< smoothness of eq. (4) [1/m], >= 0; 0 selects 10/d

  void validate() const {
    constexpr const char* w = "PlantParameters";
    detail::require_positive(w, "m1", m1, "mass m1 [kg]");
    detail::require_positive(w, "m2", m2, "mass m2 [kg]");
    detail::require_positive(w, "k1", k1, "spring constant k1 [N/m]");
    detail::require_positive(w, "k2", k2, "spring constant k2 [N/m]");
    detail::require_positive(w, "b1", b1, "damping b1 [kg/s]");
    detail::require_positive(w, "b2", b2, "damping b2 [kg/s]");
    detail::require_positive(w, "ka", ka, "amplifier constant ka [N/V]");
    detail::require_positive(w, "d", d, "backlash length [m]");
    detail::require_nonnegative(w, "rho", rho, "smoothness rho [1/m]");
  }

  SmoothBacklash<Scalar> backlash() const { return SmoothBacklash<Scalar>(d, rho); }

  template <typename T>
  PlantParameters<T> cast() const {
    auto c = [](const Scalar& v) { return T(detail::value_of(v)); };
    return PlantParameters<T>{c(m1), c(m2), c(k1), c(k2), c(b1), c(b2), c(ka), c(d), c(rho)};
  }
};

/// Constant external forces on the two masses [N]; zero by default.
template <typename Scalar = double>
struct ExternalForces {
  Scalar f1 = Scalar(0);  ///< on m1 [N]
  Scalar f2 = Scalar(0);  ///< on m2 [N]
};

template <typename Scalar = double>
class TwoMassPlant {
 public:
  static constexpr int kStates = 4;
  using State = Eigen::Matrix<Scalar, 4, 1>;
  using Output = Eigen::Matrix<Scalar, 2, 1>;

  /// @param nominal parameters the controller and observers use (eqs. (27), (28), (35), (36)).
  /// @param truth   parameters that are integrated; defaults to nominal (γ1 = γ2 = 0).
  explicit TwoMassPlant(const PlantParameters<Scalar>& nominal = {},
                        const std::optional<PlantParameters<Scalar>>& truth = std::nullopt,
                        const ExternalForces<Scalar>& forces = {})
      : nominal_(nominal),
        truth_(truth.value_or(nominal)),
        forces_(forces),
        nominal_backlash_((nominal_.validate(), nominal_.backlash())),
        true_backlash_((truth_.validate(), truth_.backlash())) {
    detail::require_finite("ExternalForces", "f1", forces_.f1, "force on m1 [N]");
    detail::require_finite("ExternalForces", "f2", forces_.f2, "force on m2 [N]");
  }

  const PlantParameters<Scalar>& nominal() const { return nominal_; }
  const PlantParameters<Scalar>& truth() const { return truth_; }
  const ExternalForces<Scalar>& forces() const { return forces_; }

  /// ẋ of the true plant, eqs. (5)–(8) with the true parameters and external forces.
  State derivative(const State& x, const Scalar& u) const {
    return evaluate(true_coeff_, true_backlash_, x, u);
  }

  /// ẋ of the nominal model, eqs. (5)–(8) with γ1 = γ2 = 0 and no external force.
  State nominal_derivative(const State& x, const Scalar& u) const {
    return evaluate(nominal_coeff_, nominal_backlash_, x, u);
  }

  /// (γ1, γ2) [m/s²]: true minus nominal right-hand sides of (6) and (8).
  Output gamma(const State& x, const Scalar& u) const {
    const State dt = derivative(x, u);
    const State dn = nominal_derivative(x, u);
    return Output(dt(1) - dn(1), dt(3) - dn(3));
  }

  /// Γ [m/s²], eq. (13) with the sign of (8): everything in ẋ4 that observer (28) does not model,
  /// Γ = ẋ4 − (k2/m2·(x1 − x3) − b2/m2·x4) = −k2/m2·Sat(Δx,d) + γ2 (nominal k2, m2, b2).
  Scalar Gamma(const State& x, const Scalar& u) const { return lumped(x, u, derivative(x, u)).gamma; }

  /// The plant part of Ψ [m/s²], eq. (22) without the −b1/m1·ẋ1r − ẍ1r terms:
  /// ẋ2 − (−(k1+k2)/m1·x1 − b1/m1·x2 + k2/m1·x3 + ka/m1·u) = +k2/m1·Sat(Δx,d) + γ1.
  Scalar PsiPlant(const State& x, const Scalar& u) const { return lumped(x, u, derivative(x, u)).psi_plant; }

  struct Lumped {
    Scalar gamma;      ///< Γ [m/s²]
    Scalar psi_plant;  ///< the plant part of Ψ [m/s²]
  };
  /// Γ and the plant part of Ψ together, from xdot = derivative(x, u) when the caller already
  /// has it (one evaluation of the saturation instead of two more).
  Lumped lumped(const State& x, const Scalar& u, const State& xdot) const {
    const auto& p = nominal_;
    return {xdot(3) - (p.k2 / p.m2 * (x(0) - x(2)) - p.b2 / p.m2 * x(3)),
            xdot(1) - (-(p.k1 + p.k2) / p.m1 * x(0) - p.b1 / p.m1 * x(1) + p.k2 / p.m1 * x(2) + p.ka / p.m1 * u)};
  }

  /// Outputs (9)–(10): y1 = x1, y2 = x3 [m].
  static Output output(const State& x) { return Output(x(0), x(2)); }

  template <typename T>
  TwoMassPlant<T> cast() const {
    return TwoMassPlant<T>(nominal_.template cast<T>(), truth_.template cast<T>(),
                           ExternalForces<T>{T(detail::value_of(forces_.f1)),
                                             T(detail::value_of(forces_.f2))});
  }

 private:
  /// The coefficients of (6) and (8) for one parameter set, computed once.
  struct Coefficients {
    Scalar k12_m1, b1_m1, k2_m1, ka_m1, f1_m1, k2_m2, b2_m2, f2_m2;
  };
  static Coefficients coefficients(const PlantParameters<Scalar>& p, const ExternalForces<Scalar>& f) {
    return {(p.k1 + p.k2) / p.m1, p.b1 / p.m1, p.k2 / p.m1, p.ka / p.m1, f.f1 / p.m1,
            p.k2 / p.m2, p.b2 / p.m2, f.f2 / p.m2};
  }

  /// Eqs. (5)–(8): ẋ2 = −(k1+k2)/m1·x1 − b1/m1·x2 + k2/m1·(x3 + Sat) + ka/m1·u + F1/m1,
  ///              ẋ4 = k2/m2·(x1 − x3 − Sat) − b2/m2·x4 + F2/m2.
  static State evaluate(const Coefficients& c, const SmoothBacklash<Scalar>& bl, const State& x,
                        const Scalar& u) {
    const Scalar sat = bl.paper_sat(x(2) - x(0));  // eq. (4), Δx = x3 − x1
    State xd;
    xd(0) = x(1);
    xd(1) = -c.k12_m1 * x(0) - c.b1_m1 * x(1) + c.k2_m1 * (x(2) + sat) + c.ka_m1 * u + c.f1_m1;
    xd(2) = x(3);
    xd(3) = c.k2_m2 * (x(0) - x(2) - sat) - c.b2_m2 * x(3) + c.f2_m2;
    return xd;
  }

  PlantParameters<Scalar> nominal_;
  PlantParameters<Scalar> truth_;
  ExternalForces<Scalar> forces_;
  SmoothBacklash<Scalar> nominal_backlash_;
  SmoothBacklash<Scalar> true_backlash_;
  Coefficients true_coeff_ = coefficients(truth_, forces_);
  Coefficients nominal_coeff_ = coefficients(nominal_, ExternalForces<Scalar>{});
};

using TwoMassPlantd = TwoMassPlant<double>;
using TwoMassPlantf = TwoMassPlant<float>;

}  // namespace adrc
