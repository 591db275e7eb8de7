"""t = 0 by the initial-value theorem f(0+) = lim_{s→∞} s F(s): Neville extrapolation in 1/s of
s F(s) at real nodes far beyond every frequency of the response (a Fourier series converges to
the mean of the jump of its periodic extension there, not to f(0+))."""
from __future__ import annotations

import mpmath
import numpy as np

from ._constants import _EPS_DOUBLE, ERROR_SAFETY, IVT_NODES, IVT_S0


def nodes(wmax, sigma, digits):
    """Real s_j = S_0 4^j for the initial-value theorem f(0+) = lim_{s→∞} s F(s) (used at t = 0).

    S_0 = IVT_S0 · max(1, ω_max, |σ|) lies far beyond every frequency of the response, so that
    s F(s) = f(0+) + f'(0+)/s + f''(0+)/s² + ... converges fast; J = IVT_NODES (double) or
    6 + D/3 nodes (D digits).
    """
    S0 = IVT_S0 * max(1.0, wmax, abs(sigma))
    if digits is None:
        return S0 * 4.0 ** np.arange(IVT_NODES)
    return [mpmath.mpf(S0) * mpmath.mpf(4) ** j for j in range(6 + digits // 3)]


def value(Fv, s, digits, work):
    """Neville extrapolation of s F(s) to h = 1/s = 0: value and error estimate (per component)."""
    if digits is None:
        h = 1.0 / np.asarray(s, dtype=float)
        y = (np.asarray(s, dtype=float)[:, None] * Fv).real
        tab = [y]
        for m in range(1, len(h)):
            prev = tab[-1]
            tab.append((h[m:, None] * prev[:-1] - h[:-m, None] * prev[1:]) / (h[m:, None] - h[:-m, None]))
        best, second = tab[-1][0], tab[-2][-1]
        scale = np.abs(y).max(axis=0)
        est = ERROR_SAFETY * np.abs(best - second) + 64 * _EPS_DOUBLE * scale
        # s F(s) still growing along the nodes: f(0+) is infinite (e.g. 1/√s), no limit to report
        est = np.where(np.abs(y[-1]) > 2 * np.abs(y[0]) + 1e-300, np.inf, est)
        return best, est
    with mpmath.workdps(work):
        h = [1 / x for x in s]
        P = Fv.shape[1]
        vals = np.full(P, mpmath.mpf(0), dtype=object)
        err = np.zeros(P)
        for j in range(P):
            y = [mpmath.re(x * Fv[i, j]) for i, x in enumerate(s)]
            tab = [y]
            for m in range(1, len(h)):
                prev = tab[-1]
                tab.append([(h[i + m] * prev[i] - h[i] * prev[i + 1]) / (h[i + m] - h[i]) for i in range(len(prev) - 1)])
            vals[j] = tab[-1][0]
            err[j] = ERROR_SAFETY * float(abs(tab[-1][0] - tab[-2][-1])) + \
                float(mpmath.mpf(10) ** (-work) * max(abs(v) for v in y)) * 64
            if abs(y[-1]) > 2 * abs(y[0]):
                err[j] = np.inf
        return vals, err
