r"""The fluid-coupled shock response spectrum of a sampled record: the design quantities of §5.2–5.3
for any base acceleration.

The paper's Figs. 7–10 plot, against the beam's frequency W, the peak tip response to the sine shock
of Eq. (63). Here the same two quantities are computed for a record ẍ_i(t) (a :class:`fsilib.records.Record`,
its piecewise-linear interpolant, zero after the last sample t_K):

* ``max_tip_acceleration_ratio`` = max |ẍ_a(1, t)| / max |ẍ_i(t)|,
* ``max_tip_displacement`` = max |x(1, t)|,

over the window 0 ≤ t ≤ t_K + 3·(2π/(W λ₁²)) (:func:`record_window`; for the sine shock t_K = 2π,
peak ½: the window and the ratio of :func:`fsilib.responses.solve_shock`).

Method. By Eq. (42) the tip response is an exact superposition over the record's knots of four tip
basis functions, the tip projections φ(1)ᵀ of the ramp, step, impulse and impulse-derivative responses
R, U, H, H' (:mod:`fsilib.records`):

.. math:: x(1,t) = \sum_k S_k r(t-t_k) + J_k u(t-t_k),\qquad
          \ddot x(1,t) = \sum_k S_k h(t-t_k) + J_k h'(t-t_k),

with S_k the slope changes and J_k the end jumps of the interpolant. r, u, h, h' are closed forms of
the coupled modes (Eqs. 36–42 with a constant added mass: in vacuo, potential flow) or one Laplace
inversion of the tip-projected transforms on the fixed window (viscous, acoustic), so every W of a
sweep shares the fluid kernels (:class:`fsilib.inverted.SharedKernels`). The maxima are sampled at
24 points per period of the highest mode and each of the largest local maxima is refined by nested
grid search (robust at the kinks ẍ_a has at the knots).

Error estimate of each point (absolute, in the quantity's unit): the basis functions' own estimate at
the time of the maximum (inversion estimate or rounding) summed over the knots with weights |S_k|,
|J_k|; the rounding of the superposition; for the modal forms, the change of the maximum when every
added-mass entry moves by the fluid-mode series' tail bound (as :func:`fsilib.responses.solve_shock`).
The piecewise-linear interpolant *is* the input: no interpolation error enters the estimate.

Interpolation estimate (reported separately, ``interpolation_estimate``): if the record samples a
smooth signal g, the interpolant exceeds g by ½ g''(t − t_k)(t_{k+1} − t) on each interval, on average
h²g''/12. The response moves by the response to the record b_k = h̄_k² g''_k/12 (g''_k from the second
differences of the samples, 0 at the end knots), and ẍ_a in addition by the pointwise excess at the
time of the maximum: first order in h², the difference a record of a smooth signal makes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import beam

__all__ = ["record_window", "RecordShockResult", "record_shock", "interpolation_record", "TipEvaluator",
           "record_scales", "dimensional_spectrum", "FREQUENCY_UNITS", "classical_spectrum", "decaying_burst"]

_EPS = 2.220446049250313e-16
#: local maxima of the sampled history refined per quantity
CANDIDATES = 6
#: nested grid search of a maximum: points per bracket and rounds (the bracket shrinks 5x per round:
#: after 12 rounds it is 2·0.2^12 ≈ 8e-9 of a sampling step, a value error ~ (2π/24·8e-9)²/2 ≈ 1e-18)
ZOOM_POINTS = 11
ZOOM_ROUNDS = 12
#: inverted fluids: lattice maxima refined, and Newton steps (from a lattice point, ω δt ≤ 0.13: the
#: error of the time falls ~ 0.13 → 1e-2 → 7e-5 → 1e-8 (ω units), the value's as its square)
NEWTON_CANDIDATES = 3
NEWTON_STEPS = 4
#: sampling pass: points per period of the highest coupled mode (as fsilib.responses)
PER_PERIOD = 24
#: the largest number of distinct delays evaluated directly at once for a fluid with memory (a record
#: off a uniform lattice: each delay costs ~0.3 ms of head sums, measured for N = 6, viscous)
MAX_DIRECT_DELAYS = 200_000


def record_window(W, t_end):
    """t_K + 3·(2π/ω₁), ω₁ = W λ₁²: the record and three periods of the first in vacuo mode."""
    return float(t_end) + 3 * 2 * math.pi / (float(W) * float(beam.eigenvalue(1)) ** 2)


def interpolation_record(record):
    """(b, c): the record of the mean interpolation excess b_k = h̄_k² g''_k/12 and the curvatures g''_k.

    g''_k = 2 S_k/(h_{k−1} + h_k) (the second difference of the samples), h̄_k² = (h_{k−1}² + h_k²)/2, at
    the interior knots; 0 at the end knots (the signal's own start and stop, not a curvature).
    """
    from .records import Record

    h = np.diff(record.t)
    c = np.zeros(record.t.size)
    if record.t.size > 2:
        c[1:-1] = 2 * record.slope_changes[1:-1] / (h[:-1] + h[1:])
    hbar2 = np.zeros(record.t.size)
    hbar2[1:-1] = (h[:-1] ** 2 + h[1:] ** 2) / 2
    return Record(record.t, hbar2 * c / 12, record.name + " (interpolation excess)"), c


class TipEvaluator:
    """Tip basis r, u, h, h' of one (fluid, N, W, M) at any delays, and the tip responses to records.

    ``method`` "modal" (fluids without memory; ``kernels`` the instantaneous kernels, shareable
    across W) or a Laplace method (``kernels`` a SharedKernels or None; the inversion window is
    ``t_window``, fixed so that every call draws the same samples).
    """

    def __init__(self, fluid, N, W, M, t_window, Q=None, method=None, kernels=None):
        self.fluid, self.N, self.W, self.M = fluid, N, float(W), float(M)
        self.t_window = float(t_window)
        self.method = method or ("modal" if fluid.instantaneous else "dehoog")
        self.tip = np.array([beam.mode_shape(n, 1.0) for n in range(1, N + 1)])
        if self.method == "modal":
            from .modal import ModalSolution, instantaneous_kernels

            self.kernels = kernels if kernels is not None else instantaneous_kernels(fluid, N, Q=Q)
            self.sol = ModalSolution(fluid, N, W, M, Q=Q, kernels=self.kernels)
            self.Omega = np.asarray(self.sol.coupled_frequencies, dtype=float)
            self.c = self.tip @ np.asarray(self.sol._data["R"], dtype=float)  # c_k = φ(1)ᵀ ψ_k (ψ_kᵀ b)
            self.g_tip = float(self.tip @ np.asarray(self.sol.instantaneous_gain, dtype=float))
            self.omega_max = max(float(self.Omega[-1]), 1.0)
            self.fluid_modes = self.sol.fluid_modes
        else:
            from .records import _static_gain
            from .responses import InvertedSolution, SharedKernels

            self.inv = InvertedSolution(fluid, N, W, M, self.t_window, Q=Q, method=self.method,
                                        kernels=kernels if isinstance(kernels, SharedKernels) else None)
            self.t_window = max(self.t_window, self.inv.t_max)  # a sweep chunk's shared window
            self.H0 = float(_static_gain(self.inv) @ self.tip)
            self.G_inf = float(np.asarray(self.inv.G_inf, dtype=float) @ self.tip)
            self.g_tip = self.G_inf
            self.omega_max = float(self.inv.omega_max)
            self.fluid_modes = None
            self._prepared = {}

    def prepared(self, t_prep):
        """The prepared inversion of the tip basis [(ĥ − ĥ(0))/s², ĥ, ĥ/s, s ĥ − G∞/s] (ĥ = φ(1)ᵀĤ) on
        the window t_prep: samples drawn once, any delay then costs only its t-dependent part."""
        from .laplace import prepare

        if t_prep not in self._prepared:
            inv, H0, G = self.inv, self.H0, self.G_inf

            def F(s):
                h = inv._tip_H(s)  # memoised by s (and the fluid kernels shared across W)
                return np.stack([(h - H0) / s**2, h, h / s, s * h - G / s], axis=1)

            self._prepared[t_prep] = prepare(F, t_prep, method=inv.method, lazy_estimate=True, **inv._settings())
        return self._prepared[t_prep]

    @classmethod
    def oscillator(cls, omega):
        """The evaluator of one undamped oscillator z̈ + ω² z = −ẍ_i (the classical shock response spectrum)."""
        ev = object.__new__(cls)
        ev.method, ev.N, ev.Omega, ev.c = "modal", 1, np.array([float(omega)]), np.array([-1.0])
        ev.g_tip, ev.omega_max, ev.fluid_modes = -1.0, max(float(omega), 1.0), None
        return ev

    def tail_shifted(self):
        """The same evaluator with every added-mass entry moved by the fluid-mode tail bound (modal), or None."""
        if self.method != "modal" or not self.kernels.tail_estimate:
            return None
        from .responses import _tail_shifted

        return TipEvaluator(self.fluid, self.N, self.W, self.M, self.t_window, method="modal",
                            kernels=_tail_shifted(self.kernels, None))

    # -- weighted sums of the tip basis over knots -----------------------------------------------
    def sums(self, knots, w, t, poly=None):
        """Σ_k w_R r + w_U u (the displacement kind) and Σ_k w_H h + w_D h' (the acceleration kind),
        each at the delays t − t_k ≥ 0, with error estimates: four arrays (len(t),).

        ``w`` maps "R", "U", "H", "D" to per-knot weights (missing: 0); ``poly`` (modal only) the
        exact polynomial part Σ_k w_R (t − t_k) + w_U at t, when the caller has it (the interpolant).
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        w = {k: np.asarray(w.get(k, np.zeros(knots.size)), dtype=float) for k in "RUHD"}
        if self.method == "modal":
            return self._modal_sums(knots, w, t, poly)
        return self._inverted_sums(knots, w, t)

    def _modal_sums(self, knots, w, t, poly):
        """Closed forms r = Σ_m c_m (τ − sin Ω_m τ/Ω_m)/Ω_m², u = Σ_m c_m (1 − cos Ω_m τ)/Ω_m²,
        h = Σ_m c_m sin(Ω_m τ)/Ω_m, h' = Σ_m c_m cos Ω_m τ, summed over the knots through cumulative
        sums of w_k cos Ω_m t_k and w_k sin Ω_m t_k (sin Ω(t − t_k) expanded): O((K + len(t)) N)."""
        Om, c = self.Omega, self.c
        n = np.searchsorted(knots, t, side="right")  # knots with t_k ≤ t
        ph = knots[:, None] * Om[None, :]
        ck, sk = np.cos(ph), np.sin(ph)

        def cum(v):  # Σ_{k < n} of the rows of v, for every t (row 0: the empty sum)
            return np.concatenate([np.zeros((1,) + v.shape[1:]), np.cumsum(v, axis=0)])[n]

        pt = t[:, None] * Om[None, :]
        st, ct = np.sin(pt), np.cos(pt)

        def osc(wk):  # Σ_k w_k sin Ω(t − t_k), Σ_k w_k cos Ω(t − t_k), and Σ_k |w_k|
            C, S = cum(wk[:, None] * ck), cum(wk[:, None] * sk)
            return st * C - ct * S, ct * C + st * S, cum(np.abs(wk))[:, None]

        sR, _, aR = osc(w["R"])
        _, cU, aU = osc(w["U"])
        sH, _, aH = osc(w["H"])
        _, cD, aD = osc(w["D"])
        if poly is None:
            poly = t * cum(w["R"]) - cum(w["R"] * knots) + cum(w["U"])
        poly = np.asarray(poly, dtype=float)[:, None]
        # rounding: each phase Ω t carries ~ eps (1 + Ω t); the cumulative sums up to n eps of Σ|w|
        r = _EPS * (8 * (1 + pt) + n[:, None])
        x = (poly - sR / Om - cU) @ (c / Om**2)
        acc = (sH / Om + cD) @ c
        x_err = (r * (aR / Om + aU) + 8 * _EPS * np.abs(poly)) @ np.abs(c / Om**2)
        acc_err = (r * (aH / Om + aD)) @ np.abs(c)
        return x, x_err, acc, acc_err

    def _inverted_sums(self, knots, w, t):
        """The same sums from r, u, h, h' inverted at the distinct delays (one inversion per call)."""
        rows, ks = np.nonzero(t[:, None] >= knots[None, :])
        b = self._inverted_basis(t[rows] - knots[ks])
        out = []
        for kinds in (("R", "U"), ("H", "D")):
            val, err, mag = (np.zeros(t.size) for _ in range(3))
            for kind in kinds:
                if kind in b:
                    wk = w[kind][ks]
                    terms = wk * b[kind][0]
                    val += np.bincount(rows, weights=terms, minlength=t.size)
                    err += np.bincount(rows, weights=np.abs(wk) * b[kind][1], minlength=t.size)
                    mag += np.bincount(rows, weights=np.abs(terms), minlength=t.size)
            out += [val, err + 4 * _EPS * mag]  # with the rounding of the superposition
        return tuple(out)

    def _inverted_basis(self, tau, need_step=True, derivative=0, estimate=True):
        """{"R", "H", "U", "D"}: (values, errors) of the tip basis at the delays tau (prepared on the
        evaluator's window), or with ``derivative`` m ≥ 1 the m-th derivative of "D" alone."""
        P = self.prepared(self.t_window)
        H0, G = self.H0, self.G_inf
        # delays merged on a grid of 64 ulp of the window (aligned grids give t_j − t_k a few ulp apart)
        q = 64 * float(np.spacing(max(self.t_window, 1.0)))
        uniq, idx = np.unique(np.round(tau / q) * q, return_inverse=True)
        if uniq.size > MAX_DIRECT_DELAYS:
            raise ValueError(f"the record's knots and the sampling times give {uniq.size} distinct delays (more than "
                             f"{MAX_DIRECT_DELAYS}) for a fluid with memory: sample the record on a uniform step "
                             "(its knots then lie on the sampling lattice)")
        res = P(uniq, estimate=estimate, derivative=derivative)
        v = np.array(res.values, dtype=float)
        e = np.array(res.error_estimate, dtype=float) if estimate else np.zeros_like(v)
        if derivative:
            return {"D": (v[idx, 3], e[idx, 3])}
        v, e = _from_rest(uniq, v, e, H0, G)
        # the merge moved each delay by ≤ q/2: add (q/2) max|f'| (r' = u, u' = h, h' and |h''| ≤ ω max|h'|)
        peak = np.max(np.abs(v), axis=0, initial=0.0)
        slope = {"R": peak[2], "H": peak[3], "U": peak[1], "D": self.omega_max * peak[3]}
        return {k: (v[idx, i], e[idx, i] + q / 2 * slope[k]) for i, k in enumerate("RHUD")}

    def lattice(self, record, dt, t_window):
        """(t, {"x", "acc"}): the tip responses on the lattice t_j = j·dt' ⊃ the record's knots, by one
        FFT-summed inversion of the basis on the lattice (dt' = dt adjusted to an FFT step of a window
        ≥ t_window; the knots must be lattice points). None if the record is not on such a lattice."""
        from .laplace import SCALE, fft_step

        L_min = 2 * SCALE * self.t_window / dt  # the inversion window: the evaluator's (a chunk's) own
        k2 = 2 ** max(0, min(12, int(math.floor(math.log2(max(L_min, 1.0)))) - 3))
        t_prep = math.ceil(L_min / k2 - 1e-9) * k2 * dt / (2 * SCALE)
        step = fft_step(t_prep, dt)
        index = np.round(record.t / step)
        if np.max(np.abs(record.t - index * step)) > 1e-9 * step or t_prep < self.t_window:
            return None
        self.t_window = t_prep  # every later evaluation on this window (its samples are drawn here)
        n = int(math.floor(t_window / step * (1 + 1e-12))) + 1
        grid = step * np.arange(n)
        res = self.prepared(t_prep)(grid, estimate=False)
        v, _ = _from_rest(grid, np.array(res.values, dtype=float), np.zeros((n, 4)), self.H0, self.G_inf)
        self._lattice = (step, v)
        return grid, self.lattice_response(record, grid)

    def lattice_sums(self, record, w, n):
        """The sums of :meth:`sums` (values only) on the first n lattice points, from the lattice basis."""
        step, v = self._lattice
        index = np.round(record.t / step).astype(int)
        rows, ks = np.nonzero(np.arange(n)[:, None] >= index[None, :])
        lag = rows - index[ks]
        g = lambda k: np.asarray(w.get(k, np.zeros(record.t.size)), dtype=float)[ks]
        add = lambda vals: np.bincount(rows, weights=vals, minlength=n)
        return (add(g("R") * v[lag, 0] + g("U") * v[lag, 2]), add(g("H") * v[lag, 1] + g("D") * v[lag, 3]))

    def lattice_response(self, record, grid):
        """{"x", "acc"} on the lattice points ``grid`` (values only)."""
        S, J = record.slope_changes, record.jumps
        x, rel = self.lattice_sums(record, {"R": S, "U": J, "H": S, "D": J}, grid.size)
        return {"x": x, "acc": rel + record.acceleration(grid)}

    def lattice_scallop(self, record, curvature, grid):
        """:meth:`scallop_acceleration` on the lattice points ``grid``."""
        cu, ch, c = _scallop_weights(record, curvature)
        xu, rh = self.lattice_sums(record, {"U": cu, "H": ch}, grid.size)
        return xu + rh + _scallop(record, c, grid)

    def derivatives(self, record, t, kind):
        """(f, f', f'') at the times t of the tip displacement (kind "x") or absolute acceleration ("acc"),
        all from the basis at the delays (f' of x: Σ S u + J h; of ẍ_a: Σ S h' + J h'' + ẍ_i')."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        S, J = record.slope_changes, record.jumps
        rows, ks = np.nonzero(t[:, None] >= record.t[None, :])
        tau = t[rows] - record.t[ks]
        b = {k: v[0] for k, v in self._inverted_basis(tau, estimate=False).items()}
        Sk, Jk = S[ks], J[ks]
        add = lambda w: np.bincount(rows, weights=w, minlength=t.size)
        if kind == "x":
            return add(Sk * b["R"] + Jk * b["U"]), add(Sk * b["U"] + Jk * b["H"]), add(Sk * b["H"] + Jk * b["D"])
        d1 = self._inverted_basis(tau, derivative=1, estimate=False)["D"][0]
        d2 = self._inverted_basis(tau, derivative=2, estimate=False)["D"][0]
        k = np.clip(np.searchsorted(record.t, t, side="right") - 1, 0, record.t.size - 2)
        slope = np.where((t >= record.t[0]) & (t < record.end), np.diff(record.a)[k] / np.diff(record.t)[k], 0.0)
        return (add(Sk * b["H"] + Jk * b["D"]) + record.acceleration(t), add(Sk * b["D"] + Jk * d1) + slope,
                add(Sk * d1 + Jk * d2))

    # -- responses to a record -----------------------------------------------------------------
    def response(self, record, t):
        """Tip responses to the record's interpolant at the times t (Eq. 42, exact superposition): dict
        of arrays (len(t),) ``x``, ``x_error``, ``rel`` (relative ẍ(1, t)), ``acc`` (absolute ẍ_a(1, t)),
        ``acc_error``."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        S, J = record.slope_changes, record.jumps
        p = record.acceleration(t)
        x, xe, rel, re = self.sums(record.t, {"R": S, "U": J, "H": S, "D": J}, t, poly=p)
        return {"x": x, "x_error": xe, "rel": rel, "acc": rel + p, "acc_error": re}

    def scallop_acceleration(self, record, curvature, t):
        """ẍ_a(1, t) of the interpolant's excess over a smooth signal of curvatures g''_k: on each interval
        e(t) = ½ c_k (t − t_k)(t_{k+1} − t), c_k the mean of the end curvatures. As delayed quadratics
        its relative response is Σ_k c_k [u(t − t_{k+1}) − u(t − t_k)] + ½ c_k h_k [h(t − t_k) + h(t − t_{k+1})]
        (the ramp's response twice differentiated is h, the half-square's is u); plus e(t) itself."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        cu, ch, c = _scallop_weights(record, curvature)
        # u is a displacement-kind basis: its sum is the first output, with h' weights 0
        xu, _, _, _ = self.sums(record.t, {"U": cu}, t)
        _, _, rh, _ = self.sums(record.t, {"H": ch}, t)
        return xu + rh + _scallop(record, c, t)


def _scallop_weights(record, curvature):
    """Per-knot weights of u and h of the scallops (see :meth:`TipEvaluator.scallop_acceleration`), and
    the interval curvatures c_k."""
    h = np.diff(record.t)
    c = (curvature[:-1] + curvature[1:]) / 2
    # per knot j: the start of interval j and the end of interval j − 1
    cu = np.concatenate([-c, [0.0]]) + np.concatenate([[0.0], c])
    ch = np.concatenate([c * h / 2, [0.0]]) + np.concatenate([[0.0], c * h / 2])
    return cu, ch, c


def _scallop(record, c, t):
    """e(t) = ½ c_k (t − t_k)(t_{k+1} − t) on [t_0, t_K], 0 outside."""
    k = np.clip(np.searchsorted(record.t, t) - 1, 0, record.t.size - 2)
    inside = (t >= record.t[0]) & (t <= record.end)
    return np.where(inside, 0.5 * c[k] * (t - record.t[k]) * (record.t[k + 1] - t), 0.0)


def _polynomial_max(grid, values, t0, points=9, degree=6):
    """max |f| of a smooth f near t0 from its lattice values: a degree-6 fit through the 9 lattice points
    around t0, maximised on a fine grid of the central ±2 steps."""
    i = int(np.clip(np.searchsorted(grid, t0), points // 2, grid.size - 1 - points // 2))
    sl = slice(i - points // 2, i + points // 2 + 1)
    dt = grid[1] - grid[0]
    u = (grid[sl] - grid[i]) / dt
    coef = np.polyfit(u, values[sl], degree)
    fine = np.linspace(-2, 2, 4001)
    return float(np.max(np.abs(np.polyval(coef, fine))))


def _from_rest(tau, v, e, H0, G):
    """Add back the parts subtracted before inversion (ĥ(0) τ to r, G∞ to h') and the values at rest
    (r, h, u vanish at τ = 0, h'(0+) = G∞): columns R, H, U, D."""
    v = v.copy()
    v[:, 0] += tau * H0
    v[:, 3] += G
    at0 = tau == 0
    v[at0, :3], e[at0] = 0.0, 0.0
    v[at0, 3] = G
    return v, e


def _newton_max(ev, record, grid, values, kind, t_window):
    """max |f| for an inverted evaluator: the largest lattice samples, each refined by Newton steps on
    f' (f', f'' from the basis at the delays); a step is kept within one lattice step, and a maximum
    at a kink (a knot of ẍ_a) stays at its sample. Returns (value, time)."""
    from .maxima import _candidates

    dt = float(grid[1] - grid[0])
    cand = _candidates(values, NEWTON_CANDIDATES)
    best_v, best_t = float(np.max(np.abs(values))), float(grid[int(np.argmax(np.abs(values)))])
    t = grid[cand].astype(float)
    start = t.copy()
    for _ in range(NEWTON_STEPS):
        f, f1, f2 = ev.derivatives(record, t, kind)
        i = int(np.argmax(np.abs(f)))
        if abs(f[i]) > best_v:
            best_v, best_t = float(abs(f[i])), float(t[i])
        with np.errstate(divide="ignore", invalid="ignore"):
            new = t - f1 / f2
        new = np.where(np.isfinite(new) & (np.abs(new - start) <= dt), new, t)
        new = np.clip(new, 0.0, t_window)
        if np.all(np.abs(new - t) <= 1e-12 * max(t_window, 1.0)):
            break
        t = new
    f = ev.derivatives(record, t, kind)[0]
    i = int(np.argmax(np.abs(f)))
    if abs(f[i]) > best_v:
        best_v, best_t = float(abs(f[i])), float(t[i])
    return best_v, best_t


def _sampling_grid(record, t_window, omega_max):
    """Uniform times 0..t_window, 24 per period of ω_max; on a uniform record a step dividing its own,
    so that the delays t_j − t_k lie on one lattice (few distinct delays for an inversion)."""
    n = max(2000, int(PER_PERIOD * omega_max * t_window / (2 * math.pi)) + 1)
    dt = t_window / (n - 1)
    h = np.diff(record.t)
    if np.all(np.abs(h - h[0]) <= 1e-9 * h[0]) and abs(record.t[0] / h[0] - round(record.t[0] / h[0])) < 1e-9:
        dt = h[0] / math.ceil(h[0] / dt)
    grid = dt * np.arange(int(math.floor(t_window / dt * (1 + 1e-12))) + 1)
    grid = grid[grid <= t_window]
    if grid[-1] < t_window:
        grid = np.append(grid, t_window)
    return grid


def _zoom_max(f, grid, values, t_window):
    """max |f| over [0, t_window]: the largest sampled local maxima, each refined by nested grid search.

    f maps an array of times to an array of values. Returns (value, time)."""
    from .maxima import _candidates

    cand = _candidates(values, CANDIDATES)
    lo = grid[np.maximum(cand - 1, 0)]
    hi = grid[np.minimum(cand + 1, grid.size - 1)]
    best_v, best_t = float(np.max(np.abs(values))), float(grid[int(np.argmax(np.abs(values)))])
    u = np.linspace(0.0, 1.0, ZOOM_POINTS)
    for _ in range(ZOOM_ROUNDS):
        pts = lo[:, None] + (hi - lo)[:, None] * u[None, :]
        pts = np.clip(pts, 0.0, t_window)
        v = np.abs(np.asarray(f(pts.ravel()), dtype=float)).reshape(pts.shape)
        j = np.argmax(v, axis=1)
        rows = np.arange(cand.size)
        top = v[rows, j]
        i = int(np.argmax(top))
        if top[i] > best_v:
            best_v, best_t = float(top[i]), float(pts[i, j[i]])
        lo = pts[rows, np.maximum(j - 1, 0)]
        hi = pts[rows, np.minimum(j + 1, ZOOM_POINTS - 1)]
    return best_v, best_t


def _peak_shortfall(record):
    """|peak of the parabola through the largest sample and its neighbours| − max|a_k| (≥ 0): by how
    much the samples miss the peak of the smooth signal they sample (0 at an end knot)."""
    k = int(np.argmax(np.abs(record.a)))
    if k == 0 or k == record.t.size - 1:
        return 0.0
    tt, aa = record.t[k - 1:k + 2] - record.t[k], record.a[k - 1:k + 2]
    c2, c1, c0 = np.polyfit(tt, aa, 2)
    if c2 == 0:
        return 0.0
    tv = -c1 / (2 * c2)
    if not tt[0] <= tv <= tt[2]:
        return 0.0
    return max(abs(c0 + c1 * tv + c2 * tv**2) - abs(record.a[k]), 0.0)


@dataclass(frozen=True)
class RecordShockResult:
    """The two design quantities of a record at one (fluid, W, M), with their error estimates.

    ``error_estimate`` and ``interpolation_estimate`` are dicts by quantity (absolute, in the
    quantity's unit; ``interpolation_estimate["max_tip_acceleration"]``: that of max|ẍ_a(1, t)| itself,
    the ratio's less the change of the record's peak); ``peak`` is max|ẍ_i| of the record; ``t_max``
    the window.
    """

    max_tip_displacement: float
    time_of_max_displacement: float
    max_tip_acceleration_ratio: float
    time_of_max_acceleration: float
    t_max: float
    peak: float
    modes: int
    method: str
    error_estimate: dict
    interpolation_estimate: dict
    settings: dict = field(default_factory=dict)


def record_shock(fluid, W, M, record, N=6, Q=None, method=None, kernels=None):
    """The shock response spectrum point of a record: tip maxima over 0 ≤ t ≤ :func:`record_window`.

    Parameters
    ----------
    fluid : FluidModel; W, M : Eq. (3); record : :class:`fsilib.records.Record`; N : beam modes
    Q : vertical fluid modes (None: automatic); method : "modal" or a Laplace method (None: as solve_shock)
    kernels : instantaneous kernels (modal) or a SharedKernels (inversion) shared across a sweep

    Returns
    -------
    RecordShockResult (the sine shock of Eq. (63) sampled finely gives solve_shock's values to its
    ``interpolation_estimate``)
    """
    from .validation import check_modes, check_real

    N = check_modes(N)
    W = float(check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency"))
    M = float(check_real("M", M, lo=0, what="density ratio"))
    peak = record.peak
    if not peak > 0:
        raise ValueError(f"{record.name}: every sample is 0: the acceleration ratio needs a record with max|a_k| > 0")
    t_window = record_window(W, record.end)
    ev = TipEvaluator(fluid, N, W, M, t_window, Q=Q, method=method, kernels=kernels)
    t_window = record_window(W, record.end)
    grid = _sampling_grid(record, t_window, ev.omega_max)
    if ev.method == "modal":
        first = ev.response(record, grid)
        xd, td = _zoom_max(lambda t: ev.response(record, t)["x"], grid, first["x"], t_window)
        xa, ta = _zoom_max(lambda t: ev.response(record, t)["acc"], grid, first["acc"], t_window)
    else:
        lattice = ev.lattice(record, float(grid[1] - grid[0]), t_window)
        if lattice is None:  # a record off any lattice: every delay evaluated directly
            first = ev.response(record, grid)
        else:
            grid, first = lattice
        xd, td = _newton_max(ev, record, grid, first["x"], "x", t_window)
        xa, ta = _newton_max(ev, record, grid, first["acc"], "acc", t_window)
    at = ev.response(record, np.array([td, ta]))
    err = {"max_tip_displacement": float(at["x_error"][0]) + 1e-15 * xd,
           "max_tip_acceleration_ratio": (float(at["acc_error"][1]) + 1e-15 * xa) / peak}
    shifted = ev.tail_shifted()
    if shifted is not None:  # first order in the added-mass change: the value moves as at the time of the maximum
        moved = shifted.response(record, np.array([td, ta]))
        err["max_tip_displacement"] += abs(abs(moved["x"][0]) - xd)
        err["max_tip_acceleration_ratio"] += abs(abs(moved["acc"][1]) - xa) / peak
    b, curvature = interpolation_record(record)
    db = ev.response(b, np.array([td]))
    # the acceleration of the smooth signal: the sampled history less the response to the interpolant's
    # excess (the scallops ½ g''(t − t_k)(t_{k+1} − t)), maximised near the sampled maximum
    if ev.method != "modal" and getattr(ev, "_lattice", None) is not None:
        corrected = first["acc"] - ev.lattice_scallop(record, curvature, grid)
        xa_smooth = _polynomial_max(grid, corrected, ta)
    else:
        h_loc = float(np.max(np.diff(record.t)))
        local = np.linspace(max(ta - 2 * h_loc, 0.0), min(ta + 2 * h_loc, t_window), 41)
        smooth = lambda t: ev.response(record, t)["acc"] - ev.scallop_acceleration(record, curvature, t)
        xa_smooth, _ = _zoom_max(smooth, local, smooth(local), t_window)
    interp = {"max_tip_displacement": abs(float(db["x"][0])),
              "max_tip_acceleration_ratio": abs(xa - xa_smooth + xa / peak * _peak_shortfall(record)) / peak,
              "max_tip_acceleration": abs(xa - xa_smooth)}
    return RecordShockResult(xd, td, xa / peak, ta, t_window, peak, N, ev.method, err, interp,
                             settings={"samples": int(grid.size), "max_frequency": ev.omega_max,
                                       "knots": int(record.t.size), "fluid_modes": ev.fluid_modes,
                                       "interpolation": "piecewise linear, zero outside [t_0, t_K] (exact input)"})


def decaying_burst(t_end=8.0, step=0.02, frequencies=(1.0, 2.6), amplitudes=(1.0, 0.6), decay=0.5, name="burst"):
    """A measured-like record, a decaying two-frequency burst: Σ_j A_j sin(ω_j t)·e^{−decay t} under a
    (1 − cos(2πt/t_end))/2 taper (zero at both ends), sampled with ``step`` on [0, t_end] (dimensionless,
    Table 1a)."""
    from .records import make_record

    t = np.linspace(0.0, t_end, int(round(t_end / step)) + 1)
    taper = (1 - np.cos(2 * np.pi * t / t_end)) / 2
    a = sum(A * np.sin(w * t) for A, w in zip(amplitudes, frequencies)) * np.exp(-decay * t) * taper
    return make_record(t, a, name=name)


#: the units a natural frequency is given in, and its factor to rad/s
FREQUENCY_UNITS = {"Hz": 2 * math.pi, "rad/s": 1.0}


def record_scales(record_si):
    """(ω_i, U_i) that make a record in s and m/s² dimensionless (Table 1a) as the sine shock is: its
    last time t_K maps to 2π (ω_i = 2π/t_K) and its peak to ½ (U_i = 2 a_peak/ω_i, as
    :mod:`fsilib.parameters` for the shock of Eq. 63)."""
    omega_i = 2 * math.pi / record_si.end
    return omega_i, 2 * record_si.peak / omega_i


def dimensional_spectrum(fluid, record_si, natural_frequencies, *, unit="Hz", M, alpha=None, gamma=None, R1=None,
                         nu=None, c_f=None, N=6, quantity="max_tip_acceleration_ratio", executor=None, progress=None,
                         closure=None):
    """A record's shock response spectrum from SI input, with SI outputs.

    Parameters
    ----------
    fluid : "vacuo", "potential", "viscous" or "acoustic"
    record_si : :class:`fsilib.records.Record` with t in s and ẍ_i in m/s² (``read_record(path)`` of a
        file in those units, or ``make_record``)
    natural_frequencies : the beam's first natural frequency in vacuo, ω₁ = W λ₁² ω_i, in ``unit``
    unit : "Hz" (cyclic, ω₁ = 2π f₁) or "rad/s"
    M, alpha, gamma : Eqs. (3), (16); R1 (m) with nu (m²/s, viscous: β = R₁²ω_i/ν, Eq. 16) or c_f
        (m/s, acoustic: Ω = R₁ω_i/c_f, Eq. 17)
    N, quantity, executor, progress, closure : as :func:`fsilib.sweeps.sweep`

    Returns
    -------
    xarray.DataArray over ``natural_frequency`` (in ``unit``), with coordinates W, ``error_estimate``
    and ``interpolation_estimate``: ``max_tip_acceleration_m_s2`` (max|ẍ_a(1, t)|, m/s²) or
    ``max_tip_displacement_m`` (max|x(1, t)|, m). The scales ω_i, U_i (:func:`record_scales`) are
    internal: the result does not depend on them.
    """
    from .parameters import compressibility_number, scales, stokes_number
    from .records import make_record
    from .sweeps import sweep
    from .validation import check_array, check_choice, check_real

    check_choice("unit", unit, tuple(FREQUENCY_UNITS))
    f = check_array("natural_frequencies", natural_frequencies, lo=0, lo_open=True, what="first natural frequency")
    omega_i, U_i = record_scales(record_si)
    k = scales(omega_i, U_i)
    record = make_record(record_si.t / k["time_s"], record_si.a / k["acceleration_m_s2"], name=record_si.name)
    W = f * FREQUENCY_UNITS[unit] / (omega_i * float(beam.eigenvalue(1)) ** 2)
    from .fluids import PARAMETERS

    check_choice("fluid", fluid, tuple(PARAMETERS))
    beta = Omega = None
    if "beta" in PARAMETERS[fluid]:  # the Stokes number from the record's time scale (Eq. 16)
        R1, nu = (check_real(n, v, lo=0, lo_open=True, what=w) for n, v, w in
                  (("R1", R1, "beam radius (m)"), ("nu", nu, "kinematic viscosity (m^2/s)")))
        beta = float(stokes_number(omega_i, R1, nu))
    if "Omega" in PARAMETERS[fluid]:  # the compressibility number from it (Eq. 17)
        R1, c_f = (check_real(n, v, lo=0, lo_open=True, what=w) for n, v, w in
                   (("R1", R1, "beam radius (m)"), ("c_f", c_f, "speed of sound (m/s)")))
        Omega = float(compressibility_number(omega_i, R1, c_f))
    curve = sweep(fluid, "W", W, M=M, alpha=alpha, gamma=gamma, beta=beta, Omega=Omega, N=N, quantity=quantity,
                  executor=executor, progress=progress, closure=closure, excitation=record)
    if quantity == "max_tip_displacement":
        factor, name = k["displacement_m"], "max_tip_displacement_m"
    else:  # the ratio to the record's peak, times the peak
        factor, name = record_si.peak, "max_tip_acceleration_m_s2"
    attrs = dict(curve.attrs, omega_i=omega_i, U_i=U_i, unit=unit, peak_acceleration_m_s2=record_si.peak,
                 window=f"0 <= t <= t_K + 3 periods of the first mode, t_K = {record_si.end!r} s")
    if beta is not None:
        attrs["beta"] = beta
    if Omega is not None:
        attrs["Omega"] = Omega
    # the peak acceleration in m/s² is max|ẍ_a| itself: its estimate without the change of the record's peak
    return _si_curve(curve, factor, name, f, attrs, "interpolation_estimate_response")


def _si_curve(curve, factor, name, f, attrs, estimate):
    """The dimensionless W curve as an SI curve over the natural frequency (values and estimates × factor)."""
    import xarray as xr

    return xr.DataArray(curve.values * factor, dims=("natural_frequency",), name=name, attrs=attrs,
                        coords={"natural_frequency": f, "W": ("natural_frequency", curve.coords["W"].values),
                                "error_estimate": ("natural_frequency", curve.error_estimate.values * factor),
                                "interpolation_estimate": ("natural_frequency",
                                                           curve[estimate].values * factor)})


def classical_spectrum(record, omega):
    """The classical (single-oscillator, undamped) shock response spectrum of a record: for each ω,
    max_t |z̈ + ẍ_i| / max|ẍ_i| with z̈ + ω² z = −ẍ_i from rest, over 0 ≤ t ≤ t_K + 3·2π/ω.

    The same exact superposition as :func:`record_shock` with one mode of frequency ω, unit
    participation and unit tip value (the beam in vacuo is this sum over its modes, weighted by φ_n⁰
    and φ_n(1)). Returns an array (len(omega),).
    """
    from .validation import check_array

    omega = check_array("omega", np.atleast_1d(omega), lo=0, lo_open=True, what="oscillator frequency")
    out = np.empty(omega.size)
    for i, w in enumerate(omega):
        ev = TipEvaluator.oscillator(float(w))
        t_window = record.end + 3 * 2 * math.pi / float(w)
        grid = _sampling_grid(record, t_window, max(float(w), 1.0))
        first = ev.response(record, grid)
        out[i] = _zoom_max(lambda t: ev.response(record, t)["acc"], grid, first["acc"], t_window)[0] / record.peak
    return out
