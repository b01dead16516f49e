#!/usr/bin/python3
"""Log-log plot of the sample-rate sweep (build/sample_rate/sweep.json, examples/sample_rate.cpp).

usage: sample_rate_plot.py SWEEP_DIR

Writes SWEEP_DIR/sweep.png: for each run, the last-phase band max|e1| and TV(u) per second
against Ts: the paper's controller and the improved design (docs/improved.md), each with
explicit Euler and with the implicit discretization, and the LADRC and PID baselines with their own ZOH forms; diverged points are marked on the
axis. Runs with Debian's /usr/bin/python3 and python3-matplotlib.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    with open(os.path.join(d, "sweep.json")) as f:
        rows = json.load(f)
    runs = sorted({r["run"] for r in rows})
    fig, ax = plt.subplots(2, len(runs), figsize=(4.5 * len(runs), 7), squeeze=False)
    style = {("paper_adrc", "explicit"): ("r", "o", "paper's ADRC, explicit Euler"),
             ("paper_adrc", "implicit"): ("b", "s", "paper's ADRC, implicit (set-valued sign)"),
             ("improved", "explicit"): ("orange", "D", "improved, explicit Euler"),
             ("improved", "implicit"): ("g", "P", "improved, implicit (set-valued sign)"),
             ("ladrc", "zoh"): ("c", "^", "LADRC (ZOH ESO)"),
             ("pid", "zoh"): ("m", "v", "PID (ZOH filters)")}
    for j, run in enumerate(runs):
        for (ctrl, scheme), (color, marker, label) in style.items():
            pts = sorted((r for r in rows if r["run"] == run and r["controller"] == ctrl and r["scheme"] == scheme),
                         key=lambda r: r["ts_s"])
            ok = [r for r in pts if not r["diverged"]]
            bad = [r for r in pts if r["diverged"]]
            for i, key in enumerate(("band_m", "tv_u_per_s")):
                ax[i][j].loglog([r["ts_s"] for r in ok], [r[key] for r in ok], color=color, marker=marker,
                                label=label)
                for r in bad:
                    ax[i][j].axvline(r["ts_s"], color=color, ls=":", lw=0.8)
        for ts, name in ((4.42e-3, "ECP 4.42 ms"), (8.84e-4, "0.884 ms")):
            for i in range(2):
                ax[i][j].axvline(ts, color="0.6", lw=0.6)
        ax[0][j].set_title(run, fontsize=9)
        ax[0][j].set_ylabel("band max|e1|, last phase [m]")
        ax[1][j].set_ylabel("TV(u) per second, last phase [V/s]")
        ax[1][j].set_xlabel("Ts [s]")
        ax[0][j].legend(fontsize=7)
        for i in range(2):
            ax[i][j].grid(True, which="both", lw=0.3)
    fig.suptitle("Controllers at the ECP 210's sample rates (dotted: diverged; grey: 0.884 ms and 4.42 ms)",
                 fontsize=10)
    fig.tight_layout()
    out = os.path.join(d, "sweep.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
