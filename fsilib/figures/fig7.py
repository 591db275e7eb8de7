"""Fig. 7: max_t |ẍ_a(1, t)| / (1/2) over W for the sine shock (α = 2, γ = 0.2, M = 1/8)."""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure, values_and_errors


def fig7a(points=200, N=6, W_range=(0.02, 10.0), executor=None, progress=None):
    """Fig. 7(a): in vacuo and with potential flow (exact modal solutions).

    ``executor`` and ``progress`` as for :func:`fsilib.sweeps.sweep` (None: a process pool; "serial":
    this process)."""
    from ..sweeps import sweep

    p = cases.FIG7
    W = np.geomspace(*W_range, points)
    common = dict(M=p["M"], alpha=p["alpha"], gamma=p["gamma"], N=N, executor=executor, progress=progress)
    vac, vac_err = values_and_errors(sweep("vacuo", "W", W, **common))
    pot, pot_err = values_and_errors(sweep("potential", "W", W, **common))
    fig, ax = new_figure()
    ax.semilogx(W, vac, "--", label="in vacuo")
    ax.semilogx(W, pot, "-", label="potential")
    ax.set_xlabel(r"$\mathcal{W}$")
    ax.set_ylabel(r"$\max_t|\ddot x_a(1,t)|\,/\,(1/2)$")
    ax.set_title(r"Fig. 7(a): $\alpha=2$, $\gamma=0.2$, $\mathcal{M}=1/8$")
    ax.legend()
    data = {"W_dimensionless": W, "max_acc_ratio_vacuo_dimensionless": vac, "max_acc_ratio_potential_dimensionless": pot,
            "max_acc_ratio_vacuo_error_dimensionless": vac_err, "max_acc_ratio_potential_error_dimensionless": pot_err}
    return fig, data


def fig7b(points=200, N=6, W_range=(0.003, 10.0), beta=1000.0, executor=None, progress=None, closures=("paper",)):
    """Fig. 7(b): potential flow vs the viscous model with β = 1000 (de Hoog inversion).

    W reaches down to 0.003 so that the first five pseudo-resonance peaks (W_n ≈ 1/λ_n²) show.
    ``closures``: the viscous closures drawn (:class:`fsilib.fluids.Viscous`): the paper's coefficient
    of Eqs. (55)-(56), and/or ``"two-wall"`` (both walls' boundary layers); the paper's column keeps its
    name, another closure's column ends in ``_<closure>_dimensionless``.
    """
    from ..sweeps import sweep

    p = cases.FIG7
    W = np.geomspace(*W_range, points)
    common = dict(M=p["M"], alpha=p["alpha"], gamma=p["gamma"], N=N, executor=executor, progress=progress)
    pot, pot_err = values_and_errors(sweep("potential", "W", W, **common))
    fig, ax = new_figure()
    ax.semilogx(W, pot, "--", label="potential")
    data = {"W_dimensionless": W, "max_acc_ratio_potential_dimensionless": pot}
    errors = {"max_acc_ratio_potential_error_dimensionless": pot_err}
    if "paper" not in closures:
        raise ValueError(f"closures = {closures!r} must include 'paper' (the paper's Fig. 7(b))")
    for closure, style in zip(closures, ("-", ":")):
        vis, vis_err = values_and_errors(sweep("viscous", "W", W, beta=beta, closure=None if closure == "paper" else closure,
                                               **common))
        tag = "" if closure == "paper" else f"_{closure}"
        label = rf"viscous, $\beta={beta:g}$" + ("" if closure == "paper" and len(closures) == 1 else f" ({closure} closure)")
        ax.semilogx(W, vis, style, label=label)
        data[f"max_acc_ratio_viscous_beta{beta:g}{tag}_dimensionless"] = vis
        errors[f"max_acc_ratio_viscous_beta{beta:g}{tag}_error_dimensionless"] = vis_err
    ax.set_xlabel(r"$\mathcal{W}$")
    ax.set_ylabel(r"$\max_t|\ddot x_a(1,t)|\,/\,(1/2)$")
    ax.set_title(r"Fig. 7(b): $\alpha=2$, $\gamma=0.2$, $\mathcal{M}=1/8$")
    ax.legend()
    return fig, {**data, **errors}
