#!/usr/bin/python3
"""Checks that a summary JSON has exactly the keys other tools rely on."""
import json
import sys

s = json.load(open(sys.argv[1]))
for k in ("run", "d", "reference", "solver", "gains", "observer", "omega_c", "phases"):
    assert k in s, f"missing key {k}"
assert s["reference"] in ("sine", "pulse"), s["reference"]
for k in ("rtol", "epsilon"):
    assert k in s["solver"], f"solver lacks {k}"
assert set(s["gains"]) == {"kp1", "kd1", "kp2", "kd2"}, s["gains"]
assert set(s["observer"]) == {"c1", "c2", "c3", "c4", "c5", "c6"}, s["observer"]
assert len(s["phases"]) >= 1
for p in s["phases"]:
    for k in ("t0", "t1", "max_abs_e1", "max_abs_u"):
        assert k in p and isinstance(p[k], (int, float)), f"phase lacks {k}"
print("ok:", sys.argv[1])
