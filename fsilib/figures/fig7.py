"""Fig. 7: max_t |ẍ_a(1, t)| / (1/2) over W for the sine shock (α = 2, γ = 0.2, M = 1/8)."""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import design_curve, new_figure


def fig7a(points=200, N=6, W_range=(0.02, 10.0), progress=None):
    """Fig. 7(a): in vacuo and with potential flow (exact modal solutions)."""
    from ..fluids import InVacuo, Potential

    p = cases.FIG7
    W = np.geomspace(*W_range, points)
    vac = design_curve(InVacuo(), W, p["M"], N=N, progress=progress)
    pot = design_curve(Potential(p["alpha"], p["gamma"]), W, p["M"], N=N, progress=progress)
    fig, ax = new_figure()
    ax.semilogx(W, vac, "--", label="in vacuo")
    ax.semilogx(W, pot, "-", label="potential")
    ax.set_xlabel(r"$\mathcal{W}$")
    ax.set_ylabel(r"$\max_t|\ddot x_a(1,t)|\,/\,(1/2)$")
    ax.set_title(r"Fig. 7(a): $\alpha=2$, $\gamma=0.2$, $\mathcal{M}=1/8$")
    ax.legend()
    data = {"W_dimensionless": W, "max_acc_ratio_vacuo_dimensionless": vac, "max_acc_ratio_potential_dimensionless": pot}
    return fig, data
