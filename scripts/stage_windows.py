#!/usr/bin/env python3
"""One compensation stage on and off in the same band windows (docs/improved.md, "The Ψ̃ stage in
the same windows").

    stage_windows.py WITH.json WITH.csv WITHOUT.csv [--phase NAME]

The phase bands of a summary compare each stage with the one before it in a *different* time
window (phase "gamma" over [gamma_on, psi_on), "gamma+psi" over [psi_on, t_final]), so a
reference that differs between the windows, or a loop still settling, enters the stage change.
This script takes the counterfactual instead: the same run with the stage never switched on,
e.g.

    adrc-sim F --out WITH                                  # the run as scheduled
    adrc-sim F --set schedule.psi_on=1000 --out WITHOUT    # the Ψ̃ stage never on
    adrc-sim F --set schedule.gamma_on=40 --out WITHOUT    # the gamma stage off until psi_on

and reads both runs' e1 over the windows of one phase of WITH (default its last): for a tracking
run (sine) the last 10 s of the phase, for a regulation run (pulse) the last 1 s of every plateau
of r in the phase, half-open except the last phase's tracking window, which includes t_final — as
include/adrc/sim/metrics.hpp. The pulse edges are the sample times at which r jumps by more than
a tenth of its range.

WITH.json is adrc-sim's summary of WITH.csv. The band this script recomputes from WITH.csv must
equal that summary's max_abs_e1 for the phase to 1e-9 relative; otherwise it exits 1, because
then the windows here are not the summary's. Prints, for both runs, the band (max |e1|), the RMS
of e1 and of e3 (m1's error, which the Ψ̃ stage acts on) over the windows, and the stage's change
of the band, band_with / band_without − 1.

Bad input (a missing or unreadable file, a CSV without the t, r, e1 or e3 columns, an unknown
phase, runs on different time grids, a summary without phases) exits 2 with a message naming it.
"""
import argparse
import json
import math
import sys

import numpy as np


def fail(msg):
    print(f"stage_windows.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
        data = np.genfromtxt(path, delimiter=",", skip_header=1, ndmin=2)
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    except ValueError as e:
        fail(f"{path} is not a numeric CSV: {e}")
    cols = {}
    for name in ("t", "r", "e1", "e3"):
        hits = [i for i, h in enumerate(header) if h.split(" [")[0] == name]
        if not hits:
            fail(f"{path} has no '{name}' column (adrc-sim's CSV has t [s], r [m], e1 [m], e3 [m])")
        cols[name] = hits[0]
    if data.size == 0 or data.shape[1] != len(header):
        fail(f"{path} has no rows, or rows that do not match its {len(header)} columns")
    if not np.all(np.isfinite(data[:, [cols[n] for n in cols]])):
        fail(f"{path} has a value in t, r, e1 or e3 that is not a finite number")
    return {n: data[:, i] for n, i in cols.items()}


def windows(phase, tracking, last, t, r):
    """The band windows (a, b, closed) of one phase, as include/adrc/sim/metrics.hpp."""
    t0, t1 = float(phase["t0"]), float(phase["t1"])
    if tracking:
        return [(max(t0, t1 - 10.0), t1, last)]
    span = float(np.max(r) - np.min(r))
    jumps = np.abs(np.diff(r)) > 0.1 * span if span > 0 else np.zeros(len(r) - 1, bool)
    edges = [float(x) for x in t[1:][jumps]]
    bounds = [t0] + [e for e in edges if t0 < e < t1] + [t1]
    return [(max(bounds[i], bounds[i + 1] - 1.0), bounds[i + 1], False) for i in range(len(bounds) - 1)]


def mask(t, ws):
    m = np.zeros(len(t), bool)
    for a, b, closed in ws:
        m |= (t >= a) & ((t <= b) if closed else (t < b))
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("summary", help="WITH.json: adrc-sim's summary of the run with the stage")
    ap.add_argument("with_csv", help="WITH.csv: that run's CSV")
    ap.add_argument("without_csv", help="WITHOUT.csv: the same run with the stage never on")
    ap.add_argument("--phase", help="the phase whose windows are read (default: the last)")
    a = ap.parse_args()
    try:
        with open(a.summary) as f:
            summary = json.load(f)
    except OSError as e:
        fail(f"cannot read {a.summary}: {e.strerror}")
    except json.JSONDecodeError as e:
        fail(f"{a.summary} is not JSON: {e}")
    phases = summary.get("phases") if isinstance(summary, dict) else None
    if not phases:
        fail(f"{a.summary} has no phases (is it an adrc-sim summary?)")
    kind = summary.get("reference")
    if kind not in ("sine", "pulse"):
        fail(f"{a.summary}: reference is {kind!r}, not 'sine' or 'pulse'")
    names = [p.get("name") for p in phases]
    name = a.phase if a.phase is not None else names[-1]
    if name not in names:
        fail(f"{a.summary} has no phase '{name}' (it has {', '.join(map(str, names))})")
    ip = names.index(name)
    w, wo = read_csv(a.with_csv), read_csv(a.without_csv)
    ws = windows(phases[ip], kind == "sine", ip + 1 == len(phases), w["t"], w["r"])
    mw, mo = mask(w["t"], ws), mask(wo["t"], ws)
    if not mw.any():
        fail(f"{a.with_csv} has no samples in the windows of phase '{name}'")
    if mw.sum() != mo.sum() or not np.array_equal(w["t"][mw], wo["t"][mo]):
        fail(f"{a.with_csv} and {a.without_csv} do not have the same samples in the windows "
             f"(different output_dt or t_final?)")
    band_w = float(np.max(np.abs(w["e1"][mw])))
    stored = float(phases[ip]["max_abs_e1"])
    if not math.isclose(band_w, stored, rel_tol=1e-9, abs_tol=1e-300):
        print(f"stage_windows.py: the windows recomputed from {a.with_csv} give {band_w:.10g} m, "
              f"the summary {stored:.10g} m for phase '{name}': the CSV is not the summary's run, or "
              f"the windows here no longer follow include/adrc/sim/metrics.hpp", file=sys.stderr)
        sys.exit(1)
    band_o = float(np.max(np.abs(wo["e1"][mo])))

    def rms(x):
        return float(np.sqrt(np.mean(x * x)))

    shown = ", ".join(f"[{x:g}, {y:g}{']' if c else ')'}" for x, y, c in ws)
    print(f"{summary.get('run', a.summary)}: phase '{name}', {len(ws)} window(s): {shown}")
    print("| run | band [m] | RMS e1 [m] | RMS e3 [m] |")
    print("|---|---|---|---|")
    print(f"| with the stage | {band_w:.4g} | {rms(w['e1'][mw]):.4g} | {rms(w['e3'][mw]):.4g} |")
    print(f"| without | {band_o:.4g} | {rms(wo['e1'][mo]):.4g} | {rms(wo['e3'][mo]):.4g} |")
    change = band_w / band_o - 1.0 if band_o > 0 else math.inf
    print(f"stage change of the band in the same windows: {100 * change:+.2f} %")


if __name__ == "__main__":
    main()
