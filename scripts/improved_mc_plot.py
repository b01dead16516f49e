#!/usr/bin/python3
"""Histograms and table of the improved design's Monte Carlo (scripts/improved_mc.sh).

Columns beyond the percentiles: diverged (solver failures), band > 10x nominal (draws that lost
the objective, e.g. a saturated oscillation; diverged ones included) and the draws whose last
band window sees max|u| >= 10 V (band_at_limit: on the _exp runs the applied, clipped u, so the
amplifier was active there; on the simulations, which have no amplifier, a command of 10 V).

usage: improved_mc_plot.py DIR      reads DIR/<run>.csv and DIR/nominal/<run>_improved.json,
writes DIR/histograms.png and DIR/table.md (and prints the table).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RUNS = ["fig08_tracking_d0.001", "fig09_tracking_d0.01", "fig11_regulation_d0.001", "fig13_regulation_d0.01",
        "fig10_tracking_d0.001_exp", "fig11_regulation_d0.001_exp", "fig12_tracking_d0.01_exp",
        "fig13_regulation_d0.01_exp"]


def load(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    header = lines[0].strip().split(",")
    col = header.index("max_abs_e1_gamma+psi")
    div = header.index("diverged")
    bands, diverged = [], 0
    for l in lines[1:]:
        v = l.rstrip("\n").split(",")
        if v[div] == "1":
            diverged += 1
            continue
        bands.append(float(v[col]))
    return np.array(bands), diverged


def main(d):
    fig, axes = plt.subplots(2, 4, figsize=(16, 7))
    rows = ["| run | nominal band [m] | MC p50 [m] | MC p95 [m] | p95 / nominal | goal p95 <= 2x nominal | diverged "
            "| band > 10x nominal | max\\|u\\| >= 10 V in the band window |",
            "|---|---|---|---|---|---|---|---|---|"]
    for ax, run in zip(axes.flat, RUNS):
        bands, diverged = load(os.path.join(d, run + ".csv"))
        at_limit = json.load(open(os.path.join(d, run + ".json")))["band_at_limit"]  # adrc-montecarlo's summary
        nominal = json.load(open(os.path.join(d, "nominal", run + "_improved.json")))["phases"][-1]["max_abs_e1"]
        n = len(bands) + diverged
        allb = np.concatenate([bands, np.full(diverged, np.inf)])
        allb.sort()
        p50 = allb[int(np.ceil(0.5 * n)) - 1]
        p95 = allb[int(np.ceil(0.95 * n)) - 1]
        ratio = p95 / nominal
        lost = int(np.sum(bands > 10 * nominal)) + diverged  # a diverged draw is lost too
        rows.append(f"| {run} | {nominal:.3g} | {p50:.3g} | {p95:.3g} | {ratio:.2f} | "
                    f"{'met' if ratio <= 2 else 'not met'} | {diverged} of {n} | {lost} of {n} | {at_limit} of {n} |")
        ax.hist(bands * 1e3, bins=25, color="orange", edgecolor="k", lw=0.3)
        ax.axvline(nominal * 1e3, color="k", lw=1.2, label="nominal plant")
        ax.axvline(2 * nominal * 1e3, color="r", lw=1.0, ls="--", label="2x nominal (goal for p95)")
        ax.axvline(p95 * 1e3, color="b", lw=1.0, ls=":", label="p95")
        ax.set_title(run, fontsize=9)
        ax.set_xlabel("last-phase band max|e1| [mm]", fontsize=8)
        ax.tick_params(labelsize=7)
    axes.flat[0].legend(fontsize=7)
    with open(os.path.join(d, RUNS[0] + ".csv")) as f:
        spec = f.readline()
    setting = spec[spec.index(" gains ") + 1:].strip() if " gains " in spec else "?"
    fig.suptitle("play-model backlash inverse, one setting for all 8 runs: ±10 % Monte Carlo of all 8 plant "
                 f"parameters, seed 1\n{setting}", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(os.path.join(d, "histograms.png"), dpi=100)
    text = "\n".join(rows) + "\n"
    with open(os.path.join(d, "table.md"), "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
