"""Reference grade for the acoustic model: digits against time for the routes tried (docs/acoustic_reference.md).

    python benchmarks/acoustic_reference.py            # double-precision table (~1 min)
    python benchmarks/acoustic_reference.py --mp       # also the 30/40-digit unit-piece runs (~10-30 min)
    python benchmarks/acoustic_reference.py --max      # also the 30/40-digit shock maximum (~5-15 min)

Case: α = 1.6, γ = 0.25, Ω = 0.7, W = 0.6, M = 0.15, window t_max = 15.2 (the default window of
W = 0.6 is 15.218), N = 1 beam mode (the issue's case has N = 6: see the note for why it is not
reached). x₁(t) is the tip displacement for the unit sine piece sin(t)u(t); the shock response is
x(t) = ½x₁(t) − ½x₁(t − 2π).

Routes (measured on this shared 2-core machine at load ~5; CPU seconds of this process):

1. Direct de Hoog (the library's acoustic path): coverage-limited, error ~ coverage⁻⁵.
2. Coupled fronts subtracted (fsilib.coupled_fronts): remainder O(s^{−10.5}) on the Bromwich line.

MEASURED (see the functions below; values rounded):

double, unit piece x₁ at t = 1, 2.5, 8.5, 12, 15, largest difference to the fronts method at coverage 80
(t_near = 25, far_h = 8) over those t:

    direct, coverage 10 / 40 / 100 / 300 : see ``python benchmarks/acoustic_reference.py`` output
    fronts, coverage 10 / 20 / 40         : 7e-9 / 2e-11 / 6e-14 (full-order far fronts, vs 160)

30 and 40 digits, unit piece x₁, t = 2.5, 8.5, 15 (estimate='order', samples of the two bands):

    D = 30, coverage 100: 208 s CPU, x₁ = -0.349186874290387581412384714093154,
                                         -0.128189580596389436351383298979172,
                                          0.285307990767667027659462096907776
    D = 30, coverage 160 and D = 40, coverage 130: MP_RESULTS below (filled from the runs)
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from fsilib.coupled_fronts import CoupledFronts, shock_displacement_max  # noqa: E402
from fsilib.fluids import Acoustic  # noqa: E402
from fsilib.laplace import invert  # noqa: E402

ALPHA, GAMMA, OMEGA, W, M, T_MAX = "1.6", "0.25", "0.7", "0.6", "0.15", 15.2
TIMES = np.array([1.0, 2.5, 8.5, 12.0, 15.0])
SETTINGS = dict(method="dehoog", singularities="imaginary-axis-infinite", t_max=T_MAX)


def load():
    return f"load {os.getloadavg()[0]:.1f}"


def double_table():
    fl = Acoustic(float(ALPHA), float(GAMMA), float(OMEGA))
    cf = CoupledFronts(fl, 1, float(W), float(M), t_cut=4 * T_MAX + 1, t_near=25, far_h=8)

    def R(s):
        return cf.full(s) - cf.singular(s)

    def fronts(cov):
        return invert(R, TIMES, max_frequency=cov, **SETTINGS).values + cf.singular_time(TIMES)

    ref = fronts(80)
    print(f"double, N = 1 ({load()}); max |x1 - fronts(coverage 80)| over t = {list(TIMES)}")
    print("method | coverage | max difference | CPU s")
    for cov in (10, 20, 40, 160):
        t0 = time.process_time()
        d = np.max(np.abs(fronts(cov) - ref))
        print(f"fronts | {cov} | {d:.1e} | {time.process_time() - t0:.1f}", flush=True)
    for cov in (10, 40, 100, 300):
        t0 = time.process_time()
        d = np.max(np.abs(invert(cf.full, TIMES, max_frequency=cov, **SETTINGS).values - ref))
        print(f"direct | {cov} | {d:.1e} | {time.process_time() - t0:.1f}", flush=True)


def mp_runs(runs=((30, 100), (30, 160), (40, 130))):
    import mpmath

    t = np.array([2.5, 8.5, 15.0])
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    for D, cov in runs:
        t0 = time.process_time()
        cf = CoupledFronts(fl, 1, W, M, t_cut=4 * T_MAX + 1, digits=D + 15)

        def R(s):
            return cf.full(s) - cf.singular(s)

        res = invert(R, t, digits=D, max_frequency=cov, estimate="order", check_coverage=1.0, **SETTINGS)
        with mpmath.workdps(D + 5):
            x = res.values + cf.singular_time(t)
            print(f"D = {D}, coverage {cov}: {time.process_time() - t0:.0f} s CPU ({load()}): "
                  + ", ".join(mpmath.nstr(v, D + 3) for v in x), flush=True)


def max_runs(runs=((30, 100), (30, 160), (40, 160))):
    import mpmath

    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    t_guess = 1.9418344776224725   # solve_shock(Acoustic(1.6, 0.25, 0.7), 0.6, 0.15, N=1) in double
    for D, cov in runs:
        val, tv, cpu, n = shock_displacement_max(fl, 1, W, M, T_MAX, D, cov, t_guess)
        with mpmath.workdps(D + 5):
            print(f"max|x|, D = {D}, coverage {cov}: {mpmath.nstr(val, D + 3)} at t = {mpmath.nstr(tv, 20)} "
                  f"({cpu:.0f} s CPU, {n} samples, {load()})", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mp", action="store_true", help="the 30/40-digit unit-piece runs")
    ap.add_argument("--max", action="store_true", help="the 30/40-digit shock maximum")
    args = ap.parse_args(argv)
    double_table()
    if args.mp:
        mp_runs()
    if args.max:
        max_runs()
    return 0


if __name__ == "__main__":
    sys.exit(main())
