"""Time-domain fluid response functions of Eq. (36): c_i(t), C_i^n(t), C_m^n(t).

* potential flow (Eq. 47): C_i^n(t) = φ_n^0 δ(t), C_m^n(t) = A_mn δ(t) — pure Dirac terms;
* viscous boundary layer (Eqs. 54–56): C_i^n = φ_n^0 δ(t) and
  C_m^n(t) = A_mn δ(t) + 2/√(πβt) (δ_mn + A_mn) — a Dirac term plus a closed-form history term;
* acoustic flow (Eqs. 60–62): C_i^n(t) = φ_n^0 c_i(t), C_m^n(t) = Σ_q φ_m^q φ_n^q c_q(t), obtained by
  numerical inversion of ĉ_i(1, s) and Ĉ_m^n(s). Both start with a jump: c_i(0⁺) = −1/Ω (the
  radiation of the moving inner cylinder) and C_m^n(0⁺) = δ_mn/Ω (plane-wave impedance, Parseval);
  the jump δ/(Ωs) is subtracted from the transform analytically before inverting and added back,
  so that the series only has to represent the later jumps (wave reflections).

Every function returns a :class:`KernelValues`: the regular part on the grid, the coefficient of
δ(t), the error estimate of the regular part, and how it was obtained.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import mpmath
import numpy as np

from . import beam
from .validation import MAX_MODES, check_digits, check_fluid, check_int, check_modes, check_times

__all__ = ["KernelValues", "fluid_kernel", "KERNEL_NAMES"]

KERNEL_NAMES = ("c_i", "C_i", "C")


@dataclass(frozen=True)
class KernelValues:
    """A fluid kernel on a time grid: ``regular(t) + delta · δ(t)``."""

    t: np.ndarray
    regular: np.ndarray
    delta: float
    error_estimate: np.ndarray
    method: str
    settings: dict = field(default_factory=dict)


def _indices(name, m, n, N):
    if name == "C":
        m = check_modes(m, "m", what="beam mode of the impulsive motion")
        n = check_modes(n, "n", what="beam mode feeling the force")
        return m, n, max(m, n) if N is None else check_int("N", N, lo=max(m, n), hi=MAX_MODES)
    if name == "C_i":
        n = check_modes(n, "n", what="beam mode feeling the force")
        return None, n, n if N is None else check_int("N", N, lo=n, hi=MAX_MODES)
    return None, None, 1


def fluid_kernel(fluid, name, t, m=None, n=None, N=None, Q=None, digits=None, method="dehoog"):
    """The fluid kernel ``name`` ∈ {"c_i", "C_i", "C"} of a fluid model on the times t ≥ 0.

    Parameters
    ----------
    fluid : Potential, Viscous or Acoustic
    name : "c_i" (acoustic c_i(t) = c_i(1, t), Eq. 61), "C_i" (C_i^n, Eqs. 47, 54, 62) or
        "C" (C_m^n, Eqs. 47, 55–56, 62)
    t : times (t > 0 for the viscous history term, whose 1/√t is singular at 0)
    m, n : mode indices (1-based) for C_m^n and C_i^n
    N : beam modes in the computation (default max(m, n))
    Q : vertical fluid modes (default: automatic)
    digits, method : precision and inversion method (acoustic only)
    """
    if name not in KERNEL_NAMES:
        raise ValueError(f"name = {name!r} is not a fluid kernel: name must be one of {KERNEL_NAMES}")
    t = check_times("t", t)
    if digits is not None:
        digits = check_digits(digits)
    m, n, N = _indices(name, m, n, N)
    check_fluid(fluid, N, digits)
    kind = getattr(fluid, "name", "")
    if name == "c_i" and kind != "acoustic":
        raise ValueError(f"name = 'c_i' is the acoustic kernel of Eq. (61): fluid must be Acoustic, not {fluid!r}")
    zeros = np.zeros(t.shape)
    if kind in ("potential", "viscous"):
        from .fluids import Potential

        phi0 = beam.phi0(N)
        if name == "C_i":
            return KernelValues(t, zeros, float(phi0[n - 1]), zeros, "closed form (Eqs. 47, 54)")
        A = Potential(fluid.alpha, fluid.gamma).added_mass(N, Q=Q)
        a = float(np.real(A[n - 1, m - 1]))
        if kind == "potential":
            return KernelValues(t, zeros, a, zeros, "closed form (Eq. 47)")
        if np.any(t == 0):
            raise ValueError("t contains 0: the viscous history term 2/sqrt(pi beta t) is singular at t = 0; every t must be > 0")
        regular = 2 / np.sqrt(np.pi * fluid.beta * t) * ((1.0 if m == n else 0.0) + a)
        return KernelValues(t, regular, a, np.abs(regular) * 1e-15, "closed form (Eqs. 55-56)")
    if kind != "acoustic":
        raise ValueError(f"fluid = {fluid!r} has no fluid kernels: fluid must be Potential, Viscous or Acoustic")
    return _acoustic_kernel(fluid, name, t, m, n, N, Q, digits, method)


def _acoustic_kernel(fluid, name, t, m, n, N, Q, digits, method):
    from .laplace import invert

    Omega = fluid.Omega
    if name == "C":
        jump = 1.0 / Omega if m == n else 0.0

        def F(s):
            C = fluid.kernels(s, N, Q=Q, digits=digits).C[:, n - 1, m - 1]
            return C - jump / s
    else:
        jump = -1.0 / Omega

        def F(s):
            return fluid.c_i(1.0, s, digits=digits) - jump / s

    res = invert(F, t, method=method, digits=digits, singularities="imaginary-axis-infinite")
    values = res.values + jump
    if name == "C_i":
        values = values * beam.phi0(N, digits=digits)[n - 1]
    # at t = 0 the series gives the mean of the jump: the kernel is defined by its value at 0⁺
    err = np.array(res.error_estimate, dtype=float)
    return KernelValues(t, values, 0.0, err, method, dict(res.settings, jump_at_zero=jump))
