"""Argument checkers that depend on nothing else in fsilib (numbers, arrays, digits).

:mod:`fsilib.validation` re-exports them with the checkers of physical inputs; the numerical
cores (:mod:`fsilib.laplace`) import them from here so that they do not depend on the models.
Each checker returns the validated value (converted) or raises :class:`ValueError` whose message
names the parameter, the value received and the valid range.
"""
from __future__ import annotations

import math
import numbers

import mpmath
import numpy as np

__all__ = ["check_real", "check_int", "check_digits", "check_array", "MIN_DIGITS", "MAX_DIGITS"]

#: smallest working precision accepted for high-precision evaluation (double precision is 15-16)
MIN_DIGITS = 15
#: largest working precision accepted (the library's own uses stay below ~120 digits, inversion
#: methods included; beyond, a single solve would take hours)
MAX_DIGITS = 1000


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


def check_int(name, value, lo=None, hi=None, what="", shown=repr):
    """An integer (not a bool, not a float with integral value) in [lo, hi].

    ``shown`` turns the value into the text of the message (e.g. a repr cut to one short line).
    """
    rng = _describe_range(lo, hi, False, False)
    suffix = f" ({what})" if what else ""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        raise ValueError(f"{name} = {shown(value)} is not an integer: {name} must be an integer {rng}{suffix}")
    value = int(value)
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ValueError(f"{name} = {shown(value)} is out of range: {name} must be an integer {rng}{suffix}")
    return value


def check_digits(digits):
    """Working precision in decimal digits for mpmath evaluation: an integer >= MIN_DIGITS."""
    return check_int("digits", digits, lo=MIN_DIGITS, hi=MAX_DIGITS, what="decimal digits of working precision")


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
