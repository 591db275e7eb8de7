"""Exact inputs for high-precision solves: decimal strings, and what a float means at ``digits``.

A solve at ``digits = 30`` is only as exact as its inputs. The double nearest 0.45 is
0.450000000000000011102230246251565404236316680908203125, so ``W = 0.45`` moves a 30-digit answer
by ~1e-16. Every numeric physical parameter of fsilib (W, M, t_max, alpha, gamma, beta, Omega)
therefore also accepts a decimal string, e.g. ``"0.45"``:

* with ``digits=None`` a string is the correctly rounded double ``float(text)``;
* with ``digits`` it is the exact decimal, converted once to an mpf at :data:`INPUT_DIGITS`
  (above every accepted working precision), which each computation rounds to its own precision;
* a float with ``digits`` is taken as its exact binary value; if that differs from the decimal of
  its repr (0.45, but not 0.125 or 2.0) a :class:`fsilib.warnings.PrecisionWarning` says so.

>>> import mpmath
>>> for_precision("W", "0.45", None)
0.45
>>> with mpmath.workdps(40):
...     print(+for_precision("W", "0.45", 40), +mpmath.mpf(0.45))
0.45 0.4500000000000000111022302462515654042363
"""
from __future__ import annotations

import contextlib
import contextvars
import decimal
import numbers
import re
import warnings

import mpmath
import numpy as np

from ._checks import MAX_DIGITS
from .warnings import PrecisionWarning

__all__ = ["INPUT_DIGITS", "exact", "for_precision", "as_text", "is_exact_decimal", "solve_inputs", "warned"]

#: decimal digits at which a decimal string is converted: above every working precision fsilib
#: accepts (MAX_DIGITS), so that the rounding to the working precision is the only one
INPUT_DIGITS = MAX_DIGITS + 20

# True inside warned(): the caller has warned for its inputs already
_WARNED = contextvars.ContextVar("fsilib_precision_warned", default=False)

# a plain decimal number: sign, digits with an optional point, optional exponent (no inf, nan, 1/3, pi)
_DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\Z")


def exact(value, name="value"):
    """The exact value of an input: a decimal string as an mpf at INPUT_DIGITS, numbers unchanged.

    Strings are stripped of surrounding whitespace and must be plain decimals ("0.45", "1e-3",
    "-2.5E+2"); anything else mpmath might parse ("inf", "nan", "1/3", "pi") raises ValueError
    naming the parameter. An mpf, int or float is returned as it is.

    >>> +exact(" 0.45 ") == mpmath.mpf("0.45")  # unary plus rounds to the global 53 bits
    True
    >>> with mpmath.workdps(60):
    ...     print(exact("0.45") - mpmath.mpf(0.45))  # the exact decimal, not the double
    -0.000000000000000011102230246251565404236316680908203125
    >>> exact(2), exact(0.125)
    (2, 0.125)
    >>> exact("1/3", "W")
    Traceback (most recent call last):
    ...
    ValueError: W = '1/3' is not a decimal number: W must be a decimal string such as '0.45', or a number
    """
    if isinstance(value, str):
        text = value.strip()
        if not _DECIMAL.match(text):
            raise ValueError(f"{name} = {value!r} is not a decimal number: {name} must be a decimal string "
                             "such as '0.45', or a number")
        with mpmath.workdps(INPUT_DIGITS):
            return mpmath.mpf(text)
    return value


def is_exact_decimal(x):
    """True when the float x is exactly the decimal of its repr (0.125, 2.0), False for 0.45.

    >>> is_exact_decimal(0.125), is_exact_decimal(2.0), is_exact_decimal(0.45)
    (True, True, False)
    """
    return decimal.Decimal(float(x)) == decimal.Decimal(repr(float(x)))


def _is_float(value):
    return isinstance(value, (float, np.floating))


def for_precision(name, value, digits, stacklevel=2, warn=True):
    """The value a solver uses for the input ``name`` at working precision ``digits``.

    * ``digits=None``: a Python float — for a string the correctly rounded ``float(text)``, for an
      mpf or a numpy number the nearest double; ints and floats unchanged.
    * ``digits`` given: a string is its exact decimal (:func:`exact`), an mpf or int unchanged, and
      a float its exact binary value as an mpf; if that is not the decimal of its repr, a
      :class:`~fsilib.warnings.PrecisionWarning` names the parameter and both values (unless
      ``warn=False``: for the building blocks such as ModalSolution, which the library itself
      builds at guard digits from doubles whose binary values are meant).

    >>> for_precision("M", "0.3", None), for_precision("M", 2, None)
    (0.3, 2)
    >>> for_precision("M", 0.125, 30)
    mpf('0.125')
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     x = for_precision("W", 0.45, 30)
    >>> print(w[0].message)  # doctest: +NORMALIZE_WHITESPACE
    W = 0.45 is a float: at digits = 30 it is taken as its exact binary value
    0.450000000000000011102230246251565404236316680908203125; pass the string '0.45' for the decimal value
    """
    if isinstance(value, str):
        checked = exact(value, name)
        return float(value.strip()) if digits is None else checked
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, mpmath.mpf)):
        return value  # not a number: the range check that follows names it
    if digits is None:
        return value if isinstance(value, (int, float)) else float(value)
    if _is_float(value):
        value = float(value)
        if warn and np.isfinite(value) and not is_exact_decimal(value) and not _WARNED.get():
            warnings.warn(f"{name} = {value!r} is a float: at digits = {digits} it is taken as its exact binary "
                          f"value {decimal.Decimal(value)}; pass the string '{value!r}' for the decimal value",
                          PrecisionWarning, stacklevel=stacklevel + 1)
        return mpmath.mpf(value)  # exact: an mpf holds any double
    return value


def as_text(value):
    """The input as text, for echoing in records: a string as given (stripped), a float as its repr
    (which float() reads back), an int as its digits, an mpf as a decimal that :func:`exact` reads
    back to the same mpf (an mpf of more bits than INPUT_DIGITS hold: its INPUT_DIGITS + 5 leading
    digits, more than any accepted working precision keeps). Pass the
    value :func:`for_precision` returned to echo what a solve used: at ``digits`` a float became the
    mpf of its exact binary value, and is echoed as that.

    >>> as_text(" 0.45"), as_text(0.45), as_text(3), as_text(exact("0.45"))
    ('0.45', '0.45', '3', '0.45')
    >>> as_text(mpmath.mpf(0.45))
    '0.450000000000000011102230246251565404236316680908203125'
    >>> third = exact("1") / 3   # at the global 53 bits
    >>> exact(as_text(third)) == third and exact(as_text(exact("1e-3"))) == exact("1e-3")
    True
    """
    if isinstance(value, str):
        return value.strip()
    if isinstance(value, mpmath.mpf):
        if not mpmath.isfinite(value):
            return mpmath.nstr(value)
        # the shortest of a few lengths that exact() reads back to this mpf: "0.45" for exact("0.45");
        # INPUT_DIGITS + 5 digits always do for an mpf of at most INPUT_DIGITS' bits (an error below
        # half its last bit), and are the exact decimal of a double (at most 767 significant digits)
        with mpmath.workdps(INPUT_DIGITS + 10):
            for n in (15, 17, 20, 30, 50, 100, 300, INPUT_DIGITS + 5):
                text = mpmath.nstr(value, n, min_fixed=-20, max_fixed=20)
                if exact(text) == value:
                    return text
        return text  # more bits than exact() keeps: INPUT_DIGITS + 5 digits
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return str(value)


@contextlib.contextmanager
def warned():
    """Within this context :func:`for_precision` issues no PrecisionWarning: for a caller that has
    converted its inputs (warning once) and then solves repeatedly with the same fluid (whose float
    parameters would warn at every solve), e.g. :func:`fsilib.convergence.converged_shock`.
    A context variable: other threads are not affected.
    """
    token = _WARNED.set(True)
    try:
        yield
    finally:
        _WARNED.reset(token)


def solve_inputs(digits, fluid=None, stacklevel=2, **values):
    """The inputs of a solve at ``digits`` (:func:`for_precision` each), plus the fluid's warnings.

    Returns a dict of the converted ``values`` (None kept). With ``digits``, a float fluid
    parameter that is not an exact decimal issues the same PrecisionWarning (the fluid keeps the
    value: its high-precision paths take a float as its exact binary value). The solve entry points
    call this once, and pass the converted values on, so each parameter warns once per solve.
    """
    out = {}
    for k, v in values.items():  # a loop, not a comprehension: its frame would shift stacklevel (Python < 3.12)
        out[k] = None if v is None else for_precision(k, v, digits, stacklevel + 1)
    if digits is not None and fluid is not None:
        for k, v in fluid.parameters().items():
            for_precision(k, v, digits, stacklevel + 1)
    return out
