r"""The directly summed q-series of the acoustic kernels at high precision, in Arb (python-flint).

Ĉ_m^n(s) = Σ_q φ_m^q φ_n^q ĉ_q(1, s) (Eq. 62) needs ĉ_q for every q < Q₀(s) ∝ |Ωs|: up to 1e4
terms per sample in the small-t bands of a de Hoog inversion. Each ĉ_q of the generated kernel
(:func:`fsilib._generated.acoustic.cq1_mp`) costs 8 scaled Bessel functions and ~30 mpmath
operations, 0.5–3 ms at 43 digits (measured). This module computes the same ĉ_q from

**the Hankel form** (|κ| ≥ ``R``), derived and printed as ``cq1_hankel`` in
:mod:`derivations.acoustic` (step 8): one ĉ_q costs a square root, an exponential and two
evaluations of the power series p₁, p₂ (even and odd parts in u²; coefficients computed once)
instead of 8 Bessel functions, and where |E| < 2^{−p−30} (evanescent modes) the reflection-free
f = p₁/p₂ is one series. The series are asymptotic: they are truncated at the first term below
2^{−p−GUARD} at the group's smallest |κ| (|κ| ≥ R, R chosen so that such a term exists), and 1000
times that term is added to each value as the radius of its ball (the remainder of the Hankel
series is at most 2χ(n)e^{|ν²−1/4|π/|z|} times the first omitted term, DLMF 10.40.10–11, i.e.
≤ 30 for n ≤ 200 and |z| ≥ 40; the factor also covers the truncation of the products);

**Arb's Bessel functions** (|κ| < R): the generated ĉ_q with :mod:`fsilib._arb` Bessel functions,
exactly as before.

The Gram sum Σ_q Δ_q φ_m^q φ_n^q ĉ_q is an Arb matrix product (real table of φ_m^q φ_n^q, m ≤ n, in
blocks of 64 columns, cached) and the result is converted to mpmath only after its radius is
checked (``fsilib._arb._to_objects``). tests/test_high_precision.py compares every branch with
the generated kernel (Arb and mpmath Bessel functions) at 43 and 60 digits.
"""
from __future__ import annotations

import functools
import math

import mpmath
import numpy as np

from .. import _arb, beam
from .._generated import acoustic as _g

#: columns of one block of the cached φ_m^q φ_n^q table
BLOCK = 64
#: |κ| < R: the scaled I, K by their ascending series in Arb (False: the generated kernel with
#: fsilib._arb Bessel functions, ~10x slower)
ASCENDING = True
#: safety factor on the first omitted term of the Hankel product series (see module docstring)
TRUNCATION_SAFETY = 1000.0
#: the Hankel form is used from the |κ| where its series reach 2^{-p-GUARD} with this many terms to spare
_GROUP_RATIO = 1.25


def _fl():
    return _arb._flint


# ------------------------------------------------------------------------------ series tables
@functools.lru_cache(maxsize=4)
def _hankel_rationals(n):
    """a_k(0), a_k(1), k < n, exact (fmpq): a_k(ν) = Π_{i≤k} (4ν² − (2i−1)²) / (k! 8^k)."""
    fl = _fl()
    out = []
    for nu in (0, 1):
        row, acc = [], fl.fmpq(1)
        for k in range(n):
            if k:
                acc = acc * fl.fmpq(4 * nu * nu - (2 * k - 1) ** 2, 8 * k)
            row.append(acc)
        out.append(row)
    return out


@functools.lru_cache(maxsize=16)
def _series(alpha, bits, n=240):
    """Coefficients (arb lists, exact to ``bits``) of p₁, p₂ and f = p₁/p₂ (f(u) = u · that), degree < n."""
    fl = _fl()
    a0, a1 = _hankel_rationals(n)
    with fl.ctx.workprec(bits):
        al = _arb._arb_of(mpmath.mpf(alpha))
        h1 = [fl.arb(a1[k]) for k in range(n)]
        b = [fl.arb(a0[k] + (a1[k - 1] if k else 0)) for k in range(n)]
        bm, fac = [], fl.arb(1)
        for k in range(n):
            bm.append(b[k] * fac)
            fac = fac * (-1 / al)

        def mul(x, y):
            return [sum((x[i] * y[k - i] for i in range(k + 1)), fl.arb(0)) for k in range(n)]

        p1, p2 = mul(h1, bm), mul(b, bm)
        f = []
        for k in range(n):   # p₁/p₂ (p₂[0] = 1)
            f.append(p1[k] - sum((p2[i] * f[k - i] for i in range(1, k + 1)), fl.arb(0)))
    return p1, p2, f


@functools.lru_cache(maxsize=16)
def _log_coefficients(alpha, n=240):
    """log|c_k| (floats) of the three series, for choosing truncations."""
    p1, p2, f = _series(alpha, 400, n)
    out = []
    for ser in (p1, p2, f):
        out.append([math.log(abs(float(c.mid()))) if float(c.mid()) != 0 else -math.inf for c in ser])
    return out


def truncation(alpha, R, bits):
    """(n, bound): terms kept by every series at |κ| ≥ R, and the first omitted term's size (≤ 2^{-bits}),
    or None when the asymptotic series cannot reach 2^{-bits} at R."""
    logs = _log_coefficients(alpha)
    target = -bits * math.log(2)
    lr = math.log(R)
    for n in range(2, len(logs[0])):
        worst = max(lg[n] - n * lr for lg in logs)
        if worst < target:
            # the terms must still be decreasing there (an asymptotic series' smallest term is near n ≈ 2R)
            if n > 2 * R:
                return None
            return n, math.exp(worst)
    return None


@functools.lru_cache(maxsize=64)
def hankel_radius(alpha, bits):
    """Smallest R (steps of 5 % from 20) where :func:`truncation` succeeds at 2^{-bits}."""
    R = 20.0
    while truncation(alpha, R, bits) is None:
        R *= 1.05
    return R


@functools.lru_cache(maxsize=256)
def _polys(alpha, bits, n):
    """acb_poly objects (in v = u²) of the even and odd parts of p₁, p₂, f truncated to degree < n."""
    fl = _fl()
    out = []
    for ser in _series(alpha, bits + 20):
        ser = ser[:n]
        even = fl.acb_poly([fl.acb(c) for c in ser[0::2]])
        odd = fl.acb_poly([fl.acb(c) for c in ser[1::2]])
        out.append((even, odd))
    return out


@functools.lru_cache(maxsize=64)
def _hankel_polys(bits, n):
    """(even, odd) acb_poly in v = 1/z² of H_ν(z) = Σ_{k<n} a_k(ν) z^{−k}, ν = 0, 1."""
    fl = _fl()
    out = []
    with fl.ctx.workprec(bits + 20):
        for row in _hankel_rationals(max(n, 2)):
            c = [fl.acb(fl.arb(x)) for x in row[:n]]
            out.append((fl.acb_poly(c[0::2]), fl.acb_poly(c[1::2])))
    return out


@functools.lru_cache(maxsize=64)
def _ascending_polys(bits, n):
    """acb_poly in t = z²/4, degree < n: Σ t^k/(k!)², Σ t^k/(k!(k+1)!), Σ H_k t^k/(k!)²,
    Σ (ψ(k+1) + ψ(k+2)) t^k/(k!(k+1)!) (DLMF 10.25.2, 10.31.1–2), at ``bits`` + 20."""
    fl = _fl()
    with fl.ctx.workprec(bits + 20):
        gam = fl.arb.const_euler()
        c0, c1, d0, d1 = [], [], [], []
        f = fl.fmpq(1)        # 1/(k!)^2
        g = fl.fmpq(1)        # 1/(k!(k+1)!)
        H = fl.fmpq(0)        # harmonic number H_k
        for k in range(n):
            if k:
                f = f / (k * k)
                g = g / (k * (k + 1))
                H = H + fl.fmpq(1, k)
            c0.append(fl.acb(fl.arb(f)))
            c1.append(fl.acb(fl.arb(g)))
            d0.append(fl.acb(fl.arb(H * f)))
            d1.append(fl.acb((2 * H + fl.fmpq(1, k + 1) - 2 * gam) * fl.arb(g)))
        return tuple(fl.acb_poly(c) for c in (c0, c1, d0, d1))


# ------------------------------------------------------------------------------ the q-sum
class QSum:
    """Σ_{q<Q₀} Δ_q φ_m^q φ_n^q ĉ_q(1, s) for one Acoustic fluid, N modes and mpmath precision (bits)."""

    def __init__(self, fluid, N, prec):
        self.fluid, self.N, self.prec = fluid, N, prec
        self.bits = prec + _arb.GUARD_BITS
        self.alpha = float(fluid.alpha)
        self.R = hankel_radius(self.alpha, self.bits)
        self._k2 = []          # (qπγ)² as arb
        self._blocks = []      # acb_mat (pairs × BLOCK) of Δ_q φ_m^q φ_n^q
        self.pairs = [(m, n) for m in range(N) for n in range(m, N)]
        self.stats = {"hankel_free": 0, "hankel": 0, "bessel": 0}

    def _extend(self, Q):
        fl = _fl()
        have = len(self._blocks) * BLOCK
        if have >= Q:
            return
        cap = max(Q, 2 * have, 4 * BLOCK)
        cap = BLOCK * -(-cap // BLOCK)
        with mpmath.workdps(int(self.bits / 3.32) + 10):
            P = beam.projections(self.N, cap - 1, int(self.bits / 3.32) + 10)
            gam = mpmath.mpf(self.fluid.gamma)
            with fl.ctx.workprec(self.bits):
                pig = fl.arb.pi() * _arb._arb_of(gam)
                self._k2 = [(pig * q) ** 2 for q in range(cap)]
                rows = _arb.arb_rows(P)
                blocks = []
                for b0 in range(0, cap, BLOCK):
                    blk = []
                    for m, n in self.pairs:
                        rm, rn = rows[m], rows[n]
                        blk.append([fl.acb(rm[q] * rn[q] * (1 if q == 0 else 2)) for q in range(b0, b0 + BLOCK)])
                    blocks.append(fl.acb_mat(blk))
                self._blocks = blocks

    def cq(self, sv, Q0):
        """ĉ_q(1, s)/Δ_q for q < Q₀ as a list of acb balls (working precision ``bits``)."""
        fl = _fl()
        fluid = self.fluid
        self._extend(Q0)
        a, gm, Om = mpmath.mpf(fluid.alpha), mpmath.mpf(fluid.gamma), mpmath.mpf(fluid.Omega)
        out = [None] * Q0
        with fl.ctx.workprec(self.bits):
            w = _arb.to_acb(Om * sv)
            w2 = w * w
            kap = [(w2 + self._k2[q]).sqrt() for q in range(Q0)]
            mags = [abs(complex(k.mid())) for k in kap]
            near = [q for q in range(Q0) if mags[q] < self.R]
            if near and ASCENDING:
                for q, v in zip(near, self._near(kap, near, mags)):
                    out[q] = v
            else:
                for q in near:   # the generated kernel with Arb Bessel functions (as before)
                    out[q] = _arb.to_acb(_g.cq1_mp(sv, q, a, gm, Om) / (1 if q == 0 else 2))
            self.stats["bessel"] += len(near)
            far = [q for q in range(Q0) if mags[q] >= self.R]
            if far:
                am1 = _arb._arb_of(a - 1)
                # reflections e^{-2κ(α−1)} below 2^{-bits-30}: the one-series form
                lim = (self.bits + 30) * math.log(2) / (2 * (float(fluid.alpha) - 1))
                groups = {}
                for q in far:
                    free = float(kap[q].real.mid()) > lim
                    g = int(math.floor(math.log(mags[q] / self.R) / math.log(_GROUP_RATIO)))
                    groups.setdefault((g, free), []).append(q)
                for (g, free), qs in groups.items():
                    Rg = self.R * _GROUP_RATIO ** g
                    n, bound = truncation(self.alpha, Rg, self.bits)
                    err = fl.arb(0, TRUNCATION_SAFETY * bound)
                    errc = fl.acb(err, err)
                    (e1, o1), (e2, o2), (ef, of) = _polys(self.alpha, self.bits, n)
                    us = [1 / kap[q] for q in qs]
                    vs = [u * u for u in us]
                    if free:
                        self.stats["hankel_free"] += len(qs)
                        fe, fo = ef.evaluate(vs, algorithm="iter"), of.evaluate(vs, algorithm="iter")
                        for i, q in enumerate(qs):
                            u = us[i]
                            out[q] = _g.cq1_hankel_free_mp(u, fe[i] + u * fo[i] + errc)
                        continue
                    self.stats["hankel"] += len(qs)
                    E1, O1 = e1.evaluate(vs, algorithm="iter"), o1.evaluate(vs, algorithm="iter")
                    E2, O2 = e2.evaluate(vs, algorithm="iter"), o2.evaluate(vs, algorithm="iter")
                    for i, q in enumerate(qs):
                        u = us[i]
                        E = (-2 * am1 * kap[q]).exp()
                        uO1, uO2 = u * O1[i], u * O2[i]
                        out[q] = _g.cq1_hankel_mp(u, E, E1[i] + uO1 + errc, E1[i] - uO1 + errc,
                                                  E2[i] + uO2 + errc, E2[i] - uO2 + errc)
        return out

    def _scaled_hankel(self, zs):
        """(ive_0, ive_1, kve_0, kve_1) at the z of ``zs`` (|z| ≥ R, Re z ≥ 0) from the Hankel series
        (DLMF 10.40.2 and 10.34.2, as ``fsilib._special.ive_series``), radius = truncation bound."""
        fl = _fl()
        n, bound = truncation(self.alpha, self.R, self.bits)
        polys = _hankel_polys(self.bits, n)
        err = fl.arb(0, TRUNCATION_SAFETY * bound)
        errc = fl.acb(err, err)
        vs = [1 / (z * z) for z in zs]
        vals = [(p_e.evaluate(vs, algorithm="iter"), p_o.evaluate(vs, algorithm="iter")) for p_e, p_o in polys]
        pi = fl.arb.pi()
        out = []
        for i, z in enumerate(zs):
            pref = (pi / (2 * z)).sqrt()
            e2 = (-2 * z).exp()
            sig = 1 if float(z.imag.mid()) >= 0 else -1
            res = []
            for nu in (0, 1):
                E, O = vals[nu][0][i], vals[nu][1][i]
                hp, hm = E + O / z + errc, E - O / z + errc      # H_ν(z), H_ν(−z)
                res.append((hp, hm))
            ive = [pref / pi * (res[nu][1] + fl.acb(0, sig * (-1) ** nu) * e2 * res[nu][0]) for nu in (0, 1)]
            kve = [pref * res[nu][0] for nu in (0, 1)]
            out.append((ive[0], ive[1], kve[0], kve[1]))
        return out

    def _scaled_ascending(self, zs):
        """(ive_0, ive_1, kve_0, kve_1) at the z of ``zs`` (|z| < R... any, Re z ≥ 0) from the ascending
        series (DLMF 10.25.2, 10.31.1–2) evaluated with (|z| + |Re z|)/ln 2 + 32 extra bits (their
        terms grow like e^{|z|}); the remainder after n terms (ratio |z²/4|/((n+1)(n+2)) ≤ 1/2) is
        added as a radius. Returned at ``bits``."""
        fl = _fl()
        out = [None] * len(zs)
        groups = {}
        for i, z in enumerate(zs):
            m = abs(complex(z.mid()))
            extra = int((m + abs(float(z.real.mid()))) / math.log(2)) + 32
            groups.setdefault(32 * -(-extra // 32), []).append(i)
        euler = None
        for extra, idx in groups.items():
            wp = self.bits + extra
            mmax = max(abs(complex(zs[i].mid())) for i in idx)
            tmax = mmax * mmax / 4
            # n: last kept term t^n/(n!)^2 (H_n + 2) below 2^{-wp}, and the ratio below 1/2 from there
            n = max(4, int(2 * math.sqrt(tmax)) + 2)
            while (n * math.log(max(tmax, 1e-300)) - 2 * math.lgamma(n + 1) + math.log(math.log(n + 1) + 3)
                   > -wp * math.log(2)) or tmax / ((n + 1) * (n + 2)) > 0.5:
                n += 4
            c0, c1, d0, d1 = _ascending_polys(wp, n)
            with fl.ctx.workprec(wp):
                if euler is None or euler[0] != wp:
                    euler = (wp, fl.arb.const_euler())
                gam = euler[1]
                # the series run at the exact midpoint: its cancellation would multiply the input
                # radius by e^{|z| + |Re z|}; the input radius is propagated below with the
                # derivatives of the scaled functions, |d/dz| ≤ |ive_0| + |ive_1| + |kve_0| + |kve_1|
                # (1 + 1/|z|) (DLMF 10.29.2–3: I₀' = I₁, I₁' = I₀ − I₁/z, K₀' = −K₁, K₁' = −K₀ − K₁/z)
                zz = [fl.acb(zs[i].mid()) for i in idx]
                ts = [z * z / 4 for z in zz]
                ev = [p.evaluate(ts, algorithm="iter") for p in (c0, c1, d0, d1)]
                for j, i in enumerate(idx):
                    z, t = zz[j], ts[j]
                    at = abs(complex(t.mid()))
                    lg_last = (n * math.log(at) if at > 0 else -math.inf) - 2 * math.lgamma(n + 1)
                    r = fl.arb(0, 2 * math.exp(lg_last) * (math.log(n + 1) + 3))
                    rc = fl.acb(r, r)
                    S0, S1, D0, D1 = ev[0][j] + rc, ev[1][j] + rc, ev[2][j] + rc, ev[3][j] + rc
                    lg = (z / 2).log()
                    I0 = S0
                    I1 = z / 2 * S1
                    K0 = -(lg + gam) * I0 + D0
                    K1 = 1 / z + lg * I1 - z / 4 * D1
                    em, ep = (-z).exp(), z.exp()
                    vals = (I0 * em, I1 * em, K0 * ep, K1 * ep)
                    rz = float(zs[i].rad())
                    if rz:
                        m = abs(complex(z.mid()))
                        d = 2 * rz * sum(abs(complex(v.mid())) for v in vals) * (1 + 1 / m)
                        dc = fl.acb(fl.arb(0, d), fl.arb(0, d))
                        vals = tuple(v + dc for v in vals)
                    out[i] = vals
        return out

    def _near(self, kap, near, mags):
        """ĉ_q/Δ_q for |κ_q| < R: scaled I, K at κ by the ascending series, at ακ by the Hankel series
        (or the ascending one when |ακ| < R); then the generated formula of Eq. (58) (cq1_mp)."""
        fl = _fl()
        fluid = self.fluid
        a = _arb._arb_of(mpmath.mpf(fluid.alpha))
        zs = [kap[q] for q in near]
        za = [a * z for z in zs]
        at_k = self._scaled_ascending(zs)
        small = [i for i, q in enumerate(near) if float(fluid.alpha) * mags[q] < self.R]
        big = [i for i in range(len(near)) if float(fluid.alpha) * mags[near[i]] >= self.R]
        at_a = [None] * len(near)
        for i, v in zip(small, self._scaled_ascending([za[i] for i in small])):
            at_a[i] = v
        for i, v in zip(big, self._scaled_hankel([za[i] for i in big])):
            at_a[i] = v
        out = []
        inv_a = 1 / a
        am1 = a - 1
        for i, z in enumerate(zs):
            i0, i1, k0, k1 = at_k[i]
            I0a, I1a, K0a, K1a = at_a[i]
            x4 = za[i]
            x5 = x4 * I0a - I1a
            x7 = inv_a * (x4 * K0a + K1a) * (-2 * z * am1).exp()
            num = k1 * inv_a * x5 + i1 * x7
            den = inv_a * x5 * (z * k0 + k1) - x7 * (z * i0 - i1)
            out.append(num / den)
        return out

    def gram(self, sv, Q0):
        """Σ_{q<Q₀} Δ_q φ_m^q φ_n^q ĉ_q(1, s): (N, N) object array of mpc (radius checked)."""
        fl = _fl()
        c = self.cq(sv, Q0)
        N = self.N
        with fl.ctx.workprec(self.bits):
            tot = None
            zero = fl.acb(0)
            for b, blk in enumerate(self._blocks):
                q0 = b * BLOCK
                if q0 >= Q0:
                    break
                col = fl.acb_mat([[c[q] if q < Q0 else zero] for q in range(q0, q0 + BLOCK)])
                part = blk * col
                tot = part if tot is None else tot + part
            full = fl.acb_mat(N, N)
            for i, (m, n) in enumerate(self.pairs):
                full[m, n] = tot[i, 0]
                full[n, m] = tot[i, 0]
            return _arb._to_objects(full, N, N, self.prec)
