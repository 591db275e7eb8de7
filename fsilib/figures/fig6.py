"""Fig. 6: the response function H_1(t) with the acoustic model (paper §4.4, Eq. 42).

W = 1, M = 1/8, α = 2, γ = 0.2: (a) Ω = 0.05 against the potential model, (b) Ω = 1 against the
in vacuo beam. The references are the exact modal solutions (:mod:`fsilib.modal`); the acoustic
curves are de Hoog inversions of Ĥ_1(s) = {[s²(I + MĈ(s)) + diag ω²]⁻¹(MĈ_i(s) − φ⁰)}_1
(:meth:`fsilib.coupling.ModalSystem.response_functions`), one sample set for the whole grid.

Inversion settings (measured, α = 2, γ = 0.2, t ≤ 30, N = 4): the transform decays like s⁻² and its
time function is continuous (the fronts of Ĉ only make H'' jump), so one band T = 2 t_end serves
every t ≥ t_end/600 (``band_ratio`` = ∞) with ``max_frequency`` = 1.2 ω_N: two settings (scale 2
and 3) agree to 2e-7 overall and 3e-9 for t > 1 at Ω = 1 (13 s); 2e-5 / 4e-8 at Ω = 0.05. t = 0
is not inverted (H_1(0) = 0: the system starts from rest): the initial-value nodes at real
s ~ 1e8 would need ~10⁷ vertical fluid modes (see the notes of fsilib.kernels). N = 3 changes
H_1 by 5e-5 (Ω = 1).
"""
from __future__ import annotations

import numpy as np

from .. import cases
from ._common import new_figure


def acoustic_response_function(fluid, W, M, t, N=4, scale=None):
    """H_n(t) (all n, shape (len(t), N)) for a fluid with memory, one de Hoog band; t = 0 gives 0.

    Returns (values, error_estimate).
    """
    from ..coupling import ModalSystem
    from ..laplace import invert

    t = np.asarray(t, dtype=float)
    system = ModalSystem(fluid, N, W, M)

    def F(s):
        return system.response_functions(s, system.kernels(s))

    pos = t > 0
    values = np.zeros((t.size, N))
    err = np.zeros((t.size, N))
    wmax = 1.2 * max(float(system.omega[-1]), 1.0)
    kw = {} if scale is None else {"scale": scale}
    res = invert(F, t[pos], method="dehoog", max_frequency=wmax, singularities="imaginary-axis-infinite",
                 t_max=float(t.max()), band_ratio=1e12, **kw, **fluid.estimate_settings(wmax, "dehoog"))
    values[pos] = np.real(res.values)
    err[pos] = res.error_estimate
    return values, err


def fig6(t_end=30.0, points=601, N=4, Omegas=(0.05, 1.0)):
    """Fig. 6(a), (b): H_1(t), acoustic model for Ω = Omegas[0] (vs potential) and Omegas[1] (vs in vacuo).

    Parameters
    ----------
    t_end, points : float, int
        Uniform grid 0 ≤ t ≤ t_end (the paper's Figs. 2 and 6 show about 0 ≤ t ≤ 30).
    N : int
        Beam modes.
    Omegas : pair of float
        Compressibility numbers of panels (a) and (b) (paper: 0.05 and 1).

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : dict
        Long format, one row per (panel, t): ``panel``, ``Omega_dimensionless``, ``reference``
        ("potential" / "vacuo"), ``t_dimensionless``, ``H1_acoustic_dimensionless``,
        ``H1_reference_dimensionless``, ``error_estimate_dimensionless``.
    """
    from ..fluids import Acoustic, InVacuo, Potential
    from ..modal import ModalSolution

    p = cases.FIG2
    t = np.linspace(0.0, float(t_end), int(points))
    fig, axes = new_figure(2, 1, size=(7.5, 6.0))
    cols = {k: [] for k in ("panel", "Omega_dimensionless", "reference", "t_dimensionless", "H1_acoustic_dimensionless",
                            "H1_reference_dimensionless", "error_estimate_dimensionless")}
    refs = (("potential", "potential", Potential(p["alpha"], p["gamma"])), ("vacuo", "in vacuo", InVacuo()))
    for k, (ax, Om, (rname, rlabel, rfluid)) in enumerate(zip(axes, Omegas, refs)):
        H, err = acoustic_response_function(Acoustic(p["alpha"], p["gamma"], Om), p["W"], p["M"], t, N=N)
        Href = ModalSolution(rfluid, N, p["W"], p["M"]).response_function(t)[:, 0]
        ax.plot(t, H[:, 0], "k-", lw=1.0, label=rf"acoustic, $\Omega={Om:g}$")
        ax.plot(t, Href, "k:", lw=1.2, label=rlabel)
        ax.set_ylabel("$H_1(t)$")
        ax.set_title(f"({'ab'[k]})")
        ax.legend(loc="upper right", fontsize=8)
        panel = "ab"[k]
        for name, v in (("panel", np.full(t.size, panel)), ("Omega_dimensionless", np.full(t.size, float(Om))),
                        ("reference", np.full(t.size, rname)), ("t_dimensionless", t),
                        ("H1_acoustic_dimensionless", H[:, 0]), ("H1_reference_dimensionless", Href),
                        ("error_estimate_dimensionless", err[:, 0])):
            cols[name].append(v)
    axes[-1].set_xlabel("t")
    fig.suptitle(r"Fig. 6: $H_1(t)$, acoustic model, $\mathcal{W}=1$, $\mathcal{M}=1/8$, $\alpha=2$, $\gamma=0.2$")
    data = {k: np.concatenate(v) for k, v in cols.items()}
    return fig, data
