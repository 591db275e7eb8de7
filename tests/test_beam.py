"""fsilib.beam: eigenvalues, mode shapes and projections of the clamped-free beam (paper §2, Eqs. 1–9).

Every expected value has a reason independent of fsilib's code: the paper's printed λ_n, the
asymptotics of 1 + cos λ cosh λ = 0 derived by hand, Eq. (6) written out here and evaluated at high
precision, the boundary conditions (Eq. 2), the orthonormality (Eq. 7), quadrature of Eq. (9) and
Parseval's identity for the cosine series.
"""
import math

import mpmath
import numpy as np
import pytest

from fsilib import beam
from fsilib.cases import PAPER_LAMBDAS

EPS = np.finfo(float).eps


def gauss_legendre(panels=16, points=40):
    """Composite Gauss–Legendre nodes and weights on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(points)
    edges = np.linspace(0.0, 1.0, panels + 1)
    a, b = edges[:-1, None], edges[1:, None]
    return ((b - a) / 2 * x + (a + b) / 2).ravel(), ((b - a) / 2 * w).ravel()


def eq6_mp(lam, z, derivative=0):
    """Eq. (6) as printed and its z-derivatives, evaluated with mpmath at the current precision."""
    s = (mpmath.cos(lam) + mpmath.cosh(lam)) / (mpmath.sin(lam) + mpmath.sinh(lam))
    x = lam * z
    ch, sh, c, sn = mpmath.cosh(x), mpmath.sinh(x), mpmath.cos(x), mpmath.sin(x)
    forms = [ch - c + s * (sn - sh), sh + sn + s * (c - ch), ch + c - s * (sn + sh), sh - sn - s * (c + ch)]
    return lam**derivative * forms[derivative]


# ------------------------------------------------------------------------------------------- λ_n
def test_paper_eigenvalues_to_printed_digits():
    lam = beam.eigenvalues(5)
    assert np.all(np.abs(lam - np.array(PAPER_LAMBDAS)) <= 0.5e-4 + 1e-12)
    lam30 = beam.eigenvalues(5, digits=30)
    assert [round(float(v), 4) for v in lam30] == list(PAPER_LAMBDAS)


def test_eigenvalue_asymptotics():
    """λ = λ⁰ + δ, λ⁰ = (n − 1/2)π, ε = (−1)^{n+1}: cos λ = −ε sin δ, so 1 + cos λ cosh λ = 0 gives
    sin δ = 2εu/(e^{δ} + u² e^{−δ}), u = e^{−λ⁰}: δ = 2εu − 4u² + O(u³) (by hand)."""
    with mpmath.workdps(60):
        for n in range(2, 13):
            lam = beam.eigenvalue(n, digits=50)
            lam0 = (n - mpmath.mpf(1) / 2) * mpmath.pi
            u, eps = mpmath.exp(-lam0), (-1) ** (n + 1)
            delta = lam - lam0
            assert abs(delta / (2 * eps * u) - 1) <= 3 * u
            assert abs((delta - 2 * eps * u) / u**2 + 4) <= 20 * u
    # beyond n ≈ 20 the correction is below one ulp: the double-precision root is λ⁰ rounded
    for n in (25, 60, 200):
        assert abs(beam.eigenvalue(n) - (n - 0.5) * math.pi) <= 2 * EPS * n * math.pi


@pytest.mark.parametrize("n", list(range(1, 11)) + [37, 50, 99, 150, 200])
def test_eigenvalue_50_digits_solves_characteristic_equation(n):
    lam = beam.eigenvalue(n, digits=50)
    with mpmath.workdps(120):
        f = 1 + mpmath.cos(lam) * mpmath.cosh(lam)
        df = -mpmath.sin(lam) * mpmath.cosh(lam) + mpmath.cos(lam) * mpmath.sinh(lam)
        assert abs(f / df) / lam < mpmath.mpf(10) ** -45  # relative distance to the root (Newton step)
    # and the double-precision root is the correctly rounded one (within 1 ulp)
    assert abs(beam.eigenvalue(n) - float(lam)) <= EPS * float(lam)


def test_eigenvalues_cached_and_consistent():
    assert beam.eigenvalue(7, digits=40) is beam.eigenvalue(7, digits=40)
    lam = beam.eigenvalues(12)
    n = np.arange(1, 13)
    # one root of cos λ = −sech λ in each interval ((n−1)π, nπ), on the side of (n−1/2)π where sech is
    assert lam.shape == (12,) and np.all((lam > (n - 1) * np.pi) & (lam < n * np.pi))
    lam30 = beam.eigenvalues(12, digits=30)
    with mpmath.workdps(30):
        assert all(mpmath.sign(lam30[i] - (i + mpmath.mpf(1) / 2) * mpmath.pi) == (-1) ** i for i in range(12))
    W = 0.3
    assert np.allclose(beam.frequencies(12, W), W * lam**2, rtol=1e-15)
    om = beam.frequencies(3, W, digits=30)
    with mpmath.workdps(30):
        assert om.dtype == object and abs(om[0] - mpmath.mpf(W) * beam.eigenvalue(1, 30) ** 2) < 1e-28


# ------------------------------------------------------------------------------------- φ_n(z)
def test_orthonormality_double():
    z, w = gauss_legendre()
    Phi = np.array([beam.mode_shape(n, z) for n in range(1, 31)])
    G = (Phi * w) @ Phi.T
    err = np.max(np.abs(G - np.eye(30)))
    assert err < 1e-12, err


def test_orthonormality_30_digits():
    with mpmath.workdps(30):
        for n in range(1, 4):
            for m in range(n, 4):
                val = mpmath.quad(lambda x: beam.mode_shape(n, x, digits=30) * beam.mode_shape(m, x, digits=30),
                                  mpmath.linspace(0, 1, 5))
                assert abs(val - (n == m)) < mpmath.mpf(10) ** -25, (n, m, val)


def test_boundary_conditions_every_mode():
    """φ(0) = φ'(0) = φ''(1) = φ'''(1) = 0 (Eq. 2), scaled by λ^k; rounding of λ_n alone gives ~ ulp(λ_n)."""
    for n in range(1, 201):
        lam = beam.eigenvalue(n)
        r = [beam.mode_shape(n, 0.0), beam.mode_shape(n, 0.0, 1) / lam,
             beam.mode_shape(n, 1.0, 2) / lam**2, beam.mode_shape(n, 1.0, 3) / lam**3]
        assert max(abs(v) for v in r) <= 16 * EPS * lam, (n, r)
    for n in (1, 2, 5, 30):
        lam = beam.eigenvalue(n, digits=30)
        with mpmath.workdps(30):
            r = [beam.mode_shape(n, 0, 0, 30), beam.mode_shape(n, 0, 1, 30) / lam,
                 beam.mode_shape(n, 1, 2, 30) / lam**2, beam.mode_shape(n, 1, 3, 30) / lam**3]
            assert max(abs(v) for v in r) < mpmath.mpf(10) ** -27 * lam, (n, r)


def test_tip_value():
    """φ_n(1) = 2(−1)^{n+1} for the clamped-free modes normalised by Eq. (7) (Blevins)."""
    for n in range(1, 101):
        assert abs(beam.mode_shape(n, 1.0) - 2 * (-1) ** (n + 1)) < 1e-13


def test_stable_form_matches_high_precision_eq6_at_n50():
    """At n = 50 (λ ≈ 155.5) Eq. (6) cancels e^{λ} ≈ 1e67 — evaluated at 50 + 68 digits it is good
    to 50 digits; the double-precision stable form must agree to 1e-12 (φ^{(k)}/λ^k, absolute)."""
    n = 50
    z = np.linspace(0.0, 1.0, 201)
    lam = beam.eigenvalue(n, digits=50)
    with mpmath.workdps(50 + int(float(lam) / math.log(10)) + 5):
        ref = [[float(eq6_mp(lam, mpmath.mpf(float(x)), d) / lam**d) for x in z] for d in range(4)]
    lam_d = beam.eigenvalue(n)
    for d in range(4):
        got = beam.mode_shape(n, z, derivative=d) / lam_d**d
        err = np.max(np.abs(got - np.array(ref[d])))
        assert err < 1e-12, (d, err)
    # and Eq. (6) evaluated naively in double precision is useless there (that is why the stable form exists)
    naive = beam.mode_shape_eq6(n, z)
    assert not np.all(np.abs(naive - np.array(ref[0])) < 1e-3)


def test_mode_shape_high_precision_matches_eq6():
    """At 40 digits the stable form agrees with Eq. (6) evaluated at 40 + 20 digits (Eq. 6 loses
    log10(e^{λ}) ≈ 12 digits at n = 9 to cancellation)."""
    for n in (1, 4, 9):
        lam = beam.eigenvalue(n, digits=40)
        for x in ("0.1", "0.5", "0.93"):
            with mpmath.workdps(40):
                x = mpmath.mpf(x)
            for d in range(4):
                a = beam.mode_shape(n, x, d, digits=40)
                with mpmath.workdps(60):
                    assert abs(a - eq6_mp(lam, x, d)) < mpmath.mpf(10) ** -38 * lam ** (d + 1)


def test_mode_shape_shapes():
    assert isinstance(beam.mode_shape(3, 0.5), float)
    assert beam.mode_shape(3, np.zeros((2, 3))).shape == (2, 3)
    v = beam.mode_shape(3, [0.2, 0.4], digits=20)
    assert v.dtype == object and v.shape == (2,) and isinstance(v[0], mpmath.mpf)
    assert isinstance(beam.mode_shape(3, 0.5, digits=20), mpmath.mpf)


# ------------------------------------------------------------------------------------ φ_m^q
def test_projections_match_quadrature_double():
    z, w = gauss_legendre()
    N, Q = 10, 40
    P = beam.projections(N, Q)
    assert P.shape == (N, Q + 1)
    Phi = np.array([beam.mode_shape(n, z) for n in range(1, N + 1)])
    ref = (Phi * w) @ np.cos(np.pi * np.outer(z, np.arange(Q + 1)))
    assert np.max(np.abs(P - ref)) < 1e-13
    assert np.allclose(beam.phi0(N), P[:, 0], rtol=0, atol=1e-16)


def test_projections_match_quadrature_30_digits():
    P = beam.projections(3, 5, digits=30)
    assert P.dtype == object
    with mpmath.workdps(30):
        for m in (1, 3):
            lam = beam.eigenvalue(m, digits=30)
            for q in (0, 1, 4, 5):
                ref = mpmath.quad(lambda x: eq6_mp(lam, x) * mpmath.cos(q * mpmath.pi * x), mpmath.linspace(0, 1, 5))
                assert abs(P[m - 1, q] - ref) < mpmath.mpf(10) ** -25, (m, q)
        # φ^0 = 2σ/λ
        assert abs(beam.phi0(3, digits=30)[2] - P[2, 0]) < mpmath.mpf(10) ** -28
    Pd = beam.projections(3, 5)
    assert np.max(np.abs(Pd - np.array(P, dtype=float))) < 1e-15


def test_parseval_identity():
    """∫φ_mφ_n = φ_m^0 φ_n^0 + 2 Σ_{q≥1} φ_m^q φ_n^q = δ_mn (Eq. 7 in the cosine basis); tail ~ Q⁻³."""
    N, Q = 9, 100_000
    P = beam.projections(N, Q)
    G = np.outer(P[:, 0], P[:, 0]) + 2 * P[:, 1:] @ P[:, 1:].T
    assert np.max(np.abs(G - np.eye(N))) < 1e-11


def test_cosine_series_converges_to_mode_shape():
    """Σ_q Δ_q φ_m^q cos(qπz) → φ_m(z); the error is at most the tail Σ_{q>Q} 2|φ_m^q| and, at z = 1
    where (−1)^q cos(qπ) = 1, equals it to leading order."""
    z = np.linspace(0.0, 1.0, 41)
    N = 4
    for Q in (2000, 20000):
        P = beam.projections(N, Q)
        delta = np.full(Q + 1, 2.0)
        delta[0] = 1.0
        C = np.cos(np.pi * np.outer(np.arange(Q + 1), z))
        S = (P * delta) @ C
        # Σ_{Q<q≤40Q} 2|φ_m^q| summed, plus Σ_{q>40Q} 2|φ_m^q| ≤ 4λ|τ|/(π² · 40Q) · (1 + 1e-6) (q⁻² tail)
        parts = beam.projection_parts(N)
        tail_bound = (2 * np.sum(np.abs(beam.projections(N, 40 * Q)[:, Q + 1:]), axis=1)
                      + 4 * parts.lambda_n * np.abs(parts.tau) / (np.pi**2 * 40 * Q) * (1 + 1e-6))
        for m in range(1, N + 1):
            err = S[m - 1] - beam.mode_shape(m, z)
            assert np.max(np.abs(err)) <= 1.01 * tail_bound[m - 1] + 1e-12
            assert abs(err[-1]) > 0.9 * tail_bound[m - 1] - 1e-12
    assert tail_bound[0] < 2e-4  # and it does converge (tail ~ 1/Q)


def test_projection_parts():
    N = 6
    parts = beam.projection_parts(N)
    q = np.arange(0, 301)
    sign = (-1.0) ** q
    assert np.allclose(sign * parts.even(q) + parts.odd(q), beam.projections(N, 300), rtol=0, atol=1e-16)
    assert np.array_equal(parts.value(q), beam.projections(N, 300))
    # large-q expansions: Σ_j a_j k^{-(4j+2)}, Σ_j b_j k^{-(4j+4)}
    a, b = parts.coefficients(6)
    for qq in (50, 1000):
        k = qq * np.pi
        e = sum(a[:, j] * k ** -(4 * j + 2) for j in range(6))
        o = sum(b[:, j] * k ** -(4 * j + 4) for j in range(6))
        assert np.allclose(e, parts.even([qq])[:, 0], rtol=1e-14, atol=0)
        assert np.allclose(o, parts.odd([qq])[:, 0], rtol=1e-14, atol=0)
    # φ_m^q q² → 2λ_m τ_m (−1)^q/π² (the q⁻² decay the fluid models must sum)
    P = beam.projections(N, 100_000)
    assert np.allclose(P[:, -1] * (100_000 * np.pi) ** 2, 2 * parts.lambda_n * parts.tau, rtol=1e-8)
    # high precision agrees
    pm = beam.projection_parts(3, digits=30)
    with mpmath.workdps(30):
        v = pm.value([0, 7, 250])
        ref = beam.projections(3, 250, digits=30)
        assert all(abs(v[i, c] - ref[i, qq]) < mpmath.mpf(10) ** -28 for i in range(3) for c, qq in enumerate((0, 7, 250)))
        am, bm = pm.coefficients(2)
        assert abs(am[0, 1] - 2 * pm.tau[0] * pm.lambda_n[0] ** 5) < mpmath.mpf(10) ** -27


# ------------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("call, name", [
    (lambda: beam.eigenvalue(0), "n"),
    (lambda: beam.eigenvalue(2.0), "n"),
    (lambda: beam.eigenvalue(1.5), "n"),
    (lambda: beam.eigenvalue(True), "n"),
    (lambda: beam.eigenvalue(3, digits=10), "digits"),
    (lambda: beam.eigenvalue(3, digits=True), "digits"),
    (lambda: beam.eigenvalues(0), "N"),
    (lambda: beam.frequencies(3, 0.0), "W"),
    (lambda: beam.frequencies(3, float("nan")), "W"),
    (lambda: beam.mode_shape(0, 0.5), "n"),
    (lambda: beam.mode_shape(2, 1.5), "z"),
    (lambda: beam.mode_shape(2, -0.1), "z"),
    (lambda: beam.mode_shape(2, float("nan")), "z"),
    (lambda: beam.mode_shape(2, [0.1, np.nan]), "z"),
    (lambda: beam.mode_shape(2, True), "z"),
    (lambda: beam.mode_shape(2, "x"), "z"),
    (lambda: beam.mode_shape(2, 1.5, digits=20), "z"),
    (lambda: beam.mode_shape(2, mpmath.mpf("nan"), digits=20), "z"),
    (lambda: beam.mode_shape(2, 0.5, derivative=4), "derivative"),
    (lambda: beam.mode_shape(2, 0.5, digits=14), "digits"),
    (lambda: beam.projections(0, 5), "N"),
    (lambda: beam.projections(3, -1), "Q"),
    (lambda: beam.projections(3, 2.5), "Q"),
    (lambda: beam.phi0(-2), "N"),
    (lambda: beam.projection_parts(3).even([-1]), "q"),
    (lambda: beam.projection_parts(3).coefficients(0), "J"),
])
def test_bad_input(call, name):
    with pytest.raises(ValueError) as info:
        call()
    msg = str(info.value)
    assert msg.startswith(name + " ") and (">=" in msg or "<=" in msg or ">" in msg), msg
