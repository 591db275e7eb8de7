"""The Laplace-inversion solution of the coupled system, for fluids with memory (Eq. 40, §4.1).

The modal system of Eqs. (37)–(40) with the frequency-dependent fluid kernels Ĉ_i(s), Ĉ(s) of
:mod:`fsilib.coupling` is solved in the Laplace domain and inverted numerically
(:mod:`fsilib.laplace`): :class:`InvertedSolution` gives the response functions H_n(t) (Eq. 42) and
the tip displacement and absolute tip acceleration under a delayed-piece excitation (the sine shock
of Eqs. 63–64 by default); :class:`SharedKernels` lets the solutions of a W sweep share the fluid
kernels of one inversion window. The sine-shock maxima built on it are :func:`fsilib.responses.solve_shock`.
"""
from __future__ import annotations

import mpmath
import numpy as np

from . import beam
from .excitations import SineShock
from .precision import for_precision
from .validation import check_real

#: largest ω_N·t_max a Laplace inversion is asked to cover: the Fourier series needs ~ω_N T/π terms
#: per band (T = 2 t_max), each a linear solve of the N×N system (Fig. 7 with N = 9 at W = 10: 5e4)
MAX_INVERSION_PERIODS = 2e5

__all__ = ["SharedKernels", "InvertedSolution", "MAX_INVERSION_PERIODS"]


def _kernels_at_infinity(fluid, N, Q, digits):
    """(Ĉ(∞), Ĉ_i(∞)): the instantaneous part of the fluid kernels (Eqs. 47, 54–56, 62)."""
    return fluid.kernels_at_infinity(N, Q=Q, digits=digits)


class SharedKernels:
    """Fluid kernels shared by the solutions of a W sweep on one inversion window (§5.2–5.4).

    The kernels Ĉ_i(s), Ĉ(s) depend on the fluid, N and Q but not on W or M (coupling.py). The
    s-grid of a Fourier-series inversion depends only on its window ``t_max`` and its
    ``max_frequency``: solutions built with the same ``SharedKernels`` (same fluid, N, window and
    frequency coverage) draw identical s arrays, and each array's kernels are computed once here
    (memoised by the bytes of s). A chunk of a W sweep uses the largest window and the highest
    frequency of its W values (see :func:`fsilib.sweeps.chunk_W`).

    Parameters
    ----------
    fluid : FluidModel (with memory: Viscous, Acoustic)
    N : number of beam modes
    t_max : the inversion window shared by the chunk (≥ every W's own window)
    max_frequency : the highest frequency covered (≥ every W's max(ω_N, 1))
    Q : vertical fluid modes (None: automatic)
    """

    def __init__(self, fluid, N, t_max, max_frequency, Q=None):
        self.fluid, self.N, self.Q = fluid, N, Q
        self.t_max = float(check_real("t_max", t_max, lo=0, lo_open=True, what="end of the shared window"))
        self.max_frequency = float(check_real("max_frequency", max_frequency, lo=0, lo_open=True,
                                              what="highest frequency of the shared s-grid"))
        self._memo = {}
        self._wider = {}
        self.evaluations = 0

    def at_coverage(self, max_frequency):
        """The kernels of this window at a higher frequency coverage (one object per coverage, kept
        here): the widened solves of a chunk's points then share their s-grids too."""
        max_frequency = float(max_frequency)
        if max_frequency <= self.max_frequency:
            return self
        if max_frequency not in self._wider:
            self._wider[max_frequency] = SharedKernels(self.fluid, self.N, self.t_max, max_frequency, self.Q)
        return self._wider[max_frequency]

    def kernels(self, s, digits=None):
        """The fluid kernels on the array s, computed once per distinct array."""
        key = (digits, mpmath.mp.dps if digits is not None else None,
               s.tobytes() if s.dtype != object else tuple((x.real, x.imag) for x in s))
        if key not in self._memo:
            self._memo[key] = self.fluid.kernels(s, self.N, Q=self.Q, digits=digits)
            self.evaluations += s.size
        return self._memo[key]


class InvertedSolution:
    """Responses of the coupled system obtained by numerical Laplace inversion (Eq. 40).

    One object per (fluid, N, W, M, window). Each quantity is a *prepared* inversion
    (:func:`fsilib.laplace.prepare_delayed`): its samples are drawn once for the whole window
    (the transforms are also memoised per s-array, so that the two sine-shock pieces and the
    displacement and acceleration share one evaluation of the fluid kernels), and any t in
    [0, t_max] — a history, a max refinement — costs only the t-dependent part of the method.

    * tip displacement x(1, t) = L⁻¹[φ(1)ᵀ Ĥ(s) ẍ̂_i(s)];
    * absolute tip acceleration ẍ_a(1, t) = L⁻¹[φ(1)ᵀ (s² Ĥ(s) − G∞) ẍ̂_i(s)] + (φ(1)ᵀ G∞ + 1) ẍ_i(t),
      G∞ = lim s² Ĥ(s), subtracted analytically so that the transform inverted decays (docs/errata.md);
    * their time derivatives (``derivative=m``) from the same samples, by inverting s^m times the
      transform (both start from rest: for the sine shock x, ẋ, ẍ and the relative ẍ, d/dt ẍ
      vanish at t = 0+; :meth:`_at_rest` counts them from the pieces' decay);
    * the excitation (default: the sine shock of Eqs. 63–64) as delayed pieces of one shape
      (never e^{−2πs} inside a series).

    ``max_frequency`` (default max(ω_N, 1)) and ``kernels`` (a :class:`SharedKernels`, whose
    window and frequency then apply) serve the sweeps. W and M accept decimal strings; with digits
    they are taken exactly (:func:`fsilib.precision.for_precision`; a float is its binary value,
    without the PrecisionWarning of :func:`fsilib.responses.solve_shock`); the window and the frequency coverage
    are doubles.
    """

    def __init__(self, fluid, N, W, M, t_max, Q=None, digits=None, method="dehoog", kernels=None,
                 max_frequency=None, excitation=None):
        from .coupling import ModalSystem

        W, M = for_precision("W", W, digits, warn=False), for_precision("M", M, digits, warn=False)
        self.system = ModalSystem(fluid, N, W, M, Q=Q, digits=digits)
        self.fluid, self.N, self.digits, self.method = fluid, N, digits, method
        self.shared = kernels
        self.t_max = float(for_precision("t_max", t_max, None))
        self.excitation = SineShock(digits) if excitation is None else excitation
        if len({type(p) for p in self.excitation.pieces}) != 1:
            raise ValueError(f"excitation = {self.excitation.name!r} mixes piece shapes: one prepared inversion "
                             "serves the pieces of one shape (give one InvertedSolution per shape)")
        self.omega_max = max(float(self.system.omega[-1]), 1.0)
        if self.omega_max * self.t_max > MAX_INVERSION_PERIODS:
            raise ValueError(f"t_max = {self.t_max:.6g} is out of range for W = {W!r}, N = {N}: the Laplace inversion must "
                             f"cover omega_N t_max = {self.omega_max * self.t_max:.3g} (omega_N = {self.omega_max:.4g}); "
                             f"omega_N * t_max must be <= {MAX_INVERSION_PERIODS:.0e}")
        if max_frequency is not None:
            self.omega_max = max(self.omega_max, float(max_frequency))
        if kernels is not None:
            self.t_max = max(self.t_max, kernels.t_max)
            self.omega_max = max(self.omega_max, kernels.max_frequency)
        if self.omega_max * self.t_max > MAX_INVERSION_PERIODS:
            raise ValueError(f"max_frequency = {self.omega_max:.6g} is out of range for t_max = {self.t_max:.6g}: the "
                             f"inversion would sum max_frequency * t_max = {self.omega_max * self.t_max:.3g} periods; "
                             f"max_frequency * t_max must be <= {MAX_INVERSION_PERIODS:.0e}")
        self.tip_shape = np.array([beam.mode_shape(n, 1.0, digits=digits) for n in range(1, N + 1)],
                                  dtype=object if digits is not None else float)
        C_inf, C_i_inf = _kernels_at_infinity(fluid, N, Q, digits)
        G_inf = self.system.instantaneous_gain((C_inf, C_i_inf))
        self.G_inf = np.real(G_inf) if digits is None else np.array([mpmath.re(g) for g in G_inf], dtype=object)
        with mpmath.workdps(digits or 15):
            self.g_tip = self.G_inf.dot(self.tip_shape)
        self._memo = {}
        self._systems = {}
        self._prepared = {}
        self.samples_drawn = 0
        self.fluid_modes = None

    def _system_at(self, dps):
        """The modal system at the working precision the inversion method set for its samples.

        Inversion methods raise the precision of the samples above the target (Talbot by ~0.17
        digit per node, de Hoog by the e^{at} amplification): F must be evaluated at the caller's
        current ``mpmath.mp.dps``, not at ``digits``.
        """
        from .coupling import ModalSystem

        if dps not in self._systems:
            self._systems[dps] = ModalSystem(self.fluid, self.N, self.system.W, self.system.M,
                                             Q=self.system.Q, digits=dps)
        return self._systems[dps]

    @staticmethod
    def _key(s):
        if s.dtype != object:
            return s.tobytes()
        return (mpmath.mp.dps,) + tuple((x.real, x.imag) for x in s)

    def _H(self, s):
        key = ("H", self._key(s))
        if key not in self._memo:
            system = self.system if s.dtype != object else self._system_at(mpmath.mp.dps)
            if self.shared is not None:
                kern = self.shared.kernels(s, None if s.dtype != object else mpmath.mp.dps)
            else:
                kern = system.kernels(s)
            self.fluid_modes = kern.Q
            self._memo[key] = np.ascontiguousarray(system.response_functions(s, kern))
            self.samples_drawn += s.size
        return self._memo[key]

    def _tip_H(self, s):
        """φ(1)ᵀ Ĥ(s), memoised (the pieces and both quantities ask for the same samples)."""
        key = ("tip", self._key(s))
        if key not in self._memo:
            self._memo[key] = self._H(s).dot(self.tip_shape)
        return self._memo[key]

    def _settings(self):
        # the fluid's singularity class (FluidModel.singularities): poles within |Im s| <= max(ω_N, 1), or
        # infinitely many on the imaginary axis, whose estimate must reach past the coverage
        # (FluidModel.estimate_settings)
        kw = {"max_frequency": self.omega_max, "singularities": self.fluid.singularities}
        kw.update(self.fluid.estimate_settings(self.omega_max, self.method))
        return kw

    def _relative(self, s):
        """φ(1)ᵀ (s² Ĥ(s) − G∞), the decaying part of the tip acceleration's transform."""
        return (s * s * self._tip_H(s) - self.g_tip)[:, None]

    def prepared(self, quantity, grid=None, floor=None):
        """The prepared inversion of "displacement", "relative_acceleration" or "response_functions".

        For the tip quantities it is the inversion of the response to one *unit* piece,
        transform(s)·ĝ(s) (the piece's ``response_transform``; ĝ = 1/(s² + 1) for the sine shock's
        pieces ±½ sin(t − τ_k) u(t − τ_k)), evaluated at the shifted times of every piece (one
        sample set and one set of QD tables serve all pieces, and one call evaluates them; see
        :meth:`_shock_sum`).

        ``grid`` (used at high precision only, on the first call): the (shifted) times the first
        evaluation asks for. Only the bands holding a positive time of it are drawn at once
        (:func:`fsilib.laplace.prepare` with ``grid``); any other band is drawn when first asked
        for. Without it the bands t_max/2^j, j ≤ ``laplace.DEFAULT_BANDS``, are drawn: at 30
        digits the acoustic samples of the small-t bands cost ∝ |s| (q-series), and the bands
        j = 13..16 that a 1000-point history on the default window never uses would hold 90 % of
        the cost (measured: 2.1e8 against 1.9e7 direct q-terms). In double precision the grid
        gives the bands t_max/2^j drawn at once down to its smallest time, or to ``floor`` if that is
        larger (a sampling pass evaluating the times below ``floor`` in floor's band).
        """
        from .laplace import DEFAULT_BANDS, prepare

        if quantity not in self._prepared:
            kw = self._settings()
            if quantity == "response_functions":
                F = self._H
            else:
                tr = (lambda s: self._tip_H(s)[:, None]) if quantity == "displacement" else self._relative
                unit = self.excitation.pieces[0]
                F = lambda s, tr=tr: unit.response_transform(tr(s), s)
            hint, t_min = None, None
            if self.method != "talbot" and grid is not None:
                g = np.asarray(grid, dtype=float).ravel()
                g = g[(g > 0) & (g <= self.t_max * (1 + 1e-12))]
                if self.digits is not None:
                    hint = g if g.size else None
                elif g.size:
                    # double: the bands t_max/2^j (FFT steps stay valid) down to the grid's smallest
                    # time only; a smaller t draws its band when asked for
                    t_min = max(float(g.min()), float(floor or 0), self.t_max / 2.0**DEFAULT_BANDS)
            # lazy estimate: the maxima sample and refine without an estimate and ask for it at two
            # times only, so the second series is drawn for their bands alone (one array per band:
            # the W of a sweep chunk share each through SharedKernels)
            self._prepared[quantity] = prepare(F, self.t_max, method=self.method, digits=self.digits,
                                               grid=hint, t_min=t_min, lazy_estimate=True, **kw)
        return self._prepared[quantity]

    def _shock_sum(self, quantity, t, estimate, derivative, order=None, floor=None):
        """Σ_k a_k u(t − τ_k) g(t − τ_k) over the pieces (a_k, τ_k), g the unit-piece response.

        One prepared inversion serves every piece (t − τ_k formed at digits + 10 with mpmath: exact
        delays 2π). Error estimates add (weighted by |a_k|).
        """
        from .laplace import Inversion

        pieces = self.excitation.pieces
        t = np.atleast_1d(np.asarray(t))
        tf = np.asarray(t, dtype=float).ravel()
        # the response starts from rest: up to this derivative the value at t − τ_k = 0 is 0, known
        # without the initial-value theorem (whose real s ~ 1e3·ω_max·4^j are costly for some fluids)
        at_rest = self._at_rest(quantity)
        masks, shifted = [], []
        for p in pieces:
            mask = tf > float(p.delay) if derivative < at_rest else tf >= float(p.delay)
            masks.append(mask)
            if self.digits is None:
                shifted.append(tf[mask] - float(p.delay))
            else:
                with mpmath.workdps(self.digits + 10):
                    src = t.ravel() if t.dtype == object else tf
                    shifted.append(np.array([max(mpmath.mpf(x) - mpmath.mpf(p.delay), mpmath.mpf(0))
                                             for x, m in zip(src, mask) if m], dtype=object))
        mp = self.digits is not None
        values = np.zeros(tf.size, dtype=object if mp else float)
        if mp:
            values[...] = mpmath.mpf(0)
        err = np.zeros(tf.size)
        prep = self.prepared(quantity, grid=np.concatenate([np.asarray(x, dtype=float) for x in shifted]), floor=floor)
        info = []
        for p, mask, tk in zip(pieces, masks, shifted):
            if not mask.any():
                continue
            # one call per piece: each piece's shifted grid stays uniform (FFT heads)
            res = prep(tk, estimate=estimate, derivative=derivative, order=order,
                       floor=None if floor is None else min(float(floor), float(self.t_max)))
            with mpmath.workdps((self.digits or 5) + 10):  # object-array sums round to the current precision
                values[mask] = values[mask] + p.amplitude * res.values[:, 0]
            err[mask] += abs(float(p.amplitude)) * res.error_estimate[:, 0]
            info.append({"delay": p.delay, "points": int(mask.sum()), "settings": res.settings})
        return Inversion(values, err, prep.method, {"method": prep.method, "digits": self.digits, "pieces": info})

    def _at_rest(self, quantity):
        """How many time derivatives (from the 0th) of the unit-piece response of ``quantity`` vanish
        at 0+: its transform is O(s^−(decay+2)) (displacement, Ĥ ~ s^−2) or O(s^−(decay+1)) (the
        relative acceleration) for a piece ĝ = O(s^−decay); 3 and 2 for the sine shock."""
        return self.excitation.pieces[0].decay + (1 if quantity == "displacement" else 0)

    def fft_step(self, h):
        """A time step ≤ h whose uniform grids are summed by FFT in every band (see PreparedInversion)."""
        from .laplace import fft_step

        # from the window alone (T_j = SCALE·t_max/2^j): preparing here would draw every band
        return fft_step(self.t_max, h)

    @staticmethod
    def _from_rest(res, t):
        """The system starts from rest: every quantity inverted here vanishes at t = 0 exactly.

        (A Fourier series returns the mid-value of its periodic extension at t = 0, not f(0+).)
        """
        at0 = np.asarray(t, dtype=float) == 0
        if np.any(at0):
            values, err = res.values.copy(), res.error_estimate.copy()
            values[at0] = 0 if values.dtype != object else mpmath.mpf(0)
            err[at0] = 0.0
            res = type(res)(values, err, res.method, res.settings)
        return res

    def response_functions(self, t):
        """H_n(t) (Eq. 42), an Inversion with values (len(t), N)."""
        t = np.atleast_1d(t)
        return self._from_rest(self.prepared("response_functions", grid=t)(t), t)

    def tip_displacement(self, t, derivative=0, estimate=True, order=None, floor=None):
        """x(1, t) (or its m-th time derivative, ``derivative=m`` ≤ 2): an Inversion with values (len(t),).

        ``estimate=False`` skips the error estimate (NaN), for sampling passes; so do ``order`` (a
        lower accelerator order) and ``floor`` (t − τ_k below it evaluated in floor's band:
        :meth:`fsilib.laplace.PreparedInversion.__call__`).
        """
        t = np.atleast_1d(t)
        res = self._shock_sum("displacement", t, estimate, derivative, order, floor)
        if derivative < self._at_rest("displacement"):
            res = self._from_rest(res, t)
        return res

    def tip_acceleration(self, t, derivative=0, estimate=True, order=None, floor=None):
        """ẍ_a(1, t) = ẍ(1, t) + ẍ_i(t) (or its m-th time derivative, m ≤ 2): an Inversion (len(t),);
        ``estimate``, ``order``, ``floor`` as for :meth:`tip_displacement`."""
        t = np.atleast_1d(t)
        res = self._shock_sum("relative_acceleration", t, estimate, derivative, order, floor)
        if derivative < self._at_rest("relative_acceleration"):
            res = self._from_rest(res, t)
        if self.digits is None:
            tt = np.asarray(t, dtype=float)
            values = res.values + (self.g_tip + 1) * self.excitation.derivative(tt, derivative)
        else:
            with mpmath.workdps(self.digits):  # object-array arithmetic rounds to the current precision
                t_arr = np.array([mpmath.mpf(x) for x in np.asarray(t).ravel()], dtype=object)
                values = res.values + (self.g_tip + 1) * self.excitation.derivative(t_arr, derivative)
        return type(res)(values, res.error_estimate, res.method, res.settings)

