"""The claim checkers of fsilib.claims on curves whose answer is known by construction."""
import numpy as np
import pytest

from fsilib import beam, claims
from fsilib.claims import DIFFERS, NOT_RESOLVED, PASS, by_claim, mode_extremes, mode_peaks


def _curve(W, heights):
    """Bumps of the given heights at W_n = 1/λ_n² on a flat base of 1."""
    centres = 1 / beam.eigenvalues(len(heights)) ** 2
    v = np.ones_like(W)
    for c, h in zip(centres, heights):
        v += (h - 1) * np.exp(-(np.log(W / c) / 0.08) ** 2)
    return v


def _verdicts(vs):
    return [v.verdict for v in vs]


def test_mode_peaks_finds_each_mode_resonance():
    W = np.geomspace(0.003, 10, 2000)  # log step 0.004: sampling lowers a bump of width 0.08 by < 0.3 %
    heights = [4.0, 2.6, 2.2, 1.9, 1.8]
    found = mode_peaks(W, _curve(W, heights))
    centres = 1 / beam.eigenvalues(5) ** 2
    assert len(found) == 5
    for (Wk, vk), c, h in zip(found, centres, heights):
        assert abs(np.log(Wk / c)) < 0.03 and abs(vk - h) < 0.01


def test_a_peak_at_the_grid_edge_is_not_resolved():
    """A grid ending at W = 0.1 inside mode 2's window: the curve still rises there (its bump is at
    1/λ_2² ≈ 0.045), so the largest value is the end point and says nothing about the peak."""
    W = np.geomspace(0.1, 1.0, 6)
    found = mode_extremes(W, _curve(W, [4.0, 2.6]), modes=2)
    assert found[0].resolved and not found[1].resolved
    assert "first point" in found[1].reason
    assert not claims.find_extreme(W, W, "max").resolved                   # increasing: the last point
    assert claims.find_extreme(W, -(np.log(W / 0.3)) ** 2, "max").resolved  # an interior maximum


def test_fig7b_claims_follow_the_data():
    W = np.geomspace(0.003, 10, 400)
    pot = _curve(W, [4.0, 2.6, 2.2, 1.9, 1.8])
    lowered = _curve(W, [3.9, 2.5, 2.1, 1.7, 1.79])  # 4th reduced more than the 5th: both claims hold
    data = {"W_dimensionless": W, "max_acc_ratio_potential_dimensionless": pot,
            "max_acc_ratio_viscous_beta1000_dimensionless": lowered}
    assert _verdicts(claims.fig7b(data)) == [PASS, PASS]
    raised = _curve(W, [4.1, 2.6, 2.2, 1.9, 1.8])  # first peak higher: the first claim must fail
    assert claims.fig7b(dict(data, max_acc_ratio_viscous_beta1000_dimensionless=raised))[0].verdict == DIFFERS


def test_fig7b_peaks_beyond_the_grid_are_not_resolved():
    """A grid starting at W = 0.02 holds modes 1-2 (and the rising flank of mode 3 at its first point):
    the 4th-vs-5th claim cannot be decided, the 'every peak' one is decided on the resolved modes only."""
    W = np.geomspace(0.02, 10, 200)
    data = {"W_dimensionless": W, "max_acc_ratio_potential_dimensionless": _curve(W, [4.0, 2.6, 2.2, 1.9, 1.8]),
            "max_acc_ratio_viscous_beta1000_dimensionless": _curve(W, [3.9, 2.5, 2.1, 1.7, 1.79])}
    every, fourth = claims.fig7b(data)
    assert fourth.verdict == NOT_RESOLVED and "mode 4" in fourth.reason
    assert every.verdict == PASS and "modes 1, 2" in every.reason and "mode 3" in every.reason


def test_fig7a_limit_beyond_the_last_point_is_not_resolved():
    W = np.geomspace(0.02, 3.0, 400)  # log step 0.013: sampling lowers a bump of width 0.08 by < 1 %
    data = {"W_dimensionless": W, "max_acc_ratio_vacuo_dimensionless": _curve(W, [5.2, 3.5]),
            "max_acc_ratio_potential_dimensionless": _curve(W, [3.9, 2.6])}
    assert _verdicts(claims.fig7a(data)) == [PASS, PASS, NOT_RESOLVED]
    data["max_acc_ratio_potential_dimensionless"] = _curve(W, [4.5, 2.6])   # not 'barely 4'
    assert _verdicts(claims.fig7a(data)) == [PASS, DIFFERS, NOT_RESOLVED]


def _fig8_data(W, a04_heights):
    wiggle = 1 + 0.05 * np.sin(40 * np.log(W)) * (W > 2)
    return {"W_dimensionless": W, "max_acc_ratio_vacuo_dimensionless": _curve(W, [5.2, 3.5, 3.0, 2.6, 2.3]) * wiggle,
            "max_acc_ratio_potential_dimensionless": _curve(W, [3.9, 2.6, 2.3, 2.0, 1.8]) * wiggle,
            "max_acc_ratio_acoustic_Omega1_dimensionless": _curve(W, [5.4, 4.3, 5.1, 4.9, 4.8])
            * (1 + 0.02 * np.sin(40 * np.log(W)) * (W > 2)),
            "max_acc_ratio_acoustic_Omega0.4_dimensionless": _curve(W, a04_heights) * wiggle}


def test_fig8_claims_use_mode_peaks_not_wiggles():
    """The full-run Fig. 8 curves carry wiggles at large W (local maxima ~1.05): the claims compare mode peaks."""
    W = np.geomspace(0.003, 10, 400)
    vs = claims.fig8(_fig8_data(W, [3.7, 2.6, 2.7, 2.7, 2.6]))
    # the third claim ("the other peaks slightly higher"): mode 2 equal, modes 3-5 17-44 % higher
    assert _verdicts(vs) == [PASS, PASS, DIFFERS] and "(+0.0 %)" in vs[2].value.split(";")[0]
    assert _verdicts(claims.fig8(_fig8_data(W, [3.7, 2.65, 2.4, 2.1, 1.9]))) == [PASS, PASS, PASS]  # 2-6 % higher
    assert _verdicts(claims.fig8(_fig8_data(W, [4.0, 2.6, 2.7, 2.7, 2.6])))[1] == DIFFERS  # first peak above


def test_fig8_on_a_grid_holding_mode_1_only():
    """The quick run's grid, 6 points over [0.1, 1]: W = 0.1 is the end of the grid inside mode 2's
    window; the mode-2 claim is NOT RESOLVED whatever the end point's value."""
    W = np.geomspace(0.1, 1.0, 6)
    for heights in ([3.7, 2.65, 2.4, 2.1, 1.9], [3.7, 4.0, 2.4, 2.1, 1.9]):
        vs = claims.fig8(_fig8_data(W, heights))
        assert _verdicts(vs) == [PASS, PASS, NOT_RESOLVED]
        assert "mode 2" in vs[2].reason and "W = 0.1" in vs[2].reason
        assert "modes 1" in vs[0].reason and "mode 2 Ω = 1" in vs[0].reason


def _fig9b(Om, dip, peak):
    """A ratio 1 at small Ω, a dip of depth ``dip`` at Ω = 0.5, a bump of height ``peak`` at Ω = 1.5,
    the level 1.2 at large Ω."""
    x = np.log(Om)
    level = 1 + 0.2 / (1 + np.exp(-4 * (x - np.log(1.5))))
    return level - dip * np.exp(-((x - np.log(0.5)) / 0.3) ** 2) + peak * np.exp(-((x - np.log(1.5)) / 0.2) ** 2)


def _fig9_data(Om, curves):
    data_a = {"beta_dimensionless": np.geomspace(1e2, 1e7, 20)}
    for al in ("alpha2", "alpha1.5"):
        data_a[f"max_disp_ratio_viscous_{al}_dimensionless"] = 1 - 0.3 / np.sqrt(data_a["beta_dimensionless"])
    data_b = {"Omega_dimensionless": Om}
    for al, v in curves.items():
        data_b[f"max_disp_ratio_acoustic_{al}_dimensionless"] = v
        data_b[f"max_disp_ratio_vacuo_{al}_dimensionless"] = np.full(Om.size, 1.2)
    return data_a, data_b


def test_fig9_limits_and_extremes_follow_the_data():
    Om = np.geomspace(1e-2, 1e2, 200)
    vs = claims.fig9(*_fig9_data(Om, {"alpha2": _fig9b(Om, 0.13, 0.25), "alpha1.5": _fig9b(Om, 0.25, 0.15)}))
    assert _verdicts(vs) == [PASS] * 10         # 2 lines of (a) and their 0.5 % bounds, 4 limits, the minimum, the peak
    vs = claims.fig9(*_fig9_data(Om, {"alpha2": _fig9b(Om, 0.25, 0.25), "alpha1.5": _fig9b(Om, 0.13, 0.15)}))
    assert by_claim(vs)["a minimum below 1, lower for α = 1.5"] == DIFFERS
    vs = claims.fig9(*_fig9_data(Om, {"alpha2": _fig9b(Om, 0.13, 0.15), "alpha1.5": _fig9b(Om, 0.25, 0.25)}))
    assert by_claim(vs)["then a peak above the in vacuo value, higher for α = 2"] == DIFFERS


def test_fig9a_half_percent_bound_per_closure():
    """A power law 1 − c β^(-1/2) is a straight line in (log β, log |1 − ratio|), so the interpolated
    crossing of 0.5 % is exact: β = (c / 0.005)²; a closure's own column gets its own lines."""
    beta = np.geomspace(1e2, 1e7, 20)
    for c in (0.3, 0.45, 1.2):
        lo, hi, cross = claims.half_percent_bound(beta, 1 - c / np.sqrt(beta))
        assert lo < cross <= hi and abs(cross / (c / 0.005) ** 2 - 1) < 1e-12
    data_a = {"beta_dimensionless": beta,
              "max_disp_ratio_viscous_alpha2_dimensionless": 1 - 0.3 / np.sqrt(beta),
              "max_disp_ratio_viscous_alpha2_two-wall_dimensionless": 1 - 1.2 / np.sqrt(beta)}
    vs = [v for v in claims.fig9(data_a, {"Omega_dimensionless": np.geomspace(1e-2, 1e2, 5)}) if "Fig. 9(a)" in v.where]
    # the paper's curve is within 0.5 % from β = 3600; the other's only from β = 240² = 57600 > 4·10⁴
    assert [(v.where, v.verdict) for v in vs] == [("§5.3, Fig. 9(a)", PASS)] * 2 + [("§5.3, Fig. 9(a), two-wall closure", DIFFERS)] * 2
    assert vs[1].value.startswith("β ≈ 3.6e+03") and vs[3].value.startswith("β ≈ 5.76e+04")
    # a bound beyond the grid, on either side
    assert claims.half_percent_bound(beta, 1 - 1e-4 / np.sqrt(beta)) is None
    assert claims.half_percent_bound(beta, 1 - 100 / np.sqrt(beta)) is None
    v = claims._half_percent_bound("here", "alpha2", beta, 1 - 100 / np.sqrt(beta))
    assert v.verdict == NOT_RESOLVED


def test_fig9_on_a_short_grid_is_not_resolved():
    """A grid over [0.08, 1.8] (the notebook's quick grid) has a point at Ω ≤ 0.1 but none at Ω ≥ 10, and
    the curve still rises at its last point: the peak is not resolved; a grid from 0.2 has no low limit."""
    Om = np.geomspace(0.08, 1.8, 30)
    vs = by_claim(claims.fig9(*_fig9_data(Om, {"alpha2": _fig9b(Om, 0.13, 0.0), "alpha1.5": _fig9b(Om, 0.25, 0.0)})))
    assert vs["Ω ≤ 0.1 → potential (alpha2)"] == PASS
    assert vs["Ω ≥ 10 → in vacuo (alpha2)"] == NOT_RESOLVED and vs["Ω ≥ 10 → in vacuo (alpha1.5)"] == NOT_RESOLVED
    assert vs["a minimum below 1, lower for α = 1.5"] == PASS
    assert vs["then a peak above the in vacuo value, higher for α = 2"] == NOT_RESOLVED
    Om = np.geomspace(0.2, 1.8, 30)
    assert by_claim(claims.fig9(*_fig9_data(Om, {"alpha2": _fig9b(Om, 0.13, 0.0), "alpha1.5": _fig9b(Om, 0.25, 0.0)})))[
        "Ω ≤ 0.1 → potential (alpha2)"] == NOT_RESOLVED


def test_fig10_bounds_need_a_crossing_inside_the_grid():
    w = np.geomspace(1e-3, 1e5, 60)
    vis = 1 - 0.02 * (0.1 / w) ** 0.5              # crosses 2 % at 0.1 1/s
    aco = 1 + 0.02 * (w / 1e3) ** 2                # crosses 2 % at 1e3 1/s
    data = {"omega_i_per_second": w, "max_disp_ratio_viscous_alpha2_dimensionless": vis,
            "max_disp_ratio_acoustic_alpha2_dimensionless": aco}
    assert _verdicts(claims.fig10(data)) == [PASS, PASS]
    short = {k: v[w <= 60] for k, v in data.items()}   # the acoustic deviation never reaches 2 %
    vs = claims.fig10(short)
    assert vs[0].verdict == NOT_RESOLVED and "acoustic" in vs[0].reason
    late = dict(data, max_disp_ratio_viscous_alpha2_dimensionless=1 - 0.02 * (1e6 / w) ** 0.5)  # deviates on the whole grid
    assert claims.fig10(late)[0].verdict == NOT_RESOLVED


def test_refine_locates_an_interior_maximum_off_the_grid():
    """A smooth bump at x = 0.351 sampled on a grid whose nearest point is 0.354: the scan and the
    bounded search move it to 0.351 and its value to the bump's height."""
    def f(x):
        return 4 - 50 * np.log(np.asarray(x) / 0.351) ** 2

    x = np.geomspace(0.2, 0.6, 8)
    x = np.sort(np.append(x, 0.354))
    e = claims.find_extreme(x, f(x), "max")
    assert e.resolved and e.x == 0.354
    r = claims.refine(e, f, x, f(x), scan=8, maxiter=10)
    assert abs(r.x / 0.351 - 1) < 1e-3 and r.value >= e.value and abs(r.value - 4) < 1e-5
    assert r.grid_x == 0.354 and r.evaluations > 8
    assert claims.refine(claims.find_extreme(x, x, "max"), f, x, x) == claims.find_extreme(x, x, "max")   # edge: unchanged


def test_estimates_line_counts_the_points_above_the_tolerance():
    W = np.array([0.1, 0.2, 0.3])
    value = np.array([2.0, 4.0, 5.0])
    ok = {"W_dimensionless": W, "q_dimensionless": value, "q_error_dimensionless": 1e-6 * value}
    v = claims.estimates("here", ok)[0]
    assert v.verdict == PASS and "0 of 3 points" in v.value
    bad = dict(ok, q_error_dimensionless=np.array([1e-6, 2 * claims.TOLERANCE * 4.0, np.nan]))
    v = claims.estimates("here", bad)[0]
    # the NaN estimate counts as above (an estimate that is not a number bounds nothing)
    assert v.verdict == DIFFERS and "2 of 3 points" in v.value and "W = 0.3" in v.value


def test_refine_with_a_wider_span_finds_a_narrow_extreme_between_grid_points():
    """A jagged curve: a broad dip at a grid point and a deeper, narrow one (log-width 0.01, a fifth
    of the grid step) between the grid points two and three steps away, where the grid barely sees it."""
    def f(x):
        u = np.log(np.asarray(x))
        return 1 - 0.1 * np.exp(-((u - np.log(0.445)) / 0.05) ** 2) - 0.2 * np.exp(-((u - np.log(0.5012)) / 0.01) ** 2)

    x = np.geomspace(1e-2, 1e2, 200)[76:90]
    e = claims.find_extreme(x, f(x), "min", name="Omega")
    assert e.resolved and abs(e.x / 0.445 - 1) < 0.01 and e.value > 0.89
    near = claims.refine(e, f, x, f(x), scan=8, maxiter=10, span=1)
    assert abs(near.x / 0.445 - 1) < 0.01                      # the neighbours' interval holds the broad dip only
    wide = claims.refine(e, f, x, f(x), scan=24, maxiter=10, span=3)
    assert abs(wide.x / 0.5012 - 1) < 1e-3 and wide.value < 0.81 and wide.kind == "min"


def test_refiner_evaluates_the_figures_own_curves():
    """The refiner re-solves the curve a figure column holds (its fluid, fixed parameters, quantity and
    normalisation read from the column name): at the figure's own abscissae it gives the figure's values."""
    from fsilib import figures
    from fsilib.figures.fig9 import normalised_maxima

    _, d7a = figures.fig7a(points=3, W_range=(0.3, 0.4))
    r = claims.Refiner(N=6)
    for col in ("max_acc_ratio_vacuo_dimensionless", "max_acc_ratio_potential_dimensionless"):
        assert np.allclose(r.curve("W_dimensionless", col)(d7a["W_dimensionless"]), d7a[col], rtol=1e-12, atol=0)
    beta = np.array([1e4])
    ratio, _, _ = normalised_maxima("viscous", "beta", beta, 1.5, N=3, executor="serial")
    got = claims.Refiner(N=3).curve("beta_dimensionless", "max_disp_ratio_viscous_alpha1.5_dimensionless")(beta)
    assert np.allclose(got, ratio, rtol=1e-12, atol=0)
    # a two-wall column is re-solved with that closure, and the closure lowers the ratio (more damping)
    two_wall, _, _ = normalised_maxima("viscous", "beta", beta, 1.5, N=3, executor="serial", closure="two-wall")
    got = claims.Refiner(N=3).curve("beta_dimensionless", "max_disp_ratio_viscous_alpha1.5_two-wall_dimensionless")(beta)
    assert np.allclose(got, two_wall, rtol=1e-12, atol=0) and two_wall[0] < ratio[0] < 1
    assert claims.closure_of("max_disp_ratio_viscous_alpha1.5_two-wall_dimensionless") == "two-wall"
    assert claims.closure_of("max_disp_ratio_viscous_alpha1.5_dimensionless") == "paper"


def test_fig7b_and_fig9_columns_per_closure():
    """The figures' paper columns are the default viscous model's values bit for bit, with or without the
    other closure beside them; the two-wall columns are those of Viscous(closure='two-wall')."""
    from fsilib import figures
    from fsilib.sweeps import sweep

    kw = dict(points=2, W_range=(0.3, 0.35), executor="serial", N=3)
    _, one = figures.fig7b(**kw)
    _, both = figures.fig7b(closures=("paper", "two-wall"), **kw)
    col = "max_acc_ratio_viscous_beta1000_dimensionless"
    assert np.array_equal(one[col], both[col])
    direct = sweep("viscous", "W", both["W_dimensionless"], M=0.125, alpha=2.0, gamma=0.2, beta=1000.0, N=3,
                   executor="serial", closure="two-wall").values
    assert np.array_equal(both["max_acc_ratio_viscous_beta1000_two-wall_dimensionless"], np.asarray(direct, dtype=float))
    with pytest.raises(ValueError, match="closures"):
        figures.fig7b(closures=("two-wall",), **kw)


def test_a_neighbouring_peaks_flank_is_not_a_mode_peak():
    """Mode 4's bump (height 1.3) under the flank of a tall, wide mode-3 bump reaching into mode 4's
    window: the window's largest value is that flank at its edge; mode 4's peak is its own local maximum."""
    W = np.geomspace(0.003, 10, 200)
    centres = 1 / beam.eigenvalues(4) ** 2
    v = 1 + 3.0 * np.exp(-(np.log(W / centres[2]) / 0.5) ** 2) + 0.3 * np.exp(-(np.log(W / centres[3]) / 0.05) ** 2)
    lo, hi = claims._mode_windows(4)[3]
    inside = (W > lo) & (W <= hi)
    assert np.argmax(v[inside]) == inside.sum() - 1              # the flank is the window's largest value
    e = mode_extremes(W, v, modes=4)[3]
    assert e.resolved and abs(np.log(e.x / centres[3])) < 0.03
    # located, the scan stays on this bump: it does not climb the flank beyond the grid points above it
    r = claims.refine(e, lambda xs: 1 + 3.0 * np.exp(-(np.log(np.asarray(xs) / centres[2]) / 0.5) ** 2)
                      + 0.3 * np.exp(-(np.log(np.asarray(xs) / centres[3]) / 0.05) ** 2), W, v, scan=24, span=3)
    assert abs(np.log(r.x / e.x)) < 0.05 and r.value >= e.value


def test_refiner_solves_an_acoustic_bracket_on_one_grid():
    """On a bracket of W the acoustic curve is solved on the bracket's one s-grid: the scan split over
    two workers gives the single-point values of this process bit for bit (same grid, same kernels),
    each within its error estimate of the figure's sweep, and a W outside the bracket is refused."""
    from fsilib.parallel import process_pool
    from fsilib.sweeps import sweep

    col = "max_acc_ratio_acoustic_Omega1_dimensionless"
    W = np.array([0.31, 0.33])
    direct = sweep("acoustic", "W", W, M=0.125, alpha=2.0, gamma=0.2, Omega=1.0, N=3, executor="serial", progress=False)
    with process_pool(2) as pool:
        scan = claims.Refiner(N=3, executor=pool).curve("W_dimensionless", col, bracket=(0.3, 0.34))(W)
    single = claims.Refiner(N=3).curve("W_dimensionless", col, bracket=(0.3, 0.34))
    one = np.array([single(W[:1])[0], single(W[1:])[0]])
    assert np.array_equal(scan, one)
    own_pool = claims.Refiner(N=3, executor=None).curve("W_dimensionless", col, bracket=(0.3, 0.34))(W)  # as sweep's None
    assert np.array_equal(own_pool, one)
    assert np.all(np.abs(one - direct.values) <= direct.error_estimate.values)
    with pytest.raises(ValueError, match="outside the bracket"):
        single(np.array([0.35]))
