r"""ĉ_q(1, s) of Eq. (58) in double precision by the poles of G, for |κ_q| < ``radius(alpha)`` ≈ 22.6.

ĉ_q(1, s) = Δ_q G(z), z = κ_q² = (Ωs)² + k_q², with one meromorphic function G of z per confinement
ratio α (:mod:`fsilib.fluids._acoustic_taylor`). Its poles are the eigenvalues z = −μ_j² of the
annulus problem Lψ = ψ'' + ψ'/r − ψ/r² = zψ, ψ'(1) = ψ'(α) = 0; L is self-adjoint and negative
definite in the weight r, so they are real, negative and simple. At z = −μ², ψ = A J₁(μr) + B Y₁(μr)
and the boundary conditions give

    G(−μ²) = −N(μ) / (μ F(μ)),  F = J₁'(μ) Y₁'(αμ) − Y₁'(μ) J₁'(αμ),  N = J₁(μ) Y₁'(αμ) − Y₁(μ) J₁'(αμ),

so μ_j are the zeros of the cross product F (μ₁ ≈ 0.677 for α = 2, then μ_j ≈ (j − 1)π/(α − 1):
McMahon), and the residue of G in z at −μ_j² is ρ_j = 2N(μ_j)/F'(μ_j) (z + μ_j² = −2μ_j(μ − μ_j) to
first order). ρ_j > 0 (the eigenfunction expansion of the resolvent gives ρ_j = ψ_j(1)²/∫ψ_j² r dr: G is a Stieltjes
function), ρ_j → 2/(α − 1).

The zeros are bracketed by the sign changes of F on a grid of step π/(20(α − 1)) (no two zeros are
closer than ~π/(α − 1)), then polished by Newton in double precision (scipy's J₀, J₁, Y₀, Y₁ for
real arguments). That is not double precision: the phases μ and αμ carry ~ε·μ each and their
difference (α − 1)μ fixes the zero (measured against mpmath: 1.8e-15 relative at α = 1.05), and
2N/F' from double Bessel values is off by up to 6e-15 (α = 10, μ₁). The J poles of the sum are
therefore refined at 30 digits (:func:`_refine`, ~6 ms a pole with python-flint: 0.1 s at α = 2,
0.8 s at α = 10, once per α).

On the disc |z| ≤ r_u = radius(α)² (the Hankel form takes |κ| ≥ radius),

    G(z) = Σ_{j≤J} ρ_j / (z + μ_j²) + h(z),   h analytic in |z| < μ_{J+1}²,

with J the number of poles with μ_j < 2·radius (then r_u/μ_{J+1}² ≤ 1/4; one pole more when the
midpoint below would fall under √2·radius). h(z) = Σ_n b_n ζⁿ, ζ = z/R_c, with R_c = μ_c²,
μ_c = (μ_J + μ_{J+1})/2, half a pole spacing from both neighbours. Its Taylor coefficients are a discrete
Cauchy integral (FFT with ``NODES`` = 64 points) on |z| = R_c of G − Σ_{j≤J'} ρ_j/(z + μ_j²), where the
poles up to μ_{J'}² < 2R_c ≤ μ_{J'+1}² are removed so that the sampled function is analytic in
|z| < 2R_c and the aliasing error is ≤ 2^{−64} of its size; the exact coefficients
(ρ_j/μ_j²)(−R_c/μ_j²)ⁿ of the poles J < j ≤ J' are added back. G on the circle is the generated kernel
(|κ| = μ_c, half a spacing from every pole: well conditioned). The terms of the series at |z| ≤ r_u fall
like (r_u/μ_{J+1}²)ⁿ ≤ 4^{−n}; the number of terms T is the smallest n with (r_u/μ_{J+1}²)ⁿ ≤ 2^{−60}
(``SERIES_EPS``; 30 at most).
The rounding of the coefficients (ε times the size of h on the circle) is amplified by at most
1/(1 − r_u/R_c) ≤ 2 at |z| ≤ r_u.

A term then costs J + T multiply-adds (J = 15, T = 29 at α = 2; the pole sum in real arithmetic):
measured 0.2 µs against 4 µs for the 8 AMOS Bessel calls of the generated kernel (0.6 µs at α = 10). J grows like 2·radius·(α − 1)/π (~130 at α = 10); beyond ``MAX_POLES``
:func:`table` returns None and the generated kernel is kept.
"""
from __future__ import annotations

import functools
import math

import mpmath
import numpy as np
import scipy.special as _sp

from . import _acoustic_hankel as _hankel
from ._acoustic_taylor import _G

__all__ = ["poles", "table", "applies", "cq1"]

NODES = 64
#: largest number of poles in the partial-fraction sum; beyond it the generated kernel is kept
MAX_POLES = 200
#: ratio (r_u/μ_{J+1}²)^TERMS of the first omitted term of the series
SERIES_EPS = 2.0**-60
#: evaluation points are processed in chunks of about this many point-pole pairs (the temporaries
#: stay in cache: measured 10x slower per term at 4096 points × 130 poles than at 1024 × 130)
_PAIRS = 2**17


def _cross(mu, alpha):
    """F(μ), F'(μ) and N(μ) of the module docstring (floats, vectorized; J₁'' from Bessel's equation)."""
    def parts(x):
        j1, y1 = _sp.j1(x), _sp.y1(x)
        dj, dy = _sp.j0(x) - j1 / x, _sp.y0(x) - y1 / x
        c = 1.0 - 1.0 / (x * x)
        return j1, y1, dj, dy, -dj / x - c * j1, -dy / x - c * y1

    j1x, y1x, djx, dyx, ddjx, ddyx = parts(mu)
    _, _, djy, dyy, ddjy, ddyy = parts(alpha * mu)
    F = djx * dyy - dyx * djy
    dF = ddjx * dyy + alpha * djx * ddyy - ddyx * djy - alpha * dyx * ddjy
    N = j1x * dyy - y1x * djy
    return F, dF, N


@functools.lru_cache(maxsize=32)
def poles(alpha, mu_max):
    """(μ_j, ρ_j) for every zero μ_j ≤ mu_max of F (ascending; residues of G in z at −μ_j²)."""
    alpha = float(alpha)
    h = min(math.pi / (20 * (alpha - 1)), 0.05)
    mu = np.arange(1, int(mu_max / h) + 2) * h
    F = _cross(mu, alpha)[0]
    i = np.nonzero(np.signbit(F[:-1]) != np.signbit(F[1:]))[0]
    lo, hi = mu[i], mu[i + 1]
    m = lo - F[i] * (hi - lo) / (F[i + 1] - F[i])          # secant start inside the bracket
    for _ in range(50):
        F, dF, _N = _cross(m, alpha)
        new = np.clip(m - F / dF, lo, hi)
        done = np.all(np.abs(new - m) <= 1e-15 * m)
        m = new
        if done:
            break
    F, dF, N = _cross(m, alpha)
    keep = m <= mu_max
    return m[keep], (2.0 * N / dF)[keep]


def _refine(mu, alpha):
    """μ_j and ρ_j at 30 digits, rounded: one secant step on the generated denominator at κ = iμ
    (from the double zero: error ~1e-23), and ρ = δ(G(−p + δ) − G(−p − δ))/2, δ = 1e-10·p (error
    δ²|h'|) from the generated kernel; ~4 ms a pole with python-flint."""
    from .._generated import acoustic as _g

    out_mu, out_rho = np.empty(mu.size), np.empty(mu.size)
    with mpmath.workdps(30):
        a, zero, one = mpmath.mpf(alpha), mpmath.mpf(0), mpmath.mpf(1)
        for k, m in enumerate(mu):
            m0 = mpmath.mpf(m)
            h = m0 * mpmath.mpf(10) ** -10
            d0, d1 = (sum(_g.denominator_terms_mp(mpmath.mpc(0, x), a)) for x in (m0, m0 + h))
            m1 = m0 - mpmath.re(d0 * h / (d1 - d0))
            p = m1 * m1
            dl = p * mpmath.mpf(10) ** -10
            gp, gm = (_g.cq1_mp(mpmath.mpc(0, mpmath.sqrt(x)), 0, a, zero, one) for x in (p - dl, p + dl))
            out_mu[k], out_rho[k] = float(m1), float(mpmath.re(dl * (gp - gm) / 2))
    return out_mu, out_rho


@functools.lru_cache(maxsize=32)
def table(alpha):
    """(p, ρ, R_c, b) for α: p = μ_j², ρ_j (j ≤ J), the circle R_c and the coefficients b_n of h in
    ζ = z/R_c (n < TERMS); None where J > MAX_POLES."""
    alpha = float(alpha)
    rad = _hankel.radius(alpha)
    if 2 * rad * (alpha - 1) / math.pi > MAX_POLES + 2:     # McMahon count of the poles below 2·radius
        return None
    mu, rho = poles(alpha, 6 * rad + 4 * math.pi / (alpha - 1))   # beyond √2·μ_c
    J = int(np.searchsorted(mu, 2 * rad))                 # μ_j < 2·radius for j ≤ J
    if (mu[J - 1] + mu[J]) / 2 < math.sqrt(2) * rad:
        J += 1
    if J > MAX_POLES:
        return None
    mu_c = (mu[J - 1] + mu[J]) / 2
    Rc = mu_c * mu_c
    Jx = int(np.searchsorted(mu, math.sqrt(2) * mu_c))    # poles removed from the samples: μ_j² < 2R_c
    # only the J poles of the sum need 30-digit values: the poles J < j ≤ J' are removed from the
    # samples and their coefficients added back with the same values (their errors cancel)
    mu, rho = mu.copy(), rho.copy()
    mu[:J], rho[:J] = _refine(mu[:J], alpha)
    p = mu**2
    z = Rc * np.exp(2j * np.pi * np.arange(NODES) / NODES)
    vals = _G(z, alpha) - (rho[:Jx, None] / (z[None, :] + p[:Jx, None])).sum(axis=0)
    c = (np.fft.fft(vals) / NODES).real                    # G(z̄) = conj G(z): real coefficients
    x = rad * rad / p[J]
    terms = max(4, math.ceil(math.log(SERIES_EPS) / math.log(x)))
    n = np.arange(terms)
    b = c[:terms] + ((rho[J:Jx] / p[J:Jx])[:, None] * (-Rc / p[J:Jx, None]) ** n[None, :]).sum(axis=0)
    return p[:J], rho[:J], Rc, b


def applies(z, alpha):
    """Mask: |z| ≤ radius(α)² and a pole table exists for α (z = κ_q², broadcast)."""
    alpha = float(alpha)
    z = np.asarray(z)
    if table(alpha) is None:
        return np.zeros(z.shape, dtype=bool)
    return np.abs(z) <= _hankel.radius(alpha) ** 2


def cq1(z, q, alpha):
    """ĉ_q(1, s) = Δ_q G(z) for z = κ_q² and q (same shape; every element with :func:`applies` true)."""
    p, rho, Rc, b = table(float(alpha))
    z = np.asarray(z, dtype=complex)
    flat = z.ravel()
    out = np.empty(flat.shape, dtype=complex)
    chunk = min(16384, max(1024, _PAIRS // p.size))
    for k in range(0, flat.size, chunk):
        zz = flat[k:k + chunk]
        zeta = zz / Rc
        acc = np.full(zz.shape, b[-1], dtype=complex)
        for bn in b[-2::-1]:
            acc = acc * zeta + bn
        # Σ_j ρ_j/(z + p_j) in real arithmetic: 1/(x + p + iy) = (x + p − iy)/((x + p)² + y²)
        X = zz.real[:, None] + p[None, :]
        y = zz.imag
        D = 1.0 / (X * X + (y * y)[:, None])
        out[k:k + chunk] = acc + ((X * D) @ rho - 1j * y * (D @ rho))
    return np.where(np.asarray(q) == 0, 1.0, 2.0) * out.reshape(z.shape)


#: the estimate series reaches between 4 and 8 times the coverage (estimate_reach), or twice it where
#: the bands are dense (REACH_DENSE)
REACH_MIN, REACH_MAX, REACH_DENSE = 4.0, 8.0, 2.0


def estimate_reach(alpha, Omega, coverage):
    """How far the inversion's error-estimate series must reach: 1.5 μ₊/Ω, kept within 4 to 8 × coverage, or
    2 × coverage where the bands are dense.

    The rigid-wall annulus resonates at √(μ_j² + (qπγ)²)/Ω, a band per zero μ_j of the cross product
    F, onsets ~π/((α − 1)Ω) apart; μ₊ is the second μ_j with μ_j/Ω above the coverage. Where the bands
    above the coverage are sparse (small Ω, low coverage) a series that stops short of them misses
    them as the value does. The cap: as Ω → 0 the bands move out like 1/Ω (Fig. 10 reaches
    Ω ~ 1e-7), and 8 × was enough wherever measured (benchmarks/acoustic_coverage.py). Where even the
    first band above the coverage starts beyond the cap, a series reaching the cap sees no resonance
    that one reaching the floor misses, and the floor is kept (benchmarks/acoustic_coverage.py, the
    cases at Ω = 1e-3 and 1e-5)."""
    coverage, alpha, Omega = float(coverage), float(alpha), float(Omega)
    spacing = math.pi / (alpha - 1)
    near = 1.5 * (coverage + 3 * spacing / Omega)    # 1.5 × where the next two bands start, if dense
    if near <= REACH_DENSE * coverage:
        # c ≥ 9 spacings/Ω: between c and 2c start ≥ 9 bands, the error above c falls smoothly (like
        # c⁻³ … c⁻⁵), and a doubled series sees ≥ 87 % of it (benchmarks/acoustic_coverage.py)
        return REACH_DENSE * coverage
    if near <= REACH_MIN * coverage:
        return REACH_MIN * coverage          # dense bands: the next two start within three spacings
    mu, _ = poles(alpha, coverage * Omega + 3 * spacing + 1)
    onsets = mu[mu / Omega > coverage] / Omega
    if onsets.size == 0:
        return REACH_MAX * coverage
    if onsets[0] > REACH_MAX * coverage:
        return REACH_MIN * coverage          # no band within the cap
    band = onsets[1] if onsets.size > 1 else coverage + 2 * spacing / Omega
    return min(max(REACH_MIN * coverage, 1.5 * float(band)), REACH_MAX * coverage)
