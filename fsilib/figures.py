"""One function per figure of the paper: each computes the figure's data and draws it.

Every function returns ``(fig, data)`` where ``data`` is a dict of column name → 1-D array (names
carry "dimensionless" or units) ready for CSV, and never touches matplotlib's global state beyond
the figure it creates (it uses the object API, no ``pyplot.rcParams`` changes).
"""
from __future__ import annotations

import numpy as np

from . import beam, cases

__all__ = ["fig2a", "fig7a", "design_curve"]


def _figure(nrows=1, ncols=1, size=(6.4, 4.0)):
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(nrows, ncols)
    return fig, axes


def fig2a(t_end=30.0, points=1201, N=6):
    """Fig. 2(a): H_1(t) with potential flow and in vacuo (W = 1, M = 1/8, α = 2, γ = 0.2)."""
    from .fluids import InVacuo, Potential
    from .modal import ModalSolution

    p = cases.FIG2
    t = np.linspace(0.0, t_end, points)
    H_pot = ModalSolution(Potential(p["alpha"], p["gamma"]), N, p["W"], p["M"]).response_function(t)[:, 0]
    H_vac = ModalSolution(InVacuo(), N, p["W"], p["M"]).response_function(t)[:, 0]
    fig, ax = _figure()
    ax.plot(t, H_pot, "-", label="potential")
    ax.plot(t, H_vac, ":", label="in vacuo")
    ax.set_xlabel("t")
    ax.set_ylabel("$H_1(t)$")
    ax.set_title(r"Fig. 2(a): $\mathcal{W}=1$, $\mathcal{M}=1/8$, $\alpha=2$, $\gamma=0.2$")
    ax.legend()
    data = {"t_dimensionless": t, "H1_potential_dimensionless": H_pot, "H1_vacuo_dimensionless": H_vac}
    return fig, data


def design_curve(fluid, W_values, M, N=6, quantity="max_tip_acceleration_ratio", progress=None):
    """max over the default window of a tip quantity, for each W (sine shock, Eqs. 63–64)."""
    from .responses import solve_shock

    out = np.empty(len(W_values))
    for k, W in enumerate(W_values):
        out[k] = float(getattr(solve_shock(fluid, float(W), M, N=N), quantity))
        if progress is not None:
            progress.update(1)
    return out


def fig7a(points=200, N=6, W_range=(0.02, 10.0), progress=None):
    """Fig. 7(a): max_t |ẍ_a(1, t)| / (1/2) over W, in vacuo and with potential flow."""
    from .fluids import InVacuo, Potential

    p = cases.FIG7
    W = np.geomspace(*W_range, points)
    vac = design_curve(InVacuo(), W, p["M"], N=N, progress=progress)
    pot = design_curve(Potential(p["alpha"], p["gamma"]), W, p["M"], N=N, progress=progress)
    fig, ax = _figure()
    ax.semilogx(W, vac, "--", label="in vacuo")
    ax.semilogx(W, pot, "-", label="potential")
    ax.set_xlabel(r"$\mathcal{W}$")
    ax.set_ylabel(r"$\max_t|\ddot x_a(1,t)|\,/\,(1/2)$")
    ax.set_title(r"Fig. 7(a): $\alpha=2$, $\gamma=0.2$, $\mathcal{M}=1/8$")
    ax.legend()
    data = {"W_dimensionless": W, "max_acc_ratio_vacuo_dimensionless": vac, "max_acc_ratio_potential_dimensionless": pot}
    return fig, data
