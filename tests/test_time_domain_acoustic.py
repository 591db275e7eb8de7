"""Acoustic fluid kernels in the time domain (paper §4.4, Eqs. 58–62; issue 7) and the acoustic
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

import numpy as np
import pytest
import scipy.special as sc

from fsilib import beam
from fsilib.figures.fig6 import acoustic_response_function
from fsilib.fluids import Acoustic, InVacuo, Potential
from fsilib.kernels import acoustic_fronts, fluid_kernel, mode_slope_products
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


def test_C_two_settings_and_fronts():
    fl = Acoustic(ALPHA, GAMMA, 1.0)
    t = np.linspace(0.0, 5.0, 51)
    a = fluid_kernel(fl, "C", t, m=2, n=2, max_frequency=60.0)
    b = fluid_kernel(fl, "C", t, m=2, n=2, max_frequency=100.0)
    diff = np.abs(a.regular - b.regular)
    # measured 8e-7 (60 vs 100): the remainder's next singularity is (t − t_k)^{5/2} (module docstring)
    assert np.max(diff) < 5e-6
    assert np.all(diff <= a.error_estimate + b.error_estimate)
    fr = acoustic_fronts(fl, "C", 5.0, m=2, n=2)
    assert [round(f, 12) for f, _ in fr[:4]] == [0.0, 2.0, 4.0, 6.0]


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
