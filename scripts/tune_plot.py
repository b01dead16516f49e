#!/usr/bin/python3
"""Convergence plot of an adrc-tune search (src/adrc_tune.cpp).

usage: tune_plot.py TUNE_DIR

Reads TUNE_DIR/history.csv and TUNE_DIR/summary.json and writes TUNE_DIR/history.png: the
objective of every evaluation (feasible, infeasible, failed) and the best feasible so far,
against the evaluation number. Debian's python3-matplotlib.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    rows = list(csv.DictReader(open(os.path.join(d, "history.csv"))))
    summary = json.load(open(os.path.join(d, "summary.json")))
    n = [int(r["evaluation"]) for r in rows]
    col = next(c for c in rows[0] if c.startswith("objective ["))  # [m], or [band/goal] with --goal
    f = [float(r[col]) for r in rows]
    feas = [r["feasible"] == "true" for r in rows]
    failed = [bool(r["failure"]) for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.semilogy([i for i, ok in zip(n, feas) if ok], [v for v, ok in zip(f, feas) if ok], "o", ms=3,
                color="b", label="feasible")
    ax.semilogy([i for i, ok, x in zip(n, feas, failed) if not ok and not x],
                [v for v, ok, x in zip(f, feas, failed) if not ok and not x], "o", ms=3, color="orange",
                label="violates the constraint")
    if any(failed):
        ax.semilogy([i for i, x in zip(n, failed) if x], [v for v, x in zip(f, failed) if x], "x", color="r",
                    label="diverged or invalid")
    best, xs, ys = None, [], []
    for i, v, ok in zip(n, f, feas):
        if ok and (best is None or v < best):
            best = v
        if best is not None:
            xs.append(i)
            ys.append(best)
    if xs:
        ax.semilogy(xs, ys, "-", color="k", lw=1.2, label="best feasible so far")
    ax.set_xlabel("evaluation")
    ax.set_ylabel(col)
    ax.set_title(f"adrc-tune ({summary['algorithm']}, budget {summary['budget']}): {summary['objective']}", fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(d, "history.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
