#!/usr/bin/env bash
# scripts/tune_round.sh's options, without running a tuner: bad values of --ts exit 2 naming the
# option; the scenario files a round hands to adrc-tune carry the edits its options promise — with
# --ts the four emulations (only) at that sample time, the rows with sliding-mode observers in
# the implicit discretization and LADRC not; the layer variant row's emulations (only) with the
# boundary layer at their own encoder resolution and every run with the spring model, every layer
# row from Levant's super-twisting gains, and the two lambda rows' two extra parameters. The tuner
# is replaced by `false`, so the script stops (exit 1) after writing the first row's files; for
# --goals by a stand-in that records its arguments.
# usage: tune_round_test.sh SCRIPT ADRC_SIM WORKDIR
set -u
script=$1
sim=$2
work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# expect_error MESSAGE ARGS...: exit 2 and MESSAGE on stderr.
expect_error() {
  local msg=$1 err rc
  shift
  err=$(ADRC_SIM="$sim" ADRC_TUNE=false bash "$script" --no-build "$@" 2>&1 >/dev/null)
  rc=$?
  [[ $rc == 2 ]] || fail "$* exited $rc, not 2"
  [[ $err == *"$msg"* ]] || fail "$*: message '$err' lacks '$msg'"
}
expect_error "--ts needs a sample time [s]" --all-runs --ts
expect_error "--ts must be a positive sample time [s], not 'abc'" --all-runs --ts abc
expect_error "--ts must be a positive sample time [s], not '-0.001'" --all-runs --ts -0.001
expect_error "--ts must be a sample time in seconds (<= 0.1), not '1'" --all-runs --ts 1
expect_error "--ts applies only with --all-runs" --ts 0.001
expect_error "--only: unknown row 'nope'" --all-runs --only nope
expect_error "--inner-rule applies only with --ts" --all-runs --inner-rule
# write_round ROW ARGS...: the row's scenario files under $work/<ROW><suffix>/ROW/.
write_round() {
  local row=$1 out=$2
  shift 2
  ADRC_SIM="$sim" ADRC_TUNE=false bash "$script" --no-build --all-runs --only "$row" --out "$work/$out" "$@" \
    >/dev/null 2>&1
  [[ $? == 1 ]] || fail "$row $*: expected the stand-in tuner's exit 1"
}
write_round paper_adrc ts_paper --ts 0.000884
write_round ladrc ts_ladrc --ts 0.000884
write_round play_inverse_st_spring_layer layer
write_round play_inverse_st_spring_layer layer_ts --ts 0.000884
write_round play_inverse_st_spring_layer_slowres layer_slowres
write_round play_inverse_st_spring_layer_restres layer_restres
write_round play_inverse_st_spring_layer_lambda layer_lambda
write_round play_inverse_st_spring_layer_restres_lambda layer_restres_lambda
write_round play_inverse_st_spring_layer_order1 layer_order1
write_round paper_adrc ts_inner_paper --ts 0.00442 --inner-rule
write_round play_inverse_st_spring_layer ts_inner_layer --ts 0.00442 --inner-rule
write_round ladrc ts_inner_ladrc --ts 0.00442 --inner-rule
check=$(/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
runs = ["fig08_tracking_d0.001", "fig09_tracking_d0.01", "fig11_regulation_d0.001", "fig13_regulation_d0.01",
        "fig10_tracking_d0.001_exp", "fig11_regulation_d0.001_exp", "fig12_tracking_d0.01_exp", "fig13_regulation_d0.01_exp"]
bad = []
def get(f):
    try:
        return json.load(open(f))
    except Exception as e:
        bad.append(f"{f}: {e}")
        return None
for row, out in (("paper_adrc", "ts_paper"), ("ladrc", "ts_ladrc")):
    for r in runs:
        s = get(f"{w}/{out}/{row}/{r}.json")
        if s is None:
            continue
        if r.endswith("_exp"):
            if s["solver"]["ts"] != 0.000884 or s["simulation"]["output_dt"] != 0.000884:
                bad.append(f"{row} {r}: ts {s['solver']['ts']}, output_dt {s['simulation']['output_dt']}")
            # LADRC's files carry no discretization key (it does not apply to it).
            want = "implicit" if row == "paper_adrc" else None
            got = s["sampled"].get("discretization")
            if got != want:
                bad.append(f"{row} {r}: discretization {got}, want {want}")
        elif s["solver"]["kind"] != "cvode" or "ts" in s["solver"]:
            bad.append(f"{row} {r}: a simulation was changed: {s['solver']}")
for row, out, slow, rest in (("play_inverse_st_spring_layer", "layer", False, False),
                             ("play_inverse_st_spring_layer_slowres", "layer_slowres", True, False),
                             ("play_inverse_st_spring_layer_restres", "layer_restres", True, True),
                             ("play_inverse_st_spring_layer_lambda", "layer_lambda", False, False),
                             ("play_inverse_st_spring_layer_restres_lambda", "layer_restres_lambda", True, True),
                             ("play_inverse_st_spring_layer_order1", "layer_order1", False, False)):
  for r in runs:
    s = get(f"{w}/{out}/{row}/{r}.json")
    if s is None:
        continue
    # Only the first-order row changes the filters' order (a file at the default omits nothing: the
    # key is printed with its value).
    order = s["filter"]["order"]
    if order != (1 if row.endswith("_order1") else 2):
        bad.append(f"{out} {r}: filter.order {order}")
    if s["play_inverse"]["spring_model"] is not True:
        bad.append(f"{out} {r}: spring model off")
    # Every layer row starts from the rule's super-twisting gains (Levant: 1.5*sqrt(c/1.1), c3 = 10, c6 = 5).
    lam = (s["observer"]["lambda_e"], s["observer"]["lambda_x"])
    if lam != (4.523, 3.198):
        bad.append(f"{out} {r}: lambda_e, lambda_x {lam}, not the rule's (4.523, 3.198)")
    pi = s["play_inverse"]
    if (pi.get("gamma_residual", False), pi.get("residual_filter_ratio", 1.0)) != ((True, 0.1) if slow else (False, 1.0)):
        bad.append(f"{out} {r}: gamma_residual {pi.get('gamma_residual')}, ratio {pi.get('residual_filter_ratio')}")
    if pi.get("residual_at_rest", False) != rest:
        bad.append(f"{out} {r}: residual_at_rest {pi.get('residual_at_rest')}")
    sw = s["solver"]["switching"]
    if r.endswith("_exp"):
        eps = s["solver"].get("epsilon")
        if sw != "boundary_layer" or eps != s["sampled"]["encoder_resolution"] or not eps:
            bad.append(f"{out} {r}: switching {sw}, epsilon {eps}, encoder {s['sampled']['encoder_resolution']}")
        if s["solver"]["ts"] != 1e-05:
            bad.append(f"{out} {r}: ts changed without --ts")
    elif sw != "tanh" or s["solver"]["epsilon"] != 1e-05:
        bad.append(f"{out} {r}: a simulation's switching changed: {sw}, {s['solver']['epsilon']}")
# With --ts the layer row keeps the explicit scheme (the implicit one needs the exact sign).
for r in runs[4:]:
    s = get(f"{w}/layer_ts/play_inverse_st_spring_layer/{r}.json")
    if s is None:
        continue
    if s["solver"]["ts"] != 0.000884 or s["sampled"].get("discretization") == "implicit" or s["solver"]["switching"] != "boundary_layer":
        bad.append(f"layer --ts {r}: ts {s['solver']['ts']}, {s['sampled'].get('discretization')}, {s['solver']['switching']}")
# --inner-rule: the cascade rows' inner gains on all 8 runs, simulations included, from the rule
# for 4.42 ms (ζ2 of the paper's gains kept, ωn2 below the continuous rule's 89.1 rad/s; the
# paper's plant: (k1+k2)/m1 = 406.65, b1/m1 = 3.531); the outer gains as without it; LADRC untouched.
import math
for row, out in (("paper_adrc", "ts_inner_paper"), ("play_inverse_st_spring_layer", "ts_inner_layer")):
    for r in runs:
        s = get(f"{w}/{out}/{row}/{r}.json")
        if s is None:
            continue
        g = s["gains"]
        wn = math.sqrt(406.6530612 + g["kp2"])
        zeta = (3.530612245 + g["kd2"]) / (2 * wn)
        if not (40 < wn < 89.1 and abs(zeta - 1.0001) < 2e-4):
            bad.append(f"--inner-rule {row} {r}: kp2 {g['kp2']}, kd2 {g['kd2']} (wn {wn}, zeta {zeta})")
        if g["kp1"] != 158.8 or g["kd1"] != 3.76:
            bad.append(f"--inner-rule {row} {r}: outer gains changed: {g}")
for r in runs:
    s = get(f"{w}/ts_inner_ladrc/ladrc/{r}.json")
    if s is not None and "gains" in s:
        bad.append(f"--inner-rule ladrc {r}: has gains {s['gains']}")
print("\n".join(bad) if bad else "ok")
PY
)
[[ $check == ok ]] || fail "scenario files: ${check:-the checker crashed}"
# --goals: only with --all-runs; adrc-tune gets one --goal per run, the goals of issue 11's table
# (typed here from the issue, not from the script).
expect_error "--goals applies only with --all-runs" --goals
printf '#!/usr/bin/env bash\nprintf "%%s\\n" "$@" >"%s/tuner_args.txt"\nexit 1\n' "$work" >"$work/record_tuner.sh"
chmod +x "$work/record_tuner.sh"
ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --goals --only ladrc \
  --out "$work/goals" >/dev/null 2>&1
got=$(grep -A1 -x -e --goal "$work/tuner_args.txt" 2>/dev/null | grep -v -x -e --goal -e -- | sort | tr '\n' ' ')
want="fig08_tracking_d0.001=1e-4 fig09_tracking_d0.01=3e-4 fig10_tracking_d0.001_exp=1e-4 fig11_regulation_d0.001=1e-4 \
fig11_regulation_d0.001_exp=1e-4 fig12_tracking_d0.01_exp=5e-4 fig13_regulation_d0.01=3e-4 fig13_regulation_d0.01_exp=5e-4 "
[[ $got == "$want" ]] || fail "--goals handed the tuner '$got', want '$want'"
grep -q "worst band/goal \[1\]" "$work/goals/table.md" 2>/dev/null || fail "--goals: the table does not say band/goal"
# The two lambda rows hand the tuner the super-twisting gains with the boxes 0 to 3x the rule's
# values, on top of the three keys of --third-param; the other layer rows do not.
for row in play_inverse_st_spring_layer_lambda play_inverse_st_spring_layer_restres_lambda play_inverse_st_spring_layer; do
  rm -f "$work/tuner_args.txt"
  ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --third-param --only "$row" \
    --out "$work/params_$row" >/dev/null 2>&1
  got=$(grep -A1 -x -e --param "$work/tuner_args.txt" 2>/dev/null | grep -v -x -e --param -e -- | sort | tr '\n' ' ')
  want="gains.kd1=1:40 gains.kp1=50:400 play_inverse.width_ratio=0.01:0.5"
  [[ $row == *_lambda ]] && want+=" observer.lambda_e=0:13.57 observer.lambda_x=0:9.594"
  want=$(tr ' ' '\n' <<<"$want" | sort | tr '\n' ' ')
  [[ $got == "$want" ]] || fail "$row handed the tuner the parameters '$got', want '$want'"
done
# The rows at round D18's gains: the crossing-shape row's three keys and boxes with or without
# --third-param, and its files at those gains with the slew limit on, from w/d = 0.01; the
# gap-filter row the same keys and boxes, its files with the deflection-filter estimate at its
# rule and the start a = 2.5; the fast-envelope row its files at gap_rate = 100.
# check_d18_row ROW TAG THIRD CONDITION (a Python expression in s, p).
check_d18_row() {
  local row=$1 tag=$2 third=$3 cond=$4
  rm -f "$work/tuner_args.txt"
  ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs $third --command-limit 3 \
    --only "$row" --out "$work/$tag$third" >/dev/null 2>&1
  got=$(grep -A1 -x -e --param "$work/tuner_args.txt" 2>/dev/null | grep -v -x -e --param -e -- | sort | tr '\n' ' ')
  want="play_inverse.crossing_accel=0.9:7.2 play_inverse.gap_scale=0.8:1.3 play_inverse.width_ratio=0.01:0.5 "
  [[ $got == "$want" ]] || fail "$row $third handed the tuner '$got', want '$want'"
  for f in "$work/$tag$third/$row"/fig*.json; do
    /usr/bin/python3 - "$f" "$cond" <<'PY' || fail "$row $third: $f"
import json, sys
s = json.load(open(sys.argv[1]))
p = s["play_inverse"]
ok = s["gains"]["kp1"] == 337.32 and s["gains"]["kd1"] == 25.78 and s["gains"]["u_limit"] == 3
ok = ok and eval(sys.argv[2])
sys.exit(0 if ok else 1)
PY
  done
  ls "$work/$tag$third/$row"/fig*.json >/dev/null 2>&1 || fail "$row $third wrote no files"
}
for third in "" --third-param; do
  check_d18_row play_inverse_st_spring_layer_d18_shape shape "$third" \
    'p["width_ratio"] == 0.01 and p["gap_scale"] == 1 and p["crossing_accel"] == 3.6 and p["gap_rate"] == 0'
done
check_d18_row play_inverse_st_spring_layer_d18_gapfilter gapfilter "" \
  'p["width_ratio"] == 0.01 and p["gap_scale"] == 1 and p["crossing_accel"] == 2.5 and p["gap_rate"] == 1 and p["gap_bound"] == 0.1 and p["gap_filter"] == 50 and p["gamma_residual"]'
# The fast-envelope row: the gap-filter row at gap_rate = 100, from round D18-gapfilter's best.
check_d18_row play_inverse_st_spring_layer_d18_gapfast gapfast "" \
  'abs(p["width_ratio"] - 0.010448521) < 1e-9 and abs(p["gap_scale"] - 0.99084119) < 1e-8 and abs(p["crossing_accel"] - 2.96099109) < 1e-8 and p["gap_rate"] == 100 and p["gap_bound"] == 0.1 and p["gap_filter"] == 50 and p["gamma_residual"]'
# The nominal-bound row: the fast-envelope row with gap_bound_nominal, from round D18-gapfast's best.
check_d18_row play_inverse_st_spring_layer_d18_gapnominal gapnominal "" \
  'abs(p["width_ratio"] - 0.0104486632) < 1e-9 and abs(p["gap_scale"] - 0.98801146) < 1e-8 and abs(p["crossing_accel"] - 2.97094944) < 1e-8 and p["gap_rate"] == 100 and p["gap_bound"] == 0.1 and p["gap_filter"] == 50 and p["gamma_residual"] and p["gap_bound_nominal"] is True'
# The second nominal-bound row: the same, from round D18-gapnominal's best.
check_d18_row play_inverse_st_spring_layer_d18_gapnominal_from_best gapnominal_from_best "" \
  'abs(p["width_ratio"] - 0.0104357157) < 1e-9 and abs(p["gap_scale"] - 0.97811447) < 1e-8 and abs(p["crossing_accel"] - 3.34915778) < 1e-8 and p["gap_rate"] == 100 and p["gap_bound"] == 0.1 and p["gap_filter"] == 50 and p["gamma_residual"] and p["gap_bound_nominal"] is True'
# Design 24's row: the same, with the Γ residual from the inverse's time.
check_d18_row play_inverse_st_spring_layer_d18_residual_inverse residual_inverse "" \
  'abs(p["width_ratio"] - 0.0104357157) < 1e-9 and abs(p["gap_scale"] - 0.97811447) < 1e-8 and abs(p["crossing_accel"] - 3.34915778) < 1e-8 and p["gap_rate"] == 100 and p["gap_bound"] == 0.1 and p["gap_filter"] == 50 and p["gamma_residual"] and p["gap_bound_nominal"] is True and p["residual_with_inverse"] is True'
# The row from round D24's best: design 24's row at that point's ten digits.
check_d18_row play_inverse_st_spring_layer_d24_from_best d24_from_best "" \
  'p["width_ratio"] == 0.01041882338 and p["gap_scale"] == 0.9757848106 and p["crossing_accel"] == 3.978553181 and p["gap_rate"] == 100 and p["gap_bound"] == 0.1 and p["gap_filter"] == 50 and p["gamma_residual"] and p["gap_bound_nominal"] is True and p["residual_with_inverse"] is True'
# The row from round D24-copies' best: the same row at that point's full precision.
check_d18_row play_inverse_st_spring_layer_d24_copies_from_best d24_copies_from_best "" \
  'p["width_ratio"] == 0.010408724082275672 and p["gap_scale"] == 1.1060751694031774 and p["crossing_accel"] == 4.0741777228159997 and p["gap_rate"] == 100 and p["gap_bound"] == 0.1 and p["gap_filter"] == 50 and p["gamma_residual"] and p["gap_bound_nominal"] is True and p["residual_with_inverse"] is True'
# --recheck J: handed to the tuner; refused unless a positive count.
rm -f "$work/tuner_args.txt"
ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --recheck 4 --only ladrc \
  --out "$work/recheck" >/dev/null 2>&1
got=$(grep -A1 -x -e --recheck "$work/tuner_args.txt" 2>/dev/null | tr '\n' ' ')
[[ $got == "--recheck 4 " ]] || fail "--recheck handed the tuner '$got'"
rm -f "$work/tuner_args.txt"
ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --copies 2 --only ladrc \
  --out "$work/copies" >/dev/null 2>&1
got=$(grep -A1 -x -e --copies "$work/tuner_args.txt" 2>/dev/null | tr '\n' ' ')
[[ $got == "--copies 2 " ]] || fail "--copies handed the tuner '$got'"
expect_error "--copies needs a positive number of copies, not 'x'" --all-runs --copies x
expect_error "--recheck needs a positive number of copies, not '0'" --all-runs --recheck 0
expect_error "--recheck needs a positive number of copies, not ''" --all-runs --recheck
# The LADRC-with-inverse row: the ladrc row's two keys and boxes, with --third-param the inverse's
# width in place of omega_o; every run's file of kind ladrc_play_inverse at LADRC's rule (the
# emulations told the 10 V limit), the emulations without a discretization edit under --ts.
for third in "" --third-param; do
  rm -f "$work/tuner_args.txt"
  ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs $third --only ladrc_play_inverse \
    --ts 0.000884 --out "$work/ladrc_inv$third" >/dev/null 2>&1
  got=$(grep -A1 -x -e --param "$work/tuner_args.txt" 2>/dev/null | grep -v -x -e --param -e -- | sort | tr '\n' ' ')
  want="ladrc.omega_c=8:40 ladrc.omega_ci=40:200 "
  [[ -n $third ]] && want="ladrc.omega_c=8:40 ladrc.omega_ci=40:200 play_inverse.width_ratio=0.01:0.5 "
  [[ $got == "$want" ]] || fail "ladrc_play_inverse $third handed the tuner '$got', want '$want'"
  for f in "$work/ladrc_inv$third"/ladrc_play_inverse/fig*.json; do
    /usr/bin/python3 - "$f" <<'PY' || fail "ladrc_play_inverse $third: $f"
import json, sys
f = sys.argv[1]
s = json.load(open(f))
c = s["controller"]
ok = c["kind"] == "ladrc_play_inverse" and abs(s["ladrc"]["omega_c"] - 17.821221012246802) < 1e-9
if f.endswith("_exp.json"):
    ok = ok and s["ladrc"]["u_limit"] == 10 and s["solver"]["ts"] == 0.000884 and "discretization" not in s.get("sampled", {})
sys.exit(0 if ok else 1)
PY
  done
  ls "$work/ladrc_inv$third"/ladrc_play_inverse/fig*.json >/dev/null 2>&1 || fail "ladrc_play_inverse $third wrote no files"
done
# --mc-ratio: only with --goals and --robust; handed to the tuner after its goals and draws, and
# the table says what its objective is.
expect_error "--mc-ratio applies only with --goals and --robust N" --all-runs --goals --mc-ratio 2
expect_error "--mc-ratio applies only with --goals and --robust N" --all-runs --robust 3 --mc-ratio 2
expect_error "--mc-ratio must be a positive ratio, not '0'" --all-runs --goals --robust 3 --mc-ratio 0
rm -f "$work/tuner_args.txt"
ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --goals --robust 3 --mc-ratio 2 \
  --only ladrc --out "$work/mc" >/dev/null 2>&1
got=$(grep -A1 -x -e --mc-ratio -e --robust "$work/tuner_args.txt" 2>/dev/null | grep -v -x -e -- | tr '\n' ' ')
[[ $got == "--robust 3 --mc-ratio 2 " ]] || fail "--mc-ratio handed the tuner '$got'"
grep -c -x -e --goal "$work/tuner_args.txt" 2>/dev/null | grep -q -x 8 || fail "--mc-ratio: the tuner did not get the 8 goals"
grep -q "p95 over 3 draws/(2·band)" "$work/mc/table.md" 2>/dev/null || fail "--mc-ratio: the table does not state its objective"
# --stages hands the tuner --stages (and without it, not).
ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --stages --only ladrc \
  --out "$work/stages" >/dev/null 2>&1
grep -q -x -e --stages "$work/tuner_args.txt" 2>/dev/null || fail "--stages was not handed to the tuner"
grep -q "worst stage change" "$work/stages/table.md" 2>/dev/null || fail "--stages: the table has no stage column"
ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --only ladrc \
  --out "$work/nostages" >/dev/null 2>&1
! grep -q -x -e --stages "$work/tuner_args.txt" 2>/dev/null || fail "--stages handed to the tuner without the option"
# Every row's tuner runs with --progress; its evaluation lines go to the row's progress.txt, and
# anything else it prints on stderr reaches the script's stderr.
grep -q -x -e --progress "$work/tuner_args.txt" 2>/dev/null || fail "--progress was not handed to the tuner"
printf '#!/usr/bin/env bash\necho "adrc-tune: evaluation 1 of 1: objective 1 m, max|u| 1 V, 0.0 s" >&2\necho "adrc-tune: error: stand-in" >&2\nexit 1\n' \
  >"$work/progress_tuner.sh"
chmod +x "$work/progress_tuner.sh"
err=$(ADRC_SIM="$sim" ADRC_TUNE="$work/progress_tuner.sh" bash "$script" --no-build --all-runs --only ladrc \
  --out "$work/progress" 2>&1 >/dev/null)
grep -q -x "adrc-tune: evaluation 1 of 1: objective 1 m, max|u| 1 V, 0.0 s" "$work/progress/ladrc/progress.txt" 2>/dev/null ||
  fail "the evaluation line is not in the row's progress.txt"
[[ $err == *"adrc-tune: error: stand-in"* ]] || fail "the tuner's error did not reach stderr: '$err'"
[[ $err == *"evaluation 1 of 1"* ]] && fail "an evaluation line reached stderr: '$err'"
# --box KEY=LO:HI: the rows that tune KEY get that box and every other key keeps its own; malformed
# or inverted boxes and a key no row of the round tunes exit 2 naming it.
expect_error "--box needs KEY=LO:HI" --all-runs --only paper_adrc --box gains.kp1
expect_error "--box needs KEY=LO:HI" --all-runs --only paper_adrc --box gains.kp1=5
expect_error "--box gains.kp1=400:5: the bounds must be finite numbers with LO < HI" --all-runs --only paper_adrc --box gains.kp1=400:5
expect_error "--box gains.kp1=5:nan: the bounds must be finite" --all-runs --only paper_adrc --box gains.kp1=5:nan
expect_error "--box: no row of this round tunes gains.kp1" --all-runs --only ladrc --box gains.kp1=5:400
rm -f "$work/tuner_args.txt"
ADRC_SIM="$sim" ADRC_TUNE="$work/record_tuner.sh" bash "$script" --no-build --all-runs --third-param --only paper_adrc \
  --box gains.kp1=5:400 --out "$work/box" >/dev/null 2>&1
got=$(grep -A1 -x -e --param "$work/tuner_args.txt" 2>/dev/null | grep -v -x -e --param -e -- | sort | tr '\n' ' ')
[[ $got == "filter.omega_c=5:200 gains.kd1=1:40 gains.kp1=5:400 " ]] || fail "--box handed the tuner '$got'"
[[ $fails == 0 ]] && echo "tune_round: all checks passed" || echo "$fails failure(s)"
exit $((fails != 0))
