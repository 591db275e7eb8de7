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
from .modal import ModalSolution
from .validation import check_digits, check_int, check_real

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
    """(max |x(1,t)|, t), (max |ẍ_a(1,t)|, t) for a ModalSolution."""
    Omega = sol.coupled_frequencies
    n = _samples(max(float(Omega[-1]), 1.0), t_max)
    disp = lambda t: sol.tip(sol.modal_response(excitation, t, 0))
    acc = lambda t: sol.tip(sol.modal_response(excitation, t, 2)) + excitation.acceleration(t)
    if digits is not None:  # coarse pass in double precision is enough to bracket the maxima
        n = min(n, 4000)
    return max_abs(disp, t_max, n, digits=digits), max_abs(acc, t_max, n, digits=digits)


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
    excitation = SineShock(digits)
    if method is None:
        method = "modal" if fluid.instantaneous else "dehoog"
    if method == "modal":
        sol = ModalSolution(fluid, N, W, M, Q=Q, digits=digits, kernels=kernels)
        (xd, td), (xa, ta) = _modal_tip_maxima(sol, excitation, t_max, digits)
        # second setting for the error estimate: twice the fluid modes (the only truncation here)
        err = {}
        if sol.fluid_modes:
            sol2 = ModalSolution(fluid, N, W, M, Q=2 * sol.fluid_modes, digits=digits)
            (xd2, _), (xa2, _) = _modal_tip_maxima(sol2, excitation, t_max, digits)
            err = {"max_tip_displacement": abs(xd2 - xd), "max_tip_acceleration_ratio": abs(xa2 - xa) / excitation.peak}
        else:
            eps = 1e-14 if digits is None else mpmath.mpf(10) ** (-digits + 2)
            err = {"max_tip_displacement": eps * xd, "max_tip_acceleration_ratio": eps * xa / excitation.peak}
        return ShockResult(xd, td, xa / excitation.peak, ta, t_max, N, sol.fluid_modes, "modal", err, digits,
                           settings={"coupled_frequencies": [float(w) for w in sol.coupled_frequencies]})
    raise NotImplementedError(f"method = {method!r}: Laplace-inversion shock solutions are not wired yet")


def response_functions(fluid, W, M, t, N=6, digits=None, Q=None, method=None):
    """H_n(t) of Eq. (42) at the times t: array (len(t), N)."""
    if method is None:
        method = "modal" if fluid.instantaneous else "dehoog"
    if method == "modal":
        return ModalSolution(fluid, N, W, M, Q=Q, digits=digits).response_function(t)
    raise NotImplementedError(f"method = {method!r}: Laplace-inversion response functions are not wired yet")
