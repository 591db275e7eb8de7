"""Fig. 9: max_t |x(1, t)| normalised by the potential-flow maximum, W = 0.3, γ = 0.2, M = 1/8.

(a) viscous model over the Stokes number β; (b) acoustic model over the compressibility number Ω;
α = 2 and 1.5; the in vacuo maximum (normalised the same way) as a reference level.
"""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure, values_and_errors


def normalised_maxima(fluid, param, values, alpha, N=6, executor=None, progress=None, closure=None):
    """max_t |x(1,t)| over ``values`` of ``param``, divided by the potential-flow value (same α):
    ``(ratios, in vacuo ratio, error estimates of the ratios)`` (the curve's own estimates divided by
    the reference; the reference's relative estimate, ~1e-13, is not added). ``closure``: the viscous
    model's (:func:`fsilib.sweeps.sweep`)."""
    from ..fluids import InVacuo
    from ..responses import solve_shock
    from ..sweeps import _cached_fluid, sweep

    p = cases.FIG9
    # the process's cached instance: its added mass (~1 s) is computed once for Figs. 9 and 10
    potential = _cached_fluid("potential", {"alpha": alpha, "gamma": p["gamma"]})
    ref = solve_shock(potential, p["W"], p["M"], N=N).max_tip_displacement
    vac = solve_shock(InVacuo(), p["W"], p["M"], N=N).max_tip_displacement
    curve, err = values_and_errors(sweep(fluid, param, values, W=p["W"], M=p["M"], alpha=alpha, gamma=p["gamma"],
                                         N=N, quantity="max_tip_displacement", executor=executor, progress=progress,
                                         closure=closure))
    return curve / ref, vac / ref, err / ref


def _draw_a(ax, data_a):
    betas = data_a["beta_dimensionless"]
    for alpha, style, color in zip(cases.FIG9_ALPHAS, ("-", "--"), ("C0", "C1")):
        ax.semilogx(betas, data_a[f"max_disp_ratio_viscous_alpha{alpha:g}_dimensionless"], style, color=color,
                    label=rf"$\alpha={alpha:g}$")
        two_wall = data_a.get(f"max_disp_ratio_viscous_alpha{alpha:g}_two-wall_dimensionless")
        if two_wall is not None:  # the closure with both walls' boundary layers, beside the paper's
            ax.semilogx(betas, two_wall, ":", color=color, lw=1.6, label=rf"$\alpha={alpha:g}$, two-wall closure")
    ax.set_xlabel(r"$\beta$")
    ax.set_ylabel(r"$\max_t|x(1,t)|$ / potential")
    ax.set_title(r"Fig. 9(a) viscous: $\mathcal{W}=0.3$")
    ax.legend()


def _draw_b(ax, data_b):
    Omegas = data_b["Omega_dimensionless"]
    for alpha, style, color in zip(cases.FIG9_ALPHAS, ("-", "--"), ("C0", "C1")):
        ax.semilogx(Omegas, data_b[f"max_disp_ratio_acoustic_alpha{alpha:g}_dimensionless"], style, color=color,
                    label=rf"acoustic, $\alpha={alpha:g}$")
        # the in vacuo level of the same alpha (normalised by that alpha's potential maximum)
        ax.axhline(data_b[f"max_disp_ratio_vacuo_alpha{alpha:g}_dimensionless"][0], ls="-.", lw=0.8, color=color,
                   label=rf"in vacuo, $\alpha={alpha:g}$")
    ax.set_xlabel(r"$\Omega$")
    ax.set_ylabel(r"$\max_t|x(1,t)|$ / potential")
    ax.set_title(r"Fig. 9(b) acoustic: $\mathcal{W}=0.3$")
    ax.legend(fontsize=8)


def fig9_panels(data_a, data_b):
    """Panels (a) and (b) of Fig. 9 as two single-panel figures, drawn from the data of :func:`fig9`."""
    fig_a, ax_a = new_figure()
    _draw_a(ax_a, data_a)
    fig_b, ax_b = new_figure()
    _draw_b(ax_b, data_b)
    return fig_a, fig_b


def fig9(points=200, N=6, beta_range=(1e2, 1e7), Omega_range=(1e-2, 1e2), executor=None, progress=None,
         closures=("paper",)):
    """Fig. 9 (a) and (b): returns ``(fig, data_a, data_b)``, one dict of columns per panel (abscissae β, Ω);
    :func:`fig9_panels` draws each panel on its own figure. ``closures``: the viscous closures of
    panel (a), as for :func:`fsilib.figures.fig7b` (another closure's columns end in ``_<closure>_dimensionless``)."""
    betas = np.geomspace(*beta_range, points)
    Omegas = np.geomspace(*Omega_range, points)
    data_a = {"beta_dimensionless": betas}
    data_b = {"Omega_dimensionless": Omegas}
    if "paper" not in closures:
        raise ValueError(f"closures = {closures!r} must include 'paper' (the paper's Fig. 9(a))")
    for alpha in cases.FIG9_ALPHAS:
        vis, vac, vis_err = normalised_maxima("viscous", "beta", betas, alpha, N, executor, progress)
        aco, _, aco_err = normalised_maxima("acoustic", "Omega", Omegas, alpha, N, executor, progress)
        data_a[f"max_disp_ratio_viscous_alpha{alpha:g}_dimensionless"] = vis
        data_b[f"max_disp_ratio_acoustic_alpha{alpha:g}_dimensionless"] = aco
        data_b[f"max_disp_ratio_vacuo_alpha{alpha:g}_dimensionless"] = np.full(points, vac)
        data_a[f"max_disp_ratio_viscous_alpha{alpha:g}_error_dimensionless"] = vis_err
        data_b[f"max_disp_ratio_acoustic_alpha{alpha:g}_error_dimensionless"] = aco_err
    for closure in (c for c in closures if c != "paper"):
        for alpha in cases.FIG9_ALPHAS:
            vis, _, vis_err = normalised_maxima("viscous", "beta", betas, alpha, N, executor, progress, closure=closure)
            data_a[f"max_disp_ratio_viscous_alpha{alpha:g}_{closure}_dimensionless"] = vis
            data_a[f"max_disp_ratio_viscous_alpha{alpha:g}_{closure}_error_dimensionless"] = vis_err
    fig, (a, b) = new_figure(1, 2, size=(11, 4))
    _draw_a(a, data_a)
    _draw_b(b, data_b)
    return fig, data_a, data_b
