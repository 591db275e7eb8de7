"""The coupled-fronts route to the acoustic tip displacement (fsilib.coupled_fronts), double precision.

Independent reasons for the expected numbers:
* initial-value theorem: F(s) = φ(1)ᵀĤ(s)/(s² + 1) → −φ_1(1)φ_1⁰ s⁻⁴ for N = 1 (Ĉ = O(1/s));
* order of the remainder: the kernel expansions omit Ĉ's s^{−13/2} first, so F − F_sing = O(s^{−21/2})
  on the Bromwich line: doubling |s| divides it by ≥ 2^{10} (F itself only by 2^4);
* the direct de Hoog inversion of F, whose error falls like coverage⁻⁵ (benchmarks/acoustic_coverage.py)
  and which an independent wave-equation solution confirms to 1e-11 in displacement
  (tests/test_time_domain_acoustic.py), agrees at its own accuracy.
"""
import numpy as np
import pytest

from fsilib import beam
from fsilib.coupled_fronts import CoupledFronts
from fsilib.fluids import Acoustic
from fsilib.laplace import invert

FLUID = dict(alpha=1.6, gamma=0.25, Omega=0.7)
W, M, T_MAX = 0.6, 0.15, 15.2


@pytest.fixture(scope="module")
def full_order():
    return CoupledFronts(Acoustic(**FLUID), 1, W, M, t_cut=4 * T_MAX + 1)


@pytest.fixture(scope="module")
def fronts():
    # double precision: fronts beyond 25 to their leading order only (their high-order coefficients,
    # aliased from the end of the period with e^{-2aT} ~ 1e-13, would cost ~1e-5)
    return CoupledFronts(Acoustic(**FLUID), 1, W, M, t_cut=4 * T_MAX + 1, t_near=25, far_h=8)


def test_leading_coefficient_is_the_initial_value_theorem(fronts):
    phi_tip = beam.mode_shape(1, 1.0)
    assert fronts.coef[0, 8] == pytest.approx(-phi_tip * beam.phi0(1)[0], rel=1e-12)
    assert np.all(fronts.coef[:, :8] == 0)   # F = O(s^-4) at every front


def test_remainder_decays_like_the_first_omitted_order(full_order):
    y = np.array([40.0, 80.0, 160.0, 320.0])
    s = 1.0 + 1j * y
    F, R = full_order.full(s), full_order.full(s) - full_order.singular(s)
    assert np.all(np.abs(F[1:] / F[:-1]) > 2.0 ** -4.5)
    assert np.all(np.abs(R[1:] / R[:-1]) < 2.0 ** -10)


def _inverted(fronts, t, coverage):
    def R(s):
        return fronts.full(s) - fronts.singular(s)

    res = invert(R, t, method="dehoog", max_frequency=coverage, singularities="imaginary-axis-infinite", t_max=T_MAX)
    return res.values + fronts.singular_time(t)


def test_agrees_with_the_direct_inversion_and_converges_faster(fronts):
    t = np.array([1.0, 12.0])
    direct = invert(fronts.full, t, method="dehoog", max_frequency=200, singularities="imaginary-axis-infinite",
                    t_max=T_MAX).values
    direct_low = invert(fronts.full, t, method="dehoog", max_frequency=40, singularities="imaginary-axis-infinite",
                        t_max=T_MAX).values
    x40, x80 = _inverted(fronts, t, 40), _inverted(fronts, t, 80)
    assert np.max(np.abs(x80 - direct)) < 1e-10
    # the same coverage change moves the direct inversion by >1e-9 and the remainder's by <1e-11
    assert np.max(np.abs(direct_low - direct)) > 1e-9
    assert np.max(np.abs(x40 - x80)) < 1e-11


@pytest.mark.parametrize("derivative", [1, 2, 3])
def test_singular_time_derivatives_are_derivatives(fronts, derivative):
    t, h = np.array([1.0, 3.3, 9.1]), 1e-5   # between fronts (j u = 0.42 j)
    fd = (fronts.singular_time(t + h, derivative - 1) - fronts.singular_time(t - h, derivative - 1)) / (2 * h)
    assert np.allclose(fronts.singular_time(t, derivative), fd, rtol=1e-7, atol=1e-7)


#: sine-shock maxima of the coupled-fronts method at 20-30 digits, each confirmed by a second setting
#: (coverage, digits) to every printed digit, except the last case's (its coverages 60 and 100 differ
#: by 5.6e-17): benchmarks/acoustic_reference.py (--max, --acc, --n2,
#: --others) and docs/acoustic_reference.md
FRONTS_MAXIMA = [
    ((1.6, 0.25, 0.7), 0.6, 0.15, 1, "max_tip_displacement", 0.271206995962402996891427164882771),
    ((1.6, 0.25, 0.7), 0.6, 0.15, 1, "max_tip_acceleration_ratio", 2.17954814385074158167299174237996),
    ((1.6, 0.25, 0.7), 0.6, 0.15, 2, "max_tip_displacement", 0.269352394498594271965430380078033),
    ((1.6, 0.25, 2.0), 0.6, 0.15, 1, "max_tip_displacement", 0.30966045659145791102418),
    ((3.0, 0.25, 0.5), 1.0, 0.3, 1, "max_tip_displacement", 0.11649509747073538701301),
]


@pytest.mark.parametrize("params, W, M, N, quantity, reference", FRONTS_MAXIMA)
def test_double_estimates_cover_the_distance_to_the_fronts_values(params, W, M, N, quantity, reference):
    """The double path at its default coverage (error 2e-9 ... 9e-8 in max|x|, coverage-limited) and
    its error estimate, whose second series must reach the fluid resonances above the coverage."""
    from fsilib.responses import solve_shock

    got = solve_shock(Acoustic(*params), W, M, N=N)
    err = abs(float(getattr(got, quantity)) - reference)
    assert err > 1e-12                         # the default coverage's error, not the double floor
    assert err <= got.error_estimate[quantity]


def test_double_estimate_covers_where_the_next_resonances_lie_past_twice_the_coverage():
    """Ω = 0.35: the first band's resonances crowd just above the default coverage ω_1 = 2.11, and a
    second series doubling it agrees with the first to 1e-10 while both are 4.5e-6 off. Reference:
    the same path at coverage 400 (its estimate ~5e-13; coverage 200 agrees with it to 7e-12)."""
    from fsilib.responses import solve_shock

    fluid = Acoustic(1.6, 0.25, 0.35)
    ref = solve_shock(fluid, 0.6, 0.15, N=1, max_frequency=400)
    got = solve_shock(fluid, 0.6, 0.15, N=1)
    assert ref.error_estimate["max_tip_displacement"] < 1e-11
    err = abs(got.max_tip_displacement - ref.max_tip_displacement)
    assert 1e-6 < err <= got.error_estimate["max_tip_displacement"]
