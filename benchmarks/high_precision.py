"""Cost of the reference-grade (mpmath-precision) paths: Bessel functions, acoustic and potential kernels,
one 30-digit acoustic tip history.

    python benchmarks/high_precision.py                  # everything but the full history (~5-10 min)
    python benchmarks/high_precision.py --quick          # Bessel table and one sample per precision
    python benchmarks/high_precision.py --history-run    # also run the full 30-digit history (old row 4)
    python benchmarks/high_precision.py --history-full   # only row 5: the 30-digit history, in full
    python benchmarks/high_precision.py --history-estimate  # only row 6: row 5 extrapolated (minutes)

Every timing line carries the machine load (os.getloadavg(), 1-minute value) when it was taken:
this is a shared 2-core machine, and a load of L > 2 inflates wall times by roughly L/2.

Sections
--------
1. Scaled Bessel e^{-z}I_nu, e^{z}K_nu (nu = 0, 1) per call, median over nu and the angles of the
   row: mpmath (the reference), fsilib's own series/Hankel backend, Arb (python-flint), scipy in
   double; worst relative disagreement with mpmath over the row.
2. One acoustic s-sample Ĉ_i, Ĉ (N = 9, α = 2, γ = 0.2, Ω = 1) at 20/30/50 digits for several |s|
   (the number of directly summed q grows like 2|Ωs|/(πγ)), and at 20 digits once with the plain
   mpmath path (``MP_BACKEND="mpmath"``, no Arb sums), the code before this benchmark.
3. The potential added mass A (N = 9) at 30 digits and in double precision.
4. A 30-digit tip history of the acoustic model (1000 points, N = 9, W = 0.3, M = 1/8): the de Hoog
   sample set is drawn with a trivial transform (which measures the inversion's own cost), then
   the kernel cost is extrapolated from timed samples spread over |s|.
5. The issue's target row: that history run in full on t = linspace(0, t_max, 1000) (the prepared
   inversion draws only the bands of this grid, 0..9 and 12 for the piece delayed by 2π): CPU and
   wall time, samples, and the max error estimate over all t and ≥ 0.1 away from the acoustic fronts
   t_j = j(α−1)Ω of both pieces.
6. Row 5's cost extrapolated (marked as such) from blocks of consecutive samples per band, timed
   after the band's tables are warm.
"""
import argparse
import math
import os
import statistics
import time

import mpmath
import numpy as np
import scipy.special as sc

from fsilib import _arb, _special, beam, laplace
from fsilib.fluids import Acoustic, Potential
from fsilib.responses import default_window


def load():
    return f"load {os.getloadavg()[0]:.1f}"


def timed(f, repeat=3):
    best = math.inf
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


# ------------------------------------------------------------------------------------------- 1
def bessel_table(D=30):
    print(f"\n1. Scaled Bessel I_0, I_1, K_0, K_1 at {D} digits: median ms per call (worst rel. error vs mpmath)")
    backends = [("mpmath", _special.ive_reference, _special.kve_reference),
                ("series", _special.ive_series, _special.kve_series)]
    if _arb.AVAILABLE:
        backends.append(("arb", _arb.ive_arb, _special._kve_arb))
    angles = (0.0, 0.7, math.pi / 2, math.pi / 2 + 0.5)
    print(f"   {'|z|':>7} " + " ".join(f"{n + ' I':>18} {n + ' K':>18}" for n, _, _ in backends)
          + f" {'scipy I':>9} {'scipy K':>9}")
    for r in (1e-3, 1.0, 3.0, 10.0, 30.0, 60.0, 100.0, 1e3, 1e4):
        with mpmath.workdps(D):
            zs = [mpmath.mpc(r * math.cos(a), r * math.sin(a)) for a in angles]
            refs = {}
            cols = []
            for name, fi, fk in backends:
                for kind, f in (("I", fi), ("K", fk)):
                    ts, errs = [], []
                    for z in zs:
                        for nu in (0, 1):
                            t, v = timed(lambda: f(nu, z), repeat=1 if name == "mpmath" else 3)
                            ts.append(t)
                            key = (kind, nu, z.real, z.imag)
                            if name == "mpmath":
                                refs[key] = v
                            else:
                                with mpmath.workdps(D + 5):
                                    errs.append(float(abs(v - refs[key]) / abs(refs[key])))
                    err = f"({max(errs):.0e})" if errs else ""
                    cols.append(f"{statistics.median(ts) * 1e3:9.3f}{err:>9}")
        zd = np.array([complex(z) for z in zs])
        with np.errstate(all="ignore"):   # e^{-z} I(z) overflows in double for Re z < 0, |z| ≥ 1e3
            ti, _ = timed(lambda: [_special.ive_np(nu, zd) for nu in (0, 1)], repeat=5)
            tk, _ = timed(lambda: [_special.kve_np(nu, zd) for nu in (0, 1)], repeat=5)
        print(f"   {r:7.0e} " + " ".join(f"{c:>18}" for c in cols)
              + f" {ti / 8 * 1e3:9.4f} {tk / 8 * 1e3:9.4f}   [{load()}]")


# ------------------------------------------------------------------------------------------- 2
FLUID = dict(alpha=2.0, gamma=0.2, Omega=1.0)


def acoustic_sample(D, s, N=9):
    fluid = Acoustic(**FLUID)
    with mpmath.workdps(D):
        sv = np.array([mpmath.mpc(s)], dtype=object)
    t, k = timed(lambda: fluid.kernels(sv, N, digits=D), repeat=1)
    return t, k


def acoustic_samples(precisions=(20, 30, 50), s_values=(0.1 + 10j, 0.1 + 100j, 0.1 + 250j), reference=True):
    print("\n2. One acoustic s-sample (N = 9, alpha = 2, gamma = 0.2, Omega = 1): wall s (direct q-terms)")
    for D in precisions:
        for s in s_values:
            t, k = acoustic_sample(D, s)
            print(f"   D = {D:2d}  s = {s!s:>12}  {t:8.2f} s  (Q0 = {k.Q})   [{load()}]")
    if reference:
        saved = (_special.MP_BACKEND, _arb.AVAILABLE)
        _special.MP_BACKEND, _arb.AVAILABLE = "mpmath", False
        try:
            s = 0.1 + 10j
            t, k = acoustic_sample(20, s)
            print(f"   plain mpmath path (before): D = 20  s = {s}  {t:8.2f} s  (Q0 = {k.Q})   [{load()}]")
        finally:
            _special.MP_BACKEND, _arb.AVAILABLE = saved


# ------------------------------------------------------------------------------------------- 3
def potential():
    print("\n3. Potential added mass A (N = 9, alpha = 2, gamma = 0.2)")
    t30, A30 = timed(lambda: Potential(2.0, 0.2).added_mass(9, digits=30), repeat=1)
    td, Ad = timed(lambda: Potential(2.0, 0.2).added_mass(9), repeat=1)
    with mpmath.workdps(30):
        err = max(abs(x - y) for x, y in zip(Ad.ravel(), A30.ravel())) / max(abs(v) for v in A30.ravel())
    print(f"   30 digits {t30:6.2f} s   double {td:6.3f} s   max|A_double - A_30|/max|A| = {float(err):.1e}   [{load()}]")


# ------------------------------------------------------------------------------------------- 4
def history(run=False, W=0.3, M=0.125, N=9, D=30, n_points=1000, n_timed=12):
    print(f"\n4. 30-digit acoustic tip history: {n_points} points, N = {N}, W = {W}, M = {M}, de Hoog")
    t_max = float(default_window(W))
    omega_max = max(W * float(beam.eigenvalue(N)) ** 2, 1.0)
    # t = 0 excluded: the initial-value theorem samples s up to ~1e14 (see the report), where the
    # direct q-sum of the acoustic kernels would need ~1e14 terms
    t = np.linspace(t_max / n_points, t_max, n_points)
    drawn = []

    def trivial(s):
        drawn.extend(complex(v) for v in s)
        return np.array([1 / (v * v + 1) for v in s], dtype=object)[:, None]

    pieces = [(0.0, trivial), (2 * math.pi, trivial)]
    t0 = time.perf_counter()
    laplace.invert_delayed(pieces, t, method="dehoog", digits=D, max_frequency=omega_max,
                           singularities="imaginary-axis-infinite", t_max=t_max)
    t_inv = time.perf_counter() - t0
    s_all = np.array(drawn)
    uniq = np.unique(np.round(s_all, 12))
    print(f"   t_max = {t_max:.3f}, omega_max = {omega_max:.1f}: the inversion draws {len(s_all)} samples "
          f"({len(uniq)} distinct), max|s| = {np.max(np.abs(s_all)):.3g}; inversion alone (trivial F) {t_inv:.1f} s   [{load()}]")
    fluid = Acoustic(**FLUID)
    q0 = np.array([int(fluid.tail_start([s], N, D)[0][0]) for s in uniq])
    order = np.argsort(np.abs(uniq))
    picks = order[np.linspace(0, len(order) - 1, n_timed).astype(int)]
    costs = []
    with mpmath.workdps(43):   # the working precision the de Hoog inversion sets for its samples
        for i in picks:
            sv = np.array([mpmath.mpc(uniq[i])], dtype=object)
            tt, _ = timed(lambda: fluid.kernels(sv, N, digits=43), repeat=1)
            costs.append((q0[i], tt))
    qs, ts = np.array([c[0] for c in costs], float), np.array([c[1] for c in costs])
    a, b = np.polyfit(qs, ts, 1)                     # cost ≈ a Q0 + b per sample
    total = float(np.sum(a * q0 + b))
    print(f"   kernel cost per sample ≈ {a * 1e3:.2f} ms · Q0 + {b:.2f} s (fit over {n_timed} timed samples, "
          f"Q0 = {int(qs.min())}..{int(qs.max())}); mean Q0 over the sample set = {q0.mean():.0f}   [{load()}]")
    print(f"   extrapolated kernels for the history: {total:.0f} s = {total / 3600:.2f} h "
          f"(+ inversion {t_inv:.0f} s, + the coupled solves)")
    if run:
        from fsilib.responses import InvertedSolution

        sol = InvertedSolution(Acoustic(**FLUID), N, W, M, t_max, digits=D)
        t0 = time.perf_counter()
        res = sol.tip_displacement(t)
        print(f"   full history: {time.perf_counter() - t0:.0f} s, samples_drawn = {sol.samples_drawn}, "
              f"max error estimate = {float(np.max(res.error_estimate)):.2e}   [{load()}]")


# ------------------------------------------------------------------------------------------- 5
def history_full(W=0.3, M=0.125, N=9, D=30, n_points=1000, away=0.1):
    """The issue's target row: one 30-digit acoustic tip history, run in full (no extrapolation)."""
    from fsilib.responses import InvertedSolution

    print(f"\n5. 30-digit acoustic tip history, run in full: {n_points} points on [0, t_max], N = {N}, "
          f"W = {W}, M = {M}, alpha = 2, gamma = 0.2, Omega = 1, de Hoog   [{load()}]")
    t_max = float(default_window(W))
    t = np.linspace(0, t_max, n_points)
    fluid = Acoustic(**FLUID)
    c0, w0 = time.process_time(), time.perf_counter()
    sol = InvertedSolution(fluid, N, W, M, t_max, digits=D)
    res = sol.tip_displacement(t)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    err = np.asarray(res.error_estimate, dtype=float)
    # "jumps": the acoustic fronts t_j = j (alpha - 1) Omega of each sine piece (delays 0 and 2 pi), where
    # c_i(t) and C(t) jump and the de Hoog estimate rises
    step = (fluid.alpha - 1) * fluid.Omega
    fronts = np.concatenate([d + step * np.arange(0, t_max / step + 1) for d in (0.0, 2 * math.pi)])
    dist = np.min(np.abs(t[:, None] - fronts[None, :]), axis=1)
    far = dist >= away
    peak = max(abs(float(v)) for v in res.values)
    print(f"   cpu {cpu:.0f} s, wall {wall:.0f} s, {sol.samples_drawn} samples; max |x(1,t)| = {peak:.6g}; "
          f"max error estimate {np.max(err):.2e} (all t), {np.max(err[far]):.2e} (>= {away} from the fronts, "
          f"{int(far.sum())} points)   [{load()}]")
    return res


def history_estimate(W=0.3, M=0.125, N=9, D=30, n_points=1000, blocks=3, block=6, seed=0):
    """Row 6: the cost of the history of row 5, extrapolated (clearly an estimate) from timed blocks.

    The bands the grid needs are found with a trivial transform (exactly the s of the real run);
    in every band ``blocks`` runs of ``block`` consecutive samples (random starts) are timed after
    the caches (tables up to the band's largest Q0) are warm, and the band's cost is its sample count
    times the mean CPU time per sample. Warm-up (table building) is timed and added once.
    """
    from fsilib.responses import InvertedSolution

    print(f"\n6. 30-digit acoustic tip history, EXTRAPOLATED from {blocks} x {block} timed samples per band "
          f"(grid of row 5)   [{load()}]")
    t_max = float(default_window(W))
    t = np.linspace(0, t_max, n_points)
    sol = InvertedSolution(Acoustic(**FLUID), N, W, M, t_max, digits=D)
    drawn = {}
    kw = sol._settings()
    prep = laplace.prepare(lambda s: np.array([1 / (v * v + 1) for v in s], dtype=object)[:, None], t_max,
                           method="dehoog", digits=D, grid=np.concatenate([t[t > d] - d for d in (0.0, 2 * math.pi)]), **kw)
    rng = np.random.default_rng(seed)
    work = prep._c.work
    total_cpu, warm_cpu = 0.0, 0.0
    for j in sorted(prep._bands):
        b = prep._bands[j]
        s_band = np.concatenate(b.s)
        with mpmath.workdps(work):
            c0 = time.process_time()
            sol._tip_H(s_band[-2:])                 # warm-up: tables up to the band's largest Q0
            warm_cpu += time.process_time() - c0
            per = []
            for _ in range(blocks):
                k = int(rng.integers(0, len(s_band) - block))
                c0 = time.process_time()
                sol._tip_H(s_band[k:k + block])
                per.append((time.process_time() - c0) / block)
        cost = float(np.mean(per)) * len(s_band)
        total_cpu += cost
        print(f"   band {j:2d}: T = {b.T:.4g}, {len(s_band)} samples, {np.mean(per) * 1e3:7.1f} ms/sample "
              f"(blocks {', '.join(f'{x * 1e3:.0f}' for x in per)}) -> {cost:6.0f} s   [{load()}]")
    print(f"   estimated CPU for the history's samples: {total_cpu:.0f} s + warm-up {warm_cpu:.0f} s "
          f"(+ the inversion itself, row 4's trivial-F time)")
    return total_cpu + warm_cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="Bessel table and one sample per precision")
    ap.add_argument("--history-run", action="store_true", help="also run the full 30-digit history (old row 4)")
    ap.add_argument("--history-full", action="store_true", help="only row 5: the full 30-digit acoustic history")
    ap.add_argument("--history-estimate", action="store_true", help="only row 6: row 5 extrapolated from timed samples")
    args = ap.parse_args()
    print(f"python-flint available: {_arb.AVAILABLE}; MP_BACKEND = {_special.MP_BACKEND!r}; {load()}")
    if args.history_full:
        history_full()
        return
    if args.history_estimate:
        history_estimate()
        return
    bessel_table()
    if args.quick:
        acoustic_samples(s_values=(0.1 + 10j,), reference=False)
        potential()
        return
    acoustic_samples()
    potential()
    history(run=args.history_run)
    history_full()


if __name__ == "__main__":
    main()
