#!/usr/bin/env python3
"""Histograms and tables of the Monte Carlo robustness study (scripts/robustness.sh).

usage: robustness_report.py DIR    (DIR holds <run>_<model>_s<spread>.csv and .json)
Writes DIR/robustness.md and DIR/figures/robustness_histograms.png, robustness_sweep.png.
"""
import csv
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NAME = re.compile(r"^(fig\d\d_\w+?_d[0-9.]+?)_(continuous|sampled)_s([0-9.]+)\.csv$")
PHASES = ("none", "gamma", "gamma+psi")


def load(path):
    with open(path) as f:
        f.readline()  # spec line
        rows = list(csv.DictReader(f))
    with open(path[:-4] + ".json") as f:
        summary = json.load(f)
    return rows, summary


def bands(rows, phase):
    key = f"max_abs_e1_{phase}"
    return np.array([float(r[key]) for r in rows if r["diverged"] == "0" and r[key] != ""])


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    studies = {}
    for f in sorted(os.listdir(root)):
        m = NAME.match(f)
        if m:
            run, model, spread = m.group(1), m.group(2), float(m.group(3))
            studies[(run, model, spread)] = load(os.path.join(root, f))
    if not studies:
        sys.exit(f"robustness_report.py: no study CSVs in {root}")
    fdir = os.path.join(root, "figures")
    os.makedirs(fdir, exist_ok=True)
    runs = sorted({k[0] for k in studies})

    # Table: every study.
    lines = ["| run | model | spread | runs | diverged | at ±10 V | band > 1 cm (Γ̃+Ψ̃) | max abs e1 after compensation (Γ̃+Ψ̃): median / p95 / max [m] | Γ̃ phase: median / p95 / max [m] | none: median / p95 / max [m] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (run, model, spread), (rows, s) in sorted(studies.items()):
        ph = {p["name"]: p for p in s["phases"]}
        def cell(name):
            if name not in ph:
                return "n/a"
            p = ph[name]
            return f"{p['max_abs_e1_median']:.3g} / {p['max_abs_e1_p95']:.3g} / {p['max_abs_e1_max']:.3g}"
        comp = bands(rows, "gamma+psi")
        lost = 100.0 * (np.sum(comp > 0.01) + s["diverged"]) / max(s["runs"], 1)
        lines.append(f"| {run} | {model} | ±{spread * 100:.0f} % | {s['runs']} | "
                     f"{100 * s['diverged_fraction']:.1f} % | {100 * s['hit_limit_fraction']:.1f} % | {lost:.1f} % | "
                     f"{cell('gamma+psi')} | {cell('gamma')} | {cell('none')} |")
    text = "\n".join(lines) + "\n"

    # Histograms: ±10 % and ±20 %, per run and model, of the compensated band.
    models = [m for m in ("continuous", "sampled") if any(k[1] == m for k in studies)]
    fig, axes = plt.subplots(len(models), len(runs), figsize=(6 * len(runs), 3.6 * len(models)),
                             squeeze=False)
    for i, model in enumerate(models):
        for j, run in enumerate(runs):
            ax = axes[i][j]
            data = {sp: bands(studies[(run, model, sp)][0], "gamma+psi")
                    for sp in (0.1, 0.2) if (run, model, sp) in studies}
            allv = np.concatenate([v for v in data.values() if len(v)]) if data else np.array([])
            if len(allv) == 0:
                continue
            edges = np.logspace(np.log10(allv.min() * 0.9), np.log10(allv.max() * 1.1), 40)
            for sp, v in data.items():
                ax.hist(v, bins=edges, alpha=0.55, label=f"±{sp * 100:.0f} % (N = {len(v)})")
            ax.set_xscale("log")
            ax.set_xlabel("max |e1| after compensation, t in [50, 60] s [m]")
            ax.set_ylabel("runs")
            ax.set_title(f"{run}, {model}", fontsize=10)
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(fdir, "robustness_histograms.png"), dpi=110)
    plt.close(fig)

    # Sweep: median, p95 and max of the compensated band against the spread (continuous).
    fig, axes = plt.subplots(1, len(runs), figsize=(6 * len(runs), 3.6), squeeze=False)
    for j, run in enumerate(runs):
        ax = axes[0][j]
        sp = sorted(k[2] for k in studies if k[0] == run and k[1] == "continuous")
        for phase, style in (("gamma+psi", "-"), ("none", ":")):
            stats = []
            for s_ in sp:
                ph = {p["name"]: p for p in studies[(run, "continuous", s_)][1]["phases"]}
                stats.append([ph[phase][k] for k in ("max_abs_e1_median", "max_abs_e1_p95", "max_abs_e1_max")])
            stats = np.array(stats)
            x = np.array(sp) * 100
            for c, lab in zip(range(3), ("median", "p95", "max")):
                ax.plot(x, stats[:, c], style, marker="o", label=f"{phase}: {lab}")
        div = [100 * studies[(run, "continuous", s_)][1]["diverged_fraction"] for s_ in sp]
        ax.set_title(f"{run}, continuous; diverged: " + ", ".join(f"{d:.0f}%" for d in div), fontsize=9)
        ax.set_yscale("log")
        ax.set_xlabel("spread of every plant parameter [± %]")
        ax.set_ylabel("max |e1| [m]")
        ax.legend(fontsize=7, ncol=2)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(fdir, "robustness_sweep.png"), dpi=110)
    plt.close(fig)

    tmp = os.path.join(root, "robustness.md.tmp")
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, os.path.join(root, "robustness.md"))
    print(text, end="")


if __name__ == "__main__":
    main()
