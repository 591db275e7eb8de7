"""ĉ_q(1, s) of Eq. (58) by the poles and Taylor series of G (fluids/_acoustic_poles.py) against 30 digits."""
import math

import mpmath
import numpy as np
import pytest

from fsilib import beam
from fsilib._generated import acoustic as G
from fsilib.fluids import Acoustic
from fsilib.fluids import _acoustic_poles as P
from fsilib.fluids import _acoustic_hankel as H

EPS = 2.2e-16
ALPHAS = [1.05, 1.5, 2.0, 4.0, 10.0]


def _cross_mp(mu, alpha):
    """The cross product F(μ) = J₁'(μ)Y₁'(αμ) − Y₁'(μ)J₁'(αμ) at the current mpmath precision."""
    dj = lambda x: mpmath.besselj(1, x, 1)  # noqa: E731
    dy = lambda x: mpmath.bessely(1, x, 1)  # noqa: E731
    return dj(mu) * dy(alpha * mu) - dy(mu) * dj(alpha * mu)


@pytest.mark.parametrize("alpha", [1.05, 1.2, 1.5, 2.0, 10.0])
def test_poles_and_residues_against_30_digits(alpha):
    """The table's p_j = μ_j² (j ≤ J): μ_j is mpmath's root of the cross product at 30 digits (from the
    double value; p_j within 4ε: refined at 30 digits, then two roundings). ρ_j: the residue of the
    30-digit generated kernel, 1/(d(1/G)/dz) at z = −μ_j², within 4ε."""
    p, rho, _, _ = P.table(alpha)
    js = sorted({0, 1, p.size // 2, p.size - 1})
    with mpmath.workdps(30):
        a = mpmath.mpf(alpha)
        inv = lambda z: 1 / G.cq1_mp(mpmath.sqrt(z), 0, a, mpmath.mpf(0), mpmath.mpf(1))  # noqa: E731
        for j in js:
            root = mpmath.findroot(lambda m: _cross_mp(m, a), mpmath.sqrt(mpmath.mpf(p[j])))
            assert abs(p[j] - root**2) <= 4 * EPS * root**2, (j, float((p[j] - root**2) / root**2))
            res = 1 / mpmath.diff(inv, mpmath.mpc(-root**2))
            assert abs(rho[j] - res) <= 4 * EPS * abs(res), (j, float(abs(rho[j] - res) / abs(res)))


def test_pole_structure_for_alpha_2():
    """μ₁ ≈ 0.677, then spacings → π/(α − 1) (McMahon), residues > 0 and → 2/(α − 1)."""
    mu, rho = P.poles(2.0, 100.0)
    assert abs(mu[0] - 0.677) < 1e-3
    gaps = np.diff(mu)
    assert np.all(np.abs(gaps[5:] - np.pi) < 0.02) and abs(gaps[-1] - np.pi) < 1e-3
    assert np.all(rho > 0) and abs(rho[-1] - 2.0) < 1e-3
    # the sign changes of F on the grid miss no zero: Sturm–Liouville count below μ, ≈ 1 + μ(α − 1)/π
    assert mu.size == 1 + int(100.0 / np.pi)


def _bound(z, alpha):
    """First-order rounding bound of cq1 relative to |G(z)|: every pole term ρ/(z + p) carries a few ε
    and the rounding of z + p (relative ε(|z| + p)/|z + p|: the conditioning near a pole), the series
    of h a few ε times its coefficients' size."""
    p, rho, Rc, b = P.table(alpha)
    t = np.abs(rho[None, :] / (z[:, None] + p[None, :]))
    size = (t * (1 + (np.abs(z)[:, None] + p[None, :]) / np.abs(z[:, None] + p[None, :]))).sum(1) + 2 * np.abs(b).sum()
    return size


@pytest.mark.parametrize("alpha", ALPHAS)
def test_disc_path_against_30_digits(alpha):
    """Random z = κ² in the disc |z| ≤ radius², half of them within |Im z| ≤ 0.1 of the real axis (the
    propagating modes of Fourier samples s = σ + iω near the poles), for q = 0 (Δ = 1) and q ≥ 1 (Δ = 2).
    Within 4ε times the first-order bound everywhere; within 1e-15 where that bound is ≤ 2 (away
    from the poles and from the zeros of G between them; the double generated kernel: measured up
    to 6e-15 there)."""
    rng = np.random.default_rng(int(alpha * 100))
    r2 = H.radius(alpha) ** 2
    n = 40
    z = np.concatenate([np.sqrt(rng.uniform(0, 1, n)) * r2 * np.exp(1j * rng.uniform(-np.pi, np.pi, n)),
                        rng.uniform(-r2, r2, n) + 1j * rng.uniform(-0.1, 0.1, n)])
    q = rng.integers(0, 3, z.size)
    assert P.applies(z, alpha).all()
    val = P.cq1(z, q, alpha)
    size = _bound(z, alpha)
    with mpmath.workdps(30):
        a, zero, one = mpmath.mpf(alpha), mpmath.mpf(0), mpmath.mpf(1)
        for v, zv, qv, sz in zip(val, z, q, size):
            ref = complex(G.cq1_mp(mpmath.sqrt(mpmath.mpc(zv)), int(qv), a, zero, one))   # κ = √z, γ = 0
            cond = sz * (1 if qv == 0 else 2) / abs(ref)
            err = abs(v - ref) / abs(ref)
            assert err <= 4 * EPS * cond, (zv, qv, err, cond)
            if cond <= 2:
                assert err <= 1e-15, (zv, qv, err)


def test_no_table_beyond_max_poles_and_generated_kernel_kept():
    """α = 30 would need ~420 poles: no table, the disc path applies nowhere, ĉ_q = the generated kernel."""
    assert P.table(30.0) is None
    assert not P.applies(np.array([1.0 + 1j, -3.0]), 30.0).any()
    f = Acoustic(30.0, 0.2, 1.0)
    s = np.array([0.4 + 3j, 0.3 + 11j])
    q = np.arange(8)                      # |κ_q| < 22.6 and |Ωs|² > k_q²/4: neither Hankel nor Taylor
    got = f._cq1_np(s, q)
    assert np.array_equal(got, G.cq1_np(s[:, None], q[None, :], 30.0, 0.2, 1.0))


@pytest.mark.parametrize("alpha", [1.05, 2.0, 10.0])
def test_double_kernels_disc_path_equals_generated_kernel_sum(alpha):
    """Ĉ(s) with the disc path (Ω = 1: |κ_q| < 22.6 with |Ωs|² > k_q²/4 for most small q) vs the
    same q-sum with the generated kernel alone (≤ 1e-14 of max|C|, as the Hankel and Taylor paths)."""
    f = Acoustic(alpha, 0.2, 1.0)
    s = np.array([0.4 + 3j, 0.05 + 7.3j, 0.6 + 20j, 2.0 + 0.1j])
    q = np.arange(60)
    z = (s[:, None]) ** 2 + (np.pi * 0.2 * q[None, :]) ** 2
    assert P.applies(z, alpha).sum() >= 40
    got = f._direct_np(s, 4, 60)
    Pm = beam.projections(4, 59)
    c = G.cq1_np(s[:, None], q[None, :], alpha, 0.2, 1.0)
    ref = np.einsum("sq,mq,nq->smn", c, Pm, Pm)
    assert np.max(np.abs(got - ref)) <= 1e-14 * np.max(np.abs(ref))


def _band_onsets(alpha, Omega, above, count=2):
    """The first ``count`` onsets μ_j/Ω > ``above`` of the annulus bands, μ_j the zeros of
    F = J₁'(μ)Y₁'(αμ) − Y₁'(μ)J₁'(αμ) by mpmath (a scan of step 1/50 of the spacing, then findroot)."""
    a = mpmath.mpf(alpha)

    def F(mu):
        d = lambda f, x: f(1, x, derivative=1)   # noqa: E731
        return d(mpmath.besselj, mu) * d(mpmath.bessely, a * mu) - d(mpmath.bessely, mu) * d(mpmath.besselj, a * mu)

    h = mpmath.pi / (50 * (a - 1))
    mu, f0, found = h, F(h), []
    while len(found) < count:
        f1 = F(mu + h)
        if mpmath.sign(f0) != mpmath.sign(f1):
            root = mpmath.findroot(F, (mu, mu + h), solver="anderson")
            if root / Omega > above:
                found.append(float(root / Omega))
        mu, f0 = mu + h, f1
    return found


@pytest.mark.parametrize("alpha, Omega, coverage", [
    (2.0, 0.1, 6.17),    # second band 32.8: 1.5 × it inside [4c, 8c]
    (1.5, 0.3, 10.0),    # bands 20.9, 41.9: inside
    (2.0, 1.0, 20.0),    # dense bands (spacing π): the floor 4c
    (2.0, 0.02, 6.0),    # first band 33.9 within the cap, second 190: the cap 8c
    (2.0, 1e-4, 6.0),    # no band within the cap (first at 6.8e3): the floor 4c
])
def test_estimate_reach_is_one_and_a_half_second_band_within_four_to_eight_coverages(alpha, Omega, coverage):
    first, second = _band_onsets(alpha, Omega, coverage)
    expected = 4 * coverage if first > 8 * coverage else min(max(4 * coverage, 1.5 * second), 8 * coverage)
    assert Acoustic(alpha, 0.2, Omega).estimate_reach(coverage) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("alpha, Omega, coverage", [(2.0, 1.0, 89.6), (1.5, 2.0, 30.0)])
def test_estimate_reach_is_twice_the_coverage_where_nine_bands_start_below_it(alpha, Omega, coverage):
    """Dense bands (c ≥ 9 spacings π/((α − 1)Ω)): the reach is 2c, and the bands found by root finding
    start at least nine times in (c, 2c); just below the threshold the floor 4c holds."""
    f = Acoustic(alpha, 0.2, Omega)
    assert f.estimate_reach(coverage) == pytest.approx(2 * coverage, rel=1e-12)
    onsets = _band_onsets(alpha, Omega, coverage, count=9)
    assert onsets[-1] < 2 * coverage
    threshold = 9 * math.pi / ((alpha - 1) * Omega)
    assert f.estimate_reach(0.99 * threshold) >= 4 * 0.99 * threshold


def test_estimate_settings_only_where_there_is_a_reach_and_a_second_series():
    from fsilib.fluids import Potential

    f = Acoustic(2.0, 0.2, 0.1)
    assert f.estimate_settings(6.17, "dehoog") == {"check_coverage": f.estimate_reach(6.17) / 6.17}
    assert f.estimate_settings(6.17, "fourier") == {"check_coverage": f.estimate_reach(6.17) / 6.17}
    assert f.estimate_settings(6.17, "talbot") == {}           # no second series: Talbot refuses these poles
    assert Potential(2.0, 0.2).estimate_settings(6.17, "dehoog") == {}


def test_fluid_kernel_inversion_uses_the_fluid_reach():
    from fsilib.kernels import fluid_kernel

    f = Acoustic(2.0, 0.2, 1.0)
    k = fluid_kernel(f, "c_i", np.linspace(0.1, 2.0, 5), max_frequency=20.0)
    assert k.settings["inversion"]["check_coverage"] == pytest.approx(f.estimate_reach(20.0) / 20.0)
