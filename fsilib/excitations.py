"""Imposed motions ẍ_i(t) of the whole system, as sums of delayed pieces.

An excitation is ẍ_i(t) = Σ_k u(t − τ_k) g_k(t − τ_k), with Laplace transform
Σ_k e^{−τ_k s} ĝ_k(s). Each piece keeps its delay τ_k *explicit*: inversion methods are never fed
e^{−τ s} (which no Talbot contour and no truncated Fourier series handles well); the response to a
piece is inverted on the shifted grid t − τ_k and added where t ≥ τ_k.

* :class:`SineShock` — one period of sinusoidal acceleration, Eqs. (63)–(64):
  ẍ_i(t) = ½ sin t on [0, 2π], 0 after; ẍ̂_i(s) = (1 − e^{−2πs}) / (2(s² + 1)).
* :class:`Impulse` — ẍ_i(t) = δ(t), ẍ̂_i(s) = 1: the response is the response function H_n(t) of Eq. (42).
"""
from __future__ import annotations

from dataclasses import dataclass

import mpmath
import numpy as np

__all__ = ["Piece", "Excitation", "SineShock", "Impulse"]


@dataclass(frozen=True)
class Piece:
    """One delayed piece u(t − delay)·g(t − delay) of an excitation.

    ``kind`` names the undelayed function g: "sine" (amplitude·sin t, ĝ = amplitude/(s²+1)) or
    "delta" (amplitude·δ(t), ĝ = amplitude).
    """

    delay: float
    kind: str
    amplitude: float

    def transform(self, s):
        """ĝ(s) of the undelayed piece (numpy array or object array of mpc)."""
        s = np.asarray(s)
        if self.kind == "sine":
            return self.amplitude / (s * s + 1)
        if self.kind == "delta":
            return np.full(s.shape, self.amplitude, dtype=s.dtype)
        raise ValueError(f"kind = {self.kind!r} is not a known excitation piece: kind must be 'sine' or 'delta'")

    def time(self, t):
        """g(t) for the undelayed piece (without the Dirac part of a delta piece)."""
        t = np.asarray(t)
        if self.kind == "sine":
            if t.dtype == object:
                return np.array([self.amplitude * mpmath.sin(x) for x in t.flat], dtype=object).reshape(t.shape)
            return self.amplitude * np.sin(t)
        return np.zeros(t.shape, dtype=t.dtype)

    @property
    def poles(self):
        """Poles of ĝ(s) (the inversion must cover them): ±i for a sine piece."""
        return (1j, -1j) if self.kind == "sine" else ()


@dataclass(frozen=True)
class Excitation:
    """A sum of delayed pieces (see the module docstring)."""

    pieces: tuple
    name: str = "excitation"
    #: peak |ẍ_i| (used to normalise accelerations), None for a Dirac
    peak: float | None = None

    def acceleration(self, t):
        """ẍ_i(t), continuous part (Dirac pieces are not represented)."""
        t = np.asarray(t)
        out = np.zeros(t.shape, dtype=object if t.dtype == object else float)
        for p in self.pieces:
            shifted = t - p.delay
            on = shifted >= 0
            if np.any(on):
                out[on] = out[on] + p.time(shifted[on])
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
    return Excitation(pieces=(Piece(0, "sine", half), Piece(two_pi, "sine", -half)), name="sine shock", peak=half)


def Impulse() -> Excitation:
    """ẍ_i(t) = δ(t): responses to it are the response functions H_n(t) of Eq. (42)."""
    return Excitation(pieces=(Piece(0, "delta", 1.0),), name="impulse", peak=None)
