r"""The acoustic modal kernels Ĉ_m^n(s) of Eq. (62) in double precision: the q-sum to just past the cut-off.

For s = a + iω the vertical modes q < c(s) = |Ωs|/(πγ) propagate (κ_q nearly imaginary, |e^{−2κ_q(α−1)}| ≈ 1:
the annulus resonances); they are summed term by term (:func:`direct`). From Q₀(s) ≥ ρ·c(s) on, κ_q^{−j}
has the convergent binomial series (γk)^{−j} Σ_i binom(−j/2, i) (w/k²)^i, w = (Ωs/γ)², k = qπ, of ratio
|w|/k² ≤ 1/ρ², and the tail Σ_{q≥Q₀} φ_m^q φ_n^q ĉ_q(1, s) is a finite combination of Hurwitz zeta values
(:func:`tail`; derivation in :mod:`fsilib.fluids._qseries`). Q₀(s) is also at least √(c² + P₀²), P₀ the
potential flow's tail start: then Re κ_q ≥ πγP₀ for q ≥ Q₀, so the reflections e^{−2κ_q(α−1)} and the
truncation of the Hankel series g_j are as small as in the potential tail (:meth:`Potential.tail_start`).

Q₀(s) is rounded up to m·2^e with 32 ≤ m < 64 (≤ 3 % more direct terms), so that the samples share a few
tail starts; the Hurwitz tables are those of :func:`fsilib.fluids._qseries.scaled_hurwitz_tables`, one
table for every Q₀. Samples with Q₀ > ``DIRECT_CAP`` are summed to ``DIRECT_CAP`` with a bound of the
omitted tail (:func:`kernels`).
"""
from __future__ import annotations

import math

import numba
import numpy as np

from .. import beam
from .._generated import acoustic as _g
from .._generated import potential as _gp
from . import _acoustic_hankel as _hankel
from . import _acoustic_poles as _poles
from . import _acoustic_taylor as _taylor
from ._qseries import (SCALED_TOP, binomial_coefficients_np, g_coefficients, round_up, scaled_hurwitz_tables,
                       tail_leading)
from .base import FluidKernels

__all__ = ["RHO", "DIRECT_CAP", "cq1", "cq1_parts", "direct", "kernels", "tail_start"]

#: the tail starts at ρ times the cut-off mode c(s): the binomial series then converges with ratio ≤ 1/ρ²
RHO = 1.25
#: largest number of directly summed vertical modes; beyond it (|Ωs| ≳ 500 for γ = 0.2) the closed-form
#: tail is replaced by a bound (:func:`kernels`)
DIRECT_CAP = 1024
_CHUNK = 256
#: target of the tail's truncations, relative to its leading term
_EPS = 1e-16


def _round_up(Q0):
    """Q₀ rounded up to m·2^e with 32 ≤ m < 64 (integer arrays)."""
    return round_up(Q0, 6)


def tail_start(fluid, s, N):
    """(Q₀(s) per sample, the cut-off c(s) = |Ωs|/(πγ), P₀ the potential flow's tail start) (module docstring)."""
    P0 = fluid.potential_part().tail_start(N)
    c = np.abs(float(fluid.Omega) * np.asarray(s, dtype=complex)) / (math.pi * float(fluid.gamma))
    Q0 = np.maximum(np.ceil(RHO * c) + 1, np.ceil(np.sqrt(c**2 + P0**2))).astype(np.int64)
    return _round_up(np.maximum(Q0, P0)), c, P0


def cq1(fluid, s, q, limit=None):
    """ĉ_q(1, s) on the grid s × q (double): :func:`cq1_parts` as one complex array."""
    re, im = cq1_parts(fluid, s, q, limit)
    return re + 1j * im


def cq1_parts(fluid, s, q, limit=None):
    """ĉ_q(1, s) on the grid s × q (double), as (real parts, imaginary parts): the Hankel form where
    |κ_q| ≥ 22.6 (:mod:`fsilib.fluids._acoustic_hankel`, ~30x cheaper per term), below it the Taylor series in
    (Ωs)² where |Ωs|² ≤ k_q²/4 (:mod:`fsilib.fluids._acoustic_taylor`: small Ω), the poles and
    Taylor series of G(κ_q²) elsewhere in |κ_q| < 22.6 (:mod:`fsilib.fluids._acoustic_poles`,
    ~20x cheaper per term at α = 2), and the generated kernel for what remains (α with too many
    poles). ``limit`` (one integer per s): the terms q ≥ limit are 0."""
    a, g, Om = float(fluid.alpha), float(fluid.gamma), float(fluid.Omega)
    re, im, done = _hankel.cq1_grid_parts(s, q, a, g, Om, limit)
    if done.all():
        return re, im
    # the few terms below the Hankel radius: small |Ωs| and q
    small = ~done
    S, Qb = np.broadcast_arrays(s[:, None], q[None, :])
    S, Qb = S[small], Qb[small]
    w = (Om * S) ** 2
    z = w + math.pi**2 * g**2 * Qb**2
    part = np.empty(S.shape, dtype=complex)
    series = _taylor.applies(w, Qb, a, g)
    part[series] = _taylor.cq1(w[series], Qb[series], a, g)
    rest = ~series
    disc = np.zeros(S.shape, dtype=bool)
    disc[rest] = _poles.applies(z[rest], a)
    if disc.any():
        part[disc] = _poles.cq1(z[disc], Qb[disc], a)
    rest &= ~disc
    part[rest] = _g.cq1_np(S[rest], Qb[rest], a, g, Om)
    re[small], im[small] = part.real, part.imag
    return re, im


def direct(fluid, s, N, Q):
    """Σ_{q<Q} φ_m^q φ_n^q ĉ_q(1, s) for all s (double), in q-chunks; pole check on the axis.

    Q: one integer for every s, or an integer array with the number of terms of each sample.
    """
    limit = np.broadcast_to(np.asarray(Q, dtype=np.int64), s.shape)
    Qmax = int(limit.max()) if s.size else 0
    P = beam.projections(N, max(Qmax, 1) - 1)
    C = np.zeros((s.size, N, N), dtype=complex)
    a, g = float(fluid.alpha), float(fluid.gamma)
    zero = s == 0
    ss = np.where(zero, 1.0, s)
    for q0 in range(0, Qmax, _CHUNK):
        rows = np.nonzero(limit > q0)[0]
        q = np.arange(q0, min(Qmax, q0 + _CHUNK))
        sr = s[rows]
        fluid._check_poles(sr, q, None)
        re, im = cq1_parts(fluid, ss[rows], q, limit[rows])
        z = zero[rows]
        if np.any(z):   # s = 0: the potential limit c_q(1), real
            cz = np.where(q == 0, _gp.c0_np(1.0, a), _gp.cq1_np(np.maximum(q, 1), a, g))[None, :]
            re[z, :] = np.where(q[None, :] < limit[rows][z][:, None], cz, 0.0)
            im[z, :] = 0.0
        Pq = P[:, q]
        # Σ_q c_sq φ_m^q φ_n^q as two real matrix products (BLAS) with the table φ_m^q φ_n^q
        PP = (Pq[:, None, :] * Pq[None, :, :]).reshape(N * N, q.size).T
        C[rows] += (re @ PP + 1j * (im @ PP)).reshape(rows.size, N, N)
    return C


def _orders(fluid, N, Q0, c):
    """(J beam terms, Jg Hankel terms, I binomial terms) for the tails from Q₀ (array) at cut-offs c."""
    lam_N = float(beam.eigenvalue(N))
    gam = float(fluid.gamma)
    k0 = math.pi * float(np.min(Q0))
    J = max(2, int(math.ceil(math.log(_EPS / 100) / (4 * math.log(lam_N / k0)))) + 1)
    # |κ_q| ≥ Re κ_q ≥ πγ √(Q₀² − c²) for q ≥ Q₀ (Re κ² = (γk)² + Re (Ωs)² ≥ (γk)² − |Ωs|²)
    kap0 = math.pi * gam * float(np.min(np.sqrt(Q0.astype(float) ** 2 - c**2)))
    g = g_coefficients(26)
    Jg = len(g)
    for j, gj in enumerate(g):
        if abs(float(gj)) / kap0 ** (j + 1) < _EPS / 1000:
            Jg = j + 1
            break
    x = float(np.max((c / Q0) ** 2))           # |w|/k² at q = Q₀, the binomial ratio
    if x == 0:
        return J, Jg, 1
    # first omitted term of each j's binomial series, relative to the leading term 2/κ, with the geometric
    # bound of the rest (the ratio of successive terms tends to x from above)
    B = binomial_coefficients_np(Jg, 400)
    weight = np.abs(B[:, 0]) / 2 * (gam * k0) ** (1.0 - np.arange(1, Jg + 1))
    i = np.arange(401)
    ratio = x * (1 + (np.arange(1, Jg + 1)[:, None] / 2) / (i[None, :] + 1))
    bound = weight[:, None] * np.abs(B / B[:, :1]) * x ** i[None, :] / np.maximum(1 - ratio, 1e-3)
    ok = np.nonzero(np.all(bound < _EPS / 100, axis=0))[0]
    I = int(ok[0]) if ok.size else 400
    return J, Jg, max(I, 1)


@numba.njit(cache=True)
def _group_matrices(rows, y, B, Zt, Yt, H):
    """M[g, i, h] = Σ_j B[j−1, i] y_g^j Z̃_{h+j+2i}(Q_g) and M[g, i, H + h] the same with Ỹ times (−1)^{Q_g},
    for the tail starts Q_g = rows[g] (y_g = 1/(γ k₀)): [Z_h, W_h] = k₀^{−h} Σ_i x^i M[g, i, :] (:func:`tail`)."""
    G = rows.size
    Jg, I1 = B.shape
    M = np.zeros((G, I1, 2 * H))
    for g in range(G):
        zr = Zt[rows[g]]
        yr = Yt[rows[g]]
        sign = 1.0 if rows[g] % 2 == 0 else -1.0
        yj = 1.0
        for j in range(1, Jg + 1):
            yj *= y[g]
            for i in range(I1):
                b = B[j - 1, i] * yj
                o = j + 2 * i
                for h in range(H):
                    M[g, i, h] += b * zr[h + o]
                    M[g, i, H + h] += sign * b * yr[h + o]
    return M


def tail(fluid, s, N, Q0, c):
    """Σ_{q≥Q₀} φ_m^q φ_n^q ĉ_q(1, s) for samples s with tail starts Q₀ (integer array, ≤ SCALED_TOP)
    and cut-offs c, in closed form (module docstring). Returns (len(s), N, N) complex.

    As in :func:`fsilib.fluids._qseries.closed_form_tail`, the tail is a Z₄ aᵀ + b Z₈ bᵀ + a W₆ bᵀ + b W₆ aᵀ
    with the coefficients a, b of E_m, O_m (:meth:`fsilib.beam.ProjectionParts.coefficients`) and the Hankel
    matrices of Z_h = Σ_p G_p ζ̃_{h+p}, W_h = Σ_p G_p η̃_{h+p}. With k₀ = Q₀π, x = w/k₀² and the scaled tables
    Z̃, Ỹ of :func:`fsilib.fluids._qseries.scaled_hurwitz_tables`,
    Z_h = k₀^{−h} Σ_{j,i} 2 g_j binom(−j/2, i) (γk₀)^{−j} x^i Z̃_{h+j+2i}(Q₀), and W_h the same with
    (−1)^{Q₀} Ỹ: every factor is of order one, whatever the orders.
    """
    J, Jg, I = _orders(fluid, N, Q0, c)
    H = 8 * J + 8
    need = H + Jg + 2 * I + 1
    # one table per process for all orders up to 256, 512, ... (the rows are sliced)
    Zt, Yt = scaled_hurwitz_tables(256 * 2 ** max(0, math.ceil(math.log2(need / 256))), SCALED_TOP)
    B = binomial_coefficients_np(Jg, I)
    gam = float(fluid.gamma)
    groups, member = np.unique(Q0, return_inverse=True)
    M = _group_matrices(groups.astype(np.int64), 1.0 / (gam * math.pi * groups), B, Zt, Yt, H)
    k0 = math.pi * Q0.astype(float)
    x = (float(fluid.Omega) * s / gam) ** 2 / k0**2
    X = np.cumprod(np.concatenate([np.ones((s.size, 1), dtype=complex),
                                   np.broadcast_to(x[:, None], (s.size, I))], axis=1), axis=1)
    ZW = np.empty((s.size, 2 * H), dtype=complex)
    order = np.argsort(member, kind="stable")
    bounds = np.searchsorted(member[order], np.arange(groups.size + 1))
    for g in range(groups.size):
        idx = order[bounds[g]:bounds[g + 1]]
        ZW[idx] = X[idx].real @ M[g] + 1j * (X[idx].imag @ M[g])
    # back to k^{−h} sums (the entries of high h only meet beam coefficients ≤ (λ_N/k₀)^h ≤ 2^{−h})
    ZW *= np.exp(-np.tile(np.arange(H), 2)[None, :] * np.log(k0)[:, None])
    # the bilinear form as one product: T_mn = Σ_h Z_h K_h,mn + W_h K'_h,mn with
    # K_h = Σ_{4j+4l+4=h} a_m a_n + Σ_{4j+4l+8=h} b_m b_n, K'_h = Σ_{4j+4l+6=h} (a_m b_n + b_m a_n)
    aco, bco = beam.projection_parts(N).coefficients(J)
    K = np.zeros((2 * H, N, N))
    for j in range(J):
        for l in range(J):
            h = 4 * (j + l)
            K[h + 4] += np.outer(aco[:, j], aco[:, l])
            K[h + 8] += np.outer(bco[:, j], bco[:, l])
            K[H + h + 6] += np.outer(aco[:, j], bco[:, l]) + np.outer(bco[:, j], aco[:, l])
    K = K.reshape(2 * H, N * N)
    return (ZW.real @ K + 1j * (ZW.imag @ K)).reshape(s.size, N, N)


def kernels(fluid, s, N, Q):
    """FluidKernels of :meth:`Acoustic.kernels` in double precision (Q None: direct sum and tail)."""
    a, Om = float(fluid.alpha), float(fluid.Omega)
    ci1 = np.empty(s.size, dtype=complex)
    nz = s != 0
    ci1[~nz] = 1.0
    fluid._check_poles(s, np.array([0]), None)
    ci1[nz] = _g.ci1_np(s[nz], a, Om)
    C_i = beam.phi0(N)[None, :] * ci1[:, None]
    if Q is not None:
        C = direct(fluid, s, N, Q)
        return FluidKernels(C_i=C_i, C=(C + np.swapaxes(C, 1, 2)) / 2, Q=Q, tail_estimate=tail_leading(N, Q, fluid.gamma),
                            settings={**fluid.parameters(), "tail": False})
    Q0, c, _ = tail_start(fluid, s, N)
    big = Q0 > DIRECT_CAP
    limit = np.where(big, DIRECT_CAP, Q0)
    C = direct(fluid, s, N, limit)
    est = 0.0
    # Large |s|: the plain sum over q < DIRECT_CAP with the leading-order bound of the omitted tail,
    # |φ_m^q φ_n^q ĉ_q| ≲ 4λ²τ²/(π⁴q⁴)·2/|κ_q|, bounded by the potential-flow tail times |Ωs|/(Q πγ) + 1
    if np.any(big):
        lead = tail_leading(N, DIRECT_CAP, fluid.gamma)
        ratio = float(np.max(c[big])) / DIRECT_CAP + 1
        est = max(lead * ratio, math.sqrt(DIRECT_CAP) * 1.1e-16 * float(np.max(np.abs(C[big]))))
    rest = np.nonzero(~big)[0]
    if rest.size:
        C[rest] += tail(fluid, s[rest], N, Q0[rest], c[rest])
        # rounding of the direct sum (random walk over Q₀ terms) dominates the tail truncation
        size = np.max(np.abs(C[rest]), axis=(1, 2))
        est = max(est, 1.1e-16 * float(np.max(np.sqrt(Q0[rest]) * size)))
    C = (C + np.swapaxes(C, 1, 2)) / 2
    Qmax = int(np.max(limit)) if s.size else 0
    return FluidKernels(C_i=C_i, C=C, Q=Qmax, tail_estimate=est,
                        settings={**fluid.parameters(), "tail": True, "direct_cap_used": bool(np.any(big))})
