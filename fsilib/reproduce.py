"""``python -m fsilib reproduce``: regenerate the paper's figures and data, and check its claims.

Writes into ``out/`` (or ``--out DIR``): one PNG and one CSV per figure (columns named with
"dimensionless" or units, described in ``<figure>.columns.txt``), and ``REPORT.md`` with one line per
quantitative claim of the paper: the claim, fsilib's value, and a verdict — PASS (the claim holds),
DIFFERS (fsilib's converged value does not bear the text out; the numbers are given) or FAIL (a
computation broke). Files are written to temporary names and renamed when complete.
"""
from __future__ import annotations

import csv
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from . import beam, cases, figures

__all__ = ["reproduce"]

#: the paper's "slightly" (Figs. 7(b), 8(b)) read as a relative change below this
SLIGHTLY = 0.15
#: quick mode (CI): points per swept curve of Figs. 9-10 (each an acoustic solve of ~2-15 s), and the
#: Fig. 8 grid (acoustic solves over W)
QUICK_POINTS = 6
QUICK_FIG8_POINTS = 6
QUICK_FIG8_W_RANGE = (0.1, 1.0)
#: quick mode: points of Fig. 7(b) (viscous solves over W in [0.003, 10]; 11 per decade keep the five
#: mode peaks of the claim apart)
QUICK_FIG7B_POINTS = 40


def _atomic_write(path: Path, writer):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    os.close(fd)
    try:
        writer(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _save(out: Path, name: str, fig, data: dict, description: str):
    _atomic_write(out / f"{name}.png", lambda p: fig.savefig(p, dpi=120, format="png"))

    def write_csv(p):
        cols = list(data)
        with open(p, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for row in zip(*(np.asarray(data[c]) for c in cols)):
                w.writerow([_cell(v) for v in row])

    _atomic_write(out / f"{name}.csv", write_csv)
    if any(k.endswith(ERROR_SUFFIX) for k in data) and "_error" not in description:
        description = description.strip() + " *_error columns: each point's own error estimate (same units)."
    _atomic_write(out / f"{name}.columns.txt",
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

    # §2: the eigenvalues
    lam = beam.eigenvalues(5)
    for n, (printed, ours) in enumerate(zip(cases.PAPER_LAMBDAS, lam), start=1):
        ok = round(float(ours), 4) == printed
        report.claim("§2", f"λ_{n} = {printed}", f"{float(ours):.10f}", "PASS" if ok else "DIFFERS",
                     "" if ok else "rounded to 4 decimals it differs from the printed value")

    # Fig. 2
    r = _timed(report, "Fig. 2(a)", figures.fig2a)
    if r:
        fig, data = r
        _save(out, "fig2a", fig, data, "Fig. 2(a): H_1(t) (Eq. 42), potential flow and in vacuo, W = 1, M = 1/8, "
              "alpha = 2, gamma = 0.2; exact modal solution, N = 6.")
        vac, pot = np.abs(data["H1_vacuo_dimensionless"]).max(), np.abs(data["H1_potential_dimensionless"]).max()
        report.claim("§4.2, Fig. 2(a)", "the fluid reduces the amplitude of H_1", f"max|H_1| {pot:.4f} vs {vac:.4f} in vacuo",
                     "PASS" if pot < vac else "DIFFERS", "tested: max_t |H_1| with potential flow < in vacuo")
        from .fluids import Potential
        from .modal import ModalSolution

        p = cases.FIG2
        Om1 = float(ModalSolution(Potential(p["alpha"], p["gamma"]), 6, p["W"], p["M"]).coupled_frequencies[0])
        w1 = p["W"] * float(beam.eigenvalue(1)) ** 2
        report.claim("§4.2, Fig. 2(a)", "... and its frequency", f"Ω_1 = {Om1:.4f} vs ω_1 = {w1:.4f}",
                     "PASS" if Om1 < w1 else "DIFFERS", "tested: first coupled frequency < first in vacuo frequency")
    r = _timed(report, "Fig. 2(b)", figures.fig2b)
    if r:
        fig, data = r
        _save(out, "fig2b", fig, data, "Fig. 2(b): H_1(t), potential flow vs the viscous model (beta = 1000, 250), "
              "W = 1, M = 1/8, alpha = 2, gamma = 0.2; de Hoog inversion, N = 6; *_error columns: error estimates.")
        t = data["t_dimensionless"]
        cols = {k: v for k, v in data.items() if k.startswith("H1_viscous") and "error" not in k}
        pot = data["H1_potential_dimensionless"]
        late = t >= 20
        amps = {k: float(np.abs(v[late]).max()) for k, v in cols.items()}
        pot_late = float(np.abs(pot[late]).max())
        ordered = sorted(amps.items())
        report.claim("§4.3, Fig. 2(b)", "viscosity damps H_1, the faster the lower β",
                     ", ".join(f"{k}: {v:.4f}" for k, v in ordered) + f"; potential {pot_late:.4f} (max over t ≥ 20)",
                     "PASS" if all(v < pot_late for v in amps.values()) else "DIFFERS",
                     "tested: every viscous amplitude (max over t ≥ 20) below the potential one")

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
                _claims_fig5(report, data)

    # Fig. 7
    r = _timed(report, "Fig. 7(a)", lambda: figures.fig7a(points=40 if quick else 200, executor=ex))
    if r:
        fig, data = r
        _save(out, "fig7a", fig, data, "Fig. 7(a): max over the window of |absolute tip acceleration| / (1/2); sine shock "
              "(Eqs. 63-64); alpha = 2, gamma = 0.2, M = 1/8; N = 6; log-spaced W in [0.02, 10]; exact modal solution.")
        vac, pot, W = data["max_acc_ratio_vacuo_dimensionless"], data["max_acc_ratio_potential_dimensionless"], data["W_dimensionless"]
        report.claim("§5.2, Fig. 7(a)", "first-mode peak in vacuo is above 5", f"{vac.max():.4f} at W = {W[vac.argmax()]:.3f}",
                     "PASS" if vac.max() > 5 else "DIFFERS", "tested: max of the in vacuo curve > 5")
        report.claim("§5.2, Fig. 7(a)", "with potential flow it is 'barely 4'", f"{pot.max():.4f} at W = {W[pot.argmax()]:.3f}",
                     "PASS" if 3.5 <= pot.max() <= 4.1 else "DIFFERS", "read as: between 3.5 and 4.1")
        report.claim("§5.2, Fig. 7(a)", "the curves tend to 1 for large W", f"at W = {W[-1]:.1f}: {vac[-1]:.4f}, {pot[-1]:.4f}",
                     "PASS" if abs(vac[-1] - 1) < 0.1 and abs(pot[-1] - 1) < 0.1 else "DIFFERS", "within 0.1 of 1 at W = 10")
        _claim_estimates(report, "estimates, Fig. 7(a)", data)
    r = _timed(report, "Fig. 7(b)", lambda: figures.fig7b(points=QUICK_FIG7B_POINTS if quick else 200, executor=ex))
    if r:
        fig, data = r
        _save(out, "fig7b", fig, data, "Fig. 7(b): as Fig. 7(a), potential flow vs viscous beta = 1000 (de Hoog inversion), "
              "W in [0.003, 10] log-spaced.")
        _claims_fig7b(report, data)
        _claim_estimates(report, "estimates, Fig. 7(b)", data)
    # quick: the acoustic W sweep covers the first pseudo-resonance only, W in [0.1, 1] (below, the
    # windows 2π + 3·2π/ω₁ grow like 1/W; above, ω_N = W λ_N² and the propagating fluid modes
    # ~ Ω ω_N/(πγ) make each point cost 10-100 s)
    r = _timed(report, "Fig. 8", lambda: figures.fig8(points=QUICK_FIG8_POINTS if quick else 200, executor=ex,
                                                       **({"W_range": QUICK_FIG8_W_RANGE} if quick else {})))
    if r:
        fig, data = r
        _save(out, "fig8", fig, data, "Fig. 8: as Fig. 7, acoustic model Omega = 1 (vs in vacuo) and 0.4 (vs potential).")
        _claims_fig8(report, data)
        _claim_estimates(report, "estimates, Fig. 8", data)
    r = _timed(report, "Fig. 9", lambda: figures.fig9(points=npts, executor=ex))
    if r:
        fig, data_a, data_b = r
        _save(out, "fig9", fig, data_a, "Fig. 9(a): max_t |x(1,t)| of the viscous model / potential, over beta; W = 0.3, "
              "gamma = 0.2, M = 1/8, alpha = 2 and 1.5; N = 6.")
        _save(out, "fig9b", fig, data_b, "Fig. 9(b): max_t |x(1,t)| of the acoustic model / potential, over Omega; the in vacuo "
              "level for reference.")
        _claims_fig9(report, data_a, data_b)
        _claim_estimates(report, "estimates, Fig. 9", data_a, data_b)
    r = _timed(report, "Fig. 10", lambda: figures.fig10(points=npts, executor=ex))
    if r:
        fig, data = r
        _save(out, "fig10", fig, data, "Fig. 10: max_t |x(1,t)| / potential over the dimensional omega_i (1/s); R1 = 0.2 m, "
              "nu = 1e-6 m^2/s, c_f = 1500 m/s, gamma = 0.2, M = 1/8, W = 0.3; viscous and acoustic models on the whole range.")
        _claims_fig10(report, data)
        _claim_estimates(report, "estimates, Fig. 10", data)

    _timed(report, "convergence", lambda: _convergence(report, ex))

    # §4.3: the viscous coefficient of Eqs. (55)-(56), against matched asymptotics with both walls
    a = 2.0
    c0 = (a * a + 1) / (a * a - 1)
    paper, both = 2 * (1 + c0), 4 * a * (a**3 + 1) / (a * a - 1) ** 2
    report.claim("§4.3, Eqs. (55)-(56)", "strip-limit viscous coefficient 2(1 + c_0) (α = 2)", f"{paper:.4f}; with both walls' "
                 f"boundary layers {both:.4f}", "DIFFERS", "derivations.boundary_layer: the displacement pressure of the inner "
                 "layer and the outer wall's layer act at the same order; the exact 2-D Stokes annulus solution gives 8.0000 "
                 "(notebook 04). fsilib implements the paper's Eqs. (55)-(56).")

    header = (
        "# fsilib reproduction report\n\n"
        f"Run: `python -m fsilib reproduce{' --quick' if quick else ''}`; {time.perf_counter() - start:.1f} s "
        f"({', '.join(f'{k} {v:.1f} s' for k, v in report.timings.items())}).\n\n"
        "\"max over t\" is taken over 0 ≤ t ≤ 2π + 3·(2π/ω₁), ω₁ = W λ₁² (the shock plus three periods of the first "
        "in vacuo mode), as the maximum of the continuous history (sampled at ≥ 24 points per period of the highest "
        "mode, then refined around the largest sampled maxima). N = 6 beam modes; vertical fluid modes chosen by each "
        "model to double precision (closed-form tail of the q-series). The `convergence` lines re-solve one point "
        "per family of claims with N = 9, twice the fluid modes, 48 samples per period and a 20 % longer window. "
        f"{f'Quick mode: coarse grids ({npts} points per swept curve of Figs. 9-10, 40 for Fig. 7(a), {QUICK_FIG7B_POINTS} for Fig. 7(b), {QUICK_FIG8_POINTS} for Fig. 8 over W in [{QUICK_FIG8_W_RANGE[0]:g}, {QUICK_FIG8_W_RANGE[1]:g}]); claims on coarse grids are indicative, not converged.' if quick else 'Full run: 200 points per swept curve.'}\n\n"
    )
    path = out / "REPORT.md"
    _atomic_write(path, lambda p: Path(p).write_text(report.text(header)))
    print(f"wrote {path} and figures into {out}/ in {time.perf_counter() - start:.1f} s")
    return path


#: the points whose design quantity is re-solved with every truncation changed (one per family of claims)
CONVERGENCE_POINTS = (
    ("Fig. 7(a) peak", "potential", {}, 0.35, "max_tip_acceleration_ratio"),
    ("Fig. 7(b) peak", "viscous", {"beta": 1000.0}, 0.35, "max_tip_acceleration_ratio"),
    ("Fig. 8(a) peak", "acoustic", {"Omega": 1.0}, 0.34, "max_tip_acceleration_ratio"),
    ("Fig. 9(b)", "acoustic", {"Omega": 1.0}, 0.3, "max_tip_displacement"),
)
#: relative change below which a value counts as converged: the claims compare values that differ
#: by ≥ 0.5 % (the tightest: Fig. 9(a)'s 0.5 % band, Fig. 10's hand-over)
CONVERGENCE_TOL = 1e-3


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
    """Convergence of the reported values in N, Q, sampling and window (issue 5), one line per point.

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


def _claims_fig5(report, data):
    """Fig. 5(a) claims on the long-format data of figures.fig5 (columns kernel, alpha, t, value)."""
    kernel, alpha = np.asarray(data["kernel"]), np.asarray(data["alpha_dimensionless"], dtype=float)
    t, value = np.asarray(data["t_dimensionless"], dtype=float), np.asarray(data["value_dimensionless"], dtype=float)
    curves = {a: (t[(kernel == "c_i") & (alpha == a)], value[(kernel == "c_i") & (alpha == a)]) for a in (2.0, 1.5)}
    if any(c[0].size == 0 for c in curves.values()):
        return
    start = [float(v[np.argmin(tt)]) for tt, v in curves.values()]
    report.claim("§4.4, Fig. 5(a)", "c_i(0⁺) = −1/Ω (Ω = 1): the kernel starts with the radiation jump",
                 ", ".join(f"{v:.6f}" for v in start), "PASS" if all(abs(v + 1) < 1e-6 for v in start) else "DIFFERS",
                 "tested: the first sample of c_i (α = 2, 1.5) within 1e-6 of −1/Ω")
    (t2, v2), (t15, v15) = curves[2.0], curves[1.5]
    early = t2 < 0.5  # before the outer wall's rarefaction reaches the beam for α = 1.5: t = (α − 1)Ω
    dev = float(np.max(np.abs(v2[early] - np.interp(t2[early], t15, v15)))) if early.any() else float("nan")
    report.claim("§4.4, Fig. 5(a)", "before the first reflection c_i does not depend on α", f"max |c_i(α=2) − c_i(α=1.5)| "
                 f"for t < 0.5: {dev:.2e}", "PASS" if dev < 1e-6 else "DIFFERS",
                 "tested: below 1e-6 before the rarefaction from the outer wall reaches the beam for α = 1.5")


def mode_peaks(W, values, modes=5):
    """The pseudo-resonance peak of each beam mode n on a design curve over W: (W, value) pairs.

    Mode n resonates with the shock near ω_n = W λ_n² ≈ 1, i.e. W_n = 1/λ_n²; its peak is the
    largest value between the geometric midpoints of consecutive W_n (above W_1: up to 4 W_1).
    """
    W, v = np.asarray(W), np.asarray(values)
    centres = 1.0 / np.asarray(beam.eigenvalues(modes + 1), dtype=float) ** 2
    edges = np.concatenate(([4 * centres[0]], np.sqrt(centres[:-1] * centres[1:])))
    out = []
    for n in range(modes):
        sel = (W <= edges[n]) & (W > edges[n + 1])
        if not sel.any():
            return out
        k = np.flatnonzero(sel)[np.argmax(v[sel])]
        out.append((float(W[k]), float(v[k])))
    return out


#: suffix of the columns holding each point's error estimate (the value column ends in "_dimensionless")
ERROR_SUFFIX = "_error_dimensionless"


def _curves(data):
    """(column, values) of a figure's data without its error-estimate columns."""
    return [(k, v) for k, v in data.items() if not k.endswith(ERROR_SUFFIX)]


def _claim_estimates(report, where, *datas):
    """One line: every swept point's own error estimate is below CONVERGENCE_TOL of its value (the
    worst point named by its abscissa, the first column of its data, and the count above)."""
    worst, name, at, above, total = 0.0, None, None, 0, 0
    for data in datas:
        x_name = next(iter(data))
        for k, e in data.items():
            if not k.endswith(ERROR_SUFFIX):
                continue
            v = np.abs(np.asarray(data[k[: -len(ERROR_SUFFIX)] + "_dimensionless"], dtype=float))
            rel = np.asarray(e, dtype=float) / v
            rel = np.where(np.isfinite(rel), rel, np.inf)
            above += int(np.sum(rel >= CONVERGENCE_TOL))
            total += rel.size
            i = int(np.argmax(rel))
            if name is None or rel[i] > worst:
                worst, name = float(rel[i]), k[: -len(ERROR_SUFFIX)]
                at = f"{x_name.split('_')[0]} = {float(np.asarray(data[x_name])[i]):.3g}"
    if name is None:
        return
    report.claim(where, "every swept point is accurate enough for the claims", f"largest relative error estimate "
                 f"{worst:.1e} ({name}, {at}); {above} of {total} points at or above {CONVERGENCE_TOL:g}",
                 "PASS" if above == 0 else "DIFFERS",
                 f"tested: each point's own error estimate (inversion, fluid-mode tail, rounding) < {CONVERGENCE_TOL:g} "
                 "of its value on every curve; the truncation in N is the convergence lines' business")


def _claims_fig7b(report, data):
    W = data["W_dimensionless"]
    pot = data["max_acc_ratio_potential_dimensionless"]
    vis = next(v for k, v in _curves(data) if k.startswith("max_acc_ratio_viscous"))
    pp, vp = mode_peaks(W, pot), mode_peaks(W, vis)
    if len(pp) < 5 or len(vp) < 5:
        report.claim("§5.2, Fig. 7(b)", "viscosity lowers the peaks slightly, the 4th more than the 5th",
                     f"{min(len(pp), len(vp))} peaks resolved", "DIFFERS", "W range too short for five peaks")
        return
    red = [1 - v[1] / p[1] for p, v in zip(pp, vp)]
    report.claim("§5.2, Fig. 7(b)", "viscosity (β = 1000) lowers every peak slightly",
                 "reductions " + ", ".join(f"{100 * r:.2f} %" for r in red),
                 "PASS" if all(0 < r < SLIGHTLY for r in red) else "DIFFERS",
                 f"peak of mode n = max of the curve around W_n = 1/λ_n²; 'slightly': < {100 * SLIGHTLY:g} %")
    report.claim("§5.2, Fig. 7(b)", "the 4th peak is reduced more than the 5th", f"{100 * red[3]:.2f} % vs {100 * red[4]:.2f} %",
                 "PASS" if red[3] > red[4] else "DIFFERS",
                 "tested: relative reduction of the mode-4 peak > that of the mode-5 peak (peaks as above)")


def _claims_fig8(report, data):
    """Fig. 8 claims on the peaks of each beam mode (:func:`mode_peaks`; local maxima of the curves
    are not used: at large W the curves carry small wiggles whose local maxima are ~1.05)."""
    W = data["W_dimensionless"]
    vac = mode_peaks(W, data["max_acc_ratio_vacuo_dimensionless"])
    pot = mode_peaks(W, data["max_acc_ratio_potential_dimensionless"])
    a1 = mode_peaks(W, next(v for k, v in _curves(data) if "Omega1_" in k))
    a04 = mode_peaks(W, next(v for k, v in _curves(data) if "Omega0.4_" in k))
    n = min(len(vac), len(a1))
    if n:
        higher = all(a1[k][1] > vac[k][1] for k in range(n))
        report.claim("§5.2, Fig. 8(a)", "Ω = 1: peaks higher than in vacuo",
                     "; ".join(f"mode {k + 1}: {a1[k][1]:.4f} vs {vac[k][1]:.4f}" for k in range(n)),
                     "PASS" if higher else "DIFFERS",
                     f"tested: the peak of each of the {n} beam modes in the W range (max around W_n = 1/λ_n²) above in vacuo")
    if pot and a04:
        report.claim("§5.2, Fig. 8(b)", "Ω = 0.4: lower first peak than potential",
                     f"{a04[0][1]:.4f} (W = {a04[0][0]:.3f}) vs {pot[0][1]:.4f} (W = {pot[0][0]:.3f})",
                     "PASS" if a04[0][1] < pot[0][1] else "DIFFERS", "tested: the mode-1 peaks (max around W_1 = 1/λ_1²)")
    m = min(len(pot), len(a04))
    if m < 2:
        report.claim("§5.2, Fig. 8(b)", "Ω = 0.4: the other peaks slightly higher than potential",
                     f"{m} mode peak(s) in the W range", "DIFFERS", "W range too short for a second mode peak")
    else:
        rise = [a04[k][1] / pot[k][1] - 1 for k in range(1, m)]
        report.claim("§5.2, Fig. 8(b)", "Ω = 0.4: the other peaks slightly higher than potential",
                     "; ".join(f"mode {k + 2}: {100 * r:+.1f} %" for k, r in enumerate(rise)),
                     "PASS" if all(0 < r < SLIGHTLY for r in rise) else "DIFFERS",
                     f"tested: the peaks of modes 2..{m} (as above) above potential by less than {100 * SLIGHTLY:g} % "
                     "('slightly', as for Fig. 7(b))")


def _claims_fig9(report, data_a, data_b):
    beta = data_a["beta_dimensionless"]
    for k, v in _curves(data_a):
        if k.startswith("max_disp_ratio_viscous"):
            sel = beta >= 4e4
            dev = float(np.max(np.abs(1 - v[sel]))) if sel.any() else float("nan")
            report.claim("§5.3, Fig. 9(a)", f"β ≥ 4·10⁴: viscous within 0.5 % of potential ({k.split('_')[-2]})",
                         f"max deviation {100 * dev:.3f} %", "PASS" if dev < 0.005 else "DIFFERS",
                         "tested: max over the swept β ≥ 4·10⁴ of |1 − viscous/potential| < 0.5 %")
    Om = data_b["Omega_dimensionless"]
    mins = {}
    for k, v in _curves(data_b):
        if k.startswith("max_disp_ratio_acoustic"):
            al = k.split("_")[-2]
            vac = float(data_b[f"max_disp_ratio_vacuo_{al}_dimensionless"][0])
            low, high = v[Om < 0.1], v[Om > 10]
            report.claim("§5.3, Fig. 9(b)", f"Ω < 0.1 → potential, Ω > 10 → in vacuo ({al})",
                         f"at Ω = {Om[0]:.2g}: {v[0]:.4f}; at Ω = {Om[-1]:.3g}: {v[-1]:.4f} (in vacuo {vac:.4f})",
                         "PASS" if abs(v[0] - 1) < 0.02 and abs(v[-1] - vac) < 0.05 * vac else "DIFFERS",
                         "within 2 % of 1 and 5 % of the in vacuo level at the ends of the range")
            mins[al] = (float(v.min()), float(v.max()), vac)
    if len(mins) == 2:
        (m2, M2, v2), (m15, M15, v15) = mins.get("alpha2", (0, 0, 0)), mins.get("alpha1.5", (0, 0, 0))
        report.claim("§5.3, Fig. 9(b)", "a minimum below 1, lower for α = 1.5", f"α = 2: {m2:.4f}, α = 1.5: {m15:.4f}",
                     "PASS" if m2 < 1 and m15 < m2 else "DIFFERS",
                     "tested: min over Ω of the ratio < 1 for α = 2, and lower for α = 1.5")
        report.claim("§5.3, Fig. 9(b)", "then a peak above the in vacuo value, higher for α = 2",
                     f"α = 2: {M2:.4f} (vacuo {v2:.4f}), α = 1.5: {M15:.4f} (vacuo {v15:.4f})",
                     "PASS" if M2 > v2 and M15 > v15 and M2 > M15 else "DIFFERS",
                     "tested: max over Ω above the in vacuo ratio for both α, and higher for α = 2")


def _claims_fig10(report, data):
    w = data["omega_i_per_second"]
    for al in ("alpha2", "alpha1.5"):
        vis = data.get(f"max_disp_ratio_viscous_{al}_dimensionless")
        aco = data.get(f"max_disp_ratio_acoustic_{al}_dimensionless")
        if vis is None or aco is None:
            continue
        dev_v = np.abs(1 - vis) > 0.02
        dev_a = np.abs(1 - aco) > 0.02
        vb = float(w[dev_v][-1]) if dev_v.any() else float("nan")
        ab = float(w[dev_a & (w > 1)][0]) if (dev_a & (w > 1)).any() else float("nan")
        report.claim("§5.4, Fig. 10", f"2 % bounds: viscous below ω_i ≈ 0.1 s⁻¹, acoustic above ≈ 10³ s⁻¹ ({al})",
                     f"viscous deviates > 2 % up to ω_i = {vb:.3g} s⁻¹; acoustic from ω_i = {ab:.3g} s⁻¹",
                     "PASS" if 0.01 <= vb <= 1 and 1e2 <= ab <= 1e4 else "DIFFERS", "'about': within a decade")
        k = int(np.argmin(np.abs(np.log(w / 50.0))))
        report.claim("§5.4, Fig. 10", f"smooth hand-over of the viscous and acoustic curves at 50 s⁻¹ ({al})",
                     f"at ω_i = {w[k]:.3g}: viscous {vis[k]:.5f}, acoustic {aco[k]:.5f}",
                     "PASS" if abs(vis[k] - aco[k]) < 0.005 else "DIFFERS", "within 0.5 % of each other")
