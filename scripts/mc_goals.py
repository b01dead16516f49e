#!/usr/bin/env python3
"""Issue 11's Monte Carlo goals for one controller setting, from mc_rerun.py's per-draw tables.

    mc_goals.py RERUN_DIR NOMINAL_DIR [--first N]

RERUN_DIR/<run>.txt is what `scripts/mc_rerun.py build/improved_mc/<run>.csv <setting>/<run>.json
--out DIR/<run> --plants-only --summaries-only` printed, for each of the 8 runs (the same 100
draws per run, seed 1). NOMINAL_DIR/<run>.json is adrc-sim's summary of the same setting on the
nominal plant (e.g. a tune_round.sh row's `runs/`). Prints, per run, the p95 over the draws
(mc_rerun.py's summary line, 3 digits), p95 / nominal band against the goal p95 <= 2x nominal, and
p95 / the run's band goal, and the worst draw (its band and index: a percentile cannot see one
oscillating plant, docs/improved.md "Issue 11's goals as one objective"); then how many ratio
goals are met, and the goal objective G — the p90
over draws of the worst band/goal over the 8 runs (adrc-tune --goal --robust) — over the first
N draws (default 20, the robust round's draws) and over all of them. mc_rerun.py prints bands to
4 significant digits, so G here agrees with adrc-tune's to about 4 digits. A diverged draw is an
infinite band. The band goals are issue 11's (fig08, fig11, fig10_exp, fig11_exp 1e-4 m; fig09,
fig13 3e-4 m; fig12_exp, fig13_exp 5e-4 m), as `tune_round.sh --goals` hands them to the tuner.
Bad input (a missing file, a table without draws, runs with different draws, a summary without
phases) exits 2 naming it.
"""
import argparse
import json
import math
import re
import sys

from mc_rerun import percentile  # nearest rank, as mc_rerun.py's p95 and the Monte Carlo summary

GOALS = {
    "fig08_tracking_d0.001": 1e-4, "fig09_tracking_d0.01": 3e-4,
    "fig11_regulation_d0.001": 1e-4, "fig13_regulation_d0.01": 3e-4,
    "fig10_tracking_d0.001_exp": 1e-4, "fig11_regulation_d0.001_exp": 1e-4,
    "fig12_tracking_d0.01_exp": 5e-4, "fig13_regulation_d0.01_exp": 5e-4,
}
ROW = re.compile(r"^\| (\d+) \| [^|]+ \| [^|]+ \| (\S+)[^|]* \|$")
SUMMARY = re.compile(r"rerun p50 \S+ p95 (\S+) m, diverged (\d+)")


def fail(msg):
    print(f"mc_goals.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_draws(path):
    """The per-draw bands {index: band} of one mc_rerun.py table and the p95 of its summary line."""
    try:
        text = open(path).read()
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    draws = {}
    for line in text.splitlines():
        m = ROW.match(line)
        if m:
            b = m.group(2)
            try:
                draws[int(m.group(1))] = math.inf if b == "diverged" else float(b)
            except ValueError:
                fail(f"{path}: draw {m.group(1)} has a band '{b}' that is not a number")
    if not draws:
        fail(f"{path} has no draw rows (is it mc_rerun.py's output?)")
    m = SUMMARY.search(text)
    if not m:
        fail(f"{path} has no mc_rerun.py summary line (rerun p50 … p95 … m, diverged …)")
    return draws, float(m.group(1))


def nominal_band(path):
    try:
        with open(path) as f:
            phases = json.load(f).get("phases")
    except (OSError, ValueError) as e:
        fail(f"cannot read the nominal summary {path}: {e}")
    if not phases or "max_abs_e1" not in phases[-1]:
        fail(f"{path} has no phases with max_abs_e1 (is it adrc-sim's summary?)")
    band = phases[-1]["max_abs_e1"]
    if not isinstance(band, (int, float)) or not band > 0:
        fail(f"{path}: the last phase's band {band!r} is not a positive number")
    return float(band)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("rerun_dir")
    ap.add_argument("nominal_dir")
    ap.add_argument("--first", type=int, default=20)
    a = ap.parse_args()
    if a.first < 1:
        fail(f"--first must be >= 1, not {a.first}")
    draws, p95s = {}, {}
    for r in GOALS:
        draws[r], p95s[r] = read_draws(f"{a.rerun_dir}/{r}.txt")
    ids = sorted(next(iter(draws.values())))
    for r, d in draws.items():
        if sorted(d) != ids:
            fail(f"{r} has draws {sorted(d)[:5]}… ({len(d)}), not the same as the others' ({len(ids)})")
    if a.first > len(ids):
        fail(f"--first {a.first} but the tables have only {len(ids)} draws")
    print("| run | nominal [m] | p95 [m] | p95 / nominal | goal p95 <= 2x nominal | p95 / band goal | worst draw [m] |")
    print("|---|---|---|---|---|---|---|")
    met = 0
    for r, goal in GOALS.items():
        nom = nominal_band(f"{a.nominal_dir}/{r}.json")
        p95 = p95s[r]  # mc_rerun.py's, from the full-precision bands
        ratio = p95 / nom
        ok = ratio <= 2.0
        met += ok
        i_max = min(draws[r], key=lambda i: (-draws[r][i], i))  # the first draw with the largest band
        b_max = draws[r][i_max]
        worst_text = f"{'diverged' if math.isinf(b_max) else f'{b_max:.3g}'} (draw {i_max})"
        print(f"| {r} | {nom:.3g} | {p95:.3g} | {ratio:.3g} | {'met' if ok else 'not met'} | {p95 / goal:.3g} | {worst_text} |")
    worst = {i: max((draws[r][i] / g, r) for r, g in GOALS.items()) for i in ids}
    first = [worst[i][0] for i in ids[: a.first]]
    print(f"ratio goals met: {met} of {len(GOALS)}")
    print(f"G (p90 of the worst band/goal): draws {ids[0]}..{ids[a.first - 1]} {percentile(first, 0.9):.4g}, "
          f"all {len(ids)} {percentile([w for w, _ in worst.values()], 0.9):.4g}")
    counts = {}
    for _, r in worst.values():
        counts[r] = counts.get(r, 0) + 1
    print("worst run per draw: " + ", ".join(f"{r} {n}" for r, n in sorted(counts.items(), key=lambda x: -x[1])))


if __name__ == "__main__":
    main()
