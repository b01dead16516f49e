#!/usr/bin/env bash
# Fair tuning rounds (docs/tuning.md, docs/improved.md): every controller gets the same
# objective, the same algorithm (COBYLA), the same budget (BUDGET, default 40 evaluations) and
# two parameters each (three with --third-param, below), starting from its rule's defaults, with
# boxes fixed before the round:
#   paper_adrc        gains.kp1 [50, 400] 1/s², filter.omega_c [5, 200] rad/s
#   ladrc             ladrc.omega_c [8, 40], ladrc.omega_ci [40, 200] rad/s
#   pid               pid.omega_c [8, 40], pid.omega_ci [40, 200] rad/s
#   backlash_inverse  gains.kp1 [50, 400] 1/s², backlash_inverse.width_ratio [0.01, 0.5] (w/d)
#   paper_alpha       the paper's controller with α·Γ̃: filter.gamma_scale [0, 1], filter.omega_c [5, 200]
#   play_inverse      the improved design: gains.kp1 [50, 400], play_inverse.width_ratio [0.01, 0.5]
#   play_inverse_st   the same with super-twisting observers (design 4), λ by the classic rule
#                     λ = 1.5·sqrt(L), c = 1.1·L (Levant) from each observer's c: λe = 4.523
#                     (c3 = 10), λx = 3.198 m^0.5/s (c6 = 5); the same two keys and boxes
# Two objectives (rounds):
#   default     the worst last-phase band over fig09_tracking_d0.01 and fig13_regulation_d0.01,
#               subject to max|u| <= 3 V in the band windows (the d = 10 mm simulation goals);
#               writes build/tune_round/
#   --all-runs  the worst last-phase band over all 8 runs (the 4 simulations and the 4
#               experiment emulations: one setting must serve them all), subject to
#               max|u| <= 10 V (the amplifier's limit); writes build/tune_round_all/
#   --u-max V   either round with the constraint max|u| <= V instead (the same for every
#               controller); writes <out>_u<V>/. `--all-runs --u-max 3` asks whether one setting
#               can serve all 8 runs within the 3 V of the fig09 and fig12_exp goals.
#   --command-limit V  every row told to keep its command within ±V instead of leaving it to
#               the amplifier's clip: gains.u_limit = V for the cascade rows (adrc/controller.hpp),
#               ladrc.u_limit and pid.u_limit = V for the baselines (their anti-windups); writes
#               <out>_cmd<V>/. `--all-runs --u-max 3 --command-limit 3` is the fair 3 V round.
#   --robust N  the robust objective instead (adrc-tune --robust N, seed 1, ±10 %): the p90 over
#               N seeded draws of all 8 plant parameters of the worst band, subject to the p90
#               of max|u| <= u_max; writes <out>_robust<N>/. N·(runs) simulations per
#               evaluation: `--all-runs --robust 20` takes ≈ 45 s per evaluation on 2 cores.
#   --algorithm A  every row with adrc-tune --algorithm A instead of COBYLA (e.g. direct, the
#               global DIRECT-L); writes <out>_<A>/
#   --third-param  every row tunes one more parameter (three each), the one its rule fixed that
#               shapes its outer loop, boxes fixed before the round (docs/tuning.md):
#                 cascade rows (paper_adrc, backlash_inverse, paper_alpha, play_inverse,
#                 play_inverse_st): gains.kd1 [1, 40] 1/s, the outer loop's damping term
#                 (the paper's 3.76, never tuned in the two-parameter rounds);
#                 ladrc: ladrc.omega_o [40, 400] rad/s, the outer ESO's bandwidth (its rule's
#                 5·ωc spans [40, 200] over ωc's box); pid: pid.n_filter [2, 40], the
#                 derivative filter's ratio N (its rule's 10); writes <out>_p3/
#   --model-gap  as --third-param, except that the two play-inverse rows tune the model gap
#               play_inverse.gap_scale σ [0.8, 1.3] (their gap model σ·d, adrc/play_inverse_adrc.hpp)
#               instead of kd1; writes <out>_p3gap/
#   --ts TS     the four emulations at the controller sample time TS [s] instead of 1e-5 s
#               (solver.ts = simulation.output_dt = TS), each row in the discretization
#               docs/sample_rate.md recommends there: sampled.discretization = implicit for the
#               rows with sliding-mode observers (paper_adrc, backlash_inverse, paper_alpha and
#               the play-inverse rows); LADRC and the PID keep their own (they have no switching
#               term; the layer variant row keeps the explicit scheme, which its boundary
#               layer regularizes, since the implicit one needs the exact sign). The
#               simulations keep their continuous controller. Writes <out>_ts<TS>/.
#               `--all-runs --third-param --ts 0.000884` is the round at the ECP's 0.884 ms.
#   --inner-rule  with --ts: every row with the paper's cascade (paper_adrc, backlash_inverse,
#               paper_alpha and the play-inverse rows) gets the inner gains kp2, kd2 of the
#               rule for that sample time on all 8 runs (adrc-sim --inner-gains-for-ts TS,
#               adrc::inner_gains_for_sample_time: ζ2 kept, ωn2 the least spectral radius of the
#               sampled inner loop; docs/sample_rate.md). LADRC and the PID tune their inner
#               bandwidth already. Writes <out>_ts<TS>_inner/.
#   --goals     with --all-runs: the objective is each run's band over its goal of issue 11
#               (adrc-tune --goal; docs/improved.md), the worst ratio over the runs [1], so a run
#               with a tight goal (1e-4 m) weighs as much as one with a loose one (5e-4 m):
#                 fig08, fig11, fig10_exp, fig11_exp 1e-4 m; fig09, fig13 3e-4 m;
#                 fig12_exp, fig13_exp 5e-4 m
#               (the 3 V parts of fig09's and fig12_exp's goals are not in it: the constraint
#               stays one u_max for all runs). Writes <out>_goals/.
#   --stages    every row subject also to each compensation stage lowering the band on every run
#               of the round (adrc-tune --stages: the worst band_k/band_(k-1) - 1 over the runs'
#               phases <= 0; p90 over the draws with --robust), the issue's "each stage reduces
#               the error". Writes <out>_stages/.
#   --mc-ratio R  with --goals and --robust N: the objective is issue 11's goals as one number
#               (adrc-tune --mc-ratio R): the worst over the 8 runs of max(nominal band/goal,
#               p95 of the N draws' bands/(R·nominal band)) [1], so ≤ 1 means every band goal
#               met on the nominal plant and every Monte Carlo ratio goal (p95 ≤ R× nominal,
#               R = 2 in the issue) met over the draws; max|u| is the larger of the nominal runs'
#               and the draws' p90. (N + 1)·8 simulations per evaluation. Writes <out>_mc<R>/.
#   --recheck J  every row's best evaluated again at J copies perturbed in its last digits
#               (adrc-tune --recheck J, docs/tuning.md): the table adds each row's best and the
#               copies' range, which says how much of the best is the luck of its digits.
#   --copies J  every candidate of every row scored as the worst of it and J digit copies
#               (adrc-tune --copies J): J + 1 times the simulations, so that no row's best rests
#               on the luck of its digits. Writes <out>_copies<J>/.
#   --box KEY=LO:HI  every row of the round that tunes KEY searches it in [LO, HI] instead of the
#               box above (LO < HI, finite); a KEY that no row of the round tunes exits 2. For a
#               rule that reruns a row whose point ended on a bound (docs/improved.md, "The paper's
#               ADRC with kp1's box widened"). Writes <out>_box/.
#   --only C,…  only these rows (a subset of the controllers below, or the variant rows), e.g.
#               `--only play_inverse`
#   --out DIR   write the round to DIR instead of the name built from the options (which each
#               invocation replaces)
# Variant rows (only with --only; not part of the default rounds): the improved design with one
# of its model-based estimation options fixed on (docs/improved.md, "Model-based estimation"),
# tuned over play_inverse_st's keys and boxes:
#   play_inverse_st_spring   play_inverse.spring_model = true
#   play_inverse_st_slowres  play_inverse.gamma_residual = true, residual_filter_ratio = 0.1
#   play_inverse_st_spring_layer  the spring model on, and on the four emulations (only) the
#                            observers' switching regularized at the encoder's resolution:
#                            solver.switching = boundary_layer, solver.epsilon = that run's
#                            sampled.encoder_resolution (one count; docs/improved.md, "The
#                            observers on a quantized measurement")
#   play_inverse_st_spring_layer_slowres  play_inverse_st_spring_layer with the slow residual
#                            (gamma_residual = true, residual_filter_ratio = 0.1) as well
#   play_inverse_st_spring_layer_restres  play_inverse_st_spring_layer_slowres with the residual
#                            only while the reference is at rest (residual_at_rest = true)
#   play_inverse_st_spring_layer_lambda  play_inverse_st_spring_layer with the super-twisting
#                            gains tuned as well, from the rule's values: observer.lambda_e
#                            [0, 13.57] (0 to 3x the rule's 4.523) and observer.lambda_x
#                            [0, 9.594] m^0.5/s (0 to 3x 3.198); lambda = 0 is the paper's
#                            first-order observer. Two keys more than every other row, the
#                            same budget (docs/improved.md, "The super-twisting gains tuned")
#   play_inverse_st_spring_layer_restres_lambda  play_inverse_st_spring_layer_restres (design
#                            11) with the same two gains tuned, the same boxes
#   play_inverse_st_spring_layer_order1  play_inverse_st_spring_layer with both filters (34)
#                            first-order, filter.order = 1 (docs/improved.md, "A first-order
#                            filter"), the same keys and boxes
#   play_inverse_st_spring_layer_d18  design 18 (docs/improved.md): play_inverse_st_spring_layer
#                            with design 16's options (outer_gap_ref = 1 mm, deflection_limit =
#                            5 mm), the Γ residual at residual_filter_ratio = 0.3, and the
#                            slew-limited crossing (crossing_accel = 3.6 m/s², crossing_time =
#                            0.01 s), starting from design 16's rule start kp1 = 344.78,
#                            kd1 = 26, w/d = 0.03 (at d_ref = 1 mm) instead of the rule's
#                            defaults; the same keys and boxes. Meant for `--command-limit 3`.
#   play_inverse_st_spring_layer_d18_off  the same row without the slew-limited crossing
#                            (crossing_accel = 0): design 18's ablation, the same start
#   play_inverse_st_spring_layer_d18_shape  design 18 with its outer gains fixed at round D18's
#                            result (kp1 = 337.32, kd1 = 25.78 at d_ref = 1 mm) and the three keys
#                            that shape the crossing tuned instead: play_inverse.width_ratio
#                            [0.01, 0.5] (the rows' box), play_inverse.gap_scale [0.8, 1.3] (the
#                            --model-gap box) and play_inverse.crossing_accel [0.9, 7.2] m/s² (a
#                            quarter to twice the rule's 3.6), from w/d = 0.01 (docs/improved.md,
#                            "Design 18's crossing shape": fig09's band is the inverse's width),
#                            σ = 1 and a = 3.6. Three keys, the same budget; --third-param does
#                            not change them. Meant for `--command-limit 3`.
#   play_inverse_st_spring_layer_d18_gapfilter  the d18_shape row with the deflection-filter gap
#                            estimate on at its rule (play_inverse.gap_rate = 1, gap_bound = 0.1,
#                            gap_filter = 50; adrc/play_inverse_adrc.hpp), the same three keys,
#                            boxes and budget, from w/d = 0.01, σ = 1 and a = 2.5 (the hand point
#                            of docs/improved.md, "A gap estimate from a deflection filter").
#                            Meant for `--command-limit 3`.
#   play_inverse_st_spring_layer_d18_gapfast  the d18_gapfilter row with the estimate's rise rate
#                            play_inverse.gap_rate = 100 1/s (= 2a: the envelope follows q_f's peaks
#                            in a brief contact instead of averaging them; chosen from hand points
#                            at γ = 1, 10, 30, 100, 1000, docs/improved.md, "A faster envelope"),
#                            the same three keys, boxes and budget, from round D18-gapfilter's
#                            best (w/d, σ, a at full precision). Meant for `--command-limit 3`.
#   play_inverse_st_spring_layer_d18_gapnominal  the d18_gapfast row with the estimate's start and
#                            cap about the nominal gap (play_inverse.gap_bound_nominal: (1 ∓ β)·d/2,
#                            the ±10 % range β's rule states, instead of (1 ∓ β)·σ·d/2, which with
#                            σ < 1 cuts the top of the Monte Carlo's range of d; docs/improved.md),
#                            the same three keys, boxes and budget, from round D18-gapfast's best
#                            (w/d, σ, a at full precision). Meant for `--command-limit 3`.
#   play_inverse_st_spring_layer_d18_gapnominal_from_best  the d18_gapnominal row from round
#                            D18-gapnominal's best (w/d, σ, a at full precision), the same three
#                            keys and boxes. Meant for `--command-limit 3 --robust 100` with
#                            BUDGET=20: the Monte Carlo's own 100 draws (seed 1), on which that
#                            best missed fig13's ratio (docs/improved.md, "Round
#                            D18-gapnominal on the 100 draws").
#   play_inverse_st_spring_layer_d18_residual_inverse  the d18_gapnominal_from_best row with the Γ
#                            residual entering (35) from the inverse's time
#                            (play_inverse.residual_with_inverse, design 24; docs/improved.md), the
#                            same start, keys and boxes. Meant for `--command-limit 3 --robust 100`
#                            with BUDGET=20, as that row.
#   play_inverse_st_spring_layer_d24_from_best  the d18_residual_inverse row from round D24's best
#                            (w/d, σ, a at the ten digits recorded in docs/improved.md), the same
#                            keys and boxes. Meant for `--command-limit 3 --robust 100` with
#                            BUDGET=20, as that row (docs/improved.md, "Round D24 continued");
#                            with `--robust 40 --copies 2 --box play_inverse.width_ratio=0.0044:0.5`
#                            and BUDGET=16 it is round D24 on the worst of its digits.
#   play_inverse_st_spring_layer_d24_copies_from_best  the same row from that round's best
#                            (w/d, σ, a at full precision, from its history.csv), the same keys;
#                            with `--robust 40 --copies 2`, BUDGET=16 and boxes of ±10 % about the
#                            start it is round D24-copies continued (docs/improved.md).
# and one variant of the LADRC row (docs/improved.md, "LADRC with the play inverse"):
#   ladrc_play_inverse       LADRC with the improved design's play model and inverse
#                            (controller.kind = ladrc_play_inverse, adrc/ladrc_play_inverse.hpp)
#                            at both rules' defaults, tuned over the ladrc row's two keys and
#                            boxes; with --third-param the inverse's play_inverse.width_ratio
#                            [0.01, 0.5] (the play-inverse rows' key and box) is its third, in
#                            place of the ladrc row's omega_o. --model-gap does not apply to it.
# Each controller's adrc-tune outputs and history.png go to <out>/<controller>/ (its per-evaluation
# lines, adrc-tune --progress, to <out>/<controller>/progress.txt as the round runs), the round's
# table to <out>/table.md, every tuned setting on every run of the round to <out>/per_run.md.
# A few minutes on 2 cores (the all-runs round ≈ 8 min).
set -euo pipefail
cd "$(dirname "$0")/.."
# The positive, finite number (a $3: voltage, sample time) that option $1 takes as $2 (printed),
# or exit 2 naming it.
positive_arg() {
  [ -n "${2-}" ] || { echo "tune_round.sh: $1 needs a $3" >&2; exit 2; }
  /usr/bin/python3 -c 'import math,sys; v=float(sys.argv[1]); sys.exit(0 if math.isfinite(v) and v > 0 else 1)' \
    "$2" 2>/dev/null || { echo "tune_round.sh: $1 must be a positive $3, not '$2'" >&2; exit 2; }
  echo "$2"
}
voltage_arg() { positive_arg "$1" "${2-}" voltage; }
build=1
all=0
u_override=
command_limit=
robust=0
third=0
model_gap=0
only=
out_override=
algorithm=cobyla
ts=
goals=0
stages=0
inner_rule=0
mc_ratio=
recheck=
copies=
boxes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --all-runs) all=1 ;;
    --third-param) third=1 ;;
    --goals) goals=1 ;;
    --stages) stages=1 ;;
    --inner-rule) inner_rule=1 ;;
    --model-gap) third=1; model_gap=1 ;;
    --u-max)
      u_override=$(voltage_arg "$@")
      shift
      ;;
    --command-limit)
      command_limit=$(voltage_arg "$@")
      shift
      ;;
    --robust)
      [ $# -ge 2 ] || { echo "tune_round.sh: --robust needs a number of draws" >&2; exit 2; }
      robust=$2
      shift
      [[ "$robust" =~ ^[1-9][0-9]*$ ]] || { echo "tune_round.sh: --robust must be a positive number of draws, not '$robust'" >&2; exit 2; }
      ;;
    --algorithm)
      [ $# -ge 2 ] || { echo "tune_round.sh: --algorithm needs a name" >&2; exit 2; }
      algorithm=$2
      shift
      case "$algorithm" in cobyla|bobyqa|neldermead|sbplx|direct) ;; *) echo "tune_round.sh: unknown algorithm '$algorithm' (cobyla, bobyqa, neldermead, sbplx, direct)" >&2; exit 2 ;; esac
      ;;
    --ts)
      ts=$(positive_arg "$1" "${2-}" "sample time [s]")
      /usr/bin/python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) <= 0.1 else 1)' "$ts" ||
        { echo "tune_round.sh: --ts must be a sample time in seconds (<= 0.1), not '$ts'" >&2; exit 2; }
      shift
      ;;
    --mc-ratio)
      mc_ratio=$(positive_arg "$1" "${2-}" "ratio")
      shift
      ;;
    --recheck | --copies)
      [ $# -ge 2 ] && [[ $2 =~ ^[1-9][0-9]*$ ]] ||
        { echo "tune_round.sh: $1 needs a positive number of copies, not '${2-}'" >&2; exit 2; }
      if [ "$1" = --recheck ]; then recheck=$2; else copies=$2; fi
      shift
      ;;
    --box)
      [ $# -ge 2 ] && [[ $2 =~ ^[a-z_0-9]+\.[a-z_0-9]+=[^:=]+:[^:=]+$ ]] ||
        { echo "tune_round.sh: --box needs KEY=LO:HI (e.g. gains.kp1=5:400), not '${2-}'" >&2; exit 2; }
      b=${2#*=}
      /usr/bin/python3 -c 'import math,sys; lo,hi=map(float,sys.argv[1:]); sys.exit(0 if math.isfinite(lo) and math.isfinite(hi) and lo < hi else 1)' \
        "${b%%:*}" "${b#*:}" 2>/dev/null ||
        { echo "tune_round.sh: --box $2: the bounds must be finite numbers with LO < HI" >&2; exit 2; }
      boxes+=("$2")
      shift
      ;;
    --only)
      [ $# -ge 2 ] || { echo "tune_round.sh: --only needs a comma-separated list of rows" >&2; exit 2; }
      only=$2
      shift
      ;;
    --out)
      [ $# -ge 2 ] && [ -n "$2" ] || { echo "tune_round.sh: --out needs a directory" >&2; exit 2; }
      out_override=$2
      shift
      ;;
    *) echo "tune_round.sh: unknown option $1 (use --no-build, --all-runs, --u-max V, --command-limit V, --robust N, --third-param, --model-gap, --algorithm A, --ts TS, --inner-rule, --goals, --stages, --mc-ratio R, --recheck J, --copies J, --box KEY=LO:HI, --only C,..., --out DIR)" >&2; exit 2 ;;
  esac
  shift
done
if [ "$build" = 1 ]; then
  ./scripts/install-deps.sh
  cmake --workflow --preset build >/dev/null
fi
budget=${BUDGET:-40}
if [ "$all" = 1 ]; then
  out=build/tune_round_all
  runs="fig08_tracking_d0.001 fig09_tracking_d0.01 fig11_regulation_d0.001 fig13_regulation_d0.01
        fig10_tracking_d0.001_exp fig11_regulation_d0.001_exp fig12_tracking_d0.01_exp fig13_regulation_d0.01_exp"
  u_max=10
else
  out=build/tune_round
  runs="fig09_tracking_d0.01 fig13_regulation_d0.01"
  u_max=3
fi
if [ -n "$u_override" ]; then
  u_max=$u_override
  out=${out}_u${u_max}
fi
[ -z "$command_limit" ] || out=${out}_cmd${command_limit}
[ "$third" = 0 ] || out=${out}_p3
[ "$model_gap" = 0 ] || out=${out}gap
if [ -n "$ts" ]; then
  [ "$all" = 1 ] || { echo "tune_round.sh: --ts applies only with --all-runs (the default round has no emulations)" >&2; exit 2; }
  out=${out}_ts${ts}
fi
if [ "$inner_rule" = 1 ]; then
  [ -n "$ts" ] || { echo "tune_round.sh: --inner-rule applies only with --ts (it is the inner gains' rule for a sample time)" >&2; exit 2; }
  out=${out}_inner
fi
goal_args=()
if [ "$goals" = 1 ]; then
  [ "$all" = 1 ] || { echo "tune_round.sh: --goals applies only with --all-runs (issue 11's goals are per run of the 8)" >&2; exit 2; }
  goal_args=(--goal fig08_tracking_d0.001=1e-4 --goal fig09_tracking_d0.01=3e-4 --goal fig11_regulation_d0.001=1e-4
    --goal fig13_regulation_d0.01=3e-4 --goal fig10_tracking_d0.001_exp=1e-4 --goal fig11_regulation_d0.001_exp=1e-4
    --goal fig12_tracking_d0.01_exp=5e-4 --goal fig13_regulation_d0.01_exp=5e-4)
  out=${out}_goals
fi
stage_args=()
if [ "$stages" = 1 ]; then
  stage_args=(--stages)
  out=${out}_stages
fi
robust_args=()
if [ "$robust" != 0 ]; then
  robust_args=(--robust "$robust" --seed 1)
  out=${out}_robust${robust}
fi
mc_args=()
if [ -n "$mc_ratio" ]; then
  [ "$goals" = 1 ] && [ "$robust" != 0 ] ||
    { echo "tune_round.sh: --mc-ratio applies only with --goals and --robust N (it compares the draws' p95 with each nominal band and each band with its goal)" >&2; exit 2; }
  mc_args=(--mc-ratio "$mc_ratio")
  out=${out}_mc${mc_ratio}
fi
digit_args=()
[ -z "$recheck" ] || digit_args=(--recheck "$recheck")
[ -z "$copies" ] || { digit_args+=(--copies "$copies"); out=${out}_copies${copies}; }
[ "$algorithm" = cobyla ] || out=${out}_${algorithm}
[ ${#boxes[@]} = 0 ] || out=${out}_box
[ -z "$out_override" ] || out=$out_override
controllers="paper_adrc ladrc pid backlash_inverse paper_alpha play_inverse play_inverse_st"
cascade_variants="play_inverse_st_spring play_inverse_st_slowres play_inverse_st_spring_layer play_inverse_st_spring_layer_slowres play_inverse_st_spring_layer_restres play_inverse_st_spring_layer_lambda play_inverse_st_spring_layer_restres_lambda play_inverse_st_spring_layer_order1 play_inverse_st_spring_layer_d18 play_inverse_st_spring_layer_d18_off play_inverse_st_spring_layer_d18_shape play_inverse_st_spring_layer_d18_gapfilter play_inverse_st_spring_layer_d18_gapfast play_inverse_st_spring_layer_d18_gapnominal play_inverse_st_spring_layer_d18_gapnominal_from_best play_inverse_st_spring_layer_d18_residual_inverse play_inverse_st_spring_layer_d24_from_best play_inverse_st_spring_layer_d24_copies_from_best"
variants="$cascade_variants ladrc_play_inverse"
if [ -n "$only" ]; then
  for c in ${only//,/ }; do
    [[ " $controllers $variants " == *" $c "* ]] || { echo "tune_round.sh: --only: unknown row '$c' (rows: $controllers; variant rows: $variants)" >&2; exit 2; }
  done
  controllers=${only//,/ }
fi
sim=${ADRC_SIM:-build/src/adrc-sim}
tune=${ADRC_TUNE:-build/src/adrc-tune}
declare -A params=(
  [paper_adrc]="--param gains.kp1=50:400 --param filter.omega_c=5:200"
  [ladrc]="--param ladrc.omega_c=8:40 --param ladrc.omega_ci=40:200"
  [pid]="--param pid.omega_c=8:40 --param pid.omega_ci=40:200"
  [backlash_inverse]="--param gains.kp1=50:400 --param backlash_inverse.width_ratio=0.01:0.5"
  [paper_alpha]="--param filter.gamma_scale=0:1 --param filter.omega_c=5:200"
  [play_inverse]="--param gains.kp1=50:400 --param play_inverse.width_ratio=0.01:0.5"
  [play_inverse_st]="--param gains.kp1=50:400 --param play_inverse.width_ratio=0.01:0.5"
)
for c in $cascade_variants; do params[$c]=${params[play_inverse_st]}; done
params[ladrc_play_inverse]=${params[ladrc]}
if [ "$third" = 1 ]; then
  for c in paper_adrc backlash_inverse paper_alpha play_inverse play_inverse_st $cascade_variants; do
    if [ "$model_gap" = 1 ] && [[ $c == play_inverse* ]]; then
      params[$c]+=" --param play_inverse.gap_scale=0.8:1.3"
    else
      params[$c]+=" --param gains.kd1=1:40"
    fi
  done
  params[ladrc]+=" --param ladrc.omega_o=40:400"
  params[ladrc_play_inverse]+=" --param play_inverse.width_ratio=0.01:0.5"
  params[pid]+=" --param pid.n_filter=2:40"
fi
# design 18's crossing shape: its own three keys, with or without --third-param (header)
params[play_inverse_st_spring_layer_d18_shape]="--param play_inverse.width_ratio=0.01:0.5 --param play_inverse.gap_scale=0.8:1.3 --param play_inverse.crossing_accel=0.9:7.2"
for c in d18_gapfilter d18_gapfast d18_gapnominal d18_gapnominal_from_best d18_residual_inverse d24_from_best d24_copies_from_best; do  # the gap-filter rows: the same keys
  params[play_inverse_st_spring_layer_$c]=${params[play_inverse_st_spring_layer_d18_shape]}
done
for c in play_inverse_st_spring_layer_lambda play_inverse_st_spring_layer_restres_lambda; do
  params[$c]+=" --param observer.lambda_e=0:13.57 --param observer.lambda_x=0:9.594"
done
# --box: the rows that tune KEY get [LO, HI] for it.
for b in "${boxes[@]}"; do
  key=${b%%=*}
  found=0
  for c in $controllers; do
    new=
    for w in ${params[$c]}; do
      [[ $w == "$key="* ]] && { w=$b; found=1; }
      new+="${new:+ }$w"
    done
    params[$c]=$new
  done
  [ "$found" = 1 ] || { echo "tune_round.sh: --box: no row of this round tunes $key (rows: $controllers)" >&2; exit 2; }
done
rm -rf "$out"
mkdir -p "$out"
# Scenario edits of a row beyond its controller's rule (printed into its scenario files).
st_edits="--set observer.lambda_e=4.523 --set observer.lambda_x=3.198"
spring_edits="--set play_inverse.spring_model=true"
slowres_edits="--set play_inverse.gamma_residual=true --set play_inverse.residual_filter_ratio=0.1"
restres_edits="$slowres_edits --set play_inverse.residual_at_rest=true"
d18_edits="$st_edits $spring_edits --set play_inverse.gamma_residual=true --set play_inverse.residual_filter_ratio=0.3 --set play_inverse.outer_gap_ref=0.001 --set play_inverse.deflection_limit=0.005 --set play_inverse.crossing_accel=3.6 --set play_inverse.crossing_time=0.01 --set gains.kp1=344.78 --set gains.kd1=26 --set play_inverse.width_ratio=0.03"
# The gap-filter rows: round D18's gains and the estimate's filter and bound at its rule; each
# row adds its start and rise rate.
gapfilter_edits="$d18_edits --set gains.kp1=337.32 --set gains.kd1=25.78 --set play_inverse.gap_bound=0.1 --set play_inverse.gap_filter=50"
declare -A edits=(
  [play_inverse_st]="$st_edits"
  [play_inverse_st_spring]="$st_edits $spring_edits"
  [play_inverse_st_slowres]="$st_edits $slowres_edits"
  [play_inverse_st_spring_layer]="$st_edits $spring_edits"
  [play_inverse_st_spring_layer_slowres]="$st_edits $spring_edits $slowres_edits"
  [play_inverse_st_spring_layer_restres]="$st_edits $spring_edits $restres_edits"
  [play_inverse_st_spring_layer_lambda]="$st_edits $spring_edits"
  [play_inverse_st_spring_layer_restres_lambda]="$st_edits $spring_edits $restres_edits"
  [play_inverse_st_spring_layer_order1]="$st_edits $spring_edits --set filter.order=1"
  [play_inverse_st_spring_layer_d18]="$d18_edits"
  [play_inverse_st_spring_layer_d18_off]="$d18_edits --set play_inverse.crossing_accel=0"
  [play_inverse_st_spring_layer_d18_shape]="$d18_edits --set gains.kp1=337.32 --set gains.kd1=25.78 --set play_inverse.width_ratio=0.01"
  [play_inverse_st_spring_layer_d18_gapfilter]="$gapfilter_edits --set play_inverse.width_ratio=0.01 --set play_inverse.crossing_accel=2.5 --set play_inverse.gap_rate=1"
  [play_inverse_st_spring_layer_d18_gapfast]="$gapfilter_edits --set play_inverse.width_ratio=0.010448521011552808 --set play_inverse.gap_scale=0.9908411942802916 --set play_inverse.crossing_accel=2.9609910919395386 --set play_inverse.gap_rate=100"
  [play_inverse_st_spring_layer_d18_gapnominal]="$gapfilter_edits --set play_inverse.width_ratio=0.010448663198695748 --set play_inverse.gap_scale=0.9880114560213276 --set play_inverse.crossing_accel=2.970949441576333 --set play_inverse.gap_rate=100 --set play_inverse.gap_bound_nominal=true"
  [play_inverse_st_spring_layer_d18_gapnominal_from_best]="$gapfilter_edits --set play_inverse.width_ratio=0.01043571573101671 --set play_inverse.gap_scale=0.9781144695461577 --set play_inverse.crossing_accel=3.349157776039073 --set play_inverse.gap_rate=100 --set play_inverse.gap_bound_nominal=true"
)
# Design 24's row: the row before it with the Γ residual from the inverse's time.
edits[play_inverse_st_spring_layer_d18_residual_inverse]="${edits[play_inverse_st_spring_layer_d18_gapnominal_from_best]} --set play_inverse.residual_with_inverse=true"
# Round D24's best, from the row it was found by.
edits[play_inverse_st_spring_layer_d24_from_best]="${edits[play_inverse_st_spring_layer_d18_residual_inverse]} --set play_inverse.width_ratio=0.01041882338 --set play_inverse.gap_scale=0.9757848106 --set play_inverse.crossing_accel=3.978553181"
edits[play_inverse_st_spring_layer_d24_copies_from_best]="${edits[play_inverse_st_spring_layer_d18_residual_inverse]} --set play_inverse.width_ratio=0.010408724082275672 --set play_inverse.gap_scale=1.1060751694031774 --set play_inverse.crossing_accel=4.0741777228159997"
# Edits of one run of a row (after the row's): on the emulations, --ts's sample time and
# discretization, and the layer variants' one-count boundary layer.
run_edits() {
  local c=$1 r=$2
  if [ -n "$ts" ] && [[ $r == *_exp ]]; then
    echo "--set solver.ts=$ts --set simulation.output_dt=$ts"
    # The implicit scheme discretizes the exact sign; the layer rows regularize it instead and
    # keep the explicit Euler.
    case "$c" in ladrc | pid | ladrc_play_inverse | play_inverse_st_spring_layer*) ;; *) echo "--set sampled.discretization=implicit" ;; esac
  fi
  if [[ $c == play_inverse_st_spring_layer* ]] && [[ $r == *_exp ]]; then
    local eps
    eps=$("$sim" --print-scenario "$r" --controller play_inverse |
      /usr/bin/python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["sampled"]["encoder_resolution"]))')
    echo "--set solver.switching=boundary_layer --set solver.epsilon=$eps"
  fi
}
{
  q=; [ "$robust" != 0 ] && q="p90 over $robust draws of "
  f="worst band [m]"; [ "$goals" = 1 ] && f="worst band/goal [1]"
  [ -n "$mc_ratio" ] && { q=; f="worst of band/goal and p95 over $robust draws/($mc_ratio·band) [1]"; }
  sc=; sl=; [ "$stages" = 1 ] && { sc=" tuned: ${q}worst stage change [1] |"; sl="---|"; }
  echo "| controller | start: ${q}$f | start: ${q}max abs u band [V] | tuned: ${q}$f | tuned: ${q}max abs u band [V] |$sc evaluations (failed) | tuned parameters |"
  echo "|---|---|---|---|---|---|---|$sl"
} >"$out/table.md"
for c in $controllers; do
  d="$out/$c"
  mkdir -p "$d"
  kind=$c
  [ "$c" = paper_alpha ] && kind=paper_adrc
  [[ $c == play_inverse_st* ]] && kind=play_inverse
  limit_edit=
  if [ -n "$command_limit" ]; then
    case "$kind" in
      ladrc | pid) limit_edit="--set $kind.u_limit=$command_limit" ;;
      ladrc_play_inverse) limit_edit="--set ladrc.u_limit=$command_limit" ;;
      *) limit_edit="--set gains.u_limit=$command_limit" ;;
    esac
  fi
  inner_edit=()
  if [ "$inner_rule" = 1 ]; then
    case "$kind" in ladrc | pid | ladrc_play_inverse) ;; *) inner_edit=(--inner-gains-for-ts "$ts") ;; esac
  fi
  files=()
  for r in $runs; do
    # shellcheck disable=SC2086,SC2046
    "$sim" --print-scenario "$r" --controller "$kind" "${inner_edit[@]}" ${edits[$c]:-} $limit_edit $(run_edits "$c" "$r") >"$d/$r.json"
    files+=("$d/$r.json")
  done
  echo "tune_round: $c"
  rc=0
  # shellcheck disable=SC2086
  "$tune" "${files[@]}" ${params[$c]} --u-max "$u_max" --budget "$budget" --algorithm "$algorithm" "${goal_args[@]}" "${stage_args[@]}" "${robust_args[@]}" "${mc_args[@]}" "${digit_args[@]}" --progress --out "$d" >"$d/log.txt" 2>"$d/progress.txt" || rc=$?
  # The per-evaluation lines stay in progress.txt (tail -f it during a long round); anything
  # else the tuner said on stderr (an error, "no candidate met the constraints") is passed on.
  grep -v '^adrc-tune: evaluation ' "$d/progress.txt" >&2 || true
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || { cat "$d/log.txt"; exit "$rc"; }
  /usr/bin/python3 scripts/tune_plot.py "$d" >/dev/null
  /usr/bin/python3 - "$d" "$c" "$u_max" >>"$out/table.md" <<'PY'
import json, sys
d, c, u_max = sys.argv[1], sys.argv[2], float(sys.argv[3])
s = json.load(open(f"{d}/summary.json"))
ps = ", ".join(f"{p['key']} = {p['best']:.4g} {p['unit']}" for p in s["parameters"])
st, b = s["start"], s["best"]
stage = f" {b['stage_constraint']:+.3g} |" if "stage_constraint" in b else ""
print(f"| {c} | {st['objective']:.3g} | {st['constraint'] + u_max:.3g} | {b['objective']:.3g}{'' if b['feasible'] else ' (infeasible)'} | "
      f"{b['constraint'] + u_max:.3g} |{stage} {s['evaluations']} ({s['failed_candidates']}) | {ps} |")
PY
done
if [ -n "$recheck" ]; then  # each row's best in its last digits (adrc-tune --recheck)
  echo >>"$out/table.md"
  for c in $controllers; do
    /usr/bin/python3 - "$out/$c/summary.json" "$c" >>"$out/table.md" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r, b = s["recheck"], s["best"]["objective"]
print(f"- {sys.argv[2]}: best {b:.4g}; {r['copies']} copies perturbed by ±k·{r['relative_step']:g}: "
      f"{r['min_objective']:.4g} to {r['max_objective']:.4g} ({r['feasible']} feasible)")
PY
  done
fi
cat "$out/table.md"
# Every tuned setting on every run of the round, one row per controller: the last phase's band
# and max|u| in its band window (<out>/per_run.md).
for c in $controllers; do
  mkdir -p "$out/$c/runs"
  for f in "$out/$c"/best/*.json; do "$sim" "$f" --out "$out/$c/runs" >/dev/null & done
  wait
done
/usr/bin/python3 - "$out" "$controllers" $runs >"$out/per_run.md" <<'PY'
import json, sys
out, controllers, runs = sys.argv[1], sys.argv[2].split(), sys.argv[3:]
print("| controller (tuned) | " + " | ".join(runs) + " |")
print("|---|" + "---|" * len(runs))
for c in controllers:
    cells = []
    for r in runs:
        p = json.load(open(f"{out}/{c}/runs/{r}.json"))["phases"][-1]
        cells.append(f"{p['max_abs_e1']:.3g} ({p['max_abs_u_band']:.2g} V)")
    print(f"| {c} | " + " | ".join(cells) + " |")
PY
cat "$out/per_run.md"
