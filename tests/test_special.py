"""The fast high-precision scaled Bessel functions of fsilib._special / fsilib._arb against mpmath.

Reference: mpmath.besseli / mpmath.besselk (evaluated at D + 5 digits), the reference grade the
project's other results are tested against; plus the Wronskian I_0 K_1 + I_1 K_0 = 1/z
(DLMF 10.28.2), an identity independent of every implementation, at points where mpmath.besselk is
too slow to serve as a reference.
"""
import math

import mpmath
import numpy as np
import pytest

from fsilib import _arb, _special

BACKENDS = ["series"] + (["arb"] if _arb.AVAILABLE else [])
RADII = (1e-3, 0.1, 1.0, 3.0, 10.0, 30.0, 60.0, 100.0, 1e3, 1e4)
# arg z from -pi/2 - 0.5 to pi/2 + 0.5, the imaginary axis (+-pi/2) and the real axis included
ARGS = (-math.pi / 2 - 0.5, -math.pi / 2, -1.0, 0.0, 0.7, math.pi / 2, math.pi / 2 + 0.5)


def _grid(D):
    with mpmath.workdps(D):
        pts = []
        for r in RADII:
            for a in ARGS:
                # real axis as mpf (the potential kernels pass real arguments), else mpc
                z = mpmath.mpf(r) if a == 0 else mpmath.mpc(r * math.cos(a), r * math.sin(a))
                pts.append(z)
        return pts


@pytest.fixture(scope="module", params=[20, 30, 50])
def reference(request):
    """(D, [(nu, z, e^{-z} I_nu(z), e^{z} K_nu(z))]) by mpmath at D + 5 digits."""
    D = request.param
    out = []
    for z in _grid(D):
        with mpmath.workdps(D + 5):
            for nu in (0, 1):
                out.append((nu, z, mpmath.besseli(nu, z) * mpmath.exp(-z), mpmath.besselk(nu, z) * mpmath.exp(z)))
    return D, out


@pytest.mark.parametrize("backend", BACKENDS)
def test_agrees_with_mpmath(reference, backend):
    D, table = reference
    ive, kve = _special._BACKENDS[backend]
    worst = 0
    with mpmath.workdps(D):
        for nu, z, i_ref, k_ref in table:
            i, k = ive(nu, z), kve(nu, z)
            with mpmath.workdps(D + 5):
                ei = abs(i - i_ref) / abs(i_ref)
                ek = abs(k - k_ref) / abs(k_ref)
            worst = max(worst, ei, ek)
            assert ei < mpmath.mpf(10) ** (-D + 2), (backend, "I", nu, z, ei)
            assert ek < mpmath.mpf(10) ** (-D + 2), (backend, "K", nu, z, ek)
    assert worst > 0  # the comparison is not vacuous (results are rounded to D digits)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("D", [30, 60])
def test_wronskian(backend, D):
    """e^{-z}I_0 · e^{z}K_1 + e^{-z}I_1 · e^{z}K_0 = 1/z exactly (DLMF 10.28.2), incl. the switch radius."""
    ive, kve = _special._BACKENDS[backend]
    rng = np.random.default_rng(7)
    with mpmath.workdps(D):
        radii = list(np.geomspace(0.05, 3e3, 14)) + [_special._hankel_radius(D) * f for f in (0.98, 1.02)]
        for r in radii:
            for a in rng.uniform(-math.pi / 2 - 0.5, math.pi / 2 + 0.5, 3):
                z = mpmath.mpc(r * math.cos(a), r * math.sin(a))
                p0, p1 = ive(0, z) * kve(1, z), ive(1, z) * kve(0, z)
                w = (p0 + p1) * z
                # condition of the sum: for Re z < 0, e^{-z} I_nu(z) ~ e^{2|Re z|} and the two
                # products cancel to 1/z; the tolerance is relative to the products' size
                size = (abs(p0) + abs(p1)) * abs(z)
                assert abs(w - 1) < mpmath.mpf(10) ** (-D + 2) * size, (backend, r, a, w)


def test_real_argument_returns_mpf():
    """Real z → real result (mpf): the potential added mass stays an object array of mpf."""
    with mpmath.workdps(30):
        for backend in BACKENDS:
            ive, kve = _special._BACKENDS[backend]
            for x in (mpmath.mpf("0.3"), mpmath.mpf(25), mpmath.mpf(200)):
                assert isinstance(ive(1, x), mpmath.mpf) and isinstance(kve(0, x), mpmath.mpf), backend
        assert isinstance(_special.kve_mp(1, mpmath.mpf(7)), mpmath.mpf)


def test_zero_and_bad_order():
    with mpmath.workdps(30):
        for backend in BACKENDS:
            ive, kve = _special._BACKENDS[backend]
            assert ive(0, mpmath.mpf(0)) == 1 and ive(1, mpmath.mpf(0)) == 0
            assert kve(0, mpmath.mpf(0)) == mpmath.inf   # the pole at z = 0, as mpmath.besselk
            with pytest.raises(ValueError, match="nu"):
                ive(2, mpmath.mpf(1))
            with pytest.raises(ValueError, match="nu"):
                kve(0.5, mpmath.mpf(1))


def test_backend_choice_is_explicit():
    assert _special.MP_BACKEND in _special._BACKENDS
    assert _special.MP_BACKEND == ("arb" if _arb.AVAILABLE else "series")


@pytest.mark.skipif(not _arb.AVAILABLE, reason="python-flint not installed")
def test_arb_retries_a_wide_ball(monkeypatch):
    """A first evaluation at too low a precision gives a wide ball: it must be retried, not returned."""
    z = mpmath.mpc(40, 30)
    with mpmath.workdps(30):
        k_ref = mpmath.besselk(1, z) * mpmath.exp(z)
        monkeypatch.setattr(_arb, "_asymptotic", lambda method, nu, z, prec: None)   # the series path
        monkeypatch.setattr(_arb, "_first_precision", lambda method, z, prec: prec)  # loses ~100 bits
        k = _arb.kve_arb(1, z)
        assert abs(k / k_ref - 1) < mpmath.mpf(10) ** (-28)
        monkeypatch.setattr(_arb, "MAX_RETRIES", 0)
        with pytest.raises(ArithmeticError, match="did not reach"):
            _arb.kve_arb(1, z)


@pytest.mark.skipif(not _arb.AVAILABLE, reason="python-flint not installed")
def test_arb_forced_asymptotic_branch():
    """The forced U-asymptotic path (0.36 p < |z| < 0.69 p) is taken and agrees with mpmath, both half-planes."""
    with mpmath.workdps(30):
        for z in (mpmath.mpc(40, 30), mpmath.mpc(3, -55), mpmath.mpc("1e-3", 60), mpmath.mpc(-20, 50)):
            for method, ref in (("bessel_k", mpmath.besselk(1, z) * mpmath.exp(z)),
                                ("bessel_i", mpmath.besseli(1, z) * mpmath.exp(-z))):
                w = _arb._asymptotic(method, 1, z, mpmath.mp.prec)
                assert w is not None, (method, z)
                assert abs(_arb.to_mpc(w) / ref - 1) < mpmath.mpf(10) ** (-29), (method, z)
        assert _arb._asymptotic("bessel_k", 0, mpmath.mpc(5, 5), mpmath.mp.prec) is None  # too small |z|


@pytest.mark.skipif(not _arb.AVAILABLE, reason="python-flint not installed")
def test_arb_conversion_is_exact():
    with mpmath.workdps(50):
        x = mpmath.mpf(1) / 3
        z = mpmath.mpc(x, -x * 7)
        with _arb._flint.ctx.workprec(300):
            b = _arb.to_acb(z)
            assert b.is_exact()
            assert _arb.to_mpc(b) == z


# ------------------------------------------------------------------ double precision (ive_np/kve_np)
def _random_z(n, lo, hi, seed):
    rng = np.random.default_rng(seed)
    r = np.exp(rng.uniform(math.log(lo), math.log(hi), n))
    return r * np.exp(1j * rng.uniform(-math.pi / 2, math.pi / 2, n))


@pytest.mark.parametrize("nu", [0, 1])
def test_double_hankel_branch_agrees_with_mpmath(nu):
    """ive_np/kve_np beyond HANKEL_RADIUS_DOUBLE (the Hankel expansion) vs mpmath at 30 digits.

    Tolerance 1e-15 relative: the first omitted term is ≤ 1e-18 by construction, the remainder
    bounds of DLMF 10.40.10–11 multiply it by at most ~15, and the rest is rounding (~4 ulp).
    The grid includes |ph z| = π/2 (the imaginary axis, where I_nu's two exponentials are equal).
    """
    z = np.concatenate([_random_z(60, _special.HANKEL_RADIUS_DOUBLE, 1e8, seed=nu),
                        1j * np.array([22.5, 40.0, 1e3, -1e3, -37.0]), np.array([23.0, 1e4])])
    vi, vk = _special.ive_np(nu, z), _special.kve_np(nu, z)
    with mpmath.workdps(30):
        for zz, a, b in zip(z, vi, vk):
            ri = _special.ive_reference(nu, mpmath.mpc(zz))
            rk = _special.kve_reference(nu, mpmath.mpc(zz))
            assert abs(a - complex(ri)) <= 1e-15 * abs(complex(ri)), zz
            assert abs(b - complex(rk)) <= 1e-15 * abs(complex(rk)), zz


@pytest.mark.parametrize("nu", [0, 1])
def test_double_hankel_meets_amos_at_the_radius(nu):
    """Just inside and just outside the radius the two double routes agree with each other (≤ 2e-15)."""
    R = _special.HANKEL_RADIUS_DOUBLE
    ph = np.linspace(-math.pi / 2, math.pi / 2, 41)
    z = R * (1 + 1e-9) * np.exp(1j * ph)
    hi, hk = _special._hankel_np(nu, z, "I"), _special._hankel_np(nu, z, "K")
    ai, ak = _special._ive_scipy(nu, z), _special.scipy_kve(nu, z)
    assert np.max(np.abs(hi - ai) / np.abs(ai)) < 2e-15
    assert np.max(np.abs(hk - ak) / np.abs(ak)) < 2e-15


@pytest.mark.parametrize("nu", [0, 1])
def test_double_beyond_amos_range_is_finite_and_right(nu):
    """AMOS (scipy) returns NaN beyond |z| ~ 1e9; the Hankel branch is exact there to rounding:
    e^{z}K_nu(z) √(2z/π) → 1 and e^{-z}I_nu(z) √(2πz) → 1 on the real axis (DLMF 10.40.1–2)."""
    z = np.array([1e9, 1e12, 1e15], dtype=complex)
    for val, norm in ((_special.kve_np(nu, z), np.sqrt(2 * z / np.pi)), (_special.ive_np(nu, z), np.sqrt(2 * np.pi * z))):
        assert np.all(np.isfinite(val))
        assert np.max(np.abs(val * norm - 1)) < 1e-9 + 1e-15  # next term (4nu²−1)/(8z) ≤ 3.75e-10
    real = _special.kve_np(nu, np.array([30.0, 1e3]))
    assert real.dtype == np.float64 and np.all(np.isfinite(real))


def test_acoustic_c_i_at_very_large_s_is_finite():
    """Acoustic ĉ_i(1, s) at |s| = 1e9 (NaN through scipy's AMOS) agrees with the 30-digit mpmath path."""
    from fsilib.fluids import Acoustic

    f = Acoustic(2.0, 0.2, 1.0)
    s = np.array([1e9, 1e9 + 1e9j, 3e10j + 1.0])
    v = f.c_i(1.0, s)
    ref = f.c_i(1.0, s, digits=30)
    for a, b in zip(v, ref):
        assert np.isfinite(a) and abs(a - complex(b)) <= 1e-14 * abs(complex(b))
