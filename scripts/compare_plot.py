#!/usr/bin/python3
"""Overlay figures of the controller comparison (examples/compare.cpp, docs/comparison.md).

usage: compare_plot.py COMPARE_DIR

Reads COMPARE_DIR/csv/<run>_<controller>.csv and writes COMPARE_DIR/figures/<run>_compare.png:
e1 and u of every controller against t, one figure per run. Debian's python3-matplotlib.
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CONTROLLERS = [("paper_adrc", "paper's ADRC", "r"), ("ladrc", "cascaded LADRC", "b"),
               ("pid", "cascaded PID", "m"),
               ("backlash_inverse", "backlash inverse (no Gamma_hat)", "g"),
               ("play_inverse", "improved design: play-model inverse (tuned)", "orange")]


def column(path, name):
    with open(path) as f:
        header = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    i = header.index(name)
    return np.loadtxt(path, delimiter=",", skiprows=1, usecols=(0, i))


def main(d):
    runs = sorted({os.path.basename(p).rsplit("_", 2)[0] for p in glob.glob(os.path.join(d, "csv", "*.csv"))})
    runs = sorted({os.path.basename(p)[: -len("_" + c + ".csv")]
                   for p in glob.glob(os.path.join(d, "csv", "*.csv")) for c, _, _ in CONTROLLERS
                   if p.endswith("_" + c + ".csv")})
    os.makedirs(os.path.join(d, "figures"), exist_ok=True)
    for run in runs:
        fig, ax = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
        for c, label, color in CONTROLLERS:
            path = os.path.join(d, "csv", f"{run}_{c}.csv")
            if not os.path.exists(path):
                continue
            e1 = column(path, "e1")
            u = column(path, "u")
            ax[0].plot(e1[:, 0], e1[:, 1], color=color, lw=0.6, label=label)
            ax[1].plot(u[:, 0], u[:, 1], color=color, lw=0.4, label=label)
        ax[0].set_ylabel("e1 = x3 - r [m]")
        ax[1].set_ylabel("u [V]")
        ax[1].set_xlabel("t [s]")
        ax[0].legend(fontsize=8, loc="upper right")
        ax[0].set_title(f"{run}: every baseline with its rule's defaults, the improved design tuned", fontsize=10)
        for a in ax:
            a.grid(True, lw=0.3)
            for t in (20, 40):
                a.axvline(t, color="0.6", lw=0.6)
        fig.tight_layout()
        out = os.path.join(d, "figures", f"{run}_compare.png")
        fig.savefig(out, dpi=100)
        plt.close(fig)
        print("wrote", out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
