#!/usr/bin/python3
"""Is the gap observable from the controller's own signals? An offline estimate of d from a run.

usage: gap_observability.py RUN.csv D T0 T1 [M2 K2 B2]

RUN.csv: a run of the paper's cascade or play_inverse (its CSV has Gamma_hat and x4_hat);
D: the nominal gap d [m] (the start of the estimate); [T0, T1]: the time window [s];
M2 [kg], K2 [N/m], B2 [N·s/m]: the controller's nominal values (default the paper's 0.49,
77.81, 1.84).

Observer (28)'s drift is k2/m2·(x1 − x3) (adrc/paper_adrc.hpp), so with m2·ẍ3 = −k2·p − b2·ẋ3
(p the spring-2 deflection the gap holds) its filtered injection Γ̂ ≈ k2/m2·(Δx − p) − b2/m2·ẋ3,
Δx = x3 − x1, and
    q = m2/k2·Γ̂ + b2/k2·x̂4 ≈ Δx − p,
which is ±d/2 in contact and inside (−d/2, d/2) otherwise (the play operator). The estimate ĥ
of d/2 is the fixed point of ĥ = mean(|q| over the window's samples with 0.9·ĥ <= |q| <= 1.1·ĥ),
iterated from D/2: the contact cluster of |q|. Prints 2ĥ [m] and 2ĥ/D, and the share of samples
in the final band. Errors: the ±10 % parameter mismatch enters through (k2/m2)·p and b2·ẋ3,
and Γ̂ lags by the Butterworth filter (34). docs/improved.md uses it to ask whether a gap
estimator could serve the Monte Carlo goals.
"""
import sys

from run_csv import named_rows

COLUMNS = ("t", "Gamma_hat", "x4_hat")  # read by name from the CSV header


def main(path, d, t0, t1, m2, k2, b2):
    if not (d > 0 and t1 > t0 and m2 > 0 and k2 > 0 and b2 >= 0):
        sys.exit(f"gap_observability.py: need D, M2, K2 > 0, B2 >= 0 and T1 > T0, got D = {d}, "
                 f"[{t0}, {t1}], M2 = {m2}, K2 = {k2}, B2 = {b2}")
    q = [abs(m2 / k2 * r["Gamma_hat"] + b2 / k2 * r["x4_hat"])
         for r in named_rows(path, COLUMNS, "gap_observability.py", "not a cascade run?") if t0 <= r["t"] <= t1]
    if not q:
        sys.exit(f"gap_observability.py: {path} has no samples in [{t0}, {t1}] s")
    h, band = d / 2, []
    for _ in range(200):
        band = [v for v in q if 0.9 * h <= v <= 1.1 * h]
        if not band:
            sys.exit(f"gap_observability.py: no sample of |q| within ±10 % of {h:.4g} m: no contact cluster")
        h_next = sum(band) / len(band)
        if h_next == h:
            break
        h = h_next
    print(f"{path}: estimated d = {2 * h:.4g} m ({2 * h / d:.4f} of D = {d:g} m); "
          f"{100.0 * len(band) / len(q):.1f} % of the samples in its ±10 % band")


if __name__ == "__main__":
    if len(sys.argv) not in (5, 8):
        sys.exit(__doc__)
    try:
        a = [float(x) for x in sys.argv[2:]]
        main(sys.argv[1], *a[:3], *(a[3:] if len(a) == 6 else (0.49, 77.81, 1.84)))
    except (OSError, ValueError) as e:
        sys.exit(f"gap_observability.py: {e}")
