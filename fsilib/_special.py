"""Exponentially scaled modified Bessel functions for the generated kernels.

The generated code (``fsilib/_generated``) calls exactly these four functions:

=============  =====================  =========================================================
name           value                  notes
=============  =====================  =========================================================
``ive_np``     e^{-z} I_nu(z)         scipy's ``ive`` scales by e^{-|Re z|}; the phase factor
                                      e^{|Re z| - z} turns it into the e^{-z} scaling for complex z
``kve_np``     e^{+z} K_nu(z)         scipy's ``kve`` already scales by e^{+z} for complex z
``ive_mp``     e^{-z} I_nu(z)         at mpmath's current working precision (see ``MP_BACKEND``)
``kve_mp``     e^{+z} K_nu(z)         at mpmath's current working precision (see ``MP_BACKEND``)
=============  =====================  =========================================================

With these, products such as I_1(kappa r) K_1(kappa alpha) are evaluated as
e^{-kappa (alpha - r)} * (scaled factors): no overflow for large |kappa| in double precision.

High-precision backends (nu = 0, 1; every backend agrees with ``mpmath.besseli``/``besselk``,
the reference, to 10^{-D+2} relative on the grid of tests/test_special.py):

``"arb"``
    python-flint (Arb), :mod:`fsilib._arb`: rigorous balls, radius checked, retried at higher
    precision when too wide.
``"series"``
    this module's own mpmath code: the ascending series (DLMF 10.25.2, 10.31.1) with guard digits
    for their cancellation for |z| < ``_hankel_radius(D)``, and the Hankel expansion (DLMF 10.40.2,
    and 10.40.5 written with K_nu(z e^{∓πi}), DLMF 10.34.2) beyond, where its smallest term is
    below 10^{-D-5}.
``"mpmath"``
    ``mpmath.besseli(nu, z) * exp(-z)``, ``mpmath.besselk(nu, z) * exp(z)`` (the reference).

Measured at 30 digits (benchmarks/high_precision.py, median per call over nu = 0, 1 and
arg z ∈ {0, 0.7, π/2, π/2 + 0.5}; shared 2-core machine at load ~8.8, so absolute times are
inflated ~4x, ratios are not):

=========  ===============  ===============  ==============  ==============  =============
|z|        mpmath I / K     series I / K     Arb I / K       scipy (double)  agreement
=========  ===============  ===============  ==============  ==============  =============
1e-3       0.14 / 4.1 ms    0.15 / 0.21 ms   0.021 / 0.040   ~1 µs           ≤ 2e-31
1 .. 10    0.12 / 12-20 ms  0.35-0.8 / 0.7-2 0.024-0.034 /   ~1 µs           ≤ 2e-31
                                             0.06-0.13
30         0.39 / 112 ms    1.7 / 9.7 ms     0.05 / 0.20     ~1 µs           ≤ 2e-31
60 .. 1e4  0.4 / 0.2 ms     0.4-1 / 0.2-0.6  0.035-0.07 /    ~1 µs           ≤ 2e-31
                                             0.03-0.04
=========  ===============  ===============  ==============  ==============  =============

Arb is 100–550x faster than mpmath.besselk where mpmath is slow (1 ≲ |z| ≲ 40), 5–10x faster
than mpmath.besseli, and 10–50x faster than the series backend. ``MP_BACKEND`` is therefore
``"arb"`` when python-flint imports, else ``"series"`` (faster than mpmath.besselk by 6–20x for
|z| ≲ 40, comparable beyond).
"""
import math

import mpmath
import numpy as np
import scipy.special as _sc

from . import _arb

__all__ = ["ive_np", "kve_np", "ive_mp", "kve_mp", "MP_BACKEND", "ive_series", "kve_series",
           "ive_reference", "kve_reference"]

#: which implementation ive_mp/kve_mp use: Arb is 100-550x faster than mpmath.besselk for
#: 1 <~ |z| <~ 40 and 10-50x faster than the series backend at 30 digits (measured, see the
#: module docstring); the plain mpmath functions stay available as ``"mpmath"`` (the reference)
MP_BACKEND = "arb" if _arb.AVAILABLE else "series"


def ive_np(nu, z):
    """e^{-z} I_nu(z) for real or complex z (numpy arrays broadcast).

    nu ∈ {0, 1} and |z| ≥ ``HANKEL_RADIUS_DOUBLE``, Re z ≥ 0: the Hankel expansion (DLMF 10.40.5,
    :func:`_hankel_np`); elsewhere scipy's ``ive`` (AMOS) with the phase factor e^{|Re z| − z}.
    """
    z = np.asarray(z)
    big = _hankel_mask(nu, z)
    if big is None:
        return _ive_scipy(nu, z)
    out = np.empty(z.shape, dtype=np.result_type(z.dtype, np.float64))
    out[~big] = _ive_scipy(nu, z[~big])
    out[big] = _hankel_np(nu, z[big], "I")
    return out


def kve_np(nu, z):
    """e^{z} K_nu(z) for real or complex z with Re z > 0 (numpy arrays broadcast).

    nu ∈ {0, 1} and |z| ≥ ``HANKEL_RADIUS_DOUBLE``, Re z ≥ 0: the Hankel expansion (DLMF 10.40.2,
    :func:`_hankel_np`); elsewhere scipy's ``kve`` (AMOS), which scales by e^{+z} for complex z.
    """
    z = np.asarray(z)
    big = _hankel_mask(nu, z)
    if big is None:
        return _sc.kve(nu, z)
    out = np.empty(z.shape, dtype=np.result_type(z.dtype, np.float64))
    out[~big] = _sc.kve(nu, z[~big])
    out[big] = _hankel_np(nu, z[big], "K")
    return out


def scipy_kve(nu, z):
    """scipy's e^{z} K_nu(z) (AMOS) alone, for comparisons with the Hankel branch."""
    return _sc.kve(nu, np.asarray(z))


def _ive_scipy(nu, z):
    scaled = _sc.ive(nu, z)
    if np.iscomplexobj(z):
        return scaled * np.exp(np.abs(z.real) - z)
    return scaled * np.exp(np.abs(z) - z)


# ------------------------------------------------------------------- Hankel expansion in double
#: relative size of the first omitted Hankel term in double precision. The remainder of the
#: expansion of K_nu at |ph z| ≤ π/2 is below twice it (DLMF 10.40.10), that of the e^{z} series
#: of I_nu (K_nu at ph(−z) ∈ [π/2, π]) below ~2·sqrt(πK/2) times it (DLMF 10.40.11): 1e-18 keeps
#: both under 1e-16 for K ≤ 26
_HANKEL_EPS_DOUBLE = 1e-18


def _hankel_coefficients(nu, K):
    """a_k(nu), k = 0..K (DLMF 10.17.1): a_k = Π_{j≤k} (4nu² − (2j−1)²) / (k! 8^k)."""
    out, t = [1.0], 1.0
    for k in range(1, K + 1):
        t = t * (4 * nu * nu - (2 * k - 1) ** 2) / (8 * k)
        out.append(t)
    return np.array(out)


def _hankel_schedule(eps=_HANKEL_EPS_DOUBLE, terms=(26, 22, 18, 15, 12, 10, 8, 7, 6, 5, 4)):
    """[(r_K, K)]: K terms suffice for |z| ≥ r_K, i.e. max_nu |a_K(nu)| / r_K^K = eps (nu = 0, 1)."""
    return [(max((abs(_hankel_coefficients(nu, K)[K]) / eps) ** (1.0 / K) for nu in (0, 1)), K) for K in terms]


_HANKEL_SCHEDULE = _hankel_schedule()
#: |z| from which ive_np/kve_np use the Hankel expansion (26 terms there; fewer further out):
#: 22.0. Measured against mpmath at 30 digits: 2.6-4e-16 relative over 22 ≤ |z| ≤ 1e10,
#: |ph z| ≤ π/2 (AMOS: 5-10e-16, NaN from |z| ~ 1e10); ~20 % faster than AMOS per element there
HANKEL_RADIUS_DOUBLE = _HANKEL_SCHEDULE[0][0]
_HANKEL_A = {nu: _hankel_coefficients(nu, _HANKEL_SCHEDULE[0][1]) for nu in (0, 1)}


def horner(c, x):
    """Σ_k c_k x^k by Horner's rule, complex, in place on one array (c: coefficients, lowest first)."""
    out = np.full(np.shape(x), c[-1], dtype=complex)
    for v in c[-2::-1]:
        out *= x
        out += v
    return out


def _hankel_mask(nu, z):
    """Elements of z where the double Hankel expansion applies, or None if none (or nu ∉ {0, 1})."""
    if nu not in (0, 1) or z.size == 0 or not np.issubdtype(z.dtype, np.number):
        return None
    big = (np.abs(z) >= HANKEL_RADIUS_DOUBLE) & (z.real >= 0)
    return big if big.any() else None


def _hankel_np(nu, z, kind):
    """e^{z} K_nu(z) (kind "K") or e^{-z} I_nu(z) (kind "I") by the Hankel expansion, |z| ≥ 22, Re z ≥ 0.

    With P_± = Σ_{k<K} (±1)^k a_k(nu) z^{-k} (even and odd parts by Horner in z^{-2}):
    e^{z} K_nu(z) = √(π/2z) P_+ (DLMF 10.40.2) and
    e^{-z} I_nu(z) = [P_− ± i (−1)^nu e^{-2z} P_+] / √(2πz), upper sign for Im z ≥ 0 (DLMF 10.40.5;
    on the real axis the second term is below e^{-44} and is dropped). The number of terms K
    follows |z| (``_HANKEL_SCHEDULE``).
    """
    complex_z = np.iscomplexobj(z)
    zc = z.astype(complex)
    r = np.abs(zc)
    out = np.empty(zc.shape, dtype=complex)
    a = _HANKEL_A[nu]
    bounds = [b for b, _ in _HANKEL_SCHEDULE] + [np.inf]
    for j, (lo, K) in enumerate(_HANKEL_SCHEDULE):
        sel = (r < bounds[j + 1]) if j == 0 else (r >= lo) & (r < bounds[j + 1])
        if not sel.any():
            continue
        zs = zc[sel]
        w = 1.0 / zs
        u = w * w
        E = horner(a[0:K:2], u)
        O = w * horner(a[1:K:2], u)
        if kind == "K":
            out[sel] = np.sqrt(np.pi / (2 * zs)) * (E + O)
        else:
            val = E - O
            if complex_z:
                sigma = np.where(zs.imag >= 0, 1.0, -1.0)
                val = val + (1j * (-1) ** nu) * sigma * np.exp(-2 * zs) * (E + O)
            out[sel] = val / np.sqrt(2 * np.pi * zs)
    return out if complex_z else out.real


# ---------------------------------------------------------------------------------- reference
def ive_reference(nu, z):
    """e^{-z} I_nu(z) by mpmath.besseli at the current precision (the reference, slow)."""
    return mpmath.besseli(nu, z) * mpmath.exp(-z)


def kve_reference(nu, z):
    """e^{z} K_nu(z) by mpmath.besselk at the current precision (the reference, slow)."""
    return mpmath.besselk(nu, z) * mpmath.exp(z)


# ---------------------------------------------------------------------------------- own series
_LN10 = math.log(10)


def _hankel_radius(D):
    """|z| beyond which the Hankel series of K_0, K_1 has a term below 10^{-D-5}.

    The terms a_k(nu)/z^k reach their minimum near k ≈ 2|z|, of size ~ e^{-2|z|}; 10 % margin.
    """
    return 1.1 * (D + 5) * _LN10 / 2 + 2


def _check_order(nu):
    if nu not in (0, 1):
        raise ValueError(f"nu = {nu!r} is out of range: the Bessel order must be 0 or 1")


def _hankel_sum(nu, w, tol):
    """Σ_k a_k(nu) w^{-k} (DLMF 10.17.1) up to the first term below tol (or its smallest term)."""
    mu = 4 * nu * nu
    term, total, k = mpmath.mpf(1), mpmath.mpf(1), 0
    inv = 1 / w
    prev = mpmath.inf
    while True:
        k += 1
        term = term * (mu - (2 * k - 1) ** 2) / (8 * k) * inv
        a = abs(term)
        if a < tol or a > prev or term == 0:
            if a <= prev:
                total += term
            return total
        total += term
        prev = a


def kve_series(nu, z):
    """e^{z} K_nu(z), nu ∈ {0, 1}, at the current precision by this module's own code.

    |z| < ``_hankel_radius``: DLMF 10.31.1 (K_n from the ascending series with ψ), computed with
    (|z| + Re z)/ln 10 guard digits (the terms grow like e^{|z|}, the result is ~e^{-Re z});
    beyond: the Hankel expansion e^{z} K_nu(z) = √(π/2z) Σ a_k(nu) z^{-k} (DLMF 10.40.2).
    """
    _check_order(nu)
    D = mpmath.mp.dps
    z = mpmath.mpc(z) if isinstance(z, (complex, mpmath.mpc)) else mpmath.mpf(z)
    if z == 0:
        return mpmath.inf
    if abs(z) >= _hankel_radius(D):
        with mpmath.workdps(D + 5):
            out = mpmath.sqrt(mpmath.pi / (2 * z)) * _hankel_sum(nu, z, mpmath.mpf(10) ** (-D - 3))
        return +out
    extra = int((abs(z) + abs(mpmath.re(z))) / _LN10) + 10
    with mpmath.workdps(D + extra):
        h = z * z / 4
        lg = mpmath.log(z / 2)
        term = mpmath.mpf(1)                      # (z²/4)^k / (k! (k+nu)!)
        S = mpmath.mpf(0)                         # Σ (ψ(k+1) + ψ(k+nu+1)) term
        Isum = mpmath.mpf(0)                      # Σ term
        psi1 = -mpmath.euler                      # ψ(k+1)
        psi2 = psi1 + nu                          # ψ(k+nu+1)
        tol = mpmath.mpf(10) ** (-(D + extra))
        k = 0
        while True:
            S += (psi1 + psi2) * term
            Isum += term
            k += 1
            psi1 += mpmath.mpf(1) / k
            psi2 += mpmath.mpf(1) / (k + nu)
            term = term * h / (k * (k + nu))
            if k > 5 and abs(term) * (abs(psi1) + abs(psi2) + 1) < tol * (abs(S) + abs(Isum)):
                break
        if nu == 0:
            K = -lg * Isum + S / 2                 # DLMF 10.31.2
        else:
            K = 1 / z + lg * Isum * z / 2 - z / 4 * S   # DLMF 10.31.1, n = 1
        out = K * mpmath.exp(z)
    return +out


def ive_series(nu, z):
    """e^{-z} I_nu(z), nu ∈ {0, 1}, at the current precision by this module's own code.

    |z| < ``_hankel_radius``: the ascending series (DLMF 10.25.2) with (|z| − Re z)/ln 10 guard
    digits. Beyond: I_nu(z) = ±[K_nu(z e^{∓πi}) − e^{±nu πi} K_nu(z)]/(πi) (DLMF 10.34.2, upper
    signs for Im z ≥ 0), both K by their Hankel expansion (the form of DLMF 10.40.5; the second
    term carries e^{-2z} relative to the first).
    """
    _check_order(nu)
    D = mpmath.mp.dps
    real = not isinstance(z, (complex, mpmath.mpc))
    z = mpmath.mpf(z) if real else mpmath.mpc(z)
    if abs(z) >= _hankel_radius(D):
        with mpmath.workdps(D + 5):
            tol = mpmath.mpf(10) ** (-D - 3)
            sigma = 1 if mpmath.im(z) >= 0 else -1
            w = -z                                               # z e^{∓πi}; √w = ∓i √z
            sqrt_w = -sigma * 1j * mpmath.sqrt(z)
            kw = mpmath.sqrt(mpmath.pi / 2) / sqrt_w * _hankel_sum(nu, w, tol)     # e^{w} K_nu(w)
            if abs(mpmath.exp(-2 * z)) > tol:
                kz = mpmath.sqrt(mpmath.pi / (2 * z)) * _hankel_sum(nu, z, tol)   # e^{z} K_nu(z)
                kw = kw - (-1) ** nu * mpmath.exp(-2 * z) * kz
            out = sigma * kw / (mpmath.pi * 1j)
            if real:
                out = mpmath.re(out)
        return +out
    extra = int((abs(z) - mpmath.re(z)) / _LN10) + 5
    with mpmath.workdps(D + extra):
        h = z * z / 4
        term = mpmath.mpf(1) if nu == 0 else z / 2
        total = term
        tol = mpmath.mpf(10) ** (-(D + extra))
        k = 0
        while True:
            k += 1
            term = term * h / (k * (k + nu))
            total += term
            if abs(term) < tol * abs(total) or term == 0:
                break
        out = total * mpmath.exp(-z)
    return +out


# ---------------------------------------------------------------------------------- dispatch
def _kve_arb(nu, z):
    _check_order(nu)
    if z == 0:
        return mpmath.inf
    return _arb.kve_arb(nu, z)


def _ive_arb(nu, z):
    _check_order(nu)
    return _arb.ive_arb(nu, z)


_BACKENDS = {
    "arb": (_ive_arb, _kve_arb),
    "series": (ive_series, kve_series),
    "mpmath": (ive_reference, kve_reference),
}


def ive_mp(nu, z):
    """e^{-z} I_nu(z) at mpmath's current working precision (backend ``MP_BACKEND``)."""
    return _BACKENDS[MP_BACKEND][0](nu, z)


def kve_mp(nu, z):
    """e^{z} K_nu(z) at mpmath's current working precision (backend ``MP_BACKEND``)."""
    return _BACKENDS[MP_BACKEND][1](nu, z)
