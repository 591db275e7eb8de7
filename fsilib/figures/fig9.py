"""Fig. 9: max_t |x(1, t)| normalised by the potential-flow maximum, W = 0.3, γ = 0.2, M = 1/8.

(a) viscous model over the Stokes number β; (b) acoustic model over the compressibility number Ω;
α = 2 and 1.5; the in vacuo maximum (normalised the same way) as a reference level.
"""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure, values_and_errors


def normalised_maxima(fluid, param, values, alpha, N=6, executor=None, progress=None):
    """max_t |x(1,t)| over ``values`` of ``param``, divided by the potential-flow value (same α):
    ``(ratios, in vacuo ratio, error estimates of the ratios)`` (the curve's own estimates divided by
    the reference; the reference's relative estimate, ~1e-13, is not added)."""
    from ..fluids import InVacuo
    from ..responses import solve_shock
    from ..sweeps import _cached_fluid, sweep

    p = cases.FIG9
    # the process's cached instance: its added mass (~1 s) is computed once for Figs. 9 and 10
    potential = _cached_fluid("potential", {"alpha": alpha, "gamma": p["gamma"]})
    ref = solve_shock(potential, p["W"], p["M"], N=N).max_tip_displacement
    vac = solve_shock(InVacuo(), p["W"], p["M"], N=N).max_tip_displacement
    curve, err = values_and_errors(sweep(fluid, param, values, W=p["W"], M=p["M"], alpha=alpha, gamma=p["gamma"],
                                         N=N, quantity="max_tip_displacement", executor=executor, progress=progress))
    return curve / ref, vac / ref, err / ref


def fig9(points=200, N=6, beta_range=(1e2, 1e7), Omega_range=(1e-2, 1e2), executor=None, progress=None):
    """Fig. 9 (a) and (b): returns ``(fig, data_a, data_b)``, one dict of columns per panel (abscissae β, Ω)."""
    betas = np.geomspace(*beta_range, points)
    Omegas = np.geomspace(*Omega_range, points)
    fig, (a, b) = new_figure(1, 2, size=(11, 4))
    data_a = {"beta_dimensionless": betas}
    data_b = {"Omega_dimensionless": Omegas}
    for alpha, style in zip(cases.FIG9_ALPHAS, ("-", "--")):
        vis, vac, vis_err = normalised_maxima("viscous", "beta", betas, alpha, N, executor, progress)
        aco, _, aco_err = normalised_maxima("acoustic", "Omega", Omegas, alpha, N, executor, progress)
        a.semilogx(betas, vis, style, label=rf"$\alpha={alpha:g}$")
        b.semilogx(Omegas, aco, style, label=rf"$\alpha={alpha:g}$")
        b.axhline(vac, ls="-.", lw=0.8, color="k")
        data_a[f"max_disp_ratio_viscous_alpha{alpha:g}_dimensionless"] = vis
        data_b[f"max_disp_ratio_acoustic_alpha{alpha:g}_dimensionless"] = aco
        data_b[f"max_disp_ratio_vacuo_alpha{alpha:g}_dimensionless"] = np.full(points, vac)
        data_a[f"max_disp_ratio_viscous_alpha{alpha:g}_error_dimensionless"] = vis_err
        data_b[f"max_disp_ratio_acoustic_alpha{alpha:g}_error_dimensionless"] = aco_err
    a.set_xlabel(r"$\beta$")
    b.set_xlabel(r"$\Omega$")
    for ax, tag in ((a, "(a) viscous"), (b, "(b) acoustic")):
        ax.set_ylabel(r"$\max_t|x(1,t)|$ / potential")
        ax.set_title(f"Fig. 9{tag}: $\\mathcal{{W}}=0.3$")
        ax.legend()
    return fig, data_a, data_b
