"""Reference grade for the acoustic model: digits against time for the routes tried (docs/acoustic_reference.md).

    python benchmarks/acoustic_reference.py            # double-precision table (~1 min)
    python benchmarks/acoustic_reference.py --mp       # also the 30/40-digit unit-piece runs (~10-30 min)
    python benchmarks/acoustic_reference.py --max      # also the 30/40-digit shock maximum (~4 min CPU)
    python benchmarks/acoustic_reference.py --acc      # also the acceleration maximum (~4 min CPU)
    python benchmarks/acoustic_reference.py --n2       # also N = 2 (~6 min CPU)
    python benchmarks/acoustic_reference.py --others   # also two other fluids at 20 digits (~3 min CPU)

Case: α = 1.6, γ = 0.25, Ω = 0.7, W = 0.6, M = 0.15, window t_max = 15.2 (the default window of
W = 0.6 is 15.218), N = 1 beam mode (the issue's case has N = 6: see the note for why it is not
reached). x₁(t) is the tip displacement for the unit sine piece sin(t)u(t); the shock response is
x(t) = ½x₁(t) − ½x₁(t − 2π).

Routes (measured on this shared 2-core machine at load ~5; CPU seconds of this process):

1. Direct de Hoog (the library's acoustic path): coverage-limited, error ~ coverage⁻⁵.
2. Coupled fronts subtracted (fsilib.coupled_fronts): remainder O(s^{−10.5}) on the Bromwich line.

MEASURED (load 5-8; the full discussion is docs/acoustic_reference.md):

double, unit piece x₁ at t = 1, 2.5, 8.5, 12, 15, max difference to the fronts method at coverage 80
(far fronts beyond 25 dropped), and CPU s:

    fronts coverage 10 / 20 / 40 / 160 :  6.6e-9 / 5.0e-11 / 5.7e-14 / 5.7e-14   (0.3 / 0.4 / 0.4 / 1.6 s)
    direct coverage 10 / 40 / 100 / 300 : 2.3e-6 / 9.9e-9 / 2.4e-10 / 2.4e-10   (0.2 / 0.4 / 0.8 / 2.9 s)
    (the 2.4e-10 floor is the double fronts run's aliasing at t = 2.5; the 30-digit values confirm
    the direct path there)

high precision, unit piece x₁(2.5), x₁(8.5), x₁(15) (estimate='order'; two bands):

    D = 30, coverage 100:  208 s  -0.349186874290387581412384714093  -0.128189580596389436351383298979  0.285307990767667027659462096908
    D = 30, coverage 160:  324 s  -0.349186874290387581412736717474  -0.128189580596389440411206690789  0.285307990767666949606113295167
    D = 40, coverage 130:  349 s  -0.349186874290387581412806798469  -0.128189580596389440003340169752  0.285307990767666957387403105334
    30/160 vs 40/130: 7.0e-23, 4.1e-19, 7.8e-18 (22, 18, 17 digits); estimate |x(100) - x(160)|
    3.5e-22, 4.1e-18, 7.8e-17 covers it

sine-shock maximum max|x(1, t)|, N = 1 (one band, Newton from the double solve_shock time):

    D = 30, coverage 100:   51 s, 326 samples  0.271206995962402996891427164882771
    D = 30, coverage 160:   78 s, 471 samples  0.271206995962402996891427164882771
    D = 40, coverage 130:   89 s, 422 samples  0.2712069959624029968914271648827707394957542
    direct double, coverage 300: 0.27120699596235825; solve_shock default double: 0.2712070154310578

sine-shock maximum of the absolute acceleration, max|ẍ_a(1, t)|/(1/2), N = 1:

    D = 20, coverage 60:    29 s, 205 samples  2.1795481438507371407809
    D = 30, coverage 100:   54 s, 326 samples  2.17954814385074158167299174237996
    D = 30, coverage 160:   77 s, 471 samples  2.17954814385074158167299174237996
    D = 40, coverage 130:   89 s, 422 samples  2.179548143850741581672991742379963397979736
    direct double, coverage 128 omega_1: 2.179548143307499; solve_shock default double: 2.179572

displacement maximum, N = 2 (omega_2 = 13.2), D = 30: coverage 320 (143 s, 859 samples) and 480 (195 s,
1246 samples) both 0.269352394498594271965430380078033; solve_shock double 0.2693523967201765

displacement maxima, N = 1, two other fluids (--others; load ~1):

    alpha, gamma, Omega = 1.6, 0.25, 2; W = 0.6, M = 0.15: D = 20, coverage 60 (24 s, 350 samples) and 100
    (33 s, 544 samples) both 0.30966045659145791102418; solve_shock double 0.309660448796683
    alpha, gamma, Omega = 3, 0.25, 0.5; W = 1, M = 0.3: D = 20, coverage 60 (16 s, 282 samples)
    0.11649509747073544252416, coverage 100 (23 s, 430 samples) 0.11649509747073538701301;
    solve_shock double 0.11649501108950153
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from fsilib.coupled_fronts import CoupledFronts, shock_acceleration_max, shock_displacement_max  # noqa: E402
from fsilib.fluids import Acoustic  # noqa: E402
from fsilib.laplace import invert  # noqa: E402

ALPHA, GAMMA, OMEGA, W, M, T_MAX = "1.6", "0.25", "0.7", "0.6", "0.15", 15.2
TIMES = np.array([1.0, 2.5, 8.5, 12.0, 15.0])
#: the default window of W = 0.6 (fsilib.responses.default_window), used by the maxima runs
WINDOW = 15.218279195238617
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


def max_runs(runs=((30, 100), (30, 160), (40, 130))):
    import mpmath

    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    t_guess = 1.9418344776224725   # solve_shock(Acoustic(1.6, 0.25, 0.7), 0.6, 0.15, N=1) in double
    for D, cov in runs:
        val, tv, cpu, n = shock_displacement_max(fl, 1, W, M, WINDOW, D, cov, t_guess)
        with mpmath.workdps(D + 5):
            print(f"max|x|, D = {D}, coverage {cov}: {mpmath.nstr(val, D + 3)} at t = {mpmath.nstr(tv, 20)} "
                  f"({cpu:.0f} s CPU, {n} samples, {load()})", flush=True)


def acc_runs(runs=((20, 60), (30, 100), (30, 160), (40, 130))):
    import mpmath

    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    t_guess = 1.9950215705714973   # solve_shock(Acoustic(1.6, 0.25, 0.7), 0.6, 0.15, N=1) in double
    for D, cov in runs:
        val, tv, cpu, n = shock_acceleration_max(fl, 1, W, M, WINDOW, D, cov, t_guess)
        with mpmath.workdps(D + 5):
            print(f"max|a|/(1/2), D = {D}, coverage {cov}: {mpmath.nstr(val, D + 3)} at t = {mpmath.nstr(tv, 20)} "
                  f"({cpu:.0f} s CPU, {n} samples, {load()})", flush=True)


def n2_runs(runs=((30, 320), (30, 480))):
    import mpmath

    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    t_guess = 1.9474062964896783   # solve_shock(Acoustic(1.6, 0.25, 0.7), 0.6, 0.15, N=2) in double
    for D, cov in runs:
        val, tv, cpu, n = shock_displacement_max(fl, 2, W, M, WINDOW, D, cov, t_guess)
        with mpmath.workdps(D + 5):
            print(f"N = 2 max|x|, D = {D}, coverage {cov}: {mpmath.nstr(val, D + 3)} ({cpu:.0f} s CPU, {n} samples)",
                  flush=True)


#: fluids whose first resonances lie just above the default coverage (benchmarks/acoustic_coverage.py):
#: (α, γ, Ω), W, M; N = 1, displacement maximum
OTHERS = ((("1.6", "0.25", "2"), "0.6", "0.15"), (("3", "0.25", "0.5"), "1", "0.3"))


def other_runs(runs=((20, 60), (20, 100))):
    import mpmath

    from fsilib.responses import default_window, solve_shock

    for params, W_, M_ in OTHERS:
        fl = Acoustic(*params)
        double = solve_shock(Acoustic(*map(float, params)), float(W_), float(M_), N=1)
        window = float(default_window(float(W_)))
        for D, cov in runs:
            val, tv, cpu, n = shock_displacement_max(fl, 1, W_, M_, window, D, cov, double.time_of_max_displacement)
            with mpmath.workdps(D + 5):
                print(f"alpha, gamma, Omega = {', '.join(params)}, W = {W_}, M = {M_}, N = 1: max|x|, D = {D}, "
                      f"coverage {cov}: {mpmath.nstr(val, D + 3)} ({cpu:.0f} s CPU, {n} samples); "
                      f"solve_shock double {double.max_tip_displacement!r}", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mp", action="store_true", help="the 30/40-digit unit-piece runs")
    ap.add_argument("--max", action="store_true", help="the 30/40-digit shock maximum")
    ap.add_argument("--acc", action="store_true", help="the 20/30/40-digit acceleration maximum")
    ap.add_argument("--n2", action="store_true", help="the N = 2 displacement maximum at 30 digits")
    ap.add_argument("--others", action="store_true", help="two other fluids' displacement maxima at 20 digits")
    args = ap.parse_args(argv)
    double_table()
    if args.mp:
        mp_runs()
    if args.max:
        max_runs()
    if args.acc:
        acc_runs()
    if args.n2:
        n2_runs()
    if args.others:
        other_runs()
    return 0


if __name__ == "__main__":
    sys.exit(main())
