#!/usr/bin/env python3
"""Reruns draws of an adrc-montecarlo study as full scenarios (adrc-sim), optionally edited.

    mc_rerun.py MC.csv SCENARIO.json --out DIR [--first N] [--known-gap] [--set KEY=VALUE ...]
                [--plants-only] [--summaries-only]

MC.csv is a study written by `adrc-montecarlo run` (its spec line names the run and the model);
SCENARIO.json is a scenario of that run with the controller under study, e.g. from
`adrc-sim --print-scenario fig12_tracking_d0.01_exp_improved`. For each of the first N draws
(default all) the drawn true plant (truth.m1 ... truth.d) is set in the scenario and the run is
simulated into DIR/draw<i>/ (CSV and summary JSON, as adrc-sim writes them).

  --known-gap   the controller is also given the drawn gap (plant.d = the true d): what a
                perfect gap estimate would give (docs/improved.md)
  --set K=V     any further scenario edit, applied to every draw
  --plants-only the scenario's controller need not be the study's (e.g. a baseline on the
                study's plants): only the plants are taken from the study
  --summaries-only  keep each draw's summary JSON, delete its CSV (≈ 10 MB per 60 s run)

Prints one row per draw (true d, the study's last-phase band, the rerun's) and the p50 and p95
of both (nearest rank, as the Monte Carlo summary; a draw on which adrc-sim reports a solver
failure, exit 3, is `diverged` and counts as an infinite band). Without --known-gap, --set and
--plants-only, the rerun must give the study's band: then a mismatch is an error (exit 1), because it means the two
paths (adrc-montecarlo's and adrc-sim's) no longer simulate the same loop.
Bad input (a file that is not a study, a scenario of another model, sensor noise, which the
study draws per run from its seed) exits 2 with a message that names it; a failing adrc-sim
(e.g. an unknown --set key) exits with adrc-sim's code and message.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

NAMES = ["m1", "m2", "k1", "k2", "b1", "b2", "ka", "d"]


def fail(msg, code=2):
    print(f"mc_rerun.py: {msg}", file=sys.stderr)
    sys.exit(code)


def percentile(values, q):
    """Nearest-rank percentile, q in (0, 1]."""
    v = sorted(values)
    return v[max(0, math.ceil(q * len(v)) - 1)]


def read_study(path):
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if not lines or not lines[0].startswith("# adrc monte carlo:"):
        fail(f"{path} is not an adrc-montecarlo study (its first line is not the spec line)")
    spec = dict(t.split("=", 1) for t in lines[0].split() if "=" in t)
    rows = list(csv.DictReader(lines[1:]))
    need = ["index", "diverged"] + NAMES
    if not rows or any(k not in rows[0] for k in need):
        fail(f"{path}: no rows, or a column of {need} is missing")
    band_cols = [k for k in rows[0] if k.startswith("max_abs_e1_")]
    if not band_cols:
        fail(f"{path}: no max_abs_e1_<phase> columns")
    for r in rows:  # the last phase the run reached (a short horizon leaves later ones empty)
        if r["diverged"] == "0":
            r["band"] = float(next(r[k] for k in reversed(band_cols) if r[k]))
    return spec, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study")
    ap.add_argument("scenario")
    ap.add_argument("--out", required=True)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--known-gap", action="store_true")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--plants-only", action="store_true")
    ap.add_argument("--summaries-only", action="store_true")
    a = ap.parse_args()
    if a.first < 0:
        fail(f"--first must be >= 0, not {a.first}")
    spec, rows = read_study(a.study)
    try:
        with open(a.scenario) as f:
            sc = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read the scenario {a.scenario}: {e}")
    kind = sc.get("solver", {}).get("kind")
    model = spec.get("model")
    if (model == "sampled") != (kind == "sampled"):
        fail(f"{a.scenario} has solver.kind '{kind}' but the study's model is '{model}'")
    if kind == "sampled" and float(sc.get("sampled", {}).get("noise_std", 0.0)) != 0.0:
        fail(f"{a.scenario} has sensor noise (sampled.noise_std > 0): the study draws it per run "
             "from its seed, so a rerun cannot reproduce it")
    if not os.path.isdir(a.out) or not os.access(a.out, os.W_OK):
        fail(f"--out {a.out} is not a writable directory")
    sim = os.environ.get("ADRC_SIM", "build/src/adrc-sim")
    name = sc.get("name", "")
    rows = [r for r in rows if r["diverged"] == "0"][: a.first or None]
    edits = [x for s in a.set for x in ("--set", s)]

    def rerun(r):
        d = os.path.join(a.out, f"draw{r['index']}")
        os.makedirs(d, exist_ok=True)
        sets = [x for k in NAMES for x in ("--set", f"truth.{k}={r[k]}")]
        if a.known_gap:
            sets += ["--set", f"plant.d={r['d']}"]
        p = subprocess.run([sim, a.scenario, *sets, *edits, "--out", d], capture_output=True, text=True)
        if p.returncode == 3:  # solver failure: a diverged draw, not a tool error
            return math.inf
        if p.returncode != 0:
            fail(f"draw {r['index']}: adrc-sim failed: {p.stderr.strip()}", p.returncode)
        if a.summaries_only:
            os.remove(os.path.join(d, f"{name}.csv"))
        with open(os.path.join(d, f"{name}.json")) as f:
            return json.load(f)["phases"][-1]["max_abs_e1"]

    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as ex:
        bands = list(ex.map(rerun, rows))
    print(f"| draw | true d [m] | study band [m] | rerun band [m]{' (controller told d)' if a.known_gap else ''} |")
    print("|---|---|---|---|")
    for r, b in zip(rows, bands):
        print(f"| {r['index']} | {float(r['d']):.4g} | {r['band']:.4g} | {'diverged' if math.isinf(b) else f'{b:.4g}'} |")
    study = [r['band'] for r in rows]
    print(f"draws {len(rows)}: study p50 {percentile(study, 0.5):.3g} p95 {percentile(study, 0.95):.3g} m; "
          f"rerun p50 {percentile(bands, 0.5):.3g} p95 {percentile(bands, 0.95):.3g} m, "
          f"diverged {sum(math.isinf(b) for b in bands)}")
    if not a.known_gap and not a.set and not a.plants_only:
        bad = [r["index"] for r, b in zip(rows, bands) if abs(b - r['band']) > 1e-9 * abs(r['band'])]
        if bad:
            fail(f"the rerun does not reproduce the study's band on draws {bad}", 1)
        print("the rerun reproduces the study's band on every draw")


if __name__ == "__main__":
    main()
