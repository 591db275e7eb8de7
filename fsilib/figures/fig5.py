"""Fig. 5: the acoustic modal fluid-force kernels (paper §4.4, Eqs. 61–62).

(a) c_i(t) = c_i(1, t) for Ω = 1 and α = 2, 1.5 (the impulsive motion of the whole system);
(b) C_2^2(t), C_1^2(t), C_3^2(t) for Ω = 1, α = 2, γ = 0.2 (the impulsive motion of modes 1–3 felt
by mode 2). Both from :func:`fsilib.kernels.fluid_kernel` (inversion of the transforms with the
singular parts at the wave fronts subtracted analytically). The window 0 ≤ t ≤ 10 is our choice
(the paper does not print its axis range).
"""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure


def fig5(t_max=10.0, points=401, max_frequency=None, alphas=None):
    """Fig. 5(a), (b) on 0 ≤ t ≤ t_max.

    Parameters
    ----------
    t_max : float
        End of the time window (dimensionless time, t ω_i).
    points : int
        Points of the uniform time grid.
    max_frequency : float, optional
        Passed to :func:`fsilib.kernels.fluid_kernel` (directly summed frequencies; default there).
    alphas : tuple of float, optional
        Confinements of panel (a) (default ``cases.FIG5A_ALPHAS`` = (2, 1.5)).

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : dict
        Long format, one row per (panel, kernel, parameter, t): ``panel`` ("a"/"b"), ``kernel``
        ("c_i", "C_2^2", "C_1^2", "C_3^2"), ``alpha_dimensionless``, ``t_dimensionless``,
        ``value_dimensionless``, ``error_estimate_dimensionless``.
    """
    from ..fluids import Acoustic
    from ..kernels import fluid_kernel

    p = cases.FIG4
    alphas = cases.FIG5A_ALPHAS if alphas is None else tuple(alphas)
    t = np.linspace(0.0, float(t_max), int(points))
    cols = {k: [] for k in ("panel", "kernel", "alpha_dimensionless", "t_dimensionless", "value_dimensionless",
                            "error_estimate_dimensionless")}

    def add(panel, kernel, alpha, k):
        cols["panel"].append(np.full(t.size, panel))
        cols["kernel"].append(np.full(t.size, kernel))
        cols["alpha_dimensionless"].append(np.full(t.size, float(alpha)))
        cols["t_dimensionless"].append(t)
        cols["value_dimensionless"].append(np.asarray(k.regular, dtype=float))
        cols["error_estimate_dimensionless"].append(np.asarray(k.error_estimate, dtype=float))

    fig, (ax_a, ax_b) = new_figure(1, 2, size=(11.0, 4.0))
    for alpha, ls in zip(alphas, ("-", "--", ":", "-.")):
        k = fluid_kernel(Acoustic(alpha, p["gamma"], p["Omega"]), "c_i", t, max_frequency=max_frequency)
        ax_a.plot(t, k.regular, "k" + ls, lw=1.0, label=rf"$\alpha={alpha:g}$")
        add("a", "c_i", alpha, k)
    ax_a.set_xlabel("t")
    ax_a.set_ylabel(r"$c_i(t)$")
    ax_a.set_title(rf"(a) $c_i(t)$, $\Omega={p['Omega']:g}$")
    ax_a.legend()
    fl = Acoustic(p["alpha"], p["gamma"], p["Omega"])
    for m, ls in ((2, "-"), (1, "--"), (3, ":")):
        # N = 3 for all three: one sample set of the 3×3 matrix Ĉ(s) serves the three curves
        k = fluid_kernel(fl, "C", t, m=m, n=2, N=3, max_frequency=max_frequency)
        ax_b.plot(t, k.regular, "k" + ls, lw=1.0, label=rf"$C_{m}^2(t)$")
        add("b", f"C_{m}^2", p["alpha"], k)
    ax_b.set_xlabel("t")
    ax_b.set_ylabel(r"$C_m^2(t)$")
    ax_b.set_title(rf"(b) $\Omega={p['Omega']:g}$, $\alpha={p['alpha']:g}$, $\gamma={p['gamma']:g}$")
    ax_b.legend()
    fig.suptitle("Fig. 5: time-dependent coefficients of the modal fluid forces (acoustic model)")
    data = {k: np.concatenate(v) for k, v in cols.items()}
    return fig, data
