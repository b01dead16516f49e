// adrc/ideal_controller.hpp — the conceptual full-information controller of §3, eqs. (17), (21).
//
// It measures the whole plant state x = (x1, x2, x3, x4) and knows the true plant, so the
// disturbances are exact:
//   Γ = ẋ4 − (k2/m2·(x1 − x3) − b2/m2·x4)                                        (13)
//   Ψ = ė4 − (−(k1+k2)/m1·e3 − b1/m1·e4 + k2/m1·x3 − (k1+k2)/m1·x1r + ka/m1·u)   (20), (22)
//     = PsiPlant(x, u) − b1/m1·ẋ1r − ẍ1r
// (nominal coefficients; true ẋ from the plant). The laws are
//   x1r = m2/k2·( k2/m2·r + b2/m2·ṙ + r̈ − Γ − kp1·e1 − kd1·e2 ),  e2 = x4 − ṙ          (17)
//   u   = m1/ka·( −k2/m1·x3 + (k1+k2)/m1·x1r − Ψ − kp2·e3 − kd2·e4 ), e4 = x2 − ẋ1r   (21)
// and give exactly the error dynamics (25) (i.e. (18) when e3 = 0) and (23).
//
// ẋ1r and ẍ1r are computed in closed form along the true vector field; this needs r⃛, r⁗ and
// the first two derivatives of Sat (adrc/saturation.hpp). ẍ1r is affine in u (through Γ̈ and
// ẋ2), so Ψ depends on u and (21) is solved for u exactly:
//   u = m1/ka·(Q − Ψ(0)) / (1 + m1/ka·(Ψ(1) − Ψ(0))).
// With true = nominal the denominator is 1 + Sat'(Δx) = DZ'(Δx), which falls to
// 1 − tanh(ρd/2) ≈ 9.1e-5 inside the gap: the ideal controller needs up to ~1.1e4 times more
// control there, because x1 barely couples to x3 when the backlash is open. compute() throws
// adrc::invalid_argument if the denominator is not positive and finite.
#pragma once

#include <cmath>

#include "adrc/controller.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"

namespace adrc {

template <typename Scalar = double>
struct IdealControllerOutput {
  Scalar x1r, x1r_dot, x1r_ddot;  ///< [m], [m/s], [m/s²]
  Scalar e1, e2, e3, e4;          ///< [m], [m/s], [m], [m/s]
  Scalar Gamma, Psi;              ///< exact disturbances [m/s²]
  Scalar u;                       ///< [V]
  Scalar solvability;             ///< 1 + m1/ka·∂Ψ/∂u [–]; 1 + Sat'(Δx) when true = nominal
};

template <typename Scalar = double>
class IdealController {
 public:
  using State = typename TwoMassPlant<Scalar>::State;

  IdealController(const TwoMassPlant<Scalar>& plant, const ControllerGains<Scalar>& gains = {})
      : plant_(plant), g_(gains) {
    g_.validate();
  }

  IdealControllerOutput<Scalar> compute(const State& x, const ReferenceSample<Scalar>& r) const {
    const auto& n = plant_.nominal();
    const auto& tp = plant_.truth();
    const SmoothBacklash<Scalar> bl = tp.backlash();
    const Scalar kn = n.k2 / n.m2, bn = n.b2 / n.m2, c = n.m2 / n.k2;
    const Scalar dx = x(2) - x(0);
    // True vector field pieces (u-free): ẋ4 = f4(x), ẍ4, and dẍ4/dẋ2.
    const Scalar kt = tp.k2 / tp.m2, bt = tp.b2 / tp.m2;
    const Scalar f4 = -kt * bl.dead_zone(dx) - bt * x(3) + plant_.forces().f2 / tp.m2;
    const Scalar kappa = kt * bl.dead_zone_derivative(dx);          // ∂f4/∂x1
    const Scalar kappa1 = kt * bl.paper_sat_second_derivative(dx);  // ∂κ/∂Δx
    const Scalar f4dot = kappa * (x(1) - x(3)) - bt * f4;           // ẍ4

    const Scalar e1 = x(2) - r.r, e2 = x(3) - r.rd;
    const Scalar e2dot = f4 - r.rdd;
    const Scalar Gamma = f4 - (kn * (x(0) - x(2)) - bn * x(3));
    const Scalar Gamma_dot = f4dot - (kn * (x(1) - x(3)) - bn * f4);
    const Scalar x1r = c * (kn * r.r + bn * r.rd + r.rdd - Gamma - g_.kp1 * e1 - g_.kd1 * e2);
    const Scalar x1r_dot =
        c * (kn * r.rd + bn * r.rdd + r.rddd - Gamma_dot - g_.kp1 * e2 - g_.kd1 * e2dot);
    const Scalar e3 = x(0) - x1r, e4 = x(1) - x1r_dot;

    // ẍ1r(u) and Ψ(u): affine in u through ẋ2.
    auto x1r_ddot_of = [&](const Scalar& u) -> Scalar {
      const Scalar x2dot = plant_.derivative(x, u)(1);
      // x⃛4 = κ'·(x4 − x2)·(x2 − x4) + κ·(ẋ2 − ẋ4) − bt·ẍ4
      const Scalar f4ddot = -kappa1 * (x(1) - x(3)) * (x(1) - x(3)) + kappa * (x2dot - f4) - bt * f4dot;
      const Scalar e2ddot = f4dot - r.rddd;
      const Scalar Gamma_ddot = f4ddot - (kn * (x2dot - f4) - bn * f4dot);
      return c * (kn * r.rdd + bn * r.rddd + r.rdddd - Gamma_ddot - g_.kp1 * e2dot - g_.kd1 * e2ddot);
    };
    auto psi_of = [&](const Scalar& u) -> Scalar {  // plain Scalar: no AutoDiff expression
      return plant_.PsiPlant(x, u) - n.b1 / n.m1 * x1r_dot - x1r_ddot_of(u);
    };
    const Scalar psi0 = psi_of(Scalar(0));
    const Scalar psi_slope = psi_of(Scalar(1)) - psi0;
    const Scalar q = -n.k2 / n.m1 * x(2) + (n.k1 + n.k2) / n.m1 * x1r - g_.kp2 * e3 - g_.kd2 * e4;
    const Scalar gain = n.m1 / n.ka;
    const Scalar den = Scalar(1) + gain * psi_slope;
    const double den_v = detail::value_of(den);
    if (!(std::isfinite(den_v) && den_v > 0.0))
      detail::fail("IdealController", "1 + m1/ka*dPsi/du", den_v,
                   "solvability of (21) for u (inside the gap it tends to 1 - tanh(rho*d/2))",
                   "> 0 and finite");
    IdealControllerOutput<Scalar> o;
    o.u = gain * (q - psi0) / den;
    o.x1r = x1r;
    o.x1r_dot = x1r_dot;
    o.x1r_ddot = x1r_ddot_of(o.u);
    o.e1 = e1;
    o.e2 = e2;
    o.e3 = e3;
    o.e4 = e4;
    o.Gamma = Gamma;
    o.Psi = psi0 + psi_slope * o.u;
    o.solvability = den;
    return o;
  }

 private:
  TwoMassPlant<Scalar> plant_;
  ControllerGains<Scalar> g_;
};

}  // namespace adrc
