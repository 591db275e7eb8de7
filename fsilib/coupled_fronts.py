"""Acoustic tip displacement with the coupled wave fronts subtracted before the Laplace inversion.

The acoustic transform has undamped poles at every frequency, so a Fourier-series inversion of it
converges only algebraically in its frequency coverage (the time function has fronts: singular
points at the arrival times of the reflected waves). Here the large-s expansion of the coupled
transform, with the delays kept as formal factors,

    F(s) = φ(1)ᵀ [s²(I + M Ĉ(s)) + K]⁻¹ (M Ĉ_i(s) − φ⁰) / (s² + 1)
         ≈ Σ_j e^{−j u s} Σ_h a_{j,h} s^{−h/2},      u = (α − 1)Ω,

is formed from the kernels' front expansions (:func:`fsilib.kernels.acoustic_fronts`: Ĉ to s^{−6}
with the half-integer powers of the high vertical modes, ĉ_i to s^{−8}) by truncated products of
two-variable series (delay index j, half-power h): [I + X]⁻¹ = Σ (−X)^m with X = M Ĉ + K s^{−2}.
Its inverse is closed form (shifted powers), and only the remainder, which decays like s^{−10.5}
on the Bromwich line (the first term the kernel expansions omit), is inverted numerically.

Double precision or mpmath digits; read-only use of :mod:`fsilib.coupling`, :mod:`fsilib.kernels`,
:mod:`fsilib.laplace`.

Limits (measured, docs/acoustic_reference.md): the expansion contains K s^{−2} = diag(ω_n²) s^{−2},
so the remainder is small only for |s| ≫ ω_N (N = 2 was run at 24 and 36 ω_N; N = 6 of W = 0.6,
ω_6 = 179, is out of reach at high precision); the coefficients of late fronts grow with the number of reflection paths
(3.9e7 at j u = 61), which in double aliases back at e^{−2aT} ≈ 1e-13 unless the far fronts are
dropped (``t_near``), leaving ~1e-10 in the small-t bands. N = 1, α = 1.6, γ = 0.25, Ω = 0.7,
W = 0.6, M = 0.15: the 30-digit sine-shock maxima from coverage 100 and 160 agree to 33 digits.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np

from . import _arb, beam
from .coupling import ModalSystem
from .kernels import acoustic_fronts, front_powers

__all__ = ["CoupledFronts", "shock_acceleration_max", "shock_displacement_max"]

#: orders of the kernel expansions used (the largest the derivation prints): Ĉ to s^{−6}, ĉ_i to s^{−8}
ORDER_C, ORDER_CI = 10, 8
#: the decaying basis (s + σ)^{−ν} that stands for s^{−ν} (no singularity at s = 0 in the remainder)
SIGMA = 1.0


class CoupledFronts:
    """Singular part of the unit-sine-piece tip displacement transform at every front up to ``t_cut``.

    Parameters: an Acoustic fluid, N beam modes, W, M, t_cut (fronts j·u ≤ t_cut kept), digits
    (None: double). ``h_max``: half-powers kept in F (default 20: through s^{−10}, complete since
    the kernels' first omitted terms give s^{−10.5}). ``t_near``: beyond it only h ≤ ``far_h``.
    """

    def __init__(self, fluid, N, W, M, t_cut, digits=None, h_max=20, t_near=None, far_h=10):
        self.fluid, self.N, self.digits, self.h_max = fluid, N, digits, h_max
        self.t_near, self.far_h = t_near, far_h
        self.system = ModalSystem(fluid, N, W, M, digits=digits)
        mp = digits is not None
        with mpmath.workdps(digits or 15):
            self.u = (mpmath.mpf(fluid.alpha) - 1) * mpmath.mpf(fluid.Omega) if mp else \
                (float(fluid.alpha) - 1) * float(fluid.Omega)
            self.J = int(math.floor(float(t_cut) / float(self.u) + 1e-9))
            self.coef = self._expansion()
            if t_near is not None:   # fronts beyond t_near: only their leading powers (their high-order
                # coefficients grow like the number of reflection paths, ~4e7 at j u = 61)
                for j in range(self.J + 1):
                    if j * float(self.u) > t_near:
                        self.coef[j, far_h + 1:] = 0
            self._basis()

    # ---------------------------------------------------------------- formal series (j, h)
    def _zeros(self, shape=()):
        mp = self.digits is not None
        z = np.zeros((self.J + 1, self.h_max + 1) + shape, dtype=object if mp else float)
        if mp:
            z[...] = mpmath.mpf(0)
        return z

    def _mul(self, A, B):
        """Truncated product of two series (matrix @ matrix or matrix @ vector entries), as slice
        updates: out[j1 + j, h1 + h] += A[j1, h1] B[j, h] for every nonzero A[j1, h1]."""
        out = self._zeros(self._prod_shape(A.shape[2:], B.shape[2:]))
        J, H = self.J, self.h_max
        if self.digits is not None and _arb.AVAILABLE:
            return self._mul_arb(A, B, out)
        for j1 in range(A.shape[0]):
            for h1 in range(A.shape[1]):
                a = A[j1, h1]
                if not np.any(a != 0):
                    continue
                blk = B[:J + 1 - j1, :H + 1 - h1]
                dst = out[j1:, h1:]
                for n in range(a.shape[0]):
                    for k in range(a.shape[1]):
                        if a[n, k] != 0:
                            dst[:, :, n] = dst[:, :, n] + blk[:, :, k] * a[n, k]   # array first: mpf * ndarray would convert the array
        return out

    def _mul_arb(self, A, B, out):
        """_mul at high precision: each entry a bivariate polynomial in (e^{−us}, s^{−1/2}) packed into
        one Arb polynomial (index j·(2H+1) + h: no carry from h into j), multiplied by Arb."""
        J, H = self.J, self.h_max
        stride = 2 * H + 1
        fl = _arb._flint
        vec = B.ndim == 3
        Bm = B[..., None] if vec else B
        om = out[..., None] if vec else out
        with fl.ctx.workprec(mpmath.mp.prec + 64):
            def pack(S):
                c = [fl.arb(0)] * ((J + 1) * stride)
                for j in range(S.shape[0]):
                    for h in range(S.shape[1]):
                        if S[j, h] != 0:
                            c[j * stride + h] = _arb._arb_of(S[j, h])
                return fl.arb_poly(c)
            PA = {(n, k): pack(A[:, :, n, k]) for n in range(A.shape[2]) for k in range(A.shape[3])}
            PB = {(k, m): pack(Bm[:, :, k, m]) for k in range(Bm.shape[2]) for m in range(Bm.shape[3])}
            for n in range(A.shape[2]):
                for m in range(Bm.shape[3]):
                    acc = fl.arb_poly(0)
                    for k in range(A.shape[3]):
                        acc = acc + PA[(n, k)] * PB[(k, m)]
                    coeffs = acc.coeffs()
                    for j in range(J + 1):
                        for h in range(H + 1):
                            i = j * stride + h
                            if i < len(coeffs):
                                om[j, h, n, m] = _arb._mpf_of(coeffs[i])
        return out

    @staticmethod
    def _prod_shape(a, b):
        if len(a) == 2 and len(b) == 2:
            return (a[0], b[1])
        if len(a) == 2 and len(b) == 1:
            return (a[0],)
        if len(a) == 1 and len(b) == 0:
            return a
        return ()

    def _expansion(self):
        """a_{j,h}: coefficients of e^{−j u s} s^{−h/2} of F(s) (tip displacement, unit sine piece)."""
        fl, N, mp = self.fluid, self.N, self.digits is not None
        D = self.digits
        one = mpmath.mpf(1) if mp else 1.0
        t_max = float(self.J * float(self.u)) / 4 + 1e-9   # acoustic_fronts keeps fronts to 4·t_max
        powers = front_powers("C", ORDER_C)
        C = self._zeros((N, N))
        for m in range(1, N + 1):
            for n in range(1, N + 1):
                for tj, d in acoustic_fronts(fl, "C", t_max, m=m, n=n, order=ORDER_C, digits=D):
                    j = int(round(float(tj) / float(self.u)))
                    if j > self.J:
                        continue
                    for nu, dv in zip(powers, d):
                        h = int(round(2 * nu))
                        if h <= self.h_max:
                            C[j, h, n - 1, m - 1] = C[j, h, n - 1, m - 1] + dv   # row n, column m
        ci = self._zeros()
        for tj, d in acoustic_fronts(fl, "c_i", t_max, order=ORDER_CI, digits=D):
            j = int(round(float(tj) / float(self.u)))
            if j > self.J:
                continue
            for p, dv in enumerate(d, start=1):
                if 2 * p <= self.h_max:
                    ci[j, 2 * p] = ci[j, 2 * p] + dv
        Mr = mpmath.mpf(self.system.M) if mp else float(self.system.M)
        phi0 = beam.phi0(N, digits=D)
        omega2 = [w * w for w in self.system.omega]
        X = C * Mr
        for n in range(N):
            X[0, 4, n, n] = X[0, 4, n, n] + omega2[n]
        r = self._zeros((N,))
        for j in range(self.J + 1):
            for h in range(self.h_max + 1):
                if ci[j, h] != 0:
                    r[j, h] = np.array([Mr * ci[j, h] * phi0[n] for n in range(N)], dtype=r.dtype)
        r[0, 0] = r[0, 0] - np.asarray(phi0, dtype=r.dtype)
        # Y r = Σ_m (−X)^m r; X starts at s^{−1} (h = 2), so m ≤ h_max / 2
        term, Yr = r.copy(), r.copy()
        for _ in range(self.h_max // 2):
            term = -self._mul(X, term)
            Yr = Yr + term
        tip = np.array([beam.mode_shape(n, 1.0, digits=D) for n in range(1, N + 1)], dtype=Yr.dtype)
        a0 = self._zeros()
        for j in range(self.J + 1):
            for h in range(self.h_max + 1):
                a0[j, h] = np.dot(Yr[j, h], tip)
        # times s^{−2} (the system's s²) and 1/(s² + 1) = Σ_l (−1)^l s^{−2−2l}
        a = self._zeros()
        for j in range(self.J + 1):
            for h in range(self.h_max + 1):
                if a0[j, h] == 0:
                    continue
                l, sign = 0, one
                while h + 8 + 4 * l <= self.h_max:
                    a[j, h + 8 + 4 * l] = a[j, h + 8 + 4 * l] + sign * a0[j, h]
                    l, sign = l + 1, -sign
        return a

    # ---------------------------------------------------------------- decaying basis and evaluation
    def _basis(self):
        """Per front j and parity of h: e_i with Σ e_i (s+σ)^{−ν₀−i} = Σ a_{j,h} s^{−h/2} + O(s^{−h_max/2−1})."""
        mp = self.digits is not None
        sigma = mpmath.mpf(SIGMA) if mp else SIGMA
        self.families = []
        for j in range(self.J + 1):
            fams = []
            for par in (0, 1):
                hs = list(range(par if par else 2, self.h_max + 1, 2))
                d = [self.coef[j, h] for h in hs]
                if not any(v != 0 for v in d):
                    continue
                nu0 = (mpmath.mpf(hs[0]) / 2) if mp else hs[0] / 2
                e = [None] * len(d)
                for k in range(len(d)):
                    acc = d[k]
                    for p in range(k):
                        nu, bi = nu0 + p, (mpmath.mpf(1) if mp else 1.0)
                        for ii in range(k - p):
                            bi = bi * (-nu - ii) / (ii + 1)
                        acc = acc - e[p] * bi * sigma ** (k - p)
                    e[k] = acc
                fams.append((nu0, e))
            if fams:
                self.families.append((j, fams))

    def singular(self, s):
        """F_sing(s) = Σ_j e^{−j u s} Σ e_i (s+σ)^{−ν₀−i} (array s: float complex or mpc objects)."""
        s = np.atleast_1d(s)
        if s.dtype != object:
            out = np.zeros(s.shape, dtype=complex)
            lg = np.log(s + SIGMA)
            for j, fams in self.families:
                acc = 0
                for nu0, e in fams:
                    acc = acc + sum(ei * np.exp(-(nu0 + i) * lg) for i, ei in enumerate(e))
                out = out + np.exp(-j * self.u * s) * acc
            return out
        out = np.empty(s.shape, dtype=object)
        for k, sv in enumerate(s):
            lg, acc = mpmath.log(sv + SIGMA), mpmath.mpc(0)
            for j, fams in self.families:
                part = 0
                for nu0, e in fams:
                    part += sum(ei * mpmath.exp(-(nu0 + i) * lg) for i, ei in enumerate(e))
                acc += mpmath.exp(-j * self.u * sv) * part
            out[k] = acc
        return out

    def singular_time(self, t, derivative=0):
        """d^m/dt^m L⁻¹[F_sing](t) in closed form (m = ``derivative``): Σ_{j u < t} of
        d^m/dt^m [e^{−σx} Σ e_i x^{ν₀+i−1}/Γ(ν₀+i)], x = t − j u (Leibniz on e^{−σx}·x^{ν−1})."""
        mp = self.digits is not None
        gam = mpmath.gamma if mp else math.gamma
        out = []
        for tv in np.atleast_1d(t):
            tt = mpmath.mpf(tv) if mp else float(tv)
            acc = mpmath.mpf(0) if mp else 0.0
            for j, fams in self.families:
                x = tt - j * self.u
                if x <= 0:
                    continue
                ex = mpmath.exp(-SIGMA * x) if mp else math.exp(-SIGMA * x)
                for nu0, e in fams:
                    for i, ei in enumerate(e):
                        nu = nu0 + i
                        for k in range(derivative + 1):   # d^k x^{ν−1}/Γ(ν) = x^{ν−1−k}/Γ(ν−k)
                            if float(nu - k) <= 0 and float(nu - k) == int(float(nu - k)):
                                continue   # 1/Γ at a pole: the term vanishes
                            acc += (ei * math.comb(derivative, k) * (-SIGMA) ** (derivative - k)
                                    * ex * x ** (nu - 1 - k) / gam(nu - k))
            out.append(acc)
        return np.array(out, dtype=object if mp else float)

    def full(self, s, system=None):
        """F(s) = φ(1)ᵀ Ĥ(s)/(s² + 1) from the coupled system (kernels at the precision of s)."""
        s = np.atleast_1d(s)
        if s.dtype != object:
            H = self.system.response_functions(s)
            tip = np.array([beam.mode_shape(n, 1.0) for n in range(1, self.N + 1)])
            return H.dot(tip) / (s * s + 1)
        dps = mpmath.mp.dps
        system = system or ModalSystem(self.fluid, self.N, self.system.W, self.system.M, digits=dps)
        H = system.response_functions(s)
        tip = [beam.mode_shape(n, 1.0, digits=dps) for n in range(1, self.N + 1)]
        return np.array([sum(H[k, n] * tip[n] for n in range(self.N)) / (s[k] * s[k] + 1)
                         for k in range(s.size)], dtype=object)


def shock_displacement_max(fluid, N, W, M, t_max, digits, coverage, t_guess, newton=4, t_near=None):
    """max |x(1, t)| of the sine shock (Eqs. 63–64) near ``t_guess``, with the coupled fronts subtracted.

    x(t) = ½ x₁(t) − ½ x₁(t − 2π), x₁ the unit-piece response; x₁ = L⁻¹[F − F_sing] (de Hoog at
    ``digits`` with ``coverage`` directly summed frequencies, samples drawn once for the bands of t_guess
    and t_guess − 2π) + L⁻¹[F_sing] in closed form; the maximum by Newton on x'(t) from t_guess.
    Returns (x(t*), t*, seconds, samples).
    """
    import time

    from .laplace import prepare

    t0 = time.process_time()
    guard = 15
    cf = CoupledFronts(fluid, N, W, M, t_cut=4 * float(t_max) + 1, digits=digits + guard, t_near=t_near)

    def R(s):
        return cf.full(s) - cf.singular(s)

    two_pi = 2 * mpmath.pi
    grid = [float(t_guess)] + ([float(t_guess) - 2 * math.pi] if t_guess > 2 * math.pi else [])
    P = prepare(R, float(t_max), method="dehoog", digits=digits, grid=np.array(grid),
                max_frequency=coverage, singularities="imaginary-axis-infinite", estimate="order", check_coverage=1.0)

    def x(tv, m):
        with mpmath.workdps(digits + guard):
            ts = [tv] + ([tv - two_pi] if tv > two_pi else [])
            vals = P(np.array(ts, dtype=object), estimate=False, derivative=m).values
            sing = cf.singular_time(ts, derivative=m)
            out = (vals[0] + sing[0]) / 2
            if len(ts) > 1:
                out -= (vals[1] + sing[1]) / 2
            return out

    with mpmath.workdps(digits + guard):
        tv = mpmath.mpf(t_guess)
        for _ in range(newton):
            tv = tv - x(tv, 1) / x(tv, 2)
        val = x(tv, 0)
    return abs(val), tv, time.process_time() - t0, P.n_samples


def shock_acceleration_max(fluid, N, W, M, t_max, digits, coverage, t_guess, secant=6):
    """max |ẍ_a(1, t)| / (1/2) of the sine shock near ``t_guess`` (absolute tip acceleration, §5.1).

    ẍ_a(t) = ½ x₁''(t) − ½ x₁''(t − 2π) + ẍ_i(t), x₁'' = L⁻¹[s²(F − F_sing)] + d²/dt² L⁻¹[F_sing]
    (x₁, x₁' vanish at 0+); the remainder s²R decays like s^{−8.5}, two orders less than for x₁.
    The maximum by secant iterations on d/dt ẍ_a (``derivative=3`` of the prepared inversion).
    Returns (ratio, t*, seconds, samples).
    """
    import time

    from .laplace import prepare

    t0 = time.process_time()
    guard = 15
    cf = CoupledFronts(fluid, N, W, M, t_cut=4 * float(t_max) + 1, digits=digits + guard)

    def R(s):
        return cf.full(s) - cf.singular(s)

    two_pi = 2 * mpmath.pi
    grid = [float(t_guess)] + ([float(t_guess) - 2 * math.pi] if t_guess > 2 * math.pi else [])
    P = prepare(R, float(t_max), method="dehoog", digits=digits, grid=np.array(grid),
                max_frequency=coverage, singularities="imaginary-axis-infinite", estimate="order", check_coverage=1.0)

    def acc(tv, m):
        """d^m/dt^m ẍ_a(t), m = 0 or 1 (t inside the window)."""
        with mpmath.workdps(digits + guard):
            ts = [tv] + ([tv - two_pi] if tv > two_pi else [])
            vals = P(np.array(ts, dtype=object), estimate=False, derivative=2 + m).values
            sing = cf.singular_time(ts, derivative=2 + m)
            out = (vals[0] + sing[0]) / 2
            if len(ts) > 1:
                out -= (vals[1] + sing[1]) / 2
            if tv <= two_pi:   # ẍ_i = ½ sin t on [0, 2π]
                out += (mpmath.sin(tv) if m == 0 else mpmath.cos(tv)) / 2
            return out

    with mpmath.workdps(digits + guard):
        a, b = mpmath.mpf(t_guess), mpmath.mpf(t_guess) * (1 + mpmath.mpf(10) ** -6)
        fa, fb = acc(a, 1), acc(b, 1)
        for _ in range(secant):
            if fb == fa:
                break
            a, b, fa = b, b - fb * (b - a) / (fb - fa), fb
            fb = acc(b, 1)
        val = acc(b, 0)
    return 2 * abs(val), b, time.process_time() - t0, P.n_samples
