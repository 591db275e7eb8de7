r"""ĉ_q(1, s) of Eq. (58) in double precision by the Hankel form, for |κ_q| ≥ ``radius(alpha)``.

The Hankel form ĉ_q = Δ_q u (p₁(u) + E p₁(−u))/(p₂(u) − E p₂(−u)) is derived, and printed as
``cq1_hankel``, in :mod:`derivations.acoustic` (step 8). Here the power series p₁, p₂ and
f = p₁/p₂ (for |E| < 1e-18, evanescent modes) are truncated where their first omitted term at the
group's smallest |κ| is below 1e-18 (the remainder of a Hankel series is at most ~30 times its
first omitted term at |z| ≥ 20, DLMF 10.40.10–11): the result agrees with the generated kernel
within the first-order conditioning bound near the annulus poles, ~1e-15 elsewhere
(tests/test_acoustic.py).

The terms are evaluated by one compiled loop (numba): per term a handful of Horner steps, one complex
exponential and the generated expression, which numpy would run as ~60 array passes with a temporary
each (benchmarks/run.py, part b, prints both costs). The generated expressions are compiled as they
are (``numba.njit`` of the functions of :mod:`fsilib._generated.acoustic`), never retyped.
"""
from __future__ import annotations

import functools
import math

import numba
import numpy as np

from .._generated import acoustic as _g
from .._special import _hankel_coefficients
from .._special import horner as _horner

__all__ = ["radius", "cq1", "cq1_grid", "cq1_numpy"]

#: first omitted term of every truncated series, relative
EPS = 1e-18
#: numbers of terms tried, largest first (|κ| buckets)
_TERMS = (26, 20, 16, 12, 10, 8, 6)
_N = 40


@functools.lru_cache(maxsize=32)
def _series(alpha):
    """(p₁, p₂, f) coefficient arrays of degree < _N for the confinement ratio α (floats)."""
    a0, a1 = _hankel_coefficients(0, _N - 1), _hankel_coefficients(1, _N - 1)
    b = a0.copy()
    b[1:] += a1[:-1]
    bm = b * (-1.0 / alpha) ** np.arange(_N)
    p1 = np.convolve(a1, bm)[:_N]
    p2 = np.convolve(b, bm)[:_N]
    f = np.zeros(_N)
    for k in range(_N):                       # f = p₁ / p₂, p₂[0] = 1
        f[k] = p1[k] - np.dot(p2[1:k + 1], f[k - 1::-1][:k]) if k else p1[0]
    return p1, p2, f


@functools.lru_cache(maxsize=32)
def _schedule(alpha):
    """[(r_K, K)]: K terms of every series suffice (first omitted term ≤ EPS) for |κ| ≥ r_K."""
    ser = _series(alpha)
    return tuple((max((abs(c[K]) / EPS) ** (1.0 / K) for c in ser), K) for K in _TERMS)


def radius(alpha):
    """|κ| from which :func:`cq1` applies (≈ 22.6 for every α)."""
    return _schedule(float(alpha))[0][0]


def cq1_numpy(kappa, q, alpha):
    """:func:`cq1` by numpy array operations (the second implementation the compiled loop is tested against)."""
    alpha = float(alpha)
    p1, p2, f = _series(alpha)
    sched = _schedule(alpha)
    kappa = np.asarray(kappa, dtype=complex)
    r = np.abs(kappa)
    out = np.empty(kappa.shape, dtype=complex)
    uppers = [b for b, _ in sched[1:]] + [np.inf]
    for (lo, K), hi in zip(sched, uppers):
        sel = r < hi if lo == sched[0][0] else (r >= lo) & (r < hi)
        if not sel.any():
            continue
        k = kappa[sel]
        u = 1.0 / k
        E = np.exp(-2.0 * (alpha - 1.0) * k)
        val = np.empty(k.shape, dtype=complex)
        ev = np.abs(E) < EPS
        if ev.any():
            ue = u[ev]
            val[ev] = _g.cq1_hankel_free_np(ue, _horner(f[:K], ue))
        pr = ~ev
        if pr.any():
            up, Ep = u[pr], E[pr]
            w = up * up
            e1, o1 = _horner(p1[0:K:2], w), up * _horner(p1[1:K:2], w)
            e2, o2 = _horner(p2[0:K:2], w), up * _horner(p2[1:K:2], w)
            val[pr] = _g.cq1_hankel_np(up, Ep, e1 + o1, e1 - o1, e2 + o2, e2 - o2)
        out[sel] = val
    return np.where(np.asarray(q) == 0, 1.0, 2.0) * out


# error_model="numpy": a division is a plain division (no zero check: |κ| ≥ 22.6 here), ~30 % of a term
_expression = numba.njit(_g.cq1_hankel_np, inline="always", error_model="numpy")
_expression_free = numba.njit(_g.cq1_hankel_free_np, inline="always", error_model="numpy")


@numba.njit(cache=True, inline="always", error_model="numpy")
def _term(k, r, q, alpha, p1, p2, f, lows, terms, L):
    """One term of :func:`cq1_numpy` at κ = k, |κ| = r: K from the |κ| schedule, E, the series, Δ_q;
    L = −ln(EPS)."""
    K = terms[0]
    for j in range(lows.size - 1, 0, -1):
        if r >= lows[j]:
            K = terms[j]
            break
    u = 1.0 / k
    # |E| = e^{-2(α-1) Re κ} < EPS: evanescent, E not needed (otherwise |E| ≥ EPS)
    if 2.0 * (alpha - 1.0) * k.real > L:
        acc = f[K - 1] + 0j
        for n in range(K - 2, -1, -1):
            acc = acc * u + f[n]
        return (1.0 if q == 0 else 2.0) * _expression_free(u, acc)
    E = np.exp(-2.0 * (alpha - 1.0) * k)
    w = u * u
    e1 = 0j
    e2 = 0j
    for n in range((K - 1) // 2 * 2, -1, -2):
        e1 = e1 * w + p1[n]
        e2 = e2 * w + p2[n]
    o1 = 0j
    o2 = 0j
    for n in range((K - 2) // 2 * 2 + 1, 0, -2):
        o1 = o1 * w + p1[n]
        o2 = o2 * w + p2[n]
    o1 *= u
    o2 *= u
    return (1.0 if q == 0 else 2.0) * _expression(u, E, e1 + o1, e1 - o1, e2 + o2, e2 - o2)


@numba.njit(cache=True, error_model="numpy")
def _cq1_loop(kappa, q, alpha, p1, p2, f, lows, terms, eps):
    """:func:`_term` for every element of the flat arrays κ, q."""
    out = np.empty(kappa.size, dtype=np.complex128)
    L = -math.log(eps)
    for i in range(kappa.size):
        out[i] = _term(kappa[i], abs(kappa[i]), q[i], alpha, p1, p2, f, lows, terms, L)
    return out


@numba.njit(cache=True, inline="always", error_model="numpy")
def _root(z):
    """(κ, |κ|) for κ² = z: the principal square root and its modulus from one hypot (the half-angle
    formula that numpy's complex sqrt uses, without its second modulus)."""
    x, y = z.real, z.imag
    h = math.hypot(x, y)
    t = math.sqrt((h + abs(x)) * 0.5)
    if t == 0.0:
        return 0j, 0.0
    if x >= 0.0:
        return complex(t, y / (2.0 * t)), math.sqrt(h)
    return complex(abs(y) / (2.0 * t), math.copysign(t, y)), math.sqrt(h)


@numba.njit(cache=True, error_model="numpy")
def _grid_loop(Omega_s, q, k2, limit, alpha, p1, p2, f, lows, terms, eps):
    """On the grid s × q: κ² = (Ωs)² + k_q², κ its principal root, and :func:`_term` where |κ| ≥ lows[0];
    0 (and done) where q ≥ limit[i], the row's first q not summed."""
    out = np.empty((Omega_s.size, k2.size), dtype=np.complex128)
    done = np.empty((Omega_s.size, k2.size), dtype=np.bool_)
    L = -math.log(eps)
    for i in range(Omega_s.size):
        w = Omega_s[i] * Omega_s[i]
        for j in range(k2.size):
            if q[j] >= limit[i]:
                out[i, j] = 0.0
                done[i, j] = True
                continue
            k, r = _root(w + k2[j])
            if r >= lows[0]:
                out[i, j] = _term(k, r, q[j], alpha, p1, p2, f, lows, terms, L)
                done[i, j] = True
            else:
                out[i, j] = 0.0
                done[i, j] = False
    return out, done


@functools.lru_cache(maxsize=32)
def _tables(alpha):
    """(p₁, p₂, f, schedule radii, schedule terms) as contiguous arrays for the compiled loop."""
    sched = _schedule(alpha)
    return (*_series(alpha), np.array([r for r, _ in sched]), np.array([K for _, K in sched], dtype=np.int64))


def cq1(kappa, q, alpha):
    """ĉ_q(1, s) for κ_q (complex array, Re κ ≥ 0, |κ| ≥ radius(α)) and q (same shape, integers)."""
    alpha = float(alpha)
    kappa = np.asarray(kappa, dtype=complex)
    flat_k = np.ascontiguousarray(kappa.ravel())
    flat_q = np.ascontiguousarray(np.broadcast_to(q, kappa.shape).ravel(), dtype=np.int64)
    return _cq1_loop(flat_k, flat_q, alpha, *_tables(alpha), EPS).reshape(kappa.shape)


def cq1_grid(s, q, alpha, gamma, Omega, limit=None):
    """ĉ_q(1, s) on the grid s × q (1-d arrays, q integers ≥ 0) where |κ_q| ≥ radius(α),
    and the mask of those elements: (values (s.size, q.size) complex, 0 elsewhere; mask).

    ``limit`` (integers, one per s): the terms q ≥ limit of a row are not computed, but set to 0
    and marked in the mask (a row's q-sum stops there)."""
    alpha = float(alpha)
    q = np.asarray(q, dtype=np.int64)
    Omega_s = np.ascontiguousarray(float(Omega) * np.asarray(s, dtype=complex))
    if limit is None:
        limit = np.full(Omega_s.size, np.iinfo(np.int64).max, dtype=np.int64)
    limit = np.ascontiguousarray(np.broadcast_to(limit, Omega_s.shape), dtype=np.int64)
    k2 = np.pi**2 * float(gamma) ** 2 * q.astype(float) ** 2
    return _grid_loop(Omega_s, q, k2, limit, alpha, *_tables(alpha), EPS)
