"""Acoustic fluid kernels in the time domain (paper §4.4, Eqs. 58–62) and the acoustic
response function H_1 (Fig. 6) in its two limits.

Independent reasons for the expected numbers:
* the reflection pieces against the generated closed forms ĉ_i(1, s), ĉ_q(1, s) (Laplace domain);
* jumps from geometric acoustics: a cylindrical front's amplitude goes like r^{-1/2}, a rigid wall
  doubles the pressure it feels (c_i: −1, then 2√α from the outer wall, −2 after each round trip;
  C_n^n: 1, then 2; C_m^n, m ≠ n: 0 by orthogonality, Parseval);
* c_i(0⁺) = −1/Ω, C_m^n(0⁺) = δ_mn/Ω from the initial-value theorem on the transforms;
* before the first reflection c_i(t) is the unconfined kernel L⁻¹[−K₁/(κK₀ + K₁)], inverted here
  by an independent fixed-Talbot rule on scipy's K_ν;
* causality (no dependence on α before a wave has come back), limits Ω → 0 (potential flow, exact
  modal solution) and Ω → ∞ (in vacuo), whose rates are measured.
"""
import json
import math
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import scipy.special as sc

from fsilib import beam
from fsilib.figures.fig6 import acoustic_response_function
from fsilib.fluids import Acoustic, InVacuo, Potential
from fsilib.kernels import acoustic_fronts, fluid_kernel, front_powers, mode_slope_products, weight_moments
from fsilib.laplace import invert
from fsilib.modal import ModalSolution

ROOT = Path(__file__).resolve().parent.parent
ALPHA, GAMMA = 2.0, 0.2


def talbot(F, t, M=32):
    """Fixed Talbot rule (Abate & Valkó 2004) in double precision: independent of fsilib.laplace."""
    r = 2 * M / (5 * t)
    th = np.arange(1, M) * np.pi / M
    cot = 1 / np.tan(th)
    s = r * th * (cot + 1j)
    sig = th + (th * cot - 1) * cot
    return r / M * (0.5 * (np.exp(r * t) * F(np.array([r + 0j]))[0]).real
                    + np.sum((np.exp(t * s) * F(s) * (1 + 1j * sig)).real))


def g_unconfined(kap):
    """K₁(κ)/(κK₀(κ) + K₁(κ)): the radiation kernel of the unconfined cylinder (scipy; e^κ scaling cancels)."""
    return sc.kve(1, kap) / (kap * sc.kve(0, kap) + sc.kve(1, kap))


# ------------------------------------------------------------------------- the decomposition
@pytest.mark.parametrize("q", [0, 1, 5])
def test_reflection_pieces_sum_to_c_q(q):
    fl = Acoustic(ALPHA, GAMMA, 1.0)
    s = np.array([0.5 + 3j, 1.0 + 0.2j, 3 + 40j, 0.7 - 11j, 2.0])
    total = fl.reflection_pieces(s, "c_q", 80, q=q).sum(axis=1)
    assert np.max(np.abs(total / fl.c_q(1.0, s, q) - 1)) < 1e-12


@pytest.mark.parametrize("alpha", [2.0, 1.5])
def test_reflection_pieces_sum_to_c_i(alpha):
    fl = Acoustic(alpha, GAMMA, 1.0)
    s = np.array([0.5 + 3j, 1.0 + 0.2j, 3 + 40j, 0.7 - 11j, 2.0])
    total = fl.reflection_pieces(s, "c_i", 200).sum(axis=1)
    assert np.max(np.abs(total / fl.c_i(1.0, s) - 1)) < 1e-12


def test_front_jumps_are_geometric_acoustics():
    for alpha in (2.0, 1.5, 3.0):
        fl = Acoustic(alpha, GAMMA, 1.0)
        fi = fl.front_series("c_i", 6)[:, 1]
        expect = [-1] + [2 * math.sqrt(alpha) if j % 2 else -2 for j in range(1, 7)]
        assert np.allclose(fi, expect, rtol=0, atol=1e-13)
        fq = fl.front_series("c_q", 4)[:, 1]
        assert np.allclose(fq, [1, 2, 2, 2, 2], rtol=0, atol=1e-13)
    # the slope coefficient Σ_q Δ_q (qπ)² φ_m^q φ_n^q = ∫ φ_m' φ_n' (the q-sum converges like 1/Q)
    S = mode_slope_products(3)
    P = beam.projections(3, 4000)
    w = np.where(np.arange(4001) == 0, 1.0, 2.0) * (np.arange(4001) * np.pi) ** 2
    direct = (P * w) @ P.T
    assert np.max(np.abs(direct - S)) < 1e-2 * np.max(np.abs(S))


# ------------------------------------------------------------------------- c_i(t)
def test_c_i_initial_value_and_unconfined_start():
    for Om in (1.0, 2.0):
        fl = Acoustic(ALPHA, GAMMA, Om)
        t = np.array([1e-3, 2e-3, 0.3, 0.6])
        k = fluid_kernel(fl, "c_i", t)
        # c_i(0+) = −1/Ω (initial-value theorem): linear extrapolation of the first two points
        c0 = 2 * k.regular[0] - k.regular[1]
        assert abs(c0 + 1 / Om) < 1e-5
        # before the first front t_1 = (α−1)Ω only the unconfined radiation kernel acts
        for tv, v in zip(t[2:], k.regular[2:]):
            if tv * 1 < (ALPHA - 1) * Om:
                ref = talbot(lambda s: -g_unconfined(Om * s), tv)
                assert abs(v - ref) < 1e-9, (Om, tv, v, ref)


def test_c_i_independent_of_alpha_before_the_first_reflection():
    t = np.linspace(0.0, 0.49, 50)           # (α_min − 1)Ω = 0.5 for α = 1.5, Ω = 1
    a = fluid_kernel(Acoustic(2.0, GAMMA, 1.0), "c_i", t).regular
    b = fluid_kernel(Acoustic(1.5, GAMMA, 1.0), "c_i", t).regular
    assert np.max(np.abs(a - b)) < 1e-9
    # and they do differ after it (the rarefaction wave of the outer wall reaches the beam at 0.5)
    t2 = np.array([0.6, 0.8])
    a2 = fluid_kernel(Acoustic(2.0, GAMMA, 1.0), "c_i", t2).regular
    b2 = fluid_kernel(Acoustic(1.5, GAMMA, 1.0), "c_i", t2).regular
    assert np.min(np.abs(a2 - b2)) > 0.5


def _jump(t_grid, values, tj, h):
    """Jump at tj from one-sided linear extrapolations (points tj ± h, tj ± 2h)."""
    i = {round(v, 9): k for k, v in enumerate(t_grid)}
    right = 2 * values[i[round(tj + h, 9)]] - values[i[round(tj + 2 * h, 9)]]
    left = 2 * values[i[round(tj - h, 9)]] - values[i[round(tj - 2 * h, 9)]]
    return right - left


@pytest.mark.parametrize("alpha", [2.0, 1.5])
def test_c_i_jumps_at_the_reflection_times(alpha):
    Om, h = 1.0, 1e-3
    fl = Acoustic(alpha, GAMMA, Om)
    step = (alpha - 1) * Om
    fronts = [step * j for j in range(1, int(4 / step) + 1)]
    t = np.sort(np.concatenate([np.linspace(0.05, 4.0, 80)] + [[f - 2 * h, f - h, f + h, f + 2 * h] for f in fronts]))
    k = fluid_kernel(fl, "c_i", t)
    for j, f in enumerate(fronts, start=1):
        expect = 2 * math.sqrt(alpha) if j % 2 else -2.0
        assert abs(_jump(t, k.regular, f, h) - expect / Om) < 1e-3, (j, f)
    # located: the largest increments of the sampled kernel sit at the fronts
    fine = np.linspace(0.0, 4.0, 4001)
    d = np.abs(np.diff(fluid_kernel(fl, "c_i", fine).regular))
    big = np.sort(fine[1:][np.argsort(d)[-len(fronts):]])
    assert np.allclose(big, fronts, atol=1.5e-3)


def test_c_i_two_dehoog_settings_agree():
    fl = Acoustic(ALPHA, GAMMA, 1.0)
    t = np.linspace(0.0, 8.0, 401)           # includes every front t = 1, 2, ... (right limits)
    a = fluid_kernel(fl, "c_i", t, max_frequency=100.0)
    b = fluid_kernel(fl, "c_i", t, max_frequency=200.0, order=5)
    diff = np.abs(a.regular - b.regular)
    assert np.max(diff) < 1e-8
    assert np.all(diff <= a.error_estimate + b.error_estimate + 1e-12)


def test_c_i_agrees_with_plain_fourier_inversion_away_from_jumps():
    """The old route (only the jump at t = 0 subtracted) is ~1e-2 accurate: it agrees within its own estimate."""
    fl = Acoustic(ALPHA, GAMMA, 1.0)
    t = np.linspace(0.05, 6.0, 120)
    plain = invert(lambda s: fl.c_i(1.0, s) + 1 / s, t, method="dehoog", max_frequency=100.0,
                   singularities="imaginary-axis-infinite")
    new = fluid_kernel(fl, "c_i", t)
    away = np.min(np.abs(t[:, None] - np.arange(0, 8)[None, :]), axis=1) > 0.2
    d = np.abs(new.regular - (plain.values - 1.0))[away]
    assert np.all(d <= plain.error_estimate[away] + 1e-9)
    assert np.max(d) < 5e-2


# ------------------------------------------------------------------------- C_m^n(t)
def test_C_initial_values_and_jumps():
    fl = Acoustic(ALPHA, GAMMA, 1.0)
    h = 0.01
    # C_m^2(0+) = δ_m2/Ω (Parseval): quadratic extrapolation from t = h, 2h, 3h (C is smooth after 0+)
    t0 = np.array([h, 2 * h, 3 * h])
    k0 = {m: fluid_kernel(fl, "C", t0, m=m, n=2, N=3).regular for m in (1, 2, 3)}
    for m, v in k0.items():
        c0 = 3 * v[0] - 3 * v[1] + v[2]
        assert abs(c0 - (1.0 if m == 2 else 0.0)) < 1e-4, (m, c0)
    # C_1^2 and C_3^2 start at zero and stay small early (orthogonality of the in vacuo modes)
    for m in (1, 3):
        assert np.max(np.abs(k0[m])) < 1e-3
    # jump at the first reflection t_1 = 2(α−1)Ω: 2 for C_2^2, none for m ≠ n. Right of the front C
    # has a (t − t_1)^{3/2} term (module docstring of fsilib.kernels, size ~0.8 h^{3/2} = 8e-4)
    tj = 2 * (ALPHA - 1)
    t = np.array([tj - 3 * h, tj - 2 * h, tj - h, tj + h, tj + 2 * h, tj + 3 * h])
    for m in (1, 2, 3):
        v = fluid_kernel(fl, "C", t, m=m, n=2, N=3).regular
        jump = (3 * v[3] - 3 * v[4] + v[5]) - (3 * v[2] - 3 * v[1] + v[0])
        assert abs(jump - (2.0 if m == 2 else 0.0)) < 5e-3, (m, jump)
    # initial-value theorem on the transform itself: Ω s Ĉ(s) → I (large real s)
    big = fl.kernels(np.array([1e4 + 0j]), 3).C[0]
    assert np.max(np.abs(1e4 * big - np.eye(3))) < 1e-3


def test_weight_moments_closed_forms():
    """The ζ-regularised moments D_j = Σ_q Δ_q φ_m^q φ_n^q q^{2j} and the large-q terms r_i q^{−4i} of the
    weight, inputs of the front expansion (derivations.acoustic step 7), against closed forms from the
    beam equation φ'''' = λ⁴φ and the clamped-free conditions. With k = qπ the cosine coefficients obey
    k²φ^q = −(φ'')^q + (−1)^q φ'(1) and k⁴φ^q = λ⁴φ^q + φ'''(0) + (−1)^q k²φ'(1); Parseval
    (Σ Δ_q f^q g^q = ∫fg, Σ Δ_q f^q = f(0), Σ Δ_q (−1)^q f^q = f(1)) with ζ(0) = −1/2, η(0) = 1/2,
    ζ(−2l) = η(−2l) = 0 (l ≥ 1) gives D_0 = δ_mn, D_1 = S_mn/π², D_2 = λ⁴δ_mn/π⁴, D_4 = λ⁸δ_mn/π⁸,
    D_3 = [λ_n⁴S_mn + λ_m⁴φ_m(1)φ_n'(1) − φ_m''(0)φ_n'''(0)]/π⁶, and the smooth part of
    φ_m^q φ_n^q = [φ_m'''(0)φ_n'''(0) + k⁴φ_m'(1)φ_n'(1)]/((k⁴ − λ_m⁴)(k⁴ − λ_n⁴)) gives r_1, r_2;
    S_mn = ∫φ_m'φ_n' by Gauss–Legendre quadrature. D_5 has no such form: it must not depend on where
    the direct sum hands over to the closed-form tail. Tolerances: double-precision rounding (the
    moments are summed at 45 digits; S and the end values carry ~1e-15 relative)."""
    S = mode_slope_products(3)
    ph = lambda k, z, d: beam.mode_shape(k, z, derivative=d)  # noqa: E731
    for m, n in [(1, 1), (1, 2), (2, 2), (1, 3), (3, 2)]:
        D, r = weight_moments(m, n)
        lm, ln, dl = beam.eigenvalue(m), beam.eigenvalue(n), float(m == n)
        d3 = (ln ** 4 * S[m - 1, n - 1] + lm ** 4 * ph(m, 1.0, 0) * ph(n, 1.0, 1) - ph(m, 0.0, 2) * ph(n, 0.0, 3))
        expect = [dl, S[m - 1, n - 1] / math.pi ** 2, dl * lm ** 4 / math.pi ** 4, d3 / math.pi ** 6,
                  dl * lm ** 8 / math.pi ** 8]
        for j, (v, e) in enumerate(zip(D, expect)):
            assert abs(v - e) < 1e-13 * max(1.0, abs(e)), (m, n, j, v, e)
        r1 = 2 * ph(m, 1.0, 1) * ph(n, 1.0, 1) / math.pi ** 4
        r2 = 2 * (ph(m, 1.0, 1) * ph(n, 1.0, 1) * (lm ** 4 + ln ** 4) + ph(m, 0.0, 3) * ph(n, 0.0, 3)) / math.pi ** 8
        assert abs(r[0] - r1) < 1e-14 * abs(r1) and abs(r[1] - r2) < 1e-13 * abs(r2)
        D_late = weight_moments(m, n, split=160)[0]
        assert abs(D_late[5] - D[5]) < 1e-13 * max(1.0, abs(D[5]))
    # at 30 digits (the mpmath path of the kernels)
    D30 = weight_moments(2, 2, digits=30)[0]
    with mpmath.workdps(30):
        lam = beam.eigenvalue(2, digits=30)
        assert abs(D30[2] - lam ** 4 / mpmath.pi ** 4) < mpmath.mpf(10) ** -28
        assert abs(D30[4] - lam ** 8 / mpmath.pi ** 8) < mpmath.mpf(10) ** -27


def _triangular(d, nu0, sigma):
    """e_i with Σ_i e_i (s+σ)^{−(ν₀+i)} = Σ_i d_i s^{−(ν₀+i)} to the order of d (written afresh here)."""
    e = []
    for i, di in enumerate(d):
        acc = di
        for p in range(i):
            b = 1.0
            for l in range(i - p):
                b *= (-(nu0 + p) - l) / (l + 1)
            acc -= e[p] * b * sigma ** (i - p)
        e.append(acc)
    return e


def _bromwich_C(fl, t, N=2, order=10, c=1.0, W=120.0, h=0.5, nodes=10, sigma=2.0):
    """C_m^n(t) for all m, n ≤ N by an inversion independent of fsilib.laplace: the Bromwich integral
    f(t) = (1/π) ∫₀^W Re[e^{(c+iω)t} F(c + iω)] dω by composite Gauss–Legendre quadrature (panels h,
    ``nodes`` points; no periodisation, no continued fraction) of F = Ĉ − Σ_k e^{−t_k s} Σ_ν e_ν (s+σ)^{−ν},
    the front terms of :func:`fsilib.kernels.acoustic_fronts` rewritten here with σ = 2 (the library
    uses 1) for every front up to max(t) + 14 at full order (later fronts are damped by
    e^{−c(t_k − t)} < 1e-6 and contribute ≲ 1e-6/(πW·14) to the truncated integral), added back in
    closed form, x^{ν−1}e^{−σx}/Γ(ν). F falls like ω^{−13/2}: the truncation at W = 120 is ≤ 3e-11
    (measured against W = 400, 16 nodes). 2400 samples of Ĉ (N = 2): ~1.5 s."""
    x, wg = np.polynomial.legendre.leggauss(nodes)
    edges = np.arange(0.0, W + h / 2, h)
    om = ((edges[:-1, None] + edges[1:, None]) / 2 + h / 2 * x[None, :]).ravel()
    wt = np.tile(wg * h / 2, len(edges) - 1)
    s = c + 1j * om
    C = fl.kernels(s, N).C
    nus = np.array(front_powers("C", order))
    out = np.zeros((len(t), N, N))
    for m in range(1, N + 1):
        for n in range(m, N + 1):
            fam = []
            for tk, d in acoustic_fronts(fl, "C", (max(t) + 14) / 4, m=m, n=n, order=order):
                for frac in (0.0, 0.5):
                    sel = np.nonzero(nus % 1 == frac)[0]
                    fam.append((tk, nus[sel[0]], _triangular(d[sel], nus[sel[0]], sigma)))
            F = C[:, n - 1, m - 1] - sum(np.exp(-tk * s) * sum(ei * (s + sigma) ** -(nu0 + i) for i, ei in enumerate(e))
                                         for tk, nu0, e in fam)
            for k, tv in enumerate(t):
                val = np.sum(wt * (np.exp(s * tv) * F).real) / math.pi
                val += sum(math.exp(-sigma * (tv - tk)) * ei * (tv - tk) ** (nu0 + i - 1) / math.gamma(nu0 + i)
                           for tk, nu0, e in fam if tv >= tk for i, ei in enumerate(e))
                out[k, m - 1, n - 1] = out[k, n - 1, m - 1] = val
    return out


def _away(t, step, h):
    return np.min(np.abs(t[:, None] - step * np.arange(0, 40)[None, :]), axis=1) > h


def test_C_two_dehoog_settings_agree_to_1e_8():
    """Two de Hoog settings agree away from the jumps to 1e-8. Settings: max_frequency 60 and
    100 (different sample sets, heads of 200 vs 330 directly summed terms, different QD tails) on
    0 ≤ t ≤ 5: fronts of C at 0, 2, 4 (jumps 1, 2, 2 for C_n^n, slope jumps only for C_1^2), of c_i at
    every integer. The remainder after the subtraction is continuous, so no neighbourhood of the jumps
    has to be left out: the bound holds at every grid point, the fronts (right limits) included
    (measured on this grid: 4.6e-10 for C_2^2, 1.6e-10 for C_1^2, 6.7e-11 for C_1^1, 1e-11 for c_i,
    largest in the small-t band t ≤ 0.2). Tolerance: the issue's. The singular part to s^{−3} only
    (order 4, the default before derivations.acoustic step 7) leaves the high vertical modes'
    (t − t_k)^{5/2}, (t − t_k)^3, … terms to the series: the same comparison gives 8e-7 at the
    fronts and 1.6e-8 with a neighbourhood of 0.05 left out (asserted: > 1e-7)."""
    fl = Acoustic(ALPHA, GAMMA, 1.0)
    t = np.linspace(0.0, 5.0, 101)
    for m, n in [(1, 1), (1, 2), (2, 2)]:
        a = fluid_kernel(fl, "C", t, m=m, n=n, N=2, max_frequency=60.0)
        b = fluid_kernel(fl, "C", t, m=m, n=n, N=2, max_frequency=100.0)
        diff = np.abs(a.regular - b.regular)
        assert np.max(diff) < 1e-8, (m, n, np.max(diff))
        assert np.all(diff <= a.error_estimate + b.error_estimate)
    old = [fluid_kernel(fl, "C", t, m=2, n=2, N=2, max_frequency=f, order=4).regular for f in (60.0, 100.0)]
    assert np.max(np.abs(old[0] - old[1])) > 1e-7
    ci = [fluid_kernel(fl, "c_i", t, max_frequency=f).regular for f in (60.0, 100.0)]
    assert np.max(np.abs(ci[0] - ci[1])) < 1e-8
    fr = acoustic_fronts(fl, "C", 5.0, m=2, n=2)
    assert [round(f, 12) for f, _ in fr[:4]] == [0.0, 2.0, 4.0, 6.0]


def test_C_agrees_with_an_independent_bromwich_inversion():
    """C_1^1, C_1^2, C_2^2 from de Hoog's method (fsilib.laplace; the grid and max_frequency = 100 of
    the previous test, whose memoised samples it reuses) against the Bromwich integral done by
    Gauss–Legendre quadrature on Re s = 1 (:func:`_bromwich_C`: no Fourier series, no QD, its own
    basis σ = 2 for the subtracted fronts), on 0 ≤ t ≤ 5, the fronts t = 0, 2, 4 (right limits)
    included. Measured: ≤ 8e-11 for t > 0.25; 6e-10 (C_2^2) in the small-t bands, the same for
    max_frequency 60 and 100: the samples there reach |s| ≈ 700, where the double-precision Ĉ caps its
    q-sum (fluids.acoustic.DIRECT_CAP), amplified by e^{at}/T ≈ 2e3; de Hoog's error estimate covers
    it. Also measured: Bromwich with W = 400 and 16 nodes changes the reference by ≤ 3e-11; de Hoog at
    20 digits (t = 1.3, 2, 2.5) differs from double by ≤ 6e-12. Tolerances: 1e-9 for t > 0.25 (the
    Bromwich truncation 3e-11 plus de Hoog's estimate there, ≤ 4e-10), the issue's 1e-8 everywhere,
    and the error estimate must cover the difference."""
    fl = Acoustic(ALPHA, GAMMA, 1.0)
    t = np.linspace(0.0, 5.0, 101)
    ref = _bromwich_C(fl, t)
    for m, n in [(1, 1), (1, 2), (2, 2)]:
        k = fluid_kernel(fl, "C", t, m=m, n=n, N=2, max_frequency=100.0)
        err = np.abs(k.regular - ref[:, m - 1, n - 1])
        assert np.max(err[t > 0.25]) < 1e-9 and np.max(err) < 1e-8, (m, n, np.max(err))
        assert np.all(err <= k.error_estimate + 3e-11)


# ------------------------------------------------------------------------- CLI contract
@pytest.mark.parametrize("args, key", [(["--name", "c_i", "--t", "0.5,1.5"], "c_i"),
                                       (["--name", "C", "--m", "2", "--n", "2", "--t", "0.5"], "C")])
def test_cli_kernel(args, key):
    cmd = [sys.executable, "-m", "fsilib", "kernel", "--fluid", "acoustic", "--Omega", "1", "--alpha", "2",
           "--gamma", "0.2"] + args + ["--json"]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert len(out[key]) == len(out["error_estimate"]) == len(out["t"])
    assert all(0 <= e < 1e-8 for e in out["error_estimate"])
    if key == "c_i":   # t = 0.5 is before the first front: the unconfined kernel (Talbot)
        assert abs(out["c_i"][0] - talbot(lambda s: -g_unconfined(s), 0.5)) < 1e-9
    else:              # t = 0.5 < 2: the unconfined kernel Σ_q Δ_q φ_2^q φ_2^q L⁻¹[g(κ_q)] (q ≤ 60 by Talbot)
        # κ_q = s (1 + (qπγ/s)²)^{1/2}: branch cut on [−iqπγ, iqπγ], inside the contour (r π/2 = 60 > 37.7)
        P = beam.projections(2, 60)[1]
        ref = sum((1 if q == 0 else 2) * P[q] ** 2
                  * talbot(lambda s, q=q: g_unconfined(s * np.sqrt(1 + (q * np.pi * 0.2 / s) ** 2)), 0.5, M=48)
                  for q in range(61))
        assert abs(out["C"][0] - ref) < 1e-6


# ------------------------------------------------------------------------- H_1 limits (Fig. 6)
def _H1(fluid, t, N):
    return acoustic_response_function(fluid, 1.0, 0.125, t, N=N)[0][:, 0]


def test_H1_tends_to_potential_as_Omega_to_0():
    t = np.linspace(0.0, 8.0, 161)
    N = 2
    pot = ModalSolution(Potential(ALPHA, GAMMA), N, 1.0, 0.125).response_function(t)[:, 0]
    errs = [np.max(np.abs(_H1(Acoustic(ALPHA, GAMMA, Om), t, N) - pot)) for Om in (0.02, 0.01, 0.005)]
    rates = [errs[0] / errs[1], errs[1] / errs[2]]
    # compressibility enters as (Ω s)² (log Ω s for q = 0): the difference falls like Ω² (ratio ≈ 4;
    # measured 6.8 from Ω = 0.04 to 0.02, where the first acoustic frequency ~π/(2Ω) nears ω_2 = 22)
    assert errs[2] < 1e-3 and all(3.0 < r < 5.0 for r in rates), (errs, rates)


def test_H1_tends_to_in_vacuo_as_Omega_to_infinity():
    t = np.linspace(0.0, 4.0, 81)
    N = 1
    vac = ModalSolution(InVacuo(), N, 1.0, 0.125).response_function(t)[:, 0]
    errs = [np.max(np.abs(_H1(Acoustic(ALPHA, GAMMA, Om), t, N) - vac)) for Om in (4.0, 8.0, 16.0)]
    rates = [errs[0] / errs[1], errs[1] / errs[2]]
    # the fluid force is ~ M Ĉ ~ M/(Ω s): the difference falls like 1/Ω (ratio ≈ 2)
    assert all(1.6 < r < 2.5 for r in rates), (errs, rates)
