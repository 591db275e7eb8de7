"""The clamped-free beam *in vacuo* (paper §2, Eqs. 1–9): eigenvalues, mode shapes, projections.

Everything here evaluates kernels derived and printed by :mod:`derivations.beam`
(``fsilib/_generated/beam.py``); nothing is re-derived at run time.

* λ_n, the n-th root of the characteristic equation 1 + cos λ cosh λ = 0 (Eqs. 5–6), by Newton's
  method on the bounded form g(λ) = cos λ + sech λ from the asymptotic start
  λ⁰ + 2ε e^{−λ⁰} − 4 e^{−2λ⁰}, λ⁰ = π/2 + π(n−1), ε = (−1)^{n+1};
* φ_n(z) of Eq. (6) and its first three derivatives, written with decaying exponentials only
  (Eq. 6 as printed loses all accuracy in double precision beyond n ≈ 12–15); normalised, Eq. (7);
* φ_m^q = ∫₀¹ φ_m(z) cos(qπz) dz (Eq. 9) in closed form, split by parity:
  φ_m^q = (−1)^q E_m(qπ) + O_m(qπ), E_m(k) = 2λ_m τ_m k²/(k⁴ − λ_m⁴), O_m(k) = 2σ_m λ_m³/(λ_m⁴ − k⁴),
  with σ_m of Eq. (6) and τ_m = sinh λ_m − σ_m cosh λ_m = sin λ_m sinh λ_m/(sin λ_m + sinh λ_m).

Precision: ``digits=None`` → numpy double precision; ``digits=D`` (D ≥ 15) → mpmath at D digits,
results are mpf or numpy object arrays of mpf.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mpmath
import numpy as np

from fsilib import validation
from fsilib._generated import beam as _g

__all__ = ["eigenvalue", "eigenvalues", "frequencies", "mode_shape", "mode_shape_eq6", "projections",
           "phi0", "projection_parts", "ProjectionParts"]

_MODE_SHAPE_NP = (_g.mode_shape_d0_np, _g.mode_shape_d1_np, _g.mode_shape_d2_np, _g.mode_shape_d3_np)
_MODE_SHAPE_MP = (_g.mode_shape_d0_mp, _g.mode_shape_d1_mp, _g.mode_shape_d2_mp, _g.mode_shape_d3_mp)
_GUARD_DIGITS = 10


# --------------------------------------------------------------------------------------------
# validation helpers
def _check_n(n, name="n"):
    return validation.check_int(name, n, lo=1, what="beam mode number, n >= 1")


def _check_N(N):
    return validation.check_int("N", N, lo=1, what="number of beam modes")


def _check_digits(digits):
    return None if digits is None else validation.check_digits(digits)


def _check_z(z, digits):
    """z in [0, 1]: a float array (double) or an object array of mpf (digits given)."""
    what = "dimensionless height along the beam"
    if digits is None:
        try:
            arr = np.asarray(z, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"z = {z!r} is not real: z must be >= 0 and <= 1 ({what})") from None
        if isinstance(z, bool) or (np.ndim(z) == 0 and not isinstance(z, (int, float, np.number, np.ndarray, mpmath.mpf))):
            raise ValueError(f"z = {z!r} is not a real number: z must be >= 0 and <= 1 ({what})")
        return validation.check_array("z", arr, lo=0, hi=1, what=what)
    arr = np.asarray(z, dtype=object)
    out = np.empty(arr.shape, dtype=object)
    for idx, v in np.ndenumerate(arr):
        v = validation.check_real("z", v, lo=0, hi=1, what=what)
        out[idx] = mpmath.mpf(v)
    return out


# --------------------------------------------------------------------------------------------
# eigenvalues
def _asymptotic_start(n):
    """(λ⁰, ε): λ⁰ = π/2 + π(n−1), ε = (−1)^{n+1}."""
    return (n - 0.5) * math.pi, (1 if n % 2 else -1)


@functools.lru_cache(maxsize=None)
def _eigenvalue_double(n):
    lam0, eps = _asymptotic_start(n)
    lam = float(_g.eigenvalue_guess_np(lam0, eps))
    for _ in range(60):
        step = float(_g.char_scaled_np(lam) / _g.char_scaled_derivative_np(lam))
        lam -= step
        if abs(step) <= 2 * np.finfo(float).eps * lam:
            break
    else:  # pragma: no cover - Newton from the asymptotic start converges in < 10 steps for every n
        raise RuntimeError(f"Newton iteration for lambda_{n} did not converge")
    return lam


@functools.lru_cache(maxsize=None)
def _eigenvalue_mp(n, digits):
    with mpmath.workdps(digits + _GUARD_DIGITS):
        lam0 = mpmath.pi * (n - mpmath.mpf(1) / 2)
        guess = _g.eigenvalue_guess_mp(lam0, 1 if n % 2 else -1)
        lam = mpmath.findroot(_g.char_scaled_mp, guess, df=_g.char_scaled_derivative_mp, solver="newton")
    with mpmath.workdps(digits):
        return +lam


def eigenvalue(n, digits=None):
    """λ_n, the n-th positive root of 1 + cos λ cosh λ = 0 (paper Eqs. 5–6).

    Parameters
    ----------
    n : int
        Mode number, n >= 1.
    digits : int, optional
        None for double precision; otherwise the number of decimal digits (>= 15).

    Returns
    -------
    float or mpmath.mpf
        λ_n (λ_1 = 1.8751, λ_2 = 4.6941, ...; λ_n → π/2 + π(n−1) + 2(−1)^{n+1} e^{−λ_n}).
        Cached per (n, digits).
    """
    n = _check_n(n)
    digits = _check_digits(digits)
    return _eigenvalue_double(n) if digits is None else _eigenvalue_mp(n, digits)


def eigenvalues(N, digits=None):
    """λ_1 … λ_N (Eqs. 5–6) as an array of shape (N,) (float, or object array of mpf).

    The roots of 1 + cos λ cosh λ = 0, the classical clamped-free values 1.87510, 4.69409, 7.85476,
    tending to (n − ½)π:

    >>> [round(float(x), 5) for x in eigenvalues(3)]
    [1.8751, 4.69409, 7.85476]
    >>> lam = eigenvalues(4, digits=30)
    >>> with mpmath.workdps(30):
    ...     bool(abs(lam[0] - mpmath.findroot(lambda x: 1 + mpmath.cos(x) * mpmath.cosh(x), 1.9)) < 1e-28)
    True
    >>> bool(abs(float(lam[3]) - 3.5 * math.pi) < 1e-4)
    True
    """
    N = _check_N(N)
    digits = _check_digits(digits)
    if digits is None:
        return np.array([_eigenvalue_double(n) for n in range(1, N + 1)])
    return np.array([_eigenvalue_mp(n, digits) for n in range(1, N + 1)], dtype=object)


def frequencies(N, W, digits=None):
    """Modal frequencies ω_n = W λ_n², n = 1..N (paper §2, after Eq. 5; W of Eq. 3).

    Parameters
    ----------
    N : int
        Number of modes (>= 1).
    W : float
        Dimensionless frequency W of Eq. (3), > 0.
    digits : int, optional
        None (double) or decimal digits (>= 15).
    """
    N = _check_N(N)
    W = validation.check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency, Eq. 3")
    digits = _check_digits(digits)
    lam = eigenvalues(N, digits)
    if digits is None:
        return float(W) * lam**2
    with mpmath.workdps(digits):
        Wm = mpmath.mpf(W)
        return np.array([Wm * l**2 for l in lam], dtype=object)


# --------------------------------------------------------------------------------------------
# mode shapes
def _sigma(lam, digits):
    return _g.sigma_np(lam) if digits is None else _g.sigma_mp(lam)


def mode_shape(n, z, derivative=0, digits=None):
    """φ_n^{(derivative)}(z), the normalised clamped-free mode shape of Eq. (6) or a derivative of it.

    Evaluated in the stable form (decaying exponentials only, see :mod:`derivations.beam`)

        φ_n(z) = a_n e^{λ_n(z−1)} + b_n e^{−λ_n z} − cos λ_n z + σ_n sin λ_n z,

    a_n = (1 − σ_n) e^{λ_n}/2, b_n = (1 + σ_n)/2, identical to Eq. (6) but accurate for every n.
    φ_n satisfies Eq. (5) and the boundary conditions of Eq. (2), and ∫₀¹ φ_n φ_m dz = δ_nm (Eq. 7).

    Parameters
    ----------
    n : int
        Mode number, n >= 1.
    z : float or array_like
        Height(s) in [0, 1] (z = 0 clamped end, z = 1 free end).
    derivative : int
        0, 1, 2 or 3: the order of d/dz.
    digits : int, optional
        None (double) or decimal digits (>= 15).

    Returns
    -------
    float, mpf or array
        Same shape as z.
    """
    n = _check_n(n)
    derivative = validation.check_int("derivative", derivative, lo=0, hi=3, what="order of d/dz")
    digits = _check_digits(digits)
    lam = eigenvalue(n, digits)
    if digits is None:
        zz = _check_z(z, None)
        out = _MODE_SHAPE_NP[derivative](lam, zz)
        return out if np.ndim(z) else float(out)
    with mpmath.workdps(digits):
        zz = _check_z(z, digits)
        f = _MODE_SHAPE_MP[derivative]
        out = np.empty(zz.shape, dtype=object)
        for idx, v in np.ndenumerate(zz):
            out[idx] = f(lam, v)
    return out if np.ndim(z) else out[()]


def mode_shape_eq6(n, z, digits=None):
    """φ_n(z) by Eq. (6) *as printed* — for comparison only (use :func:`mode_shape`).

    cosh λz − cos λz + σ(sin λz − sinh λz) cancels catastrophically: in double precision its
    absolute error grows like 1e-16 e^{λ_n z}, i.e. it is useless beyond n ≈ 12–15.
    """
    n = _check_n(n)
    digits = _check_digits(digits)
    lam = eigenvalue(n, digits)
    if digits is None:
        zz = _check_z(z, None)
        with np.errstate(over="ignore", invalid="ignore"):
            out = _g.mode_shape_eq6_np(lam, zz)
        return out if np.ndim(z) else float(out)
    with mpmath.workdps(digits):
        zz = _check_z(z, digits)
        out = np.empty(zz.shape, dtype=object)
        for idx, v in np.ndenumerate(zz):
            out[idx] = _g.mode_shape_eq6_mp(lam, v)
    return out if np.ndim(z) else out[()]


# --------------------------------------------------------------------------------------------
# projections φ_m^q (Eq. 9)
@dataclass(frozen=True)
class ProjectionParts:
    """The parity split of φ_m^q (Eq. 9) for modes m = 1..N, for summing large-q tails.

    φ_m^q = (−1)^q E_m(qπ) + O_m(qπ) exactly, for every integer q >= 0, with

        E_m(k) = 2 λ_m τ_m k² / (k⁴ − λ_m⁴)  = Σ_{j≥0} a_{m,j} k^{−(4j+2)},   a_{m,j} =  2 τ_m λ_m^{4j+1},
        O_m(k) = 2 σ_m λ_m³ / (λ_m⁴ − k⁴)    = Σ_{j≥0} b_{m,j} k^{−(4j+4)},   b_{m,j} = −2 σ_m λ_m^{4j+3},

    the series converging for k > λ_m (q > λ_m/π ≈ m − 1/2). So φ_m^q ~ 2λ_mτ_m(−1)^q/(qπ)² and,
    for a product, φ_m^q φ_n^q = [E_m E_n + O_m O_n] + (−1)^q [E_m O_n + O_m E_n]
    (smooth part ~ 4λ_mλ_nτ_mτ_n k^{−4}, alternating part ~ k^{−6}).

    Attributes
    ----------
    lambda_n, sigma, tau : array (N,)
        λ_m, σ_m (Eq. 6) and τ_m = sinh λ_m − σ_m cosh λ_m (float, or object arrays of mpf).
    digits : int or None
        Precision of the arrays and of what the methods return.
    """

    lambda_n: np.ndarray
    sigma: np.ndarray
    tau: np.ndarray
    digits: int | None = None

    def _k(self, q):
        q = np.asarray(q)
        if q.dtype == object or not np.issubdtype(q.dtype, np.integer):
            q = np.array([validation.check_int("q", v, lo=0, what="vertical fluid mode") for v in q.ravel()],
                         dtype=np.int64).reshape(q.shape)
        elif np.any(q < 0):
            raise ValueError(f"q = {int(q[q < 0].flat[0])} is out of range: q must be an integer >= 0")
        if self.digits is None:
            return q, np.pi * q.astype(float)
        with mpmath.workdps(self.digits):
            k = [mpmath.mpf(int(v)) * mpmath.pi for v in q.ravel()]
        return q, np.array(k, dtype=object).reshape(q.shape)

    def _eval(self, q, which):
        q, k = self._k(np.atleast_1d(q))
        if self.digits is None:
            lam = self.lambda_n[:, None]
            if which == "even":
                return _g.projection_even_np(lam, self.tau[:, None], k[None, :])
            return _g.projection_odd_np(lam, self.sigma[:, None], k[None, :])
        with mpmath.workdps(self.digits):
            f = _g.projection_even_mp if which == "even" else _g.projection_odd_mp
            coef = self.tau if which == "even" else self.sigma
            return np.array([f(l, c, k) for l, c in zip(self.lambda_n, coef)], dtype=object).reshape(
                len(self.lambda_n), -1)

    def even(self, q):
        """E_m(qπ), array (N, len(q)) for integer q >= 0 (the part multiplying (−1)^q)."""
        return self._eval(q, "even")

    def odd(self, q):
        """O_m(qπ), array (N, len(q)) for integer q >= 0 (the part without (−1)^q)."""
        return self._eval(q, "odd")

    def value(self, q):
        """φ_m^q = (−1)^q E_m(qπ) + O_m(qπ), array (N, len(q))."""
        qq = np.atleast_1d(np.asarray(q))
        e, o = self.even(qq), self.odd(qq)
        sign = np.where(np.asarray(qq, dtype=np.int64) % 2 == 0, 1, -1)
        if self.digits is None:
            return sign * e + o
        with mpmath.workdps(self.digits):
            return np.array(sign, dtype=object) * e + o

    def coefficients(self, J):
        """(a, b), arrays (N, J): E_m(k) = Σ_j a[m−1, j] k^{−(4j+2)}, O_m(k) = Σ_j b[m−1, j] k^{−(4j+4)} (k > λ_m)."""
        J = validation.check_int("J", J, lo=1, what="number of terms of the large-k expansion")
        if self.digits is None:
            jj = np.arange(J)[None, :]
            lam = self.lambda_n[:, None]
            return (_g.even_coefficient_np(lam, self.tau[:, None], jj),
                    _g.odd_coefficient_np(lam, self.sigma[:, None], jj))
        with mpmath.workdps(self.digits):
            a = np.array([[_g.even_coefficient_mp(l, t, i) for i in range(J)]
                          for l, t in zip(self.lambda_n, self.tau)], dtype=object)
            b = np.array([[_g.odd_coefficient_mp(l, s, i) for i in range(J)]
                          for l, s in zip(self.lambda_n, self.sigma)], dtype=object)
        return a, b


def projection_parts(N, digits=None):
    """The parity split of φ_m^q (Eq. 9), m = 1..N, as a :class:`ProjectionParts`.

    Use it to write the slowly converging tails of the q-series of the fluid models (φ_m^q ~ q⁻²):
    ``parts.even(q)``, ``parts.odd(q)`` give E_m(qπ), O_m(qπ) with φ_m^q = (−1)^q E + O exactly, and
    ``parts.coefficients(J)`` the coefficients of their expansions in 1/k, k = qπ > λ_m.

    Parameters
    ----------
    N : int
        Number of beam modes (>= 1).
    digits : int, optional
        None (double) or decimal digits (>= 15).
    """
    N = _check_N(N)
    digits = _check_digits(digits)
    lam = eigenvalues(N, digits)
    if digits is None:
        return ProjectionParts(lam, _g.sigma_np(lam), _g.tau_np(lam), None)
    with mpmath.workdps(digits):
        sig = np.array([_g.sigma_mp(l) for l in lam], dtype=object)
        tau = np.array([_g.tau_mp(l) for l in lam], dtype=object)
    return ProjectionParts(lam, sig, tau, digits)


def projections(N, Q, digits=None):
    """The table φ_m^q = ∫₀¹ φ_m(z) cos(qπz) dz (Eq. 9), m = 1..N, q = 0..Q.

    Closed form (:mod:`derivations.beam`): φ_m^q = 2λ_m(σ_m λ_m² − (−1)^q τ_m k²)/(λ_m⁴ − k⁴), k = qπ,
    and φ_m^0 = 2σ_m/λ_m. Vectorised over q.

    Parameters
    ----------
    N : int
        Number of beam modes (>= 1).
    Q : int
        Largest vertical fluid mode (>= 0).
    digits : int, optional
        None (double) or decimal digits (>= 15).

    Returns
    -------
    array (N, Q+1)
        Row m−1, column q (float, or object array of mpf).
    """
    N = _check_N(N)
    Q = validation.check_int("Q", Q, lo=0, hi=10 * validation.MAX_DIRECT_FLUID_MODES["double"],
                             what="largest vertical fluid mode (the table has N (Q+1) entries)")
    digits = _check_digits(digits)
    return projection_parts(N, digits).value(np.arange(Q + 1))


def phi0(N, digits=None):
    """φ_n^0 = ∫₀¹ φ_n dz = 2σ_n/λ_n, n = 1..N (Eq. 8's inertial weight; Eq. 9 with q = 0), shape (N,)."""
    N = _check_N(N)
    digits = _check_digits(digits)
    lam = eigenvalues(N, digits)
    if digits is None:
        return _g.phi0_np(lam, _g.sigma_np(lam))
    with mpmath.workdps(digits):
        return np.array([_g.phi0_mp(l, _g.sigma_mp(l)) for l in lam], dtype=object)
