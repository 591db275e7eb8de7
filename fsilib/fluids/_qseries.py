"""The q-series Σ_q φ_m^q φ_n^q c(q) shared by the potential (Eqs. 46–47) and acoustic (Eq. 62) models.

Both sum it directly for q < Q₀ and the tail q ≥ Q₀ in closed form: with k = qπ, c(q) ~ Σ_p G_p k^{−p}
(from the Hankel expansion c_q(1)/Δ_q ~ Σ_j g_j κ^{−j}, :func:`g_coefficients`, derived in
:mod:`derivations.potential`) and φ_m^q = (−1)^q E_m(k) + O_m(k) (:func:`fsilib.beam.projection_parts`),
the tail is a finite combination of Hurwitz zeta values (:func:`hurwitz_tables`,
:func:`closed_form_tail`). For the acoustic ĉ_q(1, s) the G_p depend on s through the binomial
series of κ_q^{−j} (:func:`binomial_tail_coefficients`).
"""
from __future__ import annotations

import functools
import math

import mpmath
import numpy as np

from .. import _arb, beam
from .._generated import potential as _g

__all__ = ["binomial_coefficients_np", "binomial_tail_coefficients", "closed_form_tail", "cq1_static",
           "g_coefficients", "hurwitz_tables", "round_up", "scaled_hurwitz_tables", "tail_leading"]


@functools.lru_cache(maxsize=8)
def g_coefficients(digits):
    """g_j (j = 1..J) of c_q(1)/Δ_q ~ Σ g_j κ^{−j}, at the requested precision (mpf tuple)."""
    with mpmath.workdps(digits):
        return tuple(mpmath.mpf(v) for v in _g.asymptotic_g_mp())



def _hurwitz(p, num, den=1):
    """ζ(p, num/den) at the working precision: Arb (:func:`fsilib._arb.hurwitz_zeta`, ball checked,
    ~0.1 ms) when python-flint imports, else ``mpmath.zeta`` (~2 ms); both are correctly rounded to
    the working precision up to an ulp, and the tables are computed 10 digits above the target."""
    if _arb.AVAILABLE:
        return _arb.hurwitz_zeta(p, num, den)
    return mpmath.zeta(p, mpmath.mpf(num) / den)


def _alt_hurwitz(p, Q):
    """Σ_{q≥Q} (−1)^q q^{−p} = (−1)^Q 2^{−p} [ζ(p, Q/2) − ζ(p, (Q+1)/2)] (working precision)."""
    sign = 1 if Q % 2 == 0 else -1
    return sign * mpmath.mpf(2) ** (-p) * (_hurwitz(p, Q, 2) - _hurwitz(p, Q + 1, 2))


@functools.lru_cache(maxsize=32)
def hurwitz_tables(Q0, P, dps):
    """(ζ̃_p, η̃_p), p < P: Σ_{q≥Q₀} k^{−p} = π^{−p} ζ(p, Q₀) and Σ_{q≥Q₀} (−1)^q k^{−p}, k = qπ, at dps digits.

    Entries p ≤ 1 (divergent sums) are 0 and never used (the tail terms start at k^{−5}).
    """
    with mpmath.workdps(dps):
        zt = tuple(_hurwitz(p, Q0) / mpmath.pi**p if p > 1 else mpmath.mpf(0) for p in range(P))
        at = tuple(_alt_hurwitz(p, Q0) / mpmath.pi**p if p > 1 else mpmath.mpf(0) for p in range(P))
    return zt, at


def round_up(Q0, bits):
    """Q₀ rounded up to m·2^e with 2^(bits−1) ≤ m < 2^bits (≤ 2^(1−bits) more direct terms), for an integer or an
    integer array: the samples of a band then share a few tail starts, hence their tail tables."""
    Q0 = np.asarray(Q0, dtype=np.int64)
    e = np.maximum(0, np.frexp(np.maximum(Q0, 1).astype(float))[1] - bits)   # frexp's exponent is the bit length
    step = np.left_shift(np.int64(1), e)
    return -(-Q0 // step) * step


#: the largest Q of :func:`scaled_hurwitz_tables`: above every tail start of the double-precision
#: acoustic kernels (fluids.acoustic.DIRECT_CAP, rounded up)
SCALED_TOP = 2048


@functools.lru_cache(maxsize=4)
def scaled_hurwitz_tables(P, top=SCALED_TOP):
    """(Z, Y), float arrays (top + 1, P): Z[Q, p] = Σ_{q≥Q} (Q/q)^p and Y[Q, p] = Σ_{q≥Q} (−1)^{q−Q} (Q/q)^p
    for 1 ≤ Q ≤ top, 2 ≤ p < P (row 0 and the divergent columns p ≤ 1 are 0, never used).

    They are the tables of :func:`hurwitz_tables` scaled to order one, ζ̃_p(Q) = (Qπ)^{−p} Z[Q, p] and
    η̃_p(Q) = (−1)^Q (Qπ)^{−p} Y[Q, p], so that a tail start Q of the double path can be any integer and
    high orders p neither under- nor overflow. The row ``top`` is the Hurwitz table at 30 digits; the rows
    below follow by the recurrences Z(Q) = 1 + r Z(Q+1), Y(Q) = 1 − r Y(Q+1), r = (Q/(Q+1))^p, in
    ``np.longdouble``: the carried relative error is multiplied by (Z−1)/Z < 1, resp. (1−Y)/Y ≤ 1
    (Y ≥ 1/2), per step, and each step adds one rounding: every entry keeps the starting row's rounding
    to double (1.1e-16) plus ≤ top·ε (ε of longdouble: 1.1e-19 with the 64-bit significand of x86-64;
    where longdouble is double, 2048 · 1.1e-16).
    """
    zt, at = hurwitz_tables(top, P, 30)
    with mpmath.workdps(30):
        scale = [(top * mpmath.pi) ** p for p in range(P)]
        Zt = np.array([float(z * c) for z, c in zip(zt, scale)], dtype=np.longdouble)
        Yt = np.array([float(a * c) * (1 if top % 2 == 0 else -1) for a, c in zip(at, scale)], dtype=np.longdouble)
    Z = np.zeros((top + 1, P))
    Y = np.zeros((top + 1, P))
    p = np.arange(P, dtype=np.longdouble)
    Z[top], Y[top] = Zt, Yt
    z, y = Zt, Yt
    for Q in range(top - 1, 0, -1):
        r = np.exp(p * np.log1p(np.longdouble(-1) / (Q + 1)))
        z = 1 + r * z
        y = 1 - r * y
        Z[Q], Y[Q] = z, y
    Z[:, :2] = Y[:, :2] = 0.0                     # the divergent columns
    return Z, Y


@functools.lru_cache(maxsize=16)
def binomial_coefficients_np(Jg, I):
    """B[j − 1, i] = 2 g_j binom(−j/2, i), j = 1..Jg, i = 0..I (floats): the acoustic tail
    ĉ_q(1, s) = Σ_{j,i} B[j − 1, i] (γk)^{−j} (w/k²)^i, w = (Ωs/γ)², k = qπ (Eq. 62 beyond the cutoff)."""
    g = g_coefficients(26)
    B = np.empty((Jg, I + 1))
    for j in range(1, Jg + 1):
        B[j - 1] = 2 * float(g[j - 1]) * np.concatenate([[1.0], np.cumprod((-j / 2 - np.arange(I)) / (np.arange(I) + 1))])
    return B


#: digits above the target at which the base tables of :func:`_arb_hurwitz_tables` are computed
_BASE_EXTRA_DIGITS = 20


@functools.lru_cache(maxsize=64)
def _arb_base_table(Qb, Pb, dps):
    """Fresh Hurwitz tables at Q_b, p < P_b, at dps + ``_BASE_EXTRA_DIGITS`` digits, as Arb balls."""
    zt, at = hurwitz_tables(Qb, Pb, dps + _BASE_EXTRA_DIGITS)
    with mpmath.workdps(dps + _BASE_EXTRA_DIGITS):
        return tuple(_arb.arb_rows([zt])[0]), tuple(_arb.arb_rows([at])[0])


@functools.lru_cache(maxsize=32)
def _arb_hurwitz_tables(Q0, P, dps):
    """The Hurwitz tables of :func:`hurwitz_tables` (Q₀, p < P) as Arb balls, for
    :func:`fsilib._arb.closed_form_tail`; a deterministic function of (Q₀, P, dps).

    The acoustic tail starts at a different Q₀ for nearly every s, and a fresh table costs ~3P Hurwitz
    zeta values (~0.3 s at P ≈ 200). The table at Q₀ is derived from a *base* table at
    Q_b = Q₀ − (Q₀ mod step) (step a power of two, a function of Q₀ and P only, so the result never
    depends on the call history) by the exact recurrences ζ̃_p(Q+1) = ζ̃_p(Q) − (Qπ)^{−p},
    η̃_p(Q+1) = η̃_p(Q) − (−1)^Q (Qπ)^{−p}. The subtraction costs entry p a relative factor
    (Q₀/Q_b)^p; the base is computed ``_BASE_EXTRA_DIGITS`` digits above the target and
    (Q₀/Q_b)^P ≤ 10^{EXTRA − 3} is enforced, so every entry keeps the target precision
    (the balls carry the error; :func:`fsilib._arb.closed_form_tail` checks the result's radius).
    """
    Pb = 32 * -(-P // 32)
    ratio = 10.0 ** ((_BASE_EXTRA_DIGITS - 3) / Pb)          # allowed Q₀/Q_b
    step = 1
    while 2 * step <= Q0 * (1 - 1 / ratio):
        step *= 2
    Qb = Q0 - Q0 % step
    if Qb < 1 or (Q0 / Qb) ** Pb > 10.0 ** (_BASE_EXTRA_DIGITS - 3):   # pragma: no cover - guard
        Qb = Q0
    zb, ab = _arb_base_table(Qb, Pb, dps)
    zb, ab = list(zb[:P]), list(ab[:P])
    if Qb < Q0:
        fl = _arb._flint
        with fl.ctx.workprec(int((dps + _BASE_EXTRA_DIGITS) * 3.33) + 24):
            pi_inv = 1 / fl.arb.pi()
            for q in range(Qb, Q0):
                x = pi_inv / q
                sign = 1 if q % 2 == 0 else -1
                xp = x * x
                for p in range(2, P):
                    zb[p] -= xp
                    ab[p] -= sign * xp
                    xp *= x
    return tuple(zb), tuple(ab)


def closed_form_tail(G, Q0, a, b):
    """Σ_{q≥Q₀} φ_m^q φ_n^q c(q) for c(q) ~ Σ_p G_p k^{−p}, k = qπ, at the current mpmath precision.

    With φ_m^q = (−1)^q E_m + O_m, E_m = Σ_j a[m, j] k^{−(4j+2)}, O_m = Σ_j b[m, j] k^{−(4j+4)}
    (:meth:`fsilib.beam.ProjectionParts.coefficients`), the tail is the bilinear form
    a Z₄ aᵀ + b Z₈ bᵀ + a W₆ bᵀ + b W₆ aᵀ with Hankel matrices Z_o[j, l] = Σ_p G_p ζ̃_{4j+4l+o+p}
    (W: the alternating sums η̃). Shared by the potential (G real) and acoustic (G complex) tails.
    Returns an object array (N, N).
    """
    J = a.shape[1]
    PG = len(G)
    if _arb.AVAILABLE:  # the Hankel products and the bilinear form in Arb matrices (radius checked)
        zb, ab = _arb_hurwitz_tables(Q0, 8 * J + 8 + PG, mpmath.mp.dps)
        return _arb.closed_form_tail(G, zb, ab, a, b)
    zt, at = hurwitz_tables(Q0, 8 * J + 8 + PG, mpmath.mp.dps)
    Z = [mpmath.fsum(G[p] * zt[i + p] for p in range(PG)) for i in range(8 * J + 8)]
    W = [mpmath.fsum(G[p] * at[i + p] for p in range(PG)) for i in range(8 * J + 8)]
    H = lambda X, off: mpmath.matrix([[X[4 * j + 4 * l + off] for l in range(J)] for j in range(J)])  # noqa: E731
    Am, Bm = mpmath.matrix(a.tolist()), mpmath.matrix(b.tolist())
    T = Am * H(Z, 4) * Am.T + Bm * H(Z, 8) * Bm.T + Am * H(W, 6) * Bm.T + Bm * H(W, 6) * Am.T
    return np.array(T.tolist(), dtype=object)


def cq1_static(alpha, gamma, Q, digits):
    """c_q(1) of the potential flow (Eqs. 44–45) for q = 0..Q−1 (float array or object array of mpf)."""
    if digits is None:
        q = np.arange(1, Q)
        return np.concatenate([[_g.c0_np(1.0, float(alpha))], _g.cq1_np(q, float(alpha), float(gamma))])
    with mpmath.workdps(digits):
        a, g = mpmath.mpf(alpha), mpmath.mpf(gamma)
        return np.array([_g.c0_mp(mpmath.mpf(1), a)] + [_g.cq1_mp(q, a, g) for q in range(1, Q)], dtype=object)


def tail_leading(N, Q, gamma):
    """Leading-order size of the omitted tail Σ_{q≥Q}: 8 λ_mλ_nτ_mτ_n/γ · π⁻⁵ ζ(5, Q) (max over m, n)."""
    parts = beam.projection_parts(N)
    a = np.abs(parts.coefficients(1)[0][:, 0])
    return float(np.max(np.outer(a, a)) * 2 / float(gamma) * float(mpmath.zeta(5, Q)) / math.pi**5)


def binomial_tail_coefficients(w, g, gamma, Jg, I, P):
    """Coefficients G_p (p < P) of the acoustic ĉ_q(1, s) ~ Σ_p G_p k^{−p} for q ≥ Q₀ (Eq. 62), w = (Ωs/γ)²:
    2 Σ_{j≤Jg} g_j κ_q^{−j} with κ_q^{−j} = (γk)^{−j} Σ_{i≤I} binom(−j/2, i) w^i k^{−2i}, at mpmath precision:
    w one number, G a list (Arb balls when python-flint imports). The double path's coefficients are
    :func:`binomial_coefficients_np`.
    """
    if _arb.AVAILABLE:   # G_p = Σ_i C[p, i] w^i with the real table C cached: one Arb product
        # kept as balls: closed_form_tail checks the radius of the tail it forms from them
        return _arb.polynomial_rows(_binomial_table(g, gamma, Jg, I, P, mpmath.mp.prec), w, I, balls=True)
    G = [mpmath.mpc(0)] * P
    gam = mpmath.mpf(gamma)
    for j in range(1, Jg + 1):
        base = 2 * g[j - 1] * gam ** (-j)
        bino, wp = mpmath.mpf(1), mpmath.mpc(1)
        for i in range(I + 1):
            p = j + 2 * i
            if p < P:
                G[p] += base * bino * wp
            bino *= (-mpmath.mpf(j) / 2 - i) / (i + 1)
            wp *= w
    return G


@functools.lru_cache(maxsize=32)
def _binomial_table(g, gamma, Jg, I, P, prec):
    """C[p, i] = 2 g_j γ^{−j} binom(−j/2, i), j = p − 2i (1 ≤ j ≤ Jg), as exact Arb balls, computed at
    the current precision ``prec``: the coefficients of G_p = Σ_i C[p, i] w^i."""
    gam = mpmath.mpf(gamma)
    C = [[mpmath.mpf(0)] * (I + 1) for _ in range(P)]
    for j in range(1, Jg + 1):
        base = 2 * g[j - 1] * gam ** (-j)
        bino = mpmath.mpf(1)
        for i in range(I + 1):
            if j + 2 * i < P:
                C[j + 2 * i][i] = base * bino
            bino *= (-mpmath.mpf(j) / 2 - i) / (i + 1)
    return _arb._flint.acb_mat(_arb.arb_rows(C))   # exact entries: one conversion, reused
