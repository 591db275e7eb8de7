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


def test_sweep_saves_to_netcdf(tmp_path):
    import xarray as xr

    curve = sweep("vacuo", "W", W, M=0.125, N=3, executor="serial", quantity="max_tip_displacement")
    curve.to_netcdf(tmp_path / "c.nc")
    back = xr.open_dataarray(tmp_path / "c.nc")
    assert np.array_equal(back.values, curve.values) and back.name == "max_tip_displacement"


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
