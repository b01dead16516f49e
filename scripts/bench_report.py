#!/usr/bin/python3
"""Summarizes a Google Benchmark JSON run of adrc_bench into bench.json and table.md.

usage: bench_report.py BENCH_DIR   (reads raw.json and accuracy.json, writes bench.json, table.md)
Medians over the repetitions of one process run; ratios are formed from those medians.
"""
import json
import os
import platform
import statistics
import sys


def main():
    root = sys.argv[1]
    raw = json.load(open(os.path.join(root, "raw.json")))
    acc = json.load(open(os.path.join(root, "accuracy.json")))
    runs = {}
    for b in raw["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        name = b["run_name"].split("/iterations:")[0].split("/repeats:")[0]
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        runs.setdefault(name, []).append(b["real_time"] * scale)
    med = {k: statistics.median(v) for k, v in runs.items()}
    n = {k: len(v) for k, v in runs.items()}

    def get(name):
        return med.get(name)

    e2e_path = os.path.join(root, "e2e.json")
    e2e = json.load(open(e2e_path)) if os.path.exists(e2e_path) else {}
    cv, eu, od = get("PaperRun/cvode"), get("PaperRun/euler_1e-5"), get("PaperRun/odeint_dopri5")
    mc1, mc2 = get("MonteCarlo/threads/1"), get("MonteCarlo/threads/2")
    out = {
        "paper_run_wall_s": cv,
        "example_fig08_wall_s": e2e.get("cvode", {}).get("median_s"),
        "example_fig08_euler_wall_s": e2e.get("euler", {}).get("median_s"),
        "example_fig08_note": "whole process, CSV (60 001 rows) and summary JSON written; median of 5",
        "euler_1e-5_wall_s": eu,
        "cvode_vs_euler_ratio": eu / cv if cv and eu else None,
        "cvode_vs_euler_error_band_max_rel_diff": acc["cvode_vs_euler_max_rel_diff"],
        "paper_run_eps1e-6_wall_s": get("PaperRun/cvode_eps1e-6"),
        "odeint_wall_s": od,
        "odeint_stepper": "runge_kutta_dopri5 (controlled, dense output); rosenbrock4 see odeint_rosenbrock4_0.5s_wall_s",
        "odeint_rosenbrock4_0.5s_wall_s": get("Odeint/rosenbrock4_0.5s"),
        "cvode_vs_odeint_ratio": od / cv if cv and od else None,
        "odeint_vs_euler_error_band_max_rel_diff": acc["odeint_vs_euler_max_rel_diff"],
        "controller_update_ns": get("ControllerUpdate/double") * 1e9 if get("ControllerUpdate/double") else None,
        "controller_update_ns_float": get("ControllerUpdate/float") * 1e9 if get("ControllerUpdate/float") else None,
        "rhs_ns": get("Rhs") * 1e9 if get("Rhs") else None,
        "jacobian_ns": get("Jacobian") * 1e9 if get("Jacobian") else None,
        "montecarlo_runs_per_s": {
            "1_thread": 16.0 / mc1 if mc1 else None,
            "2_threads": 16.0 / mc2 if mc2 else None,
        },
        "parallel_efficiency": (mc1 / mc2) / 2.0 if mc1 and mc2 else None,
        "montecarlo_note": "16 runs of fig08 (60 s, continuous CVODE loop, +-10 % spread) per study",
        "montecarlo_runs_scaling_s": {k[len("MonteCarlo/runs/"):]: v for k, v in med.items()
                                      if k.startswith("MonteCarlo/runs/")},
        "sampled_plant_0.5s_wall_s": {"rk4": get("SampledPlant/0"), "cvode_reinit_per_sample": get("SampledPlant/1")},
        "horizon_scaling_s": {k[len("Horizon/"):]: v for k, v in med.items() if k.startswith("Horizon/")},
        "sampled_ts_scaling_s": {k[len("SampledTs/"):]: v for k, v in med.items() if k.startswith("SampledTs/")},
        "repetitions": n,
        "machine": {
            "host": raw["context"].get("host_name"),
            "cpus": raw["context"].get("num_cpus"),
            "mhz_per_cpu": raw["context"].get("mhz_per_cpu"),
            "platform": platform.platform(),
            "date": raw["context"].get("date"),
            "library_build_type": raw["context"].get("library_build_type"),
        },
    }
    tmp = os.path.join(root, "bench.json.tmp")
    with open(tmp, "w") as f:
        json.dump(out, f, indent=2)
    os.replace(tmp, os.path.join(root, "bench.json"))

    def fmt(v, unit):
        return "n/a" if v is None else f"{v:.4g} {unit}"

    rows = [
        ("paper_run_wall_s (CVODE, fig08, 60 s)", fmt(cv, "s")),
        ("euler_1e-5_wall_s (exact-sign Euler, Ts = 1e-5 s)", fmt(eu, "s")),
        ("example_fig08_wall_s (whole process, CVODE, CSV written; target <= 0.1 s)",
         fmt(out["example_fig08_wall_s"], "s")),
        ("example_fig08_euler_wall_s (whole process, Euler 1e-5 s, CSV written)",
         fmt(out["example_fig08_euler_wall_s"], "s")),
        ("cvode_vs_euler_ratio (target >= 20)", fmt(out["cvode_vs_euler_ratio"], "x")),
        ("error bands CVODE vs Euler, max rel. diff (must be <= 1 %)", f"{100 * acc['cvode_vs_euler_max_rel_diff']:.3f} %"),
        ("the same CVODE run with the former eps = 1e-6 m", fmt(get("PaperRun/cvode_eps1e-6"), "s")),
        ("odeint_wall_s (dopri5)", fmt(od, "s")),
        ("cvode_vs_odeint_ratio", fmt(out["cvode_vs_odeint_ratio"], "x")),
        ("odeint rosenbrock4, 0.5 s horizon only", fmt(out["odeint_rosenbrock4_0.5s_wall_s"], "s")),
        ("controller_update_ns double (target <= 50)", fmt(out["controller_update_ns"], "ns")),
        ("controller_update_ns float", fmt(out["controller_update_ns_float"], "ns")),
        ("rhs_ns", fmt(out["rhs_ns"], "ns")),
        ("jacobian_ns (AutoDiff, 12x12)", fmt(out["jacobian_ns"], "ns")),
        ("montecarlo_runs_per_s, 1 thread (16-run study)", fmt(out["montecarlo_runs_per_s"]["1_thread"], "runs/s")),
        ("montecarlo_runs_per_s, 2 threads", fmt(out["montecarlo_runs_per_s"]["2_threads"], "runs/s")),
        ("parallel_efficiency on 2 cores (target >= 0.9)", fmt(out["parallel_efficiency"], "")),
        ("sampled emulation 0.5 s, plant by RK4", fmt(get("SampledPlant/0"), "s")),
        ("sampled emulation 0.5 s, plant by CVODE re-initialized per sample", fmt(get("SampledPlant/1"), "s")),
    ]
    lines = ["| quantity | median |", "|---|---|"] + [f"| {a} | {b} |" for a, b in rows]
    lines += ["", "| scaling benchmark | median |", "|---|---|"]
    for k in sorted(med):
        if k.startswith("Horizon/") or k.startswith("SampledTs") or k.startswith("MonteCarlo/runs/"):
            lines.append(f"| {k} | {med[k]:.4g} s |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(root, "table.md"), "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
