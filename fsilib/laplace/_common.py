"""The result of an inversion, and the handling of t and of F shared by every method."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import check_array


@dataclass(frozen=True, eq=False)
class Inversion:
    """The result of :func:`invert`.

    Attributes
    ----------
    values : array (len(t), ...)
        f(t) on the grid, extra axes those of F(s) after the first. float64 in double precision,
        object array of ``mpmath.mpf`` when ``digits`` was given.
    error_estimate : array like ``values`` (float64, absolute)
        Per-point, per-component estimate of |computed − exact|: the difference between two
        settings of the method (two accelerator orders / two contours) plus a rounding bound and an
        aliasing bound (see each method). Always an array of the shape of ``values``.
    method : str
    settings : dict
        Everything needed to reproduce the result: the method's settings after defaults were
        filled in, ``digits``, the working precision, and per band / per t the derived parameters
        (T, a, number of terms), ``n_samples`` (number of F evaluations) and ``n_calls``.
    """

    values: np.ndarray
    error_estimate: np.ndarray
    method: str
    settings: dict = field(default_factory=dict)


def parse_times(t):
    """(float times (n,), exact times or None): t as given to invert / a prepared inversion."""
    if isinstance(t, np.ndarray) and t.dtype == object:
        t_float = check_array("t", np.array([float(x) for x in t.ravel()]), lo=0, what="times")
        t_exact = list(t.ravel())
    else:
        t_float = check_array("t", np.atleast_1d(np.asarray(t, dtype=float)).ravel(), lo=0, what="times")
        t_exact = None
    if t_float.size == 0:
        raise ValueError("t is empty: t must hold at least one time >= 0")
    return t_float, t_exact


def call_F(F, s, what):
    """F(s) as an array whose first axis runs over s (ValueError naming ``what`` otherwise)."""
    out = F(s)
    out = np.asarray(out)
    if out.ndim == 0 or out.shape[0] != len(s):
        raise ValueError(f"F returned shape {out.shape} for {len(s)} values of s: F must return an "
                         f"array whose first axis runs over s ({what})")
    return out
