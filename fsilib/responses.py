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
from .precision import for_precision, solve_inputs
from .validation import MAX_DIRECT_FLUID_MODES, check_modes, check_digits, check_fluid, check_int, check_real, check_times
from .warnings import ValidityWarning  # noqa: F401 (re-exported for callers)

#: largest number of time samples of the first maximum pass (24 per period of the highest mode over
#: the window): W·λ_N²·t_max beyond ~1e6 periods is refused rather than exhausting the memory
MAX_SAMPLES = 2 * 10**7
#: largest ω_N·t_max a Laplace inversion is asked to cover: the Fourier series needs ~ω_N T/π terms
#: per band (T = 2 t_max), each a linear solve of the N×N system (Fig. 7 with N = 9 at W = 10: 5e4)
MAX_INVERSION_PERIODS = 2e5
#: QD order of the sampling pass of the maxima (it only ranks candidates; each is then refined at the
#: full order): measured on (sin t − sin ωt/ω)/(ω² − 1), ω = 1, 30, 90 over [0, 25]: M = 6 leaves
#: 2e-11 of the peak, M = 4 6e-9, M = 24 (the full order) 4e-13
SAMPLING_ORDER = 6
#: the sampling pass of the inverted maxima evaluates t − τ_k < SAMPLING_FLOOR_PERIODS·π/ω_max in the
#: band holding that time, whose head still sums ≥ ~10 terms (T = 2 t_top ≥ 10π/ω_max), instead of
#: drawing the bands of smaller t (their |s| grow like 1/t; acoustic W = 0.3, N = 6: bands 8-13, 378
#: samples, 26 % of the kernel time, for 0.4 % of the window). The candidates are refined, and the
#: maxima evaluated, on the ordinary bands; the floor changes the ranking values only (measured off
#: by 2e-12 and 5e-9 there, against maxima of 2.3 and 2.6: see fsilib.laplace.PreparedInversion);
#: None: no floor
SAMPLING_FLOOR_PERIODS = 5

__all__ = ["ShockResult", "SharedKernels", "InvertedSolution", "default_window", "solve_shock",
           "response_functions"]


def default_window(W, digits=None):
    """t_max = 2π + 3·(2π/ω₁), ω₁ = W λ₁²: the shock plus three periods of the first in vacuo mode.

    W accepts a decimal string; with digits it is taken exactly."""
    W = for_precision("W", W, digits)
    if digits is None:
        t_max = 2 * math.pi + 3 * 2 * math.pi / (W * beam.eigenvalue(1) ** 2)
        if not math.isfinite(t_max):
            raise ValueError(f"W = {W!r} is out of range: the default window 2 pi + 6 pi/(W lambda_1^2) overflows; "
                             "W must be > 0 and large enough for a finite window (or give t_max)")
        return t_max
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


def _modal_tip_maxima(sol, excitation, t_max, digits, per_period=24):
    """(max |x(1,t)|, t), (max |ẍ_a(1,t)|, t) for a ModalSolution.

    At high precision the sampling pass runs in double precision (a double copy of the solution)
    and each candidate is refined as the root of the analytic time derivative.
    """
    Omega = sol.coupled_frequencies
    n = _samples(max(float(Omega[-1]), 1.0), t_max, per_period)

    def quantities(s, exc):
        disp = lambda t: s.tip(s.modal_response(exc, t, 0))
        vel = lambda t: s.tip(s.modal_response(exc, t, 1))
        acc = lambda t: s.tip(s.modal_response(exc, t, 2)) + exc.acceleration(t)
        jerk = lambda t: s.tip(s.modal_response(exc, t, 3)) + exc.derivative(t, 1)
        return disp, vel, acc, jerk

    disp, vel, acc, jerk = quantities(sol, excitation)
    if digits is None:
        # refined by Newton on the analytic derivatives, all candidates at once (Brent's scalar
        # search took ~90 % of a modal solve: 88 ms, measured)
        rel_acc = lambda t: sol.tip(sol.modal_response(excitation, t, 2))
        snap = lambda t: sol.tip(sol.modal_response(excitation, t, 4)) + excitation.derivative(t, 2)
        return (max_abs(disp, t_max, n, derivative=vel, second_derivative=rel_acc),
                max_abs(acc, t_max, n, derivative=jerk, second_derivative=snap))
    dsol = sol.double()
    ddisp, _, dacc, _ = quantities(dsol, SineShock())
    return (max_abs(disp, t_max, n, digits=digits, coarse=ddisp, derivative=vel),
            max_abs(acc, t_max, n, digits=digits, coarse=dacc, derivative=jerk))


#: the ranges of the solves' real inputs (fsilib.validation.check_real keywords)
_RANGES = {"W": dict(lo=0, lo_open=True, what="dimensionless frequency"), "M": dict(lo=0, what="density ratio"),
           "t_max": dict(lo=0, lo_open=True, what="end of the time window")}


def _inputs(digits, fluid, stacklevel=3, **values):
    """The solve's inputs range-checked as given (a bad string named with the range), then converted
    for ``digits`` by :func:`fsilib.precision.solve_inputs` (which warns for inexact floats)."""
    for k, v in values.items():
        if v is not None:
            check_real(k, v, **_RANGES[k])
    return solve_inputs(digits, fluid, stacklevel, **values)


def solve_shock(fluid, W, M, N=6, t_max=None, digits=None, Q=None, method=None, kernels=None, samples_per_period=24,
                max_frequency=None):
    """The sine-wave shock of Eqs. (63)–(64): tip maxima over 0 ≤ t ≤ t_max.

    W, M, t_max and max_frequency (and the fluid's parameters) accept decimal strings; with digits
    they are taken exactly, and a float that is not the decimal it prints as (0.45, not 0.125)
    issues a :class:`fsilib.warnings.PrecisionWarning` (:mod:`fsilib.precision`).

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
        kernels of :func:`fsilib.modal.instantaneous_kernels`; for an inversion method: a
        :class:`SharedKernels`, whose window and frequency coverage the inversion then uses — the
        maxima are still taken over 0 ≤ t ≤ t_max)
    samples_per_period : points per period of the highest mode of the sampling pass of the maxima
        (each sampled maximum is then refined; the convergence check of the REPORT doubles it)
    max_frequency : frequency coverage of the Laplace inversion (> 0; default max(ω_N, 1)), raised to
        at least the default; inversion methods only. The acoustic model has undamped poles at all
        frequencies: its inversion error falls like coverage^-3 (tip acceleration) to ^-5 (tip
        displacement), and :func:`fsilib.convergence.converged_shock` doubles it until the error
        estimate meets the tolerance

    Returns
    -------
    ShockResult

    Examples
    --------
    A stiff beam (ω_1 = W λ_1² ≫ 1) follows the base quasi-statically: its tip accelerates like the
    base (ratio → 1) and bends like a clamped-free beam under the uniform inertial load of the peak
    base acceleration ½, whose tip deflection is ½/(8 W²) (q L⁴/(8 E I) in the units of Table 1a):

    >>> from fsilib.fluids import InVacuo, Potential
    >>> res = solve_shock(InVacuo(), 100, 0, N=4)
    >>> round(float(res.max_tip_acceleration_ratio), 2), round(float(res.max_tip_displacement * 16 * 100**2), 2)
    (1.0, 1.0)

    With M = 0 the fluid has no mass and potential flow gives the in vacuo response:

    >>> a, b = solve_shock(InVacuo(), 0.3, 0.125, N=4), solve_shock(Potential(2, 0.2), 0.3, 0, N=4)
    >>> bool(abs(b.max_tip_displacement / a.max_tip_displacement - 1) < 1e-12)
    True
    """
    if digits is not None:
        digits = check_digits(digits)
    v = _inputs(digits, fluid, W=W, M=M, t_max=t_max)
    W, M, t_max = v["W"], v["M"], v["t_max"]
    N = check_modes(N)
    samples_per_period = check_int("samples_per_period", samples_per_period, lo=4, hi=10**4,
                                   what="points per period of the highest mode in the sampling pass")
    # the converted values checked again: a string such as "1e-400" is a valid decimal but 0.0 as a double
    W = check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency")
    M = check_real("M", M, lo=0, what="density ratio")
    if t_max is None:
        t_max = default_window(W, digits)
    t_max = check_real("t_max", t_max, lo=0, lo_open=True, what="end of the time window")
    check_fluid(fluid, N, digits)
    if Q is not None:
        Q = check_int("Q", Q, lo=1, hi=MAX_DIRECT_FLUID_MODES["double" if digits is None else "mpmath"],
                      what="number of vertical fluid modes q = 0..Q-1")
    n_est = 24 * max(float(W) * float(beam.eigenvalue(N)) ** 2, 1.0) * float(t_max) / (2 * math.pi)  # as _samples, in float
    if n_est > MAX_SAMPLES:
        raise ValueError(f"W = {W!r}, N = {N}, t_max = {float(t_max):.6g}: resolving the highest mode "
                         f"(omega_N = W lambda_N^2 = {float(W) * float(beam.eigenvalue(N)) ** 2:.4g}) over the window "
                         f"needs {n_est:.3g} samples (limit {MAX_SAMPLES:.0e}): W * lambda_N^2 * t_max must be "
                         f"<= {MAX_SAMPLES * 2 * math.pi / 24:.3g}")
    fluid.warn_validity(t_max)
    excitation = SineShock(digits)
    if method is None:
        method = "modal" if fluid.instantaneous else "dehoog"
    if max_frequency is not None:  # a numerical setting, used as a double at every precision
        max_frequency = check_real("max_frequency", for_precision("max_frequency", max_frequency, None),
                                   lo=0, lo_open=True, hi=1e9,
                                   what="frequency coverage of the Laplace inversion")
        if method == "modal":
            raise ValueError(f"max_frequency = {max_frequency!r} applies to a Laplace inversion: method = 'modal' "
                             "(exact, no inversion) has no frequency coverage; leave max_frequency = None")
    if method == "modal":
        if kernels is None:
            kernels = instantaneous_kernels(fluid, N, Q=Q, digits=digits)
        sol = ModalSolution(fluid, N, W, M, Q=Q, digits=digits, kernels=kernels)
        (xd, td), (xa, ta) = _modal_tip_maxima(sol, excitation, t_max, digits, samples_per_period)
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
        return ShockResult(xd, td, _ratio(xa, excitation.peak, digits), ta, t_max, N, sol.fluid_modes, "modal", err, digits,
                           settings={"coupled_frequencies": [float(w) for w in sol.coupled_frequencies],
                                     "added_mass_error_bound": float(kernels.tail_estimate)})
    sol = InvertedSolution(fluid, N, W, M, t_max, Q=Q, digits=digits, method=method,
                           kernels=kernels if isinstance(kernels, SharedKernels) else None,
                           max_frequency=max_frequency)
    (xd, td), (xa, ta) = _inverted_tip_maxima(sol, t_max, digits, samples_per_period)
    err = {"max_tip_displacement": float(np.max(sol.tip_displacement([td]).error_estimate)),
           "max_tip_acceleration_ratio": float(np.max(sol.tip_acceleration([ta]).error_estimate)) / float(excitation.peak)}
    return ShockResult(xd, td, _ratio(xa, excitation.peak, digits), ta, t_max, N, sol.fluid_modes, method, err, digits,
                       settings={"max_frequency": float(sol.omega_max), "samples": sol.samples_drawn,
                                 "inversion_window": sol.t_max})


def _inverted_tip_maxima(sol, t_max, digits, per_period=24):
    """(max |x(1,t)|, t), (max |ẍ_a(1,t)|, t) over [0, t_max] for an InvertedSolution.

    Sampling pass on a uniform grid whose step divides every band's 2T (heads summed by FFT), no
    error estimate; each candidate refined by Newton on the derivative, ẋ and ẍ (resp. the jerk
    and its derivative) inverted from the *same* samples as s·F and s²·F (no new transform
    evaluations, see :func:`fsilib.maxima.max_abs`). At high precision the sampling pass runs on a
    double-precision copy and the candidates are refined as roots of the derivative at ``digits``.
    """
    n = _samples(max(float(sol.omega_max), 1.0), t_max, per_period, minimum=1000)
    if digits is None:
        coarse_sol = sol
    else:
        coarse_sol = InvertedSolution(sol.fluid, sol.N, float(sol.system.W), float(sol.system.M), float(sol.t_max),
                                      Q=sol.system.Q,
                                      method="dehoog" if sol.method == "talbot" else sol.method,
                                      max_frequency=sol.omega_max)
    floor = None if SAMPLING_FLOOR_PERIODS is None else SAMPLING_FLOOR_PERIODS * math.pi / max(float(sol.omega_max), 1.0)
    dt = coarse_sol.fft_step(float(t_max) / (n - 1))
    grid = dt * np.arange(int(math.floor(float(t_max) / dt * (1 + 1e-12))) + 1)
    grid = grid[grid <= float(t_max)]
    out = []
    for q in (sol.tip_displacement, sol.tip_acceleration):
        cq = coarse_sol.tip_displacement if q == sol.tip_displacement else coarse_sol.tip_acceleration
        coarse = lambda t, cq=cq: cq(t, estimate=False, order=SAMPLING_ORDER, floor=floor).values
        if digits is None:
            coarse = lambda t, q=q: q(t, estimate=False, order=SAMPLING_ORDER, floor=floor).values
            out.append(max_abs(lambda t, q=q: q(t, estimate=False).values, t_max, n, grid=grid, coarse=coarse,
                               derivative=lambda t, q=q: q(t, 1, estimate=False).values,
                               second_derivative=lambda t, q=q: q(t, 2, estimate=False).values))
        else:
            out.append(max_abs(lambda t, q=q: q(t, estimate=False).values, t_max, n, digits=digits, grid=grid,
                               coarse=coarse, derivative=lambda t, q=q: q(t, 1, estimate=False).values))
    return out


def _ratio(x, peak, digits):
    """x / peak at the result's precision (an mpf quotient is rounded to the *current* precision:
    outside workdps a 30-digit maximum came back rounded to 53 bits)."""
    if digits is None:
        return x / peak
    with mpmath.workdps(digits):
        return x / peak


def response_functions(fluid, W, M, t, N=6, digits=None, Q=None, method=None):
    """H_n(t) of Eq. (42) at the times t ≥ 0 (finite, at least one): array (len(t), N).

    W, M, the fluid's parameters and the times t accept decimal strings; with digits they are taken
    exactly (a float W or M that is not an exact decimal issues a PrecisionWarning; a float time is
    its binary value, a point as good as any).
    """
    N = check_modes(N)
    if digits is not None:
        digits = check_digits(digits)
    v = _inputs(digits, fluid, W=W, M=M)
    W, M = v["W"], v["M"]
    t = _times(t, digits)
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


def _times(t, digits):
    """Times holding decimal strings: at ``digits`` an object array of their exact mpf (with the
    floats' binary values), checked finite and >= 0; else ``t`` unchanged (check_times reads strings)."""
    arr = np.asarray(t, dtype=object) if not isinstance(t, np.ndarray) else t
    if digits is None or not any(isinstance(x, str) for x in np.ravel(arr)):
        return t
    out = np.array([for_precision("t", x, digits) if isinstance(x, str) else
                    mpmath.mpf(float(x)) if isinstance(x, (float, np.floating)) else x
                    for x in np.atleast_1d(arr).ravel()], dtype=object)
    for x in out:
        check_real("t", x, lo=0, what="times")
    return out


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
        self.evaluations = 0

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
    without the PrecisionWarning of :func:`solve_shock`); the window and the frequency coverage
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
        # infinitely many on the imaginary axis (acoustic: Talbot refuses them)
        return {"max_frequency": self.omega_max, "singularities": self.fluid.singularities}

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


def _tail_shifted(kernels, digits):
    """The instantaneous kernels with every entry of Ĉ moved by the added-mass series' tail bound
    (the second setting of the modal error estimate, as in :func:`solve_shock`)."""
    if digits is None:
        moved = kernels.C + kernels.tail_estimate
    else:
        with mpmath.workdps(digits):  # object-array arithmetic rounds to the current precision
            moved = kernels.C + mpmath.mpf(kernels.tail_estimate)
    return type(kernels)(C_i=kernels.C_i, C=moved, Q=kernels.Q)


def _modal_estimate(values, shifted_values, digits):
    """Rounding (100 eps |value|) plus the change under the tail-shifted added mass, as floats."""
    eps = 1e-15 if digits is None else 10.0 ** (-digits)
    err = 100 * eps * np.abs(np.asarray(values, dtype=float))
    if shifted_values is not None:
        with mpmath.workdps(digits or 15):
            diff = np.asarray(shifted_values) - np.asarray(values)
        err = err + np.abs(np.asarray(diff, dtype=float))
    return err


def response_functions_estimated(fluid, W, M, t, N=6, digits=None, Q=None, method=None):
    """H_n(t) of Eq. (42) with an error estimate of every value: (values, error_estimate), each (len(t), N).

    Fluids without memory (method "modal"): the solution is exact but for rounding and the
    added-mass series, so the estimate is 100 eps |H| plus the change of H when every added-mass
    entry moves by the series' tail bound (as :func:`solve_shock` estimates its maxima). Fluids
    with memory: the Laplace inversion's own estimate (:meth:`InvertedSolution.response_functions`).
    Arguments and validation as :func:`response_functions`.
    """
    N = check_modes(N)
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
        kernels = instantaneous_kernels(fluid, N, Q=Q, digits=digits)
        H = ModalSolution(fluid, N, W, M, Q=Q, digits=digits, kernels=kernels).response_function(t)
        H2 = None
        if kernels.tail_estimate:
            H2 = ModalSolution(fluid, N, W, M, Q=Q, digits=digits,
                               kernels=_tail_shifted(kernels, digits)).response_function(t)
        return H, _modal_estimate(H, H2, digits)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    sol = InvertedSolution(fluid, N, W, M, float(t.max()) if t.max() > 0 else 1.0, Q=Q, digits=digits, method=method)
    res = sol.response_functions(t)
    return res.values, res.error_estimate


def tip_history(fluid, N, W, M, t, t_max=None, Q=None, method=None, max_frequency=None):
    """The sine-shock tip history in double precision on the times t (0 ≤ t ≤ t_max), with error estimates.

    Returns a dict of arrays (len(t),): ``tip_displacement`` x(1, t), ``tip_absolute_acceleration``
    ẍ_a(1, t), and their ``*_error_estimate``. Fluids without memory: the exact modal solution,
    estimated as in :func:`response_functions_estimated`; fluids with memory: the Laplace inversion
    of :class:`InvertedSolution` on the window t_max (default :func:`default_window`) with the
    frequency coverage ``max_frequency`` (that of a :class:`ShockResult`'s settings, so that the
    history and the maxima share the inversion's settings), and its own estimates.
    """
    N = check_modes(N)
    W = float(check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency"))
    M = float(check_real("M", M, lo=0, what="density ratio"))
    t = check_times("t", t)
    t_max = default_window(W) if t_max is None else float(check_real("t_max", t_max, lo=0, lo_open=True,
                                                                       what="end of the time window"))
    check_fluid(fluid, N, None)
    if method is None:
        method = "modal" if fluid.instantaneous else "dehoog"
    exc = SineShock()
    if method == "modal":
        kernels = instantaneous_kernels(fluid, N, Q=Q)

        def tip(k):
            sol = ModalSolution(fluid, N, W, M, Q=Q, kernels=k)
            return (sol.tip(sol.modal_response(exc, t, 0)),
                    sol.tip(sol.modal_response(exc, t, 2)) + exc.acceleration(t))

        x, a = tip(kernels)
        x2, a2 = tip(_tail_shifted(kernels, None)) if kernels.tail_estimate else (None, None)
        return {"tip_displacement": x, "tip_displacement_error_estimate": _modal_estimate(x, x2, None),
                "tip_absolute_acceleration": a, "tip_absolute_acceleration_error_estimate": _modal_estimate(a, a2, None)}
    sol = InvertedSolution(fluid, N, W, M, t_max, Q=Q, method=method, max_frequency=max_frequency)
    x, a = sol.tip_displacement(t), sol.tip_acceleration(t)
    return {"tip_displacement": np.asarray(x.values, dtype=float),
            "tip_displacement_error_estimate": np.asarray(x.error_estimate, dtype=float),
            "tip_absolute_acceleration": np.asarray(a.values, dtype=float),
            "tip_absolute_acceleration_error_estimate": np.asarray(a.error_estimate, dtype=float)}


__all__ += ["response_functions_estimated", "tip_history"]
