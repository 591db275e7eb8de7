"""Fig. 2: the first response function H_1(t) (Eq. 42), W = 1, M = 1/8, α = 2, γ = 0.2."""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure


def fig2a(t_end=30.0, points=1201, N=6):
    """Fig. 2(a): H_1(t) with potential flow and in vacuo (exact modal solutions)."""
    from ..fluids import InVacuo, Potential
    from ..modal import ModalSolution

    p = cases.FIG2
    t = np.linspace(0.0, t_end, points)
    H_pot = ModalSolution(Potential(p["alpha"], p["gamma"]), N, p["W"], p["M"]).response_function(t)[:, 0]
    H_vac = ModalSolution(InVacuo(), N, p["W"], p["M"]).response_function(t)[:, 0]
    fig, ax = new_figure()
    ax.plot(t, H_pot, "-", label="potential")
    ax.plot(t, H_vac, ":", label="in vacuo")
    ax.set_xlabel("t")
    ax.set_ylabel("$H_1(t)$")
    ax.set_title(r"Fig. 2(a): $\mathcal{W}=1$, $\mathcal{M}=1/8$, $\alpha=2$, $\gamma=0.2$")
    ax.legend()
    data = {"t_dimensionless": t, "H1_potential_dimensionless": H_pot, "H1_vacuo_dimensionless": H_vac}
    return fig, data
