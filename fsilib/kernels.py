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
* C_m^n: with κ_q − Ωs = (qπγ)²/(κ_q + Ωs) → e^{−2k(α−1)κ_q} = e^{−t_k s}(1 − k(α−1)(qπγ)²/(Ωs) + …)
  and the Parseval sums Σ_q Δ_q φ_m^q φ_n^q = δ_mn, Σ_q Δ_q (qπ)² φ_m^q φ_n^q = S_mn = ∫₀¹ φ_m' φ_n' dz:
  e^{−t_k s} [f_{k,1} δ_mn /(Ωs) + (f_{k,2} δ_mn − k(α−1)γ² f_{k,1} S_mn)/(Ωs)² + …]. The next sum,
  Σ_q Δ_q q⁴ φ_m^q φ_n^q, diverges: with φ_m^q ≈ (−1)^q φ_m'(1)/(qπ)² (A = φ_m'(1)φ_n'(1)/π⁴) the high
  vertical modes q ~ √(Ωs) give 2A f_{k,1}(2√π/3)(k(α−1)(πγ)²)^{3/2} (Ωs)^{−5/2} (a (t − t_k)^{3/2}
  term), and the s^{−3} coefficient carries the ζ-regularised (finite) part of that sum
  (``order`` = 4, the default: jump, slope, s^{−5/2}, s^{−3}).
The jumps are f_{j,1}/Ω: c_i: −1, 2√α, −2, 2√α, −2, … (geometric acoustics: cylindrical spreading
from the outer wall √α, pressure doubling at the rigid inner wall); C_n^n: 1, 2, 2, …; C_m^n, m ≠ n:
none (only the slope jumps, by the orthogonality of the modes). Each s^{−p} is represented by the
decaying e^{−t_j s}·(s + σ)^{−p} combination with the same expansion (time functions
(t − t_j)^{p−1} e^{−σ(t − t_j)}/(p−1)!, σ = 1), the remainder — continuous, with only
(t − t_j)^P-type singularities — is inverted by de Hoog's method with ``max_frequency`` directly
summed terms, and the subtracted part is added back in closed form. Fronts are subtracted up to
4 t_max (the period of the Fourier series). Measured (α = 2, γ = 0.2, Ω = 1, t ≤ 8, jumps included):
c_i: max_frequency 100 vs 150 agree to 8e-13 (0.1 s, 3e3 samples); C_2^2: 60 vs 100 to 8e-7, 100 vs
150 to 1.1e-6 (C_1^2: 2e-7), 3–5 s per sample set (the q-series of Ĉ costs ~1 ms per s). Error
estimate: de Hoog's (trapezoid vs midpoint) plus |kernel(order) − kernel(order − 1)| on the same
samples — the former alone underestimates C's error 15-fold (it cannot see the truncated expansion).

Every function returns a :class:`KernelValues`: the regular part on the grid (right limits at the
fronts), the coefficient of δ(t), the error estimate of the regular part, and how it was obtained.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import mpmath
import numpy as np

from . import beam
from .validation import MAX_MODES, check_digits, check_fluid, check_int, check_modes, check_real, check_times

__all__ = ["KernelValues", "fluid_kernel", "KERNEL_NAMES", "acoustic_fronts", "mode_slope_products"]

KERNEL_NAMES = ("c_i", "C_i", "C")

#: frequency up to which the Fourier series of the remainder is summed directly (times 1/Ω: the
#: kernels' time scale is Ω); measured for c_i (α = 2, Ω = 1, P = 4): 20 → 3e-6, 100 → 1e-9
DEFAULT_MAX_FREQUENCY = 100.0
#: order of the singular part subtracted at each front of c_i (C_m^n: 2, see the module docstring)
DEFAULT_ORDER_CI = 6
#: C_m^n: 1 jump, 2 slope, 3 the s^{-5/2} term of the high vertical modes, 4 the s^{-3} term
DEFAULT_ORDER_C = 4
#: decay rate of the representation (s + σ)^{-p} of the front terms s^{-p}
SIGMA = 1.0
#: the fronts are subtracted up to this multiple of t_max (the Fourier series has period 2T = 4 t_max)
FRONT_WINDOW = 4.0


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
    t : times (t > 0 for the viscous history term, whose 1/√t is singular at 0)
    m, n : mode indices (1-based) for C_m^n and C_i^n
    N : beam modes in the computation (default max(m, n))
    Q : vertical fluid modes (default: automatic, with the closed-form tail)
    digits, method : precision and inversion method (acoustic only; "dehoog" or "fourier")
    max_frequency : acoustic only: terms of the Fourier series summed directly up to this
        frequency (default ``DEFAULT_MAX_FREQUENCY / Omega``)
    order : acoustic only: order P of the singular part subtracted at each front (c_i, C_i:
        1..8, default 6; C: 1 or 2, default 2)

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
    kind = getattr(fluid, "name", "")
    if name == "c_i" and kind != "acoustic":
        raise ValueError(f"name = 'c_i' is the acoustic kernel of Eq. (61): fluid must be Acoustic, not {fluid!r}")
    zeros = np.zeros(t.shape)
    if kind in ("potential", "viscous"):
        from .fluids import Potential

        phi0 = beam.phi0(N)
        if name == "C_i":
            return KernelValues(t, zeros, float(phi0[n - 1]), zeros, "closed form (Eqs. 47, 54)")
        A = Potential(fluid.alpha, fluid.gamma).added_mass(N, Q=Q)
        a = float(np.real(A[n - 1, m - 1]))
        if kind == "potential":
            return KernelValues(t, zeros, a, zeros, "closed form (Eq. 47)")
        if np.any(t == 0):
            raise ValueError("t contains 0: the viscous history term 2/sqrt(pi beta t) is singular at t = 0; every t must be > 0")
        regular = 2 / np.sqrt(np.pi * fluid.beta * t) * ((1.0 if m == n else 0.0) + a)
        return KernelValues(t, regular, a, np.abs(regular) * 1e-15, "closed form (Eqs. 55-56)")
    if kind != "acoustic":
        raise ValueError(f"fluid = {fluid!r} has no fluid kernels: fluid must be Potential, Viscous or Acoustic")
    if method not in ("dehoog", "fourier"):
        raise ValueError(f"method = {method!r} is not valid for the acoustic kernels: method must be 'dehoog' "
                         "or 'fourier' (infinitely many poles on the imaginary axis: Talbot does not apply)")
    if max_frequency is None:
        max_frequency = DEFAULT_MAX_FREQUENCY / float(fluid.Omega)
    max_frequency = float(check_real("max_frequency", max_frequency, lo=0, lo_open=True,
                                     what="highest frequency summed directly"))
    hi = 4 if name == "C" else 8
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


def _quartic_finite_part(m, n, A, Q=20000):
    """Σ_{q≥1} (2 φ_m^q φ_n^q q⁴ − 2A) − A: the ζ-regularised Σ_q Δ_q φ_m^q φ_n^q q⁴ (double precision).

    φ_m^q φ_n^q = A/q⁴ + (−1)^q O(q⁻⁶) + O(q⁻⁸): the summand is alternating at O(q⁻²) and the mean of
    two consecutive partial sums removes it (remaining error ~Q⁻³).
    """
    P = beam.projections(max(m, n), Q)
    q = np.arange(1, Q + 1, dtype=float)
    terms = 2 * P[m - 1, 1:] * P[n - 1, 1:] * q ** 4 - 2 * float(A)
    part = np.cumsum(terms)
    return float((part[-1] + part[-2]) / 2 - float(A))


def acoustic_fronts(fluid, name, t_max, m=None, n=None, order=None, digits=None):
    """The fronts t_j ≤ FRONT_WINDOW·t_max and the singular part of the kernel at each.

    Returns a list of (t_j, d_j) with d_j[p−1] the coefficient of e^{−t_j s} s^{−p} (p = 1..order)
    in the large-s expansion of ĉ_i(1, s) (``name="c_i"``) or Ĉ_m^n(s) (``name="C"``); d_j[0] is the
    jump of the kernel at t_j. Double precision, or object arrays of mpf at ``digits``.
    """
    a, Om, gam = fluid.alpha, fluid.Omega, fluid.gamma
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
            delta = 1 if m == n else 0
            S = mode_slope_products(max(m, n), digits)[m - 1, n - 1]
            # large-q projections φ_m^q ≈ (−1)^q φ_m'(1)/(qπ)² (Eq. 9 by parts, φ_m'(0) = 0)
            slope = [beam.mode_shape(k, 1.0, derivative=1, digits=digits) for k in (m, n)]
            A = slope[0] * slope[1] / (mpmath.pi if digits else math.pi) ** 4
            I0 = 2 * (mpmath.sqrt(mpmath.pi) if digits else math.sqrt(math.pi)) / 3
            FP = _quartic_finite_part(m, n, A) if order >= 4 else 0
        for j in range(J + 1):
            tj = j * step if digits is None else j * (2 if name == "C" else 1) * (a - 1) * Om
            if name == "C":
                d = [f[j, 1] * delta / Om, (f[j, 2] * delta - j * (a - 1) * gam ** 2 * f[j, 1] * S) / Om ** 2]
                # Σ_q 2(A/q⁴)(f_1/Ωs)[e^{−βq²} − 1 + βq²], β = j(α−1)(πγ)²/(Ωs): the s^{−5/2} term
                pg = (mpmath.pi if digits else math.pi) * gam
                d.append(2 * A * f[j, 1] * I0 * (j * (a - 1) * pg ** 2) ** 1.5 / Om ** 2.5 if digits is None else
                         2 * A * f[j, 1] * I0 * (j * (a - 1) * pg ** 2) ** mpmath.mpf(1.5) / Om ** mpmath.mpf(2.5))
                if order >= 4:   # s^{-3}: the finite part (ζ(0) = −1/2) of the divergent Σ_q Δ_q φ_m^q φ_n^q (qπγ)⁴
                    bj = j * (a - 1)
                    d.append((f[j, 3] * delta - (f[j, 1] / 2 + bj * f[j, 2]) * gam ** 2 * S
                              + bj ** 2 * f[j, 1] / 2 * pg ** 4 * FP) / Om ** 3)
                d = d[:order]
            else:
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
    key = (tuple(sorted(fluid.parameters().items())), N, Q, dps, skey)
    if key not in _MEMO:
        if len(_MEMO) >= _MEMO_SIZE:
            _MEMO.pop(next(iter(_MEMO)))
        _MEMO[key] = fluid.kernels(s, N, Q=Q, digits=dps).C
    return _MEMO[key]


def _decaying_basis(d, sigma):
    """e_p with Σ_p e_p (s+σ)^{−p} = Σ_p d_p s^{−p} + O(s^{−P−1}) (triangular solve, current precision)."""
    P = len(d)
    e = [None] * P
    for nn in range(1, P + 1):
        acc = d[nn - 1]
        for p in range(1, nn):
            i = nn - p
            bi = 1
            for ii in range(i):
                bi = bi * (-p - ii) / (ii + 1)
            acc = acc - e[p - 1] * bi * sigma ** i
        e[nn - 1] = acc
    return e


def _acoustic_kernel(fluid, name, t, m, n, N, Q, digits, method, max_frequency, order, second=True):
    """The kernel with the singular parts to ``order`` subtracted; with ``second`` the same again at
    order − 1 (same samples of the fluid kernels, memoised) and |difference| added to the error
    estimate: de Hoog's own estimate (trapezoid vs midpoint) does not see the truncation of the
    singular expansion (measured for C_2^2: estimate 5e-8, actual 8e-7 at max_frequency = 60)."""
    from .laplace import invert

    t_max = float(np.max(t)) if np.max(t) > 0 else 1.0
    fronts = acoustic_fronts(fluid, "C" if name == "C" else "c_i", t_max, m=m, n=n, order=order, digits=digits)
    with mpmath.workdps(digits or 15):
        sigma = SIGMA if digits is None else mpmath.mpf(SIGMA)
        half = name == "C" and order >= 3
        basis = [(tj, _decaying_basis(list(d[:2]) + list(d[3:]) if half else list(d), sigma), d[2] if half else 0)
                 for tj, d in fronts]
        g52 = math.gamma(2.5) if digits is None else mpmath.gamma(mpmath.mpf(2.5))

    def singular(s):
        """Σ_j e^{−t_j s} Σ_p e_p (s+σ)^{−p} + 1/(s+1): the subtracted part (at the current precision).

        The carrier 1/(s+1) (inverse e^{−t}) keeps the series terms of the remainder away from exact
        zeros, where the resonance detector of fsilib.laplace takes log|a_k| = −inf (NaN results).
        """
        if s.dtype != object:
            out = 1 / (s + 1)
            for tj, e, h in basis:
                ex = np.exp(-tj * s)
                out = out + ex * (sum(e[p - 1] / (s + sigma) ** p for p in range(1, len(e) + 1))
                                  + h * (s + sigma) ** -2.5)
            return out
        out = np.empty(s.shape, dtype=object)
        for k, sv in enumerate(s):
            acc = 1 / (sv + 1)
            for tj, e, h in basis:
                ex = mpmath.exp(-tj * sv)
                acc += ex * (sum(e[p - 1] / (sv + sigma) ** p for p in range(1, len(e) + 1))
                             + h * (sv + sigma) ** mpmath.mpf(-2.5))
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
    settings = {"max_frequency": max_frequency, "order": order, "sigma": SIGMA,
                "fronts": [float(tj) for tj, _ in fronts], "jumps": [float(d[0]) for _, d in fronts]}
    if np.any(pos):
        res = invert(F, tf[pos], method=method, digits=digits, max_frequency=max_frequency,
                     singularities="imaginary-axis-infinite", t_max=t_max)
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
            for tj, e, h in basis:
                if tv >= float(tj):
                    x = tt - tj
                    ex = math.exp(-SIGMA * float(x)) if digits is None else mpmath.exp(-sigma * x)
                    acc += ex * (sum(e[p - 1] * x ** (p - 1) / math.factorial(p - 1) for p in range(1, len(e) + 1))
                                 + h * x ** 1.5 / g52)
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
