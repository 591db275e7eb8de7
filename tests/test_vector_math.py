"""The vectorisable elementary functions (fsilib/_vector_math.py) against libm (math.exp, math.sin, math.cos)."""
import math

import numba
import numpy as np

from fsilib._vector_math import exp_nonpositive, sincos

ULP = 2.23e-16


@numba.njit
def _exp_all(x):
    out = np.empty(x.size)
    for i in range(x.size):
        out[i] = exp_nonpositive(x[i])
    return out


@numba.njit
def _sincos_all(x):
    s, c = np.empty(x.size), np.empty(x.size)
    for i in range(x.size):
        s[i], c[i] = sincos(x[i])
    return s, c


def test_exp_within_an_ulp_and_clamped_below_minus_80():
    rng = np.random.default_rng(1)
    x = np.concatenate([-rng.uniform(0, 80, 20000), -10.0 ** rng.uniform(-12, 0, 2000), [0.0, -0.0, -80.0]])
    ref = np.array([math.exp(v) for v in x])
    assert np.all(np.abs(_exp_all(x) - ref) <= ULP * ref)
    clamped = _exp_all(np.array([-81.0, -1e6]))          # the clamp: e^{-80}, not e^x
    assert np.all(np.abs(clamped - math.exp(-80.0)) <= ULP * math.exp(-80.0))


def test_sincos_within_an_ulp_and_the_reduction_error_beyond():
    """Within an ulp of libm for |x| < 1.6e6 (exact Cody–Waite products); beyond, within |x|·ulp (the
    error x itself carries as the rounded product of its operands)."""
    rng = np.random.default_rng(2)
    x = np.concatenate([rng.uniform(-10, 10, 20000), rng.uniform(-1.6e6, 1.6e6, 20000),
                        [0.0, math.pi / 4, math.pi / 2, math.pi, -math.pi / 2, 3 * math.pi / 2]])
    s, c = _sincos_all(x)
    assert np.all(np.abs(s - np.sin(x)) <= ULP) and np.all(np.abs(c - np.cos(x)) <= ULP)
    big = rng.uniform(-1e8, 1e8, 5000)
    s, c = _sincos_all(big)
    assert np.all(np.abs(s - np.sin(big)) <= ULP * (1 + np.abs(big)))
    assert np.all(np.abs(c - np.cos(big)) <= ULP * (1 + np.abs(big)))


def test_fourier_phases_against_50_digits():
    """exp(iπ k x) of the Fourier heads (fsilib/laplace/_heads.phase, built on :func:`sincos`) against the
    exact value for k up to 10^6: the exact split k·x_hi keeps the error at ~eps, not k·eps. Bound: the
    reduced phase p ∈ [0, 2) is rounded once (≤ 1.1ε absolute, π times that in the angle), the angle πp
    once more (≤ 2ε) and by π's own rounding (≤ 2.2ε), and sin/cos add an ulp: ≤ 9ε, ε = 2⁻⁵³."""
    import mpmath

    from fsilib.laplace._heads import phase

    rng = np.random.default_rng(4)
    x = np.concatenate([rng.uniform(0, 2, 4), [0.0, 0.5, 1.0 / 3]])
    k = np.concatenate([np.arange(50), rng.integers(50, 10**6, 50)])
    got = phase(k, x)
    assert got.shape == (k.size, x.size)
    with mpmath.workdps(50):
        for j, xv in enumerate(x):
            for i, kv in enumerate(k):
                ref = complex(mpmath.expjpi(int(kv) * mpmath.mpf(float(xv))))
                assert abs(got[i, j] - ref) <= 9 * ULP / 2, (kv, xv, abs(got[i, j] - ref))
