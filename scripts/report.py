#!/usr/bin/python3
"""Figures and the paper-versus-reproduction table from build/reproduce/{csv,summary}.

usage: report.py REPRODUCE_DIR

Writes REPRODUCE_DIR/figures/<run>.png (laid out like the paper's figures: r and x3; e1; u;
then the estimates against their true values) and REPRODUCE_DIR/table.md, and prints the table.
Runs with Debian's /usr/bin/python3 and python3-matplotlib (numpy comes with it).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    names = [h.split(" [")[0] for h in header]
    return {n: data[:, i] for i, n in enumerate(names)}, header


def first_panels(csv_path):
    """The panels every run's figure shares: r and x3; e1; u; x4 and its estimate."""
    d, _ = load_csv(csv_path)
    t = d["t"]
    fig, ax = plt.subplots(6, 1, figsize=(9, 13), sharex=True)
    ax[0].plot(t, d["r"], "k", lw=1.0, label="r(t)")
    ax[0].plot(t, d["x3"], "r", lw=0.8, label="x3")
    ax[0].set_ylabel("[m]")
    ax[1].plot(t, d["e1"], "b", lw=0.6)
    ax[1].set_ylabel("e1 = x3 - r [m]")
    ax[2].plot(t, d["u"], "g", lw=0.4)
    ax[2].set_ylabel("u [V]")
    ax[3].plot(t, d["x4"], "k", lw=0.8, label="x4")
    ax[3].plot(t, d["x4_hat"], "r--", lw=0.6, label="x4 estimate")
    return d, t, fig, ax


def decorate(ax):
    """The compensation switch times, legends and grids of every panel."""
    for a in ax:
        for ts in (20.0, 40.0):
            a.axvline(ts, color="0.6", lw=0.6, ls=":")
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="upper right", fontsize=7, ncol=4)
        a.grid(alpha=0.3)


def figure(run, csv_path, png_path, summary):
    d, t, fig, ax = first_panels(csv_path)
    ax[3].plot(t, d["e4"], "0.5", lw=0.8, label="e4")
    ax[3].plot(t, d["e4_hat"], "m--", lw=0.6, label="e4 estimate")
    ax[3].set_ylabel("[m/s]")
    ax[4].plot(t, d["Gamma"], "k", lw=0.8, label="Gamma (true)")
    ax[4].plot(t, d["Gamma_hat"], "r", lw=0.6, label="Gamma estimate")
    ax[4].set_ylabel("[m/s^2]")
    ax[5].plot(t, d["Psi"], "k", lw=0.4, alpha=0.6, label="Psi (true)")
    ax[5].plot(t, d["Psi_hat"], "r", lw=0.6, label="Psi estimate")
    lo, hi = np.percentile(d["Psi"], [0.5, 99.5])
    span = max(hi - lo, 1e-6)
    ax[5].set_ylim(lo - 0.2 * span, hi + 0.2 * span)
    ax[5].set_ylabel("[m/s^2]")
    ax[5].set_xlabel("t [s]")
    decorate(ax)
    s = summary["solver"]
    if s["kind"] == "cvode_bdf":
        solver = f"CVODE BDF rtol={s['rtol']:g}, {s['switching']} eps={s['epsilon']:g} m"
    elif s["kind"] == "sampled":
        x = summary["experiment"]
        solver = (f"sampled emulation Ts={s['ts']:g} s, {x['backlash']} backlash, "
                  f"encoder {x['encoder_resolution']:.3g} m, +-{x['u_max']:g} V, mismatched plant")
    else:
        solver = f"Euler Ts={s['ts']:g} s, exact sign"
    fig.suptitle(f"{run} ({summary['figure']}, d = {summary['d']:g} m) — {solver}\n"
                 "compensation: none | Gamma from 20 s | Gamma+Psi from 40 s", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(png_path, dpi=110)
    plt.close(fig)


def figure_improved(run, csv_path, png_path, summary):
    """The improved design's runs (controller.kind = play_inverse, docs/improved.md): r and x3;
    e1; u; x4 and its estimate; the deflection x3 - x1 and the controller's held deflection
    p_hat (its play model); Psi_hat."""
    d, t, fig, ax = first_panels(csv_path)
    ax[3].set_ylabel("[m/s]")
    ax[4].plot(t, d["x3"] - d["x1"], "k", lw=0.6, label="x3 - x1 (measured)")
    ax[4].plot(t, d["deflection_hat"], "r", lw=0.8, label="held deflection p_hat (play model)")
    ax[4].set_ylabel("[m]")
    ax[5].plot(t, d["Psi_hat"], "r", lw=0.6, label="Psi estimate")
    ax[5].set_ylabel("[m/s^2]")
    ax[5].set_xlabel("t [s]")
    decorate(ax)
    c = summary["controller"]
    fig.suptitle(f"{run} ({summary['figure']}, d = {summary['d']:g} m)\nimproved design: play-model backlash "
                 f"inverse, w/d = {c['inverse_width_ratio']:.4g}, kp1 = {summary['gains']['kp1']:.4g}, kd1 = {summary['gains']['kd1']:.4g},\n"
                 f"super-twisting lambda_e = {summary['observer']['lambda_e']:.4g}, lambda_x = {summary['observer']['lambda_x']:.4g}"
                 f"{', spring model in (27), (36)' if c.get('spring_model') else ''}"
                 f"{chr(10) + 'observers switching e/(|e| + eps), eps = %.3g m (one encoder count)' % summary['solver']['epsilon'] if summary['solver'].get('switching') == 'boundary_layer' else ''}\n"
                 "compensation: none | inverse from 20 s (instead of Gamma) | inverse+Psi from 40 s", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(png_path, dpi=110)
    plt.close(fig)


def bands(s):
    ph = {p["name"]: p for p in s["phases"]}
    return [ph[n]["max_abs_e1"] for n in ("none", "gamma", "gamma+psi") if n in ph]


def table(summaries, improved=None):
    improved = improved or {}
    if improved:
        lines = [
            "| run | paper | d [m] | paper: error after compensation | ours: max abs e1 none / Gamma / Gamma+Psi [m] | ours / paper (Gamma+Psi) | max abs u none / Gamma / Gamma+Psi [V] | improved: none / inverse / inverse+Psi [m] | improved: max abs u in the band window [V] | improved / ours (last phase) |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
    else:
        lines = [
            "| run | paper | d [m] | paper: error after compensation | ours: max abs e1 none / Gamma / Gamma+Psi [m] | ours / paper (Gamma+Psi) | max abs u none / Gamma / Gamma+Psi [V] |",
            "|---|---|---|---|---|---|---|",
        ]
    for s in summaries:
        ph = {p["name"]: p for p in s["phases"]}
        e = bands(s)
        u = [ph[n]["max_abs_u"] for n in ("none", "gamma", "gamma+psi") if n in ph]
        paper = s["paper"]["error_after_compensation"]
        ratio = f"{e[-1] / paper:.2f}" if len(e) == 3 else "n/a"
        line = (f"| {s['run']} | {s['figure']} | {s['d']:g} | {paper:.2g} ({s['paper']['claim']}) | "
                + " / ".join(f"{v:.3g}" for v in e) + f" | {ratio} | " + " / ".join(f"{v:.3g}" for v in u) + " |")
        if improved:
            i = improved.get(s["run"])
            if i is None:
                line += " – | – | – |"
            else:
                ie = bands(i)
                line += (" " + " / ".join(f"{v:.3g}" for v in ie) + f" | {i['phases'][-1]['max_abs_u_band']:.3g} | "
                         f"{ie[-1] / e[-1]:.2f} |")
        lines.append(line)
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    sdir, cdir, fdir = (os.path.join(root, x) for x in ("summary", "csv", "figures"))
    os.makedirs(fdir, exist_ok=True)
    runs = sorted(f[:-5] for f in os.listdir(sdir) if f.endswith(".json"))
    if not runs:
        sys.exit(f"report.py: no summary JSON in {sdir}")
    summaries, improved = [], {}
    for run in runs:
        with open(os.path.join(sdir, run + ".json")) as f:
            s = json.load(f)
        if run.endswith("_improved"):
            improved[run[: -len("_improved")]] = s
            figure_improved(run, os.path.join(cdir, run + ".csv"), os.path.join(fdir, run + ".png"), s)
            continue
        summaries.append(s)
        figure(run, os.path.join(cdir, run + ".csv"), os.path.join(fdir, run + ".png"), s)
    text = table(summaries, improved)
    tmp = os.path.join(root, "table.md.tmp")
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, os.path.join(root, "table.md"))
    print(text, end="")


if __name__ == "__main__":
    main()
