"""The viscous boundary-layer fluid model (paper §3.2.3 and §4.3, Eqs. 48–56).

A laminar boundary layer of thickness O(β^{−1/2}) on the beam, matched to the potential flow of
:class:`fsilib.fluids.potential.Potential`. The Laplace-domain kernels of Eq. (36) are

* Ĉ_i^n(s) = φ_n^0                                     (Eq. 54, no viscous correction),
* Ĉ_n^n(s) = A_nn + (2/√(βs)) (1 + A_nn)               (Eq. 55),
* Ĉ_m^n(s) = (1 + 2/√(βs)) A_mn,  m ≠ n                (Eq. 56),

i.e. Ĉ(s) = A + (2/√(βs)) (I + A), with A the potential added-mass matrix (Eq. 46). The factor
2/√(βs) ↔ 2/√(πβt) is the history (Basset) kernel; half of it is wall shear, half the pressure of
the layer's displacement effect (derivations.boundary_layer shows both, and that the split is exact
for an unbounded fluid; in the confined strip the displacement pressure is c₀(1 + c₀)/√(βs)
rather than the paper's (1 + c₀)/√(βs), and the outer wall's layer adds as much again at the same
order: the exact 2-D annulus gives 4α(α³+1)/(α²−1)² where Eq. (55) gives 4α²/(α²−1), i.e. 1.5×
the paper's damping at α = 2). ``Viscous(..., closure="paper")`` (the default) implements the
paper's kernels as published; ``closure="two-wall"`` multiplies their history factor by
ρ(α) = (α³ + 1)/(α(α² − 1)), the ratio of the two coefficients — exact in the strip limit γ → 0,
where every mode sees c₀, with the modal structure of Eqs. (55)–(56) kept for the other modes
(equivalently: the paper's kernels at the Stokes number β/ρ², :meth:`Viscous.history_beta`). The
velocity field of Eq. (51) keeps the physical β either way.

The expressions are printed by :mod:`derivations.boundary_layer` into
``fsilib/_generated/boundary_layer.py``; nothing is re-derived here.

Branch cut: √s is the principal root (cut on the negative real axis, Re √s > 0 elsewhere):
Talbot contours (Re s < 0 off the real axis) are legal arguments; s real and ≤ 0 is not.
Validity: the paper's domain is β^{1/2}(α − 1) ≫ 1 (docs/errata.md: the conclusions' "β²(α−1)" is a
typo); a :class:`fsilib.warnings.ValidityWarning` is issued when β^{1/2}(α − 1) < 10.
"""
from __future__ import annotations

import warnings

import mpmath
import numpy as np

from .. import beam
from .._generated import boundary_layer as _g
from ..validation import check_choice, check_digits, check_int, check_real
from ..warnings import ValidityWarning
from .base import FluidKernels, FluidModel
from .potential import Potential

__all__ = ["Viscous", "VALIDITY_THRESHOLD", "CLOSURES"]

#: the closures of the history term: the paper's Eqs. (55)-(56), or with both walls' layers
#: (derivations.boundary_layer.two_wall_closure)
CLOSURES = ("paper", "two-wall")

#: β^{1/2}(α − 1) below which a ValidityWarning is issued (the layer is not thin compared with the gap)
VALIDITY_THRESHOLD = 10.0


def _check_s(s, digits):
    """s as a 1-d complex array (or object array of mpc), none on the branch cut (real, <= 0)."""
    what = "Laplace variable; the branch cut of sqrt(s) is the real axis s <= 0"
    if digits is None:
        try:
            arr = np.atleast_1d(np.asarray(s, dtype=complex))
        except (TypeError, ValueError):
            raise ValueError(f"s = {s!r} is not a complex number or array: s must be complex, "
                             f"not real and <= 0 ({what})") from None
        if arr.ndim != 1:
            raise ValueError(f"s has shape {arr.shape}: s must be a scalar or a 1-d array ({what})")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"s contains non-finite values: every s must be finite ({what})")
        bad = (arr.imag == 0) & (arr.real <= 0)
        if np.any(bad):
            raise ValueError(f"s = {arr[bad][0]!r} is on the branch cut: s must not be real and <= 0 ({what})")
        return arr
    arr = np.atleast_1d(np.asarray(s, dtype=object))
    if arr.ndim != 1:
        raise ValueError(f"s has shape {arr.shape}: s must be a scalar or a 1-d array ({what})")
    out = np.empty(arr.shape, dtype=object)
    for k, v in enumerate(arr):
        try:
            c = mpmath.mpc(v)
        except (TypeError, ValueError):
            raise ValueError(f"s = {v!r} is not a complex number: s must be complex ({what})") from None
        if not mpmath.isfinite(c):
            raise ValueError(f"s = {v!r} is not finite: every s must be finite ({what})")
        if c.imag == 0 and c.real <= 0:
            raise ValueError(f"s = {v!r} is on the branch cut: s must not be real and <= 0 ({what})")
        out[k] = c
    return out


class Viscous(FluidModel):
    """Viscous boundary-layer model (Eqs. 48–56): potential flow plus a laminar Stokes layer on the beam.

    Parameters
    ----------
    alpha : float or decimal string
        Confinement ratio R2/R1 (> 1), Eq. (16).
    gamma : float or decimal string
        Aspect ratio R1/L (> 0), Eq. (16).
    beta : float or decimal string
        Stokes number R1²ω_i/ν (> 0), Eq. (16). The model assumes β^{1/2}(α − 1) ≫ 1.
    closure : "paper" or "two-wall"
        The history term of Eqs. (55)–(56) as published (default), or with both walls' boundary
        layers (the factor ρ(α) of the module docstring; 1.5 at α = 2).

    Accepts decimal strings; with digits they are taken exactly (:mod:`fsilib.precision`).
    """

    name = "viscous"
    instantaneous = False
    #: the advisor's conditions of its domain (fsilib.advisor.conditions), and the domain in words
    assumptions = ("small", "incompressible", "thin_layer", "compressibility_small")
    domain = "beta^(1/2)(alpha-1) >> 1, Omega << 1, K << 1 (§3.2.3)"
    parameter_names = ("alpha", "gamma", "beta")
    option_names = ("closure",)
    swept_parameters = ("beta",)
    kernel_names = ("C_i", "C")
    #: the history term 2/√(πβt) of C_m^n (Eqs. 55-56) is infinite at t = 0
    kernels_singular_at_zero = ("C",)
    #: sharing one s-grid does not pay: measured (benchmarks/run.py part c, 200 W in [0.02, 10], N = 6,
    #: CPU, β = 1000) a sweep chunked at ratio 2 took 1.40 × the independent solves (58.8 s vs 42.0 s:
    #: the kernels are cheap, the 1.57× larger shared grids cost more in solves), hence every W on its own grid
    chunk_ratio = 1.0

    def __init__(self, alpha, gamma, beta, closure="paper"):
        self.alpha = check_real("alpha", alpha, lo=1, lo_open=True, what="confinement ratio R2/R1")
        self.gamma = check_real("gamma", gamma, lo=0, lo_open=True, what="aspect ratio R1/L")
        self.beta = check_real("beta", beta, lo=0, lo_open=True, what="Stokes number R1^2 omega_i/nu")
        self.closure = check_choice("closure", closure, CLOSURES)
        self._remember(alpha=alpha, gamma=gamma, beta=beta, **({} if closure == "paper" else {"closure": closure}))
        self.potential = Potential(alpha, gamma)
        self.validity = float(mpmath.sqrt(float(self.beta)) * (float(self.alpha) - 1))
        if self.validity < VALIDITY_THRESHOLD:
            warnings.warn(
                f"viscous boundary-layer model outside its domain: β^{{1/2}}(α−1) = {self.validity:.3g} "
                f"(beta = {self.beta!r}, alpha = {self.alpha!r}); the model assumes β^{{1/2}}(α−1) ≫ 1 "
                f"(a layer thin compared with the gap), warning below {VALIDITY_THRESHOLD:g}",
                ValidityWarning, stacklevel=2)

    def parameters(self) -> dict:
        return {"alpha": self.alpha, "gamma": self.gamma, "beta": self.beta}

    def options(self) -> dict:
        return {"closure": self.closure}

    def kernels_at_infinity(self, N, Q=None, digits=None):
        """(A, φ⁰): Ĉ → A as s → ∞ (the history term 2/√(βs) vanishes, Eqs. 55-56) and Ĉ_i = φ⁰ (Eq. 54),
        from the potential part's cached added mass."""
        return np.asarray(self.potential.added_mass(N, Q=Q, digits=digits)), beam.phi0(N, digits=digits)

    def static_C_i(self, N):
        """Ĉ_i = φ⁰ at every s (Eq. 54)."""
        return beam.phi0(N)

    def potential_part(self):
        """The potential flow outside the layer (:attr:`potential`)."""
        return self.potential

    def warn_validity(self, t_max, stacklevel=3):
        """The layer grown across the gap by t_max (:func:`fsilib.warnings.warn_viscous_layer_growth`)."""
        from ..warnings import warn_viscous_layer_growth

        return warn_viscous_layer_growth(self, t_max, stacklevel=stacklevel + 1)

    def time_kernel(self, name, t, m, n, N, Q=None, digits=None, method="dehoog", max_frequency=None,
                    order=None):
        """C_i^n(t) = φ_n⁰ δ(t) (Eq. 54) and C_m^n(t) = A_mn δ(t) + 2/√(πβt) (δ_mn + A_mn) (Eqs. 55-56), t > 0."""
        from ..kernels import KernelValues

        zeros = np.zeros(t.shape)
        if name == "C_i":
            return KernelValues(t, zeros, float(beam.phi0(N)[n - 1]), zeros, "closed form (Eqs. 47, 54)")
        a = float(np.real(self.potential.added_mass(N, Q=Q)[n - 1, m - 1]))
        if np.any(t == 0):
            raise ValueError("t contains 0: the viscous history term 2/sqrt(pi beta t) is singular at t = 0; every t must be > 0")
        regular = 2 / np.sqrt(np.pi * self.history_beta() * t) * ((1.0 if m == n else 0.0) + a)
        return KernelValues(t, regular, a, np.abs(regular) * 1e-15, "closed form (Eqs. 55-56)")

    def history_beta(self, digits=None):
        """The Stokes number of the history term 2/√(βs): β with the paper's closure (Eqs. 55–56),
        β/ρ(α)² with both walls' layers, ρ = (α³ + 1)/(α(α² − 1)) (1.5 at α = 2; generated from
        :func:`derivations.boundary_layer.two_wall_closure`). A float, or an mpf at ``digits``."""
        if digits is None:
            b = float(self.beta)
            return b if self.closure == "paper" else b / _g.two_wall_ratio_np(float(self.alpha)) ** 2
        with mpmath.workdps(digits):
            b = mpmath.mpf(self.beta)
            return b if self.closure == "paper" else b / _g.two_wall_ratio_mp(mpmath.mpf(self.alpha)) ** 2

    # ------------------------------------------------------------------ Laplace-domain kernels
    def added_mass(self, N, Q=None, digits=None):
        """A_mn = Σ_q φ_m^q φ_n^q c_q (Eq. 46): the potential part, from :class:`Potential`."""
        return self.potential.added_mass(N, Q=Q, digits=digits)

    def history_factor(self, s, digits=None):
        """2/√(βs) (Eqs. 53, 55–56), principal root, for an array of s (not on the cut)."""
        digits = None if digits is None else check_digits(digits)
        s = _check_s(s, digits)
        if digits is None:
            return _g.history_factor_np(self.history_beta(), s)
        with mpmath.workdps(digits):
            b = self.history_beta(digits)
            return np.array([_g.history_factor_mp(b, v) for v in s], dtype=object)

    def history_kernel(self, t, digits=None):
        """2/√(πβt), t > 0: the time-domain history kernel of Eqs. (53), (55)–(56)."""
        if digits is None:
            t = np.asarray(t, dtype=float)
            if not np.all(np.isfinite(t)) or np.any(t <= 0):
                raise ValueError(f"t = {t!r} is out of range: every t must be > 0 (time)")
            return _g.history_kernel_np(self.history_beta(), t)
        digits = check_digits(digits)
        with mpmath.workdps(digits):
            tt = [check_real("t", v, lo=0, lo_open=True, what="time") for v in np.atleast_1d(np.asarray(t, dtype=object))]
            b = self.history_beta(digits)
            return np.array([_g.history_kernel_mp(b, mpmath.mpf(v)) for v in tt], dtype=object)

    def kernels(self, s, N, Q=None, digits=None) -> FluidKernels:
        """Ĉ_i(s) (Eq. 54) and Ĉ(s) = A + (2/√(βs))(I + A) (Eqs. 55–56) on the array s.

        Parameters
        ----------
        s : complex or array of complex
            Laplace variables, not on the branch cut of √s (real s <= 0).
        N : int
            Number of beam modes.
        Q : int, optional
            Vertical fluid modes, passed to :meth:`Potential.added_mass` (chosen to a tolerance if None).
        digits : int, optional
            None (double precision) or decimal digits (>= 15).

        Returns
        -------
        FluidKernels
            ``C_i`` (len(s), N), ``C`` (len(s), N, N), symmetric; A is computed once (independent of s).
        """
        N = check_int("N", N, lo=1, what="number of beam modes")
        digits = None if digits is None else check_digits(digits)
        s = _check_s(s, digits)
        pk = self.potential.kernels(s[:1], N, Q=Q, digits=digits)   # one evaluation of A (s-independent)
        A = np.asarray(pk.C[0])
        phi0 = np.asarray(pk.C_i[0])
        if digits is None:
            A = A.real.astype(float) if np.iscomplexobj(A) else A.astype(float)
            A = (A + A.T) / 2          # A_mn = A_nm (Eq. 46); removes rounding asymmetry
            b = self.history_beta()
            h = _g.history_factor_np(b, s)
            C_diag = _g.C_diag_np(np.diag(A)[None, :], b, s[:, None])
            C = _g.C_offdiag_np(A[None, :, :], b, s[:, None, None])
            idx = np.arange(N)
            C[:, idx, idx] = C_diag
            C_i = np.broadcast_to(phi0.astype(complex), (s.size, N)).copy()
            tail = float(pk.tail_estimate) * float(np.max(np.abs(1 + h)))
        else:
            with mpmath.workdps(digits):
                b = self.history_beta(digits)
                C = np.empty((s.size, N, N), dtype=object)
                C_i = np.empty((s.size, N), dtype=object)
                hmax = 0
                for k, sk in enumerate(s):
                    hmax = max(hmax, abs(1 + _g.history_factor_mp(b, sk)))
                    for n in range(N):
                        C_i[k, n] = mpmath.mpc(phi0[n])
                        for m in range(N):
                            f = _g.C_diag_mp if m == n else _g.C_offdiag_mp
                            C[k, n, m] = mpmath.mpc(f(A[n, m], b, sk))
                tail = float(pk.tail_estimate) * float(hmax)
        return FluidKernels(C_i=C_i, C=C, Q=pk.Q, tail_estimate=tail,
                            settings={"beta": self.beta, "closure": self.closure,
                                      **dict(getattr(pk, "settings", {}) or {})})

    # ------------------------------------------------------------------ velocity kernel Q_m (Eq. 51)
    def _potential_factor(self, m, r, z, Q):
        """G_m(r, z) = Σ_{q=0}^{Q−1} φ_m^q c_q(r) cos(qπz) (Eq. 48; r, z broadcast arrays)."""
        proj = beam.projections(m, Q - 1)[m - 1]
        q = np.arange(Q)
        cq = np.asarray(self.potential.c_q(r[..., None], q), dtype=float)
        return np.sum(cq * proj * np.cos(np.pi * q * z[..., None]), axis=-1)

    def _field_args(self, m, r, z, theta, Q):
        m = check_int("m", m, lo=1, what="beam mode number")
        Q = check_int("Q", 200 if Q is None else Q, lo=1, what="number of vertical fluid modes, q = 0..Q-1")
        theta = check_real("theta", theta, what="azimuth")
        r = np.asarray(check_array_r(r, self.alpha), dtype=float)
        z = np.asarray(check_array_z(z), dtype=float)
        r, z = np.broadcast_arrays(r, z)
        return m, r, z, float(theta), Q

    def velocity_kernel(self, m, r, z, t, theta=np.pi / 2, Q=None):
        """Q_m(r, θ, z, t) of Eq. (51): azimuthal velocity for an impulse of ẍ_m (ẋ_m = u(t)).

        Q_m = [u(t) G_m(r, z)/r − erfc((r − 1)/2 · √(β/t)) (φ_m(z) + G_m(1, z))] sinθ, with
        G_m(r, z) = Σ_{q=0}^{Q−1} φ_m^q c_q(r) cos(qπz). The potential part carries c_q(r)/r, as
        u_θ = (1/r)∂φ/∂θ of Eq. (48) requires (Eq. 51 as printed drops the 1/r; equal at r = 1).

        Parameters
        ----------
        m : int
            Beam mode (>= 1).
        r, z : float or arrays (broadcast together)
            1 <= r <= alpha, 0 <= z <= 1 (z scaled by L, as in §4).
        t : float
            Time >= 0; t = 0 means the limit t → 0⁺ (the layer has zero thickness); Q_m = 0 for t < 0.
        theta : float
            Azimuth (default π/2, where sinθ = 1, as in Fig. 3).
        Q : int, optional
            Number of vertical fluid modes q = 0..Q−1 of the potential series (default 200; at r = 1
            the series converges like Q⁻², away from the wall exponentially).

        Returns
        -------
        array, shape broadcast(r, z)
        """
        return self.velocity_kernel_parts(m, r, z, t, theta=theta, Q=Q)["composite"]

    def velocity_kernel_parts(self, m, r, z, t, theta=np.pi / 2, Q=None):
        """The pieces of the matched solution (Eqs. 48–51) for an impulse of ẍ_m, as a dict of arrays.

        * ``outer``: the potential velocity u(t) G_m(r, z)/r · sinθ (Eq. 48);
        * ``inner``: the boundary-layer solution [G_m(1, z) − erfc(η/(2√t))(φ_m + G_m(1, z))] sinθ,
          η = β^{1/2}(r − 1) (Eq. 49 inverted);
        * ``common``: their common limit G_m(1, z) sinθ (counted twice, removed);
        * ``composite`` = outer + inner − common (Eq. 51 with the 1/r of Eq. 48).

        Arguments as for :meth:`velocity_kernel`.
        """
        m, r, z, theta, Q = self._field_args(m, r, z, theta, Q)
        t = check_real("t", t, what="time")
        if t < 0:
            zero = np.zeros(r.shape)
            return {"outer": zero, "inner": zero.copy(), "common": zero.copy(), "composite": zero.copy()}
        G_r = self._potential_factor(m, r, z, Q)
        G_1 = self._potential_factor(m, np.ones_like(r), z, Q)
        phi = beam.mode_shape(m, z)
        eta = np.sqrt(float(self.beta)) * (r - 1)
        if t == 0:
            e = np.where(eta > 0, 0.0, 1.0)
        else:
            e = _g.inner_factor_time_np(eta, t)
        sn = np.sin(theta)
        outer = sn * G_r / r
        inner = sn * (G_1 - e * (phi + G_1))
        common = sn * G_1
        return {"outer": outer, "inner": inner, "common": common, "composite": outer + inner - common}

    def velocity_kernel_laplace(self, m, r, z, s, theta=np.pi / 2, Q=None):
        """Q̂_m(r, θ, z, s) = [G_m(r, z)/(r s) − e^{−β^{1/2}(r−1)√s}/s · (φ_m(z) + G_m(1, z))] sinθ.

        The Laplace transform of :meth:`velocity_kernel` (Eqs. 49–51); s a complex scalar off the cut.
        """
        m, r, z, theta, Q = self._field_args(m, r, z, theta, Q)
        sv = _check_s(s, None)
        if sv.size != 1:
            raise ValueError(f"s has {sv.size} values: s must be a single complex number here")
        sv = sv[0]
        G_r = self._potential_factor(m, r, z, Q)
        G_1 = self._potential_factor(m, np.ones_like(r), z, Q)
        phi = beam.mode_shape(m, z)
        eta = np.sqrt(float(self.beta)) * (r - 1)
        return np.sin(theta) * (G_r / (r * sv) - _g.inner_factor_laplace_np(eta, sv) * (phi + G_1))


def check_array_r(r, alpha):
    from ..validation import check_array
    return check_array("r", r, lo=1, hi=float(alpha), what=f"radius, 1 <= r <= alpha = {float(alpha)}")


def check_array_z(z):
    from ..validation import check_array
    return check_array("z", z, lo=0, hi=1, what="height along the beam, scaled by L")
