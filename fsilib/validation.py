"""Input validation in one place: every public entry point checks its arguments here.

Each checker returns the validated value (converted) or raises :class:`ValueError` whose message
names the parameter, the value received and the valid range, e.g.::

    ValueError: alpha = 0.5 is out of range: alpha must be > 1 (confinement ratio R2/R1)
"""
from __future__ import annotations

import math
import numbers

import mpmath
import numpy as np

__all__ = ["check_real", "check_int", "check_digits", "check_array", "check_times", "check_choice",
           "check_fluid", "check_kernels", "check_modes", "MIN_DIGITS", "MAX_DIGITS", "MAX_MODES", "MAX_ALPHA",
           "MAX_DIRECT_FLUID_MODES"]

#: smallest working precision accepted for high-precision evaluation (double precision is 15-16)
MIN_DIGITS = 15
#: largest working precision accepted (the library's own uses stay below ~120 digits, inversion
#: methods included; beyond, a single solve would take hours)
MAX_DIGITS = 1000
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


def _describe_range(lo, hi, lo_open, hi_open):
    parts = []
    if lo is not None:
        parts.append(f"{'>' if lo_open else '>='} {lo}")
    if hi is not None:
        parts.append(f"{'<' if hi_open else '<='} {hi}")
    return " and ".join(parts) if parts else "finite"


def check_real(name, value, lo=None, hi=None, lo_open=False, hi_open=False, what=""):
    """A finite real number in the given range (mpmath numbers are kept as they are).

    Accepts decimal strings ("0.45", "1e-3"): they are returned as the exact decimal, an mpf at
    :data:`fsilib.precision.INPUT_DIGITS` (:func:`fsilib.precision.exact`), and range-checked as
    such; a string that is not a plain decimal number raises ValueError naming the parameter.
    """
    rng = _describe_range(lo, hi, lo_open, hi_open)
    suffix = f" ({what})" if what else ""
    given = value
    if isinstance(value, str):
        from .precision import exact

        try:
            value = exact(value, name)
        except ValueError:
            raise ValueError(f"{name} = {value!r} is not a decimal number: {name} must be {rng}{suffix}, given as a "
                             "number or a decimal string such as '0.45'") from None
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, mpmath.mpf)) and not (
        isinstance(value, np.ndarray) and value.shape == () and np.isrealobj(value)
    ):
        raise ValueError(f"{name} = {value!r} is not a real number: {name} must be {rng}{suffix}")
    if isinstance(value, np.ndarray):
        value = value.item()
    if not (mpmath.isfinite(value) if isinstance(value, mpmath.mpf) else math.isfinite(value)):
        raise ValueError(f"{name} = {given!r} is not finite: {name} must be {rng}{suffix}")
    bad = (
        (lo is not None and (value <= lo if lo_open else value < lo))
        or (hi is not None and (value >= hi if hi_open else value > hi))
    )
    if bad:
        raise ValueError(f"{name} = {given!r} is out of range: {name} must be {rng}{suffix}")
    return value


def check_int(name, value, lo=None, hi=None, what=""):
    """An integer (not a bool, not a float with integral value) in [lo, hi]."""
    rng = _describe_range(lo, hi, False, False)
    suffix = f" ({what})" if what else ""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        raise ValueError(f"{name} = {value!r} is not an integer: {name} must be an integer {rng}{suffix}")
    value = int(value)
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ValueError(f"{name} = {value!r} is out of range: {name} must be an integer {rng}{suffix}")
    return value


def check_digits(digits):
    """Working precision in decimal digits for mpmath evaluation: an integer >= MIN_DIGITS."""
    return check_int("digits", digits, lo=MIN_DIGITS, hi=MAX_DIGITS, what="decimal digits of working precision")


def check_modes(N, name="N", what="number of beam modes"):
    """A number of beam modes (or a mode index): an integer in [1, MAX_MODES]."""
    return check_int(name, N, lo=1, hi=MAX_MODES, what=what)


def check_array(name, values, lo=None, hi=None, lo_open=False, hi_open=False, what=""):
    """A real numpy array (or scalar) whose every entry is finite and in range."""
    arr = np.asarray(values, dtype=float) if not isinstance(values, np.ndarray) or values.dtype != float else values
    rng = _describe_range(lo, hi, lo_open, hi_open)
    suffix = f" ({what})" if what else ""
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite values: every {name} must be {rng}{suffix}")
    bad = np.zeros(arr.shape, dtype=bool)
    if lo is not None:
        bad |= arr <= lo if lo_open else arr < lo
    if hi is not None:
        bad |= arr >= hi if hi_open else arr > hi
    if np.any(bad):
        first = float(arr[bad].flat[0])
        raise ValueError(f"{name} = {first!r} is out of range: every {name} must be {rng}{suffix}")
    return arr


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
