"""Acoustic flow (paper §3.3, §4.4; Eqs. 35, 57–62): Laplace-domain kernels with memory.

ĉ_i(r, s) and ĉ_q(r, s) of Eq. (58) are generated from :mod:`derivations.acoustic` in exponentially
scaled I₁/K₁ form with κ_q(s) = √((Ωs)² + (qπγ)²) (k_q = iκ_q). The kernels are even functions of
κ (proved in the derivation), so the principal root is used for every s: Re κ ≥ 0 also for
Re s < 0 (Talbot contours) and on the imaginary axis, and no exponential grows.

Modal kernels (Eq. 62): Ĉ_i^n(s) = φ_n^0 ĉ_i(1, s), Ĉ_m^n(s) = Σ_q φ_m^q φ_n^q ĉ_q(1, s).
With ``Q=None`` the q-series is summed directly for q < Q₀(s) and the tail in closed form: for
q ≥ Q₀(s) (≥ 2|Ωs|/(πγ) at mpmath precision, ≥ 1.25|Ωs|/(πγ) in double:
:mod:`fsilib.fluids._acoustic_double`), ĉ_q(1, s) = 2 Σ_j g_j κ_q^{−j} (exponentially small reflections dropped)
with κ_q^{−j} = (γk)^{−j} Σ_i binom(−j/2, i) (Ωs/γ)^{2i} k^{−2i}, k = qπ, and the sums over q are
Hurwitz zeta values (as in :mod:`fsilib.fluids.potential`). Large |s|: ĉ_q(1, s) → +Δ_q/(Ωs)
(radiation) for qπγ ≪ |Ωs|, and the q-sum then reproduces Σ_q Δ_q φ_m^q φ_n^q /(Ωs) = δ_mn/(Ωs).
The poles lie on the imaginary s-axis only; an s on a pole raises ValueError.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np

from .. import _arb, beam
from .._generated import acoustic as _g
from .._generated import potential as _gp
from ..validation import check_array, check_digits, check_int, check_real
from . import _acoustic_double as _double
from . import _acoustic_poles as _poles
from ._acoustic_double import DIRECT_CAP  # noqa: F401  (re-exported: the double path's cap)
from ._qseries import binomial_tail_coefficients, closed_form_tail, cq1_static, g_coefficients, round_up, tail_leading
from .base import FluidKernels, FluidModel
from .potential import Potential

__all__ = ["Acoustic"]

#: double precision: kernels are computed for at most this many s at once (memory ~ S_BLOCK x 256
#: complex temporaries, ~100 MB)
S_BLOCK = 4096


def _check_s(s, digits):
    """s as a 1-d complex array (double) or object array of mpc; finite values only."""
    if digits is None:
        arr = np.atleast_1d(np.asarray(s, dtype=complex))
        if not np.all(np.isfinite(arr)):
            raise ValueError("s contains non-finite values: every s must be a finite complex number")
        return arr
    with mpmath.workdps(digits):
        arr = np.atleast_1d(np.asarray(s, dtype=object)).ravel()
        out = np.array([mpmath.mpc(v) for v in arr], dtype=object)
        for v in out:
            if not mpmath.isfinite(v):
                raise ValueError(f"s = {v} is not finite: every s must be a finite complex number")
        return out


#: high precision: the direct q-sum from the Hankel form of ĉ_q where |κ_q| is large and Arb's Bessel
#: functions elsewhere, Gram sum in Arb (fluids/_acoustic_arb.py); False: the generated kernel for
#: every q (the reference path of tests/test_high_precision.py)
FAST_QSUM = True

def _round_up(Q0):
    """Q₀ rounded up to m·2^e with 16 ≤ m < 32 (≤ 6 % more direct terms): samples of one band
    then share a few tail starts, hence the Hurwitz and coefficient tables of the closed-form tail
    (a fresh table at a new Q₀ cost ~0.2 s at 53 digits, measured, against ~0.05 s for the direct
    sum of 700 terms in :mod:`fsilib.fluids._acoustic_arb`)."""
    return int(round_up(Q0, 5))



class Acoustic(FluidModel):
    """Compressible (acoustic) flow in the annulus (paper §3.3, §4.4).

    Parameters
    ----------
    alpha : float or decimal string
        Confinement ratio R₂/R₁ > 1.
    gamma : float or decimal string
        Aspect ratio R₁/L > 0.
    Omega : float or decimal string
        Compressibility number Ω = R₁ω_i/c_f > 0 (Eq. 17).

    Accepts decimal strings; with digits they are taken exactly (:mod:`fsilib.precision`).
    """

    name = "acoustic"
    instantaneous = False
    #: the advisor's conditions of its domain (fsilib.advisor.conditions), and the domain in words
    assumptions = ("small", "inviscid")
    assumption_notes = {"inviscid": "the acoustic model assumes beta -> oo"}
    domain = "beta -> oo, K = O(M_a), K << 1 (§3.3)"
    parameter_names = ("alpha", "gamma", "Omega")
    swept_parameters = ("Omega",)
    kernel_names = ("c_i", "C_i", "C")
    #: the kernels have infinitely many poles on the imaginary axis (Talbot refuses them)
    singularities = "imaginary-axis-infinite"
    #: measured (benchmarks/run.py part c, 200 W in [0.02, 10], N = 6, CPU, Ω = 1): a sweep chunked at
    #: ratio 2 took 0.19 × the independent solves (160.6 s vs 841.3 s)
    chunk_ratio = 2.0
    #: the inversion's accuracy is limited by its frequency coverage, not by the digits (__main__)
    slow_at_digits = True

    def __init__(self, alpha, gamma, Omega):
        self.alpha = check_real("alpha", alpha, lo=1, lo_open=True, what="confinement ratio R2/R1")
        self.gamma = check_real("gamma", gamma, lo=0, lo_open=True, what="aspect ratio R1/L")
        self.Omega = check_real("Omega", Omega, lo=0, lo_open=True, what="compressibility number R1 omega_i/c_f")
        self._remember(alpha=alpha, gamma=gamma, Omega=Omega)
        self._potential = Potential(alpha, gamma)

    def parameters(self):
        return {"alpha": self.alpha, "gamma": self.gamma, "Omega": self.Omega}

    def kernels_at_infinity(self, N, Q=None, digits=None):
        """(0, 0): Ĉ ~ 1/(Ωs) → 0 and ĉ_i ~ −1/(Ωs) → 0 (module docstring)."""
        zero = 0.0 if digits is None else mpmath.mpf(0)
        dtype = object if digits else float
        return np.full((N, N), zero, dtype=dtype), np.full(N, zero, dtype=dtype)

    def potential_part(self):
        """The potential flow of the same annulus (its q-series tail start sets Q0)."""
        return self._potential

    def estimate_reach(self, coverage):
        """1.5 μ₊/Ω within 4 to 8 × coverage, μ₊/Ω the second radial band onset of the annulus
        resonances above the coverage; 4 × where no band starts within 8 ×
        (:func:`fsilib.fluids._acoustic_poles.estimate_reach`)."""
        return _poles.estimate_reach(self.alpha, self.Omega, coverage)

    def time_kernel(self, name, t, m, n, N, Q=None, digits=None, method="dehoog", max_frequency=None,
                    order=None):
        """c_i(t) (Eq. 61), C_i^n(t) and C_m^n(t) (Eq. 62) by inversion (:mod:`fsilib.kernels`)."""
        from ..kernels import _acoustic_time_kernel

        return _acoustic_time_kernel(self, name, t, m, n, N, Q, digits, method, max_frequency, order)

    # ------------------------------------------------------------------ pole detection
    def _check_poles(self, s, q, digits):
        """ValueError if some κ_q(s) (s on the imaginary axis) makes the common denominator vanish."""
        if digits is None:
            on_axis = np.abs(s.real) <= 1e-14 * np.abs(s)
            if not np.any(on_axis):
                return
            ss = s[on_axis][:, None]
            kap = np.sqrt((float(self.Omega) * ss) ** 2 + (q[None, :] * np.pi * float(self.gamma)) ** 2)
            ok = kap != 0
            t1, t2 = _g.denominator_terms_np(np.where(ok, kap, 1.0), float(self.alpha))
            bad = ok & (np.abs(t1 + t2) <= 1e-13 * (np.abs(t1) + np.abs(t2)))
            if np.any(bad):
                i, j = np.argwhere(bad)[0]
                raise ValueError(f"s = {complex(ss[i, 0])!r} is a pole of the acoustic kernel (q = {int(q[j])}): "
                                 "s must not be a resonance on the imaginary axis")
            return
        for sv in s:
            if abs(sv.real) > mpmath.mpf(10) ** (-mpmath.mp.dps + 2) * abs(sv):
                continue
            for qv in q:
                kap = mpmath.sqrt((self.Omega * sv) ** 2 + (int(qv) * mpmath.pi * self.gamma) ** 2)
                if kap == 0:
                    continue
                t1, t2 = _g.denominator_terms_mp(kap, mpmath.mpf(self.alpha))
                if abs(t1 + t2) <= mpmath.mpf(10) ** (-mpmath.mp.dps + 3) * (abs(t1) + abs(t2)):
                    raise ValueError(f"s = {sv} is a pole of the acoustic kernel (q = {int(qv)}): "
                                     "s must not be a resonance on the imaginary axis")

    def _r(self, r, digits):
        if digits is None:
            return check_array("r", r, lo=1, hi=float(self.alpha), what="radius, 1 <= r <= alpha")
        check_array("r", np.asarray(np.asarray(r, dtype=object), dtype=float), lo=1,
                    hi=float(self.alpha) * (1 + 1e-15), what="radius, 1 <= r <= alpha")
        return np.asarray(r, dtype=object)

    # ------------------------------------------------------------------ scalar kernels (Eq. 58)
    def c_i(self, r, s, digits=None):
        """ĉ_i(r, s) of Eq. (58): ĉ_i'(1) = ĉ_i'(α) = 1, κ = Ωs; ĉ_i(r, 0) = r (potential limit).

        r (1 ≤ r ≤ α) and s broadcast; returns complex array (or object array of mpc).
        """
        digits = None if digits is None else check_digits(digits)
        scalar = np.ndim(r) == 0 and np.ndim(s) == 0
        if digits is None:
            sv = _check_s(s, None).reshape(np.shape(s))
            rr = self._r(r, None)
            rr, sv = np.broadcast_arrays(rr, sv)
            self._check_poles(sv.ravel(), np.array([0]), None)
            zero = sv == 0
            out = np.empty(rr.shape, dtype=complex)
            out[zero] = rr[zero]
            out[~zero] = _g.ci_np(rr[~zero], sv[~zero], float(self.alpha), float(self.Omega))
            return out[()] if scalar else out
        with mpmath.workdps(digits):
            sv = _check_s(s, digits).reshape(np.shape(s))
            rr, sv = np.broadcast_arrays(self._r(r, digits), sv)
            self._check_poles(sv.ravel(), np.array([0]), digits)
            out = np.empty(rr.shape, dtype=object)
            a, Om = mpmath.mpf(self.alpha), mpmath.mpf(self.Omega)
            for idx in np.ndindex(rr.shape):
                rv = mpmath.mpf(rr[idx])
                out[idx] = mpmath.mpc(rv) if sv[idx] == 0 else _g.ci_mp(rv, sv[idx], a, Om)
            return out[()] if scalar else out

    def c_q(self, r, s, q, digits=None):
        """ĉ_q(r, s) of Eq. (58): ĉ_q'(1) = −Δ_q, ĉ_q'(α) = 0, κ_q = √((Ωs)² + (qπγ)²).

        r, s and q (integers ≥ 0) broadcast. At s = 0 this is the potential c_q(r) (Eqs. 44–45).
        """
        digits = None if digits is None else check_digits(digits)
        scalar = np.ndim(r) == 0 and np.ndim(s) == 0 and np.ndim(q) == 0
        qq = np.asarray(q)
        if qq.dtype == object or not np.issubdtype(qq.dtype, np.integer):
            qq = np.vectorize(lambda v: check_int("q", v, lo=0, what="vertical fluid mode"), otypes=[np.int64])(qq)
        if np.any(qq < 0):
            raise ValueError(f"q = {int(qq[qq < 0].flat[0])} is out of range: q must be an integer >= 0")
        if digits is None:
            sv = _check_s(s, None).reshape(np.shape(s))
            rr, sv, qq = np.broadcast_arrays(self._r(r, None), sv, qq)
            self._check_poles(np.unique(sv.ravel()), np.unique(qq.ravel()), None)
            zero = (sv == 0) & (qq == 0)
            out = np.empty(rr.shape, dtype=complex)
            out[zero] = _gp.c0_np(rr[zero], float(self.alpha))
            out[~zero] = _g.cq_np(rr[~zero], sv[~zero], qq[~zero], float(self.alpha), float(self.gamma), float(self.Omega))
            return out[()] if scalar else out
        with mpmath.workdps(digits):
            sv = _check_s(s, digits).reshape(np.shape(s))
            rr, sv, qq = np.broadcast_arrays(self._r(r, digits), sv, qq)
            self._check_poles(sv.ravel(), np.unique(qq.ravel()), digits)
            a, g, Om = mpmath.mpf(self.alpha), mpmath.mpf(self.gamma), mpmath.mpf(self.Omega)
            out = np.empty(rr.shape, dtype=object)
            for idx in np.ndindex(rr.shape):
                rv, qv = mpmath.mpf(rr[idx]), int(qq[idx])
                if sv[idx] == 0 and qv == 0:
                    out[idx] = mpmath.mpc(_gp.c0_mp(rv, a))
                else:
                    out[idx] = _g.cq_mp(rv, sv[idx], qv, a, g, Om)
            return out[()] if scalar else out

    # ------------------------------------------------------------------ modal kernels (Eq. 62)
    def tail_start(self, s, N, digits=None):
        """Q₀(s) ≥ 2|Ωs|/(πγ): first q of the closed-form tail at mpmath precision (array over s, integers;
        the double path's start is :func:`fsilib.fluids._acoustic_double.tail_start`)."""
        base = self._potential.tail_start(N, digits)
        base = int(math.ceil(base / 0.8))
        need = np.array([2 * abs(complex(v)) * float(self.Omega) / (math.pi * float(self.gamma)) for v in np.ravel(s)])
        return np.maximum(base, np.ceil(need).astype(int) + 1), base

    def _tail_orders(self, Q0, smax, N, D):
        """(J beam terms, Jg Hankel terms, I binomial terms) for the tail from Q₀ at |s| ≤ smax."""
        eps = 10.0 ** (-D)
        lam_N = float(beam.eigenvalue(N))
        k0 = Q0 * math.pi
        J = max(2, int(math.ceil(math.log(eps / 100) / (4 * math.log(lam_N / k0)))) + 1)
        ratio = (float(self.Omega) * smax / (float(self.gamma) * k0)) ** 2
        I = 1 if ratio == 0 else max(1, int(math.ceil(math.log(eps / 100) / math.log(ratio))) + 1)
        kap0 = float(self.gamma) * k0 * math.sqrt(max(1 - ratio, 0.5))
        g = g_coefficients(D + 10)
        Jg = len(g)
        for j, gj in enumerate(g):
            if abs(float(gj)) / kap0 ** (j + 1) < eps / 1000:
                Jg = j + 1
                break
        return J, Jg, I

    def kernels(self, s, N, Q=None, digits=None) -> FluidKernels:
        """Ĉ_i^n(s) = φ_n^0 ĉ_i(1, s) and Ĉ_m^n(s) = Σ_q φ_m^q φ_n^q ĉ_q(1, s) (Eq. 62).

        Parameters
        ----------
        s : complex array
            Laplace variables (any half-plane; not on a pole of the imaginary axis).
        N : int
            Number of beam modes.
        Q : int, optional
            None: direct sum for q < Q₀(s) plus the closed-form tail (to working precision);
            an integer: the truncated sum q = 0..Q−1 for every s (no tail).
        digits : int, optional
            None (double) or decimal digits for mpmath.

        Returns
        -------
        FluidKernels with ``Q`` the largest number of directly summed modes over s and
        ``tail_estimate`` the estimated error of the tail (or, with an integer Q, the size of the
        leading-order omitted tail of the potential limit).
        """
        N = check_int("N", N, lo=1, what="number of beam modes")
        digits = None if digits is None else check_digits(digits)
        s = _check_s(s, digits)
        if Q is not None:
            Q = check_int("Q", Q, lo=1, what="number of vertical fluid modes q = 0..Q-1")
        if digits is None:
            if s.size <= S_BLOCK:
                return self._kernels_np(s, N, Q)
            # blocks of s: the (s, q) grids of the direct sum stay ~S_BLOCK x 256 (memory: a
            # 200 000-sample grid in one piece took 24 GB and was killed)
            parts = [self._kernels_np(s[i:i + S_BLOCK], N, Q) for i in range(0, s.size, S_BLOCK)]
            settings = dict(parts[0].settings)
            if "direct_cap_used" in settings:
                settings["direct_cap_used"] = any(p.settings["direct_cap_used"] for p in parts)
            return FluidKernels(C_i=np.concatenate([p.C_i for p in parts]), C=np.concatenate([p.C for p in parts]),
                                Q=max(p.Q for p in parts), tail_estimate=max(p.tail_estimate for p in parts),
                                settings=settings)
        with mpmath.workdps(digits):
            return self._kernels_mp(s, N, Q, digits)

    def _direct_np(self, s, N, Q):
        """Σ_{q<Q} φ_m^q φ_n^q ĉ_q(1, s) for all s (double; :func:`fsilib.fluids._acoustic_double.direct`)."""
        return _double.direct(self, s, N, Q)

    def _cq1_np(self, s, q):
        """ĉ_q(1, s) on the grid s × q (double; :func:`fsilib.fluids._acoustic_double.cq1`)."""
        return _double.cq1(self, s, q)

    def _kernels_np(self, s, N, Q):
        return _double.kernels(self, s, N, Q)

    def _kernels_mp(self, s, N, Q, D):
        a, gm, Om = mpmath.mpf(self.alpha), mpmath.mpf(self.gamma), mpmath.mpf(self.Omega)
        self._check_poles(s, np.array([0]), D)
        phi0 = beam.phi0(N, D)
        C_i = np.empty((s.size, N), dtype=object)
        C = np.empty((s.size, N, N), dtype=object)
        Qused, est = 0, 0.0
        fast = FAST_QSUM and _arb.AVAILABLE
        for k, sv in enumerate(s):
            ci1 = mpmath.mpc(1) if sv == 0 else _g.ci1_mp(sv, a, Om)
            C_i[k] = [p * ci1 for p in phi0]
            if Q is None:
                Q0s, _ = self.tail_start([sv], N, D)
                Q0 = int(Q0s[0])
                if fast and sv != 0:
                    Q0 = _round_up(Q0)
            else:
                Q0 = Q
            Qused = max(Qused, Q0)
            qs = np.arange(Q0)
            self._check_poles([sv], qs, D)
            if not (fast and sv != 0):   # the fast path keeps its own table (QSum)
                P, P_rows = self._projections_mp(N, Q0, D)
            if sv == 0:
                c = cq1_static(self.alpha, self.gamma, Q0, D)
                A = (P * c[None, :]).dot(P.T)
            elif fast:   # Hankel form / Arb Bessel, Arb Gram (fluids/_acoustic_arb.py)
                A = self._qsum(N, mpmath.mp.prec).gram(sv, Q0)
            else:
                c = [_g.cq1_mp(sv, int(q), a, gm, Om) for q in qs]
                if P_rows is not None:   # Σ_q φ_m^q φ_n^q c_q in Arb (radius checked), ~70x faster
                    A = _arb.gram(P_rows, c)
                else:
                    A = (P * np.array(c, dtype=object)[None, :]).dot(P.T)
            if Q is None:
                with mpmath.workdps(D + 10):
                    T = self._tail_mp(sv, N, Q0, D, worst_case=fast)
                A = A + T
                est = max(est, math.sqrt(Q0) * 10.0 ** (-D) * float(max(abs(v) for v in A.ravel())))
            C[k] = A
        if Q is not None:
            est = tail_leading(N, Q, self.gamma)
        return FluidKernels(C_i=C_i, C=C, Q=Qused, tail_estimate=est,
                            settings={**self.parameters(), "tail": Q is None})

    def _qsum(self, N, prec):
        """The cached :class:`fsilib.fluids._acoustic_arb.QSum` for N modes at ``prec`` bits."""
        cache = self.__dict__.setdefault("_qsums", {})
        if (N, prec) not in cache:
            from ._acoustic_arb import QSum

            cache[(N, prec)] = QSum(self, N, prec)
        return cache[(N, prec)]

    def _projections_mp(self, N, Q0, D):
        """φ_m^q (q < Q₀) at D digits, sliced from a cached table (each column is computed on its own,
        so a slice equals ``beam.projections(N, Q₀ − 1, D)``), and its rows as exact Arb balls."""
        cache = self.__dict__.setdefault("_proj_mp", {})
        have = cache.get((N, D))
        if have is None or have[0] < Q0:
            cap = max(Q0, 2 * have[0] if have else 64)
            table = beam.projections(N, cap - 1, D)
            have = (cap, table, _arb.arb_rows(table) if _arb.AVAILABLE else None)
            cache[(N, D)] = have
        rows = None if have[2] is None else [r[:Q0] for r in have[2]]
        return have[1][:, :Q0], rows

    def _tail_mp(self, sv, N, Q0, D, worst_case=False):
        """Closed-form tail Σ_{q≥Q₀} at one s, current precision; returns object array (N, N).

        ``worst_case``: the orders (J, Jg, I) for the largest |s| this Q₀ admits,
        |Ωs| ≤ (Q₀ − 1)πγ/2, instead of this s: a function of Q₀ alone, so that samples sharing
        Q₀ (see :func:`_round_up`) share the cached Hurwitz and coefficient tables (more terms
        than this s needs: the tail is only more accurate).
        """
        smax = abs(complex(sv))
        if worst_case:
            smax = max(smax, (Q0 - 1) * math.pi * float(self.gamma) / (2 * float(self.Omega)))
        J, Jg, I = self._tail_orders(Q0, smax, N, D)
        G = binomial_tail_coefficients((self.Omega * sv / self.gamma) ** 2, g_coefficients(mpmath.mp.dps), self.gamma,
                                       Jg, I, Jg + 2 * I + 1)
        cache = self.__dict__.setdefault("_parts_mp", {})
        key = (N, mpmath.mp.dps, J)
        if key not in cache:   # the same arrays every call (fsilib._arb caches their Arb matrices by id)
            cache[key] = beam.projection_parts(N, digits=mpmath.mp.dps).coefficients(J)
        aco, bco = cache[key]
        return closed_form_tail(G, Q0, aco, bco)

    # ------------------------------------------------------------------ reflections (time domain)
    # The reflection expansion of derivations.acoustic (step 6): used by fsilib.kernels for the
    # singular part of c_i(t) and C_m^n(t) at the wave fronts. Kept apart from the kernels above.
    def _front_blocks(self, digits):
        """Series coefficients (u = 1/κ, u^0..u^P) of g, ρ, b, x as lists (float or mpf)."""
        if digits is None:
            return [list(map(float, c)) for c in _g.reflection_series_np(float(self.alpha))]
        with mpmath.workdps(digits):
            return [[mpmath.mpf(v) for v in c] for c in _g.reflection_series_mp(mpmath.mpf(self.alpha))]

    @staticmethod
    def _piece_from_blocks(j, kind, g, rho, b, x, mul, one):
        """P_j from (g, ρ, b, x) with the product ``mul``: the combination of derivations.acoustic step 6."""
        if j == 0:
            return g if kind == "c_q" else [-v for v in g]
        k = j if kind == "c_q" else j // 2
        odd = kind == "c_i" and j % 2 == 1
        rk = one
        for _ in range(k if odd else k - 1):
            rk = mul(rk, rho)
        if odd:                                     # x ρ^k: the wave sent by the outer wall
            return mul(x, rk)
        tail = [u + v for u, v in zip(mul(g, rho), b)]
        out = mul(rk, tail)                         # ρ^{k−1}(gρ + b)
        return out if kind == "c_q" else [-v for v in out]

    def front_series(self, kind, J, digits=None):
        """Large-κ coefficients of the reflection pieces P_0..P_J (derivations.acoustic, step 6).

        ``kind="c_i"``: ĉ_i(1, s) = Σ_j e^{−jκ(α−1)} P_j(κ), κ = Ωs, fronts at t_j = j(α−1)Ω;
        ``kind="c_q"``: ĉ_q(1, s) = Δ_q Σ_k e^{−2kκ_q(α−1)} P_k(κ_q), fronts at t_k = 2k(α−1)Ω.
        Returns an array (J+1, P+1): row j holds f_{j,p}, P_j(κ) = Σ_p f_{j,p} κ^{−p} + O(κ^{−P−1})
        (the exponentially small "hidden" fronts of the I₁ functions dropped). f_{j,0} = 0, and
        f_{j,1} is the size of the jump at t_j times Ω (Eq. 61: c_i(0⁺) = −1/Ω).
        """
        if kind not in ("c_i", "c_q"):
            raise ValueError(f"kind = {kind!r} is not valid: kind must be 'c_i' or 'c_q'")
        J = check_int("J", J, lo=0, what="number of reflections")
        digits = None if digits is None else check_digits(digits)
        with mpmath.workdps(digits or 15):
            g, rho, b, x = self._front_blocks(digits)
            P = len(g) - 1
            zero = 0.0 if digits is None else mpmath.mpf(0)
            one = [zero + 1] + [zero] * P

            def mul(u, v):
                return [sum((u[i] * v[n - i] for i in range(n + 1)), zero) for n in range(P + 1)]

            rows = [self._piece_from_blocks(j, kind, g, rho, b, x, mul, one) for j in range(J + 1)]
            return np.array(rows, dtype=float if digits is None else object)

    def reflection_pieces(self, s, kind, J, q=0):
        """The pieces of the reflection expansion at s (double precision), exponential factors included.

        Returns an array (len(s), J+1) whose row sums tend to ĉ_i(1, s) (``kind="c_i"``) or ĉ_q(1, s)
        (``kind="c_q"``, vertical mode q) as J → ∞ where |ρ e^{−2κ(α−1)}| < 1 (Re s large enough);
        used to check the decomposition in the Laplace domain.
        """
        if kind not in ("c_i", "c_q"):
            raise ValueError(f"kind = {kind!r} is not valid: kind must be 'c_i' or 'c_q'")
        J = check_int("J", J, lo=0, what="number of reflections")
        q = check_int("q", q, lo=0, what="vertical fluid mode")
        if kind == "c_i" and q != 0:
            raise ValueError(f"q = {q} is not valid for kind 'c_i': the imposed motion has q = 0 only")
        s = _check_s(s, None)
        kap = np.sqrt((float(self.Omega) * s) ** 2 + (q * math.pi * float(self.gamma)) ** 2)
        g, rho, b, x = _g.reflection_blocks_np(kap, float(self.alpha))
        one = np.ones_like(kap)
        out = np.empty((s.size, J + 1), dtype=complex)
        step = np.exp(-kap * (float(self.alpha) - 1) * (1 if kind == "c_i" else 2))
        mul = lambda u, v: u * v  # noqa: E731
        delta = 1.0 if q == 0 else 2.0
        for j in range(J + 1):
            out[:, j] = self._piece_from_blocks(j, kind, g, rho, b, x, mul, one) * step ** j
        return out if kind == "c_i" else delta * out

    # ------------------------------------------------------------------ pressure kernels (Eq. 60)
    def pressure_kernel(self, r, theta, z, s, m, Q=200):
        """K̂_m(r, θ, z, s) = Σ_{q<Q} φ_m^q ĉ_q(r, s) cos(qπz) cos θ (Eq. 60, Laplace domain); m = 0 gives
        K̂_i(r, θ, s) = −ĉ_i(r, s) cos θ. Double precision; r, z broadcast, s scalar."""
        m = check_int("m", m, lo=0, what="beam mode (0: imposed motion)")
        Q = check_int("Q", Q, lo=1, what="number of vertical fluid modes")
        r = self._r(r, None)
        z = check_array("z", z, lo=0, hi=1)
        r, z = np.broadcast_arrays(r, z)
        sv = complex(_check_s(s, None)[0])
        if m == 0:
            return -self.c_i(r, sv) * np.cos(theta)
        proj = beam.projections(m, Q - 1)[m - 1]
        out = np.zeros(r.shape, dtype=complex)
        for q in range(Q):
            out += proj[q] * self.c_q(r, sv, q) * np.cos(q * np.pi * z)
        return out * np.cos(theta)
