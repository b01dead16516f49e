#!/usr/bin/python3
"""Checks a sample-rate sweep file (examples/sample_rate.cpp, docs/sample_rate.md).

usage: check_sweep.py SWEEP.json

A list of rows, each with run, controller, scheme, ts_s, band_m, max_abs_u_band_V, tv_u_per_s
(numbers, or null when diverged) and diverged. The paper's controller (paper_adrc) and the
improved design (improved, docs/improved.md) have both observer schemes (explicit|implicit),
each baseline (ladrc, pid) its own sampled form (zoh), at all six sample times of the issue, on
every run.
"""
import json
import math
import sys

RATES = [1e-5, 1e-4, 4.42e-4, 8.84e-4, 1.768e-3, 4.42e-3]


def check(path):
    with open(path) as f:
        rows = json.load(f)
    assert isinstance(rows, list) and rows, f"{path}: not a non-empty list"
    seen = {}
    for r in rows:
        for k in ("run", "controller", "scheme", "ts_s", "band_m", "max_abs_u_band_V", "tv_u_per_s", "diverged"):
            assert k in r, f"{path}: row lacks {k}: {r}"
        want = ("explicit", "implicit") if r["controller"] in ("paper_adrc", "improved") else ("zoh",)
        assert r["controller"] in ("paper_adrc", "improved", "ladrc", "pid"), f"{path}: controller {r['controller']}"
        assert r["scheme"] in want, f"{path}: {r['controller']} with scheme {r['scheme']}"
        assert isinstance(r["diverged"], bool), f"{path}: diverged is not a boolean"
        for k in ("band_m", "max_abs_u_band_V", "tv_u_per_s"):
            if r["diverged"]:
                assert r[k] is None, f"{path}: diverged row has {k}"
            else:
                assert isinstance(r[k], (int, float)) and math.isfinite(r[k]) and r[k] >= 0, f"{path}: {k} = {r[k]}"
        seen.setdefault((r["run"], r["controller"], r["scheme"]), []).append(r["ts_s"])
    runs = {run for run, _, _ in seen}
    for run in runs:
        for ctrl, scheme in (("paper_adrc", "explicit"), ("paper_adrc", "implicit"), ("improved", "explicit"),
                             ("improved", "implicit"), ("ladrc", "zoh"), ("pid", "zoh")):
            got = sorted(seen.get((run, ctrl, scheme), []))
            assert len(got) == len(RATES) and all(abs(a - b) <= 1e-12 for a, b in zip(got, RATES)), \
                f"{path}: {run} {ctrl} {scheme} has Ts {got}"
    print("ok:", path, len(rows), "rows")


if len(sys.argv) != 2:
    sys.exit(__doc__)
check(sys.argv[1])
