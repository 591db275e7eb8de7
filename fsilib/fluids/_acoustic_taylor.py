r"""ĉ_q(1, s) of Eq. (58) in double precision by Taylor series in (Ωs)², for small |Ωs| and |κ_q| < 22.6.

The generated kernel depends on s and q only through κ_q² = (Ωs)² + k_q², k_q = qπγ:
ĉ_q(1, s) = Δ_q G(κ_q²), with one function G of κ² for each confinement ratio α
(:func:`fsilib._generated.acoustic.cq1_np` at q = 0, Ω = 1, s = κ). G is meromorphic in κ²: its
poles are the eigenvalues κ² of the annulus problem Lψ = ψ'' + ψ'/r − ψ/r² = κ²ψ,
ψ'(1) = ψ'(α) = 0 (ĉ_q is the value at r = 1 of the resolvent with the flux −Δ_q at r = 1). L is
self-adjoint and negative definite in the weight r (κ = 0 has no solution: ψ = Ar + B/r gives
A = B = 0), so the poles lie on the negative real κ²-axis, at −μ_j² (μ₁ ≈ 0.677 for α = 2). About
each z_q = k_q², q ≥ 1, the series G(z_q + w) = Σ_n D_{q,n} wⁿ therefore converges for
|w| < k_q² + μ₁², and R_q = k_q² is a radius that needs no pole location (q = 0, z_0 = 0, keeps the
generated kernel).

The coefficients come from the generated kernel itself (no new formula): D_{q,n} is the discrete
Cauchy integral on the circle |w| = R_q/2 with ``NODES`` = 64 points, an FFT whose aliasing error is
≤ (1/2)^64 relative. The series is used where |w| = |Ωs|² ≤ R_q/4 (terms fall like 2^{−n} at
least; ``TERMS`` = 56 leave < 1e-17 there, and an element with |w| < R_q/4 sums only the terms its own
Cauchy bound needs to stay below that) and |κ_q| is below the Hankel radius: there the generated kernel costs 8 AMOS
Bessel calls per term, the series ~60 complex multiply-adds. This is the regime of small
compressibility numbers (on the default windows, for Ω ≲ 3e-3 most terms: ĉ_q close to its potential limit), which
the dimensional sweep of Fig. 10 visits for half of its points.
"""
from __future__ import annotations

import functools
import math

import numba
import numpy as np

__all__ = ["coefficients", "cq1", "applies"]

NODES = 64
TERMS = 56
#: the series is used where |w| ≤ USE_FRACTION · R_q
USE_FRACTION = 0.25


def _G(z, alpha):
    """G(κ²) from the generated kernel (Δ = 1, Ω = 1, s = κ = √z, principal root; G is even in κ)."""
    from .._generated import acoustic as _g

    z = np.asarray(z, dtype=complex)
    return _g.cq1_np(np.sqrt(z), np.zeros(z.shape, dtype=int), float(alpha), 1.0, 1.0)


def _circles(gamma, Q):
    """The radii r_q = k_q²/2 of the Cauchy circles, q < Q (1 for q = 0, where the series is not used)."""
    R = (np.arange(Q) * np.pi * float(gamma)) ** 2
    return np.where(R > 0, R / 2, 1.0)


@functools.lru_cache(maxsize=64)
def coefficients(alpha, gamma, Q):
    """D[q, n] (q < Q, n < TERMS): the Taylor coefficients of G about k_q², on the radius R_q = k_q²
    (row q = 0: NaN, the series is not used there)."""
    alpha, gamma = float(alpha), float(gamma)
    R = (np.arange(Q) * np.pi * gamma) ** 2
    r = _circles(gamma, Q)
    theta = 2 * np.pi * np.arange(NODES) / NODES
    vals = _G(R[:, None] + r[:, None] * np.exp(1j * theta)[None, :], alpha)        # (Q, NODES)
    c = np.fft.fft(vals, axis=1) / NODES                                           # c_n = D_n r^n
    n = np.arange(TERMS)
    D = c[:, :TERMS] / r[:, None] ** n[None, :]
    D[0] = np.nan
    return D


def applies(w, q, alpha, gamma):
    """Mask: q ≥ 1 and |w| ≤ USE_FRACTION·k_q² (w = (Ωs)², q integers, broadcast)."""
    q = np.asarray(q)
    R = (q * np.pi * float(gamma)) ** 2
    return (q >= 1) & (np.abs(w) <= USE_FRACTION * R)


@numba.njit(cache=True, error_model="numpy")
def _series_loop(w, q, D, r):
    """2 Σ_{n<n_e} D[q_e, n] w_e^n per element e: n_e the fewest terms with (|w_e|/r_q)^{n_e} ≤ 2^{−TERMS}, the
    Cauchy bound of the omitted terms (|D_n| ≤ max|G|/r^n on the circle r = R_q/2) at its value for all
    TERMS terms at the series' edge |w| = R_q/4: no element's bound exceeds that of the full series."""
    out = np.empty(w.size, dtype=np.complex128)
    budget = TERMS * math.log(2.0)
    for e in range(w.size):
        qe = q[e]
        x = abs(w[e]) / r[qe]
        n = TERMS
        if x == 0.0:
            n = 1
        elif x < 0.5:
            n = min(TERMS, max(1, int(math.ceil(budget / -math.log(x)))))
        acc = D[qe, n - 1]
        for k in range(n - 2, -1, -1):
            acc = acc * w[e] + D[qe, k]
        out[e] = 2.0 * acc   # Δ_q = 2 (q ≥ 1)
    return out


def cq1(w, q, alpha, gamma):
    """ĉ_q(1, s) for w = (Ωs)² and q (same shape; every element with :func:`applies` true), by the compiled
    Horner loop :func:`_series_loop`."""
    q = np.asarray(q, dtype=np.int64)
    w = np.asarray(w, dtype=complex)
    # tables of 64, 128, ... modes: one per (α, γ) in practice (|Ωs|² ≤ k_q²/4 and |κ_q| < 22.6 hold
    # for k_q < 26 only, i.e. q < 42 at γ = 0.2)
    top = int(q.max()) + 1 if q.size else 1
    Q = max(64, 1 << (top - 1).bit_length())
    D = coefficients(float(alpha), float(gamma), Q)
    out = _series_loop(np.ascontiguousarray(w.ravel()), np.ascontiguousarray(q.ravel()), D, _circles(gamma, Q))
    return out.reshape(w.shape)
