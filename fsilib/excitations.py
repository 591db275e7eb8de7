"""Imposed motions ẍ_i(t) of the whole system, as sums of delayed pieces.

An excitation is ẍ_i(t) = Σ_k a_k u(t − τ_k) g_k(t − τ_k), with Laplace transform
Σ_k a_k e^{−τ_k s} ĝ_k(s). Each piece keeps its delay τ_k *explicit*: inversion methods are never fed
e^{−τ s} (which no Talbot contour and no truncated Fourier series handles well); the response to a
piece is inverted on the shifted grid t − τ_k and added where t ≥ τ_k.

A piece is a class holding everything the solvers ask of the shape g: its transform ĝ, the time
function and its derivatives, its poles, how fast ĝ decays, and the modal Duhamel integral
∫₀ᵗ sin(Ω(t − τ))/Ω g(τ) dτ (the response of one coupled mode, Eq. 42). The solvers call these
methods and never test which shape a piece has.

* :class:`SinePiece` — g(t) = sin t, ĝ(s) = 1/(s² + 1);
* :class:`DeltaPiece` — g(t) = δ(t), ĝ(s) = 1;
* :class:`StepPiece`, :class:`RampPiece` — g(t) = u(t), t·u(t), ĝ(s) = 1/s, 1/s²: the pieces of a
  sampled record's piecewise-linear interpolant (:mod:`fsilib.records`);
* :func:`Piece` builds one from a name, ``Piece(delay, "sine" | "delta" | "step" | "ramp", amplitude)``;
* :func:`SineShock` — one period of sinusoidal acceleration, Eqs. (63)–(64):
  ẍ_i(t) = ½ sin t on [0, 2π], 0 after; ẍ̂_i(s) = (1 − e^{−2πs}) / (2(s² + 1));
* :func:`Impulse` — ẍ_i(t) = δ(t), ẍ̂_i(s) = 1: the response is the response function H_n(t) of Eq. (42).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import mpmath
import numba
import numpy as np

__all__ = ["Piece", "PieceShape", "SinePiece", "DeltaPiece", "StepPiece", "RampPiece", "Excitation", "SineShock",
           "Impulse"]


def _funcs(digits):
    """Vectorised sin, cos, sinc (sin x / x) for float arrays or mpmath object arrays."""
    if digits is None:
        return np.sin, np.cos, lambda x: np.sinc(np.asarray(x) / np.pi)
    sin, cos = np.frompyfunc(mpmath.sin, 1, 1), np.frompyfunc(mpmath.cos, 1, 1)
    return sin, cos, np.frompyfunc(mpmath.sinc, 1, 1)


@dataclass(frozen=True)
class PieceShape:
    """One delayed piece amplitude·u(t − delay)·g(t − delay) of an excitation (base class).

    A subclass sets ``kind`` (its name for :func:`Piece`), ``decay`` (ĝ(s) = O(s^−decay) as
    s → ∞) and ``poles`` (of ĝ), and implements :meth:`response_transform`, :meth:`derivative`
    and :meth:`duhamel` for the unit piece g.
    """

    delay: float
    amplitude: float

    kind: ClassVar[str]
    decay: ClassVar[int]
    #: poles of ĝ(s) (the inversion must cover them)
    poles: ClassVar[tuple]

    def transform(self, s):
        """amplitude·ĝ(s) of the undelayed piece (numpy array or object array of mpc)."""
        raise NotImplementedError

    def response_transform(self, F, s):
        """F(s)·ĝ(s) for the unit piece: the transform of the response to g of a system whose
        response function has the transform F (array (len(s), k))."""
        raise NotImplementedError

    def time(self, t):
        """amplitude·g(t) for the undelayed piece, t ≥ 0 (without a Dirac part)."""
        return self.derivative(t, 0)

    def derivative(self, t, m):
        """amplitude·d^m/dt^m g(t) for the undelayed piece, t ≥ 0 (without a Dirac part)."""
        raise NotImplementedError

    def duhamel(self, Omega, t, derivative, digits):
        """∫₀ᵗ sin(Ω(t − τ))/Ω g(τ) dτ for the unit piece, and its time derivatives: the response of
        η̈ + Ω²η = g(t) from rest, by broadcasting Omega against t (float or mpmath object arrays)."""
        raise NotImplementedError


@dataclass(frozen=True)
class SinePiece(PieceShape):
    """g(t) = sin t, ĝ(s) = 1/(s² + 1): the two pieces of the sine shock of Eqs. (63)–(64)."""

    kind: ClassVar[str] = "sine"
    decay: ClassVar[int] = 2
    poles: ClassVar[tuple] = (1j, -1j)

    def transform(self, s):
        s = np.asarray(s)
        return self.amplitude / (s * s + 1)

    def response_transform(self, F, s):
        return F / (s * s + 1)[:, None]

    def derivative(self, t, m):
        """amplitude·sin(t + mπ/2), as ±sin t or ±cos t (no rounding of t + mπ/2)."""
        t = np.asarray(t)
        sign, f = ((1, "sin"), (1, "cos"), (-1, "sin"), (-1, "cos"))[m % 4]
        if t.dtype == object:
            g = getattr(mpmath, f)
            return np.array([sign * self.amplitude * g(x) for x in t.flat], dtype=object).reshape(t.shape)
        return sign * self.amplitude * getattr(np, f)(t)

    def duhamel(self, Omega, t, derivative, digits):
        """∫₀ᵗ sin(Ω(t−τ)) sin τ dτ / Ω and its time derivatives 0–4, exact also for Ω → 1.

        With δ = Ω − 1, sin(δt)/δ = t sinc(δt) and 2 sin²(δt/2)/δ = (δt²/2) sinc²(δt/2) remove the
        0/0 of (Ω sin t − sin Ωt)/(Ω(Ω² − 1)) at the resonance Ω = 1.
        """
        if digits is None and np.ndim(Omega) == 2 and np.ndim(t) == 2 and np.shape(Omega)[0] == 1 \
                and np.shape(t)[1] == 1 and 0 <= derivative <= 4:
            # the grid times x modes of the modal solution: one compiled loop (the formulas below)
            return _sine_duhamel_grid(np.ascontiguousarray(np.ravel(Omega), dtype=float),
                                      np.ascontiguousarray(np.ravel(t), dtype=float), derivative)
        sin, cos, sinc = _funcs(digits)
        d = Omega - 1
        st, ct = sin(t), cos(t)
        s1 = t * sinc(d * t)                     # sin(δt)/δ
        s2 = (d * t * t / 2) * sinc(d * t / 2) ** 2  # 2 sin²(δt/2)/δ = (1 − cos δt)/δ
        c_dt = 1 - d * s2                        # cos δt
        if derivative == 0:   # (Ω sin t − sin Ωt)/(Ω(Ω²−1))
            return (st * (1 + s2) - ct * s1) / ((2 + d) * Omega)
        if derivative == 1:   # (cos t − cos Ωt)/(Ω²−1)
            return (ct * s2 + st * s1) / (2 + d)
        if derivative == 2:   # (Ω sin Ωt − sin t)/(Ω²−1)
            return (-st * s2 + st * c_dt + (1 + d) * ct * s1) / (2 + d)
        if derivative == 3:   # (Ω² cos Ωt − cos t)/(Ω²−1) = cos t + Ω² (cos Ωt − cos t)/(Ω²−1)
            return ct - Omega**2 * (ct * s2 + st * s1) / (2 + d)
        if derivative == 4:   # (sin t − Ω³ sin Ωt)/(Ω²−1) = −sin t − Ω² (Ω sin Ωt − sin t)/(Ω²−1)
            return -st - Omega**2 * (-st * s2 + st * c_dt + (1 + d) * ct * s1) / (2 + d)
        raise ValueError(f"derivative = {derivative!r} is out of range: derivative must be 0, 1, 2, 3 or 4")


@numba.njit(cache=True, inline="always")
def _sinc(x):
    """sin x / x as numpy's sinc(x/π) forms it (its argument through π·(x/π), 1e-20 at 0)."""
    y = x / np.pi
    if y == 0:
        y = 1.0e-20
    y = np.pi * y
    return np.sin(y) / y


@numba.njit(cache=True)
def _sine_duhamel_grid(Omega, t, derivative):
    """:meth:`SinePiece.duhamel` on the grid t (rows) x Ω (columns), double precision, the same
    formulas term by term (the numpy version runs ~25 array passes with a temporary each)."""
    out = np.empty((t.size, Omega.size))
    for i in range(t.size):
        ti = t[i]
        st, ct = np.sin(ti), np.cos(ti)
        for n in range(Omega.size):
            Om = Omega[n]
            d = Om - 1
            s1 = ti * _sinc(d * ti)
            sh = _sinc(d * ti / 2)
            s2 = (d * ti * ti / 2) * (sh * sh)
            c_dt = 1 - d * s2
            if derivative == 0:
                v = (st * (1 + s2) - ct * s1) / ((2 + d) * Om)
            elif derivative == 1:
                v = (ct * s2 + st * s1) / (2 + d)
            elif derivative == 2:
                v = (-st * s2 + st * c_dt + (1 + d) * ct * s1) / (2 + d)
            elif derivative == 3:
                v = ct - Om**2 * (ct * s2 + st * s1) / (2 + d)
            else:
                v = -st - Om**2 * (-st * s2 + st * c_dt + (1 + d) * ct * s1) / (2 + d)
            out[i, n] = v
    return out


@dataclass(frozen=True)
class DeltaPiece(PieceShape):
    """g(t) = δ(t), ĝ(s) = 1: the response is the response function H_n(t) of Eq. (42)."""

    kind: ClassVar[str] = "delta"
    decay: ClassVar[int] = 0
    poles: ClassVar[tuple] = ()

    def transform(self, s):
        s = np.asarray(s)
        return np.full(s.shape, self.amplitude, dtype=s.dtype)

    def response_transform(self, F, s):
        return F

    def derivative(self, t, m):
        """0: a Dirac has no continuous part after t = 0."""
        t = np.asarray(t)
        return np.zeros(t.shape, dtype=t.dtype)

    def duhamel(self, Omega, t, derivative, digits):
        """sin(Ωt)/Ω and its time derivatives 0–4 (the response of η̈ + Ω²η = δ(t))."""
        sin, cos, _ = _funcs(digits)
        x = Omega * t
        return [sin(x) / Omega, cos(x), -Omega * sin(x), -Omega**2 * cos(x), Omega**3 * sin(x)][derivative]


def _one_minus_cos(x, digits):
    """1 − cos x = 2 sin²(x/2), without cancellation at small x."""
    sin, _, _ = _funcs(digits)
    return 2 * sin(x / 2) ** 2


def _x_minus_sin(x, digits):
    """x − sin x without cancellation at small x (a series below |x| = 1e-2 in double; at
    ``digits``, each value at the precision raised by the digits the difference cancels)."""
    if digits is None:
        small = np.abs(x) < 1e-2
        xs = np.where(small, x, 0.0)
        return np.where(small, xs**3 / 6 * (1 - xs**2 / 20 * (1 - xs**2 / 42)), x - np.sin(x))

    def one(v):
        lost = max(0, -2 * int(mpmath.floor(mpmath.log10(abs(v))))) if v != 0 else 0
        with mpmath.workdps(mpmath.mp.dps + lost + 5):
            d = v - mpmath.sin(v)
        return +d
    return np.frompyfunc(one, 1, 1)(x)


@dataclass(frozen=True)
class StepPiece(PieceShape):
    """g(t) = u(t) (a unit step), ĝ(s) = 1/s: the jumps of a sampled record's interpolant."""

    kind: ClassVar[str] = "step"
    decay: ClassVar[int] = 1
    poles: ClassVar[tuple] = (0j,)

    def transform(self, s):
        s = np.asarray(s)
        return self.amplitude / s

    def response_transform(self, F, s):
        return F / s[:, None]

    def derivative(self, t, m):
        """amplitude for m = 0, else 0 (the Dirac of the jump at t = 0 is not represented)."""
        t = np.asarray(t)
        out = np.zeros(t.shape, dtype=t.dtype if t.dtype == object else float)
        if m == 0:
            out[...] = self.amplitude
        return out

    def duhamel(self, Omega, t, derivative, digits):
        """(1 − cos Ωt)/Ω² and its time derivatives 0–4."""
        sin, cos, _ = _funcs(digits)
        x = Omega * t
        if derivative == 0:
            return _one_minus_cos(x, digits) / Omega**2
        return [sin(x) / Omega, cos(x), -Omega * sin(x), -Omega**2 * cos(x)][derivative - 1]


@dataclass(frozen=True)
class RampPiece(PieceShape):
    """g(t) = t·u(t) (a unit ramp), ĝ(s) = 1/s²: the slope changes of a sampled record's interpolant."""

    kind: ClassVar[str] = "ramp"
    decay: ClassVar[int] = 2
    poles: ClassVar[tuple] = (0j,)

    def transform(self, s):
        s = np.asarray(s)
        return self.amplitude / s**2

    def response_transform(self, F, s):
        return F / s[:, None] ** 2

    def derivative(self, t, m):
        """amplitude·t, amplitude, then 0."""
        t = np.asarray(t)
        out = np.zeros(t.shape, dtype=t.dtype if t.dtype == object else float)
        if m == 0:
            out[...] = self.amplitude * t
        elif m == 1:
            out[...] = self.amplitude
        return out

    def duhamel(self, Omega, t, derivative, digits):
        """(Ωt − sin Ωt)/Ω³ and its time derivatives 0–4."""
        sin, cos, _ = _funcs(digits)
        x = Omega * t
        if derivative == 0:
            return _x_minus_sin(x, digits) / Omega**3
        if derivative == 1:
            return _one_minus_cos(x, digits) / Omega**2
        return [sin(x) / Omega, cos(x), -Omega * sin(x)][derivative - 2]


#: the piece classes by name, for :func:`Piece`
_SHAPES = {cls.kind: cls for cls in (SinePiece, DeltaPiece, StepPiece, RampPiece)}


def Piece(delay, kind, amplitude) -> PieceShape:
    """The piece amplitude·u(t − delay)·g(t − delay) whose shape g is named by ``kind``: "sine"
    (:class:`SinePiece`), "delta" (:class:`DeltaPiece`), "step" (:class:`StepPiece`) or "ramp"
    (:class:`RampPiece`)."""
    try:
        cls = _SHAPES[kind]
    except (KeyError, TypeError):
        raise ValueError(f"kind = {kind!r} is not a known excitation piece: kind must be one of "
                         f"{', '.join(repr(k) for k in _SHAPES)}") from None
    return cls(delay, amplitude)


@dataclass(frozen=True)
class Excitation:
    """A sum of delayed pieces (see the module docstring)."""

    pieces: tuple
    name: str = "excitation"
    #: peak |ẍ_i| (used to normalise accelerations), None for a Dirac
    peak: float | None = None

    def acceleration(self, t):
        """ẍ_i(t), continuous part (Dirac pieces are not represented)."""
        return self.derivative(t, 0)

    def derivative(self, t, m):
        """d^m/dt^m ẍ_i(t), continuous part (Dirac pieces are not represented)."""
        t = np.asarray(t)
        out = np.zeros(t.shape, dtype=object if t.dtype == object else float)
        if t.dtype == object:
            out[...] = mpmath.mpf(0)
        for p in self.pieces:
            shifted = t - p.delay
            on = shifted >= 0
            if np.any(on):
                out[on] = out[on] + p.derivative(shifted[on], m)
        return out

    def transform(self, s):
        """ẍ̂_i(s) = Σ_k e^{−τ_k s} ĝ_k(s), with the delays (for checks only: do not invert this)."""
        s = np.asarray(s)
        total = 0
        for p in self.pieces:
            if p.delay == 0:
                total = total + p.transform(s)
            elif s.dtype == object:
                total = total + np.array([mpmath.exp(-p.delay * x) for x in s.flat], dtype=object).reshape(s.shape) * p.transform(s)
            else:
                total = total + np.exp(-p.delay * s) * p.transform(s)
        return total

    @property
    def end(self):
        """Time after which ẍ_i = 0 (the last delay)."""
        return max(p.delay for p in self.pieces)


def SineShock(digits=None) -> Excitation:
    """The sine-wave shock of Eqs. (63)–(64): ẍ_i = ½ sin t for 0 ≤ t ≤ 2π, 0 after.

    Written as ½ sin t·u(t) − ½ sin(t − 2π)·u(t − 2π). Its peak acceleration is ½.
    With ``digits``, the delay 2π is an mpf at that precision.
    """
    if digits is None:
        two_pi, half = 2 * np.pi, 0.5
    else:
        with mpmath.workdps(digits):
            two_pi, half = 2 * mpmath.pi, mpmath.mpf(1) / 2
    return Excitation(pieces=(SinePiece(0, half), SinePiece(two_pi, -half)), name="sine shock", peak=half)


def Impulse() -> Excitation:
    """ẍ_i(t) = δ(t): responses to it are the response functions H_n(t) of Eq. (42)."""
    return Excitation(pieces=(DeltaPiece(0, 1.0),), name="impulse", peak=None)
