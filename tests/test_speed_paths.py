"""Correctness of the fast paths: prepared inversions, derivatives from the same samples, Newton
refinement of maxima, shared kernels and chunked W sweeps (no timing assertions)."""
import math

import numpy as np
import pytest

from fsilib.excitations import SineShock
from fsilib.fluids import InVacuo, Viscous
from fsilib.laplace import invert, invert_delayed, prepare, prepare_delayed
from fsilib.maxima import max_abs
from fsilib.modal import ModalSolution
from fsilib.responses import InvertedSolution, SharedKernels, solve_shock
from fsilib.sweeps import chunk_W, design_curve_W, inversion_samples, sweep


def counting(F):
    calls = []

    def G(s):
        calls.append(len(s))
        return F(s)

    return G, calls


def test_prepared_equals_invert_and_draws_once():
    # 1/(s²+1)² ↔ (sin t − t cos t)/2 (a double pole: closed form)
    F, calls = counting(lambda s: 1 / (s * s + 1) ** 2)
    prep = prepare(F, 30.0, max_frequency=1.0)
    t = np.array([0.37, 2.9, 7.7, 12.5, 29.99])  # scattered: no FFT, no T adjustment in invert
    a = prep(t)
    b = invert(lambda s: 1 / (s * s + 1) ** 2, t, max_frequency=1.0, t_max=30.0)
    assert np.array_equal(a.values, b.values)
    exact = (np.sin(t) - t * np.cos(t)) / 2
    assert np.max(np.abs(a.values - exact)) < 1e-11 * 15
    n = len(calls)
    for x in np.linspace(1.0, 30.0, 7):
        prep([x])
    assert len(calls) == n == 1  # every band of [t_max/2^16, t_max] was drawn at once


def test_prepared_derivatives_from_the_same_samples():
    # f = (sin t − t cos t)/2: f' = t sin t / 2, f'' = (sin t + t cos t)/2 (f(0) = f'(0) = 0)
    F, calls = counting(lambda s: 1 / (s * s + 1) ** 2)
    prep = prepare(F, 20.0, max_frequency=1.0)
    t = np.linspace(0.05, 20, 400)
    d1 = prep(t, derivative=1)
    d2 = prep(t, derivative=2)
    assert np.max(np.abs(d1.values - t * np.sin(t) / 2)) < 1e-10 * 10
    assert np.max(np.abs(d2.values - (np.sin(t) + t * np.cos(t)) / 2)) < 1e-10 * 10
    assert len(calls) == 1
    # t = 0 by the initial-value theorem of s·s^m F: f''(0+) = lim s³ F = 0
    assert abs(prep([0.0], derivative=2).values[0]) < 1e-10


def test_small_times_draw_their_band_later_and_stay_accurate():
    F, calls = counting(lambda s: 1 / (s + 1))
    prep = prepare(F, 10.0, t_min=1.0)
    t = np.array([1e-3, 0.02, 5.0])
    res = prep(t)
    assert len(calls) == 2  # the bands below t_min, in one further call
    assert np.max(np.abs(res.values - np.exp(-t))) < 1e-12


def test_floor_evaluates_small_times_in_its_band_without_new_samples():
    # sin(30 t)/30: the times below the floor's band are summed in that band (no further call of F).
    # There the series is outside its θ range: for this f (f'(0+) = 1, a kink of the periodic
    # extension) the value at t = 1e-3 is off by 1.8e-3 of max|f| (measured), enough to rank
    # candidates with (the grid sampling itself misses ~3 % of a peak); the responses from rest that
    # fsilib samples this way are smoother (5e-9, fsilib.laplace). Other times: as without floor.
    F, calls = counting(lambda s: 1 / (s * s + 900))
    prep = prepare(F, 20.0, max_frequency=30.0, t_min=0.5)
    t = np.array([1e-3, 0.01, 0.1, 0.3, 0.6, 5.0])
    res = prep(t, estimate=False, floor=0.5)
    assert len(calls) == 1
    err = np.abs(res.values - np.sin(30 * t) / 30)
    assert np.max(err[:4]) < 1e-2 / 30
    assert np.max(err[4:]) < 1e-12
    with pytest.raises(ValueError, match="floor"):
        prep(t, floor=0.0)


def test_sampling_floor_changes_no_maximum(monkeypatch):
    # acoustic (the kernels' cost grows with |s|): the floor of the sampling pass draws fewer samples
    # and leaves both maxima and their estimates as they are (the candidates are refined on the
    # ordinary bands)
    import fsilib.responses as R
    from fsilib.fluids import Acoustic

    fluid = Acoustic(2.0, 0.2, 1.0)
    with_floor = solve_shock(fluid, 0.3, 0.125, N=3)
    monkeypatch.setattr(R, "SAMPLING_FLOOR_PERIODS", None)
    without = solve_shock(fluid, 0.3, 0.125, N=3)
    assert with_floor.settings["samples"] < without.settings["samples"]
    for q in ("max_tip_displacement", "max_tip_acceleration_ratio"):
        assert abs(getattr(with_floor, q) / getattr(without, q) - 1) < 1e-13
        assert with_floor.error_estimate[q] == pytest.approx(without.error_estimate[q], rel=1e-6)


def test_lower_order_and_no_estimate():
    prep = prepare(lambda s: 1 / (s * s + 900), 20.0, max_frequency=30.0)
    t = np.linspace(0.1, 20, 300)
    exact = np.sin(30 * t) / 30
    low = prep(t, estimate=False, order=6)
    assert np.all(np.isnan(low.error_estimate))
    assert np.max(np.abs(low.values - exact)) < 1e-9 / 30
    with pytest.raises(ValueError, match="order"):
        prep(t, order=100)


def test_fft_step_grid_equals_pointwise_evaluation():
    prep = prepare(lambda s: 1 / (s * s + 2500), 25.0, max_frequency=50.0)
    dt = prep.fft_step(0.01)
    assert dt <= 0.01 and dt > 0.01 / 1.2
    grid = dt * np.arange(int(25.0 / dt))
    full = prep(grid, estimate=False).values          # FFT heads
    some = prep(grid[1::97], estimate=False).values   # direct sums (non-uniform selection)
    # same sum, two roundings: they agree to the double-precision floor of the method (~1e-12 of
    # the peak 1/50 for this ω, laplace docs); a wrong FFT index or phase would differ by O(1/50)
    assert np.max(np.abs(full[1::97] - some)) < 1e-11 / 50
    assert np.max(np.abs(full[1:] - np.sin(50 * grid[1:]) / 50)) < 5e-11 / 50


def test_prepare_delayed_equals_invert_delayed_and_closed_form():
    # sin t on [0, 2π]: pieces 1/(s²+1) and −e^{−2πs}/(s²+1)
    pieces = [(0.0, lambda s: 1 / (s * s + 1)), (2 * math.pi, lambda s: -1 / (s * s + 1))]
    t = np.linspace(0, 15, 301)
    prep = prepare_delayed(pieces, 15.0, max_frequency=1.0)
    a = prep(t)
    b = invert_delayed(pieces, t, max_frequency=1.0)
    exact = np.where(t <= 2 * math.pi, np.sin(t), 0.0)
    assert np.max(np.abs(a.values - exact)) < 1e-11
    assert np.max(np.abs(b.values - exact)) < 1e-11


def test_newton_refinement_of_a_maximum():
    # f = e^{-t/10} sin 3t: f' = 0 where tan 3t = 30, first root is the global max on [0, 10]
    calls = []

    def f(t):
        calls.append(np.size(t))
        t = np.asarray(t)
        return np.exp(-t / 10) * np.sin(3 * t)

    fp = lambda t: np.exp(-np.asarray(t) / 10) * (3 * np.cos(3 * np.asarray(t)) - np.sin(3 * np.asarray(t)) / 10)
    fpp = lambda t: np.exp(-np.asarray(t) / 10) * (-(9 - 0.01) * np.sin(3 * np.asarray(t)) - 0.6 * np.cos(3 * np.asarray(t)))
    value, where = max_abs(f, 10.0, 200, derivative=fp, second_derivative=fpp)
    t_star = math.atan(30.0) / 3
    assert abs(where - t_star) < 1e-9
    assert abs(value - f(np.array([t_star]))[0]) < 1e-15
    # sampling, candidates, refined points, the crest guard at ±δ (one vectorised call each): no
    # scalar Brent calls
    assert len(calls) <= 4 and max(calls[-2:]) > 1


def test_kink_maximum_falls_back_to_brent():
    f = lambda t: 1 - np.abs(np.asarray(t) - 1.3)
    fp = lambda t: -np.sign(np.asarray(t) - 1.3)
    fpp = lambda t: np.zeros(np.shape(t))
    value, where = max_abs(f, 3.0, 77, derivative=fp, second_derivative=fpp)
    # f' has no root (Newton's bisection does not converge in its 12 steps): Brent's bounded method,
    # whose termination (scipy fminbound) is sqrt(eps)·|x| + xatol/3 ≈ 2e-8 here; at a kink the
    # value is off by as much as t
    assert abs(where - 1.3) < 3e-8 and abs(value - 1) < 3e-8


@pytest.mark.parametrize("W", [0.3, 1.7])
def test_inverted_maxima_match_the_exact_modal_maxima(W):
    fluid, M, N = InVacuo(), 0.125, 6
    modal = solve_shock(fluid, W, M, N=N)
    inv = solve_shock(fluid, W, M, N=N, method="dehoog")
    assert abs(modal.max_tip_displacement - inv.max_tip_displacement) < 1e-10
    assert abs(modal.max_tip_acceleration_ratio - inv.max_tip_acceleration_ratio) < 1e-10
    assert abs(modal.time_of_max_displacement - inv.time_of_max_displacement) < 1e-5


def test_tip_derivatives_match_the_modal_solution():
    fluid, W, M, N = InVacuo(), 0.3, 0.125, 6
    exact = ModalSolution(fluid, N, W, M)
    inv = InvertedSolution(fluid, N, W, M, 30.0)
    t = np.linspace(0, 30, 601)
    v = exact.tip(exact.modal_response(SineShock(), t, 1))
    jerk_rel = exact.tip(exact.modal_response(SineShock(), t, 3))
    vi = inv.tip_displacement(t, derivative=1, estimate=False).values
    assert np.max(np.abs(vi - v)) < 1e-9 * np.abs(v).max()
    # d/dt ẍ_a = d/dt ẍ_rel + d/dt ẍ_i = jerk_rel + ½cos t on (0, 2π); away from the kinks at 0, 2π
    ji = inv.tip_acceleration(t, derivative=1, estimate=False).values
    ref = jerk_rel + np.where(t < 2 * math.pi, 0.5 * np.cos(t), 0.0)
    away = np.abs(t - 2 * math.pi) > 0.2
    assert np.max(np.abs(ji - ref)[away]) < 1e-8 * np.abs(ref).max()


def test_shared_kernels_are_computed_once_and_change_nothing():
    fluid = Viscous(2.0, 0.2, 1000.0)
    Ws = [0.3, 0.33, 0.36]
    chunks = chunk_W(Ws, 6)
    assert len(chunks) == 1
    idx, t_max, wmax = chunks[0]
    shared = SharedKernels(fluid, 6, t_max, wmax)
    computed = []
    real = fluid.kernels
    shared.fluid = type("Counting", (), {"kernels": lambda self, s, *a, **k: computed.append(s.tobytes()) or real(s, *a, **k)})()
    evaluations = []
    for W in Ws:
        r = solve_shock(fluid, W, 0.125, N=6, kernels=shared)
        evaluations.append(shared.evaluations)
        alone = solve_shock(fluid, W, 0.125, N=6)
        assert abs(r.max_tip_displacement - alone.max_tip_displacement) < 1e-10
        assert abs(r.max_tip_acceleration_ratio - alone.max_tip_acceleration_ratio) < 1e-10
    assert len(computed) == len(set(computed))          # every s-array once
    # the first W draws the window's first series and the second series of the bands of its two
    # maxima (lazy estimate, one array per band); the others add at most a band they need besides
    assert evaluations[0] > 0 and evaluations[-1] - evaluations[0] < evaluations[0] / 4


def test_chunks_cover_all_W_within_twice_the_own_sample_count():
    from fsilib.sweeps import _window_and_coverage

    W = np.geomspace(0.02, 10, 200)
    chunks = chunk_W(W, 6)
    seen = np.concatenate([c[0] for c in chunks])
    assert sorted(seen.tolist()) == list(range(200))
    for idx, t_max, wmax in chunks:
        cost = inversion_samples(wmax, t_max)
        for i in idx:
            t_i, w_i = _window_and_coverage(W[i], 6)
            assert t_i <= t_max and w_i <= wmax
            assert cost <= 2 * inversion_samples(w_i, t_i)
    assert len(chunks) < 20


def test_chunked_sweep_and_design_curve_equal_pointwise_solves():
    fluid = Viscous(2.0, 0.2, 1000.0)
    Ws = [0.3, 0.33, 0.36]
    direct = np.array([solve_shock(fluid, w, 0.125, N=6).max_tip_acceleration_ratio for w in Ws])
    curve = design_curve_W(fluid, Ws, 0.125, N=6)
    swept = sweep("viscous", "W", Ws, M=0.125, N=6, beta=1000.0, executor="serial").values
    assert np.max(np.abs(curve - direct)) < 1e-10
    assert np.max(np.abs(swept - direct)) < 1e-10
