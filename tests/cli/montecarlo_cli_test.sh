#!/usr/bin/env bash
# adrc-montecarlo from the shell: sharded runs merge to the unsharded file byte for byte, and
# every bad input exits non-zero with a message naming the problem and leaves no output file.
# usage: montecarlo_cli_test.sh ADRC_MONTECARLO WORKDIR
set -u
tool=$1
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
check() {  # check EXPECTED_RC EXPECTED_TEXT OUTPUT_THAT_MUST_NOT_EXIST -- ARGS...
  local want=$1 text=$2 file=$3
  shift 4
  "$tool" "$@" >out.txt 2>err.txt
  local rc=$?
  if [[ $rc != "$want" ]]; then echo "FAIL ($*): exit $rc, expected $want"; cat err.txt; fails=$((fails + 1)); fi
  if ! grep -qF -- "$text" err.txt out.txt; then echo "FAIL ($*): no '$text' in output"; cat err.txt; fails=$((fails + 1)); fi
  if [[ -n $file && -e $file ]]; then echo "FAIL ($*): partial output $file left behind"; fails=$((fails + 1)); fi
}
common=(--n 4 --seed 9 --t-final 2)
check 0 "runs 4, diverged 0" "" -- run "${common[@]}" --out whole.csv
[[ -s whole.csv && -s whole.json ]] || { echo "FAIL: whole.csv/json missing"; fails=$((fails + 1)); }
check 0 "shard 0/3" "" -- run "${common[@]}" --shard 0/3 --out s0.csv
check 0 "shard 1/3" "" -- run "${common[@]}" --shard 1/3 --out s1.csv
check 0 "shard 2/3" "" -- run "${common[@]}" --shard 2/3 --out s2.csv
check 0 "runs 4" "" -- merge --out merged.csv s2.csv s0.csv s1.csv
cmp -s merged.csv whole.csv || { echo "FAIL: merged shards differ from the unsharded run"; fails=$((fails + 1)); }
cmp -s merged.json whole.json || { echo "FAIL: merged summary differs"; fails=$((fails + 1)); }
check 2 "runs missing" merged2.csv -- merge --out merged2.csv s0.csv s2.csv
check 2 "MonteCarloSpec.n = 0" bad.csv -- run --n 0 --out bad.csv
check 2 "ParameterSpread.m1 = -0.1" bad.csv -- run --spread -0.1 --out bad.csv
check 2 "ParameterSpread.ka = 1.5" bad.csv -- run --spread-ka 1.5 --out bad.csv
check 2 "bad shard '3/3'" bad.csv -- run --shard 3/3 --out bad.csv
check 2 "bad shard 'x'" bad.csv -- run --shard x --out bad.csv
check 2 "--n expects an integer, got 'ten'" bad.csv -- run --n ten --out bad.csv
check 2 "unknown option '--spred'" bad.csv -- run --spred 0.1 --out bad.csv
check 2 "--out FILE.csv is required" "" -- run --n 2
check 1 "does not exist" "" -- run "${common[@]}" --out no/such/dir/x.csv
check 1 "cannot" /proc/adrc_mc.csv -- run --n 1 --t-final 0.5 --out /proc/adrc_mc.csv
check 0 "--shard k/n" "" -- --help
# Another controller: its name in the spec line, and the paper's gains refused for it.
check 0 "controller=pid" "" -- run "${common[@]}" --controller pid --out pid.csv
head -1 pid.csv | grep -q 'controller=pid' || { echo "FAIL: pid.csv spec line lacks the controller"; fails=$((fails + 1)); }
cmp -s pid.csv whole.csv && { echo "FAIL: the PID study equals the paper controller's"; fails=$((fails + 1)); }
check 2 "apply to paper_adrc, backlash_inverse and play_inverse, not to --controller ladrc" bad.csv -- run --controller ladrc --kp1 100 --out bad.csv
check 2 "--controller must be paper_adrc, ladrc, pid, backlash_inverse, play_inverse or ladrc_play_inverse, got 'lqr'" bad.csv -- run --controller lqr --out bad.csv
# The improved design: its setting in the spec line, and no second controller or gain with it.
check 0 "controller=play_inverse width_ratio=0.070806701158229" "" -- run "${common[@]}" --improved --out imp.csv
head -1 imp.csv | grep -q 'kp1=344.780021621053 kd1=6.03959522826678 .*controller=play_inverse width_ratio=0.070806701158229 kappa=1000 spring_model=1 lambda_e=4.522999.* lambda_x=3.19' || { echo "FAIL: imp.csv spec line"; fails=$((fails + 1)); }
# The one-count layer is the sampled model's only (the continuous study's line does not name it).
grep -q encoder_layer imp.csv && { echo "FAIL: the continuous study names the encoder layer"; fails=$((fails + 1)); }
check 0 "encoder_layer=1" "" -- run "${common[@]}" --improved --model sampled --out imps.csv
check 2 "--improved sets the controller, kp1, kd1 and the super-twisting gains itself" bad.csv -- run --improved --controller pid --out bad.csv
check 2 "--improved sets the controller, kp1, kd1 and the super-twisting gains itself" bad.csv -- run --improved --kp1 100 --out bad.csv
check 2 "--improved sets the controller, kp1, kd1 and the super-twisting gains itself" bad.csv -- run --improved --lambda-x 1 --out bad.csv
# Super-twisting observers and the inverse's width: in the spec line, applied (the study
# differs), and refused where they do not apply.
check 0 "lambda_e=4.5229999999999997 lambda_x=3.198" "" -- run "${common[@]}" --controller play_inverse --width-ratio 0.02 \
  --lambda-e 4.523 --lambda-x 3.198 --out st.csv
head -1 st.csv | grep -q 'controller=play_inverse width_ratio=0.02 kappa=1000 lambda_e=' || { echo "FAIL: st.csv spec line"; fails=$((fails + 1)); }
check 0 "controller=play_inverse width_ratio=0.02 kappa=1000" "" -- run "${common[@]}" --controller play_inverse --width-ratio 0.02 --out nost.csv
[[ "$(tail -n +3 st.csv)" != "$(tail -n +3 nost.csv)" ]] || { echo "FAIL: lambda changed no band"; fails=$((fails + 1)); }
check 2 "MonteCarloSpec.lambda_x = -1" bad.csv -- run --lambda-x -1 --out bad.csv
check 2 "0 for ladrc (it has no sliding-mode observers)" bad.csv -- run --controller ladrc --lambda-e 1 --out bad.csv
check 2 "--width-ratio applies to backlash_inverse, play_inverse and ladrc_play_inverse, not to --controller pid" bad.csv -- run --controller pid --width-ratio 0.05 --out bad.csv
check 2 "--improved sets the width itself" bad.csv -- run --improved --width-ratio 0.05 --out bad.csv
if [[ $fails != 0 ]]; then echo "$fails failure(s)"; exit 1; fi
echo "all adrc-montecarlo CLI checks passed"
