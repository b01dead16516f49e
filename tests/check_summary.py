#!/usr/bin/python3
"""Checks that a summary JSON (build/reproduce/summary/<run>.json, adrc-sim's <name>.json) has the
keys the report scripts and users rely on, with values of the right types and ranges.

usage: check_summary.py SUMMARY.json [...]
Required: run, figure, d, reference, solver{kind, switching, epsilon, wall_s, and rtol for
CVODE or ts otherwise}, gains{kp1 kd1 kp2 kd2 u_limit}, observer{c1..c6 lambda_e lambda_x}, omega_c, schedule{gamma_on
psi_on}, t_final, output_dt, paper{error_after_compensation, claim}, phases[{name t0 t1
max_abs_e1 max_abs_u max_abs_u_band tv_u_band}], and experiment{...} for the sampled solver. Extra keys
are allowed; a missing or mistyped one fails with its name.
"""
import json
import math
import sys


def number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def check(path):
    s = json.load(open(path))
    for k in ("run", "figure", "d", "reference", "solver", "gains", "observer", "omega_c",
              "schedule", "t_final", "output_dt", "paper", "phases"):
        assert k in s, f"{path}: missing key {k}"
    assert isinstance(s["run"], str) and s["run"], f"{path}: run"
    assert number(s["d"]) and s["d"] > 0, f"{path}: d"
    assert s["reference"] in ("sine", "pulse"), f"{path}: reference {s['reference']}"
    sol = s["solver"]
    assert sol.get("kind") in ("cvode_bdf", "euler", "sampled"), f"{path}: solver.kind {sol.get('kind')}"
    for k in ("switching", "epsilon", "wall_s"):
        assert k in sol, f"{path}: solver lacks {k}"
    assert ("rtol" if sol["kind"] == "cvode_bdf" else "ts") in sol, f"{path}: solver lacks rtol/ts"
    if sol["kind"] == "sampled":
        assert "experiment" in s, f"{path}: a sampled run lacks experiment"
        for k in ("backlash", "u_max", "true_plant", "true_over_nominal", "samples"):
            assert k in s["experiment"], f"{path}: experiment lacks {k}"
    assert set(s["gains"]) == {"kp1", "kd1", "kp2", "kd2", "u_limit"}, f"{path}: gains {s['gains']}"
    assert set(s["observer"]) == {"c1", "c2", "c3", "c4", "c5", "c6", "lambda_e", "lambda_x"}, f"{path}: observer {s['observer']}"
    assert all(number(v) for v in list(s["gains"].values()) + list(s["observer"].values())), f"{path}: gains"
    assert number(s["omega_c"]) and s["omega_c"] > 0, f"{path}: omega_c"
    assert set(s["schedule"]) >= {"gamma_on", "psi_on"}, f"{path}: schedule"
    assert number(s["t_final"]) and number(s["output_dt"]) and 0 < s["output_dt"] <= s["t_final"], f"{path}: horizon"
    assert {"error_after_compensation", "claim"} <= set(s["paper"]), f"{path}: paper"
    assert len(s["phases"]) >= 1, f"{path}: no phases"
    for p in s["phases"]:
        assert isinstance(p.get("name"), str), f"{path}: phase lacks name"
        for k in ("t0", "t1", "max_abs_e1", "max_abs_u", "max_abs_u_band", "tv_u_band"):
            assert k in p and number(p[k]), f"{path}: phase {p.get('name')} lacks {k}"
        assert p["t0"] <= p["t1"] <= s["t_final"] + 1e-9, f"{path}: phase {p['name']} bounds"
        assert 0 <= p["max_abs_u_band"] <= p["max_abs_u"], f"{path}: phase {p['name']} max_abs_u_band"
    print("ok:", path)


for arg in sys.argv[1:]:
    check(arg)
if len(sys.argv) < 2:
    sys.exit("usage: check_summary.py SUMMARY.json [...]")
