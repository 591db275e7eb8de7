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


def _newton(fp, fpp, x0, lo, hi, tol, iterations=12):
    """Safeguarded Newton iteration for roots of f' in the brackets [lo, hi], all candidates at once.

    x ← x − f'(x)/f''(x), vectorised over the candidates (one call of f' and one of f'' per step);
    a step leaving its bracket is replaced by bisection of the bracket towards the root side (the
    bracket is narrowed with the sign of f'). Returns (x, converged mask).
    """
    x = np.array(x0, dtype=float)
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    tol = np.broadcast_to(np.asarray(tol, dtype=float), x.shape)
    sign_lo = np.sign(np.asarray(fp(lo), dtype=float))
    done = np.zeros(x.size, dtype=bool)
    for _ in range(iterations):
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        xa = x[act]
        d1 = np.asarray(fp(xa), dtype=float)
        d2 = np.asarray(fpp(xa), dtype=float)
        # f' = 0 exactly: xa is the root (at a root f' is a sum of O(1) terms that cancel, so an exact
        # 0.0 is a common outcome of the rounding; it must neither move the bracket nor be bisected —
        # it was: a point of the full Fig. 10 run came out 1.6e-7 low, 5.8e-4 off in t)
        root = d1 == 0
        # narrow the bracket with the sign of f'
        left = (np.sign(d1) == sign_lo[act]) & ~root
        lo[act] = np.where(left, xa, lo[act])
        hi[act] = np.where(left | root, hi[act], xa)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = d1 / d2
        new = xa - step
        # a step within tol is the root to the rounding of f': near the root the sign of f' is noise, so
        # the bracket just narrowed may exclude xa − step by a hair, and bisecting would throw a
        # converged candidate half a bracket away (then ~10 bisections, or Brent's method)
        small = np.abs(step) <= tol[act]
        bad = ~np.isfinite(new) | (new <= lo[act]) | (new >= hi[act])
        new = np.where(bad & ~small, (lo[act] + hi[act]) / 2, np.clip(new, lo[act], hi[act]))
        new = np.where(root, xa, new)
        conv = (np.abs(new - xa) <= tol[act]) | (hi[act] - lo[act] <= tol[act]) | root
        x[act] = new
        done[act] = conv
    return x, done


def max_abs(f, t_end, samples, digits=None, candidates=6, t_start=0.0, coarse=None, derivative=None,
            second_derivative=None, grid=None):
    """max over t_start ≤ t ≤ t_end of |f(t)|, and the time where it is reached.

    Parameters
    ----------
    f : callable taking an array of times (float, or mpf object array) and returning values
    t_end : end of the window
    samples : number of grid points for the first pass (resolve the highest frequency: at least
        ~10 points per shortest period)
    digits : None (double precision) or mpmath digits for the refinement
    candidates : number of sampled local maxima refined
    coarse : optional cheaper version of f for the first (sampling) pass: double precision at high
        precision; in double precision e.g. a lower accelerator order (it only ranks candidates;
        every reported value is one of f)
    derivative : optional f' (same calling convention as f). At high precision the maximum is
        refined as the root of f' in the bracket (Anderson–Björck, superlinear) instead of by
        golden-section search. In double precision, together with ``second_derivative``, by a
        safeguarded Newton iteration on f' for all candidates at once (vectorised calls;
        quadratic convergence: 3–5 calls instead of the ~10–25 scalar calls of Brent's method
        per candidate); a candidate where f' does not change sign in its bracket (a maximum at a
        kink or at the window's end) or that does not converge falls back to Brent's method.
    second_derivative : optional f'' (double precision, with ``derivative``)
    grid : optional explicit sampling grid (sorted, inside [t_start, t_end]; replaces the uniform
        grid of ``samples`` points; the window's end points are evaluated in addition)

    Returns
    -------
    (value, t_at_max)
    """
    check_real("t_end", t_end, lo=t_start, lo_open=True, what="end of the time window")
    if grid is not None:
        grid = np.asarray(grid, dtype=float)
        ends = [x for x in (float(t_start), float(t_end)) if not np.any(grid == x)]
    if digits is None:
        if grid is None:
            grid, ends = np.linspace(t_start, t_end, int(samples)), []
        vals = np.asarray((coarse or f)(grid), dtype=float)
        best = (0.0, grid[0])
        if ends:
            ev = np.asarray(f(np.array(ends)), dtype=float)
            for x, v in zip(ends, np.abs(ev)):
                if v > best[0]:
                    best = (v, x)
        cand = _candidates(vals, candidates)
        lo = np.maximum(t_start, grid[np.maximum(cand - 1, 0)])
        hi = np.minimum(t_end, grid[np.minimum(cand + 1, grid.size - 1)])
        lo = np.where(cand == 0, max(t_start, 2 * grid[0] - grid[min(1, grid.size - 1)]), lo)
        hi = np.where(cand == grid.size - 1, min(t_end, 2 * grid[-1] - grid[max(grid.size - 2, 0)]), hi)
        brent = list(range(cand.size))
        refined = []
        if derivative is not None and second_derivative is not None:
            dlo = np.asarray(derivative(lo), dtype=float)
            dhi = np.asarray(derivative(hi), dtype=float)
            sign_change = dlo * dhi < 0
            idx = np.flatnonzero(sign_change)
            if idx.size:
                # |Δt| ≤ 1e-7 of the bracket (≈ 2 steps of a grid resolving the highest frequency
                # ω): the value at the maximum is then off by ~(ω Δt)²/2 ≲ 1e-16 relative
                x, conv = _newton(derivative, second_derivative, grid[cand[idx]], lo[idx], hi[idx],
                                  tol=1e-7 * (hi[idx] - lo[idx]))
                v = np.abs(np.asarray(f(x), dtype=float))
                # guard, independent of f' and f'': a maximum is not below its neighbours at ±δ,
                # δ = 1e-3 of the bracket (a point Δ ≳ δ/2 off the crest fails it; at the crest the
                # drop ½|f''|δ² stays above 1e-12 of f down to frequencies ~1e-2 of the grid's). A
                # candidate that fails goes to Brent's method.
                delta = 1e-3 * (hi[idx] - lo[idx])
                side = np.abs(np.asarray(f(np.concatenate([np.maximum(x - delta, t_start),
                                                           np.minimum(x + delta, t_end)])), dtype=float))
                crest = np.maximum(side[:x.size], side[x.size:]) <= v * (1 + 1e-12)
                ok = conv & crest & (v >= np.abs(vals[cand[idx]]))
                refined = list(zip(v[ok], x[ok]))
                good = set(idx[ok].tolist())
                brent = [i for i in range(cand.size) if i not in good]
        for i in brent:
            res = scipy.optimize.minimize_scalar(lambda x: -abs(float(np.asarray(f(np.array([x])))[0])),
                                                 bounds=(lo[i], hi[i]), method="bounded",
                                                 options={"xatol": 1e-12 * max(1.0, t_end)})
            refined.append((-res.fun, res.x))
        # the sampled candidates themselves (evaluated by f when the sampling pass used `coarse`)
        at_cand = np.abs(np.asarray(f(grid[cand]), dtype=float)) if coarse is not None else np.abs(vals[cand])
        refined.extend(zip(at_cand, grid[cand]))
        for v, x in refined:
            if v > best[0]:
                best = (v, x)
        return best
    with mpmath.workdps(digits):
        if grid is None:
            grid = np.linspace(float(t_start), float(t_end), int(samples))
        if coarse is not None:
            vals = np.asarray(coarse(grid), dtype=float)
        else:
            vals = np.array([float(v) for v in f(np.array([mpmath.mpf(x) for x in grid], dtype=object))])
        t_start, t_end = mpmath.mpf(t_start), mpmath.mpf(t_end)
        tol = mpmath.mpf(10) ** (-(digits // 2 + 2)) * max(1, t_end)

        def g(x):
            return abs(np.asarray(f(np.array([x], dtype=object)))[0])

        best = (g(t_start), t_start)
        end_value = g(t_end)
        if end_value > best[0]:
            best = (end_value, t_end)
        for i in _candidates(vals, candidates):
            lo = max(t_start, mpmath.mpf(grid[max(i - 1, 0)]) if i > 0 else t_start)
            hi = min(t_end, mpmath.mpf(grid[min(i + 1, grid.size - 1)]) if i < grid.size - 1 else t_end)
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
