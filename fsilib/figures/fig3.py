"""Fig. 3: the viscous velocity kernel Q_3(r, θ = π/2, z, t) (Eq. 51), α = 2, γ = 0.2, β = 500.

(a) the third bending mode φ_3(z) (Eq. 6); (b), (c) the kernel in the (r, z) plane over half the
radial clearance, 1 ≤ r ≤ 1 + (α − 1)/2, at two times, with the curve where the viscous
(composite, Eq. 51) and the potential (outer, Eq. 48) azimuthal velocities differ by 1 %.
The paper does not state the two times; the defaults t = 0.5 and t = 2 are a quarter and about
one period 2π/Ω_1 ≈ 1.9 of the first coupled mode of Fig. 2 (W = 1), when the shear wave has
crossed about a tenth and a fifth of the clearance (its front moves like √(t/β)).
"""
from __future__ import annotations

import numpy as np

from .. import beam, cases
from ._common import new_figure


def fig3(times=(0.5, 2.0), nr=60, nz=121, Q=100, m=3, level=0.01):
    """Fig. 3: φ_m(z) and Q_m(r, π/2, z, t) at ``times`` with the 1 % viscous/potential contour.

    Parameters
    ----------
    times : pair of float
        Times t > 0 of panels (b) and (c) (not given in the paper; see the module docstring).
    nr, nz : int
        Grid points in 1 ≤ r ≤ 1 + (α − 1)/2 and in 0 ≤ z ≤ 1.
    Q : int
        Vertical fluid modes q = 0..Q−1 of the potential series (passed to
        :meth:`fsilib.fluids.viscous.Viscous.velocity_kernel_parts`).
    m : int
        Beam mode (the paper shows m = 3).
    level : float
        Relative difference |Q_m − Q_m^pot| / |Q_m^pot| drawn as the dotted contour (paper: 1 %).

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : dict
        Long format, one row per (t, r, z): ``t_dimensionless``, ``r_dimensionless``,
        ``z_dimensionless``, ``Q_viscous_dimensionless`` (Eq. 51), ``Q_potential_dimensionless``
        (outer term, Eq. 48), ``relative_difference_dimensionless`` and ``phi_m_dimensionless`` (φ_m(z), panel a).
    """
    from ..fluids import Viscous

    p = cases.FIG3
    fl = Viscous(p["alpha"], p["gamma"], p["beta"])
    r = np.linspace(1.0, 1.0 + (p["alpha"] - 1.0) / 2, nr)
    z = np.linspace(0.0, 1.0, nz)
    R, Z = np.meshgrid(r, z, indexing="ij")
    phi = beam.mode_shape(m, z)
    fig, axes = new_figure(1, 1 + len(times), size=(3.2 + 3.4 * len(times), 4.2))
    ax0 = axes[0]
    ax0.plot(phi, z, "k-")
    ax0.axvline(0.0, color="0.6", lw=0.8)
    ax0.set_xlabel(rf"$\varphi_{m}(z)$")
    ax0.set_ylabel("z")
    ax0.set_title(f"(a) mode {m}")
    cols = {k: [] for k in ("t_dimensionless", "r_dimensionless", "z_dimensionless", "Q_viscous_dimensionless",
                            "Q_potential_dimensionless", "relative_difference_dimensionless", "phi_m_dimensionless")}
    fields = [fl.velocity_kernel_parts(m, R, Z, float(t), Q=Q) for t in times]
    vmax = max(float(np.max(np.abs(f["composite"]))) for f in fields)
    levels = np.linspace(-vmax, vmax, 31)
    for k, (t, parts) in enumerate(zip(times, fields)):
        visc, pot = parts["composite"], parts["outer"]
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.abs(visc - pot) / np.abs(pot)
        ax = axes[k + 1]
        cs = ax.contourf(R, Z, visc, levels=levels, cmap="RdBu_r")
        ax.contour(R, Z, np.where(np.isfinite(rel), rel, 1e3), levels=[level], colors="k",
                   linestyles=":", linewidths=1.0)
        ax.annotate("", xy=(r[0] + 0.6 * (r[-1] - r[0]), 0.5), xytext=(r[0] + 0.3 * (r[-1] - r[0]), 0.5),
                    arrowprops={"arrowstyle": "->"})
        ax.set_xlabel("r")
        ax.set_title(f"({chr(ord('b') + k)}) $Q_{m}$, t = {t:g}")
        for name, v in (("t_dimensionless", np.full(R.size, float(t))), ("r_dimensionless", R.ravel()),
                        ("z_dimensionless", Z.ravel()), ("Q_viscous_dimensionless", visc.ravel()),
                        ("Q_potential_dimensionless", pot.ravel()), ("relative_difference_dimensionless", rel.ravel()),
                        ("phi_m_dimensionless", np.broadcast_to(phi, R.shape).ravel())):
            cols[name].append(v)
    fig.colorbar(cs, ax=list(axes[1:]), label=rf"$Q_{m}(r, \pi/2, z, t)$")
    fig.suptitle(rf"Fig. 3: $\alpha={p['alpha']:g}$, $\gamma={p['gamma']:g}$, $\beta={p['beta']:g}$, "
                 rf"dotted: {100 * level:g} % from potential flow")
    data = {k: np.concatenate(v) for k, v in cols.items()}
    return fig, data


def shear_front(data, t, level=0.01, z_range=(0.0, 1.0)):
    """Median over z of the largest r where |Q_visc − Q_pot|/|Q_pot| > level, at time t.

    A summary of the 1 % contour of :func:`fig3` (its radial position), used to show that the
    shear wave moves away from the wall. ``data`` is the dict returned by :func:`fig3`.
    """
    sel = np.isclose(data["t_dimensionless"], t) & (data["z_dimensionless"] >= z_range[0]) \
        & (data["z_dimensionless"] <= z_range[1])
    r, z, rel = data["r_dimensionless"][sel], data["z_dimensionless"][sel], data["relative_difference_dimensionless"][sel]
    fronts = []
    for zv in np.unique(z):
        col = z == zv
        above = col & (rel > level)
        if np.any(above):
            fronts.append(r[above].max())
    return float(np.median(fronts)) if fronts else float("nan")
