"""No fluid (M = 0 in effect): the beam in vacuo, Eq. (8) with f_n = 0."""
from __future__ import annotations

import numpy as np

from ..validation import check_int
from .base import FluidKernels, FluidModel

__all__ = ["InVacuo"]


class InVacuo(FluidModel):
    """The in vacuo beam: Ĉ_i = 0 and Ĉ = 0, so Eq. (38) reduces to x̂_n = -φ_n^0 ẍ̂_i/(s² + ω_n²)."""

    name = "vacuo"
    instantaneous = True
    #: the geometry and the density ratio do not enter the beam in vacuo
    ignored_parameters = ("alpha", "gamma", "M")

    def kernels(self, s, N, Q=None, digits=None) -> FluidKernels:
        N = check_int("N", N, lo=1, what="number of beam modes")
        s = np.atleast_1d(np.asarray(s))
        dtype = object if digits is not None else complex
        C_i = np.zeros((s.size, N), dtype=dtype)
        C = np.zeros((s.size, N, N), dtype=dtype)
        if digits is not None:
            import mpmath
            C_i[...] = mpmath.mpc(0)
            C[...] = mpmath.mpc(0)
        return FluidKernels(C_i=C_i, C=C, Q=0)

    def added_mass(self, N, Q=None, digits=None):
        """The in vacuo added-mass matrix: zero."""
        N = check_int("N", N, lo=1, what="number of beam modes")
        A = np.zeros((N, N), dtype=object if digits is not None else float)
        if digits is not None:
            import mpmath
            A[...] = mpmath.mpf(0)
        return A

    def static_C_i(self, N):
        """Ĉ_i(0) = 0: no fluid."""
        return np.zeros(N)
