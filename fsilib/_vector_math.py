r"""e^x (x ≤ 0) and (sin x, cos x) written so that the compiler vectorises the loops that call them.

The compiled loops call libm's exp, sin and cos one element at a time (~15–20 ns each here); LLVM has no
vector version of them without Intel's SVML, which the llvmlite wheels do not carry. These are the same
functions in straight-line arithmetic and selects, so that a loop over an array runs them on all SIMD lanes:

* :func:`exp_nonpositive`: x = n ln 2 + r, |r| ≤ ln 2/2 (ln 2 split in fdlibm's ln2_hi + ln2_lo, so that
  n·ln2_hi is exact), e^r by its Taylor polynomial of degree 13 (remainder < 5e-18), and 2^n as a product
  of the powers 2^{−2^b} the bits of −n select. For x < −80 it returns e^{−80} ≈ 1.8e-35 instead of e^x:
  its callers add it to numbers of order one.
* :func:`sincos`: x = n π/2 + r by Cody–Waite with fdlibm's three-part π/2 (pio2_1, pio2_2, pio2_2t:
  exact products for |n| < 2^20, i.e. |x| < 1.6e6; beyond, the reduction's error ~|x|·1e-16 is that of
  x itself), then fdlibm's kernels __kernel_sin and __kernel_cos on |r| ≤ π/4 and the quadrant n mod 4.

Both are within an ulp of libm (tests/test_vector_math.py).

The loops that inline these are cached by numba beside their own modules, and numba's cache does not
follow a change of this file: after editing it, delete the callers' ``__pycache__/*.nbi``/``*.nbc``
(a clean clone, as in CI, compiles afresh).
"""
from __future__ import annotations

import numba
import numpy as np

__all__ = ["exp_nonpositive", "sincos"]

# fdlibm __kernel_sin, __kernel_cos
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
# fdlibm pio2_1 (33 bits), pio2_2 (33 bits), pio2_2t; 2/π
_PIO2_1, _PIO2_2, _PIO2_2T = 1.57079632673412561417e+00, 6.07710050630396597660e-11, 2.02226624879595063154e-21
_INVPIO2 = 6.36619772367581382433e-01
# fdlibm ln2_hi, ln2_lo, 1/ln 2
_LN2_HI, _LN2_LO, _INV_LN2 = 6.93147180369123816490e-01, 1.90821492927058770002e-10, 1.44269504088896338700e+00
# 1/k!, k = 2 … 13
_E2, _E3, _E4, _E5 = 0.5, 1.0 / 6, 1.0 / 24, 1.0 / 120
_E6, _E7, _E8, _E9 = 1.0 / 720, 1.0 / 5040, 1.0 / 40320, 1.0 / 362880
_E10, _E11, _E12, _E13 = 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800
#: (2^b, 2^{−2^b}) for the bits b of −n, n ≥ −116
_POW2 = ((64.0, 2.0**-64), (32.0, 2.0**-32), (16.0, 2.0**-16), (8.0, 2.0**-8), (4.0, 2.0**-4), (2.0, 2.0**-2),
         (1.0, 2.0**-1))


@numba.njit(inline="always", error_model="numpy", fastmath={"contract"})
def exp_nonpositive(x):
    """e^x for x ≤ 0, within an ulp; e^{−80} for x < −80 (module docstring)."""
    x = max(x, -80.0)
    n = np.rint(x * _INV_LN2)
    r = (x - n * _LN2_HI) - n * _LN2_LO
    p = 1.0 + r * (1.0 + r * (_E2 + r * (_E3 + r * (_E4 + r * (_E5 + r * (_E6 + r * (_E7 + r * (
        _E8 + r * (_E9 + r * (_E10 + r * (_E11 + r * (_E12 + r * _E13))))))))))))
    m = -n
    scale = 1.0
    for bit, factor in _POW2:
        hit = m >= bit
        scale = scale * factor if hit else scale
        m = m - bit if hit else m
    return p * scale


@numba.njit(inline="always", error_model="numpy", fastmath={"contract"})
def sincos(x):
    """(sin x, cos x), within an ulp for |x| < 1.6e6 (module docstring)."""
    n = np.rint(x * _INVPIO2)
    r = ((x - n * _PIO2_1) - n * _PIO2_2) - n * _PIO2_2T
    z = r * r
    s = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    c = 1.0 - 0.5 * z + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
    quadrant = n - 4.0 * np.floor(n * 0.25)            # n mod 4, as a float (selects vectorise)
    swap = (quadrant == 1.0) | (quadrant == 3.0)
    a = c if swap else s
    b = s if swap else c
    return (-a if quadrant >= 2.0 else a), (-b if (quadrant == 1.0) | (quadrant == 2.0) else b)
