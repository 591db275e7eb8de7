r"""ĉ_q(1, s) of Eq. (58) in double precision by the Hankel form, for |κ_q| ≥ ``radius(alpha)``.

The Hankel form ĉ_q = Δ_q u (p₁(u) + E p₁(−u))/(p₂(u) − E p₂(−u)) is derived, and printed as
``cq1_hankel``, in :mod:`derivations.acoustic` (step 8). Here the power series p₁, p₂ and
f = p₁/p₂ (for |E| < 1e-18, evanescent modes) are truncated where their first omitted term at the
group's smallest |κ| is below 1e-18 (the remainder of a Hankel series is at most ~30 times its
first omitted term at |z| ≥ 20, DLMF 10.40.10–11): the result agrees with the generated kernel
within the first-order conditioning bound near the annulus poles, ~1e-15 elsewhere
(tests/test_acoustic.py).

The terms are evaluated by compiled loops (numba) written so that the compiler vectorises them: per
row of the s × q grid one loop forms κ_q; then, in blocks of BLOCK terms with one series length (that of the
block's smallest |κ|, so no term gets fewer terms than its own), one loop per stage: u = 1/κ, E by the
vectorisable e^x and sin/cos of :mod:`fsilib._vector_math` (libm's are one call per element), Horner in u²
with one coefficient for the whole block, and the generated expression. E of an evanescent mode is then
below 1e-18 (or clamped at 1e-35) and adds nothing; the numpy twin :func:`cq1_numpy` uses f there.
numpy would run the same as ~60 array passes with a temporary each (benchmarks/run.py, part b, prints
the costs). The generated expressions are compiled as they are (``numba.njit`` of the functions of
:mod:`fsilib._generated.acoustic`), never retyped.
"""
from __future__ import annotations

import functools

import numba
import numpy as np

from .. import _vector_math
from .._generated import acoustic as _g
from .._special import _hankel_coefficients
from .._special import horner as _horner

__all__ = ["radius", "cq1", "cq1_grid", "cq1_grid_parts", "cq1_numpy"]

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


# error_model="numpy": a division is a plain division (no zero check: |κ| ≥ 22.6 where it is used)
_expression = numba.njit(_g.cq1_hankel_np, inline="always", error_model="numpy")


#: terms per block of the vectorised loop (one series length K per block: that of its smallest |κ|)
BLOCK = 64
#: scratch rows of :func:`_block`
_SCRATCH = 14


@numba.njit(cache=True, error_model="numpy", fastmath={"contract"})
def _roots(wr, wi, k2, n, kr, ki, rr):
    """κ_j = √(w + k2_j) (principal root, the half-angle formula of numpy's complex sqrt) and |κ_j|,
    j < n, into kr, ki, rr: a loop the compiler vectorises (no call, selects only)."""
    for j in range(n):
        zr = wr + k2[j]
        h = np.sqrt(zr * zr + wi * wi)
        t = np.sqrt((h + abs(zr)) * 0.5)
        tt = max(t, 1e-300)
        kr[j] = t if zr >= 0.0 else abs(wi) / (2.0 * tt)
        ki[j] = wi / (2.0 * tt) if zr >= 0.0 else np.copysign(t, wi)
        rr[j] = np.sqrt(h)


@numba.njit(cache=True, inline="always", error_model="numpy", fastmath={"contract"})
def _horner_step(Xr, Xi, Wr, Wi, c, L):
    """X ← X·W + c on the first L entries (complex X, W as real and imaginary rows)."""
    for l in range(L):
        x, y = Xr[l], Xi[l]
        Xr[l] = x * Wr[l] - y * Wi[l] + c
        Xi[l] = x * Wi[l] + y * Wr[l]


@numba.njit(cache=True, error_model="numpy", fastmath={"contract"})
def _block(kr, ki, rr, qf, j0, L, alpha, p1, p2, lows, terms, S, out_r, out_i):
    """ĉ_q(1, s) of the L terms j0 … j0+L−1 of the arrays κ = kr + i ki, |κ| = rr, q = qf into out_r, out_i
    (0 where |κ| < lows[0]); every stage is a loop over the block that the compiler vectorises, with its
    operands in the rows of the scratch array S (_SCRATCH × BLOCK)."""
    r0 = lows[0]
    rmin = 1e300
    for l in range(L):
        v = rr[j0 + l]
        rmin = min(rmin, v if v >= r0 else 1e300)
    if rmin == 1e300:
        for l in range(L):
            out_r[j0 + l] = 0.0
            out_i[j0 + l] = 0.0
        return
    K = terms[0]
    for m in range(lows.size - 1, 0, -1):
        if rmin >= lows[m]:
            K = terms[m]
            break
    c2 = -2.0 * (alpha - 1.0)
    Ur, Ui, Er, Ei, Wr, Wi = S[0], S[1], S[2], S[3], S[4], S[5]
    A1r, A1i, A2r, A2i, B1r, B1i, B2r, B2i = S[6], S[7], S[8], S[9], S[10], S[11], S[12], S[13]
    for l in range(L):                                  # u = 1/κ
        a, b = kr[j0 + l], ki[j0 + l]
        h = a * a + b * b
        Ur[l] = a / h
        Ui[l] = -b / h
    for l in range(L):                                  # E = e^{−2(α−1)κ}
        Er[l] = _vector_math.exp_nonpositive(c2 * kr[j0 + l])
    for l in range(L):
        sn, cs = _vector_math.sincos(c2 * ki[j0 + l])
        Ei[l] = Er[l] * sn
        Er[l] = Er[l] * cs
    for l in range(L):                                  # u²
        Wr[l] = Ur[l] * Ur[l] - Ui[l] * Ui[l]
        Wi[l] = 2.0 * Ur[l] * Ui[l]
    for l in range(L):
        A1r[l] = A1i[l] = A2r[l] = A2i[l] = 0.0
        B1r[l] = B1i[l] = B2r[l] = B2i[l] = 0.0
    # even (A) and odd (B) parts of p₁, p₂ by Horner in u², one coefficient for the whole block
    for m in range((K - 1) // 2 * 2, -1, -2):
        _horner_step(A1r, A1i, Wr, Wi, p1[m], L)
        _horner_step(A2r, A2i, Wr, Wi, p2[m], L)
    for m in range((K - 2) // 2 * 2 + 1, 0, -2):
        _horner_step(B1r, B1i, Wr, Wi, p1[m], L)
        _horner_step(B2r, B2i, Wr, Wi, p2[m], L)
    for l in range(L):                                  # odd parts times u
        x, y = B1r[l], B1i[l]
        B1r[l] = x * Ur[l] - y * Ui[l]
        B1i[l] = x * Ui[l] + y * Ur[l]
        x, y = B2r[l], B2i[l]
        B2r[l] = x * Ur[l] - y * Ui[l]
        B2i[l] = x * Ui[l] + y * Ur[l]
    # the generated expression, p(±u) = A ± B
    for l in range(L):
        j = j0 + l
        v = _expression(complex(Ur[l], Ui[l]), complex(Er[l], Ei[l]),
                        complex(A1r[l] + B1r[l], A1i[l] + B1i[l]), complex(A1r[l] - B1r[l], A1i[l] - B1i[l]),
                        complex(A2r[l] + B2r[l], A2i[l] + B2i[l]), complex(A2r[l] - B2r[l], A2i[l] - B2i[l]))
        f = 1.0 if qf[j] == 0.0 else 2.0                                # Δ_q
        ok = rr[j] >= r0
        out_r[j] = f * v.real if ok else 0.0
        out_i[j] = f * v.imag if ok else 0.0


@numba.njit(cache=True, error_model="numpy", fastmath={"contract"})
def _flat_loop(kr, ki, rr, qf, alpha, p1, p2, lows, terms):
    """:func:`_block` over flat arrays of κ, in blocks of BLOCK."""
    out_r, out_i = np.empty(kr.size), np.empty(kr.size)
    S = np.empty((_SCRATCH, BLOCK))
    for j0 in range(0, kr.size, BLOCK):
        _block(kr, ki, rr, qf, j0, min(BLOCK, kr.size - j0), alpha, p1, p2, lows, terms, S, out_r, out_i)
    return out_r, out_i


@numba.njit(cache=True, error_model="numpy", fastmath={"contract"})
def _grid_loop(Omega_s, qf, k2, n_row, alpha, p1, p2, lows, terms):
    """On the grid s × q: κ² = (Ωs)² + k_q², κ its principal root (:func:`_roots`) and :func:`_block` where
    |κ| ≥ lows[0]; 0 (and done) from the row's n_row[i]-th term on (the first q not summed)."""
    ns, nq = Omega_s.size, k2.size
    out_r, out_i = np.zeros((ns, nq)), np.zeros((ns, nq))
    done = np.ones((ns, nq), dtype=np.bool_)
    kr, ki, rr = np.empty(nq), np.empty(nq), np.empty(nq)
    S = np.empty((_SCRATCH, BLOCK))
    r0 = lows[0]
    for i in range(ns):
        x, y = Omega_s[i].real, Omega_s[i].imag
        n = n_row[i]
        _roots(x * x - y * y, 2.0 * x * y, k2, n, kr, ki, rr)
        for j0 in range(0, n, BLOCK):
            _block(kr, ki, rr, qf, j0, min(BLOCK, n - j0), alpha, p1, p2, lows, terms, S, out_r[i], out_i[i])
        for j in range(n):
            done[i, j] = rr[j] >= r0
    return out_r, out_i, done


@functools.lru_cache(maxsize=32)
def _tables(alpha):
    """(p₁, p₂, schedule radii, schedule terms) as contiguous arrays for the compiled loops."""
    sched = _schedule(alpha)
    return (*_series(alpha)[:2], np.array([r for r, _ in sched]), np.array([K for _, K in sched], dtype=np.int64))


def cq1(kappa, q, alpha):
    """ĉ_q(1, s) for κ_q (complex array, Re κ ≥ 0, |κ| ≥ radius(α); 0 where |κ| < radius(α)) and q (same
    shape, integers)."""
    alpha = float(alpha)
    kappa = np.asarray(kappa, dtype=complex)
    flat_k = kappa.ravel()
    flat_q = np.ascontiguousarray(np.broadcast_to(q, kappa.shape).ravel(), dtype=float)
    re, im = _flat_loop(np.ascontiguousarray(flat_k.real), np.ascontiguousarray(flat_k.imag),
                        np.ascontiguousarray(np.abs(flat_k)), flat_q, alpha, *_tables(alpha))
    return (re + 1j * im).reshape(kappa.shape)


def cq1_grid(s, q, alpha, gamma, Omega, limit=None):
    """ĉ_q(1, s) on the grid s × q (1-d arrays, q increasing integers ≥ 0) where |κ_q| ≥ radius(α),
    and the mask of those elements: (values (s.size, q.size) complex, 0 elsewhere; mask).

    ``limit`` (integers, one per s): the terms q ≥ limit of a row are not computed, but set to 0
    and marked in the mask (a row's q-sum stops there)."""
    re, im, done = cq1_grid_parts(s, q, alpha, gamma, Omega, limit)
    return re + 1j * im, done


def cq1_grid_parts(s, q, alpha, gamma, Omega, limit=None):
    """:func:`cq1_grid` as (real parts, imaginary parts, mask): contiguous float arrays, which BLAS
    multiplies directly (the parts of a complex array are strided views: numpy's product then
    takes a loop ~3x slower than the GEMM)."""
    alpha = float(alpha)
    q = np.asarray(q, dtype=np.int64)
    if q.ndim != 1 or np.any(np.diff(q) <= 0):
        raise ValueError("q must be a 1-d array of increasing vertical mode numbers")
    Omega_s = np.ascontiguousarray(float(Omega) * np.asarray(s, dtype=complex))
    if limit is None:
        n_row = np.full(Omega_s.size, q.size, dtype=np.int64)
    else:
        limit = np.broadcast_to(np.asarray(limit, dtype=np.int64), Omega_s.shape)
        n_row = np.ascontiguousarray(np.searchsorted(q, limit, side="left"), dtype=np.int64)
    k2 = np.pi**2 * float(gamma) ** 2 * q.astype(float) ** 2
    return _grid_loop(Omega_s, q.astype(float), k2, n_row, alpha, *_tables(alpha))
