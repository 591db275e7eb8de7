"""Design-curve sweeps: executors are interchangeable, kernels shared, results labelled."""
import concurrent.futures

import numpy as np
import pytest

from fsilib.responses import solve_shock
from fsilib.fluids import InVacuo
from fsilib.sweeps import compressibility_number, stokes_number, sweep

W = [0.25, 0.3, 0.45]


def test_sweep_equals_pointwise_solves_on_any_executor():
    direct = [solve_shock(InVacuo(), w, 0.125, N=4).max_tip_acceleration_ratio for w in W]
    serial = sweep("vacuo", "W", W, M=0.125, N=4, executor="serial")
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        threaded = sweep("vacuo", "W", W, M=0.125, N=4, executor=pool)
    assert np.array_equal(serial.values, np.array(direct))
    assert np.array_equal(threaded.values, serial.values)
    assert list(serial.coords["W"].values) == W and serial.attrs["N"] == 4


def test_sweep_carries_each_points_error_estimate():
    # the coordinate error_estimate is the point's own ShockResult estimate, for an inverted fluid (each
    # viscous W on its own s-grid, CHUNK_RATIO 1) and a modal one; it survives NetCDF
    from fsilib.fluids import Viscous

    for name, fluid, kw in (("viscous", Viscous(2.0, 0.2, 1000.0), {"beta": 1000.0}), ("vacuo", InVacuo(), {})):
        curve = sweep(name, "W", W, M=0.125, N=3, executor="serial", quantity="max_tip_displacement", **kw)
        direct = [solve_shock(fluid, w, 0.125, N=3) for w in W]
        assert np.array_equal(curve.values, [r.max_tip_displacement for r in direct])
        assert np.array_equal(curve.coords["error_estimate"].values,
                              [r.error_estimate["max_tip_displacement"] for r in direct])
        assert np.all(curve.coords["error_estimate"].values > 0)


def test_sweep_saves_to_netcdf(tmp_path):
    import xarray as xr

    curve = sweep("vacuo", "W", W, M=0.125, N=3, executor="serial", quantity="max_tip_displacement")
    curve.to_netcdf(tmp_path / "c.nc")
    back = xr.open_dataarray(tmp_path / "c.nc")
    assert np.array_equal(back.values, curve.values) and back.name == "max_tip_displacement"
    assert np.array_equal(back.coords["error_estimate"].values, curve.coords["error_estimate"].values)


def test_dimensional_numbers():
    # Eqs. (16)-(17) with Fig. 10's data: R1 = 0.2 m, nu = 1e-6 m^2/s, c_f = 1500 m/s
    assert stokes_number(50.0, 0.2, 1e-6) == pytest.approx(2.0e6)
    assert compressibility_number(1500.0, 0.2, 1500.0) == pytest.approx(0.2)


def test_bad_sweeps_are_named():
    with pytest.raises(ValueError, match="param"):
        sweep("vacuo", "gamma", W, M=0.1)
    with pytest.raises(ValueError, match="quantity"):
        sweep("vacuo", "W", W, M=0.1, quantity="nope")
    with pytest.raises(ValueError, match="W"):
        sweep("vacuo", "W", [0.3, -1.0], M=0.1, executor="serial")


def test_viscous_sweep_is_the_pointwise_solves():
    """Viscous W sweeps run every W on its own s-grid (CHUNK_RATIO 1): bit-identical to solve_shock;
    the acoustic model shares one s-grid per chunk."""
    from fsilib.fluids import Viscous
    from fsilib.sweeps import CHUNK_RATIO, chunk_W

    Ws = [0.25, 0.3]
    direct = [solve_shock(Viscous(2.0, 0.2, 1000.0), w, 0.125, N=3).max_tip_displacement for w in Ws]
    curve = sweep("viscous", "W", Ws, M=0.125, N=3, beta=1000.0, quantity="max_tip_displacement", executor="serial")
    assert np.array_equal(curve.values, np.array(direct))
    assert len(chunk_W(Ws, 3, CHUNK_RATIO["viscous"])) == 2 and len(chunk_W(Ws, 3, CHUNK_RATIO["acoustic"])) == 1


QUANTITIES = ("max_tip_displacement", "max_tip_acceleration_ratio")


def _assert_estimate_covers(got, ref):
    for q in QUANTITIES:
        err = abs(getattr(got, q) - getattr(ref, q))
        assert err <= got.error_estimate[q] + ref.error_estimate[q], q


def test_acoustic_error_estimate_covers_the_error_on_a_chunk_grid():
    """The shared s-grid of a chunk (window 27.73, coverage ω_3 = 18.5) for W = 0.3, N = 3, against
    a converged reference (window 60, coverage 100, which agrees with window 40, coverage 60 to
    7e-11). The estimate's second series covers more frequencies (laplace.CHECK_COVERAGE_INFINITE),
    so that it bounds the error of the displacement as well as of the acceleration."""
    from fsilib.fluids import Acoustic
    from fsilib.responses import SharedKernels

    f = Acoustic(2.0, 0.2, 1.0)
    ref = solve_shock(f, 0.3, 0.125, N=3, kernels=SharedKernels(f, 3, 60.0, 100.0))
    got = solve_shock(f, 0.3, 0.125, N=3, kernels=SharedKernels(f, 3, 27.72741063852126, 18.50916432406473))
    _assert_estimate_covers(got, ref)


def test_acoustic_error_estimate_reaches_the_next_resonance_bands():
    """Ω = 0.1: the annulus bands start at 6.77 and 32.8, just above and far above the default coverage
    ω_3 = 6.17 of W = 0.1. A second series at 4 ω_3 (24.7) stops short of the second band and bounds
    the acceleration ratio's error 1.1e-3 by only 5e-4; the fluid's reach (max(4c, 1.5 × 32.8)) sees it.
    Reference: window as solved, coverage 64 ω_3 (coverage 32 ω_3 agrees with it to 1.3e-6)."""
    from fsilib.fluids import Acoustic
    from fsilib.responses import SharedKernels

    f = Acoustic(2.0, 0.2, 0.1)
    got = solve_shock(f, 0.1, 0.125, N=3)
    assert got.settings["max_frequency"] * 4 < f.estimate_reach(got.settings["max_frequency"])
    ref = solve_shock(f, 0.1, 0.125, N=3,
                      kernels=SharedKernels(f, 3, got.settings["inversion_window"], 64 * got.settings["max_frequency"]))
    assert abs(got.max_tip_acceleration_ratio - ref.max_tip_acceleration_ratio) > 1e-4   # the coverage error
    _assert_estimate_covers(got, ref)


@pytest.mark.parametrize("N", [3, 6])
def test_acoustic_error_estimate_covers_the_error_at_default_settings(N):
    """solve_shock's defaults, W = 0.1, Ω = 1, against a converged reference (window 60, coverage 100;
    a second reference, window 80, coverage 150, agrees to 4.3e-11 in max|x|). The acceleration
    ratio's estimate at N = 3 carries the tail-resonance bound, so it is far above the error there."""
    from fsilib.fluids import Acoustic
    from fsilib.responses import SharedKernels

    f = Acoustic(2.0, 0.2, 1.0)
    ref = solve_shock(f, 0.1, 0.125, N=N, kernels=SharedKernels(f, N, 60.0, 100.0))
    got = solve_shock(f, 0.1, 0.125, N=N)
    _assert_estimate_covers(got, ref)


def test_acoustic_error_estimate_follows_the_coverage():
    """W = 0.1, N = 3: the error falls with the coverage (measured 1.4e-6, 4.4e-7, 2.9e-8 for max|x|
    at 1, 2, 4 x ω_N) and the estimate follows it within a factor 1-20 (not merely large)."""
    from fsilib.fluids import Acoustic
    from fsilib.responses import SharedKernels

    f = Acoustic(2.0, 0.2, 1.0)
    default = solve_shock(f, 0.1, 0.125, N=3)
    wN, window = default.settings["max_frequency"], default.settings["inversion_window"]
    ref = solve_shock(f, 0.1, 0.125, N=3, kernels=SharedKernels(f, 3, window, 16 * wN))
    errors = []
    for factor in (2, 4):
        got = solve_shock(f, 0.1, 0.125, N=3, max_frequency=factor * wN)
        assert got.settings["max_frequency"] == factor * wN
        err = abs(got.max_tip_displacement - ref.max_tip_displacement)
        assert err <= got.error_estimate["max_tip_displacement"] <= 20 * err
        errors.append(err)
    assert errors[1] < errors[0] / 4


def test_a_point_with_a_large_estimate_is_refined_until_estimate_and_change_agree(monkeypatch):
    # a stand-in solve_shock whose value converges with the coverage c like 1 + 1e-2 (1/c)^3 and whose
    # estimate is too small at 2x (as measured for the acoustic model at W = 0.0065): the loop must go
    # on while the change between coverages is >= POINT_TOL, and report max(estimate, change)
    import fsilib.responses as R
    from fsilib import sweeps
    from fsilib.convergence import COVERAGE_DOUBLINGS

    class Result:
        method = "dehoog"

        def __init__(self, c):
            self.max_tip_displacement = 1 + 1e-2 * (1.0 / c) ** 3
            self.error_estimate = {"max_tip_displacement": 5e-3 if c == 1 else (1e-5 if c == 2 else 1e-6)}
            self.settings = {"max_frequency": c}

    seen = []

    def fake(fluid, W, M, N=6, kernels=None, max_frequency=None, **settings):
        seen.append(max_frequency or 1.0)
        return Result(max_frequency or 1.0)

    monkeypatch.setattr(R, "solve_shock", fake)
    value, error = sweeps._solve_point(None, 0.1, 0.125, 3, "max_tip_displacement", None)
    # changes: 1 -> 2: 8.8e-3, 2 -> 4: 1.1e-3, 4 -> 8: 1.4e-4 (below 1e-3: stop)
    assert seen == [1.0, 2.0, 4.0, 8.0] and len(seen) - 1 <= COVERAGE_DOUBLINGS
    assert value == 1 + 1e-2 / 512
    assert error == pytest.approx(1e-2 / 64 - 1e-2 / 512)
    # a small estimate at the default: no refinement
    seen.clear()
    monkeypatch.setattr(R, "solve_shock", lambda *a, **k: (seen.append(1), type("X", (), {
        "method": "dehoog", "max_tip_displacement": 2.0, "error_estimate": {"max_tip_displacement": 1e-9},
        "settings": {"max_frequency": 1.0}})())[1])
    assert sweeps._solve_point(None, 0.1, 0.125, 3, "max_tip_displacement", None) == (2.0, 1e-9) and seen == [1]


def test_widened_solves_of_a_chunk_share_their_kernels(monkeypatch):
    # the coverage-doubling of a chunk's points draws its kernels once per wider coverage: the second
    # point's widened solve adds only the bands its own times ask for (its maxima lie elsewhere), and each
    # widened value is that of a solve at the same window and coverage with kernels of its own
    import fsilib.convergence as C
    from fsilib.convergence import _widen_coverage
    from fsilib.fluids import Viscous
    from fsilib.inverted import SharedKernels
    from fsilib.sweeps import chunk_W

    fluid = Viscous(alpha=2.0, gamma=0.2, beta=1000.0)
    Ws = [0.3, 0.31]
    (idx, t_max, wmax), = chunk_W(Ws, 3, ratio=2.0)
    shared = SharedKernels(fluid, 3, t_max, wmax)
    assert shared.at_coverage(wmax) is shared and shared.at_coverage(wmax / 2) is shared
    assert shared.at_coverage(2 * wmax) is shared.at_coverage(2 * wmax)
    wider = shared.at_coverage(2 * wmax)
    counts = []
    for W in Ws:
        first = solve_shock(fluid, W, 0.125, N=3, kernels=shared)
        # tol 1e-15 is never met: the loop doubles as often as allowed, once here
        monkeypatch.setattr(C, "COVERAGE_DOUBLINGS", 1)
        got, _, _ = _widen_coverage(first, {"max_tip_displacement": 1.0}, 1e-15, ("max_tip_displacement",), [],
                                    fluid, W, 0.125, 3, None, None, None, None, kernels=shared)
        counts.append(wider.evaluations)
        own = solve_shock(fluid, W, 0.125, N=3, kernels=SharedKernels(fluid, 3, t_max, 2 * wmax))
        assert got.settings["max_frequency"] == 2 * wmax and got.settings["inversion_window"] == t_max
        assert got.max_tip_displacement == own.max_tip_displacement
    assert counts[0] > 0 and counts[1] - counts[0] < counts[0] / 4   # measured: 2136, then 180 more
