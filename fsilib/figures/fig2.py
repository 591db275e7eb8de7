"""Fig. 2: the first response function H_1(t) (Eq. 42), W = 1, M = 1/8, α = 2, γ = 0.2.

(a) potential flow against in vacuo (exact modal solutions, :mod:`fsilib.modal`);
(b) potential flow against the viscous boundary-layer model (Eqs. 54–56) for β = 1000 and 250,
obtained by de Hoog inversion of Ĥ_1(s) (:class:`fsilib.inverted.InvertedSolution`).
"""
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


def fig2b(t_end=30.0, points=1201, N=6, betas=(1000.0, 250.0), Q=None):
    """Fig. 2(b): H_1(t) with potential flow (dotted) and with the viscous model for several β.

    The potential curve is the exact modal solution (Eq. 42 with the added mass of Eq. 46); each
    viscous curve is the de Hoog inversion of Ĥ_1(s) = [s²(I + MĈ(s)) + diag ω²]⁻¹(MĈ_i − φ⁰)
    with Ĉ(s) = A + (2/√(βs))(I + A) (Eqs. 54–56), one sample set for the whole grid.

    Parameters
    ----------
    t_end : float
        End of the time axis (the paper shows 0 ≤ t ≤ 30).
    points : int
        Number of uniformly spaced times in [0, t_end].
    N : int
        Number of beam modes.
    betas : sequence of float
        Stokes numbers β (Eq. 16); the paper shows 1000 and 250.
    Q : int or None
        Vertical fluid modes (None: added mass summed to double precision with its closed-form tail).

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : dict
        ``t_dimensionless``, ``H1_potential_dimensionless`` and, per β,
        ``H1_viscous_beta<β>_dimensionless`` with its inversion error estimate
        ``H1_viscous_beta<β>_error_estimate_dimensionless``.
    """
    from ..fluids import Potential, Viscous
    from ..modal import ModalSolution
    from ..inverted import InvertedSolution

    p = cases.FIG2
    t = np.linspace(0.0, t_end, points)
    H_pot = ModalSolution(Potential(p["alpha"], p["gamma"]), N, p["W"], p["M"], Q=Q).response_function(t)[:, 0]
    data = {"t_dimensionless": t, "H1_potential_dimensionless": H_pot}
    fig, ax = new_figure()
    ax.plot(t, H_pot, ":", color="k", label="potential")
    for k, beta in enumerate(betas):
        sol = InvertedSolution(Viscous(p["alpha"], p["gamma"], beta), N, p["W"], p["M"], t_end, Q=Q)
        res = sol.response_functions(t)
        key = f"H1_viscous_beta{beta:g}"
        data[key + "_dimensionless"] = res.values[:, 0]
        data[key + "_error_estimate_dimensionless"] = res.error_estimate[:, 0]
        ax.plot(t, res.values[:, 0], "-", color=f"C{k}", label=rf"viscous, $\beta={beta:g}$")
    ax.set_xlabel("t")
    ax.set_ylabel("$H_1(t)$")
    ax.set_title(r"Fig. 2(b): $\mathcal{W}=1$, $\mathcal{M}=1/8$, $\alpha=2$, $\gamma=0.2$")
    ax.legend()
    return fig, data
