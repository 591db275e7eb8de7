"""Timings of the fast paths, printed as one table.

    python benchmarks/run.py [--full] [--skip-reproduce] [--acoustic-sweep] [--targets]

(a) one sine-shock tip history (1000 time points, N = 9, W = 0.3, M = 1/8, α = 2, γ = 0.2) per fluid
    model: the naive route (one ``mpmath.invertlaplace(method="dehoog")`` call per time point and piece, at 30 digits,
    F evaluated by the library at the working precision) timed on a few points and extrapolated to
    1000 (marked "extrap."), against ours (modal for vacuo/potential, prepared de Hoog for
    viscous/acoustic); the agreement of the two at the timed points is printed;
(b) Bessel kernels per s-sample: mpmath vs scipy (vs python-flint if importable, with the radius of
    its error ball);
(c) a 200-point W sweep (W in [0.02, 10], N = 6, viscous β = 1000) against one W;
(e) the potential model by its exact modal solution against the same by inversion;
(f) the speed targets side by side with the figures measured before the compiled loops (one solve
    per model, the acoustic/potential ratio, a 200-point acoustic W sweep against one solve,
    ``python -m fsilib reproduce --quick`` and, with ``--full``, the full run's wall times):
    ``--targets`` runs (f) alone.

Wall times by ``time.perf_counter`` and CPU times by ``time.process_time`` (this machine is shared:
the load average is printed with every row; CPU time is the fairer figure under load). Everything
runs with one BLAS thread (``fsilib.parallel.blas_threads``), as ``python -m fsilib`` does.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
import warnings

import mpmath
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from fsilib import beam  # noqa: E402
from fsilib.coupling import ModalSystem  # noqa: E402
from fsilib.excitations import SineShock  # noqa: E402
from fsilib.fluids import InVacuo, Potential, Viscous  # noqa: E402
from fsilib.modal import ModalSolution  # noqa: E402
from fsilib.responses import InvertedSolution, default_window, solve_shock  # noqa: E402

try:
    from fsilib.fluids import Acoustic
except ImportError:  # pragma: no cover
    Acoustic = None

ROWS = []
#: working precision of the naive per-point route: mpmath's de Hoog per point reaches only ~6e-6 of
#: the peak at 30 digits (1e-3 at 15; 45 digits: no better) on the in vacuo history, whose exact value
#: is known (measured at t = 9.7) — the naive route cannot be brought to our 1e-10: its time per point
#: at 30 digits is a lower bound of its cost at equal accuracy
NAIVE_DPS = 30


def load():
    return "%.1f" % os.getloadavg()[0]


def row(*cells):
    ROWS.append(cells)
    print(" | ".join(str(c) for c in cells), flush=True)


def timed(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


def naive_tip(fluid, N, W, M, t_points, dps=15):
    """x(1, t) by one mpmath.invertlaplace call per t and per sine-shock piece (de Hoog: mpmath's Talbot
    is invalid here, its contour does not enclose the poles on the imaginary axis — measured: off by
    1.9-12x the peak)."""
    tip = [beam.mode_shape(n, 1.0) for n in range(1, N + 1)]
    systems = {}
    out = []
    for t in t_points:
        total = mpmath.mpf(0)
        for piece in SineShock().pieces:
            tau = float(piece.delay)
            if t <= tau:
                continue

            def F(p):
                d = mpmath.mp.dps
                if d not in systems:
                    systems[d] = ModalSystem(fluid, N, W, M, digits=d)
                H = systems[d].response_functions(np.array([mpmath.mpc(p)], dtype=object))[0]
                return sum(h * mpmath.mpf(x) for h, x in zip(H, tip)) * piece.amplitude / (p * p + 1)

            with mpmath.workdps(dps):
                total += mpmath.invertlaplace(F, t - tau, method="dehoog")
        out.append(float(total))
    return np.array(out)


def naive_acoustic_seconds(fluid, N, W, M, t, every=16):
    """Cost of the naive route (the baseline every speed-up is measured against) for the acoustic model — mpmath.invertlaplace
    per time point on a transform that calls mpmath's Bessel functions for every vertical fluid mode
    (the generated kernel with ``_special.MP_BACKEND = "mpmath"`` and ``acoustic.FAST_QSUM`` off;
    :func:`naive_tip` uses fsilib's Arb/Hankel kernels instead, 60-700x cheaper per sample). One
    sample costs 20-35 s at mpmath's de Hoog working precision (40 digits for 30 asked), so the
    history is not run: F is timed at every ``every``-th de Hoog node of one time point (t[400])
    and the mean cost per node is scaled by the nodes per piece and the pieces over the 1000 times.
    The values are those of the fast naive route (the Bessel backends agree to ≤ 2e-31, _special)."""
    from mpmath.calculus.inverselaplace import deHoog

    from fsilib import _special
    from fsilib.fluids import acoustic as _ac

    t_pt = float(t[400])
    with mpmath.workdps(NAIVE_DPS):
        dh = deHoog(mpmath.mp)
        dh.calc_laplace_parameter(mpmath.mpf(t_pt))
        nodes, work = list(dh.p), mpmath.mp.dps
    saved = (_ac.FAST_QSUM, _special.MP_BACKEND)
    _ac.FAST_QSUM, _special.MP_BACKEND = False, "mpmath"
    try:
        with mpmath.workdps(work):
            system = ModalSystem(fluid, N, W, M, digits=work)
            picked = nodes[::every]
            c = time.process_time()
            for p in picked:
                system.response_functions(np.array([mpmath.mpc(p)], dtype=object))
            per_node = (time.process_time() - c) / len(picked)
    finally:
        _ac.FAST_QSUM, _special.MP_BACKEND = saved
    pieces = sum(sum(1 for pc in SineShock().pieces if x > float(pc.delay)) for x in t)
    return per_node * len(nodes) * pieces, per_node, len(nodes), len(picked), pieces


def part_a(N=9, W=0.3, M=0.125, naive_points=2):
    print("\n(a) one sine-shock tip history, 1000 points, N = 9, W = 0.3", flush=True)
    t_max = default_window(W)
    t = np.linspace(0, t_max, 1000)
    models = [("vacuo", InVacuo()), ("potential", Potential(2.0, 0.2)), ("viscous", Viscous(2.0, 0.2, 1000.0))]
    if Acoustic is not None:
        models.append(("acoustic", Acoustic(2.0, 0.2, 1.0)))
    pick = t[[400, 900]][:naive_points]
    for name, fluid in models:
        if fluid.instantaneous:
            fluid.added_mass(N) if hasattr(fluid, "added_mass") else None  # its one-off cost, not timed below

            def ours():
                sol = ModalSolution(fluid, N, W, M)
                return sol.tip(sol.modal_response(SineShock(), t))
            how = "modal (exact)"
        else:
            def ours():
                sol = InvertedSolution(fluid, N, W, M, t_max)
                return sol.tip_displacement(t).values
            how = "prepared de Hoog, estimate at every point"
        x, w_ours, c_ours = timed(ours)
        ref, w_n, c_n = timed(lambda: naive_tip(fluid, N, W, M, pick, dps=NAIVE_DPS))
        agree = np.max(np.abs(ours_at(fluid, N, W, M, t_max, pick) - ref)) / np.abs(x).max()
        per = w_n / len(pick)
        row("a", name, how, f"ours {w_ours:.3f} s wall / {c_ours:.3f} s cpu",
            f"naive {per * 1000:.1f} s wall (extrap. from {len(pick)} pts: {per:.2f} s/pt)",
            f"ratio {per * 1000 / w_ours:.0f}x", f"agreement {agree:.1e} of peak", f"load {load()}")
        if name == "acoustic":
            total, per_node, n_nodes, n_timed, pieces = naive_acoustic_seconds(fluid, N, W, M, t)
            row("a", name, "naive (mpmath Bessel per vertical mode)",
                f"{total:.3g} s cpu ({total / 86400:.1f} days; extrap.: {per_node:.1f} s per transform sample, "
                f"timed at {n_timed} of the {n_nodes} de Hoog nodes of t = {t[400]:.2f}, x {n_nodes} nodes x {pieces} pieces)",
                f"ratio {total / c_ours:.2g}x ours with estimate (cpu)", f"load {load()}")
        if not fluid.instantaneous:
            # the values alone (no estimate: one series per band), and the error of ours against the
            # same inversion at 4x the frequency coverage (the naive route cannot reach it: it stalls
            # at the "agreement" above)
            sol = InvertedSolution(fluid, N, W, M, t_max)
            xv, w_v, c_v = timed(lambda: sol.tip_displacement(t, estimate=False).values)
            big = InvertedSolution(fluid, N, W, M, t_max, max_frequency=4 * sol.omega_max).tip_displacement(t)
            err = np.max(np.abs(xv - big.values)) / np.abs(big.values).max()
            row("a", name, "prepared de Hoog, values only", f"ours {w_v:.3f} s wall / {c_v:.3f} s cpu",
                f"ratio {per * 1000 / w_v:.0f}x", f"error against 4x coverage {err:.1e} of peak "
                f"(that one's estimate {np.max(big.error_estimate) / np.abs(big.values).max():.1e})", f"load {load()}")


def ours_at(fluid, N, W, M, t_max, pts):
    if fluid.instantaneous:
        sol = ModalSolution(fluid, N, W, M)
        return sol.tip(sol.modal_response(SineShock(), np.asarray(pts)))
    return InvertedSolution(fluid, N, W, M, t_max).tip_displacement(np.asarray(pts)).values


def part_b(n=400):
    print("\n(b) Bessel kernels I1, K1 per s-sample (complex argument)", flush=True)
    import scipy.special as sp

    z = (0.3 + 1j * np.linspace(0.1, 300.0, n)) * 0.6
    (iv, kv), w_s, _ = timed(lambda: (sp.ive(1, z), sp.kve(1, z)))
    with mpmath.workdps(15):
        (im, km), w_m, _ = timed(lambda: ([mpmath.besseli(1, complex(x)) * mpmath.exp(-abs(complex(x).real)) for x in z],
                                          [mpmath.besselk(1, complex(x)) * mpmath.exp(complex(x)) for x in z]))
    im, km = np.array([complex(v) for v in im]), np.array([complex(v) for v in km])
    agree = max(np.max(np.abs(iv - im) / np.abs(im)), np.max(np.abs(kv - km) / np.abs(km)))
    row("b", "scipy ive/kve", f"{w_s / n * 1e6:.2f} us/sample", "mpmath besseli/besselk (15 digits)",
        f"{w_m / n * 1e6:.0f} us/sample", f"ratio {w_m / w_s:.0f}x", f"rel. agreement {agree:.1e}", f"load {load()}")
    # the acoustic q-terms ĉ_q(1, s) in double: generated kernel (8 AMOS Bessel calls) vs the Hankel form
    from fsilib._generated import acoustic as G
    from fsilib.fluids import _acoustic_hankel as H

    rng = np.random.default_rng(0)
    S = (rng.uniform(0.05, 1.0, 300) + 1j * rng.uniform(-3e3, 3e3, 300))[:, None] * np.ones((1, 1024))
    Qg = np.arange(1024)[None, :] * np.ones((300, 1), dtype=int)
    kap = np.sqrt(S**2 + np.pi**2 * 0.04 * Qg**2)
    big = np.abs(kap) >= H.radius(2.0)
    g_val, w_g, c_g = timed(lambda: G.cq1_np(S[big], Qg[big], 2.0, 0.2, 1.0))
    H.cq1(kap[big][:8], Qg[big][:8], 2.0)  # the compiled loop loaded (or compiled) once, not timed
    h_val, w_h, c_h = timed(lambda: H.cq1(kap[big], Qg[big], 2.0))
    n_val, w_n, c_n = timed(lambda: H.cq1_numpy(kap[big], Qg[big], 2.0))
    # the production path: the s × q grid (κ formed in the loop), as the kernels' direct sum calls it
    H.cq1_grid(S[:2, 0], np.arange(1024), 2.0, 0.2, 1.0)
    _, w_gr, c_gr = timed(lambda: H.cq1_grid(S[:, 0], np.arange(1024), 2.0, 0.2, 1.0))
    row("b", f"acoustic q-terms (|kappa| >= 22.6, {big.sum()} terms)", f"generated kernel (AMOS) {c_g / big.sum() * 1e6:.2f} us/term cpu",
        f"Hankel form: numpy {c_n / big.sum() * 1e6:.3f}, compiled {c_h / big.sum() * 1e6:.3f}, "
        f"compiled on the s x q grid {c_gr / big.sum() * 1e6:.3f} us/term cpu",
        f"ratio AMOS/compiled {c_g / c_h:.1f}x", f"max rel. difference {np.max(np.abs(g_val - h_val) / np.abs(g_val)):.1e} "
        f"(compiled vs numpy {np.max(np.abs(n_val - h_val) / np.abs(n_val)):.1e})", f"load {load()}")
    # the beam's projections φ_n^q (the q-series' tables): double over 10^5 q, 30 digits over 400
    from fsilib import beam

    beam.projections(9, 10), beam.projections(9, 10, digits=30)  # the per-N tables built once, not timed
    _, w_d, _ = timed(lambda: beam.projections(9, 100_000))
    _, w_p, _ = timed(lambda: beam.projections(9, 400, digits=30))
    row("b", "beam.projections(9, Q)", f"double, Q = 1e5: {w_d:.3f} s", f"30 digits, Q = 400: {w_p:.3f} s", f"load {load()}")
    try:
        import flint
    except ImportError:
        row("b", "python-flint", "not importable")
        return
    flint.ctx.prec = 53

    def arb():
        out = []
        for x in z:
            a = flint.acb(x.real, x.imag)
            out.append((a.bessel_i(1), a.bessel_k(1)))
        return out
    res, w_f, _ = timed(arb)
    fi = np.array([complex(p[0]) for p in res]) * np.exp(-np.abs(z.real))
    fk = np.array([complex(p[1]) for p in res]) * np.exp(z)
    rad = max(max(float(p[0].rad()) / max(abs(complex(p[0])), 1e-300), float(p[1].rad()) / max(abs(complex(p[1])), 1e-300)) for p in res)
    agree_f = max(np.max(np.abs(fi - im) / np.abs(im)), np.max(np.abs(fk - km) / np.abs(km)))
    row("b", "python-flint acb (53 bits)", f"{w_f / n * 1e6:.1f} us/sample", f"max relative ball radius {rad:.1e}",
        f"rel. agreement with mpmath {agree_f:.1e}", f"load {load()}")


def part_c(points=200, N=6, beta=1000.0, acoustic=False):
    from fsilib.sweeps import chunk_W, inversion_samples, sweep, _window_and_coverage

    print(f"\n(c) {points}-point W sweep in [0.02, 10], N = {N}", flush=True)
    W = np.geomspace(0.02, 10.0, points)
    chunks = chunk_W(W, N)
    total = sum(inversion_samples(w, t) * len(i) for i, t, w in chunks)
    own = sum(inversion_samples(w, t) for t, w in (_window_and_coverage(x, N) for x in W))
    row("c", f"{len(chunks)} chunks", f"samples per point: chunked/own = {total / own:.2f}")
    cases = [("viscous", dict(beta=beta), Viscous(2.0, 0.2, beta))]
    if acoustic and Acoustic is not None:
        cases.append(("acoustic", dict(Omega=1.0), Acoustic(2.0, 0.2, 1.0)))
    for name, kw, fluid in cases:
        solve_shock(fluid, 0.3, 0.125, N=N)  # the fluid's one-off caches (added mass)
        _, w1, c1 = timed(lambda: solve_shock(fluid, 0.3, 0.125, N=N))
        _, w_ser, c_ser = timed(lambda: sweep(name, "W", W, M=0.125, N=N, executor="serial", **kw))
        _, w_par, _ = timed(lambda: sweep(name, "W", W, M=0.125, N=N, **kw))
        # the naive sweep: every W solved on its own s-grid (kernels recomputed per point), timed on
        # every 10th W and scaled
        sub = W[::10]
        _, _, c_sub = timed(lambda: [solve_shock(fluid, float(x), 0.125, N=N) for x in sub])
        c_naive = c_sub * len(W) / len(sub)
        row("c", name, f"one W (0.3): {w1:.3f} s wall / {c1:.3f} s cpu",
            f"sweep serial {w_ser:.1f} s wall / {c_ser:.1f} s cpu ({c_ser / c1:.0f}x one W at 0.3)",
            f"independent solves (every 10th W timed, scaled) {c_naive:.1f} s cpu: sweep/independent = {c_ser / c_naive:.2f}",
            f"sweep process pool ({os.cpu_count()} workers) {w_par:.1f} s wall ({w_par / w1:.0f}x)", f"load {load()}")


def part_e(N=6, W=0.3, M=0.125):
    print("\n(e) potential flow: exact modal solution vs inversion (solve_shock maxima)", flush=True)
    fluid = Potential(2.0, 0.2)
    fluid.added_mass(N)
    modal, wm, cm = timed(lambda: solve_shock(fluid, W, M, N=N))
    inv, wi, ci = timed(lambda: solve_shock(fluid, W, M, N=N, method="dehoog"))
    d = abs(modal.max_tip_displacement - inv.max_tip_displacement)
    a = abs(modal.max_tip_acceleration_ratio - inv.max_tip_acceleration_ratio)
    row("e", f"modal {wm:.3f} s wall / {cm:.3f} s cpu", f"inversion {wi:.3f} s wall / {ci:.3f} s cpu",
        f"max displacement diff {d:.1e}", f"max acc. ratio diff {a:.1e}", f"load {load()}")


#: the figures the targets were set against (main at d133163, this 2-core machine, one BLAS thread):
#: CPU seconds of one solve_shock (alpha = 2, gamma = 0.2, Omega = 1, beta = 1000, W = 0.3, M = 1/8,
#: N = 6), the 200-point sweep over one solve (wall, two workers) and the reproduce wall times
BEFORE = {"vacuo": None, "potential": 0.05, "viscous": None, "acoustic": 0.76, "acoustic / potential": 15.0,
          "200-W acoustic sweep / one solve": 13.5, "reproduce --quick": 40.0, "reproduce": 712.0}
TARGETS = {"acoustic / potential": 4.0, "200-W acoustic sweep / one solve": 3.0, "reproduce --quick": 15.0,
           "reproduce": 120.0}


def part_f(full=False, reproduce=True, sweep_points=200):
    """The speed targets: now against BEFORE and TARGETS, one table."""
    from fsilib.sweeps import sweep

    print("\n(f) speed targets: before | now | target", flush=True)
    fluids = {"vacuo": InVacuo(), "potential": Potential(2.0, 0.2), "viscous": Viscous(2.0, 0.2, 1000.0),
              "acoustic": Acoustic(2.0, 0.2, 1.0)}
    now = {}
    for name, fluid in fluids.items():
        solve_shock(fluid, 0.3, 0.125, N=6)  # one-off costs (added mass, compiled loops) not timed
        best = min(timed(lambda: solve_shock(fluid, 0.3, 0.125, N=6))[1:] for _ in range(3))
        now[name] = best[1]
        row("f", f"one solve, {name}", f"before {BEFORE[name] or '-'} s cpu", f"now {best[1]:.3f} s cpu ({best[0]:.3f} s wall)",
            "target -", f"load {load()}")
    ratio = now["acoustic"] / now["potential"]
    row("f", "acoustic / potential (cpu)", f"before {BEFORE['acoustic / potential']:.0f}x", f"now {ratio:.1f}x",
        f"target <= {TARGETS['acoustic / potential']:.0f}x", f"load {load()}")
    one = min(timed(lambda: solve_shock(fluids["acoustic"], 0.3, 0.125, N=6))[1] for _ in range(2))
    W = np.geomspace(0.02, 10.0, sweep_points)
    _, w_sw, _ = timed(lambda: sweep("acoustic", "W", W, M=0.125, N=6, alpha=2.0, gamma=0.2, Omega=1.0))
    row("f", f"{sweep_points}-W acoustic sweep in [0.02, 10] (process pool, {os.cpu_count()} workers) / one solve (wall)",
        f"before {BEFORE['200-W acoustic sweep / one solve']}x", f"now {w_sw / one:.1f}x ({w_sw:.1f} s / {one:.3f} s)",
        f"target <= {TARGETS['200-W acoustic sweep / one solve']:.0f}x", f"load {load()}")
    root = os.path.join(os.path.dirname(__file__), "..")
    runs = (((["--quick"], "reproduce --quick"),) + (((), "reproduce"),) * bool(full)) if reproduce else ()
    for flag, key in runs:
        with tempfile.TemporaryDirectory() as out:
            w = time.perf_counter()
            proc = subprocess.run([sys.executable, "-m", "fsilib", "reproduce", "--out", out, *flag], cwd=root,
                                  capture_output=True, text=True)
            row("f", key, f"before {BEFORE[key]:.0f} s wall", f"now {time.perf_counter() - w:.1f} s wall (exit {proc.returncode})",
                f"target <= {TARGETS[key]:.0f} s", f"load {load()}")
            report = os.path.join(out, "REPORT.md")
            if os.path.exists(report):  # where the run's time went, and its verdicts (they must not change)
                text = open(report).read()
                run_line = next((ln for ln in text.splitlines() if ln.startswith("Run:")), "Run: -")
                counts = {v: text.count(f"**{v}**") for v in ("PASS", "DIFFERS", "NOT RESOLVED", "FAIL")}
                row("f", f"{key}: {run_line}", ", ".join(f"{n} {v}" for v, n in counts.items()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="also time the full reproduce run")
    ap.add_argument("--skip-reproduce", action="store_true")
    ap.add_argument("--acoustic-sweep", action="store_true", help="also sweep the acoustic model (slow)")
    ap.add_argument("--targets", action="store_true", help="only the speed targets (part f; with --full the full reproduce too)")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    from fsilib.parallel import blas_threads

    with blas_threads(1):  # as the command line does (fsilib.parallel): BLAS threads only spin here
        run(args)


def run(args):
    print(f"machine: nproc = {os.cpu_count()}, load average {os.getloadavg()}, python {sys.version.split()[0]}")
    w = time.perf_counter()
    if args.targets:
        part_f(args.full, reproduce=not args.skip_reproduce)
        print(f"\ntotal {time.perf_counter() - w:.0f} s")
        return
    t0 = time.perf_counter()
    Potential(2.0, 0.2).added_mass(6)
    row("-", f"Potential(2, 0.2).added_mass(6), first call on a new instance: {time.perf_counter() - t0:.2f} s",
        f"load {load()}")
    part_e()
    part_b()
    part_a()
    part_c(acoustic=args.acoustic_sweep)
    part_f(args.full, reproduce=not args.skip_reproduce)
    print(f"\ntotal {time.perf_counter() - w:.0f} s")


if __name__ == "__main__":
    main()
