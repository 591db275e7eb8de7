"""The accelerators of the Fourier series: de Hoog's quotient-difference continued fraction and
Wynn's ε algorithm, each summing the tail Σ_j a_{K₀+j} z^j of one band's series.

Both give Padé approximants of the series ([K₀+M/M] and [K₀+p/p] after a head of K₀ terms):
de Hoog, Knight & Stokes (1982) for the QD table and its improved remainder, Wynn (1956) for ε.
"""
from __future__ import annotations

import math

import mpmath
import numba
import numpy as np

from ._constants import M_DOUBLE, M_PER_DIGIT, P_DOUBLE
from ._heads import phase


def _qd(a):
    """Continued-fraction coefficients d_0..d_{2M} of Σ a_k z^k (rhombus rules of the QD table).

    a : array (2M+1, P). de Hoog et al. (1982) Eqs. (9)-(10): e_0^(i) = 0, q_1^(i) = a_{i+1}/a_i,
    e_r^(i) = q_r^(i+1) − q_r^(i) + e_{r−1}^(i+1), q_{r+1}^(i) = q_r^(i+1) e_r^(i+1)/e_r^(i);
    d_0 = a_0, d_{2r−1} = −q_r^(0), d_{2r} = −e_r^(0). Works on complex128 and object (mpc) arrays.
    """
    n = a.shape[0]
    M = (n - 1) // 2
    d = np.empty_like(a)
    d[0] = a[0]
    q = a[1:] / a[:-1]
    e = np.zeros_like(a[:-1]) if a.dtype != object else np.full(a[:-1].shape, mpmath.mpc(0), dtype=object)
    for r in range(1, M + 1):
        e = q[1:] - q[:-1] + e[1:len(q)]
        d[2 * r - 1] = -q[0]
        d[2 * r] = -e[0]
        if r < M:
            q = q[1:len(e)] * e[1:] / e[:-1]
    return d


def _cf(d, z, sqrt):
    """Value at z (array (nt,)) of d_0/(1 + d_1 z/(1 + ... d_{2M−1} z/(1 + R_{2M}(z)))), shape (nt, P).

    Evaluated backwards, u ← d_k z/(1 + u) from u = R_{2M}(z), the published improved remainder
    (de Hoog et al. 1982, Eq. 12): three array operations per level instead of the ~ten of the
    forward recurrences A_n = A_{n−1} + d_n z A_{n−2} (the same value; backward evaluation of a
    continued fraction is the numerically stable order).
    """
    n = d.shape[0]
    zz = z[:, None]
    h = (1 + (d[n - 2][None, :] - d[n - 1][None, :]) * zz) / 2
    u = -h * (1 - sqrt(1 + d[n - 1][None, :] * zz / (h * h)))
    for k in range(n - 2, 0, -1):
        u = (d[k][None, :] * zz) / (1 + u)
    return d[0][None, :] / (1 + u)


@numba.njit(cache=True)
def _cf_double(d, z):
    """:func:`_cf` in double precision as one compiled loop over (t, component): the backward
    recurrence runs per scalar, where numpy would run 3 array passes per level on arrays of a few
    times (the maxima search evaluates a handful of candidates per call)."""
    n, P = d.shape
    out = np.empty((z.size, P), dtype=np.complex128)
    for i in range(z.size):
        zi = z[i]
        for p in range(P):
            h = (1 + (d[n - 2, p] - d[n - 1, p]) * zi) / 2
            u = -h * (1 - np.sqrt(1 + d[n - 1, p] * zi / (h * h)))
            for k in range(n - 2, 0, -1):
                u = (d[k, p] * zi) / (1 + u)
            out[i, p] = d[0, p] / (1 + u)
    return out


def _wynn(S):
    """Wynn's ε algorithm on partial sums S (m, ...) with m odd: returns (ε_{m−1}^{(0)}, ε_{m−3}^{(1)}).

    ε_{−1} = 0, ε_0^{(n)} = S_n, ε_{k+1}^{(n)} = ε_{k−1}^{(n+1)} + 1/(ε_k^{(n+1)} − ε_k^{(n)}).
    Breakdown guard: a difference that is exactly 0 gives an infinite odd entry, whose reciprocal
    0 makes the next even entry repeat ε_k^{(n+1)} (IEEE arithmetic does this by itself); where
    inf − inf produced nan, the even entry is replaced by ε_k^{(n+1)} (the sequence had converged
    there). No relative threshold: one was tried (|Δ| ≤ 64 eps |S|) and it spoiled converged
    entries (1e-6 errors where the unguarded table gave 1e-13).
    """
    m = S.shape[0]
    prev = None
    cur = S.copy()
    last_even, before = cur, None  # only two even columns are kept (memory: m·len(t)·P each)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(m - 1):
            inv = 1.0 / (cur[1:] - cur[:-1])
            nxt = inv if prev is None else prev[1:len(inv) + 1] + inv
            prev, cur = cur, nxt
            if k % 2 == 1:
                cur = np.where(np.isfinite(cur), cur, last_even[1:len(cur) + 1])
                before, last_even = last_even, cur
    return last_even[0], before[1]


class DeHoogQD:
    """The QD continued fraction of order M (2M+1 tail terms), double and mpmath precision.

    The coefficients of a tail depend on the band only (not on t): they are computed once per
    (series, number of terms) and kept in the caller's ``cache``.
    """

    name = "dehoog"
    order_key = "M"
    min_order = 3
    order_what = "QD order: 2M+1 accelerated terms"
    #: the estimate's second order is M − 2 (the continued fraction needs an even number of levels)
    order_drop = 2
    #: the published algorithm has no head unless max_frequency > 0
    always_head = False

    @staticmethod
    def default_order(digits):
        if digits is None:
            return M_DOUBLE
        return max(M_DOUBLE, int(math.ceil(M_PER_DIGIT * digits)))

    @staticmethod
    def coefficients(cache, i, ak, K0, n, qd_digits):
        """QD coefficients of the tail a_{K0} .. a_{K0+n-1} of series i (``qd_digits`` None: double)."""
        if (i, n) not in cache:
            if qd_digits is not None:
                block = ak[K0:K0 + n].copy()
                zero = ~np.any(block != 0, axis=0)
                if np.any(zero):  # placeholder Σ z^k/(k+1) (mpmath raises on 0/0); their tail is set to 0
                    block[:, zero] = np.array([[mpmath.mpc(1) / (k + 1)] for k in range(block.shape[0])], dtype=object)
                with mpmath.workdps(qd_digits):
                    cache[i, n] = _qd(block)
            else:
                with np.errstate(all="ignore"):
                    cache[i, n] = _qd(ak[K0:K0 + n])
        return cache[i, n]

    def tail_double(self, cache, i, ak, K0, n, x, head):
        """head + z^{K0} · (continued fraction of n tail terms) at z = e^{iπx}, double precision."""
        z = phase(np.array([1.0]), x)[0]
        zK = phase(np.array([float(K0)]), x)[0][:, None]
        with np.errstate(all="ignore"):
            tail = _cf_double(np.ascontiguousarray(self.coefficients(cache, i, ak, K0, n, None), dtype=complex),
                              np.ascontiguousarray(z, dtype=complex))
        zero = ~np.any(ak[K0:K0 + n] != 0, axis=0)  # a zero tail: its continued fraction is 0, not 0/0
        if np.any(zero):
            tail[:, zero] = 0
        return head + zK * tail

    def tail_mp(self, cache, i, ak, K0, n, z, zK, head, qd_digits):
        """head + zK · (continued fraction of n tail terms) at the mpc z, at ``qd_digits``."""
        zero = ~np.any(ak[K0:K0 + n] != 0, axis=0)  # a zero tail: its continued fraction is 0, not 0/0
        with mpmath.workdps(qd_digits):
            if np.all(zero):
                return head
            tail = _cf(self.coefficients(cache, i, ak, K0, n, qd_digits), z,
                       np.vectorize(mpmath.sqrt, otypes=[object]))
            if np.any(zero):
                tail[:, zero] = mpmath.mpc(0)
            return head + zK * tail


class WynnEpsilon:
    """Wynn's ε algorithm of order p on the partial sums S_{K₀} … S_{K₀+2p} (double precision)."""

    name = "fourier"
    order_key = "p"
    min_order = 2
    order_what = "Wynn epsilon order: 2p+1 partial sums"
    #: the estimate's second order is p − 1 (ε_{2p−2} of the same table)
    order_drop = 1
    #: ε on S_10..S_50 of e^{-t}: 3e-13 instead of 1.4e-11 from S_0..S_40, so a head is always summed
    always_head = True

    @staticmethod
    def default_order(digits):
        return P_DOUBLE

    def tail_double(self, cache, i, ak, K0, n, x, head):
        """ε_{n−1}^{(0)} of the partial sums head + Σ_{K0 ≤ k < K0+j} a_k e^{iπkx}, j = 0 .. n−1."""
        kk = np.arange(K0, K0 + n)
        terms = phase(kk, x)[:, :, None] * ak[K0:K0 + n][:, None, :]
        S = head[None] + np.concatenate([np.zeros((1,) + terms.shape[1:], complex), np.cumsum(terms, axis=0)[:-1]])
        with np.errstate(all="ignore"):
            return _wynn(S)[0]


ACCELERATORS = {"dehoog": DeHoogQD(), "fourier": WynnEpsilon()}
