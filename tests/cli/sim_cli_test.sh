#!/usr/bin/env bash
# adrc-sim from the shell: every bad input of docs/cli.md gives its exit code and a message that
# names the problem, and no output file is left behind; a printed paper scenario runs unchanged.
# usage: sim_cli_test.sh ADRC_SIM WORKDIR
set -u
tool=$1
work=$2
rm -rf "$work" && mkdir -p "$work/out" && cd "$work" || exit 1
fails=0
check() {  # check EXPECTED_RC EXPECTED_TEXT -- ARGS...   (also: out/ must stay empty on failure)
  local want=$1 text=$2
  shift 3
  "$tool" "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  if [[ $rc != "$want" ]]; then echo "FAIL ($*): exit $rc, expected $want"; cat stderr.txt; fails=$((fails + 1)); fi
  if ! grep -qF -- "$text" stderr.txt stdout.txt; then echo "FAIL ($*): no '$text' in:"; cat stderr.txt; fails=$((fails + 1)); fi
  if [[ $want != 0 && -n "$(ls -A out)" ]]; then echo "FAIL ($*): left output: $(ls -A out)"; fails=$((fails + 1)); rm -f out/*; fi
}
"$tool" --print-scenario fig08_tracking_d0.001 >fig08.json || { echo "FAIL: --print-scenario"; exit 1; }
short=(--set simulation.t_final=1)

# Success: the printed scenario runs; outputs are the examples' CSV and JSON.
check 0 "wrote out/fig08_tracking_d0.001.csv (1001 rows)" -- fig08.json "${short[@]}" --out out
head -1 out/fig08_tracking_d0.001.csv | grep -q '^t \[s\],r \[m\]' || { echo "FAIL: CSV header"; fails=$((fails + 1)); }
grep -q '"max_abs_e1"' out/fig08_tracking_d0.001.json || { echo "FAIL: summary JSON"; fails=$((fails + 1)); }
rm -f out/*
check 0 "--print-scenario" -- --help
check 0 "plant.m1" -- --list-keys

# Files: missing, unreadable (a directory), malformed with line and column.
check 2 "nope.json: cannot read the scenario file" -- nope.json --out out
mkdir -p adir
check 2 "adir: cannot read the scenario file: it is a directory" -- adir --out out
printf '{\n  "plant": {\n    "m1": 0.5,\n    "d": \n  }\n}\n' >syntax.json
check 2 "syntax.json:5:3: malformed JSON" -- syntax.json --out out
printf '{"plant": {"m1": NaN}}' >nan.json
check 2 "nan.json:1:18: malformed JSON" -- nan.json --out out
printf '[1, 2]' >array.json
check 2 "a scenario file is one JSON object" -- array.json --out out

# Keys: unknown with a suggestion, wrong types.
printf '{"plant": {"mass1": 0.5}}' >typo.json
check 2 "unknown key 'plant.mass1' (did you mean 'plant.m1'?)" -- typo.json --out out
printf '{"kp2": 100}' >toplevel.json
check 2 "unknown key 'kp2' (did you mean 'gains.kp2'?)" -- toplevel.json --out out
check 2 "unknown key 'gains.kpp2' (did you mean 'gains.kp2'?)" -- fig08.json --set gains.kpp2=1 --out out
printf '{"plant": {"m1": "heavy"}}' >type.json
check 2 "type.json: plant.m1 = \"heavy\": expected a number" -- type.json --out out
printf '{"reference": {"kind": "square"}}' >choice.json
check 2 "reference.kind = \"square\": expected one of sine|pulse|smooth_pulse" -- choice.json --out out
printf '{"solver": {"max_order": 2.5}}' >int.json
check 2 "solver.max_order = 2.5: expected an integer" -- int.json --out out

# Values: NaN, infinity, non-positive masses, springs, d, negative gains, omega_c <= 0.
check 2 "plant.m1 = nan: nominal mass m1 [kg] must be > 0 and finite" -- fig08.json --set plant.m1=nan --out out
check 2 "truth.k1 = inf: true spring constant k1" -- fig08.json --set truth.k1=inf --out out
check 2 "plant.m2 = 0: nominal mass m2 [kg] must be > 0" -- fig08.json --set plant.m2=0 --out out
check 2 "plant.k2 = -77.81: nominal spring constant k2" -- fig08.json --set plant.k2=-77.81 --out out
check 2 "plant.d = 0: nominal backlash length d [m] must be > 0" -- fig08.json --set plant.d=0 --out out
check 2 "gains.kd1 = -1: outer gain kd1 of (35) [1/s] must be >= 0" -- fig08.json --set gains.kd1=-1 --out out
check 2 "filter.omega_c = 0: Butterworth cut-off" -- fig08.json --set filter.omega_c=0 --out out
check 2 "solver.max_order = 7: CVODE BDF order limit must be in 1..5" -- fig08.json --set solver.max_order=7 --out out
check 2 "tanh or boundary_layer with the cvode solver" -- fig08.json --set solver.switching=sign --out out

# Horizons <= 0, output step larger than the horizon.
check 2 "simulation.t_final = 0: horizon [s] must be > 0" -- fig08.json --set simulation.t_final=0 --out out
check 2 "SimulationOptions.output_dt = 100: output step [s] must be <= t_final" -- fig08.json --set simulation.output_dt=100 --out out

# Output: missing and unwritable directories, a device in place of the CSV, a full disk.
check 1 "output directory 'no/such' does not exist" -- fig08.json "${short[@]}" --out no/such
check 1 "cannot" -- fig08.json "${short[@]}" --out /proc
ln -s /dev/full out/fig08_tracking_d0.001.csv
"$tool" fig08.json "${short[@]}" --out out >stdout.txt 2>stderr.txt
rc=$?
[[ $rc == 1 ]] && grep -qF "refusing to replace" stderr.txt || { echo "FAIL: /dev/full target: exit $rc"; cat stderr.txt; fails=$((fails + 1)); }
[[ -c /dev/full ]] || { echo "FAIL: /dev/full was replaced"; fails=$((fails + 1)); }
rm -f out/*
(ulimit -f 64; "$tool" fig08.json --set simulation.t_final=20 --out out >stdout.txt 2>stderr.txt; echo $? >rc.txt)
[[ $(cat rc.txt) == 1 ]] && grep -qF "File too large" stderr.txt || { echo "FAIL: full disk: exit $(cat rc.txt)"; cat stderr.txt; fails=$((fails + 1)); }
[[ -z "$(ls -A out)" ]] || { echo "FAIL: full disk left $(ls -A out)"; fails=$((fails + 1)); rm -f out/*; }

# Solver failures: divergence (unstable gains), too much work, repeated error-test failures.
check 3 "DIVERGED at t = 1.52" -- fig08.json --set gains.kp2=0 --set gains.kd2=0 --out out
check 3 "last good state at t = 1.52 s: x1 =" -- fig08.json --set gains.kp2=0 --set gains.kd2=0 --out out
check 3 "CV_TOO_MUCH_WORK" -- fig08.json --set solver.max_num_steps=5 --out out
check 3 "CV_ERR_FAILURE" -- fig08.json --set solver.max_err_test_fails=1 --out out

# No key silently ignored: a solver-specific key set for a solver that would ignore it is
# refused with the key, the solver and the remedy; --print-scenario shows only keys that apply.
"$tool" --print-scenario fig12_tracking_d0.01_exp >fig12exp.json || { echo "FAIL: --print-scenario exp"; exit 1; }
grep -q '"backlash"' fig08.json && { echo "FAIL: CVODE scenario prints truth.backlash"; fails=$((fails + 1)); }
grep -q '"sampled"' fig08.json && { echo "FAIL: CVODE scenario prints sampled.*"; fails=$((fails + 1)); }
grep -q '"rtol"' fig12exp.json && { echo "FAIL: sampled scenario prints solver.rtol"; fails=$((fails + 1)); }
grep -q '"epsilon"' fig12exp.json && { echo "FAIL: sign-switching scenario prints solver.epsilon"; fails=$((fails + 1)); }
grep -q '"backlash": "play"' fig12exp.json || { echo "FAIL: sampled scenario lacks truth.backlash"; fails=$((fails + 1)); }
for key in truth.backlash=play sampled.discretization=zoh_filters sampled.plant_max_step=1e-6 \
           sampled.encoder_resolution=1e-6 sampled.noise_std=1e-6 sampled.noise_seed=3 sampled.u_max=3 \
           sampled.dac_bits=12 sampled.delay=true solver.ts=1e-4; do
  check 2 "${key%%=*} is set but has no effect with solver.kind = cvode" -- fig08.json "${short[@]}" --set "$key" --out out
done
for key in solver.rtol=1e-6 solver.atol_scale=2 solver.max_step=0.1 solver.max_num_steps=99 \
           solver.max_err_test_fails=3 solver.max_order=3; do
  check 2 "${key%%=*} is set but has no effect with solver.kind = sampled, solver.switching = sign: it applies only with solver.kind = cvode" \
    -- fig12exp.json "${short[@]}" --set "$key" --out out
done
check 2 "solver.epsilon is set but has no effect" -- fig12exp.json "${short[@]}" --set solver.epsilon=1e-4 --out out
check 0 "wrote out/" -- fig12exp.json --set simulation.t_final=0.2 --set sampled.u_max=3 --out out
rm -f out/*
# Another controller: the printed LADRC scenario runs, its CSV carries the ESO columns and its
# summary the controller; the paper controller's keys are refused for it, and bad bandwidths
# are named.
"$tool" --print-scenario fig09_tracking_d0.01 --controller ladrc >ladrc.json || { echo "FAIL: --controller ladrc"; exit 1; }
grep -q '"gains"' ladrc.json && { echo "FAIL: LADRC scenario prints gains.*"; fails=$((fails + 1)); }
check 0 "wrote out/fig09_tracking_d0.01.csv" -- ladrc.json "${short[@]}" --out out
head -1 out/fig09_tracking_d0.01.csv | grep -q 'z3 \[m/s^2\],w1 \[m\]' || { echo "FAIL: LADRC CSV header"; fails=$((fails + 1)); }
grep -q '"kind": "ladrc"' out/fig09_tracking_d0.01.json || { echo "FAIL: LADRC summary lacks its kind"; fails=$((fails + 1)); }
rm -f out/*
check 2 "gains.kp1 is set but has no effect with solver.kind = cvode, controller.kind = ladrc: it applies only with controller.kind = paper_adrc, backlash_inverse or play_inverse" \
  -- ladrc.json "${short[@]}" --set gains.kp1=100 --out out
# The improved design (play_inverse): its keys printed, its columns, Γ̃'s scale refused for it.
"$tool" --print-scenario fig12_tracking_d0.01_exp --controller play_inverse >play.json || { echo "FAIL: --controller play_inverse"; exit 1; }
grep -q '"kappa": 1000' play.json || { echo "FAIL: play_inverse scenario lacks kappa"; fails=$((fails + 1)); }
grep -q '"gamma_scale"' play.json && { echo "FAIL: play_inverse scenario prints filter.gamma_scale"; fails=$((fails + 1)); }
check 0 "wrote out/fig12_tracking_d0.01_exp.csv" -- play.json "${short[@]}" --out out
head -1 out/fig12_tracking_d0.01_exp.csv | grep -q 'Psi_hat \[m/s^2\],deflection_hat \[m\]' || { echo "FAIL: play_inverse CSV header"; fails=$((fails + 1)); }
grep -q '"kind": "play_inverse"' out/fig12_tracking_d0.01_exp.json || { echo "FAIL: play_inverse summary lacks its kind"; fails=$((fails + 1)); }
rm -f out/*
# Its sampled form takes the paper's observer schemes: the implicit one runs (it needs the exact
# sign, which the printed experiment scenario has).
grep -q '"discretization": "euler"' play.json || { echo "FAIL: play_inverse scenario lacks sampled.discretization"; fails=$((fails + 1)); }
check 0 "wrote out/fig12_tracking_d0.01_exp.csv" -- play.json "${short[@]}" --set sampled.discretization=implicit --out out
rm -f out/*
check 2 "controller.kind = play_inverse: it applies only with controller.kind = paper_adrc or backlash_inverse" \
  -- play.json "${short[@]}" --set filter.gamma_scale=0.5 --out out
# The cascade's commanded-voltage limit: the applied u stays within it, up to the 16-bit DAC's
# step over ±10 V (the amplifier's limit is 10 V).
check 0 "wrote out/fig12_tracking_d0.01_exp.csv" -- play.json "${short[@]}" --set gains.u_limit=1 --out out
/usr/bin/python3 -c "import json,sys; s=json.load(open('out/fig12_tracking_d0.01_exp.json')); u=max(p['max_abs_u'] for p in s['phases']); sys.exit(not (s['gains']['u_limit'] == 1 and 0.99 < u <= 1 + 20 / 2**16))" ||
  { echo "FAIL: gains.u_limit=1 did not hold max|u| at 1 V"; fails=$((fails + 1)); }
rm -f out/*
check 2 "gains.u_limit = -1: commanded-voltage limit of (36)" -- play.json "${short[@]}" --set gains.u_limit=-1 --out out
check 2 "play_inverse.kappa = 0: relaxation rate" -- play.json "${short[@]}" --set play_inverse.kappa=0 --out out
check 2 "PlayInverseParameters.gap_bound = 1: gap-estimate bound beta" -- play.json "${short[@]}" --set play_inverse.gap_bound=1 --out out
check 2 "play_inverse.gap_rate = -1" -- play.json "${short[@]}" --set play_inverse.gap_rate=-1 --out out
check 2 "play_inverse.gap_rate is set but has no effect" -- fig08.json "${short[@]}" --set play_inverse.gap_rate=1 --out out
check 2 "play_inverse.width_ratio is set but has no effect" -- fig08.json "${short[@]}" --set play_inverse.width_ratio=0.2 --out out
check 2 "LadrcParameters.omega_o" -- ladrc.json "${short[@]}" --set ladrc.omega_o=1 --out out
check 2 "ladrc.omega_ci is set but has no effect" -- fig08.json "${short[@]}" --set ladrc.omega_ci=50 --out out
# The cascaded PID, on a sampled experiment emulation: its rule's parameters with the
# actuator's limit printed, its columns in the CSV, its parameters named when bad.
"$tool" --print-scenario fig12_tracking_d0.01_exp --controller pid >pid.json || { echo "FAIL: --controller pid"; exit 1; }
grep -q '"u_limit": 10' pid.json || { echo "FAIL: PID scenario lacks the actuator limit"; fails=$((fails + 1)); }
check 0 "wrote out/fig12_tracking_d0.01_exp.csv" -- pid.json --set simulation.t_final=0.5 --out out
head -1 out/fig12_tracking_d0.01_exp.csv | grep -q 'I \[m\*s\],x4_hat \[m/s\]' || { echo "FAIL: PID CSV header"; fails=$((fails + 1)); }
grep -q '"kind": "pid"' out/fig12_tracking_d0.01_exp.json || { echo "FAIL: PID summary lacks its kind"; fails=$((fails + 1)); }
rm -f out/*
check 2 "PidParameters.n_filter = 0.5" -- pid.json --set simulation.t_final=0.5 --set pid.n_filter=0.5 --out out
check 2 "PidParameters.omega_c = 0.5: pole [rad/s] must be high enough for the nominal plant" -- pid.json --set simulation.t_final=0.5 --set pid.omega_c=0.5 --out out
check 2 "gains.u_limit is set but has no effect" -- pid.json --set simulation.t_final=0.5 --set gains.u_limit=3 --out out
check 2 "gains.kd2 is set but has no effect" -- pid.json --set simulation.t_final=0.5 --set gains.kd2=5 --out out
check 2 "--controller lqr: must be one of paper_adrc|ladrc|pid|backlash_inverse" -- --print-scenario fig08_tracking_d0.001 --controller lqr
check 2 "--controller applies only with --print-scenario" -- fig08.json --controller ladrc --out out
# --print-scenario prints --set edits (after the controller's rule) and refuses a run's options.
"$tool" --print-scenario fig09_tracking_d0.01 --controller play_inverse --set observer.lambda_x=3.25 \
  --set play_inverse.width_ratio=0.07 >edited.json || { echo "FAIL: --print-scenario --set"; fails=$((fails + 1)); }
grep -q '"lambda_x": 3.25' edited.json || { echo "FAIL: printed scenario lacks the --set value"; fails=$((fails + 1)); }
grep -q '"width_ratio": 0.07' edited.json || { echo "FAIL: --set did not override the controller's rule"; fails=$((fails + 1)); }
check 2 "--set: plant.m1 = -1: nominal mass m1 [kg] must be > 0" -- --print-scenario fig09_tracking_d0.01 --set plant.m1=-1
check 2 "--out applies only when running a scenario" -- --print-scenario fig09_tracking_d0.01 --out out
check 2 "--max-wall applies only when running a scenario" -- --print-scenario fig09_tracking_d0.01 --max-wall 5
check 2 "--print-scenario takes no scenario file" -- fig08.json --print-scenario fig09_tracking_d0.01
# --inner-gains-for-ts: the inner rule for a sample time replaces kp2, kd2 (ζ2 kept, ωn2 lowered;
# the paper's plant: (k1+k2)/m1 = 406.65, b1/m1 = 3.531, ζ2 = 1.0001), the outer gains stay, and
# a --set still wins; refused for a controller without the cascade and outside --print-scenario.
"$tool" --print-scenario fig12_tracking_d0.01_exp_improved --inner-gains-for-ts 0.00442 >inner.json ||
  { echo "FAIL: --inner-gains-for-ts"; fails=$((fails + 1)); }
/usr/bin/python3 - inner.json <<'PY' || { echo "FAIL: --inner-gains-for-ts gains"; fails=$((fails + 1)); }
import json, math, sys
g = json.load(open(sys.argv[1]))["gains"]
w = math.sqrt(406.6530612 + g["kp2"])
zeta = (3.530612245 + g["kd2"]) / (2 * w)
assert 40 < w < 89.1, w
assert abs(zeta - 1.0001) < 2e-4, zeta
assert g["kp1"] == 344.7800216210527 and g["kd1"] == 6.039595228266782, g
PY
"$tool" --print-scenario fig12_tracking_d0.01_exp --inner-gains-for-ts 0.00442 --set gains.kd2=99 >inner_set.json
grep -q '"kd2": 99' inner_set.json || { echo "FAIL: --set did not win over --inner-gains-for-ts"; fails=$((fails + 1)); }
check 2 "--inner-gains-for-ts: controller ladrc has no gains.kp2/kd2" -- --print-scenario fig12_tracking_d0.01_exp --controller ladrc --inner-gains-for-ts 0.00442
check 2 "--inner-gains-for-ts applies only with --print-scenario" -- fig08.json --inner-gains-for-ts 0.00442 --out out
# The implicit observer discretization runs at the ECP's 0.884 ms, super-twisting gains included.
check 0 "wrote out/" -- fig12exp.json --set simulation.t_final=0.5 --set sampled.discretization=implicit \
  --set solver.ts=8.84e-4 --set simulation.output_dt=8.84e-4 --out out
grep -q '"discretization": "implicit"' out/*.json || { echo "FAIL: summary lacks discretization implicit"; fails=$((fails + 1)); }
rm -f out/*
check 0 "wrote out/" -- fig12exp.json "${short[@]}" --set sampled.discretization=implicit \
  --set observer.lambda_x=2 --out out
grep -q '"lambda_x": 2' out/*.json || { echo "FAIL: summary lacks lambda_x 2"; fails=$((fails + 1)); }
rm -f out/*
# The same keys are honoured where they apply: switching the printed CVODE run to the sampled
# solver means removing its CVODE keys first, as the message says.
check 2 "remove the key or change the solver" -- fig08.json "${short[@]}" --set solver.kind=sampled --set solver.switching=sign --out out

# Requests refused before the run: an output that cannot fit, a reference the grid cannot show.
check 2 "the output would not fit: 1e+15 rows" -- fig08.json --set simulation.t_final=1e12 --out out
check 2 "the output would not fit: 6e+10 rows" -- fig08.json --set simulation.output_dt=1e-9 --out out
check 2 "omega*output_dt = 1000000 > 1" -- fig08.json --set reference.omega=1e9 --out out
# --max-wall stops a run cleanly: its own exit code, the simulated time reached, no files.
check 4 "stopped after the wall-time limit of 0.02 s at t =" -- fig08.json --set simulation.t_final=600 --max-wall 0.02 --out out

if [[ $fails != 0 ]]; then echo "$fails failure(s)"; exit 1; fi
echo "all adrc-sim CLI checks passed"
