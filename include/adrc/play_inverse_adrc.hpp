// adrc/play_inverse_adrc.hpp — the improved controller of docs/improved.md: the paper's cascade
// (35)/(36) with its observers (27)/(28) and filters (34), in which the Γ̃ stage is replaced by a
// hysteresis-aware backlash inverse driven by a play-operator model of the measured deflection.
//
// Why (docs/limit_cycle.md): Γ̃ estimates the gap's own motion, Γ = k2/m2·sat(x3 − x1), so
// feeding it back closes a loop of unit DC gain across the gap that limit-cycles for α > α*.
// Both x1 and x3 are measured, so the deflection Δx = x3 − x1 [m] is known and the gap can be
// cancelled by a model instead of estimated through the observer.
//
// The model. The spring-2 deflection held by the gap is the play operator of Δx (eq. (2),
// adrc/play_operator.hpp, width d = the nominal gap):
//   p̂ = P_d[Δx]:  p̂ stays while |Δx − p̂| < d/2 and is dragged along at Δx ∓ d/2 otherwise.
// The inverse. The backlash-free outer law (35) without Γ̃ gives x1r0, i.e. the deflection
// δ* = x3 − x1r0 that would produce the wanted spring force. To make P_d[x3 − x1] = δ*, m1 must
// be at x3 − δ* − d/2 when δ* has to grow past p̂ and at x3 − δ* + d/2 when it has to fall below
// it; smoothed over a width w [m]:
//   x1r = x1r0 − d/2·tanh((δ* − p̂)/w) = x1r0 + d/2·tanh((x1r0 − x3 + p̂)/w).
// With p̂ ≡ 0 this is the memoryless dead-zone inverse of adrc/backlash_inverse.hpp (the
// baseline): the difference is that a deflection the gap holds (δ* ≈ p̂ ≠ 0) is not re-crossed.
// Compensation schedule: the inverse switches on at the run's Γ̃ time (it is this design's
// backlash stage), Ψ̃ at its time; Γ̃ itself is never fed forward.
//
// State z (10): z0..z7 the paper's controller (adrc/paper_adrc.hpp), z8 = p̂ [m], z9 = ĥ − σ·d/2 [m]
// (0 at the zero initial state: the estimate starts at the model gap σ·d).
// Continuous form: p̂ follows the play operator as a relaxation,
//   dp̂/dt = κ·DZ(Δx − p̂),  DZ(v) = v − clamp(v, −d/2, d/2),  κ [1/s] > 0,
// continuous in the state (what CVODE needs) and equal to P_d up to a lag of |Δẋ|/κ in Δx.
// Sampled form (discretize(ts, method)): the exact operator per sample, read → p̂_k =
// clamp(p̂_{k−1}, Δx_k − d/2, Δx_k + d/2) → u_k → the paper's observers and filters by `method`
// of adrc/sampled_controller.hpp: explicit Euler (the paper's dSPACE scheme, the default), ZOH
// filters, or the implicit set-valued-sign scheme that keeps the observers working at the ECP's
// millisecond sample times (docs/sample_rate.md).
// Tuning rule (stated before any run): w = d/10 (width_ratio 0.1) as for the baseline inverse; κ = 1000 1/s,
// ≈ 11× the inner loop's ωn2 = 89 rad/s, so that p̂'s lag is outside the loop's bandwidth.
// Model gap σ·d (gap_scale σ, default 1): everything above with d replaced by σ·d, w = (w/d)·σ·d.
// σ > 1 over-compensates: the smoothed inverse stops d/2·(1 − tanh(|δ* − p̂|/w)) short of the far
// side, and a wider model gap makes up for it (measured in docs/improved.md, "Model gap").
//
// Modelled part of Ψ (optional, spring_model; off by default). The linear model in (36) and in
// observer (27)'s drift takes spring 2's force on m1 as k2·Δx; with the gap it is k2·p, p the
// held deflection (adrc/plant.hpp, adrc/emulated_plant.hpp). Their difference, known from the
// play model,
//   ψm = −k2/m1·q̂,  q̂ = clamp(Δx − p̂, −d̂/2, d̂/2)   [m/s²]   (nominal k2, m1),
// is a part of Ψ that jumps by k2·d/m1 (1.6 m/s² at d = 0.01 m) each time m1 crosses the gap.
// Ψ̃ reaches it only through the filter (34), late by its lag, and it is fed forward late. With
// spring_model, ψm enters observer (27)'s drift at all times, so Ψ̃ estimates only the rest
// Ψ − ψm, and (36) uses Ψ̃ + ψm when the Ψ̃ switch is on: the Ψ stage (adrc/controller.hpp).
// The clamp is the exact operator's output from the relaxed p̂ of the continuous form.
// gamma_residual (off by default): observer (28)'s drift takes in Γm = k2/m2·q̂ at all times, so
// Γ̃ estimates the rest Γ − Γm (parameter errors, the play model's mismatch with the plant), and
// that rest enters (35) from the Ψ̃ time; Γm is not fed forward (the inverse realizes the
// modelled deflection). Its filter (34) runs at residual_filter_ratio·ωc (rule 0.1: a slow
// residual, below the outer loop's ωn ≈ 22 rad/s). Not with the gap estimate, which reads Γ̃.
// residual_with_inverse (with gamma_residual; off by default): the rest enters (35) from the
// inverse's time, the Γ̃ stage of which it is the residual, instead of the Ψ̃ time. Why
// (docs/improved.md, "The Γ residual with the inverse"): without it the outer loop has no
// disturbance estimate until the Ψ̃ time, and on the smooth model (4), where the play model's
// held deflection has no counterpart, design 18's weak outer gains at d = 0.01 m leave m2 at
// rest 1.1 mm off the set-point through the inverse stage (fig13: the inverse stage raises the
// band from 2.2e-4 m to 1.12e-3 m), which the residual removes from the Ψ̃ time on.
// residual_at_rest (with gamma_residual; off by default): the rest enters (35) only while the
// reference is at rest, ṙ = r̈ = 0 exactly (a set-point); while the reference moves it is left
// out, and observer (28) and the filter run on unchanged (no state is held, nothing winds up).
// Why (docs/improved.md, design 11): the slow residual lowers the regulation bands 8–11× but,
// lagging a moving reference by its filter, raises fig08's tracking band by 23 %. A conditional
// correction of this kind is the set-point integrator freeze of industrial PID. On the paper's
// runs it is on through the pulse references (piecewise constant) and off through the sines
// (ṙ and r̈ never vanish together); on a smooth pulse it switches at the transitions' starts
// and ends, which SmoothPulseReference::edges() reports, so u is continuous between events.
//
// Crossing-time scaling of the outer gains (optional, outer_gap_ref > 0; off by default;
// docs/improved.md, design 16). Crossing the gap moves m1 over d while spring 2's force is held:
// at an acceleration a that the voltage leaves, that takes τ = 2·√(d/a) [s], a delay in the outer
// loop. Keeping ωn1·τ and ζ1 the same at every gap gives ωn1 ∝ d^(−1/2), i.e.
//   kp1(d) = kp1·d_ref/d [1/s²],  kd1(d) = kd1·√(d_ref/d) [1/s],   d_ref = outer_gap_ref [m],
// with gains.kp1, gains.kd1 the gains at the gap d_ref and d the nominal gap. One setting then
// serves both gaps of the paper's runs. Why: within a ±3 V command limit the d = 0.01 m
// emulations need an outer loop slow against the crossing (ωn1 ≈ 6 rad/s), and the d = 1 mm runs
// need the fast one (ωn1 ≈ 19 rad/s).
// Deflection-demand bound (optional, deflection_limit L > 0 [m]; off by default). Before the
// inverse, x1r0 ← clamp(x1r0, x3 − L, x3 + L): the outer loop asks spring 2 for at most k2·L.
// This is a nested saturation (Teel 1992). Under a command limit, a large outer error otherwise
// becomes a demand that the limited inner loop follows late, and the cascade can fall into a
// cycle of centimetres (measured in docs/improved.md). Rule: L = 2 × the largest deflection that
// the paper's references' feedforward asks for, max|m2·r̈ + b2·ṙ|/k2 = 2.49e-3 m (the smooth
// 1 cm pulse in 0.5 s; the sine needs 2.45e-4 m), so L = 5e-3 m.
// Online gap estimate (optional, gap_rate γ > 0; off by default). Observer (28)'s drift is
// k2/m2·(x1 − x3), so with m2·ẍ3 = −k2·p − b2·ẋ3 its filtered injection is
// Γ̂ ≈ k2/m2·(Δx − p) − b2/m2·ẋ3, and
//   q = m2/k2·Γ̂ + b2/k2·x̂4 ≈ Δx − p   [m]   (nominal m2, k2, b2),
// which is ±d/2 while the gap is in contact (the play operator) and smaller otherwise. The
// half-gap estimate ĥ [m] follows the contact cluster of |q|, the samples within ±10 % of ĥ:
//   dĥ/dt = γ·ω·(|q| − ĥ),  ω = max(0, 1 − ((|q| − ĥ)/(0.1·ĥ))²)   (continuous in the state),
// projected onto [(1 − β), (1 + β)]·σ·d/2, β = gap_bound; sampled: one explicit Euler step per
// sample, then the clamp. d̂ = 2ĥ replaces σ·d in the play model and in the inverse's amplitude
// (the width w stays (w/d)·σ·d). scripts/gap_observability.py is the offline form of the same
// estimate (docs/improved.md). Rule (stated before any run): γ = 1 1/s (ĥ settles within a few
// seconds of contact, slow against the loop), β = 0.2 (twice the ±10 % of the Monte Carlo).
// gap_until > 0 [s] holds ĥ from that time on (learn, then compensate with a fixed d̂): on the
// smooth model (4) the contact cluster of |q| = |sat(Δx)| lies below d/2 and an estimate that
// keeps adapting drifts down with it (measured in docs/improved.md, "Online gap estimate").
// Slew-limited crossing (optional, crossing_accel a > 0 [m/s²]; off by default; docs/improved.md,
// design 18). Under a command limit, the inverse's shift s = d/2·tanh(·) jumps by d when the
// demand changes side, the inner loop saturates, and m1 reaches the far side at speed: the
// crossing cycle that coexists with the tracking one under ±3 V. The shift that enters x1r is
// instead the state s̄ [m] (z10), which follows s no faster than the mean speed of a crossing at
// acceleration a (accelerate over d/2, decelerate over d/2: time 2·√(d/a), mean speed √(a·d)/2):
//   ds̄/dt = v·tanh((s − s̄)/(v·Tf)),  v = √(a·σ·d)/2 [m/s],  Tf = crossing_time [s] > 0,
// a first-order lag Tf for small differences and the rate v for large ones, continuous in the
// state; sampled: one explicit Euler step per sample (ts ≤ Tf, so that it does not overshoot).
// x1r0, the outer loop's small-signal path, is not delayed. Rule (stated before the rounds): a = 3.6 m/s²,
// design 16's estimate of what 3 V leaves, (3·ka − k1·|x1|)/m1 at a 1 cm plateau; Tf = 10 ms,
// about the inner loop's 1/ωn2 = 11.5 ms. The state exists only in the SlewLimited = true form
// (PlayInverseAdrc<Scalar, true>, 11 states), so that the 10-state form is unchanged.
// Deflection-filter gap estimate (optional, gap_filter a > 0 [1/s] with gap_rate γ > 0; off by
// default; docs/improved.md, "A gap estimate from a deflection filter"). The estimate above reads
// Γ̂, which the Γ residual replaces, and on the smooth model its cluster drifts down. This one
// reads neither: m2's equation m2·ẍ3 = −k2·p − b2·ẋ3 (the play model's held deflection p, eq. (2))
// gives the gap offset from the measured positions alone,
//   q = Δx + m2/k2·ẍ3 + b2/k2·ẋ3 = Δx − p   [m]   (nominal m2, k2, b2),
// which is ±d/2 exactly while the gap is dragged, whatever the force. Each signal passes the same
// critically damped low-pass F(s) = a²/(s + a)², so q_f = F[q] = F[Δx] + m2/k2·F[ẍ3] + b2/k2·F[ẋ3]
// needs no derivative of a measurement: states (χ, χ̇) with χ̈ = a²·(x3 − χ) − 2a·χ̇ give F[x3],
// F[ẋ3] = χ̇, F[ẍ3] = χ̈, and (ψ, ψ̇) likewise F[Δx] = ψ (z11..z14 after the form's others).
// Since F is linear and q is constant in contact, q_f = d/2 after the filter's transient; a
// parameter error enters as (1 − (k2/m2)_true/(k2/m2)_nominal)·p, a fraction of the deflection the
// force needs (≤ 2.5e-4 m on the paper's sines; up to 2.5e-3 m on the 1 cm pulses), and an encoder
// step δ of x3 passes s²·F with gain a², a transient of m2/k2·a²·δ (7e-5 m, 1.4 % of d/2, for the
// emulations' 4.4 µm at a = 50 1/s). Away from contact |q| < d/2, and on the smooth
// model (4) |q| = |Δx − sat(Δx)| < d/2 everywhere. So the half gap is the upper envelope of |q_f|,
// learned from below:
//   dĥ/dt = γ·max(0, |q_f| − ĥ),   ĥ(0) = (1 − β)·σ·d/2,   ĥ ≤ (1 + β)·σ·d/2,
// rising only (a plant at rest inside its gap, or a smooth contact, does not pull it down);
// sampled: the filters' exact (ZOH) discretization, one explicit Euler step of ĥ, then the clamp.
// The rest is as for the estimate above: d̂ = 2ĥ in the play model and the inverse's amplitude,
// gap_until freezes it, and it may run with gamma_residual (it does not read Γ̂).
// Rule: a = 50 1/s, the paper's ωc for (34); γ = 1 1/s, the estimate above's; β = 0.1, the ±10 %
// of the paper's uncertainty (the Monte Carlo's). It was fixed after a throwaway prototype's hand
// points (a = 50, γ = 1, the same start; docs/improved.md lists them) and before the round that
// tunes the inverse around it. The states exist only in the GapFilter = true form (4 more
// states), so the other forms are unchanged; the harness (adrc/sim/paper_runs.hpp) builds it
// with SlewLimited only.
// A second rule, γ = 2a = 100 1/s (round D18-gapfast, scripts/tune_round.sh): the envelope then
// follows q_f's peaks in a brief contact instead of averaging them (hand points at γ = 1 to 1000,
// docs/improved.md, "A faster envelope").
// Force gate (optional, gap_gate κg > 0 [–] with gap_filter; off by default). A parameter error
// ε = 1 − (k2/m2)_true/(k2/m2)_nominal biases q_f by ε·p_f, with p_f = F[Δx] − q_f the filtered
// deflection the force needs. A fast envelope takes the largest |q_f|, which on a draw with a
// heavier m2 or a softer k2 (ε > 0) is the one at the largest force. The gate weights the rise,
//   dĥ/dt = γ·max(0, |q_f| − ĥ)·max(0, 1 − (p_f/(κg·ĥ))²),
// so that a sample the envelope takes is biased by at most |ε|·κg·ĥ. Rule: κg = 0.1, which keeps
// that within 2.2 % of ĥ for the ±10 % draws (|ε| ≤ 0.22), the upward error the known-gap reruns
// tolerate (docs/improved.md). Sampled: the same weight in the Euler step.
// The gate on the split force (optional, gap_gate_split with gap_gate; off by default). With the
// deflection filter's own decomposition p_f = −(m2/k2·F[ẍ3] + b2/k2·F[ẋ3]), the bias is
// Δ(m2/k2)·F[ẍ3] + Δ(b2/k2)·F[ẋ3]: the two parts' errors differ, and the parts cancel in p_f
// (logged on fig13_exp's draw 21: inside the gate, |p_f| = 3.5e-4 m, the inertial part alone
// biases q_f by 0.084·ĥ; docs/improved.md). Reading them separately,
//   dĥ/dt = γ·max(0, |q_f| − ĥ)·max(0, 1 − ((m2/k2·F[ẍ3])² + (b2/k2·F[ẋ3])²)/(κg·ĥ)²),
// bounds a taken sample's bias by √2·max(|ε_m|, |ε_b|)·κg·ĥ (3.1 % for the draws at κg = 0.1,
// the gate's rule, kept).
// Bounds about the nominal gap (optional, gap_bound_nominal; off by default). The start and
// the cap are (1 ∓ β)·σ·d/2, so with σ < 1 (every round's σ, 0.988 in round D18-gapfast) the
// cap (1 + β)·σ·d/2 lies below the top of the Monte Carlo's ±10 % range of d, against β's own
// rule: fig13_exp's draw 29 (true d = 1.098·d) is held at 0.990 of its gap (docs/improved.md).
// With the option they are (1 ∓ β)·d/2, the range the rule states; σ still scales the inverse.
// Hold at rest (optional, rest_hold h > 0 [m]; off by default; docs/improved.md, design 25). With a
// sharp inverse (w/d ≈ 0.01) and the slew-limited crossing, a regulation does not come to rest: at
// a set-point the inverse's argument is about −1.2·e1, an e1 of w sends m1 across the gap, and the
// crossing's 2·√(d/a) delay sustains a relay-with-delay cycle that kicks m2 at about 5 Hz. Inside
// its gap m2 is a free mass with damping, m2·ẍ3 = −b2·ẋ3 (8), so released now it stops at
// x3 + m2/b2·ẋ3. While the reference is at rest (ṙ = r̈ = 0 exactly, as for residual_at_rest) the
// outer demand beyond the held deflection is scaled by a gate on that predicted rest error,
//   E = y2 + m2/b2·x̂4 − r [m] (nominal m2, b2),   g = 0 for |E| ≤ h, 1 for |E| ≥ 2h,
//   g = 3s² − 2s³ with s = |E|/h − 1 in between (C¹, no memory: continuous in the state),
//   x1r0 ← (x3 − p̂) + g·(x1r0 − (x3 − p̂))   (adrc/controller.hpp, PlayModelInput::demand_gate),
// so that with g = 0 the inverse's argument and shift are 0 and m1 goes to the middle of the play
// model's gap, x1r = x3 − p̂: no contact, no force on m2. g = 1 while the reference moves, so a
// tracking run is unchanged. Rule (stated before any run): h = 2e-5 m, a fifth of the tightest
// regulation band goal (1e-4 m), 4.5 counts of the emulations' 4.4 µm encoder.
// Measured: it does not stop the cycle (docs/improved.md, design 25). With the play backlash the
// held deflection δ acts on m2 inside the gap too, m2·ẍ3 = −k2·δ − b2·ẋ3, so the middle of the
// play model's gap leaves m2 a constant force, and the predicted rest point moves by every contact.
// Rest-point outer law (optional, rest_point; off by default; docs/improved.md, design 26). That
// equation gives the predicted rest point E = e1 + m2/b2·ẋ3 (at ṙ = 0) the dynamics
//   Ė = −k2/b2·δ   [m/s]   (play and dead-zone backlash alike, inside the gap or in contact),
// an integrator of the deflection. A demand δ* = b2/k2·λ·E gives Ė = −λ·E: E decays as one
// exponential, so the demand keeps its sign, and the inverse stays on one side of the gap to the
// set-point instead of crossing at each sign change of a PD demand (the cycle above). In (35)'s
// terms δ* − e1 = m2/k2·(kp1·e1 + kd1·ẽ2) with kd1 = λ and kp1 = (b2·λ − k2)/m2, the ideal error
// dynamics (18) (s + λ)(s + b2/m2): one pole at m2's own damping pole, so that the demand
// m2·ë1 + b2·ė1 = −k2·δ* carries the other mode alone. With rest_point, while the reference is at
// rest (ṙ = r̈ = 0) and the inverse is on, (35) uses that kp1 with the form's kd1 as λ
// (adrc/controller.hpp, CascadedController::rest_point_kp1); the gains as given otherwise, so
// tracking runs are unchanged. Rule (stated before any run): λ = the form's kd1 (after the
// crossing-time scaling), so that only kp1 changes.
// Measured (docs/improved.md, design 26): the demand keeps its sign, but below the inverse's width
// w it is not realized (the smoothed inverse parks m1 inside the gap, the held deflection drifts
// m2), and the emulations still cross at every reversal of E.
// Side hysteresis (optional, side_hysteresis θ/w > 0 [–]; off by default; needs the slew-limited
// form; docs/improved.md, design 27). The shift's target gains its own positive feedback,
//   s = ĥ·tanh((x1r0 − x3 + p̂ + θ·s̄/ĥ)/w),   θ = side_hysteresis·w,
// a Schmitt trigger: with s̄ ≈ ±ĥ the side holds until the inverse's argument passes ∓θ, and at a
// zero argument m1 stays in contact, short of the far side by ĥ·(1 − tanh(θ/w)) (3.4e-6 m at
// d = 10 mm and θ/w = 4). So the demand is realized in contact from the side the last crossing
// chose, and with the rest-point law (whose demand keeps its sign) the side does not change on
// the way to the set-point. Only while the reference is at rest (ṙ = r̈ = 0): a sine's demand
// reverses by less than θ at d = 10 mm (its feedforward deflection is 2.45e-4 m). Rule (stated
// before any run): θ/w = 4.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "adrc/backlash_inverse.hpp"
#include "adrc/controller_concept.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/paper_adrc.hpp"
#include "adrc/play_operator.hpp"
#include "adrc/sampled_controller.hpp"
#include "adrc/saturation.hpp"

namespace adrc {

/// Parameters of the hysteresis-aware inverse (header comment). The width is relative to the
/// nominal gap, so that one setting serves every d.
struct PlayInverseParameters {
  double width_ratio = 0.1;  ///< smoothing width w/d [–], > 0 (rule: 0.1)
  double kappa = 1000.0;     ///< relaxation rate κ of the continuous play model [1/s], > 0
  double gap_rate = 0.0;     ///< adaptation rate γ of the online gap estimate [1/s], >= 0; 0 = off (rule: 1)
  double gap_bound = 0.2;    ///< β: the estimate stays within (1 ± β)·σ·d [–], in (0, 1) (rule: 0.2)
  /// The estimate adapts for t < gap_until [s] and is held from then on, >= 0; 0 = always adapts.
  double gap_until = 0.0;
  /// σ: the controller's gap model is σ·d (play model, inverse amplitude and width, the
  /// estimate's centre) [–], > 0; 1 = the nominal gap (header comment).
  double gap_scale = 1.0;
  /// Feed the modelled spring-2 force forward with Ψ̃ (ψm, header comment); false = Ψ̃ alone.
  bool spring_model = false;
  /// Observer (28) takes in the modelled Γm, and its Γ̃ (the rest) enters (35) from the Ψ̃ time.
  bool gamma_residual = false;
  /// With gamma_residual: the Γ̃ filter's cut-off over ωc [–], > 0 (rule 0.1; 1 = the Ψ̃ filter's).
  double residual_filter_ratio = 1.0;
  /// With gamma_residual: the rest enters (35) only while ṙ = r̈ = 0 (header comment).
  bool residual_at_rest = false;
  /// d_ref [m]: gains.kp1 and gains.kd1 are the outer gains at this gap, scaled to the nominal
  /// gap by the crossing time (header comment), >= 0; 0 = off (the gains as given).
  double outer_gap_ref = 0.0;
  /// L [m]: the outer loop's deflection demand |x1r0 − x3| is clamped to L before the inverse
  /// (header comment), >= 0; 0 = none (rule 5e-3 when on).
  double deflection_limit = 0.0;
  /// a [m/s²]: the inverse's shift is slew-limited to the mean speed √(a·σ·d)/2 of a crossing at
  /// acceleration a (header comment), >= 0; 0 = off (rule 3.6 when on). Needs the 11-state form.
  double crossing_accel = 0.0;
  /// Tf [s]: the slew-limited shift's time constant for small differences, > 0 (rule 0.01).
  double crossing_time = 0.01;
  /// a [1/s]: with gap_rate > 0, the gap estimate reads the deflection filter (header comment)
  /// instead of Γ̂, >= 0; 0 = off (rule 50 when on). Needs the GapFilter form.
  double gap_filter = 0.0;
  /// κg [–]: with gap_filter > 0, the envelope rises with the weight max(0, 1 − (|p_f|/(κg·ĥ))²)
  /// of the filtered force deflection p_f = F[Δx] − q_f (header comment), >= 0; 0 = off
  /// (rule 0.1 when on). Needs gap_filter > 0.
  double gap_gate = 0.0;
  /// With gap_filter > 0: the estimate's start and cap are (1 ∓ β)·d/2 about the nominal gap d
  /// instead of about σ·d (header comment); false = about σ·d. Needs gap_filter > 0.
  bool gap_bound_nominal = false;
  /// With gap_gate > 0: the gate reads the inertial and damping parts of p_f separately,
  /// weight max(0, 1 − ((m2/k2·F[ẍ3])² + (b2/k2·F[ẋ3])²)/(κg·ĥ)²) (header comment); false = p_f.
  bool gap_gate_split = false;
  /// With gamma_residual: the rest enters (35) from the inverse's (the Γ̃ stage's) time instead
  /// of the Ψ̃ time (header comment); false = from the Ψ̃ time.
  bool residual_with_inverse = false;
  /// h [m]: while ṙ = r̈ = 0, the outer demand beyond p̂ is gated off when m2's predicted rest
  /// error |y2 + m2/b2·x̂4 − r| is within h, fully on beyond 2h (header comment), >= 0; 0 = off
  /// (rule 2e-5 when on).
  double rest_hold = 0.0;
  /// While ṙ = r̈ = 0 and the inverse is on, (35) uses kp1 = (b2·kd1 − k2)/m2, the rest-point
  /// law (header comment); false = gains.kp1 always.
  bool rest_point = false;
  /// θ/w [–]: while ṙ = r̈ = 0, the inverse's argument gains θ·s̄/ĥ (a Schmitt trigger on the
  /// slew-limited shift s̄; header comment), >= 0; 0 = off (rule 4 when on). Needs crossing_accel > 0.
  double side_hysteresis = 0.0;

  void validate() const {
    detail::require_positive("PlayInverseParameters", "width_ratio", width_ratio, "inverse smoothing width w/d [-]");
    detail::require_positive("PlayInverseParameters", "kappa", kappa, "play-model relaxation rate kappa [1/s]");
    detail::require_positive("PlayInverseParameters", "gap_scale", gap_scale, "model gap over nominal gap sigma [-]");
    detail::require_nonnegative("PlayInverseParameters", "gap_rate", gap_rate, "gap-estimate adaptation rate [1/s]");
    if (!(gap_bound > 0.0 && gap_bound < 1.0))
      detail::fail("PlayInverseParameters", "gap_bound", gap_bound, "gap-estimate bound beta [-]", "in (0, 1)");
    detail::require_nonnegative("PlayInverseParameters", "gap_until", gap_until, "gap-estimate freeze time [s], 0 = none");
    detail::require_nonnegative("PlayInverseParameters", "outer_gap_ref", outer_gap_ref,
                                "gap at which kp1, kd1 are given [m], 0 = off");
    detail::require_nonnegative("PlayInverseParameters", "deflection_limit", deflection_limit,
                                "bound on the outer deflection demand [m], 0 = none");
    detail::require_nonnegative("PlayInverseParameters", "crossing_accel", crossing_accel,
                                "acceleration of the slew-limited crossing [m/s^2], 0 = off");
    detail::require_positive("PlayInverseParameters", "crossing_time", crossing_time,
                             "time constant of the slew-limited crossing [s]");
    detail::require_positive("PlayInverseParameters", "residual_filter_ratio", residual_filter_ratio,
                             "residual Gamma_hat filter cut-off over omega_c [-]");
    if (residual_filter_ratio != 1.0 && !gamma_residual)
      detail::fail("PlayInverseParameters", "residual_filter_ratio", residual_filter_ratio,
                   "residual Gamma_hat filter cut-off over omega_c [-]", "1 unless gamma_residual is on (it has no effect)");
    if (residual_at_rest && !gamma_residual)
      detail::fail("PlayInverseParameters", "residual_at_rest", 1.0, "residual only at a reference at rest [bool]",
                   "false unless gamma_residual is on (it has no effect)");
    if (residual_with_inverse && !gamma_residual)
      detail::fail("PlayInverseParameters", "residual_with_inverse", 1.0, "residual from the inverse's time [bool]",
                   "false unless gamma_residual is on (it has no effect)");
    detail::require_nonnegative("PlayInverseParameters", "rest_hold", rest_hold,
                                "hold band on m2's predicted rest error [m], 0 = off");
    detail::require_nonnegative("PlayInverseParameters", "side_hysteresis", side_hysteresis,
                                "side hysteresis of the inverse over its width [-], 0 = off");
    if (side_hysteresis > 0.0 && !(crossing_accel > 0.0))
      detail::fail("PlayInverseParameters", "side_hysteresis", side_hysteresis, "side hysteresis of the inverse over its width [-]",
                   "0 unless crossing_accel > 0 (it feeds back the slew-limited shift's state)");
    detail::require_nonnegative("PlayInverseParameters", "gap_filter", gap_filter,
                                "deflection-filter bandwidth of the gap estimate [1/s], 0 = off");
    if (gap_filter > 0.0 && !(gap_rate > 0.0))
      detail::fail("PlayInverseParameters", "gap_filter", gap_filter, "deflection-filter bandwidth of the gap estimate [1/s]",
                   "0 unless gap_rate > 0 (it feeds the gap estimate, which is off)");
    detail::require_nonnegative("PlayInverseParameters", "gap_gate", gap_gate,
                                "force gate of the deflection-filter gap estimate [-], 0 = off");
    if (gap_gate > 0.0 && !(gap_filter > 0.0))
      detail::fail("PlayInverseParameters", "gap_gate", gap_gate, "force gate of the deflection-filter gap estimate [-]",
                   "0 unless gap_filter > 0 (it weights that estimate's update)");
    if (gap_gate_split && !(gap_gate > 0.0))
      detail::fail("PlayInverseParameters", "gap_gate_split", 1.0, "force gate on the inertial and damping terms [bool]",
                   "false unless gap_gate > 0 (it sets what that gate reads)");
    if (gap_bound_nominal && !(gap_filter > 0.0))
      detail::fail("PlayInverseParameters", "gap_bound_nominal", 1.0, "gap-estimate bounds about the nominal gap [bool]",
                   "false unless gap_filter > 0 (it sets that estimate's start and cap)");
    if (gamma_residual && gap_rate > 0.0 && !(gap_filter > 0.0))
      detail::fail("PlayInverseParameters", "gap_rate", gap_rate, "gap-estimate adaptation rate [1/s]",
                   "0 with gamma_residual unless gap_filter > 0: the estimate reads the full Gamma_hat, which the residual replaces");
  }
  /// w = (w/d)·σ·d [m] for a nominal gap d [m].
  double width(double d) const { return width_ratio * (gap_scale * d); }
  /// The outer gains the controller uses at the nominal gap d [m]: kp1·d_ref/d and
  /// kd1·√(d_ref/d) with outer_gap_ref = d_ref > 0 (header comment); `gains` as given when off.
  template <typename Scalar>
  ControllerGains<Scalar> outer_gains(const ControllerGains<Scalar>& gains, double d) const {
    if (!(outer_gap_ref > 0.0)) return gains;
    detail::require_positive("PlayInverseParameters::outer_gains", "d", d, "nominal gap [m]");
    ControllerGains<Scalar> g = gains;
    const double ratio = outer_gap_ref / d;
    g.kp1 = gains.kp1 * Scalar(ratio);
    g.kd1 = gains.kd1 * Scalar(std::sqrt(ratio));
    return g;
  }
};

/// SlewLimited: the form with the slew-limited crossing's state z10 (crossing_accel > 0; header
/// comment); the 10-state form refuses crossing_accel > 0 and the 11-state one needs it.
/// GapFilter: the form with the deflection filter's 4 states (gap_filter > 0; header comment),
/// after z10 when SlewLimited; the other forms refuse gap_filter > 0 and this one needs it.
template <typename Scalar_ = double, bool SlewLimited = false, bool GapFilter = false>
class PlayInverseAdrc {
 public:
  using Scalar = Scalar_;
  static constexpr int kStates = 10 + (SlewLimited ? 1 : 0) + (GapFilter ? 4 : 0);
  using State = Eigen::Matrix<Scalar, kStates, 1>;
  static constexpr int kDeflection = 8;
  static constexpr int kGapHat = 9;
  static constexpr int kShift = 10;  ///< the slew-limited shift s̄ [m] (SlewLimited only)
  /// The deflection filter (GapFilter only): χ = F[x3] [m], χ̇ [m/s], ψ = F[Δx] [m], ψ̇ [m/s].
  static constexpr int kFilter = SlewLimited ? 11 : 10;

  /// Recorded signals: 8, and in the GapFilter form also the estimate's inputs q_f and
  /// p_f = F[Δx] − q_f [m] (header comment), so that a run's log shows what the envelope reads.
  static constexpr int kSignals = 8 + (GapFilter ? 2 : 0);
  static std::vector<std::string> signal_names() {
    std::vector<std::string> n{"x3_hat [m]",        "x4_hat [m/s]",    "e3_hat [m]",         "e4_hat [m/s]",
                               "Gamma_hat [m/s^2]", "Psi_hat [m/s^2]", "deflection_hat [m]", "gap_hat [m]"};
    if constexpr (GapFilter) n.insert(n.end(), {"gap_offset_filtered [m]", "gap_force_deflection_filtered [m]"});
    return n;
  }

  /// `schedule`: the run's; its gamma_on becomes the inverse's switch-on time.
  PlayInverseAdrc(const PlantParameters<Scalar>& nominal, const ControllerGains<Scalar>& gains,
                  const ObserverGains<Scalar>& observer, const ButterworthParameters<Scalar>& filter,
                  const SwitchingFunction<Scalar>& phi, const CompensationSchedule& schedule,
                  const PlayInverseParameters& p = {})
      : p_((p.validate(), check_form(p), p)),
        schedule_(schedule),
        gains_(gains),
        adrc_(nominal, p.outer_gains(gains, detail::value_of(nominal.d)), observer, filter, phi, inner_schedule(schedule, p),
              BacklashInverse{p.width(detail::value_of(nominal.d))}, 1.0,
              p.gamma_residual ? p.residual_filter_ratio : 1.0),
        half_gap_(Scalar(p.gap_scale) * nominal.d / Scalar(2)),
        bound_half_gap_(p.gap_bound_nominal ? nominal.d / Scalar(2) : half_gap_),
        gap_start_(GapFilter ? Scalar(Scalar(1) - Scalar(p.gap_bound)) * bound_half_gap_ : half_gap_),
        nominal_half_gap_(nominal.d / Scalar(2)),
        m2_k2_(nominal.m2 / nominal.k2),
        k2_m1_(nominal.k2 / nominal.m1),
        k2_m2_(nominal.k2 / nominal.m2),
        b2_k2_(nominal.b2 / nominal.k2),
        m2_b2_(nominal.m2 / nominal.b2),
        crossing_speed_(std::sqrt(p.crossing_accel * 2.0 * detail::value_of(half_gap_)) / 2.0),
        crossing_lag_(crossing_speed_ * p.crossing_time),
        side_theta_(p.side_hysteresis * p.width(detail::value_of(nominal.d))) {}

  const PaperAdrc<Scalar>& paper() const { return adrc_; }
  const PlayInverseParameters& parameters() const { return p_; }

  ControllerEval<Scalar, kStates> evaluate(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                           const ReferenceSample<Scalar>& ref) const {
    const Scalar p = z(kDeflection);
    const Scalar h = half_gap_hat(z);
    const PaperAdrcEval<Scalar> e = adrc_.evaluate_all(t, z.template head<8>(), y, ref, model_input(p, y, h, ref, z));
    ControllerEval<Scalar, kStates> out;
    if constexpr (SlewLimited) out.zdot(kShift) = shift_rate(e.ctrl.shift, z(kShift));
    out.u = e.ctrl.u;
    out.zdot.template head<8>() = e.zdot;
    out.zdot(kDeflection) = Scalar(p_.kappa) * exact_dead_zone(Scalar(y.y2 - y.y1 - p), Scalar(Scalar(2) * h));
    out.zdot(kGapHat) = gap_rate(t, z, y);
    if constexpr (GapFilter) {
      out.zdot(kFilter) = z(kFilter + 1);
      out.zdot(kFilter + 1) = filter_accel(z(kFilter), z(kFilter + 1), Scalar(y.y2));
      out.zdot(kFilter + 2) = z(kFilter + 3);
      out.zdot(kFilter + 3) = filter_accel(z(kFilter + 2), z(kFilter + 3), Scalar(y.y2 - y.y1));
    }
    return out;
  }

  RecordedSignals<kSignals> signals(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                    const ReferenceSample<Scalar>& ref) const {
    const Scalar h = half_gap_hat(z);
    return record(adrc_.law(t, z.template head<8>(), y, ref, model_input(z(kDeflection), y, h, ref, z)), z, y, z(kDeflection), h);
  }

  /// The half-gap estimate ĥ [m] in state z: σ·d/2 + z9, z9 clamped to ±β·σ·d/2 (header comment);
  /// in the GapFilter form (1 − β)·σ·d/2 + z9, z9 clamped to [0, 2β·σ·d/2] (d/2 in place of
  /// σ·d/2 with gap_bound_nominal).
  Scalar half_gap_hat(const State& z) const { return gap_start_ + clamp_gap_state(z(kGapHat)); }
  /// q_f = F[Δx] + m2/k2·F[ẍ3] + b2/k2·F[ẋ3] [m] from the deflection filter's states and the
  /// measurement y (GapFilter only; header comment).
  Scalar filtered_offset(const State& z, const Measurement<Scalar>& y) const {
    static_assert(GapFilter, "the deflection filter exists only in the GapFilter form");
    return z(kFilter + 2) + m2_k2_ * filter_accel(z(kFilter), z(kFilter + 1), Scalar(y.y2)) + b2_k2_ * z(kFilter + 1);
  }
  /// q = m2/k2·Γ̂ + b2/k2·x̂4 [m], the deflection beyond the held one (header comment).
  Scalar contact_deflection(const State& z) const {
    using A = PaperAdrc<Scalar>;
    return m2_k2_ * z(A::kGamma) + b2_k2_ * z(A::kX4Hat);
  }
  /// dĥ/dt [m/s] at time t [s] (header comment), 0 when the estimate is off, frozen
  /// (t >= gap_until) or would leave its bounds.
  Scalar gap_rate(const Scalar& t, const State& z, [[maybe_unused]] const Measurement<Scalar>& y) const {
    if (!(p_.gap_rate > 0.0) || (p_.gap_until > 0.0 && detail::value_of(t) >= p_.gap_until)) return Scalar(0);
    using std::abs;
    const Scalar h = half_gap_hat(z);
    if constexpr (GapFilter) {  // the upper envelope of |q_f|, from below (header comment)
      if (z(kGapHat) >= Scalar(2) * gap_state_bound()) return Scalar(0);
      const Scalar q = filtered_offset(z, y);
      const Scalar rise = Scalar(p_.gap_rate) * std::max(Scalar(0), Scalar(abs(q) - h));
      if (!(p_.gap_gate > 0.0)) return rise;
      const Scalar kh = Scalar(p_.gap_gate) * h;
      Scalar g2;
      if (p_.gap_gate_split) {  // ((m2/k2·F[ẍ3])² + (b2/k2·F[ẋ3])²)/(κg·ĥ)²
        const Scalar inertial = m2_k2_ * filter_accel(z(kFilter), z(kFilter + 1), Scalar(y.y2)) / kh;
        const Scalar damping = b2_k2_ * z(kFilter + 1) / kh;
        g2 = inertial * inertial + damping * damping;
      } else {
        const Scalar g = (z(kFilter + 2) - q) / kh;  // p_f/(κg·ĥ)
        g2 = g * g;
      }
      return rise * std::max(Scalar(0), Scalar(Scalar(1) - g2));
    }
    const Scalar dev = abs(contact_deflection(z)) - h;
    const Scalar s = dev / (Scalar(0.1) * h);
    const Scalar rate = Scalar(p_.gap_rate) * std::max(Scalar(0), Scalar(Scalar(1) - s * s)) * dev;
    const Scalar bound = gap_state_bound();
    if ((z(kGapHat) >= bound && rate > Scalar(0)) || (z(kGapHat) <= -bound && rate < Scalar(0)))
      return Scalar(0);
    return rate;
  }

  std::vector<double> events(double t0, double t1) const {
    std::vector<double> e = adrc_.events(t0, t1);
    if (p_.gap_rate > 0.0 && p_.gap_until > 0.0 && p_.gap_until > t0 && p_.gap_until < t1)
      e.push_back(p_.gap_until);  // the freeze
    return e;
  }
  double position_tolerance() const { return adrc_.position_tolerance(); }
  Eigen::Matrix<double, kStates, 1> absolute_tolerance() const {
    Eigen::Matrix<double, kStates, 1> a;
    a.template head<10>() << adrc_.absolute_tolerance(), adrc_.position_tolerance(), adrc_.position_tolerance();
    if constexpr (SlewLimited) a(kShift) = adrc_.position_tolerance();
    if constexpr (GapFilter) {  // positions as the positions, rates as the observer's x4_hat
      a(kFilter) = a(kFilter + 2) = adrc_.position_tolerance();
      a(kFilter + 1) = a(kFilter + 3) = adrc_.absolute_tolerance()(PaperAdrc<Scalar>::kX4Hat);
    }
    return a;
  }
  void require_continuous(const char* who) const { adrc_.require_continuous(who); }

  template <typename T>
  PlayInverseAdrc<T, SlewLimited, GapFilter> cast() const {
    const PaperAdrc<T> a = adrc_.template cast<T>();
    return PlayInverseAdrc<T, SlewLimited, GapFilter>(a.nominal(), gains_.template cast<T>(), a.observer_gains(),
                                           a.filter_parameters(), a.phi(), schedule_, p_);
  }

  /// The sampled form at sample time ts [s] > 0 (header comment): the exact play operator, then
  /// the paper's observers and filters by `method` (adrc/sampled_controller.hpp; Implicit needs
  /// the exact sign and throws otherwise).
  class Discrete {
   public:
    Discrete(const PlayInverseAdrc& c, Scalar ts, SampledDiscretization method)
        : c_(c),
          ts_(ts),
          method_(method),
          zoh_(c.adrc_.filter_parameters(),
               (detail::require_positive("PlayInverseAdrc::discretize", "ts", detail::value_of(ts), "sample time [s]"),
                ts)),
          zoh_gamma_(c.adrc_.gamma_filter_parameters(), ts),
          filter_step_(GapFilter ? CriticalZoh(c.p_.gap_filter, detail::value_of(ts)) : CriticalZoh{}) {
      require_discretizable("PlayInverseAdrc::discretize", method, c.adrc_.phi());
      if (SlewLimited && detail::value_of(ts) > c.p_.crossing_time)
        detail::fail("PlayInverseAdrc::discretize", "ts", detail::value_of(ts), "sample time [s]",
                     "<= play_inverse.crossing_time (the Euler step of the slew-limited shift overshoots otherwise)");
    }
    SampledEval<Scalar, kStates> step(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                      const ReferenceSample<Scalar>& ref) const {
      const Scalar h = c_.half_gap_hat(z);
      const Scalar p = c_.play_update(z(kDeflection), y, h);
      Eigen::Matrix<Scalar, 8, 1> z8 = z.template head<8>();
      const SampledStep<Scalar> e = sampled_update(c_.adrc_, zoh_, method_, ts_, t, z8, y, ref, c_.model_input(p, y, h, ref, z), &zoh_gamma_);
      SampledEval<Scalar, kStates> s;
      s.u = e.ctrl.u;
      s.next.template head<8>() = z8;
      s.next(kDeflection) = p;
      s.next(kGapHat) = c_.next_gap_state(t, z, ts_, y);
      if constexpr (SlewLimited) s.next(kShift) = z(kShift) + ts_ * c_.shift_rate(e.ctrl.shift, z(kShift));
      if constexpr (GapFilter) {
        filter_step_.advance(z(kFilter), z(kFilter + 1), Scalar(y.y2), s.next(kFilter), s.next(kFilter + 1));
        filter_step_.advance(z(kFilter + 2), z(kFilter + 3), Scalar(y.y2 - y.y1), s.next(kFilter + 2), s.next(kFilter + 3));
      }
      return s;
    }
    /// The signals step() computes at t_k from z_k and y_k (p̂ after this sample's update).
    RecordedSignals<kSignals> signals(const Scalar& t, const State& z, const Measurement<Scalar>& y,
                                      const ReferenceSample<Scalar>& ref) const {
      const Scalar h = c_.half_gap_hat(z);
      const Scalar p = c_.play_update(z(kDeflection), y, h);
      return c_.record(c_.adrc_.law(t, z.template head<8>(), y, ref, c_.model_input(p, y, h, ref, z)), z, y, p, h);
    }
    SampledDiscretization discretization() const { return method_; }

   private:
    /// The exact (ZOH) step of χ̈ = a²·(u − χ) − 2a·χ̇ over ts with u held: with E = e^(−a·ts),
    /// χ' = E·((1 + a·ts)·χ + ts·χ̇) + (1 − E·(1 + a·ts))·u and χ̇' = E·(−a²·ts·χ + (1 − a·ts)·χ̇) + a²·ts·E·u.
    struct CriticalZoh {
      double a11 = 0, a12 = 0, a21 = 0, a22 = 0, b1 = 0, b2 = 0;
      CriticalZoh() = default;
      CriticalZoh(double a, double ts) {
        const double at = a * ts, E = std::exp(-at);
        a11 = E * (1.0 + at), a12 = E * ts, a21 = -E * a * a * ts, a22 = E * (1.0 - at);
        b1 = 1.0 - a11, b2 = a * a * ts * E;
      }
      void advance(const Scalar& x, const Scalar& v, const Scalar& u, Scalar& x_next, Scalar& v_next) const {
        x_next = Scalar(a11) * x + Scalar(a12) * v + Scalar(b1) * u;
        v_next = Scalar(a21) * x + Scalar(a22) * v + Scalar(b2) * u;
      }
    };
    PlayInverseAdrc c_;
    Scalar ts_;
    SampledDiscretization method_;
    DiscreteButterworthLowPass2<Scalar> zoh_, zoh_gamma_;  // the Ψ̃ filter's ZOH form, the Γ̃ filter's
    CriticalZoh filter_step_;                               // the deflection filter's (GapFilter only)
  };
  Discrete discretize(Scalar ts, SampledDiscretization method = SampledDiscretization::Euler) const {
    return Discrete(*this, ts, method);
  }

  /// The exact play operator of width 2h on Δx = y2 − y1, from the held value p [m] (h: the
  /// half-gap estimate, σ·d/2 when it is off).
  Scalar play_update(const Scalar& p, const Measurement<Scalar>& y, const Scalar& h) const {
    return play_step(p, Scalar(y.y2 - y.y1), h);
  }
  /// What the play model adds to the cascade at p̂ = p [m], measurements y and half gap h [m]:
  /// p̂, d̂/d and, with spring_model, ψm = −k2/m1·q̂, with gamma_residual, Γm = k2/m2·q̂ [m/s²],
  /// q̂ = clamp(Δx − p̂, −h, h), with residual_at_rest whether the reference ref moves, and while
  /// it does not, rest_hold's gate, rest_point and side_hysteresis's feedback (header comment).
  PlayModelInput<Scalar> model_input(const Scalar& p, const Measurement<Scalar>& y, const Scalar& h,
                                     const ReferenceSample<Scalar>& ref, const State& z) const {
    PlayModelInput<Scalar> m;
    const bool at_rest = detail::value_of(ref.rd) == 0.0 && detail::value_of(ref.rdd) == 0.0;
    if constexpr (SlewLimited) {
      m.shift_limited = true;
      m.shift_state = z(kShift);
      if (p_.side_hysteresis > 0.0 && at_rest)  // the Schmitt trigger's feedback θ·s̄/ĥ
        m.shift_feedback = Scalar(side_theta_) * z(kShift) / h;
    }
    m.omit_gamma = p_.residual_at_rest && !at_rest;
    m.rest_point = p_.rest_point && at_rest;
    if (p_.rest_hold > 0.0 && at_rest) m.demand_gate = rest_gate(Scalar(y.y2 + m2_b2_ * z(PaperAdrc<Scalar>::kX4Hat) - ref.r));
    m.deflection_hat = p;
    m.gap_scale = gap_ratio(h);
    m.deflection_limit = p_.deflection_limit;
    if (p_.spring_model || p_.gamma_residual) {
      const Scalar q = std::min(h, std::max(Scalar(-h), Scalar(y.y2 - y.y1 - p)));
      if (p_.spring_model) m.spring_correction = -k2_m1_ * q;
      if (p_.gamma_residual) m.gap_correction = k2_m2_ * q;
    }
    return m;
  }
  /// The hold's gate g [–] at m2's predicted rest error E [m] (header comment): 0 for |E| ≤ h,
  /// 1 for |E| ≥ 2h, 3s² − 2s³ with s = |E|/h − 1 in between; 1 when rest_hold is off.
  Scalar rest_gate(const Scalar& E) const {
    if (!(p_.rest_hold > 0.0)) return Scalar(1);
    using std::abs;
    const Scalar s = abs(E) / Scalar(p_.rest_hold) - Scalar(1);
    if (s <= Scalar(0)) return Scalar(0);
    if (s >= Scalar(1)) return Scalar(1);
    return s * s * (Scalar(3) - Scalar(2) * s);
  }
  /// v [m/s] of the slew-limited crossing, √(a·σ·d)/2 (header comment; 0 when off).
  double crossing_speed() const { return crossing_speed_; }
  /// ds̄/dt [m/s] toward the inverse's shift s [m] from s̄ [m] (header comment).
  Scalar shift_rate(const Scalar& s, const Scalar& sbar) const {
    using std::tanh;
    return Scalar(crossing_speed_) * tanh((s - sbar) / Scalar(crossing_lag_));
  }
  /// z9 one sample of ts [s] after t [s]: an explicit Euler step of dĥ/dt, clamped (header comment).
  Scalar next_gap_state(const Scalar& t, const State& z, const Scalar& ts, const Measurement<Scalar>& y) const {
    if (!(p_.gap_rate > 0.0)) return z(kGapHat);
    return clamp_gap_state(Scalar(z(kGapHat) + Scalar(ts * gap_rate(t, z, y))));
  }

 private:
  static void check_form(const PlayInverseParameters& p) {
    if (SlewLimited && !(p.crossing_accel > 0.0))
      detail::fail("PlayInverseAdrc", "crossing_accel", p.crossing_accel,
                   "acceleration of the slew-limited crossing [m/s^2]", "> 0 in the slew-limited form (11 states)");
    if (!SlewLimited && p.crossing_accel > 0.0)
      detail::fail("PlayInverseAdrc", "crossing_accel", p.crossing_accel,
                   "acceleration of the slew-limited crossing [m/s^2]",
                   "0 in the 10-state form (use PlayInverseAdrc<Scalar, true>)");
    if (GapFilter && !(p.gap_filter > 0.0))
      detail::fail("PlayInverseAdrc", "gap_filter", p.gap_filter, "deflection-filter bandwidth of the gap estimate [1/s]",
                   "> 0 in the GapFilter form (4 more states)");
    if (!GapFilter && p.gap_filter > 0.0)
      detail::fail("PlayInverseAdrc", "gap_filter", p.gap_filter, "deflection-filter bandwidth of the gap estimate [1/s]",
                   "0 unless the form is GapFilter (PlayInverseAdrc<Scalar, SlewLimited, true>)");
  }
  /// χ̈ [m/s²] of the critically damped filter a²/(s + a)² at state (x, v) and input u (header comment).
  Scalar filter_accel(const Scalar& x, const Scalar& v, const Scalar& u) const {
    const Scalar a = Scalar(p_.gap_filter);
    return a * a * (u - x) - Scalar(2) * a * v;
  }
  static CompensationSchedule inner_schedule(const CompensationSchedule& s, const PlayInverseParameters& p) {
    s.validate();
    CompensationSchedule in = s;
    in.inverse_on = s.gamma_on;
    in.gamma_on = !p.gamma_residual          ? std::numeric_limits<double>::infinity()
                  : p.residual_with_inverse ? s.gamma_on
                                            : s.psi_on;
    return in;
  }
  /// d̂/d for the cascade's inverse amplitude (ControllerInput::gap_scale), from ĥ [m].
  Scalar gap_ratio(const Scalar& h) const { return h / nominal_half_gap_; }
  /// β·σ·d/2 [m]: the bound on z9 = ĥ − σ·d/2 (on z9 = ĥ − (1 − β)·σ·d/2 ∈ [0, 2β·σ·d/2] in the
  /// GapFilter form; d/2 in place of σ·d/2 there with gap_bound_nominal).
  Scalar gap_state_bound() const { return Scalar(p_.gap_bound) * bound_half_gap_; }
  Scalar clamp_gap_state(const Scalar& v) const {
    const Scalar b = gap_state_bound();
    if constexpr (GapFilter) return std::min(Scalar(Scalar(2) * b), std::max(Scalar(0), v));
    return std::min(b, std::max(Scalar(-b), v));
  }
  RecordedSignals<kSignals> record(const PaperAdrcLaw<Scalar>& l, const State& z, [[maybe_unused]] const Measurement<Scalar>& y,
                                   const Scalar& p, const Scalar& h) const {
    RecordedSignals<kSignals> r;
    r.x1r = detail::value_of(l.ctrl.x1r);
    using A = PaperAdrc<Scalar>;
    constexpr int order[6] = {A::kX3Hat, A::kX4Hat, A::kE3Hat, A::kE4Hat, A::kGamma, A::kPsi};  // signal_names()
    for (std::size_t i = 0; i < 6; ++i) r.values[i] = detail::value_of(z(order[i]));
    r.values[6] = detail::value_of(p);
    r.values[7] = detail::value_of(Scalar(2) * h);
    if constexpr (GapFilter) {
      const Scalar q = filtered_offset(z, y);
      r.values[8] = detail::value_of(q);
      r.values[9] = detail::value_of(Scalar(z(kFilter + 2) - q));
    }
    return r;
  }

  PlayInverseParameters p_;
  CompensationSchedule schedule_;
  ControllerGains<Scalar> gains_;  // as given (kp1, kd1 at outer_gap_ref when it is on); adrc_ has the scaled ones
  PaperAdrc<Scalar> adrc_;
  Scalar half_gap_;          // the model's half gap σ·d/2 [m] (the estimate's centre)
  Scalar bound_half_gap_;    // what β scales [m]: σ·d/2, or d/2 with gap_bound_nominal
  Scalar gap_start_;         // ĥ at z9 = 0 [m]: σ·d/2, or (1 − β)·bound_half_gap_ in the GapFilter form
  Scalar nominal_half_gap_;  // d/2 [m]
  Scalar m2_k2_, k2_m1_, k2_m2_, b2_k2_;  // nominal m2/k2 [s²] and b2/k2 [s] of q, k2/m1 [1/s²] of ψm
  Scalar m2_b2_;                          // nominal m2/b2 [s]: m2's coasting time (rest_hold)
  double crossing_speed_, crossing_lag_;  // v = √(a·σ·d)/2 [m/s] and v·Tf [m] of the slew-limited shift
  double side_theta_;                     // θ = (θ/w)·w [m] of the side hysteresis (0 when off)
};

}  // namespace adrc
