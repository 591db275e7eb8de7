"""The yardstick of the inversion: Laplace inversion of the coupled system against the exact modal solution."""
import numpy as np
import pytest

from fsilib.excitations import SineShock
from fsilib.fluids import InVacuo
from fsilib.modal import ModalSolution
from fsilib.responses import InvertedSolution, solve_shock

W, M, N = 0.3, 0.125, 6


def fluids():
    out = [InVacuo()]
    try:
        from fsilib.fluids import Potential
        out.append(Potential(2.0, 0.2))
    except ImportError:  # pragma: no cover - while the potential model is being built
        pass
    return out


@pytest.mark.parametrize("fluid", fluids(), ids=lambda f: f.name)
@pytest.mark.parametrize("method", ["dehoog", "fourier"])
def test_fourier_series_inversion_matches_modal_over_100(fluid, method):
    t = np.linspace(0, 100, 1001)
    exact = ModalSolution(fluid, N, W, M)
    x = exact.tip(exact.modal_response(SineShock(), t))
    a = exact.tip(exact.modal_response(SineShock(), t, 2)) + SineShock().acceleration(t)
    inv = InvertedSolution(fluid, N, W, M, 100.0, method=method)
    xi, ai = inv.tip_displacement(t), inv.tip_acceleration(t)
    for computed, ref in ((xi, x), (ai, a)):
        err = np.abs(computed.values - ref)
        assert err.max() <= 1e-10 * np.abs(ref).max()
        # the error estimate is honest: not below the true error by more than a factor 3
        assert np.all(err <= 3 * computed.error_estimate + 1e-15 * np.abs(ref).max())


def test_response_function_by_inversion_matches_modal():
    t = np.linspace(0, 20, 201)
    exact = ModalSolution(InVacuo(), N, 1.0, M).response_function(t)
    inv = InvertedSolution(InVacuo(), N, 1.0, M, 20.0).response_functions(t)
    assert np.max(np.abs(inv.values - exact)) <= 1e-10 * np.abs(exact).max()


def test_shock_maxima_agree_between_methods():
    modal = solve_shock(InVacuo(), W, M, N=N)
    inverted = solve_shock(InVacuo(), W, M, N=N, method="dehoog")
    assert abs(modal.max_tip_displacement - inverted.max_tip_displacement) < 1e-10
    assert abs(modal.max_tip_acceleration_ratio - inverted.max_tip_acceleration_ratio) < 1e-10


def test_thirty_digit_shock_maxima_are_backed_by_forty_digits():
    try:
        from fsilib.fluids import Potential
    except ImportError:  # pragma: no cover
        pytest.skip("potential model not available")
    import mpmath

    r30 = solve_shock(Potential(2.0, 0.2), W, M, N=3, digits=30)
    r40 = solve_shock(Potential(2.0, 0.2), W, M, N=3, digits=40)
    with mpmath.workdps(40):
        assert abs(r30.max_tip_displacement - r40.max_tip_displacement) < mpmath.mpf(10) ** -27
        assert abs(r30.max_tip_acceleration_ratio - r40.max_tip_acceleration_ratio) < mpmath.mpf(10) ** -27
        assert r30.error_estimate["max_tip_displacement"] < mpmath.mpf(10) ** -25


@pytest.mark.parametrize("kind, amplitudes", [("step", (0.5, -0.5)), ("ramp", (0.2, -0.4, 0.2))])
def test_inversion_of_step_and_ramp_pulses_matches_modal(kind, amplitudes):
    from fsilib.excitations import Excitation, Piece
    from fsilib.fluids import Potential

    fluid, delays = Potential(2.0, 0.2), (0.0, 2.0, 4.0)[:len(amplitudes)]
    exc = Excitation(tuple(Piece(d, kind, a) for d, a in zip(delays, amplitudes)))
    t = np.linspace(0, 30, 301)
    away = np.min(np.abs(t[:, None] - np.array(delays)[None, :]), axis=1) > 0.05  # a step's ẍ_a jumps at its delay
    exact = ModalSolution(fluid, 4, W, M)
    inv = InvertedSolution(fluid, 4, W, M, 30.0, excitation=exc)
    for m in (0, 1):
        x = exact.tip(exact.modal_response(exc, t, m))
        a = exact.tip(exact.modal_response(exc, t, 2 + m)) + exc.derivative(t, m)
        for computed, ref in ((inv.tip_displacement(t, m), x), (inv.tip_acceleration(t, m), a)):
            err = np.abs(computed.values - ref)[away]
            assert err.max() <= 1e-10 * np.abs(ref).max()
            assert np.all(err <= 3 * computed.error_estimate[away] + 1e-15 * np.abs(ref).max())
