"""Potential flow (paper §3.2.2, §4.2; Eqs. 24–26, 43–47): the added-mass matrix A.

The velocity potential of Eq. (43) is φ₀ = r ẋ_i cos θ − Σ_m [Σ_q φ_m^q c_q(r) cos(qπz)] ẋ_m cos θ
with c_0(r) of Eq. (44) and c_q(r) of Eq. (45) (generated from :mod:`derivations.potential` in the
I₁/K₁ form, exponentially scaled: no overflow for any q). The modal force of Eq. (46) gives the
instantaneous kernels of Eq. (47): Ĉ_i^n = φ_n^0 and Ĉ_m^n = A_mn = Σ_q φ_m^q φ_n^q c_q(1) for all s.

The q-series of A converges only like Q⁻⁴ (φ_m^q ~ q⁻², c_q ~ q⁻¹). With ``Q=None`` it is summed
directly for q < Q₀ and the tail q ≥ Q₀ is summed *in closed form*: with k = qπ,
φ_m^q = (−1)^q E_m(k) + O_m(k) (:func:`fsilib.beam.projection_parts`, expansions in 1/k) and
c_q(1) = 2 Σ_j g_j (γk)^{−j} + O(e^{−2qπγ(α−1)}) (Hankel expansion, :mod:`derivations.potential`),
so the tail is a finite combination of Hurwitz zeta values Σ_{q≥Q₀} k^{−p} = π^{−p} ζ(p, Q₀) and
of their alternating counterparts (:mod:`fsilib.fluids._qseries`, shared with the acoustic model).
Q₀ is chosen where the exponentially small part, the truncation of the Hankel series and of the
beam series are all below the target precision.
"""
from __future__ import annotations

import functools
import math

import mpmath
import numpy as np

from .. import _arb, beam
from .._generated import potential as _g
from ..validation import check_array, check_digits, check_int, check_real
from ._qseries import closed_form_tail, cq1_static, g_coefficients, tail_leading
from .base import FluidKernels, FluidModel

__all__ = ["Potential"]

@functools.lru_cache(maxsize=64)
def _kappa_hankel(D):
    """Smallest κ (from (D+1)ln10/2 + 5 up, steps of 5 %) where the Hankel series of c_q(1) has a term < 10^{−D}/1000."""
    logs = [float(mpmath.log10(abs(gj))) for gj in g_coefficients(30)]
    kap = (D + 1) * math.log(10) / 2 + 5
    while min(lg - (j + 1) * math.log10(kap) for j, lg in enumerate(logs)) >= -D - 3:
        kap *= 1.05
    return kap


class Potential(FluidModel):
    """Potential flow in the annulus 1 ≤ r ≤ α of aspect ratio γ = R₁/L (paper §3.2.2, §4.2).

    Parameters
    ----------
    alpha : float or decimal string
        Confinement ratio R₂/R₁ > 1 (Eq. 16).
    gamma : float or decimal string
        Aspect ratio R₁/L > 0 (Eq. 16).

    Accepts decimal strings; with digits they are taken exactly (:mod:`fsilib.precision`).

    Notes
    -----
    Stable API (reused by :class:`fsilib.fluids.viscous.Viscous`): :meth:`c_q` and :meth:`added_mass`.
    """

    name = "potential"
    instantaneous = True
    #: the advisor's conditions of its domain (fsilib.advisor.conditions), and the domain in words
    assumptions = ("small", "incompressible", "inviscid", "compressibility_small")
    domain = "beta -> oo, Omega << 1, K << 1 (§3.2.2)"
    parameter_names = ("alpha", "gamma")
    kernel_names = ("C_i", "C")

    def __init__(self, alpha, gamma):
        self.alpha = check_real("alpha", alpha, lo=1, lo_open=True, what="confinement ratio R2/R1")
        self.gamma = check_real("gamma", gamma, lo=0, lo_open=True, what="aspect ratio R1/L")
        self._remember(alpha=alpha, gamma=gamma)
        self._cache = {}

    def parameters(self):
        return {"alpha": self.alpha, "gamma": self.gamma}

    def static_C_i(self, N):
        """Ĉ_i = φ⁰ at every s (Eq. 47)."""
        return beam.phi0(N)

    def potential_part(self):
        """The model itself."""
        return self

    def time_kernel(self, name, t, m, n, N, Q=None, digits=None, method="dehoog", max_frequency=None,
                    order=None):
        """C_i^n(t) = φ_n⁰ δ(t) and C_m^n(t) = A_mn δ(t) (Eq. 47): no regular part."""
        from ..kernels import KernelValues

        zeros = np.zeros(t.shape)
        if name == "C_i":
            return KernelValues(t, zeros, float(beam.phi0(N)[n - 1]), zeros, "closed form (Eqs. 47, 54)")
        a = float(np.real(self.added_mass(N, Q=Q)[n - 1, m - 1]))
        return KernelValues(t, zeros, a, zeros, "closed form (Eq. 47)")

    # ------------------------------------------------------------------ scalar kernels
    def c_q(self, r, q, digits=None):
        """c_q(r) of Eqs. (44)–(45): c_0 = (α²/r + r)/(α² − 1); for q ≥ 1 the I₁/K₁ form.

        c_q solves c'' + c'/r − (1/r² + (qπγ)²) c = 0 with c'(1) = −Δ_q, c'(α) = 0 (Δ_0 = 1, Δ_q = 2).

        Parameters
        ----------
        r : float or array
            Radius, 1 ≤ r ≤ α.
        q : int or int array
            Vertical fluid mode(s) ≥ 0; broadcast against r.
        digits : int, optional
            None (double precision) or decimal digits for mpmath.

        Returns
        -------
        float array (or object array of mpf) of shape broadcast(r, q); scalars for scalar input.
        """
        scalar = np.ndim(r) == 0 and np.ndim(q) == 0
        q = np.asarray(q)
        if q.dtype == object or not np.issubdtype(q.dtype, np.integer):
            q = np.vectorize(lambda v: check_int("q", v, lo=0, what="vertical fluid mode"), otypes=[np.int64])(q)
        if np.any(q < 0):
            raise ValueError(f"q = {int(q[q < 0].flat[0])} is out of range: q must be an integer >= 0")
        if digits is None:
            rr = check_array("r", r, lo=1, hi=float(self.alpha), what="radius, 1 <= r <= alpha")
            rr, qq = np.broadcast_arrays(rr, q)
            out = np.empty(rr.shape, dtype=float)
            a, g = float(self.alpha), float(self.gamma)
            zero = qq == 0
            out[zero] = _g.c0_np(rr[zero], a)
            out[~zero] = _g.cq_np(rr[~zero], qq[~zero], a, g)
            return out[()] if scalar else out
        digits = check_digits(digits)
        with mpmath.workdps(digits):
            rr = np.asarray(r, dtype=object)
            check_array("r", np.asarray(rr, dtype=float), lo=1, hi=float(self.alpha) * (1 + 1e-15))
            rr, qq = np.broadcast_arrays(rr, q)
            a, g = mpmath.mpf(self.alpha), mpmath.mpf(self.gamma)
            out = np.empty(rr.shape, dtype=object)
            for idx in np.ndindex(rr.shape):
                rv, qv = mpmath.mpf(rr[idx]), int(qq[idx])
                out[idx] = _g.c0_mp(rv, a) if qv == 0 else _g.cq_mp(rv, qv, a, g)
            return out[()] if scalar else out

    # ------------------------------------------------------------------ added mass
    def tail_start(self, N, digits=None):
        """Q₀, the first q of the closed-form tail (see module docstring).

        Conditions at the target ε = 10^{−D} (D = 16 in double): e^{−2κ₀(α−1)} < ε/10 with
        κ₀ = Q₀πγ (the reflections the Hankel series does not contain), the smallest term of the
        Hankel series of c_q(1) at κ₀ below ε/1000 (:func:`_kappa_hankel`), and Q₀π ≥ 2λ_N (the
        expansions of φ_m^q in 1/k converge with ratio ≤ 1/16).
        """
        D = 16 if digits is None else digits
        L = (D + 1) * math.log(10)
        lam_N = float(beam.eigenvalue(N))
        kappa0 = max(L / (2 * (float(self.alpha) - 1)), _kappa_hankel(D))
        Q0 = max(int(math.ceil(kappa0 / (math.pi * float(self.gamma)))), int(math.ceil(2 * lam_N / math.pi)), 8)
        return Q0

    def _added_mass(self, N, Q, digits, Q0=None):
        key = (N, Q, digits, Q0)
        if key in self._cache:
            return self._cache[key]
        if Q is not None:
            Q = check_int("Q", Q, lo=1, what="number of vertical fluid modes q = 0..Q-1")
            A, tail = self._direct(N, Q, digits), tail_leading(N, Q, self.gamma)
        else:
            Q = self.tail_start(N, digits) if Q0 is None else check_int("Q0", Q0, lo=self.tail_start(N, digits))
            D = 16 if digits is None else digits
            # the double path's tail from the double gamma: bit-identical for "0.15" and 0.15
            gamma = float(self.gamma) if digits is None else self.gamma
            with mpmath.workdps(D + 10):
                T, tail = self._tail(N, Q, D, gamma)
            A = self._direct(N, Q, digits)
            if digits is None:
                A = A + np.array(T.tolist(), dtype=float)
            else:
                with mpmath.workdps(digits):
                    A = A + T
            # plus the rounding of the direct sum of Q terms at D digits (random walk, √Q)
            tail += math.sqrt(Q) * 10.0 ** (-D) * float(max(abs(v) for v in np.ravel(A)))
        A = (A + A.T) / 2 if digits is None else A
        self._cache[key] = (A, Q, tail)
        return self._cache[key]

    def _direct(self, N, Q, digits):
        """Σ_{q<Q} φ_m^q φ_n^q c_q(1)."""
        P = beam.projections(N, Q - 1, digits)
        c = cq1_static(self.alpha, self.gamma, Q, digits)
        if digits is None:
            return (P * c[None, :]) @ P.T
        with mpmath.workdps(digits):
            if _arb.AVAILABLE:  # in Arb, radius checked: ~2N²Q mpmath operations avoided
                return _arb.gram(_arb.arb_rows(P), list(c))
            return (P * c[None, :]).dot(P.T)

    def _tail(self, N, Q0, D, gamma):
        """Closed-form tail Σ_{q≥Q₀} φ_m^q φ_n^q c_q(1) at the current mpmath precision, and its error
        estimate, for the aspect ratio ``gamma`` (the model's, or its double for the double path)."""
        eps = mpmath.mpf(10) ** (-D)
        parts = beam.projection_parts(N, digits=mpmath.mp.dps)
        lam_N = mpmath.mpf(parts.lambda_n[-1])
        k0 = Q0 * mpmath.pi
        J = max(2, int(mpmath.ceil(mpmath.log(eps / 100) / (4 * mpmath.log(lam_N / k0)))) + 1)
        a, b = parts.coefficients(J)                         # E: k^-(4j+2), O: k^-(4j+4)
        kappa0 = gamma * k0
        g_all = g_coefficients(mpmath.mp.dps)
        g = []
        for j, gj in enumerate(g_all):                      # Hankel series up to its smallest term < eps
            g.append(2 * gj)                                # Δ_q = 2 for q ≥ 1
            if abs(gj) / kappa0 ** (j + 1) < eps / 1000:
                break
        else:
            raise RuntimeError("asymptotic series of c_q(1) did not reach the target precision")  # pragma: no cover
        G = [mpmath.mpf(0)] + [gj / mpmath.mpf(gamma) ** (j + 1) for j, gj in enumerate(g)]
        out = closed_form_tail(G, Q0, a, b)
        # error estimate: the last Hankel term kept and the last beam-series term kept
        last_g = abs(g[-1]) / kappa0 ** len(g)
        lead = max(abs(out[i, i]) for i in range(N))
        beam_last = (lam_N / k0) ** (4 * J)
        return out, float(lead * (last_g + beam_last))

    def added_mass(self, N, Q=None, digits=None):
        """The added-mass matrix A_mn = Σ_q φ_m^q φ_n^q c_q(1) of Eq. (46), shape (N, N), symmetric.

        Parameters
        ----------
        N : int
            Number of beam modes (≥ 1).
        Q : int, optional
            None: summed to the working precision (direct sum for q < Q₀ plus the closed-form tail).
            An integer: the truncated sum over q = 0..Q−1 (no tail), as in the paper.
        digits : int, optional
            None (double precision) or decimal digits for mpmath.

        Returns
        -------
        array (N, N) of float, or object array of mpf.

        Examples
        --------
        A slender beam (γ → 0) carries on every cross-section the two-dimensional added mass of
        concentric cylinders, c_0(1) = (α² + 1)/(α² − 1) (Eq. 44; 5/3 at α = 2), with no coupling
        between modes (the φ_n are orthonormal); A is symmetric (Eq. 46):

        >>> A = Potential(2, 0.001).added_mass(2)
        >>> bool(abs(A[0, 0] - 5 / 3) < 1e-4 and abs(A[1, 1] - 5 / 3) < 2e-4 and abs(A[0, 1]) < 1e-4)
        True
        >>> bool(np.all(A == A.T))
        True
        """
        N = check_int("N", N, lo=1, what="number of beam modes")
        digits = None if digits is None else check_digits(digits)
        return self._added_mass(N, Q, digits)[0]

    def kernels(self, s, N, Q=None, digits=None) -> FluidKernels:
        """Ĉ_i^n(s) = φ_n^0 and Ĉ_m^n(s) = A_mn for every s (Eq. 47: Dirac kernels in time).

        ``FluidKernels.Q`` is the number of directly summed modes (q = 0..Q−1); with ``Q=None`` the
        tail beyond is summed in closed form and ``tail_estimate`` bounds its error; with an integer
        Q, ``tail_estimate`` is the leading-order size of the omitted tail.
        """
        N = check_int("N", N, lo=1, what="number of beam modes")
        digits = None if digits is None else check_digits(digits)
        s = np.atleast_1d(np.asarray(s))
        A, Qused, tail = self._added_mass(N, Q, digits)
        phi0 = beam.phi0(N, digits)
        if digits is None:
            C = np.broadcast_to(A.astype(complex), (s.size, N, N)).copy()
            C_i = np.broadcast_to(phi0.astype(complex), (s.size, N)).copy()
        else:
            with mpmath.workdps(digits):
                C = np.empty((s.size, N, N), dtype=object)
                C_i = np.empty((s.size, N), dtype=object)
                for k in range(s.size):
                    C[k] = np.vectorize(mpmath.mpc, otypes=[object])(A)
                    C_i[k] = np.vectorize(mpmath.mpc, otypes=[object])(phi0)
        return FluidKernels(C_i=C_i, C=C, Q=Qused, tail_estimate=tail,
                            settings={"alpha": self.alpha, "gamma": self.gamma, "tail": Q is None})

    # ------------------------------------------------------------------ field (Eq. 43)
    def potential_field(self, r, theta, z, m, Q=200):
        """The velocity potential of Eq. (43) per unit modal velocity, double precision.

        m ≥ 1: −Σ_{q<Q} φ_m^q c_q(r) cos(qπz) cos θ (coefficient of ẋ_m); m = 0: r cos θ (of ẋ_i).
        r, theta, z broadcast together (1 ≤ r ≤ α, 0 ≤ z ≤ 1). At r = 1 the series converges like Q⁻².
        """
        m = check_int("m", m, lo=0, what="beam mode (0: imposed motion)")
        Q = check_int("Q", Q, lo=1, what="number of vertical fluid modes")
        r = check_array("r", r, lo=1, hi=float(self.alpha))
        z = check_array("z", z, lo=0, hi=1)
        theta = np.asarray(theta, dtype=float)
        r, theta, z = np.broadcast_arrays(r, theta, z)
        if m == 0:
            return r * np.cos(theta)
        proj = beam.projections(m, Q - 1)[m - 1]
        out = np.zeros(r.shape)
        for q in range(Q):
            out -= proj[q] * self.c_q(r, q) * np.cos(q * np.pi * z)
        return out * np.cos(theta)
