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
