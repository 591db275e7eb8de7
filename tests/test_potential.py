"""Potential flow (paper Eqs. 43–47): c_q(r), the added-mass matrix and its q-series tail."""
import math

import mpmath
import numpy as np
import pytest

from fsilib import beam
from fsilib._generated import potential as G
from fsilib.fluids import Potential


@pytest.mark.parametrize("alpha", [1.01, 1.5, 2.0, 50.0])
def test_c0_at_wall_closed_form(alpha):
    # Eq. (44) at r = 1: c_0(1) = (α²+1)/(α²−1), the classical 2-D confined added-mass coefficient
    assert Potential(alpha, 0.2).c_q(1.0, 0) == pytest.approx((alpha**2 + 1) / (alpha**2 - 1), rel=1e-14)


@pytest.mark.parametrize("alpha,q", [(1.01, 1), (1.01, 300), (2.0, 1), (2.0, 7), (50.0, 1), (50.0, 1000)])
def test_cq_solves_bessel_ode_and_both_bcs_at_30_digits(alpha, q):
    gamma = 0.2
    with mpmath.workdps(30):
        a, g = mpmath.mpf(alpha), mpmath.mpf(gamma)
        kap = q * mpmath.pi * g
        f = lambda r: G.cq_mp(r, q, a, g)  # noqa: E731
        scale = abs(f(mpmath.mpf(1)))
        for rv in (1 + (a - 1) * mpmath.mpf(k) / 4 for k in (1, 3)):
            c, d1, d2 = (mpmath.diff(f, rv, n) for n in range(3))
            res = d2 + d1 / rv - (1 / rv**2 + kap**2) * c
            assert abs(res) < 1e-20 * scale * (1 + kap**2)
        assert abs(mpmath.diff(f, mpmath.mpf(1)) + 2) < 1e-20         # c_q'(1) = −Δ_q = −2
        assert abs(mpmath.diff(f, a)) < 1e-20                         # c_q'(α) = 0


def test_mp_and_numpy_backends_agree_without_overflow():
    worst = 0.0
    for alpha in (1.01, 1.2, 2.0, 10.0, 50.0):
        q = np.array([1, 2, 10, 100, 1000])
        r = np.array([1.0, 1 + (alpha - 1) / 3, alpha])
        val = Potential(alpha, 0.2).c_q(r[:, None], q[None, :])
        assert np.all(np.isfinite(val)) and np.all(val >= 0)
        with mpmath.workdps(30):
            ref = np.array([[float(G.cq_mp(mpmath.mpf(rv), int(qv), mpmath.mpf(alpha), mpmath.mpf("0.2")))
                             for qv in q] for rv in r])
        # c_q(α) ~ e^{−κ(α−1)} underflows to 0 for κ(α−1) > 745, as it must in double precision
        normal = ref > 1e-290
        assert np.all(val[~normal] < 1e-290)
        worst = max(worst, float(np.max(np.abs(val[normal] / ref[normal] - 1))))
    assert worst < 1e-12
    # far beyond: q = 10⁶, α = 50 (κα ≈ 3·10⁷): still finite, ~ 2/κ
    v = Potential(50.0, 0.2).c_q(1.0, 10**6)
    assert v == pytest.approx(2 / (1e6 * math.pi * 0.2), rel=1e-5)


@pytest.mark.parametrize("q,alpha", [(1, 2.0), (4, 1.3), (15, 3.0)])
def test_paper_JY_form_equals_IK_form(q, alpha):
    # Eq. (45) as printed, with complex k_q = iqπγ, evaluated by mpmath's J and Y directly. The J/Y
    # form cancels catastrophically (terms ~e^{κα}, result ~e^{−κ(r−1)}): evaluate it at 60 digits.
    gamma = 0.2
    with mpmath.workdps(60):
        k = 1j * q * mpmath.pi * gamma
        dJ = lambda x: mpmath.besselj(1, x, derivative=1)  # noqa: E731
        dY = lambda x: mpmath.bessely(1, x, derivative=1)  # noqa: E731
        for r in (mpmath.mpf(1), (1 + mpmath.mpf(alpha)) / 2):
            jy = -2 / k * (dY(k * alpha) * mpmath.besselj(1, k * r) - dJ(k * alpha) * mpmath.bessely(1, k * r)) / (
                dJ(k) * dY(k * alpha) - dJ(k * alpha) * dY(k))
            ik = Potential(alpha, gamma).c_q(r, q, digits=30)
            assert abs(jy.imag) < 1e-40 * abs(jy) and abs(jy - ik) < 1e-28 * abs(ik)


def test_strip_limit_gamma_to_zero_gives_c0_identity():
    # γ → 0: c_q(1) → Δ_q c_0(1) for every q that matters, and Σ_q Δ_q φ_m^q φ_n^q = δ_mn (Parseval):
    # A → c_0(1)·I. With Δ_q = 1 for q ≥ 1 instead, A would tend to c_0(1)·(I + P0)/2 ≠ c_0 I.
    alpha = 2.0
    c0 = (alpha**2 + 1) / (alpha**2 - 1)
    errs = []
    for gamma in (1e-2, 1e-3):
        A = Potential(alpha, gamma).added_mass(4)
        errs.append(np.max(np.abs(A - c0 * np.eye(4))))
    assert errs[1] < 1e-3 and errs[1] < errs[0] / 5


def test_unconfined_slender_limit_added_mass_coefficient_one():
    # α → ∞, γ → 0: the 2-D unconfined cylinder, added-mass coefficient 1: A → I
    A = Potential(1e3, 1e-3).added_mass(3)
    assert np.max(np.abs(A - np.eye(3))) < 1e-2


@pytest.mark.parametrize("alpha,gamma", [(2.0, 0.2), (1.05, 1.0), (20.0, 0.05)])
def test_added_mass_symmetric_positive_definite(alpha, gamma):
    A = Potential(alpha, gamma).added_mass(9)
    assert np.allclose(A, A.T, rtol=0, atol=1e-15)
    assert np.min(np.linalg.eigvalsh(A)) > 0


def test_q_series_tail_and_its_fourth_power_convergence():
    P = Potential(2.0, 0.2)
    A = P.added_mass(5)
    err = [np.max(np.abs(P.added_mass(5, Q=Q) - A)) for Q in (100, 200, 400, 800)]
    ratios = [err[i] / err[i + 1] for i in range(3)]
    assert all(14 < x < 18 for x in ratios), ratios               # Q⁻⁴, i.e. ratio 2⁴ = 16
    # the brute-force sum to Q = 40000 (tail ~ 4·10⁻¹⁹ by the Q⁻⁴ law) agrees with the closed-form tail
    assert np.max(np.abs(P.added_mass(5, Q=40000) - A)) < 2e-14


def test_high_precision_tail_digits_proved_by_two_cutoffs():
    P = Potential(2.0, 0.5)
    A1, Q1, est = P._added_mass(4, None, 25)
    A2, Q2, _ = P._added_mass(4, None, 25, Q0=2 * Q1)
    with mpmath.workdps(25):
        diff = max(abs(x - y) for x, y in zip(A1.ravel(), A2.ravel()))
    assert Q2 == 2 * Q1 and diff < 1e-23 and est < 1e-23
    # and the double-precision matrix is within rounding of the 25-digit one
    assert np.max(np.abs(np.array(A1, dtype=float) - P.added_mass(4))) < 1e-14


def test_kernels_are_instantaneous():
    P = Potential(2.0, 0.2)
    K = P.kernels(np.array([0.1, 1 + 2j, -3 + 5j]), 4)
    assert P.instantaneous and P.name == "potential"
    assert K.C.shape == (3, 4, 4) and K.C_i.shape == (3, 4)
    assert np.allclose(K.C, P.added_mass(4)[None]) and np.allclose(K.C_i, beam.phi0(4)[None])
    assert K.Q == P.tail_start(4) and 0 < K.tail_estimate < 1e-14


def test_potential_field_satisfies_neumann_condition():
    # ∂φ/∂r at r = 1 for mode m must be +φ_m(z) cos θ (Eq. 25 with ẋ_m = 1: c_q'(1) = −Δ_q and the
    # minus sign of Eq. 43); forward difference h = 1e-5 and the Q = 400 truncation of a q⁻² series
    # (tail ≈ 2|φ_1'(1)|/(π²Q) ≈ 1.4e-3) bound the error
    P = Potential(2.0, 0.2)
    z = np.array([0.3, 0.6, 0.9])
    h = 1e-5
    dphi = (P.potential_field(1 + h, 0.0, z, 1, Q=400) - P.potential_field(1.0, 0.0, z, 1, Q=400)) / h
    assert np.allclose(dphi, beam.mode_shape(1, z), atol=2e-3)
    assert np.allclose(P.potential_field(1.5, 0.0, z, 0), 1.5)


@pytest.mark.parametrize("kwargs,name", [({"alpha": 1.0, "gamma": 0.2}, "alpha"), ({"alpha": 0.5, "gamma": 0.2}, "alpha"),
                                         ({"alpha": float("nan"), "gamma": 0.2}, "alpha"),
                                         ({"alpha": 2.0, "gamma": 0.0}, "gamma"), ({"alpha": 2.0, "gamma": -1.0}, "gamma")])
def test_bad_parameters(kwargs, name):
    with pytest.raises(ValueError, match=name):
        Potential(**kwargs)


def test_bad_arguments():
    P = Potential(2.0, 0.2)
    with pytest.raises(ValueError, match="r"):
        P.c_q(2.5, 1)
    with pytest.raises(ValueError, match="q"):
        P.c_q(1.0, -1)
    with pytest.raises(ValueError, match="N"):
        P.added_mass(0)
    with pytest.raises(ValueError, match="digits"):
        P.added_mass(2, digits=5)
