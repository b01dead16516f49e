// adrc/backlash_inverse.hpp — the smooth backlash inverse on the virtual reference (Tao &
// Kokotović, "Adaptive control of systems with backlash", Automatica 29(2), 1993), a baseline
// for the paper's Γ̃ compensation. Used by adrc::CascadedController (adrc/controller.hpp):
//
//   x1r ← x1r0 + d/2·tanh((x1r0 − x3)/w)                                                 [m]
//
// with x1r0 the virtual reference (35) without Γ̃, x3 the measured position of m2 [m], d the
// nominal gap [m] and w > 0 the smoothing width [m] (w = 0: off, the paper's controller). m1 is
// commanded across the gap to where spring 2 transmits the force the outer law asks for: with
// m1 at x1r, the dead zone of the deflection, DZ(x3 − x1r), equals the deflection x3 − x1r0 the
// backlash-free design wants, up to d/2·(1 − tanh(|x3 − x1r0|/w)) (tests/controller_test.cpp).
// Its slope ∂x1r/∂(x1r0 − x3) = 1 + d/(2w)·(1 − tanh²(·)) is what the recorder's ẋ1r uses.
//
// Tuning rule (from_rule), stated before any run: w = d/10, the smoothness 1/ρ of the model's own
// Sat (4) at its default ρ = 10/d, so the inverse is as sharp as the nonlinearity it inverts.
// Controller: the paper's cascade (35)/(36) and observers, Γ̃ off (the inverse replaces it),
// Ψ̃ on its schedule (adrc::sim::ControllerKind::BacklashInverse).
#pragma once

#include "adrc/detail/validation.hpp"

namespace adrc {

struct BacklashInverse {
  double width = 0.0;  ///< smoothing width w [m], >= 0; 0 = no inverse

  /// The rule of the header comment for a nominal gap d [m] > 0.
  static BacklashInverse from_rule(double d) {
    detail::require_positive("BacklashInverse::from_rule", "d", d, "nominal backlash gap [m]");
    return {d / 10.0};
  }
  bool enabled() const { return width > 0.0; }
  void validate() const {
    detail::require_nonnegative("BacklashInverse", "width", width, "smoothing width of the inverse [m]");
  }
};

}  // namespace adrc
