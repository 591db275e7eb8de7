"""Time histories of the beam: modal coefficients, tip displacement and acceleration (§4.1, §5.1).

* x_n(t) and x(z, t) = Σ_n x_n(t) φ_n(z) (Eqs. 40–42),
* the absolute acceleration ẍ_a(z, t) = ẍ(z, t) + ẍ_i(t) (§5.1),
* the response functions H_n(t) (Eq. 42),
* the sine-shock design quantities max_t |x(1, t)| and max_t |ẍ_a(1, t)| / (1/2) (§5.2–5.3).

Fluids without memory (InVacuo, Potential) are solved exactly by :mod:`fsilib.modal`; fluids with
memory (Viscous, Acoustic) by Laplace inversion of the coupled system of :mod:`fsilib.coupling`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import mpmath
import numpy as np

from . import beam
from .excitations import SineShock
from .maxima import max_abs
from .modal import ModalSolution, instantaneous_kernels
from .validation import check_digits, check_fluid, check_int, check_real, check_times
from .warnings import ValidityWarning

#: largest number of time samples of the first maximum pass (24 per period of the highest mode over
#: the window): W·λ_N²·t_max beyond ~1e6 periods is refused rather than exhausting the memory
MAX_SAMPLES = 2 * 10**7

__all__ = ["ShockResult", "default_window", "solve_shock", "response_functions"]


def default_window(W, digits=None):
    """t_max = 2π + 3·(2π/ω₁), ω₁ = W λ₁²: the shock plus three periods of the first in vacuo mode."""
    if digits is None:
        return 2 * math.pi + 3 * 2 * math.pi / (W * beam.eigenvalue(1) ** 2)
    with mpmath.workdps(digits):
        return 2 * mpmath.pi + 3 * 2 * mpmath.pi / (mpmath.mpf(W) * beam.eigenvalue(1, digits=digits) ** 2)


@dataclass(frozen=True)
class ShockResult:
    """Sine-shock design quantities at the free end z = 1, and how they were obtained."""

    max_tip_displacement: object
    time_of_max_displacement: object
    max_tip_acceleration_ratio: object
    time_of_max_acceleration: object
    t_max: object
    modes: int
    fluid_modes: int
    method: str
    error_estimate: dict
    digits: int | None
    settings: dict = field(default_factory=dict)


def _samples(omega_max, t_max, per_period=24, minimum=2000):
    """Grid points resolving the highest frequency with `per_period` points per period."""
    return int(max(minimum, per_period * float(omega_max) * float(t_max) / (2 * math.pi) + 1))


def _modal_tip_maxima(sol, excitation, t_max, digits):
    """(max |x(1,t)|, t), (max |ẍ_a(1,t)|, t) for a ModalSolution.

    At high precision the sampling pass runs in double precision (a double copy of the solution)
    and each candidate is refined as the root of the analytic time derivative.
    """
    Omega = sol.coupled_frequencies
    n = _samples(max(float(Omega[-1]), 1.0), t_max)

    def quantities(s, exc):
        disp = lambda t: s.tip(s.modal_response(exc, t, 0))
        vel = lambda t: s.tip(s.modal_response(exc, t, 1))
        acc = lambda t: s.tip(s.modal_response(exc, t, 2)) + exc.acceleration(t)
        jerk = lambda t: s.tip(s.modal_response(exc, t, 3)) + _jerk(exc, t)
        return disp, vel, acc, jerk

    disp, vel, acc, jerk = quantities(sol, excitation)
    if digits is None:
        return max_abs(disp, t_max, n), max_abs(acc, t_max, n)
    dsol = sol.double()
    ddisp, _, dacc, _ = quantities(dsol, SineShock())
    return (max_abs(disp, t_max, n, digits=digits, coarse=ddisp, derivative=vel),
            max_abs(acc, t_max, n, digits=digits, coarse=dacc, derivative=jerk))


def _jerk(excitation, t):
    """d/dt ẍ_i(t) for sine pieces (amplitude·cos(t − τ) after each delay)."""
    t = np.asarray(t)
    out = np.zeros(t.shape, dtype=t.dtype)
    for p in excitation.pieces:
        on = (t - p.delay) >= 0
        if p.kind == "sine" and np.any(on):
            tau = t[on] - p.delay
            c = np.array([mpmath.cos(x) for x in tau], dtype=object) if t.dtype == object else np.cos(tau)
            out[on] = out[on] + p.amplitude * c
    return out


def solve_shock(fluid, W, M, N=6, t_max=None, digits=None, Q=None, method=None, kernels=None):
    """The sine-wave shock of Eqs. (63)–(64): tip maxima over 0 ≤ t ≤ t_max.

    Parameters
    ----------
    fluid : FluidModel (InVacuo, Potential, Viscous, Acoustic)
    W, M : dimensionless frequency and density ratio (Eq. 3)
    N : number of beam modes
    t_max : end of the window (default :func:`default_window`)
    digits : None for double precision, or mpmath digits (reference grade)
    Q : vertical fluid modes (None: automatic)
    method : "modal" (exact, fluids without memory; the default for them) or a Laplace inversion
        method of :mod:`fsilib.laplace`
    kernels : precomputed fluid kernels to reuse across a sweep (for "modal": the s-independent
        kernels of :func:`fsilib.modal.instantaneous_kernels`)

    Returns
    -------
    ShockResult
    """
    N = check_int("N", N, lo=1, what="number of beam modes")
    W = check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency")
    M = check_real("M", M, lo=0, what="density ratio")
    if digits is not None:
        digits = check_digits(digits)
    if t_max is None:
        t_max = default_window(W, digits)
    t_max = check_real("t_max", t_max, lo=0, lo_open=True, what="end of the time window")
    check_fluid(fluid, N, digits)
    if Q is not None:
        Q = check_int("Q", Q, lo=1, what="number of vertical fluid modes q = 0..Q-1")
    n_est = 24 * max(float(W) * float(beam.eigenvalue(N)) ** 2, 1.0) * float(t_max) / (2 * math.pi)  # as _samples, in float
    if n_est > MAX_SAMPLES:
        raise ValueError(f"W = {W!r}, N = {N}, t_max = {float(t_max):.6g}: resolving the highest mode "
                         f"(omega_N = W lambda_N^2 = {float(W) * float(beam.eigenvalue(N)) ** 2:.4g}) over the window "
                         f"needs {n_est:.3g} samples (limit {MAX_SAMPLES:.0e}): W * lambda_N^2 * t_max must be "
                         f"<= {MAX_SAMPLES * 2 * math.pi / 24:.3g}")
    _warn_layer_growth(fluid, t_max)
    excitation = SineShock(digits)
    if method is None:
        method = "modal" if fluid.instantaneous else "dehoog"
    if method == "modal":
        if kernels is None:
            kernels = instantaneous_kernels(fluid, N, Q=Q, digits=digits)
        sol = ModalSolution(fluid, N, W, M, Q=Q, digits=digits, kernels=kernels)
        (xd, td), (xa, ta) = _modal_tip_maxima(sol, excitation, t_max, digits)
        # Error estimate: the solution is exact but for the added-mass matrix, whose q-series error
        # the fluid model bounds (tail_estimate). Second setting: every entry of Ĉ moved by that
        # bound; plus rounding of the modal sums and of the max refinement.
        eps = 1e-15 if digits is None else mpmath.mpf(10) ** (-digits)
        err = {"max_tip_displacement": 100 * eps * abs(xd), "max_tip_acceleration_ratio": 100 * eps * abs(xa) / excitation.peak}
        if kernels.tail_estimate:
            if digits is None:
                moved = kernels.C + kernels.tail_estimate
            else:
                with mpmath.workdps(digits):  # object-array arithmetic rounds to the current precision
                    moved = kernels.C + mpmath.mpf(kernels.tail_estimate)
            shifted = type(kernels)(C_i=kernels.C_i, C=moved, Q=kernels.Q)
            sol2 = ModalSolution(fluid, N, W, M, Q=Q, digits=digits, kernels=shifted)
            (xd2, _), (xa2, _) = _modal_tip_maxima(sol2, excitation, t_max, digits)
            err["max_tip_displacement"] += abs(xd2 - xd)
            err["max_tip_acceleration_ratio"] += abs(xa2 - xa) / excitation.peak
        return ShockResult(xd, td, xa / excitation.peak, ta, t_max, N, sol.fluid_modes, "modal", err, digits,
                           settings={"coupled_frequencies": [float(w) for w in sol.coupled_frequencies],
                                     "added_mass_error_bound": float(kernels.tail_estimate)})
    sol = InvertedSolution(fluid, N, W, M, t_max, Q=Q, digits=digits, method=method)
    n = _samples(max(float(sol.omega_max), 1.0), t_max, minimum=1000)
    if digits is not None:
        n = min(n, 2000)
    xd, td = max_abs(lambda t: sol.tip_displacement(t).values, t_max, n, digits=digits)
    xa, ta = max_abs(lambda t: sol.tip_acceleration(t).values, t_max, n, digits=digits)
    err = {"max_tip_displacement": float(np.max(sol.tip_displacement([td]).error_estimate)),
           "max_tip_acceleration_ratio": float(np.max(sol.tip_acceleration([ta]).error_estimate)) / float(excitation.peak)}
    return ShockResult(xd, td, xa / excitation.peak, ta, t_max, N, sol.fluid_modes, method, err, digits,
                       settings={"max_frequency": float(sol.omega_max), "samples": sol.samples_drawn})


def _warn_layer_growth(fluid, t_max):
    """ValidityWarning when the viscous layer has grown across the gap by the end of the window.

    The unsteady layer of Eq. (51) has thickness 2√(t/β) (erfc argument (r − 1)/2·√(β/t)); the
    model (§3.2.3) needs it thin compared with α − 1 at every t of the window, i.e.
    β^{1/2}(α − 1) ≫ 2√t_max, not only β^{1/2}(α − 1) ≫ 1 (the time scale 1/ω_i).
    """
    if getattr(fluid, "name", "") != "viscous":
        return
    ratio = math.sqrt(float(fluid.beta)) * (float(fluid.alpha) - 1) / (2 * math.sqrt(float(t_max)))
    if ratio < 1:
        import warnings

        warnings.warn(f"viscous boundary-layer model outside its domain by the end of the window: the layer "
                      f"thickness 2(t_max/beta)^(1/2) = {2 * math.sqrt(float(t_max) / float(fluid.beta)):.3g} "
                      f"exceeds the gap alpha - 1 = {float(fluid.alpha) - 1:.3g} (t_max = {float(t_max):.4g}, "
                      f"beta = {fluid.beta!r}); the model assumes beta^(1/2)(alpha-1) >> 2 t_max^(1/2)",
                      ValidityWarning, stacklevel=3)


def response_functions(fluid, W, M, t, N=6, digits=None, Q=None, method=None):
    """H_n(t) of Eq. (42) at the times t ≥ 0 (finite, at least one): array (len(t), N)."""
    N = check_int("N", N, lo=1, what="number of beam modes")
    W = check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency")
    M = check_real("M", M, lo=0, what="density ratio")
    if digits is not None:
        digits = check_digits(digits)
    if not (isinstance(t, np.ndarray) and t.dtype == object):
        t = check_times("t", t)
    check_fluid(fluid, N, digits)
    if method is None:
        method = "modal" if fluid.instantaneous else "dehoog"
    if method == "modal":
        return ModalSolution(fluid, N, W, M, Q=Q, digits=digits).response_function(t)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    sol = InvertedSolution(fluid, N, W, M, float(t.max()) if t.max() > 0 else 1.0, Q=Q, digits=digits, method=method)
    return sol.response_functions(t).values


def _kernels_at_infinity(fluid, N, Q, digits):
    """(Ĉ(∞), Ĉ_i(∞)): the instantaneous part of the fluid kernels (Eqs. 47, 54–56, 62)."""
    if hasattr(fluid, "kernels_at_infinity"):
        return fluid.kernels_at_infinity(N, Q=Q, digits=digits)
    zero = 0.0 if digits is None else mpmath.mpf(0)
    if fluid.name == "viscous":  # Ĉ → A, Ĉ_i = φ⁰: the potential part (its cached added mass)
        A = fluid.potential.added_mass(N, Q=Q, digits=digits)
        return np.asarray(A), beam.phi0(N, digits=digits)
    if fluid.name == "acoustic":  # Ĉ ~ 1/(Ω s) → 0, ĉ_i ~ −1/(Ω s) → 0
        return np.full((N, N), zero, dtype=object if digits else float), np.full(N, zero, dtype=object if digits else float)
    kern = fluid.kernels(np.array([1.0 + 0j]), N, Q=Q, digits=digits)
    return kern.C[0], kern.C_i[0]


class InvertedSolution:
    """Responses of the coupled system obtained by numerical Laplace inversion (Eq. 40).

    One object per (fluid, N, W, M, window): the transforms are memoised per s-array, so that the
    max refinement and every quantity reuse the same samples of the fluid kernels.

    * tip displacement x(1, t) = L⁻¹[φ(1)ᵀ Ĥ(s) ẍ̂_i(s)];
    * absolute tip acceleration ẍ_a(1, t) = L⁻¹[φ(1)ᵀ (s² Ĥ(s) − G∞) ẍ̂_i(s)] + (φ(1)ᵀ G∞ + 1) ẍ_i(t),
      G∞ = lim s² Ĥ(s), subtracted analytically so that the transform inverted decays (DESIGN.md);
    * the sine shock as two delayed pieces (never e^{−2πs} inside a series).
    """

    def __init__(self, fluid, N, W, M, t_max, Q=None, digits=None, method="dehoog"):
        from .coupling import ModalSystem

        self.system = ModalSystem(fluid, N, W, M, Q=Q, digits=digits)
        self.fluid, self.N, self.digits, self.method = fluid, N, digits, method
        self.t_max = float(t_max)
        self.excitation = SineShock(digits)
        self.omega_max = max(float(self.system.omega[-1]), 1.0)
        self.tip_shape = np.array([beam.mode_shape(n, 1.0, digits=digits) for n in range(1, N + 1)],
                                  dtype=object if digits is not None else float)
        C_inf, C_i_inf = _kernels_at_infinity(fluid, N, Q, digits)
        G_inf = self.system.instantaneous_gain((C_inf, C_i_inf))
        self.G_inf = np.real(G_inf) if digits is None else np.array([mpmath.re(g) for g in G_inf], dtype=object)
        self._memo = {}
        self._systems = {}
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
            kern = system.kernels(s)
            self.fluid_modes = kern.Q
            self._memo[key] = np.ascontiguousarray(system.response_functions(s, kern))
            self.samples_drawn += s.size
        return self._memo[key]

    def _tip_H(self, s):
        """φ(1)ᵀ Ĥ(s), memoised (the max refinement asks for the same samples many times)."""
        key = ("tip", self._key(s))
        if key not in self._memo:
            self._memo[key] = self._H(s).dot(self.tip_shape)
        return self._memo[key]

    def _settings(self):
        # acoustic kernels have infinitely many poles on the imaginary axis (Talbot refuses them);
        # the other models' poles lie within |Im s| <= max(ω_N, 1) (the fluid lowers frequencies)
        infinite = getattr(self.fluid, "name", "") == "acoustic"
        kw = {"max_frequency": self.omega_max,
              "singularities": "imaginary-axis-infinite" if infinite else "imaginary-axis"}
        if self.method != "talbot":
            kw["t_max"] = self.t_max
        return kw

    def _pieces(self, transform):
        return [(p.delay, (lambda s, p=p: transform(s) * p.transform(s)[:, None])) for p in self.excitation.pieces]

    def _invert(self, pieces, t):
        from .laplace import invert_delayed

        return invert_delayed(pieces, t, method=self.method, digits=self.digits, **self._settings())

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
        from .laplace import invert

        t = np.atleast_1d(t)
        return self._from_rest(invert(self._H, t, method=self.method, digits=self.digits, **self._settings()), t)

    def tip_displacement(self, t):
        """x(1, t): an Inversion with values (len(t),)."""
        t = np.atleast_1d(t)
        res = self._from_rest(self._invert(self._pieces(lambda s: self._tip_H(s)[:, None]), t), t)
        return type(res)(res.values[:, 0], res.error_estimate[:, 0], res.method, res.settings)

    def tip_acceleration(self, t):
        """ẍ_a(1, t) = ẍ(1, t) + ẍ_i(t): an Inversion with values (len(t),)."""
        with mpmath.workdps(self.digits or 15):
            g_tip = self.G_inf.dot(self.tip_shape)

        def relative(s):  # φ(1)ᵀ (s² Ĥ(s) − G∞)
            return (s * s * self._tip_H(s) - g_tip)[:, None]

        t = np.atleast_1d(t)
        res = self._from_rest(self._invert(self._pieces(relative), t), t)
        if self.digits is None:
            values = res.values[:, 0] + (g_tip + 1) * self.excitation.acceleration(np.asarray(t, dtype=float))
        else:
            with mpmath.workdps(self.digits):  # object-array arithmetic rounds to the current precision
                t_arr = np.array([mpmath.mpf(x) for x in np.asarray(t).ravel()], dtype=object)
                values = res.values[:, 0] + (g_tip + 1) * self.excitation.acceleration(t_arr)
        return type(res)(values, res.error_estimate[:, 0], res.method, res.settings)
