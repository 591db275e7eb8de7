"""Fig. 10: max_t |x(1, t)| over the dimensional shock frequency ω_i, normalised by potential flow.

R₁ = 0.2 m, ν = 1e−6 m²/s, c_f = 1500 m/s, γ = 0.2, M = 1/8, W = 0.3 held fixed; β = R₁²ω_i/ν and
Ω = R₁ω_i/c_f (Eqs. 16–17). The viscous model below ω_i = 50 s⁻¹, the acoustic one above.
"""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure
from .fig9 import normalised_maxima

HANDOVER = 50.0  # s^-1, the paper's switch from the viscous to the acoustic model


def fig10(points=200, N=6, omega_range=(1e-3, 1e5), executor=None, progress=None):
    """Fig. 10 for α = 2 and 1.5; the data include both models on both sides of the hand-over."""
    from ..sweeps import compressibility_number, stokes_number

    si = cases.FIG10_SI
    omega = np.geomspace(*omega_range, points)
    beta = stokes_number(omega, si["R1"], si["nu"])
    Omega = compressibility_number(omega, si["R1"], si["c_f"])
    fig, ax = new_figure()
    data = {"omega_i_per_second": omega, "beta_dimensionless": beta, "Omega_dimensionless": Omega}
    for alpha, style in zip(cases.FIG9_ALPHAS, ("-", "--")):
        vis, _, vis_err = normalised_maxima("viscous", "beta", beta, alpha, N, executor, progress)
        aco, _, aco_err = normalised_maxima("acoustic", "Omega", Omega, alpha, N, executor, progress)
        low, high = omega <= HANDOVER, omega >= HANDOVER
        ax.semilogx(omega[low], vis[low], style, color="C0", label=rf"viscous, $\alpha={alpha:g}$")
        ax.semilogx(omega[high], aco[high], style, color="C1", label=rf"acoustic, $\alpha={alpha:g}$")
        data[f"max_disp_ratio_viscous_alpha{alpha:g}_dimensionless"] = vis
        data[f"max_disp_ratio_acoustic_alpha{alpha:g}_dimensionless"] = aco
        data[f"max_disp_ratio_viscous_alpha{alpha:g}_error_dimensionless"] = vis_err
        data[f"max_disp_ratio_acoustic_alpha{alpha:g}_error_dimensionless"] = aco_err
    ax.axvline(HANDOVER, color="0.6", lw=0.8)
    ax.set_xlabel(r"$\omega_i$ (s$^{-1}$)")
    ax.set_ylabel(r"$\max_t|x(1,t)|$ / potential")
    ax.set_title(r"Fig. 10: $R_1=0.2$ m, water, $\mathcal{W}=0.3$")
    ax.legend(fontsize=8)
    return fig, data
