r"""The tip basis of the coupled beam and its superposition over a record's knots (Eq. 42).

For one (fluid, N, W, M), :class:`TipEvaluator` gives the tip projections φ(1)ᵀ of the ramp, step,
impulse and impulse-derivative responses, r, u, h, h' (:mod:`fsilib.records`), at any delays, and the
tip responses x(1, t), ẍ_a(1, t) to a record's piecewise-linear interpolant as the exact sums
Σ_k S_k r(t − t_k) + J_k u(t − t_k) and Σ_k S_k h(t − t_k) + J_k h'(t − t_k), with error estimates:
closed forms of the coupled modes summed through cumulative sums for fluids without memory (in vacuo,
potential flow), one prepared Laplace inversion of the basis on a fixed window for fluids with memory
(viscous, acoustic; FFT-summed on a lattice holding the knots). The spectrum built on it is
:mod:`fsilib.spectra`.
"""
from __future__ import annotations

import math

import numpy as np

from . import beam

__all__ = ["TipEvaluator"]

#: the double-precision rounding unit of the estimates
_EPS = 2.220446049250313e-16
#: the largest number of distinct delays evaluated directly at once for a fluid with memory (a record
#: off a uniform lattice: each delay costs ~0.3 ms of head sums, measured for N = 6, viscous)
MAX_DIRECT_DELAYS = 200_000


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
            from .inverted import InvertedSolution, SharedKernels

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

