"""The fixed Talbot contour s(θ) = r θ (cot θ + i), one contour per t (Abate & Valkó 2004), the
samples of all t batched in one call of F (mpmath precision only)."""
from __future__ import annotations

import math

import mpmath
import numpy as np

from .._checks import check_int
from ._common import Inversion, call_F, parse_times
from ._constants import TALBOT_POLE_FACTOR, TALBOT_RATE_POLES


def _refuse(common, digits, t):
    """ValueError for what the contour cannot handle: infinitely many poles on the axis, delays, poles
    on the axis without their bound, double precision, t = 0."""
    sing = common.singularities
    if sing == "imaginary-axis-infinite":
        raise ValueError("singularities = 'imaginary-axis-infinite' cannot be handled by method 'talbot' "
                         "(no contour encloses infinitely many poles on the imaginary axis): "
                         "use method='dehoog'")
    if sing == "delay" or common.delay > 0:
        raise ValueError(f"singularities = {sing!r}, delay = {common.delay!r}: a delay e^(-tau s) is "
                         "not allowed with method 'talbot' (it grows on the contour's left half): use "
                         "invert_delayed(...) to shift the time, or method='dehoog'")
    if sing == "imaginary-axis" and common.max_frequency == 0:
        raise ValueError("poles_bound = None with singularities = 'imaginary-axis': method 'talbot' needs "
                         "poles_bound = max |Im s| of the poles (> 0), or use method='dehoog'")
    if digits is None:
        raise ValueError("digits = None is not supported by method 'talbot' (its e^{rt} cancellation "
                         "needs extra working precision): give digits >= 15, or use method='dehoog' "
                         "or 'fourier' in double precision")
    if np.any(t == 0):
        raise ValueError("t = 0.0 is out of range for method 'talbot': every t must be > 0")


def _degrees(t, digits, wmax, degree):
    """Number of nodes M per t and the working digits of the samples.

    Rules (Abate & Valkó 2004): error ~ 10^{-0.6 M} for r = 2M/(5t) when every singularity is
    enclosed; poles at |Im s| <= poles_bound need r >= TALBOT_POLE_FACTOR * poles_bound, i.e.
    M >= 2.5 TALBOT_POLE_FACTOR poles_bound t; the integrand reaches e^{rt} = e^{0.4 M}, so
    0.4 M / ln 10 digits cancel: they are added to the working precision of the samples.
    """
    nodes = []
    for ti in t:
        M = int(math.ceil((digits + 2) / (0.6 if wmax == 0 else TALBOT_RATE_POLES)))
        if wmax > 0:
            M = max(M, int(math.ceil(2.5 * TALBOT_POLE_FACTOR * wmax * ti)) + 1)
        if degree is not None:
            M = max(M, degree)
        nodes.append(M)
    return nodes, digits + int(math.ceil(0.4 * max(nodes) / math.log(10))) + 10


def _contour(tt, M):
    """Nodes s_k and weights of the trapezoid θ_k = kπ/M (the result) and midpoint θ_k = (k+½)π/M
    rules on the contour of t = tt (same cost, errors of opposite sign and equal size), and r/M."""
    r = 2 * mpmath.mpf(M) / (5 * tt)
    s, w = [], []
    for shift in (0, mpmath.mpf(1) / 2):
        for k in range(M):
            if k == 0 and shift == 0:
                s.append(mpmath.mpc(r))
                w.append(mpmath.exp(r * tt) / 2)
                continue
            th = (k + shift) * mpmath.pi / M
            cot = mpmath.cot(th)
            s.append(r * th * mpmath.mpc(cot, 1))
            sig = th + (th * cot - 1) * cot
            w.append(mpmath.exp(tt * s[-1]) * mpmath.mpc(1, sig))
    return s, w, r / M


def talbot(F, t, t_exact, digits, common, settings):
    """Per-t Talbot inversion of F at the float times t (exact times t_exact, or None): an Inversion."""
    _refuse(common, digits, t)
    wmax = common.max_frequency
    degree = settings.get("degree")
    if degree is not None:
        degree = check_int("degree", degree, lo=4, what="minimum number of Talbot nodes")
    nodes, work = _degrees(t, digits, wmax, degree)
    with mpmath.workdps(work):
        s_all, wts, pre = [], [], []
        for i, ti in enumerate(t):
            tt = mpmath.mpf(t_exact[i]) if t_exact is not None else mpmath.mpf(float(ti))
            s, w, p = _contour(tt, nodes[i])
            s_all.extend(s)
            wts.extend(w)
            pre.append(p)
        s_all = np.array(s_all, dtype=object)
        Fs = call_F(F, s_all, "talbot")
        out_shape = Fs.shape[1:]
        P = int(np.prod(out_shape)) if out_shape else 1
        Fs = Fs.reshape(len(s_all), P)
        values = np.full((t.size, P), mpmath.mpf(0), dtype=object)
        err = np.zeros((t.size, P))
        pos = 0
        for i in range(t.size):
            M = nodes[i]
            for j in range(P):
                trap = pre[i] * mpmath.fsum(mpmath.re(wts[pos + k] * Fs[pos + k, j]) for k in range(M))
                mid = pre[i] * mpmath.fsum(mpmath.re(wts[pos + M + k] * Fs[pos + M + k, j]) for k in range(M))
                values[i, j] = trap
                # |trap - mid| ~ 2 |error|; plus the cancellation floor 10^-work e^{rt}
                err[i, j] = float(abs(trap - mid)) + float(mpmath.mpf(10) ** (-work) * mpmath.exp(2 * mpmath.mpf(M) / 5))
            pos += 2 * M
    values = values.reshape((t.size,) + out_shape)
    err = err.reshape((t.size,) + out_shape)
    used = {"method": "talbot", "digits": digits, "working_digits": work, "poles_bound": wmax,
            "singularities": common.singularities, "delay": 0.0, "degree": degree, "nodes_per_t": nodes,
            "pole_factor": TALBOT_POLE_FACTOR, "n_samples": int(len(s_all)), "n_calls": 1}
    return Inversion(values, err, "talbot", used)


class PreparedTalbot:
    """Talbot has one contour per t (optimal r = 2M/(5t)): nothing to share; each call inverts."""

    def __init__(self, F, digits, common, settings):
        self.F, self.digits, self._common, self._settings = F, digits, common, settings
        self.method = "talbot"
        self.n_samples = 0
        self.n_calls = 0

    def __call__(self, t, estimate=True, derivative=0, order=None, floor=None):
        """Per-t Talbot inversion of s^m F (``estimate``, ``order`` and ``floor`` have no effect)."""
        derivative = check_int("derivative", derivative, lo=0, hi=3, what="order m of s^m F")
        t_float, t_exact = parse_times(t)
        F = self.F
        if derivative:
            def F(s, F=self.F, m=derivative):  # evaluated inside the method's workdps
                out = np.asarray(F(s))
                return out * (s ** m).reshape((-1,) + (1,) * (out.ndim - 1))
        res = talbot(F, t_float, t_exact, digits=self.digits, common=self._common, settings=self._settings)
        self.n_samples += res.settings["n_samples"]
        self.n_calls += 1
        return res

    def fft_step(self, h):
        return float(h)
