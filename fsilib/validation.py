"""Input validation in one place: every public entry point checks its arguments here.

Each checker returns the validated value (converted) or raises :class:`ValueError` whose message
names the parameter, the value received and the valid range, e.g.::

    ValueError: alpha = 0.5 is out of range: alpha must be > 1 (confinement ratio R2/R1)
"""
from __future__ import annotations

import math

import mpmath
import numpy as np

from ._checks import MAX_DIGITS, MIN_DIGITS, check_array, check_digits, check_int, check_real

__all__ = ["check_real", "check_int", "check_digits", "check_array", "check_times", "check_choice",
           "check_fluid", "check_kernels", "check_modes", "MIN_DIGITS", "MAX_DIGITS", "MAX_MODES", "MAX_ALPHA",
           "MAX_DIRECT_FLUID_MODES"]

#: largest number of beam modes N (and mode index m, n) accepted: the paper uses 3-9, the
#: convergence study of fsilib.convergence 24; the cost grows like N^3 and the time sampling like N^2
MAX_MODES = 200
#: largest confinement ratio alpha = R2/R1 accepted by the solvers: measured, the added-mass matrix
#: of the potential model is finite up to alpha = 1e7 and NaN from 1e8 (alpha^2 terms in double
#: precision); alpha = 1e6 is indistinguishable from the unconfined limit to 1e-13 (fsilib 0.1.0)
MAX_ALPHA = 1e6
#: largest number Q0 of directly summed vertical fluid modes before the closed-form tail
#: (Potential.tail_start; Q0 ~ (D+1) ln10 / (2 pi gamma (alpha - 1)) grows without bound as
#: alpha -> 1 or gamma -> 0): double precision 1e6 (alpha = 1.0001 gives 3e5 in 0.8 s), mpmath
#: 2e4 (each term is a Bessel-function evaluation at D digits)
MAX_DIRECT_FLUID_MODES = {"double": 10**6, "mpmath": 2 * 10**4}



def check_modes(N, name="N", what="number of beam modes"):
    """A number of beam modes (or a mode index): an integer in [1, MAX_MODES]."""
    return check_int(name, N, lo=1, hi=MAX_MODES, what=what)


def check_times(name, values, lo=0.0, what="times"):
    """A non-empty 1-d float array of finite times >= lo (default 0): for time grids t.

    Decimal strings among the times are read as ``float(text)`` (other strings raise ValueError).
    """
    if isinstance(values, str) or (isinstance(values, (list, tuple, np.ndarray))
                                   and any(isinstance(x, str) for x in np.ravel(np.asarray(values, dtype=object)))):
        from .precision import for_precision

        values = [for_precision(name, x, None) for x in np.ravel(np.asarray(values, dtype=object))]
    try:
        arr = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {values!r} is not an array of numbers: every {name} must be a real >= {lo} "
                         f"({what})") from None
    if arr.size == 0:
        raise ValueError(f"{name} is empty: {name} must hold at least one value >= {lo} ({what})")
    return check_array(name, arr, lo=lo, what=what)


def check_choice(name, value, choices):
    """One of a fixed set of values (strings): the message lists them."""
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name} = {value!r} is not valid: {name} must be one of {', '.join(map(repr, choices))}")
    return value


def check_fluid(fluid, N=None, digits=None):
    """A fluid model usable by the solvers: a FluidModel whose geometry the q-series can handle.

    Checks that ``fluid`` is a :class:`fsilib.fluids.base.FluidModel`, that alpha <= MAX_ALPHA and
    that the number of directly summed vertical fluid modes Q0 the model needs for N beam modes at
    this precision is at most MAX_DIRECT_FLUID_MODES (alpha -> 1 and gamma -> 0 make it unbounded).
    """
    from .fluids.base import FluidModel

    if not isinstance(fluid, FluidModel):
        raise ValueError(f"fluid = {fluid!r} is not a fluid model: fluid must be InVacuo(), Potential(alpha, gamma), "
                         "Viscous(alpha, gamma, beta) or Acoustic(alpha, gamma, Omega) from fsilib.fluids")
    alpha = fluid.parameters().get("alpha")
    if alpha is not None and alpha > MAX_ALPHA:
        raise ValueError(f"alpha = {alpha!r} is out of range: alpha must be > 1 and <= {MAX_ALPHA:g} "
                         "(confinement ratio R2/R1; beyond, use the unconfined limit alpha = 1e6)")
    pot = fluid.potential_part()
    if pot is not None and N is not None:
        try:
            Q0 = pot.tail_start(N, digits)
        except (OverflowError, ZeroDivisionError):  # gamma (alpha - 1) so small that Q0 is not even a float
            Q0 = math.inf
        limit = MAX_DIRECT_FLUID_MODES["double" if digits is None else "mpmath"]
        if Q0 > limit:
            raise ValueError(
                f"alpha = {pot.alpha!r}, gamma = {pot.gamma!r} need Q0 = {float(Q0):.3g} directly summed vertical fluid modes "
                f"(limit {limit} at digits = {digits}): alpha - 1 = {float(pot.alpha) - 1:.3g} and gamma too small "
                "(Q0 ~ (D+1) ln10 / (2 pi gamma (alpha - 1)))")
    return fluid


def check_kernels(fluid, kernels):
    """The fluid kernels a model returned are finite (a NaN or inf would propagate silently).

    Raises ValueError naming the model's parameters: the model cannot evaluate its kernels there.
    (Found by fuzzing: the potential q-series in double precision was NaN for alpha gamma >~ 1e7,
    where scipy's AMOS Bessel functions give up; since the Hankel branch of fsilib._special it is
    finite and right there, e.g. alpha = gamma = 1e5. The check stays as the guard.) Returns ``kernels``.
    """
    def finite(a):
        a = np.asarray(a)
        if a.dtype == object:
            return all(mpmath.isfinite(v) for v in a.flat)
        return bool(np.all(np.isfinite(a)))

    if not (finite(kernels.C) and finite(kernels.C_i)):
        params = ", ".join(f"{k} = {v!r}" for k, v in fluid.parameters().items())
        raise ValueError(f"{params}: the fluid kernels of {type(fluid).__name__} are not finite (NaN or inf) for these "
                         "parameters; the model cannot be evaluated there in double precision (try digits)")
    return kernels
