"""Fig. 4: the acoustic pressure kernel K_2(r, θ = 0, z, t) (paper §4.4, Eq. 60), α = 2, γ = 0.2, Ω = 1.

(a) the second bending mode φ_2(z) (Eq. 6); (b), (c) K_2(r, 0, z, t) = Σ_q φ_2^q c_q(r, t) cos(qπz)
in the (r, z) plane at two times. With α − 1 = 1 and Ω = 1 the front leaves the beam at t = 0,
reaches the outer cylinder at t = 1, is back on the beam at t = 2, and so on (reflections at every
t = k). The paper does not print its times; the defaults t = 0.5 and t = 1.5 put the front in the
middle of the gap, first going out (b), then coming back after its reflection at t = 1 (c).

Numerics: the transform K̂_2(r, z, s) = Σ_{q<Q} φ_2^q ĉ_q(r, s) cos(qπz) is inverted by de Hoog's
method for the whole (r, z) grid at once, after subtracting the jumps at the fronts analytically:
at every front t_f(r) = Ω(r − 1) + 2kΩ(α − 1) (outgoing) and Ω(2α − r − 1) + 2kΩ(α − 1) (incoming)
the kernel jumps by φ_2^{(Q)}(z)/(Ω√r) (leading term of the reflection expansion of
derivations.acoustic at radius r: K̃₁(κr)/(κK̃₀ + K̃₁) ~ Ĩ₁(κr)x₆/X ~ 1/(κ√r), cylindrical spreading;
φ_2^{(Q)} the truncated cosine series, so that the subtraction matches the truncated field).
"""
from __future__ import annotations

import math

import numpy as np

from .. import beam, cases
from ._common import new_figure


def pressure_kernel_time(fluid, m, r, z, t, Q=40, max_frequency=60.0):
    """K_m(r, 0, z, t) of Eq. (60) on the grid r × z at the times t > 0 (double precision).

    Returns (values, error_estimate), arrays (len(t), len(r), len(z)); fronts subtracted as in the
    module docstring (``Q`` vertical modes, ``max_frequency`` summed directly).
    """
    from ..laplace import invert

    r = np.asarray(r, dtype=float)
    z = np.asarray(z, dtype=float)
    t = np.asarray(t, dtype=float)
    a, Om = float(fluid.alpha), float(fluid.Omega)
    proj = beam.projections(m, Q - 1)[m - 1]
    delta = np.where(np.arange(Q) == 0, 1.0, 2.0)
    cosq = np.cos(np.pi * np.arange(Q)[:, None] * z[None, :])              # (Q, nz)
    phiQ = (delta * proj) @ cosq                                           # truncated φ_m(z)
    t_max = float(t.max())
    K = int(math.ceil(4 * t_max / (2 * (a - 1) * Om))) + 1
    fronts = [Om * ((r - 1) + 2 * k * (a - 1)) for k in range(K)] + [Om * ((2 * a - r - 1) + 2 * k * (a - 1)) for k in range(K)]
    amp = phiQ[None, :] / (Om * np.sqrt(r))[:, None]                         # (nr, nz)

    def F(s):
        out = np.zeros((s.size, r.size, z.size), dtype=complex)
        for q in range(Q):
            c = fluid.c_q(r[:, None], s[None, :], q)                          # (nr, ns)
            out += proj[q] * c.T[:, :, None] * cosq[q][None, None, :]
        for tf in fronts:                                                   # e^{−t_f s}/(s + 1) per radius
            out -= (np.exp(-np.outer(s, tf)) / (s + 1)[:, None])[:, :, None] * amp[None]
        return out

    res = invert(F, t, method="dehoog", max_frequency=max_frequency, singularities="imaginary-axis-infinite",
                 t_max=t_max, **fluid.estimate_settings(max_frequency, "dehoog"))
    vals = np.real(res.values)
    for tf in fronts:
        on = t[:, None] >= tf[None, :]                                      # (nt, nr)
        vals = vals + (on * np.exp(-(t[:, None] - tf[None, :])))[:, :, None] * amp[None]
    return vals, res.error_estimate


def fig4(times=(0.5, 1.5), nr=41, nz=61, Q=40, m=2, max_frequency=60.0):
    """Fig. 4: φ_m(z) and K_m(r, 0, z, t) at ``times`` (default t = 0.5, 1.5; see the module docstring).

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : dict
        Long format, one row per (t, r, z): ``t_dimensionless``, ``r_dimensionless``, ``z_dimensionless``,
        ``K_dimensionless`` (K_m(r, 0, z, t), Eq. 60), ``error_estimate_dimensionless`` and
        ``phi_m_dimensionless`` (φ_m(z), panel a).
    """
    from ..fluids import Acoustic

    p = cases.FIG4
    fl = Acoustic(p["alpha"], p["gamma"], p["Omega"])
    r = np.linspace(1.0, p["alpha"], nr)
    z = np.linspace(0.0, 1.0, nz)
    times = tuple(float(v) for v in times)
    vals, err = pressure_kernel_time(fl, m, r, z, np.array(times), Q=Q, max_frequency=max_frequency)
    phi = beam.mode_shape(m, z)
    fig, axes = new_figure(1, 1 + len(times), size=(3.0 + 3.4 * len(times), 4.2))
    axes[0].plot(phi, z, "k-")
    axes[0].axvline(0.0, color="0.6", lw=0.8)
    axes[0].set_xlabel(rf"$\varphi_{m}(z)$")
    axes[0].set_ylabel("z")
    axes[0].set_title(f"(a) mode {m}")
    R, Z = np.meshgrid(r, z, indexing="ij")
    vmax = float(np.max(np.abs(vals)))
    levels = np.linspace(-vmax, vmax, 31)
    cols = {k: [] for k in ("t_dimensionless", "r_dimensionless", "z_dimensionless", "K_dimensionless",
                            "error_estimate_dimensionless", "phi_m_dimensionless")}
    step = 2 * (p["alpha"] - 1) * p["Omega"]
    for k, tv in enumerate(times):
        ax = axes[k + 1]
        cs = ax.contourf(R, Z, vals[k], levels=levels, cmap="RdBu_r")
        # the front: outgoing in the first half of each round trip, incoming in the second
        phase = (tv % step) / p["Omega"]
        outgoing = phase < p["alpha"] - 1
        rf = 1 + phase if outgoing else 2 * p["alpha"] - 1 - phase
        ax.axvline(rf, color="k", lw=0.6, ls="--")
        dx = 0.25 * (p["alpha"] - 1) * (1 if outgoing else -1)
        ax.annotate("", xy=(rf + dx, 0.5), xytext=(rf, 0.5), arrowprops={"arrowstyle": "->"})
        ax.set_xlabel("r")
        ax.set_title(f"({chr(ord('b') + k)}) $K_{m}$, t = {tv:g}")
        for name, v in (("t_dimensionless", np.full(R.size, tv)), ("r_dimensionless", R.ravel()),
                        ("z_dimensionless", Z.ravel()), ("K_dimensionless", vals[k].ravel()),
                        ("error_estimate_dimensionless", np.asarray(err[k]).ravel()),
                        ("phi_m_dimensionless", np.broadcast_to(phi, R.shape).ravel())):
            cols[name].append(v)
    fig.colorbar(cs, ax=list(axes[1:]), label=rf"$K_{m}(r, 0, z, t)$")
    fig.suptitle(rf"Fig. 4: $\alpha={p['alpha']:g}$, $\gamma={p['gamma']:g}$, $\Omega={p['Omega']:g}$; "
                 "dashed: wave front, arrow: direction of propagation")
    data = {k: np.concatenate(v) for k, v in cols.items()}
    return fig, data
