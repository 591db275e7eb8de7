"""Fig. 8: max_t |ẍ_a(1, t)| / (1/2) over W with the acoustic model (α = 2, γ = 0.2, M = 1/8)."""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure, values_and_errors


def fig8(points=200, N=6, W_range=(0.003, 10.0), Omegas=(1.0, 0.4), executor=None, progress=None):
    """Fig. 8: (a) Ω = 1 vs in vacuo; (b) Ω = 0.4 vs potential flow."""
    from ..sweeps import sweep

    p = cases.FIG7
    W = np.geomspace(*W_range, points)
    common = dict(M=p["M"], alpha=p["alpha"], gamma=p["gamma"], N=N, executor=executor, progress=progress)
    vac, vac_err = values_and_errors(sweep("vacuo", "W", W, **common))
    pot, pot_err = values_and_errors(sweep("potential", "W", W, **common))
    swept = {Om: values_and_errors(sweep("acoustic", "W", W, Omega=Om, **common)) for Om in Omegas}
    ac = {Om: v for Om, (v, _) in swept.items()}
    fig, (a, b) = new_figure(1, 2, size=(11, 4))
    a.semilogx(W, ac[Omegas[0]], "-", label=rf"acoustic, $\Omega={Omegas[0]:g}$")
    a.semilogx(W, vac, "--", label="in vacuo")
    b.semilogx(W, ac[Omegas[1]], "-", label=rf"acoustic, $\Omega={Omegas[1]:g}$")
    b.semilogx(W, pot, "--", label="potential")
    for ax, tag in ((a, "(a)"), (b, "(b)")):
        ax.set_xlabel(r"$\mathcal{W}$")
        ax.set_ylabel(r"$\max_t|\ddot x_a(1,t)|\,/\,(1/2)$")
        ax.set_title(f"Fig. 8{tag}")
        ax.legend()
    data = {"W_dimensionless": W, "max_acc_ratio_vacuo_dimensionless": vac, "max_acc_ratio_potential_dimensionless": pot}
    for Om, v in ac.items():
        data[f"max_acc_ratio_acoustic_Omega{Om:g}_dimensionless"] = v
    data["max_acc_ratio_vacuo_error_dimensionless"] = vac_err
    data["max_acc_ratio_potential_error_dimensionless"] = pot_err
    for Om, (_, e) in swept.items():
        data[f"max_acc_ratio_acoustic_Omega{Om:g}_error_dimensionless"] = e
    return fig, data
