r"""ĉ_q(1, s) of Eq. (58) in double precision by Taylor series in (Ωs)², for small |Ωs| and |κ_q| < 22.6.

The generated kernel depends on s and q only through κ_q² = (Ωs)² + k_q², k_q = qπγ:
ĉ_q(1, s) = Δ_q G(κ_q²), with one function G of κ² for each confinement ratio α
(:func:`fsilib._generated.acoustic.cq1_np` at q = 0, Ω = 1, s = κ). G is meromorphic in κ²: its
poles are the eigenvalues κ² = −μ_j² of the annulus problem ψ'' + ψ'/r − ψ/r² = κ²ψ,
ψ'(1) = ψ'(α) = 0, all on the negative real axis (μ₁ ≈ 0.677 for α = 2). About each z_q = k_q² the
series G(z_q + w) = Σ_n D_{q,n} wⁿ therefore converges for |w| < R_q = z_q + μ₁².

The coefficients come from the generated kernel itself (no new formula): D_{q,n} is the discrete
Cauchy integral on the circle |w| = R_q/2 with ``NODES`` = 64 points, an FFT whose aliasing error is
(1/2)^64 relative. The series is used where |w| = |Ωs|² ≤ R_q/4 (terms fall like 2^{−n}; ``TERMS`` =
56 leave < 1e-17) and |κ_q| is below the Hankel radius: there the generated kernel costs 8 AMOS
Bessel calls per term, the series ~60 complex multiply-adds. This is the regime of small
compressibility numbers (Ω ≲ 3e-3 on the default windows: ĉ_q close to its potential limit), which
the dimensional sweep of Fig. 10 visits for half of its points.
"""
from __future__ import annotations

import functools

import numpy as np

__all__ = ["first_pole", "coefficients", "cq1", "applies"]

NODES = 64
TERMS = 56
#: the series is used where |w| ≤ USE_FRACTION · R_q
USE_FRACTION = 0.25


def _G(z, alpha):
    """G(κ²) from the generated kernel (Δ = 1, Ω = 1, s = κ = √z, principal root; G is even in κ)."""
    from .._generated import acoustic as _g

    z = np.asarray(z, dtype=complex)
    return _g.cq1_np(np.sqrt(z), np.zeros(z.shape, dtype=int), float(alpha), 1.0, 1.0)


@functools.lru_cache(maxsize=32)
def first_pole(alpha):
    """μ₁²: the pole of G nearest to the positive real axis is at κ² = −μ₁² (smallest root μ > 0 of
    the scaled denominator at κ = iμ, bracketed on a grid and refined by bisection of its real part)."""
    from .._generated import acoustic as _g

    alpha = float(alpha)
    def d(mu):
        t1, t2 = _g.denominator_terms_np(1j * np.atleast_1d(mu), alpha)
        return t1 + t2

    mu = np.linspace(1e-3, 20.0 / (alpha - 1.0), 20001)
    v = d(mu)
    part = v.real if np.max(np.abs(v.real)) >= np.max(np.abs(v.imag)) else v.imag
    sign = np.sign(part)
    k = int(np.flatnonzero(sign[1:] != sign[:-1])[0])
    lo, hi = mu[k], mu[k + 1]
    pick = (lambda x: d(x).real) if part is v.real else (lambda x: d(x).imag)
    flo = pick(lo)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        fm = pick(mid)
        if np.sign(fm) == np.sign(flo):
            lo, flo = mid, fm
        else:
            hi = mid
    mu1 = 0.5 * (lo + hi)
    t1, t2 = _g.denominator_terms_np(np.array([1j * mu1]), alpha)
    if not abs(t1[0] + t2[0]) <= 1e-8 * (abs(t1[0]) + abs(t2[0])):   # a sign change that is no root
        raise RuntimeError(f"alpha = {alpha}: the first acoustic pole was not found (mu = {mu1})")
    return float(mu1) ** 2


@functools.lru_cache(maxsize=64)
def coefficients(alpha, gamma, Q):
    """(D, R): D[q, n] (q < Q, n < TERMS) the Taylor coefficients of G about k_q², and R[q] = k_q² + μ₁²
    the radius of convergence in w."""
    alpha, gamma = float(alpha), float(gamma)
    z = (np.arange(Q) * np.pi * gamma) ** 2
    R = z + first_pole(alpha)
    r = R / 2
    theta = 2 * np.pi * np.arange(NODES) / NODES
    vals = _G(z[:, None] + r[:, None] * np.exp(1j * theta)[None, :], alpha)       # (Q, NODES)
    c = np.fft.fft(vals, axis=1) / NODES                                           # c_n = D_n r^n
    n = np.arange(TERMS)
    D = c[:, :TERMS] / r[:, None] ** n[None, :]
    return D, R


def applies(w, q, alpha, gamma):
    """Mask: |w| ≤ USE_FRACTION·R_q (w = (Ωs)², q integers, broadcast)."""
    q = np.asarray(q)
    R = (q * np.pi * float(gamma)) ** 2 + first_pole(float(alpha))
    return np.abs(w) <= USE_FRACTION * R


def cq1(w, q, alpha, gamma):
    """ĉ_q(1, s) for w = (Ωs)² and q (same shape; every element with :func:`applies` true)."""
    q = np.asarray(q, dtype=int)
    w = np.asarray(w, dtype=complex)
    D, _ = coefficients(float(alpha), float(gamma), int(q.max()) + 1 if q.size else 1)
    rows = D[q]                                          # (..., TERMS)
    acc = rows[..., -1].copy()
    for n in range(TERMS - 2, -1, -1):
        acc = acc * w + rows[..., n]
    return np.where(q == 0, 1.0, 2.0) * acc
