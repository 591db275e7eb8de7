"""Time histories of the beam: modal coefficients, tip displacement and acceleration (§4.1, §5.1).

* x_n(t) and x(z, t) = Σ_n x_n(t) φ_n(z) (Eqs. 40–42),
* the absolute acceleration ẍ_a(z, t) = ẍ(z, t) + ẍ_i(t) (§5.1),
* the response functions H_n(t) (Eq. 42),
* the sine-shock design quantities max_t |x(1, t)| and max_t |ẍ_a(1, t)| / (1/2) (§5.2–5.3).

Fluids without memory (InVacuo, Potential) are solved exactly by :mod:`fsilib.modal`; fluids with
memory (Viscous, Acoustic) by Laplace inversion of the coupled system of :mod:`fsilib.coupling`
(:mod:`fsilib.inverted`, whose InvertedSolution and SharedKernels are importable from here too).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import mpmath
import numpy as np

from . import beam
from .excitations import SineShock
from .inverted import MAX_INVERSION_PERIODS, InvertedSolution, SharedKernels  # noqa: F401 (re-exported)
from .maxima import max_abs
from .modal import ModalSolution, instantaneous_kernels
from .precision import for_precision, solve_inputs
from .validation import MAX_DIRECT_FLUID_MODES, check_modes, check_digits, check_fluid, check_int, check_real, check_times
from .warnings import ValidityWarning  # noqa: F401 (re-exported for callers)

#: largest number of time samples of the first maximum pass (24 per period of the highest mode over
#: the window): W·λ_N²·t_max beyond ~1e6 periods is refused rather than exhausting the memory
MAX_SAMPLES = 2 * 10**7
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
