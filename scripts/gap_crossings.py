#!/usr/bin/python3
"""How often m1 changes sides inside the backlash gap, in a play-inverse run's CSV.

usage: gap_crossings.py RUN.csv D T0 T1

RUN.csv: a run of controller.kind = play_inverse (its CSV has the deflection_hat column p̂);
D: the nominal gap d [m]; [T0, T1]: the time window [s].

m1's place in the gap is q = x3 − x1 − p̂ ∈ [−d/2, d/2] (adrc/play_inverse_adrc.hpp): ±d/2 is
contact on either side. A side change is a pass from q > d/4 to q < −d/4 or back. Prints the
count, the rate per second and max|u| [V] over the window, and the share of samples at
|u| >= 9.999 V (the emulations' amplifier limit is 10 V). docs/improved.md uses it to tell the
reference's reversals (2 per period) from a cycle of the inverse across the gap.
"""
import sys

from run_csv import named_rows

COLUMNS = ("t", "x1", "x3", "u", "deflection_hat")  # read by name from the CSV header


def main(path, d, t0, t1):
    if not (d > 0 and t1 > t0):
        sys.exit(f"gap_crossings.py: need D > 0 and T1 > T0, got D = {d}, [{t0}, {t1}]")
    side = changes = n = at_limit = 0
    u_max = 0.0
    for r in named_rows(path, COLUMNS, "gap_crossings.py", "not a play_inverse run?"):
        t = r["t"]
        if t < t0 or t > t1:
            continue
        q = r["x3"] - r["x1"] - r["deflection_hat"]
        s = 1 if q > d / 4 else (-1 if q < -d / 4 else 0)
        if s and side and s != side:
            changes += 1
        if s:
            side = s
        u = abs(r["u"])
        n += 1
        at_limit += u >= 9.999
        u_max = max(u_max, u)
    if n == 0:
        sys.exit(f"gap_crossings.py: {path} has no samples in [{t0}, {t1}] s")
    print(f"{path}: {changes} side changes in [{t0:g}, {t1:g}] s ({changes / (t1 - t0):.2f}/s); "
          f"max|u| {u_max:.3g} V, at 10 V in {100.0 * at_limit / n:.2f} % of the samples")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    try:
        main(sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]))
    except (OSError, ValueError) as e:
        sys.exit(f"gap_crossings.py: {e}")
