"""``python -m fsilib reproduce``: regenerate the paper's figures and data, and check its claims.

Writes into ``out/`` (or ``--out DIR``): one PNG and one CSV per figure (columns named with
"dimensionless" or units, described in ``<figure>.columns.txt``), and ``REPORT.md`` with one line per
quantitative claim of the paper: the claim, fsilib's value, and a verdict — PASS (the claim holds),
DIFFERS (fsilib's converged value does not bear the text out; the numbers are given), NOT RESOLVED
(the feature is outside the computed range or at its edge: the grid cannot decide) or FAIL (a
computation broke). The verdicts are those of :mod:`fsilib.claims`, the extremes located by its
:class:`~fsilib.claims.Refiner`. Files are written to temporary names and renamed when complete.
"""
from __future__ import annotations

import csv
import math
import time
from pathlib import Path

import numpy as np

from . import claims, figures
from ._io import atomic_write

__all__ = ["reproduce"]

#: quick mode (CI): points per swept curve of Figs. 9-10 (each an acoustic solve of ~2-15 s), and the
#: Fig. 8 grid (acoustic solves over W)
QUICK_POINTS = 6
QUICK_FIG8_POINTS = 6
QUICK_FIG8_W_RANGE = (0.1, 1.0)
#: quick mode: points of Fig. 7(b) (viscous solves over W in [0.003, 10]; 11 per decade keep the five
#: mode peaks of the claim apart)
QUICK_FIG7B_POINTS = 40
#: the viscous closures of Figs. 7(b) and 9(a): the paper's coefficient of Eqs. (55)-(56), and both
#: walls' boundary layers (:class:`fsilib.fluids.Viscous`); quick mode draws Fig. 7(b) with the paper's only
#: (its 40 viscous solves are the costliest curve of the quick run)
CLOSURES = ("paper", "two-wall")


def _save(out: Path, name: str, fig, data: dict, description: str):
    out.mkdir(parents=True, exist_ok=True)
    atomic_write(out / f"{name}.png", lambda p: fig.savefig(p, dpi=120, format="png"))

    def write_csv(p):
        cols = list(data)
        with open(p, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for row in zip(*(np.asarray(data[c]) for c in cols)):
                w.writerow([_cell(v) for v in row])

    atomic_write(out / f"{name}.csv", write_csv)
    if any(k.endswith(claims.ERROR_SUFFIX) for k in data) and "_error" not in description:
        description = description.strip() + " *_error columns: each point's own error estimate (same units)."
    atomic_write(out / f"{name}.columns.txt",
                  lambda p: Path(p).write_text(description.strip() + "\n\ncolumns: " + ", ".join(data) + "\n"))


def _cell(v):
    """A CSV cell: numbers with all their digits (repr of the float), labels as they are."""
    try:
        return repr(float(v))
    except (TypeError, ValueError):
        return str(v)


class _Report:
    def __init__(self):
        self.lines = []

    def claim(self, where, claim, value, verdict, reason=""):
        # a "|" inside a cell (|H_1|, |c_i|) would split the Markdown table: escaped as "\|"
        cells = [str(c).replace("|", "\\|") for c in (where, claim, value, f"**{verdict}**", reason)]
        self.lines.append("| " + " | ".join(cells) + " |")

    def add(self, verdicts):
        if callable(verdicts):  # a claims call that locates extremes: its time is reported, a crash is a FAIL line
            t0 = time.perf_counter()
            try:
                verdicts = verdicts()
            except Exception as exc:  # noqa: BLE001 - reported as FAIL with the reason
                self.claim("locating extremes", "extremes located", "—", "FAIL",
                           f"{type(exc).__name__}: {str(exc).splitlines()[0][:160]}")
                return
            finally:
                self.timings["locating extremes"] = self.timings.get("locating extremes", 0.0) + time.perf_counter() - t0
        for v in verdicts:
            self.claim(v.where, v.claim, v.value, v.verdict, v.reason)

    def text(self, header):
        table = ["| where | claim of the paper | fsilib | verdict | evidence |", "|---|---|---|---|---|"]
        return header + "\n".join(table + self.lines) + "\n"


def _timed(report, name, fn):
    """Run one figure's computation; a crash becomes a FAIL line instead of ending the run."""
    t0 = time.perf_counter()
    try:
        result = fn()
    except Exception as exc:  # noqa: BLE001 - reported as FAIL with the reason
        report.claim(name, "figure computed", "—", "FAIL", f"{type(exc).__name__}: {str(exc).splitlines()[0][:160]}")
        return None
    report.timings[name] = time.perf_counter() - t0
    return result


def reproduce(out="out", quick=False, executor=None):
    """Regenerate figures 2–10 and REPORT.md into ``out``. Returns the report's path.

    ``quick`` uses coarse grids (CI); the full run uses ≥ 200 points per swept curve. ``executor``:
    None (one process pool, :func:`fsilib.parallel.process_pool`, for the whole run), "serial", or
    any executor :func:`fsilib.sweeps.sweep` accepts.
    """
    out = Path(out)
    if executor is None:  # one pool for the whole run: its workers keep their fluids and caches warm
        from .parallel import process_pool

        with process_pool() as pool:
            return reproduce(out, quick, executor=pool)
    start = time.perf_counter()
    report = _Report()
    report.timings = {}
    npts = QUICK_POINTS if quick else 200
    ex = executor
    # extremes located by the solver: claims.Refiner's defaults, or its coarse-grid setting in quick mode
    refiner = claims.Refiner.quick(N=6, executor=ex) if quick else claims.Refiner(N=6, executor=ex)

    # §2: the eigenvalues
    report.add(claims.eigenvalues())

    # Fig. 2
    r = _timed(report, "Fig. 2(a)", figures.fig2a)
    if r:
        fig, data = r
        _save(out, "fig2a", fig, data, "Fig. 2(a): H_1(t) (Eq. 42), potential flow and in vacuo, W = 1, M = 1/8, "
              "alpha = 2, gamma = 0.2; exact modal solution, N = 6.")
        report.add(claims.fig2a(data))
    r = _timed(report, "Fig. 2(b)", figures.fig2b)
    if r:
        fig, data = r
        _save(out, "fig2b", fig, data, "Fig. 2(b): H_1(t), potential flow vs the viscous model (beta = 1000, 250), "
              "W = 1, M = 1/8, alpha = 2, gamma = 0.2; de Hoog inversion, N = 6; *_error columns: error estimates.")
        report.add(claims.fig2b(data))

    # Figs. 3-6: fields and acoustic kernels
    small = dict(fig3=dict(nr=16, nz=33), fig4=dict(nr=13, nz=21), fig5=dict(points=121), fig6=dict(t_end=20.0, points=201))
    for name, fn, desc in (
        ("fig3", figures.fig3, "Fig. 3: viscous velocity kernel Q_3(r, pi/2, z, t) (Eq. 51), alpha = 2, gamma = 0.2, beta = 500; long format."),
        ("fig4", figures.fig4, "Fig. 4: acoustic pressure kernel K_2(r, 0, z, t) (Eq. 60), alpha = 2, gamma = 0.2, Omega = 1; long format."),
        ("fig5", figures.fig5, "Fig. 5: acoustic fluid kernels c_i(t) (alpha = 2, 1.5) and C_2^m(t), Omega = 1, gamma = 0.2."),
        ("fig6", figures.fig6, "Fig. 6: H_1(t) with the acoustic model (Omega = 0.05 vs potential, Omega = 1 vs in vacuo), W = 1, M = 1/8."),
    ):
        r = _timed(report, name, lambda fn=fn, name=name: fn(**(small[name] if quick else {})))
        if r:
            fig, data = r[0], r[1]
            _save(out, name, fig, data, desc)
            if name == "fig5":
                report.add(claims.fig5(data))

    # Fig. 7
    r = _timed(report, "Fig. 7(a)", lambda: figures.fig7a(points=40 if quick else 200, executor=ex))
    if r:
        fig, data = r
        _save(out, "fig7a", fig, data, "Fig. 7(a): max over the window of |absolute tip acceleration| / (1/2); sine shock "
              "(Eqs. 63-64); alpha = 2, gamma = 0.2, M = 1/8; N = 6; log-spaced W in [0.02, 10]; exact modal solution.")
        report.add(lambda: claims.fig7a(data, refiner))
        report.add(claims.estimates("estimates, Fig. 7(a)", data))
    r = _timed(report, "Fig. 7(b)", lambda: figures.fig7b(points=QUICK_FIG7B_POINTS if quick else 200, executor=ex,
                                                                closures=("paper",) if quick else CLOSURES))
    if r:
        fig, data = r
        _save(out, "fig7b", fig, data, "Fig. 7(b): as Fig. 7(a), potential flow vs viscous beta = 1000 (de Hoog inversion), "
              "W in [0.003, 10] log-spaced; the viscous model with the paper's closure and with the two-wall closure "
              "(columns *_two-wall_*).")
        report.add(lambda: claims.fig7b(data, refiner))
        report.add(claims.estimates("estimates, Fig. 7(b)", data))
    # quick: the acoustic W sweep covers the first pseudo-resonance only, W in [0.1, 1] (below, the
    # windows 2π + 3·2π/ω₁ grow like 1/W; above, ω_N = W λ_N² and the propagating fluid modes
    # ~ Ω ω_N/(πγ) make each point cost 10-100 s)
    r = _timed(report, "Fig. 8", lambda: figures.fig8(points=QUICK_FIG8_POINTS if quick else 200, executor=ex,
                                                       **({"W_range": QUICK_FIG8_W_RANGE} if quick else {})))
    if r:
        fig, data = r
        _save(out, "fig8", fig, data, "Fig. 8: as Fig. 7, acoustic model Omega = 1 (vs in vacuo) and 0.4 (vs potential).")
        report.add(lambda: claims.fig8(data, refiner))
        report.add(claims.estimates("estimates, Fig. 8", data))
    r = _timed(report, "Fig. 9", lambda: figures.fig9(points=npts, executor=ex, closures=CLOSURES))
    if r:
        _, data_a, data_b = r
        fig_a, fig_b = figures.fig9_panels(data_a, data_b)
        _save(out, "fig9", fig_a, data_a, "Fig. 9(a): max_t |x(1,t)| of the viscous model / potential, over beta; W = 0.3, "
              "gamma = 0.2, M = 1/8, alpha = 2 and 1.5; N = 6; the paper's closure and the two-wall closure "
              "(columns *_two-wall_*).")
        _save(out, "fig9b", fig_b, data_b, "Fig. 9(b): max_t |x(1,t)| of the acoustic model / potential, over Omega; the in vacuo "
              "level for reference.")
        report.add(lambda: claims.fig9(data_a, data_b, refiner))
        report.add(claims.estimates("estimates, Fig. 9", data_a, data_b))
    r = _timed(report, "Fig. 10", lambda: figures.fig10(points=npts, executor=ex))
    if r:
        fig, data = r
        _save(out, "fig10", fig, data, "Fig. 10: max_t |x(1,t)| / potential over the dimensional omega_i (1/s); R1 = 0.2 m, "
              "nu = 1e-6 m^2/s, c_f = 1500 m/s, gamma = 0.2, M = 1/8, W = 0.3; viscous and acoustic models on the whole range.")
        report.add(claims.fig10(data))
        report.add(claims.estimates("estimates, Fig. 10", data))

    _timed(report, "convergence", lambda: _convergence(report, ex))

    # §4.3: the viscous coefficient of Eqs. (55)-(56), against matched asymptotics with both walls
    report.add(claims.viscous_coefficient())

    header = (
        "# fsilib reproduction report\n\n"
        f"Run: `python -m fsilib reproduce{' --quick' if quick else ''}`; {time.perf_counter() - start:.1f} s "
        f"({', '.join(f'{k} {v:.1f} s' for k, v in report.timings.items())}).\n\n"
        "\"max over t\" is taken over 0 ≤ t ≤ 2π + 3·(2π/ω₁), ω₁ = W λ₁² (the shock plus three periods of the first "
        "in vacuo mode), as the maximum of the continuous history (sampled at ≥ 24 points per period of the highest "
        "mode, then refined around the largest sampled maxima). N = 6 beam modes; vertical fluid modes chosen by each "
        "model to double precision (closed-form tail of the q-series). The `convergence` lines re-solve one point "
        "per family of claims with N = 9, twice the fluid modes, 48 samples per period and a 20 % longer window. "
        f"{f'Quick mode: coarse grids ({npts} points per swept curve of Figs. 9-10, 40 for Fig. 7(a), {QUICK_FIG7B_POINTS} for Fig. 7(b), {QUICK_FIG8_POINTS} for Fig. 8 over W in [{QUICK_FIG8_W_RANGE[0]:g}, {QUICK_FIG8_W_RANGE[1]:g}]; Fig. 7(b) with the paper closure only); claims on coarse grids are indicative, not converged; acoustic extremes are grid points.' if quick else 'Full run: 200 points per swept curve.'} "
        "The viscous model is shown with the paper's closure (the coefficient 2(1 + c₀) of Eqs. (55)-(56)) and with the "
        "two-wall closure (both walls' boundary layers; lines marked 'two-wall closure'), which matches an exact 2-D "
        "Stokes solution of the annulus (docs/errata.md). "
        "Peaks and minima of the design curves are located in the swept parameter around the grid's extreme (a scan "
        "over the grid steps around it, then a bounded search), each given with the grid point it moved from; a claim whose "
        "feature is outside the grid or at its edge is NOT RESOLVED.\n\n"
    )
    path = out / "REPORT.md"
    out.mkdir(parents=True, exist_ok=True)
    atomic_write(path, lambda p: Path(p).write_text(report.text(header)))
    print(f"wrote {path} and figures into {out}/ in {time.perf_counter() - start:.1f} s")
    return path


#: the points whose design quantity is re-solved with every truncation changed (one per family of claims)
CONVERGENCE_POINTS = (
    ("Fig. 7(a) peak", "potential", {}, 0.35, "max_tip_acceleration_ratio"),
    ("Fig. 7(b) peak", "viscous", {"beta": 1000.0}, 0.35, "max_tip_acceleration_ratio"),
    ("Fig. 8(a) peak", "acoustic", {"Omega": 1.0}, 0.34, "max_tip_acceleration_ratio"),
    ("Fig. 9(b)", "acoustic", {"Omega": 1.0}, 0.3, "max_tip_displacement"),
)
#: relative change below which a value counts as converged (:data:`fsilib.claims.TOLERANCE`)
CONVERGENCE_TOL = claims.TOLERANCE


def _convergence_solve(fluid_name, params, W, quantity, settings):
    """One solve of the convergence study (module-level: runs on a process pool):
    (value of ``quantity``, vertical fluid modes used)."""
    from .responses import default_window, solve_shock
    from .sweeps import _cached_fluid

    kw = dict(settings)
    if "window_factor" in kw:
        kw["t_max"] = kw.pop("window_factor") * default_window(W)
    res = solve_shock(_cached_fluid(fluid_name, dict(alpha=2.0, gamma=0.2, **params)), W, 0.125, **kw)
    return float(getattr(res, quantity)), int(res.fluid_modes)


def _convergence(report, executor=None):
    """Convergence of the reported values in N, Q, sampling and window, one line per point.

    Each point of CONVERGENCE_POINTS (α = 2, γ = 0.2, M = 1/8) is solved as in the figures (N = 6,
    Q automatic, 24 samples per period of the highest mode, the default window) and again with
    N = 9 beam modes, twice the vertical fluid modes used (a plain truncated sum), 48 samples per
    period, and the window 20 % longer (a different quantity: the paper does not state its window).
    The solves run on ``executor`` (anything with ``submit``; None: in this process).
    """
    from .sweeps import _Serial

    ex = _Serial() if executor in (None, "serial") else executor
    bases = [ex.submit(_convergence_solve, fluid_name, params, W, quantity, {"N": 6})
             for _, fluid_name, params, W, quantity in CONVERGENCE_POINTS]
    bases = [b.result() for b in bases]
    jobs = []
    for (name, fluid_name, params, W, quantity), (v0, modes) in zip(CONVERGENCE_POINTS, bases):
        Q2 = min(2 * modes, 4096)
        variants = {"N = 9": dict(N=9), f"Q = {Q2}": dict(N=6, Q=Q2), "48 samples/period": dict(N=6, samples_per_period=48),
                    "window × 1.2": dict(N=6, window_factor=1.2)}
        jobs.append({k: ex.submit(_convergence_solve, fluid_name, params, W, quantity, kw) for k, kw in variants.items()})
    for (name, fluid_name, params, W, quantity), (v0, modes), futures in zip(CONVERGENCE_POINTS, bases, jobs):
        changes = {k: abs(f.result()[0] / v0 - 1) for k, f in futures.items()}
        truncations = {k: v for k, v in changes.items() if k != "window × 1.2"}
        ok = all(v < CONVERGENCE_TOL for v in truncations.values())
        label = "max|ẍ_a(1,t)|/(1/2)" if quantity == "max_tip_acceleration_ratio" else "max|x(1,t)|"
        report.claim(f"convergence, {name}", f"{label} of the {fluid_name} model at W = {W:g} is converged "
                     "in N, Q and sampling", f"{v0:.6f} (N = 6, Q = {modes}); relative changes: "
                     + ", ".join(f"{k}: {v:.1e}" for k, v in changes.items()),
                     "PASS" if ok else "DIFFERS",
                     f"tested: every truncation change < {CONVERGENCE_TOL:g} relative (claims compare values ≥ 0.5 % apart); "
                     "the longer window is shown, not tested (the max over a longer window is another quantity)")
