"""Time-domain fluid response functions of Eq. (36): c_i(t), C_i^n(t), C_m^n(t).

* potential flow (Eq. 47): C_i^n(t) = φ_n^0 δ(t), C_m^n(t) = A_mn δ(t) — pure Dirac terms;
* viscous boundary layer (Eqs. 54–56): C_i^n = φ_n^0 δ(t) and
  C_m^n(t) = A_mn δ(t) + 2/√(πβt) (δ_mn + A_mn) — a Dirac term plus a closed-form history term;
* acoustic flow (Eqs. 60–62): C_i^n(t) = φ_n^0 c_i(t), C_m^n(t) = Σ_q φ_m^q φ_n^q c_q(t), by
  numerical inversion of ĉ_i(1, s) and Ĉ_m^n(s) **with their singular parts at the wave fronts
  subtracted analytically** (below).

Acoustic kernels: fronts and their singular parts
-------------------------------------------------
The kernels jump at every arrival of a pressure wave on the beam: c_i(t) at t_j = j(α−1)Ω
(even j: the wave sent by the inner cylinder after j/2 round trips; odd j: the wave sent by the
outer cylinder, which moves too), C_n^n(t) at t_k = 2k(α−1)Ω. The transforms have infinitely
many poles on the imaginary axis, so a Fourier-series inversion of ĉ itself converges only like
the Fourier series of a function with jumps (measured with the jump at t = 0 subtracted: errors
0.1–0.3 after t = 2 for c_i, α = 2, Ω = 1).

The reflection expansion of :mod:`derivations.acoustic` (step 6; :meth:`Acoustic.front_series`)
writes ĉ_i(1, s) = Σ_j e^{−jκ(α−1)} P_j(κ), κ = Ωs, and ĉ_q(1, s) = Δ_q Σ_k e^{−2kκ_q(α−1)} P_k(κ_q).
Each piece is causal, so on 0 ≤ t ≤ t_max only the fronts t_j ≤ t_max contribute — but the pieces
themselves (built from I₁, K₁) contain the poles of a full disk and "hidden" fronts of waves through
the axis, which cancel only in the sum: inverted one by one with :func:`fsilib.laplace.invert_delayed`
they are wrong by 0.4–1.0 (measured), so they are **not** inverted. Instead their large-κ expansions
P_j ~ Σ_p f_{j,p} κ^{−p} give the singular part of the kernel at each front exactly:

* c_i: e^{−t_j s} Σ_{p ≤ P} f_{j,p} (Ωs)^{−p}, P = ``order`` (default 6);
* C_m^n (derivations.acoustic step 7, generated ``front_expansion``): front k of
  Ĉ_m^n = Σ_q w_q ĉ_q(1, s)/Δ_q, w_q = Δ_q φ_m^q φ_n^q, is e^{−t_k s} Σ_q w_q e^{−τ(κ_q − Ωs)} P_k(κ_q),
  τ = 2k(α−1). With κ_q − Ωs = (qπγ)²/(κ_q + Ωs) each summand is a power series in 1/(Ωs) whose
  coefficients are functions of x = (qπγ)²/(Ωs), and the q-sum of each is done by its Mellin
  transform: integer powers (Ωs)^{−n} carry the ζ-regularised moments D_j = Σ_q w_q q^{2j}
  (:func:`weight_moments`: D_0 = δ_mn, D_1 = ∫φ_m'φ_n'/π², D_2 = λ_m⁴δ_mn/π⁴, …), and the high
  vertical modes q ~ √(Ωs) (w_q ~ r_1 q^{−4} + r_2 q^{−8}, r_1 = 2φ_m'(1)φ_n'(1)/π⁴) give the
  half-integer powers (Ωs)^{−5/2}, (Ωs)^{−7/2}, …, i.e. (t − t_k)^{3/2}, (t − t_k)^{5/2}, … in time
  (the first, f_{k,1} r_1 √(2π)/6 · τ^{3/2}(πγ)³(Ωs)^{−5/2}, is the s^{−5/2} term of the previous
  version). At t = 0 (τ = 0) the same sum has integer powers only. ``order`` P subtracts the powers
  ν = 1, 2, 5/2, 3, …, (P + 2)/2 (:func:`front_powers`; default P = 10: up to s^{−6}, the remainder
  starts like (t − t_k)^{11/2}). Fronts beyond t_max are subtracted to ``FAR_ORDER_C`` = 4 only.
The jumps are f_{j,1}/Ω: c_i: −1, 2√α, −2, 2√α, −2, … (geometric acoustics: cylindrical spreading
from the outer wall √α, pressure doubling at the rigid inner wall); C_n^n: 1, 2, 2, …; C_m^n, m ≠ n:
none (only the slope jumps, by the orthogonality of the modes). Each family of powers s^{−ν},
s^{−ν−1}, … (integers; half-integers) is represented by the decaying e^{−t_j s}·(s + σ)^{−ν}
combination with the same expansion (time functions (t − t_j)^{ν−1} e^{−σ(t − t_j)}/Γ(ν), σ = 1),
the remainder — continuous, with only the singularities beyond the subtracted order — is inverted
by de Hoog's method with ``max_frequency`` directly summed terms, and the subtracted part is added
back in closed form. Fronts are subtracted up to 4 t_max (the period of the Fourier series); the
coefficients of the far ones grow like τ^{ν−1} (ν = 6 at t_k = 28: 2.6e5), and at full order their
terms, aliased from the end of the period with e^{−2aT} ≈ 1e-13, left errors of 1e-8 (order 10 vs 9:
1.2e-8, t_max = 7 vs 9: 4.8e-8; with order 4 beyond t_max: 5e-11 and 2e-9, the latter in the
small-t bands). Measured (α = 2, γ = 0.2, Ω = 1, 0 ≤ t ≤ 7 on a step of 0.05, fronts included): c_i:
max_frequency 60 vs 100 agree to 1.2e-11, 100 vs 150 to 3e-13 (0.1 s, 3e3 samples); C_m^n,
max_frequency 60 vs 100 (100 vs 150): order 10: C_1^1 6.7e-11 (1.7e-13), C_1^2 1.6e-10 (1.6e-12),
C_2^2 4.6e-10 (1.2e-11), largest in the small-t bands t ≤ 0.2 (beyond 0.2 from every front:
7e-13, 3e-12, 3e-11); the previous version (to s^{−3}): 4.4e-7 (1.1e-7), 6.9e-7 (9.8e-8),
2.4e-6 (3.6e-7), largest at the fronts. Against an independent inversion (Bromwich
integral by Gauss–Legendre quadrature on Re s = 1, W = 200–400, tests/test_time_domain_acoustic.py):
≤ 1e-10 for t > 0.25 (order 4: 8e-7); against de Hoog at 20 digits (t = 1.3, 2, 2.5): ≤ 6e-12.
2–4 s per sample set (the q-series of Ĉ costs ~1 ms per s). Error estimate: de Hoog's (trapezoid vs
midpoint) plus |kernel(order) − kernel(order − 1)| on the same samples — the former alone
underestimated C's error 15-fold with the expansion to s^{−3} (it cannot see the truncated
expansion).

Every function returns a :class:`KernelValues`: the regular part on the grid (right limits at the
fronts), the coefficient of δ(t), the error estimate of the regular part, and how it was obtained.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import mpmath
import numpy as np

from . import beam
from ._generated import acoustic as _ga
from .precision import solve_inputs
from .validation import MAX_MODES, check_digits, check_fluid, check_int, check_modes, check_real, check_times

__all__ = ["KernelValues", "fluid_kernel", "KERNEL_NAMES", "acoustic_fronts", "front_powers", "mode_slope_products",
           "weight_moments"]

KERNEL_NAMES = ("c_i", "C_i", "C")

#: frequency up to which the Fourier series of the remainder is summed directly (times 1/Ω: the
#: kernels' time scale is Ω); measured for c_i (α = 2, Ω = 1, P = 4): 20 → 3e-6, 100 → 1e-9
DEFAULT_MAX_FREQUENCY = 100.0
#: order of the singular part subtracted at each front of c_i (C_m^n: 2, see the module docstring)
DEFAULT_ORDER_CI = 6
#: C_m^n: 1 jump (s^{-1}), 2 slope (s^{-2}), 3 the s^{-5/2} term of the high vertical modes,
#: 4 s^{-3}, ..., P s^{-(P+2)/2} (derivations.acoustic step 7)
DEFAULT_ORDER_C = 10
#: highest order of the front expansion printed by derivations.acoustic (s^{-6})
MAX_ORDER_C = 10
#: decay rate of the representation (s + σ)^{-p} of the front terms s^{-p}
SIGMA = 1.0
#: the fronts are subtracted up to this multiple of t_max (the Fourier series has period 2T = 4 t_max)
FRONT_WINDOW = 4.0
#: C_m^n: order of the singular part at the fronts beyond t_max (kept only to smooth the periodic
#: extension of the Fourier series): their coefficients grow like τ^{ν−1} (ν = 6 at t_k = 28: 2.6e5),
#: and at full order their terms, aliased from the end of the period 2T = 4 t_max with e^{−2aT} ≈ 1e-13,
#: left errors of 1e-8 (measured, module docstring)
FAR_ORDER_C = 4


@dataclass(frozen=True)
class KernelValues:
    """A fluid kernel on a time grid: ``regular(t) + delta · δ(t)``."""

    t: np.ndarray
    regular: np.ndarray
    delta: float
    error_estimate: np.ndarray
    method: str
    settings: dict = field(default_factory=dict)


def _indices(name, m, n, N):
    if name == "C":
        m = check_modes(m, "m", what="beam mode of the impulsive motion")
        n = check_modes(n, "n", what="beam mode feeling the force")
        return m, n, max(m, n) if N is None else check_int("N", N, lo=max(m, n), hi=MAX_MODES)
    if name == "C_i":
        n = check_modes(n, "n", what="beam mode feeling the force")
        return None, n, n if N is None else check_int("N", N, lo=n, hi=MAX_MODES)
    return None, None, 1


def fluid_kernel(fluid, name, t, m=None, n=None, N=None, Q=None, digits=None, method="dehoog",
                 max_frequency=None, order=None):
    """The fluid kernel ``name`` ∈ {"c_i", "C_i", "C"} of a fluid model on the times t ≥ 0.

    Parameters
    ----------
    fluid : Potential, Viscous or Acoustic
    name : "c_i" (acoustic c_i(t) = c_i(1, t), Eq. 61), "C_i" (C_i^n, Eqs. 47, 54, 62) or
        "C" (C_m^n, Eqs. 47, 55–56, 62)
    t : times (t > 0 for the viscous history term, whose 1/√t is singular at 0); decimal strings
        are read as doubles, like ``max_frequency`` (the fluid's parameters, given as strings, are
        taken exactly with digits)
    m, n : mode indices (1-based) for C_m^n and C_i^n
    N : beam modes in the computation (default max(m, n))
    Q : vertical fluid modes (default: automatic, with the closed-form tail)
    digits, method : precision and inversion method (acoustic only; "dehoog" or "fourier")
    max_frequency : acoustic only: terms of the Fourier series summed directly up to this
        frequency (default ``DEFAULT_MAX_FREQUENCY / Omega``)
    order : acoustic only: order P of the singular part subtracted at each front (c_i, C_i:
        the powers s^{−1} … s^{−P}, 1..8, default 6; C: the powers s^{−1}, s^{−2}, s^{−5/2}, …,
        s^{−(P+2)/2} (:func:`front_powers`), 1..10, default 10)

    Returns
    -------
    KernelValues
        At a front t_j the value is the right limit (the kernel jumps there).
    """
    if name not in KERNEL_NAMES:
        raise ValueError(f"name = {name!r} is not a fluid kernel: name must be one of {KERNEL_NAMES}")
    t = check_times("t", t)
    if digits is not None:
        digits = check_digits(digits)
    m, n, N = _indices(name, m, n, N)
    check_fluid(fluid, N, digits)
    solve_inputs(digits, fluid)  # a float fluid parameter that is not an exact decimal warns at digits
    if name == "c_i" and name not in fluid.kernel_names:
        raise ValueError(f"name = 'c_i' is the acoustic kernel of Eq. (61): fluid must be Acoustic, not {fluid!r}")
    if name not in fluid.kernel_names:
        raise ValueError(f"fluid = {fluid!r} has no fluid kernels: fluid must be Potential, Viscous or Acoustic")
    return fluid.time_kernel(name, t, m, n, N, Q=Q, digits=digits, method=method, max_frequency=max_frequency,
                             order=order)


def _acoustic_time_kernel(fluid, name, t, m, n, N, Q, digits, method, max_frequency, order):
    """The acoustic kernel ``name`` by inversion (:meth:`fsilib.fluids.Acoustic.time_kernel`): checks the
    inversion's settings, then :func:`_acoustic_kernel`."""
    if method not in ("dehoog", "fourier"):
        raise ValueError(f"method = {method!r} is not valid for the acoustic kernels: method must be 'dehoog' "
                         "or 'fourier' (infinitely many poles on the imaginary axis: Talbot does not apply)")
    if max_frequency is None:
        max_frequency = DEFAULT_MAX_FREQUENCY / float(fluid.Omega)
    max_frequency = float(check_real("max_frequency", max_frequency, lo=0, lo_open=True,
                                     what="highest frequency summed directly"))
    hi = MAX_ORDER_C if name == "C" else 8
    order = (DEFAULT_ORDER_C if name == "C" else DEFAULT_ORDER_CI) if order is None else \
        check_int("order", order, lo=1, hi=hi, what="order of the singular part subtracted at each front")
    return _acoustic_kernel(fluid, name, t, m, n, N, Q, digits, method, max_frequency, order)


def mode_slope_products(N, digits=None):
    """S_mn = ∫₀¹ φ_m'(z) φ_n'(z) dz = Σ_q Δ_q (qπ)² φ_m^q φ_n^q (m, n = 1..N; Gauss–Legendre).

    The second Parseval sum of the cosine series of Eq. (9): the coefficient of the slope jumps of
    C_m^n(t) at the fronts (module docstring).
    """
    N = check_int("N", N, lo=1, what="number of beam modes")
    if digits is None:
        x, w = np.polynomial.legendre.leggauss(96)
        z = (x + 1) / 2
        d = np.array([beam.mode_shape(k, z, derivative=1) for k in range(1, N + 1)])
        return (d * w[None, :] / 2) @ d.T
    with mpmath.workdps(digits + 5):
        out = np.empty((N, N), dtype=object)
        for i in range(N):
            for j in range(i, N):
                f = lambda z, i=i, j=j: (beam.mode_shape(i + 1, z, derivative=1, digits=digits + 5)  # noqa: E731
                                         * beam.mode_shape(j + 1, z, derivative=1, digits=digits + 5))
                out[i, j] = out[j, i] = mpmath.quad(f, mpmath.linspace(0, 1, 5))
        return out


#: ζ-regularised moments D_j, j < N_MOMENTS, of the weight w_q = Δ_q φ_m^q φ_n^q (the front expansion
#: of derivations.acoustic step 7 uses D_0..D_5)
N_MOMENTS = 6
#: the moments' direct part runs over q < max(MOMENT_SPLIT, 8λ_N/π) (the large-q expansion of φ_m^q
#: converges for qπ > λ_m, geometrically with ratio (λ_N/qπ)⁴ per term)
MOMENT_SPLIT = 64
#: extra digits for the moments: the direct part cancels growing terms ~ q^{2j−4} (2j·log10 Q₀ digits)
MOMENT_GUARD_DIGITS = 30


@functools.lru_cache(maxsize=64)
def _weight_moments(m, n, digits, split):
    from .fluids._qseries import hurwitz_tables

    N = max(m, n)
    dps = (digits or 15) + MOMENT_GUARD_DIGITS
    with mpmath.workdps(dps):
        lam_N = float(beam.eigenvalue(N))
        k0 = split * math.pi
        # terms of the large-k expansion: each 4 powers of k gain (λ_N/k₀)⁴; plus the 2j powers of q^{2j}
        J = int(math.ceil((dps + 5) / (4 * math.log10(k0 / lam_N)))) + N_MOMENTS // 2 + 2
        a, b = beam.projection_parts(N, digits=dps).coefficients(J)
        a, b = a[[m - 1, n - 1]], b[[m - 1, n - 1]]
        c = [mpmath.mpf(0)] * (8 * J + 9)    # φ_mφ_n, non-alternating part: Σ c_p k^{−p}
        d = [mpmath.mpf(0)] * (8 * J + 9)    # alternating part: (−1)^q Σ d_p k^{−p}
        for j in range(J):
            for l in range(J):
                c[4 * (j + l) + 4] += a[0, j] * a[1, l]
                c[4 * (j + l) + 8] += b[0, j] * b[1, l]
                d[4 * (j + l) + 6] += a[0, j] * b[1, l] + b[0, j] * a[1, l]
        Pmax = 4 * J                         # beyond it the products above are incomplete
        pi = mpmath.pi
        w = beam.projections(N, split - 1, digits=dps)
        w = [(1 if q == 0 else 2) * w[m - 1, q] * w[n - 1, q] for q in range(split)]
        zt, at = hurwitz_tables(split, Pmax + 1, dps)
        D = []
        for j in range(N_MOMENTS):
            # Σ_{q≥1} [w_q q^{2j} − poly_j(q)] + FP Σ_{q≥1} poly_j(q), poly_j: the terms q^{2j−p}, p ≤ 2j,
            # of the expansion; FP Σ q^{2l} = ζ(−2l) = 0 (l ≥ 1), −1/2 (l = 0); FP Σ (−1)^q q^{2l} = −η(−2l)
            # likewise; the rest (p > 2j) from split on: Hurwitz ζ values
            def poly(q, j=j):
                return mpmath.fsum(2 * (c[p] + (-1) ** q * d[p]) * pi ** -p * mpmath.mpf(q) ** (2 * j - p)
                                   for p in range(4, 2 * j + 1, 2))
            direct = mpmath.fsum(w[q] * mpmath.mpf(q) ** (2 * j) - poly(q) for q in range(1, split))
            fp = -(c[2 * j] + d[2 * j]) * pi ** (-2 * j) if 2 * j >= 4 else 0
            tail = mpmath.fsum(2 * (c[p] * zt[p - 2 * j] + d[p] * at[p - 2 * j])
                               for p in range(max(4, 2 * j + 2), Pmax + 1, 2)) * pi ** (-2 * j)
            D.append((w[0] if j == 0 else 0) + direct + fp + tail)
        r = (2 * c[4] / pi ** 4, 2 * c[8] / pi ** 8)
        return tuple(D), r


def weight_moments(m, n, digits=None, split=None):
    """ζ-regularised moments and large-q terms of the weight w_q = Δ_q φ_m^q φ_n^q of Ĉ_m^n (Eq. 62).

    Returns ``(D, r)``: D_j = Σ_{q≥0} w_q q^{2j} (j < N_MOMENTS; D_0 = δ_mn and D_1 = ∫φ_m'φ_n'/π² by
    Parseval, j ≥ 2 the analytic continuation of the Dirichlet series Σ_q w_q q^{−z} to z = −2j) and
    r = (r_1, r_2), w_q = r_1 q^{−4} + r_2 q^{−8} + … + (−1)^q O(q^{−6}) (r_1 = 2φ_m'(1)φ_n'(1)/π⁴):
    the inputs of the front expansion of derivations.acoustic step 7.

    The sums use the exact parity split φ_m^q = (−1)^q E_m(qπ) + O_m(qπ) (:func:`fsilib.beam.projection_parts`):
    q < ``split`` directly, q ≥ ``split`` by the convergent large-q expansion with Hurwitz ζ values,
    the polynomial part of the expansion regularised with ζ(−2l), η(−2l) (0 for l ≥ 1, ∓1/2 for l = 0).
    The result does not depend on ``split`` (a check; default max(MOMENT_SPLIT, ⌈8λ_N/π⌉), N = max(m, n)).
    Floats, or mpf at ``digits``.
    """
    m = check_modes(m, "m", what="beam mode")
    n = check_modes(n, "n", what="beam mode")
    if digits is not None:
        digits = check_digits(digits)
    lo = int(math.ceil(4 * float(beam.eigenvalue(max(m, n))) / math.pi))
    if split is None:
        split = max(MOMENT_SPLIT, 2 * lo)
    split = check_int("split", split, lo=lo, hi=100000, what="first q of the closed-form tail (> 4 lambda_N/pi)")
    D, r = _weight_moments(min(m, n), max(m, n), digits, split)
    if digits is None:
        return tuple(float(v) for v in D), tuple(float(v) for v in r)
    with mpmath.workdps(digits):
        return tuple(+v for v in D), tuple(+v for v in r)


def front_powers(name, order):
    """The powers ν of the terms e^{−t_j s} s^{−ν} subtracted at each front (``order`` P):
    c_i: ν = 1..P; C: ν = 1, 2, 5/2, 3, …, (P + 2)/2 (half-integers: the high vertical modes)."""
    if name == "C":
        return [1.0] + [1 + i / 2 for i in range(2, order + 1)]   # no s^{−3/2} term (step 7)
    return [float(p) for p in range(1, order + 1)]


def acoustic_fronts(fluid, name, t_max, m=None, n=None, order=None, digits=None):
    """The fronts t_j ≤ FRONT_WINDOW·t_max and the singular part of the kernel at each.

    Returns a list of (t_j, d_j) with d_j[i] the coefficient of e^{−t_j s} s^{−ν_i} in the large-s
    expansion of ĉ_i(1, s) (``name="c_i"``) or Ĉ_m^n(s) (``name="C"``), ν_i = ``front_powers(name,
    order)[i]`` (c_i: ν = 1, 2, 3, …; C: ν = 1, 2, 5/2, 3, …); d_j[0] is the jump of the kernel at t_j.
    Double precision, or object arrays of mpf at ``digits``.
    """
    a, Om, gam = fluid.alpha, fluid.Omega, fluid.gamma
    if digits is None:  # the double path from the doubles (an exact mpf of a string rounded once)
        a, Om, gam = float(a), float(Om), float(gam)
    if name == "C":
        order = DEFAULT_ORDER_C if order is None else order
        step = 2 * (float(a) - 1) * float(Om)
    else:
        order = DEFAULT_ORDER_CI if order is None else order
        step = (float(a) - 1) * float(Om)
    J = int(math.ceil(FRONT_WINDOW * float(t_max) / step)) + 1
    with mpmath.workdps(digits or 15):
        if digits is not None:
            a, Om, gam = mpmath.mpf(a), mpmath.mpf(Om), mpmath.mpf(gam)
        f = fluid.front_series("c_i" if name == "c_i" else "c_q", J, digits=digits)
        out = []
        if name == "C":
            # derivations.acoustic step 7: T_k(s) = Σ_ν c_ν (Ωs)^{−ν} from f_{k,p}, the regularised
            # moments D_j of w_q = Δ_q φ_m^q φ_n^q and its large-q terms r_i q^{−4i}
            D, r = weight_moments(m, n, digits)
            # D_0 = δ_mn exactly (Parseval; the sum agrees to 1e-45): no jump of C_m^n, m ≠ n, at any
            # front and C_m^n(0+) = δ_mn/Ω exactly
            D = (float(m == n) if digits is None else mpmath.mpf(int(m == n)),) + tuple(D[1:])
            pg = (mpmath.pi if digits else math.pi) * gam
            backend = "mp" if digits else "np"
            nf = len(D)
            for j in range(J + 1):
                fj = list(f[j, 1:nf + 1])
                if j == 0:
                    c = getattr(_ga, "front_expansion_origin_" + backend)(pg, *fj, *D, r[0])
                    tj = 0.0 if digits is None else mpmath.mpf(0)
                else:
                    tau = 2 * j * (a - 1)
                    c = getattr(_ga, "front_expansion_" + backend)(tau, pg, *fj, *D, *r)
                    tj = tau * Om
                half = mpmath.mpf(1) / 2 if digits else 0.5
                d = [c[0] / Om] + [c[i] / Om ** (1 + i * half) for i in range(2, order + 1)]
                out.append((tj, np.array(d, dtype=float if digits is None else object)))
            return out
        for j in range(J + 1):
            tj = j * step if digits is None else j * (a - 1) * Om
            d = [f[j, p] / Om ** p for p in range(1, order + 1)]
            out.append((tj, np.array(d, dtype=float if digits is None else object)))
        return out


_MEMO = {}
#: kernel sample sets kept (C_1^2, C_2^2, C_3^2 on one grid share one set: Ĉ is computed as a matrix)
_MEMO_SIZE = 4


def _memo_kernels(fluid, s, N, Q, dps):
    """Ĉ(s) (len(s), N, N) of an acoustic model, memoised on (parameters, N, Q, precision, s)."""
    if s.dtype != object:
        skey = s.tobytes()
    else:
        skey = tuple((x.real, x.imag) for x in s)
    key = (tuple(sorted(fluid.parameters().items())), tuple(sorted(fluid.options().items())), N, Q, dps, skey)
    if key not in _MEMO:
        if len(_MEMO) >= _MEMO_SIZE:
            _MEMO.pop(next(iter(_MEMO)))
        _MEMO[key] = fluid.kernels(s, N, Q=Q, digits=dps).C
    return _MEMO[key]


def _decaying_basis(d, sigma, nu0=1):
    """e_i with Σ_i e_i (s+σ)^{−(ν₀+i)} = Σ_i d_i s^{−(ν₀+i)} + O(s^{−ν₀−P}) (triangular solve, current
    precision): (s+σ)^{−ν} = Σ_l binom(−ν, l) σ^l s^{−ν−l}."""
    P = len(d)
    e = [None] * P
    for nn in range(P):
        acc = d[nn]
        for p in range(nn):
            nu = nu0 + p
            bi = 1
            for ii in range(nn - p):
                bi = bi * (-nu - ii) / (ii + 1)
            acc = acc - e[p] * bi * sigma ** (nn - p)
        e[nn] = acc
    return e


def _front_families(nus, d, sigma, mp):
    """Split the terms d_i s^{−ν_i} of one front into families of consecutive powers ν₀, ν₀+1, …
    (integers; half-integers) and write each in the decaying basis (s+σ)^{−ν}: [(ν₀, [e_0, e_1, …])]."""
    out = []
    for frac in (0.0, 0.5):
        idx = [i for i, nu in enumerate(nus) if nu % 1 == frac]
        if not idx:
            continue
        nu0 = nus[idx[0]]
        assert [nus[i] for i in idx] == [nu0 + k for k in range(len(idx))]
        nu0 = (mpmath.mpf(int(2 * nu0)) / 2) if mp else nu0
        out.append((nu0, _decaying_basis([d[i] for i in idx], sigma, nu0)))
    return out


def _acoustic_kernel(fluid, name, t, m, n, N, Q, digits, method, max_frequency, order, second=True):
    """The kernel with the singular parts to ``order`` subtracted; with ``second`` the same again at
    order − 1 (same samples of the fluid kernels, memoised) and |difference| added to the error
    estimate: de Hoog's own estimate (trapezoid vs midpoint) does not see the truncation of the
    singular expansion (measured for C_2^2 with the expansion to s^{−3}: estimate 5e-8, actual 8e-7
    at max_frequency = 60)."""
    from .laplace import invert

    t_max = float(np.max(t)) if np.max(t) > 0 else 1.0
    kind = "C" if name == "C" else "c_i"
    fronts = acoustic_fronts(fluid, kind, t_max, m=m, n=n, order=order, digits=digits)
    nus = front_powers(kind, order)
    mp = digits is not None
    with mpmath.workdps(digits or 15):
        sigma = mpmath.mpf(SIGMA) if mp else SIGMA
        # per front: [(ν₀, e, 1/Γ(ν₀ + i))]
        basis = []
        for tj, d in fronts:
            P = len(d) if kind != "C" or float(tj) <= t_max * (1 + 1e-12) else min(len(d), FAR_ORDER_C)
            fam = _front_families(nus[:P], list(d[:P]), sigma, mp)
            basis.append((tj, [(nu0, e, [1 / (mpmath.gamma(nu0 + i) if mp else math.gamma(nu0 + i))
                                         for i in range(len(e))]) for nu0, e in fam]))

    def singular(s):
        """Σ_j e^{−t_j s} Σ_ν e_ν (s+σ)^{−ν} + 1/(s+1): the subtracted part (at the current precision).

        The carrier 1/(s+1) (inverse e^{−t}) keeps the series terms of the remainder away from exact
        zeros, where the resonance detector of fsilib.laplace takes log|a_k| = −inf (NaN results).
        """
        if s.dtype != object:
            out = 1 / (s + 1)
            lg = np.log(s + sigma)
            for tj, fam in basis:
                acc = 0
                for nu0, e, _ in fam:
                    acc = acc + sum(ei * np.exp(-(nu0 + i) * lg) for i, ei in enumerate(e))
                out = out + np.exp(-tj * s) * acc
            return out
        out = np.empty(s.shape, dtype=object)
        for k, sv in enumerate(s):
            acc = 1 / (sv + 1)
            lg = mpmath.log(sv + sigma)
            for tj, fam in basis:
                part = 0
                for nu0, e, _ in fam:
                    part += sum(ei * mpmath.exp(-(nu0 + i) * lg) for i, ei in enumerate(e))
                acc += mpmath.exp(-tj * sv) * part
            out[k] = acc
        return out

    if name == "C":
        def F(s):
            dps = None if s.dtype != object else mpmath.mp.dps   # samples at the inversion's precision
            C = _memo_kernels(fluid, s, N, Q, dps)[:, n - 1, m - 1]
            if dps is None:
                return C - singular(s)
            with mpmath.workdps(dps):
                return C - singular(s)
    else:
        def F(s):
            dps = None if s.dtype != object else mpmath.mp.dps
            ci = fluid.c_i(1.0, s, digits=dps)
            if dps is None:
                return ci - singular(s)
            with mpmath.workdps(dps):
                return ci - singular(s)

    tf = np.asarray(t, dtype=float)
    pos = tf > 0
    values = np.zeros(tf.shape, dtype=float if digits is None else object)
    err = np.zeros(tf.shape)
    settings = {"max_frequency": max_frequency, "order": order, "sigma": SIGMA, "powers": nus,
                "far_order": FAR_ORDER_C if kind == "C" else order,
                "fronts": [float(tj) for tj, _ in fronts], "jumps": [float(d[0]) for _, d in fronts]}
    if np.any(pos):
        res = invert(F, tf[pos], method=method, digits=digits, max_frequency=max_frequency,
                     singularities="imaginary-axis-infinite", t_max=t_max,
                     **fluid.estimate_settings(max_frequency, method))
        err[pos] = np.asarray(res.error_estimate, dtype=float)
        settings["inversion"] = res.settings
        with mpmath.workdps(digits or 15):
            values[pos] = res.values
    # the subtracted part in closed form (u(t − t_j) with the right limit at t = t_j); at t = 0 the
    # remainder vanishes (it is continuous and starts from rest), so the kernel is the first jump
    with mpmath.workdps(digits or 15):
        for k, tv in enumerate(tf):
            tt = tv if digits is None else mpmath.mpf(tv)
            acc = 0.0 if digits is None else mpmath.mpf(0)
            if tv > 0:
                acc += math.exp(-tv) if digits is None else mpmath.exp(-tt)
            for tj, fam in basis:
                if tv >= float(tj):   # L⁻¹[(s+σ)^{−ν}] = x^{ν−1} e^{−σx}/Γ(ν), x = t − t_j
                    x = tt - tj
                    ex = math.exp(-SIGMA * float(x)) if digits is None else mpmath.exp(-sigma * x)
                    for nu0, e, ig in fam:
                        acc += ex * sum(ei * gi * (x ** (nu0 + i - 1) if x > 0 else (1 if nu0 + i == 1 else 0))
                                        for i, (ei, gi) in enumerate(zip(e, ig)))
            values[k] = values[k] + acc
        if name == "C_i":
            phi = beam.phi0(N, digits=digits)[n - 1]
            values = values * phi
            err = err * abs(float(phi))
    if second and order > 1:
        low = _acoustic_kernel(fluid, name, t, m, n, N, Q, digits, method, max_frequency, order - 1, second=False)
        with mpmath.workdps(digits or 15):
            err = err + np.array([abs(float(u - v)) for u, v in zip(values, low.regular)])
        settings["order_difference"] = True
    method_name = f"{method} on the remainder after the singular parts at the fronts (order {order})"
    return KernelValues(t, values, 0.0, err, method_name, settings)
