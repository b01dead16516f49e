#!/usr/bin/env python3
"""What moves m2 in the band windows of a regulation run (docs/improved.md, "What spreads a
micrometre band at rest").

m2 has no spring to ground (eq. (8): m2·ẋ4 = −k2·DZ(Δx) − b2·x4 with the smooth dead zone
DZ(Δx) = Δx + Sat(Δx) of eq. (4), Δx = x3 − x1), so at a set-point the spring must carry no
force and the deflection rests inside the gap, where the smooth model's force is only its soft
tail: DZ′(0) = 1 − tanh(ρd/2) = 9.1e-5 at the paper's ρ = 10/d. This script reads one run's
CSV (adrc-sim output) and the scenario it ran (plant, and truth where it overrides the plant) and,
for every band window of the last phase (the last 1 s of every plateau of r, as
include/adrc/sim/metrics.hpp), prints:

  contact    whether |Δx| ever reaches the true half-gap d/2 in the window
  x4         m2's mean velocity [m/s]
  creep      the quasi-static creep velocity (−k2·DZ(Δx) + F2)/b2 [m/s] (eq. (8) with m2·ẋ4
             dropped; F2 = forces.f2, 0 in the paper's runs)
  balance    the window's mean of m2·ẋ4 + b2·x4 + k2·DZ(Δx) − F2 over the mean of
             |m2·ẋ4| + |b2·x4| + |k2·DZ(Δx)| + |F2| (ẋ4 by differences of the CSV's x4): near 0
             when the spring's tail, m2's damper, its inertia and F2 are all that act on m2, as
             eq. (8) says
  tau_open   b2 / (k2·DZ′(Δx)) [s]: the time constant of m2 creeping with x1 held
  tau_loop   −e1/x4 [s]: the decay time of m2's error in the closed loop

usage: creep_at_rest.py SCENARIO.json RUN.csv [--from T] [--truth-from STUDY.csv --draw I]
  --from T   first time of the phase whose windows are read [s] (default: the schedule's psi_on)
  --truth-from STUDY.csv --draw I   the true plant is draw I of an adrc-montecarlo study (its
             m1 ... d override the scenario's), for a RUN.csv that scripts/mc_rerun.py wrote
             into DIR/draw<I>/ from that study and SCENARIO.json
Only for the smooth model (4): a scenario whose truth.backlash is play or dead_zone (the
emulations) is refused. Exit code 2 on bad input, with a message naming it.
"""
import argparse
import json
import math
import sys

import numpy as np


def log_cosh(z):
    z = np.abs(z)
    return z + np.log1p(np.exp(-2.0 * z)) - math.log(2.0)


def dead_zone(dx, d, rho):
    """DZ(Δx) = Δx + Sat(Δx, d), Sat of eq. (4) (adrc/saturation.hpp)."""
    return dx + (log_cosh(rho * (dx - d / 2)) - log_cosh(rho * (dx + d / 2))) / (2 * rho)


def dead_zone_slope(dx, d, rho):
    return 1.0 - 0.5 * (np.tanh(rho * (dx + d / 2)) - np.tanh(rho * (dx - d / 2)))


def fail(msg):
    print(f"creep_at_rest.py: {msg}", file=sys.stderr)
    sys.exit(2)


STUDY_NAMES = ["m1", "m2", "k1", "k2", "b1", "b2", "ka", "d"]


def study_draw(path, index):
    """The drawn true plant of row `index` of an adrc-montecarlo study CSV."""
    try:
        with open(path) as f:
            lines = [l for l in f if not l.startswith("#")]
    except OSError as e:
        fail(f"cannot read the study {path}: {e}")
    if not lines:
        fail(f"{path} is not an adrc-montecarlo study (no header)")
    header = lines[0].strip().split(",")
    missing = [k for k in ["index", *STUDY_NAMES] if k not in header]
    if missing:
        fail(f"{path} is not an adrc-montecarlo study (no column {', '.join(missing)})")
    for line in lines[1:]:
        row = dict(zip(header, line.strip().split(",")))
        if row.get("index") == str(index):
            try:
                return {k: float(row[k]) for k in STUDY_NAMES}
            except ValueError:
                fail(f"{path}: draw {index} has a non-numeric parameter")
    fail(f"{path} has no draw {index}")


def true_plant(scenario, draw=None):
    plant = dict(scenario.get("plant", {}))
    plant.update(scenario.get("truth", {}) or {})
    plant.update(draw or {})
    for k in ("m2", "k2", "b2", "d"):
        v = plant.get(k)
        if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            fail(f"the scenario's plant/truth {k} must be a positive number, got {v!r}")
    rho = plant.get("rho", 0.0) or 0.0
    if not isinstance(rho, (int, float)) or not math.isfinite(rho) or rho < 0:
        fail(f"the scenario's plant/truth rho must be >= 0, got {rho!r}")
    plant["rho"] = rho if rho > 0 else 10.0 / plant["d"]
    backlash = plant.get("backlash", "smooth")
    if backlash != "smooth":
        fail(f"the scenario's true backlash is '{backlash}' (truth.backlash): the creep law here is "
             "the smooth model's (4); inside the gap the play holds the deflection and the dead zone has "
             "none, so neither has the smooth tail (adrc/emulated_plant.hpp)")
    f2 = (scenario.get("forces", {}) or {}).get("f2", 0.0)
    if not isinstance(f2, (int, float)) or not math.isfinite(f2):
        fail(f"the scenario's forces.f2 must be a finite number, got {f2!r}")
    plant["f2"] = float(f2)
    return plant


def plateau_windows(t, r, rd, t_from):
    """[b − 1, b) for every stretch of constant r (and ṙ = 0) lasting at least 1 s that ends after
    t_from; b is the time r next changes, or t_final; half-open, as in metrics.hpp."""
    windows = []
    n = len(t)
    i = 0
    while i < n:
        if rd[i] != 0.0:
            i += 1
            continue
        j = i
        while j + 1 < n and rd[j + 1] == 0.0 and r[j + 1] == r[i]:
            j += 1
        b = t[j + 1] if j + 1 < n else t[j]
        if b - t[i] >= 1.0 - 1e-9 and b - 1.0 >= t_from - 1e-9:
            windows.append((b - 1.0, b))
        i = j + 1
    return windows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("csv")
    ap.add_argument("--from", dest="t_from", type=float, default=None)
    ap.add_argument("--truth-from", dest="study", default=None)
    ap.add_argument("--draw", type=int, default=None)
    a = ap.parse_args()
    if (a.study is None) != (a.draw is None):
        fail("--truth-from and --draw go together")
    try:
        with open(a.scenario) as f:
            scenario = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read the scenario {a.scenario}: {e}")
    p = true_plant(scenario, study_draw(a.study, a.draw) if a.study is not None else None)
    t_from = a.t_from
    if t_from is None:
        t_from = scenario.get("schedule", {}).get("psi_on")
        if not isinstance(t_from, (int, float)):
            fail("the scenario has no schedule.psi_on; give --from")
    try:
        with open(a.csv) as f:
            header = f.readline().strip().split(",")
    except OSError as e:
        fail(f"cannot read {a.csv}: {e}")
    need = ["t [s]", "r [m]", "rd [m/s]", "x1 [m]", "x3 [m]", "x4 [m/s]", "e1 [m]"]
    missing = [c for c in need if c not in header]
    if missing:
        fail(f"{a.csv} has no column {', '.join(missing)} (an adrc-sim run CSV is expected)")
    cols = [header.index(c) for c in need]
    data = np.loadtxt(a.csv, delimiter=",", skiprows=1, usecols=cols, ndmin=2)
    if data.shape[0] < 2 or not np.all(np.isfinite(data)):
        fail(f"{a.csv} has fewer than 2 rows or a non-finite value")
    t, r, rd, x1, x3, x4, e1 = data.T
    windows = plateau_windows(t, r, rd, t_from)
    if not windows:
        fail(f"{a.csv} has no plateau of r lasting 1 s after t = {t_from} s (a regulation run is expected)")
    d, rho, k2, b2, m2, f2 = p["d"], p["rho"], p["k2"], p["b2"], p["m2"], p["f2"]
    acc = np.gradient(x4, t)
    print(f"true plant: m2 = {p['m2']:.6g} kg, k2 = {k2:.6g} N/m, b2 = {b2:.6g} kg/s, d = {d:.6g} m, "
          f"rho = {rho:.6g} 1/m; DZ'(0) = {dead_zone_slope(0.0, d, rho):.3g}, "
          f"b2/(k2·DZ'(0)) = {b2 / (k2 * dead_zone_slope(0.0, d, rho)):.3g} s")
    print("| window [s] | max abs e1 [m] | Δx range [m] | contact | x4 [m/s] | creep (F2 − k2·DZ)/b2 [m/s] | x4/creep | balance | tau_open [s] | tau_loop [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    contacts = 0
    ratios = []
    balances = []
    for lo, hi in windows:
        w = (t >= lo - 1e-9) & (t < hi - 1e-9)
        dx = x3[w] - x1[w]
        contact = bool(np.any(np.abs(dx) >= d / 2))
        contacts += contact
        tail = k2 * dead_zone(dx, d, rho)
        creep = (f2 - tail) / b2
        v, c = float(np.mean(x4[w])), float(np.mean(creep))
        ratio = v / c if c != 0 else float("nan")
        ratios.append(ratio)
        terms = np.abs(m2 * acc[w]) + np.abs(b2 * x4[w]) + np.abs(tail) + abs(f2)
        balance = float(np.mean(m2 * acc[w] + b2 * x4[w] + tail - f2) / np.mean(terms))
        balances.append(abs(balance))
        tau_open = float(np.median(b2 / (k2 * dead_zone_slope(dx, d, rho))))
        tau_loop = float(np.median(-e1[w] / x4[w])) if np.all(x4[w] != 0) else float("nan")
        print(f"| [{lo:g}, {hi:g}) | {np.max(np.abs(e1[w])):.3g} | {dx.min():+.3g} .. {dx.max():+.3g} | "
              f"{'yes' if contact else 'no'} | {v:+.3g} | {c:+.3g} | {ratio:.3g} | {balance:+.2g} | {tau_open:.3g} | {tau_loop:.3g} |")
    finite = [q for q in ratios if math.isfinite(q)]
    median = f"{np.median(finite):.3g}" if finite else "n/a (no tail force)"
    print(f"windows in contact: {contacts} of {len(windows)}; x4/creep median {median}; "
          f"largest |balance| {max(balances):.2g}")


if __name__ == "__main__":
    main()
