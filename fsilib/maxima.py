"""The maximum over a time window of |f(t)| for a continuous history, not of a coarse sample.

The sampled maximum of an oscillating history underestimates the true one by O((ω h)²) relative
(h the step, ω the highest frequency present). Here the history is sampled, the largest local
maxima of |f| are bracketed between their neighbouring samples, and each bracket is refined to the
working precision (Brent's bounded method in double precision, golden-section search with mpmath),
the window's end points included.
"""
from __future__ import annotations

import mpmath
import numpy as np
import scipy.optimize

from .validation import check_real

__all__ = ["max_abs"]


def _candidates(values, count):
    """Indices of the `count` largest local maxima of |values| (end points included)."""
    a = np.abs(np.asarray(values, dtype=float))
    interior = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:])) + 1
    idx = np.concatenate(([0, a.size - 1], interior))
    return idx[np.argsort(a[idx])[::-1][:count]]


def _golden_max(g, a, b, tol):
    """Golden-section search for the maximum of the unimodal g on [a, b] (mpmath numbers)."""
    invphi = (mpmath.sqrt(5) - 1) / 2
    c, d = b - invphi * (b - a), a + invphi * (b - a)
    gc, gd = g(c), g(d)
    while abs(b - a) > tol:
        if gc > gd:
            b, d, gd = d, c, gc
            c = b - invphi * (b - a)
            gc = g(c)
        else:
            a, c, gc = c, d, gd
            d = a + invphi * (b - a)
            gd = g(d)
    t = (a + b) / 2
    return t, g(t)


def max_abs(f, t_end, samples, digits=None, candidates=6, t_start=0.0, coarse=None, derivative=None):
    """max over t_start ≤ t ≤ t_end of |f(t)|, and the time where it is reached.

    Parameters
    ----------
    f : callable taking an array of times (float, or mpf object array) and returning values
    t_end : end of the window
    samples : number of grid points for the first pass (resolve the highest frequency: at least
        ~10 points per shortest period)
    digits : None (double precision) or mpmath digits for the refinement
    candidates : number of sampled local maxima refined
    coarse : optional double-precision version of f for the first (sampling) pass at high precision
    derivative : optional f' (same calling convention as f): at high precision the maximum is then
        refined as the root of f' in the bracket (Anderson–Björck, superlinear) instead of by
        golden-section search

    Returns
    -------
    (value, t_at_max)
    """
    check_real("t_end", t_end, lo=t_start, lo_open=True, what="end of the time window")
    if digits is None:
        grid = np.linspace(t_start, t_end, int(samples))
        vals = np.asarray(f(grid), dtype=float)
        best = (abs(vals[0]), grid[0])
        step = grid[1] - grid[0]
        for i in _candidates(vals, candidates):
            lo, hi = max(t_start, grid[i] - step), min(t_end, grid[i] + step)
            res = scipy.optimize.minimize_scalar(lambda x: -abs(float(np.asarray(f(np.array([x])))[0])),
                                                 bounds=(lo, hi), method="bounded",
                                                 options={"xatol": 1e-12 * max(1.0, t_end)})
            for x, v in ((res.x, -res.fun), (grid[i], abs(vals[i]))):
                if v > best[0]:
                    best = (v, x)
        return best
    with mpmath.workdps(digits):
        grid = np.linspace(float(t_start), float(t_end), int(samples))
        if coarse is not None:
            vals = np.asarray(coarse(grid), dtype=float)
        else:
            vals = np.array([float(v) for v in f(np.array([mpmath.mpf(x) for x in grid], dtype=object))])
        t_start, t_end = mpmath.mpf(t_start), mpmath.mpf(t_end)
        step = mpmath.mpf(grid[1] - grid[0])
        tol = mpmath.mpf(10) ** (-(digits // 2 + 2)) * max(1, t_end)

        def g(x):
            return abs(np.asarray(f(np.array([x], dtype=object)))[0])

        best = (g(t_start), t_start)
        end_value = g(t_end)
        if end_value > best[0]:
            best = (end_value, t_end)
        for i in _candidates(vals, candidates):
            lo, hi = max(t_start, mpmath.mpf(grid[i]) - step), min(t_end, mpmath.mpf(grid[i]) + step)
            x = None
            if derivative is not None:
                d = lambda y: np.asarray(derivative(np.array([y], dtype=object)))[0]
                dlo, dhi = d(lo), d(hi)
                if dlo * dhi < 0:
                    try:
                        x = mpmath.findroot(d, (lo, hi), solver="anderson")
                    except (ValueError, ZeroDivisionError):
                        x = None
                    if x is not None and not lo <= x <= hi:
                        x = None
            if x is None:
                x, v = _golden_max(g, lo, hi, tol)
            else:
                v = g(x)
            if v > best[0]:
                best = (v, x)
        return best
