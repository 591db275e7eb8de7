"""Accuracy, sample counts and timings of fsilib.laplace on analytic transform pairs.

    python benchmarks/laplace_accuracy.py            # everything (~1-2 min)
    python benchmarks/laplace_accuracy.py --quick    # skip the 30-digit ω = 200 row and the QD scan

Columns: method, pair, window, max |error| / max |f| over the grid (t = 0 included where f(0+) is
finite), max(error estimate)/max(error), number of F samples, wall time (s). The QD scan shows where
a *pure* de Hoog QD table (no directly summed head) breaks down in double precision.
"""
import argparse
import time

import mpmath
import numpy as np
import scipy.special as sc

from fsilib.laplace import invert


def vec(f):
    return lambda s: np.array([f(x) for x in s], dtype=object)


def pairs_double():
    out = [("1/(s+1)", lambda s: 1 / (s + 1), lambda t: np.exp(-t), 10.0, 0.0, True)]
    for w in (1, 50, 200):
        for tmax in (20.0, 100.0):
            out.append((f"1/(s²+{w}²)", (lambda s, w=w: 1 / (s * s + w * w)),
                        (lambda t, w=w: np.sin(w * t) / w), tmax, float(w), True))
    out += [("1/√s", lambda s: 1 / np.sqrt(s), lambda t: 1 / np.sqrt(np.pi * t), 10.0, 0.0, False),
            ("e^{-√s}/s", lambda s: np.exp(-np.sqrt(s)) / s,
             lambda t: np.where(t > 0, sc.erfc(1 / (2 * np.sqrt(np.maximum(t, 1e-300)))), 0.0), 10.0, 0.0, True),
            ("(1-e^{-s})/s |t-1|≥0.2", lambda s: (1 - np.exp(-s)) / s, lambda t: (t < 1) * 1.0, 3.0, 100.0, True)]
    return out


def row(*cols):
    print("  ".join(f"{c:<26}" if i == 1 else f"{c:<9}" for i, c in enumerate(cols)))


def bench_double():
    print("== double precision ==")
    row("method", "pair", "t_max", "err/peak", "est/err", "samples", "time[s]")
    for name, F, f, tmax, wmax, with0 in pairs_double():
        n = int(round(tmax / 0.005)) + 1
        t = np.linspace(0, tmax, n)
        if not with0:
            t = t[1:]
        for method in ("dehoog", "fourier"):
            t0 = time.perf_counter()
            res = invert(F, t, method=method, max_frequency=wmax)
            dt = time.perf_counter() - t0
            exact = f(t)
            err = np.abs(res.values - exact)
            if "|t-1|" in name:
                keep = np.abs(t - 1) >= 0.2
                err, est = err[keep], res.error_estimate[keep]
            else:
                est = res.error_estimate
            peak = np.abs(exact).max()
            row(method, name, f"{tmax:g}", f"{err.max() / peak:.1e}", f"{est.max() / err.max():.1f}",
                res.settings["n_samples"], f"{dt:.2f}")


def bench_samples():
    print("\n== samples needed for ω = 200 (double, default settings) ==")
    row("method", "window", "estimate", "samples", "bands", "time[s]")
    for tmax in (20.0, 100.0):
        t = np.linspace(0, tmax, int(tmax / 0.005) + 1)
        for method in ("dehoog", "fourier"):
            for estimate in ("midpoint", "order"):
                t0 = time.perf_counter()
                res = invert(lambda s: 1 / (s * s + 4e4), t, method=method, max_frequency=200, estimate=estimate)
                dt = time.perf_counter() - t0
                row(method, f"[0, {tmax:g}]", estimate, res.settings["n_samples"], len(res.settings["bands"]),
                    f"{dt:.2f}")


def bench_mp(quick):
    print("\n== 30 digits (t = 0.5, 3.3, 17, 60.25, 99.9 for sines; error absolute) ==")
    row("method", "pair", "max err", "max est", "samples", "work dps", "time[s]")
    tt = np.array([0.5, 3.3, 17.0, 60.25, 99.9])
    cases = [("1/(s+1)", lambda s: 1 / (s + 1), lambda t: mpmath.exp(-t), np.array([0.1, 1.0, 5.0]), 0.0)]
    for w in (1, 50) + (() if quick else (200,)):
        cases.append((f"1/(s²+{w}²)", (lambda s, w=w: 1 / (s * s + w * w)), (lambda t, w=w: mpmath.sin(w * t) / w), tt, float(w)))
    cases.append(("e^{-√s}/s", lambda s: mpmath.exp(-mpmath.sqrt(s)) / s,
                  lambda t: mpmath.erfc(1 / (2 * mpmath.sqrt(t))), np.array([0.05, 1.0, 7.5]), 0.0))
    for name, F, f, t, wmax in cases:
        for method in ("dehoog", "talbot"):
            kw = {"max_frequency": wmax} if method == "dehoog" else {"poles_bound": wmax}
            if method == "talbot" and wmax * t.max() > 300:
                row(method, name, "(skipped: M ≥ 2.5 ω t = %d per t)" % int(2.5 * wmax * t.max()), "", "", "", "")
                continue
            t0 = time.perf_counter()
            res = invert(vec(F), t, method=method, digits=30, **kw)
            dt = time.perf_counter() - t0
            with mpmath.workdps(60):
                err = max(float(abs(v - f(mpmath.mpf(x)))) for v, x in zip(res.values, t))
            row(method, name, f"{err:.1e}", f"{res.error_estimate.max():.1e}", res.settings["n_samples"],
                res.settings["working_digits"], f"{dt:.2f}")


def bench_qd_breakdown():
    print("\n== pure QD table (no head) in double: error/peak of sin(ωt)/ω on t ∈ (10, 20], T = 40 ==")
    Ms = (10, 20, 30, 40, 60, 100, 150)
    print("c = ωT/π   " + "  ".join(f"M={M:<5}" for M in Ms))
    t = np.linspace(10.01, 20, 400)
    for c in (4, 8, 10, 12, 14, 16, 20, 24, 30):
        w = c * np.pi / 40
        errs = []
        for M in Ms:
            res = invert(lambda s: 1 / (s * s + w * w), t, M=M, t_max=20.0, estimate="order")
            errs.append(np.abs(res.values - np.sin(w * t) / w).max() * w)
        print(f"{c:<10} " + "  ".join(f"{e:<7.0e}" for e in errs))
    print("(with max_frequency the head takes the resonant terms and M = 24 suffices at any ω)")


def bench_remainder():
    print("\n== published remainder vs mpmath 1.3's variant (double, 1/(s+1), t ∈ (5, 10], T = 20) ==")
    from fsilib import laplace as L

    t = np.linspace(5.01, 10, 200)
    T, a = 20.0, -np.log(L._EPS_DOUBLE ** 0.8) / 40
    for M in (6, 8, 12, 16):
        k = np.arange(2 * M + 1)
        ak = (1 / (a + 1j * np.pi * k / T + 1))[:, None]
        ak[0] /= 2
        d = L._qd(ak)
        z = np.exp(1j * np.pi * t / T)
        pub = np.exp(a * t) / T * L._cf(d, z, np.sqrt)[:, 0].real
        # mpmath's: the same recurrence with R = h (sqrt(1 + d z / h) - 1)
        n = 2 * M + 1
        Am2, Am1, Bm2, Bm1 = np.zeros_like(z), d[0, 0] * np.ones_like(z), np.ones_like(z), np.ones_like(z)
        for j in range(1, n - 1):
            A, B = Am1 + d[j, 0] * z * Am2, Bm1 + d[j, 0] * z * Bm2
            Am2, Am1, Bm2, Bm1 = Am1, A, Bm1, B
        h = (1 + (d[n - 2, 0] - d[n - 1, 0]) * z) / 2
        R = h * (np.sqrt(1 + d[n - 1, 0] * z / h) - 1)
        mpm = np.exp(a * t) / T * ((Am1 + R * Am2) / (Bm1 + R * Bm2)).real
        print(f"M = {M:<3} published {np.abs(pub - np.exp(-t)).max():.1e}   mpmath-variant {np.abs(mpm - np.exp(-t)).max():.1e}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    bench_double()
    bench_samples()
    bench_mp(args.quick)
    if not args.quick:
        bench_qd_breakdown()
    bench_remainder()
