"""Design curves (§5.2–5.4): a sine-shock quantity swept over W, β, Ω or the dimensional ω_i.

* The fluid kernels do not depend on W or M: a W sweep computes them once and ships the same
  arrays to every point.
* Points run on an executor: a :class:`concurrent.futures.ProcessPoolExecutor` by default (one
  worker per core), or anything with ``submit(fn, *args) -> future`` whose futures have
  ``result()`` — any :class:`concurrent.futures.Executor`, or a ``dask.distributed.Client`` — with no
  code change. ``executor="serial"`` runs in this process.
* A tqdm progress bar shows on a terminal and stays quiet elsewhere (``progress=None``).
* The result is a labelled :class:`xarray.DataArray` (saves to NetCDF with ``.to_netcdf``), whose
  attributes record the fixed parameters, N, the time window rule and the method.

Fig. 10's dimensional sweep over ω_i keeps W fixed and converts through Eqs. (16)–(17):
β = R₁² ω_i / ν and Ω = R₁ ω_i / c_f.
"""
from __future__ import annotations

import concurrent.futures
import os
import sys

import numpy as np

from .validation import check_modes, check_array, check_choice, check_int, check_real

#: the fluid models by their CLI names, and which swept parameter each one has (besides W)
FLUIDS = ("vacuo", "potential", "viscous", "acoustic")
_FLUID_PARAMETERS = {"vacuo": (), "potential": (), "viscous": ("beta",), "acoustic": ("Omega",)}

__all__ = ["sweep", "stokes_number", "compressibility_number", "QUANTITIES"]

QUANTITIES = ("max_tip_acceleration_ratio", "max_tip_displacement")
#: largest number of points of one sweep
MAX_POINTS = 10**5


def stokes_number(omega_i, R1, nu):
    """β = R₁² ω_i / ν (Eq. 16)."""
    return R1**2 * np.asarray(omega_i) / nu


def compressibility_number(omega_i, R1, c_f):
    """Ω = R₁ ω_i / c_f (Eq. 17)."""
    return R1 * np.asarray(omega_i) / c_f


def _make_fluid(name, params):
    from . import fluids

    return {"vacuo": lambda: fluids.InVacuo(),
            "potential": lambda: fluids.Potential(params["alpha"], params["gamma"]),
            "viscous": lambda: fluids.Viscous(params["alpha"], params["gamma"], params["beta"]),
            "acoustic": lambda: fluids.Acoustic(params["alpha"], params["gamma"], params["Omega"])}[name]()


def _point(fluid_name, params, W, M, N, quantity, kernels):
    """One design-curve point (module-level so that process pools can pickle it)."""
    from .responses import solve_shock

    fluid = _make_fluid(fluid_name, params)
    res = solve_shock(fluid, W, M, N=N, kernels=kernels)
    return float(getattr(res, quantity))


class _Serial:
    """The trivial executor: run at submission."""

    class _Done:
        def __init__(self, value):
            self._value = value

        def result(self):
            return self._value

    def submit(self, fn, *args):
        return self._Done(fn(*args))


def sweep(fluid, param, values, *, W=None, M, alpha=2.0, gamma=0.2, beta=None, Omega=None, N=6,
          quantity="max_tip_acceleration_ratio", executor=None, progress=None):
    """A design curve: ``quantity`` of the sine-shock response for each value of ``param``.

    Parameters
    ----------
    fluid : "vacuo", "potential", "viscous" or "acoustic"
    param : "W", "beta" or "Omega"
    values : the swept values
    W, M, alpha, gamma, beta, Omega : the fixed parameters (the swept one is ignored)
    N : beam modes
    quantity : "max_tip_acceleration_ratio" (max_t |ẍ_a(1,t)| / ½) or "max_tip_displacement"
    executor : None (process pool, one worker per core), "serial", or an Executor / dask Client
    progress : None (a bar on a terminal only), True or False

    Returns
    -------
    xarray.DataArray over ``param``
    """
    import xarray as xr

    from .modal import instantaneous_kernels

    check_choice("fluid", fluid, FLUIDS)
    if param not in ("W", "beta", "Omega"):
        raise ValueError(f"param = {param!r} is not sweepable: param must be 'W', 'beta' or 'Omega'")
    if param != "W" and param not in _FLUID_PARAMETERS[fluid]:
        raise ValueError(f"param = {param!r} is not a parameter of the {fluid} model: param must be one of "
                         f"{', '.join(map(repr, ('W',) + _FLUID_PARAMETERS[fluid]))} for fluid = {fluid!r}")
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity = {quantity!r} is unknown: quantity must be one of {', '.join(QUANTITIES)}")
    values = check_array(param, values, lo=0, lo_open=True)
    if values.ndim != 1 or not 1 <= values.size <= MAX_POINTS:
        raise ValueError(f"{param} has {values.size} values (shape {values.shape}): a sweep takes a 1-d array of "
                         f"1 to {MAX_POINTS} values")
    N = check_modes(N)
    M = check_real("M", M, lo=0, what="density ratio")
    if param != "W":
        W = check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency")
    fixed = dict(alpha=alpha, gamma=gamma, beta=beta, Omega=Omega)
    points = []
    shared_kernels = None
    if param == "W":
        model = _make_fluid(fluid, fixed)
        if model.instantaneous:  # one added-mass computation for the whole sweep
            shared_kernels = instantaneous_kernels(model, N)
    for v in values:
        params = dict(fixed, **({param: float(v)} if param != "W" else {}))
        points.append((fluid, params, float(v) if param == "W" else W, M, N, quantity, shared_kernels))

    own_pool = executor is None
    if executor == "serial":
        executor = _Serial()
    elif own_pool:
        executor = concurrent.futures.ProcessPoolExecutor(max_workers=min(len(points), os.cpu_count() or 1))
    from tqdm import tqdm

    show = sys.stderr.isatty() if progress is None else bool(progress)
    try:
        futures = [executor.submit(_point, *p) for p in points]
        results = []
        for f in tqdm(futures, total=len(futures), desc=f"{fluid} sweep over {param}", disable=not show, leave=False):
            results.append(f.result())
    finally:
        if own_pool:
            executor.shutdown()
    attrs = {k: v for k, v in dict(fixed, W=W, M=M, N=N, fluid=fluid).items() if v is not None and k != param}
    attrs["window"] = "0 <= t <= 2 pi + 3 (2 pi / omega_1), omega_1 = W lambda_1^2"
    return xr.DataArray(np.array(results), coords={param: values}, dims=(param,), name=quantity, attrs=attrs)
