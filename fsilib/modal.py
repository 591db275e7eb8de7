"""Exact modal solution for fluids without memory (in vacuo and potential flow).

When Ĉ does not depend on s (Eqs. 47, in vacuo Ĉ = 0), the truncated system of Eqs. (37)–(40) is
the second-order ODE system

    (I + M A) ẍ + diag(ω_n²) x = b ẍ_i(t),      b = M Ĉ_i − φ⁰   ( = (M − 1) φ⁰ for potential flow),

with A the added-mass matrix of Eq. (46). The generalised eigenproblem
diag(ω²) ψ_k = Ω_k² (I + M A) ψ_k, normalised ψ_kᵀ(I + M A)ψ_k = 1, decouples it: each coupled mode
obeys η̈_k + Ω_k² η_k = (ψ_kᵀ b) ẍ_i(t). The response function of Eq. (42) is then exact,

    H_n(t) = Σ_k ψ_nk (ψ_kᵀ b) sin(Ω_k t) / Ω_k,

and so are the Duhamel integrals of the excitation's pieces (each piece's ``duhamel`` method,
:mod:`fsilib.excitations`; the sine piece's stays exact when Ω_k → 1, the shock frequency). No
Laplace inversion: this is the yardstick for the inversion methods.
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass

import mpmath
import numpy as np
import scipy.linalg

from . import beam
from .excitations import DeltaPiece
from .precision import for_precision
from .validation import check_array, check_digits, check_int, check_kernels, check_modes, check_real

__all__ = ["ModalSolution", "instantaneous_kernels"]

#: δ(t): the Duhamel integral of a unit impulse is the response function of Eq. (42)
_UNIT_IMPULSE = DeltaPiece(0, 1.0)


def instantaneous_kernels(fluid, N, Q=None, digits=None):
    """The (s-independent) kernels Ĉ_i, Ĉ of a fluid without memory, evaluated once at s = 1."""
    probe = np.array([1.0 + 0j]) if digits is None else np.array([mpmath.mpc(1)], dtype=object)
    return fluid.kernels(probe, N, Q=Q, digits=digits)


@dataclass(frozen=True)
class ModalSolution:
    """The exact solution of the truncated system for a fluid model without memory.

    Parameters
    ----------
    fluid : FluidModel with ``instantaneous = True`` (``InVacuo`` or ``Potential``)
    N : number of beam modes
    W, M : dimensionless frequency and density ratio (Eq. 3)
    Q : vertical fluid modes (None: the fluid model's automatic choice)
    digits : None for double precision, else mpmath digits
    kernels : optional FluidKernels of this fluid for N modes (any single s: they do not depend on
        s); pass them to reuse one added-mass computation across a W or M sweep

    W and M accept decimal strings; with digits they are taken exactly (stored as the exact mpf); a
    float is its binary value, without the PrecisionWarning of the solve entry points.
    """

    fluid: object
    N: int
    W: float
    M: float
    Q: int | None = None
    digits: int | None = None
    kernels: object = None

    def __post_init__(self):
        if not getattr(self.fluid, "instantaneous", False):
            raise ValueError(
                f"fluid = {self.fluid!r} has memory (Ĉ depends on s): the exact modal solution applies "
                "only to InVacuo and Potential; use a Laplace inversion method ('dehoog' or 'talbot')"
            )
        check_modes(self.N)
        if self.digits is not None:
            check_digits(self.digits)
        # no PrecisionWarning here: the solve entry points warn; fsilib builds these at guard digits
        # from doubles whose binary values are meant (fsilib.reference, fsilib.records)
        object.__setattr__(self, "W", check_real("W", for_precision("W", self.W, self.digits, warn=False), lo=0,
                                                 lo_open=True, what="dimensionless frequency"))
        object.__setattr__(self, "M", check_real("M", for_precision("M", self.M, self.digits, warn=False), lo=0,
                                                 what="density ratio"))
        object.__setattr__(self, "_data", self._decompose())

    def _decompose(self):
        N, digits = self.N, self.digits
        kern = self.kernels if self.kernels is not None else instantaneous_kernels(self.fluid, N, self.Q, digits)
        check_kernels(self.fluid, kern)
        phi0 = beam.phi0(N, digits=digits)
        omega = beam.frequencies(N, self.W, digits=digits)
        tip = np.array([beam.mode_shape(n, 1.0, digits=digits) for n in range(1, N + 1)],
                       dtype=object if digits is not None else float)
        if digits is None:
            mass = np.eye(N) + self.M * np.real(kern.C[0])
            b = self.M * np.real(kern.C_i[0]) - phi0
            Omega2, psi = scipy.linalg.eigh(np.diag(omega**2), mass)
            Omega = np.sqrt(Omega2)
            p = psi.T @ b
            R = psi * p  # R[n, k] = ψ_nk (ψ_kᵀ b)
            inst = np.linalg.solve(mass, b)
        else:
            with mpmath.workdps(digits + 10):
                mass = mpmath.eye(N) + self.M * mpmath.matrix([[mpmath.re(kern.C[0, i, j]) for j in range(N)] for i in range(N)])
                b = mpmath.matrix([self.M * mpmath.re(kern.C_i[0, i]) - phi0[i] for i in range(N)])
                L = mpmath.cholesky(mass)
                Linv = mpmath.inverse(L)
                Kt = Linv * mpmath.diag([w**2 for w in omega]) * Linv.T
                Kt = (Kt + Kt.T) / 2
                E, Qm = mpmath.eigsy(Kt)
                psi = Linv.T * Qm
                order = sorted(range(N), key=lambda k: E[k])
                Omega = np.array([mpmath.sqrt(E[k]) for k in order], dtype=object)
                psi = np.array([[psi[i, k] for k in order] for i in range(N)], dtype=object)
                bv = np.array([b[i] for i in range(N)], dtype=object)
                p = psi.T.dot(bv)
                R = psi * p
                inst = np.array(list(mpmath.lu_solve(mass, b)), dtype=object)
        return dict(Omega=Omega, R=R, tip=tip, instantaneous=inst, Q=kern.Q, tail=kern.tail_estimate)

    def double(self):
        """A double-precision copy of this solution (same modes, rounded): for sampling passes."""
        if self.digits is None:
            return self
        copy = object.__new__(ModalSolution)
        for name in ("fluid", "N", "W", "M", "Q", "kernels"):
            object.__setattr__(copy, name, getattr(self, name))
        object.__setattr__(copy, "digits", None)
        d = self._data
        object.__setattr__(copy, "_data", dict(d, Omega=d["Omega"].astype(float), R=d["R"].astype(float),
                                               tip=d["tip"].astype(float), instantaneous=d["instantaneous"].astype(float)))
        return copy

    def with_frequencies_scaled(self, factor):
        """A copy whose coupled frequencies Ω_k are multiplied by ``factor`` (same modes, gains and
        precision): compared with this solution, it estimates the effect of rounding the phases Ω_k t."""
        copy = object.__new__(ModalSolution)
        for name in ("fluid", "N", "W", "M", "Q", "kernels", "digits"):
            object.__setattr__(copy, name, getattr(self, name))
        object.__setattr__(copy, "_data", dict(self._data, Omega=self._data["Omega"] * factor))
        return copy

    # -- public quantities ------------------------------------------------------------------
    @property
    def coupled_frequencies(self):
        """Ω_k, the natural frequencies of the fluid-loaded beam (ascending)."""
        return self._data["Omega"]

    @property
    def fluid_modes(self):
        """Number of vertical fluid modes used in the added-mass matrix."""
        return self._data["Q"]

    @property
    def instantaneous_gain(self):
        """lim_{s→∞} s² H(s) = (I + M A)⁻¹ b: the part of ẍ that follows ẍ_i instantly."""
        return self._data["instantaneous"]

    def response_function(self, t, derivative=0):
        """H_n(t) of Eq. (42) (and its time derivatives), array (len(t), N)."""
        with self._precision():
            t = self._times(t)
            Omega, R = self._data["Omega"], self._data["R"]
            basis = _UNIT_IMPULSE.duhamel(np.asarray(Omega)[None, :], t[:, None], derivative, self.digits)
            return basis.dot(R.T)

    def modal_response(self, excitation, t, derivative=0):
        """x_n(t) (derivative 0), ẋ_n, ẍ_n (relative) and the derivatives 3–4, array (len(t), N), for an Excitation."""
        with self._precision():
            return self._modal_response(excitation, t, derivative)

    def _modal_response(self, excitation, t, derivative):
        t = self._times(t)
        Omega, R = self._data["Omega"], self._data["R"]
        zero = 0 if self.digits is None else mpmath.mpf(0)
        total = np.zeros((t.size, self.N), dtype=t.dtype) + zero
        for piece in excitation.pieces:
            tau = t - piece.delay
            on = tau >= 0
            if not np.any(on):
                continue
            # every coupled mode at once: (times, 1) against (1, modes)
            basis = piece.duhamel(np.asarray(Omega)[None, :], tau[on][:, None], derivative, self.digits)
            total[on] = total[on] + piece.amplitude * basis.dot(R.T)
        return total

    def tip(self, modal_values):
        """x(1, t) = Σ_n φ_n(1) x_n(t) (Eq. 41) from modal values (len(t), N)."""
        with self._precision():  # object-array arithmetic rounds to the current precision
            return modal_values.dot(self._data["tip"])

    def _precision(self):
        return mpmath.workdps(self.digits) if self.digits is not None else contextlib.nullcontext()

    def _times(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=object if self.digits is not None else float))
        if self.digits is not None:
            t = np.array([mpmath.mpf(x) for x in t.flat], dtype=object)
        if t.dtype != object:
            return check_array("t", t, lo=0, what="times")
        for x in t.flat:
            if not mpmath.isfinite(x) or x < 0:
                raise ValueError(f"t = {x} is out of range: every t must be finite and >= 0 (times)")
        return t
