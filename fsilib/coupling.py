"""The coupled Laplace-domain modal system (paper §4.1, Eqs. 36–42).

Substituting the fluid forces of Eq. (36) into the modal equations (8) and taking Laplace transforms
with the beam at rest at t = 0 gives, for the first N modes,

    [s² (I + M Ĉ(s)) + diag(ω_n²)] x̂(s) = (M Ĉ_i(s) − φ⁰) ẍ̂_i(s),

which is Eq. (39) multiplied row by row by the denominators of Eq. (37). (Eq. 39 as printed is the
transpose: χ_m^n belongs at row n, column m — docs/errata.md. Here the system is assembled from
Eqs. 8 and 36 directly.) The response functions of Eq. (42) are

    Ĥ(s) = [s² (I + M Ĉ(s)) + diag(ω_n²)]⁻¹ (M Ĉ_i(s) − φ⁰),

so that x̂_n(s) = Ĥ_n(s) ẍ̂_i(s). The fluid kernels depend on (alpha, gamma, beta, Omega), s, N and Q
but not on W or M: pass the same :class:`~fsilib.fluids.base.FluidKernels` to every W of a sweep.
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass

import mpmath
import numba
import numpy as np

from . import _arb, beam
from .precision import for_precision
from .validation import check_digits, check_int, check_kernels, check_modes, check_real

__all__ = ["ModalSystem"]


@dataclass(frozen=True)
class ModalSystem:
    """Ĥ(s) of Eq. (42) for a fluid model, N beam modes, W and M.

    Parameters
    ----------
    fluid : a :class:`~fsilib.fluids.base.FluidModel`
    N : int, number of beam modes (the paper uses three to nine)
    W : float, dimensionless frequency (Eq. 3); ω_n = W λ_n²
    M : float, density ratio ρ_f/ρ_s (Eq. 3)
    Q : int or None, vertical fluid modes (None: chosen by the fluid model)
    digits : None (double precision) or mpmath decimal digits

    W and M accept decimal strings; with digits they are taken exactly (stored as the exact mpf); a
    float is its binary value, without the PrecisionWarning of the solve entry points.
    """

    fluid: object
    N: int
    W: float
    M: float
    Q: int | None = None
    digits: int | None = None

    def __post_init__(self):
        check_modes(self.N)
        if self.digits is not None:
            check_digits(self.digits)
        # no PrecisionWarning here: the solve entry points warn; fsilib builds these at guard digits
        # from doubles whose binary values are meant (fsilib.reference, fsilib.records)
        object.__setattr__(self, "W", check_real("W", for_precision("W", self.W, self.digits, warn=False), lo=0,
                                                 lo_open=True, what="dimensionless frequency"))
        object.__setattr__(self, "M", check_real("M", for_precision("M", self.M, self.digits, warn=False), lo=0,
                                                 what="density ratio"))

    @property
    def omega(self):
        """ω_n = W λ_n², n = 1..N."""
        return beam.frequencies(self.N, self.W, digits=self.digits)

    def kernels(self, s):
        """The fluid kernels on the s-grid (compute once, reuse for every W and M)."""
        return check_kernels(self.fluid, self.fluid.kernels(s, self.N, Q=self.Q, digits=self.digits))

    def response_functions(self, s, kernels=None, arb=None):
        """Ĥ(s), array (len(s), N): the transforms of H_n(t) of Eq. (42).

        ``kernels`` — the fluid kernels on this s-grid (from :meth:`kernels`), to reuse across W, M.
        ``arb`` (mpmath precision only): solve each N×N system in Arb (:func:`fsilib._arb.solve`,
        radius checked) — the default when python-flint is installed: ``mpmath.lu_solve`` costs
        ~30 ms per sample at 43 digits, N = 9 (450 s over the 15000 samples of a 30-digit acoustic
        history) — or with ``mpmath.lu_solve`` (``arb=False``); tests/test_high_precision.py
        compares the two.
        """
        s = np.atleast_1d(np.asarray(s))
        if kernels is None:
            kernels = self.kernels(s)
        if kernels.C.shape[0] != s.size or kernels.C.shape[1] != self.N:
            raise ValueError(
                f"kernels were computed for {kernels.C.shape[0]} samples and N = {kernels.C.shape[1]}: "
                f"they must match s ({s.size} samples) and N = {self.N}"
            )
        phi0 = beam.phi0(self.N, digits=self.digits)
        with mpmath.workdps(self.digits or 15):  # object-array ** rounds to the *current* precision
            omega2 = self.omega ** 2
        if self.digits is None:
            return _solve_double(np.ascontiguousarray(s, dtype=complex), np.ascontiguousarray(kernels.C, dtype=complex),
                                 np.ascontiguousarray(kernels.C_i, dtype=complex), float(self.M),
                                 np.asarray(omega2, dtype=float), np.asarray(phi0, dtype=float))
        if arb is None:
            arb = _arb.AVAILABLE
        elif arb and not _arb.AVAILABLE:
            raise ValueError("arb = True needs python-flint (not importable here): arb must be None or False")
        out = np.empty((s.size, self.N), dtype=object)
        N = self.N
        with mpmath.workdps(self.digits):
            M = mpmath.mpf(self.M)
            for k, sk in enumerate(s):
                s2, C = sk * sk, kernels.C[k]
                system = [[s2 * ((1 if m == n else 0) + M * C[n, m]) + (omega2[n] if m == n else 0)
                           for m in range(N)] for n in range(N)]
                rhs = [M * kernels.C_i[k, n] - phi0[n] for n in range(N)]
                out[k] = list(_arb.solve(system, rhs)) if arb else list(mpmath.lu_solve(mpmath.matrix(system),
                                                                                          mpmath.matrix(rhs)))
        return out

    def instantaneous_gain(self, kernels_at_infinity):
        """lim_{s→∞} s² Ĥ(s) = (I + M Ĉ(∞))⁻¹ (M Ĉ_i(∞) − φ⁰), given the kernels' limits.

        The part of the relative acceleration that follows ẍ_i(t) instantly; subtract it before
        inverting s² Ĥ(s) ẍ̂_i(s), whose transform otherwise decays only like s⁻² (docs/errata.md).
        """
        C_inf, C_i_inf = kernels_at_infinity
        phi0 = beam.phi0(self.N, digits=self.digits)
        ctx = mpmath.workdps(self.digits) if self.digits is not None else contextlib.nullcontext()
        with ctx:
            if self.digits is None:
                return np.linalg.solve(np.eye(self.N) + self.M * C_inf, self.M * C_i_inf - phi0)
            sol = mpmath.lu_solve(mpmath.eye(self.N) + self.M * mpmath.matrix(C_inf.tolist()),
                                  mpmath.matrix([self.M * C_i_inf[n] - phi0[n] for n in range(self.N)]))
            return np.array(list(sol), dtype=object)


@numba.njit(cache=True, error_model="numpy")
def _solve_double(s, C, C_i, M, omega2, phi0):
    """Ĥ(s_k) = [s_k² (I + M Ĉ(s_k)) + diag(ω²)]⁻¹ (M Ĉ_i(s_k) − φ⁰) for every sample, in double: each N×N
    system assembled in place and solved by Gaussian elimination with partial pivoting on |Re| + |Im|
    (LAPACK's zgesv, without its per-call overhead: the systems are small and many)."""
    n, N = s.size, omega2.size
    out = np.empty((n, N), dtype=np.complex128)
    A = np.empty((N, N), dtype=np.complex128)
    b = np.empty(N, dtype=np.complex128)
    for k in range(n):
        s2 = s[k] * s[k]
        for i in range(N):
            for j in range(N):
                A[i, j] = s2 * (M * C[k, i, j] + (1.0 if i == j else 0.0))
            A[i, i] += omega2[i]
            b[i] = M * C_i[k, i] - phi0[i]
        for c in range(N):
            p, big = c, -1.0
            for i in range(c, N):
                v = abs(A[i, c].real) + abs(A[i, c].imag)
                if v > big:
                    p, big = i, v
            if p != c:
                for j in range(c, N):
                    A[c, j], A[p, j] = A[p, j], A[c, j]
                b[c], b[p] = b[p], b[c]
            inv = 1.0 / A[c, c]
            for i in range(c + 1, N):
                f = A[i, c] * inv
                for j in range(c + 1, N):
                    A[i, j] -= f * A[c, j]
                b[i] -= f * b[c]
        for i in range(N - 1, -1, -1):
            acc = b[i]
            for j in range(i + 1, N):
                acc -= A[i, j] * out[k, j]
            out[k, i] = acc / A[i, i]
    return out
