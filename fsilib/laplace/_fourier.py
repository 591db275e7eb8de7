"""The shared Fourier-series core of "dehoog" and "fourier": a window's bands, their samples (one
call of F), the directly summed heads, the accelerated tails (the accelerator of the method) and the
error estimate (see "Error estimate" in :mod:`fsilib.laplace`)."""
from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field

import mpmath
import numpy as np

from .._checks import check_int, check_real
from . import _ivt
from ._bands import band_index, extend_tops, initial_bands, new_band
from ._common import Inversion, call_F, parse_times
from ._constants import ENVELOPE_WIDTH, ERROR_SAFETY, RESONANCE_CURVATURE
from ._heads import envelope, fft_step, head_double, head_mp, phase, uniform


@dataclass(eq=False)
class Series:
    """One band's series s_k^m a_k for a derivative order m (a_0 of the first series halved).

    ``ak``: per drawn series (shift 0, shift ½); ``tail_resonance`` / ``tail_bound``: the frequency
    of a resonance peak of |a_k| inside the accelerated tail and the bound 2 a max|a_k| of the mode
    it misses (None: no peak); ``ssq``: (Σ|a_k|²)^½ of the first series; ``qd``: the
    accelerator's t-independent coefficients per (series, number of terms).
    """

    ak: list
    tail_resonance: float | None
    tail_bound: np.ndarray | None
    ssq: np.ndarray
    qd: dict = field(default_factory=dict)


def tail_resonance(ak, K0, T, a):
    """(frequency, bound) of the first resonance peak of |a_k| beyond the head, or (None, None).

    A pole at iω in the tail shows as a peak of |a_k| with −Δ² log|a_k| > RESONANCE_CURVATURE.
    """
    k_start = max(K0, 2)  # (a_0 is halved)
    tail_abs = np.abs(ak[k_start:].astype(complex))
    with np.errstate(divide="ignore", invalid="ignore"):
        la = np.log(tail_abs)
        d2 = la[2:] - 2 * la[1:-1] + la[:-2]  # NaN where terms vanish: no resonance there
    peak = (tail_abs[1:-1] > tail_abs[:-2]) & (tail_abs[1:-1] > tail_abs[2:]) & (-d2 > RESONANCE_CURVATURE)
    if not peak.any():
        return None, None
    kpk = int(np.nonzero(peak.any(axis=1))[0][0]) + 1 + k_start
    return float(kpk * math.pi / T), 2 * float(a) * tail_abs.max(axis=0)


class PreparedInversion:
    r"""A Fourier-series inversion ("dehoog", "fourier") prepared for one window [0, t_max].

    Made by :func:`prepare`. The samples F(s_k) of every band of the window are drawn once (one call
    of F; a band of t below the pre-drawn ones is drawn when first asked for), and so are the
    t-independent parts of the method: per band the halved series a_k, the quotient-difference
    coefficients d_0..d_2M of the accelerated tail (for both orders and both series of the error
    estimate) and the tail-resonance check. Calling the object evaluates, for any t in [0, t_max],
    only what depends on t: the head Σ_{k<K₀} a_k z^k (FFT on a uniform band whose step divides
    2T, direct sum otherwise), the continued fraction at z = e^{iπt/T} and the prefactor e^{at}/T
    (paper Eq. 40; the method of :func:`invert`, whose results it reproduces).

    Derivatives: ``derivative=m`` evaluates L⁻¹[s^m F(s)](t) from the *same* samples (the series
    s_k^m a_k; its own QD table, computed once per band). For t > 0 this is f^{(m)}(t) when
    f(0+) = … = f^{(m−1)}(0+) = 0 (a system starting from rest), and in general f^{(m)}(t) for t > 0
    (the Dirac terms f^{(j)}(0+) δ^{(m−1−j)}(t) vanish there; their constant or polynomially
    growing contribution to s^m F is rational in z and the continued fraction represents it).
    At t = 0 the initial-value theorem gives lim s^{m+1} F(s).
    """

    def __init__(self, F, cfg, grid=None, t_min=None, lazy_estimate=False):
        self.F, self.method, self.digits = F, cfg.method, cfg.digits
        self._lazy = bool(lazy_estimate)
        self._c = cfg
        self.t_max = cfg.t_max
        self._tops = [self.t_max]
        self._bands = {}
        self._ivt = None
        self.n_samples = 0
        self.n_calls = 0
        self.out_shape = None
        self.P = None
        steps = {}
        if grid is not None:
            g, _ = parse_times(grid)
            self._check_window(g)
            js = self._band_index(g)
            need = sorted(set(js[g > 0].tolist()))
            if not cfg.mp:
                for j in need:
                    u = uniform(g[js == j])
                    steps[j] = None if u is None else u[1]
            ivt = bool(np.any(g == 0))
        else:
            self._tops, need = initial_bands(cfg, self._tops, t_min)
            # the initial-value nodes (real s up to ~1e3·4^5·ω_max) are drawn only when t = 0 is
            # asked for: some kernels cost in proportion to |s| (acoustic q-series: Q ∝ Ω|s|)
            ivt = False
        self._draw(need, steps, ivt, check=not self._lazy)

    # -- bands --------------------------------------------------------------------------------
    def _check_window(self, t):
        if t.max() > self.t_max * (1 + 1e-12):
            raise ValueError(f"t_max = {self.t_max!r} is out of range: t_max must be >= max(t) = {t.max()!r}")

    def _band_index(self, t):
        """Band j of each t: t in (t_top_j / ratio, t_top_j], t_top_j = t_max / ratio^j (−1 for t = 0)."""
        pos = t[t > 0]
        self._tops = extend_tops(self._tops, self._c.ratio, pos.min() if pos.size else self.t_max)
        return band_index(self._tops, t)

    def _draw(self, js, steps, ivt, check=True):
        """Draw in one call of F the samples of the bands js not drawn yet (and of the initial-value
        nodes): their first series and, with ``check``, the second series of the error estimate,
        also for drawn bands of js that lack it (a lazy estimate draws it when first asked for)."""
        c = self._c
        check = check and len(c.shifts) > 1
        new = [(j, new_band(c, self._tops[j], steps.get(j))) for j in js if j not in self._bands]
        ivt = ivt and self._ivt is None
        todo = [(b, 0) for _, b in new]                     # (band, index of its series)
        if check:
            todo += [(b, 1) for _, b in new]
            todo += [(self._bands[j], 1) for j in js if j in self._bands and len(self._bands[j].s) < 2]
        if not todo and not ivt:
            return
        s_all, Fs, s_ivt = (self._sample_mp if c.mp else self._sample_double)(todo, ivt)
        self.n_calls += 1
        self.n_samples += int(len(s_all))
        out_shape = Fs.shape[1:]
        if self.out_shape is not None and out_shape != self.out_shape:
            raise ValueError(f"F returned shape {Fs.shape} for {len(s_all)} values of s: the shape after the "
                             f"first axis must stay {self.out_shape}")
        self.out_shape = out_shape
        self.P = int(np.prod(out_shape)) if out_shape else 1
        Fs = Fs.reshape(len(s_all), self.P)
        pos = 0
        for b, i in todo:
            b.raw.append(Fs[pos:pos + b.lengths[i]])
            pos += b.lengths[i]
        for j, b in new:
            self._bands[j] = b
        if ivt:
            self._ivt = (s_ivt, Fs[pos:pos + len(s_ivt)])

    def _sample_mp(self, todo, ivt):
        """(all s, F(s), initial-value nodes or None) at the working precision: series i of band b
        at s_k = a + i(k + shift_i)π/T."""
        c = self._c
        s_ivt = None
        with mpmath.workdps(c.work):
            s_all = []
            for b, i in todo:
                if b.T_mp is None:
                    b.T_mp = mpmath.mpf(b.T)
                    b.a_mp = mpmath.mpf(c.sigma) - mpmath.log(c.tol) / (2 * b.T_mp)
                T, a, sh = b.T_mp, b.a_mp, c.shifts[i]
                sk = np.array([mpmath.mpc(a, (k + sh) * mpmath.pi / T) for k in range(b.lengths[i])], dtype=object)
                b.s.append(sk)
                s_all.extend(sk)
            if ivt:
                s_ivt = _ivt.nodes(c.wmax, c.sigma, self.digits)
                s_all.extend(s_ivt)
            s_all = np.array(s_all, dtype=object)
            Fs = call_F(self.F, s_all, self.method)
        return s_all, Fs, s_ivt

    def _sample_double(self, todo, ivt):
        """(all s, F(s), initial-value nodes or None) in double precision."""
        c = self._c
        s_ivt = None
        parts = []
        for b, i in todo:
            b.s.append(b.a + 1j * (np.pi / b.T) * (np.arange(b.lengths[i]) + c.shifts[i]))
            parts.append(b.s[-1])
        if ivt:
            s_ivt = _ivt.nodes(c.wmax, c.sigma, None)
            parts.append(s_ivt.astype(complex))
        s_all = np.concatenate(parts)
        Fs = np.asarray(call_F(self.F, s_all, self.method), dtype=complex)
        return s_all, Fs, s_ivt

    def _ak(self, b, i, m):
        """Series i of band b times s_k^m (a_0 of the trapezoid series halved)."""
        c = self._c
        raw, sk = b.raw[i], b.s[i]
        # mpmath rounds to the working precision
        with mpmath.workdps(c.work) if c.mp else contextlib.nullcontext():
            ak = raw * (sk ** m)[:, None] if m else raw.copy()
            if i == 0:
                ak[0] = ak[0] / 2
        return ak

    def _series(self, b, m):
        """The :class:`Series` of band b for the derivative order m (computed once, extended by the
        estimate's series when that is drawn later)."""
        if m in b.series:
            out = b.series[m]
            while len(out.ak) < len(b.raw):
                out.ak.append(self._ak(b, len(out.ak), m))
            return out
        series = [self._ak(b, i, m) for i in range(len(b.raw))]
        resonance, bound = tail_resonance(series[0], b.K0, b.T, b.a)
        ssq = np.sqrt((np.abs(series[0].astype(complex)) ** 2).sum(0))[None, :]
        out = Series(series, resonance, bound, ssq)
        if m == 0:
            b.tail_resonance, b.resonance_checked = resonance, True
        b.series[m] = out
        return out

    def fft_step(self, h):
        """A step dt ≤ h (within 1/8) with 2T_j/dt whole for the bands j ≤ k of the window
        (:func:`fft_step` for this window and scale)."""
        return fft_step(self.t_max, h, self._c.scale)

    # -- evaluation ---------------------------------------------------------------------------
    def __call__(self, t, estimate=True, derivative=0, order=None, floor=None):
        """f(t) (or L⁻¹[s^m F](t) with ``derivative=m``) at the times t: an :class:`Inversion`.

        ``estimate=False`` skips the second series and the second order (about a third of the
        work): ``error_estimate`` is then NaN. ``order`` (≤ the prepared M, resp. p) evaluates a
        lower accelerator order on the same samples — cheaper, less accurate: for sampling passes
        that only rank candidates (with ``estimate=False``). ``floor`` (> 0): the times below the band
        holding ``floor`` are evaluated in that band (outside the θ range it is tuned for), so the
        bands of smaller t — whose |s| grow like 1/t, costly for kernels whose cost grows with |s| —
        are not drawn: also only for sampling passes (measured: acoustic tip response α = 2,
        γ = 0.2, Ω = 1, W = 0.3, N = 6, t ≤ 0.19 evaluated in the band of T = 0.38: off by 2e-12
        (displacement, max 2.3) and 5e-9 (acceleration, max 2.6)).
        """
        c = self._c
        derivative = check_int("derivative", derivative, lo=0, hi=3, what="order m of s^m F")
        n_main, n_low = self._orders(order)
        t, t_exact = parse_times(t)
        self._check_window(t)
        js = self._band_index(t)
        if floor is not None:
            js = self._floored(js, floor)
        need = sorted(set(js[t > 0].tolist()))
        self._draw(need, {}, bool(np.any(t == 0)), check=not self._lazy)   # bands not drawn yet
        if estimate and self._lazy:
            # the second series of each band, one call of F per band: a caller memoising F per
            # array (a sweep chunk's SharedKernels) then computes each band's series once
            for j in need:
                self._draw([j], {}, False, check=True)
        values = np.zeros((t.size, self.P), dtype=object if c.mp else float)
        if c.mp:
            values[...] = mpmath.mpf(0)
        err = np.zeros((t.size, self.P))
        sums = self._sums_mp if c.mp else self._sums_double
        for j in need:
            b = self._bands[j]
            ser = self._series(b, derivative)
            sel = np.nonzero(js == j)[0]
            vals, diff, pref_f = sums(b, ser, t, t_exact, sel, n_main, n_low, estimate)
            values[sel] = vals
            err[sel] = self._estimate(b, ser, t[sel], vals, diff, pref_f) if estimate else np.full(vals.shape, np.nan)
        ivt = self._initial_value(t, values, err, derivative, estimate)
        shape = (t.size,) + self.out_shape
        return Inversion(values.reshape(shape), err.reshape(shape), self.method,
                         self._record(js, need, ivt, derivative))

    def _orders(self, order):
        """Tail lengths (n_main, n_low) of the result and of the estimate's lower order."""
        c = self._c
        n_main = c.n_acc
        if order is not None:
            order = check_int("order", order, lo=2, hi=c.order, what="accelerator order (M or p) of this evaluation")
            n_main = 2 * order + 1
        return n_main, n_main - (c.n_acc - c.n_low)

    def _floored(self, js, floor):
        """Band indices with the bands below floor's band replaced by floor's band."""
        floor = float(check_real("floor", floor, lo=0, lo_open=True, hi=self.t_max,
                                 what="time below which t is evaluated in floor's band"))
        j_floor = int(self._band_index(np.array([floor]))[0])
        return np.where(js > j_floor, j_floor, js)

    def _sums_mp(self, b, ser, t, t_exact, sel, n_main, n_low, estimate):
        """(values, |difference| of the two settings or None, prefactor e^{at}/T) of band b at t[sel],
        mpmath precision: head by Horner, tail by the accelerator."""
        c = self._c
        acc = c.accelerator
        shifts = c.shifts if estimate else (0.0,)
        results = []
        diff = None
        with mpmath.workdps(c.work):
            T, a = b.T_mp, b.a_mp
            tex = [mpmath.mpf(t_exact[i]) if t_exact is not None else mpmath.mpf(float(t[i])) for i in sel]
            z = np.array([mpmath.expjpi(x / T) for x in tex], dtype=object)
            pref = np.array([mpmath.exp(a * x) / T for x in tex], dtype=object)[:, None]
            half = np.array([mpmath.expjpi(x / (2 * T)) for x in tex], dtype=object)[:, None]
            for i, sh in enumerate(shifts):
                ak, K0 = ser.ak[i], b.heads[i]
                zK = np.array([mpmath.expjpi(K0 * x / T) for x in tex], dtype=object)[:, None]
                head = head_mp(ak[:K0], z)
                S = acc.tail_mp(ser.qd, i, ak, K0, n_main, z, zK, head, c.qd_digits)
                if sh:
                    S = S * half
                results.append(pref * S)
                if sh == 0 and estimate:  # second order on the same samples
                    results.append(pref * acc.tail_mp(ser.qd, i, ak, K0, n_low, z, zK, head, c.qd_digits))
            vals = np.vectorize(mpmath.re, otypes=[object])(results[0])
            if estimate:
                dif = np.vectorize(lambda u, v: float(abs(mpmath.re(u - v))), otypes=[float])
                diff = np.max([dif(results[0], other) for other in results[1:]], axis=0)
            pref_f = np.array([[float(x)] for x in pref[:, 0]])
        return vals, diff, pref_f

    def _sums_double(self, b, ser, t, t_exact, sel, n_main, n_low, estimate):
        """As :meth:`_sums_mp` in double precision: head by FFT or direct sums, tail by the accelerator."""
        acc = self._c.accelerator
        shifts = self._c.shifts if estimate else (0.0,)
        tb = t[sel]
        T = b.T
        x = tb / T
        pref_f = (np.exp(b.a * tb) / T)[:, None]
        uni = uniform(tb)
        if uni is not None:
            L = 2 * T / uni[1]
            if abs(L - round(L)) > 1e-9 * L:
                uni = None  # the band's step does not divide 2T: direct sums
            elif L > 32 * (tb.size + b.heads[0]):
                uni = None  # a short grid of a fine step: an FFT of length L would cost more than the sums
        results = []
        for i, sh in enumerate(shifts):
            ak, K0 = ser.ak[i], b.heads[i]
            head = head_double(ak[:K0], tb, T, uni)
            S = acc.tail_double(ser.qd, i, ak, K0, n_main, x, head)
            if sh:
                S = S * phase(np.array([sh]), x)[0][:, None]
            results.append(pref_f * S)
            if sh == 0 and estimate:
                results.append(pref_f * acc.tail_double(ser.qd, i, ak, K0, n_low, x, head))
        vals = results[0].real
        diff = None
        if estimate:
            diff = np.max([np.abs(results[0].real - other.real) for other in results[1:]], axis=0)
        return vals, diff, pref_f

    def _estimate(self, b, ser, tb, vals, diff, pref_f):
        """Error estimate of band b at the times tb: the enveloped, doubled difference plus the bounds."""
        c = self._c
        est = ERROR_SAFETY * envelope(diff, tb, ENVELOPE_WIDTH)
        if ser.tail_resonance is not None:
            # a pole above max_frequency resonates inside the accelerated tail: no accelerator
            # applies there; its mode R e^{iωt} (|R| = a max|a_k| at the peak) is missed or
            # garbled, and the bound 2 a max|a_k| is added (per component)
            est = est + ser.tail_bound[None, :]
        if c.estimate == "order":
            # bounds for what a second order on the same samples cannot see: rounding of the
            # sum (eps_s e^{at}/T (Σ|a_k|²)^½ √n) and aliasing (tol max|f|)
            est = est + c.eps_s * pref_f * ser.ssq * math.sqrt(b.n_terms) \
                + float(c.tol) * np.max(np.abs(vals.astype(float)), axis=0)[None, :]
        return est

    def _initial_value(self, t, values, err, derivative, estimate):
        """Fill t = 0 by the initial-value theorem (lim s^{m+1} F(s)); its settings, or None."""
        zero_idx = np.nonzero(t == 0)[0]
        if not zero_idx.size:
            return None
        c = self._c
        s_ivt, Fv = self._ivt
        if derivative:
            if c.mp:
                with mpmath.workdps(c.work):
                    Fv = Fv * (np.array(s_ivt, dtype=object) ** derivative)[:, None]
            else:
                Fv = Fv * (np.asarray(s_ivt, dtype=float) ** derivative)[:, None]
        v0, e0 = _ivt.value(Fv, s_ivt, self.digits, c.work)
        values[zero_idx] = v0[None, :]
        err[zero_idx] = e0[None, :] if estimate else np.nan
        return {"nodes": len(s_ivt), "s_first": float(abs(s_ivt[0])), "s_last": float(abs(s_ivt[-1]))}

    def _record(self, js, need, ivt, derivative):
        """The settings of one evaluation, as reported in :attr:`Inversion.settings`."""
        used = self._c.record()
        bands = []
        for j in need:
            info = self._bands[j].info()
            info["n_points"] = int(np.sum(js == j))
            bands.append(info)
        used.update({"n_samples": self.n_samples, "n_calls": self.n_calls, "t0_initial_value": ivt,
                     "bands": bands, "derivative": derivative})
        return used
