"""How the sine-shock design quantities converge with the number of beam modes N.

Prints, for the paper's cases (alpha = 2, gamma = 0.2, M = 1/8; W = 0.3 and 1; in vacuo,
potential, viscous beta = 1000), max_t |x(1, t)| and max_t |ẍ_a(1, t)|/½ for each N, their relative
difference to the largest N computed, and the wall time of each solve::

    python benchmarks/convergence_in_N.py [--fluids vacuo,potential,viscous] [--N 1,2,3,4,6,8,10,12,16,20,24]

The displacement converges like N^-5 (static part of the omitted modes ~ lambda^-5); the absolute
acceleration slowly and irregularly (relative differences 1e-5 - 1e-4 up to N ~ 20: every mode
answers the slope jumps of the imposed acceleration at t = 0 and 2 pi).
"""
import argparse
import time
import warnings

from fsilib import fluids
from fsilib.responses import solve_shock


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fluids", default="vacuo,potential,viscous")
    p.add_argument("--N", default="1,2,3,4,6,8,10,12,16,20,24")
    p.add_argument("--W", default="0.3,1")
    args = p.parse_args()
    Ns = [int(x) for x in args.N.split(",")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        models = {"vacuo": fluids.InVacuo(), "potential": fluids.Potential(2.0, 0.2),
                  "viscous": fluids.Viscous(2.0, 0.2, 1000.0)}
    for name in args.fluids.split(","):
        for W in (float(w) for w in args.W.split(",")):
            rows = []
            for N in Ns:
                t0 = time.perf_counter()
                r = solve_shock(models[name], W, 0.125, N=N)
                rows.append((N, float(r.max_tip_displacement), float(r.max_tip_acceleration_ratio),
                             time.perf_counter() - t0))
            _, x_ref, a_ref, _ = rows[-1]
            print(f"\n{name}, W = {W} (reference N = {rows[-1][0]})")
            print("| N | max x(1,t) | rel. diff | max|ẍ_a|/½ | rel. diff | time |")
            print("|---|---|---|---|---|---|")
            for N, x, a, sec in rows:
                print(f"| {N} | {x:.10f} | {abs(x - x_ref) / x_ref:.1e} | {a:.6f} | {abs(a - a_ref) / a_ref:.1e} | {sec:.2f} s |")


if __name__ == "__main__":
    main()
