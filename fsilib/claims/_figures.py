"""The claims of the paper, one function per figure, on the data of :mod:`fsilib.figures`;
re-exported by :mod:`fsilib.claims`."""
from __future__ import annotations

import numpy as np

from .. import beam, cases
from ._extremes import (DIFFERS, ERROR_SUFFIX, NOT_RESOLVED, PASS, SLIGHTLY, TOLERANCE, Verdict, _closure_label,
                        _COLUMN, _column, _curves, _mode_peaks, _points, _same_footing, _short, _unresolved, locate)


# -- §2, Figs. 2 and 5 ------------------------------------------------------------------------------

def eigenvalues():
    """§2: the printed eigenvalues λ_1..λ_5 of the clamped-free beam, to their 4 decimals."""
    out = []
    for n, (printed, ours) in enumerate(zip(cases.PAPER_LAMBDAS, beam.eigenvalues(5)), start=1):
        ok = round(float(ours), 4) == printed
        out.append(Verdict("§2", f"λ_{n} = {printed}", f"{float(ours):.10f}", PASS if ok else DIFFERS,
                           "" if ok else "rounded to 4 decimals it differs from the printed value"))
    return out


def fig2a(data):
    """§4.2: potential flow lowers the amplitude and the frequency of H_1 (data of :func:`fsilib.figures.fig2a`)."""
    from ..fluids import Potential
    from ..modal import ModalSolution

    vac, pot = np.abs(data["H1_vacuo_dimensionless"]).max(), np.abs(data["H1_potential_dimensionless"]).max()
    p = cases.FIG2
    Om1 = float(ModalSolution(Potential(p["alpha"], p["gamma"]), 6, p["W"], p["M"]).coupled_frequencies[0])
    w1 = p["W"] * float(beam.eigenvalue(1)) ** 2
    return [Verdict("§4.2, Fig. 2(a)", "the fluid reduces the amplitude of H_1", f"max|H_1| {pot:.4f} vs {vac:.4f} in vacuo",
                    PASS if pot < vac else DIFFERS, "tested: max_t |H_1| with potential flow < in vacuo"),
            Verdict("§4.2, Fig. 2(a)", "... and its frequency", f"Ω_1 = {Om1:.4f} vs ω_1 = {w1:.4f}",
                    PASS if Om1 < w1 else DIFFERS, "tested: first coupled frequency < first in vacuo frequency")]


def fig2b(data):
    """§4.3: viscosity damps H_1 (data of :func:`fsilib.figures.fig2b`)."""
    t = data["t_dimensionless"]
    cols = {k: v for k, v in data.items() if k.startswith("H1_viscous") and "error" not in k}
    late = t >= 20
    amps = {k: float(np.abs(v[late]).max()) for k, v in cols.items()}
    pot_late = float(np.abs(data["H1_potential_dimensionless"][late]).max())
    return [Verdict("§4.3, Fig. 2(b)", "viscosity damps H_1, the faster the lower β",
                    ", ".join(f"{k}: {v:.4f}" for k, v in sorted(amps.items())) + f"; potential {pot_late:.4f} (max over t ≥ 20)",
                    PASS if all(v < pot_late for v in amps.values()) else DIFFERS,
                    "tested: every viscous amplitude (max over t ≥ 20) below the potential one")]


def fig5(data):
    """Fig. 5(a) claims on the long-format data of :func:`fsilib.figures.fig5` (columns kernel, alpha, t, value)."""
    kernel, alpha = np.asarray(data["kernel"]), np.asarray(data["alpha_dimensionless"], dtype=float)
    t, value = np.asarray(data["t_dimensionless"], dtype=float), np.asarray(data["value_dimensionless"], dtype=float)
    curves = {a: (t[(kernel == "c_i") & (alpha == a)], value[(kernel == "c_i") & (alpha == a)]) for a in (2.0, 1.5)}
    if any(c[0].size == 0 for c in curves.values()):
        return []
    start = [float(v[np.argmin(tt)]) for tt, v in curves.values()]
    (t2, v2), (t15, v15) = curves[2.0], curves[1.5]
    early = t2 < 0.5  # before the outer wall's rarefaction reaches the beam for α = 1.5: t = (α − 1)Ω
    dev = float(np.max(np.abs(v2[early] - np.interp(t2[early], t15, v15)))) if early.any() else float("nan")
    return [Verdict("§4.4, Fig. 5(a)", "c_i(0⁺) = −1/Ω (Ω = 1): the kernel starts with the radiation jump",
                    ", ".join(f"{v:.6f}" for v in start), PASS if all(abs(v + 1) < 1e-6 for v in start) else DIFFERS,
                    "tested: the first sample of c_i (α = 2, 1.5) within 1e-6 of −1/Ω"),
            Verdict("§4.4, Fig. 5(a)", "before the first reflection c_i does not depend on α", f"max |c_i(α=2) − c_i(α=1.5)| "
                    f"for t < 0.5: {dev:.2e}", PASS if dev < 1e-6 else DIFFERS,
                    "tested: below 1e-6 before the rarefaction from the outer wall reaches the beam for α = 1.5")]


# -- §5: the design curves --------------------------------------------------------------------------

def fig7a(data, refiner=None):
    """§5.2, Fig. 7(a): the first-mode peaks in vacuo (> 5) and with potential flow ('barely 4'), located;
    the limit 1 at W = 10 (data of :func:`fsilib.figures.fig7a`)."""
    W = data["W_dimensionless"]
    out = []
    for col, claim, test, why in (
            ("max_acc_ratio_vacuo_dimensionless", "first-mode peak in vacuo is above 5", lambda p: p > 5,
             "tested: the mode-1 peak (largest value around W_1 = 1/λ_1², located when a refiner is given) > 5"),
            ("max_acc_ratio_potential_dimensionless", "with potential flow it is 'barely 4'", lambda p: 3.5 <= p <= 4.1,
             "read as: the mode-1 peak (as above) between 3.5 and 4.1")):
        e = _mode_peaks(data, col, refiner, modes=1)[0]
        if not e.resolved:
            out.append(_unresolved("§5.2, Fig. 7(a)", claim, [("mode 1", e)], (W, "W")))
        else:
            out.append(Verdict("§5.2, Fig. 7(a)", claim, e.describe(), PASS if test(e.value) else DIFFERS, why,
                               {"peak": e}))
    vac, pot = data["max_acc_ratio_vacuo_dimensionless"], data["max_acc_ratio_potential_dimensionless"]
    claim = "the curves tend to 1 for large W"
    if W[-1] < 10 * (1 - 1e-12):
        out.append(Verdict("§5.2, Fig. 7(a)", claim, f"grid W ∈ [{W[0]:.3g}, {W[-1]:.3g}]", NOT_RESOLVED,
                           f"the grid stops at W = {W[-1]:.3g} < 10, the end of the paper's range"))
    else:
        out.append(Verdict("§5.2, Fig. 7(a)", claim, f"at W = {W[-1]:.1f}: {vac[-1]:.4f}, {pot[-1]:.4f}",
                           PASS if abs(vac[-1] - 1) < 0.1 and abs(pot[-1] - 1) < 0.1 else DIFFERS,
                           "within 0.1 of 1 at the last grid point, W ≥ 10"))
    return out


def fig7b(data, refiner=None):
    """§5.2, Fig. 7(b): viscosity (β = 1000) lowers every mode peak slightly, the 4th more than the 5th
    (data of :func:`fsilib.figures.fig7b`; peaks of :func:`mode_extremes`, located by ``refiner``), for
    each viscous closure in the data (the place of a claim names a closure other than the paper's)."""
    pp = _mode_peaks(data, "max_acc_ratio_potential_dimensionless", refiner)
    return [v for k, _ in _curves(data) if k.startswith("max_acc_ratio_viscous") for v in _fig7b_closure(data, k, pp, refiner)]


def _fig7b_closure(data, vis_col, pp, refiner):
    W = data["W_dimensionless"]
    where = "§5.2, Fig. 7(b)" + _closure_label(vis_col)
    vp = _mode_peaks(data, vis_col, refiner)
    details = {"peaks_potential": pp, "peaks_viscous": vp}
    pairs = [(n + 1, *_same_footing(p, v)) for n, (p, v) in enumerate(zip(pp, vp)) if p.resolved and v.resolved]
    missing = [(f"mode {n + 1} {lab}", e) for n, (p, v) in enumerate(zip(pp, vp)) for lab, e in (("potential", p), ("viscous", v))
               if not e.resolved]
    red = {n: 1 - v.value / p.value for n, p, v in pairs}
    details["reductions"] = red
    out = []
    claim = "viscosity (β = 1000) lowers every peak slightly"
    if not pairs:
        out.append(_unresolved(where, claim, missing, (W, "W"), details))
    else:
        value = "; ".join(f"mode {n}: {p.value:.4f} → {v.value:.4f} ({100 * red[n]:.2f} %)" for n, p, v in pairs)
        footing = "located" if all(p.evaluations and v.evaluations for _, p, v in pairs) else "grid"
        reason = (f"tested on the {footing} peaks of modes {', '.join(str(n) for n, _, _ in pairs)} (largest value around "
                  f"W_n = 1/λ_n²); 'slightly': < {100 * SLIGHTLY:g} %")
        if missing:
            reason += "; not resolved: " + ", ".join(label for label, _ in missing)
        out.append(Verdict(where, claim, value, PASS if all(0 < r < SLIGHTLY for r in red.values()) else DIFFERS,
                           reason, details))
    claim = "the 4th peak is reduced more than the 5th"
    if 4 not in red or 5 not in red:
        out.append(_unresolved(where, claim, [(label, e) for label, e in missing if label.startswith(("mode 4 ", "mode 5 "))],
                               (W, "W"), details))
    else:
        out.append(Verdict(where, claim, f"{100 * red[4]:.2f} % vs {100 * red[5]:.2f} %",
                           PASS if red[4] > red[5] else DIFFERS,
                           "tested: relative reduction of the mode-4 peak > that of the mode-5 peak (peaks as above)", details))
    return out


def fig8(data, refiner=None):
    """§5.2, Fig. 8: Ω = 1 peaks above in vacuo; Ω = 0.4: first peak below potential, the others slightly
    above (data of :func:`fsilib.figures.fig8`; mode peaks, not local maxima: at large W the curves
    carry small wiggles whose local maxima are ~1.05)."""
    W = data["W_dimensionless"]
    acoustic = {"Ω = 1": _column(data, "max_acc_ratio_acoustic", "Omega1_"),
                "Ω = 0.4": _column(data, "max_acc_ratio_acoustic", "Omega0.4_")}
    if refiner is not None and not all(refiner.locates(c) for c in acoustic.values()):
        refiner = None  # every claim compares an acoustic peak: located or not, the pair is compared on one footing
    pk = {"in vacuo": _mode_peaks(data, "max_acc_ratio_vacuo_dimensionless", refiner),
          "potential": _mode_peaks(data, "max_acc_ratio_potential_dimensionless", refiner),
          **{k: _mode_peaks(data, c, refiner) for k, c in acoustic.items()}}
    details = {"peaks": pk}

    def compare(claim, a, b, modes, test, why):
        ok = [n for n in modes if pk[a][n - 1].resolved and pk[b][n - 1].resolved]
        missing = [(f"mode {n} {lab}", pk[lab][n - 1]) for n in modes for lab in (a, b) if not pk[lab][n - 1].resolved]
        if not ok:
            return _unresolved("§5.2, Fig. 8" + ("(a)" if b == "in vacuo" else "(b)"), claim, missing, (W, "W"), details)
        pair = {n: _same_footing(pk[a][n - 1], pk[b][n - 1]) for n in ok}
        rel = {n: ea.value / eb.value - 1 for n, (ea, eb) in pair.items()}
        value = "; ".join(f"mode {n}: {ea.value:.4f} vs {eb.value:.4f} ({100 * rel[n]:+.1f} %)" for n, (ea, eb) in pair.items())
        located = all(ea.evaluations for ea, _ in pair.values())
        reason = (f"tested: {why}, on the {'located' if located else 'grid'} peaks of modes {', '.join(map(str, ok))}"
                  + ("" if located or refiner is None else " (one of the two curves' peaks was not located)"))
        if missing:
            reason += "; not resolved: " + ", ".join(label for label, _ in missing)
        return Verdict("§5.2, Fig. 8" + ("(a)" if b == "in vacuo" else "(b)"), claim, value,
                       PASS if all(test(r) for r in rel.values()) else DIFFERS, reason, dict(details, relative=rel))

    return [compare("Ω = 1: peaks higher than in vacuo", "Ω = 1", "in vacuo", range(1, 6), lambda r: r > 0,
                    "each mode peak (largest value around W_n = 1/λ_n²) above in vacuo"),
            compare("Ω = 0.4: lower first peak than potential", "Ω = 0.4", "potential", [1], lambda r: r < 0,
                    "the mode-1 peak below potential"),
            compare("Ω = 0.4: the other peaks slightly higher than potential", "Ω = 0.4", "potential", range(2, 6),
                    lambda r: 0 < r < SLIGHTLY, f"the peaks of modes 2-5 above potential by less than {100 * SLIGHTLY:g} % "
                    "('slightly', as for Fig. 7(b))")]


def fig9(data_a, data_b, refiner=None):
    """§5.3, Fig. 9: (a) β ≥ 4·10⁴ within 0.5 % of potential; (b) the limits Ω ≤ 0.1 (potential) and
    Ω ≥ 10 (in vacuo), a minimum below 1 (lower for α = 1.5), then a peak above in vacuo (higher for
    α = 2), the extremes located (data of :func:`fsilib.figures.fig9`)."""
    out = []
    beta = data_a["beta_dimensionless"]
    for k, v in _curves(data_a):
        m = _COLUMN.match(k)
        if m is None or not k.startswith("max_disp_ratio_viscous"):  # panel (a)'s curves, by their column names
            continue
        al, where = f"alpha{m.group(4)}", "§5.3, Fig. 9(a)" + _closure_label(k)
        claim = f"β ≥ 4·10⁴: viscous within 0.5 % of potential ({al})"
        sel = beta >= 4e4
        if not sel.any():
            out.append(Verdict(where, claim, f"grid β ∈ [{beta[0]:.3g}, {beta[-1]:.3g}]", NOT_RESOLVED,
                               f"the grid stops at β = {beta[-1]:.3g} < 4·10⁴"))
            continue
        dev = float(np.max(np.abs(1 - v[sel])))
        out.append(Verdict(where, claim, f"max deviation {100 * dev:.3f} % over {_points(int(sel.sum()))}, "
                           f"β ∈ [{beta[sel][0]:.3g}, {beta[sel][-1]:.3g}]", PASS if dev < 0.005 else DIFFERS,
                           "tested: max over the swept β ≥ 4·10⁴ of |1 − viscous/potential| < 0.5 %"))
        out.append(_half_percent_bound(where, al, beta, v))
    Om = data_b["Omega_dimensionless"]
    ext = {}
    for k, v in _curves(data_b):
        if not k.startswith("max_disp_ratio_acoustic"):
            continue
        al = k.split("_")[-2]
        vac = float(data_b[f"max_disp_ratio_vacuo_{al}_dimensionless"][0])
        low, high = Om <= 0.1 * (1 + 1e-12), Om >= 10 * (1 - 1e-12)
        claim = f"Ω ≤ 0.1 → potential ({al})"
        if not low.any():
            out.append(Verdict("§5.3, Fig. 9(b)", claim, f"grid Ω ∈ [{Om[0]:.3g}, {Om[-1]:.3g}]", NOT_RESOLVED,
                               f"no grid point at Ω ≤ 0.1 (the grid starts at Ω = {Om[0]:.3g})"))
        else:
            dev = float(np.max(np.abs(v[low] - 1)))
            out.append(Verdict("§5.3, Fig. 9(b)", claim, f"max |ratio − 1| {100 * dev:.3f} % over Ω ∈ [{Om[low][0]:.3g}, "
                               f"{Om[low][-1]:.3g}] ({_points(int(low.sum()))})", PASS if dev < 0.02 else DIFFERS,
                               "tested: within 2 % of 1 at every grid point Ω ≤ 0.1"))
        claim = f"Ω ≥ 10 → in vacuo ({al})"
        if not high.any():
            out.append(Verdict("§5.3, Fig. 9(b)", claim, f"grid Ω ∈ [{Om[0]:.3g}, {Om[-1]:.3g}]", NOT_RESOLVED,
                               f"no grid point at Ω ≥ 10 (the grid stops at Ω = {Om[-1]:.3g})"))
        else:
            dev = float(np.max(np.abs(v[high] - vac))) / vac
            out.append(Verdict("§5.3, Fig. 9(b)", claim, f"max |ratio − in vacuo| / in vacuo {100 * dev:.3f} % over "
                               f"Ω ∈ [{Om[high][0]:.3g}, {Om[high][-1]:.3g}] (in vacuo {vac:.4f})",
                               PASS if dev < 0.05 else DIFFERS, "tested: within 5 % of the in vacuo level at every grid point Ω ≥ 10"))
        ext[al] = (locate(data_b, k, "min", refiner=refiner), locate(data_b, k, "max", refiner=refiner), vac)
    if {"alpha2", "alpha1.5"} <= set(ext):
        (m2, M2, v2), (m15, M15, v15) = ext["alpha2"], ext["alpha1.5"]
        details = {"extremes": ext}
        if m2.resolved and m15.resolved:
            m2, m15 = _same_footing(m2, m15)
        if M2.resolved and M15.resolved:
            M2, M15 = _same_footing(M2, M15)
        claim = "a minimum below 1, lower for α = 1.5"
        if not (m2.resolved and m15.resolved):
            out.append(_unresolved("§5.3, Fig. 9(b)", claim, [(a, e) for a, e in (("α = 2", m2), ("α = 1.5", m15))
                                                              if not e.resolved], (Om, "Ω"), details))
        else:
            out.append(Verdict("§5.3, Fig. 9(b)", claim, f"α = 2: {m2.describe()}; α = 1.5: {m15.describe()}",
                               PASS if m2.value < 1 and m15.value < m2.value else DIFFERS,
                               f"tested: the {'located' if m2.evaluations else 'grid'} minimum over Ω < 1 for α = 2, and lower "
                               "for α = 1.5", details))
        claim = "then a peak above the in vacuo value, higher for α = 2"
        if not (M2.resolved and M15.resolved):
            out.append(_unresolved("§5.3, Fig. 9(b)", claim, [(a, e) for a, e in (("α = 2", M2), ("α = 1.5", M15))
                                                              if not e.resolved], (Om, "Ω"), details))
        else:
            out.append(Verdict("§5.3, Fig. 9(b)", claim, f"α = 2: {M2.describe()} (vacuo {v2:.4f}); α = 1.5: "
                               f"{M15.describe()} (vacuo {v15:.4f})",
                               PASS if M2.value > v2 and M15.value > v15 and M2.value > M15.value and M2.x > m2.x
                               and M15.x > m15.x else DIFFERS,
                               f"tested: the {'located' if M2.evaluations else 'grid'} maximum over Ω above the in vacuo ratio "
                               "for both α, higher for α = 2, and at a larger Ω than the minimum", details))
    return out


def half_percent_bound(beta, ratio, level=0.005):
    """The Stokes number above which a Fig. 9(a) curve stays within ``level`` of potential flow:
    ``(β_lo, β_hi, β_cross)``, the grid points either side of the last crossing of |1 − ratio| = level
    and the crossing interpolated linearly in (log β, log |1 − ratio|) between them; None when the
    curve is within ``level`` at the grid's first point already or outside it at its last (the bound
    is beyond the grid)."""
    dev = np.abs(1 - np.asarray(ratio, dtype=float))
    outside = np.flatnonzero(dev >= level)
    if outside.size == 0 or outside[-1] == dev.size - 1:
        return None
    k = int(outside[-1])
    b0, b1, d0, d1 = float(beta[k]), float(beta[k + 1]), float(dev[k]), float(dev[k + 1])
    if d1 <= 0:
        return b0, b1, b1
    f = (np.log(d0) - np.log(level)) / (np.log(d0) - np.log(d1))
    return b0, b1, float(np.exp(np.log(b0) + f * (np.log(b1) - np.log(b0))))


def _half_percent_bound(where, al, beta, ratio):
    claim = f"where the 0.5 % bound lies ({al})"
    bound = half_percent_bound(beta, ratio)
    if bound is None:
        return Verdict(where, claim, f"grid β ∈ [{beta[0]:.3g}, {beta[-1]:.3g}]", NOT_RESOLVED,
                       "|1 − viscous/potential| does not cross 0.5 % inside the grid (the bound is beyond it)")
    lo, hi, cross = bound
    return Verdict(where, claim, f"β ≈ {cross:.3g} (between the grid points {lo:.3g} and {hi:.3g}; the paper: 4·10⁴)",
                   PASS if cross <= 4e4 else DIFFERS,
                   "the last crossing of |1 − viscous/potential| = 0.5 % on the grid, interpolated in log-log; PASS when "
                   "it is at or below the paper's 4·10⁴")


def fig10(data):
    """§5.4, Fig. 10: the 2 % bounds of the viscous (≈ 0.1 s⁻¹) and acoustic (≈ 10³ s⁻¹) effects, and the
    hand-over at 50 s⁻¹ (data of :func:`fsilib.figures.fig10`). A bound is where the deviation crosses
    2 %: resolved when it crosses between two grid points."""
    w = data["omega_i_per_second"]
    out = []
    for al in ("alpha2", "alpha1.5"):
        vis = data.get(f"max_disp_ratio_viscous_{al}_dimensionless")
        aco = data.get(f"max_disp_ratio_acoustic_{al}_dimensionless")
        if vis is None or aco is None:
            continue
        claim = f"2 % bounds: viscous below ω_i ≈ 0.1 s⁻¹, acoustic above ≈ 10³ s⁻¹ ({al})"
        dev_v, dev_a = np.abs(1 - vis) > 0.02, (np.abs(1 - aco) > 0.02) & (w > 1)
        why = []
        if not dev_v.any():
            why.append(f"the viscous deviation is below 2 % from the grid's first point ω_i = {w[0]:.3g} s⁻¹ on")
        elif dev_v[-1]:
            why.append(f"the viscous deviation exceeds 2 % up to the grid's last point ω_i = {w[-1]:.3g} s⁻¹")
        if not dev_a.any():
            why.append(f"the acoustic deviation stays below 2 % up to the grid's last point ω_i = {w[-1]:.3g} s⁻¹")
        elif np.flatnonzero(dev_a)[0] == np.flatnonzero(w > 1)[0]:
            why.append(f"the acoustic deviation exceeds 2 % from the first grid point above 1 s⁻¹, {w[dev_a][0]:.3g} s⁻¹")
        if why:
            out.append(Verdict("§5.4, Fig. 10", claim, f"grid ω_i ∈ [{w[0]:.3g}, {w[-1]:.3g}] s⁻¹, {len(w)} points",
                               NOT_RESOLVED, "; ".join(why)))
        else:
            kv, ka = int(np.flatnonzero(dev_v)[-1]), int(np.flatnonzero(dev_a)[0])
            vb, ab = (float(w[kv]), float(w[kv + 1])), (float(w[ka - 1]), float(w[ka]))
            out.append(Verdict("§5.4, Fig. 10", claim, f"viscous deviation crosses 2 % between ω_i = {vb[0]:.3g} and "
                               f"{vb[1]:.3g} s⁻¹; acoustic between {ab[0]:.3g} and {ab[1]:.3g} s⁻¹",
                               PASS if vb[1] >= 0.01 and vb[0] <= 1 and ab[1] >= 1e2 and ab[0] <= 1e4 else DIFFERS,
                               "'about': the crossing's grid interval meets [0.01, 1] and [10², 10⁴] s⁻¹ (within a decade)",
                               {"viscous": vb, "acoustic": ab}))
        claim = f"smooth hand-over of the viscous and acoustic curves at 50 s⁻¹ ({al})"
        k = int(np.argmin(np.abs(np.log(w / 50.0))))
        if not w[0] <= 50.0 <= w[-1]:
            out.append(Verdict("§5.4, Fig. 10", claim, f"grid ω_i ∈ [{w[0]:.3g}, {w[-1]:.3g}] s⁻¹", NOT_RESOLVED,
                               "50 s⁻¹ is not inside the grid"))
            continue
        out.append(Verdict("§5.4, Fig. 10", claim, f"at ω_i = {w[k]:.3g}: viscous {vis[k]:.5f}, acoustic {aco[k]:.5f}",
                           PASS if abs(vis[k] - aco[k]) < 0.005 else DIFFERS,
                           "within 0.5 % of each other at the grid point nearest 50 s⁻¹"))
    return out


def estimates(where, *datas):
    """One verdict: every swept point's own error estimate is below :data:`TOLERANCE` of its value (the
    worst point named by its abscissa, the first column of its data, and the count above)."""
    worst, name, at, above, total = 0.0, None, None, 0, 0
    for data in datas:
        x_name = next(iter(data))
        for k, e in data.items():
            if not k.endswith(ERROR_SUFFIX):
                continue
            v = np.abs(np.asarray(data[k[: -len(ERROR_SUFFIX)] + "_dimensionless"], dtype=float))
            rel = np.asarray(e, dtype=float) / v
            rel = np.where(np.isfinite(rel), rel, np.inf)  # an estimate that is not a number bounds nothing
            above += int(np.sum(rel >= TOLERANCE))
            total += rel.size
            i = int(np.argmax(rel))
            if name is None or rel[i] > worst:
                worst, name = float(rel[i]), k[: -len(ERROR_SUFFIX)]
                at = f"{_short(x_name)} = {float(np.asarray(data[x_name])[i]):.3g}"
    if name is None:
        return []
    return [Verdict(where, "every swept point is accurate enough for the claims", f"largest relative error estimate "
                    f"{worst:.1e} ({name}, {at}); {above} of {total} points at or above {TOLERANCE:g}",
                    PASS if above == 0 else DIFFERS,
                    f"tested: each point's own error estimate (inversion, fluid-mode tail, rounding) < {TOLERANCE:g} "
                    "of its value on every curve; the truncation in N is the convergence lines' business")]


def viscous_coefficient(alpha=2.0):
    """§4.3, Eqs. (55)–(56): the paper's strip-limit viscous coefficient against matched asymptotics with both walls."""
    c0 = (alpha * alpha + 1) / (alpha * alpha - 1)
    paper, both = 2 * (1 + c0), 4 * alpha * (alpha**3 + 1) / (alpha * alpha - 1) ** 2
    return [Verdict("§4.3, Eqs. (55)-(56)", f"strip-limit viscous coefficient 2(1 + c_0) (α = {alpha:g})",
                    f"{paper:.4f}; with both walls' boundary layers {both:.4f}", DIFFERS,
                    "derivations.boundary_layer: the displacement pressure of the inner layer and the outer wall's layer "
                    "act at the same order; the exact 2-D Stokes annulus solution gives 8.0000 (notebook 04). fsilib "
                    "implements the paper's Eqs. (55)-(56).")]
