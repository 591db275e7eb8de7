"""The double-precision acoustic q-sum (fsilib/fluids/_acoustic_double.py): the closed-form tail from
just past the cut-off, and the scaled Hurwitz tables it reads.

Independent references: the tables against a 40-digit direct sum with an Euler–Maclaurin (resp. Boole)
remainder; the kernels against the plain q-sum of 40 000 terms, and the tail against itself from two
different starts (the terms between them summed directly).
"""
import math

import mpmath
import numpy as np
import pytest

from fsilib.fluids import Acoustic
from fsilib.fluids import _acoustic_double as double
from fsilib.fluids._qseries import SCALED_TOP, scaled_hurwitz_tables


def _reference(Q, p, alternating):
    """Σ_{q≥Q} (±1)^{q−Q} (Q/q)^p at 40 digits: M terms, then the Euler–Maclaurin (or, alternating, Boole)
    series of the remainder at Q + M, whose terms fall like (p/(2π(Q+M)))^{2k}."""
    with mpmath.workdps(40):
        M = max(50, 3 * p)
        Qm, a = mpmath.mpf(Q), mpmath.mpf(Q + M)
        head = mpmath.fsum((-1) ** (n * alternating) * (Qm / (Q + n)) ** p for n in range(M))
        d = lambda r: (-1) ** r * mpmath.rf(p, r) * a ** (-p - r) * Qm**p  # noqa: E731  (Q^p x^{-p})^{(r)} at a
        if alternating:
            rem = d(0) / 2 - sum((4**k - 1) * mpmath.bernoulli(2 * k) / mpmath.factorial(2 * k) * d(2 * k - 1)
                                 for k in range(1, 15))
            rem *= (-1) ** M
        else:
            rem = Qm**p * a ** (1 - p) / (p - 1) + d(0) / 2 - sum(
                mpmath.bernoulli(2 * k) / mpmath.factorial(2 * k) * d(2 * k - 1) for k in range(1, 15))
        return head + rem


@pytest.mark.parametrize("Q", [5, 40, 51, 333, 1024, SCALED_TOP - 1])
def test_scaled_hurwitz_tables_against_a_40_digit_sum(Q):
    """Every entry within 2 ulp of double (the recurrence runs in longdouble)."""
    Z, Y = scaled_hurwitz_tables(256)
    for p in (5, 9, 40, 100, 255):
        for table, alternating in ((Z, False), (Y, True)):
            ref = _reference(Q, p, alternating)
            assert abs(table[Q, p] - ref) <= 2.3e-16 * abs(ref), (Q, p, alternating)


def test_tail_start_is_past_the_cut_off_and_the_potential_start():
    """Q₀ ≥ ρ c + 1 and Q₀ ≥ √(c² + P₀²) (then Re κ_q ≥ πγP₀), and at most 3 % above the larger bound."""
    f = Acoustic(2.0, 0.2, 1.0)
    s = 0.05 + 1j * np.linspace(-500.0, 500.0, 401)
    Q0, c, P0 = double.tail_start(f, s, 6)
    bound = np.maximum(double.RHO * c + 1, np.sqrt(c**2 + P0**2))
    assert np.all(Q0 >= bound) and np.all(Q0 <= np.ceil(bound) * (1 + 1 / 32))
    assert np.allclose(c, np.abs(s) / (math.pi * 0.2))


@pytest.mark.parametrize("alpha, gamma, Omega, N", [(2.0, 0.2, 1.0, 6), (1.5, 0.25, 0.7, 5), (3.0, 0.5, 0.1, 4)])
def test_kernels_against_the_plain_sum_of_40000_terms(alpha, gamma, Omega, N):
    """The direct sum to Q₀(s) plus the tail, over cut-offs from below P₀ to the direct cap, against the
    plain q-sum (its omitted tail ~ 1e-20, its rounding ~ √40000 ulp)."""
    f = Acoustic(alpha, gamma, Omega)
    s = 0.5 + 1j * np.linspace(0.0, 0.75 * double.DIRECT_CAP * math.pi * gamma / Omega, 9)
    K = f.kernels(s, N)
    assert not K.settings["direct_cap_used"]
    brute = f.kernels(s, N, Q=40000).C
    err = np.abs(K.C - brute).max(axis=(1, 2)) / np.abs(brute).max(axis=(1, 2))
    assert err.max() < 3e-14, err


def test_tail_from_two_starts_agrees():
    """tail(Q₀) = Σ_{Q₀≤q<Q₁} φ_m^q φ_n^q ĉ_q + tail(Q₁), relative to the tail itself: the closed form at two
    starts (the farther one with a smaller binomial ratio), the terms between them summed directly."""
    from fsilib import beam

    f = Acoustic(2.0, 0.2, 1.0)
    s = np.array([0.3 + 40j, 0.3 + 150j, 0.05 + 300j, 1.0 - 90j, 0.5 + 5j])
    Q0, c, _ = double.tail_start(f, s, 6)
    Q1 = double._round_up(Q0 + 160)
    near = double.tail(f, s, 6, Q0, c)
    far = double.tail(f, s, 6, Q1, c)
    P = beam.projections(6, int(Q1.max()))
    for k in range(s.size):
        q = np.arange(Q0[k], Q1[k])
        terms = f._cq1_np(s[k:k + 1], q)[0]
        between = np.einsum("q,mq,nq->mn", terms, P[:, q], P[:, q])
        assert np.abs(near[k] - between - far[k]).max() <= 1e-14 * np.abs(near[k]).max(), s[k]


def test_rows_stop_at_their_own_limit():
    """A per-sample number of terms equals the same sum with that number for the sample alone."""
    f = Acoustic(2.0, 0.2, 1.0)
    s = np.array([0.4 + 3j, 0.4 + 80j, 0.6 + 200j])
    limits = np.array([70, 300, 513])
    got = double.direct(f, s, 4, limits)
    for k in range(3):
        one = double.direct(f, s[k:k + 1], 4, int(limits[k]))[0]
        # equal but for the rounding of the BLAS products (their summation order depends on the rows)
        assert np.abs(got[k] - one).max() <= 1e-15 * np.abs(one).max()


def test_compiled_roots_are_numpys_principal_root():
    """κ from :func:`_acoustic_hankel._roots` is numpy's principal complex sqrt within 4 ulp (both are
    half-angle formulas; the modulus √(x² + y²) here, hypot in numpy: ≤ 1.25 ulp apart, ~3 ulp after
    the half-angle steps), branch cut included, and |κ| is abs(κ) within 4 ulp, over 14 decades of |κ²|."""
    from fsilib.fluids import _acoustic_hankel as hankel

    rng = np.random.default_rng(7)
    z = (rng.normal(size=4000) * 10 ** rng.uniform(-4, 10, 4000)
         + 1j * rng.normal(size=4000) * 10 ** rng.uniform(-4, 10, 4000))
    z = np.concatenate([z, [complex(-4.0, 0.0), complex(-4.0, -0.0), 9.0 + 0j, 1j, -1j]])
    k, r = np.empty(z.size, dtype=complex), np.empty(z.size)
    kr, ki, rr = np.empty(1), np.empty(1), np.empty(1)
    for i, v in enumerate(z):                          # one row per value: w = z, k_q² = 0
        hankel._roots(v.real, v.imag, np.zeros(1), 1, kr, ki, rr)
        k[i], r[i] = complex(kr[0], ki[0]), rr[0]
    ref = np.sqrt(z)
    assert np.all(np.abs(k - ref) <= 4 * 2.23e-16 * np.abs(ref))
    assert np.array_equal(np.signbit(k.imag), np.signbit(ref.imag))       # −4 ± 0i → ±2i: the cut's sides
    assert k[-4] == -2j and k[-5] == 2j
    assert np.all(np.abs(r - np.abs(ref)) <= 4 * 2.23e-16 * np.abs(ref))
